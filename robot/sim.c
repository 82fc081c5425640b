/*
 * sim.c - the robot process's logic without transport (see sim.h).
 */
#include "sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/simclock.h>

/* Below this cap the robot counts as held by the safety rule, m/s. */
#define SIM_HOLD_SPEED 0.05

const char *robot_sim_status_name(int status)
{
    switch (status) {
    case GADPP_ROBOT_STATE_T_STATUS_WAITING: return "waiting";
    case GADPP_ROBOT_STATE_T_STATUS_DRIVING: return "driving";
    case GADPP_ROBOT_STATE_T_STATUS_HOLDING: return "holding";
    case GADPP_ROBOT_STATE_T_STATUS_ARRIVED: return "arrived";
    case GADPP_ROBOT_STATE_T_STATUS_STOPPED: return "stopped";
    default: return "unknown";
    }
}

static const char *const safety_mode_names[ROBOT_SAFETY_N_MODES] = {
    "default", "off", "oracle", "net", "scan", "both"
};

const char *robot_safety_mode_name(robot_safety_mode mode)
{
    if (mode == ROBOT_SAFETY_MODE_DEFAULT)
        mode = ROBOT_SAFETY_MODE_DEFAULT_IS;
    if ((int)mode < 0 || mode >= ROBOT_SAFETY_N_MODES)
        return "unknown";
    return safety_mode_names[mode];
}

int robot_safety_mode_parse(const char *name, robot_safety_mode *out)
{
    int i;
    for (i = 0; i < ROBOT_SAFETY_N_MODES; i++)
        if (name && !strcmp(name, safety_mode_names[i])) {
            *out = (robot_safety_mode)i;
            return 0;
        }
    return -1;
}

static void traj_add(robot_sim *m, double x, double y, int force)
{
    if (m->traj_n > 0 && !force) {
        double lx = m->traj[2 * (m->traj_n - 1)], ly = m->traj[2 * (m->traj_n - 1) + 1];
        if (hypot(x - lx, y - ly) < m->traj_step)
            return;
    }
    if (m->traj_n == m->traj_cap) {
        /* Doubling: amortised, and at 0.2 m per point a 100 m run grows it
         * about ten times in all. */
        int cap = m->traj_cap ? 2 * m->traj_cap : 256;
        double *t = realloc(m->traj, (size_t)cap * 2 * sizeof *t);
        if (!t)
            return; /* the trajectory is a report, not a control input */
        m->traj = t;
        m->traj_cap = cap;
    }
    m->traj[2 * m->traj_n] = x;
    m->traj[2 * m->traj_n + 1] = y;
    m->traj_n++;
}

static double travel_since(void *ctx, int64_t seq)
{
    const robot_sim *m = ctx;
    int i, n = m->ring_n < ROBOT_SIM_STATE_RING ? m->ring_n : ROBOT_SIM_STATE_RING;
    for (i = 0; i < n; i++) {
        int k = (m->ring_n - 1 - i) % ROBOT_SIM_STATE_RING;
        if (m->ring_seq[k] == seq)
            return robot_world_distance(m->world) - m->ring_dist[k];
    }
    return -1.0;
}

void robot_sim_note_state(robot_sim *m, int64_t seq)
{
    int k = m->ring_n % ROBOT_SIM_STATE_RING;
    m->ring_seq[k] = seq;
    m->ring_dist[k] = robot_world_distance(m->world);
    m->ring_n++;
}

/* The lidar from the scenario's `lidar` line (a scenario built by hand,
 * all zero, gets the world's defaults), the tracker with the map the robot
 * knows: the scenario's static map rasterised, never the physics. */
static int sensing_init(robot_sim *m, const gadpp_scenario *s, const robot_sim_options *o,
                        char *err, size_t errlen)
{
    robot_lidar_config lc;
    const gadpp_scn_lidar *sl = &s->lidar;
    double cell;
    memset(&lc, 0, sizeof lc);
    if (sl->beams > 0) {
        lc.beams = sl->beams;
        lc.fov = sl->fov_deg * ROBOT_PI / 180.0;
        lc.range_max = sl->range;
        lc.rate = sl->rate;
        lc.noise = sl->noise > 0 ? sl->noise : -1.0;     /* the world's "none" */
        lc.dropout = sl->dropout > 0 ? sl->dropout : -1.0;
    }
    lc.seed = o->lidar_seed;
    if (robot_world_set_lidar(m->world, &lc, err, errlen) < 0)
        return -1;
    m->scan_period = 1.0 / robot_world_lidar(m->world).rate;
    /* On the period's grid of simulation time, whatever the start: a
     * replay starting at 0 sweeps at the times the run did. */
    m->next_scan_t = (floor(robot_world_time(m->world) / m->scan_period + 1e-9) + 1) * m->scan_period;
    m->scan = malloc(sizeof *m->scan);
    m->tracker = malloc(sizeof *m->tracker);
    if (!m->scan || !m->tracker) {
        snprintf(err, errlen, "out of memory for the lidar's sweep and the tracker");
        return -1;
    }
    if (robot_tracker_init(m->tracker, &o->tracker, err, errlen) < 0)
        return -1;
    /* A decimetre, or the map's own cell when coarser (a MovingAI grid),
     * and never more than 4 M cells (a 200 m square at 0.1 m). */
    cell = s->map.resolution > 0.1 ? s->map.resolution : 0.1;
    if (s->map.width * s->map.height / (cell * cell) > 4e6)
        cell = sqrt(s->map.width * s->map.height / 4e6);
    if (gadpp_map_to_field(&s->map, cell, &m->tracker_map, err, errlen) < 0 ||
        robot_tracker_set_map(m->tracker, &m->tracker_map, err, errlen) < 0)
        return -1;
    return 0;
}

