/*
 * replan.h - when the base station runs GADPP again, and when a new plan
 * replaces the one the robot follows.
 *
 * Replan (paper section 3: "GADPP will be run at the BS time to time"):
 *  - at once when an alerted obstacle, as it is now, blocks the path ahead
 *    of the robot (retried at retry_interval_s while it stays blocked);
 *  - when an obstacle threatens the path: its shape swept over the time the
 *    robot needs to pass it touches the path ahead;
 *  - when an obstacle near the path ahead has gone (its detour may no
 *    longer be needed), when the robot is off its path, and at a low
 *    periodic rate; these at most once per min_interval_s.
 * Replace (hysteresis): a new plan replaces the current one only when the
 * current one is blocked, threatened, off, or missing, or when the new one
 * is shorter than what is left of the current one by a margin; so two
 * equally long ways around an obstacle never flip.
 *
 * Plain C, no heap; the geometry is the exact check (libccd). Not
 * reentrant per bs_replan object.
 */
#ifndef BS_REPLAN_H
#define BS_REPLAN_H

#include <stdint.h>

#include "exact_check.h"
#include "world_model.h"

typedef enum bs_path_status {
    BS_PATH_NONE = 0,       ///< no current plan
    BS_PATH_CLEAR = 1,
    BS_PATH_THREATENED = 2, ///< a moving obstacle may reach it before the robot passes
    BS_PATH_BLOCKED = 3,    ///< an obstacle, where it is now, touches it
    BS_PATH_OFF = 4         ///< the robot is not on it (or the goal changed)
} bs_path_status;

typedef enum bs_replan_reason {
    BS_REPLAN_NONE = 0,
    BS_REPLAN_NO_PLAN,
    BS_REPLAN_BLOCKED,
    BS_REPLAN_THREAT,
    BS_REPLAN_OFF_PATH,
    BS_REPLAN_CLEARED,
    BS_REPLAN_PERIODIC,
    BS_REPLAN_REASON_COUNT
} bs_replan_reason;

/// Static name ("blocked", "periodic", ...), never NULL.
const char *bs_replan_reason_name(bs_replan_reason r);

/// Zero fields take the defaults in brackets; robot_radius and robot_speed
/// are required.
typedef struct bs_replan_config {
    double robot_radius;    ///< metres, > 0
    double robot_speed;     ///< nominal top speed, m/s, > 0
    double horizon_s;       ///< how far ahead obstacle motion is trusted [8]
    double max_motion_m;    ///< ... and how far an obstacle's motion is extrapolated [5]
    double min_interval_s;  ///< throttle of the non-urgent reasons [1]
    double retry_interval_s;///< throttle while blocked or without a plan [0.25]
    double periodic_s;      ///< replan at least this often [5]
    double accept_ratio;    ///< a new plan must be this fraction shorter ... [0.02]
    double accept_abs;      ///< ... and this many metres shorter [0.3]
    double detour_dist;     ///< a removed obstacle within this (plus its extent and
                            ///< the robot radius) of the path ahead had forced a detour [1.5]
    double off_path_dist;   ///< robot further than this from its path is off it [2]
    double goal_tol;        ///< a goal moved by more than this invalidates the path [0.25]
} bs_replan_config;

/// The current plan as the decision needs it: the flattened curve.
typedef struct bs_path {
    const double *x;
    const double *y;
    int n;                  ///< >= 1 points
    double goal_x, goal_y;
} bs_path;

typedef struct bs_replan {
    bs_replan_config cfg;
    int64_t last_attempt_us;    ///< last time a reason other than NONE was returned
    int have_attempt;
    int progress;               ///< segment of the current path the robot is on
    double offset;              ///< robot's distance from the path, metres
    int cleared_pending;        ///< a removal near the path waits for the throttle
    bs_path_status status;      ///< of the current path at the last decision
    uint32_t culprit_uid;       ///< obstacle behind a BLOCKED/THREATENED status
    long n_reason[BS_REPLAN_REASON_COUNT];
    long n_throttled;
} bs_replan;

/// Checks and completes the config. Returns 0, or -1 when a value is
/// missing, negative or not finite.
int bs_replan_init(bs_replan *r, const bs_replan_config *cfg);

/// Tells the decision that a new path was adopted: progress restarts at
/// its first segment.
void bs_replan_new_path(bs_replan *r);

/// Updates the robot's progress along the path (closest segment, searched
/// forward from the last one) and returns its distance from the path.
double bs_replan_track(bs_replan *r, const bs_path *p, double rx, double ry);

/// Remaining length of the path from the robot's projection to the goal,
/// plus the robot's distance to that projection (what a new plan from the
/// robot's pose is compared against). Call after bs_replan_track.
double bs_replan_remaining(const bs_replan *r, const bs_path *p, double rx, double ry);

/// Status of the path ahead of the robot against the obstacles (after
/// bs_replan_track). Sets r->status and r->culprit_uid.
bs_path_status bs_replan_status(bs_replan *r, const bs_path *p, const bs_obstacle *obs, int n_obs);

/// The decision, at base-station time now_us: p is the current path (NULL
/// when there is none), (rx, ry) the robot and (gx, gy) its goal, obs the
/// world's obstacles now and removed those gone since the last call. A
/// reason other than BS_REPLAN_NONE means "plan now" and starts the
/// throttle. Reentrant per object only.
bs_replan_reason bs_replan_decide(bs_replan *r, const bs_path *p, double rx, double ry,
                                  double gx, double gy, const bs_obstacle *obs, int n_obs,
                                  const bs_obstacle *removed, int n_removed, int64_t now_us);

/// Hysteresis: 1 when a new plan of length new_len should replace the
/// current one, whose status is cur (as of the last decision) and of which
/// cur_remaining metres are left; 0 to keep the current one.
int bs_replan_accept(const bs_replan *r, bs_path_status cur, double cur_remaining, double new_len);

#endif /* BS_REPLAN_H */
