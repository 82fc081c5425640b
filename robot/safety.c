/*
 * safety.c - the robot's safety rule (see safety.h).
 *
 * Moved here from the Box2D adapter (robot/world.cpp) unchanged in its
 * arithmetic: the same expressions in the same order, so that exact tracks
 * of the world's bodies give the same speed caps bit for bit. The track's
 * uncertainty is one more term subtracted last from every gap; it is 0.0
 * for exact tracks, and x - 0.0 is x.
 */
#include "safety.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "controller.h" /* ROBOT_PI */

/* Sampling step of the moving-obstacle prediction, seconds. */
#define PREDICT_STEP 0.05
/* Metres of gap a different manoeuvre must win by before the rule switches. */
#define SWITCH_GAIN 0.2
/* Reaction time the rule allows itself before braking, seconds: it runs
 * every step, so this is slack for the prediction, not a latency. */
#define REACT 0.25
/* Below this backing-off speed (m/s) backing off is no manoeuvre. */
#define MIN_BACK 0.05

/* A track as the prediction uses it: where it is now and how its clearance
 * grows. unc0 + unc_rate * t is the part of the clearance that the track's
 * age and uncertainty add, t seconds into the prediction. */
typedef struct mover {
    double x, y, vx, vy, radius;
    double unc0, unc_rate;
} mover;

/* What one step works with: the robot and the movers in sight. */
typedef struct view {
    const robot_safety_config *k;
    double px, py, heading;
    int n;
    mover m[ROBOT_TRACK_MAX];
    const robot_track *extra;   /* tracks beyond ROBOT_TRACK_MAX, all in sight */
    int n_extra;
    double t_now;
} view;

/* A speed profile along the heading: speed v0 for t_coast seconds, then
 * accelerating at acc (negative: braking) until v_end, then steady. */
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

static int track_ok(const robot_track *t)
{
    return isfinite(t->x) && isfinite(t->y) && isfinite(t->vx) && isfinite(t->vy) &&
           isfinite(t->radius) && t->radius >= 0 && isfinite(t->pos_sigma) &&
           t->pos_sigma >= 0 && isfinite(t->vel_sigma) && t->vel_sigma >= 0 && isfinite(t->t);
}

/* The track brought to now: extrapolated from its sighting at its velocity,
 * and widened for the time since as for the prediction's own (spread: it may
 * have turned) and by its sigmas. An exact track of now (age 0.0) keeps its
 * numbers exactly: x + vx * 0.0 is x. */
static mover mover_of(const robot_safety_config *k, const robot_track *t, double t_now)
{
    mover m;
    /* A sighting from the future (clocks a little apart) is as fresh as now. */
    double age = t_now - t->t > 0 ? t_now - t->t : 0.0;
    m.x = t->x + t->vx * age;
    m.y = t->y + t->vy * age;
    m.vx = t->vx;
    m.vy = t->vy;
    m.radius = t->radius;
    m.unc0 = k->sigmas * (t->pos_sigma + t->vel_sigma * age) +
             k->spread * hypot(t->vx, t->vy) * age;
    m.unc_rate = k->sigmas * t->vel_sigma;
    return m;
}

static const mover *view_at(const view *w, int i, mover *buf)
{
    if (i < w->n)
        return &w->m[i];
    *buf = mover_of(w->k, &w->extra[i - w->n], w->t_now);
    return buf;
}

/* The gap (centre distance minus the clearance) between the robot at
 * (x, y) and mover m extrapolated t seconds at its velocity. The clearance
 * grows with the prediction's age, in proportion to the mover's speed: a
 * mover may turn or reverse (a scripted bounce does) where the straight
 * extrapolation cannot see it; one standing still is taken to stay. And it
 * grows with the track's own uncertainty, which a sighting's age widens. */
static double mover_gap(const robot_safety_config *k, const mover *m, double t, double x,
                        double y, double mult)
{
    double clear = k->radius + m->radius + mult * k->margin;
    double spread = k->spread * hypot(m->vx, m->vy);
    return hypot(m->x + m->vx * t - x, m->y + m->vy * t - y) - clear - spread * t -
           (m->unc0 + m->unc_rate * t);
}

/* Smallest gap between the robot moving along `pr` and every mover in
 * sight, over [0, horizon] seconds. */
