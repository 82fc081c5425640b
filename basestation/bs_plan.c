/*
 * bs_plan.c - GADPP at the base station (see bs_plan.h).
 */
#include "bs_plan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp_host/simclock.h>

/* The microcontroller's memory: one workspace and two fields' cells, all
 * static; nothing is allocated per plan. */
static union {
    unsigned char bytes[BS_WORKSPACE_BYTES];
    long double align;          /* C99's way to get the strictest alignment */
} bs_ws;
#define bs_workspace bs_ws.bytes
static uint8_t bs_static_cells[BS_FIELD_MAX_CELLS];
static uint8_t bs_work_cells[BS_FIELD_MAX_CELLS];
/* Flattening scratch (float, as the core works). */
static gadpp_vec2 bs_flat[BS_PLAN_MAX_POINTS];

static int fail(char *err, size_t errlen, const char *msg)
{
    snprintf(err, errlen, "base-station planner: %s", msg);
    return -1;
}

int bs_planner_init(bs_planner *p, const bs_plan_config *cfg, const gadpp_map *map,
                    bs_exact_map *exact, char *err, size_t errlen)
{
    gadpp_field f;
    size_t n;
    int rc;
    memset(p, 0, sizeof *p);
    if (!cfg || !(cfg->robot_radius > 0) || !isfinite(cfg->robot_radius) ||
        !(cfg->robot_speed > 0) || !isfinite(cfg->robot_speed) || !(cfg->horizon_s >= 0) ||
        !(cfg->max_motion_m >= 0) ||
        !(cfg->resolution >= 0) || cfg->max_evaluations < 0 || cfg->max_attempts < 0 ||
        !(cfg->time_budget_ms >= 0) || !(cfg->flatten_frac >= 0) || cfg->flatten_frac > 0.5 ||
        !(cfg->clear_margin >= 0) || !(cfg->max_curvature <= 1e6))
        return fail(err, errlen, "robot radius and speed must be > 0 and finite, horizon, "
                    "resolution, budgets >= 0, flatten fraction in [0, 0.5]");
    p->cfg = *cfg;
    if (p->cfg.horizon_s == 0)
        p->cfg.horizon_s = 8;
    if (p->cfg.max_motion_m == 0)
        p->cfg.max_motion_m = 5;
    if (p->cfg.max_evaluations == 0)
        p->cfg.max_evaluations = 3000;
    if (p->cfg.max_attempts == 0)
        p->cfg.max_attempts = 3;
    if (p->cfg.time_budget_ms == 0)
        p->cfg.time_budget_ms = 2000;
    if (p->cfg.flatten_frac == 0)
        p->cfg.flatten_frac = 0.01;
    if (p->cfg.clear_margin == 0)
        p->cfg.clear_margin = 0.15;
    if (p->cfg.max_curvature == 0)
        p->cfg.max_curvature = 4;
    p->exact = exact;

    if (gadpp_map_to_field(map, p->cfg.resolution, &f, err, errlen) != 0)
        return -1;
    n = (size_t)f.width * (size_t)f.height;
    if (n > BS_FIELD_MAX_CELLS) {
        free(f.cells);
        snprintf(err, errlen, "map %s: %d x %d cells exceed the base station's %u", map->name,
                 f.width, f.height, (unsigned)BS_FIELD_MAX_CELLS);
        return -1;
    }
    /* gadpp_field_init zeroes the cells it binds: bind first, copy after. */
    rc = gadpp_field_init(&p->static_field, bs_static_cells, n, f.width, f.height, f.resolution, f.origin);
    if (rc == 0)
        rc = gadpp_field_init(&p->field, bs_work_cells, n, f.width, f.height, f.resolution, f.origin);
    if (rc != 0) {
        free(f.cells);
        return fail(err, errlen, gadpp_strerror(rc));
    }
    memcpy(bs_static_cells, f.cells, n);
    free(f.cells);

    gadpp_planner_default_config(&p->pcfg, GADPP_MODE_DEFAULT);
    if (p->cfg.population > 0)
        p->pcfg.population = p->cfg.population;
    if (p->cfg.generations > 0)
        p->pcfg.generations = p->cfg.generations;
    p->pcfg.max_evaluations = p->cfg.max_evaluations;
    /* Sized for the widest inflation an attempt may use: the radius plus
     * (max_attempts - 1) extra cells. */
    p->pcfg.robot_radius = (gadpp_real)(p->cfg.robot_radius + p->cfg.clear_margin +
                                        p->cfg.max_attempts * f.resolution);
    if (gadpp_planner_check_config(&p->pcfg) != 0)
        return fail(err, errlen, "the core rejected the planner config (population, generations)");
    p->ws_need = gadpp_planner_workspace_size(&p->pcfg, f.width, f.height);
    if (p->ws_need == 0 || p->ws_need > sizeof bs_workspace) {
        snprintf(err, errlen, "planner workspace: %zu bytes needed, %zu available", p->ws_need,
                 sizeof bs_workspace);
        return -1;
    }
    return 0;
}

