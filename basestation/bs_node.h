/*
 * bs_node.h - the base station as a whole: incoming bytes are decoded and
 * validated (bs_msgs), alerts update the world model (world), every step
 * asks the replan decision (replan) whether to run GADPP (bs_plan), and an
 * accepted plan goes out as a path_t. Everything here takes bytes and
 * times, so it can be driven without a network; the LCM wiring lives in
 * bs_lcm.h.
 *
 * Host code. One bs_node per process (the planner's memory is static).
 */
#ifndef BS_NODE_H
#define BS_NODE_H

#include <stdint.h>
#include <stdio.h>

#include <gadpp/auth.h>
#include <gadpp_host/keyring.h>
#include <gadpp_host/map.h>
#include <gadpp_host/simclock.h>

#include "bs_msgs.h"
#include "bs_plan.h"
#include "exact_check.h"
#include "replan.h"
#include "world_model.h"
#include "gadpp_path_t.h"
#include "gadpp_tracks_t.h"

/// A robot state older than this (simulation seconds) is no pose to plan
/// from: the base station waits for the robot instead of planning blind.
#ifndef BS_ROBOT_STALE_S
#define BS_ROBOT_STALE_S 3.0
#endif

/// How often the plan in use is re-sent, simulation seconds: the same
/// plan_id with a newer seq and utime (and a new MAC), so that the robot
/// can tell a live base station standing by its plan from a silent one
/// (robot/sim.h, path_timeout) and a lost path datagram is made good.
#ifndef BS_PATH_REFRESH_S
#define BS_PATH_REFRESH_S 0.5
#endif
/// The world model's tracked movers go to the robot (tracks_t on
/// GADPP_TRACKS, signed under K_path like paths) whenever the model changed,
/// but not more often than BS_TRACKS_MIN_S, and at least every
/// BS_TRACKS_PERIOD_S even when nothing changed (the robot ages what it has
/// and must tell a silent station from a quiet field). Simulation seconds.
#ifndef BS_TRACKS_MIN_S
#define BS_TRACKS_MIN_S 0.1
#endif
#ifndef BS_TRACKS_PERIOD_S
#define BS_TRACKS_PERIOD_S 1.0
#endif
/// Tracks in one tracks_t at most: the robot's own table (robot/track.h,
/// ROBOT_TRACK_MAX). With more, the ones nearest the robot go.
#define BS_TRACKS_MAX_SENT 64
/// The uncertainty sent with each track: a sensor node's position noise
/// (the scenarios' `sensing ... noise` is 0.1 m) and the head's velocity by
/// differencing two such sightings half a second apart (0.1 * sqrt(2) / 0.5
/// = 0.28 m/s), rounded up. 1-sigma, metres and m/s.
#define BS_TRACK_POS_SIGMA 0.15
#define BS_TRACK_VEL_SIGMA 0.3
/// Samples kept for the summary's medians and percentiles.
#ifndef BS_NODE_MAX_SAMPLES
#define BS_NODE_MAX_SAMPLES 4096
#endif

typedef struct bs_node_config {
    const gadpp_map *map;       ///< the static map (required, not owned)
    double goal_x, goal_y;      ///< the robot's task
    double robot_radius;        ///< metres, > 0
    double robot_speed;         ///< m/s, > 0
    const int *node_ids;        ///< scenario nodes (alert senders); NULL = any 1..999
    const int *node_clusters;   ///< their clusters, parallel to node_ids; NULL = not checked
    int n_nodes;
    uint32_t seed;
    long max_evaluations;       ///< per plan [bs_plan default]
    double resolution;          ///< planner cell [the map's]
    double horizon_s;           ///< obstacle-motion horizon [8]
    double max_motion_m;        ///< obstacle-motion distance cap [5]
    double patrol_window_s;     ///< patrol regions (world_model.h), seconds; 0 or negative: off [off]
    double refresh_s;           ///< re-send period of the plan in use [BS_PATH_REFRESH_S]; < 0: never
    FILE *log;                  ///< one line per event; NULL = quiet
    /// The base station's keys (not owned; gadpp_host/keyring.h, made from
    /// the master): a received message must carry a valid MAC under its
    /// sender's key (else dropped as "auth"), published paths are signed
    /// under K_path. NULL: neither (--insecure).
    gadpp_keyring *keys;
    /// Robot states whose header utime is further than this from the
    /// receiving time (both the shared simulation clock) are dropped as
    /// "clock": a restarted station has no seq window for the robot, and
    /// this keeps it from believing states recorded before it restarted
    /// (SECURITY.md, threat 4). 0: no window (unit tests' own clocks);
    /// gadpp-basestation uses BS_FRESH_WINDOW_S.
    double fresh_window_s;
} bs_node_config;

/// gadpp-basestation's freshness window, seconds of simulation time either
/// way (a loaded machine's delivery at speed-up 3; robot/path_accept.h's
/// ROBOT_PATH_FRESH_S for the paths the other way).
#define BS_FRESH_WINDOW_S 10.0

