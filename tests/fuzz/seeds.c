/*
 * seeds.c - gadpp-fuzz-seeds DIR: writes the message fuzz targets' seed
 * corpora into DIR/<target>/: valid encoded messages of every LCM type for
 * the decoders, and short episodes (fuzz_records.h) a node, the base
 * station and the robot would accept, so that fuzzing starts deep inside
 * the handlers instead of at the type-hash check.
 */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <fw/frame.h>
#include <fw/wire.h>
#include <gadpp/field.h>
#include <gadpp/planner.h>

#include "../../basestation/bs_link.h"

#include "gadpp_alert_t.h"
#include "gadpp_detection_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_header_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_obstacle_t.h"
#include "gadpp_path_t.h"
#include "gadpp_report_t.h"
#include "gadpp_robot_state_t.h"
#include "gadpp_scan_t.h"
#include "gadpp_track_event_t.h"
#include "gadpp_tracks_t.h"

static const char *root;
static uint8_t ep[1 << 16];
static size_t ep_len;

static void die(const char *what)
{
    fprintf(stderr, "gadpp-fuzz-seeds: %s: %s\n", what, strerror(errno));
    exit(1);
}

static void save(const char *target, const char *name, const void *buf, size_t len)
{
    char path[512];
    FILE *f;
    /* fuzz_msg_wire judges every input as each type: all the decoders' seeds. */
    if (strncmp(target, "decode_", 7) == 0) {
        snprintf(path, sizeof path, "%s-%s", target + 7, name);
        save("msg_wire", path, buf, len);
    }
    snprintf(path, sizeof path, "%s/%s", root, target);
    if (mkdir(path, 0755) != 0 && errno != EEXIST)
        die(path);
    snprintf(path, sizeof path, "%s/%s/%s", root, target, name);
    if (!(f = fopen(path, "wb")) || fwrite(buf, 1, len, f) != len || fclose(f) != 0)
        die(path);
}

static void rec(uint8_t sel, const void *buf, size_t len)
{
    if (ep_len + 3 + len > sizeof ep) {
        fprintf(stderr, "gadpp-fuzz-seeds: episode too long\n");
        exit(1);
    }
    ep[ep_len++] = sel;
    ep[ep_len++] = (uint8_t)len;
    ep[ep_len++] = (uint8_t)(len >> 8);
    memcpy(ep + ep_len, buf, len);
    ep_len += len;
}

static void hdr(gadpp_header_t *h, int sender, int64_t seq)
{
    memset(h, 0, sizeof *h);
    h->version = GADPP_HEADER_T_VERSION;
    h->sender = sender;
    h->seq = seq;
    h->utime = 1000000 + seq * 50000;
    h->boot_id = 77;
}

static double vx4[4] = { -0.5, 0.5, 0.5, -0.5 }, vy4[4] = { -0.5, -0.5, 0.5, 0.5 };

static void obstacle(gadpp_obstacle_t *o, int id, double x, double y, int square)
{
    memset(o, 0, sizeof *o);
    o->id = id;
    o->x = x;
    o->y = y;
    o->vx = 0.5;
    o->radius = square ? 0.71 : 0.5;
    if (square) {
        o->shape = GADPP_OBSTACLE_T_SHAPE_POLYGON;
        o->n_vertices = 4;
        o->vertex_x = vx4;
        o->vertex_y = vy4;
    }
}

static int enc_alert(uint8_t *buf, int cap, int sender, int64_t seq, double x)
{
    gadpp_alert_t a;
    gadpp_track_event_t ev[2];
    memset(&a, 0, sizeof a);
    hdr(&a.hdr, sender, seq);
    a.cluster_id = 1;
    a.head_id = sender;
    a.head_term = 1;
    a.snapshot = 1;
    a.n_events = 2;
    a.events = ev;
    memset(ev, 0, sizeof ev);
    ev[0].kind = GADPP_TRACK_EVENT_T_APPEARED;
    obstacle(&ev[0].track, 1, x, 8, 0);
    ev[0].last_seen_utime = a.hdr.utime;
    ev[1].kind = GADPP_TRACK_EVENT_T_MOVED;
    obstacle(&ev[1].track, 2, 14, 10, 1);
    ev[1].last_seen_utime = a.hdr.utime;
    return gadpp_alert_t_encode(buf, 0, cap, &a);
}

