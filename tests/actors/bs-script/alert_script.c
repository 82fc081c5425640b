/*
 * alert_script.c - gadpp-alert-script: plays a base-station test script
 * (script.h) on LCM: cluster-head alerts at their times, raw malformed
 * bytes, and a robot that reports its state at 10 Hz and, once told to
 * follow, drives along every path the robot's own acceptance rules
 * (robot/path_accept.c, the code gadpp-robot runs) let through: what this
 * stand-in follows is what the real robot would.
 */
#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/map.h>
#include <gadpp_host/scenario.h>
#include <gadpp_host/simclock.h>

#include "gadpp_alert_t.h"
#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"
#include "controller.h"   /* ROBOT_PATH_MAX_POINTS */
#include "path_accept.h"
#include "script.h"

static volatile int g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

/* States remembered for the acceptance's travel rule (as robot/sim.c). */
#define STATE_RING 64

typedef struct robot {
    int placed;
    double x, y, h, speed;
    double goal_x, goal_y, radius;
    robot_accept acc;           /* the robot's own rules (path_accept.h) */
    double *px, *py;            /* the plan being followed, ROBOT_PATH_MAX_POINTS each */
    int n;                      /* its points; 0: no plan yet */
    int64_t plan_id;
    int seg;
    double odometer;            /* metres driven */
    int64_t ring_seq[STATE_RING];
    double ring_dist[STATE_RING];
    long ring_n;
    int arrived;
    int holding;                /* the safety rule stopped it this tick */
    long hold_ticks;
    int64_t seq;
    int64_t boot_id;
    long paths_seen, paths_ignored;
    long paths_malformed;       /* not one well-formed path_t: never decoded */
} robot;

/* ---- heads driven by a scenario's scripted obstacles (--scenario) ----
 * Each cluster's head (its lowest node id) reports, every sensing period,
 * the obstacles within sensing range of any node of its cluster, with
 * their true position and velocity: APPEARED, MOVED or DISAPPEARED against
 * the previous period, and a snapshot of everything every heartbeat. The
 * sensor network's own imperfections are the firmware's business; this
 * source measures the base station. */
#define SCN_MAX_CLUSTERS 64
#define SCN_MAX_OBS 64

typedef struct scn_heads {
    gadpp_scenario scn;
    int n_clusters;
    int cluster_id[SCN_MAX_CLUSTERS];
    int head[SCN_MAX_CLUSTERS];
    int64_t seq[SCN_MAX_CLUSTERS];
    uint8_t seen[SCN_MAX_CLUSTERS][SCN_MAX_OBS];
    double last_x[SCN_MAX_OBS], last_y[SCN_MAX_OBS];
    int64_t next_sense, next_snapshot;
    long alerts;
    double min_clearance;       /* robot surface to obstacle surface, metres */
    long contact_ticks;         /* robot ticks spent touching an obstacle */
    int in_contact;
} scn_heads;

static int scn_heads_init(scn_heads *h, const char *path, char *err, size_t errlen)
{
    memset(h, 0, sizeof *h);
    h->min_clearance = INFINITY;
    if (gadpp_scenario_load(path, &h->scn, err, errlen))
        return -1;
    if (h->scn.n_obstacles > SCN_MAX_OBS) {
        snprintf(err, errlen, "%s: more than %d obstacles", path, SCN_MAX_OBS);
        return -1;
    }
    for (int i = 0; i < h->scn.n_nodes; i++) {
        const gadpp_scn_node *nd = &h->scn.nodes[i];
        int k;
        for (k = 0; k < h->n_clusters && h->cluster_id[k] != nd->cluster; k++)
            ;
        if (k == h->n_clusters) {
            if (k == SCN_MAX_CLUSTERS) {
                snprintf(err, errlen, "%s: more than %d clusters", path, SCN_MAX_CLUSTERS);
                return -1;
            }
            h->cluster_id[k] = nd->cluster;
            h->head[k] = nd->id;
            h->n_clusters++;
        } else if (nd->id < h->head[k]) {
            h->head[k] = nd->id;
        }
    }
    return 0;
}

