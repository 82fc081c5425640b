/*
 * wire.c - bounded, allocation-free decoding and plain encoding of the
 * firmware's messages (see wire.h).
 */
#include <fw/wire.h>
#include "fw_util.h"

#define NODE_ID_MAX 999 /* GADPP_SENDER_NODE_MAX in gadpp_msgs/channels.h */

/* lcm-gen returns -1 for "does not fit"; maxlen is an int in its API. */
static int cap_int(size_t cap)
{
    return cap > (size_t)0x7fffffff ? 0x7fffffff : (int)cap;
}

static int hash_ok(const uint8_t *buf, int len, int64_t want, int *pos)
{
    int64_t h;
    if (__int64_t_decode_array(buf, 0, len, &h, 1) != 8)
        return 0;
    *pos = 8;
    return h == want;
}

static int header_check(const gadpp_header_t *h)
{
    if (h->version != GADPP_HEADER_T_VERSION)
        return FW_WIRE_VERSION;
    if (h->sender < 1 || h->sender > NODE_ID_MAX || h->seq < 0)
        return FW_WIRE_INVALID;
    return FW_WIRE_OK;
}

#define STEP(call)                     \
    do {                               \
        int l_ = (call);               \
        if (l_ < 0)                    \
            return FW_WIRE_MALFORMED;  \
        pos += l_;                     \
    } while (0)

int fw_wire_decode_report(const uint8_t *buf, size_t len, gadpp_report_t *r,
                          gadpp_detection_t *dets, int cap)
{
    int n = cap_int(len), pos = 0, st, i;
    if (!buf || !hash_ok(buf, n, __gadpp_report_t_get_hash(), &pos))
        return FW_WIRE_MALFORMED;
    STEP(__gadpp_header_t_decode_array(buf, pos, n - pos, &r->hdr, 1));
    STEP(__int32_t_decode_array(buf, pos, n - pos, &r->node_id, 1));
    STEP(__int32_t_decode_array(buf, pos, n - pos, &r->cluster_id, 1));
    STEP(__int64_t_decode_array(buf, pos, n - pos, &r->sense_utime, 1));
    STEP(__int16_t_decode_array(buf, pos, n - pos, &r->n_detections, 1));
    if (r->n_detections < 0 || r->n_detections > cap)
        return FW_WIRE_MALFORMED;
    r->detections = dets;
    STEP(__gadpp_detection_t_decode_array(buf, pos, n - pos, dets, r->n_detections));
    if (pos != n)
        return FW_WIRE_MALFORMED;
    if ((st = header_check(&r->hdr)) != FW_WIRE_OK)
        return st;
    if (r->node_id != r->hdr.sender || r->cluster_id < 0)
        return FW_WIRE_INVALID;
    for (i = 0; i < r->n_detections; i++) {
        const gadpp_detection_t *d = &dets[i];
        if (!fw_finite_d(d->x) || !fw_finite_d(d->y) || !fw_finite_d(d->radius) || d->radius < 0 ||
            d->x < -1e6 || d->x > 1e6 || d->y < -1e6 || d->y > 1e6 || d->radius > 1e6)
            return FW_WIRE_INVALID;
    }
    return FW_WIRE_OK;
}

int fw_wire_decode_heartbeat(const uint8_t *buf, size_t len, gadpp_heartbeat_t *h)
{
    int n = cap_int(len), pos = 0, st;
    if (!buf || !hash_ok(buf, n, __gadpp_heartbeat_t_get_hash(), &pos))
        return FW_WIRE_MALFORMED;
    /* heartbeat_t has no variable-length array: its generated decoder
     * allocates nothing */
    STEP(__gadpp_heartbeat_t_decode_array(buf, pos, n - pos, h, 1));
    if (pos != n)
        return FW_WIRE_MALFORMED;
    if ((st = header_check(&h->hdr)) != FW_WIRE_OK)
        return st;
    if (h->node_id != h->hdr.sender || h->cluster_id < 0 || h->head_term < 0 ||
        (h->role != GADPP_HEARTBEAT_T_ROLE_MEMBER && h->role != GADPP_HEARTBEAT_T_ROLE_HEAD) ||
        h->head_id < 0 || h->head_id > NODE_ID_MAX || !fw_finite_d(h->x) || !fw_finite_d(h->y))
        return FW_WIRE_INVALID;
    return FW_WIRE_OK;
}

