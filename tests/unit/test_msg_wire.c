/*
 * test_msg_wire.c - the wire pre-check (gadpp_msgs/msg_wire.h) against the
 * generated LCM code: every type's genuine encoding passes and decodes to
 * exactly its length; every truncation, an extra byte, a wrong fingerprint,
 * negative, oversized and int-overflowing counts fail with their reason.
 * The count offsets below come from msgs/gadpp.lcm; each is confirmed by
 * reading the genuine value there before it is patched.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_msgs/msg_wire.h>

#include "gadpp_alert_t.h"
#include "gadpp_detection_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_header_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_obstacle_t.h"
#include "gadpp_path_t.h"
#include "gadpp_report_t.h"
#include "gadpp_robot_state_t.h"
#include "gadpp_scan_t.h"
#include "gadpp_track_event_t.h"
#include "gadpp_track_t.h"
#include "gadpp_tracks_t.h"

/* ---- fixtures: one message of each type, every array non-empty ---- */

static double VX[4] = { -0.5, 0.5, 0.5, -0.5 }, VY[4] = { -0.5, -0.5, 0.5, 0.5 };
static double TX[3] = { 0, 1, 0 }, TY[3] = { 0, 0, 1 };

typedef struct fixtures {
    gadpp_header_t hdr;
    gadpp_obstacle_t obstacle;
    gadpp_obstacle_t truth_obs[3];
    gadpp_ground_truth_t truth;
    gadpp_detection_t dets[3];
    gadpp_detection_t detection;
    gadpp_report_t report;
    gadpp_heartbeat_t heartbeat;
    gadpp_track_event_t event;
    gadpp_track_event_t alert_ev[2];
    gadpp_alert_t alert;
    gadpp_robot_state_t robot;
    int32_t alert_sender[2];
    int64_t alert_seq[2];
    double cx[4], cy[4], px[5], py[5];
    gadpp_path_t path;
    float ranges[6];
    gadpp_scan_t scan;
    gadpp_track_t track;
    gadpp_track_t track_list[2];
    gadpp_tracks_t tracks;
} fixtures;

static fixtures F;

static void header(gadpp_header_t *h, int32_t sender)
{
    memset(h, 0, sizeof *h);
    h->version = GADPP_HEADER_T_VERSION;
    h->sender = sender;
    h->seq = 7;
    h->utime = 1234567;
    h->boot_id = 99;
    for (int i = 0; i < 16; i++)
        h->mac[i] = (int8_t)(i * 17);
}

static void obstacle(gadpp_obstacle_t *o, int id, int nv)
{
    memset(o, 0, sizeof *o);
    o->id = id;
    o->shape = nv ? GADPP_OBSTACLE_T_SHAPE_POLYGON : GADPP_OBSTACLE_T_SHAPE_CIRCLE;
    o->x = 3 + id;
    o->y = 4;
    o->vx = 0.25;
    o->radius = 0.8;
    o->n_vertices = (int16_t)nv;
    o->vertex_x = nv == 3 ? TX : VX;
    o->vertex_y = nv == 3 ? TY : VY;
}

