/*
 * tracker.h - the robot's movers from its own lidar: scan -> robot_track.
 *
 * Each sweep (robot/scan.h) goes through five steps:
 *  1. Checked: a sweep with a beam count out of 1..ROBOT_SCAN_MAX_BEAMS, a
 *     non-finite or absurd pose, angle_step <= 0, beams wrapping more than
 *     one turn, a range NaN, negative or beyond range_max, or a time not
 *     after the last sweep's is dropped whole and counted by its fault.
 *  2. Static returns dropped: the robot knows its map. robot_tracker_set_map
 *     takes the map rasterised once at start (gadpp_map_to_field, the
 *     conservative fill the planner uses, never the physics) and marks every
 *     cell within static_tol of a static cell or of the field's edge; a
 *     return in a marked cell, or outside the field, is the map's.
 *  3. Clustered: the remaining returns in beam order, a new cluster where
 *     consecutive returns lie farther apart than cluster_gap plus 2.5 beam
 *     spacings at their range (dropped beams in between do not split a
 *     cluster; the two ends of a full turn are joined). A cluster of fewer
 *     than 3 returns may update a track but starts none.
 *  4. Measured: a disc seen from one side shows an arc whose centre lies
 *     beyond it. With five returns or more, an algebraic circle fit (Kasa)
 *     whose centre lies beyond the returns and that fits them within
 *     15 % of its radius gives the centre. Returns on a straight line (a
 *     polygon's face seen square on) put it half the face's width behind
 *     the face's middle, along its normal (a square's centre). Otherwise (a
 *     corner, too few returns) the centre is put pi/4 of the half-chord
 *     beyond the returns' mean along the line of sight (a disc's arc sampled
 *     evenly across its width has its mean that far in front of the
 *     centre). The extent is the
 *     larger of that radius and the farthest return from the centre (a
 *     polygon's bounding radius as far as it is seen). A cluster wider than
 *     max_radius is unmapped structure, not a mover, and is left out.
 *  5. Tracked: a constant-velocity Kalman filter per track, state (x, y,
 *     vx, vy) with its covariance; process noise of a white acceleration of
 *     max_accel (1 sigma), so a mover that turns a corner or reverses stays
 *     within the gate for a few sweeps; a large innovation (beyond the 99 %
 *     of its covariance) widens the velocity covariance as for a manoeuvre.
 *     Clusters are assigned to tracks by global nearest neighbour (the
 *     closest gated pair first), within max(gate, 4 sigma of the predicted
 *     position); a track is confirmed after confirm_hits hits, deleted after
 *     delete_misses sweeps in a row in which it should have been seen (a
 *     tentative one after 2), or after max_coast seconds unseen however it
 *     was hidden (out of the field of view or range, or behind a nearer
 *     return: occlusion does not count as a miss).
 *
 * Plain C99: no Box2D, no LCM, no heap; every table has a compile-time
 * bound. Not reentrant per tracker; distinct trackers are independent.
 * Units: metres, seconds, radians.
 */
#ifndef ROBOT_TRACKER_H
#define ROBOT_TRACKER_H

#include <stddef.h>

#include <gadpp/field.h>

#include "scan.h"
#include "track.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Tracks held at once, tentative ones included (the confirmed ones are
/// what robot_tracker_tracks reports, at most ROBOT_TRACK_MAX).
#ifndef ROBOT_TRACKER_MAX_TRACKS
#define ROBOT_TRACKER_MAX_TRACKS ROBOT_TRACK_MAX
#endif
/// Clusters measured per sweep; more are counted (n_clusters_over) and left out.
#ifndef ROBOT_TRACKER_MAX_CLUSTERS
#define ROBOT_TRACKER_MAX_CLUSTERS 128
#endif

/// A zero field means the default in brackets.
typedef struct robot_tracker_config {
    double static_tol;      ///< returns this close to static geometry are the map's, m [0.15]
    double cluster_gap;     ///< consecutive returns farther apart start a new cluster,
                            ///< plus 2.5 beam spacings at their range, m [0.3]
    double max_radius;      ///< wider clusters are not movers, m [8]
    double meas_sigma;      ///< 1-sigma of a cluster's centre, plus 3 % of its radius, m [0.05]
    double max_accel;       ///< 1-sigma manoeuvre acceleration of a mover, m/s^2 [2]
    double max_speed;       ///< 1-sigma of a new track's velocity, m/s [2]
    double gate;            ///< smallest association gate, m [0.8]
    int confirm_hits;       ///< hits before a track is reported [3]
    int delete_misses;      ///< sweeps in a row it should have been seen and was not [5]
    double max_coast;       ///< seconds a track lives unseen, hidden or not [1.5]
} robot_tracker_config;

