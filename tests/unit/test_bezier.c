/* test_bezier.c - Bezier pieces and composite curves (paper section 3.1). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gadpp/bezier.h>
#include <gadpp/error.h>
#include <gadpp/rng.h>

#define MAXP GADPP_BEZIER_MAX_POINTS
/* Rounding unit of the build's real type, as a double for the checks. */
#define EPS ((double)GADPP_REAL_EPS)
#define PI_D 3.14159265358979323846

typedef struct { long double x, y; } lvec;

static gadpp_vec2 v2(double x, double y)
{
    gadpp_vec2 v;
    v.x = (gadpp_real)x;
    v.y = (gadpp_real)y;
    return v;
}

static void random_points(gadpp_rng *r, gadpp_vec2 *p, int n, double scale)
{
    int i;
    for (i = 0; i < n; i++)
        p[i] = v2(scale * (double)gadpp_rng_uniform(r), scale * (double)gadpp_rng_uniform(r));
}

/* Reference: de Casteljau in long double on the same (rounded) points. */
static lvec ref_eval(const gadpp_vec2 *p, int n, long double t)
{
    lvec w[MAXP];
    int i, k;
    for (i = 0; i < n; i++) {
        w[i].x = p[i].x;
        w[i].y = p[i].y;
    }
    for (k = n - 1; k > 0; k--)
        for (i = 0; i < k; i++) {
            w[i].x = (1 - t) * w[i].x + t * w[i + 1].x;
            w[i].y = (1 - t) * w[i].y + t * w[i + 1].y;
        }
    return w[0];
}

/* Reference derivative: de Casteljau on the long double hodograph. */
static lvec ref_deriv(const gadpp_vec2 *p, int n, long double t)
{
    lvec w[MAXP];
    int i, k;
    for (i = 0; i + 1 < n; i++) {
        w[i].x = (long double)(n - 1) * ((long double)p[i + 1].x - p[i].x);
        w[i].y = (long double)(n - 1) * ((long double)p[i + 1].y - p[i].y);
    }
    for (k = n - 2; k > 0; k--)
        for (i = 0; i < k; i++) {
            w[i].x = (1 - t) * w[i].x + t * w[i + 1].x;
            w[i].y = (1 - t) * w[i].y + t * w[i + 1].y;
        }
    return w[0];
}

/* Arc length reference: composite 5-point Gauss in long double. */
static double ref_length(const gadpp_vec2 *p, int n, int intervals)
{
    static const long double x[5] = { -0.9061798459386640L, -0.5384693101056831L, 0.0L,
                                      0.5384693101056831L, 0.9061798459386640L };
    static const long double w[5] = { 0.2369268850561891L, 0.4786286704993665L, 0.5688888888888889L,
                                      0.4786286704993665L, 0.2369268850561891L };
    long double sum = 0;
    int j, i;
    for (j = 0; j < intervals; j++) {
        long double a = (long double)j / intervals, b = (long double)(j + 1) / intervals;
        for (i = 0; i < 5; i++) {
            lvec d = ref_deriv(p, n, (a + b) / 2 + (b - a) / 2 * x[i]);
            sum += w[i] * (b - a) / 2 * sqrtl(d.x * d.x + d.y * d.y);
        }
    }
    return (double)sum;
}

static double dist_ld(gadpp_vec2 a, lvec b)
{
    return (double)sqrtl(((long double)a.x - b.x) * ((long double)a.x - b.x) +
                         ((long double)a.y - b.y) * ((long double)a.y - b.y));
}

static double seg_dist(double px, double py, gadpp_vec2 a, gadpp_vec2 b)
{
    double vx = (double)b.x - a.x, vy = (double)b.y - a.y;
    double wx = px - a.x, wy = py - a.y;
    double l2 = vx * vx + vy * vy, t = l2 > 0 ? (wx * vx + wy * vy) / l2 : 0;
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    return hypot(wx - t * vx, wy - t * vy);
}

/* ---- evaluation ---- */

static const int sizes[] = { 1, 2, 3, 4, 5, 7, 12, 21, 41, 61, MAXP };
#define N_SIZES ((int)(sizeof sizes / sizeof sizes[0]))

static void test_interpolates_end_points(void **state)
{
    gadpp_rng r;
    gadpp_vec2 p[MAXP];
    int s, rep;
    (void)state;
    gadpp_rng_seed(&r, 1);
    for (s = 0; s < N_SIZES; s++)
        for (rep = 0; rep < 20; rep++) {
            int n = sizes[s];
            gadpp_vec2 a, b, c, d;
            random_points(&r, p, n, 100.0);
            a = gadpp_bezier_eval(p, n, GADPP_REAL(0.0));
            b = gadpp_bezier_eval(p, n, GADPP_REAL(1.0));
            c = gadpp_bezier_eval_bernstein(p, n, GADPP_REAL(0.0));
            d = gadpp_bezier_eval_bernstein(p, n, GADPP_REAL(1.0));
            /* Exactly: every weight but one is an exact zero at t = 0, 1. */
            assert_true(a.x == p[0].x && a.y == p[0].y);
            assert_true(b.x == p[n - 1].x && b.y == p[n - 1].y);
            assert_true(c.x == p[0].x && c.y == p[0].y);
            assert_true(d.x == p[n - 1].x && d.y == p[n - 1].y);
        }
}

