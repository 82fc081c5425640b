/*
 * path_accept.c - the robot's path acceptance rules (see path_accept.h).
 */
#include "path_accept.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/bezier.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>

#include "controller.h"

/* The wire check runs first: it must let through every path these rules accept. */
#if ROBOT_PATH_MAX_POINTS > GADPP_MSG_MAX_POINTS
#error "ROBOT_PATH_MAX_POINTS above the wire limit GADPP_MSG_MAX_POINTS (gadpp_msgs/msg_wire.h)"
#endif

static const char *const verdict_names[ROBOT_PATH_N_VERDICTS] = {
    "ok", "decode", "version", "sender", "replay", "stale", "duplicate",
    "shape", "nonfinite", "field", "far", "auth", "flood", "clock"
};

const char *robot_path_verdict_name(robot_path_verdict v)
{
    if ((int)v < 0 || v >= ROBOT_PATH_N_VERDICTS)
        return "unknown";
    return verdict_names[v];
}

int robot_accept_init(robot_accept *a, const robot_accept_config *cfg, char *err, size_t errlen)
{
    robot_accept z = {0};
    robot_accept_config k = cfg ? *cfg : z.cfg;
    *a = z;
    if (k.start_tol == 0.0)
        k.start_tol = 2.5;
    if (k.start_window == 0.0)
        k.start_window = 4.0;
    if (k.flatten_tol == 0.0)
        k.flatten_tol = 0.01;
    if (k.sender == 0)
        k.sender = GADPP_SENDER_BASESTATION;
    if (!isfinite(k.field_x0) || !isfinite(k.field_y0) || !isfinite(k.field_x1) ||
        !isfinite(k.field_y1) || !(k.field_x1 > k.field_x0) || !(k.field_y1 > k.field_y0)) {
        snprintf(err, errlen, "path acceptance: field [%g, %g] x [%g, %g] is empty or not finite",
                 k.field_x0, k.field_x1, k.field_y0, k.field_y1);
        return -1;
    }
    if (!(k.start_tol > 0.0) || !isfinite(k.start_tol) || !(k.start_window > 0.0) ||
        !isfinite(k.start_window) || !(k.flatten_tol > 0.0) || !isfinite(k.flatten_tol)) {
        snprintf(err, errlen, "path acceptance: start_tol %g, start_window %g, flatten_tol %g "
                 "must be positive and finite", k.start_tol, k.start_window, k.flatten_tol);
        return -1;
    }
    a->cfg = k;
    a->x = malloc(ROBOT_PATH_MAX_POINTS * sizeof *a->x);
    a->y = malloc(ROBOT_PATH_MAX_POINTS * sizeof *a->y);
    a->scratch = malloc(2 * ROBOT_PATH_MAX_POINTS * sizeof(gadpp_vec2));
    if (!a->x || !a->y || !a->scratch) {
        robot_accept_free(a);
        snprintf(err, errlen, "path acceptance: out of memory");
        return -1;
    }
    a->plan_id = -1;
    if (gadpp_ratelimit_init(&a->rate, a->rate_slots, ROBOT_PATH_RATE_SENDERS,
                             ROBOT_PATH_MAC_PER_S, ROBOT_PATH_MAC_PER_S) != 0) {
        robot_accept_free(a);
        snprintf(err, errlen, "path acceptance: bad rate limit");
        return -1;
    }
    return 0;
}

void robot_accept_set_clock(robot_accept *a, robot_clock_fn clock, void *ctx)
{
    a->clock = clock;
    a->clock_ctx = ctx;
}

void robot_accept_free(robot_accept *a)
{
    if (!a)
        return;
    free(a->x);
    free(a->y);
    free(a->scratch);
    a->x = a->y = NULL;
    a->scratch = NULL;
}

long robot_accept_total(const robot_accept *a)
{
    long t = 0;
    int i;
    for (i = 0; i < ROBOT_PATH_N_VERDICTS; i++)
        t += a->counts[i];
    return t;
}

long robot_accept_rejected(const robot_accept *a)
{
    return robot_accept_total(a) - a->counts[ROBOT_PATH_OK];
}

