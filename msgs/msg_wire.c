/*
 * msg_wire.c - the wire pre-check of every GADPP message (see msg_wire.h).
 *
 * Each type is a table of its fields, one row per field of msgs/gadpp.lcm
 * in declaration order, which one walker interprets. A new field in
 * gadpp.lcm changes the generated fingerprint, so until its row is added
 * here every genuine message of that type fails the check (and
 * tests/unit/test_msg_wire.c says so) instead of passing with a wrong layout.
 */
#include <gadpp_msgs/msg_wire.h>

#include <limits.h>
#include <stdio.h>
#include <string.h>

#include "gadpp_alert_t.h"
#include "gadpp_detection_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_header_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_obstacle_t.h"
#include "gadpp_path_t.h"
#include "gadpp_scan_t.h"
#include "gadpp_track_t.h"
#include "gadpp_tracks_t.h"
#include "gadpp_report_t.h"
#include "gadpp_robot_state_t.h"
#include "gadpp_track_event_t.h"

typedef enum wire_kind {
    W_BYTES,        /* scalars and fixed-size arrays: `size` bytes */
    W_COUNT16,      /* an int16_t count that later arrays are sized by */
    W_COUNT32,      /* an int32_t count */
    W_ARRAY,        /* `count_of` elements of `size` bytes */
    W_STRUCT,       /* one nested `type`, without its fingerprint */
    W_STRUCTS       /* `count_of` nested `type`s */
} wire_kind;

typedef struct wire_field {
    const char *name;
    wire_kind kind;
    int size;               /* W_BYTES, W_ARRAY */
    int32_t max;            /* W_COUNT16, W_COUNT32 */
    const char *count_of;   /* W_ARRAY, W_STRUCTS: an earlier count field */
    gadpp_msg_type type;    /* W_STRUCT, W_STRUCTS */
} wire_field;

#define F_BYTES(n, s) { n, W_BYTES, s, 0, NULL, GADPP_MSG_HEADER }
#define F_COUNT16(n, m) { n, W_COUNT16, 2, m, NULL, GADPP_MSG_HEADER }
#define F_COUNT32(n, m) { n, W_COUNT32, 4, m, NULL, GADPP_MSG_HEADER }
#define F_ARRAY(n, s, c) { n, W_ARRAY, s, 0, c, GADPP_MSG_HEADER }
#define F_STRUCT(n, t) { n, W_STRUCT, 0, 0, NULL, t }
#define F_STRUCTS(n, t, c) { n, W_STRUCTS, 0, 0, c, t }

static const wire_field header_fields[] = {
    F_BYTES("version", 2),
    F_BYTES("sender", 4),
    F_BYTES("seq", 8),
    F_BYTES("utime", 8),
    F_BYTES("boot_id", 8),
    F_BYTES("mac", 16),
};

static const wire_field obstacle_fields[] = {
    F_BYTES("id", 4),
    F_BYTES("shape", 1),
    F_BYTES("x", 8),
    F_BYTES("y", 8),
    F_BYTES("vx", 8),
    F_BYTES("vy", 8),
    F_BYTES("radius", 8),
    F_COUNT16("n_vertices", GADPP_MSG_MAX_VERTICES),
    F_ARRAY("vertex_x", 8, "n_vertices"),
    F_ARRAY("vertex_y", 8, "n_vertices"),
};

static const wire_field ground_truth_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_COUNT16("n_obstacles", GADPP_MSG_MAX_OBSTACLES),
    F_STRUCTS("obstacles", GADPP_MSG_OBSTACLE, "n_obstacles"),
};

static const wire_field detection_fields[] = {
    F_BYTES("x", 8),
    F_BYTES("y", 8),
    F_BYTES("radius", 8),
    F_BYTES("range", 4),
};

static const wire_field report_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_BYTES("node_id", 4),
    F_BYTES("cluster_id", 4),
    F_BYTES("sense_utime", 8),
    F_COUNT16("n_detections", GADPP_MSG_MAX_DETECTIONS),
    F_STRUCTS("detections", GADPP_MSG_DETECTION, "n_detections"),
};

static const wire_field heartbeat_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_BYTES("node_id", 4),
    F_BYTES("cluster_id", 4),
    F_BYTES("role", 1),
    F_BYTES("head_id", 4),
    F_BYTES("x", 8),
    F_BYTES("y", 8),
    F_BYTES("head_term", 8),
};

