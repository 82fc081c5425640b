/*
 * runlog.c - decoding a run's LCM event log and measuring the run.
 */
#include "runlog.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <lcm/eventlog.h>

#include <gadpp/bezier.h>
#include <gadpp/field.h>
#include <gadpp/metrics.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/stats.h>

#include "gadpp_alert_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"

void sv_run_init(sv_run *r)
{
    memset(r, 0, sizeof *r);
}

/* Grows *arr (elements of `size` bytes) to hold one more; 0 or -1. */
static int grow(void **arr, int *cap, int n, size_t size)
{
    void *p;
    int c;
    if (n < *cap)
        return 0;
    c = *cap ? *cap * 2 : 64;
    p = realloc(*arr, (size_t)c * size);
    if (!p)
        return -1;
    memset((char *)p + (size_t)*cap * size, 0, (size_t)(c - *cap) * size);
    *arr = p;
    *cap = c;
    return 0;
}

static double *dup_doubles(const double *v, int n)
{
    double *d = malloc(sizeof *d * (size_t)(n > 0 ? n : 1));
    if (d && n > 0)
        memcpy(d, v, sizeof *d * (size_t)n);
    return d;
}

/* A log holds whatever crossed the network, a run under fault injection
 * included; lcm-gen's decoders leak or overflow on what is not one
 * complete message (gadpp_msgs/msg_wire.h), so each record is checked
 * first and one that fails counts as undecodable, never decoded. */
static int wire_ok(gadpp_msg_type type, const void *data, int len)
{
    return len >= 0 && gadpp_msg_wire_ok(type, data, (size_t)len);
}

static int add_state(sv_run *r, const void *data, int len)
{
    gadpp_robot_state_t m;
    sv_pose *p;
    if (!wire_ok(GADPP_MSG_ROBOT_STATE, data, len) || gadpp_robot_state_t_decode(data, 0, len, &m) < 0)
        return 1;
    if (grow((void **)&r->poses, &r->cap_poses, r->n_poses, sizeof *r->poses) < 0) {
        gadpp_robot_state_t_decode_cleanup(&m);
        return -1;
    }
    p = &r->poses[r->n_poses++];
    p->t = (double)m.hdr.utime / 1e6;
    p->x = m.x;
    p->y = m.y;
    p->heading = m.heading;
    p->v = m.v;
    p->status = m.status;
    p->collisions = m.collisions;
    p->plan_id = m.plan_id;
    gadpp_robot_state_t_decode_cleanup(&m);
    return 0;
}

static int add_path(sv_run *r, const void *data, int len, int64_t log_us)
{
    gadpp_path_t m;
    sv_path *p;
    if (!wire_ok(GADPP_MSG_PATH, data, len) || gadpp_path_t_decode(data, 0, len, &m) < 0)
        return 1;
    /* The base station re-sends the plan in use a few times a second: the
     * run has one path per plan, kept as it first went out. */
    for (int i = r->n_paths - 1; i >= 0; i--)
        if (r->paths[i].plan_id == m.plan_id) {
            r->n_refreshes++;
            gadpp_path_t_decode_cleanup(&m);
            return 0;
        }
    if (grow((void **)&r->paths, &r->cap_paths, r->n_paths, sizeof *r->paths) < 0)
        goto oom;
    p = &r->paths[r->n_paths];
    p->log_us = log_us;
    p->t = (double)m.hdr.utime / 1e6;
    p->plan_id = m.plan_id;
    p->plan_ms = m.plan_ms;
    p->length = m.length;
    p->start_x = m.start_x;
    p->start_y = m.start_y;
    p->degree = m.degree;
    p->n_ctrl = m.n_ctrl;
    p->n_pts = m.n_points;
    p->cx = dup_doubles(m.ctrl_x, m.n_ctrl);
    p->cy = dup_doubles(m.ctrl_y, m.n_ctrl);
    p->px = dup_doubles(m.point_x, m.n_points);
    p->py = dup_doubles(m.point_y, m.n_points);
    if (!p->cx || !p->cy || !p->px || !p->py) {
        free(p->cx); free(p->cy); free(p->px); free(p->py);
        memset(p, 0, sizeof *p);
        goto oom;
    }
    r->n_paths++;
    gadpp_path_t_decode_cleanup(&m);
    return 0;
oom:
    gadpp_path_t_decode_cleanup(&m);
    return -1;
}