/// Why a sweep was dropped.
typedef enum robot_scan_fault {
    ROBOT_SCAN_OK = 0,
    ROBOT_SCAN_BEAMS,       ///< n_ranges outside 1..ROBOT_SCAN_MAX_BEAMS
    ROBOT_SCAN_POSE,        ///< t, x, y or heading not finite, |t| above 1e9 s, |x|, |y|
                            ///< above 1e6 m or |heading| above 1e3 rad
    ROBOT_SCAN_ANGLES,      ///< angle_min not finite, angle_step <= 0 or not finite,
                            ///< or the beams span more than one turn
    ROBOT_SCAN_RANGE_MAX,   ///< range_max not in (0, 1000] m
    ROBOT_SCAN_RANGES,      ///< a range NaN, infinite, negative or beyond range_max
    ROBOT_SCAN_TIME,        ///< not after the last sweep taken
    ROBOT_SCAN_N_FAULTS
} robot_scan_fault;

/// One track as the filter holds it (internal; read through robot_tracker_tracks).
typedef struct robot_tracker_track {
    int id;                 ///< > 0, never reused by this tracker
    int hits, misses;
    int confirmed;
    double t;               ///< time of the last update (the state holds then)
    double s[4];            ///< x, y, vx, vy
    double P[4][4];         ///< covariance of s
    double radius;
} robot_tracker_track;

/// A cluster of one sweep, measured (internal).
typedef struct robot_tracker_cluster {
    int first, last;        ///< beam indices
    int n;                  ///< returns
    double x, y, radius;    ///< estimated centre and extent
    int track;              ///< assigned track slot, -1 none
} robot_tracker_cluster;

typedef struct robot_tracker {
    robot_tracker_config cfg;
    gadpp_field *map;       ///< the caller's raster, NULL: no map (every return is a mover's)
    robot_tracker_track tracks[ROBOT_TRACKER_MAX_TRACKS];
    int n_tracks;
    int next_id;
    int have_last;
    double last_t;
    /* one sweep's working set */
    int n_pts;
    int pt_beam[ROBOT_SCAN_MAX_BEAMS];
    double pt_x[ROBOT_SCAN_MAX_BEAMS], pt_y[ROBOT_SCAN_MAX_BEAMS];
    robot_tracker_cluster clusters[ROBOT_TRACKER_MAX_CLUSTERS];
    int n_clusters;
    /* counters since init */
    long n_scans;           ///< sweeps taken (passed the check)
    long n_dropped[ROBOT_SCAN_N_FAULTS];  ///< sweeps dropped, by fault ([0] unused)
    long n_returns;         ///< returns in the sweeps taken
    long n_static;          ///< of them, the map's
    long n_clusters_total;  ///< clusters measured
    long n_clusters_over;   ///< clusters beyond ROBOT_TRACKER_MAX_CLUSTERS, left out
    long n_too_wide;        ///< clusters wider than max_radius, left out
    long n_confirmed;       ///< tracks that reached confirmation
    long n_deleted;         ///< tracks deleted
    long n_full;            ///< new clusters with no free track slot
    char reason[160];       ///< the last dropped sweep's fault, with the value
} robot_tracker;

/// Sets up an empty tracker (no map). Returns 0, or -1 with a message
/// naming the config field (NaN, negative, a count below 1).
int robot_tracker_init(robot_tracker *t, const robot_tracker_config *cfg, char *err,
                       size_t errlen);

/// Gives the tracker the static map as a raster (gadpp_map_to_field's, or
/// any field with GADPP_CELL_STATIC set where the map is blocked), kept by
/// pointer: the caller owns it and keeps it alive. Marks GADPP_CELL_USER in
/// it on every cell within static_tol (at least one cell) of a static cell
/// or of the field's edge. Call once, before the first sweep. Returns 0, or
/// -1 with a message (NULL field or cells).
int robot_tracker_set_map(robot_tracker *t, gadpp_field *map, char *err, size_t errlen);

/// Takes one sweep: check, static filter, clusters, association, filter
/// update, track birth and deletion. Returns ROBOT_SCAN_OK, or the fault
/// for which the whole sweep was dropped (counted in n_dropped, the value
/// in reason); a dropped sweep changes no track.
robot_scan_fault robot_tracker_update(robot_tracker *t, const robot_scan *s);

/// The confirmed tracks into out[0..cap) (source ROBOT_TRACK_SCAN, state at
/// each track's last sighting, pos_sigma / vel_sigma the square roots of
/// the largest eigenvalues of its position and velocity covariance).
/// Returns how many were written (<= cap, <= ROBOT_TRACK_MAX).
int robot_tracker_tracks(const robot_tracker *t, robot_track *out, int cap);

/// Static name of a fault ("beams", "ranges", ...), "unknown" outside the enum.
const char *robot_scan_fault_name(robot_scan_fault f);

/// Sweeps dropped, all faults together.
long robot_tracker_dropped(const robot_tracker *t);

#ifdef __cplusplus
}
#endif

#endif /* ROBOT_TRACKER_H */
