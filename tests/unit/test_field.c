/* test_field.c - the occupancy grid: rasterisation, clearance, segment queries.
 *
 * The references here are brute force in double: a cell counts as touched
 * when the exact distance between the shape and its closed square is 0. The
 * field may err towards "touched" by its documented rounding slack, never
 * the other way. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <gadpp/field.h>
#include <gadpp/error.h>
#include <gadpp/rng.h>

/* Largest gap the field may leave between a shape and a cell it marks, or
 * between a segment and a square it calls touched, in cells. */
#define SLACK 2e-3
#define PI 3.14159265358979323846

static gadpp_vec2 V(double x, double y)
{
    gadpp_vec2 p;
    p.x = (gadpp_real)x;
    p.y = (gadpp_real)y;
    return p;
}

static double urand(gadpp_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * (double)gadpp_rng_next(r) / 4294967296.0;
}

/* ---- brute-force geometry in double, grid units (res 1, origin 0 unless scaled) ---- */

static double clampd(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

static double dist_pt_square(double px, double py, double x0, double y0, double x1, double y1)
{
    double dx = px - clampd(px, x0, x1), dy = py - clampd(py, y0, y1);
    return sqrt(dx * dx + dy * dy);
}

static double dist_pt_seg(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy, t = 0.0;
    if (l2 > 0.0)
        t = clampd(((px - ax) * dx + (py - ay) * dy) / l2, 0.0, 1.0);
    dx = ax + t * dx - px;
    dy = ay + t * dy - py;
    return sqrt(dx * dx + dy * dy);
}

/* 1 when the closed segment meets the closed box (Liang-Barsky clipping). */
static int seg_hits_box(double ax, double ay, double bx, double by,
                        double x0, double y0, double x1, double y1)
{
    double t0 = 0.0, t1 = 1.0, d[2] = {bx - ax, by - ay}, a[2] = {ax, ay};
    double lo[2] = {x0, y0}, hi[2] = {x1, y1};
    int i;
    for (i = 0; i < 2; i++) {
        if (d[i] == 0.0) {
            if (a[i] < lo[i] || a[i] > hi[i])
                return 0;
        } else {
            double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
            if (ta > tb) {
                double t = ta;
                ta = tb;
                tb = t;
            }
            if (ta > t0)
                t0 = ta;
            if (tb < t1)
                t1 = tb;
            if (t0 > t1)
                return 0;
        }
    }
    return 1;
}

static double dist_seg_square(double ax, double ay, double bx, double by,
                              double x0, double y0, double x1, double y1)
{
    double d;
    if (seg_hits_box(ax, ay, bx, by, x0, y0, x1, y1))
        return 0.0;
    d = fmin(dist_pt_square(ax, ay, x0, y0, x1, y1), dist_pt_square(bx, by, x0, y0, x1, y1));
    d = fmin(d, dist_pt_seg(x0, y0, ax, ay, bx, by));
    d = fmin(d, dist_pt_seg(x1, y0, ax, ay, bx, by));
    d = fmin(d, dist_pt_seg(x0, y1, ax, ay, bx, by));
    d = fmin(d, dist_pt_seg(x1, y1, ax, ay, bx, by));
    return d;
}

static int pt_in_poly(double x, double y, const double *px, const double *py, int n)
{
    int i, j, in = 0;
    for (i = 0, j = n - 1; i < n; j = i++)
        if ((py[i] > y) != (py[j] > y) &&
            x < px[j] + (y - py[j]) * (px[i] - px[j]) / (py[i] - py[j]))
            in = !in;
    return in;
}

/* Distance between a closed polygon (interior included) and cell (ix, iy). */
static double dist_poly_cell(const double *px, const double *py, int n, int ix, int iy)
{
    double d = 1e300;
    int i;
    if (pt_in_poly(ix + 0.5, iy + 0.5, px, py, n))
        return 0.0;
    for (i = 0; i < n; i++) {
        int j = (i + 1) % n;
        d = fmin(d, dist_seg_square(px[i], py[i], px[j], py[j], ix, iy, ix + 1.0, iy + 1.0));
    }
    return d;
}

/* ---- fixtures ---- */

#define MAXC (256 * 256)
static uint8_t cells[MAXC];

static gadpp_field make(int w, int h)
{
    gadpp_field f;
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, w, h, GADPP_REAL(1.0), V(0, 0)), 0);
    return f;
}

static void random_fill(gadpp_field *f, gadpp_rng *r, double p)
{
    int i;
    for (i = 0; i < f->width * f->height; i++)
        if (urand(r, 0, 1) < p)
            f->cells[i] = GADPP_CELL_STATIC;
}

static int count_flag(const gadpp_field *f, uint8_t flag)
{
    int i, n = 0;
    for (i = 0; i < f->width * f->height; i++)
        n += (f->cells[i] & flag) != 0;
    return n;
}

/* ---- init, get/set, cell_of, cell_center ---- */

static void test_init_errors(void **state)
{
    gadpp_field f;
    uint8_t buf[12];
    (void)state;
    memset(buf, 0xaa, sizeof buf);
    assert_int_equal(gadpp_field_init(&f, buf, sizeof buf, 4, 3, GADPP_REAL(0.5), V(1, 2)), 0);
    for (int i = 0; i < 12; i++)
        assert_int_equal(buf[i], 0);
    assert_int_equal(gadpp_field_init(&f, buf, 11, 4, 3, GADPP_REAL(0.5), V(0, 0)), GADPP_ERR_NOSPC);
    assert_int_equal(gadpp_field_init(&f, buf, 12, 0, 3, GADPP_REAL(0.5), V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, buf, 12, 4, -1, GADPP_REAL(0.5), V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, buf, 12, 4, 3, GADPP_REAL(0.0), V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, buf, 12, 4, 3, GADPP_REAL(-1.0), V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, buf, 12, 4, 3, (gadpp_real)NAN, V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, buf, 12, 4, 3, (gadpp_real)INFINITY, V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, buf, 12, 4, 3, GADPP_REAL(1.0), V(NAN, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, NULL, 12, 4, 3, GADPP_REAL(1.0), V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(NULL, buf, 12, 4, 3, GADPP_REAL(1.0), V(0, 0)), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_init(&f, buf, (size_t)-1, GADPP_FIELD_MAX_SIDE + 1, 1,
                                      GADPP_REAL(1.0), V(0, 0)), GADPP_ERR_INVAL);
    /* 1x1 is a valid grid. */
    assert_int_equal(gadpp_field_init(&f, buf, 1, 1, 1, GADPP_REAL(1.0), V(0, 0)), 0);
}

static void test_get_set_clear(void **state)
{
    gadpp_field f = make(5, 3);
    (void)state;
    assert_int_equal(gadpp_field_get(&f, 0, 0), 0);
    assert_int_equal(gadpp_field_set(&f, 4, 2, GADPP_CELL_STATIC), 0);
    assert_int_equal(gadpp_field_set(&f, 4, 2, GADPP_CELL_DYNAMIC), 0);
    assert_int_equal(gadpp_field_get(&f, 4, 2), GADPP_CELL_STATIC | GADPP_CELL_DYNAMIC);
    assert_int_equal(f.cells[2 * 5 + 4], GADPP_CELL_STATIC | GADPP_CELL_DYNAMIC);
    assert_int_equal(gadpp_field_set(&f, 5, 0, 1), GADPP_ERR_RANGE);
    assert_int_equal(gadpp_field_set(&f, 0, 3, 1), GADPP_ERR_RANGE);
    assert_int_equal(gadpp_field_set(&f, -1, 0, 1), GADPP_ERR_RANGE);
    assert_int_equal(gadpp_field_get(&f, -1, 0), GADPP_CELL_ANY);
    assert_int_equal(gadpp_field_get(&f, 0, 3), GADPP_CELL_ANY);
    gadpp_field_clear(&f, GADPP_CELL_DYNAMIC);
    assert_int_equal(gadpp_field_get(&f, 4, 2), GADPP_CELL_STATIC);
    gadpp_field_clear(&f, GADPP_CELL_ANY);
    assert_int_equal(count_flag(&f, GADPP_CELL_ANY), 0);
}

static void test_cell_of_and_center(void **state)
{
    gadpp_field f;
    int ix = 99, iy = 99;
    gadpp_vec2 c;
    (void)state;
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 10, 8, GADPP_REAL(0.25), V(-1, 2)), 0);
    assert_int_equal(gadpp_field_cell_of(&f, V(-1, 2), &ix, &iy), 0);
    assert_int_equal(ix, 0);
    assert_int_equal(iy, 0);
    /* A point on an edge belongs to the cell above/right. */
    assert_int_equal(gadpp_field_cell_of(&f, V(-0.5, 2.75), &ix, &iy), 0);
    assert_int_equal(ix, 2);
    assert_int_equal(iy, 3);
    assert_int_equal(gadpp_field_cell_of(&f, V(1.49, 3.99), &ix, &iy), 0);
    assert_int_equal(ix, 9);
    assert_int_equal(iy, 7);
    /* Outside: unclamped indices. */
    assert_int_equal(gadpp_field_cell_of(&f, V(1.5, 2), &ix, &iy), GADPP_ERR_RANGE);
    assert_int_equal(ix, 10);
    assert_int_equal(gadpp_field_cell_of(&f, V(-1.6, 1.4), &ix, &iy), GADPP_ERR_RANGE);
    assert_int_equal(ix, -3);
    assert_int_equal(iy, -3);
    assert_int_equal(gadpp_field_cell_of(&f, V(NAN, 2.1), &ix, &iy), GADPP_ERR_RANGE);
    assert_int_equal(ix, -1);
    assert_int_equal(gadpp_field_cell_of(&f, V(1e30, -1e30), &ix, &iy), GADPP_ERR_RANGE);
    assert_int_equal(ix, 10);
    assert_int_equal(iy, -1);
    assert_int_equal(gadpp_field_cell_of(&f, V(0, 3), NULL, NULL), 0);

    c = gadpp_field_cell_center(&f, 0, 0);
    assert_float_equal(c.x, -0.875, 1e-6);
    assert_float_equal(c.y, 2.125, 1e-6);
    c = gadpp_field_cell_center(&f, 9, 7);
    assert_float_equal(c.x, 1.375, 1e-6);
    assert_float_equal(c.y, 3.875, 1e-6);
    /* Round trip for every cell. */
    for (int y = 0; y < 8; y++)
        for (int x = 0; x < 10; x++) {
            assert_int_equal(gadpp_field_cell_of(&f, gadpp_field_cell_center(&f, x, y), &ix, &iy), 0);
            assert_int_equal(ix, x);
            assert_int_equal(iy, y);
        }
}

