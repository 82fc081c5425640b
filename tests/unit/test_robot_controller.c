/* test_robot_controller.c - pure pursuit, limits and path switching of the
 * robot's controller, on an exact unicycle (no physics, no Box2D). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "../../robot/controller.h"

#define DT (1.0 / 60.0)

/* What a run measured. */
typedef struct run {
    int arrived;
    double t;
    double err_max, err_mean;
    double v_max, omega_max, dv_max, dhead_max;
    robot_pose end;
} run;

static void integrate(robot_pose *p, double v, double w)
{
    p->x += v * cos(p->heading) * DT;
    p->y += v * sin(p->heading) * DT;
    p->heading = robot_wrap_angle(p->heading + w * DT);
}

/* Drives until arrival or t_max; heading-command steps are measured only
 * from t_from on (a turn in place at the start legitimately sweeps). */
static run drive(robot_ctrl *c, robot_pose *p, double t_max, double t_from)
{
    run r;
    double prev_v = c->v, prev_h = 0, sum = 0;
    long n = 0;
    int have_h = 0;
    memset(&r, 0, sizeof r);
    for (r.t = 0; r.t < t_max; r.t += DT) {
        robot_cmd k = robot_ctrl_update(c, *p, 1e9, DT);
        if (k.state == ROBOT_CTRL_ARRIVED) {
            r.arrived = 1;
            break;
        }
        assert_int_equal(k.state, ROBOT_CTRL_TRACKING);
        if (k.cross_track > r.err_max)
            r.err_max = k.cross_track;
        sum += k.cross_track;
        n++;
        r.v_max = fmax(r.v_max, k.v);
        r.omega_max = fmax(r.omega_max, fabs(k.omega));
        r.dv_max = fmax(r.dv_max, fabs(k.v - prev_v));
        if (r.t >= t_from) {
            if (have_h)
                r.dhead_max = fmax(r.dhead_max, fabs(robot_wrap_angle(k.heading_cmd - prev_h)));
            have_h = 1;
            prev_h = k.heading_cmd;
        }
        prev_v = k.v;
        integrate(p, k.v, k.omega);
    }
    r.err_mean = n ? sum / (double)n : 0;
    r.end = *p;
    return r;
}

static robot_ctrl_config cfg2(void)
{
    robot_ctrl_config k;
    memset(&k, 0, sizeof k);
    k.max_speed = 2.0;
    k.max_accel = 1.0;
    k.max_turn = 2.0;
    return k;
}

static void test_config_defaults_and_errors(void **state)
{
    robot_ctrl c;
    robot_ctrl_config k;
    char err[200];
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, NULL, err, sizeof err), 0);
    assert_true(c.cfg.max_speed == 1.0 && c.cfg.lookahead_min == 0.6);
    assert_int_equal(c.plan_id, -1);
    robot_ctrl_free(&c);

    memset(&k, 0, sizeof k);
    k.max_accel = -1;
    assert_int_equal(robot_ctrl_init(&c, &k, err, sizeof err), -1);
    assert_non_null(strstr(err, "max_accel"));
    k.max_accel = NAN;
    assert_int_equal(robot_ctrl_init(&c, &k, err, sizeof err), -1);
    assert_non_null(strstr(err, "max_accel"));
    k.max_accel = 0;
    k.turn_in_place = 4.0; /* more than pi: no heading error would stop it */
    assert_int_equal(robot_ctrl_init(&c, &k, err, sizeof err), -1);
    assert_non_null(strstr(err, "turn_in_place"));
}

/* A straight 10 m path from rest: arrives within goal_tol, never leaves the
 * line by more than 1 cm (bound asserted), respects every limit. */
static void test_straight_path(void **state)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, 0};
    double x[2] = {0, 10}, y[2] = {0, 0};
    run r;
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 2, 1, p), 0);
    r = drive(&c, &p, 30, 0);
    assert_true(r.arrived);
    assert_true(hypot(r.end.x - 10, r.end.y) <= c.cfg.goal_tol);
    assert_true(r.err_max < 0.01);
    assert_true(r.v_max <= 2.0 + 1e-9);
    assert_true(r.dv_max <= 1.0 * DT + 1e-9);
    /* 10 m at 2 m/s with 1 m/s^2 ramps: 7 s plus the creep at the end */
    assert_true(r.t > 6.5 && r.t < 9.0);
    robot_ctrl_free(&c);
}

/* Drives `x, y` with cfg2 from rest at the origin facing +x; the run must
 * arrive within 40 s and keep to the turn-rate and acceleration limits. */