static void sensing_free(robot_sim *m)
{
    free(m->tracker_map.cells);
    memset(&m->tracker_map, 0, sizeof m->tracker_map);
    free(m->tracker);
    free(m->scan);
    m->tracker = NULL;
    m->scan = NULL;
}

static int set_scan_tracks(robot_sim *m, const robot_track *t, int n);

/* A sweep when one is due, straight into the tracker, and the tracker's
 * tracks to the safety rule. */
static void sense(robot_sim *m)
{
    int64_t w0, w1, w2;
    double t = robot_world_time(m->world);
    if (t < m->next_scan_t - 1e-9)
        return;
    /* On the period's grid, not drifting with the step: at 60 Hz and 10 Hz,
     * every sixth step. */
    m->next_scan_t += m->scan_period;
    if (m->next_scan_t <= t)
        m->next_scan_t = t + m->scan_period;
    w0 = gadpp_mono_us();
    robot_world_scan(m->world, m->scan);
    w1 = gadpp_mono_us();
    robot_tracker_update(m->tracker, m->scan);
    if (!m->scan_tracks_given) {
        robot_track tk[ROBOT_TRACK_MAX];
        set_scan_tracks(m, tk, robot_tracker_tracks(m->tracker, tk, ROBOT_TRACK_MAX));
    }
    w2 = gadpp_mono_us();
    m->lidar_wall_s += (double)(w1 - w0) / 1e6;
    m->tracker_wall_s += (double)(w2 - w1) / 1e6;
    m->scan_fresh = 1;
    m->n_sweeps++;
}

const robot_scan *robot_sim_take_scan(robot_sim *m)
{
    if (!m->scan_fresh)
        return NULL;
    m->scan_fresh = 0;
    return m->scan;
}

int robot_sim_tracks(const robot_sim *m, robot_track *out, int cap)
{
    return m->tracker ? robot_tracker_tracks(m->tracker, out, cap) : 0;
}

