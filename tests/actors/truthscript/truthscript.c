/*
 * gadpp-truth-script - the ground truth of a scenario, on GADPP_TRUTH.
 *
 *   gadpp-truth-script --scenario FILE [--lcm-url URL] [--rate-hz H] [--duration S]
 *                      [--garbage-hz G] [--garbage-from S] [--stats FILE]
 *
 * Publishes, H times per simulated second (default 50), the obstacles of
 * the scenario that are present at that time (gadpp_scn_obstacle_at), as
 * the world process would. Time is the shared simulation clock
 * (GADPP_EPOCH_US / GADPP_SPEEDUP). Exits after --duration simulated seconds
 * (default: the scenario's duration) or on SIGINT/SIGTERM.
 *
 * --garbage-hz G also puts G bad frames per simulated second on
 * GADPP_REPORT and GADPP_HEARTBEAT, from --garbage-from seconds on (default
 * 1), cycling through five kinds: random bytes, a valid type hash with too
 * few bytes after it, a captured real message truncated, a captured
 * message with header.version bumped, and an exact replay of a captured
 * message. The counts of each kind (and of replays per original sender) go
 * to stderr and to --stats as key=value lines, so a test can compare them
 * with the nodes' counters. Frames heard on those channels that are not
 * exactly one well-formed report_t or heartbeat_t (our own garbage loops
 * back) are never decoded nor captured: their count goes to stderr, with the
 * first one's reason, and to --stats as heard_malformed.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>

#include <lcm/lcm.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/scenario.h>
#include <gadpp_host/simclock.h>
#include "gadpp_ground_truth_t.h"
#include "gadpp_report_t.h"
#include "gadpp_heartbeat_t.h"

#define CAPTURE 64
#define CAP_LEN 4096

static volatile sig_atomic_t stop_flag;
static void on_signal(int sig) { (void)sig; stop_flag = 1; }

typedef struct captured {
    char chan[32];
    int len;
    unsigned char data[CAP_LEN];
} captured;

typedef struct injector {
    captured ring[CAPTURE];
    int n;                  /* total captured */
    unsigned long long rng;
    long random_bytes, short_hash, truncated, bad_version, replayed;
    long replay_from[1000];     /* replays by original sender id */
    long heard_bad;             /* heard frames that were not one well-formed message */
    char heard_bad_why[sizeof ((gadpp_wire_why *)0)->text];    /* the first one's reason */
} injector;

