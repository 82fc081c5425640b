/* test_metrics.c - path measures (definitions in gadpp/metrics.h).
 *
 * Fields are bound by filling the struct directly: the metrics promise to
 * read only the documented fields, and this keeps the test independent of
 * field.c. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include <gadpp/metrics.h>
#include <gadpp/error.h>
#include <gadpp/rng.h>

#define PI_D 3.14159265358979323846

static gadpp_vec2 v2(double x, double y)
{
    gadpp_vec2 v;
    v.x = (gadpp_real)x;
    v.y = (gadpp_real)y;
    return v;
}

static gadpp_curve curve(const gadpp_vec2 *p, int n_ctrl, int degree)
{
    gadpp_curve c;
    c.ctrl = p;
    c.n_ctrl = n_ctrl;
    c.degree = degree;
    return c;
}

static uint8_t g_cells[64 * 64];

static gadpp_field field(int w, int h, double res, double ox, double oy)
{
    gadpp_field f;
    memset(g_cells, 0, sizeof g_cells);
    f.width = w;
    f.height = h;
    f.resolution = (gadpp_real)res;
    f.origin = v2(ox, oy);
    f.cells = g_cells;
    return f;
}

static void block(gadpp_field *f, int ix, int iy, uint8_t flags)
{
    f->cells[iy * f->width + ix] |= flags;
}

static void quarter_circle(gadpp_vec2 *p, double R)
{
    const double k = 0.5522847498307936 * R;
    p[0] = v2(R, 0);
    p[1] = v2(R, k);
    p[2] = v2(k, R);
    p[3] = v2(0, R);
}

/* ---- lengths ---- */

static void test_length(void **state)
{
    gadpp_vec2 line[4] = { { 0, 0 }, { GADPP_REAL(3.0), 0 }, { GADPP_REAL(5.0), 0 }, { GADPP_REAL(12.0), 0 } };
    gadpp_vec2 q[4];
    gadpp_curve c = curve(line, 4, 3);
    double len;
    (void)state;
    assert_true(fabs((double)gadpp_metric_length(&c) - 12.0) < 12.0 * 1e-5);
    quarter_circle(q, 2.0);
    c = curve(q, 4, 3);
    len = (double)gadpp_metric_length(&c);
    assert_true(fabs(len - 1.5710167 * 2.0) < 1e-5 * len);
    c = curve(line, 4, 0);
    assert_true(gadpp_metric_length(&c) < 0);
}

static void test_polyline_length(void **state)
{
    gadpp_vec2 p[4] = { { 0, 0 }, { GADPP_REAL(3.0), GADPP_REAL(4.0) }, { GADPP_REAL(3.0), 0 }, { 0, 0 } };
    (void)state;
    assert_true(fabs((double)gadpp_metric_polyline_length(p, 4) - 12.0) < 1e-5);
    assert_true(gadpp_metric_polyline_length(p, 1) == 0);
    assert_true(gadpp_metric_polyline_length(p, 0) == 0);
    assert_true(gadpp_metric_polyline_length(NULL, 0) == 0);
    assert_true(gadpp_metric_polyline_length(NULL, 3) < 0);
    assert_true(gadpp_metric_polyline_length(p, -1) < 0);
    p[2].y = (gadpp_real)NAN;
    assert_true(gadpp_metric_polyline_length(p, 4) < 0);
}

/* ---- grid length ---- */

static void test_grid_length_horizontal(void **state)
{
    int n;
    (void)state;
    for (n = 1; n <= 40; n += 13) {
        /* From the centre of cell 0 to the centre of cell n, with uneven
         * collinear control points so the piece is not a plain segment. */
        gadpp_vec2 p[4];
        gadpp_field f = field(64, 64, 0.5, -1.0, 2.0);
        gadpp_curve c = curve(p, 4, 3);
        double y = 2.0 + 0.5 * 3.5;
        p[0] = v2(-1.0 + 0.25, y);
        p[1] = v2(-1.0 + 0.25 + 0.1 * n * 0.5, y);
        p[2] = v2(-1.0 + 0.25 + 0.7 * n * 0.5, y);
        p[3] = v2(-1.0 + 0.25 + n * 0.5, y);
        assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - n) < 1e-6);
        /* Backwards and vertical give the same count. */
        {
            gadpp_vec2 r[4], v[4];
            int i;
            for (i = 0; i < 4; i++) {
                r[i] = p[3 - i];
                v[i] = v2(-1.0 + 0.5 * 7.5, 2.0 + (double)p[i].x + 1.0);
            }
            c = curve(r, 4, 3);
            assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - n) < 1e-6);
            c = curve(v, 4, 3);
            assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - n) < 1e-6);
        }
    }
}

