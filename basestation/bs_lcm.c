/*
 * bs_lcm.c - the base station's transport: LCM subscriptions on the alert,
 * robot-state and heartbeat channels feed the bytes to bs_node, whose
 * decisions publish paths through lcm_publish_path. Nothing here decides
 * anything; bs_node.c takes bytes and times and can run without a network
 * (its unit tests do).
 */
#include "bs_lcm.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <stdint.h>
#include <stdlib.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_host/keyring.h>

#include "gadpp_path_t.h"
#include "gadpp_tracks_t.h"

typedef struct run_ctx {
    bs_node *n;
    const gadpp_simclock *clock;
    lcm_t *lcm;
} run_ctx;

static void on_alert_raw(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    run_ctx *c = u;
    (void)ch;
    bs_node_on_alert(c->n, rb->data, (int)rb->data_size, gadpp_simclock_now_us(c->clock), gadpp_wall_us());
}

static void on_robot_raw(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    run_ctx *c = u;
    (void)ch;
    bs_node_on_robot(c->n, rb->data, (int)rb->data_size, gadpp_simclock_now_us(c->clock));
}

static void on_heartbeat_raw(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    run_ctx *c = u;
    (void)ch;
    bs_node_on_heartbeat(c->n, rb->data, (int)rb->data_size, gadpp_simclock_now_us(c->clock));
}

/* Encodes, signs when there is a key, publishes. */
static int lcm_publish_path(void *ctx, const gadpp_path_t *msg)
{
    run_ctx *c = ctx;
    int n = gadpp_path_t_encoded_size(msg), rc = -1;
    uint8_t *buf = n > 0 ? malloc((size_t)n) : NULL;
    if (c->n->cfg.keys)     /* the epoch that signs now (keyring.h) */
        gadpp_keyring_set_time(c->n->cfg.keys, gadpp_simclock_now_us(c->clock));
    if (buf && gadpp_path_t_encode(buf, 0, n, msg) == n &&
        (!c->n->cfg.keys || gadpp_keyring_sign(c->n->cfg.keys, GADPP_CHAN_PATH, buf, (size_t)n) == 0))
        rc = lcm_publish(c->lcm, GADPP_CHAN_PATH, buf, (unsigned)n) == 0 ? 0 : -1;
    free(buf);
    return rc;
}

/* The same for the tracks: signed under K_path like a path (keyring.c). */
static int lcm_publish_tracks(void *ctx, const gadpp_tracks_t *msg)
{
    run_ctx *c = ctx;
    int n = gadpp_tracks_t_encoded_size(msg), rc = -1;
    uint8_t *buf = n > 0 ? malloc((size_t)n) : NULL;
    if (buf && gadpp_tracks_t_encode(buf, 0, n, msg) == n &&
        (!c->n->cfg.keys ||
         gadpp_keyring_sign(c->n->cfg.keys, GADPP_CHAN_TRACKS, buf, (size_t)n) == 0))
        rc = lcm_publish(c->lcm, GADPP_CHAN_TRACKS, buf, (unsigned)n) == 0 ? 0 : -1;
    free(buf);
    return rc;
}

int bs_lcm_run(bs_node *n, const char *url, const gadpp_simclock *clock, double duration_s,
               volatile int *stop, void (*tick)(void *ctx), void *tick_ctx, char *err,
               size_t errlen)
{
    run_ctx c;
    lcm_subscription_t *subs[3];
    int64_t t_end = duration_s > 0 ? gadpp_mono_us() + (int64_t)(duration_s * 1e6) : INT64_MAX;
    int64_t next_step = 0;

    c.n = n;
    c.clock = clock;
    n->clock = clock;
    c.lcm = lcm_create(url ? url : GADPP_LCM_URL_DEFAULT);
    if (!c.lcm) {
        snprintf(err, errlen, "lcm_create(\"%s\") failed (no multicast route?)",
                 url ? url : GADPP_LCM_URL_DEFAULT);
        return -1;
    }
    if (!n->publish) {
        n->publish = lcm_publish_path;
        n->publish_ctx = &c;
    }
    if (!n->publish_tracks) {
        n->publish_tracks = lcm_publish_tracks;
        n->publish_tracks_ctx = &c;
    }
    subs[0] = lcm_subscribe(c.lcm, GADPP_CHAN_ALERT, on_alert_raw, &c);
    subs[1] = lcm_subscribe(c.lcm, GADPP_CHAN_ROBOT_STATE, on_robot_raw, &c);
    subs[2] = lcm_subscribe(c.lcm, GADPP_CHAN_HEARTBEAT, on_heartbeat_raw, &c);
    /* A plan takes a while; what arrives meanwhile must wait, not be lost. */
    for (int i = 0; i < 3; i++)
        lcm_subscription_set_queue_capacity(subs[i], 1000);
    if (n->cfg.log) {
        fprintf(n->cfg.log, "ready\n");
        fflush(n->cfg.log);
    }
    while (!*stop && gadpp_mono_us() < t_end) {
        int64_t now_mono;
        int got;
        errno = 0;
        got = lcm_handle_timeout(c.lcm, 20);
        /* A signal (SIGHUP: reload the keys) interrupts the wait; that is
         * no failure, and the tick below handles it. */
        if (got < 0 && errno == EINTR)
            got = 0;
        else if (got < 0) {
            snprintf(err, errlen, "lcm_handle_timeout failed");
            break;
        }
        /* Drain everything queued before deciding, so a decision sees the
         * newest alerts and robot state. */
        while (got > 0 && !*stop)
            got = lcm_handle_timeout(c.lcm, 0);
        if (tick)
            tick(tick_ctx);
        now_mono = gadpp_mono_us();
        if (now_mono >= next_step || n->change_pending) {
            bs_node_step(n, gadpp_simclock_now_us(clock));
            next_step = now_mono + 50000;
        }
    }
    for (int i = 0; i < 3; i++)
        lcm_unsubscribe(c.lcm, subs[i]);
    lcm_destroy(c.lcm);
    if (n->publish == lcm_publish_path)
        n->publish = NULL;
    if (n->publish_tracks == lcm_publish_tracks)
        n->publish_tracks = NULL;
    return 0;
}