static int add_alert(sv_run *r, const void *data, int len, int64_t log_us)
{
    gadpp_alert_t m;
    sv_alert *a;
    if (!wire_ok(GADPP_MSG_ALERT, data, len) || gadpp_alert_t_decode(data, 0, len, &m) < 0)
        return 1;
    if (grow((void **)&r->alerts, &r->cap_alerts, r->n_alerts, sizeof *r->alerts) < 0) {
        gadpp_alert_t_decode_cleanup(&m);
        return -1;
    }
    a = &r->alerts[r->n_alerts++];
    a->log_us = log_us;
    a->t = (double)m.hdr.utime / 1e6;
    a->sender = m.hdr.sender;
    a->cluster = m.cluster_id;
    a->n_events = m.n_events;
    a->n_changes = 0;
    for (int i = 0; i < m.n_events; i++)
        a->n_changes += m.events[i].kind != GADPP_TRACK_EVENT_T_PRESENT;
    gadpp_alert_t_decode_cleanup(&m);
    return 0;
}

static sv_track *track_for(sv_run *r, const gadpp_obstacle_t *o)
{
    sv_track *k;
    for (int i = 0; i < r->n_tracks; i++)
        if (r->tracks[i].id == o->id)
            return &r->tracks[i];
    if (grow((void **)&r->tracks, &r->cap_tracks, r->n_tracks, sizeof *r->tracks) < 0)
        return NULL;
    k = &r->tracks[r->n_tracks++];
    k->id = o->id;
    k->shape = o->shape;
    k->radius = o->radius;
    k->n_vertices = o->n_vertices < 0 ? 0 : o->n_vertices > 16 ? 16 : o->n_vertices;
    for (int v = 0; v < k->n_vertices; v++) {
        k->vx[v] = o->vertex_x[v];
        k->vy[v] = o->vertex_y[v];
    }
    return k;
}

static int add_truth(sv_run *r, const void *data, int len)
{
    gadpp_ground_truth_t m;
    int rc = 0;
    if (!wire_ok(GADPP_MSG_GROUND_TRUTH, data, len) ||
        gadpp_ground_truth_t_decode(data, 0, len, &m) < 0)
        return 1;
    r->n_truths++;
    if (grow((void **)&r->truth_t, &r->cap_truth_t, r->n_truth_t, sizeof *r->truth_t) < 0) {
        gadpp_ground_truth_t_decode_cleanup(&m);
        return -1;
    }
    r->truth_t[r->n_truth_t++] = (double)m.hdr.utime / 1e6;
    for (int i = 0; i < m.n_obstacles && rc == 0; i++) {
        const gadpp_obstacle_t *o = &m.obstacles[i];
        sv_track *k = track_for(r, o);
        if (!k) {
            rc = -1;
            break;
        }
        if (k->n == k->cap) {
            int c = k->cap ? k->cap * 2 : 128;
            double *t = realloc(k->t, sizeof *t * (size_t)c);
            double *x = t ? realloc(k->x, sizeof *x * (size_t)c) : NULL;
            double *y = x ? realloc(k->y, sizeof *y * (size_t)c) : NULL;
            if (t) k->t = t;
            if (x) k->x = x;
            if (y) k->y = y;
            if (!t || !x || !y) {
                rc = -1;
                break;
            }
            k->cap = c;
        }
        k->t[k->n] = (double)m.hdr.utime / 1e6;
        k->x[k->n] = o->x;
        k->y[k->n] = o->y;
        k->n++;
    }
    gadpp_ground_truth_t_decode_cleanup(&m);
    return rc;
}

static int add_heartbeat(sv_run *r, const void *data, int len)
{
    gadpp_heartbeat_t m;
    sv_node *nd = NULL;
    if (!wire_ok(GADPP_MSG_HEARTBEAT, data, len) || gadpp_heartbeat_t_decode(data, 0, len, &m) < 0)
        return 1;
    r->n_heartbeats++;
    for (int i = 0; i < r->n_nodes; i++)
        if (r->nodes[i].id == m.node_id)
            nd = &r->nodes[i];
    if (!nd) {
        if (grow((void **)&r->nodes, &r->cap_nodes, r->n_nodes, sizeof *r->nodes) < 0) {
            gadpp_heartbeat_t_decode_cleanup(&m);
            return -1;
        }
        nd = &r->nodes[r->n_nodes++];
    }
    /* The latest heartbeat wins: the picture shows who ended up head. */
    nd->id = m.node_id;
    nd->cluster = m.cluster_id;
    nd->head_id = m.head_id;
    nd->role = m.role;
    nd->x = m.x;
    nd->y = m.y;
    gadpp_heartbeat_t_decode_cleanup(&m);
    return 0;
}

