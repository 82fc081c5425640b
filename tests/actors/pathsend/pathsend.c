/*
 * pathsend.c - gadpp-path-send: publish one path_t, as a base station would.
 *
 *   gadpp-path-send (--points FILE | --line "X,Y X,Y ...") --plan-id N
 *                   [--seq S] [--boot-id B] [--sender ID] [--ctrl-only DEGREE]
 *                   [--wait-state SECONDS [--after-sim T] [--from-robot]]
 *                   [--lcm-url URL]
 *
 * FILE is either text ("x y" per line, '#' comments) or JSON: the numbers
 * of the first array after a "points" key (or of the first array in the
 * file), read as x, y pairs: [[x, y], ...] or [x, y, x, y, ...].
 * --ctrl-only sends the points as the control points of a composite Bezier
 * of that degree and no polyline (the robot flattens them).
 * --wait-state waits up to SECONDS for a robot_state_t first (multicast has
 * no history: a path sent before the robot listens is lost); --after-sim
 * also waits until the robot's state says sim time >= T seconds;
 * --from-robot (with --wait-state) puts the robot's position from that
 * state in front of the points, as a base station plans from the pose the
 * robot reported.
 * The defaults (seq = plan id, boot id 1, sender 1000) make separate runs
 * look like one base station boot, so the robot's seq rules apply to them.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/lcm.h>

#include <gadpp_host/cli.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/simclock.h>

#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"

#define MAX_POINTS 8192

static double g_x[MAX_POINTS], g_y[MAX_POINTS];

static int parse_int64(const char *opt, const char *s, long long *out)
{
    char *end;
    errno = 0;
    *out = strtoll(s, &end, 10);
    if (end == s || *end || errno) {
        fprintf(stderr, "gadpp-path-send: %s \"%s\": not an integer\n", opt, s);
        return -1;
    }
    return 0;
}

/* Numbers of one JSON array (nested arrays flattened), from *p at '['. */
static int json_numbers(const char *p, double *v, int cap, const char *name)
{
    int depth = 0, n = 0;
    for (; *p; p++) {
        if (*p == '[') {
            depth++;
        } else if (*p == ']') {
            if (--depth == 0)
                return n;
        } else if (depth > 0 && (*p == '-' || *p == '+' || *p == '.' || (*p >= '0' && *p <= '9'))) {
            char *end;
            double d = strtod(p, &end);
            if (end == p || !isfinite(d)) {
                fprintf(stderr, "gadpp-path-send: %s: bad number near \"%.12s\"\n", name, p);
                return -1;
            }
            if (n == cap) {
                fprintf(stderr, "gadpp-path-send: %s: more than %d numbers\n", name, cap);
                return -1;
            }
            v[n++] = d;
            p = end - 1;
        } else if (depth > 0 && !(*p == ',' || *p == ' ' || *p == '\t' || *p == '\n' ||
                                  *p == '\r')) {
            fprintf(stderr, "gadpp-path-send: %s: unexpected '%c' in the points array\n",
                    name, *p);
            return -1;
        }
    }
    fprintf(stderr, "gadpp-path-send: %s: unterminated array\n", name);
    return -1;
}

/* Reads FILE into g_x/g_y; returns the number of points or -1. */
static int read_points(const char *path)
{
    FILE *f = fopen(path, "rb");
    static char buf[1 << 20];
    static double v[2 * MAX_POINTS];
    size_t len;
    int n, i;
    const char *p;
    if (!f) {
        fprintf(stderr, "gadpp-path-send: %s: %s\n", path, strerror(errno));
        return -1;
    }
    len = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[len] = '\0';
    p = buf;
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
        p++;
    if (*p == '[' || *p == '{') {
        const char *k = strstr(p, "\"points\"");
        const char *a = strchr(k ? k : p, '[');
        if (!a) {
            fprintf(stderr, "gadpp-path-send: %s: no points array\n", path);
            return -1;
        }
        n = json_numbers(a, v, 2 * MAX_POINTS, path);
        if (n < 0)
            return -1;
    } else {
        /* text: "x y" per line */
        char *line, *save = NULL;
        int ln = 0;
        n = 0;
        for (line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
            char *h = strchr(line, '#'), *end;
            double x, y;
            ln++;
            if (h)
                *h = '\0';
            while (*line == ' ' || *line == '\t' || *line == '\r')
                line++;
            if (!*line)
                continue;
            x = strtod(line, &end);
            if (end == line)
                goto bad;
            line = end;
            y = strtod(line, &end);
            if (end == line)
                goto bad;
            while (*end == ' ' || *end == '\t' || *end == '\r')
                end++;
            if (*end || n + 2 > 2 * MAX_POINTS)
                goto bad;
            v[n++] = x;
            v[n++] = y;
            continue;
        bad:
            fprintf(stderr, "gadpp-path-send: %s:%d: expected \"x y\"\n", path, ln);
            return -1;
        }
    }
    if (n % 2) {
        fprintf(stderr, "gadpp-path-send: %s: odd count of numbers (%d)\n", path, n);
        return -1;
    }
    for (i = 0; i < n / 2; i++) {
        g_x[i] = v[2 * i];
        g_y[i] = v[2 * i + 1];
    }
    return n / 2;
}