static void test_grid_length_diagonal(void **state)
{
    int n;
    (void)state;
    for (n = 1; n <= 30; n += 7) {
        gadpp_vec2 p[2], q[2], r[2];
        gadpp_field f = field(64, 64, 1.0, 0.0, 0.0);
        gadpp_curve c = curve(p, 2, 1);
        /* Through cell corners exactly: n diagonal steps. */
        p[0] = v2(0.5, 0.5);
        p[1] = v2(0.5 + n, 0.5 + n);
        assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - 1.5 * n) < 1e-6);
        /* Slightly off the diagonal the curve clips the corner cells; the
         * 8-connected count is still 1.5 per step. */
        q[0] = v2(0.5, 0.4);
        q[1] = v2(0.5 + n, 0.6 + n);
        c = curve(q, 2, 1);
        assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - 1.5 * n) < 1e-6);
        /* Going down-left. */
        r[0] = v2(0.5 + n, 0.5 + n);
        r[1] = v2(0.5, 0.5);
        c = curve(r, 2, 1);
        assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - 1.5 * n) < 1e-6);
    }
}

static void test_grid_length_mixed(void **state)
{
    /* A knight's-move line (2 right, 1 up per unit) from (0.5,0.5) to
     * (8.5,4.5): 8 x-steps and 4 y-steps; each y-step clips a corner with
     * the x-step before it, so 4 diagonals and 4 straight steps: 10. */
    gadpp_vec2 p[2] = { { GADPP_REAL(0.5), GADPP_REAL(0.5) }, { GADPP_REAL(8.5), GADPP_REAL(4.3) } };
    gadpp_vec2 one[3] = { { GADPP_REAL(0.2), GADPP_REAL(0.2) }, { GADPP_REAL(0.8), GADPP_REAL(0.5) },
                          { GADPP_REAL(0.3), GADPP_REAL(0.9) } };
    gadpp_field f = field(16, 16, 1.0, 0.0, 0.0);
    gadpp_curve c = curve(p, 2, 1);
    (void)state;
    assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - 10.0) < 1e-6);
    /* A curve inside one cell moves 0 cells. */
    c = curve(one, 3, 2);
    assert_true(gadpp_metric_grid_length(&c, &f) == 0);
    /* Outside the grid is counted too (only origin and resolution matter). */
    p[0] = v2(-10.5, 0.5);
    p[1] = v2(-5.5, 0.5);
    c = curve(p, 2, 1);
    assert_true(fabs((double)gadpp_metric_grid_length(&c, &f) - 5.0) < 1e-6);
}

static void test_grid_length_bad_input(void **state)
{
    gadpp_vec2 p[2] = { { 0, 0 }, { GADPP_REAL(5.0), 0 } };
    gadpp_field f = field(16, 16, 1.0, 0.0, 0.0);
    gadpp_curve c = curve(p, 2, 1);
    (void)state;
    assert_true(gadpp_metric_grid_length(&c, NULL) < 0);
    f.resolution = 0;
    assert_true(gadpp_metric_grid_length(&c, &f) < 0);
    f.resolution = (gadpp_real)NAN;
    assert_true(gadpp_metric_grid_length(&c, &f) < 0);
    f.resolution = 1;
    f.origin.x = (gadpp_real)INFINITY;
    assert_true(gadpp_metric_grid_length(&c, &f) < 0);
    f.origin.x = 0;
    f.width = 0;
    assert_true(gadpp_metric_grid_length(&c, &f) < 0);
    f.width = 16;
    c.degree = 2;
    assert_true(gadpp_metric_grid_length(&c, &f) < 0);
    /* Far beyond any cell index an int can hold. */
    p[1] = v2(1e12, 0);
    c = curve(p, 2, 1);
    assert_true(gadpp_metric_grid_length(&c, &f) < 0);
}

/* ---- curvature measures ---- */

