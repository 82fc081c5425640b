/*
 * inject.c - gadpp-inject: a hostile participant on a run's LCM network,
 * for tests/sim/reliability_inject.sh. It listens to every GADPP channel,
 * keeps the latest genuine messages, and publishes on every channel, in
 * turn:
 *   malformed  random bytes, half of them behind the channel's correct LCM
 *              type hash so that they get past the first check;
 *   truncated  a genuine message cut short;
 *   replayed   a genuine message heard earlier (the oldest kept of the last
 *              64, at least --replay-age seconds old when there is one),
 *              verbatim: its MAC is valid, only sequence tracking can refuse it;
 *   spoofed    a genuine message with its seq raised by 1000 and its utime
 *              by 1 us, so that it looks newer and still decodes; its MAC
 *              no longer matches (only on --spoof channels: those the
 *              receivers authenticate).
 * GADPP_TRUTH gets malformed and truncated messages only: it stands for the
 * physics the sensors see, not for radio traffic anyone could record.
 *
 *   gadpp-inject [--lcm-url URL] [--duration S] [--rate HZ] [--seed N]
 *                [--replay-age S] [--spoof CH,CH,...] [--summary FILE]
 *
 * The summary has one line per channel and kind, "CHANNEL KIND COUNT",
 * "CHANNEL spoofed_cluster_C COUNT" for the spoofed reports and heartbeats
 * of cluster C, and "captured CHANNEL COUNT" for what it heard. Exit 0, or 2 on bad usage.
 */
#include <lcm/lcm.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gadpp/auth.h>
#include <gadpp_host/cli.h>
#include <gadpp_msgs/channels.h>

#include "gadpp_alert_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_path_t.h"
#include "gadpp_report_t.h"
#include "gadpp_robot_state_t.h"

#define N_CHAN 6
#define RING 64
#define MSG_MAX 65536
#define SENT_RING 256
#define SPOOF_CLUSTERS 64
/* report_t's and heartbeat_t's cluster_id (gadpp_host/keyring.h) */
#define CLUSTER_OFFSET 58

enum { K_MALFORMED, K_TRUNCATED, K_REPLAYED, K_SPOOFED, N_KIND };
static const char *const kind_name[N_KIND] = { "malformed", "truncated", "replayed", "spoofed" };

typedef struct captured {
    double t;
    int len;
    uint8_t *buf;
} captured;

typedef struct channel {
    const char *name;
    int64_t hash;
    int spoof;              /* receivers authenticate it */
    int replay;             /* not GADPP_TRUTH */
    long captured;
    int head;               /* next slot of the ring */
    captured ring[RING];
    long sent[N_KIND];
    long spoofed_cluster[SPOOF_CLUSTERS];   /* REPORT, HEARTBEAT: spoofs by cluster_id */
    int next_kind;
    uint64_t sent_fp[SENT_RING];    /* fingerprints of what we sent last */
    int sent_head;
} channel;

static channel chans[N_CHAN];
static volatile sig_atomic_t stop;
static uint64_t rng_state = 88172645463325252ull;

static uint64_t rnd(void)
{
    /* xorshift64: reproducible with --seed, no libc rand() state. */
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec / 1e9;
}

static void on_signal(int sig)
{
    (void)sig;
    stop = 1;
}

/* FNV-1a of a message: how the injector recognises its own messages when
 * multicast loops them back, so that only genuine traffic is kept. */
static uint64_t fingerprint(const uint8_t *buf, int len)
{
    uint64_t h = 1469598103934665603ull;
    int i;
    for (i = 0; i < len; i++)
        h = (h ^ buf[i]) * 1099511628211ull;
    return h ^ (uint64_t)len;
}

static int is_ours_or_kept(const channel *c, const uint8_t *buf, int len)
{
    uint64_t h = fingerprint(buf, len);
    int i;
    for (i = 0; i < SENT_RING; i++)
        if (c->sent_fp[i] == h)
            return 1;
    for (i = 0; i < RING; i++) {
        const captured *k = &c->ring[i];
        if (k->buf && k->len == len && memcmp(k->buf, buf, (size_t)len) == 0)
            return 1;
    }
    return 0;
}

static int decodes(const channel *c, const uint8_t *buf, int len)
{
    /* Decoding through the generated code would leak on truncated input;
     * the type hash and a whole header are enough to tell ours apart. */
    int64_t h = 0;
    int i;
    if (len < GADPP_AUTH_MIN_MSG)
        return 0;
    for (i = 0; i < 8; i++)
        h = (int64_t)((uint64_t)h << 8 | buf[i]);
    return h == c->hash;
}

static void on_message(const lcm_recv_buf_t *rb, const char *channel_name, void *user)
{
    channel *c = user;
    captured *k;
    int len = (int)rb->data_size;
    (void)channel_name;
    if (len <= 0 || len > MSG_MAX || !decodes(c, rb->data, len) || is_ours_or_kept(c, rb->data, len))
        return;
    c->captured++;
    k = &c->ring[c->head];
    c->head = (c->head + 1) % RING;
    free(k->buf);
    k->buf = malloc((size_t)len);
    if (!k->buf) {
        k->len = 0;
        return;
    }
    memcpy(k->buf, rb->data, (size_t)len);
    k->len = len;
    k->t = now_s();
}