int sv_run_add(sv_run *r, const char *channel, const void *data, int len, int64_t log_us,
               char *err, size_t errlen)
{
    int rc;
    if (len < 0 || (len > 0 && !data) || !channel) {
        snprintf(err, errlen, "event on %s: bad length %d", channel ? channel : "(null)", len);
        return -1;
    }
    if (r->n_events == 0 || log_us < r->first_us)
        r->first_us = log_us;
    if (log_us > r->last_us)
        r->last_us = log_us;
    r->n_events++;
    /* With the deployment's keys, what the processes themselves would
     * refuse is no part of the run (an injected robot state would otherwise
     * become the robot's position and collision count). Ground truth is
     * the world's own feed and carries no MAC (keyring.h). */
    if (r->keys && r->keys_clock)
        gadpp_keyring_set_time(r->keys, (int64_t)((double)(log_us - r->keys_clock->epoch_us) *
                                                  r->keys_clock->speedup));
    if (r->keys && gadpp_keyring_verify(r->keys, channel, data, (size_t)len) != 0) {
        r->n_unauthentic++;
        return 0;
    }
    if (!strcmp(channel, GADPP_CHAN_ROBOT_STATE))
        rc = add_state(r, data, len);
    else if (!strcmp(channel, GADPP_CHAN_PATH))
        rc = add_path(r, data, len, log_us);
    else if (!strcmp(channel, GADPP_CHAN_ALERT))
        rc = add_alert(r, data, len, log_us);
    else if (!strcmp(channel, GADPP_CHAN_TRUTH))
        rc = add_truth(r, data, len);
    else if (!strcmp(channel, GADPP_CHAN_HEARTBEAT))
        rc = add_heartbeat(r, data, len);
    else if (!strcmp(channel, GADPP_CHAN_REPORT)) {
        r->n_reports++;
        rc = 0;
    } else {
        r->n_other++;
        rc = 0;
    }
    if (rc > 0) {
        r->n_undecodable++;
        rc = 0;
    }
    if (rc < 0)
        snprintf(err, errlen, "out of memory at event %ld (%s)", r->n_events, channel);
    return rc;
}

