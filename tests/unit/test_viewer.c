/* test_viewer.c - the replay viewer's log reading and data model (viewlog)
 * and its page writer (viewpage). Every log here is written by the test
 * itself with lcm_eventlog_write_event, its messages encoded by the
 * generated LCM code exactly as the processes send them; damaged logs are
 * made from whole ones by cutting and overwriting bytes. The messages the
 * processes do not send yet (scan_t on GADPP_SCAN, tracks_t on GADPP_TRACKS
 * and GADPP_ROBOT_TRACKS) are tested the same way. */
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

#include "gadpp_alert_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"
#include "gadpp_scan_t.h"
#include "gadpp_tracks_t.h"

#include "viewlog.h"
#include "viewpage.h"
#include "test_tmpdir.h"

static char err[512];
static int setup_dir(void **state)
{
    (void)state;
    return tmpdir_make("test_viewer");
}

/* ---- messages ---- */

static uint8_t buf[1 << 16];

static void hdr(gadpp_header_t *h, int32_t sender, int64_t seq, double t)
{
    memset(h, 0, sizeof *h);
    h->version = GADPP_HEADER_T_VERSION;
    h->sender = sender;
    h->seq = seq;
    h->utime = (int64_t)llround(t * 1e6);
}

static int enc_state(double t, double x, double y, double heading, int status, int64_t plan)
{
    gadpp_robot_state_t m;
    memset(&m, 0, sizeof m);
    hdr(&m.hdr, GADPP_SENDER_ROBOT, (int64_t)llround(t * 10), t);
    m.x = x;
    m.y = y;
    m.heading = heading;
    m.v = 1.5;
    m.status = (int8_t)status;
    m.plan_id = plan;
    m.radius = 0.3;
    return gadpp_robot_state_t_encode(buf, 0, sizeof buf, &m);
}

static int enc_path(double t, int64_t plan, int n_alerts, const int32_t *sender,
                    const int64_t *seq, double plan_ms)
{
    static double cx[4] = {0, 1, 2, 3}, cy[4] = {0, 1, 2, 3}, px[3] = {0, 1.5, 3},
                  py[3] = {0, 1.5, 3};
    gadpp_path_t m;
    memset(&m, 0, sizeof m);
    hdr(&m.hdr, GADPP_SENDER_BASESTATION, plan, t);
    m.plan_id = plan;
    m.n_alerts = (int16_t)n_alerts;
    m.alert_sender = (int32_t *)sender;
    m.alert_seq = (int64_t *)seq;
    m.degree = 3;
    m.n_ctrl = 4;
    m.ctrl_x = cx;
    m.ctrl_y = cy;
    m.n_points = 3;
    m.point_x = px;
    m.point_y = py;
    m.length = 3 * sqrt(2.0);
    m.plan_ms = plan_ms;
    return gadpp_path_t_encode(buf, 0, sizeof buf, &m);
}

static int enc_alert(double t, int32_t head, int64_t seq, int cluster, int kind, int snapshot)
{
    static gadpp_track_event_t ev[1];
    static double vx[4] = {-1, 1, 1, -1}, vy[4] = {-1, -1, 1, 1};
    gadpp_alert_t m;
    memset(&m, 0, sizeof m);
    memset(ev, 0, sizeof ev);
    hdr(&m.hdr, head, seq, t);
    m.cluster_id = cluster;
    m.head_id = head;
    m.head_term = 1;
    m.snapshot = (int8_t)snapshot;
    m.n_events = 1;
    ev[0].kind = (int8_t)kind;
    ev[0].track.id = 7;
    ev[0].track.shape = GADPP_OBSTACLE_T_SHAPE_POLYGON;
    ev[0].track.x = 5;
    ev[0].track.y = 6;
    ev[0].track.radius = 1.5;
    ev[0].track.n_vertices = 4;
    ev[0].track.vertex_x = vx;
    ev[0].track.vertex_y = vy;
    m.events = ev;
    return gadpp_alert_t_encode(buf, 0, sizeof buf, &m);
}

