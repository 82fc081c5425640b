/* test_simview.c - reading a run from its LCM traffic (runlog), the verdict
 * and summary.json (summary), the picture (runsvg). Messages are encoded
 * with the generated LCM code, exactly as the processes send them. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lcm/eventlog.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_host/json.h>
#include <gadpp_host/scenario.h>

#include "gadpp_alert_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"

#include "runlog.h"
#include "runsvg.h"
#include "summary.h"
#include "test_tmpdir.h"

static char err[512];
static int setup_dir(void **state)
{
    (void)state;
    return tmpdir_make("test_simview");
}

/* ---- message builders ---- */

static uint8_t buf[1 << 16];

static int enc_state(double t, double x, double y, int status, int collisions, int64_t plan)
{
    gadpp_robot_state_t m;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = GADPP_SENDER_ROBOT;
    m.hdr.utime = (int64_t)llround(t * 1e6);
    m.x = x;
    m.y = y;
    m.status = (int8_t)status;
    m.collisions = collisions;
    m.plan_id = plan;
    return gadpp_robot_state_t_encode(buf, 0, sizeof buf, &m);
}

/* A straight path from a to b as `pieces` cubic pieces. */
static int enc_line(int64_t plan, double ax, double ay, double bx, double by, int pieces,
                    double plan_ms)
{
    static double cx[256], cy[256], px[2], py[2];
    gadpp_path_t m;
    int n = pieces * 3 + 1;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = GADPP_SENDER_BASESTATION;
    m.plan_id = plan;
    m.start_x = ax;
    m.start_y = ay;
    m.degree = 3;
    m.n_ctrl = (int16_t)n;
    for (int i = 0; i < n; i++) {
        cx[i] = ax + (bx - ax) * i / (n - 1);
        cy[i] = ay + (by - ay) * i / (n - 1);
    }
    m.ctrl_x = cx;
    m.ctrl_y = cy;
    px[0] = ax; py[0] = ay; px[1] = bx; py[1] = by;
    m.n_points = 2;
    m.point_x = px;
    m.point_y = py;
    m.length = hypot(bx - ax, by - ay);
    m.plan_ms = plan_ms;
    return gadpp_path_t_encode(buf, 0, sizeof buf, &m);
}

static int enc_alert(int32_t head, int kind)
{
    static gadpp_track_event_t ev[1];
    gadpp_alert_t m;
    memset(&m, 0, sizeof m);
    memset(ev, 0, sizeof ev);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = head;
    m.head_id = head;
    m.n_events = 1;
    ev[0].kind = (int8_t)kind;
    ev[0].track.radius = 1;
    m.events = ev;
    return gadpp_alert_t_encode(buf, 0, sizeof buf, &m);
}

static void add(sv_run *r, const char *chan, int len, int64_t us)
{
    assert_true(len > 0);
    assert_int_equal(sv_run_add(r, chan, buf, len, us, err, sizeof err), 0);
}

/* A run: plan 1 along y = 0 to (10, 0), then at x = 5 plan 2 up to (5, 10). */
static void two_plan_run(sv_run *r, int arrive)
{
    sv_run_init(r);
    add(r, GADPP_CHAN_PATH, enc_line(1, 0, 0, 10, 0, 4, 12.0), 1000);
    add(r, GADPP_CHAN_ROBOT_STATE, enc_state(0.0, 0, 0, 1, 0, 1), 1100);
    add(r, GADPP_CHAN_ALERT, enc_alert(7, GADPP_TRACK_EVENT_T_APPEARED), 1200);
    add(r, GADPP_CHAN_ALERT, enc_alert(7, GADPP_TRACK_EVENT_T_PRESENT), 1300);
    add(r, GADPP_CHAN_ROBOT_STATE, enc_state(2.5, 5, 0, 1, 0, 1), 1400);
    add(r, GADPP_CHAN_PATH, enc_line(2, 5, 0, 5, 10, 2, 30.0), 1500);
    add(r, GADPP_CHAN_ROBOT_STATE, enc_state(3.0, 5, 1, 1, 0, 2), 1600);
    add(r, GADPP_CHAN_ROBOT_STATE, enc_state(7.5, 5, arrive ? 10 : 6, arrive ? 3 : 2, 0, 2), 1700);
}

/* ---- tests ---- */

static void test_dist(void **state)
{
    double one[1] = {4}, odd[5] = {5, 1, 4, 2, 3}, even[4] = {4, 3, 2, 1}, many[20];
    sv_dist d;
    (void)state;
    d = sv_dist_of(NULL, 0);
    assert_int_equal(d.n, 0);
    assert_true(d.median == 0 && d.p95 == 0);
    d = sv_dist_of(one, 1);
    assert_true(d.n == 1 && d.median == 4 && d.p95 == 4 && d.max == 4);
    d = sv_dist_of(odd, 5);
    assert_true(d.median == 3 && d.p95 == 5 && d.mean == 3 && d.sum == 15);
    /* Nearest rank: the median of an even count is a measured value. */
    d = sv_dist_of(even, 4);
    assert_true(d.median == 2 && d.p95 == 4);
    for (int i = 0; i < 20; i++)
        many[i] = 20 - i;
    d = sv_dist_of(many, 20);
    assert_true(d.median == 10 && d.p95 == 19 && d.max == 20);
}

static void test_stats_two_plans(void **state)
{
    sv_run r;
    sv_stats s;
    (void)state;
    two_plan_run(&r, 1);
    assert_int_equal(r.n_poses, 4);
    assert_int_equal(r.n_paths, 2);
    assert_int_equal(r.n_alerts, 2);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    assert_true(s.arrived);
    assert_int_equal(s.collisions, 0);
    assert_int_equal(s.plans, 2);
    assert_int_equal(s.plans_followed, 2);
    assert_int_equal(s.plans_missing, 0);
    assert_int_equal(s.alerts, 2);
    assert_int_equal(s.alert_changes, 1);
    assert_true(s.plan_ms_first == 12.0);
    assert_int_equal(s.plan_ms.n, 2);
    assert_true(s.plan_ms.sum == 42.0);
    /* Executed: (0,0)-(5,0) of plan 1, then all of plan 2: 15 m, straight. */
    assert_true(fabs(s.path_length_m - 15.0) < 1e-3);
    assert_true(fabs(s.smoothness) < 1e-6);
    assert_true(s.path_grid_length >= 14 && s.path_grid_length <= 16);
    assert_true(fabs(s.driven_m - (5 + 1 + 9)) < 1e-9);
    assert_true(s.t_first == 0 && s.t_last == 7.5);
    sv_run_free(&r);
}