static run drive_cfg2(const double *x, const double *y, int n, int64_t plan)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, 0};
    run r;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, n, plan, p), 0);
    r = drive(&c, &p, 40, 0);
    assert_true(r.arrived);
    assert_true(r.omega_max <= 2.0 + 1e-9);
    assert_true(r.dv_max <= 1.0 * DT + 1e-9);
    robot_ctrl_free(&c);
    return r;
}

/* A quarter circle of radius 5 m flattened to 1 cm chords, then a straight
 * leg: mean tracking error under 3 cm, max under 10 cm (pure pursuit cuts a
 * curve by about L^2 / (2 R) at worst, here ~0.15 m before the speed limit of
 * the turn rate slows the lookahead). */
static void test_curved_path_bounded_error(void **state)
{
    static double x[200], y[200];
    int i, n = 0;
    run r;
    (void)state;
    for (i = 0; i <= 150; i++) {
        double a = -ROBOT_PI / 2 + (ROBOT_PI / 2) * i / 150.0;
        x[n] = 5 * cos(a);
        y[n] = 5 + 5 * sin(a);
        n++;
    }
    x[n] = 5;
    y[n] = 12;
    n++;
    r = drive_cfg2(x, y, n, 7);
    print_message("curve: tracking error mean %.4f m, max %.4f m, %.2f s\n", r.err_mean,
                  r.err_max, r.t);
    assert_true(r.err_mean < 0.03);
    assert_true(r.err_max < 0.10);
}

/* A hairpin: 6 m straight, a half circle of radius 0.6 m, 6 m back. At
 * 2 m/s and 2 rad/s the robot turns on a 1 m radius, so it must have slowed
 * to 1.2 m/s by the bend or it swings wide by half a metre: the speed ahead
 * of a bend follows a braking curve down to max_turn x radius, and the
 * tracking error stays under 10 cm. */
static void test_slows_before_a_tight_bend(void **state)
{
    static double x[400], y[400];
    int i, n = 0;
    run r;
    (void)state;
    for (i = 0; i <= 120; i++) {
        x[n] = 0.05 * i;
        y[n++] = 0;
    }
    for (i = 1; i < 60; i++) {
        double a = -ROBOT_PI / 2 + ROBOT_PI * i / 60.0;
        x[n] = 6 + 0.6 * cos(a);
        y[n++] = 0.6 + 0.6 * sin(a);
    }
    for (i = 0; i <= 120; i++) {
        x[n] = 6 - 0.05 * i;
        y[n++] = 1.2;
    }
    r = drive_cfg2(x, y, n, 9);
    print_message("hairpin: tracking error mean %.4f m, max %.4f m, %.2f s, top %.2f m/s\n",
                  r.err_mean, r.err_max, r.t, r.v_max);
    assert_true(r.err_max < 0.10);
    assert_true(r.v_max > 1.9);     /* it still drives the straights at full speed */
}

/* Facing away from the path, the robot turns in place first (no forward
 * speed while the heading error exceeds turn_in_place) and still arrives. */
static void test_turns_in_place_when_facing_away(void **state)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, ROBOT_PI};
    double x[2] = {0, 5}, y[2] = {0, 0};
    robot_cmd cmd;
    run r;
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 2, 1, p), 0);
    cmd = robot_ctrl_update(&c, p, 1e9, DT);
    assert_true(cmd.v == 0.0);
    assert_true(fabs(cmd.omega) == 2.0);
    r = drive(&c, &p, 30, 0);
    assert_true(r.arrived);
    robot_ctrl_free(&c);
}

/* A newer path arriving mid-drive, 0.8 m to the side, planned from where
 * the robot was 1 s ago: with blending the heading command never steps by
 * more than 0.03 rad per 1/60 s; taking the new path cold (the old one
 * dropped first, so there is nothing to blend from) steps by more than
 * 0.2 rad at once, so the bound is a real test of the blend. */
static double switch_jump(int abrupt, double *err_after)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, 0};
    double ax[2] = {0, 20}, ay[2] = {0, 0};
    double bx[2] = {2, 20}, by[2] = {0.8, 0.8};
    double t, prev = 0, jump = 0;
    run r;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, ax, ay, 2, 1, p), 0);
    for (t = 0; t < 3.0; t += DT) {
        robot_cmd cmd = robot_ctrl_update(&c, p, 1e9, DT);
        prev = cmd.heading_cmd;
        integrate(&p, cmd.v, cmd.omega);
    }
    assert_true(p.x > 3.0);
    if (abrupt)
        robot_ctrl_clear_path(&c);
    assert_int_equal(robot_ctrl_set_path(&c, bx, by, 2, 2, p), 0);
    assert_int_equal(c.plan_id, 2);
    for (t = 0; t < 3.0; t += DT) {
        robot_cmd cmd = robot_ctrl_update(&c, p, 1e9, DT);
        jump = fmax(jump, fabs(robot_wrap_angle(cmd.heading_cmd - prev)));
        prev = cmd.heading_cmd;
        integrate(&p, cmd.v, cmd.omega);
    }
    r = drive(&c, &p, 30, 0);
    assert_true(r.arrived);
    assert_true(fabs(r.end.y - 0.8) < 0.05);
    *err_after = r.err_max;
    robot_ctrl_free(&c);
    return jump;
}

