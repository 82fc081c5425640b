/*
 * node.c - the sensor node state machine (see node.h for the scheme).
 */
#include <fw/node.h>
#include <gadpp/error.h>
#include "fw_util.h"

#define NODE_ID_MAX 999

void fw_config_defaults(fw_config *c)
{
    if (!c->sense_period_us) c->sense_period_us = 200000;
    if (c->sense_range == 0) c->sense_range = GADPP_REAL(5.0);
    /* sense_noise has no other default: zero noise is a perfect sensor */
    if (c->sense_pdetect == 0) c->sense_pdetect = GADPP_REAL(0.95);
    if (!c->hb_period_us) c->hb_period_us = 200000;
    if (!c->hb_timeout_us) c->hb_timeout_us = 3 * c->hb_period_us;
    if (!c->agg_delay_us) c->agg_delay_us = c->sense_period_us / 4;
    if (!c->lost_timeout_us) c->lost_timeout_us = 3 * c->sense_period_us;
    if (!c->snapshot_period_us) c->snapshot_period_us = 2000000;
    if (c->move_threshold == 0) c->move_threshold = GADPP_REAL(0.3);
    if (c->gate == 0) c->gate = GADPP_REAL(1.0);
}

int fw_config_check(const fw_config *c)
{
    if (c->sense_period_us <= 0 || c->hb_period_us <= 0 || c->snapshot_period_us <= 0)
        return GADPP_ERR_INVAL;
    if (c->hb_timeout_us <= c->hb_period_us || c->agg_delay_us <= 0 ||
        c->agg_delay_us >= c->sense_period_us || c->lost_timeout_us < c->sense_period_us)
        return GADPP_ERR_INVAL;
    if (!fw_finite(c->sense_range) || c->sense_range <= 0 || !fw_finite(c->sense_noise) ||
        c->sense_noise < 0 || !fw_finite(c->sense_pdetect) || c->sense_pdetect <= 0 ||
        c->sense_pdetect > 1 || !fw_finite(c->move_threshold) || c->move_threshold <= 0 ||
        !fw_finite(c->gate) || c->gate <= 0)
        return GADPP_ERR_INVAL;
    return GADPP_OK;
}

static int64_t now(const fw_node *n)
{
    return n->hal.now_us(n->hal.ctx);
}

/* First multiple of `period` strictly after t (t >= 0 in practice). */
static int64_t next_multiple(int64_t t, int64_t period)
{
    int64_t k = t / period;
    if (t < 0 && t % period)
        k--;
    return (k + 1) * period;
}

int fw_node_init(fw_node *n, const fw_hal *hal)
{
    fw_config stored;
    fw_tracker_config tc;
    int rc;
    int64_t t;

    if (!n || !hal || !hal->radio_send || !hal->radio_recv || !hal->sense || !hal->now_us ||
        !hal->identity || !hal->config_load || !hal->config_save || !hal->should_stop)
        return GADPP_ERR_INVAL;
    fw_memset(n, 0, sizeof *n);
    n->hal = *hal;
    if ((rc = hal->identity(hal->ctx, &n->me)) < 0)
        return rc;
    if (n->me.id < 1 || n->me.id > NODE_ID_MAX || n->me.cluster < 0 ||
        n->me.cluster > 20000 || !fw_finite(n->me.x) || !fw_finite(n->me.y))
        return GADPP_ERR_INVAL;
    fw_memset(&stored, 0, sizeof stored);
    if ((rc = hal->config_load(hal->ctx, &stored)) < 0)
        return rc;
    if (stored.magic != FW_CONFIG_MAGIC) {
        fw_memset(&stored, 0, sizeof stored); /* blank or foreign flash: defaults */
        stored.magic = FW_CONFIG_MAGIC;
    }
    stored.boot_count++;
    n->cfg = stored;
    fw_config_defaults(&n->cfg);
    if ((rc = fw_config_check(&n->cfg)) < 0)
        return rc;
    /* saved with its zeros, so a later firmware's new defaults still apply */
    if ((rc = hal->config_save(hal->ctx, &stored)) < 0)
        return rc;

    n->boot_id = ((int64_t)n->me.id << 32) | (int64_t)stored.boot_count;
    gadpp_rng_seed(&n->rng, n->cfg.seed ^ ((uint32_t)n->me.id * 0x9e3779b9u));
    tc.gate = n->cfg.gate;
    tc.move_threshold = n->cfg.move_threshold;
    tc.lost_timeout_us = n->cfg.lost_timeout_us;
    if ((rc = fw_tracker_init(&n->tracker, &tc, n->me.cluster)) < 0)
        return rc;

    t = now(n);
    n->state = FW_STATE_LISTEN;
    n->listen_until_us = t + n->cfg.hb_timeout_us;
    n->next_hb_us = t;
    n->next_sense_us = next_multiple(t, n->cfg.sense_period_us);
    n->window_us = n->next_sense_us;
    n->next_flush_us = n->next_sense_us + n->cfg.agg_delay_us;
    n->next_snapshot_us = t + n->cfg.snapshot_period_us;
    return GADPP_OK;
}

