/*
 * tracker.h - moving obstacles from the robot's own lidar scans.
 *
 * What the robot knows here is what a real one could: its own pose (its
 * localisation), the static map, and the ranges of its scans. Every sweep:
 *  1. static returns are removed: a beam whose range reaches the wall the
 *     static map puts on that bearing (within a tolerance for the noise) hit
 *     the wall; shorter returns are something that is not on the map;
 *  2. the remaining returns are clustered in bearing order (neighbours whose
 *     end points are close, bridging a few dropped beams);
 *  3. each cluster becomes a detection: a least-squares circle fit when the
 *     returns lie on an arc (discs), else the returns' centroid pushed back
 *     along the bearing by part of their half-width (flat faces); the extent
 *     covers every return of the cluster;
 *  4. detections are associated with the tracks, nearest first, within a
 *     gate that grows with the track's uncertainty;
 *  5. each track is a constant-velocity Kalman filter (position and velocity
 *     per axis, white-acceleration process noise for a mover that turns a
 *     corner). A disc's measurement is its fitted centre. A shape without
 *     a fit (a polygon's faces) is measured by how far its returns moved:
 *     a translation-only ICP of this sweep's returns onto the last one's
 *     (its centre estimate would wander as the robot drives round it and
 *     sees other faces, which reads as motion); its shape is a capsule round
 *     the returns of its last sighting (the principal axis of the returns,
 *     grown to cover every one), moved along the velocity since, so a long
 *     face is not blown up into a disc that bulges metres in front of it.
 *     Unmatched detections start tentative tracks,
 *     confirmed at their second sighting; a track not seen for lost_s is
 *     dropped.
 * No identity or velocity comes from the world: a track's id is the
 * tracker's own, its velocity the filter's.
 *
 * Plain C99, no heap, no I/O; deterministic. Not reentrant per tracker.
 * Units: metres, seconds, radians.
 */
#ifndef ROBOT_TRACKER_H
#define ROBOT_TRACKER_H

#include <stddef.h>

#define ROBOT_TRACKER_MAX_TRACKS 64
#define ROBOT_TRACKER_MAX_BEAMS 4096
/// Returns a track keeps of its last sighting (evenly thinned).
#define ROBOT_TRACK_POINTS 48

/// The robot's map knowledge, as a ray: the fraction (0..1) of the way from
/// (x0, y0) to (x1, y1) at which the first static shape is met, 1 when the
/// segment is free. Must be pure (no state the caller can see).
typedef double (*robot_static_ray_fn)(void *ctx, double x0, double y0, double x1, double y1);

/// A zero field takes the default in brackets.
typedef struct robot_tracker_config {
    double static_tol;      ///< metres a return may fall short of the mapped wall and
                            ///< still be the wall [0.15 + 3 x the range noise]
    double range_noise;     ///< the lidar's range noise, metres [0.02]
    double join_dist;       ///< neighbouring returns closer than this plus
                            ///< join_slope x range x beam spacing are one cluster [0.35]
    double join_slope;      ///< [2.5]
    int bridge_beams;       ///< dropped beams a cluster may bridge [2]
    double accel_noise;     ///< white-acceleration spectral density, m^2/s^3 [0.3]
    double max_speed;       ///< what an unseen velocity may be, m/s: a new track's
                            ///< 1-sigma velocity; no track is faster than 1.5x it [2.0]
    double gate;            ///< association gate: metres plus 3 sigma of position [1.0]
    double lost_s;          ///< a track unseen this long is dropped [1.0]
    double max_radius;      ///< detections wider than this are not movers [6.0]
} robot_tracker_config;

