/*
 * safety.c - the robot's safety rule from its own knowledge (see safety.h).
 */
#include "safety.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Sampling step of the mover prediction, seconds. */
#define PREDICT_STEP 0.05
/* What the rule is doing about movers. */
enum { MODE_FREE = 0, MODE_HOLD = 1, MODE_ESCAPE = 2, MODE_BACKOFF = 3 };
/* Metres of gap a different manoeuvre must win by before the rule switches:
 * flipping between manoeuvres halfway is worse than either. */
#define SWITCH_GAIN 0.2
/* Reaction time the rule allows itself before braking, seconds: it runs
 * every step, so this is slack for the prediction, not a latency. */
#define REACT 0.25

int robot_safety_init(robot_safety *s, const robot_safety_config *cfg, char *err, size_t errlen)
{
    robot_safety_config k;
    memset(s, 0, sizeof *s);
    memset(&k, 0, sizeof k);
    if (cfg)
        k = *cfg;
    if (k.radius == 0)
        k.radius = 0.3;
    if (k.max_speed == 0)
        k.max_speed = 1.0;
    if (k.max_accel == 0)
        k.max_accel = 1.0;
    if (k.margin == 0)
        k.margin = 0.25;
    if (k.horizon == 0)
        k.horizon = 1.0;
    if (k.spread == 0)
        k.spread = 1.0;
    else if (k.spread < 0)
        k.spread = 0; /* explicitly none */
    if (k.sigma_k == 0)
        k.sigma_k = 3.0;
    else if (k.sigma_k < 0)
        k.sigma_k = 0;
    {
        const struct {
            const char *name;
            double v, max;
        } checks[] = {{"radius", k.radius, 100},         {"max_speed", k.max_speed, 100},
                      {"max_accel", k.max_accel, 1000},  {"margin", k.margin, 100},
                      {"horizon", k.horizon, 100}};
        size_t i;
        for (i = 0; i < sizeof checks / sizeof checks[0]; i++)
            if (!isfinite(checks[i].v) || checks[i].v <= 0 || checks[i].v > checks[i].max) {
                snprintf(err, errlen, "safety config: %s = %g, expected 0 (default) or in (0, %g]",
                         checks[i].name, checks[i].v, checks[i].max);
                return -1;
            }
    }
    if (!isfinite(k.spread) || k.spread > 100 || !isfinite(k.sigma_k) || k.sigma_k > 10) {
        snprintf(err, errlen, "safety config: spread = %g (expected up to 100), sigma_k = %g "
                 "(expected up to 10)", k.spread, k.sigma_k);
        return -1;
    }
    s->cfg = k;
    return 0;
}