/* Marks a convex polygon grown by m: the polygon, a quad along each edge
 * and a disc at each vertex (the Minkowski sum with a disc of radius m). */
static int fill_grown_polygon(gadpp_field *f, const bs_shape *s, double m, double dx, double dy)
{
    gadpp_vec2 v[BS_MAX_VERTICES];
    int rc;
    for (int i = 0; i < s->n; i++) {
        v[i].x = (gadpp_real)(s->x + dx + s->px[i]);
        v[i].y = (gadpp_real)(s->y + dy + s->py[i]);
    }
    rc = gadpp_field_fill_polygon(f, v, s->n, GADPP_CELL_DYNAMIC);
    if (rc < 0 || m <= 0)
        return rc < 0 ? rc : 0;
    for (int i = 0; i < s->n; i++) {
        gadpp_vec2 a = v[i], b = v[(i + 1) % s->n], q[4];
        double ex = b.x - a.x, ey = b.y - a.y, len = hypot(ex, ey);
        if (len > 0) {
            gadpp_real nx = (gadpp_real)(-ey / len * m), ny = (gadpp_real)(ex / len * m);
            q[0].x = a.x - nx; q[0].y = a.y - ny;
            q[1].x = b.x - nx; q[1].y = b.y - ny;
            q[2].x = b.x + nx; q[2].y = b.y + ny;
            q[3].x = a.x + nx; q[3].y = a.y + ny;
            if ((rc = gadpp_field_fill_polygon(f, q, 4, GADPP_CELL_DYNAMIC)) < 0)
                return rc;
        }
        if ((rc = gadpp_field_fill_circle(f, a, (gadpp_real)m, GADPP_CELL_DYNAMIC)) < 0)
            return rc;
    }
    return 0;
}

/* How much wider than its shape a mover is drawn per metre of its sweep:
 * the velocity estimate's direction is uncertain (sensor noise, a turn
 * about to come), so the swept band opens by a quarter of its length
 * (about 14 degrees either side). */
#ifndef BS_SWEEP_SPREAD
#define BS_SWEEP_SPREAD 0.25
#endif

/* Distance from (px, py) to the segment from (ax, ay) along (ux, uy), a
 * unit vector, for len metres. */
static double seg_dist(double px, double py, double ax, double ay, double ux, double uy, double len)
{
    double t = (px - ax) * ux + (py - ay) * uy;
    t = t < 0 ? 0 : t > len ? len : t;
    return hypot(px - ax - t * ux, py - ay - t * uy);
}

/* Convex hull (Andrew's monotone chain) of n points, counter-clockwise,
 * into hx/hy; returns its size. n <= 2 * BS_MAX_VERTICES. */
