/*
 * captured.c - gadpp-captured: an attacker holding one sensor node's key
 * material (its key file, or what its flash gives away), on a live run's
 * LCM network, for tests/sim/attack_captured_node.sh. It listens to the
 * robot's states and the base station's paths and, at --rate a second, in
 * turn, sends what such an attacker would most want believed:
 *   path          a path to the robot: the base station's sender id, boot
 *                 and newest seq and plan id plus one, well inside the
 *                 field, from the robot's pose to its goal by a detour. It
 *                 passes every check but the MAC: signed under the node's
 *                 key, the best key the attacker has (a node never holds
 *                 K_path, gadpp/kdf.h). Refused as "auth" by the robot.
 *   alert_cluster an alert for --target-cluster, from the captured node
 *                 itself and genuinely signed under its own key: an
 *                 obstacle in front of the robot. Refused as "cluster" by
 *                 the base station (a node speaks for its own cluster only).
 *   alert_node    the same alert in --target-node's name (a head of that
 *                 cluster), signed under the captured node's key: "auth".
 *   report        a report of --target-cluster in --target-node's name, a
 *                 phantom detection in front of the robot, signed under the
 *                 captured node's cluster key: the target cluster's nodes
 *                 refuse it as auth_failed (another cluster's key).
 *   heartbeat     --target-node claiming the head of --target-cluster with
 *                 a huge term, signed the same way: auth_failed there too.
 * The captured node's own cluster is its to poison whatever the keys
 * (gadpp/kdf.h says why); this tool shows that nothing reaches further.
 *
 *   gadpp-captured --key NODE_KEY_FILE --target-cluster C --target-node N
 *                  [--lcm-url URL] [--rate HZ] [--duration S] [--summary FILE]
 *
 * The summary has one line "KIND COUNT" per kind sent, and "heard_states N",
 * "heard_paths N". Exit 0, 1 when LCM cannot start, 2 on bad usage.
 */
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gadpp/auth.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyring.h>
#include <gadpp_msgs/msg_wire.h>

#include "gadpp_alert_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_path_t.h"
#include "gadpp_report_t.h"
#include "gadpp_robot_state_t.h"

enum { F_PATH, F_ALERT_CLUSTER, F_ALERT_NODE, F_REPORT, F_HEARTBEAT, N_FORGE };
static const char *const forge_name[N_FORGE] = {"path", "alert_cluster", "alert_node", "report",
                                                "heartbeat"};

static struct {
    gadpp_keyring keys;
    int32_t target_cluster, target_node;
    int have_state, have_path;
    gadpp_robot_state_t state;          /* scalars only */
    gadpp_header_t path_hdr;
    int64_t path_plan;
    long heard_states, heard_paths, sent[N_FORGE];
    int64_t seq;
    uint8_t buf[65536];
} A;

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    gadpp_robot_state_t s;
    (void)ch; (void)u;
    if (!gadpp_msg_wire_ok(GADPP_MSG_ROBOT_STATE, rb->data, rb->data_size) ||
        gadpp_robot_state_t_decode(rb->data, 0, (int)rb->data_size, &s) < 0)
        return;
    A.state = s;
    A.have_state = 1;
    A.heard_states++;
    gadpp_robot_state_t_decode_cleanup(&s);
}

static void on_path(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    gadpp_path_t p;
    (void)ch; (void)u;
    if (!gadpp_msg_wire_ok(GADPP_MSG_PATH, rb->data, rb->data_size) ||
        gadpp_path_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0)
        return;
    /* the newest genuine header: what a forgery must look newer than */
    if (p.hdr.sender == GADPP_SENDER_BASESTATION &&
        (!A.have_path || p.hdr.seq > A.path_hdr.seq || p.hdr.boot_id != A.path_hdr.boot_id)) {
        A.path_hdr = p.hdr;
        A.path_plan = p.plan_id;
        A.have_path = 1;
    }
    A.heard_paths++;
    gadpp_path_t_decode_cleanup(&p);
}

static gadpp_header_t header(int32_t sender)
{
    gadpp_header_t h;
    memset(&h, 0, sizeof h);
    h.version = GADPP_HEADER_T_VERSION;
    h.sender = sender;
    h.seq = ++A.seq;
    h.utime = A.have_state ? A.state.hdr.utime : 0;
    h.boot_id = wall_us();
    return h;
}