static int scn_in_cluster_range(const scn_heads *h, int cluster, double x, double y, double r)
{
    for (int i = 0; i < h->scn.n_nodes; i++) {
        const gadpp_scn_node *nd = &h->scn.nodes[i];
        if (nd->cluster == cluster && hypot(nd->x - x, nd->y - y) <= h->scn.sense_range + r)
            return 1;
    }
    return 0;
}

/* Distance from the robot's centre to obstacle o's surface at time t
 * (negative inside); +inf when it is hidden. */
static double scn_clearance(const gadpp_scn_obstacle *o, double t, double px, double py)
{
    double x, y, vx, vy, best = INFINITY;
    int inside = 1;
    if (!gadpp_scn_obstacle_at(o, t, &x, &y, &vx, &vy))
        return INFINITY;
    if (o->shape != 1)
        return hypot(px - x, py - y) - o->radius;
    for (int i = 0; i < o->n_vertices; i++) {
        const gadpp_map_point *a = &o->vertices[i], *b = &o->vertices[(i + 1) % o->n_vertices];
        double ax = x + a->x, ay = y + a->y, ux = b->x - a->x, uy = b->y - a->y;
        double l2 = ux * ux + uy * uy, u = l2 > 0 ? ((px - ax) * ux + (py - ay) * uy) / l2 : 0;
        u = u < 0 ? 0 : u > 1 ? 1 : u;
        best = fmin(best, hypot(px - ax - u * ux, py - ay - u * uy));
        if (ux * (py - ay) - uy * (px - ax) < 0)
            inside = 0;
    }
    return inside ? -best : best;
}

static void scn_heads_tick(scn_heads *h, lcm_t *lcm, int64_t now)
{
    static gadpp_track_event_t ev[SCN_MAX_OBS];
    static double vx[SCN_MAX_OBS][GADPP_SCN_MAX_VERTICES], vy[SCN_MAX_OBS][GADPP_SCN_MAX_VERTICES];
    double t = (double)now * 1e-6;
    int snapshot;
    if (now < h->next_sense)
        return;
    h->next_sense = now + (int64_t)(h->scn.sense_period * 1e6);
    snapshot = now >= h->next_snapshot;
    if (snapshot)
        h->next_snapshot = now + (int64_t)(h->scn.heartbeat_period * 1e6);
    for (int k = 0; k < h->n_clusters; k++) {
        gadpp_alert_t a;
        int n = 0;
        for (int j = 0; j < h->scn.n_obstacles; j++) {
            const gadpp_scn_obstacle *o = &h->scn.obstacles[j];
            double x, y, ox, oy;
            int here = gadpp_scn_obstacle_at(o, t, &x, &y, &ox, &oy) &&
                       scn_in_cluster_range(h, h->cluster_id[k], x, y, o->radius);
            gadpp_track_event_t *e = &ev[n];
            if (!here && !h->seen[k][j])
                continue;
            memset(e, 0, sizeof *e);
            e->track.id = o->id;
            if (here) {
                h->last_x[j] = x;
                h->last_y[j] = y;
            }
            e->track.x = h->last_x[j];
            e->track.y = h->last_y[j];
            e->track.vx = here ? ox : 0;
            e->track.vy = here ? oy : 0;
            e->track.radius = o->radius;
            e->track.shape = (int8_t)(o->shape == 1 ? GADPP_OBSTACLE_T_SHAPE_POLYGON
                                                     : GADPP_OBSTACLE_T_SHAPE_CIRCLE);
            e->track.n_vertices = (int16_t)(o->shape == 1 ? o->n_vertices : 0);
            for (int v = 0; v < e->track.n_vertices; v++) {
                vx[n][v] = o->vertices[v].x;
                vy[n][v] = o->vertices[v].y;
            }
            e->track.vertex_x = vx[n];
            e->track.vertex_y = vy[n];
            e->last_seen_utime = now;
            if (!here) {
                /* Gone, reported where it was last seen; a snapshot simply
                 * leaves it out. */
                h->seen[k][j] = 0;
                if (snapshot)
                    continue;
                e->kind = GADPP_TRACK_EVENT_T_DISAPPEARED;
            } else {
                e->kind = snapshot ? GADPP_TRACK_EVENT_T_PRESENT
                        : h->seen[k][j] ? GADPP_TRACK_EVENT_T_MOVED : GADPP_TRACK_EVENT_T_APPEARED;
                h->seen[k][j] = 1;
            }
            n++;
        }
        if (n == 0 && !snapshot)
            continue;
        memset(&a, 0, sizeof a);
        a.hdr.version = GADPP_HEADER_T_VERSION;
        a.hdr.sender = h->head[k];
        a.hdr.seq = ++h->seq[k];
        a.hdr.utime = now;
        a.hdr.boot_id = 1;
        a.cluster_id = h->cluster_id[k];
        a.head_id = h->head[k];
        a.head_term = 1;
        a.snapshot = (int8_t)snapshot;
        a.n_events = (int16_t)n;
        a.events = ev;
        gadpp_alert_t_publish(lcm, GADPP_CHAN_ALERT, &a);
        h->alerts++;
    }
}

