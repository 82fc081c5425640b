/*
 * faultlog.h - what a run's log says about one injected fault: how the
 * robot behaved while the fault lasted, and how long the system took to
 * recover after it (a new head elected, alerts flowing again, a new path
 * planned and followed).
 *
 * Input is a decoded run (tools/simview/runlog.h) plus the heartbeats and
 * alert senders, which sv_run does not keep one by one. Times are
 * simulation seconds (message header utime). soak_fault_analyze is pure
 * computation over the caller's arrays: no I/O, no allocation, reentrant.
 * soak_hb_from_wire and soak_alert_src_from_wire (and soak_side_add, which
 * gathers them in growing arrays) take those two out of a log's raw bytes: a log holds whatever was on the bus (an injector's
 * garbage included), so the bytes pass gadpp_msg_wire_check first and LCM's
 * decoder never sees a buffer it would leak on or misread.
 */
#ifndef SOAK_FAULTLOG_H
#define SOAK_FAULTLOG_H

#include <stddef.h>

#include <gadpp_msgs/msg_wire.h>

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

/// One logged heartbeat_t's bytes into *out. Returns 1, or 0 when
/// buf[0..len) is not exactly one well-formed heartbeat_t (msg_wire.h):
/// then *why (when not NULL) says why, *out is untouched and the bytes were
/// never decoded. Reentrant, no allocation.
int soak_hb_from_wire(const void *buf, size_t len, soak_hb *out, gadpp_wire_why *why);

/// The same for one alert_t's sender. LCM's decoder allocates and frees the
/// alert's events inside the call; nothing is kept.
int soak_alert_src_from_wire(const void *buf, size_t len, soak_alert_src *out,
                             gadpp_wire_why *why);

/// Heartbeats and alert senders gathered from a log, and the messages left
/// out. Zero-initialise; soak_side_free releases the arrays.
typedef struct soak_side {
    soak_hb *hb;
    int n_hb, cap_hb;
    soak_alert_src *al;
    int n_al, cap_al;
    int bad_hb, bad_al;     ///< skipped: not one well-formed message of the type
    int no_memory;          ///< well-formed but dropped: the arrays could not grow
} soak_side;

/// Takes one logged event: on GADPP_HEARTBEAT a heartbeat_t, on GADPP_ALERT
/// an alert_t, through the *_from_wire functions above. Returns 1 when it
/// was kept, 0 when it was skipped (bad_hb / bad_al counted, *why, when not
/// NULL, says why), -1 when it was well-formed but memory ran out
/// (no_memory counted), 2 for another channel (ignored). Allocates; not
/// reentrant on the same *s.
int soak_side_add(soak_side *s, const char *channel, const void *buf, size_t len,
                  gadpp_wire_why *why);

/// Frees the arrays of *s and zeroes it.
void soak_side_free(soak_side *s);

/// Fills *out from the run. Returns 0, or -1 when the query is malformed
/// (NaN times, recover_at before fault_at).
int soak_fault_analyze(const sv_run *r, const soak_hb *hb, int n_hb, const soak_alert_src *al,
                       int n_al, const soak_fault_query *q, soak_fault_result *out);

#endif /* SOAK_FAULTLOG_H */