/* ---- polygons ---- */

/* Fills the polygon on a fresh w x h grid and compares every cell with the
 * brute-force reference: a touched cell must be marked; a marked cell must
 * lie within SLACK of the polygon. The count must match the marked cells. */
static void check_polygon(int w, int h, const double *px, const double *py, int n)
{
    gadpp_field f = make(w, h);
    gadpp_vec2 pts[64];
    int i, ix, iy, got, marked = 0;
    assert_true(n <= 64);
    for (i = 0; i < n; i++)
        pts[i] = V(px[i], py[i]);
    got = gadpp_field_fill_polygon(&f, pts, n, GADPP_CELL_DYNAMIC);
    assert_true(got >= 0);
    for (iy = 0; iy < h; iy++)
        for (ix = 0; ix < w; ix++) {
            double d = dist_poly_cell(px, py, n, ix, iy);
            int m = gadpp_field_get(&f, ix, iy) == GADPP_CELL_DYNAMIC;
            marked += m;
            if (d == 0.0 && !m)
                fail_msg("cell (%d,%d) touched by polygon but not marked", ix, iy);
            if (m && d > SLACK)
                fail_msg("cell (%d,%d) marked but %g cells from polygon", ix, iy, d);
        }
    assert_int_equal(got, marked);
    /* Same polygon again: nothing new. */
    assert_int_equal(gadpp_field_fill_polygon(&f, pts, n, GADPP_CELL_DYNAMIC), 0);
}

static void test_polygon_square(void **state)
{
    double x1[] = {2.5, 5.5, 5.5, 2.5}, y1[] = {2.5, 2.5, 5.5, 5.5};
    double x2[] = {2, 5, 5, 2}, y2[] = {2, 2, 5, 5};
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[4];
    (void)state;
    for (int i = 0; i < 4; i++)
        p[i] = V(x1[i], y1[i]);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, GADPP_CELL_STATIC), 16);
    assert_int_equal(gadpp_field_get(&f, 2, 2), GADPP_CELL_STATIC);
    assert_int_equal(gadpp_field_get(&f, 5, 5), GADPP_CELL_STATIC);
    assert_int_equal(gadpp_field_get(&f, 6, 5), 0);
    /* Edges on grid lines: the closed squares beside them are touched too. */
    f = make(10, 10);
    for (int i = 0; i < 4; i++)
        p[i] = V(x2[i], y2[i]);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, GADPP_CELL_STATIC), 25);
    assert_int_equal(gadpp_field_get(&f, 1, 1), GADPP_CELL_STATIC);
    assert_int_equal(gadpp_field_get(&f, 0, 1), 0);
    /* Another flag over the same cells counts them again; the same one not. */
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, GADPP_CELL_DYNAMIC), 25);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, GADPP_CELL_STATIC), 0);
    assert_int_equal(gadpp_field_get(&f, 3, 3), GADPP_CELL_OBSTACLE);
    check_polygon(10, 10, x1, y1, 4);
    check_polygon(10, 10, x2, y2, 4);
}

static void test_polygon_winding_same(void **state)
{
    double x[] = {1.2, 7.7, 4.1, 6.3, 0.7}, y[] = {0.4, 2.2, 3.9, 8.6, 6.1};
    double rx[5], ry[5];
    uint8_t a[100];
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[5];
    (void)state;
    for (int i = 0; i < 5; i++) {
        rx[i] = x[4 - i];
        ry[i] = y[4 - i];
        p[i] = V(x[i], y[i]);
    }
    assert_true(gadpp_field_fill_polygon(&f, p, 5, 1) > 0);
    memcpy(a, cells, 100);
    f = make(10, 10);
    for (int i = 0; i < 5; i++)
        p[i] = V(rx[i], ry[i]);
    assert_true(gadpp_field_fill_polygon(&f, p, 5, 1) > 0);
    assert_memory_equal(a, cells, 100);
    check_polygon(10, 10, x, y, 5);
    check_polygon(10, 10, rx, ry, 5);
}

static void test_polygon_thin(void **state)
{
    /* 0.01 cells wide, axis-aligned inside one column of cells, diagonal,
     * and nearly horizontal: every cell they pass must be marked. */
    double ax[] = {3.2, 3.21, 3.21, 3.2}, ay[] = {1.3, 1.3, 8.7, 8.7};
    double bx[] = {1.1, 8.9, 8.9, 1.1}, by[] = {1.1, 7.3, 7.31, 1.11};
    double cx[] = {0.3, 9.6, 9.6}, cy[] = {4.5, 4.52, 4.51};
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[4];
    (void)state;
    for (int i = 0; i < 4; i++)
        p[i] = V(ax[i], ay[i]);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, 1), 8);
    for (int y = 1; y <= 8; y++)
        assert_int_equal(gadpp_field_get(&f, 3, y), 1);
    check_polygon(10, 10, ax, ay, 4);
    check_polygon(10, 10, bx, by, 4);
    check_polygon(10, 10, cx, cy, 3);
}

static void test_polygon_concave(void **state)
{
    /* An L and a U with their notches off the grid lines, and the same
     * shapes on grid lines. */
    double lx[] = {1.5, 3.5, 3.5, 7.5, 7.5, 1.5}, ly[] = {1.5, 1.5, 6.5, 6.5, 8.5, 8.5};
    double ux[] = {1.2, 8.8, 8.8, 6.7, 6.7, 3.3, 3.3, 1.2};
    double uy[] = {1.2, 1.2, 8.8, 8.8, 3.4, 3.4, 8.8, 8.8};
    double gx[] = {1, 9, 9, 7, 7, 3, 3, 1}, gy[] = {1, 1, 9, 9, 3, 3, 9, 9};
    double mx[] = {8, 2, 2, 8, 8, 3, 3, 8}, my[] = {1, 1, 8, 8, 7, 7, 2, 2}; /* a C, clockwise */
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[8];
    (void)state;
    for (int i = 0; i < 8; i++)
        p[i] = V(ux[i], uy[i]);
    assert_true(gadpp_field_fill_polygon(&f, p, 8, 1) > 0);
    /* Inside the U's notch, clear of its walls: free. */
    assert_int_equal(gadpp_field_get(&f, 4, 5), 0);
    assert_int_equal(gadpp_field_get(&f, 5, 8), 0);
    assert_int_equal(gadpp_field_get(&f, 2, 8), 1);
    assert_int_equal(gadpp_field_get(&f, 7, 4), 1);
    check_polygon(10, 10, lx, ly, 6);
    check_polygon(10, 10, ux, uy, 8);
    check_polygon(10, 10, gx, gy, 8);
    check_polygon(10, 10, mx, my, 8);
}

