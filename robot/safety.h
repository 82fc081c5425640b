/*
 * safety.h - the robot's safety rule: how fast it may go now, from what it
 * believes, never from the world's bodies.
 *
 * Inputs, and nothing else: the robot's own pose, heading and commanded
 * speed, its configuration, the tracked movers (robot/track.h: its own
 * scans, the sensor network's tracks, or the world's truth in the labelled
 * reference mode), and the static map through two callbacks the caller
 * answers from static geometry only: the free distance along a direction,
 * and whether a sight line is clear.
 *
 * The rule, every step:
 *  - static: the speed is capped so the robot stops `margin` short of
 *    whatever free_along() says is ahead;
 *  - moving: each track in sight (scan tracks are in sight by construction;
 *    others count once a sight line to the mover's centre or either side of
 *    it is clear) is extrapolated at its velocity from its sighting (track.t,
 *    age = now - track.t) through the prediction. Its clearance is the two
 *    radii plus the margin, plus `spread` times its speed per second since
 *    the sighting (movers turn and bounce), plus `sigmas` times its
 *    uncertainty: pos_sigma + vel_sigma * (age + prediction time). The robot goes on if it could still stop clear after
 *    0.25 s more at its speed; else it brakes and holds; if braking cannot
 *    avoid the mover it takes whichever of holding, driving on at full speed
 *    or reversing keeps the most room, with hysteresis. It resumes once the
 *    way is clear with 1.5x the margin at every speed it will pass through.
 *    A robot already inside a clearance takes whichever of driving on and
 *    backing off never goes deeper and opens the gap most.
 *
 * With tracks exact (sigmas 0, the world's true positions and scripted
 * velocities, TRUTH source) and the Box2D world's callbacks, this is the
 * rule that world.cpp applied before it moved here, bit for bit
 * (robot_world_speed_cap is that reference mode).
 *
 * Plain C99, no heap, no I/O, no Box2D: unit tested on hand-made tracks
 * (tests/unit/test_robot_safety.c). Units: metres, seconds, radians.
 * Reentrant over distinct robot_safety objects.
 */
#ifndef ROBOT_SAFETY_H
#define ROBOT_SAFETY_H

#include <stddef.h>

#include "track.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Why the safety rule capped the speed.
typedef enum robot_hazard {
    ROBOT_HAZARD_NONE = 0,
    ROBOT_HAZARD_STATIC = 1,    ///< a wall or static obstacle within the stopping distance
    ROBOT_HAZARD_MOVING = 2,    ///< a mover predicted to come too close: stop
    ROBOT_HAZARD_ESCAPE = 3,    ///< one that would reach the robot even stopped: drive on, out of its way
    ROBOT_HAZARD_BACKOFF = 4    ///< the same, but backing away keeps more room: reverse
} robot_hazard;

/// Free distance from the robot's disc, where it stands now, along world
/// direction `dir` (radians) to the nearest static shape, metres, capped at
/// `range` (>= 0). Static geometry only: movers are the tracks' business.
typedef double (*robot_free_along_fn)(void *ctx, double dir, double range);

/// 1 when the segment from (x0, y0) to (x1, y1) crosses no static shape,
/// else 0. Static geometry only.
typedef int (*robot_sight_fn)(void *ctx, double x0, double y0, double x1, double y1);

/// A zero field means the default in brackets.
typedef struct robot_safety_config {
    double radius;      ///< robot disc radius, metres [0.3]
    double max_speed;   ///< m/s, the speed the rule assumes the robot wants [1.0]
    double max_accel;   ///< m/s^2, for stopping distances [1.0]
    double margin;      ///< metres kept free beyond the stopping distance [0.25]
    double horizon;     ///< seconds movers are predicted beyond the stop time [1.0]
    double spread;      ///< clearance growth, times a mover's speed per second of
                        ///< prediction [1.0: a mover that reverses is still covered
                        ///< half-way; 0.3 let bouncing obstacles on paper-100 hit
                        ///< the robot]; negative: none
    double sigmas;      ///< how many of a track's sigmas the clearance covers [2.0];
                        ///< negative: none (the track taken as exact)
} robot_safety_config;

/// The rule and the state it keeps between steps; the caller owns it (it
/// may be static or on the stack; no heap).
typedef struct robot_safety {
    robot_safety_config cfg;    ///< with the defaults filled in
    int mode;                   ///< what it is doing about movers (ROBOT_SAFETY_MODE_*)
    double v_back;              ///< the backing-off speed chosen, m/s (>= 0)
    int n_seen;                 ///< tracks in sight at the last step
} robot_safety;

/// Values of robot_safety.mode.
enum {
    ROBOT_SAFETY_FREE = 0,
    ROBOT_SAFETY_HOLD = 1,
    ROBOT_SAFETY_ESCAPE = 2,
    ROBOT_SAFETY_BACKOFF = 3
};

/// What the rule sees at one step. Nothing here is kept after the call.
typedef struct robot_safety_input {
    double x, y, heading;       ///< the robot's own pose, metres / radians
    double v;                   ///< its commanded speed along the heading, m/s (< 0 taken as 0)
    double t;                   ///< now, simulation seconds (the tracks' clock)
    const robot_track *tracks;  ///< any sources; NULL when n_tracks is 0
    int n_tracks;               ///< >= 0; beyond ROBOT_TRACK_MAX tracks are all taken
                                ///< as in sight (no sight lines are cast for them)
    robot_free_along_fn free_along; ///< required (NULL: hold)
    robot_sight_fn sight;       ///< NULL: every track in sight
    void *ctx;                  ///< passed to both callbacks
} robot_safety_input;

/// Fills the defaults of `cfg` (NULL: all defaults) into s->cfg and clears
/// the state. Returns 0, or -1 with the bad field named in err (not finite,
/// <= 0 where a positive value is needed, or beyond its sane range).
int robot_safety_init(robot_safety *s, const robot_safety_config *cfg, char *err,
                      size_t errlen);

/// Forgets what the rule was doing (a robot placed anew).
void robot_safety_reset(robot_safety *s);

/// The largest speed (m/s, -max_speed..max_speed) the robot may command
/// now, and *why (NULL allowed). A negative value with ROBOT_HAZARD_BACKOFF
/// means stop, then reverse at up to that speed; ROBOT_HAZARD_ESCAPE comes
/// with max_speed: drive on at full speed. Tracks with a non-finite field,
/// a negative radius or sigma are skipped (the acceptance of every source
/// refuses them; a tracker's bug must not poison the arithmetic). A NULL
/// free_along leaves the rule blind to walls: it holds (0, STATIC).
/// Updates s->mode, s->v_back and s->n_seen.
double robot_safety_cap(robot_safety *s, const robot_safety_input *in, robot_hazard *why);

#ifdef __cplusplus
}
#endif

#endif /* ROBOT_SAFETY_H */
