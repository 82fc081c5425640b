/*
 * bs_m4link.c - the host end of the link to the M4 planner (see bs_m4link.h).
 */
#define _POSIX_C_SOURCE 200809L
#include "bs_m4link.h"

#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <gadpp/error.h>
#include <gadpp_host/simclock.h>
#include <gadpp_host/stats.h>

#include "bs_link.h"

/* The link's buffers: a request holds a whole field, run-length coded. */
#define TX_MAX (4u << 20)
#define RX_MAX (64u << 10)
static uint8_t link_tx[TX_MAX];
static uint8_t link_rx[RX_MAX];
static bs_link_decoder link_dec;

static const char *const ERR_NAMES[BS_M4_N_ERR] = {"ok", "timeout", "closed", "refused",
                                                   "bad_reply", "too_big"};

const char *bs_m4_err_name(bs_m4_err e)
{
    return e >= 0 && e < BS_M4_N_ERR ? ERR_NAMES[e] : "unknown";
}

/* Bytes read but not yet fed: a read may end past a frame's end. */
static uint8_t pend[4096];
static size_t pend_n, pend_i;

/* Reads and decodes until a frame arrives or the deadline passes. Returns
 * 1 with the frame in link_dec, 0 on timeout, -1 when the socket closed. */
static int next_frame(bs_m4link *l, int64_t deadline_us)
{
    for (;;) {
        struct pollfd pfd;
        int64_t left;
        ssize_t n;
        while (pend_i < pend_n) {
            uint32_t crc_before = link_dec.crc_errors;
            int done = bs_link_feed(&link_dec, pend[pend_i++]);
            if (link_dec.crc_errors != crc_before)
                l->crc_errors++;
            if (done)
                return 1;
        }
        left = deadline_us - gadpp_mono_us();
        if (left <= 0)
            return 0;
        pfd.fd = l->fd;
        pfd.events = POLLIN;
        pfd.revents = 0;
        if (poll(&pfd, 1, (int)(left / 1000 + 1)) < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        if (!(pfd.revents & (POLLIN | POLLHUP | POLLERR)))
            continue;
        n = read(l->fd, pend, sizeof pend);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return -1;
        pend_n = (size_t)n;
        pend_i = 0;
    }
}

int bs_m4link_open(bs_m4link *l, const char *path, double wait_s, double timeout_s, char *err,
                   size_t errlen)
{
    struct sockaddr_un a;
    int64_t until = gadpp_mono_us() + (int64_t)(wait_s * 1e6);
    memset(l, 0, sizeof *l);
    l->fd = -1;
    l->timeout_s = timeout_s > 0 ? timeout_s : 10.0;
    if (!path || strlen(path) >= sizeof a.sun_path) {
        snprintf(err, errlen, "--m4-planner: socket path missing or longer than %zu bytes",
                 sizeof a.sun_path - 1);
        return -1;
    }
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    strcpy(a.sun_path, path);
    for (;;) {
        int fd = socket(AF_UNIX, SOCK_STREAM, 0);
        if (fd < 0) {
            snprintf(err, errlen, "--m4-planner %s: socket: %s", path, strerror(errno));
            return -1;
        }
        if (connect(fd, (struct sockaddr *)&a, sizeof a) == 0) {
            l->fd = fd;
            break;
        }
        close(fd);
        if (gadpp_mono_us() >= until) {
            snprintf(err, errlen, "--m4-planner %s: no QEMU serial socket there after %.0f s: %s",
                     path, wait_s, strerror(errno));
            return -1;
        }
        {
            struct timespec ts = {0, 50 * 1000 * 1000};
            nanosleep(&ts, NULL);
        }
    }
    bs_link_decoder_init(&link_dec, link_rx, sizeof link_rx);
    pend_n = pend_i = 0;
    /* The board's ready frame says it booted and speaks this version. */
    for (;;) {
        uint32_t version, cells;
        int got = next_frame(l, until > gadpp_mono_us() + 5000000 ? until : gadpp_mono_us() + 5000000);
        if (got <= 0) {
            snprintf(err, errlen, "--m4-planner %s: %s before the board said it was ready", path,
                     got < 0 ? "the socket closed" : "no ready frame within the wait");
            bs_m4link_close(l);
            return -1;
        }
        if (link_dec.tag != BS_LINK_TAG_READY)
            continue;
        if (bs_link_decode_pair(link_dec.buf, link_dec.len, &version, &cells) != 0
            || version != BS_LINK_VERSION) {
            snprintf(err, errlen, "--m4-planner %s: the board speaks link version %lu, not %u", path,
                     (unsigned long)version, (unsigned)BS_LINK_VERSION);
            bs_m4link_close(l);
            return -1;
        }
        return 0;
    }
}

static bs_m4_err failed(bs_m4link *l, bs_m4_err e, char *err, size_t errlen, const char *what)
{
    l->by_err[e]++;
    snprintf(err, errlen, "M4 planner, request %lu: %s (%s)", (unsigned long)l->seq, what,
             bs_m4_err_name(e));
    if (e == BS_M4_CLOSED)
        bs_m4link_close(l);
    return e;
}

bs_m4_err bs_m4link_plan(bs_m4link *l, int replan, const gadpp_planner_config *cfg,
                         const gadpp_field *f, gadpp_pose pose, gadpp_vec2 goal,
                         const gadpp_plan_result *prev, gadpp_plan_result *res, int *rc,
                         char *err, size_t errlen)
{
    static gadpp_plan_result got;
    int64_t deadline;
    size_t off = 0;
    int n;
    l->requests++;
    l->seq++;
    if (l->fd < 0)
        return failed(l, BS_M4_CLOSED, err, errlen, "the link is closed");
    n = bs_link_encode_request(link_tx, sizeof link_tx, l->seq, replan, cfg, f, pose, goal, prev);
    if (n < 0)
        return failed(l, BS_M4_TOO_BIG, err, errlen, gadpp_strerror(n));
    while (off < (size_t)n) {
        ssize_t w = send(l->fd, link_tx + off, (size_t)n - off, MSG_NOSIGNAL);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return failed(l, BS_M4_CLOSED, err, errlen, strerror(errno));
        off += (size_t)w;
    }
    deadline = gadpp_mono_us() + (int64_t)(l->timeout_s * 1e6);
    for (;;) {
        bs_link_reply rp;
        int got_frame = next_frame(l, deadline);
        if (got_frame < 0)
            return failed(l, BS_M4_CLOSED, err, errlen, "the QEMU serial socket closed");
        if (got_frame == 0)
            return failed(l, BS_M4_TIMEOUT, err, errlen,
                          l->crc_errors ? "no valid reply in time (replies with a bad CRC seen)"
                                        : "no reply in time");
        if (link_dec.tag == BS_LINK_TAG_ERROR) {
            uint32_t seq, code;
            if (bs_link_decode_pair(link_dec.buf, link_dec.len, &seq, &code) == 0
                && seq != l->seq && seq != 0)
                continue; /* an old request's answer */
            snprintf(err, errlen, "M4 planner, request %lu: refused by the board: %s",
                     (unsigned long)l->seq, gadpp_strerror((int)(int32_t)code));
            l->by_err[BS_M4_REFUSED]++;
            return BS_M4_REFUSED;
        }
        if (link_dec.tag != BS_LINK_TAG_REPLY)
            continue;
        if (bs_link_decode_reply(link_dec.buf, link_dec.len, &rp, &got) != 0)
            return failed(l, BS_M4_BAD_REPLY, err, errlen, "a reply that does not decode");
        if (rp.seq != l->seq)
            continue; /* the late answer to a request that timed out */
        *res = got;
        *rc = (int)rp.rc;
        l->answered++;
        if (l->n_insns < BS_M4_MAX_SAMPLES)
            l->insns[l->n_insns++] = (double)rp.insns;
        if (rp.stack > l->max_stack)
            l->max_stack = rp.stack;
        return BS_M4_OK;
    }
}

static void write_dist(FILE *f, const char *name, const double *v, int n, double scale)
{
    static double s[BS_M4_MAX_SAMPLES];
    double sum = 0;
    for (int i = 0; i < n; i++) {
        s[i] = v[i] * scale;
        sum += s[i];
    }
    gadpp_stats_sort(s, n);
    if (n == 0) {
        fprintf(f, "\"%s\": {\"n\": 0}", name);
        return;
    }
    fprintf(f, "\"%s\": {\"n\": %d, \"median\": %.3f, \"p95\": %.3f, \"max\": %.3f, \"mean\": %.3f}",
            name, n, gadpp_stats_median(s, n), gadpp_stats_rank(s, n, 0.95), s[n - 1], sum / n);
}

void bs_m4link_write_summary(const bs_m4link *l, FILE *f)
{
    long fallbacks = 0;
    for (int e = 1; e < BS_M4_N_ERR; e++)
        fallbacks += l->by_err[e];
    fprintf(f, "  \"m4\": {\"requests\": %ld, \"answered\": %ld, \"fallbacks\": %ld, "
            "\"fallback_by\": {", l->requests, l->answered, fallbacks);
    for (int e = 1; e < BS_M4_N_ERR; e++)
        fprintf(f, "%s\"%s\": %ld", e > 1 ? ", " : "", bs_m4_err_name((bs_m4_err)e), l->by_err[e]);
    fprintf(f, "}, \"crc_errors\": %ld, \"max_stack_bytes\": %lu,\n    ", l->crc_errors,
            (unsigned long)l->max_stack);
    write_dist(f, "insns", l->insns, l->n_insns, 1.0);
    fprintf(f, ",\n    ");
    /* One instruction a cycle at 168 MHz: the figure bench-mcu uses. */
    write_dist(f, "emulated_ms_168mhz", l->insns, l->n_insns, 1e3 / 168e6);
    fprintf(f, "}");
}

void bs_m4link_close(bs_m4link *l)
{
    if (l->fd >= 0)
        close(l->fd);
    l->fd = -1;
}
