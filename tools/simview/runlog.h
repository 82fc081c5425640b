/*
 * runlog.h - one simulation run as the LCM traffic recorded it (lcm-logger's
 * event log), and the figures gadpp-sim reports about it.
 *
 * The log is the neutral witness of a run: every process publishes on its
 * channels and lcm-logger records what crossed the network, stamped with the
 * logger's own wall clock. sv_run_load decodes every GADPP_* message into the
 * arrays below; sv_run_stats derives the outcome (arrival, collisions, alerts,
 * plans, the path the robot actually followed and its measures).
 *
 * Ownership: an sv_run owns all its arrays (heap); free with sv_run_free.
 * Nothing here prints or keeps globals; every function is reentrant on
 * distinct runs.
 */
#ifndef GADPP_SIMVIEW_RUNLOG_H
#define GADPP_SIMVIEW_RUNLOG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <gadpp/auth.h>
#include <gadpp_host/keyring.h>
#include <gadpp_host/simclock.h>

/// One robot_state_t.
typedef struct sv_pose {
    double t;               ///< simulation seconds (header utime)
    double x, y, heading;   ///< metres, radians
    double v;               ///< m/s
    int status;             ///< GADPP_ROBOT_STATE_T_STATUS_*
    int collisions;
    int64_t plan_id;        ///< -1 for none
} sv_pose;

/// One path_t, with its curve and polyline (owned arrays).
typedef struct sv_path {
    int64_t log_us;         ///< logger wall clock, microseconds
    double t;               ///< simulation seconds (header utime)
    int64_t plan_id;
    double plan_ms;         ///< time inside the planner, as the base station measured it
    double length;          ///< metres, as published
    double start_x, start_y;
    int degree, n_ctrl;     ///< composite Bezier: n_ctrl = pieces * degree + 1
    double *cx, *cy;
    int n_pts;
    double *px, *py;
} sv_path;

/// One alert_t (the events themselves are not kept, only what they say).
typedef struct sv_alert {
    int64_t log_us;
    double t;
    int32_t sender;
    int cluster;
    int n_events;
    int n_changes;          ///< events other than PRESENT (appeared, moved, ...)
} sv_alert;

/// Where the ground truth put one obstacle over the run.
typedef struct sv_track {
    int id;
    int shape;              ///< 0 circle, 1 polygon
    double radius;
    int n_vertices;
    double vx[16], vy[16];  ///< polygon vertices relative to the centre
    int n, cap;
    double *t, *x, *y;      ///< simulation seconds, metres
} sv_track;

/// A sensor node as its heartbeats describe it.
typedef struct sv_node {
    int id, cluster, head_id, role;
    double x, y;
} sv_node;

typedef struct sv_run {
    sv_pose *poses;  int n_poses, cap_poses;
    sv_path *paths;  int n_paths, cap_paths;   ///< one per plan_id, its first copy
    long n_refreshes;       ///< later copies of a plan (the base station's re-sends)
    sv_alert *alerts; int n_alerts, cap_alerts;
    sv_track *tracks; int n_tracks, cap_tracks;
    sv_node *nodes;  int n_nodes, cap_nodes;
    double *truth_t; int n_truth_t, cap_truth_t; ///< simulation seconds of each ground_truth_t
    long n_events;          ///< events in the log, every channel
    long n_reports, n_heartbeats, n_truths;
    long n_undecodable;     ///< GADPP_* events that did not decode
    long n_other;           ///< events on channels that are not GADPP's
    /// The deployment's keys (not owned; a keyring made from the master,
    /// gadpp_host/keyring.h), set by the caller after sv_run_init: every
    /// GADPP_* event on a channel that carries MACs must verify under its
    /// sender's key, else it is counted here and left out. NULL: every
    /// event is believed.
    gadpp_keyring *keys;
    /// The run's shared clock (not owned): during a key rotation each event
    /// is judged at the simulation time of its log timestamp, as the
    /// processes judged it on receipt (keyring.h). A keyring moves past a
    /// rotation once, so each log needs its own. NULL: at time 0.
    const gadpp_simclock *keys_clock;
    long n_unauthentic;
    int n_paths_merged;     ///< paths taken from a second log (sv_run_merge)
    int n_poses_merged;     ///< robot states taken from a second log
    int64_t first_us, last_us;  ///< logger clock of the first and last event
} sv_run;

