/*
 * test_bs_exact.c - the exact check with libccd: convex decomposition of
 * map polygons, capsules along a flattened curve against polygon corners,
 * discs, grid runs, swept moving obstacles, the field boundary, bad input,
 * and a random cross-check against plain 2D geometry.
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

#include <gadpp/bezier.h>

#include "../../basestation/exact_check.h"

static char err[256];

/* A map of the given extent with one polygon (owned by the caller). */
static void one_polygon_map(gadpp_map *m, gadpp_map_polygon *poly, gadpp_map_point *pts, int n,
                            double size)
{
    memset(m, 0, sizeof *m);
    m->width = m->height = size;
    poly->n = n;
    poly->pts = pts;
    m->n_polygons = 1;
    m->polygons = poly;
}

static double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    double ux = bx - ax, uy = by - ay, l2 = ux * ux + uy * uy, t = 0;
    if (l2 > 0) {
        t = ((px - ax) * ux + (py - ay) * uy) / l2;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
    }
    return hypot(px - ax - t * ux, py - ay - t * uy);
}

/* Distance from p to the filled axis-aligned square [lo, hi]^2. */
static double square_dist(double px, double py, double lo, double hi)
{
    double dx = px < lo ? lo - px : px > hi ? px - hi : 0;
    double dy = py < lo ? lo - py : py > hi ? py - hi : 0;
    return hypot(dx, dy);
}

static void test_curve_grazing_corner(void **state)
{
    gadpp_map m;
    gadpp_map_polygon poly;
    gadpp_map_point sq[4] = { { 4, 4 }, { 6, 4 }, { 6, 6 }, { 4, 6 } };
    bs_exact_map em;
    const double R = 0.5;
    (void)state;
    one_polygon_map(&m, &poly, sq, 4, 12);
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), 0);
    assert_int_equal(em.n_parts, 2);                       /* two triangles */

    /* A quadratic Bezier bowed towards the square's corner (6,6): its
     * closest approach is a/sqrt(2). Flattened within 1% of R, checked
     * with capsules of R + tol; the answer must match a dense sampling of
     * the true curve. */
    for (double a = 0.3; a <= 1.2; a += 0.05) {
        gadpp_vec2 ctrl[3] = { { 2, 10 }, { (float)(6 + a), (float)(6 + a) }, { 10, 2 } };
        gadpp_curve c = { ctrl, 3, 2 };
        gadpp_vec2 pts[512];
        double x[512], y[512], truth = 1e9, tol = 0.01 * R;
        int n = gadpp_curve_flatten_to(&c, (gadpp_real)tol, pts, 512), hit;
        bs_exact_hit h;
        assert_true(n >= 2);
        for (int i = 0; i < n; i++) {
            x[i] = pts[i].x;
            y[i] = pts[i].y;
        }
        for (int i = 0; i <= 20000; i++) {
            gadpp_vec2 p = gadpp_curve_eval(&c, (gadpp_real)(i / 20000.0));
            truth = fmin(truth, square_dist(p.x, p.y, 4, 6));
        }
        hit = bs_exact_check_polyline(&em, NULL, 0, x, y, n, 0, R + tol, &h);
        if (truth < R - 1e-3) {
            assert_int_equal(hit, 1);
            assert_int_equal(h.what, BS_EXACT_STATIC);
        } else if (truth > R + 2 * tol + 1e-3) {
            assert_int_equal(hit, 0);
        }
    }
    bs_exact_map_free(&em);
    bs_exact_map_free(&em);                                /* safe twice */
    bs_exact_map_free(NULL);
}

static void test_concave_and_winding(void **state)
{
    /* An L (clockwise on purpose): the notch at [2,4]x[2,4] is free. */
    gadpp_map_point L[6] = { { 0, 0 }, { 0, 4 }, { 2, 4 }, { 2, 2 }, { 4, 2 }, { 4, 0 } };
    gadpp_map m;
    gadpp_map_polygon poly;
    bs_exact_map em;
    double x[1], y[1];
    (void)state;
    one_polygon_map(&m, &poly, L, 6, 10);
    m.origin_x = m.origin_y = -1;
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), 0);
    assert_int_equal(em.n_parts, 4);
    x[0] = 3.2; y[0] = 3.2;                                /* in the notch, 1.2 from the L */
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 1, 0, 1.0, NULL), 0);
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 1, 0, 1.3, NULL), 1);
    x[0] = 1; y[0] = 3;                                    /* inside the L's arm */
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 1, 0, 0.01, NULL), 1);
    x[0] = 3; y[0] = 1;
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 1, 0, 0.01, NULL), 1);
    bs_exact_map_free(&em);
}

/* 1 when a disc of radius r at (x, y) touches the static map. */
static int disc_hits(bs_exact_map *em, double x, double y, double r)
{
    return bs_exact_check_polyline(em, NULL, 0, &x, &y, 1, 0, r, NULL);
}