static void test_switch_mid_drive_is_smooth(void **state)
{
    double e1, e2;
    double smooth = switch_jump(0, &e1); /* the default blend, 0.5 s */
    double abrupt = switch_jump(1, &e2);
    (void)state;
    print_message("path switch: heading-command step %.4f rad blended, %.4f rad abrupt\n",
                  smooth, abrupt);
    assert_true(smooth < 0.03);
    assert_true(abrupt > 0.2);
    /* after the switch settles the robot is on the new path */
    assert_true(e1 < 0.05);
}

/* A polyline with a right-angle corner: the robot cuts the inside of the
 * corner, where the nearest path point jumps from one leg to the other;
 * progress is rate-limited so the heading command still moves by less than
 * 0.06 rad per step (0.2 rad without the limit), and the cut stays under
 * 0.35 m. */
static void test_corner_keeps_heading_command_continuous(void **state)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, 0};
    double x[3] = {0, 8, 8}, y[3] = {0, 0, 8};
    run r;
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 3, 1, p), 0);
    r = drive(&c, &p, 30, 0.1);
    print_message("corner: heading-command step max %.4f rad, cut %.3f m\n", r.dhead_max,
                  r.err_max);
    assert_true(r.arrived);
    assert_true(r.dhead_max < 0.06);
    assert_true(r.err_max < 0.35);
    robot_ctrl_free(&c);
}

/* A new path pointing back the way the robot came: the bearing offset is
 * nearly pi, and the blend stretches so the heading command turns no faster
 * than max_turn (2 rad/s = 0.033 rad per step), where a 0.5 s smoothstep
 * over pi would step by 0.16 rad. */
static void test_reversal_switch_is_rate_limited(void **state)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, 0};
    double ax[2] = {0, 20}, ay[2] = {0, 0}, bx[2] = {0, 0}, by[2] = {0.2, 0.2};
    double t, prev = 0, jump = 0;
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, ax, ay, 2, 1, p), 0);
    for (t = 0; t < 3.0; t += DT) {
        robot_cmd cmd = robot_ctrl_update(&c, p, 1e9, DT);
        prev = cmd.heading_cmd;
        integrate(&p, cmd.v, cmd.omega);
    }
    bx[0] = p.x;
    assert_int_equal(robot_ctrl_set_path(&c, bx, by, 2, 2, p), 0);
    assert_true(fabs(c.off_h) > 2.8);
    for (t = 0; t < 4.0; t += DT) {
        robot_cmd cmd = robot_ctrl_update(&c, p, 1e9, DT);
        jump = fmax(jump, fabs(robot_wrap_angle(cmd.heading_cmd - prev)));
        prev = cmd.heading_cmd;
        integrate(&p, cmd.v, cmd.omega);
    }
    print_message("reversal: heading-command step max %.4f rad\n", jump);
    assert_true(jump <= 2.0 * DT + 0.005);
    robot_ctrl_free(&c);
}

/* A path that doubles back: the robot starts beyond the plane of the last
 * segment (which points back towards its side), and must still follow the
 * whole U, not head for the end point across the middle. */
static void test_doubling_back_path(void **state)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, 0};
    double x[4] = {0, 10, 10, 2}, y[4] = {0, 0, 4, 4};
    run r;
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 4, 1, p), 0);
    r = drive(&c, &p, 40, 0);
    print_message("doubling back: arrived %d in %.2f s, cut %.3f m\n", r.arrived, r.t, r.err_max);
    assert_true(r.arrived);
    assert_true(r.t > 10.0); /* 22 m at 2 m/s, not the 4.5 m straight across */
    assert_true(r.err_max < 0.6);
    robot_ctrl_free(&c);
}

