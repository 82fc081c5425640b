/*
 * sensing_msgs.c - see sensing_msgs.h.
 */
#include "sensing_msgs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gadpp_host/channels.h>
#include <gadpp_host/msg_wire.h>

#include "gadpp_scan_t.h"
#include "gadpp_tracks_t.h"

const char *robot_tracks_verdict_name(robot_tracks_verdict v)
{
    static const char *const names[ROBOT_TRACKS_N_VERDICTS] = {
        "ok", "decode", "auth", "version", "sender", "replay", "value"
    };
    return (int)v >= 0 && v < ROBOT_TRACKS_N_VERDICTS ? names[v] : "unknown";
}

void robot_net_tracks_init(robot_net_tracks *a, const gadpp_auth_key *key)
{
    memset(a, 0, sizeof *a);
    a->key = key;
}

static robot_tracks_verdict refuse(robot_net_tracks *a, robot_tracks_verdict v, const char *why)
{
    a->counts[v]++;
    snprintf(a->reason, sizeof a->reason, "%s", why);
    return v;
}

static int possible(const gadpp_track_t *g)
{
    return isfinite(g->x) && isfinite(g->y) && isfinite(g->vx) && isfinite(g->vy) &&
           fabs(g->x) < 1e7 && fabs(g->y) < 1e7 && hypot(g->vx, g->vy) < 1e3 &&
           g->radius >= 0 && g->radius < 1e3 && g->pos_sigma >= 0 && g->pos_sigma < 1e3 &&
           g->vel_sigma >= 0 && g->vel_sigma < 1e3;
}

robot_tracks_verdict robot_net_tracks_offer(robot_net_tracks *a, const void *buf, size_t len)
{
    gadpp_tracks_t t;
    gadpp_wire_why why;
    char reason[160];
    int i, k = 0;
    if (!gadpp_msg_wire_check(GADPP_MSG_TRACKS, buf, len, &why))
        return refuse(a, ROBOT_TRACKS_DECODE, why.text);
    memset(&t, 0, sizeof t);
    if (gadpp_tracks_t_decode(buf, 0, (int)len, &t) < 0) {
        gadpp_tracks_t_decode_cleanup(&t);
        return refuse(a, ROBOT_TRACKS_DECODE, "LCM decoder failed");
    }
    /* The MAC before any rule: a forged seq or boot must not move the window. */
    if (a->key && gadpp_auth_verify(a->key, buf, len) != 0) {
        gadpp_tracks_t_decode_cleanup(&t);
        return refuse(a, ROBOT_TRACKS_AUTH, "MAC does not verify under the deployment key");
    }
    if (t.hdr.version != GADPP_HEADER_T_VERSION) {
        snprintf(reason, sizeof reason, "header.version %d, this robot knows %d", t.hdr.version,
                 GADPP_HEADER_T_VERSION);
        gadpp_tracks_t_decode_cleanup(&t);
        return refuse(a, ROBOT_TRACKS_VERSION, reason);
    }
    if (t.hdr.sender != GADPP_SENDER_BASESTATION) {
        snprintf(reason, sizeof reason, "header.sender %d, expected %d", (int)t.hdr.sender,
                 GADPP_SENDER_BASESTATION);
        gadpp_tracks_t_decode_cleanup(&t);
        return refuse(a, ROBOT_TRACKS_SENDER, reason);
    }
    for (i = 0; i < t.n_tracks; i++)
        if (!possible(&t.tracks[i])) {
            snprintf(reason, sizeof reason, "track %d (id %d): a non-finite or impossible number",
                     i, (int)t.tracks[i].id);
            gadpp_tracks_t_decode_cleanup(&t);
            return refuse(a, ROBOT_TRACKS_VALUE, reason);
        }
    if (robot_seq_window_admit(&a->win, &t.hdr, reason, sizeof reason) == ROBOT_SEQ_REPLAY) {
        gadpp_tracks_t_decode_cleanup(&t);
        return refuse(a, ROBOT_TRACKS_REPLAY, reason);
    }
    for (i = 0; i < t.n_tracks && k < ROBOT_NET_MAX_TRACKS; i++, k++) {
        const gadpp_track_t *g = &t.tracks[i];
        robot_track *r = &a->tracks[k];
        memset(r, 0, sizeof *r);
        r->id = g->id;
        r->source = ROBOT_TRACK_NETWORK;
        r->x = g->x;
        r->y = g->y;
        r->vx = g->vx;
        r->vy = g->vy;
        r->radius = g->radius;
        r->pos_sigma = g->pos_sigma;
        r->vel_sigma = g->vel_sigma;
        a->seen[k] = (double)g->utime / 1e6;
    }
    a->n = k;
    a->reason[0] = '\0';
    a->counts[ROBOT_TRACKS_OK]++;
    gadpp_tracks_t_decode_cleanup(&t);
    return ROBOT_TRACKS_OK;
}

int robot_net_tracks_at(const robot_net_tracks *a, double now, double max_age, robot_track *out,
                        int cap)
{
    int i, n = 0;
    for (i = 0; i < a->n && n < cap; i++) {
        const robot_track *g = &a->tracks[i];
        double age = now - a->seen[i];
        if (!(age <= max_age))
            continue;
        if (age < 0)
            age = 0;
        out[n] = *g;
        out[n].x = g->x + g->vx * age;
        out[n].y = g->y + g->vy * age;
        out[n].pos_sigma = hypot(g->pos_sigma, g->vel_sigma * age);
        out[n].age = age;
        n++;
    }
    return n;
}

int robot_scan_from_bytes(const void *buf, size_t len, robot_scan *out, float *ranges, int cap,
                          char *why, size_t why_len)
{
    gadpp_scan_t sc;
    gadpp_wire_why w;
    if (!gadpp_msg_wire_check(GADPP_MSG_SCAN, buf, len, &w)) {
        if (why)
            snprintf(why, why_len, "%s", w.text);
        return -1;
    }
    memset(&sc, 0, sizeof sc);
    if (gadpp_scan_t_decode(buf, 0, (int)len, &sc) < 0) {
        gadpp_scan_t_decode_cleanup(&sc);
        if (why)
            snprintf(why, why_len, "LCM decoder failed");
        return -1;
    }
    if (sc.n_ranges > cap) {
        if (why)
            snprintf(why, why_len, "%d beams, at most %d", sc.n_ranges, cap);
        gadpp_scan_t_decode_cleanup(&sc);
        return -1;
    }
    if (sc.n_ranges > 0) /* an empty array decodes to NULL */
        memcpy(ranges, sc.ranges, (size_t)sc.n_ranges * sizeof *ranges);
    out->t = (double)sc.sense_utime / 1e6;
    out->x = sc.x;
    out->y = sc.y;
    out->heading = sc.heading;
    out->angle_min = sc.angle_min;
    out->angle_step = sc.angle_step;
    out->range_max = sc.range_max;
    out->n = sc.n_ranges;
    out->ranges = ranges;
    gadpp_scan_t_decode_cleanup(&sc);
    return 0;
}
