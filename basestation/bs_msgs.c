/*
 * bs_msgs.c - validation of incoming messages (see bs_msgs.h).
 */
#include "bs_msgs.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>

/* The wire check runs first: it must let through every alert these rules
 * accept, so that an over-limit count is dropped here as "invalid". */
#if BS_MSGS_MAX_EVENTS > GADPP_MSG_MAX_EVENTS || BS_MAX_VERTICES > GADPP_MSG_MAX_VERTICES
#error "bs_msgs.h's limits above the wire limits of gadpp_msgs/msg_wire.h"
#endif

enum { BS_KIND_ALERT = 0, BS_KIND_HEARTBEAT = 1, BS_KIND_ROBOT = 2 };

static const char *const drop_names[BS_DROP_COUNT] = {
    "none", "malformed", "version", "sender", "stale", "nonfinite", "outside", "invalid", "auth", "cluster",
    "rate", "clock", "flood"
};

const char *bs_drop_name(bs_drop_reason r)
{
    if ((int)r < 0 || r >= BS_DROP_COUNT)
        return "unknown";
    return drop_names[r];
}

static bs_drop_reason drop(bs_msgs *m, bs_drop_reason r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(m->last_error, sizeof m->last_error, fmt, ap);
    va_end(ap);
    m->dropped[r]++;
    return r;
}

int bs_msgs_init(bs_msgs *m, const bs_msgs_config *cfg)
{
    memset(m, 0, sizeof *m);
    if (!cfg || !isfinite(cfg->min_x) || !isfinite(cfg->min_y) || !isfinite(cfg->max_x) ||
        !isfinite(cfg->max_y) || !(cfg->max_x > cfg->min_x) || !(cfg->max_y > cfg->min_y) ||
        !(cfg->max_radius >= 0) || !(cfg->max_speed >= 0))
        return -1;
    for (int i = 0; i <= GADPP_SENDER_NODE_MAX; i++)
        m->node_cluster[i] = -1;
    m->cfg = *cfg;
    if (m->cfg.max_radius == 0)
        m->cfg.max_radius = 20;
    if (m->cfg.max_speed == 0)
        m->cfg.max_speed = 20;
    if (m->cfg.robot_sender == 0)
        m->cfg.robot_sender = GADPP_SENDER_ROBOT;
    if (gadpp_ratelimit_init(&m->rate[BS_RATE_ALERT], m->rate_slots[BS_RATE_ALERT],
                             BS_MSGS_RATE_SENDERS, BS_RATE_ALERT_PER_S, BS_RATE_ALERT_BURST) != 0 ||
        gadpp_ratelimit_init(&m->rate[BS_RATE_HEARTBEAT], m->rate_slots[BS_RATE_HEARTBEAT],
                             BS_MSGS_RATE_SENDERS, BS_RATE_HEARTBEAT_PER_S,
                             BS_RATE_HEARTBEAT_BURST) != 0 ||
        gadpp_ratelimit_init(&m->rate[BS_RATE_ROBOT], m->rate_slots[BS_RATE_ROBOT],
                             BS_MSGS_RATE_SENDERS, BS_RATE_ROBOT_PER_S, BS_RATE_ROBOT_BURST) != 0 ||
        gadpp_ratelimit_init(&m->mac[BS_RATE_ALERT], m->mac_slots[BS_RATE_ALERT],
                             BS_MSGS_RATE_SENDERS, BS_MAC_ALERT_PER_S, BS_MAC_ALERT_PER_S) != 0 ||
        gadpp_ratelimit_init(&m->mac[BS_RATE_HEARTBEAT], m->mac_slots[BS_RATE_HEARTBEAT],
                             BS_MSGS_RATE_SENDERS, BS_MAC_HEARTBEAT_PER_S,
                             BS_MAC_HEARTBEAT_PER_S) != 0 ||
        gadpp_ratelimit_init(&m->mac[BS_RATE_ROBOT], m->mac_slots[BS_RATE_ROBOT],
                             BS_MSGS_RATE_SENDERS, BS_MAC_ROBOT_PER_S, BS_MAC_ROBOT_PER_S) != 0)
        return -1;
    return 0;
}