int robot_sim_init(robot_sim *m, const gadpp_scenario *s, const robot_sim_options *o,
                   char *err, size_t errlen)
{
    robot_sim z = {0};
    robot_sim_options opt;
    robot_pose p;
    char sub[240];

    memset(&opt, 0, sizeof opt);
    if (o)
        opt = *o;
    *m = z;
    m->scn = s;
    if (opt.ctrl.max_speed == 0)
        opt.ctrl.max_speed = s->robot_speed;
    if (opt.ctrl.max_accel == 0)
        opt.ctrl.max_accel = s->robot_accel;
    if (opt.ctrl.max_turn == 0)
        opt.ctrl.max_turn = s->robot_turn;
    if (opt.world.radius == 0)
        opt.world.radius = s->robot_radius;
    if (opt.world.max_speed == 0)
        opt.world.max_speed = opt.ctrl.max_speed;
    if (opt.world.max_accel == 0)
        opt.world.max_accel = opt.ctrl.max_accel;
    if (opt.accept.field_x1 == 0 && opt.accept.field_y1 == 0 && opt.accept.field_x0 == 0 &&
        opt.accept.field_y0 == 0) {
        opt.accept.field_x0 = s->map.origin_x;
        opt.accept.field_y0 = s->map.origin_y;
        opt.accept.field_x1 = s->map.origin_x + s->map.width;
        opt.accept.field_y1 = s->map.origin_y + s->map.height;
    }
    m->traj_step = opt.traj_step > 0 ? opt.traj_step : 0.2;
    if (!(opt.path_timeout >= 0) || opt.path_timeout > 1e6) {
        snprintf(err, errlen, "path_timeout = %g s, expected 0 (none) or a positive number of seconds",
                 opt.path_timeout);
        return -1;
    }
    m->path_timeout = opt.path_timeout;
    m->safety_mode = opt.world.safety_off ? ROBOT_SAFETY_MODE_OFF : opt.safety;
    if (m->safety_mode == ROBOT_SAFETY_MODE_DEFAULT)
        m->safety_mode = ROBOT_SAFETY_MODE_DEFAULT_IS;
    if ((int)m->safety_mode < 0 || m->safety_mode >= ROBOT_SAFETY_N_MODES) {
        snprintf(err, errlen, "safety mode %d unknown (off, oracle, net, scan, both)",
                 (int)opt.safety);
        return -1;
    }
    {
        robot_tracks_accept_config tk;
        memset(&tk, 0, sizeof tk);
        tk.field_x0 = opt.accept.field_x0;
        tk.field_y0 = opt.accept.field_y0;
        tk.field_x1 = opt.accept.field_x1;
        tk.field_y1 = opt.accept.field_y1;
        tk.keys = opt.accept.keys; /* K_path signs tracks as it signs paths */
        if (robot_tracks_accept_init(&m->tacc, &tk, err, errlen) < 0)
            return -1;
    }
    if (robot_ctrl_init(&m->ctrl, &opt.ctrl, err, errlen) < 0)
        return -1;
    if (robot_accept_init(&m->acc, &opt.accept, err, errlen) < 0) {
        robot_ctrl_free(&m->ctrl);
        return -1;
    }
    m->acc.travel = travel_since;
    m->acc.travel_ctx = m;
    m->world = robot_world_create(&opt.world, err, errlen);
    if (!m->world)
        goto fail;
    robot_world_set_time(m->world, opt.t0);
    if (robot_world_load_scenario(m->world, s, sub, sizeof sub) < 0) {
        snprintf(err, errlen, "%s", sub);
        goto fail;
    }
    {
        robot_safety_config sc;
        robot_world_safety_config(m->world, &sc);
        sc.sigmas = opt.safety_sigmas;
        if (robot_safety_init(&m->safety, &sc, err, errlen) < 0)
            goto fail;
    }
    /* The oracle's tracks: one per scripted obstacle, whatever their number. */
    m->truth_cap = s->n_obstacles > 0 ? s->n_obstacles : 1;
    m->truth = malloc((size_t)m->truth_cap * sizeof *m->truth);
    if (!m->truth) {
        snprintf(err, errlen, "robot: out of memory");
        goto fail;
    }
    if (sensing_init(m, s, &opt, err, errlen) < 0)
        goto fail;
    m->t0 = m->t_end = opt.t0;
    m->status = GADPP_ROBOT_STATE_T_STATUS_WAITING;
    p = robot_world_pose(m->world);
    traj_add(m, p.x, p.y, 1);
    return 0;
fail:
    free(m->truth);
    m->truth = NULL;
    sensing_free(m);
    robot_world_destroy(m->world);
    m->world = NULL;
    robot_accept_free(&m->acc);
    robot_ctrl_free(&m->ctrl);
    return -1;
}

void robot_sim_free(robot_sim *m)
{
    if (!m)
        return;
    sensing_free(m);
    robot_world_destroy(m->world);
    m->world = NULL;
    robot_accept_free(&m->acc);
    robot_ctrl_free(&m->ctrl);
    free(m->traj);
    m->traj = NULL;
    m->traj_n = m->traj_cap = 0;
    free(m->truth);
    m->truth = NULL;
}

robot_tracks_verdict robot_sim_offer_tracks_bytes(robot_sim *m, const void *buf, size_t len)
{
    return robot_tracks_accept_bytes(&m->tacc, buf, len);
}

static int track_sane(const robot_track *t)
{
    return isfinite(t->x) && isfinite(t->y) && isfinite(t->vx) && isfinite(t->vy) &&
           isfinite(t->radius) && t->radius >= 0 && isfinite(t->pos_sigma) &&
           t->pos_sigma >= 0 && isfinite(t->vel_sigma) && t->vel_sigma >= 0 && isfinite(t->t);
}

static int set_scan_tracks(robot_sim *m, const robot_track *t, int n)
{
    int i;
    m->n_scan_tracks = 0;
    m->n_scan_updates++;
    for (i = 0; i < n; i++) {
        if (m->n_scan_tracks >= ROBOT_TRACK_MAX || !track_sane(&t[i])) {
            m->n_scan_refused++;
            continue;
        }
        m->scan_tracks[m->n_scan_tracks] = t[i];
        m->scan_tracks[m->n_scan_tracks].source |= ROBOT_TRACK_SCAN;
        m->n_scan_tracks++;
    }
    return m->n_scan_tracks;
}

int robot_sim_set_scan_tracks(robot_sim *m, const robot_track *t, int n)
{
    m->scan_tracks_given = 1;
    return set_scan_tracks(m, t, n);
}

void robot_sim_set_clock(robot_sim *m, robot_clock_fn clock, void *ctx)
{
    robot_accept_set_clock(&m->acc, clock, ctx);
    robot_tracks_accept_set_clock(&m->tacc, clock, ctx);
}

