/*
 * gadpp-fw-check - checks a live sensor field's alerts against the truth.
 *
 *   gadpp-fw-check --scenario FILE [--duration S] [--lcm-url URL]
 *                  [--pidfile F --kill-cluster C --kill-at T] [--report FILE]
 *                  [--latency-bound-ms MS] [--warmup S]
 *
 * Listens on GADPP_ALERT and GADPP_HEARTBEAT until --duration simulated
 * seconds (shared clock: GADPP_EPOCH_US / GADPP_SPEEDUP). At --kill-at it
 * sends SIGKILL to the node that is then head of --kill-cluster (pid from
 * gadpp-field's --pidfile). Then it checks, from the scenario alone:
 *  - lifecycle: for every obstacle and every cluster with a node in sensing
 *    range of it, the APPEARED / DISAPPEARED / REAPPEARED events arrive
 *    exactly as the truth changes, in order, each within the latency bound
 *    (plus the lost timeout for DISAPPEARED), none spurious;
 *  - motion: MOVED events come only for obstacles that move, at positions
 *    near the truth;
 *  - failover: after the kill a new head of a higher term alerts within
 *    hb_period + hb_timeout + tick (+100 ms of scheduling slack), and the
 *    cluster's later events come from it;
 *  - snapshots: each head refreshes at least every snapshot period + 0.5 s.
 * Latencies are from the truth change (or, for MOVED, the moment the truth
 * moved beyond the threshold from the last alerted position) to reception.
 * It assumes the firmware's default derived timings (node.h): hb_timeout =
 * 3 heartbeats, lost_timeout = 3 sensing periods, gate 1 m, move 0.3 m.
 * An alert or heartbeat that is not exactly one well-formed message
 * (gadpp_msg_wire_check) is never decoded: it is counted ("undecodable"
 * alerts, skipped heartbeats: the truth script's injected garbage arrives
 * on GADPP_HEARTBEAT) and the first one's reason is printed with the count.
 * Prints a summary; exit 0 when every check passed, 1 otherwise.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <sys/types.h>

#include <lcm/lcm.h>
#include <gadpp_host/cli.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/scenario.h>
#include <gadpp_host/simclock.h>
#include <gadpp_host/stats.h>
#include "gadpp_alert_t.h"
#include "gadpp_heartbeat_t.h"

#define MAX_ALERTS 20000
#define MAX_EV 32
#define MAX_CLUSTERS 64
#define MAX_MAP 512
#define MOVE_THRESHOLD 0.3
#define GATE 1.0
#define TICK_S 0.010

typedef struct rec_alert {
    double t;
    int cluster, head;
    long long term;
    int snapshot, n;
    int kind[MAX_EV], id[MAX_EV];
    double x[MAX_EV], y[MAX_EV];
} rec_alert;

typedef struct head_view {
    int id;
    long long term;
    double heard;
} head_view;

static volatile sig_atomic_t stop_flag;
static void on_signal(int sig) { (void)sig; stop_flag = 1; }

static rec_alert *alerts;
static int n_alerts, decode_errors, bad_heartbeats;
/* the first refused alert's and heartbeat's reason, for the summary */
static char why_alert[sizeof ((gadpp_wire_why *)0)->text], why_hb[sizeof why_alert];

/* Only bytes that are exactly one well-formed message reach LCM's decoder,
 * which would allocate claimed counts, leak on a truncated message and
 * accept trailing bytes (gadpp_msgs/msg_wire.h). Returns 1 when they may be
 * decoded; else counts the frame and keeps the first reason. */
static int wire_ok(gadpp_msg_type type, const lcm_recv_buf_t *rb, int *count, char *first)
{
    gadpp_wire_why why;
    if (gadpp_msg_wire_check(type, rb->data, rb->data_size, &why))
        return 1;
    if (!(*count)++)
        snprintf(first, sizeof why_alert, "%s", why.text);
    return 0;
}
static head_view heads[MAX_CLUSTERS];
static gadpp_simclock clk;

static double now_s(void) { return (double)gadpp_simclock_now_us(&clk) / 1e6; }

