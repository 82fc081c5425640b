/*
 * test_planner.c - the GADPP planner: the GA's operators with the paper's
 * semantics, validation, both modes on fields built here (open field with
 * discs, U trap, spiral, rooms, maze on 200 x 200 cells at 0.1 m), replan
 * from a pose, determinism, budgets and every error path.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/gadpp.h>
#include <gadpp/astar.h>
#include "../../lib/src/planner_ga.h"   /* the GA's pieces, private to the core */

#define SIDE 200
#define RES 0.1f
#define PI 3.14159265358979323846

static uint8_t cells[SIDE * SIDE];

static gadpp_vec2 v2(float x, float y)
{
    gadpp_vec2 v;
    v.x = x;
    v.y = y;
    return v;
}

static gadpp_vec2 sub(gadpp_vec2 a, gadpp_vec2 b) { return v2(a.x - b.x, a.y - b.y); }

static void rect(gadpp_field *f, float x0, float y0, float x1, float y1)
{
    gadpp_vec2 p[4];
    p[0] = v2(x0, y0);
    p[1] = v2(x1, y0);
    p[2] = v2(x1, y1);
    p[3] = v2(x0, y1);
    assert_true(gadpp_field_fill_polygon(f, p, 4, GADPP_CELL_STATIC) >= 0);
}

enum { MAP_DISCS, MAP_UTRAP, MAP_SPIRAL, MAP_ROOMS, MAP_MAZE, MAP_OPEN };

/* 20 m x 20 m fields; walls 0.2 m thick. */
static void build(gadpp_field *f, int kind, gadpp_vec2 *s, gadpp_vec2 *g)
{
    const float t = 0.2f;
    assert_int_equal(gadpp_field_init(f, cells, sizeof cells, SIDE, SIDE, RES, v2(0, 0)), 0);
    *s = v2(1.5f, 1.5f);
    *g = v2(18.5f, 18.5f);
    if (kind == MAP_DISCS) {
        static const float c[5][2] = { { 6, 6 }, { 10, 11 }, { 14, 8 }, { 7, 15 }, { 15, 15 } };
        int i;
        for (i = 0; i < 5; i++)
            assert_true(gadpp_field_fill_circle(f, v2(c[i][0], c[i][1]), 1.5f, GADPP_CELL_STATIC) > 0);
    } else if (kind == MAP_UTRAP) {
        /* A cup open to the left; the goal lies behind its bottom. */
        rect(f, 12, 5, 12 + t, 15);
        rect(f, 5, 5, 12, 5 + t);
        rect(f, 5, 15 - t, 12, 15);
        *s = v2(10, 10);
        *g = v2(17, 10);
    } else if (kind == MAP_SPIRAL) {
        /* Square rings around the centre, each open at a different corner:
         * the way out winds round the centre four times. */
        float cx = 10, cy = 10, d = 1.6f;
        float x0 = cx - d / 2, x1 = cx + d / 2, y0 = cy - d / 2, y1 = cy + d / 2;
        int i;
        for (i = 0; i < 5; i++) {
            rect(f, x0, y1, x1 + d, y1 + t);
            rect(f, x1 + d, y0 - d, x1 + d + t, y1 + t);
            rect(f, x0 - d, y0 - d - t, x1 + d + t, y0 - d);
            rect(f, x0 - d - t, y0 - d - t, x0 - d, y1 + d);
            x0 -= d;
            y0 -= d;
            x1 += d;
            y1 += d;
            if (x0 < 1)
                break;
        }
        *s = v2(cx, cy);
        *g = v2(0.5f, 19.5f);
    } else if (kind == MAP_ROOMS) {
        int i, j;
        for (i = 1; i < 3; i++) {
            float p = 20.0f * (float)i / 3;
            for (j = 0; j < 3; j++) {
                float a = 20.0f * (float)j / 3, b = 20.0f * (float)(j + 1) / 3;
                float door = a + ((i + j) % 2 ? 1.0f : 4.5f);
                rect(f, p, a, p + t, door);
                rect(f, p, door + 1.0f, p + t, b);
                rect(f, a, p, door, p + t);
                rect(f, door + 1.0f, p, b, p + t);
            }
        }
    } else if (kind == MAP_MAZE) {
        /* 8 x 8 maze of 2.5 m cells carved by an iterative depth-first search. */
        enum { M = 8 };
        const float cs = 20.0f / M;
        int vis[M * M], stack[M * M], right[M * M], up[M * M], sp = 0, i;
        unsigned lcg = 12345;
        for (i = 0; i < M * M; i++) {
            vis[i] = 0;
            right[i] = up[i] = 1;
        }
        vis[0] = 1;
        stack[sp++] = 0;
        while (sp) {
            int c = stack[sp - 1], x = c % M, y = c / M, nb[4], nn = 0, n;
            if (x + 1 < M && !vis[c + 1])
                nb[nn++] = c + 1;
            if (x > 0 && !vis[c - 1])
                nb[nn++] = c - 1;
            if (y + 1 < M && !vis[c + M])
                nb[nn++] = c + M;
            if (y > 0 && !vis[c - M])
                nb[nn++] = c - M;
            if (!nn) {
                sp--;
                continue;
            }
            lcg = lcg * 1103515245u + 12345u;
            n = nb[(lcg >> 16) % (unsigned)nn];
            if (n == c + 1)
                right[c] = 0;
            else if (n == c - 1)
                right[n] = 0;
            else if (n == c + M)
                up[c] = 0;
            else
                up[n] = 0;
            vis[n] = 1;
            stack[sp++] = n;
        }
        for (i = 0; i < M * M; i++) {
            int x = i % M, y = i / M;
            if (right[i] && x + 1 < M)
                rect(f, (float)(x + 1) * cs - t / 2, (float)y * cs - t / 2,
                     (float)(x + 1) * cs + t / 2, (float)(y + 1) * cs + t / 2);
            if (up[i] && y + 1 < M)
                rect(f, (float)x * cs - t / 2, (float)(y + 1) * cs - t / 2,
                     (float)(x + 1) * cs + t / 2, (float)(y + 1) * cs + t / 2);
        }
        *s = v2(cs / 2, cs / 2);
        *g = v2(20 - cs / 2, 20 - cs / 2);
    }
}