static int enc_robot(uint8_t *buf, int cap, int64_t seq, double x, double y)
{
    gadpp_robot_state_t s;
    memset(&s, 0, sizeof s);
    hdr(&s.hdr, 2000, seq);
    s.x = x;
    s.y = y;
    s.v = 1;
    s.goal_x = 18;
    s.goal_y = 2;
    s.radius = 0.4;
    s.plan_id = -1;
    s.status = GADPP_ROBOT_STATE_T_STATUS_WAITING;
    return gadpp_robot_state_t_encode(buf, 0, cap, &s);
}

static int enc_heartbeat(uint8_t *buf, int cap, int sender, int64_t seq, int role)
{
    gadpp_heartbeat_t h;
    memset(&h, 0, sizeof h);
    hdr(&h.hdr, sender, seq);
    h.node_id = sender;
    h.cluster_id = 1;
    h.role = (int8_t)role;
    h.head_id = sender;
    h.x = 3;
    h.y = 4;
    h.head_term = role;
    return gadpp_heartbeat_t_encode(buf, 0, cap, &h);
}

static int enc_report(uint8_t *buf, int cap, int sender, int64_t seq, int64_t sense_utime, int n)
{
    gadpp_report_t r;
    gadpp_detection_t d[3];
    int i;
    memset(&r, 0, sizeof r);
    hdr(&r.hdr, sender, seq);
    r.node_id = sender;
    r.cluster_id = 1;
    r.sense_utime = sense_utime;
    r.n_detections = (int16_t)n;
    r.detections = d;
    for (i = 0; i < n; i++) {
        d[i].x = 1 + i;
        d[i].y = 2;
        d[i].radius = 0.4;
        d[i].range = 2.2f;
    }
    return gadpp_report_t_encode(buf, 0, cap, &r);
}

static int enc_path(uint8_t *buf, int cap, int64_t seq, int64_t plan, int with_points)
{
    gadpp_path_t p;
    double cx[4] = { 2, 6, 12, 18 }, cy[4] = { 2, 6, 2, 2 };
    double px[5] = { 2, 5, 9, 13, 18 }, py[5] = { 2, 3.5, 4, 3, 2 };
    int32_t as[1] = { 5 };
    int64_t aq[1] = { 3 };
    memset(&p, 0, sizeof p);
    hdr(&p.hdr, 1000, seq);
    p.plan_id = plan;
    p.based_on_robot_seq = seq;
    p.n_alerts = 1;
    p.alert_sender = as;
    p.alert_seq = aq;
    p.start_x = 2;
    p.start_y = 2;
    p.goal_x = 18;
    p.goal_y = 2;
    p.degree = 3;
    p.n_ctrl = 4;
    p.ctrl_x = cx;
    p.ctrl_y = cy;
    p.n_points = with_points ? 5 : 0;
    p.point_x = px;
    p.point_y = py;
    p.length = 17;
    p.plan_ms = 12;
    return gadpp_path_t_encode(buf, 0, cap, &p);
}