static void make_fixtures(void)
{
    memset(&F, 0, sizeof F);
    header(&F.hdr, 5);
    obstacle(&F.obstacle, 1, 4);
    obstacle(&F.truth_obs[0], 1, 4);
    obstacle(&F.truth_obs[1], 2, 0);
    obstacle(&F.truth_obs[2], 3, 3);
    header(&F.truth.hdr, 2001);
    F.truth.n_obstacles = 3;
    F.truth.obstacles = F.truth_obs;
    for (int i = 0; i < 3; i++) {
        F.dets[i].x = i;
        F.dets[i].y = -i;
        F.dets[i].radius = 0.3;
        F.dets[i].range = 2.5f;
    }
    F.detection = F.dets[1];
    header(&F.report.hdr, 6);
    F.report.node_id = 6;
    F.report.cluster_id = 2;
    F.report.sense_utime = 1200000;
    F.report.n_detections = 3;
    F.report.detections = F.dets;
    header(&F.heartbeat.hdr, 6);
    F.heartbeat.node_id = 6;
    F.heartbeat.cluster_id = 2;
    F.heartbeat.role = GADPP_HEARTBEAT_T_ROLE_HEAD;
    F.heartbeat.head_id = 6;
    F.heartbeat.x = 10;
    F.heartbeat.y = 11;
    F.heartbeat.head_term = 3;
    F.event.kind = GADPP_TRACK_EVENT_T_MOVED;
    obstacle(&F.event.track, 9, 4);
    F.event.last_seen_utime = 1100000;
    F.alert_ev[0].kind = GADPP_TRACK_EVENT_T_APPEARED;
    obstacle(&F.alert_ev[0].track, 1, 0);
    F.alert_ev[1].kind = GADPP_TRACK_EVENT_T_MOVED;
    obstacle(&F.alert_ev[1].track, 2, 4);
    header(&F.alert.hdr, 5);
    F.alert.cluster_id = 1;
    F.alert.head_id = 5;
    F.alert.head_term = 2;
    F.alert.snapshot = 1;
    F.alert.n_events = 2;
    F.alert.events = F.alert_ev;
    header(&F.robot.hdr, 2000);
    F.robot.x = 1;
    F.robot.y = 2;
    F.robot.radius = 0.3;
    F.robot.plan_id = -1;
    F.robot.status = GADPP_ROBOT_STATE_T_STATUS_DRIVING;
    F.robot.collisions = 1;
    header(&F.path.hdr, 1000);
    F.path.plan_id = 4;
    F.path.based_on_robot_seq = 17;
    F.alert_sender[0] = 5;
    F.alert_sender[1] = 6;
    F.alert_seq[0] = 11;
    F.alert_seq[1] = 12;
    F.path.n_alerts = 2;
    F.path.alert_sender = F.alert_sender;
    F.path.alert_seq = F.alert_seq;
    F.path.goal_x = 9;
    F.path.goal_y = 9;
    F.path.degree = 3;
    F.path.n_ctrl = 4;
    for (int i = 0; i < 4; i++)
        F.cx[i] = F.cy[i] = i * 3;
    F.path.ctrl_x = F.cx;
    F.path.ctrl_y = F.cy;
    F.path.n_points = 5;
    for (int i = 0; i < 5; i++)
        F.px[i] = F.py[i] = i * 2.25;
    F.path.point_x = F.px;
    F.path.point_y = F.py;
    F.path.length = 12.7;
    F.path.plan_ms = 3.5;
    header(&F.scan.hdr, 2001);
    F.scan.sense_utime = 1200000;
    F.scan.x = 1;
    F.scan.y = 2;
    F.scan.heading = 0.5;
    F.scan.angle_min = -1.0f;
    F.scan.angle_step = 0.4f;
    F.scan.range_max = 10.0f;
    for (int i = 0; i < 6; i++)
        F.ranges[i] = i == 2 ? 0.0f : 1.5f + (float)i;
    F.scan.n_ranges = 6;
    F.scan.ranges = F.ranges;
    for (int i = 0; i < 2; i++) {
        gadpp_track_t *k = &F.track_list[i];
        k->id = 40 + i;
        k->x = 5 + i;
        k->y = 6;
        k->vx = 0.7;
        k->vy = -0.2;
        k->radius = 1.5;
        k->pos_sigma = 0.2;
        k->vel_sigma = 0.1;
        k->utime = 1100000;
    }
    F.track = F.track_list[1];
    header(&F.tracks.hdr, 1000);
    F.tracks.n_tracks = 2;
    F.tracks.tracks = F.track_list;
}

static const void *fixture(gadpp_msg_type t)
{
    switch (t) {
    case GADPP_MSG_HEADER: return &F.hdr;
    case GADPP_MSG_OBSTACLE: return &F.obstacle;
    case GADPP_MSG_GROUND_TRUTH: return &F.truth;
    case GADPP_MSG_DETECTION: return &F.detection;
    case GADPP_MSG_REPORT: return &F.report;
    case GADPP_MSG_HEARTBEAT: return &F.heartbeat;
    case GADPP_MSG_TRACK_EVENT: return &F.event;
    case GADPP_MSG_ALERT: return &F.alert;
    case GADPP_MSG_ROBOT_STATE: return &F.robot;
    case GADPP_MSG_PATH: return &F.path;
    case GADPP_MSG_SCAN: return &F.scan;
    case GADPP_MSG_TRACK: return &F.track;
    case GADPP_MSG_TRACKS: return &F.tracks;
    default: return NULL;
    }
}