static void test_smoothness(void **state)
{
    gadpp_vec2 line[4] = { { 0, 0 }, { GADPP_REAL(1.0), GADPP_REAL(1.0) }, { GADPP_REAL(5.0), GADPP_REAL(5.0) },
                           { GADPP_REAL(6.0), GADPP_REAL(6.0) } };
    gadpp_vec2 q[4], q2[4], bad[4];
    gadpp_curve c = curve(line, 4, 3);
    double s1, s2;
    int i;
    (void)state;
    assert_true(fabs((double)gadpp_metric_smoothness(&c)) < 1e-6);
    c = curve(line, 2, 1);
    assert_true(gadpp_metric_smoothness(&c) == 0);
    /* Quarter circle: kappa ~ 1/R over length pi R / 2 gives pi / (2 R). */
    quarter_circle(q, 4.0);
    c = curve(q, 4, 3);
    s1 = (double)gadpp_metric_smoothness(&c);
    assert_true(fabs(s1 - PI_D / 8.0) < 0.02 * PI_D / 8.0);
    /* Integrated kappa^2 ds scales as 1/size. */
    quarter_circle(q2, 8.0);
    c = curve(q2, 4, 3);
    s2 = (double)gadpp_metric_smoothness(&c);
    assert_true(fabs(s1 - 2.0 * s2) < 1e-3 * s1);
    for (i = 0; i < 4; i++)
        bad[i] = q[i];
    bad[2].x = (gadpp_real)NAN;
    c = curve(bad, 4, 3);
    assert_true(gadpp_metric_smoothness(&c) < 0);
}

/* Reference integral of kappa^2 ds: composite 5-point Gauss in long double
 * on de Casteljau derivatives. */
static double ref_smoothness(const gadpp_vec2 *p, int n, int intervals)
{
    static const long double gx[5] = { -0.9061798459386640L, -0.5384693101056831L, 0.0L,
                                       0.5384693101056831L, 0.9061798459386640L };
    static const long double gw[5] = { 0.2369268850561891L, 0.4786286704993665L, 0.5688888888888889L,
                                       0.4786286704993665L, 0.2369268850561891L };
    long double sum = 0, w[64][2], m = n - 1;
    int j, g, i, k, c;
    for (j = 0; j < intervals; j++)
        for (g = 0; g < 5; g++) {
            long double t = ((long double)j + 0.5L + 0.5L * gx[g]) / intervals, d1[2], d2[2], sp, kap;
            for (i = 0; i < n; i++) {
                w[i][0] = p[i].x;
                w[i][1] = p[i].y;
            }
            for (k = n - 1; k >= 3; k--)
                for (i = 0; i < k; i++)
                    for (c = 0; c < 2; c++)
                        w[i][c] = (1 - t) * w[i][c] + t * w[i + 1][c];
            for (c = 0; c < 2; c++) {
                d2[c] = m * (m - 1) * (w[2][c] - 2 * w[1][c] + w[0][c]);
                d1[c] = m * (((1 - t) * w[1][c] + t * w[2][c]) - ((1 - t) * w[0][c] + t * w[1][c]));
            }
            sp = sqrtl(d1[0] * d1[0] + d1[1] * d1[1]);
            kap = (d1[0] * d2[1] - d1[1] * d2[0]) / (sp * sp * sp);
            sum += gw[g] * 0.5L / intervals * kap * kap * sp;
        }
    return (double)sum;
}

/* Random high-degree curves have tight turns (|kappa| up to 200/m here,
 * over a thousandth of t): the quadrature must resolve them, not run out of
 * budget and under-report (which a first version did, by half). */
static void test_smoothness_high_degree(void **state)
{
    gadpp_rng r;
    gadpp_vec2 p[41];
    static const int deg[] = { 5, 10, 20, 40 };
    int k, i;
    (void)state;
    gadpp_rng_seed(&r, 17);
    for (k = 0; k < 4; k++) {
        int n = deg[k] + 1;
        gadpp_curve c;
        double s, ref, kmax;
        /* Near a cusp (x' almost 0) the integral is as large as it is
         * ill-conditioned; draw until the tightest turn is under 200/m. */
        do {
            for (i = 0; i < n; i++)
                p[i] = v2(5.0 + 90.0 * (double)gadpp_rng_uniform(&r), 5.0 + 90.0 * (double)gadpp_rng_uniform(&r));
            c = curve(p, n, n - 1);
            kmax = (double)gadpp_metric_max_curvature(&c);
            /* ...and make the degree-40 one have a tight turn to resolve. */
        } while (kmax > 200 || (n == 41 && kmax < 20));
        s = (double)gadpp_metric_smoothness(&c);
        ref = ref_smoothness(p, n, 10000);
        print_message("degree %2d: smoothness %.6g, reference %.6g, max curvature %.4g\n", deg[k], s, ref,
                      (double)gadpp_metric_max_curvature(&c));
        assert_true(fabs(s - ref) < 1e-3 * ref);
    }
}