static gadpp_plan_result result, result2;

static int plan(const gadpp_planner_config *cfg, const gadpp_field *f, gadpp_vec2 s, gadpp_vec2 g,
                gadpp_plan_result *out)
{
    size_t need = gadpp_planner_workspace_size(cfg, f->width, f->height);
    void *ws;
    int rc;
    assert_true(need > 0);
    ws = malloc(need);
    assert_non_null(ws);
    rc = gadpp_plan(cfg, f, s, g, ws, need, out);
    free(ws);
    return rc;
}

/* Every check a solved path must pass: valid, collision-free on the field
 * itself (a fine flattening, every chord a supercover query), clearance at
 * least the radius, G1 at every joint of a composite cubic. */
static void check_path(const gadpp_plan_result *r, const gadpp_field *f, float radius)
{
    gadpp_curve c = gadpp_plan_curve(r);
    static gadpp_vec2 pts[200000];
    int n, i;
    assert_int_equal(r->valid, 1);
    assert_true(gadpp_curve_pieces(&c) >= 1);
    n = gadpp_curve_flatten_to(&c, 0.002f, pts, 200000);
    assert_true(n >= 2);
    assert_int_equal(gadpp_field_polyline_free(f, pts, n, GADPP_CELL_OBSTACLE), 1);
    if (radius > 0)
        assert_true(gadpp_metric_min_clearance(&c, f, GADPP_CELL_OBSTACLE, 1.0f) >= radius * 0.999f);
    assert_true(fabsf(r->length - gadpp_metric_length(&c)) <= 1e-3f * r->length);
    if (r->degree == 3) {
        for (i = 3; i + 1 < r->n_ctrl; i += 3) {
            gadpp_vec2 a = r->ctrl[i - 1], j = r->ctrl[i], b = r->ctrl[i + 1];
            double in = atan2(j.y - a.y, j.x - a.x), out = atan2(b.y - j.y, b.x - j.x);
            double d = fabs(in - out);
            if (d > PI)
                d = 2 * PI - d;
            assert_true(d < 1e-3);
        }
    }
}

/* ---- configuration and errors ---- */

static void test_config(void **state)
{
    gadpp_planner_config c;
    (void)state;
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    assert_int_equal(gadpp_planner_check_config(&c), 0);
    assert_int_equal(c.population, 32);
    assert_int_equal(c.generations, 100);
    gadpp_planner_default_config(&c, GADPP_MODE_PAPER);
    assert_int_equal(gadpp_planner_check_config(&c), 0);
    c.population = 1;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_planner_workspace_size(&c, 10, 10), 0);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.robot_radius = NAN;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.generations = -1;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.crossover = 1.5f;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.mutation = INFINITY;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.max_control_points = GADPP_PLAN_MAX_CTRL;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.max_evaluations = -5;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.mode = (gadpp_mode)7;
    assert_int_equal(gadpp_planner_check_config(&c), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_planner_check_config(NULL), GADPP_ERR_INVAL);
    /* Zero means default: an all-zero config is the default mode's. */
    memset(&c, 0, sizeof c);
    assert_int_equal(gadpp_planner_check_config(&c), 0);
    assert_true(gadpp_planner_workspace_size(&c, 10, 10) > 0);
    assert_int_equal(gadpp_planner_workspace_size(&c, 0, 10), 0);
}

