/*
 * test_bs_replan.c - when the base station replans and when a new plan
 * replaces the current one: blocked paths, threats from moving obstacles,
 * obstacles that leave, throttling, periodic replans, robot progress, and
 * the hysteresis that keeps two equal detours from flip-flopping.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "../../basestation/replan.h"

#define S 1000000LL

static bs_replan R;
static double PX[256], PY[256];

static void init_replan(void)
{
    bs_replan_config c;
    memset(&c, 0, sizeof c);
    c.robot_radius = 0.5;
    c.robot_speed = 2.0;
    assert_int_equal(bs_replan_init(&R, &c), 0);
}

/* A polyline through the given corners, resampled every 0.5 m. */
static bs_path make_path(const double *cx, const double *cy, int nc)
{
    bs_path p;
    int n = 0;
    for (int k = 0; k + 1 < nc; k++) {
        double len = hypot(cx[k + 1] - cx[k], cy[k + 1] - cy[k]);
        int steps = (int)ceil(len / 0.5);
        for (int i = 0; i < steps; i++) {
            PX[n] = cx[k] + (cx[k + 1] - cx[k]) * i / steps;
            PY[n] = cy[k] + (cy[k + 1] - cy[k]) * i / steps;
            n++;
        }
    }
    PX[n] = cx[nc - 1];
    PY[n] = cy[nc - 1];
    n++;
    p.x = PX;
    p.y = PY;
    p.n = n;
    p.goal_x = cx[nc - 1];
    p.goal_y = cy[nc - 1];
    return p;
}

static bs_obstacle disc(uint32_t uid, double x, double y, double r, double vx, double vy)
{
    bs_obstacle o;
    memset(&o, 0, sizeof o);
    o.uid = uid;
    o.shape.kind = BS_SHAPE_DISC;
    o.shape.x = x;
    o.shape.y = y;
    o.shape.radius = r;
    o.vx = vx;
    o.vy = vy;
    o.n_tracks = 1;
    return o;
}

static void test_config(void **state)
{
    bs_replan_config c;
    (void)state;
    memset(&c, 0, sizeof c);
    assert_int_equal(bs_replan_init(&R, &c), -1);           /* radius and speed required */
    c.robot_radius = 0.3;
    assert_int_equal(bs_replan_init(&R, &c), -1);
    c.robot_speed = 1;
    c.accept_ratio = 1.5;
    assert_int_equal(bs_replan_init(&R, &c), -1);
    c.accept_ratio = 0;
    c.periodic_s = NAN;
    assert_int_equal(bs_replan_init(&R, &c), -1);
    c.periodic_s = 0;
    assert_int_equal(bs_replan_init(&R, &c), 0);
    assert_true(R.cfg.periodic_s == 5 && R.cfg.accept_ratio == 0.02);
    assert_int_equal(bs_replan_init(&R, NULL), -1);
    assert_string_equal(bs_replan_reason_name(BS_REPLAN_CLEARED), "cleared");
    assert_string_equal(bs_replan_reason_name((bs_replan_reason)42), "unknown");
}

static void test_no_plan_then_throttled(void **state)
{
    (void)state;
    init_replan();
    assert_int_equal(bs_replan_decide(&R, NULL, 1, 1, 19, 10, NULL, 0, NULL, 0, 0), BS_REPLAN_NO_PLAN);
    assert_int_equal(R.status, BS_PATH_NONE);
    /* Still nothing 0.1 s later: the retry waits for retry_interval_s. */
    assert_int_equal(bs_replan_decide(&R, NULL, 1, 1, 19, 10, NULL, 0, NULL, 0, S / 10), BS_REPLAN_NONE);
    assert_int_equal(R.n_throttled, 1);
    assert_int_equal(bs_replan_decide(&R, NULL, 1, 1, 19, 10, NULL, 0, NULL, 0, S / 4), BS_REPLAN_NO_PLAN);
    assert_int_equal(bs_replan_accept(&R, BS_PATH_NONE, 0, 30), 1);
}