static void test_max_curvature(void **state)
{
    /* y = x^2 on [-1, 1]: kappa peaks at the vertex with 2. */
    gadpp_vec2 par[3] = { { GADPP_REAL(-1.0), GADPP_REAL(1.0) }, { 0, GADPP_REAL(-1.0) },
                          { GADPP_REAL(1.0), GADPP_REAL(1.0) } };
    /* Same parabola on x in [-1, 2.5]: the vertex is at t = 2/7, between
     * the uniform samples, so only the refinement finds the peak. */
    gadpp_vec2 off[3] = { { GADPP_REAL(-1.0), GADPP_REAL(1.0) }, { GADPP_REAL(0.75), GADPP_REAL(-2.5) },
                          { GADPP_REAL(2.5), GADPP_REAL(6.25) } };
    gadpp_vec2 q[7], line[3] = { { 0, 0 }, { 1, 1 }, { 3, 3 } };
    gadpp_curve c = curve(par, 3, 2);
    (void)state;
    assert_true(fabs((double)gadpp_metric_max_curvature(&c) - 2.0) < 1e-4);
    c = curve(off, 3, 2);
    assert_true(fabs((double)gadpp_metric_max_curvature(&c) - 2.0) < 1e-4);
    c = curve(line, 3, 2);
    assert_true(fabs((double)gadpp_metric_max_curvature(&c)) < 1e-5);
    c = curve(line, 3, 1);
    assert_true(gadpp_metric_max_curvature(&c) == 0);
    /* Two pieces, C1 at the joint (0,4): a quarter circle of radius 4,
     * then one of radius 2 about (0,2), turned by 90 degrees. */
    quarter_circle(q, 4.0);
    {
        gadpp_vec2 s[4];
        int i;
        quarter_circle(s, 2.0);
        for (i = 1; i < 4; i++)
            q[3 + i] = v2(-(double)s[i].y, (double)s[i].x + 2.0);
    }
    c = curve(q, 7, 3);
    assert_true(fabs((double)gadpp_metric_max_curvature(&c) - 1.0079 / 2.0) < 1e-3);
    c.n_ctrl = 6;
    assert_true(gadpp_metric_max_curvature(&c) < 0);
}

/* ---- clearance ---- */

static void test_clearance_known(void **state)
{
    gadpp_field f = field(40, 40, 0.5, 0.0, 0.0);
    gadpp_vec2 p[4];
    gadpp_curve c = curve(p, 4, 3);
    const double bound = 3.0 * 0.5 / 64.0;
    double d;
    (void)state;
    /* Cell (20, 10) covers [10, 10.5] x [5, 5.5]. A horizontal line at
     * y = 7 passes 1.5 m above its top edge. */
    block(&f, 20, 10, GADPP_CELL_STATIC);
    p[0] = v2(4.0, 7.0);
    p[1] = v2(6.0, 7.0);
    p[2] = v2(12.0, 7.0);
    p[3] = v2(15.0, 7.0);
    d = (double)gadpp_metric_min_clearance(&c, &f, GADPP_CELL_OBSTACLE, 5.0);
    assert_true(fabs(d - 1.5) <= bound);
    /* The nearest point may be a corner: the line ends left of the cell. */
    p[3] = v2(9.0, 7.0);
    p[2] = v2(8.0, 7.0);
    d = (double)gadpp_metric_min_clearance(&c, &f, GADPP_CELL_OBSTACLE, 5.0);
    assert_true(fabs(d - hypot(1.0, 1.5)) <= bound);
    /* A mask that ignores the cell's flag sees only the grid's edge
     * (y = 7 is 7 m above y = 0; x = 4 is 4 m from x = 0). */
    d = (double)gadpp_metric_min_clearance(&c, &f, GADPP_CELL_DYNAMIC, 10.0);
    assert_true(fabs(d - 4.0) <= bound);
    /* Horizon: nothing nearer than 1 m. */
    d = (double)gadpp_metric_min_clearance(&c, &f, GADPP_CELL_OBSTACLE, 1.0);
    assert_true(d == 1.0);
    d = (double)gadpp_metric_min_clearance(&c, &f, GADPP_CELL_OBSTACLE, 0.0);
    assert_true(d == 0.0);
    /* Through the blocked cell, and out of the grid: 0. */
    p[0] = v2(4.0, 5.2);
    p[1] = v2(6.0, 5.2);
    p[2] = v2(12.0, 5.2);
    p[3] = v2(15.0, 5.2);
    assert_true(gadpp_metric_min_clearance(&c, &f, GADPP_CELL_OBSTACLE, 5.0) == 0);
    p[3] = v2(25.0, 5.2);
    p[0] = v2(18.0, 15.0);
    assert_true(gadpp_metric_min_clearance(&c, &f, GADPP_CELL_DYNAMIC, 5.0) == 0);
}

/* Brute force: the curve sampled very densely, exact distance to every
 * blocked square and to the outside, in double. */
