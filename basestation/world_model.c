/*
 * world_model.c - the dynamic-obstacle world model (see world_model.h).
 */
#include "world_model.h"

#include <math.h>
#include <string.h>

void bs_world_default_config(bs_world_config *cfg)
{
    cfg->expire_s = 6.0;
    cfg->unseen_s = 10.0;
    cfg->max_predict_s = 3.0;
    cfg->merge_dist = 1.0;
    cfg->merge_speed = 1.0;
    cfg->patrol_window_s = 0;
}

static int bad(double v)
{
    return !isfinite(v) || v < 0;
}

int bs_world_init(bs_world *w, const bs_world_config *cfg)
{
    bs_world_config d;
    memset(w, 0, sizeof *w);
    bs_world_default_config(&d);
    if (cfg) {
        if (bad(cfg->expire_s) || bad(cfg->unseen_s) || bad(cfg->max_predict_s) ||
            bad(cfg->merge_dist) || bad(cfg->merge_speed) || !isfinite(cfg->patrol_window_s))
            return -1;
        if (cfg->expire_s > 0)
            d.expire_s = cfg->expire_s;
        if (cfg->unseen_s > 0)
            d.unseen_s = cfg->unseen_s;
        if (cfg->max_predict_s > 0)
            d.max_predict_s = cfg->max_predict_s;
        if (cfg->merge_dist > 0)
            d.merge_dist = cfg->merge_dist;
        if (cfg->merge_speed > 0)
            d.merge_speed = cfg->merge_speed;
        d.patrol_window_s = cfg->patrol_window_s;
    }
    w->cfg = d;
    w->next_uid = 1;
    return 0;
}

static bs_cluster_state *cluster_of(bs_world *w, int32_t cluster_id)
{
    for (int i = 0; i < w->n_clusters; i++)
        if (w->clusters[i].cluster_id == cluster_id)
            return &w->clusters[i];
    if (w->n_clusters >= BS_WORLD_MAX_CLUSTERS)
        return NULL;
    w->clusters[w->n_clusters].cluster_id = cluster_id;
    w->clusters[w->n_clusters].head_term = -1;
    return &w->clusters[w->n_clusters++];
}

static bs_track *find_track(bs_world *w, int32_t cluster_id, int32_t track_id)
{
    for (int i = 0; i < BS_WORLD_MAX_TRACKS; i++)
        if (w->tracks[i].used && w->tracks[i].cluster_id == cluster_id &&
            w->tracks[i].track_id == track_id)
            return &w->tracks[i];
    return NULL;
}

static void track_to_obstacle(const bs_track *t, bs_obstacle *o)
{
    memset(o, 0, sizeof *o);
    o->uid = t->uid;
    o->shape = t->shape;
    o->vx = t->vx;
    o->vy = t->vy;
    o->last_seen_us = t->last_seen_us;
    o->n_tracks = 1;
    o->cluster_id = t->cluster_id;
    o->track_id = t->track_id;
}

static void remove_track(bs_world *w, bs_track *t)
{
    if (w->n_removed == BS_WORLD_MAX_REMOVED) {
        /* Keep the newest removals: the oldest ones have been acted on or are
         * no longer near anything the robot will drive past. */
        memmove(&w->removed[0], &w->removed[1], sizeof w->removed[0] * (BS_WORLD_MAX_REMOVED - 1));
        w->n_removed--;
    }
    track_to_obstacle(t, &w->removed[w->n_removed++]);
    t->used = 0;
    w->generation++;
}

static void shape_from_msg(bs_shape *s, const gadpp_obstacle_t *o)
{
    memset(s, 0, sizeof *s);
    s->x = o->x;
    s->y = o->y;
    s->radius = o->radius;
    if (o->shape == GADPP_OBSTACLE_T_SHAPE_POLYGON) {
        s->kind = BS_SHAPE_POLYGON;
        s->n = o->n_vertices;
        for (int i = 0; i < s->n; i++) {
            s->px[i] = o->vertex_x[i];
            s->py[i] = o->vertex_y[i];
        }
    } else {
        s->kind = BS_SHAPE_DISC;
    }
}

/* Changes smaller than this are sensor noise on a parked obstacle; they do
 * not count as a change of the world (the replan logic reacts to changes). */
#define WORLD_MOVE_EPS 0.01

static int shape_differs(const bs_shape *a, const bs_shape *b)
{
    if (a->kind != b->kind || a->n != b->n || fabs(a->radius - b->radius) > WORLD_MOVE_EPS ||
        hypot(a->x - b->x, a->y - b->y) > WORLD_MOVE_EPS)
        return 1;
    for (int i = 0; i < a->n; i++)
        if (fabs(a->px[i] - b->px[i]) > WORLD_MOVE_EPS || fabs(a->py[i] - b->py[i]) > WORLD_MOVE_EPS)
            return 1;
    return 0;
}