static void test_errors(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    size_t need;
    void *ws;
    (void)state;
    build(&f, MAP_UTRAP, &s, &g);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    need = gadpp_planner_workspace_size(&c, SIDE, SIDE);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(gadpp_plan(&c, &f, s, g, ws, need - 1, &result), GADPP_ERR_NOSPC);
    assert_int_equal(gadpp_plan(&c, &f, v2(12.1f, 10), g, ws, need, &result), GADPP_ERR_BLOCKED);
    assert_int_equal(gadpp_plan(&c, &f, s, v2(12.1f, 7), ws, need, &result), GADPP_ERR_BLOCKED);
    assert_int_equal(gadpp_plan(&c, &f, s, v2(25, 7), ws, need, &result), GADPP_ERR_RANGE);
    assert_int_equal(gadpp_plan(&c, &f, v2(NAN, 1), g, ws, need, &result), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_plan(&c, &f, s, g, NULL, need, &result), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_plan(&c, &f, s, g, ws, need, NULL), GADPP_ERR_INVAL);
    c.population = 1;
    assert_int_equal(gadpp_plan(&c, &f, s, g, ws, need, &result), GADPP_ERR_INVAL);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    /* Radius inflation blocks a start 0.2 m from the wall. */
    c.robot_radius = 0.3f;
    assert_int_equal(gadpp_plan(&c, &f, v2(11.8f, 10), g, ws, need, &result), GADPP_ERR_NOSPC);
    free(ws);
    need = gadpp_planner_workspace_size(&c, SIDE, SIDE);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(gadpp_plan(&c, &f, v2(11.8f, 10), g, ws, need, &result), GADPP_ERR_BLOCKED);
    /* Goal sealed off: no route, and the result says so. */
    rect(&f, 16, 9, 18, 9.2f);
    rect(&f, 16, 10.8f, 18, 11);
    rect(&f, 16, 9, 16.2f, 11);
    rect(&f, 17.8f, 9, 18, 11);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    assert_int_equal(gadpp_plan(&c, &f, s, g, ws, need, &result), GADPP_ERR_NOPATH);
    assert_int_equal(result.valid, 0);
    free(ws);
}

/* ---- the GA's operators ---- */

/* Reference: the paper's crossover on explicit bit strings. */
static void bits_of(const gadpp_chrom *c, uint8_t *bits, int n)
{
    int i;
    memset(bits, 0, (size_t)n);
    for (i = 0; i < c->n; i++)
        bits[c->genes[i]] = 1;
}

static void test_crossover_semantics(void **state)
{
    int32_t ga[8] = { 1, 4, 7, 9 }, gb[8] = { 0, 4, 5, 11, 14 }, g1[8], g2[8];
    gadpp_chrom a = { ga, 4, 8 }, b = { gb, 5, 8 }, c1 = { g1, 0, 8 }, c2 = { g2, 0, 8 };
    uint8_t ba[16], bb[16], b1[16], b2[16];
    int32_t j;
    (void)state;
    for (j = 0; j <= 16; j++) {
        int k;
        assert_int_equal(gadpp_chrom_crossover(&a, &b, j, &c1, &c2), 0);
        bits_of(&a, ba, 16);
        bits_of(&b, bb, 16);
        bits_of(&c1, b1, 16);
        bits_of(&c2, b2, 16);
        for (k = 0; k < 16; k++) {
            /* I = {s_1..s_j-1, s'_j..s'_n}, I' = {s'_1..s'_j-1, s_j..s_n} */
            assert_int_equal(b1[k], k < j ? ba[k] : bb[k]);
            assert_int_equal(b2[k], k < j ? bb[k] : ba[k]);
        }
        for (k = 1; k < c1.n; k++)
            assert_true(c1.genes[k - 1] < c1.genes[k]);
    }
    /* j = 7: a's {1,4} then b's {11,14}; b's {0,4,5} then a's {7,9}. */
    assert_int_equal(gadpp_chrom_crossover(&a, &b, 7, &c1, &c2), 0);
    assert_int_equal(c1.n, 4);
    assert_int_equal(c1.genes[0], 1);
    assert_int_equal(c1.genes[3], 14);
    assert_int_equal(c2.n, 5);
    assert_int_equal(c2.genes[3], 7);
    /* A child that would not fit its cap. */
    c1.cap = 3;
    assert_int_equal(gadpp_chrom_crossover(&a, &b, 2, &c1, &c2), GADPP_ERR_NOSPC);
}

