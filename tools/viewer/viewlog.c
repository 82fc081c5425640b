/*
 * viewlog.c - reading a run's event log for the replay viewer (viewlog.h).
 */
#include "viewlog.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include <gadpp_msgs/channels.h>

#include "gadpp_alert_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"
#include "gadpp_scan_t.h"
#include "gadpp_tracks_t.h"

/* An event's frame in lcm-logger's file format (LCM's eventlog.c): sync
 * word, event number, timestamp, channel length, data length, all
 * big-endian, then the channel and the data. */
#define VW_SYNC 0xEDA1DA01u
#define VW_FRAME_HEADER 28

void vw_run_init(vw_run *r)
{
    memset(r, 0, sizeof *r);
}

/* Grows *arr (elements of `size` bytes) to hold `more` beyond n; 0 or -1. */
static int grow(void **arr, int *cap, int n, int more, size_t size)
{
    void *p;
    long c;
    if (n + (long)more <= *cap)
        return 0;
    c = *cap ? *cap : 64;
    while (c < n + (long)more)
        c *= 2;
    if (c > 0x7fffffffL / 2)
        return -1;
    p = realloc(*arr, (size_t)c * size);
    if (!p)
        return -1;
    *arr = p;
    *cap = (int)c;
    return 0;
}

static int finite_all(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static void bad(vw_run *r, gadpp_msg_type type, const char *channel, const char *why)
{
    r->n_bad++;
    r->n_bad_type[type]++;
    if (!r->first_bad[0])
        snprintf(r->first_bad, sizeof r->first_bad, "%s (%s): %s", channel,
                 gadpp_msg_type_name(type), why);
}

/* The wire check first, always: the generated decoders trust the counts
 * they read (msg_wire.h). Returns 1 when the message may be decoded. */
static int check(vw_run *r, gadpp_msg_type type, const char *channel, const void *data, int len)
{
    gadpp_wire_why why;
    if (len < 0) {
        bad(r, type, channel, "negative length");
        return 0;
    }
    if (gadpp_msg_wire_check(type, data, (size_t)len, &why))
        return 1;
    bad(r, type, channel, why.text);
    return 0;
}

static int oom(char *err, size_t errlen, const char *what)
{
    snprintf(err, errlen, "out of memory keeping %s", what);
    return -1;
}

/* Starts a frame in s for `n` bodies; NULL when out of memory. */
static vw_frame *frame_new(vw_series *s, double t, int32_t sender, int64_t seq, int n)
{
    vw_frame *f;
    if (grow((void **)&s->frames, &s->cap_frames, s->n_frames, 1, sizeof *s->frames) < 0 ||
        grow((void **)&s->bodies, &s->cap_bodies, s->n_bodies, n, sizeof *s->bodies) < 0)
        return NULL;
    f = &s->frames[s->n_frames++];
    memset(f, 0, sizeof *f);
    f->t = t;
    f->sender = sender;
    f->seq = seq;
    f->first = s->n_bodies;
    return f;
}

static int obstacle_finite(const gadpp_obstacle_t *o)
{
    double v[5] = {o->x, o->y, o->vx, o->vy, o->radius};
    return finite_all(v, 5) && finite_all(o->vertex_x, o->n_vertices) &&
           finite_all(o->vertex_y, o->n_vertices);
}

static void body_from_obstacle(vw_body *b, const gadpp_obstacle_t *o, int kind)
{
    memset(b, 0, sizeof *b);
    b->id = o->id;
    b->kind = kind;
    b->shape = o->shape;
    b->x = o->x;
    b->y = o->y;
    b->vx = o->vx;
    b->vy = o->vy;
    b->radius = o->radius;
    /* The wire check bounds n_vertices by the same limit. */
    b->n_vertices = o->n_vertices;
    for (int i = 0; i < o->n_vertices; i++) {
        b->vert[2 * i] = (float)o->vertex_x[i];
        b->vert[2 * i + 1] = (float)o->vertex_y[i];
    }
}

static int add_state(vw_run *r, const char *ch, const void *data, int len, char *err, size_t el)
{
    gadpp_robot_state_t m;
    vw_pose *p;
    double v[4];
    if (!check(r, GADPP_MSG_ROBOT_STATE, ch, data, len) ||
        gadpp_robot_state_t_decode(data, 0, len, &m) < 0)
        return 0;
    v[0] = m.x; v[1] = m.y; v[2] = m.heading; v[3] = m.v;
    if (!finite_all(v, 4)) {
        bad(r, GADPP_MSG_ROBOT_STATE, ch, "non-finite pose or speed");
    } else if (grow((void **)&r->poses, &r->cap_poses, r->n_poses, 1, sizeof *r->poses) < 0) {
        gadpp_robot_state_t_decode_cleanup(&m);
        return oom(err, el, "robot states");
    } else {
        p = &r->poses[r->n_poses++];
        p->t = (double)m.hdr.utime / 1e6;
        p->x = m.x;
        p->y = m.y;
        p->heading = m.heading;
        p->v = m.v;
        p->status = m.status;
        p->collisions = m.collisions;
        p->plan_id = m.plan_id;
    }
    gadpp_robot_state_t_decode_cleanup(&m);
    return 0;
}

static int add_truth(vw_run *r, const char *ch, const void *data, int len, char *err, size_t el)
{
    gadpp_ground_truth_t m;
    vw_frame *f;
    int ok = 1;
    if (!check(r, GADPP_MSG_GROUND_TRUTH, ch, data, len) ||
        gadpp_ground_truth_t_decode(data, 0, len, &m) < 0)
        return 0;
    for (int i = 0; i < m.n_obstacles; i++)
        ok &= obstacle_finite(&m.obstacles[i]);
    if (!ok) {
        bad(r, GADPP_MSG_GROUND_TRUTH, ch, "non-finite obstacle");
        gadpp_ground_truth_t_decode_cleanup(&m);
        return 0;
    }
    f = frame_new(&r->truth, (double)m.hdr.utime / 1e6, m.hdr.sender, m.hdr.seq, m.n_obstacles);
    if (!f) {
        gadpp_ground_truth_t_decode_cleanup(&m);
        return oom(err, el, "ground truth");
    }
    for (int i = 0; i < m.n_obstacles; i++)
        body_from_obstacle(&r->truth.bodies[r->truth.n_bodies++], &m.obstacles[i], -1);
    f->n = m.n_obstacles;
    gadpp_ground_truth_t_decode_cleanup(&m);
    return 0;
}

static int add_alert(vw_run *r, const char *ch, const void *data, int len, char *err, size_t el)
{
    gadpp_alert_t m;
    vw_frame *f;
    int ok = 1;
    if (!check(r, GADPP_MSG_ALERT, ch, data, len) || gadpp_alert_t_decode(data, 0, len, &m) < 0)
        return 0;
    for (int i = 0; i < m.n_events; i++)
        ok &= obstacle_finite(&m.events[i].track);
    if (!ok) {
        bad(r, GADPP_MSG_ALERT, ch, "non-finite track");
        gadpp_alert_t_decode_cleanup(&m);
        return 0;
    }
    f = frame_new(&r->alerts, (double)m.hdr.utime / 1e6, m.hdr.sender, m.hdr.seq, m.n_events);
    if (!f) {
        gadpp_alert_t_decode_cleanup(&m);
        return oom(err, el, "alerts");
    }
    f->cluster = m.cluster_id;
    f->head_id = m.head_id;
    f->head_term = m.head_term;
    f->snapshot = m.snapshot;
    for (int i = 0; i < m.n_events; i++)
        body_from_obstacle(&r->alerts.bodies[r->alerts.n_bodies++], &m.events[i].track,
                           m.events[i].kind);
    f->n = m.n_events;
    gadpp_alert_t_decode_cleanup(&m);
    return 0;
}

static int add_tracks(vw_run *r, vw_series *s, const char *ch, const void *data, int len,
                      char *err, size_t el)
{
    gadpp_tracks_t m;
    vw_frame *f;
    int ok = 1;
    if (!check(r, GADPP_MSG_TRACKS, ch, data, len) || gadpp_tracks_t_decode(data, 0, len, &m) < 0)
        return 0;
    for (int i = 0; i < m.n_tracks; i++) {
        const gadpp_track_t *k = &m.tracks[i];
        double v[7] = {k->x, k->y, k->vx, k->vy, k->radius, k->pos_sigma, k->vel_sigma};
        ok &= finite_all(v, 7);
    }
    if (!ok) {
        bad(r, GADPP_MSG_TRACKS, ch, "non-finite track");
        gadpp_tracks_t_decode_cleanup(&m);
        return 0;
    }
    f = frame_new(s, (double)m.hdr.utime / 1e6, m.hdr.sender, m.hdr.seq, m.n_tracks);
    if (!f) {
        gadpp_tracks_t_decode_cleanup(&m);
        return oom(err, el, "tracks");
    }
    for (int i = 0; i < m.n_tracks; i++) {
        const gadpp_track_t *k = &m.tracks[i];
        vw_body *b = &s->bodies[s->n_bodies++];
        memset(b, 0, sizeof *b);
        b->id = k->id;
        b->kind = -1;
        b->x = k->x;
        b->y = k->y;
        b->vx = k->vx;
        b->vy = k->vy;
        b->radius = k->radius;
        b->pos_sigma = k->pos_sigma;
        b->vel_sigma = k->vel_sigma;
        b->t_est = (double)k->utime / 1e6;
    }
    f->n = m.n_tracks;
    gadpp_tracks_t_decode_cleanup(&m);
    return 0;
}

static int add_beat(vw_run *r, const char *ch, const void *data, int len, char *err, size_t el)
{
    gadpp_heartbeat_t m;
    vw_beat *b;
    if (!check(r, GADPP_MSG_HEARTBEAT, ch, data, len) ||
        gadpp_heartbeat_t_decode(data, 0, len, &m) < 0)
        return 0;
    if (!isfinite(m.x) || !isfinite(m.y)) {
        bad(r, GADPP_MSG_HEARTBEAT, ch, "non-finite node position");
    } else if (grow((void **)&r->beats, &r->cap_beats, r->n_beats, 1, sizeof *r->beats) < 0) {
        gadpp_heartbeat_t_decode_cleanup(&m);
        return oom(err, el, "heartbeats");
    } else {
        b = &r->beats[r->n_beats++];
        b->t = (double)m.hdr.utime / 1e6;
        b->node = m.node_id;
        b->cluster = m.cluster_id;
        b->role = m.role;
        b->head_id = m.head_id;
        b->x = m.x;
        b->y = m.y;
        b->head_term = m.head_term;
    }
    gadpp_heartbeat_t_decode_cleanup(&m);
    return 0;
}

static int add_path(vw_run *r, const char *ch, const void *data, int len, char *err, size_t el)
{
    gadpp_path_t m;
    vw_plan *p;
    double v[6];
    if (!check(r, GADPP_MSG_PATH, ch, data, len) || gadpp_path_t_decode(data, 0, len, &m) < 0)
        return 0;
    v[0] = m.start_x; v[1] = m.start_y; v[2] = m.start_heading; v[3] = m.length;
    v[4] = m.plan_ms; v[5] = 0;
    if (!finite_all(v, 6) || !finite_all(m.point_x, m.n_points) ||
        !finite_all(m.point_y, m.n_points)) {
        bad(r, GADPP_MSG_PATH, ch, "non-finite number in the path");
        gadpp_path_t_decode_cleanup(&m);
        return 0;
    }
    /* The base station re-sends the plan in use: one plan per plan_id. */
    for (int i = r->n_plans - 1; i >= 0; i--)
        if (r->plans[i].plan_id == m.plan_id) {
            r->plans[i].n_sends++;
            gadpp_path_t_decode_cleanup(&m);
            return 0;
        }
    if (grow((void **)&r->plans, &r->cap_plans, r->n_plans, 1, sizeof *r->plans) < 0)
        goto fail;
    p = &r->plans[r->n_plans];
    memset(p, 0, sizeof *p);
    p->t = (double)m.hdr.utime / 1e6;
    p->plan_id = m.plan_id;
    p->plan_ms = m.plan_ms;
    p->length = m.length;
    p->start_x = m.start_x;
    p->start_y = m.start_y;
    p->start_heading = m.start_heading;
    p->n_sends = 1;
    p->alert_t = -1;
    p->reaction_s = -1;
    p->n_points = m.n_points;
    p->px = malloc(sizeof *p->px * (size_t)(m.n_points > 0 ? m.n_points : 1));
    p->py = malloc(sizeof *p->py * (size_t)(m.n_points > 0 ? m.n_points : 1));
    if (!p->px || !p->py) {
        free(p->px);
        free(p->py);
        goto fail;
    }
    if (m.n_points > 0) {
        memcpy(p->px, m.point_x, sizeof *p->px * (size_t)m.n_points);
        memcpy(p->py, m.point_y, sizeof *p->py * (size_t)m.n_points);
    }
    p->n_refs = m.n_alerts;
    p->ref_sender = malloc(sizeof *p->ref_sender * (size_t)(m.n_alerts > 0 ? m.n_alerts : 1));
    p->ref_seq = malloc(sizeof *p->ref_seq * (size_t)(m.n_alerts > 0 ? m.n_alerts : 1));
    if (!p->ref_sender || !p->ref_seq) {
        free(p->px); free(p->py); free(p->ref_sender); free(p->ref_seq);
        goto fail;
    }
    if (m.n_alerts > 0) {
        memcpy(p->ref_sender, m.alert_sender, sizeof *p->ref_sender * (size_t)m.n_alerts);
        memcpy(p->ref_seq, m.alert_seq, sizeof *p->ref_seq * (size_t)m.n_alerts);
    }
    r->n_plans++;
    gadpp_path_t_decode_cleanup(&m);
    return 0;
fail:
    gadpp_path_t_decode_cleanup(&m);
    return oom(err, el, "paths");
}

static int add_scan(vw_run *r, const char *ch, const void *data, int len, char *err, size_t el)
{
    gadpp_scan_t m;
    vw_scan *s;
    double v[6];
    int ok;
    if (!check(r, GADPP_MSG_SCAN, ch, data, len) || gadpp_scan_t_decode(data, 0, len, &m) < 0)
        return 0;
    v[0] = m.x; v[1] = m.y; v[2] = m.heading; v[3] = m.angle_min; v[4] = m.angle_step;
    v[5] = m.range_max;
    ok = finite_all(v, 6) && m.angle_step > 0 && m.range_max > 0;
    for (int i = 0; ok && i < m.n_ranges; i++)
        ok = isfinite(m.ranges[i]) && m.ranges[i] >= 0;
    if (!ok) {
        bad(r, GADPP_MSG_SCAN, ch, "non-finite or negative pose, step or range");
        gadpp_scan_t_decode_cleanup(&m);
        return 0;
    }
    if (grow((void **)&r->scans, &r->cap_scans, r->n_scans, 1, sizeof *r->scans) < 0)
        goto fail;
    s = &r->scans[r->n_scans];
    s->t = (double)m.sense_utime / 1e6;
    s->x = m.x;
    s->y = m.y;
    s->heading = m.heading;
    s->angle_min = m.angle_min;
    s->angle_step = m.angle_step;
    s->range_max = m.range_max;
    s->n = m.n_ranges;
    s->ranges = malloc(sizeof *s->ranges * (size_t)(m.n_ranges > 0 ? m.n_ranges : 1));
    if (!s->ranges)
        goto fail;
    if (m.n_ranges > 0)
        memcpy(s->ranges, m.ranges, sizeof *s->ranges * (size_t)m.n_ranges);
    r->n_scans++;
    gadpp_scan_t_decode_cleanup(&m);
    return 0;
fail:
    gadpp_scan_t_decode_cleanup(&m);
    return oom(err, el, "scans");
}

int vw_run_add(vw_run *r, const char *channel, const void *data, int len, char *err,
               size_t errlen)
{
    if (!channel || (len > 0 && !data)) {
        snprintf(err, errlen, "event without a channel or data");
        return -1;
    }
    r->n_events++;
    if (!strcmp(channel, GADPP_CHAN_ROBOT_STATE))
        return add_state(r, channel, data, len, err, errlen);
    if (!strcmp(channel, GADPP_CHAN_TRUTH))
        return add_truth(r, channel, data, len, err, errlen);
    if (!strcmp(channel, GADPP_CHAN_ALERT))
        return add_alert(r, channel, data, len, err, errlen);
    if (!strcmp(channel, GADPP_CHAN_PATH))
        return add_path(r, channel, data, len, err, errlen);
    if (!strcmp(channel, GADPP_CHAN_HEARTBEAT))
        return add_beat(r, channel, data, len, err, errlen);
    if (!strcmp(channel, GADPP_CHAN_TRACKS))
        return add_tracks(r, &r->tracks, channel, data, len, err, errlen);
    if (!strcmp(channel, GADPP_CHAN_ROBOT_TRACKS))
        return add_tracks(r, &r->robot_tracks, channel, data, len, err, errlen);
    if (!strcmp(channel, GADPP_CHAN_SCAN))
        return add_scan(r, channel, data, len, err, errlen);
    r->n_other++;
    return 0;
}

static int by_time(double a, double b)
{
    return a < b ? -1 : a > b;
}
static int pose_cmp(const void *a, const void *b)
{
    return by_time(((const vw_pose *)a)->t, ((const vw_pose *)b)->t);
}
static int frame_cmp(const void *a, const void *b)
{
    const vw_frame *x = a, *y = b;
    int c = by_time(x->t, y->t);
    /* Ties keep the log's order: bodies are laid out in it. */
    return c ? c : (x->first > y->first) - (x->first < y->first);
}
static int beat_cmp(const void *a, const void *b)
{
    return by_time(((const vw_beat *)a)->t, ((const vw_beat *)b)->t);
}
static int scan_cmp(const void *a, const void *b)
{
    return by_time(((const vw_scan *)a)->t, ((const vw_scan *)b)->t);
}

void vw_run_finish(vw_run *r)
{
    vw_series *all[4] = {&r->truth, &r->alerts, &r->tracks, &r->robot_tracks};
    if (r->n_poses > 1)
        qsort(r->poses, (size_t)r->n_poses, sizeof *r->poses, pose_cmp);
    if (r->n_beats > 1)
        qsort(r->beats, (size_t)r->n_beats, sizeof *r->beats, beat_cmp);
    if (r->n_scans > 1)
        qsort(r->scans, (size_t)r->n_scans, sizeof *r->scans, scan_cmp);
    for (int s = 0; s < 4; s++)
        if (all[s]->n_frames > 1)
            qsort(all[s]->frames, (size_t)all[s]->n_frames, sizeof *all[s]->frames, frame_cmp);
    /* A plan's reaction: from the newest alert it was planned on (by the
     * head's own stamp) to the plan's first publication. */
    for (int i = 0; i < r->n_plans; i++) {
        vw_plan *p = &r->plans[i];
        double best = -1;
        for (int a = 0; a < p->n_refs; a++)
            for (int f = 0; f < r->alerts.n_frames; f++) {
                const vw_frame *fr = &r->alerts.frames[f];
                if (fr->sender == p->ref_sender[a] && fr->seq == p->ref_seq[a]) {
                    if (fr->t > best)
                        best = fr->t;
                    break;
                }
            }
        p->alert_t = best >= 0 ? best : -1;
        p->reaction_s = best >= 0 ? p->t - best : -1;
    }
}

static uint32_t be32(const unsigned char *b)
{
    return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
}

static void damaged(vw_run *r, long at, long skipped, const char *what)
{
    r->log_damaged = 1;
    r->bytes_skipped += skipped;
    if (!r->log_problem[0])
        snprintf(r->log_problem, sizeof r->log_problem, "byte %ld: %s", at, what);
}

/* Moves the reader from `at` (not a whole event) to the next sync word,
 * or to the end of the file, and records the bytes passed over. */
static int resync(vw_run *r, FILE *f, long at, long size, const char *why)
{
    uint32_t w = 0;
    long pos = at + 1;
    int c = EOF;
    char text[200];
    if (fseek(f, pos, SEEK_SET) == 0)
        while ((c = fgetc(f)) != EOF) {
            pos++;
            w = w << 8 | (uint32_t)c;
            if (w == VW_SYNC)
                break;
        }
    if (c == EOF) {
        snprintf(text, sizeof text, "%s; %ld bytes to the end of the file skipped", why,
                 size - at);
        damaged(r, at, size - at, text);
        return 0;
    }
    snprintf(text, sizeof text, "%s; %ld bytes skipped to the next event", why, pos - 4 - at);
    damaged(r, at, pos - 4 - at, text);
    return fseek(f, pos - 4, SEEK_SET) == 0 ? 2 : 0;
}

/* Checks the event frame at the reader's position before LCM reads it.
 * Returns 1 when a whole, plausible event starts here (position kept), 0 at
 * the end of the file (a cut-off tail is recorded as damage), or 2 after it
 * moved past bytes that are not an event (recorded) to the next sync word. */
static int frame_ok(vw_run *r, FILE *f, long size)
{
    unsigned char h[VW_FRAME_HEADER];
    long at = ftell(f), got;
    uint32_t chlen, dlen;
    char why[160];
    if (at < 0 || at >= size)
        return 0;
    got = (long)fread(h, 1, sizeof h, f);
    if (got < 4 || be32(h) != VW_SYNC)
        return resync(r, f, at, size, "no LCM event starts here");
    if (got < (long)sizeof h) {
        snprintf(why, sizeof why, "the last event is cut off in its header (%ld of %d bytes)",
                 got, VW_FRAME_HEADER);
        damaged(r, at, size - at, why);
        return 0;
    }
    chlen = be32(h + 20);
    dlen = be32(h + 24);
    if (chlen == 0 || chlen >= VW_MAX_CHANNEL || dlen > (uint32_t)VW_MAX_EVENT_BYTES) {
        snprintf(why, sizeof why, "corrupt event frame (channel length %lu, data length %lu)",
                 (unsigned long)chlen, (unsigned long)dlen);
        return resync(r, f, at, size, why);
    }
    if (at + VW_FRAME_HEADER + (long)chlen + (long)dlen > size) {
        snprintf(why, sizeof why, "the last event is cut off (%ld of its %ld bytes in the file)",
                 size - at, (long)VW_FRAME_HEADER + (long)chlen + (long)dlen);
        damaged(r, at, size - at, why);
        return 0;
    }
    return fseek(f, at, SEEK_SET) == 0 ? 1 : 0;
}

int vw_run_load(vw_run *r, const char *path, char *err, size_t errlen)
{
    lcm_eventlog_t *log;
    lcm_eventlog_event_t *ev;
    long size;
    int rc = 0, k;
    FILE *probe = fopen(path, "rb");
    if (!probe) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (fseek(probe, 0, SEEK_END) != 0 || (size = ftell(probe)) < 0) {
        snprintf(err, errlen, "%s: cannot read its size", path);
        fclose(probe);
        return -1;
    }
    fclose(probe);
    log = lcm_eventlog_create(path, "r");
    if (!log) {
        snprintf(err, errlen, "%s: cannot open as an LCM log", path);
        return -1;
    }
    while ((k = frame_ok(r, log->f, size)) != 0) {
        if (k == 2)
            continue;
        ev = lcm_eventlog_read_next_event(log);
        if (!ev)
            break;
        rc = vw_run_add(r, ev->channel, ev->data, ev->datalen, err, errlen);
        lcm_eventlog_free_event(ev);
        if (rc < 0)
            break;
    }
    lcm_eventlog_destroy(log);
    if (rc < 0)
        return -1;
    if (r->n_events == 0 && size > 0) {
        snprintf(err, errlen, "%s: not an LCM event log (%s)", path,
                 r->log_problem[0] ? r->log_problem : "no event in it");
        return -1;
    }
    vw_run_finish(r);
    return 0;
}

static void series_free(vw_series *s)
{
    free(s->frames);
    free(s->bodies);
    memset(s, 0, sizeof *s);
}

void vw_run_free(vw_run *r)
{
    for (int i = 0; i < r->n_plans; i++) {
        free(r->plans[i].px);
        free(r->plans[i].py);
        free(r->plans[i].ref_sender);
        free(r->plans[i].ref_seq);
    }
    for (int i = 0; i < r->n_scans; i++)
        free(r->scans[i].ranges);
    free(r->poses);
    free(r->beats);
    free(r->plans);
    free(r->scans);
    series_free(&r->truth);
    series_free(&r->alerts);
    series_free(&r->tracks);
    series_free(&r->robot_tracks);
    memset(r, 0, sizeof *r);
}

int vw_pose_index(const vw_run *r, double t)
{
    int lo = 0, hi;
    if (r->n_poses == 0)
        return -1;
    hi = r->n_poses - 1;
    if (t < r->poses[0].t)
        return 0;
    while (lo < hi) {
        int mid = lo + (hi - lo + 1) / 2;
        if (r->poses[mid].t <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

int vw_pose_at(const vw_run *r, double t, vw_pose *out)
{
    int i = vw_pose_index(r, t);
    const vw_pose *a, *b;
    double u, dh;
    if (i < 0)
        return -1;
    a = &r->poses[i];
    *out = *a;
    if (t <= a->t || i + 1 >= r->n_poses)
        return 0;
    b = &r->poses[i + 1];
    if (b->t <= a->t)
        return 0;
    u = (t - a->t) / (b->t - a->t);
    out->t = t;
    out->x = a->x + u * (b->x - a->x);
    out->y = a->y + u * (b->y - a->y);
    out->v = a->v + u * (b->v - a->v);
    dh = remainder(b->heading - a->heading, 2 * 3.14159265358979323846);
    out->heading = a->heading + u * dh;
    return 0;
}
