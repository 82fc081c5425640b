/*
 * safety.h - the robot's safety rule: how fast it may go now, from what it
 * knows, never from the world's truth.
 *
 * Inputs, and nothing else: the robot's own pose and commanded speed, the
 * static map (as a ray, robot_static_ray_fn), and tracked movers
 * (robot_track: the robot's own from its lidar, the base station's from the
 * sensor network, each with its uncertainty and age).
 *
 * Every step:
 *  - static: rays across the disc's width along the heading; the speed is
 *    capped so that the robot stops `margin` short of a wall;
 *  - moving: each track in sight (the map does not hide it: movers keep to
 *    their corridors, and a robot cannot see through walls either) is
 *    predicted at its velocity from its last sighting, inside a clearance
 *    that grows with the prediction's age (since the sighting, and into the
 *    future): by `spread` times the mover's speed per second for movers that
 *    turn and reverse, by the track's velocity uncertainty, and by three
 *    sigma of its position. The robot goes on if it could still stop clear
 *    after kReact more seconds at its speed; else it brakes and holds; if
 *    braking cannot avoid the mover it takes whichever of holding, driving
 *    on at full speed or reversing keeps the most room (with hysteresis).
 *    It resumes once the way is clear at every speed it will pass through,
 *    with 1.5x the margin.
 *
 * Plain C99, no heap, no I/O; stateful (the manoeuvre under way), one per
 * robot. Units: metres, seconds, radians.
 */
#ifndef ROBOT_SAFETY_H
#define ROBOT_SAFETY_H

#include "controller.h"
#include "tracker.h"

/// Why the safety rule capped the speed.
typedef enum robot_hazard {
    ROBOT_HAZARD_NONE = 0,
    ROBOT_HAZARD_STATIC = 1,    ///< a wall or static obstacle within the stopping distance
    ROBOT_HAZARD_MOVING = 2,    ///< a mover predicted to come too close: stop
    ROBOT_HAZARD_ESCAPE = 3,    ///< one that would reach the robot even stopped: drive on, out of its way
    ROBOT_HAZARD_BACKOFF = 4    ///< the same, but backing away keeps more room: reverse
} robot_hazard;

/// A zero field takes the default in brackets.
typedef struct robot_safety_config {
    double radius;          ///< robot disc radius, metres [0.3]
    double max_speed;       ///< m/s [1.0]
    double max_accel;       ///< m/s^2, for stopping distances [1.0]
    double margin;          ///< metres kept free beyond the stopping distance [0.25]
    double horizon;         ///< seconds movers are predicted beyond the stop time [1.0]
    double spread;          ///< clearance growth per second, times the mover's speed
                            ///< [1.0]; negative: none
    double sigma_k;         ///< sigmas of position uncertainty kept clear [3.0]
    int off;                ///< 1: no rule (the cap is always max_speed)
} robot_safety_config;

typedef struct robot_safety {
    robot_safety_config cfg;
    int mode;               ///< what the rule is doing about movers (internal)
    double v_back;          ///< backing-off speed chosen, m/s
    /* per-call scratch: which tracks are in sight */
    unsigned char visible[256];
    double min_gap;         ///< smallest predicted gap of the last call, metres
} robot_safety;

/// What the rule sees in one step.
typedef struct robot_safety_input {
    robot_pose pose;
    double v;               ///< the speed last commanded, m/s
    const robot_track *tracks;  ///< predicted to now
    int n_tracks;           ///< at most 256 are considered
    robot_static_ray_fn ray;    ///< the static map
    void *ray_ctx;
} robot_safety_input;

/// Initialises; returns 0, or -1 with the bad field named in err.
int robot_safety_init(robot_safety *s, const robot_safety_config *cfg, char *err, size_t errlen);

/// The largest speed (m/s, 0..max_speed) the robot may command now; *why
/// says what capped it (NULL allowed). A negative value with
/// ROBOT_HAZARD_BACKOFF means stop, then reverse at up to that speed.
double robot_safety_cap(robot_safety *s, const robot_safety_input *in, robot_hazard *why);

/// Free distance from the robot's disc along direction dir (radians) to the
/// static map, capped at range: five rays spanning the disc's width.
double robot_safety_free_along(const robot_safety *s, const robot_safety_input *in, double dir,
                               double range);

#endif /* ROBOT_SAFETY_H */
