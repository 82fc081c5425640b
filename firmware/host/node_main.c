/*
 * node_main.c - gadpp-node: one sensor node's firmware as a host process.
 *
 *   gadpp-node --id N --x X --y Y --cluster C [--lcm-url URL] [--scenario FILE]
 *              [--seed S] [--state FILE] [--stats FILE] [--epoch-us US] [--speedup K]
 *              [--key FILE | --insecure]
 *
 * The scenario, when given, supplies the sensing range, period, noise,
 * detection probability and heartbeat period (maps/FORMAT.md). The clock is
 * the shared simulation clock: --epoch-us/--speedup, else GADPP_EPOCH_US /
 * GADPP_SPEEDUP. Runs until SIGINT or SIGTERM, then prints its counters (to
 * stderr, and as key=value lines to --stats FILE). Its key file (--key
 * FILE, else $GADPP_KEY_DIR/node-N.key; gadpp_host/keyfile.h) holds the
 * node's own key and its cluster's, and must name this node and cluster;
 * the firmware signs what it sends and checks what its cluster sends
 * (fw/node.h). Without a key file the node refuses to run unless told
 * --insecure, which its counters then say (insecure=1).
 *
 * Key rotation (gadpp/keysched.h): on SIGHUP the node reads its key file
 * again. A file with the next epoch's keys and a schedule starts the
 * rotation (fw_node_set_next_keys); a file it cannot use (unreadable,
 * malformed, another node's, an older epoch) is refused with a line naming
 * the reason, and the node keeps its keys. Every change of epoch is logged
 * with the reports and heartbeats refused as auth so far.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fw/node.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/scenario.h>
#include "hal_host.h"

static fw_node node; /* static, as on the board: about 40 KB */

static volatile sig_atomic_t g_reload;

static void on_hangup(int sig)
{
    (void)sig;
    g_reload = 1;
}

/* The epochs the node holds: cur, and next while node.rotating. */
typedef struct node_epochs {
    unsigned cur, next;
} node_epochs;

/* Takes the keys of *ks for node `id` of cluster `cluster` into node:
 * at start (start 1: the file's oldest epoch becomes the current one) or on
 * a reload. Returns 0, or -1 with err (the node's keys unchanged). */
static int take_keys(const gadpp_keyset *ks, const fw_identity *id, int start, node_epochs *ep,
                     char *err, size_t errlen)
{
    unsigned e[2], have = ep->next ? ep->next : ep->cur;
    int n = gadpp_keyset_epochs(ks, e), i;
    const uint8_t *kn[2] = {NULL, NULL}, *kc[2] = {NULL, NULL};
    if (n < 1 || n > 2) {
        snprintf(err, errlen, "no key epochs in the file");
        return -1;
    }
    if (gadpp_keyset_find(ks, GADPP_KEY_MASTER, 0)) {
        snprintf(err, errlen, "a master key file, not a node's");
        return -1;
    }
    for (i = 0; i < n; i++) {
        kn[i] = gadpp_keyset_find_epoch(ks, GADPP_KEY_NODE, id->id, e[i]);
        kc[i] = gadpp_keyset_find_epoch(ks, GADPP_KEY_CLUSTER, id->cluster, e[i]);
        if (!kn[i] || !kc[i]) {
            snprintf(err, errlen, "not this node's key file (needs the keys of node %d and "
                     "cluster %d, epoch %u: gadpp-keygen --node %d --cluster %d)", id->id,
                     id->cluster, e[i], id->id, id->cluster);
            return -1;
        }
    }
    if (start) {
        if (fw_node_set_keys(&node, kn[0], kc[0]) < 0 ||
            (n == 2 && fw_node_set_next_keys(&node, kn[1], kc[1], &ks->schedule) < 0)) {
            snprintf(err, errlen, "the keys were rejected");
            return -1;
        }
        ep->cur = e[0];
        ep->next = n == 2 ? e[1] : 0;
        return 0;
    }
    if (e[n - 1] < have) {
        snprintf(err, errlen, "its newest key epoch %u is older than epoch %u in use: a reload "
                 "never goes back", e[n - 1], have);
        return -1;
    }
    if (n == 2) {
        if (e[0] != ep->cur) {
            snprintf(err, errlen, "a rotation from epoch %u, but this node is at epoch %u", e[0],
                     ep->cur);
            return -1;
        }
        if (fw_node_set_next_keys(&node, kn[1], kc[1], &ks->schedule) < 0) {
            snprintf(err, errlen, "the next epoch's keys or schedule were rejected");
            return -1;
        }
        ep->next = e[1];
        return 0;
    }
    if (e[0] == ep->cur && !ep->next)
        return 0;           /* the same keys again */
    /* One newer epoch alone: the switch without an overlap (an operator's
     * choice, e.g. a key known to have leaked). */
    if (fw_node_set_keys(&node, kn[0], kc[0]) < 0) {
        snprintf(err, errlen, "the keys were rejected");
        return -1;
    }
    ep->cur = e[0];
    ep->next = 0;
    return 0;
}