static void on_alert(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    gadpp_alert_t a;
    rec_alert *r;
    int i;
    (void)ch;
    (void)u;
    if (!wire_ok(GADPP_MSG_ALERT, rb, &decode_errors, why_alert))
        return;
    if (gadpp_alert_t_decode(rb->data, 0, (int)rb->data_size, &a) < 0) {
        decode_errors++;
        return;
    }
    if (n_alerts < MAX_ALERTS) {
        r = &alerts[n_alerts++];
        r->t = now_s();
        r->cluster = a.cluster_id;
        r->head = a.head_id;
        r->term = (long long)a.head_term;
        r->snapshot = a.snapshot;
        r->n = a.n_events < MAX_EV ? a.n_events : MAX_EV;
        for (i = 0; i < r->n; i++) {
            r->kind[i] = a.events[i].kind;
            r->id[i] = a.events[i].track.id;
            r->x[i] = a.events[i].track.x;
            r->y[i] = a.events[i].track.y;
        }
    }
    gadpp_alert_t_decode_cleanup(&a);
}

static void on_heartbeat(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    gadpp_heartbeat_t h;
    head_view *v;
    (void)ch;
    (void)u;
    /* The injector's garbage (gadpp-truth-script --garbage-hz) lands here:
     * counted for the summary, not a failure of the field. */
    if (!wire_ok(GADPP_MSG_HEARTBEAT, rb, &bad_heartbeats, why_hb))
        return;
    if (gadpp_heartbeat_t_decode(rb->data, 0, (int)rb->data_size, &h) < 0) {
        bad_heartbeats++;
        return;
    }
    if (h.hdr.version != GADPP_HEADER_T_VERSION || h.role != GADPP_HEARTBEAT_T_ROLE_HEAD ||
        h.cluster_id < 0 || h.cluster_id >= MAX_CLUSTERS)
        return;
    v = &heads[h.cluster_id];
    if (h.head_term >= v->term || now_s() - v->heard > 1.0) {
        v->id = h.node_id;
        v->term = (long long)h.head_term;
        v->heard = now_s();
    }
}

/* ---- truth ---- */

static const gadpp_scenario *S;

static int present(int j, double t, double *x, double *y)
{
    double vx, vy;
    return gadpp_scn_obstacle_at(&S->obstacles[j], t, x, y, &vx, &vy);
}

static int covered(int j, int c, double t)
{
    double x, y;
    int i;
    if (!present(j, t, &x, &y))
        return 0;
    for (i = 0; i < S->n_nodes; i++) {
        const gadpp_scn_node *n = &S->nodes[i];
        if (n->cluster == c && hypot(n->x - x, n->y - y) - S->obstacles[j].radius <= S->sense_range)
            return 1;
    }
    return 0;
}

static int clusters_of(int *cl)
{
    int i, k, n = 0;
    for (i = 0; i < S->n_nodes; i++) {
        for (k = 0; k < n && cl[k] != S->nodes[i].cluster; k++)
            ;
        if (k == n && n < MAX_CLUSTERS)
            cl[n++] = S->nodes[i].cluster;
    }
    return n;
}

/* ---- results ---- */

static int checks, failures;
static double lat_up[4096], lat_down[4096], lat_move[4096];
static int n_up, n_down, n_move, n_move_noise;