int bs_msgs_add_node(bs_msgs *m, int id)
{
    if (id < 1 || id > GADPP_SENDER_NODE_MAX)
        return -1;
    m->known_node[id] = 1;
    m->any_node_known = 1;
    return 0;
}

int bs_msgs_add_node_cluster(bs_msgs *m, int id, int cluster)
{
    if (cluster < 0 || bs_msgs_add_node(m, id) != 0)
        return -1;
    m->node_cluster[id] = cluster;
    return 0;
}

/* 1 when node `id` may speak for `cluster`. */
static int own_cluster(const bs_msgs *m, int32_t id, int32_t cluster)
{
    return id < 1 || id > GADPP_SENDER_NODE_MAX || m->node_cluster[id] < 0 ||
           m->node_cluster[id] == cluster;
}

long bs_msgs_total_dropped(const bs_msgs *m)
{
    long n = 0;
    for (int i = 1; i < BS_DROP_COUNT; i++)
        n += m->dropped[i];
    return n;
}

int bs_msgs_alert_wire_ok(const void *buf, int len)
{
    return len >= 0 && gadpp_msg_wire_ok(GADPP_MSG_ALERT, buf, (size_t)len);
}

void bs_msgs_count_malformed(bs_msgs *m, const char *channel, int len)
{
    drop(m, BS_DROP_MALFORMED, "%s: %d bytes that do not decode", channel ? channel : "?", len);
}

static const char *const rate_chan[BS_RATE_N] = {GADPP_CHAN_ALERT, GADPP_CHAN_HEARTBEAT,
                                                  GADPP_CHAN_ROBOT_STATE};

static int take(bs_msgs *m, gadpp_ratelimit *set, bs_drop_reason why, const char *budget,
                bs_rate_channel channel, int32_t sender, int64_t now_us)
{
    if ((int)channel < 0 || channel >= BS_RATE_N)
        return 0;
    if (gadpp_ratelimit_take(&set[channel], sender, now_us))
        return 1;
    drop(m, why, "%s: sender %d over its %s budget (%lld a second, burst %lld)",
         rate_chan[channel], (int)sender, budget, (long long)set[channel].rate_per_s,
         (long long)set[channel].burst);
    return 0;
}

int bs_msgs_within_mac_budget(bs_msgs *m, bs_rate_channel channel, int32_t sender, int64_t now_us)
{
    return take(m, m->mac, BS_DROP_FLOOD, "MAC", channel, sender, now_us);
}

int bs_msgs_within_rate(bs_msgs *m, bs_rate_channel channel, int32_t sender, int64_t now_us)
{
    return take(m, m->rate, BS_DROP_RATE, "rate", channel, sender, now_us);
}

void bs_msgs_count_auth(bs_msgs *m, const char *channel, int len)
{
    drop(m, BS_DROP_AUTH, "%s: %d bytes whose MAC does not verify", channel ? channel : "?", len);
}

static int node_known(const bs_msgs *m, int32_t id)
{
    if (id < 1 || id > GADPP_SENDER_NODE_MAX)
        return 0;
    return m->any_node_known ? m->known_node[id] : 1;
}

static int inside(const bs_msgs *m, double x, double y)
{
    return x >= m->cfg.min_x && x <= m->cfg.max_x && y >= m->cfg.min_y && y <= m->cfg.max_y;
}

/* Tracked per sender and message kind: whether a node numbers its alerts
 * and heartbeats with one counter or two, each kind alone still increases. */
static bs_sender_track *find_sender(bs_msgs *m, int32_t sender, int kind)
{
    for (int i = 0; i < m->n_senders; i++)
        if (m->senders[i].sender == sender && m->senders[i].kind == kind)
            return &m->senders[i];
    return NULL;
}

/* The ordering rule of msgs/gadpp.lcm: seq strictly increasing per sender
 * and boot_id. Another boot_id is a restart only when its time is newer than
 * the newest message of the current boot; otherwise it is a late packet from
 * before the restart (and an equal time must not pass either: one message of
 * another boot would reopen the current boot's replay window). Nothing is recorded here: commit_seq
 * does that once the whole message has passed. */