/* The generated encoder of each type; the encoded length, or < 0. */
static int encode(gadpp_msg_type t, const void *m, uint8_t *b, int cap)
{
    switch (t) {
    case GADPP_MSG_HEADER: return gadpp_header_t_encode(b, 0, cap, m);
    case GADPP_MSG_OBSTACLE: return gadpp_obstacle_t_encode(b, 0, cap, m);
    case GADPP_MSG_GROUND_TRUTH: return gadpp_ground_truth_t_encode(b, 0, cap, m);
    case GADPP_MSG_DETECTION: return gadpp_detection_t_encode(b, 0, cap, m);
    case GADPP_MSG_REPORT: return gadpp_report_t_encode(b, 0, cap, m);
    case GADPP_MSG_HEARTBEAT: return gadpp_heartbeat_t_encode(b, 0, cap, m);
    case GADPP_MSG_TRACK_EVENT: return gadpp_track_event_t_encode(b, 0, cap, m);
    case GADPP_MSG_ALERT: return gadpp_alert_t_encode(b, 0, cap, m);
    case GADPP_MSG_ROBOT_STATE: return gadpp_robot_state_t_encode(b, 0, cap, m);
    case GADPP_MSG_PATH: return gadpp_path_t_encode(b, 0, cap, m);
    case GADPP_MSG_SCAN: return gadpp_scan_t_encode(b, 0, cap, m);
    case GADPP_MSG_TRACK: return gadpp_track_t_encode(b, 0, cap, m);
    case GADPP_MSG_TRACKS: return gadpp_tracks_t_encode(b, 0, cap, m);
    default: return -1;
    }
}

/* The generated decoder on a buffer that passed the check: the bytes it
 * consumed (its result), the message cleaned up again. */
#define DECODE_ONE(T, b, n)                                         \
    do {                                                            \
        T m_;                                                       \
        memset(&m_, 0, sizeof m_);                                  \
        r = T##_decode(b, 0, n, &m_);                               \
        if (r >= 0)                                                 \
            T##_decode_cleanup(&m_);                                \
    } while (0)

static int decode(gadpp_msg_type t, const uint8_t *b, int n)
{
    int r = -1;
    switch (t) {
    case GADPP_MSG_HEADER: DECODE_ONE(gadpp_header_t, b, n); break;
    case GADPP_MSG_OBSTACLE: DECODE_ONE(gadpp_obstacle_t, b, n); break;
    case GADPP_MSG_GROUND_TRUTH: DECODE_ONE(gadpp_ground_truth_t, b, n); break;
    case GADPP_MSG_DETECTION: DECODE_ONE(gadpp_detection_t, b, n); break;
    case GADPP_MSG_REPORT: DECODE_ONE(gadpp_report_t, b, n); break;
    case GADPP_MSG_HEARTBEAT: DECODE_ONE(gadpp_heartbeat_t, b, n); break;
    case GADPP_MSG_TRACK_EVENT: DECODE_ONE(gadpp_track_event_t, b, n); break;
    case GADPP_MSG_ALERT: DECODE_ONE(gadpp_alert_t, b, n); break;
    case GADPP_MSG_ROBOT_STATE: DECODE_ONE(gadpp_robot_state_t, b, n); break;
    case GADPP_MSG_PATH: DECODE_ONE(gadpp_path_t, b, n); break;
    case GADPP_MSG_SCAN: DECODE_ONE(gadpp_scan_t, b, n); break;
    case GADPP_MSG_TRACK: DECODE_ONE(gadpp_track_t, b, n); break;
    case GADPP_MSG_TRACKS: DECODE_ONE(gadpp_tracks_t, b, n); break;
    default: break;
    }
    return r;
}

static uint8_t B[1 << 20];

static int encode_fixture(gadpp_msg_type t)
{
    int n = encode(t, fixture(t), B, (int)sizeof B);
    assert_true(n > 8);
    return n;
}

static gadpp_wire_fault fault_of(gadpp_msg_type t, const uint8_t *b, size_t n, gadpp_wire_why *y)
{
    int ok = gadpp_msg_wire_check(t, b, n, y);
    assert_int_equal(ok, gadpp_msg_wire_ok(t, b, n));
    assert_int_equal(ok, y->fault == GADPP_WIRE_OK);
    assert_int_equal(ok, y->text[0] == '\0');
    return y->fault;
}