/// Empties r (all zero). Call once before sv_run_add or sv_run_load.
void sv_run_init(sv_run *r);

/// Adds one event as lcm-logger recorded it. Messages that do not decode
/// are counted in n_undecodable, not an error. Returns 0, or -1 when out of
/// memory or when len is negative (err says which).
int sv_run_add(sv_run *r, const char *channel, const void *data, int len, int64_t log_us,
               char *err, size_t errlen);

/// Reads a whole event log. Returns 0, or -1 with err naming the file
/// (cannot open, not an LCM log, out of memory). r must be initialised.
int sv_run_load(sv_run *r, const char *path, char *err, size_t errlen);

void sv_run_free(sv_run *r);

/// Fills the gaps of dst (the lcm-logger record) from src (a second
/// recorder's): every path of src whose plan id dst lacks, in order of the
/// logger clock, and the robot states of src later than dst's last one. A
/// listener whose queue overflows under load drops datagrams, and a logger
/// stopped while behind loses its unwritten tail; a lost plan would leave a
/// hole in the executed path, and lost last states would hide an arrival.
/// Returns the number of messages added, or -1 when out of memory (err set).
int sv_run_merge(sv_run *dst, const sv_run *src, char *err, size_t errlen);

/// A sample's middle and tail: nearest-rank median and 95th percentile.
typedef struct sv_dist {
    int n;
    double median, p95, max, mean, sum;
} sv_dist;

/// Nearest-rank statistics of v[0..n-1] (v is reordered). n = 0 gives all 0.
sv_dist sv_dist_of(double *v, int n);

/// The outcome of a run as the log shows it.
typedef struct sv_stats {
    int arrived;            ///< last robot state says ARRIVED
    int final_status;       ///< last robot state's status, -1 without states
    int collisions;         ///< largest collision count reported
    double t_first, t_last; ///< simulation seconds of the first and last robot state
    double final_x, final_y;
    long alerts;            ///< alert messages
    long alert_changes;     ///< alert events other than PRESENT
    int plans;              ///< distinct plan ids published
    int plans_followed;     ///< distinct plan ids the robot reported following
    int plans_missing;      ///< of those, plans whose path_t the log lacks (not measured)
    sv_dist plan_ms;        ///< over published plans (path_t.plan_ms)
    double plan_ms_first;   ///< the first published plan's
    /* The executed path: each followed plan's curve from its start to where
     * the next followed plan begins (the last one to its end, or to the
     * robot's final position when it did not arrive). */
    double path_length_m;   ///< arc length, metres
    double path_grid_length;///< the paper's grid length (1 per 4-step, 1.5 per diagonal) in grid_cell_m cells
    double smoothness;      ///< integral of curvature squared, 1/m (0 for a straight line)
    double driven_m;        ///< length of the robot's reported trajectory, metres
} sv_stats;

/// Computes the stats; `grid_cell_m` (> 0) is the cell side for the grid
/// length. Returns 0, or -1 with err when a published curve is malformed or
/// too large to measure.
int sv_run_stats(const sv_run *r, double grid_cell_m, sv_stats *s, char *err, size_t errlen);

/// Parameter u in [0, pieces] of the point of path p's curve nearest (x, y),
/// searched from u_min on (so a path that loops back is not cut early).
/// Returns -1 when p has no valid curve.
double sv_path_nearest(const sv_path *p, double x, double y, double u_min);