/* Collinear vertices (host/include/gadpp_host/polygon.h): kept, and cut
 * into no flat part: the L of test_concave_and_winding, counter-clockwise,
 * with a vertex in the middle of two sides. A polygon touching itself is
 * refused by name. */
static void test_collinear_vertices(void **state)
{
    gadpp_map_point L[8] = { { 0, 0 }, { 4, 0 }, { 4, 1 }, { 4, 2 }, { 2, 2 }, { 2, 4 }, { 0, 4 }, { 0, 2 } };
    gadpp_map_point kiss[8] = { { 0, 0 }, { 2, 0 }, { 2, 2 }, { 4, 2 }, { 4, 4 }, { 2, 4 }, { 2, 2 }, { 0, 2 } };
    gadpp_map m;
    gadpp_map_polygon poly;
    bs_exact_map em;
    (void)state;
    one_polygon_map(&m, &poly, L, 8, 10);
    m.origin_x = m.origin_y = -1;
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), 0);
    assert_int_equal(disc_hits(&em, 3.2, 3.2, 1.0), 0);   /* in the notch, 1.2 from the L */
    assert_int_equal(disc_hits(&em, 3.2, 3.2, 1.3), 1);
    assert_int_equal(disc_hits(&em, 0.1, 2, 0.01), 1);    /* by a collinear vertex */
    assert_int_equal(disc_hits(&em, 3.9, 1, 0.01), 1);    /* by the other */
    assert_int_equal(disc_hits(&em, 4.2, 1, 0.1), 0);     /* just outside that side */
    bs_exact_map_free(&em);
    one_polygon_map(&m, &poly, kiss, 8, 10);
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "not simple: two non-adjacent edges touch"));
    assert_null(em.parts);
}

static void test_bad_polygon_rejected(void **state)
{
    gadpp_map_point bow[4] = { { 0, 0 }, { 2, 2 }, { 2, 0 }, { 0, 2 } };   /* a bow tie */
    gadpp_map_point two[2] = { { 0, 0 }, { 1, 1 } };
    gadpp_map m;
    gadpp_map_polygon poly;
    bs_exact_map em;
    (void)state;
    one_polygon_map(&m, &poly, bow, 4, 10);
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "not simple"));
    assert_null(em.parts);
    one_polygon_map(&m, &poly, two, 2, 10);
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), -1);
    m.width = 0;
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "extent"));
}

static void test_circles_grid_and_outside(void **state)
{
    gadpp_map m;
    gadpp_map_circle c = { { 5, 5 }, 1 };
    uint8_t grid[4 * 4] = { 0, 0, 0, 0,
                            0, 1, 1, 0,
                            0, 0, 0, 0,
                            0, 0, 0, 1 };
    bs_exact_map em;
    double x[2], y[2];
    bs_exact_hit h;
    (void)state;
    memset(&m, 0, sizeof m);
    m.width = m.height = 10;
    m.n_circles = 1;
    m.circles = &c;
    m.grid = grid;
    m.grid_w = m.grid_h = 4;
    assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), 0);
    assert_int_equal(em.n_parts, 3);                       /* disc + 2 runs */
    x[0] = 2; y[0] = 7.5; x[1] = 8; y[1] = 7.5;            /* 1.5 m above the disc */
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 0, 1.4, NULL), 0);
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 0, 1.6, &h), 1);
    assert_int_equal(h.what, BS_EXACT_STATIC);
    /* Between grid rows 1 and 3 (y in [2,3]) the run [1,3]x[1,2] is 0.5 away. */
    x[0] = 0.5; y[0] = 2.5; x[1] = 3.9; y[1] = 2.5;
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 0, 0.4, NULL), 0);
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 0, 0.6, NULL), 1);
    /* The field's edge is a wall too. */
    x[0] = 9.7; y[0] = 9; x[1] = 9.7; y[1] = 1;
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 0, 0.5, &h), 1);
    assert_int_equal(h.what, BS_EXACT_OUTSIDE);
    /* Segments before `first` are behind the robot and not checked. */
    x[0] = 5; y[0] = 5; x[1] = 5; y[1] = 9;
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 1, 0.5, NULL), 0);
    assert_int_equal(bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 0, 0.5, NULL), 1);
    bs_exact_map_free(&em);
}