/* ---- genuine messages ---- */

static void test_genuine_messages_pass(void **state)
{
    gadpp_wire_why y;
    (void)state;
    make_fixtures();
    for (int t = 0; t < GADPP_MSG_N_TYPES; t++) {
        int n = encode_fixture((gadpp_msg_type)t);
        if (fault_of((gadpp_msg_type)t, B, (size_t)n, &y) != GADPP_WIRE_OK)
            fail_msg("genuine %s (%d bytes) refused: %s", gadpp_msg_type_name((gadpp_msg_type)t),
                     n, y.text);
        assert_int_equal(decode((gadpp_msg_type)t, B, n), n);
    }
}

static void test_empty_arrays_pass(void **state)
{
    gadpp_wire_why y;
    (void)state;
    make_fixtures();
    F.obstacle.n_vertices = 0;
    F.truth.n_obstacles = 0;
    F.report.n_detections = 0;
    F.event.track.n_vertices = 0;
    F.alert.n_events = 0;
    F.path.n_alerts = 0;
    F.path.n_ctrl = 0;
    F.path.n_points = 0;
    for (int t = 0; t < GADPP_MSG_N_TYPES; t++) {
        int n = encode_fixture((gadpp_msg_type)t);
        assert_int_equal(fault_of((gadpp_msg_type)t, B, (size_t)n, &y), GADPP_WIRE_OK);
        assert_int_equal(decode((gadpp_msg_type)t, B, n), n);
    }
}

/* ---- length ---- */

static void test_every_truncation_and_one_extra_byte_fail(void **state)
{
    gadpp_wire_why y;
    (void)state;
    make_fixtures();
    for (int t = 0; t < GADPP_MSG_N_TYPES; t++) {
        int n = encode_fixture((gadpp_msg_type)t);
        for (int cut = 0; cut < n; cut++) {
            gadpp_wire_fault f = fault_of((gadpp_msg_type)t, B, (size_t)cut, &y);
            assert_int_equal(f, cut < 8 ? GADPP_WIRE_HASH : GADPP_WIRE_TRUNCATED);
            assert_true(y.offset <= (size_t)cut);
        }
        B[n] = 0;
        assert_int_equal(fault_of((gadpp_msg_type)t, B, (size_t)n + 1, &y), GADPP_WIRE_TRAILING);
        assert_int_equal(y.offset, n);
    }
}

/* ---- fingerprint ---- */

static void test_wrong_fingerprint_fails(void **state)
{
    gadpp_wire_why y;
    (void)state;
    make_fixtures();
    for (int t = 0; t < GADPP_MSG_N_TYPES; t++) {
        int n = encode_fixture((gadpp_msg_type)t);
        /* every other type refuses this one's bytes */
        for (int u = 0; u < GADPP_MSG_N_TYPES; u++)
            if (u != t)
                assert_int_equal(fault_of((gadpp_msg_type)u, B, (size_t)n, &y), GADPP_WIRE_HASH);
        for (int bit = 0; bit < 64; bit++) {
            B[bit / 8] ^= (uint8_t)(1u << bit % 8);
            assert_int_equal(fault_of((gadpp_msg_type)t, B, (size_t)n, &y), GADPP_WIRE_HASH);
            B[bit / 8] ^= (uint8_t)(1u << bit % 8);
        }
        assert_int_equal(gadpp_msg_wire_ok((gadpp_msg_type)t, B, (size_t)n), 1);
    }
}

/* ---- counts ---- */

static int64_t get_be(const uint8_t *p, int bytes)
{
    uint64_t v = 0;
    for (int i = 0; i < bytes; i++)
        v = v << 8 | p[i];
    if ((v >> (8 * bytes - 1)) & 1)
        v |= bytes < 8 ? ~(uint64_t)0 << (8 * bytes) : 0;
    return (int64_t)v;
}

static void put_be(uint8_t *p, int bytes, int64_t value)
{
    uint64_t v = (uint64_t)value;
    for (int i = bytes - 1; i >= 0; i--, v >>= 8)
        p[i] = (uint8_t)v;
}

typedef struct count_case {
    gadpp_msg_type type;
    const char *field;
    size_t offset;          /* in the fixture's encoding */
    int bytes;
    int64_t genuine;        /* the fixture's value there */
    int64_t max;
} count_case;

