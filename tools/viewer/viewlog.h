/*
 * viewlog.h - a run's LCM event log as the replay viewer shows it: every
 * GADPP_* message it draws, decoded in time order, and what could not be
 * read.
 *
 * The log is read with LCM's C eventlog API (lcm/eventlog.h), but only
 * after this module has checked each event's frame itself: LCM 1.3.1's
 * lcm_eventlog_read_next_event allocates the data length it has just read
 * and freads into the result unchecked, so a corrupt length in a damaged
 * log crashes it (a NULL from calloc), and a corrupt channel length trips
 * its assert. A frame that fails the check is reported (vw_run.log_problem)
 * and the reader resynchronises on the next event's sync word; a log cut
 * short ends at its last whole event. Every message then passes
 * gadpp_msg_wire_check (gadpp_msgs/msg_wire.h) before LCM's decoder, as in
 * every GADPP process; one that fails is counted (n_bad, per type) and left
 * out, never decoded.
 *
 * Times are simulation seconds (header.utime / 1e6), the clock every
 * process of a run shares; the logger's own clock only orders the events.
 * Lengths in metres, angles in radians.
 *
 * Ownership: a vw_run owns every array (heap); free with vw_run_free.
 * Nothing here prints or keeps globals; reentrant on distinct runs.
 */
#ifndef GADPP_VIEWER_VIEWLOG_H
#define GADPP_VIEWER_VIEWLOG_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp_msgs/msg_wire.h>

/// Polygon corners kept per body (the protocol's own limit).
#define VW_MAX_VERTICES GADPP_MSG_MAX_VERTICES
/// An event frame's channel name must be shorter (LCM's own limit).
#define VW_MAX_CHANNEL 1000
/// A single event's data above this is taken for a corrupt frame: no
/// GADPP message comes near it (a full path_t is under 300 KB).
#define VW_MAX_EVENT_BYTES (64L * 1024 * 1024)

/// One robot_state_t.
typedef struct vw_pose {
    double t;               ///< simulation seconds
    double x, y, heading;   ///< metres, radians
    double v;               ///< m/s
    int status;             ///< GADPP_ROBOT_STATE_T_STATUS_*
    int collisions;
    int64_t plan_id;        ///< -1 for none
} vw_pose;

/// A mover: a ground-truth obstacle, an alert's tracked obstacle, or a
/// tracker's track_t (then shape is a circle and the sigmas are set).
typedef struct vw_body {
    int id;
    int kind;               ///< alert events: GADPP_TRACK_EVENT_T_*; else -1
    int shape;              ///< 0 circle, 1 polygon
    double x, y, vx, vy;    ///< metres, m/s
    double radius;          ///< metres
    double pos_sigma, vel_sigma;  ///< track_t's 1-sigma uncertainty; 0 otherwise
    double t_est;           ///< track_t.utime in s: when (x, y, vx, vy) hold; 0 otherwise
    int n_vertices;         ///< polygon corners, relative to (x, y)
    float vert[2 * VW_MAX_VERTICES];  ///< x0, y0, x1, y1, ...
} vw_body;

/// One message carrying bodies: bodies[first .. first + n) of its series.
typedef struct vw_frame {
    double t;
    int first, n;
    int32_t sender;         ///< header.sender
    int64_t seq;            ///< header.seq
    int cluster, head_id;   ///< alerts only
    int64_t head_term;      ///< alerts only
    int snapshot;           ///< alerts only
} vw_frame;

/// A time series of frames over one pool of bodies.
typedef struct vw_series {
    vw_frame *frames; int n_frames, cap_frames;
    vw_body *bodies;  int n_bodies, cap_bodies;
} vw_series;

/// One heartbeat_t.
typedef struct vw_beat {
    double t;
    int node, cluster, role, head_id;
    double x, y;
    int64_t head_term;
} vw_beat;