/* The base station's re-sends of the plan in use are one plan: kept once,
 * as it first went out, and counted; the figures do not change. */
static void test_refreshes_are_one_plan(void **state)
{
    sv_run r;
    sv_stats s;
    (void)state;
    two_plan_run(&r, 1);
    add(&r, GADPP_CHAN_PATH, enc_line(2, 5, 0, 5, 10, 2, 30.0), 1550);
    add(&r, GADPP_CHAN_PATH, enc_line(2, 5, 0, 5, 10, 2, 30.0), 1650);
    assert_int_equal(r.n_paths, 2);
    assert_int_equal(r.n_refreshes, 2);
    assert_int_equal(r.paths[1].log_us, 1500);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    assert_int_equal(s.plans, 2);
    assert_true(s.plan_ms.sum == 42.0);
    assert_true(fabs(s.path_length_m - 15.0) < 1e-3);
    sv_run_free(&r);
}

/* With the key, a robot state or path without a valid MAC (a forgery on
 * the network) is left out and counted; ground truth needs none. */
static void test_key_leaves_out_forgeries(void **state)
{
    static gadpp_keyring kr;
    gadpp_keyset ks;
    gadpp_auth_key key;
    char err[200];
    sv_run r;
    int len;
    (void)state;
    /* the recorder holds the master; robot states are under K_path */
    memset(&ks, 0, sizeof ks);
    ks.n = 1;
    ks.rec[0].kind = GADPP_KEY_MASTER;
    ks.rec[0].key[0] = 1;
    assert_int_equal(gadpp_keyring_init(&kr, &ks, err, sizeof err), 0);
    key = *gadpp_keyring_key(&kr, GADPP_KEY_PATH, 0);
    sv_run_init(&r);
    r.keys = &kr;
    len = enc_state(1.0, 2, 3, 1, 0, 1);
    assert_int_equal(gadpp_auth_sign(&key, buf, (size_t)len), 0);
    add(&r, GADPP_CHAN_ROBOT_STATE, len, 100);
    /* unsigned, and signed then altered: a forged collision count */
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(1.1, 9, 9, 1, 77, 1), 110);
    len = enc_state(1.2, 2, 3, 1, 0, 1);
    assert_int_equal(gadpp_auth_sign(&key, buf, (size_t)len), 0);
    buf[len - 5] ^= 1;
    add(&r, GADPP_CHAN_ROBOT_STATE, len, 120);
    add(&r, GADPP_CHAN_PATH, enc_line(4, 0, 0, 1, 1, 1, 1.0), 130);
    assert_int_equal(r.n_poses, 1);
    assert_true(r.poses[0].x == 2 && r.poses[0].collisions == 0);
    assert_int_equal(r.n_paths, 0);
    assert_int_equal(r.n_unauthentic, 3);
    sv_run_free(&r);
    gadpp_keyring_free(&kr);
}

static void test_stats_not_arrived(void **state)
{
    sv_run r;
    sv_stats s;
    (void)state;
    two_plan_run(&r, 0);
    /* A collision reported midway counts even if a later state says less. */
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(7.0, 5, 5.5, 2, 2, 2), 1650);
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(7.6, 5, 6, 2, 1, 2), 1800);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    assert_false(s.arrived);
    assert_int_equal(s.final_status, 2);
    assert_int_equal(s.collisions, 2);
    /* The last plan is measured up to where the robot stopped: 5 + 6. */
    assert_true(fabs(s.path_length_m - 11.0) < 1e-3);
    sv_run_free(&r);
}

static void test_stats_grid_cell(void **state)
{
    sv_run r;
    sv_stats s1, s2;
    (void)state;
    two_plan_run(&r, 1);
    assert_int_equal(sv_run_stats(&r, 1.0, &s1, err, sizeof err), 0);
    assert_int_equal(sv_run_stats(&r, 0.5, &s2, err, sizeof err), 0);
    assert_true(s2.path_grid_length > 1.8 * s1.path_grid_length);
    assert_int_equal(sv_run_stats(&r, 0, &s1, err, sizeof err), -1);
    assert_non_null(strstr(err, "grid cell"));
    assert_int_equal(sv_run_stats(&r, NAN, &s1, err, sizeof err), -1);
    sv_run_free(&r);
}

static void test_missing_and_malformed(void **state)
{
    sv_run r;
    sv_stats s;
    gadpp_path_t m;
    double c[2] = {0, 1};
    int len;
    (void)state;
    two_plan_run(&r, 1);
    /* Followed plan 3 never reached the logger. */
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(8.0, 5, 10, 3, 0, 3), 1900);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    assert_int_equal(s.plans_followed, 3);
    assert_int_equal(s.plans_missing, 1);
    sv_run_free(&r);

    /* A followed plan whose curve is not a composite Bezier. */
    sv_run_init(&r);
    memset(&m, 0, sizeof m);
    m.plan_id = 9;
    m.degree = 3;
    m.n_ctrl = 2;
    m.ctrl_x = c;
    m.ctrl_y = c;
    len = gadpp_path_t_encode(buf, 0, sizeof buf, &m);
    add(&r, GADPP_CHAN_PATH, len, 10);
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(0, 0, 0, 1, 0, 9), 20);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "plan 9"));
    assert_true(sv_path_nearest(&r.paths[0], 0, 0, 0) < 0);
    sv_run_free(&r);
}