/* Wire sizes from msgs/gadpp.lcm: fingerprint 8, header_t 46, obstacle_t
 * before n_vertices 45 (id 4, shape 1, five doubles), then 16 a vertex. */
#define HASH 8
#define HDR 46
#define OBS_PRE 45
static const count_case COUNTS[] = {
    { GADPP_MSG_OBSTACLE, "n_vertices", HASH + OBS_PRE, 2, 4, GADPP_MSG_MAX_VERTICES },
    { GADPP_MSG_GROUND_TRUTH, "n_obstacles", HASH + HDR, 2, 3, GADPP_MSG_MAX_OBSTACLES },
    /* the first obstacle's */
    { GADPP_MSG_GROUND_TRUTH, "n_vertices", HASH + HDR + 2 + OBS_PRE, 2, 4, GADPP_MSG_MAX_VERTICES },
    { GADPP_MSG_REPORT, "n_detections", HASH + HDR + 16, 2, 3, GADPP_MSG_MAX_DETECTIONS },
    { GADPP_MSG_TRACK_EVENT, "n_vertices", HASH + 1 + OBS_PRE, 2, 4, GADPP_MSG_MAX_VERTICES },
    { GADPP_MSG_ALERT, "n_events", HASH + HDR + 17, 2, 2, GADPP_MSG_MAX_EVENTS },
    /* the second event's polygon: after the first event (a disc, 1 + 47 + 8) */
    { GADPP_MSG_ALERT, "n_vertices", HASH + HDR + 19 + 56 + 1 + OBS_PRE, 2, 4,
      GADPP_MSG_MAX_VERTICES },
    /* scan_t: sense_utime, pose (3 doubles), three floats, then n_ranges */
    { GADPP_MSG_SCAN, "n_ranges", HASH + HDR + 8 + 24 + 12, 2, 6, GADPP_MSG_MAX_BEAMS },
    { GADPP_MSG_TRACKS, "n_tracks", HASH + HDR, 2, 2, GADPP_MSG_MAX_TRACKS },
    { GADPP_MSG_PATH, "n_alerts", HASH + HDR + 16, 2, 2, GADPP_MSG_MAX_ALERTS },
    { GADPP_MSG_PATH, "n_ctrl", HASH + HDR + 18 + 2 * 12 + 42, 2, 4, GADPP_MSG_MAX_CTRL },
    { GADPP_MSG_PATH, "n_points", HASH + HDR + 18 + 2 * 12 + 44 + 4 * 16, 4, 5,
      GADPP_MSG_MAX_POINTS },
};
#define N_COUNTS (sizeof COUNTS / sizeof COUNTS[0])

static void expect_count_fault(const count_case *c, int n, int64_t value, gadpp_wire_fault want)
{
    gadpp_wire_why y;
    gadpp_wire_fault f;
    put_be(B + c->offset, c->bytes, value);
    f = fault_of(c->type, B, (size_t)n, &y);
    if (f != want)
        fail_msg("%s.%s = %lld: %s (%s), expected %s", gadpp_msg_type_name(c->type), c->field,
                 (long long)value, gadpp_wire_fault_name(f), y.text, gadpp_wire_fault_name(want));
    assert_string_equal(y.field, c->field);
    assert_int_equal(y.value, value);
    assert_int_equal(y.offset, c->offset);
    assert_non_null(strstr(y.text, c->field));
}

static void test_negative_counts_fail(void **state)
{
    (void)state;
    make_fixtures();
    for (size_t i = 0; i < N_COUNTS; i++) {
        const count_case *c = &COUNTS[i];
        int n = encode_fixture(c->type);
        int64_t lowest = c->bytes == 2 ? INT16_MIN : INT32_MIN;
        assert_int_equal(get_be(B + c->offset, c->bytes), c->genuine);
        expect_count_fault(c, n, -1, GADPP_WIRE_NEGATIVE);
        expect_count_fault(c, n, lowest, GADPP_WIRE_NEGATIVE);
        put_be(B + c->offset, c->bytes, c->genuine);
        assert_int_equal(gadpp_msg_wire_ok(c->type, B, (size_t)n), 1);
    }
}

