/*
 * sim.h - the robot process without its transport: a world, the controller,
 * the path rules, and what the run measured. main.c feeds it LCM messages
 * and the clock; the tests feed it encoded messages and step it directly.
 *
 * Status (robot_state_t.STATUS_*): WAITING until a path is accepted,
 * DRIVING, HOLDING while the safety rule stops the robot, it stands at
 * the end of a path that is not the goal, or its path went stale, ARRIVED
 * within goal_tol of the scenario's goal, STOPPED when the run was ended
 * (timeout, signal).
 *
 * Stale path: the base station re-sends the plan in use every fraction of
 * a second (same plan_id, newer seq, signed), so silence means it is gone
 * or cut off, and the world it planned in is getting old. With a
 * path_timeout, a robot that has heard neither a new plan nor its plan
 * re-sent for that long holds where it is (the safety rule may still back
 * off or dash out of a mover's way) until a fresh message comes.
 *
 * Not thread-safe; one per process. Owns the world and its buffers, keeps a
 * pointer to the scenario.
 */
#ifndef ROBOT_SIM_H
#define ROBOT_SIM_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <gadpp_host/scenario.h>

#include "gadpp_obstacle_t.h"
#include "gadpp_robot_state_t.h"

#include "controller.h"
#include "path_accept.h"
#include "safety.h"
#include "scan.h"
#include "track.h"
#include "tracker.h"
#include "tracks_accept.h"
#include "world.h"

#define ROBOT_SIM_MAX_EVENTS 256
/// gadpp-robot's default path_timeout, sim seconds: five of the base
/// station's refresh periods (BS_PATH_REFRESH_S, 0.5 s), so that losing
/// four refreshes in a row (0.2^4 = 0.16 % at 20 % loss) is not a hold.
#define ROBOT_PATH_TIMEOUT_S 2.5
/// Published states remembered for based_on_robot_seq (12.8 s at 20 Hz).
#define ROBOT_SIM_STATE_RING 256

/// Which tracks the safety rule (safety.h) is given.
typedef enum robot_safety_mode {
    ROBOT_SAFETY_MODE_DEFAULT = 0,  ///< ROBOT_SAFETY_MODE_DEFAULT_IS
    ROBOT_SAFETY_MODE_OFF,          ///< no rule: the cap is always max_speed
    ROBOT_SAFETY_MODE_ORACLE,       ///< the world's true bodies (exact TRUTH tracks): a reference
    ROBOT_SAFETY_MODE_NET,          ///< the base station's tracks_t only (NET)
    ROBOT_SAFETY_MODE_SCAN,         ///< the robot's own tracker only (SCAN)
    ROBOT_SAFETY_MODE_BOTH,         ///< NET and SCAN together
    ROBOT_SAFETY_N_MODES
} robot_safety_mode;

/// What ROBOT_SAFETY_MODE_DEFAULT means. The oracle until the robot's own
/// tracker is in (issue 11); then one line here makes it BOTH.
#define ROBOT_SAFETY_MODE_DEFAULT_IS ROBOT_SAFETY_MODE_ORACLE

/// Static lower-case name of a mode ("off", "oracle", "net", "scan",
/// "both"; the default is named as what it means); never NULL.
const char *robot_safety_mode_name(robot_safety_mode mode);

/// Parses a mode name (those above; "default" too). Returns 0, or -1 for an
/// unknown name (*out unchanged).
int robot_safety_mode_parse(const char *name, robot_safety_mode *out);

/// One path message and what became of it.
typedef struct robot_path_event {
    double t;                   ///< sim seconds
    int64_t plan_id;            ///< -1 when the message did not decode
    int64_t seq;
    robot_path_verdict verdict;
    char reason[200];
} robot_path_event;

