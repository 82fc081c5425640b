/*
 * controller.c - pure pursuit with limits and smooth path switching
 * (see controller.h).
 */
#include "controller.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Points closer than this are one point: a zero-length segment has no
 * direction and would make the projection divide by zero. */
#define CTRL_DUP_EPS 1e-9
/* How far behind its progress the robot may be found on its own path:
 * a little slack lets contact pushes and turns in place re-project, but
 * not so much that a path crossing itself pulls the robot back a lap. */
#define CTRL_BACK_SLACK 0.5
/* Forward speed that still turns the robot when it is (nearly) stopped, as
 * a fraction of max_speed: pure pursuit's omega = 2 v sin(alpha) / D is 0 at
 * v = 0, and a differential drive should turn in place instead. */
#define CTRL_ROT_SPEED_FRAC 0.3
/* Progress may always advance this much per step (metres), so a robot
 * standing still on the path still passes its own projection. */
#define CTRL_MIN_ADVANCE 0.005
/* Braking uses this share of max_accel so that the accel-limited follower
 * of the braking curve never needs more than it has. */
#define CTRL_BRAKE_SHARE 0.8
/* Path curvature is measured as the heading change over this much arc
 * length: the flattened curves' vertices are often millimetres apart, too
 * close for the turn at one vertex to say anything. */
#define CTRL_BEND_WINDOW 0.25
/* Pure pursuit cuts a bend of radius R by R (1 - sqrt(1 - (L / 2R)^2)) with
 * lookahead L: at 2 m/s (L = 1.6 m) a 1.2 m bend by 0.3 m, more than the
 * planner's clearance margin. Half the radius keeps it near 3 % of R. The
 * lookahead shrinks and grows at most CTRL_LD_RATE m/s, so the pursuit
 * point (and the heading command) moves on smoothly; it never goes below
 * CTRL_LD_FLOOR metres, where pursuit of a point so close would twitch. */
#define CTRL_LD_SHARE 0.5
#define CTRL_LD_RATE 2.0
#define CTRL_LD_FLOOR 0.25

robot_ctrl_config robot_ctrl_default_config(void)
{
    robot_ctrl_config c;
    c.max_speed = 1.0;
    c.max_accel = 1.0;
    c.max_turn = 1.5;
    c.lookahead_min = 0.6;
    c.lookahead_gain = 0.8;
    c.goal_tol = 0.15;
    c.blend_time = 0.5;
    c.turn_in_place = 1.2;
    c.join_window = 4.0;
    return c;
}

double robot_wrap_angle(double a)
{
    a = fmod(a + ROBOT_PI, 2.0 * ROBOT_PI);
    if (a < 0)
        a += 2.0 * ROBOT_PI;
    return a - ROBOT_PI;
}

static int check_field(const char *name, double *v, double def, double max,
                       char *err, size_t errlen)
{
    if (*v == 0.0)
        *v = def;
    if (!isfinite(*v) || *v < 0.0 || *v > max) {
        if (errlen)
            snprintf(err, errlen, "controller config: %s = %g, expected 0 (default %g) "
                     "or a positive number up to %g", name, *v, def, max);
        return -1;
    }
    return 0;
}

int robot_ctrl_init(robot_ctrl *c, const robot_ctrl_config *cfg, char *err, size_t errlen)
{
    robot_ctrl_config d = robot_ctrl_default_config();
    robot_ctrl_config k = cfg ? *cfg : d;
    robot_ctrl z = {0};

    *c = z;
    if (check_field("max_speed", &k.max_speed, d.max_speed, 100.0, err, errlen) ||
        check_field("max_accel", &k.max_accel, d.max_accel, 1000.0, err, errlen) ||
        check_field("max_turn", &k.max_turn, d.max_turn, 100.0, err, errlen) ||
        check_field("lookahead_min", &k.lookahead_min, d.lookahead_min, 1e3, err, errlen) ||
        check_field("lookahead_gain", &k.lookahead_gain, d.lookahead_gain, 100.0, err, errlen) ||
        check_field("goal_tol", &k.goal_tol, d.goal_tol, 1e3, err, errlen) ||
        check_field("blend_time", &k.blend_time, d.blend_time, 100.0, err, errlen) ||
        check_field("turn_in_place", &k.turn_in_place, d.turn_in_place, ROBOT_PI, err, errlen) ||
        check_field("join_window", &k.join_window, d.join_window, 1e6, err, errlen))
        return -1;
    c->cfg = k;
    c->plan_id = -1;
    c->state = ROBOT_CTRL_NO_PATH;
    return 0;
}