static void test_swept_obstacles(void **state)
{
    bs_obstacle o;
    bs_exact_dyn d;
    bs_exact_hit h;
    double x[2] = { 0, 20 }, y[2] = { 10, 10 };            /* a straight path along y = 10 */
    (void)state;
    /* A disc below the path: clear as it is, hit once swept up to it. */
    memset(&o, 0, sizeof o);
    o.shape.kind = BS_SHAPE_DISC;
    o.shape.x = 10;
    o.shape.y = 4;
    o.shape.radius = 1;
    bs_exact_still(&o, &d);
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, NULL), 0);
    d.dy = 4.6;                                            /* top at 9.6: within 0.5 */
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, &h), 1);
    assert_int_equal(h.what, BS_EXACT_DYNAMIC);
    assert_int_equal(h.index, 0);
    d.dy = 4.4;
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, NULL), 0);
    d.shape.y = 20;                                        /* swept across from above */
    d.dx = 0;
    d.dy = -20;
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, NULL), 1);

    /* A square sliding sideways into the path: its corner reaches it only
     * through the sweep's hull. */
    memset(&o, 0, sizeof o);
    o.shape.kind = BS_SHAPE_POLYGON;
    o.shape.n = 4;
    o.shape.x = 10;
    o.shape.y = 7;
    o.shape.radius = sqrt(2.0);
    {
        static const double sx[4] = { -1, 1, 1, -1 }, sy[4] = { -1, -1, 1, 1 };
        for (int i = 0; i < 4; i++) {
            o.shape.px[i] = sx[i];
            o.shape.py[i] = sy[i];
        }
    }
    bs_exact_still(&o, &d);
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, NULL), 0);
    d.dy = 1.6;                                            /* top edge to 9.6: within 0.5 */
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, NULL), 1);
    d.dy = 1.4;                                            /* 9.4: 0.6 away */
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, NULL), 0);
    d.pad = 0.2;                                           /* a merge pad closes the gap */
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 2, 0, 0.5, NULL), 1);
}

static void test_timed_windows(void **state)
{
    double x[41], y[41];
    bs_obstacle o;
    bs_exact_dyn d;
    bs_exact_timing tm;
    bs_exact_hit h;
    (void)state;
    for (int i = 0; i <= 40; i++) {
        x[i] = i;
        y[i] = 10;                                         /* along y = 10, robot at x = 0 */
    }
    memset(&tm, 0, sizeof tm);
    tm.speed = 2;
    tm.horizon_s = 20;
    memset(&o, 0, sizeof o);
    o.shape.kind = BS_SHAPE_DISC;
    o.shape.radius = 1;
    /* On the path at x = 20 now, moving off it: still refused (where an
     * obstacle is now is never crossed). */
    o.shape.x = 20;
    o.shape.y = 10;
    o.vy = 2;
    bs_exact_still(&o, &d);
    assert_int_equal(bs_exact_check_polyline(NULL, &d, 1, x, y, 41, 0, 0.5, NULL), 1);
    assert_int_equal(bs_exact_check_timed(NULL, &o, 1, x, y, 41, 0, 0.5, &tm, NULL), 1);
    /* Following the robot from behind at 1 m/s: the robot passes segment k
     * (x in [k, k+1]) by (k + 1) / 2 * 2 + 1 s, by which time the disc's
     * front, 3 m behind the start, is at x = k - 1: 0.5 m short of the
     * capsule. From 2.8 m behind it reaches the first segment in time. */
    o.shape.x = -4.0;
    o.shape.y = 10;
    o.vx = 1;
    o.vy = 0;
    assert_int_equal(bs_exact_check_timed(NULL, &o, 1, x, y, 41, 0, 0.5, &tm, NULL), 0);
    o.shape.x = -3.2;
    assert_int_equal(bs_exact_check_timed(NULL, &o, 1, x, y, 41, 0, 0.5, &tm, &h), 1);
    assert_int_equal(h.segment, 0);
    o.vx = 0;
    /* Coming up from y = 0 at 1 m/s it reaches the path while the robot
     * may be there (it has passed x = 20 within 22 s). */
    o.shape.x = 20;
    o.shape.y = 0;
    o.vy = 1;
    assert_int_equal(bs_exact_check_timed(NULL, &o, 1, x, y, 41, 0, 0.5, &tm, &h), 1);
    assert_int_equal(h.what, BS_EXACT_DYNAMIC);
    assert_true(h.segment >= 17 && h.segment <= 21);
    /* Beyond its horizon (a 5 m cap at 1 m/s: 5 s) nobody knows where it
     * is: the whole horizon is swept, which stops at y = 5 + 1. */
    tm.max_sweep_m = 5;
    assert_int_equal(bs_exact_check_timed(NULL, &o, 1, x, y, 41, 0, 0.5, &tm, NULL), 0);
    o.shape.y = 4;
    assert_int_equal(bs_exact_check_timed(NULL, &o, 1, x, y, 41, 0, 0.5, &tm, NULL), 1);
    /* A speed is required. */
    tm.speed = 0;
    assert_int_equal(bs_exact_check_timed(NULL, &o, 1, x, y, 41, 0, 0.5, &tm, NULL), -1);
}

