/*
 * hal_host.c - the host HAL: LCM radio, GADPP_TRUTH sensor, sim clock
 * (see hal_host.h).
 */
#include "hal_host.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>

#include <gadpp/error.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_msgs/msg_wire.h>
#include "gadpp_ground_truth_t.h"

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
    (void)sig;
    stop_flag = 1;
}

void fw_host_install_signals(void)
{
    gadpp_cli_catch_stop(on_signal);
}

static const char *chan_name(fw_chan c)
{
    switch (c) {
    case FW_CHAN_REPORT: return GADPP_CHAN_REPORT;
    case FW_CHAN_HEARTBEAT: return GADPP_CHAN_HEARTBEAT;
    case FW_CHAN_ALERT: return GADPP_CHAN_ALERT;
    }
    return NULL;
}

static void on_frame(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    fw_host *h = user;
    fw_host_frame *f;
    if (h->count == FW_HOST_QUEUE) {
        h->queue_full++;
        return;
    }
    f = &h->queue[(h->head + h->count++) % FW_HOST_QUEUE];
    f->chan = strcmp(channel, GADPP_CHAN_REPORT) == 0 ? FW_CHAN_REPORT : FW_CHAN_HEARTBEAT;
    if (rb->data_size > FW_RADIO_MTU) {
        f->len = -1;
        return;
    }
    f->len = (int)rb->data_size;
    memcpy(f->data, rb->data, rb->data_size);
}

static int finite(double v)
{
    return v - v == v - v;
}

static void on_truth(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    fw_host *h = user;
    gadpp_ground_truth_t g;
    int i, n = 0;
    (void)channel;
    h->truth_msgs++;
    /* This HAL listens to anything on GADPP_TRUTH, and lcm-gen's decoder
     * leaks or overflows on what is not one complete ground_truth_t
     * (gadpp_msgs/msg_wire.h): the bytes are checked first. */
    if (!gadpp_msg_wire_ok(GADPP_MSG_GROUND_TRUTH, rb->data, rb->data_size) ||
        gadpp_ground_truth_t_decode(rb->data, 0, (int)rb->data_size, &g) < 0) {
        h->truth_malformed++;
        return;
    }
    if (g.hdr.version != GADPP_HEADER_T_VERSION || g.n_obstacles < 0) {
        h->truth_malformed++;
        gadpp_ground_truth_t_decode_cleanup(&g);
        return;
    }
    for (i = 0; i < g.n_obstacles && n < FW_HOST_TRUTH_MAX; i++) {
        const gadpp_obstacle_t *o = &g.obstacles[i];
        if (!finite(o->x) || !finite(o->y) || !finite(o->radius) || o->radius < 0)
            continue;
        h->truth[n].x = (gadpp_real)o->x;
        h->truth[n].y = (gadpp_real)o->y;
        h->truth[n].radius = (gadpp_real)o->radius;
        n++;
    }
    h->n_truth = n;
    h->truth_utime = g.hdr.utime;
    gadpp_ground_truth_t_decode_cleanup(&g);
}

static int host_send(void *ctx, fw_chan chan, const uint8_t *buf, size_t len)
{
    fw_host *h = ctx;
    const char *name = chan_name(chan);
    if (!name)
        return GADPP_ERR_INVAL;
    return lcm_publish(h->lcm, name, buf, (unsigned int)len) < 0 ? GADPP_ERR_INVAL : 0;
}

static int64_t host_now(void *ctx)
{
    return gadpp_simclock_now_us(&((fw_host *)ctx)->clock);
}

static int host_recv(void *ctx, fw_chan *chan, uint8_t *buf, size_t cap, int64_t deadline_us)
{
    fw_host *h = ctx;
    int fd = lcm_get_fileno(h->lcm);
    for (;;) {
        fw_host_frame *f;
        if (h->count) {
            f = &h->queue[h->head];
            h->head = (h->head + 1) % FW_HOST_QUEUE;
            h->count--;
            if (f->len < 0 || (size_t)f->len > cap)
                return GADPP_ERR_NOSPC;
            *chan = f->chan;
            memcpy(buf, f->data, (size_t)f->len);
            return f->len;
        } else {
            int64_t left = deadline_us - host_now(h), wall;
            struct timeval tv;
            fd_set fds;
            int rc;
            if (left < 0)
                left = 0;
            wall = gadpp_simclock_wall_for(&h->clock, left);
            FD_ZERO(&fds);
            FD_SET(fd, &fds);
            tv.tv_sec = (time_t)(wall / 1000000);
            tv.tv_usec = (suseconds_t)(wall % 1000000);
            rc = select(fd + 1, &fds, NULL, NULL, &tv);
            if (rc < 0 && errno != EINTR)
                return GADPP_ERR_INVAL;
            if (rc <= 0)
                return 0; /* deadline, or a signal: let the loop look */
            if (lcm_handle(h->lcm) < 0)
                return GADPP_ERR_INVAL;
        }
    }
}