static void test_merge_paths(void **state)
{
    sv_run a, b;
    sv_stats s;
    (void)state;
    /* The first log lost plan 2; the second heard only the paths. */
    sv_run_init(&a);
    add(&a, GADPP_CHAN_PATH, enc_line(1, 0, 0, 10, 0, 4, 12.0), 1000);
    add(&a, GADPP_CHAN_ROBOT_STATE, enc_state(0.0, 0, 0, 1, 0, 1), 1100);
    add(&a, GADPP_CHAN_ROBOT_STATE, enc_state(3.0, 5, 1, 1, 0, 2), 1600);
    add(&a, GADPP_CHAN_PATH, enc_line(3, 5, 10, 5, 12, 1, 5.0), 1800);
    add(&a, GADPP_CHAN_ROBOT_STATE, enc_state(7.5, 5, 10, 3, 0, 2), 1700);
    assert_int_equal(sv_run_stats(&a, 1.0, &s, err, sizeof err), 0);
    assert_int_equal(s.plans_missing, 1);
    sv_run_init(&b);
    add(&b, GADPP_CHAN_PATH, enc_line(1, 0, 0, 10, 0, 4, 12.0), 1001);
    add(&b, GADPP_CHAN_PATH, enc_line(2, 5, 0, 5, 10, 2, 30.0), 1501);
    add(&b, GADPP_CHAN_ROBOT_STATE, enc_state(3.0, 5, 1, 1, 0, 2), 1601);
    assert_int_equal(sv_run_merge(&a, &b, err, sizeof err), 1);
    assert_int_equal(a.n_paths, 3);
    assert_int_equal(a.n_paths_merged, 1);
    /* Kept in the order the loggers heard them. */
    assert_true(a.paths[0].plan_id == 1 && a.paths[1].plan_id == 2 && a.paths[2].plan_id == 3);
    assert_int_equal(a.paths[1].n_ctrl, 7);
    assert_true(a.paths[1].cy[6] == 10);
    assert_int_equal(sv_run_stats(&a, 1.0, &s, err, sizeof err), 0);
    assert_int_equal(s.plans_missing, 0);
    assert_true(fabs(s.path_length_m - 15.0) < 1e-3);
    /* Merging again adds nothing. */
    assert_int_equal(sv_run_merge(&a, &b, err, sizeof err), 0);
    sv_run_free(&b);
    /* Nor does an empty second log. */
    sv_run_init(&b);
    assert_int_equal(sv_run_merge(&a, &b, err, sizeof err), 0);
    assert_int_equal(a.n_paths, 3);
    sv_run_free(&b);
    /* The first log lost its tail: the robot's arrival is in the second. */
    sv_run_init(&b);
    add(&b, GADPP_CHAN_ROBOT_STATE, enc_state(7.5, 5, 10, 3, 0, 2), 1701);
    add(&b, GADPP_CHAN_ROBOT_STATE, enc_state(9.0, 5, 12, 1, 0, 3), 1901);
    add(&b, GADPP_CHAN_ROBOT_STATE, enc_state(9.5, 5, 12, 3, 0, 3), 1951);
    assert_int_equal(sv_run_merge(&a, &b, err, sizeof err), 2);
    assert_int_equal(a.n_poses, 5);
    assert_int_equal(a.n_poses_merged, 2);
    assert_true(a.poses[4].t == 9.5 && a.poses[4].status == 3);
    assert_int_equal(sv_run_stats(&a, 1.0, &s, err, sizeof err), 0);
    assert_true(s.arrived);
    assert_int_equal(s.plans_followed, 3);
    assert_true(fabs(s.path_length_m - 17.0) < 1e-3);
    sv_run_free(&a);
    sv_run_free(&b);
}

static void test_undecodable_and_other(void **state)
{
    sv_run r;
    uint8_t junk[7] = {1, 2, 3, 4, 5, 6, 7};
    (void)state;
    sv_run_init(&r);
    assert_int_equal(sv_run_add(&r, GADPP_CHAN_PATH, junk, 7, 5, err, sizeof err), 0);
    assert_int_equal(sv_run_add(&r, GADPP_CHAN_ROBOT_STATE, junk, 0, 6, err, sizeof err), 0);
    assert_int_equal(sv_run_add(&r, "LCM_SELF_TEST", junk, 7, 7, err, sizeof err), 0);
    assert_int_equal(sv_run_add(&r, GADPP_CHAN_REPORT, junk, 7, 8, err, sizeof err), 0);
    assert_int_equal(r.n_events, 4);
    assert_int_equal(r.n_undecodable, 2);
    assert_int_equal(r.n_other, 1);
    assert_int_equal(r.n_reports, 1);
    assert_int_equal(r.n_paths, 0);
    assert_true(r.first_us == 5 && r.last_us == 8);
    assert_int_equal(sv_run_add(&r, GADPP_CHAN_PATH, junk, -1, 9, err, sizeof err), -1);
    assert_non_null(strstr(err, "bad length"));
    sv_run_free(&r);
}

static void test_truth_and_heartbeats(void **state)
{
    sv_run r;
    gadpp_ground_truth_t g;
    gadpp_obstacle_t o[2];
    gadpp_heartbeat_t h;
    double vx[3] = {1, 0, -1}, vy[3] = {0, 1, 0};
    (void)state;
    sv_run_init(&r);
    memset(&g, 0, sizeof g);
    memset(o, 0, sizeof o);
    o[0].id = 4; o[0].shape = 0; o[0].radius = 2;
    o[1].id = 5; o[1].shape = 1; o[1].radius = 1; o[1].n_vertices = 3;
    o[1].vertex_x = vx; o[1].vertex_y = vy;
    g.n_obstacles = 2;
    g.obstacles = o;
    for (int k = 0; k < 3; k++) {
        o[0].x = k;
        o[1].y = 2 * k;
        g.hdr.utime = k * 100000;
        add(&r, GADPP_CHAN_TRUTH, gadpp_ground_truth_t_encode(buf, 0, sizeof buf, &g), k);
    }
    assert_int_equal(r.n_truths, 3);
    assert_int_equal(r.n_tracks, 2);
    assert_int_equal(r.tracks[0].n, 3);
    assert_true(r.tracks[0].x[2] == 2 && r.tracks[1].y[2] == 4);
    assert_int_equal(r.tracks[1].n_vertices, 3);
    assert_true(r.tracks[1].vy[1] == 1);

    memset(&h, 0, sizeof h);
    h.node_id = 3; h.cluster_id = 1; h.role = 0; h.x = 10; h.y = 20;
    add(&r, GADPP_CHAN_HEARTBEAT, gadpp_heartbeat_t_encode(buf, 0, sizeof buf, &h), 10);
    h.role = 1; /* a later heartbeat: the node became head */
    add(&r, GADPP_CHAN_HEARTBEAT, gadpp_heartbeat_t_encode(buf, 0, sizeof buf, &h), 11);
    assert_int_equal(r.n_nodes, 1);
    assert_int_equal(r.n_heartbeats, 2);
    assert_int_equal(r.nodes[0].role, 1);
    sv_run_free(&r);
}