static void test_polygon_partly_outside(void **state)
{
    double x[] = {-3, 4.5, 12, 5}, y[] = {-2, -5, 6.3, 13};
    double far_x[] = {-30, -20, -25}, far_y[] = {1, 1, 5};
    double big_x[] = {-100, 100, 100, -100}, big_y[] = {-100, -100, 100, 100};
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[4];
    (void)state;
    check_polygon(10, 10, x, y, 4);
    check_polygon(10, 10, big_x, big_y, 4);
    for (int i = 0; i < 3; i++)
        p[i] = V(far_x[i], far_y[i]);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 3, 1), 0);
    assert_int_equal(count_flag(&f, 1), 0);
    for (int i = 0; i < 4; i++)
        p[i] = V(big_x[i], big_y[i]);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, 1), 100);
}

/* Random star-shaped (mostly concave) polygons anywhere near the grid. */
static void test_polygon_random(void **state)
{
    gadpp_rng r;
    (void)state;
    gadpp_rng_seed(&r, 1234);
    for (int t = 0; t < 150; t++) {
        double px[24], py[24], cx = urand(&r, -3, 15), cy = urand(&r, -3, 11);
        double rmax = urand(&r, 0.05, 6);
        int n = 3 + (int)urand(&r, 0, 21);
        for (int i = 0; i < n; i++) {
            double a = 2 * PI * (i + urand(&r, 0, 0.9)) / n, rr = urand(&r, 0.02, 1) * rmax;
            px[i] = cx + rr * cos(a);
            py[i] = cy + rr * sin(a);
            if (t % 3 == 0) { /* snap to quarter cells: ties on grid lines */
                px[i] = floor(px[i] * 4) / 4;
                py[i] = floor(py[i] * 4) / 4;
            }
        }
        check_polygon(13, 9, px, py, n);
    }
}

static void test_polygon_errors(void **state)
{
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[4] = {{1, 1}, {5, 1}, {5, 5}, {1, 5}};
    (void)state;
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 2, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 0, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, -4, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_fill_polygon(&f, NULL, 4, 1), GADPP_ERR_INVAL);
    p[2].y = (gadpp_real)NAN;
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, 1), GADPP_ERR_INVAL);
    p[2].y = (gadpp_real)INFINITY;
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, 1), GADPP_ERR_INVAL);
    p[2].y = GADPP_REAL(1e30);
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, 1), GADPP_ERR_INVAL);
    /* A rejected polygon leaves the grid untouched. */
    assert_int_equal(count_flag(&f, GADPP_CELL_ANY), 0);
    /* flags 0: valid, marks nothing. */
    p[2].y = 5;
    assert_int_equal(gadpp_field_fill_polygon(&f, p, 4, 0), 0);
}

/* ---- circles ---- */

static void check_circle(int w, int h, double cx, double cy, double r)
{
    gadpp_field f = make(w, h);
    int got = gadpp_field_fill_circle(&f, V(cx, cy), (gadpp_real)r, 2), marked = 0;
    assert_true(got >= 0);
    for (int iy = 0; iy < h; iy++)
        for (int ix = 0; ix < w; ix++) {
            double d = dist_pt_square(cx, cy, ix, iy, ix + 1, iy + 1) - r;
            int m = gadpp_field_get(&f, ix, iy) == 2;
            marked += m;
            if (d <= 0.0 && !m)
                fail_msg("cell (%d,%d) touched by disc (%g,%g,%g) but not marked", ix, iy, cx, cy, r);
            if (m && d > SLACK)
                fail_msg("cell (%d,%d) marked but %g cells from disc", ix, iy, d);
        }
    assert_int_equal(got, marked);
}

static void test_circle(void **state)
{
    gadpp_field f = make(10, 10);
    gadpp_rng r;
    (void)state;
    /* Smaller than a cell: one cell, or four when on a corner. */
    assert_int_equal(gadpp_field_fill_circle(&f, V(3.5, 3.5), GADPP_REAL(0.1), 1), 1);
    assert_int_equal(gadpp_field_fill_circle(&f, V(6, 6), GADPP_REAL(0.1), 2), 4);
    assert_int_equal(gadpp_field_fill_circle(&f, V(8.5, 1.5), GADPP_REAL(0.0), 4), 1);
    /* Radius exactly to the neighbours' edges: closed disc touches them. */
    f = make(10, 10);
    assert_int_equal(gadpp_field_fill_circle(&f, V(4.5, 4.5), GADPP_REAL(0.5), 1), 5);
    check_circle(10, 10, 4.5, 4.5, 0.5);
    check_circle(10, 10, 3.5, 3.5, 0.1);
    check_circle(10, 10, 6, 6, 0.1);
    check_circle(10, 10, -1, 4, 3.3);
    check_circle(10, 10, 5, 5, 40);
    gadpp_rng_seed(&r, 99);
    for (int t = 0; t < 200; t++)
        check_circle(11, 7, urand(&r, -3, 14), urand(&r, -3, 10), urand(&r, 0, 5));
}