/* Appends the network's tracks still young enough to the rule's input. */
static int add_net_tracks(const robot_sim *m, robot_track *out, int n, int cap, double now)
{
    int i;
    for (i = 0; i < m->tacc.n_tracks && n < cap; i++)
        if (now - m->tacc.tracks[i].t <= ROBOT_NET_TRACK_MAX_AGE_S)
            out[n++] = m->tacc.tracks[i];
    return n;
}

/* Free distance along `dir` from the robot's disc: the static map's, and,
 * when the robot uses its own sensing, no farther than the nearest return
 * of its last sweep inside the disc's swath ahead. A tracker needs a few
 * sweeps to confirm a mover and sees only the near face of a polygon, so
 * its tracks can be late or small; the raw returns are neither, and a robot
 * that never drives into what its lidar sees ahead does not depend on them
 * for the braking distance. The returns are placed in the world at the
 * sweep's pose and measured from where the robot is now. */
static double sensed_free_along(void *ctx, double dir, double range)
{
    const robot_sim *m = ctx;
    const robot_scan *sc = m->scan;
    double best = m->map_free_along(m->map_ctx, dir, range);
    double r = m->safety.cfg.radius, ux = cos(dir), uy = sin(dir);
    robot_pose p = robot_world_pose(m->world);
    int i;
    for (i = 0; i < sc->n_ranges; i++) {
        double d = sc->ranges[i], a, px, py, along, lat, free;
        if (!(d > 0))
            continue;
        a = sc->heading + sc->angle_min + i * sc->angle_step;
        px = sc->x + d * cos(a) - p.x;
        py = sc->y + d * sin(a) - p.y;
        along = px * ux + py * uy;
        lat = fabs(px * uy - py * ux);
        if (along <= 0 || lat >= r)
            continue;
        free = along - sqrt(r * r - lat * lat);
        if (free < best)
            best = free < 0 ? 0 : free;
    }
    return best;
}

/* Sight lines stay the static map's (the callbacks share one context). */
static int sensed_sight(void *ctx, double x0, double y0, double x1, double y1)
{
    const robot_sim *m = ctx;
    return m->map_sight ? m->map_sight(m->map_ctx, x0, y0, x1, y1) : 1;
}

/* The safety rule on the tracks the mode gives it, from the robot's own
 * pose and the world's static geometry. Only the oracle reads the bodies. */
static double safety_cap(robot_sim *m)
{
    robot_safety_input in;
    robot_track both[2 * ROBOT_TRACK_MAX];
    int n = 0;
    if (m->safety_mode == ROBOT_SAFETY_MODE_OFF) {
        robot_safety_reset(&m->safety);
        m->hazard = ROBOT_HAZARD_NONE;
        return m->safety.cfg.max_speed;
    }
    robot_world_safety_input(m->world, &in);
    if ((m->safety_mode == ROBOT_SAFETY_MODE_SCAN || m->safety_mode == ROBOT_SAFETY_MODE_BOTH) &&
        m->n_sweeps > 0) {
        m->map_free_along = in.free_along;
        m->map_sight = in.sight;
        m->map_ctx = in.ctx;
        in.free_along = sensed_free_along;
        in.sight = sensed_sight;
        in.ctx = m;
    }
    switch (m->safety_mode) {
    case ROBOT_SAFETY_MODE_NET:
        n = add_net_tracks(m, both, 0, ROBOT_TRACK_MAX, in.t);
        in.tracks = both;
        break;
    case ROBOT_SAFETY_MODE_SCAN:
        n = m->n_scan_tracks;
        in.tracks = m->scan_tracks;
        break;
    case ROBOT_SAFETY_MODE_BOTH:
        memcpy(both, m->scan_tracks, (size_t)m->n_scan_tracks * sizeof *both);
        n = add_net_tracks(m, both, m->n_scan_tracks, 2 * ROBOT_TRACK_MAX, in.t);
        in.tracks = both;
        break;
    default: /* the reference mode */
        n = robot_world_truth_tracks(m->world, m->truth, m->truth_cap);
        in.tracks = m->truth;
        break;
    }
    in.n_tracks = n;
    if (n > m->tracks_max)
        m->tracks_max = n;
    return robot_safety_cap(&m->safety, &in, &m->hazard);
}

