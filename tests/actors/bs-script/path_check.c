/*
 * path_check.c - gadpp-path-check: listens to GADPP_PATH and checks every
 * path the base station publishes, independently of the base station's
 * own code:
 *  - the message: one complete path_t (gadpp_msgs/msg_wire.h), version,
 *    sender = base station, header seq strictly increasing per boot, a new
 *    plan_id above every earlier one over the whole run (restarts
 *    included), control points and polyline consistent, the polyline from
 *    the start pose to the goal;
 *  - a re-send of the plan in use (the base station repeats it while the
 *    robot is heard): the same plan_id with a body identical to the
 *    plan's first copy, only the header new; counted, not re-checked;
 *  - the geometry, with the core's field queries: the polyline touches no
 *    cell of the map or of the obstacles alerted in the script up to the
 *    alert seqs the path says it is based on (alerts marked `drop` never
 *    count), inflated by the robot radius less two cells of grid slack.
 * Writes a JSON report; exits 1 on any violation or when fewer paths than
 * --min-paths arrived, or when an --expect-based SENDER:SEQ alert was never
 * the basis of a path.
 */
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp/field.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/map.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/simclock.h>

#include "gadpp_path_t.h"
#include "script.h"

static volatile int g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

#define MAX_EXPECT 32
#define MAX_REPORT 64

typedef struct checker {
    bs_script sc;
    gadpp_map map;
    gadpp_field field;
    uint8_t *static_cells;
    double radius, goal_x, goal_y;
    long paths, violations, malformed, resent;
    int64_t last_plan_id;
    uint64_t last_body;     /* digest of the last new plan's bytes after the header */
    int64_t last_boot, last_seq;
    int32_t expect_sender[MAX_EXPECT];
    int64_t expect_seq[MAX_EXPECT];
    int expect_met[MAX_EXPECT];
    int n_expect;
    char report[MAX_REPORT][200];
    int n_report;
} checker;

static void violation(checker *c, const char *fmt, long long a, double b)
{
    c->violations++;
    if (c->n_report < MAX_REPORT)
        snprintf(c->report[c->n_report++], sizeof c->report[0], fmt, a, b);
    fprintf(stderr, "path-check: ");
    fprintf(stderr, fmt, a, b);
    fputc('\n', stderr);
}

static int64_t based_seq(const gadpp_path_t *p, int32_t sender)
{
    for (int i = 0; i < p->n_alerts; i++)
        if (p->alert_sender[i] == sender)
            return p->alert_seq[i];
    return -1;
}

/* Replays the script's alerts the path is based on, with the world's rules
 * (snapshot replaces a cluster, disappeared removes), into the field. */
typedef struct live {
    int32_t cluster, id;
    const gadpp_obstacle_t *o;
} live;

static int draw_obstacles(checker *c, const gadpp_path_t *p)
{
    static live L[4096];
    int n = 0;
    for (int k = 0; k < c->sc.n; k++) {
        const bs_cmd *cmd = &c->sc.cmds[k];
        const gadpp_alert_t *a = &cmd->alert;
        if (cmd->kind != BS_CMD_ALERT || cmd->drop || a->hdr.seq > based_seq(p, a->hdr.sender))
            continue;
        if (a->snapshot) {
            int m = 0;
            for (int i = 0; i < n; i++)
                if (L[i].cluster != a->cluster_id)
                    L[m++] = L[i];
            n = m;
        }
        for (int e = 0; e < a->n_events; e++) {
            const gadpp_track_event_t *ev = &a->events[e];
            int i;
            for (i = 0; i < n && !(L[i].cluster == a->cluster_id && L[i].id == ev->track.id); i++)
                ;
            if (ev->kind == 2) {
                if (i < n)
                    L[i] = L[--n];
                continue;
            }
            if (i == n && n < 4096)
                n++;
            if (i < n) {
                L[i].cluster = a->cluster_id;
                L[i].id = ev->track.id;
                L[i].o = &ev->track;
            }
        }
    }
    memcpy(c->field.cells, c->static_cells, (size_t)c->field.width * (size_t)c->field.height);
    for (int i = 0; i < n; i++) {
        const gadpp_obstacle_t *o = L[i].o;
        if (o->shape == 0) {
            gadpp_vec2 ctr = { (gadpp_real)o->x, (gadpp_real)o->y };
            gadpp_field_fill_circle(&c->field, ctr, (gadpp_real)o->radius, GADPP_CELL_DYNAMIC);
        } else {
            gadpp_vec2 v[16];
            for (int j = 0; j < o->n_vertices && j < 16; j++) {
                v[j].x = (gadpp_real)(o->x + o->vertex_x[j]);
                v[j].y = (gadpp_real)(o->y + o->vertex_y[j]);
            }
            gadpp_field_fill_polygon(&c->field, v, o->n_vertices, GADPP_CELL_DYNAMIC);
        }
    }
    return n;
}