static unsigned rnd(injector *in)
{
    /* splitmix64: deterministic, good enough for junk */
    unsigned long long z = (in->rng += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return (unsigned)((z ^ (z >> 31)) >> 32);
}

/* Our own injections loop back to us: only well-formed current-version
 * frames are kept, so that what we replay is always a real message. Bytes
 * that are not exactly one report_t or heartbeat_t never reach LCM's
 * decoder (it would allocate claimed counts and leak on a truncated one,
 * gadpp_msgs/msg_wire.h); with in, they are counted there and the first
 * one's reason kept. Returns its sender id, or 0 for anything else. */
static int genuine(injector *in, const void *data, int len)
{
    gadpp_report_t r;
    gadpp_heartbeat_t h;
    gadpp_wire_why wr, wh;
    int sender = 0;
    if (gadpp_msg_wire_check(GADPP_MSG_REPORT, data, (size_t)len, &wr)) {
        if (gadpp_report_t_decode(data, 0, len, &r) == len) {
            if (r.hdr.version == GADPP_HEADER_T_VERSION)
                sender = r.hdr.sender;
            gadpp_report_t_decode_cleanup(&r);
        }
    } else if (gadpp_msg_wire_check(GADPP_MSG_HEARTBEAT, data, (size_t)len, &wh)) {
        if (gadpp_heartbeat_t_decode(data, 0, len, &h) == len && h.hdr.version == GADPP_HEADER_T_VERSION)
            sender = h.hdr.sender;
    } else if (in && !in->heard_bad++) {
        /* the reason of the type whose fingerprint the bytes carry, if any */
        snprintf(in->heard_bad_why, sizeof in->heard_bad_why, "%s",
                 wr.fault != GADPP_WIRE_HASH ? wr.text : wh.text);
    }
    return sender >= 1 && sender < 1000 ? sender : 0;
}

static void on_capture(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    injector *in = user;
    captured *c;
    if (rb->data_size > CAP_LEN || !genuine(in, rb->data, (int)rb->data_size))
        return;
    c = &in->ring[in->n % CAPTURE];
    snprintf(c->chan, sizeof c->chan, "%s", channel);
    c->len = (int)rb->data_size;
    memcpy(c->data, rb->data, rb->data_size);
    in->n++;
}

static void inject(lcm_t *lcm, injector *in, long k)
{
    unsigned char buf[CAP_LEN];
    const char *chan = k % 2 ? GADPP_CHAN_REPORT : GADPP_CHAN_HEARTBEAT;
    const captured *c;
    int kind = (int)(k % 5), len, i;
    if (kind >= 2 && in->n < CAPTURE)
        kind = 0; /* nothing old enough captured yet */
    switch (kind) {
    case 0:
        len = 1 + (int)(rnd(in) % 200);
        for (i = 0; i < len; i++)
            buf[i] = (unsigned char)rnd(in);
        lcm_publish(lcm, chan, buf, (unsigned)len);
        in->random_bytes++;
        return;
    case 1: {
        int64_t h = __gadpp_report_t_get_hash();
        __int64_t_encode_array(buf, 0, 8, &h, 1);
        buf[8] = buf[9] = buf[10] = 0;
        lcm_publish(lcm, GADPP_CHAN_REPORT, buf, 11);
        in->short_hash++;
        return;
    }
    default:
        break;
    }
    /* the oldest captured frame: every node has long since had the original */
    c = &in->ring[in->n % CAPTURE];
    memcpy(buf, c->data, (size_t)c->len);
    if (kind == 2) {
        len = 1 + (int)(rnd(in) % (unsigned)(c->len - 1));
        lcm_publish(lcm, c->chan, buf, (unsigned)len);
        in->truncated++;
    } else if (kind == 3) {
        buf[8] = 0x7f; /* header.version, big-endian int16 right after the hash */
        lcm_publish(lcm, c->chan, buf, (unsigned)c->len);
        in->bad_version++;
    } else {
        lcm_publish(lcm, c->chan, buf, (unsigned)c->len);
        in->replayed++;
        in->replay_from[genuine(NULL, buf, c->len)]++;
    }
}

static int publish_truth(lcm_t *lcm, const gadpp_scenario *s, int64_t t_us, int64_t seq,
                         int64_t boot)
{
    gadpp_ground_truth_t g;
    gadpp_obstacle_t obs[256];
    double vx[256][GADPP_SCN_MAX_VERTICES], vy[256][GADPP_SCN_MAX_VERTICES];
    double t = (double)t_us / 1e6;
    int i, n = 0;
    memset(&g, 0, sizeof g);
    g.hdr.version = GADPP_HEADER_T_VERSION;
    g.hdr.sender = GADPP_SENDER_WORLD;
    g.hdr.seq = seq;
    g.hdr.utime = t_us;
    g.hdr.boot_id = boot;
    for (i = 0; i < s->n_obstacles && n < 256; i++) {
        const gadpp_scn_obstacle *o = &s->obstacles[i];
        gadpp_obstacle_t *b = &obs[n];
        int k;
        memset(b, 0, sizeof *b);
        if (!gadpp_scn_obstacle_at(o, t, &b->x, &b->y, &b->vx, &b->vy))
            continue;
        b->id = o->id;
        b->shape = (int8_t)o->shape;
        b->radius = o->radius;
        b->n_vertices = (int16_t)(o->shape ? o->n_vertices : 0);
        for (k = 0; k < b->n_vertices; k++) {
            vx[n][k] = o->vertices[k].x;
            vy[n][k] = o->vertices[k].y;
        }
        b->vertex_x = vx[n];
        b->vertex_y = vy[n];
        n++;
    }
    g.n_obstacles = (int16_t)n;
    g.obstacles = obs;
    return gadpp_ground_truth_t_publish(lcm, GADPP_CHAN_TRUTH, &g);
}

static int wait_until(lcm_t *lcm, const gadpp_simclock *clk, int64_t t_us)
{
    int fd = lcm_get_fileno(lcm);
    while (!stop_flag) {
        int64_t left = t_us - gadpp_simclock_now_us(clk), wall;
        struct timeval tv;
        fd_set fds;
        if (left <= 0)
            return 0;
        wall = gadpp_simclock_wall_for(clk, left);
        tv.tv_sec = (time_t)(wall / 1000000);
        tv.tv_usec = (suseconds_t)(wall % 1000000);
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        if (select(fd + 1, &fds, NULL, NULL, &tv) > 0 && lcm_handle(lcm) < 0)
            return -1;
    }
    return 0;
}

static const char help[] =
    "gadpp-truth-script - publishes a scenario's ground truth (and garbage) on LCM (test actor)\n"
    "usage: gadpp-truth-script --scenario FILE [--lcm-url URL] [--rate-hz H] [--duration S]\n"
    "                          [--garbage-hz G] [--garbage-from S] [--stats FILE]\n"
    "  --scenario FILE    the obstacles' motion\n"
    "  --rate-hz H        truth messages per second, > 0 [50]\n"
    "  --duration S       stop after S seconds [the scenario's]\n"
    "  --garbage-hz G     also send G malformed datagrams per second from --garbage-from S [1]\n"
    "  --stats FILE       what was sent\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--scenario", 1}, {"--lcm-url", 1}, {"--stats", 1}, {"--rate-hz", 1}, {"--duration", 1}, {"--garbage-hz", 1}, {"--garbage-from", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *scn = NULL, *url = NULL, *stats = NULL;
    double rate = 50, duration = -1, ghz = 0, gfrom = 1;
    gadpp_simclock clk;
    gadpp_scenario s;
    static injector in;
    char err[512];
    lcm_t *lcm;
    int64_t t, next_truth, next_garbage, end, seq = 0, boot;
    long k = 0;
    int i, pr;
    const char *a, *v;
    gadpp_cli cli;

    gadpp_cli_begin(&cli, "gadpp-truth-script", help, opts, 0, argc, argv);
    while ((pr = gadpp_cli_next(&cli, &a, &v)) > 0) {
        double *num = NULL;
        if (!strcmp(a, "--scenario")) scn = v;
        else if (!strcmp(a, "--lcm-url")) url = v;
        else if (!strcmp(a, "--stats")) stats = v;
        else if (!strcmp(a, "--rate-hz")) num = &rate;
        else if (!strcmp(a, "--duration")) num = &duration;
        else if (!strcmp(a, "--garbage-hz")) num = &ghz;
        else num = &gfrom;   /* --garbage-from */
        if (num && gadpp_cli_number("gadpp-truth-script", a, v, 0, 999999, num) < 0)
            return 2;
    }
    if (pr < 0)
        return cli.status;
    if (!scn || rate <= 0) {
        fprintf(stderr, "gadpp-truth-script: --scenario FILE is required, --rate-hz must be > 0\n");
        return 2;
    }
    if (gadpp_simclock_from_env(&clk, err, sizeof err) < 0 ||
        gadpp_scenario_load(scn, &s, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-truth-script: %s\n", err);
        return 2;
    }
    if (duration < 0)
        duration = s.duration;
    if (!(lcm = lcm_create(url ? url : GADPP_LCM_URL_DEFAULT))) {
        fprintf(stderr, "gadpp-truth-script: lcm_create failed (multicast route on lo?)\n");
        gadpp_scenario_free(&s);
        return 1;
    }
    if (ghz > 0) {
        lcm_subscription_t *a = lcm_subscribe(lcm, GADPP_CHAN_REPORT, on_capture, &in);
        lcm_subscription_t *b = lcm_subscribe(lcm, GADPP_CHAN_HEARTBEAT, on_capture, &in);
        lcm_subscription_set_queue_capacity(a, 4096);
        lcm_subscription_set_queue_capacity(b, 4096);
    }
    gadpp_cli_catch_stop(on_signal);

    in.rng = 12345;
    boot = gadpp_wall_us();
    t = gadpp_simclock_now_us(&clk);
    end = (int64_t)(duration * 1e6);
    /* the script starts at sim time 0: before it, "hidden from 0" would not
     * hold yet, and the field would see obstacles that are not there */
    next_truth = t > 0 ? t : 0;
    next_garbage = ghz > 0 ? (int64_t)(gfrom * 1e6) : INT64_MAX;
    while (!stop_flag && t < end) {
        int64_t next = next_truth < next_garbage ? next_truth : next_garbage;
        if (wait_until(lcm, &clk, next) < 0)
            break;
        t = gadpp_simclock_now_us(&clk);
        if (t >= next_truth) {
            publish_truth(lcm, &s, t, ++seq, boot);
            next_truth += (int64_t)(1e6 / rate);
            if (next_truth < t)
                next_truth = t; /* fell behind: do not burst to catch up */
        }
        if (t >= next_garbage) {
            inject(lcm, &in, k++);
            next_garbage += (int64_t)(1e6 / ghz);
        }
    }
    fprintf(stderr, "gadpp-truth-script: %lld truth messages; injected random=%ld short=%ld "
                    "truncated=%ld version=%ld replay=%ld\n", (long long)seq, in.random_bytes,
            in.short_hash, in.truncated, in.bad_version, in.replayed);
    if (in.heard_bad)
        fprintf(stderr, "gadpp-truth-script: %ld frames heard on %s/%s not captured, not one "
                "well-formed message (first: %s)\n", in.heard_bad, GADPP_CHAN_REPORT,
                GADPP_CHAN_HEARTBEAT, in.heard_bad_why);
    if (stats) {
        FILE *f = fopen(stats, "w");
        if (f) {
            fprintf(f, "truth=%lld\nrandom=%ld\nshort=%ld\ntruncated=%ld\nversion=%ld\nreplay=%ld\n"
                       "malformed=%ld\nheard_malformed=%ld\n", (long long)seq, in.random_bytes,
                    in.short_hash, in.truncated, in.bad_version, in.replayed,
                    in.random_bytes + in.short_hash + in.truncated, in.heard_bad);
            for (i = 1; i < 1000; i++)
                if (in.replay_from[i])
                    fprintf(f, "replay_from_%d=%ld\n", i, in.replay_from[i]);
            fclose(f);
        }
    }
    lcm_destroy(lcm);
    gadpp_scenario_free(&s);
    return 0;
}
