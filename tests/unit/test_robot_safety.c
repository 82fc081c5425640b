/* test_robot_safety.c - the robot's safety rule (robot/safety.h) on its
 * own: hand-made tracks and a map of one wall, no physics, checked for the
 * decision it takes and why. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "../../robot/safety.h"

/* The map: a wall across y = WALL_Y from x = 0 to 100, or none. */
static double wall_y = 1e9;

static double wall_ray(void *ctx, double x0, double y0, double x1, double y1)
{
    double f;
    (void)ctx;
    if ((y0 - wall_y) * (y1 - wall_y) > 0 || y0 == y1)
        return 1.0;
    f = (wall_y - y0) / (y1 - y0);
    {
        double x = x0 + f * (x1 - x0);
        return x >= 0 && x <= 100 ? f : 1.0;
    }
}

static robot_safety S;

static void rule(double vmax)
{
    robot_safety_config k;
    char err[200];
    memset(&k, 0, sizeof k);
    k.max_speed = vmax;
    assert_int_equal(robot_safety_init(&S, &k, err, sizeof err), 0);
}

static robot_track disc(double x, double y, double vx, double vy, double r)
{
    robot_track t;
    memset(&t, 0, sizeof t);
    t.x = x;
    t.y = y;
    t.vx = vx;
    t.vy = vy;
    t.radius = r;
    return t;
}

static double cap(double x, double y, double heading, double v, const robot_track *t, int n,
                  robot_hazard *h)
{
    robot_safety_input in;
    in.pose.x = x;
    in.pose.y = y;
    in.pose.heading = heading;
    in.v = v;
    in.tracks = t;
    in.n_tracks = n;
    in.ray = wall_ray;
    in.ray_ctx = NULL;
    return robot_safety_cap(&S, &in, h);
}

/* Nothing around: full speed. A wall ahead: the speed that stops the robot
 * its margin short of it. */
static void test_free_and_static(void **state)
{
    robot_hazard h;
    double c;
    (void)state;
    wall_y = 1e9;
    rule(2.0);
    assert_true(cap(0, 0, (3.14159265358979323846 / 2), 2.0, NULL, 0, &h) == 2.0);
    assert_int_equal(h, ROBOT_HAZARD_NONE);
    wall_y = 2.0; /* 2 m ahead, 1.7 m from the disc's front */
    c = cap(10, 0, (3.14159265358979323846 / 2), 2.0, NULL, 0, &h);
    assert_int_equal(h, ROBOT_HAZARD_STATIC);
    assert_true(fabs(c - sqrt(2 * 1.0 * (1.7 - 0.25))) < 0.02);
    /* the same wall behind the robot does not matter */
    assert_true(cap(10, 0, -(3.14159265358979323846 / 2), 2.0, NULL, 0, &h) == 2.0);
    wall_y = 1e9;
}

/* A disc about to cross the robot's way where driving on would meet it:
 * stop (or back off). Once it has passed and is heading away, the robot
 * goes on (its clearance grows with the disc's speed, so it waits until
 * the disc is well clear). */
static void test_crossing_mover_holds_then_goes(void **state)
{
    robot_hazard h;
    robot_track t;
    double c;
    int went = 0, k;
    (void)state;
    rule(2.0);
    t = disc(3.5, -2.5, 0, 1.0, 0.5);
    c = cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_true(c <= 0.0);
    assert_true(h == ROBOT_HAZARD_MOVING || h == ROBOT_HAZARD_BACKOFF);
    for (k = 0; k < 200 && !went; k++) {
        t.y += 0.05;
        c = cap(0, 0, 0, 0.0, &t, 1, &h);
        went = h == ROBOT_HAZARD_NONE;
    }
    print_message("crossing: went with the disc at y = %.2f (k = %d)\n", t.y, k);
    assert_true(went);
    /* not before the disc's rear is past the robot's line */
    assert_true(t.y > 0.5);
    assert_true(k > 10);
    assert_true(c == 2.0);
}

/* A mover behind a wall is out of sight and no threat; the same in the
 * open is. */
static void test_out_of_sight(void **state)
{
    robot_hazard h;
    robot_track t = disc(10, 3, 0, -1.0, 0.5);
    (void)state;
    rule(2.0);
    wall_y = 1.5;
    cap(10, 0, 0, 1.0, &t, 1, &h);
    assert_true(h == ROBOT_HAZARD_NONE || h == ROBOT_HAZARD_STATIC);
    wall_y = 1e9;
    rule(2.0);
    cap(10, 0, 0, 1.0, &t, 1, &h);
    assert_true(h == ROBOT_HAZARD_MOVING || h == ROBOT_HAZARD_ESCAPE || h == ROBOT_HAZARD_BACKOFF);
}

/* Uncertainty is room: the same track, old and vague, keeps the robot
 * further away than fresh and exact. */
static void test_uncertainty_widens(void **state)
{
    robot_hazard h;
    robot_track t = disc(4.0, 1.6, 0, 0, 0.4);
    (void)state;
    rule(2.0);
    cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_int_equal(h, ROBOT_HAZARD_NONE); /* passes a parked disc 1.6 m aside */
    t.vel_sigma = 1.5;
    t.pos_sigma = 0.3;
    t.age = 1.0;
    rule(2.0);
    cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_int_equal(h, ROBOT_HAZARD_MOVING);
}