void robot_ctrl_free(robot_ctrl *c)
{
    if (!c)
        return;
    free(c->px);
    free(c->py);
    free(c->ps);
    c->px = c->py = c->ps = NULL;
    c->n = c->cap = 0;
    c->plan_id = -1;
    c->state = ROBOT_CTRL_NO_PATH;
}

/* Index i of the segment [i, i+1] holding arc length s (clamped). */
static int seg_at(const robot_ctrl *c, double s)
{
    int lo = 0, hi = c->n - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (c->ps[mid] <= s)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* Point at arc length s; past the end it continues along the last segment,
 * so the pursuit point keeps a stable direction while the robot arrives. */
static void point_at(const robot_ctrl *c, double s, double *x, double *y)
{
    int i;
    double len, u;
    if (s <= 0.0) {
        *x = c->px[0];
        *y = c->py[0];
        return;
    }
    i = seg_at(c, s);
    len = c->ps[i + 1] - c->ps[i];
    u = (s - c->ps[i]) / len;
    if (i < c->n - 2 && u > 1.0)
        u = 1.0;
    *x = c->px[i] + u * (c->px[i + 1] - c->px[i]);
    *y = c->py[i] + u * (c->py[i + 1] - c->py[i]);
}

double robot_ctrl_project(const robot_ctrl *c, double x, double y,
                          double s_from, double s_to, double *s_out)
{
    int i, i0, i1;
    double best = INFINITY, best_s = 0.0;
    if (c->n < 2)
        return INFINITY;
    if (s_from < 0.0)
        s_from = 0.0;
    if (s_to > c->ps[c->n - 1])
        s_to = c->ps[c->n - 1];
    if (s_to < s_from)
        s_to = s_from;
    i0 = seg_at(c, s_from);
    i1 = seg_at(c, s_to);
    for (i = i0; i <= i1; i++) {
        double ax = c->px[i], ay = c->py[i];
        double dx = c->px[i + 1] - ax, dy = c->py[i + 1] - ay;
        double len = c->ps[i + 1] - c->ps[i];
        double u = ((x - ax) * dx + (y - ay) * dy) / (len * len);
        double s, qx, qy, d;
        s = c->ps[i] + u * len;
        if (s < s_from)
            s = s_from;
        if (s > s_to)
            s = s_to;
        if (s < c->ps[i])
            s = c->ps[i];
        if (s > c->ps[i + 1])
            s = c->ps[i + 1];
        u = (s - c->ps[i]) / len;
        qx = ax + u * dx;
        qy = ay + u * dy;
        d = hypot(x - qx, y - qy);
        if (d < best) {
            best = d;
            best_s = s;
        }
    }
    if (s_out)
        *s_out = best_s;
    return best;
}

static double lookahead(const robot_ctrl *c)
{
    double l = c->cfg.lookahead_gain * c->v;
    if (l < c->cfg.lookahead_min)
        l = c->cfg.lookahead_min;
    return c->ld_cap > 0.0 && l > c->ld_cap ? c->ld_cap : l;
}

/* The pursuit point on the path itself, before blending. Past the end of
 * the path (the robot overshot) it is the end point, so the robot turns
 * back instead of chasing the virtual extension away. "Past" is only asked
 * near the end: elsewhere the robot may well be beyond the plane of the
 * last segment (a path that spirals in, or doubles back). */
static void raw_target(const robot_ctrl *c, robot_pose pose, double *tx, double *ty)
{
    int m = c->n - 1;
    double ex = c->px[m], ey = c->py[m];
    double dx = ex - c->px[m - 1], dy = ey - c->py[m - 1];
    double len = c->ps[m] - c->ps[m - 1];
    double along = ((pose.x - ex) * dx + (pose.y - ey) * dy) / len;
    double ld = lookahead(c);
    if (along >= 0.0 && c->ps[m] - c->s <= ld) {
        *tx = ex;
        *ty = ey;
        return;
    }
    point_at(c, c->s + ld, tx, ty);
}

int robot_ctrl_set_path(robot_ctrl *c, const double *x, const double *y, int n,
                        int64_t plan_id, robot_pose pose)
{
    return robot_ctrl_set_path_window(c, x, y, n, plan_id, pose, 0.0);
}

int robot_ctrl_set_path_window(robot_ctrl *c, const double *x, const double *y, int n,
                               int64_t plan_id, robot_pose pose, double window)
{
    int i, m = 0;
    double *nx, *ny, *ns;
    if (n < 2 || n > ROBOT_PATH_MAX_POINTS || !x || !y)
        return -1;
    for (i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(y[i]))
            return -1;
    if (!isfinite(pose.x) || !isfinite(pose.y) || !isfinite(pose.heading))
        return -1;
    if (n > c->cap) {
        /* Grown only here, never in the control loop. */
        nx = realloc(c->px, (size_t)n * sizeof *nx);
        if (!nx)
            return -1;
        c->px = nx;
        ny = realloc(c->py, (size_t)n * sizeof *ny);
        if (!ny)
            return -1;
        c->py = ny;
        ns = realloc(c->ps, (size_t)n * sizeof *ns);
        if (!ns)
            return -1;
        c->ps = ns;
        c->cap = n;
    }
    /* Check the deduplicated length before touching the stored path, so a
     * degenerate new path leaves the old one intact. */
    for (i = 1; i < n; i++)
        if (hypot(x[i] - x[m], y[i] - y[m]) > CTRL_DUP_EPS)
            m = i;
    if (m == 0)
        return -1;
    m = 0;
    {
        /* Remember the old heading command before the arrays change. */
        int blend = c->have_target && c->state == ROBOT_CTRL_TRACKING && c->n >= 2;
        double oh = c->last_heading;
        double tx, ty;
        c->px[0] = x[0];
        c->py[0] = y[0];
        c->ps[0] = 0.0;
        for (i = 1; i < n; i++) {
            double d = hypot(x[i] - c->px[m], y[i] - c->py[m]);
            if (d <= CTRL_DUP_EPS)
                continue;
            m++;
            c->px[m] = x[i];
            c->py[m] = y[i];
            c->ps[m] = c->ps[m - 1] + d;
        }
        c->n = m + 1;
        c->plan_id = plan_id;
        c->s = 0.0;
        robot_ctrl_project(c, pose.x, pose.y, 0.0,
                           window > 0.0 && isfinite(window) ? window : c->cfg.join_window,
                           &c->s);
        c->state = ROBOT_CTRL_TRACKING;
        raw_target(c, pose, &tx, &ty);
        if (blend && hypot(tx - pose.x, ty - pose.y) > 1e-9) {
            c->off_h = robot_wrap_angle(oh - atan2(ty - pose.y, tx - pose.x));
            /* smoothstep's steepest slope is 1.5 / T */
            c->blend_total = fmax(c->cfg.blend_time, 1.5 * fabs(c->off_h) / c->cfg.max_turn);
            c->blend_left = c->blend_total;
        } else {
            c->off_h = 0.0;
            c->blend_left = 0.0;
        }
    }
    return 0;
}

void robot_ctrl_clear_path(robot_ctrl *c)
{
    c->state = ROBOT_CTRL_NO_PATH;
    c->plan_id = -1;
    c->have_target = 0;
    c->blend_left = 0.0;
}

static double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Looks at the bends within `horizon` metres ahead of s0. Returns the
 * speed the robot may have now so that, braking at a_brake, it takes every
 * one of them at no more than max_turn / curvature: sqrt(v_bend^2 +
 * 2 a (s_bend - s0)). Why: pure pursuit slows for the arc to its pursuit
 * point, a lookahead ahead; a bend tighter than the robot's turning circle
 * at speed comes into view too late to brake for, and the robot swings wide
 * of a path that was checked for clearance only where it lies. Also gives
 * the largest curvature within `near` metres (for the lookahead). */
static double bend_scan(const robot_ctrl *c, double s0, double horizon, double a_brake,
                        double near, double *kappa_near)
{
    const robot_ctrl_config *k = &c->cfg;
    double cap = k->max_speed, s_end = s0 + horizon;
    int i = seg_at(c, s0 > 0.0 ? s0 : 0.0), j = i + 1;
    *kappa_near = 0.0;
    for (; i + 1 < c->n && c->ps[i] < s_end; i++) {
        double h0, h1, turn, kappa, v_bend, v_now;
        if (j <= i)
            j = i + 1;
        while (j + 1 < c->n && c->ps[j] - c->ps[i] < CTRL_BEND_WINDOW)
            j++;
        if (j + 1 >= c->n)
            break;
        h0 = atan2(c->py[i + 1] - c->py[i], c->px[i + 1] - c->px[i]);
        h1 = atan2(c->py[j + 1] - c->py[j], c->px[j + 1] - c->px[j]);
        turn = fabs(robot_wrap_angle(h1 - h0));
        kappa = turn / fmax(c->ps[j + 1] - c->ps[i], CTRL_BEND_WINDOW);
        if (c->ps[i] <= s0 + near && kappa > *kappa_near)
            *kappa_near = kappa;
        if (kappa * k->max_speed <= k->max_turn)
            continue;
        v_bend = k->max_turn / kappa;
        v_now = sqrt(v_bend * v_bend + 2.0 * a_brake * fmax(0.0, c->ps[i] - s0));
        if (v_now < cap)
            cap = v_now;
    }
    return cap;
}

robot_cmd robot_ctrl_update(robot_ctrl *c, robot_pose pose, double speed_cap, double dt)
{
    const robot_ctrl_config *k = &c->cfg;
    robot_cmd out = {0};
    double ld, dist, len, rem, tx, ty, dx, dy, d, alpha, vt, hf, om, dv;
    double cos_tip = cos(k->turn_in_place);
    int m;

    if (!(dt > 0.0) || !isfinite(dt))
        dt = 0.0;
    if (!(speed_cap >= 0.0))
        speed_cap = 0.0;
    out.heading_cmd = pose.heading;
    out.target_x = pose.x;
    out.target_y = pose.y;
    out.state = c->state;
    if (c->state != ROBOT_CTRL_TRACKING || c->n < 2) {
        /* No path or arrived: brake within the limits, do not turn. */
        c->v = c->v > k->max_accel * dt ? c->v - k->max_accel * dt : 0.0;
        if (c->state == ROBOT_CTRL_ARRIVED)
            c->v = 0.0;
        c->omega = 0.0;
        out.v = c->v;
        return out;
    }

    m = c->n - 1;
    len = c->ps[m];
    {
        /* The lookahead for this step: bounded by the bends it would reach
         * (see CTRL_LD_SHARE), changed at a bounded rate. */
        double l_free = fmax(k->lookahead_gain * c->v, k->lookahead_min), kn, target, step;
        double a_b = CTRL_BRAKE_SHARE * k->max_accel;
        c->v_bend = bend_scan(c, c->s, k->max_speed * k->max_speed / (2.0 * a_b) + l_free, a_b,
                              l_free + CTRL_BEND_WINDOW, &kn);
        target = kn > 0.0 ? fmax(CTRL_LD_SHARE / kn, CTRL_LD_FLOOR) : l_free;
        if (target > l_free)
            target = l_free;
        if (c->ld_cap <= 0.0)
            c->ld_cap = l_free;
        step = CTRL_LD_RATE * dt;
        c->ld_cap += clampd(target - c->ld_cap, -step, step);
    }
    ld = lookahead(c);
    /* Search ahead by more than the robot can travel in one step. The
     * closest point jumps along the path where the robot cuts the inside
     * of a corner (it is equally near both legs); letting progress advance
     * at most twice the robot's own travel keeps the pursuit point, and so
     * the heading command, continuous through the corner. */
    {
        double s_old = c->s, s_new;
        dist = robot_ctrl_project(c, pose.x, pose.y, s_old - CTRL_BACK_SLACK,
                                  s_old + 2.0 * ld + k->max_speed * dt + 1.0, &s_new);
        c->s = fmin(s_new, s_old + fmax(2.0 * c->v * dt, CTRL_MIN_ADVANCE));
    }
    rem = len - c->s;
    out.cross_track = dist;
    out.remaining = rem;

    if (rem <= k->goal_tol && hypot(pose.x - c->px[m], pose.y - c->py[m]) <= k->goal_tol) {
        c->state = ROBOT_CTRL_ARRIVED;
        c->v = 0.0;
        c->omega = 0.0;
        c->have_target = 0;
        out.state = c->state;
        out.target_x = c->px[m];
        out.target_y = c->py[m];
        return out;
    }

    raw_target(c, pose, &tx, &ty);
    dx = tx - pose.x;
    dy = ty - pose.y;
    d = hypot(dx, dy);
    if (d > 1e-9) {
        out.heading_cmd = atan2(dy, dx);
    } else {
        out.heading_cmd = c->have_target ? c->last_heading : pose.heading;
        d = ld;
    }
    if (c->blend_left > 0.0) {
        /* smoothstep of the remaining share: the offset starts and ends its
         * decay with zero rate, so the heading command has no kink. */
        double u = c->blend_left / c->blend_total;
        double f = u * u * (3.0 - 2.0 * u);
        out.heading_cmd = robot_wrap_angle(out.heading_cmd + f * c->off_h);
        c->blend_left -= dt;
    }
    alpha = robot_wrap_angle(out.heading_cmd - pose.heading);
    c->last_heading = out.heading_cmd;
    c->have_target = 1;
    out.target_x = pose.x + d * cos(out.heading_cmd);
    out.target_y = pose.y + d * sin(out.heading_cmd);

    /* Speed: the limit, what the turn rate allows on this arc, the braking
     * curve to the end of the path, the safety cap; then slowed by the
     * heading error so the robot turns in place when it faces away. */
    vt = k->max_speed;
    if (fabs(sin(alpha)) > 1e-9)
        vt = fmin(vt, k->max_turn * d / (2.0 * fabs(sin(alpha))));
    vt = fmin(vt, c->v_bend);
    {
        double creep = fmin(0.1, 0.2 * k->max_speed);
        double brake = sqrt(2.0 * CTRL_BRAKE_SHARE * k->max_accel *
                            fmax(0.0, rem - 0.5 * k->goal_tol));
        vt = fmin(vt, fmax(creep, brake));
    }
    hf = (cos(alpha) - cos_tip) / (1.0 - cos_tip);
    vt *= clampd(hf, 0.0, 1.0);
    vt = fmin(vt, speed_cap);
    dv = clampd(vt - c->v, -k->max_accel * dt, k->max_accel * dt);
    c->v = fmax(0.0, c->v + dv);

    if (fabs(alpha) <= ROBOT_PI / 2) {
        double vr = fmax(c->v, CTRL_ROT_SPEED_FRAC * k->max_speed);
        om = 2.0 * vr * sin(alpha) / d;
    } else {
        om = alpha > 0 ? k->max_turn : -k->max_turn;
    }
    c->omega = clampd(om, -k->max_turn, k->max_turn);

    out.v = c->v;
    out.omega = c->omega;
    out.state = c->state;
    return out;
}
