/*
 * gadpp-netem - netem's loss, delay, jitter and duplication in user space,
 * for kernels built without sch_netem. An iptables rule hands the packets
 * to NFQUEUE; this process decides each one's fate (impair.c), gives the
 * verdict ACCEPT when its delay has passed (or DROP), and sends duplicates
 * through a raw socket with a mark the rule skips. Only ever run it inside
 * a private network namespace (the fault scripts do):
 *
 *   iptables -A OUTPUT -p udp --dport 7667 -m mark ! --mark 0x4744 \
 *            -j NFQUEUE --queue-num 0 --queue-bypass
 *   gadpp-netem [--queue N] [--loss P] [--delay MS] [--jitter MS]
 *               [--duplicate P] [--seed S]
 *
 * Probabilities are fractions (0.2 = 20 %). Prints "gadpp-netem: ready" once
 * the queue is bound, and its counts on SIGTERM/SIGINT, after releasing
 * every packet it still holds. With --queue-bypass in the rule, traffic
 * flows unimpaired once the process is gone.
 */
/* SO_MARK is Linux's, outside POSIX. */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <arpa/inet.h>
#include <linux/netfilter.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <libnetfilter_queue/libnetfilter_queue.h>

#include <gadpp_host/cli.h>

#include "impair.h"

/* The mark the iptables rule skips, so duplicates are not queued again. */
#define NETEM_MARK 0x4744
#define NETEM_MAX_PENDING 8192

typedef struct pending {
    int64_t due_us;
    uint32_t id;            /* packet id of an original, for its verdict */
    unsigned char *copy;    /* a duplicate's bytes (owned), NULL for an original */
    int len;
} pending;

typedef struct netem {
    soak_impair im;
    struct nfq_q_handle *qh;
    int raw;                /* raw IPv4 socket for duplicates */
    pending heap[NETEM_MAX_PENDING];
    int n;
    long overflow, send_errors, verdict_errors, recv_errors;
} netem;

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { g_stop = sig; }

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void heap_push(netem *ne, pending p)
{
    int i = ne->n++;
    while (i > 0) {
        int up = (i - 1) / 2;
        if (ne->heap[up].due_us <= p.due_us)
            break;
        ne->heap[i] = ne->heap[up];
        i = up;
    }
    ne->heap[i] = p;
}

static pending heap_pop(netem *ne)
{
    pending top = ne->heap[0], last = ne->heap[--ne->n];
    int i = 0;
    for (;;) {
        int c = 2 * i + 1;
        if (c >= ne->n)
            break;
        if (c + 1 < ne->n && ne->heap[c + 1].due_us < ne->heap[c].due_us)
            c++;
        if (last.due_us <= ne->heap[c].due_us)
            break;
        ne->heap[i] = ne->heap[c];
        i = c;
    }
    if (ne->n > 0)
        ne->heap[i] = last;
    return top;
}

/* Sends a duplicate as the same IPv4 datagram. The UDP checksum is cleared
 * (legal for IPv4) because the queued copy may carry a partial one. */
static void send_copy(netem *ne, unsigned char *pkt, int len)
{
    struct sockaddr_in to;
    int ihl;
    if (len < 20 || (pkt[0] >> 4) != 4)
        return;
    ihl = (pkt[0] & 15) * 4;
    if (pkt[9] == IPPROTO_UDP && len >= ihl + 8)
        pkt[ihl + 6] = pkt[ihl + 7] = 0;
    memset(&to, 0, sizeof to);
    to.sin_family = AF_INET;
    memcpy(&to.sin_addr, pkt + 16, 4);
    if (sendto(ne->raw, pkt, (size_t)len, 0, (struct sockaddr *)&to, sizeof to) != len)
        ne->send_errors++;
}

static void release(netem *ne, pending *p)
{
    if (p->copy) {
        send_copy(ne, p->copy, p->len);
        free(p->copy);
    } else if (nfq_set_verdict(ne->qh, p->id, NF_ACCEPT, 0, NULL) < 0) {
        ne->verdict_errors++;
    }
}