/// One plan: the first path_t of its plan_id (re-sends of the same plan_id
/// are the same plan and only counted).
typedef struct vw_plan {
    double t;               ///< when it first went out
    int64_t plan_id;
    double plan_ms;         ///< time inside the planner
    double length;          ///< metres
    double start_x, start_y, start_heading;
    int n_points;
    double *px, *py;        ///< the flattened curve (owned)
    int n_sends;            ///< copies in the log, the first included
    /// The newest alert the plan names (path_t.alert_sender / alert_seq)
    /// found in the log: its time, and t minus it, the replan's reaction
    /// time; -1 for both when the plan names none the log holds.
    double alert_t, reaction_s;
    int n_refs;             ///< the alerts the plan names (sender, seq), owned
    int32_t *ref_sender;
    int64_t *ref_seq;
} vw_plan;

/// One scan_t.
typedef struct vw_scan {
    double t;               ///< sense_utime
    double x, y, heading;
    double angle_min, angle_step, range_max;
    int n;
    float *ranges;          ///< owned; 0 = no return
} vw_scan;

typedef struct vw_run {
    vw_pose *poses;   int n_poses, cap_poses;
    vw_series truth;        ///< GADPP_TRUTH
    vw_series alerts;       ///< GADPP_ALERT: one frame per alert, its events as bodies
    vw_series tracks;       ///< GADPP_TRACKS: the base station's tracks_t
    vw_series robot_tracks; ///< GADPP_ROBOT_TRACKS: the robot's own tracks_t
    vw_beat *beats;   int n_beats, cap_beats;
    vw_plan *plans;   int n_plans, cap_plans;
    vw_scan *scans;   int n_scans, cap_scans;
    /* what the log held */
    long n_events;          ///< whole events read, every channel
    long n_other;           ///< events on channels the viewer does not draw
    long n_bad;             ///< GADPP messages that failed the wire check or held non-finite numbers
    long n_bad_type[GADPP_MSG_N_TYPES];
    char first_bad[200];    ///< the first bad message: channel, byte, reason ("" if none)
    /* what the log's framing was */
    int log_damaged;        ///< 1 when part of the file was not whole events
    long bytes_skipped;     ///< bytes that were not part of a whole event
    char log_problem[240];  ///< the first framing fault, with its byte offset ("" if none)
} vw_run;

/// Empties r (all zero). Call once before vw_run_add or vw_run_load.
void vw_run_init(vw_run *r);

/// Adds one message as it was recorded. A message that fails the wire
/// check, or holds NaN or infinity where a number is drawn, is counted in
/// n_bad (n_bad_type, first_bad), not an error. Channels the viewer does
/// not draw count in n_other. Returns 0, or -1 when out of memory (err set).
/// Call vw_run_finish after the last one.
int vw_run_add(vw_run *r, const char *channel, const void *data, int len, char *err,
               size_t errlen);

/// Puts every series in time order (lcm-logger records in arrival order)
/// and links what needs the whole log: each plan's reaction time from the
/// alerts it names. Idempotent.
void vw_run_finish(vw_run *r);

/// Reads a whole event log (checked framing, above) and finishes the run.
/// Returns 0 when the file was read to its end, damaged or not (a damaged
/// log sets log_damaged and log_problem and keeps what could be read), or
/// -1 with err naming the file when it cannot be opened, holds no event at
/// all and is not empty, or memory runs out. r must be initialised.
int vw_run_load(vw_run *r, const char *path, char *err, size_t errlen);

void vw_run_free(vw_run *r);

/// Index of the last pose at or before t (0 when t precedes the first),
/// -1 without poses.
int vw_pose_index(const vw_run *r, double t);

/// The robot at time t as the viewer draws it: linear between the two
/// states around t (heading along the shorter turn), the first state
/// before the run, the last after it; status from the state at or before t.
/// Returns 0, or -1 without poses.
int vw_pose_at(const vw_run *r, double t, vw_pose *out);

#endif /* GADPP_VIEWER_VIEWLOG_H */