/// Options on top of the scenario; zero fields take defaults.
typedef struct robot_sim_options {
    robot_ctrl_config ctrl;     ///< speed/accel/turn default to the scenario's robot
    robot_world_config world;   ///< radius/speed/accel default to the scenario's robot
    robot_accept_config accept; ///< field defaults to the map's extent
    double traj_step;           ///< trajectory decimation, metres [0.2]
    double t0;                  ///< sim time the run starts at, seconds
    /// Sim seconds without a fresh path message (a new plan accepted, or
    /// the plan in use re-sent with a newer seq) before the robot holds
    /// [0: no limit, for a sender that sends each path once].
    double path_timeout;
    /// Which tracks the safety rule sees [ROBOT_SAFETY_MODE_DEFAULT];
    /// world.safety_off = 1 is the same as ROBOT_SAFETY_MODE_OFF.
    robot_safety_mode safety;
    /// How many of a track's sigmas the rule's clearance covers
    /// (robot_safety_config.sigmas) [2; negative: none].
    double safety_sigmas;
    /// The lidar's noise seed (gadpp-robot --seed: the run's seed).
    unsigned lidar_seed;
    robot_tracker_config tracker; ///< zero: the tracker's defaults
} robot_sim_options;

typedef struct robot_sim {
    const gadpp_scenario *scn;
    robot_world *world;
    robot_ctrl ctrl;
    robot_accept acc;
    double t0, t_end;
    int status;                 ///< GADPP_ROBOT_STATE_T_STATUS_*
    int done;
    char reason[200];           ///< why the run ended
    robot_cmd last_cmd;
    robot_hazard hazard;
    robot_safety_mode safety_mode;  ///< never DEFAULT after init
    robot_safety safety;        ///< the rule and its state between steps
    robot_tracks_accept tacc;   ///< the network's tracks (GADPP_TRACKS)
    robot_track scan_tracks[ROBOT_TRACK_MAX]; ///< the robot's own tracks, from its tracker
    int n_scan_tracks;
    int scan_tracks_given;      ///< 1 once robot_sim_set_scan_tracks was called: the
                                ///< caller's tracks, not the tracker's, from then on
    long n_scan_updates;        ///< calls of robot_sim_set_scan_tracks
    long n_scan_refused;        ///< scan tracks refused there (not finite, ...)
    robot_track *truth;         ///< oracle mode's buffer, one per scripted obstacle
    int truth_cap;
    int tracks_max;             ///< most tracks the rule was given at one step
    double v_rev;               ///< reversing speed while backing off, m/s (<= 0)
    long n_escape, n_backoff;   ///< steps spent driving out of a mover's way, backing off
    /* measurements */
    long steps;
    double err_sum, err_max;
    long err_n;
    double hold_s;
    double hold_moving_s, hold_static_s, hold_end_s; ///< holding_s by cause
    double path_timeout;        ///< seconds, 0 = none (see robot_sim_options)
    double last_fresh_t;        ///< sim time of the last fresh path message
    int n_fresh;                ///< fresh path messages (new plans and refreshes)
    double fresh_gap_max_s;     ///< longest time between two of them, sim seconds
    double fresh_gap_max_at;    ///< sim time that gap ended
    int stale;                  ///< holding for a stale path now
    long n_stale;               ///< times the path went stale
    double hold_stale_s;        ///< time held for a stale path (part of holding_s)
    double stale_escape_s;      ///< time a stale path was driven to get out of a mover's way
    long n_refreshed;           ///< re-sent copies of the plan in use
    double heading_jump_max;    ///< largest step change of the heading command, radians
    int prev_tracking;
    double prev_heading_cmd;
    int n_events;
    robot_path_event events[ROBOT_SIM_MAX_EVENTS];
    long n_plans_used;
    int64_t ring_seq[ROBOT_SIM_STATE_RING];
    double ring_dist[ROBOT_SIM_STATE_RING];
    int ring_n;
    double traj_step;
    int traj_n, traj_cap;
    double *traj;               ///< x,y pairs
    /* The robot's own sensing: the world's lidar sweeps, each fed to the
     * tracker (the control side sees the robot_scan, never the world's
     * bodies). */
    robot_tracker *tracker;     ///< owned (heap: its working tables are ~100 KB)
    gadpp_field tracker_map;    ///< the static map's raster for it, cells owned
    robot_scan *scan;           ///< the last sweep, owned
    int scan_fresh;             ///< 1 until robot_sim_take_scan took the last sweep
    int n_sweeps;               ///< sweeps taken (the one in scan is valid once > 0)
    /* What the safety rule's free_along asks in modes SCAN and BOTH: the
     * static map's answer (the world's callback), then the last sweep's. */
    robot_free_along_fn map_free_along;
    robot_sight_fn map_sight;   ///< the world's sight lines, unchanged
    void *map_ctx;
    double scan_period;         ///< seconds between sweeps
    double next_scan_t;         ///< world time of the next sweep
    double lidar_wall_s, tracker_wall_s; ///< wall seconds in the sweeps' ray casts, in the tracker
} robot_sim;

