/* test_soak.c - tools/soak: the packet impairment decisions (impair.c),
 * the randomized scenario generator (soakgen.c) and the fault figures taken
 * from a run (faultlog.c). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gadpp_host/scenario.h>

#include "faultlog.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_robot_state_t.h"
#include "impair.h"
#include "soakgen.h"

#define MAPS GADPP_SRC_ROOT "/maps"

/* ---- impair ---- */

static void impair_rejects_bad_config(void **state)
{
    soak_impair im;
    char err[200];
    soak_impair_config c = {0, 0, 0, 0, 1};
    (void)state;
    c.loss = NAN;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), -1);
    assert_non_null(strstr(err, "loss"));
    c.loss = 1.5;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), -1);
    c.loss = 0;
    c.duplicate = -0.1;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), -1);
    assert_non_null(strstr(err, "duplicate"));
    c.duplicate = 0;
    c.delay_ms = -1;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), -1);
    assert_non_null(strstr(err, "delay"));
    c.delay_ms = 10;
    c.jitter_ms = 11;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), -1);
    assert_non_null(strstr(err, "jitter"));
    c.jitter_ms = 10;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), 0);
}

static void impair_zero_is_transparent(void **state)
{
    soak_impair im;
    char err[200];
    soak_impair_config c = {0, 0, 0, 0, 0};   /* seed 0 takes 1 */
    int i;
    (void)state;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), 0);
    for (i = 0; i < 1000; i++) {
        soak_impair_fate f = soak_impair_next(&im);
        assert_int_equal(f.copies, 1);
        assert_true(f.after_us[0] == 0);
    }
    assert_int_equal(im.packets, 1000);
    assert_int_equal(im.dropped, 0);
}

static void impair_rates_and_delay_bounds(void **state)
{
    soak_impair im;
    char err[200];
    soak_impair_config c = {0.2, 0.05, 20, 10, 7};
    long n = 100000, i, copies = 0;
    int64_t lo = INT64_MAX, hi = 0;
    (void)state;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), 0);
    for (i = 0; i < n; i++) {
        soak_impair_fate f = soak_impair_next(&im);
        int k;
        assert_in_range(f.copies, 0, 2);
        copies += f.copies;
        for (k = 0; k < f.copies; k++) {
            lo = f.after_us[k] < lo ? f.after_us[k] : lo;
            hi = f.after_us[k] > hi ? f.after_us[k] : hi;
        }
    }
    /* 100000 draws: 4 standard deviations of a binomial are < 0.6 %. */
    assert_true(fabs((double)im.dropped / n - 0.2) < 0.006);
    assert_true(fabs((double)im.duplicated / (n - im.dropped) - 0.05) < 0.004);
    assert_int_equal(copies, n - im.dropped + im.duplicated);
    assert_true(lo >= 10000 && lo < 10100);   /* the spread reaches both ends */
    assert_true(hi <= 30000 && hi > 29900);
    assert_true(fabs(im.delay_sum_ms / im.delayed - 20.0) < 0.1);
}

static void impair_same_seed_same_fates(void **state)
{
    soak_impair a, b, c;
    char err[200];
    soak_impair_config ca = {0.3, 0.1, 5, 5, 42}, cc = ca;
    int i, differ = 0;
    (void)state;
    cc.seed = 43;
    assert_int_equal(soak_impair_init(&a, &ca, err, sizeof err), 0);
    assert_int_equal(soak_impair_init(&b, &ca, err, sizeof err), 0);
    assert_int_equal(soak_impair_init(&c, &cc, err, sizeof err), 0);
    for (i = 0; i < 500; i++) {
        soak_impair_fate fa = soak_impair_next(&a), fb = soak_impair_next(&b),
                         fc = soak_impair_next(&c);
        assert_int_equal(fa.copies, fb.copies);
        if (fa.copies)
            assert_true(fa.after_us[0] == fb.after_us[0]);
        differ += fa.copies != fc.copies || (fa.copies && fa.after_us[0] != fc.after_us[0]);
    }
    assert_true(differ > 100);
}

static void impair_loss_one_drops_all(void **state)
{
    soak_impair im;
    char err[200];
    soak_impair_config c = {1, 1, 0, 0, 3};
    int i;
    (void)state;
    assert_int_equal(soak_impair_init(&im, &c, err, sizeof err), 0);
    for (i = 0; i < 100; i++)
        assert_int_equal(soak_impair_next(&im).copies, 0);
    assert_int_equal(im.duplicated, 0);
}

/* ---- soakgen ---- */