const fw_peer *fw_node_peer(const fw_node *n, int32_t id)
{
    int i;
    for (i = 0; i < FW_PEERS_MAX; i++)
        if (n->peers[i].id == id)
            return &n->peers[i];
    return NULL;
}

static int alive(const fw_node *n, const fw_peer *p, int64_t t)
{
    return p->id != 0 && t - p->heard_us <= n->cfg.hb_timeout_us;
}

static void next_hdr(fw_node *n, fw_wire_hdr *h)
{
    h->sender = n->me.id;
    h->seq = ++n->seq;
    h->utime = now(n);
    h->boot_id = n->boot_id;
}

int fw_node_set_keys(fw_node *n, const uint8_t *node_key, const uint8_t *cluster_key)
{
    if (!n || (!node_key) != (!cluster_key))
        return GADPP_ERR_INVAL;
    fw_memset(&n->key_node, 0, sizeof n->key_node);
    fw_memset(&n->key_cluster, 0, sizeof n->key_cluster);
    fw_memset(&n->next_node, 0, sizeof n->next_node);
    fw_memset(&n->next_cluster, 0, sizeof n->next_cluster);
    n->keyed = 0;
    n->rotating = 0;
    if (!node_key)
        return GADPP_OK;
    if (gadpp_auth_key_init(&n->key_node, node_key, GADPP_AUTH_KEY_LEN) != 0 ||
        gadpp_auth_key_init(&n->key_cluster, cluster_key, GADPP_AUTH_KEY_LEN) != 0)
        return GADPP_ERR_INVAL;
    n->keyed = 1;
    return GADPP_OK;
}

int fw_node_set_next_keys(fw_node *n, const uint8_t *node_key, const uint8_t *cluster_key,
                          const gadpp_key_schedule *schedule)
{
    gadpp_auth_key kn, kc;
    if (!n || !node_key || !cluster_key || !n->keyed || gadpp_key_schedule_check(schedule) != 0)
        return GADPP_ERR_INVAL;
    if (gadpp_auth_key_init(&kn, node_key, GADPP_AUTH_KEY_LEN) != 0 ||
        gadpp_auth_key_init(&kc, cluster_key, GADPP_AUTH_KEY_LEN) != 0) {
        fw_memset(&kn, 0, sizeof kn);
        fw_memset(&kc, 0, sizeof kc);
        return GADPP_ERR_INVAL;
    }
    n->next_node = kn;
    n->next_cluster = kc;
    n->schedule = *schedule;
    n->rotating = 1;
    fw_memset(&kn, 0, sizeof kn);
    fw_memset(&kc, 0, sizeof kc);
    return GADPP_OK;
}

/* At old_until the next epoch becomes the only one (fw_node_set_next_keys). */
static void rotation_tick(fw_node *n, int64_t t)
{
    if (!n->rotating || t < n->schedule.old_until_us)
        return;
    n->key_node = n->next_node;
    n->key_cluster = n->next_cluster;
    fw_memset(&n->next_node, 0, sizeof n->next_node);
    fw_memset(&n->next_cluster, 0, sizeof n->next_cluster);
    n->rotating = 0;
}

/* The key this node signs `chan` with now. */
static const gadpp_auth_key *signing_key(fw_node *n, fw_chan chan)
{
    int next;
    rotation_tick(n, now(n));
    next = n->rotating && gadpp_key_schedule_signer(&n->schedule, now(n)) == GADPP_KEYSCHED_NEW;
    if (chan == FW_CHAN_ALERT)
        return next ? &n->next_node : &n->key_node;
    return next ? &n->next_cluster : &n->key_cluster;
}