double robot_safety_free_along(const robot_safety *s, const robot_safety_input *in, double dir,
                               double range)
{
    /* A ray at lateral offset o meets the disc's rim at sqrt(r^2 - o^2),
     * so that much is subtracted. */
    static const double offs[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    const double r = s->cfg.radius;
    double c = cos(dir), sn = sin(dir), best = range;
    int i;
    for (i = 0; i < 5; i++) {
        double o = offs[i] * r * 0.999, front = sqrt(r * r - o * o), len = range + front;
        double ax = in->pose.x - sn * o, ay = in->pose.y + c * o;
        double f = in->ray(in->ray_ctx, ax, ay, ax + c * len, ay + sn * len);
        if (f < 1.0) {
            double free = f * len - front;
            if (free < best)
                best = free < 0 ? 0 : free;
        }
    }
    return best;
}

/* A speed profile along the current heading: speed v0 for t_coast seconds,
 * then accelerating at acc (negative: braking) until v_end, then steady. */
typedef struct profile {
    double v0, t_coast, acc, v_end;
} profile;

static double profile_dist(const profile *p, double t)
{
    double d, tau, t_ramp;
    if (t <= p->t_coast)
        return p->v0 * t;
    d = p->v0 * p->t_coast;
    tau = t - p->t_coast;
    t_ramp = p->acc != 0 ? (p->v_end - p->v0) / p->acc : 0;
    if (t_ramp < 0)
        t_ramp = 0;
    if (tau < t_ramp)
        return d + p->v0 * tau + 0.5 * p->acc * tau * tau;
    return d + p->v0 * t_ramp + 0.5 * p->acc * t_ramp * t_ramp + p->v_end * (tau - t_ramp);
}

/* Seconds over which a track's velocity uncertainty widens its predicted
 * place. Beyond them the spread allowance (a mover that turns) dominates
 * and the rule, run again every step, sees the track's newer estimate; a
 * longer reach would keep a robot from ever passing a parked mover, whose
 * filtered velocity keeps some uncertainty forever. */
#define VEL_SIGMA_T 1.0

/* A track's velocity as the rule uses it: none when the estimate cannot be
 * told from standing still (under twice its own sigma). A parked mover or
 * a wall-like shape keeps a filtered velocity of a few tenths of a m/s of
 * noise forever; taken at its word, with the widening for turns on top,
 * it kept a robot waiting beside a still block for 100 s. The velocity's
 * sigma still widens the track (widen). */
static void velocity(const robot_track *m, double *vx, double *vy)
{
    if (hypot(m->vx, m->vy) < 2 * m->vel_sigma) {
        *vx = *vy = 0;
    } else {
        *vx = m->vx;
        *vy = m->vy;
    }
}

/* The clearance around a track, `t` seconds into the prediction, beyond
 * its extent: a mover may turn or reverse where the straight extrapolation
 * cannot see it (spread x its speed per second since it was last seen),
 * and its velocity is only known to vel_sigma. */
static double widen(const robot_safety *s, const robot_track *m, double t)
{
    double since = m->age + t, vx, vy;
    velocity(m, &vx, &vy);
    return s->cfg.spread * hypot(vx, vy) * since + m->vel_sigma * fmin(since, VEL_SIGMA_T);
}

/* Distance from (px, py) to the track's axis (a point for a disc, a
 * segment for a capsule) when its centre is at (cx, cy). */
static double axis_dist(const robot_track *m, double cx, double cy, double px, double py)
{
    double ux = px - cx, uy = py - cy, hh = m->hx * m->hx + m->hy * m->hy, f;
    if (hh <= 0)
        return hypot(ux, uy);
    f = (ux * m->hx + uy * m->hy) / hh;
    f = f < -1 ? -1 : f > 1 ? 1 : f;
    return hypot(ux - f * m->hx, uy - f * m->hy);
}

/* Smallest gap (centre distance minus the clearance) between the robot
 * moving along `pr` and every track in sight, over [0, horizon] seconds.
 * nominal: each track where its velocity takes it, without the widening
 * for turns and velocity uncertainty (what will happen unless the mover
 * changes course, as opposed to what might). */
static double profile_gap(const robot_safety *s, const robot_safety_input *in, const profile *pr,
                          double horizon, double mult, int nominal)
{
    double c = cos(in->pose.heading), sn = sin(in->pose.heading), best = INFINITY;
    /* Farthest the profile gets from the start either way (a back-off goes
     * forward while it brakes, then backwards). */
    double reach = fmax(fabs(profile_dist(pr, horizon)),
                        pr->v0 * pr->t_coast + pr->v0 * pr->v0 / (2 * s->cfg.max_accel));
    int i, n = in->n_tracks < 256 ? in->n_tracks : 256;
    for (i = 0; i < n; i++) {
        const robot_track *m = &in->tracks[i];
        double speed, clear, lb, t, vx, vy;
        if (!s->visible[i])
            continue;
        velocity(m, &vx, &vy);
        speed = hypot(vx, vy);
        clear = s->cfg.radius + m->radius + mult * s->cfg.margin + s->cfg.sigma_k * m->pos_sigma;
        /* Too far for either to close the distance within the horizon: the
         * gap only matters where it is small, so a lower bound will do. */
        lb = axis_dist(m, m->x, m->y, in->pose.x, in->pose.y) - clear - reach - speed * horizon -
             (nominal ? 0 : widen(s, m, horizon));
        if (lb > 0) {
            best = fmin(best, lb);
            continue;
        }
        for (t = 0; t <= horizon + 1e-9; t += PREDICT_STEP) {
            double d = profile_dist(pr, t);
            double g = axis_dist(m, m->x + vx * t, m->y + vy * t, in->pose.x + c * d,
                                 in->pose.y + sn * d) - clear - (nominal ? 0 : widen(s, m, t));
            if (g < best)
                best = g;
        }
    }
    return best;
}

/* Free distance from the robot's disc along direction dir to the nearest
 * track in sight as it is now (no prediction), capped at range: what the
 * robot sees in its way, mover or not. Sampled every 5 cm. */
static double tracks_free_along(const robot_safety *s, const robot_safety_input *in, double dir,
                                double range)
{
    double c = cos(dir), sn = sin(dir), best = range;
    int i, n = in->n_tracks < 256 ? in->n_tracks : 256;
    for (i = 0; i < n; i++) {
        const robot_track *m = &in->tracks[i];
        double d, reach = s->cfg.radius + m->radius;
        if (!s->visible[i])
            continue;
        if (axis_dist(m, m->x, m->y, in->pose.x, in->pose.y) - reach - hypot(m->hx, m->hy) > best)
            continue;
        for (d = 0; d < best; d += 0.05)
            if (axis_dist(m, m->x, m->y, in->pose.x + c * d, in->pose.y + sn * d) < reach) {
                /* Already touching: only motion away from it is free. */
                if (d == 0 && axis_dist(m, m->x, m->y, in->pose.x + c * 0.05,
                                        in->pose.y + sn * 0.05) >=
                                  axis_dist(m, m->x, m->y, in->pose.x, in->pose.y))
                    break;
                best = d;
                break;
            }
    }
    return best;
}

/* A track behind a wall is no threat yet: it counts once any of three sight
 * lines (to its centre and to either side of it) is clear of the map. */
static void sight(robot_safety *s, const robot_safety_input *in)
{
    int i, n = in->n_tracks < 256 ? in->n_tracks : 256;
    for (i = 0; i < n; i++) {
        const robot_track *m = &in->tracks[i];
        double dx = m->x - in->pose.x, dy = m->y - in->pose.y, dl = hypot(dx, dy), nx, ny;
        int side, end;
        s->visible[i] = 0;
        if (dl < 1e-6 || axis_dist(m, m->x, m->y, in->pose.x, in->pose.y) < m->radius + s->cfg.radius) {
            s->visible[i] = 1;
            continue;
        }
        nx = -dy / dl * m->radius;
        ny = dx / dl * m->radius;
        /* Each end of its axis (the centre of a disc), and to either side. */
        for (end = -1; end <= 1 && !s->visible[i]; end += 2)
            for (side = -1; side <= 1 && !s->visible[i]; side++)
                if (in->ray(in->ray_ctx, in->pose.x, in->pose.y, m->x + end * m->hx + side * nx,
                            m->y + end * m->hy + side * ny) >= 1.0)
                    s->visible[i] = 1;
    }
}

double robot_safety_cap(robot_safety *s, const robot_safety_input *in, robot_hazard *why)
{
    const robot_safety_config *k = &s->cfg;
    robot_hazard h = ROBOT_HAZARD_NONE;
    const double a = k->max_accel, vmax = k->max_speed;
    const double v = fmax(in->v, 0.0);
    static const double resume_fracs[4] = {0.1, 0.25, 0.5, 1.0};
    double cap = vmax, d_stop_max, free, cap_s;
    int go = 1, f;

    s->min_gap = INFINITY;
    if (k->off) {
        s->mode = MODE_FREE;
        if (why)
            *why = h;
        return cap;
    }
    sight(s, in);
    /* Static: brake so as to stop `margin` short of whatever is ahead. */
    d_stop_max = vmax * vmax / (2 * a);
    free = robot_safety_free_along(s, in, in->pose.heading, d_stop_max + 2 * k->margin);
    cap_s = sqrt(2 * a * fmax(0.0, free - k->margin));
    if (cap_s < cap) {
        cap = cap_s;
        h = ROBOT_HAZARD_STATIC;
    }
    /* Moving: go on if the robot could still stop safely after REACT more
     * seconds at its speed. If not, brake and hold. Only when braking
     * cannot avoid the mover either (it is coming at the robot) take
     * whichever of holding, driving on at full speed or backing off keeps
     * the largest gap, with hysteresis. Resuming after a stop asks for 1.5x
     * the margin at every speed the robot will pass through on the way back
     * to full speed (a faster robot can be past a crossing that a slower one
     * meets), so that a stop is not undone at the next step. */
    if (s->mode != MODE_FREE) {
        for (f = 0; f < 4; f++) {
            profile ctb = {resume_fracs[f] * vmax, REACT, -a, 0.0};
            double g = profile_gap(s, in, &ctb, REACT + resume_fracs[f] * vmax / a + k->horizon, 1.5, 0);
            s->min_gap = fmin(s->min_gap, g);
            if (g < 0) {
                go = 0;
                break;
            }
        }
    } else {
        double v0 = fmax(v, 0.1 * vmax);
        profile ctb = {v0, REACT, -a, 0.0};
        double g = profile_gap(s, in, &ctb, REACT + v0 / a + k->horizon, 1.0, 0);
        s->min_gap = g;
        go = g >= 0;
    }
    if (go) {
        s->mode = MODE_FREE;
    } else {
        double horizon = vmax / a + k->horizon;
        profile brake = {v, 0.0, -a, 0.0};
        double gb = profile_gap(s, in, &brake, horizon, 1.0, 0);
        if (gb >= 0) {
            s->mode = MODE_HOLD;
        } else {
            /* Backing off: up to half speed, no further than the free space
             * behind allows (less the margin). */
            double behind = robot_safety_free_along(s, in, in->pose.heading + ROBOT_PI,
                                                    2.0 + k->margin);
            double vrev = fmin(0.5 * vmax, sqrt(2 * a * fmax(0.0, behind - k->margin)));
            profile escape = {v, 0.0, a, vmax}, back = {v, 0.0, -a, -vrev};
            profile *pr[4] = {NULL, &brake, &escape, &back};
            double g[4], nom[4];
            int best = MODE_HOLD, mo;
            g[MODE_FREE] = nom[MODE_FREE] = -INFINITY;
            g[MODE_HOLD] = gb;
            g[MODE_ESCAPE] = profile_gap(s, in, &escape, horizon, 1.0, 0);
            g[MODE_BACKOFF] = vrev > 0.05 ? profile_gap(s, in, &back, horizon, 1.0, 0) : -INFINITY;
            /* A manoeuvre that meets a track where it is going (a mover
             * holding its course, or one standing still) is worse than any
             * that meets one only if it turns: the widened gap alone would
             * send the robot into a face right ahead to avoid a mover that
             * might turn towards it. */
            for (mo = MODE_HOLD; mo <= MODE_BACKOFF; mo++)
                nom[mo] = g[mo] == -INFINITY ? -INFINITY
                                             : fmin(0.0, profile_gap(s, in, pr[mo], horizon, 1.0, 1));
            for (mo = MODE_ESCAPE; mo <= MODE_BACKOFF; mo++)
                if (nom[mo] > nom[best] || (nom[mo] == nom[best] && g[mo] > g[best]))
                    best = mo;
            /* A manoeuvre under way is kept unless another is clearly better. */
            if (s->mode == MODE_FREE || nom[best] > nom[s->mode] ||
                (nom[best] == nom[s->mode] && g[best] > g[s->mode] + SWITCH_GAIN))
                s->mode = best;
            s->v_back = vrev;
        }
        if (s->mode == MODE_ESCAPE) {
            h = ROBOT_HAZARD_ESCAPE;
        } else if (s->mode == MODE_BACKOFF) {
            /* Not back into something either. */
            double behind = tracks_free_along(s, in, in->pose.heading + ROBOT_PI, 2.0 + k->margin);
            double vb = fmin(s->v_back, sqrt(2 * a * fmax(0.0, behind - k->margin)));
            cap = -vb;
            h = ROBOT_HAZARD_BACKOFF;
        } else {
            cap = 0;
            h = ROBOT_HAZARD_MOVING;
        }
    }
    /* Whatever the manoeuvre, never drive into a track in the way as it
     * stands now: a face that appeared ahead, a mover parked across the
     * path. The static rule's stopping distance, against what the robot
     * sees rather than what the map says. */
    if (cap > 0) {
        double ahead = tracks_free_along(s, in, in->pose.heading, d_stop_max + 2 * k->margin);
        double cap_t = sqrt(2 * a * fmax(0.0, ahead - k->margin));
        if (cap_t < cap) {
            cap = cap_t;
            if (h == ROBOT_HAZARD_NONE)
                h = ROBOT_HAZARD_MOVING;
        }
    }
    if (why)
        *why = h;
    return cap;
}