static int host_sense(void *ctx, fw_obstacle *out, int max)
{
    fw_host *h = ctx;
    int i;
    for (i = 0; i < h->n_truth && i < max; i++)
        out[i] = h->truth[i];
    return i;
}

static int host_identity(void *ctx, fw_identity *id)
{
    *id = ((fw_host *)ctx)->id;
    return 0;
}

static int host_load(void *ctx, fw_config *cfg)
{
    fw_host *h = ctx;
    *cfg = h->flash;
    if (h->state_path) {
        FILE *f = fopen(h->state_path, "rb");
        fw_config saved;
        if (f) {
            if (fread(&saved, sizeof saved, 1, f) == 1 && saved.magic == FW_CONFIG_MAGIC)
                cfg->boot_count = saved.boot_count;
            fclose(f);
        }
    }
    return 0;
}

static int host_save(void *ctx, const fw_config *cfg)
{
    fw_host *h = ctx;
    char tmp[600];
    FILE *f;
    h->flash = *cfg;
    if (!h->state_path)
        return 0;
    /* write-then-rename: a crash mid-write leaves the old block, as a
     * flash page is either programmed or not */
    snprintf(tmp, sizeof tmp, "%s.tmp", h->state_path);
    if (!(f = fopen(tmp, "wb")))
        return GADPP_ERR_INVAL;
    if (fwrite(cfg, sizeof *cfg, 1, f) != 1) {
        fclose(f);
        return GADPP_ERR_INVAL;
    }
    if (fclose(f) != 0 || rename(tmp, h->state_path) != 0)
        return GADPP_ERR_INVAL;
    return 0;
}

static int host_stop(void *ctx)
{
    (void)ctx;
    return stop_flag != 0;
}

int fw_host_open(fw_host *h, const char *url, const fw_identity *id, const fw_config *cfg,
                 const gadpp_simclock *clock, const char *state_path, fw_hal *hal,
                 char *err, int errlen)
{
    static const char *const chans[] = {GADPP_CHAN_REPORT, GADPP_CHAN_HEARTBEAT};
    lcm_subscription_t *s;
    size_t i;

    memset(h, 0, sizeof *h);
    h->id = *id;
    h->flash = *cfg;
    h->flash.magic = FW_CONFIG_MAGIC;
    h->flash.boot_count = (uint32_t)(gadpp_wall_us() / 1000);
    h->clock = *clock;
    h->state_path = state_path;
    if (!(h->queue = calloc(FW_HOST_QUEUE, sizeof *h->queue))) {
        snprintf(err, (size_t)errlen, "out of memory for the receive queue");
        return -1;
    }
    if (!(h->lcm = lcm_create(url ? url : GADPP_LCM_URL_DEFAULT))) {
        snprintf(err, (size_t)errlen, "lcm_create(\"%s\") failed (multicast route on lo?)",
                 url ? url : GADPP_LCM_URL_DEFAULT);
        fw_host_close(h);
        return -1;
    }
    for (i = 0; i < sizeof chans / sizeof chans[0]; i++) {
        if (!(s = lcm_subscribe(h->lcm, chans[i], on_frame, h))) {
            snprintf(err, (size_t)errlen, "cannot subscribe to %s", chans[i]);
            fw_host_close(h);
            return -1;
        }
        /* the default of 30 drops the burst of a whole field's reports */
        lcm_subscription_set_queue_capacity(s, 4096);
    }
    if (!(s = lcm_subscribe(h->lcm, GADPP_CHAN_TRUTH, on_truth, h))) {
        snprintf(err, (size_t)errlen, "cannot subscribe to %s", GADPP_CHAN_TRUTH);
        fw_host_close(h);
        return -1;
    }
    lcm_subscription_set_queue_capacity(s, 64);

    hal->ctx = h;
    hal->radio_send = host_send;
    hal->radio_recv = host_recv;
    hal->sense = host_sense;
    hal->now_us = host_now;
    hal->identity = host_identity;
    hal->config_load = host_load;
    hal->config_save = host_save;
    hal->should_stop = host_stop;
    return 0;
}

void fw_host_close(fw_host *h)
{
    if (!h)
        return;
    if (h->lcm)
        lcm_destroy(h->lcm);
    free(h->queue);
    h->lcm = NULL;
    h->queue = NULL;
}