static int enc_truth(double t, double x)
{
    static gadpp_obstacle_t o[2];
    gadpp_ground_truth_t m;
    memset(&m, 0, sizeof m);
    memset(o, 0, sizeof o);
    hdr(&m.hdr, GADPP_SENDER_WORLD, (int64_t)llround(t * 10), t);
    m.n_obstacles = 2;
    o[0].id = 1;
    o[0].x = x;
    o[0].y = 2;
    o[0].radius = 1;
    o[1].id = 2;
    o[1].x = 10;
    o[1].y = 10;
    o[1].radius = 2;
    m.obstacles = o;
    return gadpp_ground_truth_t_encode(buf, 0, sizeof buf, &m);
}

static int enc_beat(double t, int node, int cluster, int role, int head, int64_t term)
{
    gadpp_heartbeat_t m;
    memset(&m, 0, sizeof m);
    hdr(&m.hdr, node, (int64_t)llround(t * 10), t);
    m.node_id = node;
    m.cluster_id = cluster;
    m.role = (int8_t)role;
    m.head_id = head;
    m.x = node;
    m.y = 2 * node;
    m.head_term = term;
    return gadpp_heartbeat_t_encode(buf, 0, sizeof buf, &m);
}

static int enc_scan(double t, int n, float range)
{
    static float r[64];
    gadpp_scan_t m;
    memset(&m, 0, sizeof m);
    hdr(&m.hdr, GADPP_SENDER_WORLD, (int64_t)llround(t * 10), t);
    m.sense_utime = (int64_t)llround(t * 1e6);
    m.x = 1;
    m.y = 2;
    m.heading = 0.5;
    m.angle_min = -1.5f;
    m.angle_step = 0.05f;
    m.range_max = 10;
    m.n_ranges = (int16_t)n;
    for (int i = 0; i < n; i++)
        r[i] = i % 3 ? range : 0;
    m.ranges = r;
    return gadpp_scan_t_encode(buf, 0, sizeof buf, &m);
}

static int enc_tracks(double t, int32_t sender, int n, double sigma)
{
    static gadpp_track_t k[8];
    gadpp_tracks_t m;
    memset(&m, 0, sizeof m);
    memset(k, 0, sizeof k);
    hdr(&m.hdr, sender, (int64_t)llround(t * 10), t);
    m.n_tracks = (int16_t)n;
    for (int i = 0; i < n; i++) {
        k[i].id = 40 + i;
        k[i].x = 3 + i;
        k[i].y = 4;
        k[i].vx = 0.5;
        k[i].radius = 1;
        k[i].pos_sigma = sigma;
        k[i].vel_sigma = 0.1;
        k[i].utime = (int64_t)llround(t * 1e6);
    }
    m.tracks = k;
    return gadpp_tracks_t_encode(buf, 0, sizeof buf, &m);
}

/* ---- logs ---- */

static lcm_eventlog_t *log_open(const char *name, char *path, size_t cap)
{
    lcm_eventlog_t *l;
    tmp_path(path, cap, name);
    l = lcm_eventlog_create(path, "w");
    assert_non_null(l);
    return l;
}

static void put(lcm_eventlog_t *l, const char *chan, int len)
{
    lcm_eventlog_event_t e;
    assert_true(len > 0);
    memset(&e, 0, sizeof e);
    e.timestamp = 1000;
    e.channellen = (int32_t)strlen(chan);
    e.channel = (char *)chan;
    e.datalen = len;
    e.data = buf;
    assert_int_equal(lcm_eventlog_write_event(l, &e), 0);
}

/* A small whole run: states out of order, a plan and its re-send, the
 * alerts it names (one logged after it), truth, heartbeats with a head
 * change, scans and both kinds of tracks, and a channel the viewer does
 * not draw. */
