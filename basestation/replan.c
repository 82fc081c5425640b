/*
 * replan.c - the replan decision and the hysteresis (see replan.h).
 */
#include "replan.h"

#include <math.h>
#include <string.h>

static const char *const reason_names[BS_REPLAN_REASON_COUNT] = {
    "none", "no_plan", "blocked", "threat", "off_path", "cleared", "periodic"
};

const char *bs_replan_reason_name(bs_replan_reason r)
{
    if ((int)r < 0 || r >= BS_REPLAN_REASON_COUNT)
        return "unknown";
    return reason_names[r];
}

static int bad(double v)
{
    return !isfinite(v) || v < 0;
}

int bs_replan_init(bs_replan *r, const bs_replan_config *cfg)
{
    bs_replan_config c;
    memset(r, 0, sizeof *r);
    if (!cfg || !(cfg->robot_radius > 0) || !(cfg->robot_speed > 0) || bad(cfg->robot_radius) ||
        bad(cfg->robot_speed) || bad(cfg->horizon_s) || bad(cfg->max_motion_m) || bad(cfg->min_interval_s) ||
        bad(cfg->retry_interval_s) || bad(cfg->periodic_s) || bad(cfg->accept_ratio) ||
        cfg->accept_ratio >= 1 || bad(cfg->accept_abs) || bad(cfg->detour_dist) ||
        bad(cfg->off_path_dist) || bad(cfg->goal_tol))
        return -1;
    c = *cfg;
    if (c.horizon_s == 0)
        c.horizon_s = 8;
    if (c.max_motion_m == 0)
        c.max_motion_m = 5;
    if (c.min_interval_s == 0)
        c.min_interval_s = 1;
    if (c.retry_interval_s == 0)
        c.retry_interval_s = 0.25;
    if (c.periodic_s == 0)
        c.periodic_s = 5;
    if (c.accept_ratio == 0)
        c.accept_ratio = 0.02;
    if (c.accept_abs == 0)
        c.accept_abs = 0.3;
    if (c.detour_dist == 0)
        c.detour_dist = 1.5;
    if (c.off_path_dist == 0)
        c.off_path_dist = 2;
    if (c.goal_tol == 0)
        c.goal_tol = 0.25;
    r->cfg = c;
    return 0;
}

void bs_replan_new_path(bs_replan *r)
{
    r->progress = 0;
    r->offset = 0;
    r->status = BS_PATH_CLEAR;
    r->culprit_uid = 0;
}

static double seg_project(double px, double py, double ax, double ay, double bx, double by,
                          double *t_out)
{
    double ux = bx - ax, uy = by - ay, l2 = ux * ux + uy * uy, t = 0;
    if (l2 > 0) {
        t = ((px - ax) * ux + (py - ay) * uy) / l2;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
    }
    if (t_out)
        *t_out = t;
    return hypot(px - ax - t * ux, py - ay - t * uy);
}

/* How far ahead of its last segment the robot is looked for: far enough for
 * any gap between robot states, short enough that a path folding back past
 * itself does not make the robot jump ahead. */
#define REPLAN_TRACK_WINDOW 20.0

double bs_replan_track(bs_replan *r, const bs_path *p, double rx, double ry)
{
    int nseg = p->n - 1, best = r->progress;
    double best_d = INFINITY, s = 0;
    if (p->n < 2) {
        r->progress = 0;
        r->offset = hypot(rx - p->x[0], ry - p->y[0]);
        return r->offset;
    }
    if (r->progress >= nseg)
        r->progress = nseg - 1;
    for (int pass = 0; pass < 2 && best_d > r->cfg.off_path_dist; pass++) {
        /* First the window ahead; if the robot is not there, anywhere. */
        int from = pass == 0 ? r->progress : 0;
        s = 0;
        for (int i = from; i < nseg; i++) {
            double d = seg_project(rx, ry, p->x[i], p->y[i], p->x[i + 1], p->y[i + 1], NULL);
            if (d < best_d) {
                best_d = d;
                best = i;
            }
            s += hypot(p->x[i + 1] - p->x[i], p->y[i + 1] - p->y[i]);
            if (pass == 0 && s > REPLAN_TRACK_WINDOW)
                break;
        }
    }
    r->progress = best;
    r->offset = best_d;
    return best_d;
}

double bs_replan_remaining(const bs_replan *r, const bs_path *p, double rx, double ry)
{
    int i = r->progress;
    double t, d, s;
    if (p->n < 2)
        return hypot(rx - p->x[0], ry - p->y[0]);
    d = seg_project(rx, ry, p->x[i], p->y[i], p->x[i + 1], p->y[i + 1], &t);
    s = (1 - t) * hypot(p->x[i + 1] - p->x[i], p->y[i + 1] - p->y[i]);
    for (int k = i + 1; k + 1 < p->n; k++)
        s += hypot(p->x[k + 1] - p->x[k], p->y[k + 1] - p->y[k]);
    return s + d;
}