static void test_mutation_semantics(void **state)
{
    int32_t g[4];
    gadpp_chrom c = { g, 0, 4 };
    (void)state;
    assert_int_equal(gadpp_chrom_flip(&c, 7), 1);
    assert_int_equal(gadpp_chrom_flip(&c, 2), 1);
    assert_int_equal(gadpp_chrom_flip(&c, 9), 1);
    assert_int_equal(c.n, 3);
    assert_int_equal(g[0], 2);
    assert_int_equal(g[1], 7);
    assert_int_equal(g[2], 9);
    assert_true(gadpp_chrom_has(&c, 7));
    assert_int_equal(gadpp_chrom_flip(&c, 7), 0); /* 1 -> 0 */
    assert_false(gadpp_chrom_has(&c, 7));
    assert_int_equal(c.n, 2);
    assert_int_equal(g[1], 9);
    assert_int_equal(gadpp_chrom_flip(&c, 0), 1);
    assert_int_equal(gadpp_chrom_flip(&c, 5), 1);
    assert_int_equal(gadpp_chrom_flip(&c, 6), GADPP_ERR_NOSPC);
    assert_int_equal(c.n, 4);
    assert_int_equal(gadpp_chrom_flip(&c, 5), 0); /* removal works when full */
    assert_int_equal(gadpp_chrom_flip(&c, -1), GADPP_ERR_INVAL);
}

static void test_roulette(void **state)
{
    const gadpp_real fit[5] = { 1.0f, 2.0f, 0.0f, 4.0f, 1.0f };
    long count[5] = { 0 };
    const long draws = 200000;
    gadpp_rng rng;
    long i;
    (void)state;
    gadpp_rng_seed(&rng, 3);
    for (i = 0; i < draws; i++) {
        int k = gadpp_roulette(fit, 5, &rng);
        assert_true(k >= 0 && k < 5);
        count[k]++;
    }
    for (i = 0; i < 5; i++) {
        double p = fit[i] / 8.0, sd = sqrt(draws * p * (1 - p));
        /* Equation 6, within 5 standard deviations. */
        assert_true(fabs((double)count[i] - draws * p) <= 5 * sd + 1);
    }
    assert_int_equal(count[2], 0);
    {
        /* All zero (and NaN or negative counted as zero): uniform. */
        const gadpp_real zero[4] = { 0.0f, NAN, -1.0f, 0.0f };
        long z[4] = { 0 };
        for (i = 0; i < 40000; i++)
            z[gadpp_roulette(zero, 4, &rng)]++;
        for (i = 0; i < 4; i++)
            assert_true(labs(z[i] - 10000) < 600);
    }
    assert_int_equal(gadpp_roulette(fit, 0, &rng), -1);
}

/* ---- validation ---- */

static void test_validation(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 line[2], pts[3];
    gadpp_curve cv;
    (void)state;
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 40, 40, RES, v2(0, 0)), 0);
    /* A one-cell wall at column 20 (x in [2.0, 2.1]). */
    {
        int y;
        for (y = 0; y < 40; y++)
            assert_int_equal(gadpp_field_set(&f, 20, y, GADPP_CELL_STATIC), 0);
    }
    gadpp_planner_default_config(&c, GADPP_MODE_PAPER);
    line[0] = v2(0.5f, 0.5f);
    line[1] = v2(3.5f, 3.4f);
    cv.ctrl = line;
    cv.n_ctrl = 2;
    cv.degree = 1;
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, line, 2), GADPP_INVALID_PATH);
    /* The same along one side of the wall is fine. */
    line[1] = v2(1.5f, 3.4f);
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, line, 2), GADPP_VALID);
    /* Control points 0.15 m apart, r = 2 cells = 0.2 m. */
    pts[0] = v2(0.5f, 0.5f);
    pts[1] = v2(0.65f, 0.5f);
    pts[2] = v2(1.5f, 3.4f);
    cv.ctrl = pts;
    cv.n_ctrl = 3;
    cv.degree = 2;
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, pts, 3), GADPP_INVALID_SPACING);
    c.min_spacing = 0.1f;
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, pts, 3), GADPP_VALID);
    /* A control point on the wall (gene -1). */
    pts[1] = v2(2.05f, 1.0f);
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, pts, 3), GADPP_INVALID_OBSTACLE);
    /* A sharp quadratic against a curvature limit. */
    pts[0] = v2(0.2f, 0.2f);
    pts[1] = v2(1.8f, 0.2f);
    pts[2] = v2(1.8f, 1.8f);
    /* Its sharpest point is t = 1/2: |B'| = 1.6 sqrt 2, |B' x B''| = 10.24, kappa ~ 0.88. */
    c.max_curvature = 0.8f;
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, pts, 3), GADPP_INVALID_CURVATURE);
    c.max_curvature = 0.9f;
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, pts, 3), GADPP_VALID);
    c.max_curvature = 0.0f;
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, pts, 3), GADPP_VALID);
    cv.degree = 5;
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, pts, 3), GADPP_ERR_INVAL);
}