static void test_single_point_and_line(void **state)
{
    gadpp_vec2 p[2] = { { GADPP_REAL(3.0), GADPP_REAL(-4.0) }, { GADPP_REAL(7.0), GADPP_REAL(-1.0) } };
    gadpp_vec2 q, d;
    (void)state;
    q = gadpp_bezier_eval(p, 1, GADPP_REAL(0.7));
    assert_true(q.x == p[0].x && q.y == p[0].y);
    d = gadpp_bezier_derivative(p, 1, GADPP_REAL(0.3), 1);
    assert_true(d.x == 0 && d.y == 0);
    assert_true(gadpp_bezier_length(p, 1, 0) == 0);
    assert_true(gadpp_bezier_curvature(p, 1, GADPP_REAL(0.5)) == 0);
    /* A line is its own chord; its derivative is the constant difference. */
    q = gadpp_bezier_eval(p, 2, GADPP_REAL(0.25));
    assert_true(fabs((double)q.x - 4.0) < 1e-6 && fabs((double)q.y + 3.25) < 1e-6);
    d = gadpp_bezier_derivative(p, 2, GADPP_REAL(0.9), 1);
    assert_true(fabs((double)d.x - 4.0) < 1e-6 && fabs((double)d.y - 3.0) < 1e-6);
    d = gadpp_bezier_derivative(p, 2, GADPP_REAL(0.9), 2);
    assert_true(d.x == 0 && d.y == 0);
    assert_true(fabs((double)gadpp_bezier_length(p, 2, 0) - 5.0) < 1e-6);
    assert_true(gadpp_bezier_curvature(p, 2, GADPP_REAL(0.5)) == 0);
}

/* Both forms against the long double reference, and against each other,
 * at the degrees the paper's many-control-point curves reach. */
static void check_forms(int n, double *worst_dc, double *worst_bern, double *worst_pair)
{
    gadpp_rng r;
    gadpp_vec2 p[MAXP];
    int rep, i;
    gadpp_rng_seed(&r, (uint32_t)n);
    *worst_dc = *worst_bern = *worst_pair = 0;
    for (rep = 0; rep < 50; rep++) {
        random_points(&r, p, n, 100.0);
        for (i = 0; i <= 200; i++) {
            gadpp_real t = (gadpp_real)i / GADPP_REAL(200.0);
            lvec ref = ref_eval(p, n, (long double)t);
            gadpp_vec2 a = gadpp_bezier_eval(p, n, t), b = gadpp_bezier_eval_bernstein(p, n, t);
            double e1 = dist_ld(a, ref), e2 = dist_ld(b, ref);
            double e3 = hypot((double)a.x - b.x, (double)a.y - b.y);
            if (e1 > *worst_dc) *worst_dc = e1;
            if (e2 > *worst_bern) *worst_bern = e2;
            if (e3 > *worst_pair) *worst_pair = e3;
        }
    }
}

static void test_forms_agree_high_degree(void **state)
{
    static const int deg[] = { 3, 10, 40, 60, MAXP - 1 };
    int k;
    (void)state;
    for (k = 0; k < 5; k++) {
        double dc, bern, pair;
        /* Points in [0,100]^2: tolerance 100 * 64 eps (~7.6e-4 m in float)
         * is a few times what degree 63 shows, and fails at once if the
         * weights lose precision (an integer C(60,30) would not even fit). */
        double tol = 100.0 * 64.0 * EPS;
        check_forms(deg[k] + 1, &dc, &bern, &pair);
        print_message("degree %2d: max |error| de Casteljau %.3g, Bernstein %.3g, between %.3g (tol %.3g)\n",
                      deg[k], dc, bern, pair, tol);
        assert_true(dc < tol);
        assert_true(bern < tol);
        assert_true(pair < tol);
    }
}

/* Andrew's monotone chain, for the convex hull property. */
static int hull(const gadpp_vec2 *p, int n, double (*h)[2])
{
    double pts[MAXP][2], tmp[2];
    int i, j, k = 0;
    for (i = 0; i < n; i++) {
        pts[i][0] = p[i].x;
        pts[i][1] = p[i].y;
    }
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && (pts[j][0] < pts[j - 1][0] ||
                              (pts[j][0] == pts[j - 1][0] && pts[j][1] < pts[j - 1][1])); j--) {
            memcpy(tmp, pts[j], sizeof tmp);
            memcpy(pts[j], pts[j - 1], sizeof tmp);
            memcpy(pts[j - 1], tmp, sizeof tmp);
        }
#define CROSS(o, a, b) (((a)[0] - (o)[0]) * ((b)[1] - (o)[1]) - ((a)[1] - (o)[1]) * ((b)[0] - (o)[0]))
    for (i = 0; i < n; i++) {
        while (k >= 2 && CROSS(h[k - 2], h[k - 1], pts[i]) <= 0) k--;
        memcpy(h[k++], pts[i], sizeof tmp);
    }
    for (i = n - 2, j = k + 1; i >= 0; i--) {
        while (k >= j && CROSS(h[k - 2], h[k - 1], pts[i]) <= 0) k--;
        memcpy(h[k++], pts[i], sizeof tmp);
    }
    return k - 1; /* counter-clockwise, last point repeats the first */
}