static void test_replan_when_blocked(void **state)
{
    double cx[2] = { 0, 20 }, cy[2] = { 10, 10 };
    bs_path p;
    bs_obstacle o[2];
    (void)state;
    init_replan();
    p = make_path(cx, cy, 2);
    bs_replan_new_path(&R);
    o[0] = disc(1, 10, 20, 1, 0, 0);                         /* far away */
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, o, 1, NULL, 0, 0), BS_REPLAN_PERIODIC);
    assert_int_equal(R.status, BS_PATH_CLEAR);
    /* An alerted obstacle appears on the path ahead: replan at once, though
     * the last attempt was only 0.3 s ago. */
    o[1] = disc(2, 10, 10.8, 1, 0, 0);
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, o, 2, NULL, 0, 3 * S / 10), BS_REPLAN_BLOCKED);
    assert_int_equal(R.status, BS_PATH_BLOCKED);
    assert_int_equal(R.culprit_uid, 2);
    /* Whatever the new plan's length, a blocked path is replaced. */
    assert_int_equal(bs_replan_accept(&R, R.status, 20, 45), 1);
    /* Still blocked 0.1 s later (the planner failed): retried only after
     * the retry interval. */
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, o, 2, NULL, 0, 4 * S / 10), BS_REPLAN_NONE);
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, o, 2, NULL, 0, 6 * S / 10), BS_REPLAN_BLOCKED);
    /* Behind the robot it no longer matters. */
    R.progress = 0;
    assert_int_equal(bs_replan_decide(&R, &p, 15, 10, 20, 10, o, 2, NULL, 0, 7 * S / 10), BS_REPLAN_NONE);
    assert_int_equal(R.status, BS_PATH_CLEAR);
}

static void test_threat_from_moving_obstacle(void **state)
{
    double cx[2] = { 0, 20 }, cy[2] = { 10, 10 };
    bs_path p;
    bs_obstacle o;
    (void)state;
    init_replan();
    p = make_path(cx, cy, 2);
    bs_replan_new_path(&R);
    bs_replan_decide(&R, &p, 0, 10, 20, 10, NULL, 0, NULL, 0, 0);      /* periodic, at t = 0 */
    /* 4 m below the path, heading for it at 1 m/s: not blocking now, but
     * it will be there before the robot has passed. */
    o = disc(5, 12, 5, 1, 0, 1);
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, &o, 1, NULL, 0, 2 * S), BS_REPLAN_THREAT);
    assert_int_equal(R.status, BS_PATH_THREATENED);
    assert_int_equal(bs_replan_accept(&R, R.status, 20, 25), 1);
    /* The same obstacle moving away is no threat. */
    o.vy = -1;
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, &o, 1, NULL, 0, 3 * S), BS_REPLAN_NONE);
    assert_int_equal(R.status, BS_PATH_CLEAR);
    /* A threat is not urgent: within min_interval of the last attempt it
     * waits. */
    o.vy = 1;
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, &o, 1, NULL, 0, 2 * S + S / 2), BS_REPLAN_NONE);
}

static void test_replan_when_blocker_leaves(void **state)
{
    /* The current path bends around an obstacle at (10, 10.5); the straight
     * way is 20 m, the detour 21.5 m. */
    double cx[3] = { 0, 10, 20 }, cy[3] = { 10, 14, 10 };
    bs_path p;
    bs_obstacle o = disc(9, 10, 10.5, 2, 0, 0), gone;
    double rem;
    (void)state;
    init_replan();
    p = make_path(cx, cy, 3);
    bs_replan_new_path(&R);
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, &o, 1, NULL, 0, 0), BS_REPLAN_PERIODIC);
    assert_int_equal(R.status, BS_PATH_CLEAR);
    /* It disappears; the world hands it over as removed. Within the
     * throttle it is remembered, then acted on. */
    gone = o;
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, NULL, 0, &gone, 1, S / 2), BS_REPLAN_NONE);
    assert_int_equal(R.cleared_pending, 1);
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, NULL, 0, NULL, 0, S), BS_REPLAN_CLEARED);
    assert_int_equal(R.cleared_pending, 0);
    rem = bs_replan_remaining(&R, &p, 0, 10);
    assert_float_equal(rem, 2 * hypot(10, 4), 1e-9);
    /* The straight plan is shorter by more than the margin: adopted. */
    assert_int_equal(bs_replan_accept(&R, R.status, rem, 20.0), 1);

    /* An obstacle removed far from the path is no reason to replan. */
    bs_replan_new_path(&R);
    gone = disc(10, 10, 30, 1, 0, 0);
    assert_int_equal(bs_replan_decide(&R, &p, 0, 10, 20, 10, NULL, 0, &gone, 1, 3 * S), BS_REPLAN_NONE);
    assert_int_equal(R.cleared_pending, 0);
}