/* The planner's test of a piece as it was before it called the field's
 * (gadpp_field_piece_free), kept verbatim as the oracle: flatten, test
 * each chord, the first point only as the start of the first chord; a lone
 * point or a chord of length zero tests the point. */
typedef struct old_seg_sink {
    const gadpp_field *f;
    uint8_t mask;
    gadpp_vec2 prev;
    int have_prev;
} old_seg_sink;

static int old_seg_check(void *ctx, gadpp_vec2 p)
{
    old_seg_sink *s = (old_seg_sink *)ctx;
    if (s->have_prev && !gadpp_field_segment_free(s->f, s->prev, p, s->mask))
        return 1;
    s->prev = p;
    s->have_prev = 1;
    return 0;
}

static int old_piece_free(const gadpp_field *f, uint8_t mask, const gadpp_vec2 *p, int n, gadpp_real tol)
{
    old_seg_sink s;
    int rc;
    s.f = f;
    s.mask = mask;
    s.have_prev = 0;
    s.prev = p[0];
    if (n == 1 || (n == 2 && p[0].x == p[1].x && p[0].y == p[1].y))
        return gadpp_field_segment_free(f, p[0], p[0], mask);
    rc = gadpp_bezier_flatten(p, n, tol, 1, old_seg_check, &s);
    if (rc < 0)
        return rc;
    return rc == 0;
}

static int old_verdict(const gadpp_field *f, const gadpp_curve *cv)
{
    int k, pieces = (cv->n_ctrl - 1) / cv->degree;
    for (k = 0; k < pieces; k++)
        if (old_piece_free(f, GADPP_CELL_OBSTACLE | GADPP_CELL_INFLATED, cv->ctrl + k * cv->degree,
                           cv->degree + 1, GADPP_REAL(0.05) * f->resolution) != 1)
            return GADPP_INVALID_PATH;
    return GADPP_VALID;
}

/* 'Valid path' gives the old verdict on every curve: composite cubics,
 * single curves of every degree (paper mode's), pieces of degree 1 with
 * zero-length chords, on a field with static, dynamic and inflated cells,
 * some curves starting on grid lines and corners, and one starting 1.8e-5
 * cells off a blocked square's corner (blocked for the point test alone,
 * free for the chord: the old planner said free). */
static void test_validation_path_unchanged(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_rng r;
    static gadpp_vec2 q[GADPP_BEZIER_MAX_POINTS * 3];
    gadpp_curve cv;
    int t, i, nvalid = 0, nblocked = 0;
    (void)state;
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 60, 50, RES, v2(-1.0f, 0.5f)), 0);
    gadpp_rng_seed(&r, 2024);
    for (i = 0; i < 60 * 50; i++) {
        uint32_t u = gadpp_rng_next(&r) % 100u;
        f.cells[i] = u < 3 ? GADPP_CELL_STATIC : u < 5 ? GADPP_CELL_DYNAMIC
                   : u < 7 ? GADPP_CELL_INFLATED : u < 8 ? GADPP_CELL_USER : 0;
    }
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    cv.ctrl = q;
    for (t = 0; t < 1500; t++) {
        int kind = t % 3, n, got, want;
        float x = -1.0f + 6.0f * gadpp_rng_uniform(&r), y = 0.5f + 5.0f * gadpp_rng_uniform(&r);
        float w = (t % 4 == 0) ? 2.0f : 0.4f;
        if (kind == 0) {
            cv.degree = 3;
            cv.n_ctrl = 3 * (1 + t % 4) + 1;
        } else if (kind == 1) {
            cv.degree = 1 + t % (GADPP_BEZIER_MAX_POINTS - 1);
            cv.n_ctrl = cv.degree + 1;
        } else {
            cv.degree = 1;
            cv.n_ctrl = 2 + t % 5;
        }
        n = cv.n_ctrl;
        for (i = 0; i < n; i++)
            q[i] = v2(x + w * (2.0f * gadpp_rng_uniform(&r) - 1.0f), y + w * (2.0f * gadpp_rng_uniform(&r) - 1.0f));
        if (kind == 2)   /* repeated points: chords of length zero */
            for (i = 1; i < n; i += 2)
                q[i] = q[i - 1];
        if (t % 5 == 0)  /* the start on a grid line or corner */
            q[0] = v2(-1.0f + RES * floorf((q[0].x + 1.0f) / RES), (t % 10) ? q[0].y
                      : 0.5f + RES * floorf((q[0].y - 0.5f) / RES));
        got = gadpp_plan_validate(&c, &f, &cv, NULL, 0);
        want = old_verdict(&f, &cv);
        assert_int_equal(got, want);
        nvalid += got == GADPP_VALID;
        nblocked += got == GADPP_INVALID_PATH;
    }
    assert_true(nvalid > 150 && nblocked > 150);
    /* Off a blocked corner, moving away: the cell (10, 10) of this field
     * spans x in [0.0, 0.1], y in [1.5, 1.6]. */
    gadpp_field_clear(&f, 0xff);
    assert_int_equal(gadpp_field_set(&f, 10, 10, GADPP_CELL_STATIC), 0);
    q[0] = v2(-1.8e-6f, 1.5f - 1.8e-6f);
    q[1] = v2(0.1f, 1.4f);
    cv.n_ctrl = 2;
    cv.degree = 1;
    assert_int_equal(gadpp_field_segment_free(&f, q[0], q[0], GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(old_verdict(&f, &cv), GADPP_VALID);
    assert_int_equal(gadpp_plan_validate(&c, &f, &cv, NULL, 0), GADPP_VALID);
    printf("    'valid path' as before on %d valid and %d blocked curves\n", nvalid, nblocked);
}

/* ---- both modes ---- */

static void test_default_solves(void **state)
{
    static const int kinds[] = { MAP_UTRAP, MAP_SPIRAL, MAP_ROOMS, MAP_MAZE };
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        float radius;
        for (radius = 0.0f; radius < 0.2f; radius += 0.15f) {
            int rc;
            build(&f, kinds[k], &s, &g);
            gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
            c.robot_radius = radius;
            c.seed = 11;
            rc = plan(&c, &f, s, g, &result);
            assert_int_equal(rc, 0);
            check_path(&result, &f, radius);
            assert_true(fabsf(result.ctrl[0].x - s.x) < 1e-6f && fabsf(result.ctrl[0].y - s.y) < 1e-6f);
            assert_true(fabsf(result.ctrl[result.n_ctrl - 1].x - g.x) < 1e-6f);
            printf("    default map %d radius %.2f: length %.3f m, %d generations, %ld evaluations\n",
                   kinds[k], (double)radius, (double)result.length, result.generations,
                   result.evaluations);
        }
    }
}