/* Remembers the sighting if the last one is at least 0.5 s older; the
 * oldest is forgotten when the ring is full. */
static void hist_add(bs_track *t)
{
    if (t->n_hist > 0 && t->last_seen_us - t->hist_t[t->n_hist - 1] < 500000)
        return;
    if (t->n_hist == BS_WORLD_HIST) {
        memmove(&t->hist_x[0], &t->hist_x[1], sizeof t->hist_x[0] * (BS_WORLD_HIST - 1));
        memmove(&t->hist_y[0], &t->hist_y[1], sizeof t->hist_y[0] * (BS_WORLD_HIST - 1));
        memmove(&t->hist_vx[0], &t->hist_vx[1], sizeof t->hist_vx[0] * (BS_WORLD_HIST - 1));
        memmove(&t->hist_vy[0], &t->hist_vy[1], sizeof t->hist_vy[0] * (BS_WORLD_HIST - 1));
        memmove(&t->hist_t[0], &t->hist_t[1], sizeof t->hist_t[0] * (BS_WORLD_HIST - 1));
        t->n_hist--;
    }
    t->hist_x[t->n_hist] = t->shape.x;
    t->hist_y[t->n_hist] = t->shape.y;
    t->hist_vx[t->n_hist] = t->vx;
    t->hist_vy[t->n_hist] = t->vy;
    t->hist_t[t->n_hist] = t->last_seen_us;
    t->n_hist++;
}

static double cross_o(double ox, double oy, double ax, double ay, double bx, double by)
{
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox);
}

/* The patrol region of a track, if it has turned back within the window:
 * the convex hull (monotone chain, counter-clockwise) of its recent centres
 * and its predicted one, as a polygon grown by the track's extent (pad).
 * Returns 1 when there is one. */
static int patrol_region(const bs_world *w, const bs_track *t, double px, double py, int64_t now_us,
                         bs_obstacle *o)
{
    double x[BS_WORLD_HIST + 1], y[BS_WORLD_HIST + 1], hx[2 * BS_WORLD_HIST + 4], hy[2 * BS_WORLD_HIST + 4];
    double v = hypot(t->vx, t->vy), cx = 0, cy = 0, r = 0;
    int n = 0, turned = 0, k = 0;
    int64_t since = now_us - (int64_t)(w->cfg.patrol_window_s * 1e6);
    if (w->cfg.patrol_window_s <= 0 || v < 0.2)
        return 0;
    for (int i = 0; i < t->n_hist; i++) {
        if (t->hist_t[i] < since)
            continue;
        if (t->hist_vx[i] * t->vx + t->hist_vy[i] * t->vy < 0 && hypot(t->hist_vx[i], t->hist_vy[i]) >= 0.2)
            turned = 1;
        x[n] = t->hist_x[i];
        y[n] = t->hist_y[i];
        n++;
    }
    if (!turned)
        return 0;
    x[n] = px;
    y[n] = py;
    n++;
    /* insertion sort by x, then y (n <= 16) */
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && (x[j] < x[j - 1] || (x[j] == x[j - 1] && y[j] < y[j - 1])); j--) {
            double tx = x[j], ty = y[j];
            x[j] = x[j - 1];
            y[j] = y[j - 1];
            x[j - 1] = tx;
            y[j - 1] = ty;
        }
    for (int i = 0; i < n; i++) {
        while (k >= 2 && cross_o(hx[k - 2], hy[k - 2], hx[k - 1], hy[k - 1], x[i], y[i]) <= 0)
            k--;
        hx[k] = x[i];
        hy[k++] = y[i];
    }
    for (int i = n - 2, lo = k + 1; i >= 0; i--) {
        while (k >= lo && cross_o(hx[k - 2], hy[k - 2], hx[k - 1], hy[k - 1], x[i], y[i]) <= 0)
            k--;
        hx[k] = x[i];
        hy[k++] = y[i];
    }
    k--;                                   /* the last point repeats the first */
    if (k < 2)
        return 0;
    if (k == 2) {
        /* Back and forth on a line: a sliver a centimetre wide around it. */
        double dx = hx[1] - hx[0], dy = hy[1] - hy[0], l = hypot(dx, dy), nx, ny;
        double ax = hx[0], ay = hy[0], bx = hx[1], by = hy[1];
        if (l < 1e-6)
            return 0;
        nx = -dy / l * 0.01;
        ny = dx / l * 0.01;
        hx[0] = ax - nx; hy[0] = ay - ny;
        hx[1] = bx - nx; hy[1] = by - ny;
        hx[2] = bx + nx; hy[2] = by + ny;
        hx[3] = ax + nx; hy[3] = ay + ny;
        k = 4;
    }
    if (k > BS_MAX_VERTICES)
        k = BS_MAX_VERTICES;               /* cannot happen: n <= 16 */
    memset(o, 0, sizeof *o);
    for (int i = 0; i < k; i++) {
        cx += hx[i];
        cy += hy[i];
    }
    cx /= k;
    cy /= k;
    o->shape.kind = BS_SHAPE_POLYGON;
    o->shape.x = cx;
    o->shape.y = cy;
    o->shape.n = k;
    for (int i = 0; i < k; i++) {
        o->shape.px[i] = hx[i] - cx;
        o->shape.py[i] = hy[i] - cy;
        r = fmax(r, hypot(o->shape.px[i], o->shape.py[i]));
    }
    o->shape.radius = r;
    o->pad = t->shape.radius;
    o->uid = t->uid | BS_WORLD_REGION_UID;
    o->last_seen_us = t->last_seen_us;
    o->n_tracks = 1;
    o->cluster_id = t->cluster_id;
    o->track_id = t->track_id;
    return 1;
}