/* How far the robot drove since it published state `seq` (the acceptance's
 * travel hook), or -1 when that state is no longer remembered. */
static double travel_since(void *ctx, int64_t seq)
{
    const robot *r = ctx;
    long n = r->ring_n < STATE_RING ? r->ring_n : STATE_RING;
    for (long i = 0; i < n; i++) {
        long k = (r->ring_n - 1 - i) % STATE_RING;
        if (r->ring_seq[k] == seq)
            return r->odometer - r->ring_dist[k];
    }
    return -1.0;
}

static int64_t clock_now(void *ctx)
{
    return gadpp_simclock_now_us(ctx);
}

/* Every message on GADPP_PATH goes through robot_accept_bytes, which checks
 * the bytes before LCM's decoder could see them (it allocates claimed
 * counts and leaks on a truncated message), then the robot's rules. */
static void on_path_raw(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    robot *r = u;
    double best = INFINITY;
    robot_path_verdict v = robot_accept_bytes(&r->acc, rb->data, rb->data_size, r->x, r->y);
    r->paths_seen++;
    if (v == ROBOT_PATH_DECODE) {
        r->paths_malformed++;
        fprintf(stderr, "gadpp-alert-script: path_t on %s skipped: %s\n", ch, r->acc.reason);
        return;
    }
    if (v != ROBOT_PATH_OK) {
        r->paths_ignored++;
        return;
    }
    memcpy(r->px, r->acc.x, (size_t)r->acc.n * sizeof *r->px);
    memcpy(r->py, r->acc.y, (size_t)r->acc.n * sizeof *r->py);
    r->n = r->acc.n;
    r->plan_id = r->acc.plan_id;
    /* Join the new path where it is closest: it was planned from where the
     * robot was a moment ago. */
    r->seg = 0;
    for (int i = 0; i + 1 < r->n; i++) {
        double d = hypot(r->px[i] - r->x, r->py[i] - r->y);
        if (d < best) {
            best = d;
            r->seg = i;
        }
    }
    r->arrived = 0;
}

static void drive(robot *r, double dt)
{
    double left = r->speed * dt;
    if (!r->n || r->arrived || left <= 0)
        return;
    while (left > 0 && r->seg + 1 < r->n) {
        double tx = r->px[r->seg + 1], ty = r->py[r->seg + 1];
        double d = hypot(tx - r->x, ty - r->y);
        if (d > 1e-9)
            r->h = atan2(ty - r->y, tx - r->x);
        if (d <= left) {
            r->x = tx;
            r->y = ty;
            r->odometer += d;
            left -= d;
            r->seg++;
        } else {
            r->x += (tx - r->x) * left / d;
            r->y += (ty - r->y) * left / d;
            r->odometer += left;
            left = 0;
        }
    }
    if (r->seg + 1 >= r->n && hypot(r->x - r->goal_x, r->y - r->goal_y) < 0.05)
        r->arrived = 1;
}

