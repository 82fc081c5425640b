/*
 * alert_script.c - gadpp-alert-script: plays a base-station test script
 * (script.h) on LCM: cluster-head alerts at their times, raw malformed
 * bytes, and a robot that reports its state at 10 Hz and, once told to
 * follow, drives along the newest path it receives (newest = highest
 * plan_id; older or repeated plans are ignored, as the robot must).
 */
#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gadpp_host/channels.h>
#include <gadpp_host/simclock.h>

#include "gadpp_alert_t.h"
#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"
#include "script.h"

static volatile int g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

typedef struct robot {
    int placed;
    double x, y, h, speed;
    double goal_x, goal_y, radius;
    gadpp_path_t *path;         /* the plan being followed, owned */
    int seg;
    int arrived;
    int64_t seq;
    int64_t boot_id;
    long paths_seen, paths_ignored;
} robot;

static void on_path(const lcm_recv_buf_t *rb, const char *ch, const gadpp_path_t *msg, void *u)
{
    robot *r = u;
    double best = INFINITY;
    (void)rb;
    (void)ch;
    r->paths_seen++;
    if ((r->path && msg->plan_id <= r->path->plan_id) || msg->n_points < 1) {
        r->paths_ignored++;
        return;
    }
    if (r->path)
        gadpp_path_t_destroy(r->path);
    r->path = gadpp_path_t_copy(msg);
    /* Join the new path where it is closest: it was planned from where the
     * robot was a moment ago. */
    r->seg = 0;
    for (int i = 0; i + 1 < msg->n_points; i++) {
        double d = hypot(msg->point_x[i] - r->x, msg->point_y[i] - r->y);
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
    const gadpp_path_t *p = r->path;
    if (!p || r->arrived || left <= 0)
        return;
    while (left > 0 && r->seg + 1 < p->n_points) {
        double tx = p->point_x[r->seg + 1], ty = p->point_y[r->seg + 1];
        double d = hypot(tx - r->x, ty - r->y);
        if (d > 1e-9)
            r->h = atan2(ty - r->y, tx - r->x);
        if (d <= left) {
            r->x = tx;
            r->y = ty;
            left -= d;
            r->seg++;
        } else {
            r->x += (tx - r->x) * left / d;
            r->y += (ty - r->y) * left / d;
            left = 0;
        }
    }
    if (r->seg + 1 >= p->n_points && hypot(r->x - r->goal_x, r->y - r->goal_y) < 0.05)
        r->arrived = 1;
}

static void publish_robot(lcm_t *lcm, robot *r, int64_t now, double x, double y)
{
    gadpp_robot_state_t s;
    memset(&s, 0, sizeof s);
    s.hdr.version = GADPP_HEADER_T_VERSION;
    s.hdr.sender = GADPP_SENDER_ROBOT;
    s.hdr.seq = ++r->seq;
    s.hdr.utime = now;
    s.hdr.boot_id = r->boot_id;
    s.x = x;
    s.y = y;
    s.heading = r->h;
    s.v = r->path && !r->arrived ? r->speed : 0;
    s.goal_x = r->goal_x;
    s.goal_y = r->goal_y;
    s.radius = r->radius;
    s.plan_id = r->path ? r->path->plan_id : -1;
    s.status = r->arrived ? GADPP_ROBOT_STATE_T_STATUS_ARRIVED
             : r->path   ? GADPP_ROBOT_STATE_T_STATUS_DRIVING
                         : GADPP_ROBOT_STATE_T_STATUS_WAITING;
    gadpp_robot_state_t_publish(lcm, GADPP_CHAN_ROBOT_STATE, &s);
}

static int parse_num(const char *opt, const char *v, double *out)
{
    char *end;
    *out = strtod(v, &end);
    if (end == v || *end || !isfinite(*out)) {
        fprintf(stderr, "gadpp-alert-script: %s \"%s\": expected a number\n", opt, v);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *script_path = NULL, *url = GADPP_LCM_URL_DEFAULT;
    double tail = 2.0, goal_x = NAN, goal_y = NAN, radius = 0.3;
    bs_script sc;
    robot r;
    gadpp_simclock clock;
    lcm_t *lcm;
    char err[512];
    int next = 0;
    int64_t next_tick = 0;
    struct sigaction sa;
    gadpp_path_t_subscription_t *sub;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v) {
            fprintf(stderr, "gadpp-alert-script: %s needs a value\n", a);
            return 2;
        }
        i++;
        if (!strcmp(a, "--script"))
            script_path = v;
        else if (!strcmp(a, "--lcm-url"))
            url = v;
        else if (!strcmp(a, "--tail")) {
            if (parse_num(a, v, &tail))
                return 2;
        } else if (!strcmp(a, "--radius")) {
            if (parse_num(a, v, &radius))
                return 2;
        } else if (!strcmp(a, "--goal")) {
            if (sscanf(v, "%lf,%lf", &goal_x, &goal_y) != 2) {
                fprintf(stderr, "gadpp-alert-script: --goal X,Y\n");
                return 2;
            }
        } else {
            fprintf(stderr, "usage: gadpp-alert-script --script FILE --goal X,Y [--radius R] "
                            "[--lcm-url URL] [--tail S]\n");
            return 2;
        }
    }
    if (!script_path || isnan(goal_x)) {
        fprintf(stderr, "usage: gadpp-alert-script --script FILE --goal X,Y [--radius R] "
                        "[--lcm-url URL] [--tail S]\n");
        return 2;
    }
    if (bs_script_load(script_path, &sc, err, sizeof err)) {
        fprintf(stderr, "gadpp-alert-script: %s\n", err);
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
    r.goal_x = goal_x;
    r.goal_y = goal_y;
    r.radius = radius;
    r.boot_id = gadpp_wall_us();
    sub = gadpp_path_t_subscribe(lcm, GADPP_CHAN_PATH, on_path, &r);
    gadpp_path_t_subscription_set_queue_capacity(sub, 100);
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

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
        if (r.placed && now >= next_tick) {
            drive(&r, 0.1);
            publish_robot(lcm, &r, now, r.x, r.y);
            next_tick = now + 100000;
        }
        lcm_handle_timeout(lcm, 10);
        fflush(stdout);
    }
    printf("robot: at (%.2f, %.2f), plan_id %lld, %s; paths seen %ld, ignored %ld\n", r.x, r.y,
           r.path ? (long long)r.path->plan_id : -1LL, r.arrived ? "arrived" : "not arrived",
           r.paths_seen, r.paths_ignored);
    gadpp_path_t_unsubscribe(lcm, sub);
    if (r.path)
        gadpp_path_t_destroy(r.path);
    lcm_destroy(lcm);
    bs_script_free(&sc);
    return 0;
}