static void write_run(const char *name, char *path, size_t cap)
{
    lcm_eventlog_t *l = log_open(name, path, cap);
    int32_t senders[2] = {3, 9};
    int64_t seqs[2] = {11, 4};
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(1.0, 0, 0, 0, GADPP_ROBOT_STATE_T_STATUS_DRIVING, 5));
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(3.0, 4, 2, 1, GADPP_ROBOT_STATE_T_STATUS_HOLDING, 5));
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(2.0, 2, 0, 0.5, GADPP_ROBOT_STATE_T_STATUS_DRIVING, 5));
    put(l, GADPP_CHAN_ALERT, enc_alert(1.2, 3, 11, 0, GADPP_TRACK_EVENT_T_APPEARED, 0));
    put(l, GADPP_CHAN_PATH, enc_path(1.5, 5, 2, senders, seqs, 12.5));
    put(l, GADPP_CHAN_PATH, enc_path(1.9, 5, 2, senders, seqs, 12.5));
    /* Logged after the path, stamped before it: arrival order is not time order. */
    put(l, GADPP_CHAN_ALERT, enc_alert(1.3, 9, 4, 1, GADPP_TRACK_EVENT_T_MOVED, 1));
    put(l, GADPP_CHAN_PATH, enc_path(2.5, 6, 0, NULL, NULL, 3));
    put(l, GADPP_CHAN_TRUTH, enc_truth(1.0, 1));
    put(l, GADPP_CHAN_TRUTH, enc_truth(2.0, 3));
    put(l, GADPP_CHAN_HEARTBEAT, enc_beat(1.0, 3, 0, GADPP_HEARTBEAT_T_ROLE_HEAD, 3, 1));
    put(l, GADPP_CHAN_HEARTBEAT, enc_beat(2.5, 4, 0, GADPP_HEARTBEAT_T_ROLE_HEAD, 4, 2));
    put(l, GADPP_CHAN_SCAN, enc_scan(2.0, 61, 4.25f));
    put(l, GADPP_CHAN_TRACKS, enc_tracks(2.0, GADPP_SENDER_BASESTATION, 2, 0.2));
    put(l, GADPP_CHAN_ROBOT_TRACKS, enc_tracks(2.1, GADPP_SENDER_ROBOT, 3, 0.4));
    put(l, GADPP_CHAN_REPORT, 16);
    put(l, "OTHER", 16);
    lcm_eventlog_destroy(l);
}

static void load_ok(const char *path, vw_run *r)
{
    vw_run_init(r);
    if (vw_run_load(r, path, err, sizeof err) != 0)
        fail_msg("vw_run_load: %s", err);
}