int sv_run_load(sv_run *r, const char *path, char *err, size_t errlen)
{
    lcm_eventlog_t *log;
    lcm_eventlog_event_t *ev;
    struct stat st;
    int rc = 0;

    if (stat(path, &st) != 0) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    log = lcm_eventlog_create(path, "r");
    if (!log) {
        snprintf(err, errlen, "%s: cannot open as an LCM event log", path);
        return -1;
    }
    while (rc == 0 && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
        rc = sv_run_add(r, ev->channel, ev->data, (int)ev->datalen, ev->timestamp, err, errlen);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    /* The reader stops silently at a bad record: a non-empty file that
     * yields nothing is not an event log at all. (A run cut short may end in
     * a partial record; what came before it is still good.) */
    if (rc == 0 && r->n_events == 0 && st.st_size > 0) {
        snprintf(err, errlen, "%s: not an LCM event log (no event could be read)", path);
        return -1;
    }
    return rc;
}

void sv_run_free(sv_run *r)
{
    for (int i = 0; i < r->n_paths; i++) {
        free(r->paths[i].cx);
        free(r->paths[i].cy);
        free(r->paths[i].px);
        free(r->paths[i].py);
    }
    for (int i = 0; i < r->n_tracks; i++) {
        free(r->tracks[i].t);
        free(r->tracks[i].x);
        free(r->tracks[i].y);
    }
    free(r->poses);
    free(r->paths);
    free(r->alerts);
    free(r->tracks);
    free(r->nodes);
    free(r->truth_t);
    sv_run_init(r);
}

int sv_run_merge(sv_run *dst, const sv_run *src, char *err, size_t errlen)
{
    int added = 0;
    for (int i = 0; i < src->n_paths; i++) {
        const sv_path *q = &src->paths[i];
        sv_path *p;
        int have = 0, at;
        for (int j = 0; j < dst->n_paths && !have; j++)
            have = dst->paths[j].plan_id == q->plan_id;
        if (have)
            continue;
        if (grow((void **)&dst->paths, &dst->cap_paths, dst->n_paths, sizeof *dst->paths) < 0)
            goto oom;
        for (at = dst->n_paths; at > 0 && dst->paths[at - 1].log_us > q->log_us; at--)
            ;
        memmove(&dst->paths[at + 1], &dst->paths[at], sizeof *p * (size_t)(dst->n_paths - at));
        p = &dst->paths[at];
        *p = *q;
        p->cx = dup_doubles(q->cx, q->n_ctrl);
        p->cy = dup_doubles(q->cy, q->n_ctrl);
        p->px = dup_doubles(q->px, q->n_pts);
        p->py = dup_doubles(q->py, q->n_pts);
        dst->n_paths++;
        if (!p->cx || !p->cy || !p->px || !p->py)
            goto oom;
        added++;
        dst->n_paths_merged++;
    }
    /* The tail of the robot's states: a logger that lags behind when it is
     * stopped loses what it had not written yet, and the last states say
     * whether the robot arrived. */
    for (int i = 0; i < src->n_poses; i++) {
        if (dst->n_poses > 0 && src->poses[i].t <= dst->poses[dst->n_poses - 1].t)
            continue;
        if (grow((void **)&dst->poses, &dst->cap_poses, dst->n_poses, sizeof *dst->poses) < 0)
            goto oom;
        dst->poses[dst->n_poses++] = src->poses[i];
        dst->n_poses_merged++;
        added++;
    }
    return added;
oom:
    snprintf(err, errlen, "out of memory merging a second log");
    return -1;
}

sv_dist sv_dist_of(double *v, int n)
{
    sv_dist d;
    memset(&d, 0, sizeof d);
    if (n <= 0)
        return d;
    gadpp_stats_sort(v, n);
    d.n = n;
    for (int i = 0; i < n; i++)
        d.sum += v[i];
    d.mean = d.sum / n;
    /* Nearest rank (gadpp_host/stats.h): always a value that was measured. */
    d.median = gadpp_stats_median(v, n);
    d.p95 = gadpp_stats_rank(v, n, 0.95);
    d.max = v[n - 1];
    return d;
}

/* ---- the executed path ---- */

static int path_pieces(const sv_path *p)
{
    if (p->degree < 1 || p->degree + 1 > GADPP_BEZIER_MAX_POINTS || p->n_ctrl < p->degree + 1 ||
        (p->n_ctrl - 1) % p->degree != 0)
        return -1;
    return (p->n_ctrl - 1) / p->degree;
}

static gadpp_vec2 piece_point(const sv_path *p, double u)
{
    gadpp_vec2 c[GADPP_BEZIER_MAX_POINTS];
    int pieces = path_pieces(p), k = (int)floor(u);
    if (k >= pieces)
        k = pieces - 1;
    if (k < 0)
        k = 0;
    for (int i = 0; i <= p->degree; i++) {
        c[i].x = (gadpp_real)p->cx[k * p->degree + i];
        c[i].y = (gadpp_real)p->cy[k * p->degree + i];
    }
    return gadpp_bezier_eval(c, p->degree + 1, (gadpp_real)(u - k));
}

static double dist2_at(const sv_path *p, double u, double x, double y)
{
    gadpp_vec2 q = piece_point(p, u);
    double dx = (double)q.x - x, dy = (double)q.y - y;
    return dx * dx + dy * dy;
}

double sv_path_nearest(const sv_path *p, double x, double y, double u_min)
{
    const int per_piece = 64;
    int pieces = path_pieces(p), best_i = 0, n;
    double best = INFINITY, h, lo, hi;
    if (pieces < 1)
        return -1;
    if (!(u_min > 0))
        u_min = 0;
    if (u_min > pieces)
        u_min = pieces;
    n = (int)ceil((pieces - u_min) * per_piece);
    h = n > 0 ? (pieces - u_min) / n : 0;
    for (int i = 0; i <= n; i++) {
        double d = dist2_at(p, u_min + i * h, x, y);
        if (d < best) {
            best = d;
            best_i = i;
        }
    }
    /* Refine between the neighbouring samples (golden section): the
     * distance is unimodal there once the samples are this dense. */
    lo = fmax(u_min, u_min + (best_i - 1) * h);
    hi = fmin((double)pieces, u_min + (best_i + 1) * h);
    for (int it = 0; it < 40 && hi - lo > 1e-7; it++) {
        double m1 = hi - (hi - lo) * 0.6180339887498949, m2 = lo + (hi - lo) * 0.6180339887498949;
        if (dist2_at(p, m1, x, y) < dist2_at(p, m2, x, y))
            hi = m2;
        else
            lo = m1;
    }
    return 0.5 * (lo + hi);
}

typedef struct part_sum {
    double length, grid, smooth;
} part_sum;

static int measure_curve(const gadpp_vec2 *c, int n, int degree, const gadpp_field *grid,
                         part_sum *sum)
{
    gadpp_curve cv;
    gadpp_real l, g, s;
    cv.ctrl = c;
    cv.n_ctrl = n;
    cv.degree = degree;
    l = gadpp_curve_length(&cv, GADPP_REAL(1e-5));
    g = gadpp_metric_grid_length(&cv, grid);
    s = gadpp_metric_smoothness(&cv);
    if (l < 0 || g < 0 || s < 0)
        return -1;
    sum->length += (double)l;
    sum->grid += (double)g;
    sum->smooth += (double)s;
    return 0;
}

/* Adds the measures of p's curve over [0, u_end]. */
static int measure_part(const sv_path *p, double u_end, const gadpp_field *grid, part_sum *sum)
{
    int pieces = path_pieces(p), d = p->degree, full, rc = 0;
    gadpp_vec2 *c, left[GADPP_BEZIER_MAX_POINTS], right[GADPP_BEZIER_MAX_POINTS];
    double frac;
    if (pieces < 1)
        return -1;
    if (u_end > pieces)
        u_end = pieces;
    if (!(u_end > 0))
        return 0;
    c = malloc(sizeof *c * (size_t)p->n_ctrl);
    if (!c)
        return -1;
    for (int i = 0; i < p->n_ctrl; i++) {
        c[i].x = (gadpp_real)p->cx[i];
        c[i].y = (gadpp_real)p->cy[i];
    }
    full = (int)floor(u_end);
    frac = u_end - full;
    if (full > 0)
        rc = measure_curve(c, full * d + 1, d, grid, sum);
    if (rc == 0 && full < pieces && frac > 1e-9) {
        gadpp_bezier_subdivide(c + full * d, d + 1, (gadpp_real)frac, left, right);
        rc = measure_curve(left, d + 1, d, grid, sum);
    }
    free(c);
    return rc;
}

static const sv_path *find_plan(const sv_run *r, int64_t plan_id)
{
    const sv_path *p = NULL;
    for (int i = 0; i < r->n_paths; i++)
        if (r->paths[i].plan_id == plan_id)
            p = &r->paths[i]; /* the last copy, should a plan be sent twice */
    return p;
}

int sv_run_stats(const sv_run *r, double grid_cell_m, sv_stats *s, char *err, size_t errlen)
{
    int64_t *followed = NULL;
    const sv_path **found = NULL;
    double *v = NULL;
    int n_followed = 0, rc = 0;
    uint8_t cell = 0;
    gadpp_field grid;
    part_sum sum = {0, 0, 0};

    memset(s, 0, sizeof *s);
    s->final_status = -1;
    if (!(grid_cell_m > 0) || !isfinite(grid_cell_m)) {
        snprintf(err, errlen, "grid cell size %g: must be a positive number of metres", grid_cell_m);
        return -1;
    }
    /* Only origin and resolution matter to the grid length (metrics.h). */
    memset(&grid, 0, sizeof grid);
    grid.width = grid.height = 1;
    grid.resolution = (gadpp_real)grid_cell_m;
    grid.cells = &cell;

    for (int i = 0; i < r->n_poses; i++) {
        const sv_pose *p = &r->poses[i];
        if (p->collisions > s->collisions)
            s->collisions = p->collisions;
        if (i > 0)
            s->driven_m += hypot(p->x - r->poses[i - 1].x, p->y - r->poses[i - 1].y);
    }
    if (r->n_poses > 0) {
        const sv_pose *last = &r->poses[r->n_poses - 1];
        s->final_status = last->status;
        s->arrived = last->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED;
        s->t_first = r->poses[0].t;
        s->t_last = last->t;
        s->final_x = last->x;
        s->final_y = last->y;
    }
    s->alerts = r->n_alerts;
    for (int i = 0; i < r->n_alerts; i++)
        s->alert_changes += r->alerts[i].n_changes;

    v = malloc(sizeof *v * (size_t)(r->n_paths + 1));
    followed = malloc(sizeof *followed * (size_t)(r->n_poses + 1));
    found = malloc(sizeof *found * (size_t)(r->n_poses + 1));
    if (!v || !followed || !found) {
        snprintf(err, errlen, "out of memory");
        rc = -1;
        goto out;
    }
    for (int i = 0; i < r->n_paths; i++) {
        int seen = 0;
        for (int j = 0; j < i; j++)
            seen |= r->paths[j].plan_id == r->paths[i].plan_id;
        if (!seen)
            v[s->plans++] = r->paths[i].plan_ms;
    }
    if (r->n_paths > 0)
        s->plan_ms_first = r->paths[0].plan_ms;
    s->plan_ms = sv_dist_of(v, s->plans);

    for (int i = 0; i < r->n_poses; i++) {
        int64_t id = r->poses[i].plan_id;
        int seen = 0;
        if (id < 0)
            continue;
        for (int j = 0; j < n_followed; j++)
            seen |= followed[j] == id;
        if (!seen)
            followed[n_followed++] = id;
    }
    s->plans_followed = n_followed;
    /* A followed plan the logger never saw (a lost datagram) cannot be
     * measured: it is counted, and the others still are. */
    for (int k = 0, j = 0; k < n_followed; k++) {
        const sv_path *p = find_plan(r, followed[k]);
        if (p)
            found[j++] = p;
        else
            s->plans_missing++;
    }
    n_followed -= s->plans_missing;
    for (int k = 0; k < n_followed && rc == 0; k++) {
        const sv_path *p = found[k], *next = k + 1 < n_followed ? found[k + 1] : NULL;
        double u_end;
        if (path_pieces(p) < 1) {
            snprintf(err, errlen, "plan %lld: malformed curve (degree %d, %d control points)",
                     (long long)p->plan_id, p->degree, p->n_ctrl);
            rc = -1;
            break;
        }
        if (next)
            u_end = sv_path_nearest(p, next->start_x, next->start_y, 0);
        else if (s->arrived)
            u_end = path_pieces(p);
        else
            u_end = sv_path_nearest(p, s->final_x, s->final_y, 0);
        if (measure_part(p, u_end, &grid, &sum) != 0) {
            snprintf(err, errlen, "plan %lld: cannot measure its curve", (long long)p->plan_id);
            rc = -1;
        }
    }
    s->path_length_m = sum.length;
    s->path_grid_length = sum.grid;
    s->smoothness = sum.smooth;
out:
    free(v);
    free(followed);
    free(found);
    return rc;
}

/* ---- reaction to movers on the path in use ---- */

/* Signed distance from (x, y) to a track's footprint centred at (cx, cy):
 * negative inside. */
static double footprint_dist(const sv_track *k, double cx, double cy, double x, double y)
{
    double best = INFINITY;
    int inside = 0, n = k->n_vertices;
    if (k->shape != 1 || n < 3)
        return hypot(x - cx, y - cy) - k->radius;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        double ax = cx + k->vx[j], ay = cy + k->vy[j], bx = cx + k->vx[i], by = cy + k->vy[i];
        double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
        double u = l2 > 0 ? ((x - ax) * ex + (y - ay) * ey) / l2 : 0;
        u = u < 0 ? 0 : u > 1 ? 1 : u;
        best = fmin(best, hypot(x - (ax + u * ex), y - (ay + u * ey)));
        if ((ay > y) != (by > y) && x < ax + (y - ay) * ex / ey)
            inside = !inside;
    }
    return inside ? -best : best;
}