static void test_circle_errors(void **state)
{
    gadpp_field f = make(10, 10);
    (void)state;
    assert_int_equal(gadpp_field_fill_circle(&f, V(1, 1), GADPP_REAL(-0.1), 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_fill_circle(&f, V(1, 1), (gadpp_real)NAN, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_fill_circle(&f, V(1, 1), (gadpp_real)INFINITY, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_fill_circle(&f, V(NAN, 1), 1, 1), GADPP_ERR_INVAL);
    assert_int_equal(count_flag(&f, GADPP_CELL_ANY), 0);
    /* Entirely outside: valid, nothing marked. */
    assert_int_equal(gadpp_field_fill_circle(&f, V(-5, 5), 2, 1), 0);
}

/* ---- segments ---- */

/* Reference: 1 free, 0 blocked; *gap = distance from the segment to the
 * nearest blocked square or to the outside of the grid (0 when touching). */
static int ref_segment_free(const gadpp_field *f, double ax, double ay, double bx, double by,
                            uint8_t mask, double *gap)
{
    double g = 1e300;
    int ix, iy;
    g = fmin(g, fmin(fmin(ax, bx), fmin(ay, by)));
    g = fmin(g, fmin(f->width - fmax(ax, bx), f->height - fmax(ay, by)));
    if (g < 0.0)
        g = 0.0;
    for (iy = 0; iy < f->height; iy++)
        for (ix = 0; ix < f->width; ix++)
            if (f->cells[iy * f->width + ix] & mask)
                g = fmin(g, dist_seg_square(ax, ay, bx, by, ix, iy, ix + 1, iy + 1));
    /* Dense sampling as a second, independent check of the blocked case. */
    for (int i = 0; i <= 400; i++) {
        double t = i / 400.0, x = ax + t * (bx - ax), y = ay + t * (by - ay);
        int cx = (int)floor(x), cy = (int)floor(y);
        if (gadpp_field_get(f, cx, cy) & mask)
            assert_true(g == 0.0);
    }
    *gap = g;
    return g > 0.0;
}

static int n_seg_slack;

/* Segment in world coordinates; the reference sees exactly the gadpp_real
 * endpoints the field sees, moved to grid units in double. */
static void check_segment(const gadpp_field *f, double ax, double ay, double bx, double by)
{
    double gap, ox = (double)f->origin.x, oy = (double)f->origin.y, res = (double)f->resolution;
    gadpp_vec2 a = V(ax, ay), b = V(bx, by);
    int ref = ref_segment_free(f, ((double)a.x - ox) / res, ((double)a.y - oy) / res,
                               ((double)b.x - ox) / res, ((double)b.y - oy) / res,
                               GADPP_CELL_OBSTACLE, &gap);
    int got = gadpp_field_segment_free(f, a, b, GADPP_CELL_OBSTACLE);
    int rev = gadpp_field_segment_free(f, b, a, GADPP_CELL_OBSTACLE);
    assert_int_equal(got, rev);
    if (got && !ref)
        fail_msg("segment (%.9g,%.9g)-(%.9g,%.9g) called free but touches a blocked square",
                 ax, ay, bx, by);
    if (!got && ref) {
        if (gap > SLACK)
            fail_msg("segment (%.9g,%.9g)-(%.9g,%.9g) called blocked but %g cells clear",
                     ax, ay, bx, by, gap);
        n_seg_slack++;
    }
}

static void test_segment_corner_gap(void **state)
{
    gadpp_field f = make(6, 6);
    (void)state;
    /* Blocked (2,1) and (1,2) meet only at the corner (2,2). */
    gadpp_field_set(&f, 2, 1, GADPP_CELL_STATIC);
    gadpp_field_set(&f, 1, 2, GADPP_CELL_STATIC);
    assert_int_equal(gadpp_field_segment_free(&f, V(1.5, 1.5), V(2.5, 2.5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(0.5, 0.5), V(4.5, 4.5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(2.5, 2.5), V(1.5, 1.5), GADPP_CELL_OBSTACLE), 0);
    /* Any line through that corner touches all four cells there, the
     * blocked pair included; a parallel diagonal through free corners is clear. */
    assert_int_equal(gadpp_field_segment_free(&f, V(1.5, 2.5), V(2.5, 1.5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(3.5, 0.5), V(5.5, 2.5), GADPP_CELL_OBSTACLE), 1);
    /* Through the corner at another slope: still the corner. */
    assert_int_equal(gadpp_field_segment_free(&f, V(1.25, 1.5), V(3.5, 2.9), GADPP_CELL_OBSTACLE), 0);
    /* The mask decides what is blocked. */
    assert_int_equal(gadpp_field_segment_free(&f, V(1.5, 1.5), V(2.5, 2.5), GADPP_CELL_DYNAMIC), 1);
    check_segment(&f, 1.5, 1.5, 2.5, 2.5);
    check_segment(&f, 3.5, 0.5, 5.5, 2.5);
    check_segment(&f, 1.5, 2.5, 2.5, 1.5);
}

static void test_segment_edges_and_points(void **state)
{
    gadpp_field f = make(8, 8);
    (void)state;
    gadpp_field_set(&f, 3, 5, GADPP_CELL_STATIC);
    /* Zero length: the cell(s) containing the point. */
    assert_int_equal(gadpp_field_segment_free(&f, V(1.5, 1.5), V(1.5, 1.5), GADPP_CELL_OBSTACLE), 1);
    assert_int_equal(gadpp_field_segment_free(&f, V(3.5, 5.5), V(3.5, 5.5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(4, 6), V(4, 6), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(4, 7), V(4, 7), GADPP_CELL_OBSTACLE), 1);
    /* Along the grid line y = 5, below the blocked cell: touches it. */
    assert_int_equal(gadpp_field_segment_free(&f, V(0.5, 5), V(7.5, 5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(0.5, 4.5), V(7.5, 4.5), GADPP_CELL_OBSTACLE), 1);
    /* Ending exactly on the blocked cell's edge. */
    assert_int_equal(gadpp_field_segment_free(&f, V(3.5, 1.5), V(3.5, 5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(3.5, 1.5), V(3.5, 4.999), GADPP_CELL_OBSTACLE), 1);
    /* Outside the grid, or on its outer edge: blocked. */
    assert_int_equal(gadpp_field_segment_free(&f, V(-0.5, 1.5), V(1.5, 1.5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(0, 1.5), V(1.5, 1.5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(0.01, 1.5), V(7.99, 1.5), GADPP_CELL_OBSTACLE), 1);
    assert_int_equal(gadpp_field_segment_free(&f, V(1.5, 1.5), V(1.5, 8), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(9, 9), V(9, 9), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(-1e30, 1), V(1e30, 1), GADPP_CELL_OBSTACLE), 0);
    /* NaN and infinity: never free. */
    assert_int_equal(gadpp_field_segment_free(&f, V(NAN, 1.5), V(1.5, 1.5), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(1.5, 1.5), V(1.5, INFINITY), GADPP_CELL_OBSTACLE), 0);
    check_segment(&f, 0.5, 5, 7.5, 5);
    check_segment(&f, 3.5, 1.5, 3.5, 5);
    check_segment(&f, 4, 6, 4, 6);
}

/* A one-cell wall (column 10) must stop every segment that crosses it,
 * whatever the angle and length. */
static void test_segment_thin_wall(void **state)
{
    gadpp_field f = make(21, 21);
    gadpp_rng r;
    (void)state;
    for (int y = 0; y < 21; y++)
        gadpp_field_set(&f, 10, y, GADPP_CELL_STATIC);
    gadpp_rng_seed(&r, 5);
    for (int t = 0; t < 5000; t++) {
        double ax = urand(&r, 0.001, 9.999), bx = urand(&r, 11.001, 20.999);
        double ay = urand(&r, 0.001, 20.999), by = urand(&r, 0.001, 20.999);
        if (t % 4 == 1)
            bx = 11.0;  /* ending exactly on the wall's far edge */
        if (t % 4 == 2)
            ax = 10.0 - urand(&r, 0, 1e-4);  /* starting a hair before it */
        assert_int_equal(gadpp_field_segment_free(&f, V(ax, ay), V(bx, by), GADPP_CELL_STATIC), 0);
    }
}

static void random_segments(gadpp_field *f, gadpp_rng *r, int count, int ties)
{
    for (int t = 0; t < count; t++) {
        double ax = urand(r, -1, f->width + 1), ay = urand(r, -1, f->height + 1);
        double len = urand(r, 0, 1) < 0.5 ? urand(r, 0, 3) : urand(r, 0, f->width);
        double a = urand(r, 0, 2 * PI), bx = ax + len * cos(a), by = ay + len * sin(a);
        if (ties) {
            /* Endpoints on quarter cells: segments through exact corners,
             * along grid lines and ending on edges are frequent. */
            int k = t % 3;
            ax = floor(ax * 2) / 2;
            ay = floor(ay * 2) / 2;
            bx = k == 0 ? ax + (by - ay) : floor(bx * 4) / 4;
            by = floor(by * 4) / 4;
            if (k == 0)
                bx = ax + (by - ay); /* 45 degrees through lattice points */
        }
        check_segment(f, ax, ay, bx, by);
    }
}

static void test_segment_random(void **state)
{
    gadpp_rng r;
    gadpp_field f;
    (void)state;
    gadpp_rng_seed(&r, 77);
    n_seg_slack = 0;
    f = make(30, 20);
    random_fill(&f, &r, 0.08);
    random_segments(&f, &r, 3000, 0);
    random_segments(&f, &r, 3000, 1);
    f = make(17, 23);
    random_fill(&f, &r, 0.25);
    random_segments(&f, &r, 2000, 0);
    random_segments(&f, &r, 2000, 1);
    f = make(1, 1);
    random_segments(&f, &r, 200, 1);
    print_message("segments called blocked only within the rounding slack: %d of 10200\n",
                  n_seg_slack);
}

/* A world frame with an offset origin and a non-unit cell: the tie cases
 * must survive the transform. */
static void test_segment_scaled(void **state)
{
    gadpp_field f;
    (void)state;
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 40, 40, GADPP_REAL(0.05), V(-1.0, 3.0)), 0);
    gadpp_field_set(&f, 20, 19, GADPP_CELL_STATIC);
    gadpp_field_set(&f, 19, 20, GADPP_CELL_STATIC);
    /* Corner of the two at world (0, 4). */
    assert_int_equal(gadpp_field_segment_free(&f, V(-0.5, 3.5), V(0.5, 4.5), GADPP_CELL_STATIC), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(-0.5, 4.5), V(0.5, 3.5), GADPP_CELL_STATIC), 0);
    /* Passing the corner a tenth of a cell away, through free (20,20). */
    assert_int_equal(gadpp_field_segment_free(&f, V(0.005, 4.5), V(0.005, 4.0), GADPP_CELL_STATIC), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(0.005, 4.5), V(0.005, 4.005), GADPP_CELL_STATIC), 1);
    /* Along the edge y = 4 (top of (20,19)) to the right of the corner. */
    assert_int_equal(gadpp_field_segment_free(&f, V(0.02, 4.0), V(0.6, 4.0), GADPP_CELL_STATIC), 0);
    assert_int_equal(gadpp_field_segment_free(&f, V(0.06, 4.0), V(0.6, 4.0), GADPP_CELL_STATIC), 1);
}

/* Off-lattice frames: cell size and origin not representable in binary, so
 * the world-to-grid transform rounds. Segments aimed exactly (in double) at
 * the shared corner of a diagonal blocked pair, then rounded to gadpp_real,
 * and random segments, against the double-precision reference. This is what
 * the walk's rounding slack is for. */
static void test_segment_rounding(void **state)
{
    gadpp_field f;
    gadpp_rng r;
    const double res = 0.07, ox = -37.3, oy = 12.9;
    int blocked = 0;
    (void)state;
    gadpp_rng_seed(&r, 606);
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 50, 50, (gadpp_real)res, V(ox, oy)), 0);
    n_seg_slack = 0;
    for (int t = 0; t < 3000; t++) {
        int cx = 2 + (int)urand(&r, 0, 46), cy = 2 + (int)urand(&r, 0, 46);
        double wx = (double)(gadpp_real)ox + cx * (double)(gadpp_real)res;
        double wy = (double)(gadpp_real)oy + cy * (double)(gadpp_real)res;
        double a = urand(&r, 0, 2 * PI), l0 = urand(&r, 0.01, 1.5), l1 = urand(&r, 0.01, 1.5);
        gadpp_field_clear(&f, GADPP_CELL_ANY);
        /* Block the pair the segment would slip between at this slope. */
        if ((cos(a) > 0) == (sin(a) > 0)) {
            gadpp_field_set(&f, cx, cy - 1, GADPP_CELL_STATIC);
            gadpp_field_set(&f, cx - 1, cy, GADPP_CELL_STATIC);
        } else {
            gadpp_field_set(&f, cx - 1, cy - 1, GADPP_CELL_STATIC);
            gadpp_field_set(&f, cx, cy, GADPP_CELL_STATIC);
        }
        check_segment(&f, wx - l0 * cos(a), wy - l0 * sin(a), wx + l1 * cos(a), wy + l1 * sin(a));
        blocked += !gadpp_field_segment_free(&f, V(wx - l0 * cos(a), wy - l0 * sin(a)),
                                             V(wx + l1 * cos(a), wy + l1 * sin(a)), GADPP_CELL_STATIC);
    }
    /* Aimed at the corner, every one must be stopped. (The walk's cells
     * form a 4-connected chain, so this holds whatever the rounding.) */
    assert_int_equal(blocked, 3000);
    /* Ending on a blocked cell's edge, or running along a grid line beside
     * blocked cells, in random frames where the transform rounds the line a
     * hair either side: whenever the rounded endpoints reach the blocked
     * side in exact arithmetic, the field must call the segment blocked.
     * (About 1 in 2000 of these is missed without the rounding slack.) */
    for (int t = 0; t < 20000; t++) {
        gadpp_field g;
        int k = 1 + (int)urand(&r, 0, 48), vert = t & 1;
        double gres, gline, gd, l, along, a2;
        gadpp_vec2 p0, p1;
        assert_int_equal(gadpp_field_init(&g, cells, sizeof cells, 50, 50,
                                          (gadpp_real)urand(&r, 0.01, 0.21),
                                          V(urand(&r, -50, 50), urand(&r, -50, 50))), 0);
        gres = (double)g.resolution;
        for (int i = 0; i < 50; i++) {
            if (vert)
                gadpp_field_set(&g, i, k, GADPP_CELL_STATIC);   /* row above the line y */
            else
                gadpp_field_set(&g, k, i, GADPP_CELL_STATIC);   /* column right of the line x */
        }
        gline = (double)(vert ? g.origin.y : g.origin.x) + k * gres;
        l = urand(&r, 0.05, 2) * gres;
        along = (double)(vert ? g.origin.x : g.origin.y) + urand(&r, 1, 48) * gres;
        a2 = along + urand(&r, -0.5, 0.5) * gres;
        if (t & 2) { /* perpendicular, ending on the line */
            p0 = vert ? V(along, gline - l) : V(gline - l, along);
            p1 = vert ? V(a2, gline) : V(gline, a2);
        } else {     /* along the line */
            p0 = vert ? V(along, gline) : V(gline, along);
            p1 = vert ? V(a2, gline) : V(gline, a2);
        }
        gd = ((double)(vert ? p1.y : p1.x) - (double)(vert ? g.origin.y : g.origin.x)) / gres;
        if (gd >= k)
            assert_int_equal(gadpp_field_segment_free(&g, p0, p1, GADPP_CELL_STATIC), 0);
        if (t < 1000)
            check_segment(&g, (double)p0.x, (double)p0.y, (double)p1.x, (double)p1.y);
    }
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 50, 50, (gadpp_real)res, V(ox, oy)), 0);
    gadpp_field_clear(&f, GADPP_CELL_ANY);
    random_fill(&f, &r, 0.1);
    for (int t = 0; t < 3000; t++) {
        double ax = ox + urand(&r, -0.1, 3.6), ay = oy + urand(&r, -0.1, 3.6);
        double a = urand(&r, 0, 2 * PI), l = urand(&r, 0, 2);
        check_segment(&f, ax, ay, ax + l * cos(a), ay + l * sin(a));
    }
}

static void test_polyline(void **state)
{
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[4] = {{1.5, 1.5}, {8.5, 1.5}, {8.5, 8.5}, {1.5, 8.5}};
    (void)state;
    assert_int_equal(gadpp_field_polyline_free(&f, p, 4, GADPP_CELL_OBSTACLE), 1);
    assert_int_equal(gadpp_field_polyline_free(&f, p, 1, GADPP_CELL_OBSTACLE), 1);
    gadpp_field_set(&f, 5, 8, GADPP_CELL_DYNAMIC);
    assert_int_equal(gadpp_field_polyline_free(&f, p, 4, GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_polyline_free(&f, p, 3, GADPP_CELL_OBSTACLE), 1);
    assert_int_equal(gadpp_field_polyline_free(&f, p, 4, GADPP_CELL_STATIC), 1);
    assert_int_equal(gadpp_field_polyline_free(&f, p, 0, GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_polyline_free(&f, NULL, 4, GADPP_CELL_OBSTACLE), 0);
}

/* Queries per second on a 200x200 grid (0.05 m cells, 0.2% blocked) for
 * segments between random points of the whole map, and for short ones like
 * a flattened curve's (up to 5 cells). Under the sanitizers this is a floor;
 * for the release figure build this file with -O2 against build/host's
 * library (see the field report). */
static void segment_rate(const char *what, double span)
{
    gadpp_field f;
    gadpp_rng r;
    enum { NSEG = 4096 };
    static gadpp_vec2 a[NSEG], b[NSEG];
    struct timespec t0, t1;
    long q = 0, nfree = 0;
    double secs, len = 0.0;
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 200, 200, GADPP_REAL(0.05), V(0, 0)), 0);
    gadpp_rng_seed(&r, 2024);
    random_fill(&f, &r, 0.002);
    for (int i = 0; i < NSEG; i++) {
        a[i] = V(urand(&r, 0.01, 9.99), urand(&r, 0.01, 9.99));
        b[i] = span > 0 ? V(fmin(9.99, fmax(0.01, (double)a[i].x + urand(&r, -span, span))),
                            fmin(9.99, fmax(0.01, (double)a[i].y + urand(&r, -span, span))))
                        : V(urand(&r, 0.01, 9.99), urand(&r, 0.01, 9.99));
        len += hypot((double)(b[i].x - a[i].x), (double)(b[i].y - a[i].y)) / 0.05 / NSEG;
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    do {
        for (int i = 0; i < NSEG; i++)
            nfree += gadpp_field_segment_free(&f, a[i], b[i], GADPP_CELL_OBSTACLE);
        q += NSEG;
        clock_gettime(CLOCK_MONOTONIC, &t1);
        secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    } while (secs < 0.3);
    print_message("segment_free, 200x200 grid, %s (mean %.1f cells, %.0f%% free): %.3g queries/s\n",
                  what, len, 100.0 * (double)nfree / (double)q, (double)q / secs);
    assert_true(q > 0);
}

/* Composite cubics of 3 pieces spanning about 2 m, flattened at 1 cm. */
static void curve_rate(void)
{
    gadpp_field f;
    gadpp_rng r;
    enum { NCUR = 512 };
    static gadpp_vec2 ctrl[NCUR][10];
    struct timespec t0, t1;
    long q = 0, nfree = 0;
    double secs;
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 200, 200, GADPP_REAL(0.05), V(0, 0)), 0);
    gadpp_rng_seed(&r, 77);
    random_fill(&f, &r, 0.002);
    for (int i = 0; i < NCUR; i++) {
        double x = urand(&r, 1.5, 8.5), y = urand(&r, 1.5, 8.5);
        for (int j = 0; j < 10; j++)
            ctrl[i][j] = V(x + urand(&r, -1, 1), y + urand(&r, -1, 1));
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    do {
        for (int i = 0; i < NCUR; i++) {
            gadpp_curve c = {ctrl[i], 10, 3};
            nfree += gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE);
        }
        q += NCUR;
        clock_gettime(CLOCK_MONOTONIC, &t1);
        secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    } while (secs < 0.3);
    print_message("curve_free, 200x200 grid, 3-piece cubics ~2 m wide, tol 1 cm (%.0f%% free): "
                  "%.3g curves/s\n", 100.0 * (double)nfree / (double)q, (double)q / secs);
}

static void test_segment_throughput(void **state)
{
    (void)state;
    segment_rate("random endpoints", 0.0);
    segment_rate("short segments", 0.25);
    curve_rate();
}

/* ---- clearance and inflation ---- */

/* Squared centre-to-centre distance (cells) from (ix, iy) to the nearest
 * blocked cell, the outside of the grid included. */
static long ref_d2(const gadpp_field *f, int ix, int iy, uint8_t mask)
{
    long best = (long)(ix + 1) * (ix + 1);
    long e[3] = {(long)(f->width - ix) * (f->width - ix), (long)(iy + 1) * (iy + 1),
                 (long)(f->height - iy) * (f->height - iy)};
    for (int i = 0; i < 3; i++)
        if (e[i] < best)
            best = e[i];
    for (int y = 0; y < f->height; y++)
        for (int x = 0; x < f->width; x++)
            if (f->cells[y * f->width + x] & mask) {
                long d = (long)(x - ix) * (x - ix) + (long)(y - iy) * (y - iy);
                if (d < best)
                    best = d;
            }
    return best;
}

/* True distance (cells) from the centre of (ix, iy) to the nearest blocked
 * square or to the grid's edge. */
static double ref_true(const gadpp_field *f, int ix, int iy, uint8_t mask)
{
    double cx = ix + 0.5, cy = iy + 0.5;
    double best = fmin(fmin(cx, f->width - cx), fmin(cy, f->height - cy));
    for (int y = 0; y < f->height; y++)
        for (int x = 0; x < f->width; x++)
            if (f->cells[y * f->width + x] & mask)
                best = fmin(best, dist_pt_square(cx, cy, x, y, x + 1, y + 1));
    return best;
}

static gadpp_real dist_buf[MAXC];
static unsigned char scratch_buf[MAXC * 16 + 64];

static void check_clearance(const gadpp_field *f, uint8_t mask, int misalign)
{
    size_t need = gadpp_field_clearance_scratch_size(f);
    double res = (double)f->resolution;
    assert_true(need + (size_t)misalign <= sizeof scratch_buf);
    assert_int_equal(gadpp_field_clearance(f, mask, dist_buf, (size_t)(f->width * f->height),
                                           scratch_buf + misalign, need), 0);
    for (int iy = 0; iy < f->height; iy++)
        for (int ix = 0; ix < f->width; ix++) {
            double got = (double)dist_buf[iy * f->width + ix] / res;
            double tru = ref_true(f, ix, iy, mask);
            long d2 = ref_d2(f, ix, iy, mask);
            if (f->cells[iy * f->width + ix] & mask) {
                assert_true(got == 0.0);
                continue;
            }
            /* Never overstates; understates by at most (sqrt 2 - 1)/2. */
            if (got > tru)
                fail_msg("cell (%d,%d): clearance %.9g > true %.9g", ix, iy, got, tru);
            if (got < tru - 0.5 * (sqrt(2.0) - 1.0) - 1e-5 * (1 + tru))
                fail_msg("cell (%d,%d): clearance %.9g far below true %.9g", ix, iy, got, tru);
            /* Exactly the EDT between centres, minus half a diagonal. */
            assert_float_equal(got + sqrt(0.5), sqrt((double)d2), 1e-5 * (1 + sqrt((double)d2)));
        }
}

static void test_clearance_random(void **state)
{
    static const int sizes[][2] = {{1, 1}, {1, 7}, {9, 1}, {2, 2}, {13, 7}, {31, 24}, {64, 5}};
    gadpp_rng r;
    (void)state;
    gadpp_rng_seed(&r, 31);
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        for (int t = 0; t < 4; t++) {
            gadpp_field f = make(sizes[s][0], sizes[s][1]);
            double p[4] = {0.0, 0.02, 0.2, 0.7};
            random_fill(&f, &r, p[t]);
            /* Some dynamic cells that the STATIC-only mask ignores. */
            for (int i = 0; i < f.width * f.height; i += 5)
                f.cells[i] |= GADPP_CELL_DYNAMIC;
            check_clearance(&f, GADPP_CELL_STATIC, t);
            check_clearance(&f, GADPP_CELL_OBSTACLE, 0);
        }
    }
}

static void test_clearance_known(void **state)
{
    gadpp_field f;
    size_t need;
    (void)state;
    /* A 21x21 grid with one blocked centre cell, 0.1 m cells. The centre
     * cell's right neighbour: D = 1 cell; the far corner: nearest is the
     * outside (D = 1 to the edge ring). */
    assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, 21, 21, GADPP_REAL(0.1), V(5, 5)), 0);
    gadpp_field_set(&f, 10, 10, GADPP_CELL_STATIC);
    need = gadpp_field_clearance_scratch_size(&f);
    assert_int_equal(gadpp_field_clearance(&f, GADPP_CELL_STATIC, dist_buf, 441, scratch_buf, need), 0);
    assert_float_equal(dist_buf[10 * 21 + 10], 0.0, 0.0);
    assert_float_equal(dist_buf[10 * 21 + 11], 0.1 * (1 - sqrt(0.5)), 1e-6);
    assert_float_equal(dist_buf[11 * 21 + 11], 0.1 * (sqrt(2.0) - sqrt(0.5)), 1e-6);
    assert_float_equal(dist_buf[10 * 21 + 14], 0.1 * (4 - sqrt(0.5)), 1e-6);
    assert_float_equal(dist_buf[0], 0.1 * (1 - sqrt(0.5)), 1e-6);
    assert_float_equal(dist_buf[5 * 21 + 5], 0.1 * (6 - sqrt(0.5)), 1e-6); /* edge ring at -1 */
    check_clearance(&f, GADPP_CELL_STATIC, 3);
}

