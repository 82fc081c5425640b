/*
 * tracks_accept.c - the robot's acceptance of the network's tracks (see
 * tracks_accept.h).
 */
#include "tracks_accept.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>

/* Beyond the field by this much a centre is garbage, not a mover. */
#define TRACKS_FIELD_SLACK 100.0
#define TRACKS_MAX_RADIUS 100.0
#define TRACKS_MAX_SIGMA 100.0
#define TRACKS_MAX_SPEED 100.0

static const char *const verdict_names[ROBOT_TRACKS_N_VERDICTS] = {
    "ok", "decode", "version", "sender", "replay", "auth", "flood", "clock", "content"
};

const char *robot_tracks_verdict_name(robot_tracks_verdict v)
{
    if ((int)v < 0 || v >= ROBOT_TRACKS_N_VERDICTS)
        return "unknown";
    return verdict_names[v];
}

int robot_tracks_accept_init(robot_tracks_accept *a, const robot_tracks_accept_config *cfg,
                             char *err, size_t errlen)
{
    robot_tracks_accept_config k;
    if (cfg)
        k = *cfg;
    else
        memset(&k, 0, sizeof k);
    memset(a, 0, sizeof *a);
    if (k.sender == 0)
        k.sender = GADPP_SENDER_BASESTATION;
    if (!isfinite(k.field_x0) || !isfinite(k.field_y0) || !isfinite(k.field_x1) ||
        !isfinite(k.field_y1) || !(k.field_x1 > k.field_x0) || !(k.field_y1 > k.field_y0)) {
        snprintf(err, errlen, "tracks acceptance: field [%g, %g] x [%g, %g] is empty or not "
                 "finite", k.field_x0, k.field_x1, k.field_y0, k.field_y1);
        return -1;
    }
    a->cfg = k;
    if (gadpp_ratelimit_init(&a->rate, a->rate_slots, ROBOT_PATH_RATE_SENDERS,
                             ROBOT_TRACKS_MAC_PER_S, ROBOT_TRACKS_MAC_PER_S) != 0) {
        snprintf(err, errlen, "tracks acceptance: bad rate limit");
        return -1;
    }
    return 0;
}

void robot_tracks_accept_set_clock(robot_tracks_accept *a, robot_clock_fn clock, void *ctx)
{
    a->clock = clock;
    a->clock_ctx = ctx;
}

long robot_tracks_accept_total(const robot_tracks_accept *a)
{
    long t = 0;
    int i;
    for (i = 0; i < ROBOT_TRACKS_N_VERDICTS; i++)
        t += a->counts[i];
    return t;
}

long robot_tracks_accept_rejected(const robot_tracks_accept *a)
{
    return robot_tracks_accept_total(a) - a->counts[ROBOT_TRACKS_OK];
}

