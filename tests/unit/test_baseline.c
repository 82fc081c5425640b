/* test_baseline.c - the baselines of bench/baseline.h:
 * A* against MovingAI's published optima, Theta* and the visibility-graph
 * optimum against hand-computed lengths, against each other (visibility <=
 * Theta* <= A*) and against a brute-force visibility graph without pruning,
 * and their error paths. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp/field.h>
#include <gadpp/rng.h>
#include "baseline.h"   /* bench/, -Ibench */
#include <gadpp_host/map.h>

#define OFFSET (1.0 / 128)   /* the corner offset baseline.h documents, in cells */

static uint8_t g_cells[64 * 64];

static gadpp_vec2 v2(double x, double y)
{
    gadpp_vec2 v;
    v.x = (gadpp_real)x;
    v.y = (gadpp_real)y;
    return v;
}

static gadpp_field make_field(int w, int h, double res, double ox, double oy)
{
    gadpp_field f;
    assert_true(w * h <= (int)sizeof g_cells);
    assert_int_equal(gadpp_field_init(&f, g_cells, sizeof g_cells, w, h, (gadpp_real)res,
                                      v2(ox, oy)), 0);
    return f;
}

static void block(gadpp_field *f, int x0, int y0, int x1, int y1)
{
    int x, y;
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++)
            assert_int_equal(gadpp_field_set(f, x, y, GADPP_CELL_STATIC), 0);
}

static double dist(gadpp_vec2 a, gadpp_vec2 b)
{
    return hypot((double)a.x - b.x, (double)a.y - b.y);
}

static double poly_len(const gadpp_baseline_path *p)
{
    double s = 0;
    int i;
    for (i = 1; i < p->n; i++)
        s += dist(p->pts[i - 1], p->pts[i]);
    return s;
}

/* Every baseline path: from start to goal, collision-free, length at least
 * the straight line. */
static void check_path(const gadpp_field *f, const gadpp_baseline_path *p, gadpp_vec2 s,
                       gadpp_vec2 g)
{
    assert_true(p->n >= 2);
    assert_true(dist(p->pts[0], s) < 1e-6);
    assert_true(dist(p->pts[p->n - 1], g) < 1e-6);
    assert_int_equal(gadpp_field_polyline_free(f, p->pts, p->n, GADPP_CELL_OBSTACLE), 1);
    assert_true(p->length >= dist(s, g) - 1e-9);
}

static void test_open_field(void **state)
{
    gadpp_field f = make_field(20, 10, 0.5, -3, 2);
    gadpp_vec2 s = v2(-2.2, 2.3), g = v2(6.6, 6.7);
    gadpp_baseline_path a, t, v;
    (void)state;
    assert_int_equal(gadpp_baseline_astar(&f, GADPP_CELL_OBSTACLE, s, g, &a), 0);
    assert_int_equal(gadpp_baseline_theta(&f, GADPP_CELL_OBSTACLE, s, g, &t), 0);
    assert_int_equal(gadpp_baseline_visibility(&f, GADPP_CELL_OBSTACLE, s, g, 0, &v), 0);
    check_path(&f, &a, s, g);
    check_path(&f, &t, s, g);
    check_path(&f, &v, s, g);
    /* Nothing in the way: both any-angle planners go straight. */
    assert_int_equal(t.n, 2);
    assert_int_equal(v.n, 2);
    assert_true(fabs(t.length - dist(s, g)) < 1e-9);
    assert_true(fabs(v.length - dist(s, g)) < 1e-9);
    /* A*: cells (1, 0) and (19, 9), 18 columns and 9 rows apart -> 9
     * diagonal and 9 straight steps, plus the ends' offsets from their
     * cells' centres (start and goal stay where they are). */
    assert_true(a.length >= 0.5 * (9 + 9 * sqrt(2.0)) - 0.5);
    assert_true(a.length > t.length);
    gadpp_baseline_path_free(&a);
    gadpp_baseline_path_free(&t);
    gadpp_baseline_path_free(&v);
}

/* A wall of cells x = 4, y = 0..6 on a 10 x 10 unit grid: the shortest path
 * from (1.5, 1.5) to (8.5, 1.5) goes over the wall's top corners (4, 7) and
 * (5, 7): sqrt(2.5^2 + 5.5^2) + 1 + sqrt(3.5^2 + 5.5^2). */