static bs_drop_reason check_seq(bs_msgs *m, const gadpp_header_t *h, int kind, const char *what)
{
    bs_sender_track *t = find_sender(m, h->sender, kind);
    if (!t)
        return BS_DROP_NONE;
    if (h->boot_id == t->boot_id) {
        if (h->seq <= t->last_seq)
            return drop(m, BS_DROP_STALE, "%s from %d: seq %lld not newer than %lld", what,
                        (int)h->sender, (long long)h->seq, (long long)t->last_seq);
        return BS_DROP_NONE;
    }
    if (h->utime <= t->last_utime)
        return drop(m, BS_DROP_STALE, "%s from %d: boot %lld not newer than current boot %lld", what,
                    (int)h->sender, (long long)h->boot_id, (long long)t->boot_id);
    return BS_DROP_NONE;
}

static bs_drop_reason commit_seq(bs_msgs *m, const gadpp_header_t *h, int kind)
{
    bs_sender_track *t = find_sender(m, h->sender, kind);
    if (!t) {
        if (m->n_senders >= BS_MSGS_MAX_SENDERS)
            return drop(m, BS_DROP_SENDER, "sender %d: more than %d senders", (int)h->sender,
                        BS_MSGS_MAX_SENDERS);
        t = &m->senders[m->n_senders++];
        t->sender = h->sender;
        t->kind = kind;
    }
    t->boot_id = h->boot_id;
    t->last_seq = h->seq;
    t->last_utime = h->utime;
    m->accepted++;
    return BS_DROP_NONE;
}

static bs_drop_reason check_header(bs_msgs *m, const gadpp_header_t *h, const char *what)
{
    if (h->version != GADPP_HEADER_T_VERSION)
        return drop(m, BS_DROP_VERSION, "%s from %d: header version %d, expected %d", what,
                    (int)h->sender, (int)h->version, (int)GADPP_HEADER_T_VERSION);
    if (h->utime < 0)
        return drop(m, BS_DROP_INVALID, "%s from %d: negative utime %lld", what, (int)h->sender,
                    (long long)h->utime);
    return BS_DROP_NONE;
}

static bs_drop_reason check_obstacle(bs_msgs *m, const gadpp_obstacle_t *o, const char *what,
                                     int sender, int k)
{
    double v;
    if (!isfinite(o->x) || !isfinite(o->y) || !isfinite(o->vx) || !isfinite(o->vy) ||
        !isfinite(o->radius))
        return drop(m, BS_DROP_NONFINITE, "%s from %d: event %d: non-finite number", what, sender, k);
    if (!inside(m, o->x, o->y))
        return drop(m, BS_DROP_OUTSIDE, "%s from %d: event %d: obstacle at (%g, %g) outside the field",
                    what, sender, k, o->x, o->y);
    if (!(o->radius > 0) || o->radius > m->cfg.max_radius)
        return drop(m, BS_DROP_INVALID, "%s from %d: event %d: radius %g not in (0, %g]", what,
                    sender, k, o->radius, m->cfg.max_radius);
    v = sqrt(o->vx * o->vx + o->vy * o->vy);
    if (v > m->cfg.max_speed)
        return drop(m, BS_DROP_INVALID, "%s from %d: event %d: speed %g above %g m/s", what, sender,
                    k, v, m->cfg.max_speed);
    if (o->shape == GADPP_OBSTACLE_T_SHAPE_CIRCLE) {
        if (o->n_vertices != 0)
            return drop(m, BS_DROP_INVALID, "%s from %d: event %d: circle with %d vertices", what,
                        sender, k, (int)o->n_vertices);
        return BS_DROP_NONE;
    }
    if (o->shape != GADPP_OBSTACLE_T_SHAPE_POLYGON)
        return drop(m, BS_DROP_INVALID, "%s from %d: event %d: unknown shape %d", what, sender, k,
                    (int)o->shape);
    if (o->n_vertices < 3 || o->n_vertices > BS_MAX_VERTICES)
        return drop(m, BS_DROP_INVALID, "%s from %d: event %d: polygon with %d vertices (3..%d)",
                    what, sender, k, (int)o->n_vertices, BS_MAX_VERTICES);
    for (int i = 0; i < o->n_vertices; i++) {
        double vx = o->vertex_x[i], vy = o->vertex_y[i];
        if (!isfinite(vx) || !isfinite(vy))
            return drop(m, BS_DROP_NONFINITE, "%s from %d: event %d: vertex %d non-finite", what,
                        sender, k, i);
        /* The bounding radius is what merging and the planner's margins rely
         * on, so a vertex beyond it is a lie about the extent. */
        if (sqrt(vx * vx + vy * vy) > o->radius * (1 + 1e-6) + 1e-9)
            return drop(m, BS_DROP_INVALID,
                        "%s from %d: event %d: vertex %d beyond the bounding radius %g", what,
                        sender, k, i, o->radius);
    }
    /* Convex and counter-clockwise, as the message contract says: the exact
     * check builds its support function on that. */
    for (int i = 0; i < o->n_vertices; i++) {
        int j = (i + 1) % o->n_vertices, l = (i + 2) % o->n_vertices;
        double ax = o->vertex_x[j] - o->vertex_x[i], ay = o->vertex_y[j] - o->vertex_y[i];
        double bx = o->vertex_x[l] - o->vertex_x[j], by = o->vertex_y[l] - o->vertex_y[j];
        if (ax * by - ay * bx < -1e-12)
            return drop(m, BS_DROP_INVALID,
                        "%s from %d: event %d: polygon not convex counter-clockwise at vertex %d",
                        what, sender, k, j);
    }
    return BS_DROP_NONE;
}