static int on_packet(struct nfq_q_handle *qh, struct nfgenmsg *msg, struct nfq_data *nfa,
                     void *ctx)
{
    netem *ne = ctx;
    struct nfqnl_msg_packet_hdr *ph = nfq_get_msg_packet_hdr(nfa);
    unsigned char *data = NULL;
    int len = nfq_get_payload(nfa, &data);
    int64_t now = mono_us();
    soak_impair_fate f;
    uint32_t id;
    int k;
    (void)msg;
    if (!ph)
        return 0;
    id = ntohl(ph->packet_id);
    f = soak_impair_next(&ne->im);
    if (f.copies == 0)
        return nfq_set_verdict(qh, id, NF_DROP, 0, NULL);
    for (k = 0; k < f.copies; k++) {
        pending p = {now + f.after_us[k], id, NULL, 0};
        if (k == 1) {
            if (len <= 0 || !(p.copy = malloc((size_t)len)))
                continue;
            memcpy(p.copy, data, (size_t)len);
            p.len = len;
        }
        if (f.after_us[k] <= 0 || ne->n == NETEM_MAX_PENDING) {
            /* Nothing to wait for, or no room: out at once. */
            ne->overflow += f.after_us[k] > 0;
            release(ne, &p);
            continue;
        }
        heap_push(ne, p);
    }
    return 0;
}

static int parse_num(const char *opt, const char *v, double lo, double hi, double *out)
{
    return gadpp_cli_number("gadpp-netem", opt, v, lo, hi, out);
}