int bs_world_apply_alert(bs_world *w, const gadpp_alert_t *a, int64_t now_us)
{
    uint8_t seen[BS_WORLD_MAX_TRACKS];
    int changes = 0;
    bs_cluster_state *cs = cluster_of(w, a->cluster_id);

    if (!cs) {
        w->n_dropped_full++;
        return -1;
    }
    if (a->head_term < cs->head_term) {
        w->n_stale_term++;
        return -1;
    }
    cs->head_term = a->head_term;
    cs->head_id = a->head_id;
    cs->last_alert_seq = a->hdr.seq;
    cs->last_alert_sender = a->hdr.sender;

    memset(seen, 0, sizeof seen);
    for (int k = 0; k < a->n_events; k++) {
        const gadpp_track_event_t *e = &a->events[k];
        bs_track *t = find_track(w, a->cluster_id, e->track.id);
        bs_shape s;

        if (e->kind == GADPP_TRACK_EVENT_T_DISAPPEARED) {
            if (t) {
                remove_track(w, t);
                changes++;
            }
            continue;
        }
        shape_from_msg(&s, &e->track);
        if (!t) {
            for (int i = 0; i < BS_WORLD_MAX_TRACKS && !t; i++)
                if (!w->tracks[i].used)
                    t = &w->tracks[i];
            if (!t) {
                w->n_dropped_full++;
                continue;
            }
            memset(t, 0, sizeof *t);
            t->used = 1;
            t->uid = w->next_uid++;
            t->cluster_id = a->cluster_id;
            t->track_id = e->track.id;
            t->last_seen_us = INT64_MIN;
            changes++;
            w->generation++;
        }
        seen[t - w->tracks] = 1;
        t->head_id = a->head_id;
        t->head_term = a->head_term;
        t->news_us = now_us;
        /* A sighting older than what we hold (a late alert from a neighbour
         * head, or a refresh of an old sighting) only counts as news. */
        if (e->last_seen_utime >= t->last_seen_us) {
            if (t->last_seen_us != INT64_MIN && shape_differs(&t->shape, &s)) {
                changes++;
                w->generation++;
            }
            t->shape = s;
            t->vx = e->track.vx;
            t->vy = e->track.vy;
            t->last_seen_us = e->last_seen_utime;
            hist_add(t);
        }
    }
    if (a->snapshot) {
        for (int i = 0; i < BS_WORLD_MAX_TRACKS; i++)
            if (w->tracks[i].used && w->tracks[i].cluster_id == a->cluster_id && !seen[i]) {
                remove_track(w, &w->tracks[i]);
                changes++;
            }
    }
    return changes;
}

int bs_world_expire(bs_world *w, int64_t now_us)
{
    int n = 0;
    int64_t no_news = (int64_t)(w->cfg.expire_s * 1e6), unseen = (int64_t)(w->cfg.unseen_s * 1e6);
    for (int i = 0; i < BS_WORLD_MAX_TRACKS; i++) {
        bs_track *t = &w->tracks[i];
        if (t->used && (now_us - t->news_us > no_news || now_us - t->last_seen_us > unseen)) {
            remove_track(w, t);
            n++;
        }
    }
    w->n_expired += n;
    return n;
}

int bs_world_track_count(const bs_world *w)
{
    int n = 0;
    for (int i = 0; i < BS_WORLD_MAX_TRACKS; i++)
        n += w->tracks[i].used;
    return n;
}