static int hull(double *x, double *y, int n, double *hx, double *hy)
{
    int k = 0;
    for (int i = 1; i < n; i++) { /* insertion sort by x, then y: n is small */
        double tx = x[i], ty = y[i];
        int j = i - 1;
        for (; j >= 0 && (x[j] > tx || (x[j] == tx && y[j] > ty)); j--) {
            x[j + 1] = x[j];
            y[j + 1] = y[j];
        }
        x[j + 1] = tx;
        y[j + 1] = ty;
    }
    for (int pass = 0; pass < 2; pass++) {
        int lo = k;
        for (int c = 0; c < n; c++) {
            int i = pass == 0 ? c : n - 1 - c;
            while (k >= lo + 2 &&
                   (hx[k - 1] - hx[k - 2]) * (y[i] - hy[k - 2]) -
                   (hy[k - 1] - hy[k - 2]) * (x[i] - hx[k - 2]) <= 0)
                k--;
            hx[k] = x[i];
            hy[k] = y[i];
            k++;
        }
        k--; /* the last point of each chain starts the other */
    }
    return k;
}

/* An obstacle the planner's grid must keep the robot from: its shape
 * (scaled about its centre), swept along its velocity for sweep metres and
 * grown by g all round. */
static int fill_swept(gadpp_field *f, const bs_obstacle *o, double scale, double ux, double uy,
                      double sweep, double g)
{
    double dx = ux * sweep, dy = uy * sweep;
    int rc;
    if (o->shape.kind == BS_SHAPE_DISC) {
        double r = o->shape.radius * scale + g;
        gadpp_vec2 a = { (gadpp_real)o->shape.x, (gadpp_real)o->shape.y };
        gadpp_vec2 b = { (gadpp_real)(o->shape.x + dx), (gadpp_real)(o->shape.y + dy) };
        if ((rc = gadpp_field_fill_circle(f, a, (gadpp_real)r, GADPP_CELL_DYNAMIC)) < 0)
            return rc;
        if (sweep > 0) {
            gadpp_vec2 q[4];
            gadpp_real nx = (gadpp_real)(-uy * r), ny = (gadpp_real)(ux * r);
            if ((rc = gadpp_field_fill_circle(f, b, (gadpp_real)r, GADPP_CELL_DYNAMIC)) < 0)
                return rc;
            q[0].x = a.x - nx; q[0].y = a.y - ny;
            q[1].x = b.x - nx; q[1].y = b.y - ny;
            q[2].x = b.x + nx; q[2].y = b.y + ny;
            q[3].x = a.x + nx; q[3].y = a.y + ny;
            rc = gadpp_field_fill_polygon(f, q, 4, GADPP_CELL_DYNAMIC);
        }
        return rc < 0 ? rc : 0;
    } else {
        bs_shape sh = o->shape;
        double x[2 * BS_MAX_VERTICES], y[2 * BS_MAX_VERTICES];
        int n = 0;
        for (int i = 0; i < sh.n; i++) {
            x[n] = sh.px[i] * scale;
            y[n++] = sh.py[i] * scale;
            if (sweep > 0) {
                x[n] = sh.px[i] * scale + dx;
                y[n++] = sh.py[i] * scale + dy;
            }
        }
        sh.n = hull(x, y, n, sh.px, sh.py);
        return fill_grown_polygon(f, &sh, g, 0, 0);
    }
}

/* Clears the alerted obstacles' cells whose centres lie within `radius` of
 * (x, y); the map's own cells stay. */
static void carve_dynamic(gadpp_field *f, double x, double y, double radius)
{
    double res = f->resolution;
    int x0 = (int)floor((x - radius - f->origin.x) / res), x1 = (int)floor((x + radius - f->origin.x) / res);
    int y0 = (int)floor((y - radius - f->origin.y) / res), y1 = (int)floor((y + radius - f->origin.y) / res);
    for (int iy = y0 < 0 ? 0 : y0; iy <= y1 && iy < f->height; iy++)
        for (int ix = x0 < 0 ? 0 : x0; ix <= x1 && ix < f->width; ix++) {
            gadpp_vec2 c = gadpp_field_cell_center(f, ix, iy);
            if (hypot(c.x - x, c.y - y) <= radius)
                f->cells[(size_t)iy * (size_t)f->width + (size_t)ix] &= (uint8_t)~GADPP_CELL_DYNAMIC;
        }
}