/* The newest kept message, or NULL. */
static const captured *newest(const channel *c)
{
    const captured *best = NULL;
    int i;
    for (i = 0; i < RING; i++) {
        const captured *k = &c->ring[i];
        if (k->buf && (!best || k->t > best->t))
            best = k;
    }
    return best;
}

/* For a replay: the newest kept message at least `age` seconds old, else
 * the oldest kept one (busy channels turn the ring over faster than age),
 * NULL when nothing is older than 50 ms (it might not be delivered yet). */
static const captured *old_one(const channel *c, double age)
{
    const captured *best = NULL, *oldest = NULL;
    double t = now_s();
    int i;
    for (i = 0; i < RING; i++) {
        const captured *k = &c->ring[i];
        if (!k->buf)
            continue;
        if (t - k->t >= age && (!best || k->t > best->t))
            best = k;
        if (!oldest || k->t < oldest->t)
            oldest = k;
    }
    if (best)
        return best;
    return oldest && t - oldest->t >= 0.05 ? oldest : NULL;
}

static void add_be64(uint8_t *p, uint64_t d)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; i++)
        v = v << 8 | p[i];
    v += d;
    for (i = 7; i >= 0; i--, v >>= 8)
        p[i] = (uint8_t)v;
}

static int inject_one(lcm_t *lcm, channel *c, int kind, double replay_age)
{
    static uint8_t out[MSG_MAX];
    const captured *k;
    int len, i;
    switch (kind) {
    case K_MALFORMED:
        len = 1 + (int)(rnd() % 300);
        for (i = 0; i < len; i++)
            out[i] = (uint8_t)rnd();
        if (rnd() & 1)
            for (i = 0; i < 8 && i < len; i++)
                out[i] = (uint8_t)((uint64_t)c->hash >> (56 - 8 * i));
        break;
    case K_TRUNCATED:
        if (!(k = newest(c)) || k->len < 2)
            return 0;
        len = 1 + (int)(rnd() % (uint64_t)(k->len - 1));
        memcpy(out, k->buf, (size_t)len);
        break;
    case K_REPLAYED:
        if (!c->replay || !(k = old_one(c, replay_age)))
            return 0;
        len = k->len;
        memcpy(out, k->buf, (size_t)len);
        break;
    default:
        if (!c->spoof || !(k = newest(c)) || k->len < GADPP_AUTH_MIN_MSG)
            return 0;
        len = k->len;
        memcpy(out, k->buf, (size_t)len);
        /* header.seq at offset 14 and utime at 22 (auth.h): the header is
         * all a spoof touches, so the body still parses. */
        add_be64(out + 14, 1000);
        add_be64(out + 22, 1);
        /* Only a node of the same cluster can check a report's or a
         * heartbeat's MAC (the cluster key); the others ignore it as
         * foreign. So the test needs the spoofs per cluster. */
        if ((!strcmp(c->name, GADPP_CHAN_REPORT) || !strcmp(c->name, GADPP_CHAN_HEARTBEAT)) &&
            len >= CLUSTER_OFFSET + 4) {
            uint32_t cl = (uint32_t)out[CLUSTER_OFFSET] << 24 | (uint32_t)out[CLUSTER_OFFSET + 1] << 16 |
                          (uint32_t)out[CLUSTER_OFFSET + 2] << 8 | out[CLUSTER_OFFSET + 3];
            if (cl < SPOOF_CLUSTERS)
                c->spoofed_cluster[cl]++;
        }
        break;
    }
    /* Noted before publishing: the loopback copy may arrive at once. */
    c->sent_fp[c->sent_head] = fingerprint(out, len);
    c->sent_head = (c->sent_head + 1) % SENT_RING;
    if (lcm_publish(lcm, c->name, out, (unsigned)len) != 0)
        return 0;
    c->sent[kind]++;
    return 1;
}

static void init_chan(channel *c, const char *name, int64_t hash, int replay)
{
    memset(c, 0, sizeof *c);
    c->name = name;
    c->hash = hash;
    c->replay = replay;
}

static const char help[] =
    "gadpp-inject - sends malformed, truncated, replayed and spoofed messages (test actor)\n"
    "usage: gadpp-inject [--lcm-url URL] [--duration S] [--rate HZ] [--seed N]\n"
    "                    [--replay-age S] [--spoof CH,CH,...] [--summary FILE]\n"
    "  --duration S      how long to send [10]\n"
    "  --rate HZ         messages per second, <= 1000 [20]\n"
    "  --replay-age S    replay messages heard this long ago [1]\n"
    "  --spoof CH,...    channels to spoof [GADPP_ALERT,GADPP_PATH]\n"
    "  --summary FILE    what was sent and heard\n"
    "  --help, --version\n"
    "exit status: 0, or 2 on bad usage\n";