static void test_clearance_errors(void **state)
{
    gadpp_field f = make(6, 4);
    size_t need = gadpp_field_clearance_scratch_size(&f);
    (void)state;
    assert_true(need >= 24 * sizeof(int32_t));
    assert_int_equal(gadpp_field_clearance(&f, 1, dist_buf, 23, scratch_buf, need), GADPP_ERR_NOSPC);
    assert_int_equal(gadpp_field_clearance(&f, 1, dist_buf, 24, scratch_buf, need - 1), GADPP_ERR_NOSPC);
    assert_int_equal(gadpp_field_clearance(&f, 1, NULL, 24, scratch_buf, need), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_clearance(&f, 1, dist_buf, 24, NULL, need), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_clearance(NULL, 1, dist_buf, 24, scratch_buf, need), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_clearance(&f, 1, dist_buf, 24, scratch_buf, need), 0);
}

/* Brute force, in cells: the gap between cell (ix, iy)'s square and the
 * nearest `mask` square or the grid's outside. */
static double ref_square_gap(const gadpp_field *f, int ix, int iy, uint8_t mask)
{
    double best = fmin(fmin(ix, f->width - 1 - ix), fmin(iy, f->height - 1 - iy));
    for (int y = 0; y < f->height; y++)
        for (int x = 0; x < f->width; x++)
            if (f->cells[y * f->width + x] & mask) {
                double gx = fmax(fabs((double)(x - ix)) - 1, 0), gy = fmax(fabs((double)(y - iy)) - 1, 0);
                best = fmin(best, sqrt(gx * gx + gy * gy));
            }
    return best;
}