robot_path_verdict robot_sim_offer_bytes(robot_sim *m, const void *buf, size_t len)
{
    robot_pose p = robot_world_pose(m->world);
    robot_path_verdict v = robot_accept_bytes(&m->acc, buf, len, p.x, p.y);
    if (v == ROBOT_PATH_OK &&
        robot_ctrl_set_path_window(&m->ctrl, m->acc.x, m->acc.y, m->acc.n, m->acc.plan_id, p,
                                   m->acc.window) < 0) {
        /* Accepted by the rules but collapses to a point in the controller. */
        m->acc.counts[ROBOT_PATH_OK]--;
        m->acc.counts[ROBOT_PATH_SHAPE]++;
        snprintf(m->acc.reason, sizeof m->acc.reason, "path collapses to a single point");
        v = ROBOT_PATH_SHAPE;
    }
    if (v == ROBOT_PATH_OK) {
        m->n_plans_used++;
        if (!m->done)
            m->status = GADPP_ROBOT_STATE_T_STATUS_DRIVING;
    }
    /* A duplicate got past the MAC, the sender and the seq rules: it is the
     * base station re-sending the plan in use, i.e. alive and still behind
     * it. Only the robot's own plan keeps it fresh this way. */
    if (v == ROBOT_PATH_OK || (v == ROBOT_PATH_DUPLICATE && m->ctrl.plan_id == m->acc.msg_plan)) {
        double t = robot_world_time(m->world);
        /* The longest silence between accepted paths: what a key rotation
         * (or any refusal of genuine paths) would stretch. */
        if (m->n_fresh++ > 0 && t - m->last_fresh_t > m->fresh_gap_max_s) {
            m->fresh_gap_max_s = t - m->last_fresh_t;
            m->fresh_gap_max_at = t;
        }
        m->last_fresh_t = t;
        if (v == ROBOT_PATH_DUPLICATE) {
            /* Counted as a refresh, not as a rejected message. */
            m->acc.counts[ROBOT_PATH_DUPLICATE]--;
            m->n_refreshed++;
            return v; /* not an event: it comes several times a second */
        }
    }
    if (m->n_events < ROBOT_SIM_MAX_EVENTS) {
        robot_path_event *e = &m->events[m->n_events++];
        e->t = robot_world_time(m->world);
        e->plan_id = m->acc.msg_plan;
        e->seq = m->acc.msg_seq;
        e->verdict = v;
        snprintf(e->reason, sizeof e->reason, "%s", v == ROBOT_PATH_OK ? "" : m->acc.reason);
    }
    return v;
}

void robot_sim_step(robot_sim *m)
{
    robot_pose p;
    robot_cmd c;
    double cap, dt = robot_world_dt(m->world), v_out, w_out;
    int tracking;

    if (m->done)
        return;
    cap = safety_cap(m);
    /* A stale path: hold, but let the safety rule still back off or dash
     * out of a mover's way (ESCAPE drives on along the path at full speed:
     * the last plan is still the best guess of where free space is). */
    {
        int stale = m->path_timeout > 0 && m->ctrl.plan_id >= 0 &&
                    robot_world_time(m->world) - m->last_fresh_t > m->path_timeout;
        if (stale && !m->stale)
            m->n_stale++;
        m->stale = stale;
        if (stale && cap > 0 && m->hazard != ROBOT_HAZARD_ESCAPE)
            cap = 0;
        if (stale && m->hazard == ROBOT_HAZARD_ESCAPE)
            m->stale_escape_s += robot_world_dt(m->world);
    }
    p = robot_world_pose(m->world);
    /* While backing off (or coming back from it) the controller holds at 0. */
    c = robot_ctrl_update(&m->ctrl, p, cap < 0 || m->v_rev < 0 ? 0.0 : cap, dt);
    m->last_cmd = c;
    v_out = c.v;
    w_out = c.omega;
    if ((cap < 0 || m->v_rev < 0) && c.v <= 0.0) {
        /* Reverse out of a mover's way within the acceleration limit, then
         * ramp back to rest before the controller drives on. */
        double target = cap < 0 ? cap : 0.0, dv = m->ctrl.cfg.max_accel * dt;
        double step = target - m->v_rev;
        m->v_rev += step < -dv ? -dv : step > dv ? dv : step;
        if (m->v_rev > 0)
            m->v_rev = 0;
        v_out = m->v_rev;
        w_out = 0.0;
    }
    tracking = c.state == ROBOT_CTRL_TRACKING;
    if (tracking) {
        double jump;
        m->err_sum += c.cross_track;
        m->err_n++;
        if (c.cross_track > m->err_max)
            m->err_max = c.cross_track;
        if (m->prev_tracking) {
            jump = fabs(robot_wrap_angle(c.heading_cmd - m->prev_heading_cmd));
            if (jump > m->heading_jump_max)
                m->heading_jump_max = jump;
        }
        m->prev_heading_cmd = c.heading_cmd;
    }
    m->prev_tracking = tracking;
    m->n_escape += m->hazard == ROBOT_HAZARD_ESCAPE;
    m->n_backoff += m->hazard == ROBOT_HAZARD_BACKOFF;
    robot_world_step(m->world, v_out, w_out);
    sense(m);
    m->steps++;
    m->t_end = robot_world_time(m->world);
    p = robot_world_pose(m->world);
    traj_add(m, p.x, p.y, 0);

    if (c.state == ROBOT_CTRL_ARRIVED) {
        double g = hypot(p.x - m->scn->goal.x, p.y - m->scn->goal.y);
        if (g <= 2.0 * m->ctrl.cfg.goal_tol) {
            m->status = GADPP_ROBOT_STATE_T_STATUS_ARRIVED;
            m->done = 1;
            snprintf(m->reason, sizeof m->reason, "arrived %.3f m from the goal", g);
            traj_add(m, p.x, p.y, 1);
        } else {
            /* The end of this path is not the goal: wait for the next plan. */
            m->status = GADPP_ROBOT_STATE_T_STATUS_HOLDING;
            m->hold_s += dt;
            m->hold_end_s += dt;
        }
    } else if (c.state == ROBOT_CTRL_NO_PATH) {
        m->status = GADPP_ROBOT_STATE_T_STATUS_WAITING;
    } else if (m->stale && m->hazard != ROBOT_HAZARD_ESCAPE) {
        m->status = GADPP_ROBOT_STATE_T_STATUS_HOLDING;
        m->hold_s += dt;
        m->hold_stale_s += dt;
    } else if (m->hazard == ROBOT_HAZARD_MOVING || m->hazard == ROBOT_HAZARD_BACKOFF ||
               (m->hazard == ROBOT_HAZARD_STATIC && cap < SIM_HOLD_SPEED)) {
        m->status = GADPP_ROBOT_STATE_T_STATUS_HOLDING;
        m->hold_s += dt;
        if (m->hazard == ROBOT_HAZARD_STATIC)
            m->hold_static_s += dt;
        else
            m->hold_moving_s += dt;
    } else {
        m->status = GADPP_ROBOT_STATE_T_STATUS_DRIVING;
    }
    if (!m->done && m->scn->duration > 0 && m->t_end - m->t0 >= m->scn->duration)
        robot_sim_finish(m, "timeout: the scenario's duration ran out");
}