static void test_curvature_limit(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    (void)state;
    build(&f, MAP_ROOMS, &s, &g);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.robot_radius = 0.15f;
    c.max_curvature = 4.0f;
    assert_int_equal(plan(&c, &f, s, g, &result), 0);
    check_path(&result, &f, 0.15f);
    {
        gadpp_curve cv = gadpp_plan_curve(&result);
        assert_true(gadpp_metric_max_curvature(&cv) <= 4.0f * 1.05f);
    }
}

static void test_paper_mode(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    (void)state;
    build(&f, MAP_DISCS, &s, &g);
    gadpp_planner_default_config(&c, GADPP_MODE_PAPER);
    assert_int_equal(plan(&c, &f, s, g, &result), 0);
    check_path(&result, &f, 0.0f);
    assert_int_equal(result.degree, result.n_ctrl - 1);
    assert_true(result.n_ctrl >= 3 && result.n_ctrl <= c.max_control_points + 2);
    /* The control points between start and goal are cell centres in x order. */
    {
        int i;
        for (i = 2; i + 1 < result.n_ctrl; i++)
            assert_true(result.ctrl[i - 1].x <= result.ctrl[i].x);
    }
    /* A single x-ordered curve cannot leave a spiral or a U trap. */
    build(&f, MAP_SPIRAL, &s, &g);
    assert_int_equal(plan(&c, &f, s, g, &result), GADPP_ERR_NOPATH);
    assert_int_equal(result.valid, 0);
    build(&f, MAP_UTRAP, &s, &g);
    assert_int_equal(plan(&c, &f, s, g, &result), GADPP_ERR_NOPATH);
}

static void test_determinism(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    int mode;
    (void)state;
    for (mode = 0; mode < 2; mode++) {
        build(&f, mode ? MAP_DISCS : MAP_MAZE, &s, &g);
        gadpp_planner_default_config(&c, (gadpp_mode)mode);
        c.seed = 99;
        memset(&result, 0, sizeof result);
        memset(&result2, 0xa5, sizeof result2);
        assert_int_equal(plan(&c, &f, s, g, &result), 0);
        assert_int_equal(plan(&c, &f, s, g, &result2), 0);
        assert_int_equal(result.n_ctrl, result2.n_ctrl);
        assert_memory_equal(result.ctrl, result2.ctrl, sizeof(gadpp_vec2) * (size_t)result.n_ctrl);
        assert_memory_equal(&result.length, &result2.length, sizeof result.length);
        assert_int_equal(result.evaluations, result2.evaluations);
        /* Another seed is another run. */
        c.seed = 100;
        assert_int_equal(plan(&c, &f, s, g, &result2), 0);
        assert_true(result.evaluations != result2.evaluations || result.n_ctrl != result2.n_ctrl
                    || memcmp(result.ctrl, result2.ctrl, sizeof(gadpp_vec2) * (size_t)result.n_ctrl));
    }
}