static double profile_gap(const view *w, const profile *pr, double horizon, double mult)
{
    const robot_safety_config *k = w->k;
    double c = cos(w->heading), s = sin(w->heading);
    double best = INFINITY;
    /* Farthest the profile gets from the start either way (a back-off goes
     * forward while it brakes, then backwards). */
    double reach = fmax(fabs(profile_dist(pr, horizon)),
                        pr->v0 * pr->t_coast + pr->v0 * pr->v0 / (2 * k->max_accel));
    int i;
    for (i = 0; i < w->n + w->n_extra; i++) {
        mover buf;
        const mover *m = view_at(w, i, &buf);
        double clear = k->radius + m->radius + mult * k->margin;
        /* Too far for either to close the distance within the horizon: the
         * gap only matters where it is small, so a lower bound will do. */
        double speed = hypot(m->vx, m->vy), spread = k->spread * speed;
        double lb = hypot(m->x - w->px, m->y - w->py) - clear - reach -
                    (speed + spread) * horizon - (m->unc0 + m->unc_rate * horizon);
        double t;
        if (lb > 0) {
            best = fmin(best, lb);
            continue;
        }
        for (t = 0; t <= horizon + 1e-9; t += PREDICT_STEP) {
            double d = profile_dist(pr, t);
            best = fmin(best, mover_gap(k, m, t, w->px + c * d, w->py + s * d, mult));
        }
    }
    return best;
}

/* The gap along `pr` that is opened or lost: the smallest over (0, horizon]
 * into *deepest and the one at the horizon into *end, for a robot that
 * starts inside some mover's clearance already. */
static void profile_opening(const view *w, const profile *pr, double horizon, double *deepest,
                            double *end)
{
    double c = cos(w->heading), s = sin(w->heading), t;
    *deepest = INFINITY;
    *end = INFINITY;
    for (t = PREDICT_STEP; t <= horizon + 1e-9; t += PREDICT_STEP) {
        double d = profile_dist(pr, t), g = INFINITY;
        int i;
        for (i = 0; i < w->n + w->n_extra; i++) {
            mover buf;
            g = fmin(g, mover_gap(w->k, view_at(w, i, &buf), t, w->px + c * d, w->py + s * d,
                                  1.0));
        }
        *deepest = fmin(*deepest, g);
        *end = g;
    }
}

/* A mover behind a wall is no threat yet: movers keep to their corridors
 * (the world lets a scripted body pass through static ones, the scenarios
 * do not), and a robot cannot see through walls either. One the robot's
 * own sensor tracks was seen, so it is in sight by construction; any other
 * counts once any of three sight lines (to its centre and to either side of
 * it) is clear. */
static int in_sight(const robot_safety_input *in, const robot_track *t)
{
    double dx, dy, dl, nx, ny;
    int side;
    if ((t->source & ROBOT_TRACK_SCAN) || !in->sight)
        return 1;
    dx = t->x - in->x;
    dy = t->y - in->y;
    dl = hypot(dx, dy);
    if (dl < 1e-6)
        return 1;
    nx = -dy / dl * t->radius;
    ny = dx / dl * t->radius;
    for (side = -1; side <= 1; side++)
        if (in->sight(in->ctx, in->x, in->y, t->x + side * nx, t->y + side * ny))
            return 1;
    return 0;
}

int robot_safety_init(robot_safety *s, const robot_safety_config *cfg, char *err,
                      size_t errlen)
{
    robot_safety_config k;
    size_t i;
    if (cfg)
        k = *cfg;
    else
        memset(&k, 0, sizeof k);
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
    if (k.sigmas == 0)
        k.sigmas = 2.0;
    else if (k.sigmas < 0)
        k.sigmas = 0;
    {
        const struct {
            const char *name;
            double v, min, max; /* v in (min, max], or [0, max] when min < 0 */
        } checks[] = {{"radius", k.radius, 0, 100},       {"max_speed", k.max_speed, 0, 100},
                      {"max_accel", k.max_accel, 0, 1000}, {"margin", k.margin, 0, 100},
                      {"horizon", k.horizon, 0, 100},      {"spread", k.spread, -1, 100},
                      {"sigmas", k.sigmas, -1, 10}};
        for (i = 0; i < sizeof checks / sizeof checks[0]; i++) {
            double v = checks[i].v;
            int ok = isfinite(v) && v <= checks[i].max &&
                     (checks[i].min < 0 ? v >= 0 : v > checks[i].min);
            if (!ok) {
                if (err && errlen)
                    snprintf(err, errlen, "safety config: %s = %g, expected 0 (default) or %s %g]",
                             checks[i].name, v, checks[i].min < 0 ? "a value in [-inf," : "in (0,",
                             checks[i].max);
                return -1;
            }
        }
    }
    memset(s, 0, sizeof *s);
    s->cfg = k;
    return 0;
}