static void decoder_seeds(void)
{
    static uint8_t b[8192];
    int n;
    gadpp_header_t h;
    gadpp_obstacle_t o;
    gadpp_ground_truth_t g;
    gadpp_obstacle_t obs[2];
    gadpp_detection_t d = { 1.5, -2, 0.3, 2.5f };
    gadpp_track_event_t e;

    hdr(&h, 5, 1);
    n = gadpp_header_t_encode(b, 0, sizeof b, &h);
    save("decode_header", "valid", b, (size_t)n);
    obstacle(&o, 3, 4, 5, 1);
    n = gadpp_obstacle_t_encode(b, 0, sizeof b, &o);
    save("decode_obstacle", "square", b, (size_t)n);
    obstacle(&o, 3, 4, 5, 0);
    n = gadpp_obstacle_t_encode(b, 0, sizeof b, &o);
    save("decode_obstacle", "disc", b, (size_t)n);
    memset(&g, 0, sizeof g);
    hdr(&g.hdr, 2001, 4);
    obstacle(&obs[0], 1, 3, 3, 0);
    obstacle(&obs[1], 2, 7, 3, 1);
    g.n_obstacles = 2;
    g.obstacles = obs;
    n = gadpp_ground_truth_t_encode(b, 0, sizeof b, &g);
    save("decode_ground_truth", "two", b, (size_t)n);
    n = gadpp_detection_t_encode(b, 0, sizeof b, &d);
    save("decode_detection", "one", b, (size_t)n);
    n = enc_report(b, sizeof b, 6, 2, 1000000, 3);
    save("decode_report", "three", b, (size_t)n);
    n = enc_heartbeat(b, sizeof b, 6, 2, 1);
    save("decode_heartbeat", "head", b, (size_t)n);
    memset(&e, 0, sizeof e);
    e.kind = GADPP_TRACK_EVENT_T_MOVED;
    obstacle(&e.track, 9, 1, 1, 1);
    n = gadpp_track_event_t_encode(b, 0, sizeof b, &e);
    save("decode_track_event", "moved", b, (size_t)n);
    n = enc_alert(b, sizeof b, 5, 3, 6);
    save("decode_alert", "two", b, (size_t)n);
    n = enc_robot(b, sizeof b, 3, 2, 2);
    save("decode_robot_state", "waiting", b, (size_t)n);
    n = enc_path(b, sizeof b, 3, 10, 1);
    save("decode_path", "points", b, (size_t)n);
    n = enc_path(b, sizeof b, 3, 10, 0);
    save("decode_path", "ctrl-only", b, (size_t)n);
}

static void fw_seeds(void)
{
    static uint8_t b[4096], f[4096 + FW_FRAME_OVERHEAD];
    uint8_t tick = 10, sense[6] = { 20, 10, 16, 226, 240, 20 };
    int64_t seq = 1, t;
    int n, k;
    /* A peer (6) that is head, then goes silent: node 5 hears its reports,
     * then takes over and alerts on what it senses itself. */
    ep_len = 0;
    rec(4, sense, sizeof sense);
    for (k = 0, t = 1000000; k < 8; k++, t += 200000) {
        n = enc_heartbeat(b, sizeof b, 6, seq++, 1);
        rec(2, b, (size_t)n);
        n = enc_report(b, sizeof b, 6, seq++, t + 200000, 2);
        rec(1, b, (size_t)n);
        rec(0, &tick, 1);
        rec(0, &tick, 1);
    }
    rec(1, b, (size_t)n);       /* a replay */
    for (k = 0; k < 30; k++)
        rec(0, &tick, 1);
    save("fw_node", "takeover", ep, ep_len);
    ep_len = 0;
    for (k = 0; k < 100; k++)
        rec(0, &tick, 1);
    rec(4, sense, sizeof sense);
    for (k = 0; k < 40; k++)
        rec(0, &tick, 1);
    save("fw_node", "alone", ep, ep_len);

    ep_len = 0;
    n = enc_report(b, sizeof b, 6, 1, 1000000, 2);
    k = fw_frame_encode(f, sizeof f, FW_CHAN_REPORT, b, (size_t)n);
    memcpy(ep, f, (size_t)k);
    ep_len = (size_t)k;
    n = enc_heartbeat(b, sizeof b, 6, 2, 0);
    k = fw_frame_encode(f, sizeof f, FW_CHAN_HEARTBEAT, b, (size_t)n);
    memcpy(ep + ep_len, f, (size_t)k);
    ep_len += (size_t)k;
    save("fw_frame", "report-heartbeat", ep, ep_len);
}