static void transmit(fw_node *n, fw_chan chan, int len)
{
    /* Signed in n->tx, where the encoder left the mac field zero. */
    if (len >= 0 && n->keyed && gadpp_auth_sign(signing_key(n, chan), n->tx, (size_t)len) != 0)
        len = -1;
    if (len < 0 || n->hal.radio_send(n->hal.ctx, chan, n->tx, (size_t)len) < 0)
        n->stats.tx_errors++;
    else
        n->stats.tx_ok++;
}

static void send_heartbeat(fw_node *n)
{
    fw_wire_hdr h;
    int len;
    next_hdr(n, &h);
    len = fw_wire_encode_heartbeat(n->tx, sizeof n->tx, &h, n->me.cluster,
                                   n->state == FW_STATE_HEAD ? GADPP_HEARTBEAT_T_ROLE_HEAD
                                                             : GADPP_HEARTBEAT_T_ROLE_MEMBER,
                                   n->head_id, n->me.x, n->me.y, n->head_term);
    transmit(n, FW_CHAN_HEARTBEAT, len);
}

static void send_alert(fw_node *n, int snapshot, int count)
{
    fw_wire_hdr h;
    int len;
    next_hdr(n, &h);
    len = fw_wire_encode_alert(n->tx, sizeof n->tx, &h, n->me.cluster, n->me.id, n->head_term,
                               snapshot, n->events, count, n->ev_scratch);
    transmit(n, FW_CHAN_ALERT, len);
    if (snapshot)
        n->stats.snapshots++;
    else
        n->stats.alerts++;
    n->stats.events += (uint32_t)count;
}

static void send_snapshot(fw_node *n, int64_t t)
{
    send_alert(n, 1, fw_tracker_snapshot(&n->tracker, n->events, FW_TRACK_MAX));
    n->next_snapshot_us = t + n->cfg.snapshot_period_us;
}

/* Irwin-Hall: the sum of 12 uniforms minus 6 has mean 0 and variance 1, and
 * needs no log or cos (the firmware takes only sqrt and fabs from libm). */
static gadpp_real gauss(gadpp_rng *r)
{
    gadpp_real s = 0;
    int i;
    for (i = 0; i < 12; i++)
        s += gadpp_rng_uniform(r);
    return s - GADPP_REAL(6.0);
}

static int sense_and_report(fw_node *n, int64_t t)
{
    fw_wire_hdr h;
    const fw_config *c = &n->cfg;
    int k, i, nd = 0, len;

    k = n->hal.sense(n->hal.ctx, n->seen, FW_SENSE_MAX);
    if (k < 0)
        return k;
    if (k > FW_SENSE_MAX)
        k = FW_SENSE_MAX;
    for (i = 0; i < k; i++) {
        const fw_obstacle *o = &n->seen[i];
        gadpp_real d, ex, ey, er, u;
        gadpp_detection_t *det;
        if (!fw_finite(o->x) || !fw_finite(o->y) || !fw_finite(o->radius) || o->radius < 0)
            continue;
        d = fw_sqrt(fw_dist2(o->x, o->y, n->me.x, n->me.y));
        if (d - o->radius > c->sense_range)
            continue;
        /* always draw the same numbers per obstacle in range, so one miss
         * does not shift every later sample of the stream */
        u = gadpp_rng_uniform(&n->rng);
        ex = o->x + c->sense_noise * gauss(&n->rng);
        ey = o->y + c->sense_noise * gauss(&n->rng);
        er = o->radius + c->sense_noise * gauss(&n->rng);
        if (u >= c->sense_pdetect || nd >= FW_DET_MAX)
            continue;
        det = &n->dets[nd++];
        det->x = (double)ex;
        det->y = (double)ey;
        det->radius = (double)(er > 0 ? er : 0);
        det->range = fw_sqrt(fw_dist2(ex, ey, n->me.x, n->me.y));
    }
    next_hdr(n, &h);
    len = fw_wire_encode_report(n->tx, sizeof n->tx, &h, n->me.cluster, t, n->dets, nd);
    transmit(n, FW_CHAN_REPORT, len);
    n->stats.reports++;
    n->stats.detections += (uint32_t)nd;
    for (i = 0; i < nd; i++)
        (void)fw_tracker_add(&n->tracker, (gadpp_real)n->dets[i].x, (gadpp_real)n->dets[i].y,
                             (gadpp_real)n->dets[i].radius);
    return GADPP_OK;
}