bs_drop_reason bs_msgs_check_alert(bs_msgs *m, const gadpp_alert_t *a)
{
    bs_drop_reason r;
    int s = (int)a->hdr.sender;
    if ((r = check_header(m, &a->hdr, "alert")))
        return r;
    if (!node_known(m, a->hdr.sender))
        return drop(m, BS_DROP_SENDER, "alert from %d: not a node of the scenario", s);
    if (!node_known(m, a->head_id) || a->head_id != a->hdr.sender)
        return drop(m, BS_DROP_SENDER, "alert from %d: head_id %d is not the sender", s,
                    (int)a->head_id);
    if (a->cluster_id < 0 || a->head_term < 0 || (a->snapshot != 0 && a->snapshot != 1))
        return drop(m, BS_DROP_INVALID, "alert from %d: cluster %d, term %lld, snapshot %d", s,
                    (int)a->cluster_id, (long long)a->head_term, (int)a->snapshot);
    if (!own_cluster(m, a->hdr.sender, a->cluster_id))
        return drop(m, BS_DROP_CLUSTER, "alert from %d for cluster %d: its cluster is %d", s,
                    (int)a->cluster_id, (int)m->node_cluster[s]);
    if (a->n_events < 0 || a->n_events > BS_MSGS_MAX_EVENTS)
        return drop(m, BS_DROP_INVALID, "alert from %d: %d events (0..%d)", s, (int)a->n_events,
                    BS_MSGS_MAX_EVENTS);
    for (int k = 0; k < a->n_events; k++) {
        const gadpp_track_event_t *e = &a->events[k];
        if (e->kind < GADPP_TRACK_EVENT_T_APPEARED || e->kind > GADPP_TRACK_EVENT_T_PRESENT)
            return drop(m, BS_DROP_INVALID, "alert from %d: event %d: unknown kind %d", s, k,
                        (int)e->kind);
        if (e->last_seen_utime < 0 || e->last_seen_utime > a->hdr.utime)
            return drop(m, BS_DROP_INVALID,
                        "alert from %d: event %d: last_seen %lld not in [0, send time %lld]", s, k,
                        (long long)e->last_seen_utime, (long long)a->hdr.utime);
        if (e->track.id < 0)
            return drop(m, BS_DROP_INVALID, "alert from %d: event %d: track id %d", s, k,
                        (int)e->track.id);
        for (int j = 0; j < k; j++)
            if (a->events[j].track.id == e->track.id)
                return drop(m, BS_DROP_INVALID, "alert from %d: track %d appears twice", s,
                            (int)e->track.id);
        if ((r = check_obstacle(m, &e->track, "alert", s, k)))
            return r;
    }
    if ((r = check_seq(m, &a->hdr, BS_KIND_ALERT, "alert")))
        return r;
    return commit_seq(m, &a->hdr, BS_KIND_ALERT);
}