static void test_wall_by_hand(void **state)
{
    gadpp_field f = make_field(10, 10, 1, 0, 0);
    gadpp_vec2 s = v2(1.5, 1.5), g = v2(8.5, 1.5);
    gadpp_baseline_path a, t, v;
    double exact = sqrt(36.5) + 1 + sqrt(42.5);
    (void)state;
    block(&f, 4, 0, 4, 6);
    assert_int_equal(gadpp_baseline_visibility(&f, GADPP_CELL_OBSTACLE, s, g, 0, &v), 0);
    check_path(&f, &v, s, g);
    assert_int_equal(v.n, 4);
    assert_true(fabs(v.length - exact) < 1e-5);
    /* The searched polyline runs a hair (1/128 cell) off the corners. */
    assert_true(poly_len(&v) > exact && poly_len(&v) < exact + 4 * OFFSET);
    assert_true(fabs((double)v.pts[1].x - 4) < 2 * OFFSET && fabs((double)v.pts[1].y - 7) < 2 * OFFSET);
    assert_true(fabs((double)v.pts[2].x - 5) < 2 * OFFSET && fabs((double)v.pts[2].y - 7) < 2 * OFFSET);
    assert_int_equal(gadpp_baseline_theta(&f, GADPP_CELL_OBSTACLE, s, g, &t), 0);
    assert_int_equal(gadpp_baseline_astar(&f, GADPP_CELL_OBSTACLE, s, g, &a), 0);
    check_path(&f, &t, s, g);
    check_path(&f, &a, s, g);
    /* A* must cross column 4 in row 7 without cutting the wall's corner:
     * (1,1) -> (3,7) is 2 diagonal + 4 straight steps, (3,7) -> (5,7) two
     * straight, (5,7) -> (8,1) 3 diagonal + 3 straight: 5 sqrt2 + 9. */
    assert_true(fabs(a.length - (5 * sqrt(2.0) + 9)) < 1e-9);
    assert_true(v.length <= t.length + 1e-9);
    assert_true(t.length <= a.length + 1e-9);
    assert_true(t.length < a.length - 0.5);
    gadpp_baseline_path_free(&a);
    gadpp_baseline_path_free(&t);
    gadpp_baseline_path_free(&v);
}

/* ---- brute force: every corner pair, Dijkstra in O(V^2), no pruning ---- */

typedef struct brute {
    int n;
    gadpp_vec2 at[4096], exact[4096];
} brute;

static double brute_optimum(const gadpp_field *f, gadpp_vec2 s, gadpp_vec2 g, brute *b)
{
    static double d[4096];
    static int par[4096];
    static uint8_t done[4096];
    double res = f->resolution, off = OFFSET * res, len = 0;
    int x, y, i, u;
    b->at[0] = b->exact[0] = s;
    b->at[1] = b->exact[1] = g;
    b->n = 2;
    for (y = 1; y < f->height; y++)
        for (x = 1; x < f->width; x++) {
            int q[4], nb = 0, k, which = 0;
            q[0] = gadpp_field_get(f, x - 1, y - 1) != 0;
            q[1] = gadpp_field_get(f, x, y - 1) != 0;
            q[2] = gadpp_field_get(f, x - 1, y) != 0;
            q[3] = gadpp_field_get(f, x, y) != 0;
            for (k = 0; k < 4; k++)
                if (q[k]) {
                    nb++;
                    which = k;
                }
            if (nb != 1)
                continue;
            assert_true(b->n < 4096);
            b->exact[b->n] = v2(f->origin.x + x * res, f->origin.y + y * res);
            b->at[b->n] = v2(f->origin.x + x * res - ((which & 1) ? off : -off),
                             f->origin.y + y * res - ((which & 2) ? off : -off));
            b->n++;
        }
    for (i = 0; i < b->n; i++) {
        d[i] = HUGE_VAL;
        par[i] = -1;
        done[i] = 0;
    }
    d[0] = 0;
    for (;;) {
        u = -1;
        for (i = 0; i < b->n; i++)
            if (!done[i] && (u < 0 || d[i] < d[u]))
                u = i;
        if (u < 0 || !isfinite(d[u]))
            return -1;
        done[u] = 1;
        if (u == 1)
            break;
        for (i = 0; i < b->n; i++) {
            double nd = d[u] + dist(b->at[u], b->at[i]);
            if (!done[i] && nd < d[i] && gadpp_field_segment_free(f, b->at[u], b->at[i], GADPP_CELL_OBSTACLE)) {
                d[i] = nd;
                par[i] = u;
            }
        }
    }
    for (u = 1; par[u] >= 0; u = par[u])
        len += dist(b->exact[u], b->exact[par[u]]);
    return len;
}