static void bs_seeds(void)
{
    static uint8_t b[8192];
    int n;
    ep_len = 0;
    n = enc_robot(b, sizeof b, 1, 2, 2);
    rec(1, b, (size_t)n);
    rec(3, NULL, 0);
    n = enc_heartbeat(b, sizeof b, 5, 1, 1);
    rec(2, b, (size_t)n);
    n = enc_alert(b, sizeof b, 5, 2, 6);
    rec(0, b, (size_t)n);
    rec(0, b, (size_t)n);   /* a duplicate */
    n = enc_robot(b, sizeof b, 2, 2.5, 2.2);
    rec(1, b, (size_t)n);
    rec(3, NULL, 0);
    save("bs_node", "episode", ep, ep_len);
    ep_len = 0;
    n = enc_alert(b, sizeof b, 6, 9, 4);
    rec(0, b, (size_t)n);
    rec(0, b, (size_t)n - 7);   /* truncated */
    save("bs_node", "alerts", ep, ep_len);
    /* An alert, one of another boot of the same head at the same time, the
     * first again. */
    ep_len = 0;
    n = enc_alert(b, sizeof b, 5, 4, 6);
    rec(0, b, (size_t)n);
    b[30] ^= 1;
    rec(0, b, (size_t)n);
    b[30] ^= 1;
    rec(0, b, (size_t)n);
    save("bs_node", "boot-flap", ep, ep_len);
}

static void robot_seeds(void)
{
    static uint8_t b[8192];
    uint8_t pos[4] = { 200, 0, 200, 0 }, drove = 5;
    int n;
    ep_len = 0;
    rec(1, pos, sizeof pos);
    n = enc_path(b, sizeof b, 1, 10, 1);
    rec(0, b, (size_t)n);
    rec(0, b, (size_t)n);   /* a replay */
    rec(2, &drove, 1);
    n = enc_path(b, sizeof b, 2, 11, 0);
    rec(0, b, (size_t)n);
    n = enc_path(b, sizeof b, 3, 9, 1);
    rec(0, b, (size_t)n);   /* an older plan */
    save("robot_accept", "episode", ep, ep_len);
    /* A path, one message of another base-station boot, the path again. */
    ep_len = 0;
    rec(1, pos, sizeof pos);
    n = enc_path(b, sizeof b, 1, 10, 1);
    rec(0, b, (size_t)n);
    b[30] ^= 1;                 /* the first byte of boot_id (offset 30, auth.h) */
    rec(0, b, (size_t)n);
    b[30] ^= 1;
    rec(0, b, (size_t)n);
    save("robot_accept", "boot-flap", ep, ep_len);
}

/* The base station's picture: two movers seen 0.2 s before the message. */
static int enc_tracks(uint8_t *buf, int cap, int64_t seq)
{
    gadpp_tracks_t m;
    gadpp_track_t t[2];
    int i;
    memset(&m, 0, sizeof m);
    hdr(&m.hdr, 1000, seq);
    for (i = 0; i < 2; i++) {
        memset(&t[i], 0, sizeof t[i]);
        t[i].id = 3 + i;
        t[i].x = 5 + 6 * i;
        t[i].y = 8;
        t[i].vx = i ? -0.7 : 0.4;
        t[i].vy = 0.2;
        t[i].radius = 0.8;
        t[i].pos_sigma = 0.15;
        t[i].vel_sigma = 0.3;
        t[i].utime = m.hdr.utime - 200000;
    }
    m.n_tracks = 2;
    m.tracks = t;
    return gadpp_tracks_t_encode(buf, 0, cap, &m);
}

static void tracks_seeds(void)
{
    static uint8_t b[4096];
    uint8_t tick = 10;
    int n;
    ep_len = 0;
    n = enc_tracks(b, sizeof b, 1);
    rec(0, b, (size_t)n);
    rec(0, b, (size_t)n);       /* a replay */
    rec(1, &tick, 1);
    n = enc_tracks(b, sizeof b, 2);
    rec(0, b, (size_t)n);
    rec(0, b, (size_t)n - 9);   /* truncated */
    b[30] ^= 1;                 /* another boot (boot_id's first byte, auth.h) */
    rec(0, b, (size_t)n);
    save("robot_tracks", "episode", ep, ep_len);
}

/* One scan_t: a wall all round at 8 m but for beams [b0, b0 + 12), a
 * mover at 3 m, and beam 5 dropped. */
