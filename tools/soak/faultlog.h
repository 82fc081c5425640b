/*
 * faultlog.h - what a run's log says about one injected fault: how the
 * robot behaved while the fault lasted, and how long the system took to
 * recover after it (a new head elected, alerts flowing again, a new path
 * planned and followed).
 *
 * Input is a decoded run (tools/simview/runlog.h) plus the heartbeats and
 * alert senders, which sv_run does not keep one by one. Times are
 * simulation seconds (message header utime). Pure computation over the
 * caller's arrays: no I/O, no allocation, reentrant.
 */
#ifndef SOAK_FAULTLOG_H
#define SOAK_FAULTLOG_H

#include "runlog.h"

/// One heartbeat_t as far as failover needs it.
typedef struct soak_hb {
    double t;           ///< sim seconds
    int node_id, cluster, role;   ///< role: GADPP_HEARTBEAT_T_ROLE_*
} soak_hb;

/// One alert_t's sender.
typedef struct soak_alert_src {
    double t;
    int head_id, cluster;
} soak_alert_src;

typedef struct soak_fault_query {
    double fault_at;    ///< sim seconds the fault began
    double recover_at;  ///< sim seconds it was undone (restart), < 0: never undone
    int cluster;        ///< cluster whose head failover to measure, < 0: none
} soak_fault_query;

/// Every duration is seconds from recover_at (or fault_at where said); -1
/// when the event never happened in the log.
typedef struct soak_fault_result {
    int n_states;
    int collisions;         ///< largest count the robot reported
    int final_status;       ///< last robot state's status, -1 without states
    double first_collision_t;   ///< sim time of the first state counting a collision, -1 none
    double first_collision_x, first_collision_y;  ///< where the robot was then, metres
    /* the robot while the fault lasted: [fault_at, recover_at or end] */
    int outage_states;
    int outage_driving, outage_holding, outage_waiting;  ///< state counts by status
    double outage_max_v;    ///< m/s
    double outage_driven_m; ///< distance between successive states
    double max_state_gap_s; ///< largest gap between robot states, whole run
    /* paths */
    double last_path_before;///< sim time of the last path before fault_at, -1 none
    double new_path_s;      ///< first path after recover_at
    double follow_s;        ///< first robot state following a plan published after recover_at
    /* head failover (query.cluster >= 0), from fault_at */
    int head_before;        ///< the cluster's head just before fault_at, -1 unknown
    int head_after;         ///< first other node heard as head after fault_at, -1 none
    double failover_s;      ///< its first HEAD heartbeat
    double alert_resume_s;  ///< first alert of the cluster from a node other than head_before
    double max_alert_gap_s; ///< largest gap between the cluster's alerts, whole run
} soak_fault_result;

/// Fills *out from the run. Returns 0, or -1 when the query is malformed
/// (NaN times, recover_at before fault_at).
int soak_fault_analyze(const sv_run *r, const soak_hb *hb, int n_hb, const soak_alert_src *al,
                       int n_al, const soak_fault_query *q, soak_fault_result *out);

#endif /* SOAK_FAULTLOG_H */