/// How fast the robot came to hold a safe path again after a mover made
/// the one in use unsafe, judged from the world's ground truth (not from
/// what the sensors or the base station believed).
///
/// At every ground_truth_t time t the path in use is the plan the robot's
/// latest state (at or before t) names, and its remaining part runs from
/// the point of that plan's curve nearest the robot to its end. A mover
/// blocks it when its true footprint (disc or polygon) comes closer than
/// the robot's radius to any point of that remaining part. An event opens
/// when a mover goes from not blocking to blocking the path in use (it
/// appears on it, moves onto it, reappears on it, or a new plan is adopted
/// that it blocks) and closes at the first truth time when the path in use
/// is clear of that mover again: the reaction time is the difference. An
/// event closes "by a new path" when the robot holds another plan than at
/// the start, else "by the mover" (it left the path, or the robot got past
/// it: the remaining part no longer reaches it). Events
/// still open when the robot arrives or the log ends never got a clear
/// path. Times are simulation seconds, resolved to the truth rate.
typedef struct sv_reaction {
    int events;             ///< events opened
    int resolved;           ///< of those, closed by a clear path in use
    int by_new_path;        ///< closed while the robot held another plan than at the start
    int by_mover;           ///< closed on the same plan (the mover left it, or the robot got past it)
    int unresolved;         ///< never closed before arrival or the end of the log
    sv_dist all;            ///< reaction times of the resolved events, simulation s
    sv_dist replan;         ///< of the ones closed by a new path
} sv_reaction;

/// Computes r's reaction times for a robot of the given radius (metres,
/// >= 0). Only the obstacles whose ids are in movers[0..n_movers-1] are
/// judged (the scenario's moving or hiding ones: a path grazing a static
/// obstacle is no mover event); movers NULL judges every obstacle. Returns
/// 0, or -1 with err (bad radius, out of memory, malformed curve).
int sv_reaction_of(const sv_run *r, double robot_radius, const int *movers, int n_movers,
                   sv_reaction *out, char *err, size_t errlen);

/// The smallest clearance between the robot's disc and a mover over a run,
/// judged from the world's ground truth: at each robot state before arrival,
/// the signed distance from the robot's centre to each mover's footprint
/// (negative inside) less the robot's radius, the mover taken where its
/// newest truth sample at or before the state put it, if that sample is at
/// most a second old (a hidden mover publishes none). A contact shows as
/// <= 0. It measures the outcome, never feeds the robot.
typedef struct sv_clearance {
    int samples;            ///< robot states judged against at least one mover
    double min_m;           ///< smallest clearance, metres (INFINITY: no sample)
    double t;               ///< simulation seconds of the smallest
    int obstacle_id;        ///< the mover it was to
} sv_clearance;

/// Computes the clearance for a robot of the given radius (metres, >= 0)
/// against the obstacles in movers[0..n_movers-1] (NULL: every obstacle).
/// Returns 0, or -1 with err (bad radius, out of memory).
int sv_clearance_of(const sv_run *r, double robot_radius, const int *movers, int n_movers,
                    sv_clearance *out, char *err, size_t errlen);

/// A driven trajectory (the robot's own Box2D positions, sampled at a fixed
/// travelled distance) measured like a planned curve.
typedef struct sv_traj {
    int points;             ///< samples given
    double length_m;        ///< sum of the segments, metres
    double grid_length;     ///< the paper's grid length in grid_cell_m cells
    /** Discrete integral of squared curvature, 1/m: each interior vertex
     *  turning by theta between segments of lengths a and b adds
     *  theta^2 / ((a + b) / 2), which converges to the integral of
     *  kappa^2 ds as the samples get dense (a circle of radius R gives
     *  2 pi / R). A turn on the spot is a corner, and counts as one. */
    double smoothness;
    double max_turn_rad;    ///< largest turn at one vertex
} sv_traj;

/// Measures the polyline xy[0..2n-1] (x0, y0, x1, y1, ...); repeated points
/// are skipped. Returns 0, or -1 with err for n < 0, a non-finite point or
/// a bad cell size.
int sv_traj_measure(const double *xy, int n, double grid_cell_m, sv_traj *out, char *err,
                    size_t errlen);

#endif /* GADPP_SIMVIEW_RUNLOG_H */