static const wire_field track_event_fields[] = {
    F_BYTES("kind", 1),
    F_STRUCT("track", GADPP_MSG_OBSTACLE),
    F_BYTES("last_seen_utime", 8),
};

static const wire_field alert_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_BYTES("cluster_id", 4),
    F_BYTES("head_id", 4),
    F_BYTES("head_term", 8),
    F_BYTES("snapshot", 1),
    F_COUNT16("n_events", GADPP_MSG_MAX_EVENTS),
    F_STRUCTS("events", GADPP_MSG_TRACK_EVENT, "n_events"),
};

static const wire_field robot_state_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_BYTES("x", 8),
    F_BYTES("y", 8),
    F_BYTES("heading", 8),
    F_BYTES("v", 8),
    F_BYTES("omega", 8),
    F_BYTES("goal_x", 8),
    F_BYTES("goal_y", 8),
    F_BYTES("radius", 8),
    F_BYTES("plan_id", 8),
    F_BYTES("status", 1),
    F_BYTES("collisions", 4),
};

static const wire_field path_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_BYTES("plan_id", 8),
    F_BYTES("based_on_robot_seq", 8),
    F_COUNT16("n_alerts", GADPP_MSG_MAX_ALERTS),
    F_ARRAY("alert_sender", 4, "n_alerts"),
    F_ARRAY("alert_seq", 8, "n_alerts"),
    F_BYTES("start_x", 8),
    F_BYTES("start_y", 8),
    F_BYTES("start_heading", 8),
    F_BYTES("goal_x", 8),
    F_BYTES("goal_y", 8),
    F_BYTES("degree", 2),
    F_COUNT16("n_ctrl", GADPP_MSG_MAX_CTRL),
    F_ARRAY("ctrl_x", 8, "n_ctrl"),
    F_ARRAY("ctrl_y", 8, "n_ctrl"),
    F_COUNT32("n_points", GADPP_MSG_MAX_POINTS),
    F_ARRAY("point_x", 8, "n_points"),
    F_ARRAY("point_y", 8, "n_points"),
    F_BYTES("length", 8),
    F_BYTES("plan_ms", 8),
};

static const wire_field scan_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_BYTES("sense_utime", 8),
    F_BYTES("x", 8),
    F_BYTES("y", 8),
    F_BYTES("heading", 8),
    F_BYTES("angle_min", 4),
    F_BYTES("angle_step", 4),
    F_BYTES("range_max", 4),
    F_COUNT16("n_ranges", GADPP_MSG_MAX_BEAMS),
    F_ARRAY("ranges", 4, "n_ranges"),
};

static const wire_field track_fields[] = {
    F_BYTES("id", 4),
    F_BYTES("x", 8),
    F_BYTES("y", 8),
    F_BYTES("vx", 8),
    F_BYTES("vy", 8),
    F_BYTES("radius", 8),
    F_BYTES("pos_sigma", 8),
    F_BYTES("vel_sigma", 8),
    F_BYTES("utime", 8),
};

static const wire_field tracks_fields[] = {
    F_STRUCT("hdr", GADPP_MSG_HEADER),
    F_COUNT16("n_tracks", GADPP_MSG_MAX_TRACKS),
    F_STRUCTS("tracks", GADPP_MSG_TRACK, "n_tracks"),
};

/* Enough for the longest table (path_t); a longer one does not compile. */
#define WIRE_MAX_FIELDS 24
#define WIRE_FITS(f) typedef char wire_fits_##f[sizeof f / sizeof f[0] <= WIRE_MAX_FIELDS ? 1 : -1]
WIRE_FITS(header_fields);
WIRE_FITS(obstacle_fields);
WIRE_FITS(ground_truth_fields);
WIRE_FITS(detection_fields);
WIRE_FITS(report_fields);
WIRE_FITS(heartbeat_fields);
WIRE_FITS(track_event_fields);
WIRE_FITS(alert_fields);
WIRE_FITS(robot_state_fields);
WIRE_FITS(path_fields);
WIRE_FITS(scan_fields);
WIRE_FITS(track_fields);
WIRE_FITS(tracks_fields);
#undef WIRE_FITS