static void say_epochs(const fw_identity *id, const node_epochs *ep, const char *what)
{
    if (node.rotating)
        fprintf(stderr, "gadpp-node %d: keys: %s: epochs %u -> %u (accept from %.1f s, sign from "
                "%.1f s, old until %.1f s)\n", id->id, what, ep->cur, ep->next,
                (double)node.schedule.accept_from_us / 1e6,
                (double)node.schedule.sign_from_us / 1e6,
                (double)node.schedule.old_until_us / 1e6);
    else
        fprintf(stderr, "gadpp-node %d: keys: %s: epoch %u\n", id->id, what, ep->cur);
}

/* SIGHUP: the key file again (take_keys). */
static void reload_keys(const char *path, const fw_identity *id, node_epochs *ep)
{
    gadpp_keyset ks;
    char err[600];
    if (gadpp_keyset_load(path, &ks, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-node %d: keys: reload refused, keeping epoch %u: %s\n", id->id,
                ep->cur, err);
        return;
    }
    if (take_keys(&ks, id, 0, ep, err, sizeof err) < 0)
        fprintf(stderr, "gadpp-node %d: keys: reload of %s refused, keeping epoch %u: %s\n",
                id->id, path, ep->cur, err);
    else
        say_epochs(id, ep, "reloaded");
    gadpp_keyset_wipe(&ks);
}

/* fw_node_run, with a look at SIGHUP and at the end of an overlap between
 * steps. */
static int run(const char *key_path, const fw_identity *id, node_epochs *ep, fw_hal *hal)
{
    int rc;
    while (!hal->should_stop(hal->ctx)) {
        if (g_reload) {
            g_reload = 0;
            if (key_path)
                reload_keys(key_path, id, ep);
        }
        if ((rc = fw_node_step(&node)) < 0)
            return rc;
        if (ep->next && !node.rotating) {
            ep->cur = ep->next;
            ep->next = 0;
            fprintf(stderr, "gadpp-node %d: keys: t=%.2f the old epoch is no longer accepted, "
                    "epoch %u alone; refused as auth so far: %lu\n", id->id,
                    (double)hal->now_us(hal->ctx) / 1e6, ep->cur,
                    (unsigned long)node.stats.rx_auth_failed);
        }
    }
    return 0;
}

static const char help[] =
    "gadpp-node - one sensor node (or cluster head) of the field, on LCM\n"
    "usage: gadpp-node --id N --x X --y Y --cluster C [--lcm-url URL] [--scenario FILE]\n"
    "                  [--seed S] [--state FILE] [--stats FILE] [--epoch-us US] [--speedup K]\n"
    "                  [--key FILE | --insecure]\n"
    "  --id N            node id, 1..999\n"
    "  --x X, --y Y      position, metres\n"
    "  --cluster C       cluster id (the head is the cluster's node with the head role)\n"
    "  --scenario FILE   the obstacles the node senses\n"
    "  --state FILE      persistent config (\"flash\": boot_count)\n"
    "  --stats FILE      counters written at exit\n"
    "  --epoch-us US, --speedup K   the shared simulation clock\n"
    "  --key FILE        the node's key file (gadpp-keygen --node) [$GADPP_KEY_DIR/node-N.key]\n"
    "  --insecure        run without keys: nothing signed, nothing checked\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--id", 1}, {"--cluster", 1}, {"--x", 1}, {"--y", 1}, {"--seed", 1}, {"--epoch-us", 1}, {"--speedup", 1}, {"--lcm-url", 1}, {"--scenario", 1}, {"--state", 1}, {"--stats", 1}, {"--key", 1}, {"--insecure", 0}, {NULL, 0}};

