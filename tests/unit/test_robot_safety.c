/* test_robot_safety.c - the safety rule (robot/safety.c) on hand-made
 * tracks and static geometry given by callbacks: no Box2D, no world.
 * The robot stands at the origin facing +x unless a test says otherwise;
 * radius 0.3 m, 2 m/s, 1 m/s^2. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../../robot/safety.h"

/* The static map as the tests see it: open everywhere, or a wall at
 * `ahead` metres in front, and sight lines blocked or clear. */
typedef struct geo {
    double ahead;   /* free distance along the heading; < 0: open */
    int sight;      /* what the sight callback answers */
    int sight_calls;
} geo;

static double free_along(void *ctx, double dir, double range)
{
    const geo *g = ctx;
    /* only the heading (dir ~ 0) meets the wall; behind is open */
    if (g->ahead >= 0 && cos(dir) > 0.5)
        return g->ahead < range ? g->ahead : range;
    return range;
}

static int sight(void *ctx, double x0, double y0, double x1, double y1)
{
    geo *g = ctx;
    (void)x0, (void)y0, (void)x1, (void)y1;
    g->sight_calls++;
    return g->sight;
}

static void init_rule(robot_safety *s)
{
    robot_safety_config k;
    char err[200];
    memset(&k, 0, sizeof k);
    k.radius = 0.3;
    k.max_speed = 2.0;
    k.max_accel = 1.0;
    assert_int_equal(robot_safety_init(s, &k, err, sizeof err), 0);
}

static robot_track track(int source, double x, double y, double vx, double vy, double r)
{
    robot_track t;
    memset(&t, 0, sizeof t);
    t.id = 1;
    t.source = source;
    t.x = x;
    t.y = y;
    t.vx = vx;
    t.vy = vy;
    t.radius = r;
    return t;
}

/* One step of the rule for a robot at (0, 0) heading +x at speed v, time t. */
static double step(robot_safety *s, geo *g, const robot_track *tr, int n, double v, double t,
                   robot_hazard *why)
{
    robot_safety_input in;
    memset(&in, 0, sizeof in);
    in.heading = 0;
    in.v = v;
    in.t = t;
    in.tracks = tr;
    in.n_tracks = n;
    in.free_along = free_along;
    in.sight = sight;
    in.ctx = g;
    return robot_safety_cap(s, &in, why);
}

/* A disc crossing 8 m ahead, 3 m off the route at 1.5 m/s, timed to meet a
 * robot going on at 2 m/s: the rule holds (cap 0, MOVING: braking now keeps
 * it clear); the same disc going the other way, away from the route, lets
 * it drive at full speed. */
static void test_crossing_mover_makes_it_hold(void **state)
{
    robot_safety s;
    geo g = {-1, 1, 0};
    robot_hazard why;
    robot_track toward = track(ROBOT_TRACK_SCAN, 8, -3, 0, 1.5, 0.5);
    robot_track away = track(ROBOT_TRACK_SCAN, 8, -3, 0, -1.5, 0.5);
    double cap;
    (void)state;
    init_rule(&s);
    cap = step(&s, &g, &toward, 1, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_MOVING);
    assert_true(cap == 0.0);
    assert_int_equal(s.mode, ROBOT_SAFETY_HOLD);
    init_rule(&s);
    cap = step(&s, &g, &away, 1, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_NONE);
    assert_true(cap == 2.0);
    /* No tracks at all: free too (the rule needs something to fear). */
    cap = step(&s, &g, NULL, 0, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_NONE);
}

/* A disc coming head-on at a robot standing still: holding is hit as surely
 * as going on, so the rule backs off (negative cap) or dashes (ESCAPE, full
 * speed); never MOVING. With a wall right behind (backing impossible) and
 * ahead open, it dashes or holds, never backs into the wall. */
static void test_head_on_backs_off_or_dashes(void **state)
{
    robot_safety s;
    geo g = {-1, 1, 0};
    robot_hazard why;
    robot_track t = track(ROBOT_TRACK_SCAN, 3.0, 0, -1.5, 0, 0.5);
    double cap;
    (void)state;
    init_rule(&s);
    cap = step(&s, &g, &t, 1, 0.0, 0, &why);
    print_message("head-on: hazard %d cap %.2f\n", (int)why, cap);
    assert_true(why == ROBOT_HAZARD_BACKOFF || why == ROBOT_HAZARD_ESCAPE);
    if (why == ROBOT_HAZARD_BACKOFF) {
        assert_true(cap < -0.05);
        assert_true(cap >= -2.0);
    } else {
        assert_true(cap == 2.0);
    }
    /* The manoeuvre is kept at the next step (hysteresis), the disc closer. */
    t.x = 3.0 - 1.5 / 60;
    {
        robot_hazard again;
        step(&s, &g, &t, 1, 0.0, 1.0 / 60, &again);
        assert_int_equal(again, why);
    }
}