static void test_nearest(void **state)
{
    sv_run r;
    double u;
    (void)state;
    sv_run_init(&r);
    add(&r, GADPP_CHAN_PATH, enc_line(1, 0, 0, 8, 0, 4, 1), 1);
    u = sv_path_nearest(&r.paths[0], 3, 2, 0);    /* 3/8 of 4 pieces */
    assert_true(fabs(u - 1.5) < 1e-4);
    u = sv_path_nearest(&r.paths[0], -5, 0, 0);   /* before the start */
    assert_true(u < 1e-4);
    u = sv_path_nearest(&r.paths[0], 20, 1, 0);   /* beyond the end */
    assert_true(fabs(u - 4) < 1e-4);
    u = sv_path_nearest(&r.paths[0], 1, 0, 2.0);  /* searched from u = 2 on */
    assert_true(fabs(u - 2) < 1e-4);
    sv_run_free(&r);
}

static void test_load(void **state)
{
    char path[128];
    sv_run r;
    lcm_eventlog_t *log;
    lcm_eventlog_event_t ev;
    FILE *f;
    (void)state;

    sv_run_init(&r);
    tmp_path(path, sizeof path, "absent.lcmlog");
    assert_int_equal(sv_run_load(&r, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "absent.lcmlog"));

    tmp_path(path, sizeof path, "junk.lcmlog");
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("this is not an event log\n", f);
    fclose(f);
    assert_int_equal(sv_run_load(&r, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "not an LCM event log"));

    tmp_path(path, sizeof path, "empty.lcmlog");
    f = fopen(path, "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(sv_run_load(&r, path, err, sizeof err), 0);
    assert_int_equal(r.n_events, 0);

    /* A log written through LCM's own API, as lcm-logger writes it. */
    tmp_path(path, sizeof path, "run.lcmlog");
    log = lcm_eventlog_create(path, "w");
    assert_non_null(log);
    memset(&ev, 0, sizeof ev);
    ev.channel = (char *)GADPP_CHAN_ROBOT_STATE;
    ev.channellen = (int32_t)strlen(ev.channel);
    for (int i = 0; i < 3; i++) {
        ev.datalen = enc_state(i, i, 0, i == 2 ? 3 : 1, 0, -1);
        ev.data = buf;
        ev.timestamp = 1000 + i;
        assert_int_equal(lcm_eventlog_write_event(log, &ev), 0);
    }
    lcm_eventlog_destroy(log);
    assert_int_equal(sv_run_load(&r, path, err, sizeof err), 0);
    assert_int_equal(r.n_events, 3);
    assert_int_equal(r.n_poses, 3);
    assert_true(r.poses[2].x == 2 && r.poses[2].status == 3);
    assert_true(r.first_us == 1000 && r.last_us == 1002);
    sv_run_free(&r);
}

static sv_external good_external(void)
{
    sv_external x;
    memset(&x, 0, sizeof x);
    x.have_bs = x.have_robot = 1;
    x.arrived = 1;
    x.alerts_applied = 2;
    x.latency_sim_ms.n = 3;
    x.latency_sim_ms.median = 400;
    x.latency_sim_ms.p95 = 1200;
    snprintf(x.status, sizeof x.status, "arrived");
    return x;
}

static int has(char why[SV_MAX_FAILURES][SV_FAILURE_LEN], int n, const char *what)
{
    for (int i = 0; i < n; i++)
        if (strstr(why[i], what))
            return 1;
    return 0;
}


/* ---- reaction to movers, from synthetic truth ---- */

typedef struct synth_obs {
    int id, shape;
    double x, y, r, half; /* circle radius, or a square's half side */
} synth_obs;

static void add_truth(sv_run *r, double t, const synth_obs *o, int n)
{
    static double vx[8][4], vy[8][4];
    gadpp_ground_truth_t g;
    gadpp_obstacle_t ob[8];
    memset(&g, 0, sizeof g);
    memset(ob, 0, sizeof ob);
    g.hdr.version = GADPP_HEADER_T_VERSION;
    g.hdr.utime = (int64_t)llround(t * 1e6);
    for (int i = 0; i < n; i++) {
        ob[i].id = o[i].id;
        ob[i].shape = (int8_t)o[i].shape;
        ob[i].x = o[i].x;
        ob[i].y = o[i].y;
        ob[i].radius = o[i].shape ? o[i].half * 1.5 : o[i].r;
        if (o[i].shape) {
            double h = o[i].half;
            vx[i][0] = -h; vy[i][0] = -h; vx[i][1] = h; vy[i][1] = -h;
            vx[i][2] = h; vy[i][2] = h; vx[i][3] = -h; vy[i][3] = h;
            ob[i].n_vertices = 4;
            ob[i].vertex_x = vx[i];
            ob[i].vertex_y = vy[i];
        }
    }
    g.n_obstacles = (int16_t)n;
    g.obstacles = ob;
    add(r, GADPP_CHAN_TRUTH, gadpp_ground_truth_t_encode(buf, 0, sizeof buf, &g),
        (int64_t)llround(t * 1e6));
}

/* Plan 1 along y = 0, plan 2 up x = 5 from t = 2.5 (the robot turned);
 * truth every 0.5 s:
 *   4, a disc, moves onto plan 1 at t = 1 and is off plan 2: 1.5 s, by a new path;
 *   5, a square, appears on plan 2 at t = 4 and hides at t = 5: 1.0 s, by the mover;
 *   6, a disc, appears ahead on plan 2 at t = 6 and stays: never cleared;
 *   7, a disc on plan 2 behind the robot from t = 6: no event. */
static void reaction_run(sv_run *r, double t_end, int arrive)
{
    sv_run_init(r);
    add(r, GADPP_CHAN_PATH, enc_line(1, 0, 0, 20, 0, 4, 5.0), 0);
    add(r, GADPP_CHAN_PATH, enc_line(2, 5, 0, 5, 10, 2, 5.0), 1);
    for (int i = 0; i <= (int)(t_end * 2); i++) {
        double t = 0.5 * i;
        synth_obs o[4];
        int n = 0;
        if (t <= 2.0)
            add(r, GADPP_CHAN_ROBOT_STATE, enc_state(t, 2 * t, 0, 1, 0, 1), 10 + 2 * i);
        else
            add(r, GADPP_CHAN_ROBOT_STATE,
                enc_state(t, 5, t - 2.5, arrive && t >= t_end ? 3 : 1, 0, 2), 10 + 2 * i);
        o[n++] = (synth_obs){4, 0, 10, t < 1.0 ? 5 : 0.3, 1, 0};
        if (t >= 4.0 && t < 5.0)
            o[n++] = (synth_obs){5, 1, 5, 6, 0, 1};
        if (t >= 6.0) {
            o[n++] = (synth_obs){6, 0, 5, 9, 0.5, 0};
            o[n++] = (synth_obs){7, 0, 5, 1, 0.3, 0};
        }
        add_truth(r, t, o, n);
    }
}

static void test_reaction(void **state)
{
    sv_run r;
    sv_reaction x;
    (void)state;
    reaction_run(&r, 8.0, 0);
    assert_int_equal(sv_reaction_of(&r, 0.5, NULL, 0, &x, err, sizeof err), 0);
    assert_int_equal(x.events, 3);
    assert_int_equal(x.resolved, 2);
    assert_int_equal(x.by_new_path, 1);
    assert_int_equal(x.by_mover, 1);
    assert_int_equal(x.unresolved, 1);
    assert_int_equal(x.all.n, 2);
    assert_true(fabs(x.all.median - 1.0) < 1e-9);  /* nearest rank of {1.0, 1.5} */
    assert_true(fabs(x.all.max - 1.5) < 1e-9);
    assert_true(fabs(x.all.p95 - 1.5) < 1e-9);
    assert_int_equal(x.replan.n, 1);
    assert_true(fabs(x.replan.median - 1.5) < 1e-9);

    /* Only the movers named are judged: 6 (the one never cleared) left
     * out, as a static obstacle would be. */
    {
        const int movers[2] = {4, 5};
        assert_int_equal(sv_reaction_of(&r, 0.5, movers, 2, &x, err, sizeof err), 0);
        assert_int_equal(x.events, 2);
        assert_int_equal(x.resolved, 2);
        assert_int_equal(x.unresolved, 0);
        assert_int_equal(sv_reaction_of(&r, 0.5, movers, 0, &x, err, sizeof err), 0);
        assert_int_equal(x.events, 0);
    }
    /* Bad radius: an error naming it. */
    assert_int_equal(sv_reaction_of(&r, -1, NULL, 0, &x, err, sizeof err), -1);
    assert_non_null(strstr(err, "radius"));
    sv_run_free(&r);

    /* Arrival ends the judging: 6 appears on the path at the very state
     * that says arrived, so no event opens for it. */
    reaction_run(&r, 6.0, 1);
    assert_int_equal(sv_reaction_of(&r, 0.5, NULL, 0, &x, err, sizeof err), 0);
    assert_int_equal(x.events, 2);
    assert_int_equal(x.resolved, 2);
    assert_int_equal(x.unresolved, 0);
    sv_run_free(&r);

    /* No truth in the log: nothing measured, all zero. */
    two_plan_run(&r, 1);
    assert_int_equal(sv_reaction_of(&r, 0.5, NULL, 0, &x, err, sizeof err), 0);
    assert_int_equal(x.events, 0);
    assert_int_equal(x.all.n, 0);
    sv_run_free(&r);
}

/* The clearance kept from the movers, from the truth in the log (the robot
 * and every mover of reaction_run, radius 0.5). */
static void test_clearance(void **state)
{
    sv_run r;
    sv_clearance c;
    (void)state;
    reaction_run(&r, 8.0, 0);
    assert_int_equal(sv_clearance_of(&r, 0.5, NULL, 0, &c, err, sizeof err), 0);
    /* Nearest: 7 (disc r 0.3 at (5, 1)) when it appears at t = 6, the
     * robot at (5, 3.5): 2.5 - 0.3 - 0.5. */
    assert_true(fabs(c.min_m - 1.7) < 1e-9);
    assert_true(fabs(c.t - 6.0) < 1e-9);
    assert_int_equal(c.obstacle_id, 7);
    assert_int_equal(c.samples, 17); /* every state from t = 0 to 8 */
    {
        /* 5 (the square of half side 1 at (5, 6), there for 4 <= t < 5)
         * nearest at t = 4.5, the robot at (5, 2): 3 - 0.5. Once hidden it
         * is not where it was last seen: at t = 5.5 the robot is 2 m from
         * where 5 stood, and that does not count. */
        const int movers[2] = {4, 5};
        assert_int_equal(sv_clearance_of(&r, 0.5, movers, 2, &c, err, sizeof err), 0);
        assert_true(fabs(c.min_m - 2.5) < 1e-9);
        assert_true(fabs(c.t - 4.5) < 1e-9);
        assert_int_equal(c.obstacle_id, 5);
    }
    assert_int_equal(sv_clearance_of(&r, -1, NULL, 0, &c, err, sizeof err), -1);
    assert_non_null(strstr(err, "radius"));
    sv_run_free(&r);

    /* Arrival ends it: 7 appears at the state that says arrived. */
    reaction_run(&r, 6.0, 1);
    assert_int_equal(sv_clearance_of(&r, 0.5, NULL, 0, &c, err, sizeof err), 0);
    assert_true(fabs(c.min_m - 2.5) < 1e-9);
    assert_int_equal(c.obstacle_id, 5);
    sv_run_free(&r);

    /* No truth in the log: nothing judged. */
    two_plan_run(&r, 1);
    assert_int_equal(sv_clearance_of(&r, 0.5, NULL, 0, &c, err, sizeof err), 0);
    assert_int_equal(c.samples, 0);
    assert_true(isinf(c.min_m));
    sv_run_free(&r);
}

static void test_reaction_check(void **state)
{
    sv_extra e;
    sv_limits lim;
    char why[SV_MAX_FAILURES][SV_FAILURE_LEN];
    double v[3] = {0.5, 1.0, 4.0};
    (void)state;
    memset(&e, 0, sizeof e);
    memset(&lim, 0, sizeof lim);
    /* Unchecked without a bound. */
    assert_int_equal(sv_check_reaction(&e, &lim, 0, why), 0);
    lim.max_reaction_p95_s = 3;
    assert_int_equal(sv_check_reaction(&e, &lim, 0, why), 1);
    assert_non_null(strstr(why[0], "no reaction time"));
    e.have_reaction = 1;
    e.reaction.events = 4;
    e.reaction.resolved = 3;
    e.reaction.unresolved = 1;
    e.reaction.all = sv_dist_of(v, 3);
    assert_int_equal(sv_check_reaction(&e, &lim, 0, why), 2);
    assert_non_null(strstr(why[0], "p95 4.00 s"));
    assert_non_null(strstr(why[1], "never got a clear path"));
    lim.max_reaction_p95_s = 4;
    lim.max_reaction_unresolved = 1;
    assert_int_equal(sv_check_reaction(&e, &lim, 0, why), 0);
}

static void test_traj(void **state)
{
    static double xy[2 * 400];
    sv_traj t;
    int n = 0;
    const double R = 5, h = 0.2, pi = 3.14159265358979;
    (void)state;
    /* A straight run: no curvature; 10 cells across on 1 m cells. */
    for (int i = 0; i <= 50; i++) {
        xy[2 * i] = 0.5 + 0.2 * i;
        xy[2 * i + 1] = 0.5;
    }
    assert_int_equal(sv_traj_measure(xy, 51, 1.0, &t, err, sizeof err), 0);
    assert_true(fabs(t.length_m - 10) < 1e-9);
    assert_true(t.smoothness < 1e-12);
    assert_true(fabs(t.grid_length - 10) < 1e-3);

    /* A circle sampled every 0.2 m: the sum converges to 2 pi / R. */
    for (double s = 0; s <= 2 * pi * R + 1e-9; s += h, n++) {
        xy[2 * n] = R * cos(s / R);
        xy[2 * n + 1] = R * sin(s / R);
    }
    assert_int_equal(sv_traj_measure(xy, n, 1.0, &t, err, sizeof err), 0);
    assert_true(fabs(t.smoothness - 2 * pi / R) < 0.02 * 2 * pi / R);
    assert_true(fabs(t.length_m - 2 * pi * R) < 0.3);

    /* A right-angle corner between 1 m segments, with a repeated point
     * (a stop) that must not count as a turn. */
    {
        double c[8] = {0, 0, 1, 0, 1, 0, 1, 1};
        assert_int_equal(sv_traj_measure(c, 4, 1.0, &t, err, sizeof err), 0);
        assert_true(fabs(t.smoothness - (pi / 2) * (pi / 2)) < 1e-6);
        assert_true(fabs(t.max_turn_rad - pi / 2) < 1e-9);
        assert_true(fabs(t.length_m - 2) < 1e-12);
    }
    /* Bad input: errors naming the problem. */
    xy[3] = NAN;
    assert_int_equal(sv_traj_measure(xy, 3, 1.0, &t, err, sizeof err), -1);
    assert_non_null(strstr(err, "point 1"));
    assert_int_equal(sv_traj_measure(xy, -1, 1.0, &t, err, sizeof err), -1);
    assert_int_equal(sv_traj_measure(xy, 1, 0, &t, err, sizeof err), -1);
    assert_non_null(strstr(err, "grid cell"));
    assert_int_equal(sv_traj_measure(NULL, 0, 1.0, &t, err, sizeof err), 0);
    assert_int_equal(t.points, 0);
}

static void test_check(void **state)
{
    char why[SV_MAX_FAILURES][SV_FAILURE_LEN];
    sv_run r;
    sv_stats s, bad;
    sv_external x = good_external(), y;
    sv_limits lim;
    int n;
    (void)state;
    memset(&lim, 0, sizeof lim);
    two_plan_run(&r, 1);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    assert_int_equal(sv_check(&s, &x, &lim, 1.0, why), 0);
    lim.min_replans = 1;
    assert_int_equal(sv_check(&s, &x, &lim, 1.0, why), 0);
    lim.min_replans = 2;
    n = sv_check(&s, &x, &lim, 1.0, why);
    assert_int_equal(n, 1);
    assert_true(has(why, n, "1 replan(s) published, expected at least 2"));
    lim.min_replans = 0;

    /* Latency: 1200 ms simulated is 600 ms wall at speed-up 2. */
    lim.max_latency_p95_ms = 1000;
    assert_int_equal(sv_check(&s, &x, &lim, 1.0, why), 1);
    assert_true(has(why, 1, "latency p95 1200 ms"));
    assert_int_equal(sv_check(&s, &x, &lim, 2.0, why), 0);
    lim.max_latency_p95_ms = 0;
    /* The median has its own, tighter default bound of 500 ms. */
    y = x;
    y.latency_sim_ms.median = 800;
    assert_int_equal(sv_check(&s, &y, &lim, 1.0, why), 1);
    assert_true(has(why, 1, "latency median 800 ms (wall) over the bound 500 ms"));
    assert_int_equal(sv_check(&s, &y, &lim, 2.0, why), 0);
    lim.max_latency_ms = 900;
    assert_int_equal(sv_check(&s, &y, &lim, 1.0, why), 0);
    lim.max_latency_ms = 0;
    /* Past the default p95 bound of 10 s. */
    y = x;
    y.latency_sim_ms.p95 = 12000;
    assert_true(has(why, sv_check(&s, &y, &lim, 1.0, why), "p95 12000 ms (wall) over the bound 10000 ms"));

    bad = s;
    bad.arrived = 0;
    bad.final_status = 4;
    bad.collisions = 3;
    bad.alerts = 0;
    bad.plans = 0;
    y = x;
    y.have_bs = 0;
    snprintf(y.reason, sizeof y.reason, "gave up");
    n = sv_check(&bad, &y, &lim, 1.0, why);
    assert_true(has(why, n, "did not reach the goal: last state stopped"));
    assert_true(has(why, n, "gave up"));
    assert_true(has(why, n, "3 collision(s)"));
    assert_true(has(why, n, "0 alert(s)"));
    assert_true(has(why, n, "no path was published"));
    assert_true(has(why, n, "base station wrote no summary"));
    assert_int_equal(n, 5);

    /* The robot's own count of collisions is believed too. */
    y = x;
    y.collisions = 1;
    n = sv_check(&s, &y, &lim, 1.0, why);
    assert_int_equal(n, 1);
    assert_true(has(why, n, "1 collision(s)"));
    /* The log and the robot disagree on arrival. */
    y = x;
    y.arrived = 0;
    assert_true(has(why, sv_check(&s, &y, &lim, 1.0, why), "robot's summary does not"));
    /* min_alerts < 0: a field without sensors needs none. */
    bad = s;
    bad.alerts = 0;
    y = x;
    y.alerts_applied = 0;
    lim.min_alerts = -1;
    assert_int_equal(sv_check(&bad, &y, &lim, 1.0, why), 0);
    sv_run_free(&r);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_external(void **state)
{
    char bs[128], robot[128], warn[512];
    sv_external x;
    (void)state;
    tmp_path(bs, sizeof bs, "bs.json");
    tmp_path(robot, sizeof robot, "robot.json");
    write_file(bs, "{\"replans\": 9, \"published\": 4, \"plan_failed\": 2,"
                   " \"messages\": {\"alerts\": 31},"
                   " \"plan_ms\": {\"n\": 9, \"median\": 5, \"p95\": 20, \"max\": 21, \"mean\": 6},"
                   " \"latency_ms\": {\"n\": 3, \"median\": 100, \"p95\": 900, \"max\": 900, \"mean\": 300}}");
    write_file(robot, "{\"arrived\": true, \"collisions\": 0, \"time_s\": 41.5, \"distance_m\": 80.25,"
                      " \"status\": \"arrived\", \"reason\": \"arrived 0.1 m from the goal\","
                      " \"first_path_s\": 0.25, \"trajectory\": [[0, 0], [1, 0], [2, 0.5]]}");
    sv_external_load(&x, bs, robot, warn, sizeof warn);
    assert_string_equal(warn, "");
    assert_true(x.have_first_path && x.first_path_s == 0.25);
    assert_int_equal(x.traj_n, 3);
    assert_true(x.traj[4] == 2 && x.traj[5] == 0.5);
    sv_external_free(&x);
    assert_null(x.traj);
    /* A robot that accepted no path says -1: no figure, not 0. */
    write_file(robot, "{\"arrived\": false, \"first_path_s\": -1, \"trajectory\": [[0, 0], [1]]}");
    sv_external_load(&x, NULL, robot, warn, sizeof warn);
    assert_true(x.have_robot);
    assert_false(x.have_first_path);
    assert_int_equal(x.traj_n, 0);
    assert_non_null(strstr(warn, "trajectory"));
    sv_external_free(&x);
    write_file(robot, "{\"arrived\": true, \"collisions\": 0, \"time_s\": 41.5, \"distance_m\": 80.25,"
                      " \"status\": \"arrived\", \"reason\": \"arrived 0.1 m from the goal\"}");
    sv_external_load(&x, bs, robot, warn, sizeof warn);
    assert_false(x.have_first_path);
    assert_true(x.have_bs && x.have_robot);
    assert_int_equal(x.planner_runs, 9);
    assert_int_equal(x.published, 4);
    assert_int_equal(x.plan_failed, 2);
    assert_int_equal(x.alerts_applied, 31);
    assert_int_equal(x.latency_sim_ms.n, 3);
    assert_true(x.latency_sim_ms.p95 == 900);
    assert_true(x.bs_plan_ms.sum == 54);
    assert_true(x.arrived && x.time_s == 41.5);
    assert_string_equal(x.status, "arrived");
    assert_string_equal(x.reason, "arrived 0.1 m from the goal");

    /* Broken and absent summaries: reported, not fatal. */
    write_file(bs, "{\"replans\": 9,");
    tmp_path(robot, sizeof robot, "no-such.json");
    sv_external_load(&x, bs, robot, warn, sizeof warn);
    assert_false(x.have_bs);
    assert_false(x.have_robot);
    assert_non_null(strstr(warn, "base station summary"));
    assert_non_null(strstr(warn, "robot summary"));
    write_file(bs, "[1, 2]");
    sv_external_load(&x, bs, NULL, warn, sizeof warn);
    assert_false(x.have_bs);
    assert_non_null(strstr(warn, "not a JSON object"));
    sv_external_load(&x, NULL, NULL, warn, sizeof warn);
    assert_false(x.have_bs || x.have_robot);
    assert_string_equal(warn, "");
}

static void test_summary_json(void **state)
{
    char path[128], why[SV_MAX_FAILURES][SV_FAILURE_LEN];
    sv_run r;
    sv_stats s;
    sv_external x = good_external();
    sv_meta m;
    sv_limits lim;
    gadpp_json *j;
    const gadpp_json *v;
    FILE *f;
    (void)state;
    two_plan_run(&r, 1);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    memset(&m, 0, sizeof m);
    m.scenario = "two \"plans\"";
    m.scenario_file = "x.scn";
    m.seed = 7;
    m.speedup = 4;
    m.hosts = 3;
    m.grid_cell_m = 1;
    memset(&lim, 0, sizeof lim);
    lim.min_replans = 2;
    m.limits = &lim;
    snprintf(why[0], SV_FAILURE_LEN, "a reason");
    tmp_path(path, sizeof path, "summary.json");
    f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(sv_summary_write(f, &m, &r, &s, &x, why, 1), 0);
    fclose(f);
    assert_int_equal(gadpp_json_load(path, &j, err, sizeof err), 0);
    assert_string_equal(gadpp_json_get(j, "scenario")->string, "two \"plans\"");
    assert_true(gadpp_json_get(j, "seed")->number == 7);
    assert_true(gadpp_json_get(j, "hosts")->number == 3);
    assert_false(gadpp_json_get(j, "passed")->boolean);
    assert_int_equal(gadpp_json_get(j, "failures")->n, 1);
    assert_true(gadpp_json_get(j, "arrived")->boolean);
    assert_true(gadpp_json_get(j, "collisions")->number == 0);
    assert_true(gadpp_json_get(j, "alerts")->number == 2);
    assert_true(gadpp_json_get(j, "replans")->number == 1);
    v = gadpp_json_get(j, "checks");
    assert_true(gadpp_json_get(v, "latency_median_ms")->number == 500);
    assert_true(gadpp_json_get(v, "latency_p95_ms")->number == 10000);
    assert_true(gadpp_json_get(v, "min_replans")->number == 2);
    assert_true(gadpp_json_get(v, "min_alerts")->number == 1);
    v = gadpp_json_get(j, "alert_to_path_ms");
    assert_true(gadpp_json_get(v, "p95")->number == 300);  /* 1200 sim ms at 4x */
    v = gadpp_json_get(j, "alert_to_path_sim_ms");
    assert_true(gadpp_json_get(v, "median")->number == 400);
    v = gadpp_json_get(j, "plan_ms");
    assert_true(gadpp_json_get(v, "median")->number == 12 && gadpp_json_get(v, "p95")->number == 30);
    assert_true(gadpp_json_get(v, "total")->number == 42);
    assert_true(fabs(gadpp_json_get(j, "path_length")->number - 15) < 1e-2);
    assert_non_null(gadpp_json_get(j, "smoothness"));
    assert_non_null(gadpp_json_get(j, "time_s"));
    assert_non_null(gadpp_json_get(j, "path_length_grid"));
    /* Not measured: null, never 0. */
    assert_int_equal(gadpp_json_get(j, "reaction_s")->type, GADPP_JSON_NULL);
    assert_int_equal(gadpp_json_get(j, "driven")->type, GADPP_JSON_NULL);
    assert_int_equal(gadpp_json_get(j, "first_path_s")->type, GADPP_JSON_NULL);
    gadpp_json_free(j);

    {
        sv_extra e;
        double q[2] = {1.0, 1.5};
        memset(&e, 0, sizeof e);
        e.have_reaction = 1;
        e.reaction.events = 3;
        e.reaction.resolved = 2;
        e.reaction.unresolved = 1;
        e.reaction.all = sv_dist_of(q, 2);
        e.have_traj = 1;
        e.traj.points = 5;
        e.traj.length_m = 12.5;
        e.traj.smoothness = 0.75;
        m.extra = &e;
        x.have_first_path = 1;
        x.first_path_s = 0.4;
        f = fopen(path, "w");
        assert_non_null(f);
        assert_int_equal(sv_summary_write(f, &m, &r, &s, &x, why, 1), 0);
        fclose(f);
        assert_int_equal(gadpp_json_load(path, &j, err, sizeof err), 0);
        assert_true(gadpp_json_get(j, "first_path_s")->number == 0.4);
        v = gadpp_json_get(j, "reaction_s");
        assert_true(gadpp_json_get(v, "mover_events")->number == 3);
        assert_true(gadpp_json_get(v, "unresolved")->number == 1);
        assert_true(gadpp_json_get(v, "median")->number == 1.0);
        assert_true(gadpp_json_get(v, "max")->number == 1.5);
        /* No event closed by a new path: its quantiles are null. */
        assert_int_equal(gadpp_json_get(v, "replan_median")->type, GADPP_JSON_NULL);
        v = gadpp_json_get(j, "driven");
        assert_true(gadpp_json_get(v, "length_m")->number == 12.5);
        assert_true(gadpp_json_get(v, "smoothness")->number == 0.75);
        gadpp_json_free(j);
    }
    sv_run_free(&r);
}

static void test_picture(void **state)
{
    static const char scn_text[] =
        "gadpp-scenario 1\nname pic\nmap m.map\nduration 10\nstart 0 0\ngoal 10 10\n"
        "robot radius 0.3 speed 1 accel 1 turn 1\nsensing range 3 period 0.5 noise 0 pdetect 1\n"
        "heartbeat 1\nnode 1 2 2 0\nnode 2 8 8 1\n";
    char mpath[128], spath[128], svg[128], text[1 << 14];
    gadpp_scenario scn;
    sv_run r;
    sv_stats s;
    FILE *f;
    size_t n;
    (void)state;
    tmp_path(mpath, sizeof mpath, "m.map");
    write_file(mpath, "gadpp-map 1\nname m\nsize 12 12\norigin -1 -1\nrect 4 6 5 7\n");
    tmp_path(spath, sizeof spath, "pic.scn");
    write_file(spath, scn_text);
    assert_int_equal(gadpp_scenario_load(spath, &scn, err, sizeof err), 0);
    two_plan_run(&r, 1);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    tmp_path(svg, sizeof svg, "run.svg");
    assert_int_equal(sv_draw_run(svg, &scn, &r, &s, 600, err, sizeof err), 0);
    f = fopen(svg, "r");
    assert_non_null(f);
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    assert_non_null(strstr(text, "<svg"));
    assert_non_null(strstr(text, "</svg>"));
    assert_non_null(strstr(text, "pic: arrived, 0 collision(s)"));
    assert_non_null(strstr(text, "2 plans (2 followed)"));
    assert_non_null(strstr(text, "#762a83"));   /* the driven trajectory */
    assert_non_null(strstr(text, "#2166ac"));   /* the paths */
    /* No heartbeats in the log: the scenario's nodes are drawn. */
    assert_non_null(strstr(text, " 2</text>"));
    assert_null(strstr(text, "collision t="));
    sv_run_free(&r);

    /* A collision shows where it happened. */
    two_plan_run(&r, 1);
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(8.0, 5, 10, 3, 1, 2), 1800);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    tmp_path(svg, sizeof svg, "hit.svg");
    assert_int_equal(sv_draw_run(svg, &scn, &r, &s, 600, err, sizeof err), 0);
    f = fopen(svg, "r");
    assert_non_null(f);
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    assert_non_null(strstr(text, "collision t=8.0 s"));
    assert_non_null(strstr(text, "1 collision(s)"));
    assert_null(strstr(text, "held"));
    sv_run_free(&r);

    /* A robot on hold for 4 s shows where and for how long. */
    two_plan_run(&r, 0);
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(11.5, 5, 6, 2, 0, 2), 1800);
    add(&r, GADPP_CHAN_ROBOT_STATE, enc_state(12.0, 5, 6, 4, 0, 2), 1900);
    assert_int_equal(sv_run_stats(&r, 1.0, &s, err, sizeof err), 0);
    assert_int_equal(sv_draw_run(svg, &scn, &r, &s, 600, err, sizeof err), 0);
    f = fopen(svg, "r");
    assert_non_null(f);
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    assert_non_null(strstr(text, "held 4 s from t=8 s"));
    assert_non_null(strstr(text, "did not arrive"));
    tmp_path(svg, sizeof svg, "no-such-dir/run.svg");
    assert_int_equal(sv_draw_run(svg, &scn, &r, &s, 600, err, sizeof err), -1);
    assert_true(err[0] != '\0');
    sv_run_free(&r);
    gadpp_scenario_free(&scn);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dist),
        cmocka_unit_test(test_stats_two_plans),
        cmocka_unit_test(test_refreshes_are_one_plan),
        cmocka_unit_test(test_key_leaves_out_forgeries),
        cmocka_unit_test(test_stats_not_arrived),
        cmocka_unit_test(test_stats_grid_cell),
        cmocka_unit_test(test_missing_and_malformed),
        cmocka_unit_test(test_merge_paths),
        cmocka_unit_test(test_undecodable_and_other),
        cmocka_unit_test(test_truth_and_heartbeats),
        cmocka_unit_test(test_nearest),
        cmocka_unit_test(test_load),
        cmocka_unit_test(test_reaction),
        cmocka_unit_test(test_clearance),
        cmocka_unit_test(test_reaction_check),
        cmocka_unit_test(test_traj),
        cmocka_unit_test(test_check),
        cmocka_unit_test(test_external),
        cmocka_unit_test(test_summary_json),
        cmocka_unit_test(test_picture),
    };
    return cmocka_run_group_tests(tests, setup_dir, tmpdir_remove) ? 1 : 0;
}
