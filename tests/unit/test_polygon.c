/* test_polygon.c - segment crossing, the simple-polygon check and ear
 * clipping (gadpp_host/polygon.h), shared by the map loader, the base
 * station and the robot's world. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp_host/polygon.h>

#define MAXV 16

static const gadpp_map_point *P(double x, double y)
{
    static gadpp_map_point ring[8];
    static int next;
    gadpp_map_point *p = &ring[next++ % 8];
    p->x = x;
    p->y = y;
    return p;
}

static void test_segments_cross(void **state)
{
    (void)state;
    assert_int_equal(gadpp_polygon_segments_cross(P(0, 0), P(2, 2), P(0, 2), P(2, 0)), 1);
    assert_int_equal(gadpp_polygon_segments_cross(P(0, 0), P(1, 1), P(0, 2), P(2, 0)), 0); /* end touches */
    assert_int_equal(gadpp_polygon_segments_cross(P(0, 0), P(2, 0), P(1, 0), P(3, 0)), 0); /* overlap */
    assert_int_equal(gadpp_polygon_segments_cross(P(0, 0), P(1, 0), P(0, 1), P(1, 1)), 0); /* apart */
    assert_int_equal(gadpp_polygon_segments_cross(P(0, 0), P(2, 0), P(1, -1), P(1, 1)), 1);
}

static int check(const gadpp_map_point *p, int n, gadpp_polygon_where *w)
{
    memset(w, 0x55, sizeof *w);
    return gadpp_polygon_check(p, n, w);
}

static void test_check_simple_and_faults(void **state)
{
    gadpp_map_point sq[4] = { { 0, 0 }, { 2, 0 }, { 2, 2 }, { 0, 2 } };
    gadpp_map_point cw[4] = { { 0, 0 }, { 0, 2 }, { 2, 2 }, { 2, 0 } };
    gadpp_map_point bow[4] = { { 0, 0 }, { 2, 2 }, { 2, 0 }, { 0, 2 } };
    /* Two squares meeting at (2, 2), drawn as one outline. */
    gadpp_map_point kiss[8] = { { 0, 0 }, { 2, 0 }, { 2, 2 }, { 4, 2 }, { 4, 4 }, { 2, 4 }, { 2, 2 }, { 0, 2 } };
    /* A spike: up to (2, 6) and straight back down to (2, 5). */
    gadpp_map_point spike[7] = { { 0, 0 }, { 4, 0 }, { 4, 4 }, { 2, 4 }, { 2, 6 }, { 2, 5 }, { 0, 4 } };
    gadpp_map_point rep[4] = { { 0, 0 }, { 2, 0 }, { 2, 0 }, { 0, 2 } };
    gadpp_map_point nan[3] = { { 0, 0 }, { NAN, 0 }, { 0, 2 } };
    gadpp_polygon_where w;
    (void)state;
    assert_int_equal(check(sq, 4, &w), 1);
    assert_int_equal(w.fault, GADPP_POLYGON_SIMPLE);
    assert_int_equal(check(cw, 4, &w), 1);
    assert_int_equal(gadpp_polygon_check(sq, 4, NULL), 1);

    assert_int_equal(check(bow, 4, &w), 0);
    assert_int_equal(w.fault, GADPP_POLYGON_CROSS);
    assert_int_equal(w.edge_a, 0);
    assert_int_equal(w.edge_b, 2);
    assert_int_equal(gadpp_polygon_check(bow, 4, NULL), 0);

    assert_int_equal(check(kiss, 8, &w), 0);
    assert_int_equal(w.fault, GADPP_POLYGON_TOUCH);
    assert_int_equal(w.edge_a, 1);          /* (2,0)-(2,2) */
    assert_int_equal(w.edge_b, 5);          /* (2,4)-(2,2) */

    assert_int_equal(check(spike, 7, &w), 0);
    assert_int_equal(w.fault, GADPP_POLYGON_TOUCH);
    assert_int_equal(w.edge_a, 3);          /* (2,4)-(2,6) */
    assert_int_equal(w.edge_b, 5);          /* (2,5)-(0,4) starts on it */

    assert_int_equal(check(rep, 4, &w), 0);
    assert_int_equal(w.fault, GADPP_POLYGON_REPEAT);
    assert_int_equal(w.edge_a, 1);
    assert_int_equal(check(nan, 3, &w), 0);
    assert_int_equal(w.fault, GADPP_POLYGON_NOT_FINITE);
    assert_int_equal(w.edge_a, 1);
    assert_int_equal(check(sq, 2, &w), 0);
    assert_int_equal(w.fault, GADPP_POLYGON_SHORT);
    assert_int_equal(check(NULL, 4, &w), 0);
    assert_int_equal(w.fault, GADPP_POLYGON_SHORT);

    assert_string_equal(gadpp_polygon_fault_str(GADPP_POLYGON_CROSS), "two edges cross");
    assert_non_null(strstr(gadpp_polygon_fault_str(GADPP_POLYGON_TOUCH), "touch"));
    assert_string_equal(gadpp_polygon_fault_str((gadpp_polygon_fault)99), "unknown fault");
}

static double tri_area2(const gadpp_map_point *p, const int *t)
{
    gadpp_map_point v[3] = { p[t[0]], p[t[1]], p[t[2]] };
    return gadpp_polygon_area2(v, 3);
}