/* Points along a plan's curve, dense enough that a footprint cannot pass
 * between two of them unseen at the robot's scale. */
typedef struct curve_samples {
    int n;
    double *x, *y;
} curve_samples;

#define SV_SAMPLES_PER_PIECE 24

static int sample_curve(const sv_path *p, curve_samples *cs)
{
    int pieces = path_pieces(p), n;
    if (pieces < 1)
        return -1;
    n = pieces * SV_SAMPLES_PER_PIECE + 1;
    cs->x = malloc(sizeof *cs->x * (size_t)n);
    cs->y = malloc(sizeof *cs->y * (size_t)n);
    if (!cs->x || !cs->y)
        return -2;
    for (int i = 0; i < n; i++) {
        gadpp_vec2 q = piece_point(p, (double)i / SV_SAMPLES_PER_PIECE);
        cs->x[i] = (double)q.x;
        cs->y[i] = (double)q.y;
    }
    cs->n = n;
    return 0;
}

typedef struct open_event {
    double t0;              /* -1: none open */
    int64_t plan0;
} open_event;

static int is_mover(const int *movers, int n_movers, int id)
{
    if (!movers)
        return 1;
    for (int i = 0; i < n_movers; i++)
        if (movers[i] == id)
            return 1;
    return 0;
}