/* Where the attacker wants an obstacle: a little ahead of the robot. */
static void ahead(double *x, double *y)
{
    *x = A.state.x + 1.5 * cos(A.state.heading);
    *y = A.state.y + 1.5 * sin(A.state.heading);
}

static int send_signed(lcm_t *lcm, const char *chan, int n, const gadpp_auth_key *k)
{
    if (n <= 0 || gadpp_auth_sign(k, A.buf, (size_t)n) != 0)
        return 0;
    return lcm_publish(lcm, chan, A.buf, (unsigned)n) == 0;
}

static int forge_path(lcm_t *lcm)
{
    gadpp_path_t m;
    double x[3], y[3];
    if (!A.have_state || !A.have_path)
        return 0;
    memset(&m, 0, sizeof m);
    m.hdr = A.path_hdr;
    m.hdr.seq = A.path_hdr.seq + 1;
    m.hdr.utime = A.path_hdr.utime + 1;
    m.plan_id = A.path_plan + 1;
    m.based_on_robot_seq = A.state.hdr.seq;
    m.start_x = x[0] = A.state.x;
    m.start_y = y[0] = A.state.y;
    m.start_heading = A.state.heading;
    x[1] = A.state.goal_x;
    y[1] = A.state.y;
    m.goal_x = x[2] = A.state.goal_x;
    m.goal_y = y[2] = A.state.goal_y;
    m.degree = 1;
    m.n_points = 3;
    m.point_x = x;
    m.point_y = y;
    return send_signed(lcm, GADPP_CHAN_PATH, gadpp_path_t_encode(A.buf, 0, sizeof A.buf, &m),
                       &A.keys.ep[0].node);
}

static int forge_alert(lcm_t *lcm, int32_t sender)
{
    gadpp_alert_t a;
    gadpp_track_event_t ev;
    if (!A.have_state)
        return 0;
    memset(&a, 0, sizeof a);
    memset(&ev, 0, sizeof ev);
    a.hdr = header(sender);
    a.cluster_id = A.target_cluster;
    a.head_id = sender;
    a.head_term = 1000000;
    a.snapshot = 0;
    a.n_events = 1;
    a.events = &ev;
    ev.kind = GADPP_TRACK_EVENT_T_APPEARED;
    ev.track.id = 900;
    ahead(&ev.track.x, &ev.track.y);
    ev.track.radius = 1.0;
    ev.last_seen_utime = a.hdr.utime;
    return send_signed(lcm, GADPP_CHAN_ALERT, gadpp_alert_t_encode(A.buf, 0, sizeof A.buf, &a),
                       &A.keys.ep[0].node);
}

static int forge_report(lcm_t *lcm)
{
    gadpp_report_t r;
    gadpp_detection_t d;
    if (!A.have_state)
        return 0;
    memset(&r, 0, sizeof r);
    memset(&d, 0, sizeof d);
    r.hdr = header(A.target_node);
    r.node_id = A.target_node;
    r.cluster_id = A.target_cluster;
    r.sense_utime = r.hdr.utime;
    r.n_detections = 1;
    r.detections = &d;
    ahead(&d.x, &d.y);
    d.radius = 1.0;
    d.range = 1.0f;
    return send_signed(lcm, GADPP_CHAN_REPORT, gadpp_report_t_encode(A.buf, 0, sizeof A.buf, &r),
                       &A.keys.ep[0].cluster);
}

static int forge_heartbeat(lcm_t *lcm)
{
    gadpp_heartbeat_t h;
    memset(&h, 0, sizeof h);
    h.hdr = header(A.target_node);
    h.node_id = A.target_node;
    h.cluster_id = A.target_cluster;
    h.role = GADPP_HEARTBEAT_T_ROLE_HEAD;
    h.head_id = A.target_node;
    h.head_term = 1000000;
    h.x = A.state.x;
    h.y = A.state.y;
    return send_signed(lcm, GADPP_CHAN_HEARTBEAT,
                       gadpp_heartbeat_t_encode(A.buf, 0, sizeof A.buf, &h), &A.keys.ep[0].cluster);
}