static void test_inflate(void **state)
{
    gadpp_rng r;
    (void)state;
    gadpp_rng_seed(&r, 8);
    for (int t = 0; t < 12; t++) {
        gadpp_field f;
        double res = 0.05, radius = urand(&r, 0, 0.4);
        int w = 5 + (int)urand(&r, 0, 40), h = 5 + (int)urand(&r, 0, 30), got, blocked;
        assert_int_equal(gadpp_field_init(&f, cells, sizeof cells, w, h, (gadpp_real)res, V(-2, 1)), 0);
        random_fill(&f, &r, urand(&r, 0, 0.1));
        blocked = count_flag(&f, GADPP_CELL_STATIC);
        got = gadpp_field_inflate(&f, (gadpp_real)radius, GADPP_CELL_STATIC, GADPP_CELL_INFLATED);
        assert_true(got >= blocked);
        assert_int_equal(got, count_flag(&f, GADPP_CELL_INFLATED));
        for (int iy = 0; iy < h; iy++)
            for (int ix = 0; ix < w; ix++) {
                uint8_t c = gadpp_field_get(&f, ix, iy);
                double gap = ref_square_gap(&f, ix, iy, GADPP_CELL_STATIC) * res;
                if (c & GADPP_CELL_STATIC) {
                    assert_true(c & GADPP_CELL_INFLATED);
                    continue;
                }
                /* Exact both ways: unmarked keeps the radius from every
                 * point of the square, marked is closer (rounding aside). */
                if (fabs(gap - radius) < 1e-6)
                    continue;
                if (!(c & GADPP_CELL_INFLATED) && gap < radius)
                    fail_msg("cell (%d,%d) unmarked but its square is %g m from an obstacle, radius %g",
                             ix, iy, gap, radius);
                if ((c & GADPP_CELL_INFLATED) && gap > radius)
                    fail_msg("cell (%d,%d) marked but its square is %g m clear, radius %g",
                             ix, iy, gap, radius);
            }
        /* Again: nothing new. */
        assert_int_equal(gadpp_field_inflate(&f, (gadpp_real)radius, GADPP_CELL_STATIC,
                                             GADPP_CELL_INFLATED), 0);
    }
}