int sv_reaction_of(const sv_run *r, double robot_radius, const int *movers, int n_movers,
                   sv_reaction *out, char *err, size_t errlen)
{
    curve_samples *cs = NULL;
    open_event *open = NULL;
    int *cursor = NULL, pose_i = -1, rc = 0, n_all = 0, n_rep = 0;
    double *all = NULL, *rep = NULL, *times = NULL;
    int cap = 0;

    memset(out, 0, sizeof *out);
    if (!(robot_radius >= 0) || !isfinite(robot_radius)) {
        snprintf(err, errlen, "robot radius %g: must be a non-negative number of metres",
                 robot_radius);
        return -1;
    }
    if (r->n_truth_t == 0 || r->n_paths == 0 || r->n_poses == 0)
        return 0;
    cs = calloc((size_t)r->n_paths, sizeof *cs);
    open = malloc(sizeof *open * (size_t)(r->n_tracks + 1));
    cursor = calloc((size_t)r->n_tracks + 1, sizeof *cursor);
    times = malloc(sizeof *times * (size_t)r->n_truth_t);
    if (!cs || !open || !cursor || !times)
        goto oom;
    for (int k = 0; k < r->n_tracks; k++)
        open[k].t0 = -1;
    /* The truth times in order; a track's samples are in the order of its
     * messages, which one publisher sends in time order. */
    memcpy(times, r->truth_t, sizeof *times * (size_t)r->n_truth_t);
    gadpp_stats_sort(times, r->n_truth_t);

    for (int j = 0; j < r->n_truth_t; j++) {
        double t = times[j];
        const sv_pose *pose;
        const sv_path *p = NULL;
        const curve_samples *c;
        int pi = -1, near = 0;
        double best = INFINITY;
        if (j > 0 && t == times[j - 1])
            continue;
        while (pose_i + 1 < r->n_poses && r->poses[pose_i + 1].t <= t)
            pose_i++;
        for (int k = 0; k < r->n_tracks; k++)
            while (cursor[k] < r->tracks[k].n && r->tracks[k].t[cursor[k]] < t)
                cursor[k]++;
        if (pose_i < 0)
            continue;
        pose = &r->poses[pose_i];
        /* Past the goal there is no path in use to be unsafe. */
        if (pose->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED)
            break;
        if (pose->plan_id < 0)
            continue;
        for (int i = 0; i < r->n_paths; i++)
            if (r->paths[i].plan_id == pose->plan_id)
                pi = i;
        if (pi < 0)
            continue; /* a plan the log lacks: nothing to judge it by */
        p = &r->paths[pi];
        if (cs[pi].n == 0) {
            int e = sample_curve(p, &cs[pi]);
            if (e == -2)
                goto oom;
            if (e < 0) {
                snprintf(err, errlen, "plan %lld: malformed curve (degree %d, %d control points)",
                         (long long)p->plan_id, p->degree, p->n_ctrl);
                rc = -1;
                goto out;
            }
        }
        c = &cs[pi];
        for (int i = 0; i < c->n; i++) {
            double d = hypot(c->x[i] - pose->x, c->y[i] - pose->y);
            if (d < best) {
                best = d;
                near = i;
            }
        }
        for (int k = 0; k < r->n_tracks; k++) {
            const sv_track *tk = &r->tracks[k];
            int visible = cursor[k] < tk->n && tk->t[cursor[k]] == t, blocked = 0;
            if (!is_mover(movers, n_movers, tk->id))
                continue;
            for (int i = near; visible && i < c->n && !blocked; i++)
                blocked = footprint_dist(tk, tk->x[cursor[k]], tk->y[cursor[k]], c->x[i],
                                         c->y[i]) < robot_radius;
            if (blocked && open[k].t0 < 0) {
                open[k].t0 = t;
                open[k].plan0 = pose->plan_id;
                out->events++;
            } else if (!blocked && open[k].t0 >= 0) {
                if (n_all == cap) {
                    int nc = cap ? cap * 2 : 64;
                    double *a = realloc(all, sizeof *a * (size_t)nc);
                    double *b = a ? realloc(rep, sizeof *b * (size_t)nc) : NULL;
                    if (a) all = a;
                    if (b) rep = b;
                    if (!a || !b)
                        goto oom;
                    cap = nc;
                }
                all[n_all++] = t - open[k].t0;
                if (pose->plan_id != open[k].plan0) {
                    rep[n_rep++] = t - open[k].t0;
                    out->by_new_path++;
                } else {
                    out->by_mover++;
                }
                out->resolved++;
                open[k].t0 = -1;
            }
        }
    }
    out->unresolved = out->events - out->resolved;
    out->all = sv_dist_of(all, n_all);
    out->replan = sv_dist_of(rep, n_rep);
    goto out;
oom:
    snprintf(err, errlen, "out of memory measuring reaction times");
    rc = -1;
out:
    if (cs)
        for (int i = 0; i < r->n_paths; i++) {
            free(cs[i].x);
            free(cs[i].y);
        }
    free(cs);
    free(open);
    free(cursor);
    free(times);
    free(all);
    free(rep);
    return rc;
}