static void test_replan_from_pose(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    gadpp_pose pose;
    size_t need;
    void *ws;
    float headings[3] = { 0.3f, 2.0f, -2.5f };
    int i;
    (void)state;
    build(&f, MAP_ROOMS, &s, &g);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.robot_radius = 0.15f;
    need = gadpp_planner_workspace_size(&c, SIDE, SIDE);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(gadpp_plan(&c, &f, s, g, ws, need, &result), 0);
    /* A new obstacle on the old path, then replans from a pose. */
    assert_true(gadpp_field_fill_circle(&f, v2(10, 10), 1.0f, GADPP_CELL_DYNAMIC) > 0);
    pose.p = v2(4.0f, 3.0f);
    for (i = 0; i < 3; i++) {
        gadpp_vec2 d;
        double err;
        pose.heading = headings[i];
        assert_int_equal(gadpp_replan(&c, &f, pose, g, &result, ws, need, &result2), 0);
        check_path(&result2, &f, 0.15f);
        assert_true(result2.ctrl[0].x == pose.p.x && result2.ctrl[0].y == pose.p.y);
        d = sub(result2.ctrl[1], result2.ctrl[0]);
        err = fabs(atan2(d.y, d.x) - headings[i]);
        assert_true(err < 1e-3);
    }
    /* Paper mode leaves along the heading too (a fixed second control point). */
    gadpp_planner_default_config(&c, GADPP_MODE_PAPER);
    gadpp_field_clear(&f, GADPP_CELL_DYNAMIC);
    build(&f, MAP_DISCS, &s, &g);
    free(ws);
    need = gadpp_planner_workspace_size(&c, SIDE, SIDE);
    ws = malloc(need);
    assert_non_null(ws);
    pose.p = s;
    pose.heading = 0.8f;
    assert_int_equal(gadpp_replan(&c, &f, pose, g, NULL, ws, need, &result2), 0);
    {
        gadpp_vec2 d = sub(result2.ctrl[1], result2.ctrl[0]);
        assert_true(fabs(atan2(d.y, d.x) - 0.8) < 1e-3);
    }
    free(ws);
}

static int stop_after(void *ctx)
{
    int *n = (int *)ctx;
    return ++*n > 2;
}

static void test_budgets(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    int polls = 0;
    (void)state;
    build(&f, MAP_DISCS, &s, &g);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.should_stop = stop_after;
    c.stop_ctx = &polls;
    assert_int_equal(plan(&c, &f, s, g, &result), 0);
    assert_int_equal(result.generations, 2);
    assert_int_equal(polls, 3);
    c.should_stop = NULL;
    c.max_evaluations = 50;
    assert_int_equal(plan(&c, &f, s, g, &result), 0);
    assert_true(result.evaluations <= 50);
    c.max_evaluations = 10; /* fewer than the population */
    assert_int_equal(plan(&c, &f, s, g, &result), 0);
    assert_true(result.evaluations <= 10);
    c.max_evaluations = 0;
    c.generations = 3;
    c.stall_generations = 1000;
    assert_int_equal(plan(&c, &f, s, g, &result), 0);
    assert_true(result.generations <= 3);
}

/* Start and goal in one spot, and start and goal in neighbouring cells. */
static void test_degenerate(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s, g;
    int mode;
    (void)state;
    build(&f, MAP_OPEN, &s, &g);
    for (mode = 0; mode < 2; mode++) {
        gadpp_planner_default_config(&c, (gadpp_mode)mode);
        assert_int_equal(plan(&c, &f, v2(5, 5), v2(5, 5), &result), 0);
        assert_true(result.length < 1e-3f);
        assert_int_equal(plan(&c, &f, v2(5, 5), v2(5.12f, 5), &result), 0);
        assert_true(fabsf(result.length - 0.12f) < 1e-3f);
    }
    /* A failed plan still reports its best attempt as a curve. */
    build(&f, MAP_SPIRAL, &s, &g);
    gadpp_planner_default_config(&c, GADPP_MODE_PAPER);
    assert_int_equal(plan(&c, &f, s, g, &result), GADPP_ERR_NOPATH);
    assert_true(result.n_ctrl >= 2);
    assert_true(result.ctrl[0].x == s.x && result.ctrl[result.n_ctrl - 1].y == g.y);
    assert_true(result.length > 0.0f);
}

/* A MovingAI maze, 512 x 512 cells with corridors 4 cells wide: a route with
 * over a hundred turns, planned with the default config. */