bs_path_status bs_replan_status(bs_replan *r, const bs_path *p, const bs_obstacle *obs, int n_obs)
{
    bs_path_status st = BS_PATH_CLEAR;
    r->culprit_uid = 0;
    for (int k = 0; k < n_obs; k++) {
        bs_exact_dyn d;
        bs_exact_still(&obs[k], &d);
        if (bs_exact_check_polyline(NULL, &d, 1, p->x, p->y, p->n, r->progress, r->cfg.robot_radius,
                                    NULL) == 1) {
            r->culprit_uid = obs[k].uid;
            r->status = BS_PATH_BLOCKED;
            return BS_PATH_BLOCKED;
        }
    }
    {
        /* The same time-aware test the planner's output had to pass. */
        bs_exact_timing tm;
        bs_exact_hit hit;
        memset(&tm, 0, sizeof tm);
        tm.speed = r->cfg.robot_speed;
        tm.horizon_s = r->cfg.horizon_s;
        tm.max_sweep_m = r->cfg.max_motion_m;
        if (bs_exact_check_timed(NULL, obs, n_obs, p->x, p->y, p->n, r->progress, r->cfg.robot_radius,
                                 &tm, &hit) == 1) {
            r->culprit_uid = obs[hit.index].uid;
            st = BS_PATH_THREATENED;
        }
    }
    r->status = st;
    return st;
}

/* A removed obstacle had shaped the path if it was close to the path ahead:
 * within its own extent, the robot radius and detour_dist. */
static int removal_near_path(const bs_replan *r, const bs_path *p, const bs_obstacle *o)
{
    bs_exact_dyn d;
    bs_exact_still(o, &d);
    d.pad += r->cfg.detour_dist;
    return bs_exact_check_polyline(NULL, &d, 1, p->x, p->y, p->n, r->progress, r->cfg.robot_radius,
                                   NULL) == 1;
}

static int elapsed(const bs_replan *r, int64_t now_us, double interval_s)
{
    return !r->have_attempt || (double)(now_us - r->last_attempt_us) >= interval_s * 1e6;
}

bs_replan_reason bs_replan_decide(bs_replan *r, const bs_path *p, double rx, double ry,
                                  double gx, double gy, const bs_obstacle *obs, int n_obs,
                                  const bs_obstacle *removed, int n_removed, int64_t now_us)
{
    bs_replan_reason why = BS_REPLAN_NONE;
    double interval = r->cfg.min_interval_s;

    if (!p || p->n < 1) {
        r->status = BS_PATH_NONE;
        why = BS_REPLAN_NO_PLAN;
        interval = r->cfg.retry_interval_s;
    } else {
        bs_replan_track(r, p, rx, ry);
        for (int k = 0; k < n_removed; k++)
            if (removal_near_path(r, p, &removed[k]))
                r->cleared_pending = 1;
        if (hypot(p->goal_x - gx, p->goal_y - gy) > r->cfg.goal_tol) {
            r->status = BS_PATH_OFF;
            why = BS_REPLAN_OFF_PATH;
            interval = r->cfg.retry_interval_s;
        } else {
            bs_path_status st = bs_replan_status(r, p, obs, n_obs);
            if (st == BS_PATH_BLOCKED) {
                why = BS_REPLAN_BLOCKED;
                interval = r->cfg.retry_interval_s;
            } else if (st == BS_PATH_THREATENED) {
                why = BS_REPLAN_THREAT;
            } else if (r->offset > r->cfg.off_path_dist) {
                r->status = BS_PATH_OFF;
                why = BS_REPLAN_OFF_PATH;
            } else if (r->cleared_pending) {
                why = BS_REPLAN_CLEARED;
            } else if (elapsed(r, now_us, r->cfg.periodic_s)) {
                why = BS_REPLAN_PERIODIC;
            }
        }
    }
    if (why == BS_REPLAN_NONE)
        return why;
    if (!elapsed(r, now_us, interval)) {
        r->n_throttled++;
        return BS_REPLAN_NONE;
    }
    r->have_attempt = 1;
    r->last_attempt_us = now_us;
    r->cleared_pending = 0;
    r->n_reason[why]++;
    return why;
}

int bs_replan_accept(const bs_replan *r, bs_path_status cur, double cur_remaining, double new_len)
{
    if (!isfinite(new_len) || new_len < 0)
        return 0;
    if (cur != BS_PATH_CLEAR)
        return 1;
    return new_len < cur_remaining * (1 - r->cfg.accept_ratio) - r->cfg.accept_abs;
}