static int parse_long(const char *opt, const char *s, long lo, long hi, long *out)
{
    return gadpp_cli_long("gadpp-node", opt, s, lo, hi, out);
}

static int parse_double(const char *opt, const char *s, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end || errno || v - v != v - v) {
        fprintf(stderr, "gadpp-node: %s \"%s\": expected a finite number\n", opt, s);
        return -1;
    }
    *out = v;
    return 0;
}

static void print_stats(FILE *f, const fw_node *n, const fw_host *h, const char *sep)
{
    const fw_stats *s = &n->stats;
    fprintf(f,
            "id=%d%scluster=%d%sstate=%d%shead=%d%sterm=%lld%srx_ok=%u%srx_foreign=%u%s"
            "rx_malformed=%u%srx_bad_version=%u%srx_invalid=%u%srx_replayed=%u%srx_stale=%u%s"
            "rx_oversize=%u%speers_full=%u%stx_ok=%u%stx_errors=%u%sreports=%u%sdetections=%u%s"
            "alerts=%u%ssnapshots=%u%sevents=%u%stakeovers=%u%sstepdowns=%u%s"
            "truth_msgs=%u%struth_malformed=%u%squeue_full=%u%sauth_failed=%u%sinsecure=%d\n",
            n->me.id, sep, n->me.cluster, sep, (int)n->state, sep, n->head_id, sep,
            (long long)n->head_term, sep, s->rx_ok, sep, s->rx_foreign, sep, s->rx_malformed, sep,
            s->rx_bad_version, sep, s->rx_invalid, sep, s->rx_replayed, sep, s->rx_stale, sep,
            s->rx_oversize, sep, s->peers_full, sep, s->tx_ok, sep, s->tx_errors, sep, s->reports,
            sep, s->detections, sep, s->alerts, sep, s->snapshots, sep, s->events, sep,
            s->takeovers, sep, s->stepdowns, sep, h->truth_msgs, sep, h->truth_malformed, sep,
            h->queue_full, sep, s->rx_auth_failed, sep, !n->keyed);
}