static void test_bad_input(void **state)
{
    double x[2] = { 0, 1 }, y[2] = { 0, NAN };
    (void)state;
    assert_int_equal(bs_exact_check_polyline(NULL, NULL, 0, x, y, 2, 0, 0.5, NULL), -1);
    y[1] = 0;
    assert_int_equal(bs_exact_check_polyline(NULL, NULL, 0, x, y, 0, 0, 0.5, NULL), -1);
    assert_int_equal(bs_exact_check_polyline(NULL, NULL, 0, x, y, 2, 0, -1, NULL), -1);
    assert_int_equal(bs_exact_check_polyline(NULL, NULL, 0, x, y, 2, 0, NAN, NULL), -1);
    assert_int_equal(bs_exact_check_polyline(NULL, NULL, -1, x, y, 2, 0, 0.5, NULL), -1);
    assert_int_equal(bs_exact_check_polyline(NULL, NULL, 0, x, y, 2, 5, 0.5, NULL), 0);
}

/* Exact 2D distance between a segment and a filled triangle. */
static int seg_cross(double ax, double ay, double bx, double by, double cx, double cy, double dx,
                     double dy)
{
    double d1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    double d2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax);
    double d3 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx);
    double d4 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

static double seg_tri_dist(const double *s, const double *tx, const double *ty)
{
    double best = 1e18;
    double c1 = (tx[1] - tx[0]) * (s[1] - ty[0]) - (ty[1] - ty[0]) * (s[0] - tx[0]);
    double c2 = (tx[2] - tx[1]) * (s[1] - ty[1]) - (ty[2] - ty[1]) * (s[0] - tx[1]);
    double c3 = (tx[0] - tx[2]) * (s[1] - ty[2]) - (ty[0] - ty[2]) * (s[0] - tx[2]);
    if ((c1 >= 0 && c2 >= 0 && c3 >= 0) || (c1 <= 0 && c2 <= 0 && c3 <= 0))
        return 0;
    for (int e = 0; e < 3; e++) {
        int f = (e + 1) % 3;
        if (seg_cross(s[0], s[1], s[2], s[3], tx[e], ty[e], tx[f], ty[f]))
            return 0;
        best = fmin(best, seg_dist(s[0], s[1], tx[e], ty[e], tx[f], ty[f]));
        best = fmin(best, seg_dist(s[2], s[3], tx[e], ty[e], tx[f], ty[f]));
        best = fmin(best, seg_dist(tx[e], ty[e], s[0], s[1], s[2], s[3]));
    }
    return best;
}

static void test_random_against_2d(void **state)
{
    unsigned seed = 12345;
    int checked = 0, hits = 0;
    (void)state;
    for (int k = 0; k < 3000; k++) {
        gadpp_map_point tri[3];
        gadpp_map m;
        gadpp_map_polygon poly;
        bs_exact_map em;
        double tx[3], ty[3], s[4], r, d;
        for (int i = 0; i < 3; i++) {
            tx[i] = 2 + 6.0 * rand_r(&seed) / RAND_MAX;
            ty[i] = 2 + 6.0 * rand_r(&seed) / RAND_MAX;
            tri[i].x = tx[i];
            tri[i].y = ty[i];
        }
        if (fabs((tx[1] - tx[0]) * (ty[2] - ty[0]) - (ty[1] - ty[0]) * (tx[2] - tx[0])) < 0.1)
            continue;
        for (int i = 0; i < 4; i++)
            s[i] = 1 + 8.0 * rand_r(&seed) / RAND_MAX;
        r = 0.8 * rand_r(&seed) / RAND_MAX;
        d = seg_tri_dist(s, tx, ty);
        if (fabs(d - r) < 1e-6)
            continue;
        one_polygon_map(&m, &poly, tri, 3, 10);
        assert_int_equal(bs_exact_map_build(&em, &m, err, sizeof err), 0);
        {
            double x[2] = { s[0], s[2] }, y[2] = { s[1], s[3] };
            int hit = bs_exact_check_polyline(&em, NULL, 0, x, y, 2, 0, r, NULL);
            if (hit != (d < r))
                fail_msg("case %d: libccd %d, exact distance %.9f vs radius %.9f", k, hit, d, r);
            hits += hit;
        }
        checked++;
        bs_exact_map_free(&em);
    }
    assert_true(checked > 2500);
    assert_true(hits > 200 && hits < checked - 200);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_curve_grazing_corner),
        cmocka_unit_test(test_concave_and_winding),
        cmocka_unit_test(test_collinear_vertices),
        cmocka_unit_test(test_bad_polygon_rejected),
        cmocka_unit_test(test_circles_grid_and_outside),
        cmocka_unit_test(test_swept_obstacles),
        cmocka_unit_test(test_timed_windows),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_random_against_2d),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