/* A velocity the track cannot tell from standing still (under twice its
 * sigma) is none: a parked block whose filter reads 0.45 m/s of noise does
 * not keep the robot from passing 2 m beside it; the same track moving at
 * 1.5 m/s towards the route does. */
static void test_insignificant_velocity_is_none(void **state)
{
    robot_hazard h;
    robot_track t = disc(5.0, 2.6, 0.3, -0.34, 0.3);
    (void)state;
    t.vel_sigma = 0.3;
    rule(2.0);
    cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_int_equal(h, ROBOT_HAZARD_NONE);
    t.vx = 0;
    t.vy = -1.5;
    rule(2.0);
    cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_true(h != ROBOT_HAZARD_NONE);
}

/* A capsule (a long face) beside the route is as far as its face, not as
 * near as a disc round it would be. */
static void test_capsule_is_a_face(void **state)
{
    robot_hazard h;
    robot_track t = disc(4.0, 2.5, 0, 0, 0.1);
    (void)state;
    t.hx = 3.0; /* a face 6 m long along x, 2.5 m beside the route */
    rule(2.0);
    cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_int_equal(h, ROBOT_HAZARD_NONE);
    t.hx = 0;
    t.radius = 3.04; /* the disc round that face */
    rule(2.0);
    cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_int_equal(h, ROBOT_HAZARD_MOVING);
}

/* A face standing right ahead and a mover behind that reaches the robot
 * only if it turns or speeds up: stopping meets nothing on anyone's
 * course, driving on meets the face for certain. The rule stops; the
 * widening for turns alone would have sent it into the face. */
static void test_no_escape_into_a_standing_face(void **state)
{
    robot_hazard h;
    robot_track t[2];
    double c;
    (void)state;
    rule(2.0);
    t[0] = disc(2.2, 0, 0, 0, 0.1);
    t[0].hy = 3.0; /* a face across the route 2.2 m ahead */
    t[1] = disc(-7.0, 0, 1.5, 0, 1.0); /* 1.5 m/s, from behind */
    c = cap(0, 0, 0, 1.5, t, 2, &h);
    assert_int_equal(h, ROBOT_HAZARD_MOVING);
    assert_true(c <= 0.0);
}

/* A mover coming head-on at a robot that cannot stop clear of it: the rule
 * manoeuvres (drives on past or backs off) rather than stand in its way. */
static void test_head_on_manoeuvres(void **state)
{
    robot_hazard h;
    robot_track t = disc(4.0, 0, -1.5, 0, 0.8);
    (void)state;
    rule(2.0);
    cap(0, 0, 0, 0.0, &t, 1, &h);
    assert_true(h == ROBOT_HAZARD_BACKOFF || h == ROBOT_HAZARD_ESCAPE);
}

/* Whatever else it decides, the robot does not drive into what stands in
 * its way now: a face that appeared 1.5 m ahead caps the speed to stop
 * short of it, and touching it, only backing away is free. */
static void test_never_into_what_stands_ahead(void **state)
{
    robot_hazard h;
    robot_track t = disc(1.5, 0, 0, 0, 0.05);
    double c;
    (void)state;
    t.hy = 2.0;
    rule(2.0);
    c = cap(0, 0, 0, 2.0, &t, 1, &h);
    assert_true(c <= sqrt(2 * 1.0 * fmax(0.0, 1.5 - 0.3 - 0.05 - 0.25)) + 0.05);
    assert_true(h != ROBOT_HAZARD_NONE);
    rule(2.0);
    c = cap(1.16, 0, 0, 0.0, &t, 1, &h); /* touching */
    assert_true(c <= 0.0);
}

static void test_off_and_config(void **state)
{
    robot_hazard h;
    robot_track t = disc(1.0, 0, 0, 0, 0.5);
    robot_safety_config k;
    char err[200];
    (void)state;
    memset(&k, 0, sizeof k);
    k.off = 1;
    k.max_speed = 1.5;
    assert_int_equal(robot_safety_init(&S, &k, err, sizeof err), 0);
    assert_true(cap(0, 0, 0, 1.0, &t, 1, &h) == 1.5);
    assert_int_equal(h, ROBOT_HAZARD_NONE);
    k.off = 0;
    k.margin = -1;
    assert_int_equal(robot_safety_init(&S, &k, err, sizeof err), -1);
    assert_non_null(strstr(err, "margin"));
    k.margin = 0;
    k.spread = NAN;
    assert_int_equal(robot_safety_init(&S, &k, err, sizeof err), -1);
    assert_non_null(strstr(err, "spread"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_and_static),
        cmocka_unit_test(test_crossing_mover_holds_then_goes),
        cmocka_unit_test(test_out_of_sight),
        cmocka_unit_test(test_uncertainty_widens),
        cmocka_unit_test(test_insignificant_velocity_is_none),
        cmocka_unit_test(test_capsule_is_a_face),
        cmocka_unit_test(test_no_escape_into_a_standing_face),
        cmocka_unit_test(test_head_on_manoeuvres),
        cmocka_unit_test(test_never_into_what_stands_ahead),
        cmocka_unit_test(test_off_and_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