/* A disc standing 1.8 m to the side of the point where the robot would
 * stop: an exact or a fresh track is clear of it, the same track seen 5 s
 * ago is not (vel_sigma times the age widens it past the gap), and with
 * the uncertainty switched off (sigmas < 0) the old one is clear again. */
static void test_sigma_growing_with_age_is_more_cautious(void **state)
{
    robot_safety s, off;
    robot_safety_config k;
    geo g = {-1, 1, 0};
    robot_hazard fresh_why, old_why, exact_why, off_why;
    robot_track t = track(ROBOT_TRACK_NET, 3.0, 1.8, 0, 0, 0.5);
    char err[200];
    (void)state;
    t.pos_sigma = 0.1;
    t.vel_sigma = 0.05;
    t.t = 10.0;
    init_rule(&s);
    step(&s, &g, &t, 1, 2.0, 10.0, &fresh_why);
    init_rule(&s);
    step(&s, &g, &t, 1, 2.0, 15.0, &old_why);
    print_message("sigma: fresh hazard %d, 5 s old hazard %d\n", (int)fresh_why, (int)old_why);
    assert_int_equal(fresh_why, ROBOT_HAZARD_NONE);
    assert_int_equal(old_why, ROBOT_HAZARD_MOVING);
    /* An exact track of the same disc, as old: nothing to widen. */
    {
        robot_track e = t;
        e.pos_sigma = e.vel_sigma = 0;
        init_rule(&s);
        step(&s, &g, &e, 1, 2.0, 15.0, &exact_why);
        assert_int_equal(exact_why, ROBOT_HAZARD_NONE);
    }
    memset(&k, 0, sizeof k);
    k.radius = 0.3;
    k.max_speed = 2.0;
    k.max_accel = 1.0;
    k.sigmas = -1;
    assert_int_equal(robot_safety_init(&off, &k, err, sizeof err), 0);
    assert_true(off.cfg.sigmas == 0.0);
    step(&off, &g, &t, 1, 2.0, 15.0, &off_why);
    assert_int_equal(off_why, ROBOT_HAZARD_NONE);
}

/* A network track is where its mover was when it was seen: the rule brings
 * it to now at its velocity. A disc sighted 2 s ago at (3, -6) coming up at
 * 1.5 m/s is at (3, -3) now and crosses the route where a robot going on at
 * 2 m/s would stop: a hazard. The same sighting taken as of now (age 0)
 * would still be 6 m off the route, past the horizon: none. Spread and
 * sigmas off, so that only the position counts. */
static void test_old_sighting_extrapolated_to_now(void **state)
{
    robot_safety s;
    robot_safety_config k;
    geo g = {-1, 1, 0};
    robot_hazard old_why, now_why;
    robot_track t = track(ROBOT_TRACK_NET, 3, -6, 0, 1.5, 0.5);
    char err[200];
    (void)state;
    memset(&k, 0, sizeof k);
    k.radius = 0.3;
    k.max_speed = 2.0;
    k.max_accel = 1.0;
    k.spread = -1;
    k.sigmas = -1;
    t.t = 8.0;
    assert_int_equal(robot_safety_init(&s, &k, err, sizeof err), 0);
    step(&s, &g, &t, 1, 2.0, 10.0, &old_why);
    assert_int_equal(robot_safety_init(&s, &k, err, sizeof err), 0);
    step(&s, &g, &t, 1, 2.0, 8.0, &now_why);
    print_message("extrapolated: sighted 2 s ago hazard %d, as of now %d\n", (int)old_why,
                  (int)now_why);
    assert_true(old_why == ROBOT_HAZARD_MOVING || old_why == ROBOT_HAZARD_ESCAPE ||
                old_why == ROBOT_HAZARD_BACKOFF);
    assert_int_equal(now_why, ROBOT_HAZARD_NONE);
}

/* The crossing disc of the first test as a network track behind a wall
 * (the sight callback says every line to it is blocked): ignored. As a
 * scan track it is in sight by construction (no sight line is even cast),
 * and as a network track in the open it makes the robot hold. */
static void test_net_track_behind_a_wall_is_ignored(void **state)
{
    robot_safety s;
    geo g = {-1, 0, 0};
    robot_hazard why;
    robot_track t = track(ROBOT_TRACK_NET, 8, -3, 0, 1.5, 0.5);
    double cap;
    (void)state;
    init_rule(&s);
    cap = step(&s, &g, &t, 1, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_NONE);
    assert_true(cap == 2.0);
    assert_int_equal(g.sight_calls, 3); /* centre and both sides */
    assert_int_equal(s.n_seen, 0);

    t.source = ROBOT_TRACK_SCAN;
    g.sight_calls = 0;
    init_rule(&s);
    step(&s, &g, &t, 1, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_MOVING);
    assert_int_equal(g.sight_calls, 0);
    assert_int_equal(s.n_seen, 1);

    t.source = ROBOT_TRACK_NET;
    g.sight = 1;
    init_rule(&s);
    step(&s, &g, &t, 1, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_MOVING);
}

