/*
 * fake_hal.h - an in-process radio, clock and sensor for the firmware's unit
 * tests (tests/unit/test_fw_*.c): several fw_node instances on one shared
 * "air", a clock the test moves, a world of obstacles the test scripts, and
 * a log of every alert put on the air, decoded. No network, no threads.
 *
 * Header-only so that each test binary gets its own copy of the statics;
 * include it from exactly one file.
 */
#ifndef FW_FAKE_HAL_H
#define FW_FAKE_HAL_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <fw/node.h>
#include <gadpp/error.h>
#include "gadpp_alert_t.h"

#define FAKE_NODES_MAX 9
#define FAKE_QUEUE 64
#define FAKE_MSG_MAX 2048
#define FAKE_ALERTS_MAX 512
#define FAKE_EVENTS_MAX 32
#define FAKE_OBS_MAX 8
#define FAKE_REPORTS_MAX 4096

typedef struct fake_msg {
    fw_chan chan;
    int len;
    uint8_t buf[FAKE_MSG_MAX];
} fake_msg;

typedef struct fake_alert {
    int64_t t;
    int32_t sender, cluster;
    int64_t term;
    int snapshot, n;
    int8_t kind[FAKE_EVENTS_MAX];
    int32_t id[FAKE_EVENTS_MAX];
    double x[FAKE_EVENTS_MAX], y[FAKE_EVENTS_MAX];
} fake_alert;

struct fake_net;

typedef struct fake_node {
    struct fake_net *net;
    fw_node fw;
    fw_identity id;
    fw_config flash;        /* the "persistent" block */
    int flash_saves;
    int dead;               /* powered off: neither sends, receives nor ticks */
    int side;               /* partition side: messages cross only within a side */
    int fail_sense;         /* sense() returns this error when non-zero */
    int recv_nospc;         /* next radio_recv reports an oversize frame */
    int head, count;        /* receive ring */
    fake_msg q[FAKE_QUEUE];
    uint32_t queue_drops;
} fake_node;

typedef struct fake_net {
    int64_t now;
    int n;
    fake_node *nodes[FAKE_NODES_MAX];
    int n_obs;
    fw_obstacle obs[FAKE_OBS_MAX];
    int n_alerts;
    fake_alert alerts[FAKE_ALERTS_MAX];
    int n_reports;          /* every report put on the air, raw */
    fake_msg *reports;      /* FAKE_REPORTS_MAX, allocated by fake_net_init */
} fake_net;

static inline void fake_log_alert(fake_net *net, const uint8_t *buf, size_t len)
{
    gadpp_alert_t a;
    fake_alert *f;
    int i;
    if (net->n_alerts >= FAKE_ALERTS_MAX || gadpp_alert_t_decode(buf, 0, (int)len, &a) < 0)
        return;
    f = &net->alerts[net->n_alerts++];
    memset(f, 0, sizeof *f);
    f->t = net->now;
    f->sender = a.hdr.sender;
    f->cluster = a.cluster_id;
    f->term = a.head_term;
    f->snapshot = a.snapshot;
    f->n = a.n_events < FAKE_EVENTS_MAX ? a.n_events : FAKE_EVENTS_MAX;
    for (i = 0; i < f->n; i++) {
        f->kind[i] = a.events[i].kind;
        f->id[i] = a.events[i].track.id;
        f->x[i] = a.events[i].track.x;
        f->y[i] = a.events[i].track.y;
    }
    gadpp_alert_t_decode_cleanup(&a);
}

static inline int fake_send(void *ctx, fw_chan chan, const uint8_t *buf, size_t len)
{
    fake_node *me = ctx;
    fake_net *net = me->net;
    int i;
    if (len > FAKE_MSG_MAX)
        return GADPP_ERR_NOSPC;
    if (chan == FW_CHAN_ALERT)
        fake_log_alert(net, buf, len);
    if (chan == FW_CHAN_REPORT && net->n_reports < FAKE_REPORTS_MAX) {
        fake_msg *m = &net->reports[net->n_reports++];
        m->chan = chan;
        m->len = (int)len;
        memcpy(m->buf, buf, len);
    }
    for (i = 0; i < net->n; i++) {
        fake_node *o = net->nodes[i];
        fake_msg *m;
        if (o == me || o->dead || o->side != me->side)
            continue;
        if (o->count == FAKE_QUEUE) {
            o->queue_drops++;
            continue;
        }
        m = &o->q[(o->head + o->count++) % FAKE_QUEUE];
        m->chan = chan;
        m->len = (int)len;
        memcpy(m->buf, buf, len);
    }
    return 0;
}

/* Never blocks: the test owns the clock, so "waiting until the deadline"
 * is returning 0 and letting the driver advance time. */