static void publish_robot(lcm_t *lcm, robot *r, int64_t now, double x, double y)
{
    gadpp_robot_state_t s;
    memset(&s, 0, sizeof s);
    s.hdr.version = GADPP_HEADER_T_VERSION;
    s.hdr.sender = GADPP_SENDER_ROBOT;
    s.hdr.seq = ++r->seq;
    r->ring_seq[r->ring_n % STATE_RING] = s.hdr.seq;
    r->ring_dist[r->ring_n % STATE_RING] = r->odometer;
    r->ring_n++;
    s.hdr.utime = now;
    s.hdr.boot_id = r->boot_id;
    s.x = x;
    s.y = y;
    s.heading = r->h;
    s.v = r->n && !r->arrived ? r->speed : 0;
    s.goal_x = r->goal_x;
    s.goal_y = r->goal_y;
    s.radius = r->radius;
    s.plan_id = r->n ? r->plan_id : -1;
    s.status = r->arrived ? GADPP_ROBOT_STATE_T_STATUS_ARRIVED
             : r->holding ? GADPP_ROBOT_STATE_T_STATUS_HOLDING
             : r->n      ? GADPP_ROBOT_STATE_T_STATUS_DRIVING
                         : GADPP_ROBOT_STATE_T_STATUS_WAITING;
    gadpp_robot_state_t_publish(lcm, GADPP_CHAN_ROBOT_STATE, &s);
}

/* --tail and --radius: seconds and metres, neither negative. */
static int parse_num(const char *opt, const char *v, double *out)
{
    return gadpp_cli_number("gadpp-alert-script", opt, v, 0, 1e6, out);
}

/* "X,Y": two finite numbers and nothing else. Returns 0 or -1. */
static int parse_xy(const char *s, double *x, double *y)
{
    char *end;
    *x = strtod(s, &end);
    if (end == s || *end != ',' || !isfinite(*x))
        return -1;
    s = end + 1;
    *y = strtod(s, &end);
    return end == s || *end || !isfinite(*y) ? -1 : 0;
}

