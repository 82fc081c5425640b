/*
 * track.h - a moving obstacle as the robot's control side believes it.
 *
 * The one currency between the robot's perception and its safety rule.
 * Tracks come from three sources and the safety rule treats them alike:
 *  - its own range sensor (robot/tracker.c, from scan_t sweeps);
 *  - the sensor network, as the base station's tracked movers (tracks_t on
 *    GADPP_TRACKS, signed like paths, from alerts only);
 *  - the world's true bodies, only in the labelled reference mode
 *    (`--safety oracle`), never by default.
 *
 * Plain C99, no Box2D, no LCM: the safety rule and the tracker are unit
 * tested on these structs alone. Units: metres, seconds, radians; times are
 * simulation seconds on the run's shared clock.
 */
#ifndef ROBOT_TRACK_H
#define ROBOT_TRACK_H

#ifdef __cplusplus
extern "C" {
#endif

/// Where a track came from (a bit set: a track confirmed by both is both).
typedef enum robot_track_source {
    ROBOT_TRACK_SCAN = 1,    ///< the robot's own range sensor
    ROBOT_TRACK_NET = 2,     ///< the base station's tracks_t (the sensor network)
    ROBOT_TRACK_TRUTH = 4    ///< the world's bodies: reference mode only
} robot_track_source;

/// One tracked mover. (x, y) and (vx, vy) hold at time t; a consumer
/// extrapolates from t and widens by pos_sigma and vel_sigma with age.
typedef struct robot_track {
    int id;             ///< source-local id, stable while the track lives
    int source;         ///< robot_track_source bits
    double x, y;        ///< centre at t
    double vx, vy;      ///< velocity estimate
    double radius;      ///< extent: bounding radius of the mover
    double pos_sigma;   ///< 1-sigma position uncertainty at t
    double vel_sigma;   ///< 1-sigma velocity uncertainty
    double t;           ///< when the estimate holds (its last sighting)
} robot_track;

/// Tracks a safety step looks at, from every source together.
#define ROBOT_TRACK_MAX 64

#ifdef __cplusplus
}
#endif

#endif /* ROBOT_TRACK_H */