/* Unusable polylines are refused and the path in use is kept. */
static void test_bad_paths_keep_the_old_one(void **state)
{
    robot_ctrl c;
    robot_pose p = {0, 0, 0};
    double x[3] = {0, 5, 10}, y[3] = {0, 0, 0};
    double nx[3] = {0, NAN, 2}, dup[3] = {1, 1, 1};
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, NULL, NULL, 0), 0);
    /* no path yet: the robot brakes and reports NO_PATH */
    assert_int_equal(robot_ctrl_update(&c, p, 1e9, DT).state, ROBOT_CTRL_NO_PATH);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 1, 3, p), -1);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 3, 3, p), 0);
    assert_int_equal(robot_ctrl_set_path(&c, nx, y, 3, 4, p), -1);
    assert_int_equal(robot_ctrl_set_path(&c, dup, dup, 3, 5, p), -1);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, ROBOT_PATH_MAX_POINTS + 1, 6, p), -1);
    assert_int_equal(c.plan_id, 3);
    assert_int_equal(c.n, 3);
    assert_true(c.px[2] == 10.0);
    robot_ctrl_clear_path(&c);
    assert_int_equal(c.plan_id, -1);
    assert_int_equal(robot_ctrl_update(&c, p, 1e9, DT).state, ROBOT_CTRL_NO_PATH);
    robot_ctrl_free(&c);
}

/* The safety cap: braking at no more than max_accel to a stop, holding,
 * then resuming to arrival once the cap is lifted. */
static void test_speed_cap_brakes_and_resumes(void **state)
{
    robot_ctrl c;
    robot_ctrl_config k = cfg2();
    robot_pose p = {0, 0, 0};
    double x[2] = {0, 20}, y[2] = {0, 0}, t, prev;
    robot_cmd cmd;
    run r;
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, &k, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 2, 1, p), 0);
    for (t = 0; t < 2.0; t += DT) {
        cmd = robot_ctrl_update(&c, p, 1e9, DT);
        integrate(&p, cmd.v, cmd.omega);
    }
    prev = cmd.v;
    assert_true(prev > 1.9);
    for (t = 0; t < 3.0; t += DT) {
        cmd = robot_ctrl_update(&c, p, 0.0, DT);
        assert_true(prev - cmd.v <= 1.0 * DT + 1e-9);
        prev = cmd.v;
        integrate(&p, cmd.v, cmd.omega);
    }
    assert_true(cmd.v == 0.0);
    assert_int_equal(cmd.state, ROBOT_CTRL_TRACKING);
    r = drive(&c, &p, 30, 0);
    assert_true(r.arrived);
    robot_ctrl_free(&c);
}

/* Projection onto the path, and the angle helper. */
static void test_project_and_wrap(void **state)
{
    robot_ctrl c;
    robot_pose p = {0, 0, 0};
    double x[3] = {0, 4, 4}, y[3] = {0, 0, 4}, s;
    (void)state;
    assert_int_equal(robot_ctrl_init(&c, NULL, NULL, 0), 0);
    assert_true(isinf(robot_ctrl_project(&c, 1, 1, 0, 10, &s)));
    assert_int_equal(robot_ctrl_set_path(&c, x, y, 3, 1, p), 0);
    assert_true(fabs(robot_ctrl_project(&c, 2, 1, 0, 8, &s) - 1.0) < 1e-12);
    assert_true(fabs(s - 2.0) < 1e-12);
    assert_true(fabs(robot_ctrl_project(&c, 5, 3, 0, 8, &s) - 1.0) < 1e-12);
    assert_true(fabs(s - 7.0) < 1e-12);
    /* limited to the first 3 m: the closest point is the limit */
    assert_true(fabs(robot_ctrl_project(&c, 5, 3, 0, 3, &s) - hypot(2, 3)) < 1e-12);
    assert_true(fabs(robot_wrap_angle(3 * ROBOT_PI / 2) + ROBOT_PI / 2) < 1e-12);
    assert_true(fabs(robot_wrap_angle(-3 * ROBOT_PI / 2) - ROBOT_PI / 2) < 1e-12);
    assert_true(fabs(robot_wrap_angle(0.25)) - 0.25 < 1e-15);
    robot_ctrl_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_defaults_and_errors),
        cmocka_unit_test(test_straight_path),
        cmocka_unit_test(test_curved_path_bounded_error),
        cmocka_unit_test(test_slows_before_a_tight_bend),
        cmocka_unit_test(test_turns_in_place_when_facing_away),
        cmocka_unit_test(test_switch_mid_drive_is_smooth),
        cmocka_unit_test(test_corner_keeps_heading_command_continuous),
        cmocka_unit_test(test_reversal_switch_is_rate_limited),
        cmocka_unit_test(test_doubling_back_path),
        cmocka_unit_test(test_bad_paths_keep_the_old_one),
        cmocka_unit_test(test_speed_cap_brakes_and_resumes),
        cmocka_unit_test(test_project_and_wrap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