/// Where a path goes: LCM in the process, a capture in tests.
typedef int (*bs_publish_fn)(void *ctx, const gadpp_path_t *msg);
/// Where the tracks go (the same; NULL: they are not sent).
typedef int (*bs_publish_tracks_fn)(void *ctx, const gadpp_tracks_t *msg);

typedef struct bs_stats {
    double latency_ms[BS_NODE_MAX_SAMPLES];      ///< alert header utime -> path publish (sim)
    double latency_recv_ms[BS_NODE_MAX_SAMPLES]; ///< alert receipt -> path publish (wall)
    int n_latency;
    double plan_ms[BS_NODE_MAX_SAMPLES];         ///< per planner request, all attempts
    int n_plan;
    long planner_runs;          ///< requests to the planner ("replans")
    long published;
    long tracks_published;      ///< tracks_t messages sent to the robot
    long refreshed;             ///< re-sent copies of the plan in use
    long rejected_hysteresis;   ///< valid plans that did not beat the current one
    long plan_failed;           ///< requests that produced nothing publishable
    long exact_rejected;        ///< attempts the exact check refused
    long publish_errors;
    long alerts_applied;
    long robot_states;
    long heartbeats;
    long robot_stale_steps;     ///< decisions skipped: no robot state for BS_ROBOT_STALE_S
    long latency_outlived;      ///< latched alerts whose replan failed, answered by the path in use once clear
    /// Simulation time of the first and the last alert received (any
    /// sender, well-formed or not; 0 and 0 before one): the span over which
    /// the rate budgets refilled, which is what bounds what they admitted.
    int64_t alert_first_us, alert_last_us;
} bs_stats;

typedef struct bs_node {
    bs_node_config cfg;
    bs_msgs msgs;
    bs_world world;
    bs_replan replan;
    bs_exact_map exact;
    bs_planner planner;
    bs_plan_out out;            ///< scratch for the plan being made
    /* the path the robot has been sent */
    int have_path;
    bs_plan_out cur;
    int64_t cur_plan_id;
    /* what else went out with it, so that a refresh is the same plan */
    int64_t cur_based_on_seq;
    double cur_start_x, cur_start_y, cur_start_heading;
    int cur_n_alerts;
    int32_t cur_alert_sender[BS_WORLD_MAX_CLUSTERS];
    int64_t cur_alert_seq[BS_WORLD_MAX_CLUSTERS];
    int64_t last_publish_us;    ///< simulation time the plan in use last went out
    /* the robot */
    int have_robot;
    gadpp_robot_state_t robot;  ///< scalars only (no arrays in robot_state_t)
    int64_t robot_rx_us;        ///< when it arrived (simulation time)
    /* identity */
    int64_t next_plan_id;
    int64_t seq;
    int64_t boot_id;
    /* the alert that started the pending replan, for the latency */
    int change_pending;         ///< an alert changed the world since the last decision
    int64_t change_alert_utime;
    int64_t change_recv_wall_us;
    int trigger_latched;
    int64_t trigger_alert_utime;
    int64_t trigger_recv_wall_us;
    bs_stats stats;
    bs_publish_fn publish;
    void *publish_ctx;
    bs_publish_tracks_fn publish_tracks;    ///< set after init; NULL: no tracks_t
    void *publish_tracks_ctx;
    int64_t tracks_last_us;     ///< when tracks_t last went out (simulation)
    uint64_t tracks_generation; ///< the world model's generation it showed
    int tracks_sent_once;
    const gadpp_simclock *clock;    ///< time of publishing; NULL: the step's time
} bs_node;

/// Builds the exact map and the planner, takes plan ids from the wall clock
/// (so they keep increasing across restarts). Returns 0 or -1 with err.
int bs_node_init(bs_node *n, const bs_node_config *cfg, bs_publish_fn publish, void *publish_ctx,
                 char *err, size_t errlen);

void bs_node_free(bs_node *n);

/// Decodes, validates and applies one message (an LCM payload) received at
/// simulation time now_us / wall time wall_us. Returns 0 when used, 1 when
/// dropped (counted in n->msgs).
int bs_node_on_alert(bs_node *n, const void *data, int len, int64_t now_us, int64_t wall_us);
int bs_node_on_robot(bs_node *n, const void *data, int len, int64_t now_us);
int bs_node_on_heartbeat(bs_node *n, const void *data, int len, int64_t now_us);

/// One decision at simulation time now_us: expire, decide, plan, publish;
/// then, with publish_tracks, the world model's tracks when they changed
/// (at most every BS_TRACKS_MIN_S) or BS_TRACKS_PERIOD_S passed;
/// or, when nothing new was published, re-send the plan in use once
/// refresh_s has passed since it last went out (not once the robot has
/// arrived or stopped). Returns 1 when a new path was published, 0
/// otherwise (a refresh included).
int bs_node_step(bs_node *n, int64_t now_us);

/// Writes the JSON summary. Returns 0 or -1.
int bs_node_write_summary(const bs_node *n, FILE *f);

#endif /* BS_NODE_H */