static robot_tracks_verdict verdict(robot_tracks_accept *a, robot_tracks_verdict v,
                                    const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static robot_tracks_verdict verdict(robot_tracks_accept *a, robot_tracks_verdict v,
                                    const char *fmt, ...)
{
    va_list ap;
    a->counts[v]++;
    va_start(ap, fmt);
    vsnprintf(a->reason, sizeof a->reason, fmt, ap);
    va_end(ap);
    return v;
}

/* Rules 2 and 3: version, sender, the replay window per boot. */
static robot_tracks_verdict check_header(robot_tracks_accept *a, const gadpp_header_t *h)
{
    if (h->version != GADPP_HEADER_T_VERSION)
        return verdict(a, ROBOT_TRACKS_VERSION, "header.version %d, this robot knows %d",
                       h->version, GADPP_HEADER_T_VERSION);
    if (h->sender != a->cfg.sender)
        return verdict(a, ROBOT_TRACKS_SENDER, "header.sender %d, expected %d", (int)h->sender,
                       (int)a->cfg.sender);
    {
        char why[160];
        if (!robot_boot_window_take(&a->win, h, NULL, why, sizeof why))
            return verdict(a, ROBOT_TRACKS_REPLAY, "%s", why);
    }
    return ROBOT_TRACKS_OK;
}

/* Rule 4, one track. Returns NULL when it is fine, else what is wrong. */
static const char *track_fault(const robot_tracks_accept_config *k, const gadpp_track_t *t,
                               int64_t msg_utime)
{
    if (!isfinite(t->x) || !isfinite(t->y) || !isfinite(t->vx) || !isfinite(t->vy) ||
        !isfinite(t->radius) || !isfinite(t->pos_sigma) || !isfinite(t->vel_sigma))
        return "a field is not finite";
    if (!(t->radius > 0) || t->radius > TRACKS_MAX_RADIUS)
        return "radius outside (0, 100] m";
    if (!(t->pos_sigma >= 0) || t->pos_sigma > TRACKS_MAX_SIGMA || !(t->vel_sigma >= 0) ||
        t->vel_sigma > TRACKS_MAX_SIGMA)
        return "a sigma outside [0, 100]";
    if (hypot(t->vx, t->vy) > TRACKS_MAX_SPEED)
        return "speed above 100 m/s";
    if (t->x < k->field_x0 - TRACKS_FIELD_SLACK || t->x > k->field_x1 + TRACKS_FIELD_SLACK ||
        t->y < k->field_y0 - TRACKS_FIELD_SLACK || t->y > k->field_y1 + TRACKS_FIELD_SLACK)
        return "centre far outside the field";
    if ((double)t->utime - (double)msg_utime > ROBOT_TRACKS_FRESH_S * 1e6)
        return "sighted after the message was sent";
    return NULL;
}

robot_tracks_verdict robot_tracks_accept_bytes(robot_tracks_accept *a, const void *buf,
                                               size_t len)
{
    gadpp_tracks_t m;
    gadpp_wire_why why;
    robot_tracks_verdict v;
    int i;

    a->reason[0] = '\0';
    /* LCM's decoder is only ever given one complete tracks_t (msg_wire.h). */
    if (!gadpp_msg_wire_check(GADPP_MSG_TRACKS, buf, len, &why))
        return verdict(a, ROBOT_TRACKS_DECODE, "tracks_t does not decode: %s", why.text);
    memset(&m, 0, sizeof m);
    if (gadpp_tracks_t_decode(buf, 0, (int)len, &m) < 0) {
        gadpp_tracks_t_decode_cleanup(&m);
        return verdict(a, ROBOT_TRACKS_DECODE, "tracks_t does not decode (LCM decoder failed)");
    }
    /* Before the MAC: over budget costs no MAC computation. */
    if (a->clock && !gadpp_ratelimit_take(&a->rate, m.hdr.sender, a->clock(a->clock_ctx))) {
        v = verdict(a, ROBOT_TRACKS_FLOOD, "sender %d over its MAC budget (%d a second)",
                    (int)m.hdr.sender, ROBOT_TRACKS_MAC_PER_S);
        goto out;
    }
    /* Before any rule: a forged seq or boot_id must not move the window. */
    if (a->cfg.keys && a->clock)
        gadpp_keyring_set_time(a->cfg.keys, a->clock(a->clock_ctx));
    if (a->cfg.keys && gadpp_keyring_verify(a->cfg.keys, GADPP_CHAN_TRACKS, buf, len) != 0) {
        v = verdict(a, ROBOT_TRACKS_AUTH, "MAC does not verify under the path key");
        goto out;
    }
    if (a->clock) {
        double off = ((double)m.hdr.utime - (double)a->clock(a->clock_ctx)) / 1e6;
        if (!(fabs(off) <= ROBOT_TRACKS_FRESH_S)) {
            v = verdict(a, ROBOT_TRACKS_CLOCK, "header.utime %.3f s from the robot's clock "
                        "(window %g s): recorded earlier, or not on the shared clock", off,
                        ROBOT_TRACKS_FRESH_S);
            goto out;
        }
    }
    v = check_header(a, &m.hdr);
    if (v != ROBOT_TRACKS_OK)
        goto out;
    if (m.n_tracks > ROBOT_TRACK_MAX) {
        v = verdict(a, ROBOT_TRACKS_CONTENT, "n_tracks = %d, more than %d", m.n_tracks,
                    ROBOT_TRACK_MAX);
        goto out;
    }
    for (i = 0; i < m.n_tracks; i++) {
        const char *fault = track_fault(&a->cfg, &m.tracks[i], m.hdr.utime);
        if (fault) {
            v = verdict(a, ROBOT_TRACKS_CONTENT, "track %d (id %d): %s", i,
                        (int)m.tracks[i].id, fault);
            goto out;
        }
    }
    for (i = 0; i < m.n_tracks; i++) {
        const gadpp_track_t *t = &m.tracks[i];
        robot_track *r = &a->tracks[i];
        r->id = t->id;
        r->source = ROBOT_TRACK_NET;
        r->x = t->x;
        r->y = t->y;
        r->vx = t->vx;
        r->vy = t->vy;
        r->radius = t->radius;
        r->pos_sigma = t->pos_sigma;
        r->vel_sigma = t->vel_sigma;
        r->t = (double)t->utime / 1e6;
    }
    a->n_tracks = m.n_tracks;
    a->msg_t = (double)m.hdr.utime / 1e6;
    a->counts[ROBOT_TRACKS_OK]++;
    v = ROBOT_TRACKS_OK;
out:
    gadpp_tracks_t_decode_cleanup(&m);
    return v;
}