int bs_planner_draw(bs_planner *p, gadpp_pose pose, gadpp_vec2 goal, const bs_obstacle *obs,
                    int n_obs, double motion_factor, double extra_m)
{
    size_t n = (size_t)p->field.width * (size_t)p->field.height;
    double R = p->cfg.robot_radius, v_robot = p->cfg.robot_speed, res = p->field.resolution;
    int carve = 0;
    memcpy(p->field.cells, p->static_field.cells, n);
    for (int k = 0; k < n_obs; k++) {
        const bs_obstacle *o = &obs[k];
        double v = hypot(o->vx, o->vy), ext = o->shape.radius + o->pad;
        double dist = hypot(o->shape.x - pose.p.x, o->shape.y - pose.p.y);
        /* Time for the robot to reach it and pass it, at top speed. */
        double t = (fmax(dist - ext - R, 0) + 2 * (ext + R)) / v_robot;
        double ux = v > 1e-9 ? o->vx / v : 1, uy = v > 1e-9 ? o->vy / v : 0;
        double sweep, g0, start_room;
        int rc;
        if (t > p->cfg.horizon_s)
            t = p->cfg.horizon_s;
        sweep = v * t;
        if (sweep > p->cfg.max_motion_m)
            sweep = p->cfg.max_motion_m;
        sweep *= motion_factor;
        g0 = o->pad + extra_m;
        /* Never draw an obstacle over the robot or the goal because of how
         * far it may move: the robot would be "inside" and no plan could
         * start or end. The sweep is shortened (bisection: the band only
         * grows with it) until both are clear of it. */
        {
            double lo = 0, hi = 1, need = o->shape.radius + R + extra_m + 2 * res;
#define BS_SWEEP_CLEAR(f)                                                                        \
    (seg_dist(pose.p.x, pose.p.y, o->shape.x, o->shape.y, ux, uy, (f) * sweep) >                 \
         need + g0 + BS_SWEEP_SPREAD * (f) * sweep &&                                            \
     seg_dist(goal.x, goal.y, o->shape.x, o->shape.y, ux, uy, (f) * sweep) >                     \
         need + g0 + BS_SWEEP_SPREAD * (f) * sweep)
            if (!BS_SWEEP_CLEAR(1.0)) {
                for (int it = 0; it < 12; it++) {
                    double mid = 0.5 * (lo + hi);
                    if (BS_SWEEP_CLEAR(mid))
                        lo = mid;
                    else
                        hi = mid;
                }
                sweep *= lo;
            }
#undef BS_SWEEP_CLEAR
        }
        /* An obstacle the robot is already close to (it held while the
         * obstacle came near, or it was reported next to the robot) would
         * put the start inside the planner's inflation even unswept. It is
         * drawn whole all the same, and the start freed below. (Drawn
         * shrunk about its centre instead, the GA's way out went round the
         * shrunk copy, and the exact check, which holds every path to the
         * true shape, refused it at every attempt: in fault_kill_basestation
         * the robot met obstacle 4 reappearing beside it and got no path for
         * up to 5.7 s.) */
        start_room = dist - R - extra_m - 2 * res;
        if (sweep <= 0 && o->shape.radius + g0 > start_room) {
            carve = 1;
            p->n_carved++;
        }
        rc = fill_swept(&p->field, o, 1.0, ux, uy, sweep, g0 + BS_SWEEP_SPREAD * sweep);
        if (rc < 0)
            return rc;
    }
    /* Then only a small disc about the start is freed of them: just wide
     * enough that the planner's inflation (R + extra and a twentieth of a
     * cell) leaves the start cell free, so that every way out leads away
     * from the obstacle and none goes round a shrunk copy of it. */
    if (carve)
        carve_dynamic(&p->field, pose.p.x, pose.p.y, R + extra_m + 2 * res);
    return 0;
}