static uint8_t maze_cells[512 * 512];

static void test_movingai_maze(void **state)
{
    char path[512], line[1024];
    FILE *fp;
    gadpp_field f;
    gadpp_planner_config c;
    int w = 0, h = 0, y = 0, x, rc;
    gadpp_vec2 s, g;
    (void)state;
    snprintf(path, sizeof path, "%s/maps/movingai/maze512-4-0.map", GADPP_SRC_ROOT);
    fp = fopen(path, "r");
    assert_non_null(fp);
    while (fgets(line, sizeof line, fp)) {
        if (sscanf(line, "height %d", &h) == 1 || sscanf(line, "width %d", &w) == 1)
            continue;
        if (strncmp(line, "map", 3) == 0)
            break;
    }
    assert_int_equal(w, 512);
    assert_int_equal(h, 512);
    assert_int_equal(gadpp_field_init(&f, maze_cells, sizeof maze_cells, w, h, 1.0f, v2(0, 0)), 0);
    while (y < h && fgets(line, sizeof line, fp)) {
        for (x = 0; x < w; x++)
            if (line[x] != '.')
                gadpp_field_set(&f, x, y, GADPP_CELL_STATIC);
        y++;
    }
    fclose(fp);
    /* maze512-4-0.map.scen, bucket 178: (104,252) -> (314,382), octile
     * optimum 715.772 cells; any-angle paths are shorter. */
    s = v2(104.5f, 252.5f);
    g = v2(314.5f, 382.5f);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    rc = plan(&c, &f, s, g, &result);
    if (GADPP_PLAN_MAX_CTRL < 1024) {
        /* A 256-point result cannot hold this route's turns: honest failure. */
        assert_int_equal(rc, GADPP_ERR_NOPATH);
        return;
    }
    assert_int_equal(rc, 0);
    check_path(&result, &f, 0.0f);
    printf("    maze512-4-0: length %.1f (octile optimum 715.8), %d control points\n",
           (double)result.length, result.n_ctrl);
    assert_true(result.length < 715.8f);
}

/* Radius 0 on 1 m cells, round the end of a 4-cell-thick wall: the
 * any-angle optimum touches the wall's two corners. Control points at cell
 * centres cannot come closer than half a cell to them (3.6% longer here
 * before any smoothing);
 * the planner's snapped corner points can, and the path must still not
 * touch the wall. */
static void test_corner_hugging(void **state)
{
    gadpp_planner_config c;
    gadpp_field f;
    gadpp_vec2 s = v2(5.5f, 10.5f), g = v2(5.5f, 29.5f);
    double opt = 2 * sqrt(18.5 * 18.5 + 7.5 * 7.5) + 4;
    int x, y;
    (void)state;
    memset(cells, 0, sizeof cells);
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 40, 40, 1.0f, v2(0, 0)), 0);
    for (y = 18; y < 22; y++)
        for (x = 0; x < 24; x++)
            gadpp_field_set(&f, x, y, GADPP_CELL_STATIC);
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    assert_int_equal(plan(&c, &f, s, g, &result), 0);
    check_path(&result, &f, 0.0f);
    printf("    corner: length %.3f, optimum %.3f (ratio %.4f)\n", (double)result.length, opt,
           (double)result.length / opt);
    assert_true(result.length < 1.025 * opt);
}

/* The microcontroller case: 100 x 100 cells, P = 32. */
static void test_workspace_size(void **state)
{
    gadpp_planner_config c;
    size_t d0, d1, p0;
    (void)state;
    gadpp_planner_default_config(&c, GADPP_MODE_DEFAULT);
    c.population = 32;
    d0 = gadpp_planner_workspace_size(&c, 100, 100);
    c.robot_radius = 0.3f;
    d1 = gadpp_planner_workspace_size(&c, 100, 100);
    gadpp_planner_default_config(&c, GADPP_MODE_PAPER);
    p0 = gadpp_planner_workspace_size(&c, 100, 100);
    printf("    workspace 100x100 P=32: default %zu B (radius 0), %zu B (radius > 0), paper %zu B\n",
           d0, d1, p0);
    assert_true(d0 <= 56u * 1024u);
    assert_true(d1 <= 56u * 1024u);
    assert_true(p0 < d0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_crossover_semantics),
        cmocka_unit_test(test_mutation_semantics),
        cmocka_unit_test(test_roulette),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_validation_path_unchanged),
        cmocka_unit_test(test_default_solves),
        cmocka_unit_test(test_curvature_limit),
        cmocka_unit_test(test_paper_mode),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_replan_from_pose),
        cmocka_unit_test(test_budgets),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_movingai_maze),
        cmocka_unit_test(test_corner_hugging),
        cmocka_unit_test(test_workspace_size),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