static void test_whole_run(void **state)
{
    char path[256];
    vw_run r;
    (void)state;
    write_run("whole.lcmlog", path, sizeof path);
    load_ok(path, &r);
    assert_int_equal(r.n_events, 17);
    assert_int_equal(r.n_bad, 0);
    assert_int_equal(r.log_damaged, 0);
    assert_string_equal(r.log_problem, "");
    /* REPORT is a GADPP channel the page does not draw; OTHER is foreign. */
    assert_int_equal(r.n_other, 2);
    /* States in time order whatever the log's order. */
    assert_int_equal(r.n_poses, 3);
    assert_true(r.poses[0].t == 1.0 && r.poses[1].t == 2.0 && r.poses[2].t == 3.0);
    assert_true(r.poses[1].x == 2 && r.poses[2].status == GADPP_ROBOT_STATE_T_STATUS_HOLDING);
    /* A re-sent plan_id is the same plan. */
    assert_int_equal(r.n_plans, 2);
    assert_int_equal(r.plans[0].plan_id, 5);
    assert_int_equal(r.plans[0].n_sends, 2);
    assert_true(r.plans[0].t == 1.5);
    assert_int_equal(r.plans[0].n_points, 3);
    assert_true(r.plans[0].px[2] == 3 && r.plans[0].py[1] == 1.5);
    assert_true(fabs(r.plans[0].plan_ms - 12.5) < 1e-12);
    /* Reaction: from the newest alert it names (9/4 at 1.3 s, logged
     * after the path) to the plan: 0.2 s. A plan naming none has none. */
    assert_true(fabs(r.plans[0].alert_t - 1.3) < 1e-9);
    assert_true(fabs(r.plans[0].reaction_s - 0.2) < 1e-9);
    assert_true(r.plans[1].reaction_s == -1 && r.plans[1].n_sends == 1);
    /* Alerts: time order, head, cluster, snapshot, the polygon's corners. */
    assert_int_equal(r.alerts.n_frames, 2);
    assert_int_equal(r.alerts.frames[0].head_id, 3);
    assert_int_equal(r.alerts.frames[1].cluster, 1);
    assert_int_equal(r.alerts.frames[1].snapshot, 1);
    {
        const vw_body *b = &r.alerts.bodies[r.alerts.frames[1].first];
        assert_int_equal(b->id, 7);
        assert_int_equal(b->kind, GADPP_TRACK_EVENT_T_MOVED);
        assert_int_equal(b->shape, GADPP_OBSTACLE_T_SHAPE_POLYGON);
        assert_int_equal(b->n_vertices, 4);
        assert_true(b->vert[4] == 1.0f && b->vert[5] == 1.0f);
    }
    assert_int_equal(r.truth.n_frames, 2);
    assert_int_equal(r.truth.frames[1].n, 2);
    assert_true(r.truth.bodies[r.truth.frames[1].first].x == 3);
    assert_int_equal(r.n_beats, 2);
    assert_int_equal(r.beats[1].node, 4);
    assert_int_equal(r.beats[1].head_term, 2);
    /* The robot's own sensing: scans and both kinds of tracks. */
    assert_int_equal(r.n_scans, 1);
    assert_int_equal(r.scans[0].n, 61);
    assert_true(r.scans[0].ranges[0] == 0 && r.scans[0].ranges[1] == 4.25f);
    assert_true(fabs(r.scans[0].angle_step - 0.05) < 1e-6);
    assert_int_equal(r.tracks.n_frames, 1);
    assert_int_equal(r.tracks.frames[0].n, 2);
    assert_int_equal(r.tracks.frames[0].sender, GADPP_SENDER_BASESTATION);
    assert_int_equal(r.robot_tracks.n_frames, 1);
    assert_int_equal(r.robot_tracks.frames[0].n, 3);
    assert_int_equal(r.robot_tracks.bodies[2].id, 42);
    assert_true(fabs(r.robot_tracks.bodies[2].pos_sigma - 0.4) < 1e-12);
    vw_run_free(&r);
    assert_int_equal(r.n_poses, 0);
}

static void test_pose_at(void **state)
{
    char path[256];
    vw_run r;
    vw_pose p;
    lcm_eventlog_t *l;
    (void)state;
    vw_run_init(&r);
    assert_int_equal(vw_pose_at(&r, 1.0, &p), -1);
    assert_int_equal(vw_pose_index(&r, 1.0), -1);
    l = log_open("pose.lcmlog", path, sizeof path);
    /* Heading from +3.0 to -3.0 rad: the short way round, through pi. */
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(10.0, 0, 0, 3.0, GADPP_ROBOT_STATE_T_STATUS_DRIVING, 1));
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(11.0, 2, -4, -3.0, GADPP_ROBOT_STATE_T_STATUS_HOLDING, 1));
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(12.0, 2, -4, -3.0, GADPP_ROBOT_STATE_T_STATUS_ARRIVED, 1));
    lcm_eventlog_destroy(l);
    load_ok(path, &r);
    assert_int_equal(vw_pose_at(&r, 10.25, &p), 0);
    assert_true(fabs(p.x - 0.5) < 1e-12 && fabs(p.y + 1.0) < 1e-12);
    assert_true(fabs(p.heading - (3.0 + 0.25 * (2 * 3.14159265358979323846 - 6.0))) < 1e-9);
    assert_int_equal(p.status, GADPP_ROBOT_STATE_T_STATUS_DRIVING);
    /* Before the run: the first state; after it: the last. */
    assert_int_equal(vw_pose_at(&r, 2.0, &p), 0);
    assert_true(p.x == 0 && p.status == GADPP_ROBOT_STATE_T_STATUS_DRIVING);
    assert_int_equal(vw_pose_at(&r, 99.0, &p), 0);
    assert_true(p.x == 2 && p.status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED);
    /* Exactly at a state: that state. */
    assert_int_equal(vw_pose_at(&r, 11.0, &p), 0);
    assert_true(p.x == 2 && p.status == GADPP_ROBOT_STATE_T_STATUS_HOLDING);
    assert_int_equal(vw_pose_index(&r, 11.5), 1);
    assert_int_equal(vw_pose_index(&r, 12.0), 2);
    vw_run_free(&r);
}