typedef struct stop_ctx {
    int64_t deadline_us;
} stop_ctx;

static int stop_at_deadline(void *ctx)
{
    return gadpp_mono_us() >= ((stop_ctx *)ctx)->deadline_us;
}

static double polyline_length(const double *x, const double *y, int n)
{
    double s = 0;
    for (int i = 0; i + 1 < n; i++)
        s += hypot(x[i + 1] - x[i], y[i + 1] - y[i]);
    return s;
}

void bs_planner_use_m4(bs_planner *p, bs_m4link *l)
{
    p->m4 = l;
    if (p->pcfg.max_control_points == 0 || p->pcfg.max_control_points > BS_M4_MAX_CONTROL_POINTS)
        p->pcfg.max_control_points = BS_M4_MAX_CONTROL_POINTS;
}

/* One planner call: on the M4F when there is a link, else (and when the
 * link fails: counted by the link, logged here) on the host, with the same
 * inputs. The M4F gets no wall-clock stop: its evaluation budget bounds it. */
static int plan_call(bs_planner *p, const gadpp_planner_config *c, int replan, gadpp_pose pose,
                     gadpp_vec2 goal, gadpp_plan_result *res)
{
    const gadpp_plan_result *prev = p->have_prev ? &p->prev : NULL;
    if (p->m4) {
        char err[256];
        int rc;
        bs_m4_err e = bs_m4link_plan(p->m4, replan, c, &p->field, pose, goal, prev, res, &rc, err,
                                     sizeof err);
        if (e == BS_M4_OK)
            return rc;
        fprintf(stderr, "gadpp-basestation: %s; planned on the host instead\n", err);
    }
    if (replan)
        return gadpp_replan(c, &p->field, pose, goal, prev, bs_workspace, p->ws_need, res);
    return gadpp_plan(c, &p->field, pose.p, goal, bs_workspace, p->ws_need, res);
}