static void seg_dist_cases(void **state)
{
    (void)state;
    assert_true(fabs(soak_seg_dist(0, 1, -1, 0, 1, 0) - 1) < 1e-12);   /* above the middle */
    assert_true(fabs(soak_seg_dist(3, 4, 0, 0, 0, 0) - 5) < 1e-12);    /* degenerate segment */
    assert_true(fabs(soak_seg_dist(-3, 4, 0, 0, 10, 0) - 5) < 1e-12);  /* beyond an end */
}

static void gen_rejects_bad_input(void **state)
{
    static char buf[65536];
    char err[300];
    (void)state;
    assert_int_equal(soak_gen(0, MAPS, buf, sizeof buf, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "seed 0"));
    assert_int_equal(soak_gen(1, "/nonexistent-maps", buf, sizeof buf, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent-maps"));
    assert_int_equal(soak_gen(1, MAPS, buf, 100, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "does not fit"));
    assert_int_equal(soak_gen(1, MAPS, buf, 0, NULL, err, sizeof err), -1);
}

/* Every soak seed loads, is reproducible, and no obstacle ever comes near
 * the start or the goal (sampled every 0.25 s over the whole duration). */
static void gen_seeds_load_and_keep_clear(void **state)
{
    static char buf[65536], again[65536];
    char err[600];
    unsigned seed;
    int maps[3] = {0, 0, 0};
    (void)state;
    for (seed = 1; seed <= 100; seed++) {
        soak_gen_info info;
        gadpp_scenario s;
        int n = soak_gen(seed, MAPS, buf, sizeof buf, &info, err, sizeof err), i;
        double t;
        if (n < 0)
            fail_msg("seed %u: %s", seed, err);
        assert_int_equal(soak_gen(seed, MAPS, again, sizeof again, NULL, err, sizeof err), n);
        assert_memory_equal(buf, again, (size_t)n);
        if (gadpp_scenario_parse("soak", MAPS, buf, (size_t)n, &s, err, sizeof err))
            fail_msg("seed %u does not load: %s", seed, err);
        assert_int_equal(s.n_obstacles, info.n_obstacles);
        assert_true(s.n_obstacles >= 1 && s.n_obstacles <= 8);
        assert_int_equal(s.n_nodes, 16);
        maps[!strcmp(info.map, "Hidden_U") ? 1 : !strcmp(info.map, "Geometry") ? 2 : 0]++;
        for (i = 0; i < s.n_obstacles; i++) {
            const gadpp_scn_obstacle *o = &s.obstacles[i];
            double keep = o->radius + s.robot_radius + SOAK_GEN_CLEARANCE - 1e-3;
            for (t = 0; t <= s.duration; t += 0.25) {
                double x, y, vx, vy;
                gadpp_scn_obstacle_at(o, t, &x, &y, &vx, &vy);
                if (hypot(x - s.start.x, y - s.start.y) <= keep ||
                    hypot(x - s.goal.x, y - s.goal.y) <= keep)
                    fail_msg("seed %u obstacle %d at (%.2f, %.2f) t=%.2f is too near start or goal",
                             seed, o->id, x, y, t);
            }
        }
        gadpp_scenario_free(&s);
    }
    assert_int_equal(maps[0], 60);
    assert_int_equal(maps[1], 20);
    assert_int_equal(maps[2], 20);
}

static void gen_seeds_differ(void **state)
{
    static char a[65536], b[65536];
    char err[300];
    int na, nb;
    (void)state;
    na = soak_gen(1, MAPS, a, sizeof a, NULL, err, sizeof err);
    nb = soak_gen(2, MAPS, b, sizeof b, NULL, err, sizeof err);
    assert_true(na > 0 && nb > 0);
    assert_false(na == nb && !memcmp(a, b, (size_t)na));
}

/* ---- faultlog ---- */

static sv_pose pose(double t, double x, int status, int coll, int64_t plan, double v)
{
    sv_pose p;
    memset(&p, 0, sizeof p);
    p.t = t;
    p.x = x;
    p.status = status;
    p.collisions = coll;
    p.plan_id = plan;
    p.v = v;
    return p;
}

static void faultlog_outage_and_recovery(void **state)
{
    enum { DRV = GADPP_ROBOT_STATE_T_STATUS_DRIVING, HLD = GADPP_ROBOT_STATE_T_STATUS_HOLDING };
    sv_pose poses[] = {
        pose(9, 0, DRV, 0, 1, 1.0), pose(10, 1, DRV, 0, 1, 1.0), pose(11, 2, HLD, 0, 1, 0.2),
        pose(12, 2, HLD, 0, 1, 0.0), pose(13, 2, HLD, 0, 1, 0.0), pose(14, 2.5, DRV, 0, 1, 0.5),
        pose(15, 3, DRV, 0, 7, 1.0), pose(16, 4, DRV, 1, 7, 1.0),
    };
    sv_path paths[2];
    sv_run r;
    soak_hb hb[] = {
        {1, 1, 0, GADPP_HEARTBEAT_T_ROLE_HEAD}, {1, 2, 0, GADPP_HEARTBEAT_T_ROLE_MEMBER},
        {3, 1, 0, GADPP_HEARTBEAT_T_ROLE_HEAD}, {3.5, 5, 1, GADPP_HEARTBEAT_T_ROLE_HEAD},
        {9.2, 2, 0, GADPP_HEARTBEAT_T_ROLE_HEAD}, {11, 2, 0, GADPP_HEARTBEAT_T_ROLE_HEAD},
    };
    soak_alert_src al[] = {{2, 1, 0}, {3, 1, 0}, {9.4, 2, 0}, {9.5, 5, 1}};
    soak_fault_query q = {4, 13.5, 0};
    soak_fault_result f;
    (void)state;
    memset(&r, 0, sizeof r);
    memset(paths, 0, sizeof paths);
    paths[0].t = 3.5;
    paths[0].plan_id = 1;
    paths[1].t = 14.3;
    paths[1].plan_id = 7;
    r.poses = poses;
    r.n_poses = (int)(sizeof poses / sizeof poses[0]);
    r.paths = paths;
    r.n_paths = 2;
    assert_int_equal(soak_fault_analyze(&r, hb, 6, al, 4, &q, &f), 0);
    assert_int_equal(f.n_states, 8);
    assert_int_equal(f.collisions, 1);
    assert_true(f.first_collision_t == 16 && f.first_collision_x == 4);
    assert_int_equal(f.final_status, DRV);
    assert_int_equal(f.outage_states, 5);   /* t = 9 .. 13 */
    assert_int_equal(f.outage_holding, 3);
    assert_int_equal(f.outage_driving, 2);
    assert_true(fabs(f.outage_max_v - 1.0) < 1e-12);
    assert_true(fabs(f.outage_driven_m - 2.0) < 1e-12);
    assert_true(fabs(f.max_state_gap_s - 1.0) < 1e-12);
    assert_true(f.last_path_before == 3.5);
    assert_true(fabs(f.new_path_s - 0.8) < 1e-12);
    assert_true(fabs(f.follow_s - 1.5) < 1e-12);    /* first state naming plan 7: t = 15 */
    assert_int_equal(f.head_before, 1);
    assert_int_equal(f.head_after, 2);
    assert_true(fabs(f.failover_s - 5.2) < 1e-12);
    assert_true(fabs(f.alert_resume_s - 5.4) < 1e-12);
    assert_true(fabs(f.max_alert_gap_s - 6.4) < 1e-12);
}

static void faultlog_nothing_happened(void **state)
{
    sv_run r;
    soak_fault_query q = {5, -1, 3};
    soak_fault_result f;
    (void)state;
    memset(&r, 0, sizeof r);
    assert_int_equal(soak_fault_analyze(&r, NULL, 0, NULL, 0, &q, &f), 0);
    assert_int_equal(f.final_status, -1);
    assert_true(f.new_path_s == -1 && f.follow_s == -1 && f.failover_s == -1);
    assert_int_equal(f.head_before, -1);
    assert_true(f.first_collision_t == -1);
}

static void faultlog_rejects_bad_query(void **state)
{
    sv_run r;
    soak_fault_result f;
    soak_fault_query back = {10, 5, -1}, nan_q = {NAN, -1, -1};
    (void)state;
    memset(&r, 0, sizeof r);
    assert_int_equal(soak_fault_analyze(&r, NULL, 0, NULL, 0, &back, &f), -1);
    assert_int_equal(soak_fault_analyze(&r, NULL, 0, NULL, 0, &nan_q, &f), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(impair_rejects_bad_config),
        cmocka_unit_test(impair_zero_is_transparent),
        cmocka_unit_test(impair_rates_and_delay_bounds),
        cmocka_unit_test(impair_same_seed_same_fates),
        cmocka_unit_test(impair_loss_one_drops_all),
        cmocka_unit_test(seg_dist_cases),
        cmocka_unit_test(gen_rejects_bad_input),
        cmocka_unit_test(gen_seeds_load_and_keep_clear),
        cmocka_unit_test(gen_seeds_differ),
        cmocka_unit_test(faultlog_outage_and_recovery),
        cmocka_unit_test(faultlog_nothing_happened),
        cmocka_unit_test(faultlog_rejects_bad_query),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