typedef struct wire_type {
    const char *name;
    int64_t (*hash)(void);
    const wire_field *fields;
    int n_fields;
} wire_type;

#define T(name, pfx, f) { name, __gadpp_##pfx##_t_get_hash, f, (int)(sizeof f / sizeof f[0]) }
static const wire_type types[GADPP_MSG_N_TYPES] = {
    [GADPP_MSG_HEADER] = T("header_t", header, header_fields),
    [GADPP_MSG_OBSTACLE] = T("obstacle_t", obstacle, obstacle_fields),
    [GADPP_MSG_GROUND_TRUTH] = T("ground_truth_t", ground_truth, ground_truth_fields),
    [GADPP_MSG_DETECTION] = T("detection_t", detection, detection_fields),
    [GADPP_MSG_REPORT] = T("report_t", report, report_fields),
    [GADPP_MSG_HEARTBEAT] = T("heartbeat_t", heartbeat, heartbeat_fields),
    [GADPP_MSG_TRACK_EVENT] = T("track_event_t", track_event, track_event_fields),
    [GADPP_MSG_ALERT] = T("alert_t", alert, alert_fields),
    [GADPP_MSG_ROBOT_STATE] = T("robot_state_t", robot_state, robot_state_fields),
    [GADPP_MSG_PATH] = T("path_t", path, path_fields),
    [GADPP_MSG_SCAN] = T("scan_t", scan, scan_fields),
    [GADPP_MSG_TRACK] = T("track_t", track, track_fields),
    [GADPP_MSG_TRACKS] = T("tracks_t", tracks, tracks_fields),
};
#undef T

static const char *const fault_names[GADPP_WIRE_N_FAULTS] = {
    "ok", "args", "too long", "hash", "truncated", "negative count", "count over limit",
    "string", "trailing bytes"
};

const char *gadpp_msg_type_name(gadpp_msg_type type)
{
    if ((int)type < 0 || type >= GADPP_MSG_N_TYPES)
        return "unknown";
    return types[type].name;
}

const char *gadpp_wire_fault_name(gadpp_wire_fault fault)
{
    if ((int)fault < 0 || fault >= GADPP_WIRE_N_FAULTS)
        return "unknown";
    return fault_names[fault];
}

typedef struct walker {
    const uint8_t *b;
    size_t len, pos;        /* pos <= len throughout */
    gadpp_wire_why *why;
} walker;

/* Records the first fault (the text only when someone will read it). */
static int fail(walker *w, gadpp_wire_fault f, const wire_type *t, const wire_field *fd,
                int64_t value, int32_t max)
{
    gadpp_wire_why *y = w->why;
    if (!y)
        return -1;
    y->fault = f;
    y->field = fd ? fd->name : "";
    y->offset = w->pos;
    y->value = value;
    switch (f) {
    case GADPP_WIRE_NEGATIVE:
        snprintf(y->text, sizeof y->text, "%s.%s = %lld at byte %zu is negative", t->name,
                 fd->name, (long long)value, w->pos);
        break;
    case GADPP_WIRE_COUNT:
        snprintf(y->text, sizeof y->text, "%s.%s = %lld at byte %zu, limit %ld", t->name,
                 fd->name, (long long)value, w->pos, (long)max);
        break;
    case GADPP_WIRE_TRUNCATED:
        snprintf(y->text, sizeof y->text, "truncated at %s.%s (byte %zu of %zu)", t->name,
                 fd->name, w->pos, w->len);
        break;
    case GADPP_WIRE_TRAILING:
        snprintf(y->text, sizeof y->text, "%zu trailing bytes after one complete %s",
                 w->len - w->pos, t->name);
        break;
    default:
        snprintf(y->text, sizeof y->text, "%s", fault_names[f]);
        break;
    }
    return -1;
}

static int64_t be_signed(const uint8_t *p, int bytes)
{
    uint64_t v = 0;
    for (int i = 0; i < bytes; i++)
        v = v << 8 | p[i];
    if (bytes < 8 && (v >> (8 * bytes - 1)) & 1)
        v |= ~(uint64_t)0 << (8 * bytes);
    return (int64_t)v;
}

