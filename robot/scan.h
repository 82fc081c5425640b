/*
 * scan.h - one sweep of the robot's planar range sensor (a lidar), as the
 * world simulates it and the tracker reads it: the plain C mirror of
 * scan_t (msgs/gadpp.lcm), without LCM, so that the producer (world.cpp)
 * and the consumer (tracker.c) share it and the tracker is tested on it
 * alone.
 *
 * Beam i points at heading + angle_min + i * angle_step (radians); its
 * range is metres from the sensor, the robot's centre, with 0 for no return
 * (nothing within range_max, or a dropout). The pose is the robot's own
 * estimate of where it was at t (here its localisation is taken as exact:
 * the true pose of the robot, never of anything else).
 */
#ifndef ROBOT_SCAN_H
#define ROBOT_SCAN_H

#ifdef __cplusplus
extern "C" {
#endif

/// Beams a sweep may hold: scan_t's own limit (GADPP_MSG_MAX_BEAMS).
#define ROBOT_SCAN_MAX_BEAMS 4096

typedef struct robot_scan {
    double t;               ///< sense time, simulation seconds
    double x, y, heading;   ///< sensor pose at t, metres / radians
    double angle_min;       ///< first beam, radians from the heading
    double angle_step;      ///< radians between beams, > 0
    double range_max;       ///< metres, > 0
    int n_ranges;           ///< 1..ROBOT_SCAN_MAX_BEAMS
    float ranges[ROBOT_SCAN_MAX_BEAMS]; ///< metres, 0 = no return; [n_ranges..] unused
} robot_scan;

#ifdef __cplusplus
}
#endif

#endif /* ROBOT_SCAN_H */