static void check(int ok, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void check(int ok, const char *fmt, ...)
{
    va_list ap;
    checks++;
    if (ok)
        return;
    failures++;
    fprintf(stderr, "gadpp-fw-check: FAIL: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* Sorts v in place; nearest rank (gadpp_host/stats.h). */
static double pct(double *v, int n, double p)
{
    gadpp_stats_sort(v, n);
    return gadpp_stats_rank(v, n, p);
}

typedef struct track_map {
    int cluster, id, obstacle;
    double rx, ry, rt;      /* last alerted position (reference for MOVED) */
} track_map;

static track_map maps[MAX_MAP];
static int n_maps;

static track_map *map_of(int c, int id, double t, double x, double y, int need_present)
{
    int i, best = -1;
    double bd = 1.5;
    for (i = 0; i < n_maps; i++)
        if (maps[i].cluster == c && maps[i].id == id)
            return &maps[i];
    for (i = 0; i < S->n_obstacles; i++) {
        double ox, oy, vx, vy, d;
        int p = gadpp_scn_obstacle_at(&S->obstacles[i], t, &ox, &oy, &vx, &vy);
        if (need_present && !p)
            continue;
        d = hypot(ox - x, oy - y);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    if (best < 0 || n_maps == MAX_MAP)
        return NULL;
    maps[n_maps].cluster = c;
    maps[n_maps].id = id;
    maps[n_maps].obstacle = best;
    maps[n_maps].rx = x;
    maps[n_maps].ry = y;
    maps[n_maps].rt = t;
    return &maps[n_maps++];
}

static const char help[] =
    "gadpp-fw-check - checks the sensor field's alerts against the ground truth (test actor)\n"
    "usage: gadpp-fw-check --scenario FILE [--duration S] [--lcm-url URL]\n"
    "                      [--pidfile F --kill-cluster C --kill-at T] [--report FILE]\n"
    "                      [--latency-bound-ms MS] [--warmup S]\n"
    "  --scenario FILE       the field's scenario\n"
    "  --duration S          how long to listen [the scenario's]\n"
    "  --pidfile F, --kill-cluster C, --kill-at T   kill -9 cluster C's head (from gadpp-field's\n"
    "                        pidfile) at time T and check the cluster elects a new one\n"
    "  --report FILE         the checks and latencies, JSON\n"
    "  --latency-bound-ms MS  an alert must follow the truth within MS [1000]\n"
    "  --warmup S            seconds before checks start [1.2]\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--scenario", 1}, {"--lcm-url", 1}, {"--pidfile", 1}, {"--report", 1}, {"--duration", 1}, {"--kill-at", 1}, {"--kill-cluster", 1}, {"--latency-bound-ms", 1}, {"--warmup", 1}, {NULL, 0}};

typedef struct lc_event {
    int kind;       /* 0 up (APPEARED), 3 up (REAPPEARED), 2 down */
    double t;
    int head;
    long long term;
} lc_event;

int main(int argc, char **argv)
{
    const char *scn = NULL, *url = NULL, *pidfile = NULL, *report = NULL;
    double duration = -1, kill_at = -1, lat_bound = 1.0, warmup = 1.2;
    int kill_cluster = -1, cl[MAX_CLUSTERS], ncl, i, j, c, a, e;
    gadpp_scenario scen;
    char err[512];
    lcm_t *lcm;
    lcm_subscription_t *s1, *s2;
    double sense_p, hb_p, lost_to, hb_to, t_kill = -1, t_first_new = -1, snap_p = 2.0;
    int killed_id = -1, new_head = -1;
    long long killed_term = -1;
    const char *o, *v;
    gadpp_cli cli;
    int r;

    gadpp_cli_begin(&cli, "gadpp-fw-check", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &v)) > 0) {
        double x = 0;
        if (!strcmp(o, "--scenario")) scn = v;
        else if (!strcmp(o, "--lcm-url")) url = v;
        else if (!strcmp(o, "--pidfile")) pidfile = v;
        else if (!strcmp(o, "--report")) report = v;
        else if (gadpp_cli_number("gadpp-fw-check", o, v, 0, 1e7, &x) < 0) return 2;
        else if (!strcmp(o, "--duration")) duration = x;
        else if (!strcmp(o, "--kill-at")) kill_at = x;
        else if (!strcmp(o, "--kill-cluster")) {
            if (x != (int)x || x >= MAX_CLUSTERS)
                return gadpp_cli_usage(&cli, "--kill-cluster \"%s\": a cluster id 0..%d", v, MAX_CLUSTERS - 1);
            kill_cluster = (int)x;
        }
        else if (!strcmp(o, "--latency-bound-ms")) lat_bound = x / 1000.0;
        else warmup = x;   /* --warmup */
    }
    if (r < 0)
        return cli.status;
    if (!scn || (kill_at >= 0 && (!pidfile || kill_cluster < 0 || kill_cluster >= MAX_CLUSTERS)))
        return gadpp_cli_usage(&cli, "--scenario is required; --kill-at needs --pidfile and --kill-cluster");
    if (gadpp_simclock_from_env(&clk, err, sizeof err) < 0 ||
        gadpp_scenario_load(scn, &scen, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-fw-check: %s\n", err);
        return 2;
    }
    S = &scen;
    if (duration < 0)
        duration = scen.duration;
    sense_p = scen.sense_period;
    hb_p = scen.heartbeat_period;
    lost_to = 3 * sense_p;
    hb_to = 3 * hb_p;
    alerts = calloc(MAX_ALERTS, sizeof *alerts);
    if (!alerts || !(lcm = lcm_create(url ? url : GADPP_LCM_URL_DEFAULT))) {
        fprintf(stderr, "gadpp-fw-check: cannot start (memory or lcm_create)\n");
        return 1;
    }
    s1 = lcm_subscribe(lcm, GADPP_CHAN_ALERT, on_alert, NULL);
    s2 = lcm_subscribe(lcm, GADPP_CHAN_HEARTBEAT, on_heartbeat, NULL);
    lcm_subscription_set_queue_capacity(s1, 4096);
    lcm_subscription_set_queue_capacity(s2, 4096);
    gadpp_cli_catch_stop(on_signal);
    fprintf(stderr, "gadpp-fw-check: listening until t = %.1f s\n", duration);

    while (!stop_flag && now_s() < duration) {
        int fd = lcm_get_fileno(lcm);
        struct timeval tv = {0, 2000};
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        if (select(fd + 1, &fds, NULL, NULL, &tv) > 0)
            lcm_handle(lcm);
        if (kill_at >= 0 && t_kill < 0 && now_s() >= kill_at) {
            head_view *v = &heads[kill_cluster];
            FILE *f = fopen(pidfile, "r");
            int id, cc;
            long pid = -1, p;
            while (f && fscanf(f, "%d %ld %d", &id, &p, &cc) == 3)
                if (id == v->id)
                    pid = p;
            if (f)
                fclose(f);
            t_kill = now_s();
            killed_id = v->id;
            killed_term = v->term;
            if (pid > 0 && kill((pid_t)pid, SIGKILL) == 0)
                fprintf(stderr, "gadpp-fw-check: t=%.3f killed head %d (pid %ld, term %lld) of cluster %d\n",
                        t_kill, killed_id, pid, killed_term, kill_cluster);
            else
                check(0, "no head of cluster %d to kill (head %d, pid %ld)", kill_cluster, v->id, pid);
        }
    }
    lcm_unsubscribe(lcm, s1);
    lcm_unsubscribe(lcm, s2);
    lcm_destroy(lcm);

    /* ---- lifecycle: expected transitions against observed events ---- */
    ncl = clusters_of(cl);
    for (j = 0; j < scen.n_obstacles; j++) {
        for (c = 0; c < ncl; c++) {
            lc_event exp[256], obs[256];
            int ne = 0, no = 0, prev = covered(j, cl[c], warmup), k, ups = prev;
            double t, lx = 0, ly = 0;
            /* changes in the last 1.5 s may or may not be alerted before
             * the end: they are optional, the earlier ones required */
            int nreq = 0;
            for (t = warmup + 0.001; t < duration && ne < 256; t += 0.001) {
                int cov = covered(j, cl[c], t);
                if (cov != prev) {
                    double x, y;
                    present(j, t, &x, &y);
                    exp[ne].t = t;
                    if (cov)
                        exp[ne].kind = ups++ && hypot(x - lx, y - ly) < GATE ? 3 : 0;
                    else
                        exp[ne].kind = 2;
                    if (!cov) {
                        lx = x;
                        ly = y;
                    }
                    ne++;
                    if (t < duration - 1.5)
                        nreq = ne;
                    prev = cov;
                }
                if (cov)
                    present(j, t, &lx, &ly);
            }
            /* observed: lifecycle events of tracks mapped to obstacle j */
            for (a = 0; a < n_alerts; a++) {
                const rec_alert *r = &alerts[a];
                if (r->cluster != cl[c] || r->snapshot || r->t < warmup)
                    continue;
                for (e = 0; e < r->n; e++) {
                    track_map *m;
                    if (r->kind[e] == GADPP_TRACK_EVENT_T_PRESENT)
                        continue;
                    m = map_of(r->cluster, r->id[e], r->t, r->x[e], r->y[e],
                               r->kind[e] != GADPP_TRACK_EVENT_T_DISAPPEARED);
                    if (!m || m->obstacle != j)
                        continue;
                    if (r->kind[e] == GADPP_TRACK_EVENT_T_MOVED) {
                        /* when did the truth leave the reference by the threshold? */
                        double tc = -1, tt, x, y;
                        int pass;
                        /* When did the truth leave the reference by the
                         * threshold? Searched from the sensing instant the
                         * reference came from: the truth must first be
                         * within the threshold of it, then leave. Estimates
                         * are noisy, so a second pass allows 3 sigma of
                         * noise: a MOVED only needs the truth to have moved
                         * that much (latency is then measured from the
                         * earlier crossing, which overstates it). */
                        for (pass = 0; pass < 2 && tc < 0; pass++) {
                            double thr = MOVE_THRESHOLD - (pass ? 3 * scen.sense_noise : 0);
                            int inside = 0;
                            for (tt = m->rt - sense_p - 0.06; tt <= r->t + 0.1; tt += 0.001) {
                                double d;
                                present(j, tt, &x, &y);
                                d = hypot(x - m->rx, y - m->ry);
                                if (d <= thr) {
                                    inside = 1;
                                } else if (inside) {
                                    tc = tt;
                                    break;
                                }
                            }
                        }
                        present(j, r->t, &x, &y);
                        check(tc >= 0, "cluster %d: MOVED of obstacle %d at t=%.3f but the truth "
                              "had not moved %.1f m", cl[c], scen.obstacles[j].id, r->t, MOVE_THRESHOLD);
                        check(hypot(x - r->x[e], y - r->y[e]) < 0.6, "cluster %d: MOVED at (%.2f, %.2f) "
                              "but obstacle %d is at (%.2f, %.2f)", cl[c], r->x[e], r->y[e],
                              scen.obstacles[j].id, x, y);
                        /* pass is 1 here when the strict first pass found it */
                        if (tc >= 0 && pass == 1 && n_move < 4096)
                            lat_move[n_move++] = r->t - tc;
                        else if (tc >= 0)
                            n_move_noise++;
                    } else if (no < 256) {
                        obs[no].kind = r->kind[e];
                        obs[no].t = r->t;
                        obs[no].head = r->head;
                        obs[no].term = r->term;
                        no++;
                    }
                    m->rx = r->x[e];
                    m->ry = r->y[e];
                    m->rt = r->t;
                }
            }
            if (!ne && !no)
                continue;
            check(no >= nreq && no <= ne, "cluster %d, obstacle %d: %d lifecycle changes in the "
                  "truth (%d of them before the last 1.5 s), %d alerted", cl[c],
                  scen.obstacles[j].id, ne, nreq, no);
            if (no < nreq || no > ne) {
                for (k = 0; k < ne; k++)
                    fprintf(stderr, "    truth   kind %d at t=%.3f\n", exp[k].kind, exp[k].t);
                for (k = 0; k < no; k++)
                    fprintf(stderr, "    alerted kind %d at t=%.3f (head %d)\n", obs[k].kind, obs[k].t,
                            obs[k].head);
            }
            for (k = 0; k < ne && k < no; k++) {
                double bound = lat_bound + (exp[k].kind == 2 ? lost_to : 0), d = obs[k].t - exp[k].t;
                static const char *const names[] = {"APPEARED", "MOVED", "DISAPPEARED", "REAPPEARED"};
                check(obs[k].kind == exp[k].kind, "cluster %d, obstacle %d, change %d: expected %s at "
                      "t=%.3f, got %s at t=%.3f", cl[c], scen.obstacles[j].id, k, names[exp[k].kind],
                      exp[k].t, names[obs[k].kind], obs[k].t);
                check(d >= 0 && d <= bound, "cluster %d, obstacle %d: %s %.0f ms after the truth "
                      "(bound %.0f ms)", cl[c], scen.obstacles[j].id, names[exp[k].kind], d * 1e3,
                      bound * 1e3);
                if (exp[k].kind == 2) {
                    if (n_down < 4096) lat_down[n_down++] = d;
                } else if (n_up < 4096) {
                    lat_up[n_up++] = d;
                }
                if (t_kill >= 0 && cl[c] == kill_cluster && obs[k].t > t_kill)
                    check(obs[k].head != killed_id && obs[k].term > killed_term,
                          "cluster %d: event after the kill from head %d term %lld", cl[c],
                          obs[k].head, obs[k].term);
            }
            fprintf(stderr, "gadpp-fw-check: cluster %d, obstacle %d: %d lifecycle events as expected\n",
                    cl[c], scen.obstacles[j].id, no < ne ? no : ne);
        }
    }

    /* ---- failover ---- */
    if (t_kill >= 0) {
        double bound = hb_p + hb_to + TICK_S + 0.1;
        for (a = 0; a < n_alerts; a++)
            if (alerts[a].cluster == kill_cluster && alerts[a].t > t_kill &&
                alerts[a].term > killed_term) {
                t_first_new = alerts[a].t;
                new_head = alerts[a].head;
                break;
            }
        check(t_first_new >= 0, "no alert from a new head of cluster %d after the kill", kill_cluster);
        if (t_first_new >= 0) {
            check(new_head != killed_id, "the killed head %d is still alerting", killed_id);
            check(t_first_new - t_kill <= bound, "failover took %.0f ms, bound %.0f ms",
                  (t_first_new - t_kill) * 1e3, bound * 1e3);
            fprintf(stderr, "gadpp-fw-check: failover: head %d (term %lld) -> %d, first alert %.0f ms "
                    "after the kill (bound %.0f ms)\n", killed_id, killed_term, new_head,
                    (t_first_new - t_kill) * 1e3, bound * 1e3);
        }
    }

    /* ---- snapshots keep coming ---- */
    for (c = 0; c < ncl; c++) {
        double last = -1, worst = 0;
        for (a = 0; a < n_alerts; a++) {
            if (alerts[a].cluster != cl[c] || !alerts[a].snapshot)
                continue;
            if (last >= 0 && !(t_kill >= 0 && cl[c] == kill_cluster && last < t_kill + 0.001 &&
                               alerts[a].t > t_kill))
                worst = fmax(worst, alerts[a].t - last);
            last = alerts[a].t;
        }
        check(last >= 0, "cluster %d sent no snapshot", cl[c]);
        check(worst <= snap_p + 0.5, "cluster %d: %.0f ms between snapshots", cl[c], worst * 1e3);
    }

    {
        double um = pct(lat_up, n_up, 0.5) * 1e3, u95 = pct(lat_up, n_up, 0.95) * 1e3;
        double mm = pct(lat_move, n_move, 0.5) * 1e3, m95 = pct(lat_move, n_move, 0.95) * 1e3;
        double dm = pct(lat_down, n_down, 0.5) * 1e3, d95 = pct(lat_down, n_down, 0.95) * 1e3;
        double all[8192];
        int n_all = 0;
        for (i = 0; i < n_up; i++) all[n_all++] = lat_up[i];
        for (i = 0; i < n_move; i++) all[n_all++] = lat_move[i];
        fprintf(stderr, "gadpp-fw-check: %d alerts received, %d undecodable%s%s%s\n", n_alerts,
                decode_errors, *why_alert ? " (first: " : "", why_alert, *why_alert ? ")" : "");
        if (bad_heartbeats)
            fprintf(stderr, "gadpp-fw-check: %d heartbeats skipped, not one well-formed heartbeat_t "
                    "(first: %s)\n", bad_heartbeats, why_hb);
        fprintf(stderr, "gadpp-fw-check: latency appear/reappear n=%d median %.0f ms p95 %.0f ms\n", n_up, um, u95);
        fprintf(stderr, "gadpp-fw-check: latency moved n=%d median %.0f ms p95 %.0f ms (+%d MOVED within "
                "3 sigma of noise of the threshold, not timed)\n", n_move, mm, m95, n_move_noise);
        fprintf(stderr, "gadpp-fw-check: latency appear+moved n=%d median %.0f ms p95 %.0f ms\n", n_all,
                pct(all, n_all, 0.5) * 1e3, pct(all, n_all, 0.95) * 1e3);
        fprintf(stderr, "gadpp-fw-check: latency disappeared (includes the %.0f ms lost timeout) n=%d "
                "median %.0f ms p95 %.0f ms\n", lost_to * 1e3, n_down, dm, d95);
        check(n_up > 0, "no appear/reappear event was checked");
        if (report) {
            FILE *f = fopen(report, "w");
            if (f) {
                fprintf(f, "alerts=%d\nlat_up_n=%d\nlat_up_median_ms=%.1f\nlat_up_p95_ms=%.1f\n"
                           "lat_move_n=%d\nlat_move_median_ms=%.1f\nlat_move_p95_ms=%.1f\n"
                           "lat_all_median_ms=%.1f\nlat_all_p95_ms=%.1f\n"
                           "lat_down_median_ms=%.1f\nlat_down_p95_ms=%.1f\nfailover_ms=%.1f\n"
                           "checks=%d\nfailures=%d\nundecodable_alerts=%d\nskipped_heartbeats=%d\n",
                        n_alerts, n_up, um, u95, n_move, mm, m95,
                        pct(all, n_all, 0.5) * 1e3, pct(all, n_all, 0.95) * 1e3, dm, d95,
                        t_first_new >= 0 ? (t_first_new - t_kill) * 1e3 : -1.0, checks, failures,
                        decode_errors, bad_heartbeats);
                fclose(f);
            }
        }
    }
    fprintf(stderr, "gadpp-fw-check: %d checks, %d failed\n", checks, failures);
    free(alerts);
    gadpp_scenario_free(&scen);
    return failures ? 1 : 0;
}