int main(int argc, char **argv)
{
    fw_identity id;
    fw_config cfg;
    fw_host host;
    fw_hal hal;
    gadpp_simclock clock;
    const char *url = NULL, *scn_path = NULL, *state = NULL, *stats = NULL, *key_path = NULL;
    char err[512], key_buf[4200], key_name[32];
    int have = 0, rc, r, insecure = 0;
    gadpp_keyset keys;
    node_epochs epochs = {0, 0};
    const char *a, *val;
    gadpp_cli cli;
    long v;
    double d;

    memset(&id, 0, sizeof id);
    memset(&cfg, 0, sizeof cfg);
    if (gadpp_simclock_from_env(&clock, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-node: %s\n", err);
        return 2;
    }
    gadpp_cli_begin(&cli, "gadpp-node", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &val)) > 0) {
        if (!strcmp(a, "--id")) {
            if (parse_long(a, val, 1, 999, &v)) return 2;
            id.id = (int32_t)v;
            have |= 1;
        } else if (!strcmp(a, "--cluster")) {
            if (parse_long(a, val, 0, 20000, &v)) return 2;
            id.cluster = (int32_t)v;
            have |= 2;
        } else if (!strcmp(a, "--x")) {
            if (parse_double(a, val, &d)) return 2;
            id.x = (gadpp_real)d;
            have |= 4;
        } else if (!strcmp(a, "--y")) {
            if (parse_double(a, val, &d)) return 2;
            id.y = (gadpp_real)d;
            have |= 8;
        } else if (!strcmp(a, "--seed")) {
            if (parse_long(a, val, 0, 0x7fffffffL, &v)) return 2;
            cfg.seed = (uint32_t)v;
        } else if (!strcmp(a, "--epoch-us")) {
            if (parse_double(a, val, &d) || d < 0) return 2;
            clock.epoch_us = (int64_t)d;
        } else if (!strcmp(a, "--speedup")) {
            if (parse_double(a, val, &d) || d < 1e-3 || d > 1e4) {
                fprintf(stderr, "gadpp-node: --speedup must be in [0.001, 10000]\n");
                return 2;
            }
            clock.speedup = d;
        } else if (!strcmp(a, "--lcm-url")) {
            url = val;
        } else if (!strcmp(a, "--scenario")) {
            scn_path = val;
        } else if (!strcmp(a, "--state")) {
            state = val;
        } else if (!strcmp(a, "--stats")) {
            stats = val;
        } else if (!strcmp(a, "--key")) {
            key_path = val;
        } else if (!strcmp(a, "--insecure")) {
            insecure = 1;
        }
    }
    if (r < 0)
        return cli.status;
    if (have != 15)
        return gadpp_cli_usage(&cli, "--id, --x, --y and --cluster are required");
    if (scn_path) {
        gadpp_scenario s;
        if (gadpp_scenario_load(scn_path, &s, err, sizeof err) < 0) {
            fprintf(stderr, "gadpp-node: %s\n", err);
            return 2;
        }
        cfg.sense_range = (gadpp_real)s.sense_range;
        cfg.sense_period_us = (int64_t)(s.sense_period * 1e6 + 0.5);
        cfg.sense_noise = (gadpp_real)s.sense_noise;
        cfg.sense_pdetect = (gadpp_real)s.sense_pdetect;
        cfg.hb_period_us = (int64_t)(s.heartbeat_period * 1e6 + 0.5);
        gadpp_scenario_free(&s);
    }
    if (key_path && insecure)
        return gadpp_cli_usage(&cli, "--key and --insecure exclude each other");
    snprintf(key_name, sizeof key_name, GADPP_KEY_NAME_NODE, (int)id.id);
    key_path = insecure ? NULL : gadpp_keyfile_path(key_path, key_name, key_buf, sizeof key_buf);
    if (gadpp_keyfile_require("gadpp-node", key_path, insecure) != 0)
        return 2;
    memset(&keys, 0, sizeof keys);
    if (key_path && gadpp_keyset_load(key_path, &keys, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-node %d: %s\n", id.id, err);
        return 2;
    }
    if (fw_host_open(&host, url, &id, &cfg, &clock, state, &hal, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-node %d: %s\n", id.id, err);
        return 1;
    }
    fw_host_install_signals();
    if ((rc = fw_node_init(&node, &hal)) < 0) {
        fprintf(stderr, "gadpp-node %d: init failed (%d): check the sensing and heartbeat "
                "values (pdetect in (0,1], noise >= 0, periods > 0)\n", id.id, rc);
        gadpp_keyset_wipe(&keys);
        fw_host_close(&host);
        return 2;
    }
    if (key_path && take_keys(&keys, &id, 1, &epochs, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-node %d: %s: %s\n", id.id, key_path, err);
        gadpp_keyset_wipe(&keys);
        fw_host_close(&host);
        return 2;
    }
    gadpp_keyset_wipe(&keys);
    gadpp_cli_catch_hangup(on_hangup);
    fprintf(stderr, "gadpp-node %d: cluster %d at (%.2f, %.2f), boot %lld\n", id.id, id.cluster,
            (double)id.x, (double)id.y, (long long)node.boot_id);
    if (key_path)
        say_epochs(&id, &epochs, "loaded");
    rc = run(key_path, &id, &epochs, &hal);
    if (rc < 0)
        fprintf(stderr, "gadpp-node %d: stopped on error %d\n", id.id, rc);
    print_stats(stderr, &node, &host, " ");
    if (stats) {
        FILE *f = fopen(stats, "w");
        if (f) {
            print_stats(f, &node, &host, "\n");
            fclose(f);
        } else {
            fprintf(stderr, "gadpp-node %d: cannot write %s: %s\n", id.id, stats, strerror(errno));
        }
    }
    fw_host_close(&host);
    return rc < 0 ? 1 : 0;
}