void robot_sim_finish(robot_sim *m, const char *reason)
{
    robot_pose p;
    if (m->done)
        return;
    m->done = 1;
    if (m->status != GADPP_ROBOT_STATE_T_STATUS_ARRIVED)
        m->status = GADPP_ROBOT_STATE_T_STATUS_STOPPED;
    snprintf(m->reason, sizeof m->reason, "%s", reason);
    p = robot_world_pose(m->world);
    traj_add(m, p.x, p.y, 1);
}

int robot_sim_success(const robot_sim *m)
{
    return m->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED &&
           robot_world_collisions(m->world) == 0;
}

void robot_sim_fill_state(const robot_sim *m, gadpp_robot_state_t *out)
{
    robot_pose p = robot_world_pose(m->world);
    double v, w;
    robot_world_velocity(m->world, &v, &w);
    out->x = p.x;
    out->y = p.y;
    out->heading = p.heading;
    out->v = v;
    out->omega = w;
    out->goal_x = m->scn->goal.x;
    out->goal_y = m->scn->goal.y;
    out->radius = m->scn->robot_radius;
    out->plan_id = m->ctrl.plan_id;
    out->status = (int8_t)m->status;
    out->collisions = robot_world_collisions(m->world);
}

int robot_sim_fill_truth(const robot_sim *m, gadpp_obstacle_t *obs, double *vx, double *vy,
                         int cap)
{
    int i, j, k = 0, n = robot_world_n_obstacles(m->world);
    for (i = 0; i < n && k < cap; i++) {
        robot_world_obstacle o;
        gadpp_obstacle_t *g = &obs[k];
        if (robot_world_get_obstacle(m->world, i, &o) < 0 || !o.present)
            continue;
        g->id = o.id;
        g->shape = (int8_t)(o.shape ? GADPP_OBSTACLE_T_SHAPE_POLYGON : GADPP_OBSTACLE_T_SHAPE_CIRCLE);
        g->x = o.x;
        g->y = o.y;
        g->vx = o.vx;
        g->vy = o.vy;
        g->radius = o.radius;
        g->n_vertices = (int16_t)(o.shape ? o.n_vertices : 0);
        g->vertex_x = vx + (size_t)k * GADPP_SCN_MAX_VERTICES;
        g->vertex_y = vy + (size_t)k * GADPP_SCN_MAX_VERTICES;
        for (j = 0; j < g->n_vertices; j++) {
            g->vertex_x[j] = o.vertices[j].x;
            g->vertex_y[j] = o.vertices[j].y;
        }
        k++;
    }
    return k;
}

/* JSON strings here are scenario names and our own messages; escape what
 * JSON requires anyway, so a quote in a reason cannot break the file. */
static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

/* The lidar and the tracker: how much they saw, what they dropped, what
 * they cost (docs/summary.md). */