/// One track as the tracker holds it (state at t_update).
typedef struct robot_track_state {
    int id;
    double x, y, vx, vy;    ///< filter state at t_update
    double p_pp, p_pv, p_vv;///< per-axis covariance (the same for x and y)
    double radius;          ///< extent: grows at once, shrinks slowly
    double t_update;        ///< time of the state (the last sighting)
    double t_first;
    int hits;
    int rigid;              ///< 1 once its motion comes from matching returns (a
                            ///< shape without a circle fit), 0 while circle fits serve
    double cap_x, cap_y;    ///< a rigid shape as last seen: a capsule round its returns,
    double cap_hx, cap_hy;  ///< centre, half-axis and radius (the faces in view now: the
    double cap_r;           ///< ones out of view are behind them)
    int n_pts;              ///< returns of its last sighting (world frame), for matching
    float ptx[ROBOT_TRACK_POINTS], pty[ROBOT_TRACK_POINTS];
} robot_track_state;

/// A track as the safety rule takes it: predicted to a time, with its
/// uncertainty. Its shape is a capsule: the segment from (x, y) - (hx, hy)
/// to (x, y) + (hx, hy), grown by radius; a disc has hx = hy = 0. Shared
/// with the base station's tracks (tracks_t) and the oracle's (discs).
typedef struct robot_track {
    int id;
    int source;             ///< ROBOT_TRACK_ONBOARD, _NETWORK or _ORACLE
    double x, y;            ///< centre at t (predicted), metres
    double hx, hy;          ///< half-axis of the capsule, metres (0: a disc)
    double vx, vy;          ///< m/s
    double radius;          ///< extent, metres
    double pos_sigma;       ///< 1-sigma position at t, metres
    double vel_sigma;       ///< 1-sigma velocity, m/s
    double age;             ///< seconds since the last sighting
} robot_track;

enum { ROBOT_TRACK_ONBOARD = 0, ROBOT_TRACK_NETWORK = 1, ROBOT_TRACK_ORACLE = 2 };

/// One sweep (the decoded scan_t). ranges[i] <= 0: no return.
typedef struct robot_scan {
    double t;               ///< seconds
    double x, y, heading;   ///< the robot's pose at t
    double angle_min, angle_step, range_max;
    int n;
    const float *ranges;
} robot_scan;

typedef struct robot_tracker {
    robot_tracker_config cfg;
    robot_static_ray_fn ray;
    void *ray_ctx;
    robot_track_state tracks[ROBOT_TRACKER_MAX_TRACKS];
    int n_tracks;
    int next_id;
    /* counters */
    long scans, returns, static_returns, detections, tracks_made, tracks_lost;
    /* per-sweep scratch, kept here so nothing large lives on the stack */
    unsigned char kind[ROBOT_TRACKER_MAX_BEAMS];    ///< 0 none, 1 static, 2 other
    double px[ROBOT_TRACKER_MAX_BEAMS], py[ROBOT_TRACKER_MAX_BEAMS];
    int det_pts[ROBOT_TRACKER_MAX_BEAMS];           ///< every detection's beams, in order
    int idx[ROBOT_TRACKER_MAX_BEAMS];               ///< one cluster's beams
} robot_tracker;

/// Initialises with the map's ray (not owned). Returns 0, or -1 with the
/// bad field named in err.
int robot_tracker_init(robot_tracker *tr, const robot_tracker_config *cfg,
                       robot_static_ray_fn ray, void *ray_ctx, char *err, size_t errlen);

/// Takes one sweep; returns the number of detections it made, or -1 when
/// the sweep is malformed (no beams, too many, a non-finite pose or
/// spacing, or time going backwards): then nothing changes.
int robot_tracker_update(robot_tracker *tr, const robot_scan *s);

/// The confirmed tracks predicted to time t (>= their last sighting),
/// at most cap; returns how many were written.
int robot_tracker_tracks(const robot_tracker *tr, double t, robot_track *out, int cap);

/// Predicts a track state to time t: position, velocity, 1-sigma position
/// and velocity (the filter's covariance propagated).
void robot_track_predict(const robot_tracker_config *cfg, const robot_track_state *s, double t,
                         robot_track *out);

#endif /* ROBOT_TRACKER_H */
