/*
 * summary.h - a run's verdict and its summary.json: what the log shows
 * (runlog.h) joined with what the base station and the robot said about
 * themselves in their own JSON summaries.
 *
 * Units: times in milliseconds as named (sim = simulation time, wall = the
 * machine's clock; they differ by the run's speed-up), lengths in metres.
 * No globals; reentrant.
 */
#ifndef GADPP_SIMVIEW_SUMMARY_H
#define GADPP_SIMVIEW_SUMMARY_H

#include <stddef.h>
#include <stdio.h>

#include "runlog.h"

/// What the processes reported at exit. have_* is 0 when a summary was not
/// given or could not be read (the process died, or never started).
typedef struct sv_external {
    int have_bs, have_robot;
    /* base station */
    long planner_runs, plan_failed, published, alerts_applied;
    sv_dist latency_sim_ms;     ///< head's alert stamp -> path stamp, simulation ms
    sv_dist bs_plan_ms;         ///< every planner run, wall ms
    /* robot */
    int arrived, collisions;
    double time_s, distance_m;
    char status[32];
    char reason[160];
    /** The robot's safety mode (robot.json "safety": off, oracle, net,
     *  scan, both); "" when it did not say (an older summary). */
    char safety[16];
    /** The robot's first accepted path, simulation seconds after its
     *  first state (robot.json first_path_s); have_first_path 0 when the
     *  robot accepted none or did not say. */
    int have_first_path;
    double first_path_s;
    /** The robot's Box2D trajectory (robot.json "trajectory", x0, y0, x1,
     *  ...; owned, free with sv_external_free), traj_n points. */
    double *traj;
    int traj_n;
    /** Authentication as the processes report it: 1 on, 0 off, -1 not said
     *  (an older summary); and what they dropped for it. */
    int bs_authenticated, robot_authenticated;
    long bs_dropped_auth, bs_dropped_cluster, robot_rejected_auth;
} sv_external;

/// Reads the two summaries (either path may be NULL). A path that is given
/// but unreadable or malformed leaves its have_* at 0 and puts the reason
/// in warn (the run's verdict then says the process gave no summary).
void sv_external_load(sv_external *x, const char *bs_json, const char *robot_json, char *warn,
                      size_t warnlen);

/// Frees what sv_external_load allocated (the trajectory); x stays valid
/// and empty of it.
void sv_external_free(sv_external *x);

/// What a run must show to pass. Zero fields take the defaults noted.
typedef struct sv_limits {
    /* Alert -> path latency, wall ms. The base station's samples include
     * stretches when no collision-free path existed at all (the goal
     * corner covered by a passing obstacle, the robot inside a sweeping
     * one's margin): they measure the world, not the reaction, and they
     * are the tail. The median bounds the reaction; the p95 bound only
     * catches a base station that hangs. */
    double max_latency_ms;      ///< median bound (0: 500)
    double max_latency_p95_ms;  ///< p95 bound (0: 10000)
    /** Reaction to a mover on the path in use (sv_reaction), simulation
     *  seconds: bound on the 95th percentile over resolved events and on
     *  the events that never got a clear path (0: not checked; the
     *  unresolved bound is checked only with the p95 bound). */
    double max_reaction_p95_s;
    int max_reaction_unresolved;
    int min_replans;        ///< new paths after the first (0: none required; < 0: none)
    int min_alerts;         ///< alert messages (0: 1; < 0: none required)
} sv_limits;

#define SV_MAX_FAILURES 16
#define SV_FAILURE_LEN 200

/// The bounds lim asks for, its zero fields replaced by their defaults.
sv_limits sv_limits_effective(const sv_limits *lim);

/// Checks the outcome: arrival, zero collisions, alerts received, replans
/// made, latency within the bound, the processes' own reports present and
/// agreeing with the log. Writes one sentence per failure into why and
/// returns how many (0: the run passed).
int sv_check(const sv_stats *s, const sv_external *x, const sv_limits *lim, double speedup,
             char why[SV_MAX_FAILURES][SV_FAILURE_LEN]);

/// What the summary reports beyond the log's sv_stats: the reaction to
/// movers, the clearance kept from them and the driven trajectory's measures. have_* 0: not measured
/// (no truth in the log, no trajectory in the robot's summary), and the
/// summary then writes null, never 0.
typedef struct sv_extra {
    int have_reaction;
    sv_reaction reaction;
    int have_traj;
    sv_traj traj;
    int have_clearance;
    sv_clearance clearance;     ///< to the movers, from the truth in the log
} sv_extra;

/// Checks the reaction bounds of lim against e; appends to why from n on
/// and returns the new count.
int sv_check_reaction(const sv_extra *e, const sv_limits *lim, int n,
                      char why[SV_MAX_FAILURES][SV_FAILURE_LEN]);

/// Identity of the run, copied into the summary as given.
typedef struct sv_meta {
    const char *scenario;       ///< scenario name
    const char *scenario_file;
    long seed;
    double speedup;
    int hosts;                  ///< network namespaces the processes ran in
    const char *log_path, *svg_path;
    double grid_cell_m;
    const sv_limits *limits;    ///< the checks applied (NULL: not written)
    const sv_extra *extra;      ///< reaction and trajectory (NULL: written as null)
} sv_meta;

/// Writes summary.json (one key per line at the top level, so shell
/// scripts can read a value with grep). Returns 0 or -1 on a write error.
int sv_summary_write(FILE *f, const sv_meta *m, const sv_run *r, const sv_stats *s,
                     const sv_external *x, char why[][SV_FAILURE_LEN], int n_why);

#endif /* GADPP_SIMVIEW_SUMMARY_H */