/* Random grids: all three agree on reachability; when there is a path,
 * straight line <= visibility <= Theta* <= A*, and the visibility search
 * (pruned, bucketed, with and without an upper bound) matches the brute
 * force. */
static void test_random_grids(void **state)
{
    static brute b;
    gadpp_rng rng;
    int trial, found = 0, none = 0;
    (void)state;
    gadpp_rng_seed(&rng, 2024);
    for (trial = 0; trial < 60; trial++) {
        int w = 8 + (int)gadpp_rng_below(&rng, 25), h = 8 + (int)gadpp_rng_below(&rng, 25);
        double res = trial % 3 == 0 ? 0.1 : trial % 3 == 1 ? 1.0 : 0.25;
        double ox = trial % 2 ? -2.5 : 0;
        uint32_t density = 10 + gadpp_rng_below(&rng, 30);
        gadpp_field f = make_field(w, h, res, ox, 1.0);
        gadpp_baseline_path a, t, v, vb;
        gadpp_vec2 s, g;
        int x, y, sx, sy, gx, gy, ra, rt, rv;
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++)
                if (gadpp_rng_below(&rng, 100) < density)
                    gadpp_field_set(&f, x, y, GADPP_CELL_STATIC);
        sx = (int)gadpp_rng_below(&rng, (uint32_t)w);
        sy = (int)gadpp_rng_below(&rng, (uint32_t)h);
        gx = (int)gadpp_rng_below(&rng, (uint32_t)w);
        gy = (int)gadpp_rng_below(&rng, (uint32_t)h);
        f.cells[sy * w + sx] = 0;
        f.cells[gy * w + gx] = 0;
        s = gadpp_field_cell_center(&f, sx, sy);
        g = gadpp_field_cell_center(&f, gx, gy);
        ra = gadpp_baseline_astar(&f, GADPP_CELL_OBSTACLE, s, g, &a);
        rt = gadpp_baseline_theta(&f, GADPP_CELL_OBSTACLE, s, g, &t);
        rv = gadpp_baseline_visibility(&f, GADPP_CELL_OBSTACLE, s, g, 0, &v);
        assert_int_equal(ra, rt);
        assert_int_equal(ra, rv);
        if (ra == GADPP_ERR_NOPATH) {
            none++;
            assert_null(a.pts);
            assert_true(brute_optimum(&f, s, g, &b) < 0);
            continue;
        }
        assert_int_equal(ra, 0);
        found++;
        check_path(&f, &a, s, g);
        check_path(&f, &t, s, g);
        check_path(&f, &v, s, g);
        if (!(v.length <= t.length + 1e-6 * t.length))
            fail_msg("trial %d: visibility %.6f > Theta* %.6f", trial, v.length, t.length);
        assert_true(t.length <= a.length + 1e-6 * a.length);
        assert_true(fabs(v.length - brute_optimum(&f, s, g, &b)) < 1e-4 * res);
        /* Theta*'s length as the bound: the same optimum. */
        assert_int_equal(gadpp_baseline_visibility(&f, GADPP_CELL_OBSTACLE, s, g, t.length, &vb), 0);
        assert_true(fabs(vb.length - v.length) < 1e-4 * res);
        assert_true(vb.los_checks <= v.los_checks);
        gadpp_baseline_path_free(&vb);
        /* A bound below the optimum is noticed and dropped. */
        if (v.length > 2 * res) {
            assert_int_equal(gadpp_baseline_visibility(&f, GADPP_CELL_OBSTACLE, s, g,
                                                       0.5 * v.length, &vb), 0);
            assert_true(fabs(vb.length - v.length) < 1e-4 * res);
            gadpp_baseline_path_free(&vb);
        }
        gadpp_baseline_path_free(&a);
        gadpp_baseline_path_free(&t);
        gadpp_baseline_path_free(&v);
    }
    /* Both outcomes were exercised. */
    assert_true(found >= 20);
    assert_true(none >= 3);
}

/* A* reproduces the optimal lengths of MovingAI's scenario files (octile,
 * no corner cutting), on a sample of rows of each map in maps/movingai. */