static void test_oversized_counts_fail(void **state)
{
    gadpp_wire_why y;
    (void)state;
    make_fixtures();
    for (size_t i = 0; i < N_COUNTS; i++) {
        const count_case *c = &COUNTS[i];
        int n = encode_fixture(c->type);
        int64_t highest = c->bytes == 2 ? INT16_MAX : INT32_MAX;
        expect_count_fault(c, n, c->max + 1, GADPP_WIRE_COUNT);
        expect_count_fault(c, n, highest, GADPP_WIRE_COUNT);
        /* one more or one fewer element than the bytes hold */
        put_be(B + c->offset, c->bytes, c->genuine + 1);
        assert_int_equal(gadpp_msg_wire_check(c->type, B, (size_t)n, &y), 0);
        put_be(B + c->offset, c->bytes, c->genuine - 1);
        assert_int_equal(gadpp_msg_wire_check(c->type, B, (size_t)n, &y), 0);
    }
}

/* A path_t whose n_points makes LCM's int byte count 8 * n wrap: refused
 * by its value, whatever the length (the decoder would write through the
 * NULL array its malloc returned, or "decode" with a negative count). */
static void test_counts_whose_byte_size_overflows_int_fail(void **state)
{
    static const int64_t wrap[] = { 0x10000000, 0x10000001, 0x1fffffff, 0x20000000,
                                    0x40000000, 0x7fffffff };
    const count_case *c = &COUNTS[N_COUNTS - 1];
    (void)state;
    make_fixtures();
    assert_string_equal(c->field, "n_points");
    for (size_t i = 0; i < sizeof wrap / sizeof wrap[0]; i++) {
        int n = encode_fixture(GADPP_MSG_PATH);
        expect_count_fault(c, n, wrap[i], GADPP_WIRE_COUNT);
        /* and in a buffer cut right after the count (the 100-byte attack) */
        expect_count_fault(c, (int)c->offset + 4, wrap[i], GADPP_WIRE_COUNT);
    }
    for (int64_t v = INT32_MIN; v < 0; v += 0x10000000) {
        int n = encode_fixture(GADPP_MSG_PATH);
        expect_count_fault(c, n, v, GADPP_WIRE_NEGATIVE);
    }
}

/* Real data at each limit passes, one element more fails by its count. */
static gadpp_obstacle_t big_obs[GADPP_MSG_MAX_OBSTACLES + 1];
static gadpp_detection_t big_dets[GADPP_MSG_MAX_DETECTIONS + 1];
static gadpp_track_event_t big_events[GADPP_MSG_MAX_EVENTS + 1];
static double big_d[GADPP_MSG_MAX_POINTS + 1];
static int32_t big_i32[GADPP_MSG_MAX_ALERTS + 1];
static int64_t big_i64[GADPP_MSG_MAX_ALERTS + 1];
static float big_f[GADPP_MSG_MAX_BEAMS + 1];
static gadpp_track_t big_tracks[GADPP_MSG_MAX_TRACKS + 1];

static void at_limit(gadpp_msg_type t, const void *m, int64_t max, const char *field)
{
    gadpp_wire_why y;
    int n = encode(t, m, B, (int)sizeof B);
    assert_true(n > 0);
    if (fault_of(t, B, (size_t)n, &y) != GADPP_WIRE_OK)
        fail_msg("%s with %s = %lld refused: %s", gadpp_msg_type_name(t), field,
                 (long long)max, y.text);
    assert_int_equal(decode(t, B, n), n);
    (void)field;
}

static void over_limit(gadpp_msg_type t, const void *m, int64_t max, const char *field)
{
    gadpp_wire_why y;
    int n = encode(t, m, B, (int)sizeof B);
    assert_true(n > 0);
    assert_int_equal(fault_of(t, B, (size_t)n, &y), GADPP_WIRE_COUNT);
    assert_string_equal(y.field, field);
    assert_int_equal(y.value, max + 1);
}