/* ---- the driven trajectory ---- */

/* Segment i -> i + 1 of a point list, in double. */
static double xy_dx(const gadpp_vec2 *p, int i) { return (double)p[i + 1].x - (double)p[i].x; }
static double xy_dy(const gadpp_vec2 *p, int i) { return (double)p[i + 1].y - (double)p[i].y; }

int sv_traj_measure(const double *xy, int n, double grid_cell_m, sv_traj *out, char *err,
                    size_t errlen)
{
    gadpp_vec2 *pts = NULL;
    int m = 0;
    uint8_t cell = 0;
    gadpp_field grid;

    memset(out, 0, sizeof *out);
    if (n < 0 || (n > 0 && !xy)) {
        snprintf(err, errlen, "trajectory: %d points", n);
        return -1;
    }
    if (!(grid_cell_m > 0) || !isfinite(grid_cell_m)) {
        snprintf(err, errlen, "grid cell size %g: must be a positive number of metres", grid_cell_m);
        return -1;
    }
    out->points = n;
    pts = malloc(sizeof *pts * (size_t)(n + 1));
    if (!pts) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < n; i++) {
        double x = xy[2 * i], y = xy[2 * i + 1];
        if (!isfinite(x) || !isfinite(y)) {
            snprintf(err, errlen, "trajectory point %d: not a finite position", i);
            free(pts);
            return -1;
        }
        /* Repeated points carry no direction. */
        if (m > 0 && x == (double)pts[m - 1].x && y == (double)pts[m - 1].y)
            continue;
        pts[m].x = (gadpp_real)x;
        pts[m].y = (gadpp_real)y;
        m++;
    }
    for (int i = 1; i < m; i++) {
        double ax = xy_dx(pts, i - 1), ay = xy_dy(pts, i - 1);
        out->length_m += hypot(ax, ay);
        if (i + 1 < m) {
            double bx = xy_dx(pts, i), by = xy_dy(pts, i);
            double a = hypot(ax, ay), b = hypot(bx, by);
            double turn = fabs(atan2(ax * by - ay * bx, ax * bx + ay * by));
            out->smoothness += turn * turn / (0.5 * (a + b));
            if (turn > out->max_turn_rad)
                out->max_turn_rad = turn;
        }
    }
    if (m >= 2) {
        gadpp_curve cv;
        gadpp_real g;
        memset(&grid, 0, sizeof grid);
        grid.width = grid.height = 1;
        grid.resolution = (gadpp_real)grid_cell_m;
        grid.cells = &cell;
        cv.ctrl = pts;
        cv.n_ctrl = m;
        cv.degree = 1;
        g = gadpp_metric_grid_length(&cv, &grid);
        if (g < 0) {
            snprintf(err, errlen, "trajectory: cannot measure its grid length");
            free(pts);
            return -1;
        }
        out->grid_length = (double)g;
    }
    free(pts);
    return 0;
}