/* FNV-1a over a message's body: a re-send must repeat it byte for byte. */
static uint64_t digest(const uint8_t *b, size_t n)
{
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

static void check_path(checker *c, const gadpp_path_t *p, uint64_t body)
{
    static gadpp_vec2 pts[1 << 16];
    int n_obs;
    double slack;
    if (p->hdr.version != GADPP_HEADER_T_VERSION || p->hdr.sender != GADPP_SENDER_BASESTATION)
        violation(c, "plan %lld: header version/sender wrong (%g)", (long long)p->plan_id, p->hdr.sender);
    if (p->hdr.boot_id == c->last_boot && p->hdr.seq <= c->last_seq)
        violation(c, "plan %lld: header seq not increasing (%g)", (long long)p->plan_id, (double)p->hdr.seq);
    c->last_boot = p->hdr.boot_id;
    c->last_seq = p->hdr.seq;
    if (p->plan_id == c->last_plan_id) {
        c->resent++;
        if (body != c->last_body)
            violation(c, "plan %lld: re-sent with a body that differs from its first copy (%g)",
                      (long long)p->plan_id, (double)c->resent);
        return;
    }
    c->paths++;
    if (p->plan_id < c->last_plan_id)
        violation(c, "plan %lld: plan_id not above the last one (%g)", (long long)p->plan_id,
                  (double)c->last_plan_id);
    c->last_plan_id = p->plan_id > c->last_plan_id ? p->plan_id : c->last_plan_id;
    c->last_body = body;
    if (p->n_points < 2 || p->n_points > (1 << 16) || p->degree < 1 || p->n_ctrl < 2 ||
        (p->n_ctrl - 1) % p->degree != 0) {
        violation(c, "plan %lld: malformed shape (%g points)", (long long)p->plan_id, p->n_points);
        return;
    }
    for (int i = 0; i < p->n_points; i++) {
        if (!isfinite(p->point_x[i]) || !isfinite(p->point_y[i])) {
            violation(c, "plan %lld: non-finite point (%g)", (long long)p->plan_id, i);
            return;
        }
        pts[i].x = (gadpp_real)p->point_x[i];
        pts[i].y = (gadpp_real)p->point_y[i];
    }
    if (hypot(p->point_x[0] - p->start_x, p->point_y[0] - p->start_y) > 0.01 ||
        hypot(p->point_x[0] - p->ctrl_x[0], p->point_y[0] - p->ctrl_y[0]) > 0.01)
        violation(c, "plan %lld: polyline does not start at the start pose (%g)", (long long)p->plan_id,
                  hypot(p->point_x[0] - p->start_x, p->point_y[0] - p->start_y));
    if (hypot(p->point_x[p->n_points - 1] - c->goal_x, p->point_y[p->n_points - 1] - c->goal_y) > 0.01)
        violation(c, "plan %lld: polyline does not end at the goal (%g)", (long long)p->plan_id,
                  hypot(p->point_x[p->n_points - 1] - c->goal_x, p->point_y[p->n_points - 1] - c->goal_y));
    for (int e = 0; e < c->n_expect; e++)
        if (based_seq(p, c->expect_sender[e]) >= c->expect_seq[e])
            c->expect_met[e] = 1;

    n_obs = draw_obstacles(c, p);
    /* The grid marks every cell an obstacle touches: two cells of slack
     * keep an exact clearance of R from being reported as a collision. */
    slack = 2 * c->field.resolution;
    if (c->radius > slack)
        gadpp_field_inflate(&c->field, (gadpp_real)(c->radius - slack), GADPP_CELL_OBSTACLE,
                            GADPP_CELL_INFLATED);
    if (!gadpp_field_polyline_free(&c->field, pts, p->n_points, GADPP_CELL_ANY))
        violation(c, "plan %lld: touches an obstacle or the map (%g obstacles alerted)",
                  (long long)p->plan_id, n_obs);
    printf("path plan_id=%lld seq=%lld points=%d length=%.2f plan_ms=%.1f obstacles=%d\n",
           (long long)p->plan_id, (long long)p->hdr.seq, p->n_points, p->length, p->plan_ms, n_obs);
    fflush(stdout);
}

/* The base station must never publish anything but complete path_t
 * messages: one that is not is a violation, reported with why, and never
 * handed to lcm-gen's decoder (it leaks or overflows on such bytes,
 * gadpp_msgs/msg_wire.h). */
static void on_path_raw(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    checker *c = u;
    gadpp_path_t p;
    gadpp_wire_why why;
    size_t hdr;
    (void)ch;
    if (!gadpp_msg_wire_check(GADPP_MSG_PATH, rb->data, rb->data_size, &why) ||
        gadpp_path_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0) {
        c->malformed++;
        c->violations++;
        if (c->n_report < MAX_REPORT)
            snprintf(c->report[c->n_report++], sizeof c->report[0],
                     "a GADPP_PATH message of %zu bytes is not one path_t: %s", (size_t)rb->data_size,
                     why.text);
        fprintf(stderr, "path-check: a GADPP_PATH message of %zu bytes is not one path_t: %s\n",
                (size_t)rb->data_size, why.text);
        return;
    }
    hdr = 8 + (size_t)__gadpp_header_t_encoded_array_size(&p.hdr, 1);
    check_path(c, &p, digest((const uint8_t *)rb->data + hdr, rb->data_size - hdr));
    gadpp_path_t_decode_cleanup(&p);
}

static const char help[] =
    "gadpp-path-check - checks the base station's paths against a script's obstacles (test actor)\n"
    "usage: gadpp-path-check --script FILE --map FILE --goal X,Y [--radius R]\n"
    "         [--lcm-url URL] [--duration S] [--out JSON] [--min-paths N]\n"
    "         [--resolution M] [--expect-based SENDER:SEQ]...\n"
    "  --script FILE    the alert script the base station was sent\n"
    "  --map FILE       the static map\n"
    "  --goal X,Y       the robot's goal; --radius R its radius, > 0 [0.3]\n"
    "  --duration S     how long to listen, > 0 [30]\n"
    "  --out JSON       the paths heard and their checks\n"
    "  --min-paths N    fail with fewer paths [1]\n"
    "  --resolution M   grid cell for the checks [the map's]\n"
    "  --expect-based SENDER:SEQ   a path must be based on this alert (repeatable)\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--script", 1}, {"--map", 1}, {"--lcm-url", 1}, {"--out", 1}, {"--radius", 1}, {"--duration", 1}, {"--resolution", 1}, {"--min-paths", 1}, {"--goal", 1}, {"--expect-based", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    static checker c;
    const char *script = NULL, *map_path = NULL, *url = GADPP_LCM_URL_DEFAULT, *out = NULL;
    double duration = 30, resolution = 0;
    long min_paths = 1;
    char err[512];
    gadpp_field f;
    lcm_t *lcm;
    lcm_subscription_t *sub;
    int64_t t_end;
    int rc = 0, r;
    const char *a, *v;
    gadpp_cli cli;

    c.goal_x = c.goal_y = NAN;
    c.radius = 0.3;
    c.last_plan_id = -1;
    c.last_boot = -1;
    gadpp_cli_begin(&cli, "gadpp-path-check", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--script"))
            script = v;
        else if (!strcmp(a, "--map"))
            map_path = v;
        else if (!strcmp(a, "--lcm-url"))
            url = v;
        else if (!strcmp(a, "--out"))
            out = v;
        else if (!strcmp(a, "--radius")) {
            if (gadpp_cli_number("gadpp-path-check", a, v, 1e-6, 1e3, &c.radius) < 0)
                return 2;
        } else if (!strcmp(a, "--duration")) {
            if (gadpp_cli_number("gadpp-path-check", a, v, 1e-6, 1e6, &duration) < 0)
                return 2;
        } else if (!strcmp(a, "--resolution")) {
            if (gadpp_cli_number("gadpp-path-check", a, v, 0, 1e3, &resolution) < 0)
                return 2;
        } else if (!strcmp(a, "--min-paths")) {
            if (gadpp_cli_long("gadpp-path-check", a, v, 0, 1000000, &min_paths) < 0)
                return 2;
        }
        else if (!strcmp(a, "--goal")) {
            if (sscanf(v, "%lf,%lf", &c.goal_x, &c.goal_y) != 2)
                goto usage;
        } else if (!strcmp(a, "--expect-based") && c.n_expect < MAX_EXPECT) {
            long s;
            long long q;
            if (sscanf(v, "%ld:%lld", &s, &q) != 2)
                goto usage;
            c.expect_sender[c.n_expect] = (int32_t)s;
            c.expect_seq[c.n_expect++] = q;
        } else if (!strcmp(a, "--expect-based")) {
            return gadpp_cli_usage(&cli, "--expect-based: at most %d", MAX_EXPECT);
        }
    }
    if (r < 0)
        return cli.status;
    if (!script || !map_path || isnan(c.goal_x) || !(c.radius > 0) || !(duration > 0))
        goto usage;
    if (bs_script_load(script, &c.sc, err, sizeof err) || gadpp_map_load(map_path, &c.map, err, sizeof err)) {
        fprintf(stderr, "gadpp-path-check: %s\n", err);
        return 1;
    }
    if (resolution <= 0)
        resolution = c.map.resolution / 2;
    if (gadpp_map_to_field(&c.map, resolution, &f, err, sizeof err)) {
        fprintf(stderr, "gadpp-path-check: %s\n", err);
        return 1;
    }
    c.field = f;
    c.static_cells = malloc((size_t)f.width * (size_t)f.height);
    c.field.cells = malloc((size_t)f.width * (size_t)f.height);
    if (!c.static_cells || !c.field.cells) {
        fprintf(stderr, "gadpp-path-check: out of memory\n");
        return 1;
    }
    memcpy(c.static_cells, f.cells, (size_t)f.width * (size_t)f.height);
    free(f.cells);

    lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "gadpp-path-check: lcm_create(\"%s\") failed\n", url);
        return 1;
    }
    sub = lcm_subscribe(lcm, GADPP_CHAN_PATH, on_path_raw, &c);
    lcm_subscription_set_queue_capacity(sub, 1000);
    gadpp_cli_catch_stop(on_signal);
    printf("path-check ready\n");
    fflush(stdout);
    t_end = gadpp_mono_us() + (int64_t)(duration * 1e6);
    while (!g_stop && gadpp_mono_us() < t_end)
        lcm_handle_timeout(lcm, 50);
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);

    if (c.paths < min_paths) {
        c.violations++;
        fprintf(stderr, "path-check: %ld paths arrived, expected at least %ld\n", c.paths, min_paths);
    }
    for (int e = 0; e < c.n_expect; e++)
        if (!c.expect_met[e]) {
            c.violations++;
            fprintf(stderr, "path-check: no path was based on alert %d:%lld\n", (int)c.expect_sender[e],
                    (long long)c.expect_seq[e]);
        }
    if (out) {
        FILE *fo = fopen(out, "w");
        if (fo) {
            fprintf(fo, "{\n  \"paths\": %ld,\n  \"resent\": %ld,\n  \"violations\": %ld,\n"
                        "  \"malformed\": %ld,\n  \"last_plan_id\": %lld,\n  \"expectations\": %d,\n"
                        "  \"report\": [",
                    c.paths, c.resent, c.violations, c.malformed, (long long)c.last_plan_id,
                    c.n_expect);
            for (int i = 0; i < c.n_report; i++)
                fprintf(fo, "%s\"%s\"", i ? ", " : "", c.report[i]);
            fprintf(fo, "]\n}\n");
            fclose(fo);
        }
    }
    printf("path-check: %ld paths (%ld re-sent copies), %ld violations\n", c.paths, c.resent,
           c.violations);
    rc = c.violations ? 1 : 0;
    free(c.static_cells);
    free(c.field.cells);
    gadpp_map_free(&c.map);
    bs_script_free(&c.sc);
    return rc;
usage:
    return gadpp_cli_usage(&cli, "--script, --map and --goal are required; --goal X,Y and "
                                 "--expect-based SENDER:SEQ");
}