static void fill_header(gadpp_header_t *g, const fw_wire_hdr *h)
{
    fw_memset(g, 0, sizeof *g); /* mac all zero: unauthenticated */
    g->version = GADPP_HEADER_T_VERSION;
    g->sender = h->sender;
    g->seq = h->seq;
    g->utime = h->utime;
    g->boot_id = h->boot_id;
}

static int finish(int len)
{
    return len < 0 ? FW_WIRE_NOSPC : len;
}

int fw_wire_encode_report(uint8_t *buf, size_t cap, const fw_wire_hdr *h, int32_t cluster,
                          int64_t sense_utime, const gadpp_detection_t *dets, int n)
{
    gadpp_report_t r;
    if (n < 0 || n > FW_DET_MAX)
        return FW_WIRE_INVALID;
    fill_header(&r.hdr, h);
    r.node_id = h->sender;
    r.cluster_id = cluster;
    r.sense_utime = sense_utime;
    r.n_detections = (int16_t)n;
    r.detections = (gadpp_detection_t *)dets; /* encode only reads it */
    if (gadpp_report_t_encoded_size(&r) > cap_int(cap))
        return FW_WIRE_NOSPC;
    return finish(gadpp_report_t_encode(buf, 0, cap_int(cap), &r));
}

int fw_wire_encode_heartbeat(uint8_t *buf, size_t cap, const fw_wire_hdr *h, int32_t cluster,
                             int8_t role, int32_t head_id, gadpp_real x, gadpp_real y,
                             int64_t head_term)
{
    gadpp_heartbeat_t b;
    fill_header(&b.hdr, h);
    b.node_id = h->sender;
    b.cluster_id = cluster;
    b.role = role;
    b.head_id = head_id;
    b.x = (double)x;
    b.y = (double)y;
    b.head_term = head_term;
    if (gadpp_heartbeat_t_encoded_size(&b) > cap_int(cap))
        return FW_WIRE_NOSPC;
    return finish(gadpp_heartbeat_t_encode(buf, 0, cap_int(cap), &b));
}

int fw_wire_encode_alert(uint8_t *buf, size_t cap, const fw_wire_hdr *h, int32_t cluster,
                         int32_t head_id, int64_t head_term, int snapshot,
                         const fw_event *ev, int n, gadpp_track_event_t *scratch)
{
    gadpp_alert_t a;
    int i;
    if (n < 0 || n > FW_TRACK_MAX)
        return FW_WIRE_INVALID;
    fill_header(&a.hdr, h);
    a.cluster_id = cluster;
    a.head_id = head_id;
    a.head_term = head_term;
    a.snapshot = (int8_t)(snapshot ? 1 : 0);
    a.n_events = (int16_t)n;
    a.events = scratch;
    for (i = 0; i < n; i++) {
        gadpp_track_event_t *t = &scratch[i];
        fw_memset(t, 0, sizeof *t);
        t->kind = ev[i].kind;
        t->track.id = ev[i].track_id;
        t->track.shape = GADPP_OBSTACLE_T_SHAPE_CIRCLE;
        t->track.x = (double)ev[i].x;
        t->track.y = (double)ev[i].y;
        t->track.vx = (double)ev[i].vx;
        t->track.vy = (double)ev[i].vy;
        t->track.radius = (double)ev[i].radius;
        t->track.n_vertices = 0;
        t->track.vertex_x = NULL;
        t->track.vertex_y = NULL;
        t->last_seen_utime = ev[i].last_seen_us;
    }
    if (gadpp_alert_t_encoded_size(&a) > cap_int(cap))
        return FW_WIRE_NOSPC;
    return finish(gadpp_alert_t_encode(buf, 0, cap_int(cap), &a));
}
