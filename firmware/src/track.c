/*
 * track.c - de-duplication, association and track events (see track.h).
 */
#include <fw/track.h>
#include <gadpp/error.h>
#include "fw_util.h"

static int cfg_ok(const fw_tracker_config *c)
{
    return fw_finite(c->gate) && c->gate > 0 && fw_finite(c->move_threshold) &&
           c->move_threshold > 0 && c->lost_timeout_us > 0;
}

int fw_tracker_init(fw_tracker *t, const fw_tracker_config *cfg, int32_t cluster)
{
    if (!t || !cfg || !cfg_ok(cfg) || cluster < 0 || cluster > INT32_MAX / FW_TRACK_ID_STRIDE - 1)
        return GADPP_ERR_INVAL;
    fw_memset(t, 0, sizeof *t);
    t->cfg = *cfg;
    t->cluster = cluster;
    t->next_n = 1;
    return GADPP_OK;
}

int fw_tracker_add(fw_tracker *t, gadpp_real x, gadpp_real y, gadpp_real radius)
{
    fw_detection *d;
    if (!fw_finite(x) || !fw_finite(y) || !fw_finite(radius) || radius < 0)
        return GADPP_ERR_INVAL;
    if (t->n_window >= FW_WINDOW_MAX) {
        t->window_full++;
        return GADPP_ERR_NOSPC;
    }
    d = &t->window[t->n_window++];
    d->x = x;
    d->y = y;
    d->radius = radius;
    return GADPP_OK;
}

static void event_of(const fw_track *k, int8_t kind, fw_event *e)
{
    e->kind = kind;
    e->track_id = k->id;
    e->x = k->x;
    e->y = k->y;
    e->vx = k->vx;
    e->vy = k->vy;
    e->radius = k->radius;
    e->last_seen_us = k->last_seen_us;
}

/* Greedy grouping in arrival order: good enough because the gate is chosen
 * well below the spacing of distinct obstacles and well above the noise. */
static int group_window(fw_tracker *t)
{
    gadpp_real g2 = t->cfg.gate * t->cfg.gate;
    int ng = 0, i, j;
    for (i = 0; i < t->n_window; i++) {
        const fw_detection *d = &t->window[i];
        int best = -1;
        gadpp_real bestd = g2;
        for (j = 0; j < ng; j++) {
            gadpp_real dd = fw_dist2(d->x, d->y, t->groups[j].x, t->groups[j].y);
            if (dd < bestd) {
                bestd = dd;
                best = j;
            }
        }
        if (best < 0) {
            best = ng++;
            t->groups[best] = *d;
            t->group_n[best] = 1;
        } else {
            /* running mean keeps the centroid the gate is measured against */
            fw_detection *g = &t->groups[best];
            gadpp_real n = (gadpp_real)(t->group_n[best] + 1);
            g->x += (d->x - g->x) / n;
            g->y += (d->y - g->y) / n;
            g->radius += (d->radius - g->radius) / n;
            t->group_n[best]++;
        }
        t->group_track[best] = -1;
    }
    t->n_window = 0;
    return ng;
}

/* Where a track should be now: live tracks coast at their velocity, so a
 * fast obstacle stays inside the gate (at 2 m/s it moves 0.4 m per 200 ms
 * period, and twice that after one missed window); lost ones stay put. */
static void predict(const fw_track *k, int64_t now_us, const fw_tracker_config *c,
                    gadpp_real *x, gadpp_real *y)
{
    int64_t dt = now_us - k->last_seen_us;
    gadpp_real s;
    *x = k->x;
    *y = k->y;
    if (k->state != FW_TRACK_LIVE || dt <= 0)
        return;
    if (dt > c->lost_timeout_us)
        dt = c->lost_timeout_us;
    s = (gadpp_real)dt / GADPP_REAL(1e6);
    *x += k->vx * s;
    *y += k->vy * s;
}

/* Pairs groups with tracks in `state`, closest pair first, within the gate.
 * Quadratic in the counts, which are small (FW_TRACK_MAX tracks). */
static void associate(fw_tracker *t, int ng, int8_t state, uint8_t *taken, int64_t now_us)
{
    gadpp_real g2 = t->cfg.gate * t->cfg.gate;
    for (;;) {
        int bg = -1, bk = -1, g, k;
        gadpp_real bestd = g2;
        for (k = 0; k < FW_TRACK_MAX; k++) {
            const fw_track *tk = &t->tracks[k];
            gadpp_real px, py;
            if (tk->state != state || taken[k])
                continue;
            predict(tk, now_us, &t->cfg, &px, &py);
            for (g = 0; g < ng; g++) {
                gadpp_real dd;
                if (t->group_track[g] >= 0)
                    continue;
                dd = fw_dist2(t->groups[g].x, t->groups[g].y, px, py);
                if (dd < bestd) {
                    bestd = dd;
                    bg = g;
                    bk = k;
                }
            }
        }
        if (bg < 0)
            return;
        t->group_track[bg] = (int16_t)bk;
        taken[bk] = 1;
    }
}