static inline int fake_recv(void *ctx, fw_chan *chan, uint8_t *buf, size_t cap, int64_t deadline_us)
{
    fake_node *me = ctx;
    fake_msg *m;
    (void)deadline_us;
    if (me->recv_nospc) {
        me->recv_nospc = 0;
        return GADPP_ERR_NOSPC;
    }
    if (!me->count)
        return 0;
    m = &me->q[me->head];
    me->head = (me->head + 1) % FAKE_QUEUE;
    me->count--;
    if ((size_t)m->len > cap)
        return GADPP_ERR_NOSPC;
    *chan = m->chan;
    memcpy(buf, m->buf, (size_t)m->len);
    return m->len;
}

static inline int fake_sense(void *ctx, fw_obstacle *out, int max)
{
    fake_node *me = ctx;
    int i;
    if (me->fail_sense)
        return me->fail_sense;
    for (i = 0; i < me->net->n_obs && i < max; i++)
        out[i] = me->net->obs[i];
    return i;
}

static inline int64_t fake_now(void *ctx) { return ((fake_node *)ctx)->net->now; }
static inline int fake_identity(void *ctx, fw_identity *id) { *id = ((fake_node *)ctx)->id; return 0; }
static inline int fake_load(void *ctx, fw_config *c) { *c = ((fake_node *)ctx)->flash; return 0; }
static inline int fake_save(void *ctx, const fw_config *c)
{
    fake_node *me = ctx;
    me->flash = *c;
    me->flash_saves++;
    return 0;
}
static inline int fake_stop(void *ctx) { (void)ctx; return 0; }

static inline fw_hal fake_hal_of(fake_node *n)
{
    fw_hal h;
    h.ctx = n;
    h.radio_send = fake_send;
    h.radio_recv = fake_recv;
    h.sense = fake_sense;
    h.now_us = fake_now;
    h.identity = fake_identity;
    h.config_load = fake_load;
    h.config_save = fake_save;
    h.should_stop = fake_stop;
    return h;
}

static inline void fake_net_init(fake_net *net)
{
    memset(net, 0, sizeof *net);
    net->now = 1000000; /* sim time 1 s: nothing special about zero */
    net->reports = calloc(FAKE_REPORTS_MAX, sizeof *net->reports);
}

static inline void fake_net_free(fake_net *net)
{
    int i;
    for (i = 0; i < net->n; i++)
        free(net->nodes[i]);
    free(net->reports);
    net->n = 0;
}

/* Adds and boots a node with config `cfg` in its flash (NULL: blank flash).
 * Returns the node, or NULL when fw_node_init fails (*rc says why). */
static fake_node *fake_add(fake_net *net, int32_t id, int32_t cluster, double x, double y,
                           const fw_config *cfg, int *rc)
{
    fake_node *n = calloc(1, sizeof *n);
    fw_hal h;
    int r;
    n->net = net;
    n->id.id = id;
    n->id.cluster = cluster;
    n->id.x = (gadpp_real)x;
    n->id.y = (gadpp_real)y;
    if (cfg)
        n->flash = *cfg;
    net->nodes[net->n++] = n;
    h = fake_hal_of(n);
    r = fw_node_init(&n->fw, &h);
    if (rc)
        *rc = r;
    return r == 0 ? n : NULL;
}

/* Reboots a node: a fresh fw_node over the same flash (boot_count moves on). */
static inline int fake_reboot(fake_node *n)
{
    fw_hal h = fake_hal_of(n);
    n->dead = 0;
    n->count = 0;
    return fw_node_init(&n->fw, &h);
}

/* Runs every live node for `dur_us` in steps of `step_us`: deliver what is
 * queued, then tick. */
static inline void fake_run(fake_net *net, int64_t dur_us, int64_t step_us)
{
    int64_t end = net->now + dur_us;
    while (net->now < end) {
        int i;
        for (i = 0; i < net->n; i++) {
            fake_node *n = net->nodes[i];
            if (n->dead)
                continue;
            while (n->count)
                (void)fw_node_step(&n->fw);
            (void)fw_node_tick(&n->fw);
        }
        net->now += step_us;
    }
}

static inline void fake_obstacle(fake_net *net, int i, double x, double y, double r)
{
    net->obs[i].x = (gadpp_real)x;
    net->obs[i].y = (gadpp_real)y;
    net->obs[i].radius = (gadpp_real)r;
    if (i >= net->n_obs)
        net->n_obs = i + 1;
}

/* Config with a perfect sensor and the timing the tests reason about. */
static inline fw_config fake_config(void)
{
    fw_config c;
    memset(&c, 0, sizeof c);
    c.magic = FW_CONFIG_MAGIC;
    c.sense_pdetect = 1;
    c.sense_range = 5;
    return c;
}

#endif /* FW_FAKE_HAL_H */