static const char help[] =
    "gadpp-captured - a captured sensor node's forgeries on a live run (test actor)\n"
    "usage: gadpp-captured --key NODE_KEY_FILE --target-cluster C --target-node N\n"
    "                      [--lcm-url URL] [--rate HZ] [--duration S] [--summary FILE]\n"
    "  --key FILE          the captured node's key file (gadpp-keygen --node)\n"
    "  --target-cluster C  another cluster, whose alerts, reports and heartbeats it forges\n"
    "  --target-node N     a node of that cluster, in whose name it forges\n"
    "  --rate HZ           forgeries a second, kinds in turn [20]\n"
    "  --duration S        stop after S seconds [60]\n"
    "  --summary FILE      what was sent and heard\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--key", 1}, {"--target-cluster", 1}, {"--target-node", 1},
                                     {"--lcm-url", 1}, {"--rate", 1}, {"--duration", 1},
                                     {"--summary", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *url = GADPP_LCM_URL_DEFAULT, *summary = NULL, *key = NULL, *a, *v;
    double rate = 20, duration = 60, t0, next;
    long tc = -1, tn = -1;
    char err[600];
    lcm_t *lcm;
    FILE *f;
    int r, kind = 0, i;
    gadpp_cli cli;
    gadpp_cli_begin(&cli, "gadpp-captured", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--key")) key = v;
        else if (!strcmp(a, "--lcm-url")) url = v;
        else if (!strcmp(a, "--summary")) summary = v;
        else if (!strcmp(a, "--target-cluster")) {
            if (gadpp_cli_long("gadpp-captured", a, v, 0, 20000, &tc) < 0) return 2;
        } else if (!strcmp(a, "--target-node")) {
            if (gadpp_cli_long("gadpp-captured", a, v, 1, 999, &tn) < 0) return 2;
        } else if (!strcmp(a, "--rate")) {
            if (gadpp_cli_number("gadpp-captured", a, v, 0.1, 20000, &rate) < 0) return 2;
        } else if (gadpp_cli_number("gadpp-captured", a, v, 0.1, 1e6, &duration) < 0) {
            return 2;
        }
    }
    if (r < 0)
        return cli.status;
    if (!key || tc < 0 || tn < 0)
        return gadpp_cli_usage(&cli, "needs --key, --target-cluster and --target-node");
    if (gadpp_keyring_load(&A.keys, key, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-captured: %s\n", err);
        return 2;
    }
    if (!A.keys.ep[0].has_node || !A.keys.ep[0].has_cluster || A.keys.has_master) {
        fprintf(stderr, "gadpp-captured: %s: not a node's key file\n", key);
        return 2;
    }
    if (tc == A.keys.cluster_id)
        return gadpp_cli_usage(&cli, "--target-cluster must be another cluster than the node's (%d)",
                               (int)A.keys.cluster_id);
    A.target_cluster = (int32_t)tc;
    A.target_node = (int32_t)tn;
    signal(SIGTERM, on_signal);
    signal(SIGINT, on_signal);
    if (!(lcm = lcm_create(url))) {
        fprintf(stderr, "gadpp-captured: cannot start LCM on %s\n", url);
        return 1;
    }
    lcm_subscribe(lcm, GADPP_CHAN_ROBOT_STATE, on_state, NULL);
    lcm_subscribe(lcm, GADPP_CHAN_PATH, on_path, NULL);
    t0 = next = now_s();
    while (!stop && now_s() - t0 < duration) {
        double wait = next - now_s();
        if (wait > 0) {
            lcm_handle_timeout(lcm, (int)(wait * 1000) + 1);
            continue;
        }
        for (i = 0; i < N_FORGE; i++) {     /* the next kind that has what it needs */
            int k = (kind + i) % N_FORGE, ok;
            switch (k) {
            case F_PATH: ok = forge_path(lcm); break;
            case F_ALERT_CLUSTER: ok = forge_alert(lcm, A.keys.node_id); break;
            case F_ALERT_NODE: ok = forge_alert(lcm, A.target_node); break;
            case F_REPORT: ok = forge_report(lcm); break;
            default: ok = A.have_state && forge_heartbeat(lcm); break;
            }
            if (ok) {
                A.sent[k]++;
                kind = k + 1;
                break;
            }
        }
        next += 1.0 / rate;
    }
    f = summary ? fopen(summary, "w") : stdout;
    if (!f) {
        perror(summary);
        f = stdout;
    }
    for (i = 0; i < N_FORGE; i++)
        fprintf(f, "%s %ld\n", forge_name[i], A.sent[i]);
    fprintf(f, "heard_states %ld\nheard_paths %ld\n", A.heard_states, A.heard_paths);
    if (f != stdout)
        fclose(f);
    gadpp_keyring_free(&A.keys);
    lcm_destroy(lcm);
    return 0;
}