/// Builds the world from `s` (kept by pointer) with the robot at its start.
/// Returns 0, or -1 with a message.
int robot_sim_init(robot_sim *m, const gadpp_scenario *s, const robot_sim_options *o,
                   char *err, size_t errlen);
void robot_sim_free(robot_sim *m);

/// Offers an encoded path_t (from GADPP_PATH); returns the verdict. An
/// accepted path becomes the controller's path at once.
robot_path_verdict robot_sim_offer_bytes(robot_sim *m, const void *buf, size_t len);

/// Offers an encoded tracks_t (from GADPP_TRACKS); returns the verdict. An
/// accepted message replaces the network's picture (tracks_accept.h), which
/// the safety rule uses in modes NET and BOTH.
robot_tracks_verdict robot_sim_offer_tracks_bytes(robot_sim *m, const void *buf, size_t len);

/// The robot's own tracks (source ROBOT_TRACK_SCAN), replacing the previous
/// ones; the safety rule uses them in modes SCAN and BOTH. The sim sets them
/// itself after every sweep, from its tracker (robot/tracker.c); a caller
/// that gives its own (a test, a replay) takes over: from the first call on,
/// the tracker's no longer replace them. At most ROBOT_TRACK_MAX are kept; a track with a
/// non-finite field or a negative radius or sigma is refused and counted.
/// Copied: `t` may go after the call. Returns how many were kept.
int robot_sim_set_scan_tracks(robot_sim *m, const robot_track *t, int n);

/// Sets both message clocks (paths and tracks): the freshness windows and
/// the MAC budgets (path_accept.h, tracks_accept.h).
void robot_sim_set_clock(robot_sim *m, robot_clock_fn clock, void *ctx);

/// One fixed world step (safety rule, controller, physics, measurements).
/// Does nothing once the run is done.
void robot_sim_step(robot_sim *m);

/// Ends the run (timeout, signal): status STOPPED unless already ARRIVED.
void robot_sim_finish(robot_sim *m, const char *reason);

/// 1 when arrived at the goal with no collision.
int robot_sim_success(const robot_sim *m);

/// Remembers that robot_state seq `seq` is being published now, so that a
/// path planned from it is judged knowing how far the robot has driven since.
void robot_sim_note_state(robot_sim *m, int64_t seq);

/// Fills the state fields of a robot_state_t (not the header).
void robot_sim_fill_state(const robot_sim *m, gadpp_robot_state_t *out);

/// Ground truth: fills obs[0..] with the scripted obstacles present now (at
/// most `cap`), their vertices in vx/vy[i * GADPP_SCN_MAX_VERTICES ..].
/// Returns how many were filled.
int robot_sim_fill_truth(const robot_sim *m, gadpp_obstacle_t *obs, double *vx, double *vy,
                         int cap);

/// The sweep taken at the last step, once: NULL when none was taken since
/// the last call. Valid until the next robot_sim_step. For publishing.
const robot_scan *robot_sim_take_scan(robot_sim *m);

/// The robot's own tracks (its lidar's, robot/tracker.h) into out[0..cap).
/// Returns how many (<= ROBOT_TRACK_MAX).
int robot_sim_tracks(const robot_sim *m, robot_track *out, int cap);

/// Writes the JSON summary to `f`, with wall-clock seconds the run took.
void robot_sim_write_summary(const robot_sim *m, FILE *f, double wall_s);

/// Static name of a status ("waiting", "driving", ...).
const char *robot_sim_status_name(int status);

#endif /* ROBOT_SIM_H */
