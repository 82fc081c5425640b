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
#include "world.h"

#define ROBOT_SIM_MAX_EVENTS 256
/// gadpp-robot's default path_timeout, sim seconds: five of the base
/// station's refresh periods (BS_PATH_REFRESH_S, 0.5 s), so that losing
/// four refreshes in a row (0.2^4 = 0.16 % at 20 % loss) is not a hold.
#define ROBOT_PATH_TIMEOUT_S 2.5
/// Published states remembered for based_on_robot_seq (12.8 s at 20 Hz).
#define ROBOT_SIM_STATE_RING 256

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
} robot_sim;

/// Builds the world from `s` (kept by pointer) with the robot at its start.
/// Returns 0, or -1 with a message.
int robot_sim_init(robot_sim *m, const gadpp_scenario *s, const robot_sim_options *o,
                   char *err, size_t errlen);
void robot_sim_free(robot_sim *m);

/// Offers an encoded path_t (from GADPP_PATH); returns the verdict. An
/// accepted path becomes the controller's path at once.
robot_path_verdict robot_sim_offer_bytes(robot_sim *m, const void *buf, size_t len);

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

/// Writes the JSON summary to `f`, with wall-clock seconds the run took.
void robot_sim_write_summary(const robot_sim *m, FILE *f, double wall_s);

/// Static name of a status ("waiting", "driving", ...).
const char *robot_sim_status_name(int status);

#endif /* ROBOT_SIM_H */