static void test_inflate_errors(void **state)
{
    gadpp_field f = make(8, 8);
    (void)state;
    assert_int_equal(gadpp_field_inflate(&f, -1, 1, 4), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_inflate(&f, (gadpp_real)NAN, 1, 4), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_inflate(&f, (gadpp_real)INFINITY, 1, 4), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_inflate(NULL, 1, 1, 4), GADPP_ERR_INVAL);
    /* A flag inside the mask would grow the obstacles while they are read. */
    assert_int_equal(gadpp_field_inflate(&f, 1, 1, 5), GADPP_ERR_INVAL);
    assert_int_equal(count_flag(&f, GADPP_CELL_ANY), 0);
    /* No flag: nothing to mark. */
    assert_int_equal(gadpp_field_inflate(&f, 1, 1, 0), 0);
    /* Radius 0 on an empty grid: the edge ring touches the edge, no closer. */
    assert_int_equal(gadpp_field_inflate(&f, 0, 1, 4), 0);
    /* Radius of one cell: the outer ring of cells is within it of the edge. */
    assert_int_equal(gadpp_field_inflate(&f, 1, 1, 4), 28);
    /* A gap equal to the radius is not closer than it: ring 2 stays free. */
    gadpp_field_clear(&f, GADPP_CELL_ANY);
    assert_int_equal(gadpp_field_inflate(&f, 2, 1, 4), 48);
    assert_int_equal(gadpp_field_get(&f, 1, 1), 4);
    assert_int_equal(gadpp_field_get(&f, 2, 2), 0);
    /* A radius beyond the grid marks every cell (and stays a finite loop). */
    gadpp_field_clear(&f, GADPP_CELL_ANY);
    assert_int_equal(gadpp_field_inflate(&f, (gadpp_real)1e30, 1, 4), 64);
    /* Radius 0: the obstacles themselves are flagged, interior ones too. */
    gadpp_field_clear(&f, GADPP_CELL_ANY);
    for (int y = 2; y <= 4; y++)
        for (int x = 2; x <= 4; x++)
            gadpp_field_set(&f, x, y, 1);
    assert_int_equal(gadpp_field_inflate(&f, 0, 1, 4), 9);
    assert_int_equal(gadpp_field_get(&f, 3, 3), 5);
    /* Half a cell: the ring around the block (gap 0, 16 cells) and the
     * edge ring (28) are marked, the cells between them not. */
    assert_int_equal(gadpp_field_inflate(&f, (gadpp_real)0.5, 1, 4), 44);
    assert_int_equal(gadpp_field_get(&f, 6, 6), 0);
    assert_int_equal(gadpp_field_get(&f, 1, 1), 4);
    assert_int_equal(gadpp_field_get(&f, 0, 0), 4);   /* the edge ring */
    assert_int_equal(gadpp_field_get(&f, 1, 5), 4);
}

/* ---- curves ---- */

static void test_curve_simple(void **state)
{
    gadpp_field f = make(20, 20);
    /* A wall x = 10, y in [5, 14]; free around its ends. */
    gadpp_vec2 line[2] = {{5.5, 9.5}, {15.5, 9.5}};
    gadpp_vec2 around[4] = {{5.5, 9.5}, {8, 22}, {13, 22}, {15.5, 9.5}};
    gadpp_vec2 bulge[4] = {{5.5, 16.5}, {8, 6}, {13, 6}, {15.5, 16.5}};
    gadpp_curve c;
    (void)state;
    for (int y = 5; y <= 14; y++)
        gadpp_field_set(&f, 10, y, GADPP_CELL_STATIC);
    c.ctrl = line;
    c.n_ctrl = 2;
    c.degree = 1;
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), GADPP_CELL_DYNAMIC), 1);
    /* Chord blocked, curve bends over the wall's top (peak y = 18.6). */
    c.ctrl = around;
    c.n_ctrl = 4;
    c.degree = 3;
    assert_int_equal(gadpp_field_segment_free(&f, around[0], around[3], GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 1);
    /* Chord y = 16.5 free, curve dips into the wall (lowest y = 8.6). */
    c.ctrl = bulge;
    assert_int_equal(gadpp_field_segment_free(&f, bulge[0], bulge[3], GADPP_CELL_OBSTACLE), 1);
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 0);
    /* A finer flattening sees the same dip. */
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(1e-4), GADPP_CELL_OBSTACLE), 0);
}

/* Random composite cubics: a curve called free has no sample deeper than
 * tol inside a blocked square; one with a sample deeper than that (plus the
 * slack) inside is called blocked. */
static void test_curve_random(void **state)
{
    gadpp_field f = make(24, 18);
    gadpp_rng r;
    gadpp_vec2 ctrl[10];
    gadpp_curve c;
    const double tol = 0.01;
    int nfree = 0, nblocked = 0;
    (void)state;
    gadpp_rng_seed(&r, 4242);
    random_fill(&f, &r, 0.04);
    c.ctrl = ctrl;
    c.n_ctrl = 10;
    c.degree = 3;
    for (int t = 0; t < 400; t++) {
        double deepest = -1.0;
        int got;
        for (int i = 0; i < 10; i++)
            ctrl[i] = V(urand(&r, 0.5, 23.5), urand(&r, 0.5, 17.5));
        if (t % 2) /* short curves, so that some are free */
            for (int i = 1; i < 10; i++)
                ctrl[i] = V((double)ctrl[0].x + urand(&r, -1.5, 1.5), (double)ctrl[0].y + urand(&r, -1.5, 1.5));
        got = gadpp_field_curve_free(&f, &c, (gadpp_real)tol, GADPP_CELL_OBSTACLE);
        assert_true(got == 0 || got == 1);
        for (int i = 0; i <= 3000; i++) {
            gadpp_vec2 p = gadpp_curve_eval(&c, (gadpp_real)(3.0 * i / 3000.0));
            double x = (double)p.x, y = (double)p.y;
            int ix = (int)floor(x), iy = (int)floor(y);
            double depth;
            if (!(gadpp_field_get(&f, ix, iy) & GADPP_CELL_OBSTACLE))
                continue;
            depth = fmin(fmin(x - ix, ix + 1 - x), fmin(y - iy, iy + 1 - y));
            if (ix < 0 || iy < 0 || ix >= f.width || iy >= f.height)
                depth = 1.0;
            deepest = fmax(deepest, depth);
        }
        if (got)
            assert_true(deepest <= tol * 1.01);
        if (deepest > tol * 1.01 + SLACK)
            assert_int_equal(got, 0);
        nfree += got;
        nblocked += !got;
    }
    assert_true(nfree > 20 && nblocked > 20);
}

static void test_curve_errors(void **state)
{
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[4] = {{1, 1}, {2, 3}, {4, 3}, {5, 1}};
    gadpp_curve c = {p, 4, 3};
    (void)state;
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), 1), 1);
    assert_int_equal(gadpp_field_curve_free(&f, &c, 0, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_curve_free(&f, &c, -1, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_curve_free(&f, &c, (gadpp_real)NAN, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_curve_free(&f, NULL, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    c.degree = 2; /* (4 - 1) % 2 != 0 */
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    c.degree = 0;
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    c.degree = 3;
    p[2].x = (gadpp_real)NAN;
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    /* A curve leaving the grid is blocked, not an error. */
    p[2].x = 40;
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), 1), 0);
}

/* One Bezier piece: the verdict is exactly gadpp_field_polyline_free of
 * the piece's flattening (its chords, the first point only as the start of
 * the first one), the test the planner ran itself before it called this.
 * Pieces of every size, on a cluttered field, many of them starting and
 * ending on grid lines or corners where the slack decides; and the
 * composite curve is the same over its one polyline. */
static gadpp_vec2 flat_buf[1 << 16];

static int flat_put(void *ctx, gadpp_vec2 p)
{
    int *n = (int *)ctx;
    if (*n >= (int)(sizeof flat_buf / sizeof flat_buf[0]))
        return -99;
    flat_buf[(*n)++] = p;
    return 0;
}

static void test_piece_is_polyline_of_flattening(void **state)
{
    static const int sizes[] = { 1, 2, 3, 4, 5, 8, 13, 30, GADPP_BEZIER_MAX_POINTS };
    gadpp_field f = make(24, 18);
    gadpp_rng r;
    gadpp_vec2 p[GADPP_BEZIER_MAX_POINTS];
    gadpp_curve c;
    int t, s, i, nfree = 0, nblocked = 0;
    (void)state;
    gadpp_rng_seed(&r, 99);
    random_fill(&f, &r, 0.05);
    for (t = 0; t < 300; t++)
        for (s = 0; s < (int)(sizeof sizes / sizeof sizes[0]); s++) {
            int n = sizes[s], m = 0, got, want;
            double x = urand(&r, 1, 23), y = urand(&r, 1, 17), w = t % 3 ? 2.0 : 8.0;
            for (i = 0; i < n; i++)
                p[i] = V(x + urand(&r, -w, w), y + urand(&r, -w, w));
            if (t % 4 == 0) /* end points on grid lines and corners */
                for (i = 0; i < n; i += n - 1 > 0 ? n - 1 : 1) {
                    p[i] = V(floor((double)p[i].x + 0.5), (t % 8) ? (double)p[i].y : floor((double)p[i].y));
                    if (n == 1)
                        break;
                }
            got = gadpp_field_piece_free(&f, p, n, GADPP_REAL(0.02), GADPP_CELL_OBSTACLE);
            assert_int_equal(gadpp_bezier_flatten(p, n, GADPP_REAL(0.02), 1, flat_put, &m), 0);
            want = gadpp_field_polyline_free(&f, flat_buf, m, GADPP_CELL_OBSTACLE);
            assert_int_equal(got, want);
            if (n > 1 && n <= 13) {
                /* three pieces of one curve: the same as its polyline */
                gadpp_vec2 q[3 * 12 + 1];
                int d = n - 1, k;
                for (k = 0; k <= 3 * d; k++)
                    q[k] = k <= d ? p[k] : V(x + urand(&r, -w, w), y + urand(&r, -w, w));
                c.ctrl = q;
                c.n_ctrl = 3 * d + 1;
                c.degree = d;
                m = gadpp_curve_flatten_to(&c, GADPP_REAL(0.02), flat_buf, (int)(sizeof flat_buf / sizeof flat_buf[0]));
                assert_true(m >= 4);
                assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.02), GADPP_CELL_OBSTACLE),
                                 gadpp_field_polyline_free(&f, flat_buf, m, GADPP_CELL_OBSTACLE));
            }
            nfree += got;
            nblocked += !got;
        }
    assert_true(nfree > 200 && nblocked > 200);
}