static const char help[] =
    "gadpp-alert-script - plays a script of alerts and robot states to the base station (test actor)\n"
    "usage: gadpp-alert-script --script FILE --goal X,Y (--map FILE | --scenario FILE)\n"
    "                          [--radius R] [--lcm-url URL] [--tail S]\n"
    "  --script FILE    the script (tests/actors/bs-script/script.h)\n"
    "  --goal X,Y       the robot's goal\n"
    "  --radius R       robot radius, metres\n"
    "  --map FILE       the field, whose bounds the robot's path rules check\n"
    "  --scenario FILE  send heartbeats for the scenario's cluster heads (its map is the field)\n"
    "  --tail S         keep running S seconds after the script\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--script", 1}, {"--scenario", 1}, {"--map", 1}, {"--lcm-url", 1}, {"--tail", 1}, {"--radius", 1}, {"--goal", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *script_path = NULL, *url = GADPP_LCM_URL_DEFAULT, *scn_path = NULL, *map_path = NULL;
    static scn_heads heads;
    double tail = 2.0, goal_x = NAN, goal_y = NAN, radius = 0.3;
    bs_script sc;
    robot r;
    gadpp_simclock clock;
    lcm_t *lcm;
    char err[512];
    int next = 0, pr;
    const char *a, *v;
    gadpp_cli cli;
    int64_t next_tick = 0;
    lcm_subscription_t *sub;

    gadpp_cli_begin(&cli, "gadpp-alert-script", help, opts, 0, argc, argv);
    while ((pr = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--script"))
            script_path = v;
        else if (!strcmp(a, "--scenario"))
            scn_path = v;
        else if (!strcmp(a, "--map"))
            map_path = v;
        else if (!strcmp(a, "--lcm-url"))
            url = v;
        else if (!strcmp(a, "--tail")) {
            if (parse_num(a, v, &tail))
                return 2;
        } else if (!strcmp(a, "--radius")) {
            if (parse_num(a, v, &radius))
                return 2;
        } else if (!strcmp(a, "--goal")) {
            if (parse_xy(v, &goal_x, &goal_y) < 0) {
                fprintf(stderr, "gadpp-alert-script: --goal \"%s\": expected X,Y\n", v);
                return 2;
            }
        }
    }
    if (pr < 0)
        return cli.status;
    if (!script_path || isnan(goal_x))
        return gadpp_cli_usage(&cli, "--script FILE and --goal X,Y are required");
    if (!map_path == !scn_path)
        return gadpp_cli_usage(&cli, "one of --map FILE and --scenario FILE is required (the field "
                                     "the robot's path rules check)");
    if (bs_script_load(script_path, &sc, err, sizeof err)) {
        fprintf(stderr, "gadpp-alert-script: %s\n", err);
        return 1;
    }
    if (scn_path && scn_heads_init(&heads, scn_path, err, sizeof err)) {
        fprintf(stderr, "gadpp-alert-script: %s\n", err);
        bs_script_free(&sc);
        return 1;
    }
    if (gadpp_simclock_from_env(&clock, err, (int)sizeof err)) {
        fprintf(stderr, "gadpp-alert-script: %s\n", err);
        bs_script_free(&sc);
        return 1;
    }
    lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "gadpp-alert-script: lcm_create(\"%s\") failed\n", url);
        bs_script_free(&sc);
        return 1;
    }
    memset(&r, 0, sizeof r);
    {
        robot_accept_config ac = {0};
        gadpp_map m;
        const gadpp_map *field = scn_path ? &heads.scn.map : &m;
        if (map_path && gadpp_map_load(map_path, &m, err, sizeof err)) {
            fprintf(stderr, "gadpp-alert-script: %s\n", err);
            lcm_destroy(lcm);
            bs_script_free(&sc);
            return 1;
        }
        ac.field_x0 = field->origin_x;
        ac.field_y0 = field->origin_y;
        ac.field_x1 = field->origin_x + field->width;
        ac.field_y1 = field->origin_y + field->height;
        if (map_path)
            gadpp_map_free(&m);
        r.px = malloc(ROBOT_PATH_MAX_POINTS * sizeof *r.px);
        r.py = malloc(ROBOT_PATH_MAX_POINTS * sizeof *r.py);
        if (!r.px || !r.py || robot_accept_init(&r.acc, &ac, err, sizeof err) < 0) {
            fprintf(stderr, "gadpp-alert-script: %s\n", r.px && r.py ? err : "out of memory");
            free(r.px);
            free(r.py);
            lcm_destroy(lcm);
            bs_script_free(&sc);
            return 1;
        }
        r.acc.travel = travel_since;
        r.acc.travel_ctx = &r;
        robot_accept_set_clock(&r.acc, clock_now, &clock);
    }
    r.goal_x = goal_x;
    r.goal_y = goal_y;
    r.radius = radius;
    r.boot_id = gadpp_wall_us();
    sub = lcm_subscribe(lcm, GADPP_CHAN_PATH, on_path_raw, &r);
    lcm_subscription_set_queue_capacity(sub, 100);
    gadpp_cli_catch_stop(on_signal);

    while (!g_stop) {
        int64_t now = gadpp_simclock_now_us(&clock);
        double t = (double)now * 1e-6;
        while (next < sc.n && sc.cmds[next].t <= t) {
            bs_cmd *c = &sc.cmds[next++];
            switch (c->kind) {
            case BS_CMD_ROBOT:
                r.placed = 1;
                r.x = c->x;
                r.y = c->y;
                r.h = c->h;
                break;
            case BS_CMD_FOLLOW:
                r.speed = c->x;
                break;
            case BS_CMD_ALERT:
                c->alert.hdr.version = GADPP_HEADER_T_VERSION;
                c->alert.hdr.utime = now;
                for (int k = 0; k < c->alert.n_events; k++)
                    c->alert.events[k].last_seen_utime = now;
                gadpp_alert_t_publish(lcm, GADPP_CHAN_ALERT, &c->alert);
                printf("t=%.2f alert sender=%d seq=%lld events=%d%s\n", t, (int)c->alert.hdr.sender,
                       (long long)c->alert.hdr.seq, (int)c->alert.n_events, c->drop ? " (bad)" : "");
                break;
            case BS_CMD_RAW:
                lcm_publish(lcm, c->channel, c->raw, (unsigned)c->raw_len);
                break;
            case BS_CMD_BADROBOT:
                publish_robot(lcm, &r, now, c->x, c->y);
                break;
            }
        }
        if (next >= sc.n && t > (sc.n ? sc.cmds[sc.n - 1].t : 0) + tail)
            break;
        if (scn_path)
            scn_heads_tick(&heads, lcm, now);
        /* With a robot that drives, the run ends when it has arrived. */
        if (r.arrived && scn_path)
            break;
        if (r.placed && now >= next_tick) {
            double bx = r.x, by = r.y, bh = r.h;
            int bseg = r.seg;
            drive(&r, 0.1);
            /* With the scenario's obstacles known, the robot keeps the
             * safety rule a real one has on board: it does not drive
             * closer to an obstacle it is about to touch (it holds). */
            r.holding = 0;
            if (scn_path) {
                double before = INFINITY, after = INFINITY;
                for (int j = 0; j < heads.scn.n_obstacles; j++) {
                    before = fmin(before, scn_clearance(&heads.scn.obstacles[j], t, bx, by) - r.radius);
                    after = fmin(after, scn_clearance(&heads.scn.obstacles[j], t, r.x, r.y) - r.radius);
                }
                if (after < 0.15 && after < before) {
                    r.x = bx;
                    r.y = by;
                    r.h = bh;
                    r.seg = bseg;
                    r.holding = 1;
                    r.hold_ticks++;
                }
            }
            if (scn_path) {
                double cl = INFINITY;
                for (int j = 0; j < heads.scn.n_obstacles; j++)
                    cl = fmin(cl, scn_clearance(&heads.scn.obstacles[j], t, r.x, r.y) - r.radius);
                if (cl < heads.min_clearance)
                    heads.min_clearance = cl;
                if (cl < 0) {
                    if (!heads.in_contact)
                        printf("t=%.2f contact at (%.2f, %.2f)%s, plan %lld\n", t, r.x, r.y,
                               r.holding ? " while holding" : "", r.n ? (long long)r.plan_id : -1LL);
                    heads.contact_ticks++;
                }
                heads.in_contact = cl < 0;
            }
            publish_robot(lcm, &r, now, r.x, r.y);
            next_tick = now + 100000;
        }
        lcm_handle_timeout(lcm, 10);
        fflush(stdout);
    }
    printf("robot: at (%.2f, %.2f), plan_id %lld, %s; paths seen %ld, ignored %ld", r.x, r.y,
           r.n ? (long long)r.plan_id : -1LL, r.arrived ? "arrived" : "not arrived",
           r.paths_seen, r.paths_ignored);
    if (r.paths_malformed)
        printf(", %ld malformed (not decoded)", r.paths_malformed);
    printf("\n");
    lcm_unsubscribe(lcm, sub);
    robot_accept_free(&r.acc);
    free(r.px);
    free(r.py);
    lcm_destroy(lcm);
    if (scn_path) {
        printf("heads: %ld alerts from %d clusters\n", heads.alerts, heads.n_clusters);
        printf("obstacles: min clearance %.3f m, %ld ticks in contact, %ld ticks holding\n",
               heads.min_clearance, heads.contact_ticks, r.hold_ticks);
        gadpp_scenario_free(&heads.scn);
    }
    bs_script_free(&sc);
    return 0;
}