void robot_safety_reset(robot_safety *s)
{
    s->mode = ROBOT_SAFETY_FREE;
    s->v_back = 0;
    s->n_seen = 0;
}

double robot_safety_cap(robot_safety *s, const robot_safety_input *in, robot_hazard *why)
{
    const robot_safety_config *k = &s->cfg;
    view w; /* 3.6 KB with ROBOT_TRACK_MAX 64: on the stack, reentrant */
    robot_hazard h = ROBOT_HAZARD_NONE;
    double cap = k->max_speed;
    const double a = k->max_accel, vmax = k->max_speed;
    double v, d_stop_max, free, cap_s;
    static const double resume_fracs[4] = {0.1, 0.25, 0.5, 1.0};
    int go = 1, i;

    if (!in->free_along) {
        s->mode = ROBOT_SAFETY_HOLD;
        if (why)
            *why = ROBOT_HAZARD_STATIC;
        return 0.0;
    }
    w.k = k;
    w.px = in->x;
    w.py = in->y;
    w.heading = in->heading;
    w.t_now = in->t;
    w.n = 0;
    w.extra = NULL;
    w.n_extra = 0;
    for (i = 0; i < in->n_tracks && i < ROBOT_TRACK_MAX; i++) {
        const robot_track *t = &in->tracks[i];
        if (track_ok(t) && in_sight(in, t))
            w.m[w.n++] = mover_of(k, t, in->t);
    }
    if (in->n_tracks > ROBOT_TRACK_MAX) {
        w.extra = in->tracks + ROBOT_TRACK_MAX;
        w.n_extra = in->n_tracks - ROBOT_TRACK_MAX;
        /* Past the table: no sight lines, but never a non-finite one. */
        while (w.n_extra > 0 && !track_ok(&w.extra[w.n_extra - 1]))
            w.n_extra--;
    }
    s->n_seen = w.n + w.n_extra;

    /* Static: brake so as to stop `margin` short of whatever is ahead. */
    d_stop_max = k->max_speed * k->max_speed / (2 * k->max_accel);
    free = in->free_along(in->ctx, in->heading, d_stop_max + 2 * k->margin);
    cap_s = sqrt(2 * k->max_accel * fmax(0.0, free - k->margin));
    if (cap_s < cap) {
        cap = cap_s;
        h = ROBOT_HAZARD_STATIC;
    }
    /* Moving: the robot may go on if it could still stop safely after one
     * more reaction time (REACT) at its speed: every mover predicted at its
     * velocity stays clear of it over the stop time plus the horizon. If
     * not, it brakes and holds. Only when braking cannot avoid the mover
     * either (it is coming at the robot) does it take whichever of holding,
     * driving on at full speed or backing off keeps the largest gap, with
     * hysteresis (SWITCH_GAIN) between them. Resuming after a stop asks for
     * 1.5x the margin at every speed the robot will pass through on the way
     * back to full speed (a faster robot can be past a crossing that a
     * slower one meets), so a stop is not undone at the next step. */
    v = fmax(in->v, 0.0);
    if (s->mode != ROBOT_SAFETY_FREE) {
        for (i = 0; i < 4; i++) {
            double f = resume_fracs[i];
            profile ctb = {0, REACT, 0, 0.0};
            ctb.v0 = f * vmax;
            ctb.acc = -a;
            if (profile_gap(&w, &ctb, REACT + f * vmax / a + k->horizon, 1.5) < 0) {
                go = 0;
                break;
            }
        }
    } else {
        double v0 = fmax(v, 0.1 * vmax);
        profile ctb = {0, REACT, 0, 0.0};
        ctb.v0 = v0;
        ctb.acc = -a;
        go = profile_gap(&w, &ctb, REACT + v0 / a + k->horizon, 1.0) >= 0;
    }
    if (go) {
        s->mode = ROBOT_SAFETY_FREE;
    } else {
        double horizon = vmax / a + k->horizon, gb;
        profile brake = {0, 0.0, 0, 0.0};
        brake.v0 = v;
        brake.acc = -a;
        gb = profile_gap(&w, &brake, horizon, 1.0);
        if (gb >= 0) {
            s->mode = ROBOT_SAFETY_HOLD;
        } else {
            /* Backing off: as fast as the free space behind allows (less the
             * margin), up to full speed. A mover that keeps coming at 0.75 x
             * the robot's speed runs down a robot that reverses at half speed
             * (test_safety_outruns_a_chasing_mover); the space behind is
             * asked again at every step, so the reverse slows as a wall nears. */
            double behind = in->free_along(in->ctx, in->heading + ROBOT_PI,
                                           d_stop_max + 2 * k->margin);
            double vrev = fmin(vmax, sqrt(2 * a * fmax(0.0, behind - k->margin)));
            profile escape = {0, 0.0, 0, 0}, back = {0, 0.0, 0, 0}, still = {0, 0, 0, 0};
            double g[4], now_deep, g_now;
            int best = ROBOT_SAFETY_HOLD;
            escape.v0 = v;
            escape.acc = a;
            escape.v_end = vmax;
            back.v0 = v;
            back.acc = -a;
            back.v_end = -vrev;
            g[ROBOT_SAFETY_FREE] = -INFINITY;
            g[ROBOT_SAFETY_HOLD] = gb;
            g[ROBOT_SAFETY_ESCAPE] = profile_gap(&w, &escape, horizon, 1.0);
            g[ROBOT_SAFETY_BACKOFF] = vrev > MIN_BACK ? profile_gap(&w, &back, horizon, 1.0)
                                                      : -INFINITY;
            if (g[ROBOT_SAFETY_ESCAPE] > g[best])
                best = ROBOT_SAFETY_ESCAPE;
            if (g[ROBOT_SAFETY_BACKOFF] > g[best])
                best = ROBOT_SAFETY_BACKOFF;
            /* A manoeuvre under way is kept unless another is clearly better:
             * flipping between them halfway is worse than either. */
            if (s->mode == ROBOT_SAFETY_FREE || g[best] > g[s->mode] + SWITCH_GAIN)
                s->mode = best;
            s->v_back = vrev;
            /* Already inside a mover's clearance (stopped a few centimetres
             * into the margin of one standing still, or found closer than
             * that): every manoeuvre's smallest gap is the one it starts
             * with, the ranking ties, and holding won for good (paper-100:
             * 175 s beside obstacle 7 until the run's end). Then the way that
             * never goes deeper and opens the gap most is taken, whatever is
             * under way. */
            profile_opening(&w, &still, PREDICT_STEP, &now_deep, &g_now);
            if (g_now < 0) {
                double deep_e, end_e, deep_k = -INFINITY, end_k = -INFINITY;
                int ok_e, ok_k;
                profile_opening(&w, &escape, horizon, &deep_e, &end_e);
                if (vrev > MIN_BACK)
                    profile_opening(&w, &back, horizon, &deep_k, &end_k);
                ok_e = deep_e >= g_now - 0.02 && end_e > g_now + 0.1;
                ok_k = deep_k >= g_now - 0.02 && end_k > g_now + 0.1;
                if (ok_e && (!ok_k || end_e >= end_k))
                    s->mode = ROBOT_SAFETY_ESCAPE;
                else if (ok_k)
                    s->mode = ROBOT_SAFETY_BACKOFF;
            }
        }
        if (s->mode == ROBOT_SAFETY_ESCAPE) {
            h = ROBOT_HAZARD_ESCAPE;
        } else if (s->mode == ROBOT_SAFETY_BACKOFF) {
            cap = -s->v_back;
            h = ROBOT_HAZARD_BACKOFF;
        } else {
            cap = 0;
            h = ROBOT_HAZARD_MOVING;
        }
    }
    if (why)
        *why = h;
    return cap;
}