bs_drop_reason bs_msgs_check_robot(bs_msgs *m, const gadpp_robot_state_t *st)
{
    bs_drop_reason r;
    int s = (int)st->hdr.sender;
    if ((r = check_header(m, &st->hdr, "robot_state")))
        return r;
    if (st->hdr.sender != m->cfg.robot_sender)
        return drop(m, BS_DROP_SENDER, "robot_state from %d: expected the robot, %d", s,
                    (int)m->cfg.robot_sender);
    if (!isfinite(st->x) || !isfinite(st->y) || !isfinite(st->heading) || !isfinite(st->v) ||
        !isfinite(st->omega) || !isfinite(st->goal_x) || !isfinite(st->goal_y) ||
        !isfinite(st->radius))
        return drop(m, BS_DROP_NONFINITE, "robot_state from %d: non-finite number", s);
    if (!inside(m, st->x, st->y))
        return drop(m, BS_DROP_OUTSIDE, "robot_state: robot at (%g, %g) outside the field", st->x,
                    st->y);
    if (!inside(m, st->goal_x, st->goal_y))
        return drop(m, BS_DROP_OUTSIDE, "robot_state: goal (%g, %g) outside the field", st->goal_x,
                    st->goal_y);
    if (st->radius < 0 || st->radius > m->cfg.max_radius || st->status < 0 ||
        st->status > GADPP_ROBOT_STATE_T_STATUS_STOPPED || st->plan_id < -1)
        return drop(m, BS_DROP_INVALID, "robot_state: radius %g, status %d, plan_id %lld",
                    st->radius, (int)st->status, (long long)st->plan_id);
    if ((r = check_seq(m, &st->hdr, BS_KIND_ROBOT, "robot_state")))
        return r;
    return commit_seq(m, &st->hdr, BS_KIND_ROBOT);
}

bs_drop_reason bs_msgs_check_heartbeat(bs_msgs *m, const gadpp_heartbeat_t *h)
{
    bs_drop_reason r;
    int s = (int)h->hdr.sender;
    if ((r = check_header(m, &h->hdr, "heartbeat")))
        return r;
    if (!node_known(m, h->hdr.sender) || h->node_id != h->hdr.sender)
        return drop(m, BS_DROP_SENDER, "heartbeat from %d (node %d): not a node of the scenario", s,
                    (int)h->node_id);
    if (!isfinite(h->x) || !isfinite(h->y))
        return drop(m, BS_DROP_NONFINITE, "heartbeat from %d: non-finite position", s);
    if (!inside(m, h->x, h->y))
        return drop(m, BS_DROP_OUTSIDE, "heartbeat from %d: node at (%g, %g) outside the field", s,
                    h->x, h->y);
    if ((h->role != GADPP_HEARTBEAT_T_ROLE_MEMBER && h->role != GADPP_HEARTBEAT_T_ROLE_HEAD) ||
        h->cluster_id < 0 || h->head_term < 0 || !node_known(m, h->head_id))
        return drop(m, BS_DROP_INVALID, "heartbeat from %d: role %d, cluster %d, head %d", s,
                    (int)h->role, (int)h->cluster_id, (int)h->head_id);
    if (!own_cluster(m, h->hdr.sender, h->cluster_id))
        return drop(m, BS_DROP_CLUSTER, "heartbeat from %d for cluster %d: its cluster is %d", s,
                    (int)h->cluster_id, (int)m->node_cluster[s]);
    if ((r = check_seq(m, &h->hdr, BS_KIND_HEARTBEAT, "heartbeat")))
        return r;
    return commit_seq(m, &h->hdr, BS_KIND_HEARTBEAT);
}
