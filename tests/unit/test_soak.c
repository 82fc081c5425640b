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

#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/scenario.h>

#include "faultlog.h"
#include "gadpp_alert_t.h"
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

/* ---- faultlog: raw logged bytes ---- */

static int encode_hb(uint8_t *buf, int cap)
{
    gadpp_heartbeat_t h;
    memset(&h, 0, sizeof h);
    h.hdr.version = GADPP_HEADER_T_VERSION;
    h.hdr.utime = 2500000;
    h.node_id = 4;
    h.cluster_id = 1;
    h.role = GADPP_HEARTBEAT_T_ROLE_HEAD;
    h.head_id = 4;
    return gadpp_heartbeat_t_encode(buf, 0, cap, &h);
}

/* An alert with two events, one a triangle: arrays nested in arrays, so a
 * decoder handed short bytes would have allocated before failing. */
static int encode_alert(uint8_t *buf, int cap)
{
    gadpp_alert_t a;
    gadpp_track_event_t ev[2];
    double vx[3] = {0, 1, 0}, vy[3] = {0, 0, 1};
    memset(&a, 0, sizeof a);
    memset(ev, 0, sizeof ev);
    a.hdr.version = GADPP_HEADER_T_VERSION;
    a.hdr.utime = 7250000;
    a.cluster_id = 3;
    a.head_id = 12;
    a.n_events = 2;
    a.events = ev;
    ev[1].track.shape = 1;
    ev[1].track.n_vertices = 3;
    ev[1].track.vertex_x = vx;
    ev[1].track.vertex_y = vy;
    return gadpp_alert_t_encode(buf, 0, cap, &a);
}

static void faultlog_wire_one_message(void **state)
{
    uint8_t buf[1024];
    int n = encode_hb(buf, (int)sizeof buf - 1), na;
    soak_hb h = {-7, -7, -7, -7};
    soak_alert_src a = {-7, -7, -7};
    gadpp_wire_why why;
    (void)state;
    assert_true(n > 8);
    buf[n] = 0;
    assert_int_equal(soak_hb_from_wire(buf, (size_t)n - 1, &h, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_TRUNCATED);
    assert_true(h.t == -7 && h.node_id == -7);     /* untouched */
    assert_int_equal(soak_hb_from_wire(buf, (size_t)n + 1, &h, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_TRAILING);
    assert_non_null(strstr(why.text, "byte"));
    assert_int_equal(soak_hb_from_wire(NULL, 0, &h, NULL), 0);
    assert_int_equal(soak_hb_from_wire(buf, (size_t)n, &h, &why), 1);
    assert_true(h.t == 2.5);
    assert_int_equal(h.node_id, 4);
    assert_int_equal(h.cluster, 1);
    assert_int_equal(h.role, GADPP_HEARTBEAT_T_ROLE_HEAD);
    /* a heartbeat is no alert */
    assert_int_equal(soak_alert_src_from_wire(buf, (size_t)n, &a, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_HASH);
    na = encode_alert(buf, (int)sizeof buf - 1);
    assert_true(na > n);
    buf[na] = 0;
    assert_int_equal(soak_alert_src_from_wire(buf, (size_t)na - 9, &a, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_TRUNCATED);
    assert_true(a.t == -7 && a.head_id == -7);
    assert_int_equal(soak_alert_src_from_wire(buf, (size_t)na + 1, &a, NULL), 0);
    assert_int_equal(soak_alert_src_from_wire(buf, (size_t)na, &a, &why), 1);
    assert_true(a.t == 7.25);
    assert_int_equal(a.head_id, 12);
    assert_int_equal(a.cluster, 3);
}

static void faultlog_side_skips_and_counts(void **state)
{
    uint8_t hb[512], al[1024];
    int nh = encode_hb(hb, (int)sizeof hb - 1), na = encode_alert(al, (int)sizeof al - 1);
    soak_side s;
    gadpp_wire_why why;
    int i;
    (void)state;
    hb[nh] = 0x5a;
    al[na] = 0x5a;
    memset(&s, 0, sizeof s);
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_HEARTBEAT, hb, (size_t)nh, &why), 1);
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_HEARTBEAT, hb, (size_t)nh - 1, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_TRUNCATED);
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_HEARTBEAT, hb, (size_t)nh + 1, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_TRAILING);
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_ALERT, al, (size_t)na - 1, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_TRUNCATED);
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_ALERT, al, (size_t)na + 1, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_TRAILING);
    /* heartbeat bytes on the alert channel: the channel decides the type */
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_ALERT, hb, (size_t)nh, &why), 0);
    assert_int_equal(why.fault, GADPP_WIRE_HASH);
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_ALERT, al, (size_t)na, &why), 1);
    assert_int_equal(soak_side_add(&s, GADPP_CHAN_REPORT, al, 3, &why), 2);
    assert_int_equal(s.n_hb, 1);
    assert_int_equal(s.bad_hb, 2);
    assert_int_equal(s.n_al, 1);
    assert_int_equal(s.bad_al, 3);
    assert_int_equal(s.no_memory, 0);
    assert_int_equal(s.hb[0].node_id, 4);
    assert_int_equal(s.al[0].head_id, 12);
    /* past the first growth: every good one kept, in order */
    for (i = 0; i < 600; i++)
        assert_int_equal(soak_side_add(&s, GADPP_CHAN_HEARTBEAT, hb, (size_t)nh, NULL), 1);
    assert_int_equal(s.n_hb, 601);
    assert_true(s.cap_hb >= 601);
    assert_int_equal(s.hb[600].cluster, 1);
    soak_side_free(&s);
    assert_null(s.hb);
    assert_int_equal(s.n_hb, 0);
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
        cmocka_unit_test(faultlog_wire_one_message),
        cmocka_unit_test(faultlog_side_skips_and_counts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
