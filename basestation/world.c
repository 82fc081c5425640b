/*
 * world.c - the dynamic-obstacle world model (see world.h).
 */
#include "world.h"

#include <math.h>
#include <string.h>

void bs_world_default_config(bs_world_config *cfg)
{
    cfg->expire_s = 6.0;
    cfg->unseen_s = 10.0;
    cfg->max_predict_s = 3.0;
    cfg->merge_dist = 1.0;
    cfg->merge_speed = 1.0;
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
            bad(cfg->merge_dist) || bad(cfg->merge_speed))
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