static robot_path_verdict verdict(robot_accept *a, robot_path_verdict v, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static robot_path_verdict verdict(robot_accept *a, robot_path_verdict v, const char *fmt, ...)
{
    va_list ap;
    a->counts[v]++;
    va_start(ap, fmt);
    vsnprintf(a->reason, sizeof a->reason, fmt, ap);
    va_end(ap);
    return v;
}

robot_path_verdict robot_accept_bytes(robot_accept *a, const void *buf, size_t len,
                                      double rx, double ry)
{
    gadpp_path_t m;
    gadpp_wire_why why;
    robot_path_verdict v;
    a->msg_seq = a->msg_plan = -1;
    /* LCM's decoder is only ever given one complete path_t (msg_wire.h). */
    if (!gadpp_msg_wire_check(GADPP_MSG_PATH, buf, len, &why))
        return verdict(a, ROBOT_PATH_DECODE, "path_t does not decode: %s", why.text);
    memset(&m, 0, sizeof m);
    if (gadpp_path_t_decode(buf, 0, (int)len, &m) < 0) {
        gadpp_path_t_decode_cleanup(&m);
        return verdict(a, ROBOT_PATH_DECODE, "path_t does not decode (LCM decoder failed)");
    }
    /* Before the MAC: over budget costs no MAC computation. */
    if (a->clock && !gadpp_ratelimit_take(&a->rate, m.hdr.sender, a->clock(a->clock_ctx))) {
        a->msg_seq = m.hdr.seq;
        a->msg_plan = m.plan_id;
        gadpp_path_t_decode_cleanup(&m);
        return verdict(a, ROBOT_PATH_FLOOD, "sender %d over its MAC budget (%d a second)",
                       (int)m.hdr.sender, ROBOT_PATH_MAC_PER_S);
    }
    /* After the structure (garbage stays "decode"), before any rule: a
     * forged seq or boot_id must not move the replay window. */
    if (a->cfg.keys && a->clock)
        gadpp_keyring_set_time(a->cfg.keys, a->clock(a->clock_ctx));
    if (a->cfg.keys && gadpp_keyring_verify(a->cfg.keys, GADPP_CHAN_PATH, buf, len) != 0) {
        a->msg_seq = m.hdr.seq;
        a->msg_plan = m.plan_id;
        gadpp_path_t_decode_cleanup(&m);
        return verdict(a, ROBOT_PATH_AUTH, "MAC does not verify under the path key");
    }
    if (a->clock) {
        /* After the MAC: only then is utime the base station's. */
        double off = ((double)m.hdr.utime - (double)a->clock(a->clock_ctx)) / 1e6;
        if (!(fabs(off) <= ROBOT_PATH_FRESH_S)) {
            a->msg_seq = m.hdr.seq;
            a->msg_plan = m.plan_id;
            gadpp_path_t_decode_cleanup(&m);
            return verdict(a, ROBOT_PATH_CLOCK, "header.utime %.3f s from the robot's clock "
                           "(window %g s): recorded earlier, or not on the shared clock",
                           off, ROBOT_PATH_FRESH_S);
        }
    }
    v = robot_accept_msg(a, &m, rx, ry);
    gadpp_path_t_decode_cleanup(&m);
    return v;
}

robot_path_verdict robot_accept_msg(robot_accept *a, const gadpp_path_t *m,
                                    double rx, double ry)
{
    const robot_accept_config *k = &a->cfg;
    int i, n;
    double best, s, window;
    const double eps = 1e-6;

    a->reason[0] = '\0';
    a->msg_seq = m->hdr.seq;
    a->msg_plan = m->plan_id;
    if (m->hdr.version != GADPP_HEADER_T_VERSION)
        return verdict(a, ROBOT_PATH_VERSION, "header.version %d, this robot knows %d",
                       m->hdr.version, GADPP_HEADER_T_VERSION);
    if (m->hdr.sender != k->sender)
        return verdict(a, ROBOT_PATH_SENDER, "header.sender %d, expected %d",
                       (int)m->hdr.sender, (int)k->sender);
    {
        /* A new boot of the base station: its seq and plan ids start over. */
        char why[160];
        int new_boot;
        if (!robot_boot_window_take(&a->win, &m->hdr, &new_boot, why, sizeof why))
            return verdict(a, ROBOT_PATH_REPLAY, "%s", why);
        if (new_boot)
            a->have_plan = 0;
    }
    if (a->have_plan && m->plan_id < a->last_plan)
        return verdict(a, ROBOT_PATH_STALE, "plan_id %lld older than plan %lld in use",
                       (long long)m->plan_id, (long long)a->last_plan);
    if (a->have_plan && m->plan_id == a->last_plan)
        return verdict(a, ROBOT_PATH_DUPLICATE, "plan_id %lld is the plan in use",
                       (long long)m->plan_id);

    if (m->n_points == 0 && m->n_ctrl >= 2) {
        /* Control points only: flatten them the way the planner would. */
        gadpp_vec2 *ctrl = a->scratch;
        gadpp_curve c;
        int r;
        if (m->n_ctrl > ROBOT_PATH_MAX_POINTS || !m->ctrl_x || !m->ctrl_y)
            return verdict(a, ROBOT_PATH_SHAPE, "n_ctrl = %d is too many", m->n_ctrl);
        for (i = 0; i < m->n_ctrl; i++) {
            if (!isfinite(m->ctrl_x[i]) || !isfinite(m->ctrl_y[i]))
                return verdict(a, ROBOT_PATH_NONFINITE, "control point %d is not finite", i);
            ctrl[i].x = (gadpp_real)m->ctrl_x[i];
            ctrl[i].y = (gadpp_real)m->ctrl_y[i];
        }
        c.ctrl = ctrl;
        c.n_ctrl = m->n_ctrl;
        c.degree = m->degree;
        if (gadpp_curve_pieces(&c) < 1)
            return verdict(a, ROBOT_PATH_SHAPE, "n_ctrl = %d does not fit degree %d",
                           m->n_ctrl, m->degree);
        /* The second half of the scratch takes the flattened points. */
        {
            gadpp_vec2 *out = ctrl + ROBOT_PATH_MAX_POINTS;
            r = gadpp_curve_flatten_to(&c, (gadpp_real)k->flatten_tol, out,
                                       ROBOT_PATH_MAX_POINTS);
            if (r < 2)
                return verdict(a, ROBOT_PATH_SHAPE, "control points flatten to %s",
                               r < 0 ? "too many points" : "fewer than 2 points");
            for (i = 0; i < r; i++) {
                a->x[i] = out[i].x;
                a->y[i] = out[i].y;
            }
            n = r;
        }
    } else {
        if (m->n_points < 2)
            return verdict(a, ROBOT_PATH_SHAPE, "n_points = %d, a path needs at least 2",
                           (int)m->n_points);
        if (m->n_points > ROBOT_PATH_MAX_POINTS)
            return verdict(a, ROBOT_PATH_SHAPE, "n_points = %d, more than %d",
                           (int)m->n_points, ROBOT_PATH_MAX_POINTS);
        n = m->n_points;
        for (i = 0; i < n; i++) {
            if (!isfinite(m->point_x[i]) || !isfinite(m->point_y[i]))
                return verdict(a, ROBOT_PATH_NONFINITE, "point %d (%g, %g) is not finite",
                               i, m->point_x[i], m->point_y[i]);
            a->x[i] = m->point_x[i];
            a->y[i] = m->point_y[i];
        }
    }
    for (i = 0; i < n; i++)
        if (a->x[i] < k->field_x0 - eps || a->x[i] > k->field_x1 + eps ||
            a->y[i] < k->field_y0 - eps || a->y[i] > k->field_y1 + eps)
            return verdict(a, ROBOT_PATH_FIELD, "point %d (%g, %g) leaves the field "
                           "[%g, %g] x [%g, %g]", i, a->x[i], a->y[i],
                           k->field_x0, k->field_x1, k->field_y0, k->field_y1);
    /* Nearest approach to the robot within the first start_window metres,
     * widened by the robot's travel since the state the plan started from. */
    window = k->start_window;
    if (a->travel && m->based_on_robot_seq >= 0) {
        double d = a->travel(a->travel_ctx, m->based_on_robot_seq);
        if (d > 0)
            window += d;
    }
    best = hypot(a->x[0] - rx, a->y[0] - ry);
    s = 0.0;
    for (i = 1; i < n && s < window; i++) {
        double ax = a->x[i - 1], ay = a->y[i - 1];
        double dx = a->x[i] - ax, dy = a->y[i] - ay;
        double l2 = dx * dx + dy * dy, u = 0.0, d, umax = 1.0;
        /* only the part of this segment inside the window counts */
        if (l2 > 0.0) {
            u = ((rx - ax) * dx + (ry - ay) * dy) / l2;
            umax = fmin(1.0, (window - s) / sqrt(l2));
        }
        u = u < 0.0 ? 0.0 : u > umax ? umax : u;
        d = hypot(ax + u * dx - rx, ay + u * dy - ry);
        if (d < best)
            best = d;
        s += sqrt(l2);
    }
    if (best > k->start_tol)
        return verdict(a, ROBOT_PATH_FAR, "path passes %.2f m from the robot at (%.2f, %.2f) "
                       "in its first %.1f m, more than %.2f m", best, rx, ry,
                       window, k->start_tol);
    a->window = window;
    a->n = n;
    a->plan_id = m->plan_id;
    a->last_plan = m->plan_id;
    a->have_plan = 1;
    a->counts[ROBOT_PATH_OK]++;
    return ROBOT_PATH_OK;
}
