/*
 * world_model.h - the base station's picture of the field: the dynamic
 * obstacles the cluster heads report, kept beside the static map (which
 * lives in the planner's field and the exact checker, not here). Not the
 * robot's physics world (robot/world.h, Box2D).
 *
 * Tracks are stored as the heads report them, keyed by (cluster, track id).
 * A cluster head's snapshot (alert_t.snapshot = 1) replaces everything that
 * cluster said before, which is also how a restarted base station rebuilds
 * its picture. Tracks that get no news expire. When two heads track the
 * same obstacle near their border, bs_world_obstacles() merges the two
 * tracks into one obstacle that covers both estimates.
 *
 * Plain C, static capacity, no heap, no I/O. Times are simulation
 * microseconds; distances metres. Not reentrant per bs_world object.
 */
#ifndef BS_WORLD_MODEL_H
#define BS_WORLD_MODEL_H

#include <stdint.h>

#include "bs_msgs.h"
#include "gadpp_alert_t.h"

#ifndef BS_WORLD_MAX_TRACKS
#define BS_WORLD_MAX_TRACKS 256
#endif
/// Removed obstacles remembered until the replan logic collects them.
#ifndef BS_WORLD_MAX_REMOVED
#define BS_WORLD_MAX_REMOVED 64
#endif

typedef enum bs_shape_kind {
    BS_SHAPE_DISC = 0,
    BS_SHAPE_POLYGON = 1
} bs_shape_kind;

/// A convex obstacle shape in world coordinates.
typedef struct bs_shape {
    bs_shape_kind kind;
    double x, y;            ///< centre, metres
    double radius;          ///< disc radius, or the polygon's bounding radius
    int n;                  ///< polygon vertices (0 for a disc)
    double px[BS_MAX_VERTICES];   ///< vertices relative to (x, y), counter-clockwise
    double py[BS_MAX_VERTICES];
} bs_shape;

/// An obstacle as the world model reports it (predicted to a given time).
typedef struct bs_obstacle {
    uint32_t uid;           ///< stable while the obstacle's oldest track lives
    bs_shape shape;
    double vx, vy;          ///< velocity estimate, m/s
    double pad;             ///< extra extent, metres, covering merged duplicates
    int64_t last_seen_us;   ///< newest sighting among its tracks
    int n_tracks;           ///< tracks merged into it (1 when no duplicate)
    int32_t cluster_id;     ///< cluster of its newest track
    int32_t track_id;
} bs_obstacle;

/// Zero fields take the defaults in brackets.
typedef struct bs_world_config {
    double expire_s;        ///< a track without news for this long is dropped [6]
    double unseen_s;        ///< a track not sighted for this long is dropped [10]
    double max_predict_s;   ///< dead reckoning from the last sighting at most [3]
    double merge_dist;      ///< tracks of two clusters whose centres are closer than
                            ///< this plus the smaller radius are one obstacle [1.0]
    double merge_speed;     ///< ... unless their velocities differ by more, m/s [1.0]
    /// Patrols: a track seen turning back (a velocity more than 90 degrees
    /// from an earlier one within this many seconds) is expected to keep
    /// going back and forth, so the region it swept lately (the convex hull
    /// of its recent centres, grown by its extent) is reported as one more,
    /// still obstacle. 0 or negative: off [off: basestation/README.md has
    /// the measurements on and off].
    double patrol_window_s;
} bs_world_config;

/// Sightings remembered per track (the patrol region's hull has at most
/// this many corners, and BS_MAX_VERTICES bounds a polygon).
#ifndef BS_WORLD_HIST
#define BS_WORLD_HIST 15
#endif

/// uids of patrol regions: the track's obstacle uid with this bit set.
#define BS_WORLD_REGION_UID 0x80000000u

typedef struct bs_track {
    int used;
    uint32_t uid;
    int32_t cluster_id;
    int32_t head_id;
    int64_t head_term;
    int32_t track_id;
    bs_shape shape;         ///< at last_seen_us
    double vx, vy;
    int64_t last_seen_us;   ///< sighting time, from the head
    int64_t news_us;        ///< base-station time of the last alert about it
    /* recent sightings, at least 0.5 s apart, for patrol regions */
    int n_hist;
    double hist_x[BS_WORLD_HIST], hist_y[BS_WORLD_HIST];
    double hist_vx[BS_WORLD_HIST], hist_vy[BS_WORLD_HIST];
    int64_t hist_t[BS_WORLD_HIST];
} bs_track;

typedef struct bs_cluster_state {
    int32_t cluster_id;
    int64_t head_term;
    int32_t head_id;
    int64_t last_alert_seq; ///< newest alert seq from this cluster's head
    int32_t last_alert_sender;
} bs_cluster_state;

#ifndef BS_WORLD_MAX_CLUSTERS
#define BS_WORLD_MAX_CLUSTERS 64
#endif

typedef struct bs_world {
    bs_world_config cfg;
    bs_track tracks[BS_WORLD_MAX_TRACKS];
    bs_cluster_state clusters[BS_WORLD_MAX_CLUSTERS];
    int n_clusters;
    bs_obstacle removed[BS_WORLD_MAX_REMOVED];
    int n_removed;
    uint32_t next_uid;
    uint64_t generation;    ///< bumped on every change of the obstacle set
    long n_expired;
    long n_dropped_full;    ///< tracks refused because the table was full
    long n_stale_term;      ///< alerts refused from a superseded head
} bs_world;

/// Fills the defaults.
void bs_world_default_config(bs_world_config *cfg);

/// Initialises an empty world. Returns 0, or -1 when a config value is
/// negative or not finite.
int bs_world_init(bs_world *w, const bs_world_config *cfg);

/// Applies a validated alert (bs_msgs_check_alert accepted it) received at
/// base-station time now_us. A snapshot replaces the cluster's tracks; an
/// alert from a head with an older head_term than the cluster's current one
/// is ignored. Returns the number of tracks added, moved or removed (0 when
/// nothing changed), or -1 when the alert was refused (older term).
int bs_world_apply_alert(bs_world *w, const gadpp_alert_t *a, int64_t now_us);

/// Drops tracks without news for expire_s or unseen for unseen_s. Returns
/// how many were dropped.
int bs_world_expire(bs_world *w, int64_t now_us);

/// The obstacles at time now_us: tracks predicted forward (at most
/// max_predict_s), duplicates across clusters merged, then the patrol
/// regions (uid | BS_WORLD_REGION_UID, velocity 0). Writes up to cap
/// obstacles, returns how many there are (may exceed cap: then only cap
/// were written).
int bs_world_obstacles(const bs_world *w, int64_t now_us, bs_obstacle *out, int cap);

/// Moves the obstacles removed since the last call (disappeared, expired,
/// replaced by a snapshot) into out[cap]; returns how many were written.
/// The replan logic uses them to notice that a detour is no longer needed.
int bs_world_take_removed(bs_world *w, bs_obstacle *out, int cap);

/// Number of live tracks.
int bs_world_track_count(const bs_world *w);

/// The per-cluster newest alert seqs (what a path is "based on"): writes up
/// to cap (sender, seq) pairs, returns how many.
int bs_world_alert_seqs(const bs_world *w, int32_t *sender, int64_t *seq, int cap);

#endif /* BS_WORLD_MODEL_H */