/* Triangulates and checks what every result must satisfy: at most n - 2
 * triangles, each counter-clockwise with a positive area, areas adding up
 * to the polygon's. Returns the count. */
static int cut(const gadpp_map_point *p, int n, int *tri)
{
    int work[MAXV], made, t;
    double sum = 0;
    made = gadpp_polygon_triangulate(p, n, work, tri);
    assert_true(made >= 0 && made <= n - 2);
    for (t = 0; t < made; t++) {
        double a = tri_area2(p, &tri[3 * t]);
        assert_true(a > 0);
        sum += a;
    }
    assert_true(fabs(sum - fabs(gadpp_polygon_area2(p, n))) < 1e-9);
    return made;
}

/* Point in the union of the triangles (boundaries included). */
static int covered(const gadpp_map_point *p, const int *tri, int made, double x, double y)
{
    int t, k;
    for (t = 0; t < made; t++) {
        int in = 1;
        for (k = 0; k < 3; k++) {
            const gadpp_map_point *a = &p[tri[3 * t + k]], *b = &p[tri[3 * t + (k + 1) % 3]];
            if ((b->x - a->x) * (y - a->y) - (b->y - a->y) * (x - a->x) < 0)
                in = 0;
        }
        if (in)
            return 1;
    }
    return 0;
}

static void test_triangulate_concave_both_windings(void **state)
{
    /* A U: 6 x 6 with a 2 x 4 notch from the top. */
    gadpp_map_point u[8] = { { 0, 0 }, { 6, 0 }, { 6, 6 }, { 4, 6 }, { 4, 2 }, { 2, 2 }, { 2, 6 }, { 0, 6 } };
    gadpp_map_point r[8];
    int tri[3 * MAXV], rtri[3 * MAXV], made, rmade, i;
    (void)state;
    assert_int_equal(gadpp_polygon_check(u, 8, NULL), 1);
    made = cut(u, 8, tri);
    assert_int_equal(made, 6);
    assert_true(fabs(gadpp_polygon_area2(u, 8) - 2 * 28.0) < 1e-12);
    assert_false(covered(u, tri, made, 3, 4));       /* in the notch */
    assert_true(covered(u, tri, made, 1, 4));        /* in the left arm */
    assert_true(covered(u, tri, made, 5, 5));        /* in the right arm */
    assert_true(covered(u, tri, made, 3, 1));        /* in the floor */
    /* Clockwise input: the same triangles, as indices of the reversed list. */
    for (i = 0; i < 8; i++)
        r[i] = u[7 - i];
    rmade = cut(r, 8, rtri);
    assert_int_equal(rmade, made);
    for (i = 0; i < 3 * made; i++)
        assert_int_equal(7 - rtri[i], tri[i]);
}

static void test_triangulate_collinear_vertices(void **state)
{
    /* A 2 x 2 square with a vertex in the middle of every side, and a
     * triangle with two extra vertices on its base. */
    gadpp_map_point sq[8] = { { 0, 0 }, { 1, 0 }, { 2, 0 }, { 2, 1 }, { 2, 2 }, { 1, 2 }, { 0, 2 }, { 0, 1 } };
    gadpp_map_point base[5] = { { 0, 0 }, { 1, 0 }, { 2, 0 }, { 3, 0 }, { 1.5, 2 } };
    gadpp_map_point flat[3] = { { 0, 0 }, { 1, 1 }, { 2, 2 } };
    int tri[3 * MAXV], made;
    (void)state;
    /* Collinear vertices are allowed: the polygon is simple. */
    assert_int_equal(gadpp_polygon_check(sq, 8, NULL), 1);
    assert_int_equal(gadpp_polygon_check(base, 5, NULL), 1);
    /* cut() asserts every triangle has a positive area: a collinear vertex
     * never becomes the tip of a flat one. */
    made = cut(sq, 8, tri);
    assert_true(made >= 2);
    assert_true(covered(sq, tri, made, 1, 1));
    assert_true(covered(sq, tri, made, 0.1, 1.9));
    assert_true(covered(sq, tri, made, 1.9, 0.1));
    assert_false(covered(sq, tri, made, 2.1, 1));
    /* The base's inner vertices fan out to the apex: 3 triangles, none flat. */
    assert_int_equal(cut(base, 5, tri), 3);
    /* Three vertices on one line: no interior, no triangle. */
    assert_int_equal(gadpp_polygon_check(flat, 3, NULL), 1);
    assert_int_equal(cut(flat, 3, tri), 0);
}

static void test_triangulate_bad_arguments(void **state)
{
    gadpp_map_point sq[4] = { { 0, 0 }, { 2, 0 }, { 2, 2 }, { 0, 2 } };
    int work[4], tri[6];
    (void)state;
    assert_int_equal(gadpp_polygon_triangulate(sq, 2, work, tri), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_polygon_triangulate(NULL, 4, work, tri), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_polygon_triangulate(sq, 4, NULL, tri), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_polygon_triangulate(sq, 4, work, NULL), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_polygon_triangulate(sq, 4, work, tri), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_segments_cross),
        cmocka_unit_test(test_check_simple_and_faults),
        cmocka_unit_test(test_triangulate_concave_both_windings),
        cmocka_unit_test(test_triangulate_collinear_vertices),
        cmocka_unit_test(test_triangulate_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