static void test_convex_hull(void **state)
{
    gadpp_rng r;
    gadpp_vec2 p[MAXP];
    double h[2 * MAXP + 2][2];
    int rep, i, e, checked = 0;
    (void)state;
    gadpp_rng_seed(&r, 7);
    for (rep = 0; rep < 300; rep++) {
        int n = 3 + (int)gadpp_rng_below(&r, 20), m;
        random_points(&r, p, n, 50.0);
        m = hull(p, n, h);
        for (i = 0; i <= 100; i++) {
            gadpp_real t = (gadpp_real)gadpp_rng_uniform(&r);
            gadpp_vec2 q = gadpp_bezier_eval(p, n, t);
            gadpp_vec2 b = gadpp_bezier_eval_bernstein(p, n, t);
            for (e = 0; e < m; e++) {
                double ex = h[e + 1][0] - h[e][0], ey = h[e + 1][1] - h[e][1];
                double len = hypot(ex, ey);
                /* Signed distance to the left of each CCW edge. */
                double sq = (ex * ((double)q.y - h[e][1]) - ey * ((double)q.x - h[e][0])) / len;
                double sb = (ex * ((double)b.y - h[e][1]) - ey * ((double)b.x - h[e][0])) / len;
                assert_true(sq >= -50.0 * 16 * EPS);
                assert_true(sb >= -50.0 * 16 * EPS);
            }
            checked++;
        }
    }
    assert_int_equal(checked, 300 * 101);
}

/* Out-of-range t is clamped, not extrapolated, and NaN counts as 0. */
static void test_parameter_clamped(void **state)
{
    gadpp_vec2 p[3] = { { 0, 0 }, { GADPP_REAL(1.0), GADPP_REAL(2.0) }, { GADPP_REAL(2.0), 0 } };
    gadpp_vec2 a = gadpp_bezier_eval(p, 3, GADPP_REAL(-3.0)), b = gadpp_bezier_eval(p, 3, GADPP_REAL(5.0));
    gadpp_vec2 c = gadpp_bezier_eval_bernstein(p, 3, (gadpp_real)NAN);
    (void)state;
    assert_true(a.x == 0 && a.y == 0);
    assert_true(b.x == 2 && b.y == 0);
    assert_true(c.x == 0 && c.y == 0);
}

/* ---- derivatives and curvature ---- */

static void test_derivatives(void **state)
{
    gadpp_rng r;
    gadpp_vec2 p[MAXP];
    gadpp_vec2 c[4] = { { 0, 0 }, { GADPP_REAL(1.0), GADPP_REAL(3.0) },
                        { GADPP_REAL(4.0), GADPP_REAL(3.0) }, { GADPP_REAL(6.0), GADPP_REAL(-1.0) } };
    gadpp_vec2 d;
    int s, i;
    (void)state;
    /* The cubic's end tangents and second derivatives by hand. */
    d = gadpp_bezier_derivative(c, 4, 0, 1);
    assert_true(fabs((double)d.x - 3.0) < 1e-5 && fabs((double)d.y - 9.0) < 1e-5);
    d = gadpp_bezier_derivative(c, 4, GADPP_REAL(1.0), 1);
    assert_true(fabs((double)d.x - 6.0) < 1e-5 && fabs((double)d.y + 12.0) < 1e-5);
    d = gadpp_bezier_derivative(c, 4, 0, 2);
    assert_true(fabs((double)d.x - 12.0) < 1e-5 && fabs((double)d.y + 18.0) < 1e-5);
    d = gadpp_bezier_derivative(c, 4, GADPP_REAL(1.0), 2);
    assert_true(fabs((double)d.x + 6.0) < 1e-5 && fabs((double)d.y + 24.0) < 1e-5);
    d = gadpp_bezier_derivative(c, 4, GADPP_REAL(0.3), 0);
    assert_true(d.x == gadpp_bezier_eval(c, 4, GADPP_REAL(0.3)).x);
    d = gadpp_bezier_derivative(c, 4, GADPP_REAL(0.3), 3);
    assert_true(d.x == 0 && d.y == 0);
    d = gadpp_bezier_derivative(c, 4, GADPP_REAL(0.3), -1);
    assert_true(d.x == 0 && d.y == 0);

    /* First derivative against the reference hodograph at many sizes. */
    gadpp_rng_seed(&r, 3);
    for (s = 1; s < N_SIZES; s++) {
        int n = sizes[s];
        random_points(&r, p, n, 10.0);
        for (i = 0; i <= 20; i++) {
            gadpp_real t = (gadpp_real)i / GADPP_REAL(20.0);
            lvec ref = ref_deriv(p, n, (long double)t);
            double scale = 10.0 * (n - 1);
            d = gadpp_bezier_derivative(p, n, t, 1);
            assert_true(dist_ld(d, ref) < scale * 256 * EPS);
        }
    }
}

/* The standard cubic for a quarter circle of radius R, counter-clockwise. */
static void quarter_circle(gadpp_vec2 *p, double R)
{
    const double k = 0.5522847498307936 * R;
    p[0] = v2(R, 0);
    p[1] = v2(R, k);
    p[2] = v2(k, R);
    p[3] = v2(0, R);
}