/* The live head to follow: highest term, then lowest id. */
static const fw_peer *best_head(const fw_node *n, int64_t t)
{
    const fw_peer *best = NULL;
    int i;
    for (i = 0; i < FW_PEERS_MAX; i++) {
        const fw_peer *p = &n->peers[i];
        if (!alive(n, p, t) || p->role != GADPP_HEARTBEAT_T_ROLE_HEAD)
            continue;
        if (!best || p->term > best->term || (p->term == best->term && p->id < best->id))
            best = p;
    }
    return best;
}

static void elect(fw_node *n, int64_t t)
{
    const fw_peer *best = best_head(n, t);
    int32_t lowest = n->me.id;
    int i;

    if (n->state == FW_STATE_HEAD) {
        if (best && (best->term > n->head_term ||
                     (best->term == n->head_term && best->id < n->me.id))) {
            n->state = FW_STATE_MEMBER;
            n->head_id = best->id;
            n->head_term = best->term;
            n->stats.stepdowns++;
            send_heartbeat(n);
        }
        return;
    }
    if (best) {
        n->state = FW_STATE_MEMBER;
        n->head_id = best->id;
        n->head_term = best->term;
        return;
    }
    if (n->state == FW_STATE_LISTEN && t < n->listen_until_us)
        return;
    for (i = 0; i < FW_PEERS_MAX; i++)
        if (alive(n, &n->peers[i], t) && n->peers[i].id < lowest)
            lowest = n->peers[i].id;
    if (lowest != n->me.id) {
        n->state = FW_STATE_MEMBER; /* the lowest live node will claim */
        n->head_id = 0;
        return;
    }
    n->state = FW_STATE_HEAD;
    n->head_term = n->max_term + 1;
    n->max_term = n->head_term;
    n->head_id = n->me.id;
    n->stats.takeovers++;
    send_heartbeat(n);
    n->next_hb_us = t + n->cfg.hb_period_us;
    send_snapshot(n, t);
}

int fw_node_tick(fw_node *n)
{
    int64_t t = now(n);
    const fw_config *c = &n->cfg;
    int rc = GADPP_OK;

    if (t >= n->next_sense_us) {
        rc = sense_and_report(n, t);
        n->next_sense_us = next_multiple(t, c->sense_period_us);
    }
    if (t >= n->next_flush_us) {
        int count = fw_tracker_flush(&n->tracker, t, n->events, FW_TRACK_MAX);
        if (n->state == FW_STATE_HEAD && count > 0)
            send_alert(n, 0, count);
        /* the next window collects the instant sensed next */
        n->window_us = n->next_sense_us;
        n->next_flush_us = n->next_sense_us + c->agg_delay_us;
    }
    elect(n, t);
    if (t >= n->next_hb_us) {
        send_heartbeat(n);
        n->next_hb_us = t + c->hb_period_us;
    }
    if (n->state == FW_STATE_HEAD && t >= n->next_snapshot_us)
        send_snapshot(n, t);
    return rc;
}

int64_t fw_node_next_deadline(const fw_node *n)
{
    int64_t d = now(n) + FW_TICK_US;
    if (n->next_sense_us < d) d = n->next_sense_us;
    if (n->next_flush_us < d) d = n->next_flush_us;
    if (n->next_hb_us < d) d = n->next_hb_us;
    if (n->state == FW_STATE_HEAD && n->next_snapshot_us < d) d = n->next_snapshot_us;
    if (n->state == FW_STATE_LISTEN && n->listen_until_us < d) d = n->listen_until_us;
    return d;
}

/* Finds the record of `id`, making one (reusing a dead sender's slot) if
 * needed. NULL when every slot holds a live sender. */
static fw_peer *peer_slot(fw_node *n, int32_t id, int64_t t)
{
    fw_peer *freep = NULL, *oldest = NULL;
    int i;
    for (i = 0; i < FW_PEERS_MAX; i++) {
        fw_peer *p = &n->peers[i];
        if (p->id == id)
            return p;
        if (!p->id && !freep)
            freep = p;
        else if (p->id && !alive(n, p, t) && (!oldest || p->heard_us < oldest->heard_us))
            oldest = p;
    }
    if (!freep)
        freep = oldest;
    if (freep) {
        fw_memset(freep, 0, sizeof *freep);
        freep->id = id;
        freep->seq = -1;
    }
    return freep;
}

/* The replay rule of node.h. Returns 1 when the header is fresh (and
 * records it), 0 when it is a duplicate or replay. */