/* ---- clearance to the movers ---- */

int sv_clearance_of(const sv_run *r, double robot_radius, const int *movers, int n_movers,
                    sv_clearance *out, char *err, size_t errlen)
{
    int *cursor = NULL, j = -1;
    double *times = NULL;

    out->samples = 0;
    out->min_m = INFINITY;
    out->t = 0;
    out->obstacle_id = 0;
    if (!(robot_radius >= 0) || !isfinite(robot_radius)) {
        snprintf(err, errlen, "robot radius %g: must be a non-negative number of metres",
                 robot_radius);
        return -1;
    }
    if (r->n_tracks == 0 || r->n_poses == 0 || r->n_truth_t == 0)
        return 0;
    cursor = calloc((size_t)r->n_tracks, sizeof *cursor);
    times = malloc(sizeof *times * (size_t)r->n_truth_t);
    if (!cursor || !times) {
        free(cursor);
        free(times);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    memcpy(times, r->truth_t, sizeof *times * (size_t)r->n_truth_t);
    gadpp_stats_sort(times, r->n_truth_t);
    /* Each robot state against the newest truth message at or before it:
     * a mover is where that message put it, and absent (hidden) when the
     * message does not list it. Robot states and each track's samples are
     * in the order their one publisher sent them, which is time order. */
    for (int i = 0; i < r->n_poses; i++) {
        const sv_pose *pose = &r->poses[i];
        int judged = 0;
        if (pose->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED)
            break;
        while (j + 1 < r->n_truth_t && times[j + 1] <= pose->t)
            j++;
        /* No truth yet, or none for a second (lost): nothing to judge by. */
        if (j < 0 || pose->t - times[j] > 1.0)
            continue;
        for (int k = 0; k < r->n_tracks; k++) {
            const sv_track *tk = &r->tracks[k];
            double c;
            while (cursor[k] < tk->n && tk->t[cursor[k]] < times[j])
                cursor[k]++;
            if (cursor[k] >= tk->n || tk->t[cursor[k]] != times[j] ||
                !is_mover(movers, n_movers, tk->id))
                continue;
            c = footprint_dist(tk, tk->x[cursor[k]], tk->y[cursor[k]], pose->x, pose->y) -
                robot_radius;
            judged = 1;
            if (c < out->min_m) {
                out->min_m = c;
                out->t = pose->t;
                out->obstacle_id = tk->id;
            }
        }
        out->samples += judged;
    }
    free(cursor);
    free(times);
    return 0;
}