static int enc_scan(uint8_t *buf, int cap, int64_t seq, int b0)
{
    static float ranges[360];
    gadpp_scan_t m;
    int i;
    memset(&m, 0, sizeof m);
    hdr(&m.hdr, 2001, seq);
    m.sense_utime = m.hdr.utime;
    m.x = 10;
    m.y = 10;
    m.heading = 0.25;
    m.angle_min = -3.14159265f;
    m.angle_step = 6.2831853f / 360;
    m.range_max = 10;
    m.n_ranges = 360;
    for (i = 0; i < 360; i++)
        ranges[i] = i == 5 ? 0.0f : i >= b0 && i < b0 + 12 ? 3.0f : 8.0f;
    m.ranges = ranges;
    return gadpp_scan_t_encode(buf, 0, cap, &m);
}

static void tracker_seeds(void)
{
    static uint8_t b[8192];
    uint8_t compact[4 + 90];
    int n, k;
    n = enc_scan(b, sizeof b, 1, 100);
    save("decode_scan", "mover", b, (size_t)n);
    /* A mover sweeping across five sweeps, then a sweep of another time. */
    ep_len = 0;
    for (k = 0; k < 5; k++) {
        n = enc_scan(b, sizeof b, k + 1, 100 + k);
        rec(0, b, (size_t)n);
    }
    n = enc_scan(b, sizeof b, 2, 100);  /* older than the last: dropped as "time" */
    rec(0, b, (size_t)n);
    save("robot_tracker", "scan-episode", ep, ep_len);
    /* The compact form: a robot at (5, 5), 90 beams, a post moving round. */
    ep_len = 0;
    compact[0] = 0xf4; compact[1] = 0x01; compact[2] = 0xf4; compact[3] = 0x01; /* 500 cm */
    for (k = 0; k < 6; k++) {
        int i;
        for (i = 0; i < 90; i++)
            compact[4 + i] = i >= 20 + k && i < 24 + k ? 60 : 0;
        rec(1, compact, sizeof compact);
    }
    save("robot_tracker", "compact-episode", ep, ep_len);
}

/* The M4F planner link: a request (a small field, a previous plan), its
 * reply, an error and a ready frame, one after another. */
static void link_seeds(void)
{
    static uint8_t cells[12 * 9], buf[1 << 14];
    static gadpp_plan_result prev;
    gadpp_planner_config cfg;
    gadpp_field f;
    gadpp_pose pose;
    gadpp_vec2 goal, o;
    size_t len = 0;
    int n, i;
    o.x = o.y = 0;
    if (gadpp_field_init(&f, cells, sizeof cells, 12, 9, 1, o) != 0)
        die("gadpp_field_init");
    for (i = 30; i < 40; i++)
        cells[i] = 1;
    gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
    pose.p.x = 1.5f;
    pose.p.y = 1.5f;
    pose.heading = 0.5f;
    goal.x = 10.5f;
    goal.y = 7.5f;
    prev.n_ctrl = 4;
    prev.degree = 3;
    prev.valid = 1;
    for (i = 0; i < 4; i++) {
        prev.ctrl[i].x = 1.5f + 3.0f * (float)i;
        prev.ctrl[i].y = 1.5f + 2.0f * (float)i;
    }
    n = bs_link_encode_request(buf, sizeof buf, 1u, 1, &cfg, &f, pose, goal, &prev);
    if (n < 0)
        die("bs_link_encode_request");
    save("bs_link", "request", buf, (size_t)n);
    save("bs_link", "request_payload", buf + 6, (size_t)n - 10);
    len = (size_t)n;
    n = bs_link_encode_reply(buf + len, sizeof buf - len, 1u, 0, &prev, 123456u, 3000u);
    if (n < 0)
        die("bs_link_encode_reply");
    len += (size_t)n;
    n = bs_link_encode_error(buf + len, sizeof buf - len, 2u, -3);
    len += n > 0 ? (size_t)n : 0;
    n = bs_link_encode_ready(buf + len, sizeof buf - len, 360000u);
    len += n > 0 ? (size_t)n : 0;
    save("bs_link", "session", buf, len);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: gadpp-fuzz-seeds DIR\n");
        return 2;
    }
    root = argv[1];
    if (mkdir(root, 0755) != 0 && errno != EEXIST)
        die(root);
    decoder_seeds();
    fw_seeds();
    bs_seeds();
    link_seeds();
    robot_seeds();
    tracks_seeds();
    tracker_seeds();
    return 0;
}