static int accept_header(fw_peer *p, const gadpp_header_t *h, int64_t t)
{
    if (p->seq >= 0) {
        if (h->boot_id == p->boot_id) {
            if (h->seq <= p->seq)
                return 0;
        } else if (h->boot_id < p->boot_id || h->utime <= p->utime) {
            /* Boot ids only grow (boot_count lives in config flash): an
             * older one is an earlier boot's traffic, whatever its utime
             * says. Found by fuzz_fw_node: boot A, boot B, then A again
             * with a newer utime re-opened A's seqs. */
            return 0;
        }
    }
    p->boot_id = h->boot_id;
    p->seq = h->seq;
    p->utime = h->utime;
    p->heard_us = t;
    return 1;
}

static int dropped(fw_node *n, int st)
{
    switch (st) {
    case FW_WIRE_VERSION: n->stats.rx_bad_version++; break;
    case FW_WIRE_INVALID: n->stats.rx_invalid++; break;
    default: n->stats.rx_malformed++; break;
    }
    return st;
}

int fw_node_on_message(fw_node *n, fw_chan chan, const uint8_t *buf, size_t len)
{
    gadpp_report_t r;
    gadpp_heartbeat_t hb;
    const gadpp_header_t *h;
    int32_t cluster;
    fw_peer *p;
    int64_t t = now(n);
    int st, i;

    if (chan == FW_CHAN_REPORT) {
        st = fw_wire_decode_report(buf, len, &r, n->rx_dets, FW_DET_MAX);
        h = &r.hdr;
        cluster = r.cluster_id;
    } else if (chan == FW_CHAN_HEARTBEAT) {
        st = fw_wire_decode_heartbeat(buf, len, &hb);
        h = &hb.hdr;
        cluster = hb.cluster_id;
    } else if (chan == FW_CHAN_ALERT) {
        return GADPP_OK; /* for the base station; nodes need none */
    } else {
        st = FW_WIRE_MALFORMED;
    }
    if (st != FW_WIRE_OK)
        return dropped(n, st);
    if (cluster != n->me.cluster) {
        n->stats.rx_foreign++;
        return GADPP_OK;
    }
    /* Before the peer record: a forged seq must not move the replay window.
     * And before the self check, so that a forgery in this node's own name
     * is counted as one, not taken for its own message looped back. */
    if (n->keyed)
        rotation_tick(n, t);
    if (n->keyed && gadpp_key_schedule_verify(n->rotating ? &n->schedule : NULL, t, &n->key_cluster,
                                              n->rotating ? &n->next_cluster : NULL, buf, len,
                                              NULL) < 0) {
        n->stats.rx_auth_failed++;
        return GADPP_ERR_AUTH;
    }
    if (h->sender == n->me.id) {
        n->stats.rx_self++;
        return GADPP_OK;
    }
    if (!(p = peer_slot(n, h->sender, t))) {
        n->stats.peers_full++;
        return GADPP_ERR_NOSPC;
    }
    if (!accept_header(p, h, t)) {
        n->stats.rx_replayed++;
        return FW_WIRE_INVALID;
    }
    n->stats.rx_ok++;
    if (chan == FW_CHAN_HEARTBEAT) {
        p->role = hb.role;
        p->term = hb.head_term;
        if (hb.head_term > n->max_term)
            n->max_term = hb.head_term;
        return GADPP_OK;
    }
    /* a report of an instant already flushed would smear two windows */
    if (r.sense_utime < n->window_us) {
        n->stats.rx_stale++;
        return GADPP_OK;
    }
    for (i = 0; i < r.n_detections; i++)
        (void)fw_tracker_add(&n->tracker, (gadpp_real)n->rx_dets[i].x,
                             (gadpp_real)n->rx_dets[i].y, (gadpp_real)n->rx_dets[i].radius);
    return GADPP_OK;
}

int fw_node_step(fw_node *n)
{
    fw_chan chan = FW_CHAN_REPORT;
    int len = n->hal.radio_recv(n->hal.ctx, &chan, n->rx, sizeof n->rx, fw_node_next_deadline(n));
    if (len > 0)
        (void)fw_node_on_message(n, chan, n->rx, (size_t)len);
    else if (len == GADPP_ERR_NOSPC)
        n->stats.rx_oversize++;
    else if (len < 0)
        n->stats.rx_errors++;
    return fw_node_tick(n);
}

int fw_node_run(fw_node *n)
{
    int rc;
    while (!n->hal.should_stop(n->hal.ctx))
        if ((rc = fw_node_step(n)) < 0)
            return rc;
    return GADPP_OK;
}