int bs_planner_run(bs_planner *p, gadpp_pose pose, double speed, gadpp_vec2 goal,
                   const bs_obstacle *obs, int n_obs, bs_plan_out *out)
{
    int heading_free = fabs(speed) < BS_TURN_IN_PLACE_SPEED;
    bs_exact_timing tm;
    double R = p->cfg.robot_radius, extra, factor;
    int rc = GADPP_ERR_NOPATH;
    if (n_obs > BS_WORLD_MAX_TRACKS)
        n_obs = BS_WORLD_MAX_TRACKS;
    memset(&out->hit, 0, sizeof out->hit);
    memset(&tm, 0, sizeof tm);
    tm.speed = p->cfg.robot_speed;
    tm.horizon_s = p->cfg.horizon_s;
    tm.max_sweep_m = p->cfg.max_motion_m;
    out->attempts = 0;
    out->plan_ms = 0;
    p->n_heading_free += heading_free;
    out->n_points = 0;
    out->evaluations = 0;
    /* How the retries adapt to what went wrong: a plan the exact check
     * refused gets more inflation (a cell of margin, half again the
     * motion); no path at all gets less motion margin (the exact check
     * still holds it to the obstacles' sweeps); a blocked start loses the
     * clearance margin (the robot stands closer than that to something). */
    extra = p->cfg.clear_margin;
    factor = 1.0;
    for (int attempt = 0; attempt < p->cfg.max_attempts; attempt++) {
        gadpp_planner_config c = p->pcfg;
        const bs_obstacle *use = obs;
        int n_use = n_obs;
        stop_ctx sc;
        gadpp_curve curve;
        int64_t t0;
        int n, far, ok;
        double s;
        if (attempt > 0) {
            if (rc == BS_PLAN_ERR_EXACT) {
                extra += p->field.resolution;
                factor += 0.5;
            } else if (rc == GADPP_ERR_BLOCKED) {
                extra = 0;
            } else {
                factor *= 0.5;
            }
        }
        /* The last attempt does without the patrol regions (a guess about
         * the future, not a sighting): better a path that only avoids the
         * obstacles as they move than none. */
        if (attempt > 0 && attempt == p->cfg.max_attempts - 1) {
            n_use = 0;
            for (int k = 0; k < n_obs; k++)
                if (!(obs[k].uid & BS_WORLD_REGION_UID))
                    p->filtered[n_use++] = obs[k];
            use = p->filtered;
        }
        if ((rc = bs_planner_draw(p, pose, goal, use, n_use, factor, extra)) < 0)
            break;
        c.robot_radius = (gadpp_real)(R + extra);
        /* A retry gets a larger budget too: the field it searches is the
         * more cluttered one. */
        c.max_evaluations = p->pcfg.max_evaluations * (1 + attempt);
        c.seed = p->cfg.seed + p->n_plans * 16u + (uint32_t)attempt;
        /* Smooth if it can be, a way out if it cannot: the last attempt
         * takes any curvature. */
        c.max_curvature = (gadpp_real)(p->cfg.max_curvature > 0 &&
                                       !(attempt > 0 && attempt == p->cfg.max_attempts - 1)
                                           ? p->cfg.max_curvature : 0);
        sc.deadline_us = gadpp_mono_us() + (int64_t)(p->cfg.time_budget_ms * 1000);
        c.should_stop = stop_at_deadline;
        c.stop_ctx = &sc;
        out->attempts++;
        t0 = gadpp_mono_us();
        /* The last attempt lets go of the heading: when the robot faces an
         * obstacle it is close to, a path that must leave along the heading
         * does not exist, and turning on the spot is the way out. */
        if (heading_free ||
            (attempt > 0 && attempt == p->cfg.max_attempts - 1 && rc == GADPP_ERR_NOPATH))
            rc = plan_call(p, &c, 0, pose, goal, &out->res);
        else
            rc = plan_call(p, &c, 1, pose, goal, &out->res);
        out->plan_ms += (double)(gadpp_mono_us() - t0) / 1000.0;
        out->planner_rc = rc;
        out->evaluations += out->res.evaluations;
        if (rc != 0)
            continue;
        curve = gadpp_plan_curve(&out->res);
        out->tol = R * p->cfg.flatten_frac;
        n = gadpp_curve_flatten_to(&curve, (gadpp_real)out->tol, bs_flat, BS_PLAN_MAX_POINTS);
        if (n < 1) {
            rc = n < 0 ? n : GADPP_ERR_NOPATH;
            continue;
        }
        for (int i = 0; i < n; i++) {
            out->x[i] = bs_flat[i].x;
            out->y[i] = bs_flat[i].y;
        }
        out->n_points = n;
        out->length = polyline_length(out->x, out->y, n);
        /* The real curve lies within tol of its flattening: capsules of
         * R + tol everywhere, and R + tol + clear_margin once the path is a
         * metre away from where the robot stands (it may stand closer than
         * the margin to something, and must be able to leave). */
        for (far = 0, s = 0; far + 1 < n && s < 1.0; far++)
            s += hypot(out->x[far + 1] - out->x[far], out->y[far + 1] - out->y[far]);
        tm.offset_m = 0;
        ok = bs_exact_check_timed(p->exact, use, n_use, out->x, out->y, n, 0, R + out->tol, &tm,
                                  &out->hit) == 0;
        if (ok) {
            tm.offset_m = s;
            ok = bs_exact_check_timed(p->exact, use, n_use, out->x, out->y, n, far,
                                      R + out->tol + p->cfg.clear_margin, &tm, &out->hit) == 0;
        }
        if (ok) {
            p->n_plans++;
            return 0;
        }
        p->n_exact_fail++;
        rc = BS_PLAN_ERR_EXACT;
    }
    p->n_plans++;
    return rc;
}

void bs_planner_adopt(bs_planner *p, const bs_plan_out *out)
{
    p->prev = out->res;
    p->have_prev = 1;
}
