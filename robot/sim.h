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
 * What keeps the robot safe comes from what the robot itself could know
 * (safety.h): its lidar sweeps, taken by the world every lidar period and
 * handed to the control side only as encoded scan_t bytes (so the tracker
 * reads exactly what is published and logged), the base station's tracks
 * (tracks_t, judged like paths: wire check, MAC, sender, seq per boot), the
 * static map, and its own pose. The world's truth reaches the control only
 * in the labelled reference mode ROBOT_SAFETY_ORACLE.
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
#include "gadpp_scan_t.h"
#include "gadpp_tracks_t.h"

#include "controller.h"
#include "path_accept.h"
#include "safety.h"
#include "sensing_msgs.h"
#include "tracker.h"
#include "world.h"

#define ROBOT_SIM_MAX_EVENTS 256
/// gadpp-robot's default path_timeout, sim seconds: five of the base
/// station's refresh periods (BS_PATH_REFRESH_S, 0.5 s), so that losing
/// four refreshes in a row (0.2^4 = 0.16 % at 20 % loss) is not a hold.
#define ROBOT_PATH_TIMEOUT_S 2.5
/// Published states remembered for based_on_robot_seq (12.8 s at 20 Hz).
#define ROBOT_SIM_STATE_RING 256

/// A base-station track older than this (since its sighting) is dropped, s.
#define ROBOT_SIM_NET_MAX_AGE 3.0
/// A network track nearer than this (beyond both extents, metres) to a
/// lidar track is the same mover, seen better by the lidar.
#define ROBOT_SIM_FUSE_GAP 1.0
/// Tracks the safety rule weighs at once (onboard and network together).
#define ROBOT_SIM_MAX_HAZARDS 256

/// Where the safety rule's movers come from.
typedef enum robot_safety_source {
    ROBOT_SAFETY_BOTH = 0,      ///< the robot's lidar tracks and the network's (default)
    ROBOT_SAFETY_ONBOARD,       ///< the lidar tracks alone
    ROBOT_SAFETY_NETWORK,       ///< the base station's tracks alone
    ROBOT_SAFETY_OFF,           ///< no safety rule: the network and replanning only
    ROBOT_SAFETY_ORACLE,        ///< REFERENCE ONLY: every mover's true pose and velocity
    ROBOT_SAFETY_N_SOURCES
} robot_safety_source;

/// Static name ("both", "onboard", "network", "off", "oracle"); parse
/// returns 0, or -1 for a name it does not know.
const char *robot_safety_source_name(robot_safety_source s);
int robot_safety_source_parse(const char *name, robot_safety_source *out);

/// Called with every lidar sweep as an encoded scan_t (to publish it).
typedef void (*robot_scan_sink)(void *ctx, const void *buf, size_t len);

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
    robot_safety_config safety; ///< radius/speed/accel default to the scenario's robot
    robot_safety_source source; ///< [ROBOT_SAFETY_BOTH]
    uint64_t lidar_seed;        ///< the lidar noise's seed [1]
    robot_scan_sink on_scan;    ///< optional: every sweep's scan_t bytes
    void *on_scan_ctx;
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
    robot_safety_source source;
    robot_safety safety;
    robot_tracker tracker;
    /* the lidar */
    gadpp_scn_lidar lidar;
    uint64_t lidar_rng;
    double next_scan_t;
    long scan_seq;
    robot_scan_sink on_scan;
    void *on_scan_ctx;
    float ranges[GADPP_SCN_LIDAR_MAX_BEAMS];
    unsigned char scan_buf[GADPP_SCN_LIDAR_MAX_BEAMS * 4 + 256];
    long scans, scans_bad;
    /* the base station's tracks */
    float scan_ranges_in[GADPP_SCN_LIDAR_MAX_BEAMS]; ///< a decoded sweep's ranges
    robot_net_tracks net;       ///< the base station's tracks
    /* what the safety rule weighed in the last step */
    robot_track hazards[ROBOT_SIM_MAX_HAZARDS];
    int n_hazards;
    long n_safe_stops;          ///< times the rule went from driving to holding for a mover
    long n_net_fused;           ///< network tracks left out for a lidar track of the same mover
    /* the world's measurement, for reports only: never read by the control */
    double min_clearance;       ///< smallest true gap between the robot and a mover, metres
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

/// Offers an encoded tracks_t (from GADPP_TRACKS): the base station's
/// movers replace the ones it sent before. Returns the verdict (counted).
robot_tracks_verdict robot_sim_offer_tracks(robot_sim *m, const void *buf, size_t len);

/// Takes an encoded scan_t (the world's sweep, as published) into the
/// tracker. Returns the detections it made, or -1 when it is refused
/// (counted as scans_bad).
int robot_sim_take_scan(robot_sim *m, const void *buf, size_t len);

/// The robot's own confirmed tracks now, at most cap.
int robot_sim_own_tracks(const robot_sim *m, robot_track *out, int cap);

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