/* The value of the count field `name` read earlier in this struct. */
static int64_t count_of(const wire_type *t, const int64_t *counts, int upto, const char *name)
{
    for (int i = upto - 1; i >= 0; i--)
        if ((t->fields[i].kind == W_COUNT16 || t->fields[i].kind == W_COUNT32) &&
            strcmp(t->fields[i].name, name) == 0)
            return counts[i];
    return -1;      /* a table error: test_msg_wire's genuine messages catch it */
}

/* Walks one `type` (no fingerprint) from w->pos; 0, or -1 with w->why set. */
static int walk(walker *w, gadpp_msg_type type)
{
    const wire_type *t = &types[type];
    int64_t counts[WIRE_MAX_FIELDS];
    for (int i = 0; i < t->n_fields; i++) {
        const wire_field *f = &t->fields[i];
        size_t left = w->len - w->pos;
        int64_t n;
        counts[i] = 0;
        switch (f->kind) {
        case W_BYTES:
            if (left < (size_t)f->size)
                return fail(w, GADPP_WIRE_TRUNCATED, t, f, 0, 0);
            w->pos += (size_t)f->size;
            break;
        case W_COUNT16:
        case W_COUNT32:
            if (left < (size_t)f->size)
                return fail(w, GADPP_WIRE_TRUNCATED, t, f, 0, 0);
            n = be_signed(w->b + w->pos, f->size);
            if (n < 0)
                return fail(w, GADPP_WIRE_NEGATIVE, t, f, n, f->max);
            if (n > f->max)
                return fail(w, GADPP_WIRE_COUNT, t, f, n, f->max);
            counts[i] = n;
            w->pos += (size_t)f->size;
            break;
        case W_ARRAY:
            /* n <= its limit (8192 at most): no product below overflows. */
            n = count_of(t, counts, i, f->count_of);
            if (n < 0 || left / (size_t)f->size < (size_t)n)
                return fail(w, GADPP_WIRE_TRUNCATED, t, f, 0, 0);
            w->pos += (size_t)n * (size_t)f->size;
            break;
        case W_STRUCT:
            if (walk(w, f->type) < 0)
                return -1;
            break;
        case W_STRUCTS:
            n = count_of(t, counts, i, f->count_of);
            if (n < 0)
                return fail(w, GADPP_WIRE_TRUNCATED, t, f, 0, 0);
            for (int64_t k = 0; k < n; k++)
                if (walk(w, f->type) < 0)
                    return -1;
            break;
        }
    }
    return 0;
}

int gadpp_msg_wire_check(gadpp_msg_type type, const void *buf, size_t len, gadpp_wire_why *why)
{
    walker w;
    const wire_type *t;
    w.b = buf;
    w.len = len;
    w.pos = 0;
    w.why = why;
    if (why) {
        why->fault = GADPP_WIRE_OK;
        why->field = "";
        why->offset = 0;
        why->value = 0;
        why->text[0] = '\0';
    }
    if (!buf || (int)type < 0 || type >= GADPP_MSG_N_TYPES) {
        fail(&w, GADPP_WIRE_ARGS, NULL, NULL, 0, 0);
        if (why)
            snprintf(why->text, sizeof why->text, "%s", buf ? "unknown message type" : "no buffer");
        return 0;
    }
    t = &types[type];
    if (len > (size_t)INT_MAX) {
        fail(&w, GADPP_WIRE_TOO_LONG, t, NULL, 0, 0);
        if (why)
            snprintf(why->text, sizeof why->text, "%zu bytes, more than LCM decodes", len);
        return 0;
    }
    if (len < 8 || (uint64_t)be_signed(w.b, 8) != (uint64_t)t->hash()) {
        fail(&w, GADPP_WIRE_HASH, t, NULL, 0, 0);
        if (why)
            snprintf(why->text, sizeof why->text, "%zu bytes without the %s type hash", len,
                     t->name);
        return 0;
    }
    w.pos = 8;
    if (walk(&w, type) < 0)
        return 0;
    if (w.pos != len) {
        fail(&w, GADPP_WIRE_TRAILING, t, NULL, 0, 0);
        return 0;
    }
    return 1;
}

int gadpp_msg_wire_ok(gadpp_msg_type type, const void *buf, size_t len)
{
    return gadpp_msg_wire_check(type, buf, len, NULL);
}