static void test_no_flip_flop_between_equal_detours(void **state)
{
    /* An obstacle in the middle; the way above and the way below are the
     * same length. The GA's answers alternate between them, each a little
     * noisy; none may replace the current one. */
    double up_x[3] = { 0, 10, 20 }, up_y[3] = { 10, 13, 10 };
    bs_path p;
    bs_obstacle o = disc(1, 10, 10, 1.5, 0, 0);
    int switches = 0;
    double detour = 2 * hypot(10, 3);
    (void)state;
    init_replan();
    p = make_path(up_x, up_y, 3);
    bs_replan_new_path(&R);
    for (int k = 0; k < 40; k++) {
        int64_t now = (int64_t)k * 6 * S;
        bs_replan_reason why = bs_replan_decide(&R, &p, 0, 10, 20, 10, &o, 1, NULL, 0, now);
        double noise = ((k * 7919) % 11 - 5) * 0.02;       /* +-0.1 m */
        assert_int_equal(why, BS_REPLAN_PERIODIC);
        assert_int_equal(R.status, BS_PATH_CLEAR);
        if (bs_replan_accept(&R, R.status, bs_replan_remaining(&R, &p, 0, 10), detour + noise))
            switches++;
    }
    assert_int_equal(switches, 0);
    /* A clearly shorter way (the obstacle shrank) still gets through. */
    assert_int_equal(bs_replan_accept(&R, BS_PATH_CLEAR, detour, detour - 1.0), 1);
    assert_int_equal(bs_replan_accept(&R, BS_PATH_CLEAR, detour, detour * 0.99), 0);
    assert_int_equal(bs_replan_accept(&R, BS_PATH_CLEAR, detour, NAN), 0);
}

static void test_periodic_and_off_path(void **state)
{
    double cx[2] = { 0, 20 }, cy[2] = { 10, 10 };
    bs_path p;
    (void)state;
    init_replan();
    p = make_path(cx, cy, 2);
    bs_replan_new_path(&R);
    assert_int_equal(bs_replan_decide(&R, &p, 1, 10, 20, 10, NULL, 0, NULL, 0, 0), BS_REPLAN_PERIODIC);
    assert_int_equal(bs_replan_decide(&R, &p, 2, 10, 20, 10, NULL, 0, NULL, 0, 4 * S), BS_REPLAN_NONE);
    assert_int_equal(bs_replan_decide(&R, &p, 3, 10, 20, 10, NULL, 0, NULL, 0, 5 * S), BS_REPLAN_PERIODIC);
    /* The robot has been pushed 3 m off its path. */
    assert_int_equal(bs_replan_decide(&R, &p, 8, 13, 20, 10, NULL, 0, NULL, 0, 7 * S), BS_REPLAN_OFF_PATH);
    assert_int_equal(R.status, BS_PATH_OFF);
    assert_int_equal(bs_replan_accept(&R, R.status, 12, 40), 1);
    /* A new goal makes the path useless at once. */
    assert_int_equal(bs_replan_decide(&R, &p, 8, 10, 5, 5, NULL, 0, NULL, 0, 7 * S + S / 2), BS_REPLAN_OFF_PATH);
    assert_true(R.n_reason[BS_REPLAN_PERIODIC] == 2 && R.n_reason[BS_REPLAN_OFF_PATH] == 2);
}

static void test_progress_tracking(void **state)
{
    /* A U: out along y = 0, back along y = 3. The robot on the way out must
     * not be mistaken for the way back, 3 m away. */
    double cx[4] = { 0, 10, 10, 0 }, cy[4] = { 0, 0, 3, 3 };
    bs_path p;
    double d, rem_a, rem_b;
    (void)state;
    init_replan();
    p = make_path(cx, cy, 4);
    bs_replan_new_path(&R);
    d = bs_replan_track(&R, &p, 2, 0.1);
    assert_float_equal(d, 0.1, 1e-9);
    rem_a = bs_replan_remaining(&R, &p, 2, 0.1);
    assert_float_equal(rem_a, 8 + 3 + 10 + 0.1, 1e-9);
    bs_replan_track(&R, &p, 6, 0);
    rem_b = bs_replan_remaining(&R, &p, 6, 0);
    assert_true(rem_b < rem_a);
    /* Round the bend and back: progress moves on. */
    bs_replan_track(&R, &p, 10, 1.5);
    bs_replan_track(&R, &p, 7, 3);
    assert_float_equal(bs_replan_remaining(&R, &p, 7, 3), 7, 1e-9);
    /* A single point path (robot at its goal). */
    p.n = 1;
    PX[0] = 3;
    PY[0] = 4;
    assert_float_equal(bs_replan_track(&R, &p, 0, 0), 5, 1e-9);
    assert_float_equal(bs_replan_remaining(&R, &p, 0, 0), 5, 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_no_plan_then_throttled),
        cmocka_unit_test(test_replan_when_blocked),
        cmocka_unit_test(test_threat_from_moving_obstacle),
        cmocka_unit_test(test_replan_when_blocker_leaves),
        cmocka_unit_test(test_no_flip_flop_between_equal_detours),
        cmocka_unit_test(test_periodic_and_off_path),
        cmocka_unit_test(test_progress_tracking),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