static void test_curvature(void **state)
{
    gadpp_vec2 p[4], rev[4], line[4], dot[4];
    int i;
    (void)state;
    quarter_circle(p, 5.0);
    for (i = 0; i < 4; i++)
        rev[i] = p[3 - i];
    for (i = 0; i <= 20; i++) {
        gadpp_real t = (gadpp_real)i / GADPP_REAL(20.0);
        double k = (double)gadpp_bezier_curvature(p, 4, t);
        double kr = (double)gadpp_bezier_curvature(rev, 4, t);
        /* Turning left: positive; the approximation's curvature stays
         * within 2.5% of 1/R (it is 0.9786/R at the ends, 1.0079/R at its
         * peak); the reversed curve turns right by the same amount. */
        assert_true(fabs(k * 5.0 - 1.0) < 0.025);
        assert_true(fabs(kr * 5.0 + 1.0) < 0.025);
        assert_true(fabs(kr + (double)gadpp_bezier_curvature(p, 4, GADPP_REAL(1.0) - t)) < 1e-4);
    }
    /* At t = 0 in closed form: (2/3) cross(p1-p0, p2-p0) / |p1-p0|^3
     * = (2/3) (R-k) / k^2 with k = 0.5523 R. */
    {
        double kk = 0.5522847498307936 * 5.0;
        double k0 = 2.0 / 3.0 * (5.0 - kk) / (kk * kk);
        assert_true(fabs((double)gadpp_bezier_curvature(p, 4, 0) - k0) < 1e-5);
    }
    /* A straight cubic with uneven points has no curvature. */
    line[0] = v2(0, 0); line[1] = v2(1, 1); line[2] = v2(5, 5); line[3] = v2(6, 6);
    for (i = 0; i <= 10; i++)
        assert_true(fabs((double)gadpp_bezier_curvature(line, 4, (gadpp_real)i / GADPP_REAL(10.0))) < 1e-4);
    /* All points equal: x' vanishes, curvature is defined as 0. */
    for (i = 0; i < 4; i++)
        dot[i] = v2(2, 3);
    assert_true(gadpp_bezier_curvature(dot, 4, GADPP_REAL(0.5)) == 0);
}

/* ---- subdivision ---- */

static void test_subdivision_reproduces(void **state)
{
    static const double ts[] = { 0.5, 0.3, 0.9, 0.0, 1.0 };
    gadpp_rng r;
    gadpp_vec2 p[MAXP], l[MAXP], rt[MAXP];
    int s, k, i;
    (void)state;
    gadpp_rng_seed(&r, 11);
    for (s = 0; s < N_SIZES; s++)
        for (k = 0; k < 5; k++) {
            int n = sizes[s];
            gadpp_real t = (gadpp_real)ts[k];
            random_points(&r, p, n, 100.0);
            gadpp_bezier_subdivide(p, n, t, l, rt);
            assert_true(l[0].x == p[0].x && l[0].y == p[0].y);
            assert_true(rt[n - 1].x == p[n - 1].x && rt[n - 1].y == p[n - 1].y);
            assert_true(l[n - 1].x == rt[0].x && l[n - 1].y == rt[0].y);
            for (i = 0; i <= 40; i++) {
                gadpp_real u = (gadpp_real)i / GADPP_REAL(40.0);
                lvec a = ref_eval(p, n, (long double)t * u);
                lvec b = ref_eval(p, n, (long double)t + (1 - (long double)t) * u);
                double tol = 100.0 * 64 * EPS;
                assert_true(dist_ld(gadpp_bezier_eval(l, n, u), a) < tol);
                assert_true(dist_ld(gadpp_bezier_eval(rt, n, u), b) < tol);
            }
        }
}

/* The paper's procedure for four points at t = 1/2, by hand. */
static void test_subdivision_paper_midpoints(void **state)
{
    gadpp_vec2 p[4] = { { 0, 0 }, { 0, GADPP_REAL(8.0) }, { GADPP_REAL(8.0), GADPP_REAL(8.0) },
                        { GADPP_REAL(8.0), 0 } };
    gadpp_vec2 l[4], r[4];
    /* P^1 = (0,4) (4,8) (8,4); P^2 = (2,6) (6,6); P^3 = (4,6). */
    const double el[4][2] = { { 0, 0 }, { 0, 4 }, { 2, 6 }, { 4, 6 } };
    const double er[4][2] = { { 4, 6 }, { 6, 6 }, { 8, 4 }, { 8, 0 } };
    int i;
    (void)state;
    gadpp_bezier_subdivide(p, 4, GADPP_REAL(0.5), l, r);
    for (i = 0; i < 4; i++) {
        assert_true((double)l[i].x == el[i][0] && (double)l[i].y == el[i][1]);
        assert_true((double)r[i].x == er[i][0] && (double)r[i].y == er[i][1]);
    }
}

/* ---- flattening ---- */

typedef struct collect {
    gadpp_vec2 pts[1 << 17];
    int n;
    int stop_at;   /* return 42 when this many points were seen (0: never) */
} collect;

static int collect_put(void *ctx, gadpp_vec2 p)
{
    collect *c = (collect *)ctx;
    if (c->n >= (int)(sizeof c->pts / sizeof c->pts[0]))
        return -99;
    c->pts[c->n++] = p;
    return c->stop_at && c->n >= c->stop_at ? 42 : 0;
}

static collect g_col;

/* The documented bound, checked: every densely sampled curve point lies
 * within tol of the polyline, which starts and ends exactly at the curve's
 * end points (its other vertices are subdivision end points, on the curve
 * by construction). */