/* A robot standing still 0.15 m inside the margin of a disc that stands
 * still behind it: every manoeuvre starts with the same negative gap, and
 * holding would win the tie for good. The rule drives on (ESCAPE, full
 * speed), away from the disc, until the robot, accelerating and braking at
 * 1 m/s^2 as the rule says, has left the clearance; it never backs off
 * into it. */
static void test_stationary_robot_in_a_margin_escapes(void **state)
{
    robot_safety s;
    geo g = {-1, 1, 0};
    robot_hazard why;
    /* clearance 0.3 + 0.5 + 0.25 = 1.05 m; centres 0.9 m apart */
    robot_track t = track(ROBOT_TRACK_SCAN, -0.9, 0, 0, 0, 0.5);
    double cap, x = 0, v = 0;
    int i;
    (void)state;
    init_rule(&s);
    cap = step(&s, &g, &t, 1, 0.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_ESCAPE);
    assert_true(cap == 2.0);
    /* Drive it forward at what the rule allows: the disc falls behind. */
    for (i = 0; i < 240; i++) {
        double target = fmax(cap, 0.0), dv = 1.0 / 60;
        v += target > v + dv ? dv : target < v - dv ? -dv : target - v;
        x += v / 60;
        t.x = -0.9 - x; /* the robot stays at the origin in its frame */
        cap = step(&s, &g, &t, 1, v, i / 60.0, &why);
        assert_true(why != ROBOT_HAZARD_BACKOFF);
    }
    print_message("margin: after 4 s %.2f m from the disc (clearance 1.05 m), hazard %d\n",
                  0.9 + x, (int)why);
    assert_true(0.9 + x > 1.05);
}

/* A wall 1 m ahead caps the speed to stop the margin short of it; a NULL
 * free_along (a caller's bug) holds rather than guessing. */
static void test_static_cap_and_no_geometry(void **state)
{
    robot_safety s;
    geo g = {1.0, 1, 0};
    robot_hazard why;
    robot_safety_input in;
    double cap;
    (void)state;
    init_rule(&s);
    cap = step(&s, &g, NULL, 0, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_STATIC);
    assert_true(fabs(cap - sqrt(2 * 1.0 * (1.0 - 0.25))) < 1e-12);
    memset(&in, 0, sizeof in);
    cap = robot_safety_cap(&s, &in, &why);
    assert_true(cap == 0.0);
    assert_int_equal(why, ROBOT_HAZARD_STATIC);
}

/* A track with a NaN or a negative sigma is skipped, never arithmetic. */
static void test_bad_tracks_skipped(void **state)
{
    robot_safety s;
    geo g = {-1, 1, 0};
    robot_hazard why;
    robot_track t[2];
    double cap;
    (void)state;
    t[0] = track(ROBOT_TRACK_SCAN, 4, -3, 0, 1.5, 0.5);
    t[0].x = NAN;
    t[1] = track(ROBOT_TRACK_SCAN, 4, -3, 0, 1.5, 0.5);
    t[1].pos_sigma = -1;
    init_rule(&s);
    cap = step(&s, &g, t, 2, 2.0, 0, &why);
    assert_int_equal(why, ROBOT_HAZARD_NONE);
    assert_true(cap == 2.0);
    assert_int_equal(s.n_seen, 0);
}

static void test_bad_config_rejected(void **state)
{
    robot_safety s;
    robot_safety_config k;
    char err[200];
    struct {
        const char *name;
        double *field, value;
    } bad[] = {{"radius", &k.radius, -0.3},       {"max_speed", &k.max_speed, NAN},
               {"max_accel", &k.max_accel, 1e9},  {"margin", &k.margin, INFINITY},
               {"horizon", &k.horizon, -1},       {"spread", &k.spread, 1000},
               {"sigmas", &k.sigmas, NAN}};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memset(&k, 0, sizeof k);
        *bad[i].field = bad[i].value;
        err[0] = '\0';
        assert_int_equal(robot_safety_init(&s, &k, err, sizeof err), -1);
        assert_non_null(strstr(err, bad[i].name));
    }
    /* zeros are the defaults */
    assert_int_equal(robot_safety_init(&s, NULL, err, sizeof err), 0);
    assert_true(s.cfg.radius == 0.3 && s.cfg.max_speed == 1.0 && s.cfg.margin == 0.25 &&
                s.cfg.spread == 1.0 && s.cfg.sigmas == 2.0);
    assert_int_equal(s.mode, ROBOT_SAFETY_FREE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crossing_mover_makes_it_hold),
        cmocka_unit_test(test_head_on_backs_off_or_dashes),
        cmocka_unit_test(test_sigma_growing_with_age_is_more_cautious),
        cmocka_unit_test(test_old_sighting_extrapolated_to_now),
        cmocka_unit_test(test_net_track_behind_a_wall_is_ignored),
        cmocka_unit_test(test_stationary_robot_in_a_margin_escapes),
        cmocka_unit_test(test_static_cap_and_no_geometry),
        cmocka_unit_test(test_bad_tracks_skipped),
        cmocka_unit_test(test_bad_config_rejected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