static void test_bad_messages(void **state)
{
    char path[256];
    vw_run r;
    lcm_eventlog_t *l;
    int n;
    (void)state;
    l = log_open("bad.lcmlog", path, sizeof path);
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(1.0, 0, 0, 0, 1, 1));
    /* Cut short: the wire check refuses it before the decoder sees it. */
    n = enc_state(2.0, 1, 1, 0, 1, 1);
    put(l, GADPP_CHAN_ROBOT_STATE, n - 5);
    /* A path on the state channel: another type's fingerprint. */
    put(l, GADPP_CHAN_ROBOT_STATE, enc_path(1.0, 3, 0, NULL, NULL, 1));
    /* A pose that is NaN: decodes, but nothing can be drawn from it. */
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(3.0, NAN, 0, 0, 1, 1));
    /* A scan with a negative range, and tracks whose count overruns. */
    n = enc_scan(2.0, 3, -1.0f);
    put(l, GADPP_CHAN_SCAN, n);
    n = enc_tracks(2.0, GADPP_SENDER_BASESTATION, 2, 0.1);
    put(l, GADPP_CHAN_TRACKS, n - 8);
    put(l, GADPP_CHAN_ROBOT_STATE, enc_state(4.0, 5, 5, 0, 1, 1));
    lcm_eventlog_destroy(l);
    load_ok(path, &r);
    assert_int_equal(r.n_events, 7);
    assert_int_equal(r.n_poses, 2);
    assert_int_equal(r.n_bad, 5);
    assert_int_equal(r.n_bad_type[GADPP_MSG_ROBOT_STATE], 3);
    assert_int_equal(r.n_bad_type[GADPP_MSG_SCAN], 1);
    assert_int_equal(r.n_bad_type[GADPP_MSG_TRACKS], 1);
    assert_int_equal(r.n_scans, 0);
    assert_int_equal(r.tracks.n_frames, 0);
    assert_non_null(strstr(r.first_bad, "GADPP_ROBOT_STATE (robot_state_t)"));
    assert_non_null(strstr(r.first_bad, "truncated"));
    assert_int_equal(r.log_damaged, 0);
    vw_run_free(&r);

    vw_run_init(&r);
    assert_int_equal(vw_run_add(&r, NULL, buf, 4, err, sizeof err), -1);
    assert_int_equal(vw_run_add(&r, GADPP_CHAN_PATH, NULL, 4, err, sizeof err), -1);
    assert_int_equal(vw_run_add(&r, GADPP_CHAN_PATH, buf, -1, err, sizeof err), 0);
    assert_int_equal(r.n_bad_type[GADPP_MSG_PATH], 1);
    vw_run_free(&r);
}

static long file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    n = ftell(f);
    fclose(f);
    return n;
}

static unsigned char *slurp(const char *path, long *n)
{
    FILE *f = fopen(path, "rb");
    unsigned char *d;
    assert_non_null(f);
    *n = file_size(path);
    d = malloc((size_t)*n + 1);
    assert_non_null(d);
    assert_int_equal((long)fread(d, 1, (size_t)*n, f), *n);
    d[*n] = 0;
    fclose(f);
    return d;
}

static void spit(const char *path, const unsigned char *d, long n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    if (n > 0)
        assert_int_equal((long)fwrite(d, 1, (size_t)n, f), n);
    fclose(f);
}

/* Byte offset of event k (0-based) in an event log. */
static long event_at(const unsigned char *d, long n, int k)
{
    long at = 0;
    for (int i = 0; i < k; i++) {
        uint32_t ch = (uint32_t)d[at + 20] << 24 | (uint32_t)d[at + 21] << 16 |
                      (uint32_t)d[at + 22] << 8 | d[at + 23];
        uint32_t dl = (uint32_t)d[at + 24] << 24 | (uint32_t)d[at + 25] << 16 |
                      (uint32_t)d[at + 26] << 8 | d[at + 27];
        at += 28 + (long)ch + (long)dl;
        assert_true(at < n);
    }
    return at;
}