static const gadpp_cli_opt opts[] = {{"--lcm-url", 1}, {"--summary", 1}, {"--spoof", 1}, {"--duration", 1}, {"--rate", 1}, {"--replay-age", 1}, {"--seed", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *url = GADPP_LCM_URL_DEFAULT, *summary = NULL, *spoof = "GADPP_ALERT,GADPP_PATH";
    double duration = 10, rate = 20, replay_age = 1, t0, next;
    lcm_t *lcm;
    FILE *f;
    int i, r, ch = 0;
    const char *a, *v;
    gadpp_cli cli;
    gadpp_cli_begin(&cli, "gadpp-inject", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        double x;
        if (!strcmp(a, "--lcm-url")) url = v;
        else if (!strcmp(a, "--summary")) summary = v;
        else if (!strcmp(a, "--spoof")) spoof = v;
        else if (gadpp_cli_number("gadpp-inject", a, v, 0, 1e18, &x) < 0) return 2;
        else if (!strcmp(a, "--duration")) duration = x;
        else if (!strcmp(a, "--rate")) rate = x;
        else if (!strcmp(a, "--replay-age")) replay_age = x;
        else rng_state ^= (uint64_t)x * 0x9E3779B97F4A7C15ull;   /* --seed */
    }
    if (r < 0)
        return cli.status;
    if (!(duration > 0) || !(rate > 0) || rate > 1000 || !(replay_age >= 0)) {
        fprintf(stderr, "gadpp-inject: --duration and --rate must be positive (rate <= 1000)\n");
        return 2;
    }
    init_chan(&chans[0], GADPP_CHAN_TRUTH, __gadpp_ground_truth_t_get_hash(), 0);
    init_chan(&chans[1], GADPP_CHAN_REPORT, __gadpp_report_t_get_hash(), 1);
    init_chan(&chans[2], GADPP_CHAN_HEARTBEAT, __gadpp_heartbeat_t_get_hash(), 1);
    init_chan(&chans[3], GADPP_CHAN_ALERT, __gadpp_alert_t_get_hash(), 1);
    init_chan(&chans[4], GADPP_CHAN_ROBOT_STATE, __gadpp_robot_state_t_get_hash(), 1);
    init_chan(&chans[5], GADPP_CHAN_PATH, __gadpp_path_t_get_hash(), 1);
    for (i = 0; i < N_CHAN; i++) {
        /* a whole name in the comma list, not a prefix of one */
        const char *p = spoof;
        size_t n = strlen(chans[i].name);
        while ((p = strstr(p, chans[i].name)) != NULL) {
            if ((p == spoof || p[-1] == ',') && (p[n] == ',' || p[n] == '\0'))
                chans[i].spoof = 1;
            p += n;
        }
    }
    signal(SIGTERM, on_signal);
    signal(SIGINT, on_signal);
    if (!(lcm = lcm_create(url))) {
        fprintf(stderr, "gadpp-inject: cannot start LCM on %s\n", url);
        return 1;
    }
    for (i = 0; i < N_CHAN; i++) {
        lcm_subscription_t *s = lcm_subscribe(lcm, chans[i].name, on_message, &chans[i]);
        if (s)
            lcm_subscription_set_queue_capacity(s, 0);
    }
    t0 = next = now_s();
    while (!stop && now_s() - t0 < duration) {
        double wait = next - now_s();
        if (wait > 0) {
            lcm_handle_timeout(lcm, (int)(wait * 1000) + 1);
            continue;
        }
        /* One message per tick, channels in turn, each channel's kinds in
         * turn (skipping kinds that do not apply or have nothing to use). */
        {
            channel *c = &chans[ch];
            int tries;
            for (tries = 0; tries < N_KIND; tries++) {
                int kind = c->next_kind;
                c->next_kind = (c->next_kind + 1) % N_KIND;
                if (inject_one(lcm, c, kind, replay_age))
                    break;
            }
            ch = (ch + 1) % N_CHAN;
        }
        next += 1.0 / rate;
    }
    f = summary ? fopen(summary, "w") : stdout;
    if (!f) {
        perror(summary);
        f = stdout;
    }
    for (i = 0; i < N_CHAN; i++) {
        int k;
        fprintf(f, "captured %s %ld\n", chans[i].name, chans[i].captured);
        for (k = 0; k < N_KIND; k++)
            fprintf(f, "%s %s %ld\n", chans[i].name, kind_name[k], chans[i].sent[k]);
        for (k = 0; k < SPOOF_CLUSTERS; k++)
            if (chans[i].spoofed_cluster[k])
                fprintf(f, "%s spoofed_cluster_%d %ld\n", chans[i].name, k, chans[i].spoofed_cluster[k]);
    }
    if (f != stdout)
        fclose(f);
    for (i = 0; i < N_CHAN; i++) {
        int k;
        for (k = 0; k < RING; k++)
            free(chans[i].ring[k].buf);
    }
    lcm_destroy(lcm);
    return 0;
}