static int parse_line(const char *s)
{
    int n = 0;
    while (*s) {
        char *end;
        double x, y;
        while (*s == ' ')
            s++;
        if (!*s)
            break;
        x = strtod(s, &end);
        if (end == s || *end != ',')
            goto bad;
        s = end + 1;
        y = strtod(s, &end);
        if (end == s || (*end && *end != ' '))
            goto bad;
        s = end;
        if (n == MAX_POINTS)
            goto bad;
        g_x[n] = x;
        g_y[n] = y;
        n++;
    }
    return n;
bad:
    fprintf(stderr, "gadpp-path-send: --line: expected \"X,Y X,Y ...\" near \"%.16s\"\n", s);
    return -1;
}

typedef struct waiter {
    int got;
    double sim_t;
    double x, y;
    long bad;               /* not one well-formed robot_state_t: never decoded */
} waiter;

/* Raw bytes, not lcm-gen's _subscribe: its handler would decode whatever
 * arrives on the channel, trailing bytes and all; only one complete
 * robot_state_t (gadpp_msgs/msg_wire.h) is decoded, a bad one is counted and
 * the first one's reason printed. */
static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    waiter *w = user;
    gadpp_robot_state_t m;
    gadpp_wire_why why;
    if (!gadpp_msg_wire_check(GADPP_MSG_ROBOT_STATE, rb->data, rb->data_size, &why) ||
        gadpp_robot_state_t_decode(rb->data, 0, (int)rb->data_size, &m) != (int)rb->data_size) {
        if (!w->bad++)
            fprintf(stderr, "gadpp-path-send: robot_state_t on %s skipped: %s\n", ch,
                    why.fault ? why.text : "LCM's decoder refused it");
        return;
    }
    w->got = 1;
    w->sim_t = (double)m.hdr.utime / 1e6;
    w->x = m.x;
    w->y = m.y;
    gadpp_robot_state_t_decode_cleanup(&m);
}