static void test_limits_with_real_data(void **state)
{
    (void)state;
    make_fixtures();
    for (int i = 0; i <= GADPP_MSG_MAX_POINTS; i++)
        big_d[i] = i * 0.001;
    for (int i = 0; i <= GADPP_MSG_MAX_OBSTACLES; i++)
        obstacle(&big_obs[i], i, 0);
    for (int i = 0; i <= GADPP_MSG_MAX_EVENTS; i++) {
        big_events[i].kind = GADPP_TRACK_EVENT_T_PRESENT;
        obstacle(&big_events[i].track, i, 0);
    }

    F.obstacle.vertex_x = F.obstacle.vertex_y = big_d;
    F.obstacle.n_vertices = GADPP_MSG_MAX_VERTICES;
    at_limit(GADPP_MSG_OBSTACLE, &F.obstacle, GADPP_MSG_MAX_VERTICES, "n_vertices");
    F.obstacle.n_vertices++;
    over_limit(GADPP_MSG_OBSTACLE, &F.obstacle, GADPP_MSG_MAX_VERTICES, "n_vertices");

    F.truth.obstacles = big_obs;
    F.truth.n_obstacles = GADPP_MSG_MAX_OBSTACLES;
    at_limit(GADPP_MSG_GROUND_TRUTH, &F.truth, GADPP_MSG_MAX_OBSTACLES, "n_obstacles");
    F.truth.n_obstacles++;
    over_limit(GADPP_MSG_GROUND_TRUTH, &F.truth, GADPP_MSG_MAX_OBSTACLES, "n_obstacles");

    F.scan.ranges = big_f;
    F.scan.n_ranges = GADPP_MSG_MAX_BEAMS;
    at_limit(GADPP_MSG_SCAN, &F.scan, GADPP_MSG_MAX_BEAMS, "n_ranges");
    F.scan.n_ranges++;
    over_limit(GADPP_MSG_SCAN, &F.scan, GADPP_MSG_MAX_BEAMS, "n_ranges");

    for (int i = 0; i <= GADPP_MSG_MAX_TRACKS; i++)
        big_tracks[i] = F.track;
    F.tracks.tracks = big_tracks;
    F.tracks.n_tracks = GADPP_MSG_MAX_TRACKS;
    at_limit(GADPP_MSG_TRACKS, &F.tracks, GADPP_MSG_MAX_TRACKS, "n_tracks");
    F.tracks.n_tracks++;
    over_limit(GADPP_MSG_TRACKS, &F.tracks, GADPP_MSG_MAX_TRACKS, "n_tracks");

    F.report.detections = big_dets;
    F.report.n_detections = GADPP_MSG_MAX_DETECTIONS;
    at_limit(GADPP_MSG_REPORT, &F.report, GADPP_MSG_MAX_DETECTIONS, "n_detections");
    F.report.n_detections++;
    over_limit(GADPP_MSG_REPORT, &F.report, GADPP_MSG_MAX_DETECTIONS, "n_detections");

    F.alert.events = big_events;
    F.alert.n_events = GADPP_MSG_MAX_EVENTS;
    at_limit(GADPP_MSG_ALERT, &F.alert, GADPP_MSG_MAX_EVENTS, "n_events");
    F.alert.n_events++;
    over_limit(GADPP_MSG_ALERT, &F.alert, GADPP_MSG_MAX_EVENTS, "n_events");

    F.path.alert_sender = big_i32;
    F.path.alert_seq = big_i64;
    F.path.n_alerts = GADPP_MSG_MAX_ALERTS;
    at_limit(GADPP_MSG_PATH, &F.path, GADPP_MSG_MAX_ALERTS, "n_alerts");
    F.path.n_alerts++;
    over_limit(GADPP_MSG_PATH, &F.path, GADPP_MSG_MAX_ALERTS, "n_alerts");
    F.path.n_alerts = 0;
    F.path.ctrl_x = F.path.ctrl_y = big_d;
    F.path.n_ctrl = GADPP_MSG_MAX_CTRL;
    at_limit(GADPP_MSG_PATH, &F.path, GADPP_MSG_MAX_CTRL, "n_ctrl");
    F.path.n_ctrl++;
    over_limit(GADPP_MSG_PATH, &F.path, GADPP_MSG_MAX_CTRL, "n_ctrl");
    F.path.n_ctrl = 4;
    F.path.point_x = F.path.point_y = big_d;
    F.path.n_points = GADPP_MSG_MAX_POINTS;
    at_limit(GADPP_MSG_PATH, &F.path, GADPP_MSG_MAX_POINTS, "n_points");
    F.path.n_points++;
    over_limit(GADPP_MSG_PATH, &F.path, GADPP_MSG_MAX_POINTS, "n_points");
}

/* ---- arguments, names ---- */