static void write_sensing(const robot_sim *m, FILE *f)
{
    const robot_tracker *t = m->tracker;
    robot_lidar_config lc = robot_world_lidar(m->world);
    int i, first;
    long n = t->n_scans + robot_tracker_dropped(t);
    fprintf(f, "  \"lidar\": {\"beams\": %d, \"fov_rad\": %.4f, \"range_m\": %.3f, \"rate_hz\": %.3f, "
            "\"noise_m\": %.4f, \"dropout\": %.4f, \"seed\": %u},\n", lc.beams, lc.fov,
            lc.range_max, lc.rate, lc.noise, lc.dropout, lc.seed);
    fprintf(f, "  \"scans\": %ld,\n  \"scans_dropped\": %ld,\n  \"scans_dropped_by\": {", n,
            robot_tracker_dropped(t));
    for (i = 1, first = 1; i < ROBOT_SCAN_N_FAULTS; i++) {
        if (!t->n_dropped[i])
            continue;
        fprintf(f, "%s\"%s\": %ld", first ? "" : ", ", robot_scan_fault_name((robot_scan_fault)i),
                t->n_dropped[i]);
        first = 0;
    }
    fprintf(f, "},\n  \"scan_returns\": %ld,\n  \"scan_returns_static\": %ld,\n"
            "  \"scan_clusters\": %ld,\n  \"scan_clusters_too_wide\": %ld,\n"
            "  \"scan_tracks_confirmed\": %ld,\n  \"scan_tracks_table_full\": %ld,\n",
            t->n_returns, t->n_static, t->n_clusters_total, t->n_too_wide, t->n_confirmed,
            t->n_full + t->n_clusters_over);
    fprintf(f, "  \"lidar_ms_per_scan\": %.4f,\n  \"tracker_ms_per_scan\": %.4f,\n",
            n ? 1e3 * m->lidar_wall_s / (double)n : 0.0,
            t->n_scans ? 1e3 * m->tracker_wall_s / (double)t->n_scans : 0.0);
}