static int uf_find(int *parent, int i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

int bs_world_obstacles(const bs_world *w, int64_t now_us, bs_obstacle *out, int cap)
{
    int idx[BS_WORLD_MAX_TRACKS], parent[BS_WORLD_MAX_TRACKS];
    double px[BS_WORLD_MAX_TRACKS], py[BS_WORLD_MAX_TRACKS];
    int n = 0, count = 0;

    for (int i = 0; i < BS_WORLD_MAX_TRACKS; i++) {
        const bs_track *t = &w->tracks[i];
        double dt;
        if (!t->used)
            continue;
        dt = (double)(now_us - t->last_seen_us) * 1e-6;
        if (dt < 0)
            dt = 0;
        if (dt > w->cfg.max_predict_s)
            dt = w->cfg.max_predict_s;
        idx[n] = i;
        parent[n] = n;
        px[n] = t->shape.x + t->vx * dt;
        py[n] = t->shape.y + t->vy * dt;
        n++;
    }
    /* Duplicates come from different heads: two clusters near their border,
     * or the old and the new head of one cluster around a re-election. Two
     * tracks of one head are two obstacles (the head already associated). */
    for (int a = 0; a < n; a++)
        for (int b = a + 1; b < n; b++) {
            const bs_track *ta = &w->tracks[idx[a]], *tb = &w->tracks[idx[b]];
            double rmin = ta->shape.radius < tb->shape.radius ? ta->shape.radius : tb->shape.radius;
            if (ta->cluster_id == tb->cluster_id && ta->head_term == tb->head_term)
                continue;
            if (hypot(px[a] - px[b], py[a] - py[b]) > w->cfg.merge_dist + rmin)
                continue;
            if (hypot(ta->vx - tb->vx, ta->vy - tb->vy) > w->cfg.merge_speed)
                continue;
            parent[uf_find(parent, a)] = uf_find(parent, b);
        }
    for (int r = 0; r < n; r++) {
        int primary = -1, members = 0;
        uint32_t uid = UINT32_MAX;
        double pad = 0;
        bs_obstacle o;
        if (uf_find(parent, r) != r)
            continue;
        for (int i = 0; i < n; i++) {
            const bs_track *t;
            if (uf_find(parent, i) != r)
                continue;
            t = &w->tracks[idx[i]];
            members++;
            if (t->uid < uid)
                uid = t->uid;
            if (primary < 0 || t->last_seen_us > w->tracks[idx[primary]].last_seen_us ||
                (t->last_seen_us == w->tracks[idx[primary]].last_seen_us &&
                 t->uid < w->tracks[idx[primary]].uid))
                primary = i;
        }
        /* The newest sighting gives shape and velocity; the pad grows its
         * extent until it covers every other member's bounding disc, so a
         * merge never makes the obstacle smaller than either head saw it. */
        for (int i = 0; i < n; i++) {
            double need;
            if (uf_find(parent, i) != r || i == primary)
                continue;
            need = hypot(px[i] - px[primary], py[i] - py[primary]) +
                   w->tracks[idx[i]].shape.radius - w->tracks[idx[primary]].shape.radius;
            if (need > pad)
                pad = need;
        }
        if (count < cap) {
            track_to_obstacle(&w->tracks[idx[primary]], &o);
            o.uid = uid;
            o.shape.x = px[primary];
            o.shape.y = py[primary];
            o.pad = pad;
            o.n_tracks = members;
            out[count] = o;
        }
        count++;
    }
    /* Patrol regions of the merged obstacles' leading tracks. */
    for (int r = 0; r < n; r++) {
        int primary = -1;
        bs_obstacle o;
        if (uf_find(parent, r) != r)
            continue;
        for (int i = 0; i < n; i++)
            if (uf_find(parent, i) == r &&
                (primary < 0 || w->tracks[idx[i]].last_seen_us > w->tracks[idx[primary]].last_seen_us))
                primary = i;
        if (patrol_region(w, &w->tracks[idx[primary]], px[primary], py[primary], now_us, &o)) {
            if (count < cap)
                out[count] = o;
            count++;
        }
    }
    return count;
}

int bs_world_take_removed(bs_world *w, bs_obstacle *out, int cap)
{
    int n = w->n_removed < cap ? w->n_removed : cap;
    memcpy(out, w->removed, sizeof out[0] * (size_t)n);
    memmove(&w->removed[0], &w->removed[n], sizeof w->removed[0] * (size_t)(w->n_removed - n));
    w->n_removed -= n;
    return n;
}

int bs_world_alert_seqs(const bs_world *w, int32_t *sender, int64_t *seq, int cap)
{
    int n = 0;
    for (int i = 0; i < w->n_clusters && n < cap; i++) {
        if (w->clusters[i].head_term < 0)
            continue;
        sender[n] = w->clusters[i].last_alert_sender;
        seq[n] = w->clusters[i].last_alert_seq;
        n++;
    }
    return n;
}