static void test_astar_movingai(void **state)
{
    static const char *maps[] = {"arena", "den011d", "maze512-4-0", "random512-10-0"};
    static const int every[] = {4, 20, 150, 40};
    int m, checked = 0;
    (void)state;
    for (m = 0; m < 4; m++) {
        char path[512], spath[520], err[512];
        gadpp_map map;
        gadpp_field f;
        gadpp_movingai_scen sc;
        int i;
        snprintf(path, sizeof path, "%s/maps/movingai/%s.map", GADPP_SRC_ROOT, maps[m]);
        snprintf(spath, sizeof spath, "%s.scen", path);
        assert_int_equal(gadpp_map_load(path, &map, err, sizeof err), 0);
        assert_int_equal(gadpp_map_to_field(&map, 0, &f, err, sizeof err), 0);
        assert_int_equal(gadpp_movingai_scen_load(spath, &sc, err, sizeof err), 0);
        for (i = 0; i < sc.n; i += every[m]) {
            const gadpp_movingai_scen_entry *e = &sc.entries[i];
            gadpp_baseline_path a;
            gadpp_vec2 s = v2(e->start_x + 0.5, e->start_y + 0.5), g = v2(e->goal_x + 0.5, e->goal_y + 0.5);
            int rc = gadpp_baseline_astar(&f, GADPP_CELL_OBSTACLE, s, g, &a);
            if (rc != 0 || fabs(a.length - e->optimal) > 1e-5 * e->optimal)
                fail_msg("%s row %d: rc %d, A* %.6f, .scen optimum %.6f", maps[m], i + 2, rc,
                         a.length, e->optimal);
            gadpp_baseline_path_free(&a);
            checked++;
        }
        gadpp_movingai_scen_free(&sc);
        free(f.cells);
        gadpp_map_free(&map);
    }
    assert_true(checked > 150);
}

static void test_errors(void **state)
{
    gadpp_field f = make_field(10, 10, 1, 0, 0);
    gadpp_baseline_path p;
    gadpp_vec2 in = v2(1.5, 1.5), in2 = v2(8.5, 8.5);
    int k;
    int (*const fn[2])(const gadpp_field *, uint8_t, gadpp_vec2, gadpp_vec2,
                       gadpp_baseline_path *) = {gadpp_baseline_astar, gadpp_baseline_theta};
    (void)state;
    block(&f, 5, 5, 5, 5);
    /* The goal (8.5, 8.5) sealed in by a ring of cells around it. */
    block(&f, 7, 7, 9, 7);
    block(&f, 7, 7, 7, 9);
    for (k = 0; k < 3; k++) {
#define RUN(s, g, m, o) (k < 2 ? fn[k](&f, (m), (s), (g), (o)) \
                               : gadpp_baseline_visibility(&f, (m), (s), (g), 0, (o)))
        assert_int_equal(RUN(v2(-1, 1), in, GADPP_CELL_OBSTACLE, &p), GADPP_ERR_RANGE);
        assert_null(p.pts);
        assert_int_equal(RUN(in, v2(1, 10.5), GADPP_CELL_OBSTACLE, &p), GADPP_ERR_RANGE);
        assert_int_equal(RUN(v2(5.5, 5.5), in, GADPP_CELL_OBSTACLE, &p), GADPP_ERR_BLOCKED);
        assert_int_equal(RUN(in, v2(NAN, 2), GADPP_CELL_OBSTACLE, &p), GADPP_ERR_INVAL);
        assert_int_equal(RUN(in, v2(2, INFINITY), GADPP_CELL_OBSTACLE, &p), GADPP_ERR_INVAL);
        assert_int_equal(RUN(in, in2, 0, &p), GADPP_ERR_INVAL);
        assert_int_equal(RUN(in, in2, GADPP_CELL_OBSTACLE, NULL), GADPP_ERR_INVAL);
        assert_int_equal(RUN(in, in2, GADPP_CELL_OBSTACLE, &p), GADPP_ERR_NOPATH);
        assert_null(p.pts);
        assert_int_equal(p.n, 0);
        /* A mask that ignores the static cells opens the way. */
        assert_int_equal(RUN(in, in2, GADPP_CELL_DYNAMIC, &p), 0);
        gadpp_baseline_path_free(&p);
        /* Start and goal in one cell. */
        assert_int_equal(RUN(v2(1.2, 1.3), v2(1.8, 1.9), GADPP_CELL_OBSTACLE, &p), 0);
        check_path(&f, &p, v2(1.2, 1.3), v2(1.8, 1.9));
        gadpp_baseline_path_free(&p);
#undef RUN
    }
    assert_int_equal(gadpp_baseline_visibility(NULL, GADPP_CELL_OBSTACLE, in, in2, 0, &p), GADPP_ERR_INVAL);
    gadpp_baseline_path_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_field),
        cmocka_unit_test(test_wall_by_hand),
        cmocka_unit_test(test_random_grids),
        cmocka_unit_test(test_astar_movingai),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
