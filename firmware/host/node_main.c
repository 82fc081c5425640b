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
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fw/node.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/scenario.h>
#include "hal_host.h"

static fw_node node; /* static, as on the board: about 40 KB */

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
    const uint8_t *k_node = NULL, *k_cluster = NULL;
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
    if (key_path) {
        if (gadpp_keyset_load(key_path, &keys, err, sizeof err) < 0) {
            fprintf(stderr, "gadpp-node %d: %s\n", id.id, err);
            return 2;
        }
        k_node = gadpp_keyset_find(&keys, GADPP_KEY_NODE, id.id);
        k_cluster = gadpp_keyset_find(&keys, GADPP_KEY_CLUSTER, id.cluster);
        if (!k_node || !k_cluster || gadpp_keyset_find(&keys, GADPP_KEY_MASTER, 0)) {
            fprintf(stderr, "gadpp-node %d: %s: not this node's key file (needs the keys of node %d "
                    "and cluster %d, and no master key: gadpp-keygen --node %d --cluster %d)\n",
                    id.id, key_path, id.id, id.cluster, id.id, id.cluster);
            gadpp_keyset_wipe(&keys);
            return 2;
        }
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
    rc = fw_node_set_keys(&node, k_node, k_cluster);
    gadpp_keyset_wipe(&keys);
    if (rc < 0) {
        fprintf(stderr, "gadpp-node %d: the keys were rejected\n", id.id);
        fw_host_close(&host);
        return 2;
    }
    fprintf(stderr, "gadpp-node %d: cluster %d at (%.2f, %.2f), boot %lld\n", id.id, id.cluster,
            (double)id.x, (double)id.y, (long long)node.boot_id);
    rc = fw_node_run(&node);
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