static const char help[] =
    "gadpp-netem - loses, delays and duplicates datagrams of an NFQUEUE (netem substitute)\n"
    "usage: gadpp-netem [--queue N] [--loss P] [--delay MS] [--jitter MS]\n"
    "                   [--duplicate P] [--seed S]   (P in [0, 1])\n"
    "  --queue N       the NFQUEUE number [0]\n"
    "  --loss P        drop probability\n"
    "  --duplicate P   duplication probability\n"
    "  --delay MS, --jitter MS   delay and its spread, milliseconds\n"
    "  --seed S        random seed [1]\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--queue", 1}, {"--loss", 1}, {"--duplicate", 1}, {"--delay", 1}, {"--jitter", 1}, {"--seed", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    static netem ne;
    soak_impair_config cfg = {0, 0, 0, 0, 1};
    double queue = 0, seed = 1;
    struct nfq_handle *h = NULL;
    char err[200];
    static char buf[65536 + 4096] __attribute__((aligned));
    int fd, rc = 1, one = 1, mark = NETEM_MARK, pr;
    const char *a, *v;
    gadpp_cli cli;

    gadpp_cli_begin(&cli, "gadpp-netem", help, opts, 0, argc, argv);
    while ((pr = gadpp_cli_next(&cli, &a, &v)) > 0) {
        int r;
        if (!strcmp(a, "--queue")) r = parse_num(a, v, 0, 65535, &queue);
        else if (!strcmp(a, "--loss")) r = parse_num(a, v, 0, 1, &cfg.loss);
        else if (!strcmp(a, "--duplicate")) r = parse_num(a, v, 0, 1, &cfg.duplicate);
        else if (!strcmp(a, "--delay")) r = parse_num(a, v, 0, 10000, &cfg.delay_ms);
        else if (!strcmp(a, "--jitter")) r = parse_num(a, v, 0, 10000, &cfg.jitter_ms);
        else r = parse_num(a, v, 0, 4294967295.0, &seed);   /* --seed */
        if (r)
            return 2;
    }
    if (pr < 0)
        return cli.status;
    cfg.seed = (uint64_t)seed;
    if (soak_impair_init(&ne.im, &cfg, err, sizeof err)) {
        fprintf(stderr, "gadpp-netem: %s\n", err);
        return 2;
    }

    gadpp_cli_catch_stop(on_signal);

    ne.raw = socket(AF_INET, SOCK_RAW, IPPROTO_RAW);
    if (ne.raw < 0 || setsockopt(ne.raw, SOL_SOCKET, SO_MARK, &mark, sizeof mark) ||
        setsockopt(ne.raw, IPPROTO_IP, IP_HDRINCL, &one, sizeof one)) {
        perror("gadpp-netem: raw socket with SO_MARK (needs CAP_NET_ADMIN)");
        goto cleanup;
    }
    h = nfq_open();
    if (!h || nfq_bind_pf(h, AF_INET) < 0) {
        perror("gadpp-netem: nfq_open/nfq_bind_pf");
        goto cleanup;
    }
    ne.qh = nfq_create_queue(h, (uint16_t)queue, on_packet, &ne);
    if (!ne.qh || nfq_set_mode(ne.qh, NFQNL_COPY_PACKET, 0xffff) < 0) {
        fprintf(stderr, "gadpp-netem: cannot bind NFQUEUE %d (is another process on it?)\n",
                (int)queue);
        goto cleanup;
    }
    /* A full kernel queue must not become extra loss nobody asked for. */
    nfq_set_queue_maxlen(ne.qh, NETEM_MAX_PENDING);
    nfq_set_queue_flags(ne.qh, NFQA_CFG_F_FAIL_OPEN, NFQA_CFG_F_FAIL_OPEN);
    nfnl_rcvbufsiz(nfq_nfnlh(h), 8 << 20);
    fd = nfq_fd(h);
    printf("gadpp-netem: ready: queue %d, loss %g, delay %g ms +/- %g ms, duplicate %g\n",
           (int)queue, cfg.loss, cfg.delay_ms, cfg.jitter_ms, cfg.duplicate);
    fflush(stdout);

    while (!g_stop) {
        struct pollfd pfd = {fd, POLLIN, 0};
        int timeout = 100;
        int64_t now = mono_us();
        while (ne.n > 0 && ne.heap[0].due_us <= now) {
            pending p = heap_pop(&ne);
            release(&ne, &p);
        }
        if (ne.n > 0) {
            int64_t wait_ms = (ne.heap[0].due_us - now + 999) / 1000;
            timeout = wait_ms < timeout ? (int)wait_ms : timeout;
        }
        if (poll(&pfd, 1, timeout) > 0) {
            ssize_t len = recv(fd, buf, sizeof buf, MSG_DONTWAIT);
            if (len > 0)
                nfq_handle_packet(h, buf, (int)len);
            else if (len < 0 && errno != EAGAIN && errno != EINTR)
                ne.recv_errors++;
            /* ENOBUFS: the kernel's netlink buffer overflowed; fail-open
             * has let those packets through unimpaired, so go on (and
             * count it: many means the impairment did not apply). */
        }
    }
    while (ne.n > 0) {
        pending p = heap_pop(&ne);
        release(&ne, &p);
    }
    if (g_stop)
        printf("gadpp-netem: stopping on signal %d\n", (int)g_stop);
    printf("gadpp-netem: packets %ld, dropped %ld (%.1f %%), duplicated %ld, mean delay %.1f ms,"
           " overflow %ld, send errors %ld, verdict errors %ld, receive errors %ld\n",
           ne.im.packets, ne.im.dropped,
           ne.im.packets ? 100.0 * (double)ne.im.dropped / (double)ne.im.packets : 0.0,
           ne.im.duplicated, ne.im.delayed ? ne.im.delay_sum_ms / (double)ne.im.delayed : 0.0,
           ne.overflow, ne.send_errors, ne.verdict_errors, ne.recv_errors);
    rc = 0;
cleanup:
    if (ne.qh)
        nfq_destroy_queue(ne.qh);
    if (h)
        nfq_close(h);
    if (ne.raw >= 0)
        close(ne.raw);
    return rc;
}