static void test_flatten_within_tolerance(void **state)
{
    static const int deg[] = { 2, 3, 5, 10, 20, 40, MAXP - 1 };
    static const double tols[] = { 1.0, 0.1, 0.01 };
    gadpp_rng r;
    gadpp_vec2 p[MAXP];
    int d, k, rep, i, j;
    (void)state;
    gadpp_rng_seed(&r, 5);
    for (d = 0; d < 7; d++)
        for (k = 0; k < 3; k++)
            for (rep = 0; rep < 3; rep++) {
                int n = deg[d] + 1, seg = 0;
                double worst = 0, tol = tols[k];
                random_points(&r, p, n, 100.0);
                g_col.n = 0;
                g_col.stop_at = 0;
                assert_int_equal(gadpp_bezier_flatten(p, n, (gadpp_real)tol, 1, collect_put, &g_col), 0);
                assert_true(g_col.n >= 2);
                assert_true(g_col.pts[0].x == p[0].x && g_col.pts[0].y == p[0].y);
                assert_true(g_col.pts[g_col.n - 1].x == p[n - 1].x &&
                            g_col.pts[g_col.n - 1].y == p[n - 1].y);
                /* The polyline is monotone in t: walk both together, each
                 * sample is checked against the nearest few segments and,
                 * as a fallback, all of them. */
                for (i = 0; i <= 4000; i++) {
                    long double t = (long double)i / 4000;
                    lvec q = ref_eval(p, n, t);
                    double best = 1e30;
                    for (j = seg; j < g_col.n - 1 && j < seg + 8; j++) {
                        double dd = seg_dist((double)q.x, (double)q.y, g_col.pts[j], g_col.pts[j + 1]);
                        if (dd < best) { best = dd; seg = j; }
                    }
                    if (best > tol)
                        for (j = 0; j < g_col.n - 1; j++) {
                            double dd = seg_dist((double)q.x, (double)q.y, g_col.pts[j], g_col.pts[j + 1]);
                            if (dd < best) { best = dd; seg = j; }
                        }
                    if (best > worst) worst = best;
                }
                if (rep == 0 && k == 2)
                    print_message("degree %2d tol %.2g: %d points, worst sampled deviation %.3g\n",
                                  deg[d], tol, g_col.n, worst);
                /* Rounding of the subdivided polygons is the only slack. */
                assert_true(worst <= tol + 100.0 * 64 * EPS);
            }
}