static const char help[] =
    "gadpp-path-send - publishes one GADPP_PATH message (test actor)\n"
    "usage: gadpp-path-send (--points FILE | --line \"X,Y ...\") --plan-id N [--seq S] [--boot-id B]\n"
    "                       [--sender ID] [--ctrl-only DEGREE]\n"
    "                       [--wait-state S [--after-sim T] [--from-robot]] [--lcm-url URL]\n"
    "  --points FILE     the path's points, one \"X Y\" per line\n"
    "  --line \"X,Y ...\"  the points on the command line\n"
    "  --plan-id N, --seq S, --boot-id B, --sender ID   the message's header\n"
    "  --ctrl-only DEGREE  send the points as control points of this degree\n"
    "  --wait-state S    wait up to S seconds for a GADPP_ROBOT_STATE first; --after-sim T\n"
    "                    until its time passes T; --from-robot: start at its position\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--points", 1}, {"--line", 1}, {"--lcm-url", 1}, {"--plan-id", 1}, {"--seq", 1}, {"--boot-id", 1}, {"--sender", 1}, {"--ctrl-only", 1}, {"--wait-state", 1}, {"--after-sim", 1}, {"--from-robot", 0}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *points = NULL, *line = NULL, *url = NULL;
    long long plan = -1, seq = -1, boot = 1, sender = GADPP_SENDER_BASESTATION, deg = 0;
    double wait_s = 0, after = -1;
    int i, n, r, from_robot = 0;
    const char *o, *v;
    gadpp_cli cli;
    lcm_t *lcm;
    gadpp_path_t m;

    gadpp_cli_begin(&cli, "gadpp-path-send", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &v)) > 0) {
        if (!strcmp(o, "--from-robot")) {
            from_robot = 1;
            continue;
        }
        if (!strcmp(o, "--points"))
            points = v;
        else if (!strcmp(o, "--line"))
            line = v;
        else if (!strcmp(o, "--lcm-url"))
            url = v;
        else if (!strcmp(o, "--plan-id")) {
            if (parse_int64(o, v, &plan) < 0)
                return 2;
        } else if (!strcmp(o, "--seq")) {
            if (parse_int64(o, v, &seq) < 0)
                return 2;
        } else if (!strcmp(o, "--boot-id")) {
            if (parse_int64(o, v, &boot) < 0)
                return 2;
        } else if (!strcmp(o, "--sender")) {
            if (parse_int64(o, v, &sender) < 0)
                return 2;
        } else if (!strcmp(o, "--ctrl-only")) {
            if (parse_int64(o, v, &deg) < 0 || deg < 1)
                return 2;
        } else if (!strcmp(o, "--wait-state")) {
            if (gadpp_cli_number("gadpp-path-send", o, v, 0, 1e6, &wait_s) < 0)
                return 2;
        } else if (!strcmp(o, "--after-sim")) {
            if (gadpp_cli_number("gadpp-path-send", o, v, 0, 1e9, &after) < 0)
                return 2;
        }
    }
    if (r < 0)
        return cli.status;
    if ((!points) == (!line) || plan < 0)
        return gadpp_cli_usage(&cli, "give --points or --line, and --plan-id");
    n = points ? read_points(points) : parse_line(line);
    if (n < 0)
        return 2;
    if (seq < 0)
        seq = plan;
    if (!url && !getenv("LCM_DEFAULT_URL"))
        url = GADPP_LCM_URL_DEFAULT;
    lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "gadpp-path-send: lcm_create failed\n");
        return 1;
    }
    if (wait_s > 0) {
        waiter w = {0, 0, 0, 0, 0};
        int64_t until = gadpp_mono_us() + (int64_t)(wait_s * 1e6);
        lcm_subscription_t *sub = lcm_subscribe(lcm, GADPP_CHAN_ROBOT_STATE, on_state, &w);
        while (gadpp_mono_us() < until && (!w.got || w.sim_t < after))
            lcm_handle_timeout(lcm, 50);
        lcm_unsubscribe(lcm, sub);
        if (!w.got || w.sim_t < after) {
            fprintf(stderr, "gadpp-path-send: no robot state%s within %.1f s", after >= 0 ?
                    " at the requested sim time" : "", wait_s);
            if (w.bad)
                fprintf(stderr, " (%ld malformed robot_state_t skipped)", w.bad);
            fputc('\n', stderr);
            lcm_destroy(lcm);
            return 1;
        }
        if (from_robot) {
            if (n == MAX_POINTS) {
                fprintf(stderr, "gadpp-path-send: no room for the robot's position\n");
                lcm_destroy(lcm);
                return 2;
            }
            memmove(g_x + 1, g_x, (size_t)n * sizeof *g_x);
            memmove(g_y + 1, g_y, (size_t)n * sizeof *g_y);
            g_x[0] = w.x;
            g_y[0] = w.y;
            n++;
        }
    } else if (from_robot) {
        fprintf(stderr, "gadpp-path-send: --from-robot needs --wait-state\n");
        lcm_destroy(lcm);
        return 2;
    }
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = (int32_t)sender;
    m.hdr.seq = seq;
    m.hdr.utime = 0;
    m.hdr.boot_id = boot;
    m.plan_id = plan;
    m.based_on_robot_seq = -1;
    if (n > 0) {
        m.start_x = g_x[0];
        m.start_y = g_y[0];
        m.goal_x = g_x[n - 1];
        m.goal_y = g_y[n - 1];
        if (n > 1)
            m.start_heading = atan2(g_y[1] - g_y[0], g_x[1] - g_x[0]);
    }
    if (deg > 0) {
        m.degree = (int16_t)deg;
        m.n_ctrl = (int16_t)n;
        m.ctrl_x = g_x;
        m.ctrl_y = g_y;
    } else {
        m.degree = 1;
        m.n_points = n;
        m.point_x = g_x;
        m.point_y = g_y;
    }
    for (i = 1; i < n; i++)
        m.length += hypot(g_x[i] - g_x[i - 1], g_y[i] - g_y[i - 1]);
    if (gadpp_path_t_publish(lcm, GADPP_CHAN_PATH, &m) < 0) {
        fprintf(stderr, "gadpp-path-send: publish failed\n");
        lcm_destroy(lcm);
        return 1;
    }
    fprintf(stderr, "gadpp-path-send: plan %lld seq %lld, %d %s\n", plan, seq, n,
            deg > 0 ? "control points" : "points");
    lcm_destroy(lcm);
    return 0;
}