static void test_bad_arguments(void **state)
{
    gadpp_wire_why y;
    int n;
    (void)state;
    make_fixtures();
    n = encode_fixture(GADPP_MSG_PATH);
    assert_int_equal(fault_of(GADPP_MSG_PATH, NULL, (size_t)n, &y), GADPP_WIRE_ARGS);
    assert_int_equal(fault_of((gadpp_msg_type)-1, B, (size_t)n, &y), GADPP_WIRE_ARGS);
    assert_int_equal(fault_of(GADPP_MSG_N_TYPES, B, (size_t)n, &y), GADPP_WIRE_ARGS);
    /* refused on the length alone, before any byte past the buffer is read */
    assert_int_equal(fault_of(GADPP_MSG_PATH, B, (size_t)INT_MAX + 1, &y), GADPP_WIRE_TOO_LONG);
    assert_int_equal(fault_of(GADPP_MSG_PATH, B, SIZE_MAX, &y), GADPP_WIRE_TOO_LONG);
    assert_int_equal(gadpp_msg_wire_check(GADPP_MSG_PATH, B, (size_t)n, NULL), 1);
    assert_int_equal(gadpp_msg_wire_check(GADPP_MSG_PATH, B, (size_t)n - 1, NULL), 0);
}

static void test_names(void **state)
{
    (void)state;
    assert_string_equal(gadpp_msg_type_name(GADPP_MSG_PATH), "path_t");
    assert_string_equal(gadpp_msg_type_name(GADPP_MSG_N_TYPES), "unknown");
    assert_string_equal(gadpp_msg_type_name((gadpp_msg_type)-3), "unknown");
    assert_string_equal(gadpp_wire_fault_name(GADPP_WIRE_TRUNCATED), "truncated");
    assert_string_equal(gadpp_wire_fault_name(GADPP_WIRE_N_FAULTS), "unknown");
    for (int f = 0; f < GADPP_WIRE_N_FAULTS; f++)
        assert_string_not_equal(gadpp_wire_fault_name((gadpp_wire_fault)f), "unknown");
}

/* The walker knows every struct of msgs/gadpp.lcm by name, and every field
 * type there is one it walks: a string (int32 length with its NUL, then
 * the bytes) or a boolean would need a new kind of row in msg_wire.c. */
static void test_every_lcm_type_is_known(void **state)
{
    static const char *const known[] = {
        "const", "int8_t", "int16_t", "int32_t", "int64_t", "float", "double", "byte",
        "header_t", "obstacle_t", "detection_t", "track_event_t", "track_t"
    };
    FILE *f = fopen(GADPP_SRC_ROOT "/msgs/gadpp.lcm", "r");
    char line[512], name[128], first[128];
    int n_structs = 0, in_struct = 0;
    (void)state;
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        char *c = strstr(line, "//");
        if (c)
            *c = '\0';
        if (sscanf(line, " struct %127s", name) == 1) {
            int found = 0;
            for (int t = 0; t < GADPP_MSG_N_TYPES; t++)
                found |= strcmp(gadpp_msg_type_name((gadpp_msg_type)t), name) == 0;
            if (!found)
                fail_msg("msgs/gadpp.lcm: struct %s is not a gadpp_msg_type", name);
            n_structs++;
            continue;
        }
        if (strchr(line, '{')) {
            in_struct = 1;
            continue;
        }
        if (strchr(line, '}')) {
            in_struct = 0;
            continue;
        }
        if (in_struct && sscanf(line, " %127s", first) == 1) {
            int ok = 0;
            for (size_t k = 0; k < sizeof known / sizeof known[0]; k++)
                ok |= strcmp(first, known[k]) == 0;
            if (!ok)
                fail_msg("msgs/gadpp.lcm: field type %s is not walked by msg_wire.c", first);
        }
    }
    fclose(f);
    assert_int_equal(n_structs, GADPP_MSG_N_TYPES);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_genuine_messages_pass),
        cmocka_unit_test(test_empty_arrays_pass),
        cmocka_unit_test(test_every_truncation_and_one_extra_byte_fail),
        cmocka_unit_test(test_wrong_fingerprint_fails),
        cmocka_unit_test(test_negative_counts_fail),
        cmocka_unit_test(test_oversized_counts_fail),
        cmocka_unit_test(test_counts_whose_byte_size_overflows_int_fail),
        cmocka_unit_test(test_limits_with_real_data),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_every_lcm_type_is_known),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