static void test_damaged_logs(void **state)
{
    char whole[256], path[256];
    unsigned char *d, *e;
    long n, at;
    vw_run r;
    (void)state;
    write_run("source.lcmlog", whole, sizeof whole);
    d = slurp(whole, &n);

    /* Cut in the last event's data: every event before it is kept. */
    tmp_path(path, sizeof path, "cut.lcmlog");
    spit(path, d, n - 3);
    load_ok(path, &r);
    assert_int_equal(r.log_damaged, 1);
    assert_int_equal(r.n_events, 16);
    assert_int_equal(r.n_poses, 3);
    assert_non_null(strstr(r.log_problem, "cut off"));
    assert_true(r.bytes_skipped > 0);
    vw_run_free(&r);

    /* Cut inside an event's frame header. */
    at = event_at(d, n, 16);
    spit(path, d, at + 10);
    load_ok(path, &r);
    assert_int_equal(r.n_events, 16);
    assert_int_equal(r.log_damaged, 1);
    assert_non_null(strstr(r.log_problem, "in its header"));
    assert_int_equal(r.bytes_skipped, 10);
    vw_run_free(&r);

    /* A corrupt data length in the middle (LCM's own reader would
     * dereference a failed 2 GB calloc): skipped to the next event. */
    e = malloc((size_t)n);
    assert_non_null(e);
    memcpy(e, d, (size_t)n);
    at = event_at(d, n, 4);
    e[at + 24] = 0x7f;
    e[at + 25] = 0xff;
    tmp_path(path, sizeof path, "corrupt.lcmlog");
    spit(path, e, n);
    load_ok(path, &r);
    assert_int_equal(r.log_damaged, 1);
    assert_int_equal(r.n_events, 16);
    /* The lost event was plan 5's first copy: its re-send is the plan now. */
    assert_int_equal(r.n_plans, 2);
    assert_int_equal(r.plans[0].plan_id, 5);
    assert_int_equal(r.plans[0].n_sends, 1);
    assert_true(r.plans[0].t == 1.9);
    assert_true(fabs(r.plans[0].reaction_s - 0.6) < 1e-9);
    assert_non_null(strstr(r.log_problem, "corrupt event frame"));
    assert_int_equal(r.bytes_skipped, event_at(d, n, 5) - at);
    vw_run_free(&r);

    /* A corrupt channel length (LCM asserts on it). */
    memcpy(e, d, (size_t)n);
    e[at + 20] = 0x10;
    spit(path, e, n);
    load_ok(path, &r);
    assert_int_equal(r.n_events, 16);
    assert_non_null(strstr(r.log_problem, "channel length"));
    vw_run_free(&r);

    /* Garbage in front of the first event. */
    memset(e, 0x55, 40);
    memcpy(e + 40, d, (size_t)n - 40);
    spit(path, e, n);
    load_ok(path, &r);
    assert_int_equal(r.log_damaged, 1);
    assert_non_null(strstr(r.log_problem, "byte 0: no LCM event starts here"));
    assert_int_equal(r.bytes_skipped >= 40, 1);
    assert_true(r.n_events >= 15);
    vw_run_free(&r);

    /* Not a log at all: an error naming the file; an empty one is empty. */
    memset(e, 0x42, (size_t)n);
    spit(path, e, 500);
    vw_run_init(&r);
    assert_int_equal(vw_run_load(&r, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "corrupt.lcmlog: not an LCM event log"));
    vw_run_free(&r);
    spit(path, e, 0);
    load_ok(path, &r);
    assert_int_equal(r.n_events, 0);
    assert_int_equal(r.log_damaged, 0);
    vw_run_free(&r);
    vw_run_init(&r);
    assert_int_equal(vw_run_load(&r, "/nonexistent/run.lcmlog", err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/run.lcmlog: cannot open"));
    vw_run_free(&r);
    free(e);
    free(d);
}

static void test_json_string(void **state)
{
    char *out = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&out, &len);
    (void)state;
    assert_non_null(f);
    vw_json_string(f, "a\"b\\c\n</script><!--&\x01");
    fputc(' ', f);
    vw_json_string(f, NULL);
    fclose(f);
    assert_string_equal(out, "\"a\\\"b\\\\c\\n\\u003c/script\\u003e\\u003c!--\\u0026\\u0001\" null");
    free(out);
}

static void test_page(void **state)
{
    char path[256], *out = NULL;
    size_t len = 0;
    vw_run r;
    vw_page_input in;
    gadpp_json *j = NULL;
    FILE *f;
    const char *data, *end;
    (void)state;
    write_run("page.lcmlog", path, sizeof path);
    load_ok(path, &r);
    /* A first_bad text that tries to end the script must stay inside it. */
    snprintf(r.first_bad, sizeof r.first_bad, "</script><script>alert(1)</script>");
    r.n_bad = 1;
    memset(&in, 0, sizeof in);
    in.run = &r;
    in.title = "t\"itle";
    in.log_path = path;
    in.summary_json = "{\"passed\": true}";
    f = open_memstream(&out, &len);
    assert_non_null(f);
    assert_int_equal(vw_page_write(f, &in, err, sizeof err), 0);
    fclose(f);
    assert_non_null(strstr(out, "<!DOCTYPE html>"));
    assert_non_null(strstr(out, "</html>"));
    /* Exactly the template's script tags: none came from the data. */
    {
        int n = 0;
        for (const char *p = out; (p = strstr(p, "</script>")) != NULL; p++)
            n++;
        assert_int_equal(n, 2);
    }
    /* The data is one JSON object that parses, with what the run holds. */
    data = strstr(out, "window.GADPP_RUN = ");
    assert_non_null(data);
    data += strlen("window.GADPP_RUN = ");
    end = strstr(data, "};\n");
    assert_non_null(end);
    if (gadpp_json_parse("page", data, (size_t)(end - data + 1), &j, err, sizeof err) != 0)
        fail_msg("page data: %s", err);
    {
        const gadpp_json *p = gadpp_json_get(j, "poses"), *x = gadpp_json_get(p, "x");
        const gadpp_json *plans = gadpp_json_get(j, "plans");
        assert_non_null(x);
        assert_int_equal(x->n, 3);
        assert_true(x->child[1].number == 2);
        assert_int_equal(plans->n, 2);
        assert_true(plans->child[0].child[4].number == 0.2);   /* reaction, s */
        assert_true(plans->child[0].child[5].number == 2);     /* sends */
        assert_int_equal(gadpp_json_get(j, "scans")->n, 1);
        assert_int_equal(gadpp_json_get(j, "robot_tracks")->n, 1);
        assert_int_equal(gadpp_json_get(j, "tracks")->n, 1);
        assert_string_equal(gadpp_json_get(j, "title")->string, "t\"itle");
        assert_string_equal(gadpp_json_get(j, "first_bad")->string,
                            "</script><script>alert(1)</script>");
        assert_string_equal(gadpp_json_get(j, "summary_text")->string, "{\"passed\": true}");
        assert_true(gadpp_json_get(j, "summary_problem")->type == GADPP_JSON_NULL);
        /* Without a scenario there is no map. */
        assert_null(gadpp_json_get(j, "map"));
        assert_int_equal((int)gadpp_json_get(j, "bad")->number, 1);
    }
    gadpp_json_free(j);
    free(out);
    out = NULL;
    in.run = NULL;
    f = open_memstream(&out, &len);
    assert_int_equal(vw_page_write(f, &in, err, sizeof err), -1);
    fclose(f);
    free(out);
    vw_run_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whole_run),
        cmocka_unit_test(test_pose_at),
        cmocka_unit_test(test_bad_messages),
        cmocka_unit_test(test_damaged_logs),
        cmocka_unit_test(test_json_string),
        cmocka_unit_test(test_page),
    };
    return cmocka_run_group_tests(tests, setup_dir, tmpdir_remove);
}