static void test_flatten_edges(void **state)
{
    gadpp_vec2 p[MAXP + 1];
    int i;
    (void)state;
    for (i = 0; i <= MAXP; i++)
        p[i] = v2(i, (i * 7) % 5);
    /* One point: emitted once, or not at all when joining. */
    g_col.n = 0; g_col.stop_at = 0;
    assert_int_equal(gadpp_bezier_flatten(p, 1, GADPP_REAL(0.1), 1, collect_put, &g_col), 0);
    assert_int_equal(g_col.n, 1);
    g_col.n = 0;
    assert_int_equal(gadpp_bezier_flatten(p, 1, GADPP_REAL(0.1), 0, collect_put, &g_col), 0);
    assert_int_equal(g_col.n, 0);
    /* A line is one segment; without the first point, only the end. */
    g_col.n = 0;
    assert_int_equal(gadpp_bezier_flatten(p, 2, GADPP_REAL(0.1), 0, collect_put, &g_col), 0);
    assert_int_equal(g_col.n, 1);
    assert_true(g_col.pts[0].x == p[1].x);
    /* The sink's non-zero value stops the walk and is returned. */
    g_col.n = 0; g_col.stop_at = 3;
    assert_int_equal(gadpp_bezier_flatten(p, 10, GADPP_REAL(0.01), 1, collect_put, &g_col), 42);
    assert_int_equal(g_col.n, 3);
    g_col.stop_at = 0;
    /* Bad input. */
    assert_int_equal(gadpp_bezier_flatten(p, 0, GADPP_REAL(0.1), 1, collect_put, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_bezier_flatten(p, MAXP + 1, GADPP_REAL(0.1), 1, collect_put, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_bezier_flatten(p, 4, 0, 1, collect_put, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_bezier_flatten(p, 4, GADPP_REAL(-1.0), 1, collect_put, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_bezier_flatten(p, 4, (gadpp_real)NAN, 1, collect_put, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_bezier_flatten(p, 4, (gadpp_real)INFINITY, 1, collect_put, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_bezier_flatten(p, 4, GADPP_REAL(0.1), 1, NULL, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_bezier_flatten(NULL, 4, GADPP_REAL(0.1), 1, collect_put, &g_col), GADPP_ERR_INVAL);
    p[2].y = (gadpp_real)NAN;
    g_col.n = 0;
    assert_int_equal(gadpp_bezier_flatten(p, 4, GADPP_REAL(0.1), 1, collect_put, &g_col), GADPP_ERR_INVAL);
    assert_int_equal(g_col.n, 0);
    /* A tolerance below float noise still ends (depth cap) and still ends
     * at the last point. */
    p[2].y = 1;
    g_col.n = 0;
    assert_int_equal(gadpp_bezier_flatten(p, 8, GADPP_REAL(1e-30), 1, collect_put, &g_col), 0);
    assert_true(g_col.n <= (1 << GADPP_BEZIER_FLATTEN_DEPTH) + 1);
    assert_true(g_col.pts[g_col.n - 1].x == p[7].x);
}

/* The flattening as it was before its subdivision stack became a bounded
 * ring (one full polygon per level, 8.8 KB of stack on the Cortex-M4F),
 * kept here verbatim as the oracle: the ring, and the replay of halves
 * that fell out of it, must not change a single bit of the output. */
static void old_split_half(gadpp_vec2 *cur, gadpp_vec2 *right, int n)
{
    int k, i;
    memcpy(right, cur, (size_t)n * sizeof right[0]);
    for (k = 0; k < n; k++) {
        cur[k] = right[0];
        for (i = 0; i < n - 1 - k; i++) {
            right[i].x = GADPP_REAL(0.5) * (right[i].x + right[i + 1].x);
            right[i].y = GADPP_REAL(0.5) * (right[i].y + right[i + 1].y);
        }
    }
}

static int old_polygon_flat(const gadpp_vec2 *b, int n, gadpp_real tol2)
{
    gadpp_vec2 a = b[0], v;
    gadpp_real len2;
    int i;
    v.x = b[n - 1].x - b[0].x;
    v.y = b[n - 1].y - b[0].y;
    len2 = v.x * v.x + v.y * v.y;
    for (i = 1; i < n - 1; i++) {
        gadpp_vec2 w;
        gadpp_real proj, d2;
        w.x = b[i].x - a.x;
        w.y = b[i].y - a.y;
        proj = w.x * v.x + w.y * v.y;
        if (proj <= GADPP_REAL(0.0)) {
            d2 = w.x * w.x + w.y * w.y;
        } else if (proj >= len2) {
            gadpp_vec2 e;
            e.x = b[i].x - b[n - 1].x;
            e.y = b[i].y - b[n - 1].y;
            d2 = e.x * e.x + e.y * e.y;
        } else {
            gadpp_real c = w.x * v.y - w.y * v.x;
            if (c * c > tol2 * len2)
                return 0;
            continue;
        }
        if (d2 > tol2)
            return 0;
    }
    return 1;
}

static int old_flatten(const gadpp_vec2 *p, int n, gadpp_real tol, int emit_first,
                       gadpp_point_sink sink, void *ctx)
{
    static gadpp_vec2 stack[GADPP_BEZIER_FLATTEN_DEPTH][MAXP];
    gadpp_vec2 cur[MAXP];
    int sdepth[GADPP_BEZIER_FLATTEN_DEPTH];
    gadpp_real tol2;
    int top = 0, depth = 0, rc;
    if (emit_first && (rc = sink(ctx, p[0])) != 0)
        return rc;
    if (n == 1)
        return 0;
    tol2 = tol * tol;
    memcpy(cur, p, (size_t)n * sizeof cur[0]);
    for (;;) {
        if (depth >= GADPP_BEZIER_FLATTEN_DEPTH || old_polygon_flat(cur, n, tol2)) {
            if ((rc = sink(ctx, cur[n - 1])) != 0)
                return rc;
            if (top == 0)
                return 0;
            top--;
            memcpy(cur, stack[top], (size_t)n * sizeof cur[0]);
            depth = sdepth[top];
        } else {
            old_split_half(cur, stack[top], n);
            sdepth[top] = ++depth;
            top++;
        }
    }
}

static collect g_ref;

/* Every degree, tolerances from coarse to the depth cap, the sink stopping
 * the walk early, with and without the first point: the same return value
 * and the same points, bit for bit. With the default pool a piece of n
 * points keeps 192 / n - 1 pending halves, so from 12 points on, deep
 * walks rebuild halves that fell out of the ring; at 64 points (2 kept)
 * nearly every pop past depth 3 is such a rebuild. */
static void test_flatten_same_as_full_stack(void **state)
{
    static const double tols[] = { 10.0, 1.0, 0.1, 0.01, 1e-3 };
    gadpp_rng r;
    gadpp_vec2 p[MAXP];
    int n, k, rc_new, rc_old, cases = 0;
    long total = 0;
    (void)state;
    gadpp_rng_seed(&r, 11);
    for (n = 1; n <= MAXP; n++)
        for (k = 0; k < 5 + (n <= 12 || n % 16 == 0); k++) {
            /* The sixth tolerance (below float noise at this size) runs
             * the walk to the depth cap: 2^16 leaves, so only some n. */
            gadpp_real tol = k < 5 ? (gadpp_real)tols[k] : GADPP_REAL(1e-30);
            int first = (n + k) % 2, stop = (n % 7 == 0 && k == 3) ? 1 + n * 5 : 0;
            random_points(&r, p, n, 100.0);
            g_col.n = 0;
            g_col.stop_at = stop;
            g_ref.n = 0;
            g_ref.stop_at = stop;
            rc_new = gadpp_bezier_flatten(p, n, tol, first, collect_put, &g_col);
            rc_old = old_flatten(p, n, tol, first, collect_put, &g_ref);
            assert_int_equal(rc_new, rc_old);
            assert_int_equal(g_col.n, g_ref.n);
            assert_memory_equal(g_col.pts, g_ref.pts, (size_t)g_ref.n * sizeof g_ref.pts[0]);
            total += g_ref.n;
            cases++;
        }
    g_col.stop_at = 0;
    print_message("flatten vs the full-stack walk: %d pieces, %ld points, all identical\n",
                  cases, total);
}

/* ---- arc length ---- */

static void test_length_straight_uneven(void **state)
{
    /* Collinear, unevenly spaced but monotone: speed varies, length does not. */
    gadpp_vec2 p[5] = { { 0, 0 }, { GADPP_REAL(0.6), GADPP_REAL(0.8) }, { GADPP_REAL(4.2), GADPP_REAL(5.6) },
                        { GADPP_REAL(5.4), GADPP_REAL(7.2) }, { GADPP_REAL(6.0), GADPP_REAL(8.0) } };
    double len;
    (void)state;
    len = (double)gadpp_bezier_length(p, 5, 0);
    assert_true(fabs(len - 10.0) < 10.0 * 1e-4);
    len = (double)gadpp_bezier_length(p, 5, GADPP_REAL(1e-6));
    assert_true(fabs(len - 10.0) < 10.0 * 1e-5);
}

static void test_length_quarter_circle(void **state)
{
    gadpp_vec2 p[4];
    double len, ref, R = 10.0;
    (void)state;
    quarter_circle(p, R);
    len = (double)gadpp_bezier_length(p, 4, GADPP_REAL(1e-6));
    ref = ref_length(p, 4, 256);
    print_message("quarter circle R=10: length %.7f, reference %.7f, pi R / 2 = %.7f\n", len, ref, PI_D * R / 2);
    /* The standard cubic is 1.4e-4 longer than the true arc: its known
     * length is 1.5710167 R... */
    assert_true(fabs(ref - 1.5710167 * R) < 1e-6 * R);
    assert_true(fabs(len - 1.5710167 * R) < 1e-4 * len);
    assert_true(ref > PI_D * R / 2 && ref - PI_D * R / 2 < 2e-4 * ref);
    /* ...and the quadrature is far closer than that to the cubic. */
    assert_true(fabs(len - ref) < 1e-5 * ref + 16 * ref * EPS);
    /* Default tolerance 1e-4 relative. */
    assert_true(fabs((double)gadpp_bezier_length(p, 4, 0) - ref) < 1e-4 * ref);
}

static void test_length_parabola(void **state)
{
    /* x = t, y = t^2 scaled by 20: y = x^2 / 20 on x in [0, 20]. */
    gadpp_vec2 p[3] = { { 0, 0 }, { GADPP_REAL(10.0), 0 }, { GADPP_REAL(20.0), GADPP_REAL(20.0) } };
    double exact = 20.0 * (sqrt(5.0) / 2.0 + asinh(2.0) / 4.0);
    double len = (double)gadpp_bezier_length(p, 3, GADPP_REAL(1e-6));
    (void)state;
    print_message("parabola: length %.7f, closed form %.7f\n", len, exact);
    assert_true(fabs(len - exact) < 1e-5 * exact + 16 * exact * EPS);
}

static void test_length_high_degree(void **state)
{
    gadpp_rng r;
    gadpp_vec2 p[MAXP];
    static const int deg[] = { 10, 40, 60, MAXP - 1 };
    int k;
    (void)state;
    gadpp_rng_seed(&r, 21);
    for (k = 0; k < 4; k++) {
        int n = deg[k] + 1;
        double len, ref;
        random_points(&r, p, n, 100.0);
        len = (double)gadpp_bezier_length(p, n, GADPP_REAL(1e-5));
        ref = ref_length(p, n, 1024);
        assert_true(fabs(len - ref) < 1e-4 * ref);
    }
}

static void test_length_bad_input(void **state)
{
    gadpp_vec2 p[4] = { { 0, 0 }, { 1, 0 }, { 2, 0 }, { 3, 0 } };
    (void)state;
    assert_true(gadpp_bezier_length(p, 0, 0) < 0);
    assert_true(gadpp_bezier_length(p, MAXP + 1, 0) < 0);
    assert_true(gadpp_bezier_length(NULL, 4, 0) < 0);
    assert_true(gadpp_bezier_length(p, 4, GADPP_REAL(-1e-3)) < 0);
    assert_true(gadpp_bezier_length(p, 2, (gadpp_real)NAN) < 0);
    assert_true(gadpp_bezier_integrate(p, 4, 3, NULL, NULL, 0) < 0);
    p[1].x = (gadpp_real)INFINITY;
    assert_true(gadpp_bezier_length(p, 4, 0) < 0);
    /* All points equal: length 0, no quadrature trouble. */
    p[0] = p[1] = p[2] = p[3] = v2(1, 1);
    assert_true(gadpp_bezier_length(p, 4, 0) == 0);
}

/* ---- composite curves ---- */

static void test_curve_shapes(void **state)
{
    gadpp_vec2 p[MAXP + 2];
    gadpp_curve c;
    int i;
    (void)state;
    for (i = 0; i < MAXP + 2; i++)
        p[i] = v2(i, i % 3);
    c.ctrl = p;
    c.n_ctrl = 7; c.degree = 3;
    assert_int_equal(gadpp_curve_pieces(&c), 2);
    c.n_ctrl = 7; c.degree = 2;
    assert_int_equal(gadpp_curve_pieces(&c), 3);
    c.n_ctrl = 7; c.degree = 6;
    assert_int_equal(gadpp_curve_pieces(&c), 1);
    c.n_ctrl = 2; c.degree = 1;
    assert_int_equal(gadpp_curve_pieces(&c), 1);
    c.n_ctrl = MAXP; c.degree = MAXP - 1;
    assert_int_equal(gadpp_curve_pieces(&c), 1);
    /* Malformed. */
    c.n_ctrl = 7; c.degree = 0;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    c.n_ctrl = 1; c.degree = 0;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    c.n_ctrl = 8; c.degree = 3;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    c.n_ctrl = 1; c.degree = 1;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    c.n_ctrl = 0; c.degree = 3;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    c.n_ctrl = MAXP + 1; c.degree = MAXP;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    c.n_ctrl = 4; c.degree = -3;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_curve_pieces(NULL), GADPP_ERR_INVAL);
    c.ctrl = NULL; c.n_ctrl = 4; c.degree = 3;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    c.ctrl = p;
    p[5].x = (gadpp_real)NAN;
    c.n_ctrl = 7; c.degree = 3;
    assert_int_equal(gadpp_curve_pieces(&c), GADPP_ERR_INVAL);
    assert_true(gadpp_curve_length(&c, 0) < 0);
    assert_int_equal(gadpp_curve_flatten_to(&c, GADPP_REAL(0.1), p, 0), GADPP_ERR_INVAL);
    {
        gadpp_vec2 z = gadpp_curve_eval(&c, GADPP_REAL(0.5));
        assert_true(z.x == 0 && z.y == 0);
    }
}

static void test_curve_eval_flatten_length(void **state)
{
    /* Two quarter circles of radius 4 joined with a shared point: a half
     * circle from (4,0) over (0,4) to (-4,0). */
    gadpp_vec2 q[4], p[7], out[4096];
    gadpp_curve c;
    double len;
    int n, i;
    (void)state;
    quarter_circle(q, 4.0);
    for (i = 0; i < 4; i++)
        p[i] = q[i];
    for (i = 1; i < 4; i++)
        p[3 + i] = v2(-(double)q[3 - i].x, (double)q[3 - i].y);
    c.ctrl = p; c.n_ctrl = 7; c.degree = 3;
    assert_int_equal(gadpp_curve_pieces(&c), 2);
    /* Joint, ends, clamping. */
    assert_true(gadpp_curve_eval(&c, GADPP_REAL(1.0)).x == p[3].x);
    assert_true(gadpp_curve_eval(&c, GADPP_REAL(2.0)).x == p[6].x);
    assert_true(gadpp_curve_eval(&c, GADPP_REAL(9.0)).x == p[6].x);
    assert_true(gadpp_curve_eval(&c, GADPP_REAL(-1.0)).x == p[0].x);
    {
        gadpp_vec2 m = gadpp_curve_eval(&c, GADPP_REAL(1.5));
        gadpp_vec2 e = gadpp_bezier_eval(p + 3, 4, GADPP_REAL(0.5));
        assert_true(m.x == e.x && m.y == e.y);
    }
    len = (double)gadpp_curve_length(&c, GADPP_REAL(1e-6));
    assert_true(fabs(len - 2.0 * ref_length(q, 4, 256)) < 1e-5 * len);
    n = gadpp_curve_flatten_to(&c, GADPP_REAL(0.001), out, 4096);
    assert_true(n > 4);
    assert_true(out[0].x == p[0].x && out[n - 1].x == p[6].x);
    /* The joint appears once: no zero-length segment anywhere. */
    for (i = 1; i < n; i++)
        assert_true(out[i].x != out[i - 1].x || out[i].y != out[i - 1].y);
    /* Every vertex within 3e-4 R of the circle (approximation error). */
    for (i = 0; i < n; i++)
        assert_true(fabs(hypot((double)out[i].x, (double)out[i].y) - 4.0) < 4.0 * 3e-4 + 1e-5);
    /* Too small a buffer: NOSPC, partial output. */
    assert_int_equal(gadpp_curve_flatten_to(&c, GADPP_REAL(0.001), out, n - 1), GADPP_ERR_NOSPC);
    assert_int_equal(gadpp_curve_flatten_to(&c, GADPP_REAL(0.001), out, n), n);
    assert_int_equal(gadpp_curve_flatten_to(&c, GADPP_REAL(0.001), NULL, 5), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_curve_flatten_to(&c, GADPP_REAL(0.001), out, -1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_curve_flatten_to(&c, 0, out, n), GADPP_ERR_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_interpolates_end_points),
        cmocka_unit_test(test_single_point_and_line),
        cmocka_unit_test(test_forms_agree_high_degree),
        cmocka_unit_test(test_convex_hull),
        cmocka_unit_test(test_parameter_clamped),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_curvature),
        cmocka_unit_test(test_subdivision_reproduces),
        cmocka_unit_test(test_subdivision_paper_midpoints),
        cmocka_unit_test(test_flatten_within_tolerance),
        cmocka_unit_test(test_flatten_edges),
        cmocka_unit_test(test_flatten_same_as_full_stack),
        cmocka_unit_test(test_length_straight_uneven),
        cmocka_unit_test(test_length_quarter_circle),
        cmocka_unit_test(test_length_parabola),
        cmocka_unit_test(test_length_high_degree),
        cmocka_unit_test(test_length_bad_input),
        cmocka_unit_test(test_curve_shapes),
        cmocka_unit_test(test_curve_eval_flatten_length),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