/* The piece test skips a subcurve whose box covers no blocked cell: on
 * sparse fields, where most boxes are free and many border a blocked cell
 * within the slack, the verdicts must still be exactly those of the
 * flattening's polyline. Cubics like the planner's, end points often on
 * grid lines, one to twenty cells long. */
static void test_piece_skip_agrees(void **state)
{
    static const double density[] = { 0.003, 0.01, 0.03 };
    gadpp_rng r;
    gadpp_vec2 p[4];
    int d, t, i, nfree = 0, nblocked = 0;
    (void)state;
    gadpp_rng_seed(&r, 1414);
    for (d = 0; d < 3; d++) {
        gadpp_field f = make(40, 30);
        random_fill(&f, &r, density[d]);
        for (t = 0; t < 1500; t++) {
            int m = 0, got, want;
            double len = urand(&r, 1, 20), x = urand(&r, 0.5, 39.5), y = urand(&r, 0.5, 29.5);
            double ux = urand(&r, -1, 1), uy = urand(&r, -1, 1), side = urand(&r, -0.3, 0.3);
            p[0] = V(x, y);
            p[3] = V(x + ux * len, y + uy * len);
            p[1] = V(x + ux * len / 3 - uy * side * len, y + uy * len / 3 + ux * side * len);
            p[2] = V(x + 2 * ux * len / 3 + uy * side * len, y + 2 * uy * len / 3 - ux * side * len);
            if (t % 3 == 0)
                for (i = 0; i < 4; i += 3)
                    p[i] = V(floor((double)p[i].x + 0.5), floor((double)p[i].y));
            got = gadpp_field_piece_free(&f, p, 4, GADPP_REAL(0.02), GADPP_CELL_OBSTACLE);
            assert_int_equal(gadpp_bezier_flatten(p, 4, GADPP_REAL(0.02), 1, flat_put, &m), 0);
            want = gadpp_field_polyline_free(&f, flat_buf, m, GADPP_CELL_OBSTACLE);
            assert_int_equal(got, want);
            nfree += got;
            nblocked += !got;
        }
    }
    assert_true(nfree > 500 && nblocked > 500);
}

/* The first point counts as the start of the first chord, not on its own:
 * a piece leaving a blocked square's corner diagonally, 84 EPS off it in x
 * and y (1e-5 cells in float; 119 EPS from the square, more than the
 * chord's slack), is free, although the point's own test, which widens by
 * its slack in x and y separately, calls the point blocked. */
static void test_piece_first_point(void **state)
{
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[2], one[1];
    gadpp_curve c;
    (void)state;
    gadpp_field_set(&f, 5, 5, GADPP_CELL_STATIC);
    /* The point's own slack is 16 EPS (1 + 5) = 96 EPS; the chord's,
     * reaching 6, is 112 EPS. */
    p[0] = V(5.0 - 84.0 * (double)GADPP_REAL_EPS, 5.0 - 84.0 * (double)GADPP_REAL_EPS);
    p[1] = V(6.0, 4.0);
    assert_int_equal(gadpp_field_segment_free(&f, p[0], p[0], GADPP_CELL_OBSTACLE), 0);
    assert_int_equal(gadpp_field_segment_free(&f, p[0], p[1], GADPP_CELL_OBSTACLE), 1);
    assert_int_equal(gadpp_field_polyline_free(&f, p, 2, GADPP_CELL_OBSTACLE), 1);
    assert_int_equal(gadpp_field_piece_free(&f, p, 2, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 1);
    c.ctrl = p;
    c.n_ctrl = 2;
    c.degree = 1;
    assert_int_equal(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 1);
    /* n == 1 is the point alone, as polyline_free's */
    assert_int_equal(gadpp_field_piece_free(&f, p, 1, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 0);
    one[0] = V(2.5, 2.5);
    assert_int_equal(gadpp_field_piece_free(&f, one, 1, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 1);
    one[0] = V(12.5, 2.5);
    assert_int_equal(gadpp_field_piece_free(&f, one, 1, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 0);
    /* a piece into the square is blocked, from either end */
    p[1] = V(5.5, 5.5);
    assert_int_equal(gadpp_field_piece_free(&f, p, 2, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 0);
    p[0] = V(5.5, 5.5);
    p[1] = V(2.5, 2.5);
    assert_int_equal(gadpp_field_piece_free(&f, p, 2, GADPP_REAL(0.01), GADPP_CELL_OBSTACLE), 0);
}

static void test_piece_errors(void **state)
{
    gadpp_field f = make(10, 10);
    gadpp_vec2 p[GADPP_BEZIER_MAX_POINTS + 1];
    int i;
    (void)state;
    for (i = 0; i <= GADPP_BEZIER_MAX_POINTS; i++)
        p[i] = V(1 + 0.1 * i, 1 + 0.05 * i);
    assert_int_equal(gadpp_field_piece_free(&f, p, 4, GADPP_REAL(0.01), 1), 1);
    assert_int_equal(gadpp_field_piece_free(&f, NULL, 4, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(NULL, p, 4, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(&f, p, 0, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(&f, p, -3, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(&f, p, GADPP_BEZIER_MAX_POINTS + 1, GADPP_REAL(0.01), 1),
                     GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(&f, p, GADPP_BEZIER_MAX_POINTS, GADPP_REAL(0.01), 1), 1);
    assert_int_equal(gadpp_field_piece_free(&f, p, 4, 0, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(&f, p, 4, -1, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(&f, p, 4, (gadpp_real)NAN, 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_field_piece_free(&f, p, 1, (gadpp_real)INFINITY, 1), GADPP_ERR_INVAL);
    p[2].y = (gadpp_real)NAN;
    assert_int_equal(gadpp_field_piece_free(&f, p, 4, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
    p[0].x = (gadpp_real)INFINITY;
    assert_int_equal(gadpp_field_piece_free(&f, p, 1, GADPP_REAL(0.01), 1), GADPP_ERR_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_get_set_clear),
        cmocka_unit_test(test_cell_of_and_center),
        cmocka_unit_test(test_polygon_square),
        cmocka_unit_test(test_polygon_winding_same),
        cmocka_unit_test(test_polygon_thin),
        cmocka_unit_test(test_polygon_concave),
        cmocka_unit_test(test_polygon_partly_outside),
        cmocka_unit_test(test_polygon_random),
        cmocka_unit_test(test_polygon_errors),
        cmocka_unit_test(test_circle),
        cmocka_unit_test(test_circle_errors),
        cmocka_unit_test(test_segment_corner_gap),
        cmocka_unit_test(test_segment_edges_and_points),
        cmocka_unit_test(test_segment_thin_wall),
        cmocka_unit_test(test_segment_random),
        cmocka_unit_test(test_segment_scaled),
        cmocka_unit_test(test_segment_rounding),
        cmocka_unit_test(test_polyline),
        cmocka_unit_test(test_clearance_random),
        cmocka_unit_test(test_clearance_known),
        cmocka_unit_test(test_clearance_errors),
        cmocka_unit_test(test_inflate),
        cmocka_unit_test(test_inflate_errors),
        cmocka_unit_test(test_curve_simple),
        cmocka_unit_test(test_curve_random),
        cmocka_unit_test(test_curve_errors),
        cmocka_unit_test(test_piece_is_polyline_of_flattening),
        cmocka_unit_test(test_piece_skip_agrees),
        cmocka_unit_test(test_piece_first_point),
        cmocka_unit_test(test_piece_errors),
        cmocka_unit_test(test_segment_throughput),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