static void refresh(fw_track *k, const fw_detection *g, int64_t now_us)
{
    int64_t dt = now_us - k->last_seen_us;
    if (k->state == FW_TRACK_LIVE && dt > 0) {
        gadpp_real s = GADPP_REAL(1e6) / (gadpp_real)dt;
        /* half-and-half smoothing: the window mean is already averaged
         * over nodes, this only damps the noise of differencing it */
        k->vx = GADPP_REAL(0.5) * k->vx + GADPP_REAL(0.5) * (g->x - k->x) * s;
        k->vy = GADPP_REAL(0.5) * k->vy + GADPP_REAL(0.5) * (g->y - k->y) * s;
    } else {
        k->vx = 0;
        k->vy = 0;
    }
    k->x = g->x;
    k->y = g->y;
    k->radius = g->radius;
    k->last_seen_us = now_us;
}

/* A lost track matched in this flush is `taken` and must not be recycled. */
static int free_slot(const fw_tracker *t, const uint8_t *taken)
{
    int k, oldest = -1;
    for (k = 0; k < FW_TRACK_MAX; k++) {
        if (t->tracks[k].state == FW_TRACK_FREE)
            return k;
        if (t->tracks[k].state == FW_TRACK_LOST && !taken[k] &&
            (oldest < 0 || t->tracks[k].last_seen_us < t->tracks[oldest].last_seen_us))
            oldest = k;
    }
    return oldest;
}

static void emit(fw_event *out, int max, int *n, const fw_track *k, int8_t kind)
{
    if (*n < max)
        event_of(k, kind, &out[*n]);
    (*n)++;
}

int fw_tracker_flush(fw_tracker *t, int64_t now_us, fw_event *out, int max)
{
    uint8_t taken[FW_TRACK_MAX];
    gadpp_real m2 = t->cfg.move_threshold * t->cfg.move_threshold;
    int ng = group_window(t), g, k, n = 0;

    fw_memset(taken, 0, sizeof taken);
    associate(t, ng, FW_TRACK_LIVE, taken, now_us);
    for (g = 0; g < ng; g++) {
        fw_track *tk;
        if (t->group_track[g] < 0)
            continue;
        tk = &t->tracks[t->group_track[g]];
        refresh(tk, &t->groups[g], now_us);
        if (fw_dist2(tk->x, tk->y, tk->rx, tk->ry) > m2) {
            tk->rx = tk->x;
            tk->ry = tk->y;
            emit(out, max, &n, tk, FW_EV_MOVED);
        }
    }
    associate(t, ng, FW_TRACK_LOST, taken, now_us);
    for (g = 0; g < ng; g++) {
        fw_track *tk;
        int8_t kind = FW_EV_REAPPEARED;
        if (t->group_track[g] >= 0) {
            tk = &t->tracks[t->group_track[g]];
            if (tk->state != FW_TRACK_LOST)
                continue; /* matched live above */
        } else {
            k = free_slot(t, taken);
            if (k < 0) {
                t->tracks_full++;
                continue;
            }
            tk = &t->tracks[k];
            fw_memset(tk, 0, sizeof *tk);
            tk->id = t->cluster * FW_TRACK_ID_STRIDE + t->next_n;
            t->next_n = t->next_n % (FW_TRACK_ID_STRIDE - 1) + 1;
            kind = FW_EV_APPEARED;
            taken[k] = 1;
        }
        tk->state = FW_TRACK_LOST; /* refresh() then zeroes the velocity */
        refresh(tk, &t->groups[g], now_us);
        tk->state = FW_TRACK_LIVE;
        tk->rx = tk->x;
        tk->ry = tk->y;
        emit(out, max, &n, tk, kind);
    }
    for (k = 0; k < FW_TRACK_MAX; k++) {
        fw_track *tk = &t->tracks[k];
        if (tk->state == FW_TRACK_LIVE && !taken[k] &&
            now_us - tk->last_seen_us >= t->cfg.lost_timeout_us) {
            tk->state = FW_TRACK_LOST;
            tk->vx = 0;
            tk->vy = 0;
            emit(out, max, &n, tk, FW_EV_DISAPPEARED);
        }
    }
    return n < max ? n : max;
}

int fw_tracker_snapshot(const fw_tracker *t, fw_event *out, int max)
{
    int k, n = 0;
    for (k = 0; k < FW_TRACK_MAX && n < max; k++)
        if (t->tracks[k].state == FW_TRACK_LIVE)
            event_of(&t->tracks[k], FW_EV_PRESENT, &out[n++]);
    return n;
}

int fw_tracker_live(const fw_tracker *t)
{
    int k, n = 0;
    for (k = 0; k < FW_TRACK_MAX; k++)
        n += t->tracks[k].state == FW_TRACK_LIVE;
    return n;
}