static double brute_clearance(const gadpp_vec2 *p, int n, const gadpp_field *f, uint8_t mask, double horizon)
{
    double best = horizon, res = (double)f->resolution;
    double W = f->width * res, H = f->height * res;
    int bx[64], by[64], nb = 0, i, j, ix, iy;
    for (iy = 0; iy < f->height; iy++)
        for (ix = 0; ix < f->width; ix++)
            if ((f->cells[iy * f->width + ix] & mask) && nb < 64) {
                bx[nb] = ix;
                by[nb++] = iy;
            }
    for (i = 0; i <= 20000; i++) {
        gadpp_vec2 q = gadpp_bezier_eval(p, n, (gadpp_real)(i / 20000.0));
        double x = (double)q.x - (double)f->origin.x, y = (double)q.y - (double)f->origin.y;
        double e = fmin(fmin(x, W - x), fmin(y, H - y));
        if (e < best) best = e < 0 ? 0 : e;
        for (j = 0; j < nb; j++) {
            double dx = fmax(fmax(bx[j] * res - x, x - (bx[j] + 1) * res), 0);
            double dy = fmax(fmax(by[j] * res - y, y - (by[j] + 1) * res), 0);
            double d = hypot(dx, dy);
            if (d < best) best = d;
        }
    }
    return best;
}

static void test_clearance_random(void **state)
{
    gadpp_rng r;
    int rep, i, n;
    (void)state;
    gadpp_rng_seed(&r, 99);
    for (rep = 0; rep < 12; rep++) {
        gadpp_field f = field(24, 20, 0.25, -3.0, 1.0);
        gadpp_vec2 p[6];
        gadpp_curve c;
        double d, ref, bound = 3.0 * 0.25 / 64.0;
        for (i = 0; i < 12; i++)
            block(&f, (int)gadpp_rng_below(&r, 24), (int)gadpp_rng_below(&r, 20),
                  i % 2 ? GADPP_CELL_STATIC : GADPP_CELL_INFLATED);
        n = 3 + rep % 4;
        for (i = 0; i < n; i++)
            p[i] = v2(-3.0 + 0.5 + 5.0 * (double)gadpp_rng_uniform(&r),
                      1.0 + 0.5 + 4.0 * (double)gadpp_rng_uniform(&r));
        c = curve(p, n, n - 1);
        d = (double)gadpp_metric_min_clearance(&c, &f, GADPP_CELL_STATIC, 3.0);
        ref = brute_clearance(p, n, &f, GADPP_CELL_STATIC, 3.0);
        /* The reference's own sampling (< 1e-3 m apart) adds its slack. */
        assert_true(fabs(d - ref) <= bound + 1e-3);
    }
}

static void test_clearance_bad_input(void **state)
{
    gadpp_field f = field(8, 8, 1.0, 0.0, 0.0);
    gadpp_vec2 p[2] = { { GADPP_REAL(1.5), GADPP_REAL(1.5) }, { GADPP_REAL(4.5), GADPP_REAL(1.5) } };
    gadpp_curve c = curve(p, 2, 1);
    (void)state;
    assert_true(gadpp_metric_min_clearance(&c, NULL, 1, 1) < 0);
    assert_true(gadpp_metric_min_clearance(&c, &f, 1, GADPP_REAL(-1.0)) < 0);
    assert_true(gadpp_metric_min_clearance(&c, &f, 1, (gadpp_real)NAN) < 0);
    f.cells = NULL;
    assert_true(gadpp_metric_min_clearance(&c, &f, 1, 1) < 0);
    f.cells = g_cells;
    f.height = -2;
    assert_true(gadpp_metric_min_clearance(&c, &f, 1, 1) < 0);
    f.height = 8;
    c.degree = 2;
    assert_true(gadpp_metric_min_clearance(&c, &f, 1, 1) < 0);
    c.degree = 1;
    /* Valid: the nearest blocked thing is the grid's bottom edge, 1.5 m. */
    assert_true(fabs((double)gadpp_metric_min_clearance(&c, &f, 1, 10) - 1.5) <= 3.0 / 64.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_length),
        cmocka_unit_test(test_polyline_length),
        cmocka_unit_test(test_grid_length_horizontal),
        cmocka_unit_test(test_grid_length_diagonal),
        cmocka_unit_test(test_grid_length_mixed),
        cmocka_unit_test(test_grid_length_bad_input),
        cmocka_unit_test(test_smoothness),
        cmocka_unit_test(test_smoothness_high_degree),
        cmocka_unit_test(test_max_curvature),
        cmocka_unit_test(test_clearance_known),
        cmocka_unit_test(test_clearance_random),
        cmocka_unit_test(test_clearance_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