void robot_sim_write_summary(const robot_sim *m, FILE *f, double wall_s)
{
    robot_pose p = robot_world_pose(m->world);
    double gd = hypot(p.x - m->scn->goal.x, p.y - m->scn->goal.y);
    int i, first;

    fprintf(f, "{\n  \"scenario\": ");
    json_str(f, m->scn->name);
    fprintf(f, ",\n  \"arrived\": %s,\n", m->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED
                                              ? "true" : "false");
    fprintf(f, "  \"success\": %s,\n", robot_sim_success(m) ? "true" : "false");
    fprintf(f, "  \"authenticated\": %s,\n", m->acc.cfg.keys ? "true" : "false");
    /* Which tracks kept the robot safe: "oracle" is the world's truth, a
     * reference no real robot has (robot/sim.h). */
    fprintf(f, "  \"safety\": \"%s\",\n", robot_safety_mode_name(m->safety_mode));
    fprintf(f, "  \"status\": \"%s\",\n  \"reason\": ", robot_sim_status_name(m->status));
    json_str(f, m->reason);
    fprintf(f, ",\n  \"time_s\": %.3f,\n  \"t_start_s\": %.3f,\n  \"t_end_s\": %.3f,\n",
            m->t_end - m->t0, m->t0, m->t_end);
    {
        /* time_s counts from the start; the drive itself from the first path */
        double first = -1.0;
        for (i = 0; i < m->n_events; i++)
            if (m->events[i].verdict == ROBOT_PATH_OK) {
                first = m->events[i].t - m->t0;
                break;
            }
        fprintf(f, "  \"first_path_s\": %.3f,\n  \"drive_time_s\": %.3f,\n", first,
                first >= 0 ? m->t_end - m->t0 - first : 0.0);
    }
    fprintf(f, "  \"distance_m\": %.3f,\n  \"collisions\": %d,\n",
            robot_world_distance(m->world), robot_world_collisions(m->world));
    fprintf(f, "  \"collision_events\": [");
    for (i = 0; i < robot_world_collisions(m->world); i++) {
        robot_world_collision e;
        if (robot_world_collision_at(m->world, i, &e) < 0)
            break;
        fprintf(f, "%s{\"t\": %.3f, \"obstacle\": %d, \"x\": %.3f, \"y\": %.3f}", i ? ", " : "",
                e.t, e.obstacle_id, e.x, e.y);
    }
    fprintf(f, "],\n");
    fprintf(f, "  \"paths_received\": %ld,\n  \"paths_used\": %ld,\n  \"paths_rejected\": %ld,\n",
            robot_accept_total(&m->acc) + m->n_refreshed, m->n_plans_used,
            robot_accept_rejected(&m->acc));
    fprintf(f, "  \"rejected_by\": {");
    for (i = 1, first = 1; i < ROBOT_PATH_N_VERDICTS; i++) {
        if (!m->acc.counts[i])
            continue;
        fprintf(f, "%s\"%s\": %ld", first ? "" : ", ", robot_path_verdict_name((robot_path_verdict)i),
                m->acc.counts[i]);
        first = 0;
    }
    fprintf(f, "},\n  \"plan_id\": %lld,\n  \"plans_used\": [", (long long)m->ctrl.plan_id);
    for (i = 0, first = 1; i < m->n_events; i++) {
        if (m->events[i].verdict != ROBOT_PATH_OK)
            continue;
        fprintf(f, "%s%lld", first ? "" : ", ", (long long)m->events[i].plan_id);
        first = 0;
    }
    fprintf(f, "],\n  \"path_events\": [");
    for (i = 0; i < m->n_events; i++) {
        const robot_path_event *e = &m->events[i];
        fprintf(f, "%s\n    {\"t\": %.3f, \"plan_id\": %lld, \"seq\": %lld, \"verdict\": \"%s\", "
                "\"reason\": ", i ? "," : "", e->t, (long long)e->plan_id, (long long)e->seq,
                robot_path_verdict_name(e->verdict));
        json_str(f, e->reason);
        fputc('}', f);
    }
    fprintf(f, "%s],\n", m->n_events ? "\n  " : "");
    fprintf(f, "  \"tracking_error_mean_m\": %.4f,\n  \"tracking_error_max_m\": %.4f,\n",
            m->err_n ? m->err_sum / (double)m->err_n : 0.0, m->err_max);
    fprintf(f, "  \"heading_cmd_max_step_rad\": %.4f,\n  \"holding_s\": %.3f,\n",
            m->heading_jump_max, m->hold_s);
    fprintf(f, "  \"holding_moving_s\": %.3f,\n  \"holding_static_s\": %.3f,\n"
            "  \"holding_path_end_s\": %.3f,\n", m->hold_moving_s, m->hold_static_s, m->hold_end_s);
    fprintf(f, "  \"path_timeout_s\": %.3f,\n  \"holding_stale_s\": %.3f,\n"
            "  \"stale_escape_s\": %.3f,\n  \"stale_episodes\": %ld,\n  \"paths_refreshed\": %ld,\n",
            m->path_timeout, m->hold_stale_s, m->stale_escape_s, m->n_stale, m->n_refreshed);
    fprintf(f, "  \"tracks_received\": %ld,\n  \"tracks_accepted\": %ld,\n"
            "  \"tracks_rejected\": %ld,\n  \"tracks_rejected_by\": {",
            robot_tracks_accept_total(&m->tacc), m->tacc.counts[ROBOT_TRACKS_OK],
            robot_tracks_accept_rejected(&m->tacc));
    for (i = 1, first = 1; i < ROBOT_TRACKS_N_VERDICTS; i++) {
        if (!m->tacc.counts[i])
            continue;
        fprintf(f, "%s\"%s\": %ld", first ? "" : ", ",
                robot_tracks_verdict_name((robot_tracks_verdict)i), m->tacc.counts[i]);
        first = 0;
    }
    fprintf(f, "},\n  \"scan_updates\": %ld,\n  \"scan_tracks_refused\": %ld,\n"
            "  \"safety_tracks_max\": %d,\n", m->n_scan_updates, m->n_scan_refused,
            m->tracks_max);
    {
        /* a silence still open at the end counts too (a base station gone) */
        double t = robot_world_time(m->world), gap = m->fresh_gap_max_s, at = m->fresh_gap_max_at;
        if (m->n_fresh > 0 && t - m->last_fresh_t > gap) {
            gap = t - m->last_fresh_t;
            at = t;
        }
        fprintf(f, "  \"fresh_gap_max_s\": %.3f,\n  \"fresh_gap_max_at_s\": %.3f,\n", gap, at);
    }
    fprintf(f, "  \"escape_s\": %.3f,\n  \"backoff_s\": %.3f,\n",
            (double)m->n_escape * robot_world_dt(m->world),
            (double)m->n_backoff * robot_world_dt(m->world));
    write_sensing(m, f);
    fprintf(f, "  \"final_pose\": [%.3f, %.3f, %.4f],\n  \"goal\": [%.3f, %.3f],\n"
            "  \"goal_distance_m\": %.3f,\n", p.x, p.y, p.heading, m->scn->goal.x,
            m->scn->goal.y, gd);
    fprintf(f, "  \"steps\": %ld,\n  \"wall_s\": %.3f,\n  \"steps_per_wall_s\": %.1f,\n",
            m->steps, wall_s, wall_s > 0 ? (double)m->steps / wall_s : 0.0);
    fprintf(f, "  \"trajectory_step_m\": %.3f,\n  \"trajectory\": [", m->traj_step);
    for (i = 0; i < m->traj_n; i++)
        fprintf(f, "%s[%.3f, %.3f]", i ? (i % 6 ? ", " : ",\n    ") : "\n    ",
                m->traj[2 * i], m->traj[2 * i + 1]);
    fprintf(f, "%s]\n}\n", m->traj_n ? "\n  " : "");
}
