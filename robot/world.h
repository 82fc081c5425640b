/*
 * world.h - the physical world the robot drives in, on Box2D 2.4 (C++
 * inside, this C interface outside).
 *
 * Top-down, no gravity, fixed step (1/60 s by default):
 *  - static obstacles: the map's polygons (concave ones ear-clipped into
 *    triangles, convex ones split into pieces of <= 8 vertices), circles,
 *    MovingAI grids as merged cell boxes, and walls around the field;
 *  - scripted obstacles as kinematic bodies that follow gadpp_scn_obstacle_at
 *    exactly (their velocity is set each step so that they land on the
 *    scripted position at the end of it) and are disabled while hidden;
 *  - the robot, a dynamic disc driven by (v, omega): the world integrates
 *    the heading and sets the disc's velocity, contacts still deflect it;
 *  - a contact listener counting robot-obstacle contacts (collisions);
 *  - the static geometry the safety rule (robot/safety.h) asks about: free
 *    distance along a direction and sight lines, against static shapes only;
 *  - the movers' truth as exact tracks, for the labelled reference mode of
 *    the safety rule (`--safety oracle`, robot_world_speed_cap) only;
 *  - the robot's lidar: ray casts from the robot's centre against every
 *    other body, static and moving, with range noise and dropouts from its
 *    own seeded generator (robot_world_scan), filling a robot_scan.
 *
 * Units: metres, seconds, radians. Not thread-safe; one world per process
 * or test. The world keeps pointers to the scripted obstacles it was given
 * (the caller keeps the scenario alive); it copies the map's geometry.
 */
#ifndef ROBOT_WORLD_H
#define ROBOT_WORLD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Inside the linkage block: these C headers carry no extern "C" of their own. */
#include <gadpp_host/map.h>
#include <gadpp_host/scenario.h>

#include "controller.h"
#include "safety.h"
#include "scan.h"
#include "track.h"

typedef struct robot_world robot_world;

/// A zero field means the default in brackets. The safety fields are the
/// safety rule's (robot/safety.h, which checks them); the robot process
/// runs the rule in every mode with them (robot_world_safety_config).
typedef struct robot_world_config {
    double radius;          ///< robot disc radius, metres [0.3]
    double max_speed;       ///< m/s, the speed the safety rule assumes the robot wants [1.0]
    double max_accel;       ///< m/s^2, for stopping distances [1.0]
    double safety_margin;   ///< metres kept free beyond the stopping distance [0.25]
    double safety_horizon;  ///< seconds moving obstacles are predicted beyond the stop time [1.0]
    double safety_spread;   ///< the predicted clearance grows by this times the mover's
                            ///< speed per second, for movers that turn [1.0: a mover that
                            ///< reverses is still covered half-way; 0.3 let bouncing
                            ///< obstacles on paper-100 hit the robot]; negative: none
    int safety_off;         ///< 1: no safety rule (the cap is always max_speed);
                            ///< the robot process: ROBOT_SAFETY_MODE_OFF
    double dt;              ///< step, seconds [1/60]
    int no_walls;           ///< 1: no walls around the field (map loaders only)
} robot_world_config;

/// One collision (contact episode).
typedef struct robot_world_collision {
    double t;               ///< world time it began, seconds
    int obstacle_id;        ///< the scripted obstacle's id, 0 for a static shape or wall
    double x, y;            ///< robot position, metres
} robot_world_collision;

/// A scripted obstacle as the world has it now (ground truth).
typedef struct robot_world_obstacle {
    int id;
    int present;            ///< 1 when enabled (not hidden)
    int shape;              ///< 0 circle, 1 convex polygon
    double x, y;            ///< centre, metres
    double vx, vy;          ///< scripted velocity, m/s
    double radius;          ///< disc radius or bounding radius, metres
    int n_vertices;
    const gadpp_map_point *vertices;   ///< relative to the centre, ccw; owned by the scenario
} robot_world_obstacle;

/// Creates an empty world with the robot at the origin. Returns NULL with
/// a message in err on a bad config or out of memory.
robot_world *robot_world_create(const robot_world_config *cfg, char *err, size_t errlen);

/// Destroys the world. NULL-safe.
void robot_world_destroy(robot_world *w);

/// Static shapes. Polygons: any simple polygon of >= 3 vertices, either
/// winding. Returns the number of Box2D fixtures made (>= 1), or -1 with a
/// message (degenerate, self-overlapping, NaN, or too large a grid).
int robot_world_add_box(robot_world *w, double x0, double y0, double x1, double y1,
                        char *err, size_t errlen);
int robot_world_add_polygon(robot_world *w, const double *x, const double *y, int n,
                            char *err, size_t errlen);
int robot_world_add_circle(robot_world *w, double cx, double cy, double r,
                           char *err, size_t errlen);

/// Adds everything static in `m` (polygons, circles, grid cells as merged
/// boxes) and, unless no_walls, walls 1 m thick around its extent; sets the
/// field bounds. Returns the number of fixtures, or -1 with a message.
int robot_world_add_map(robot_world *w, const gadpp_map *m, char *err, size_t errlen);

/// Adds a scripted obstacle (kept by pointer) as a kinematic body placed for
/// the world's current time. Returns 0, or -1 with a message.
int robot_world_add_obstacle(robot_world *w, const gadpp_scn_obstacle *o,
                             char *err, size_t errlen);

/// The map, every scripted obstacle and the robot at the scenario's start
/// facing its goal. Returns 0, or -1 with a message.
int robot_world_load_scenario(robot_world *w, const gadpp_scenario *s,
                              char *err, size_t errlen);

/// Places the robot (at rest) and sets the world clock to t seconds, moving
/// every scripted obstacle to its state at t.
void robot_world_set_robot(robot_world *w, robot_pose pose);
void robot_world_set_time(robot_world *w, double t);

/// Advances one fixed step with the robot commanded to (v, omega).
void robot_world_step(robot_world *w, double v, double omega);

robot_pose robot_world_pose(const robot_world *w);
double robot_world_time(const robot_world *w);
double robot_world_dt(const robot_world *w);
/// Measured speed along the heading after the last step (m/s) and turn rate.
void robot_world_velocity(const robot_world *w, double *v, double *omega);
/// Collisions so far: robot-obstacle contact episodes (touching again
/// within 0.5 s of parting is the same episode); contacts touching now.
int robot_world_collisions(const robot_world *w);
int robot_world_touching(const robot_world *w);
/// The i-th collision (the first 1000 are kept). Returns 0, or -1 when out of range.
int robot_world_collision_at(const robot_world *w, int i, robot_world_collision *out);
/// Path length the robot actually drove, metres.
double robot_world_distance(const robot_world *w);
/// Box2D bodies and fixtures (for reports).
int robot_world_body_count(const robot_world *w);
/// The field: lower and upper corner. 0 before a map was added.
int robot_world_field(const robot_world *w, double *x0, double *y0, double *x1, double *y1);

/// The safety rule in its reference mode (`--safety oracle`): robot/safety.h's
/// rule given every present mover's true position and scripted velocity as
/// exact tracks (robot_world_truth_tracks) and the world's static geometry,
/// its state kept in the world. The largest speed (m/s) the robot may
/// command now, *why it is capped (NULL allowed); see robot_safety_cap.
/// With safety_off: max_speed, ROBOT_HAZARD_NONE. An oracle: a real robot
/// has none of this; the robot process uses it only when told to.
double robot_world_speed_cap(robot_world *w, robot_hazard *why);

/// The movers' truth as tracks (source ROBOT_TRACK_TRUTH, sigmas 0, t the
/// world's time), the present ones only, in the order they were added.
/// Fills at most `cap` and returns how many are present (may exceed cap).
int robot_world_truth_tracks(const robot_world *w, robot_track *out, int cap);

/// The safety rule's configuration from the world's (radius, speed,
/// acceleration, margin, horizon, spread; defaults filled in).
void robot_world_safety_config(const robot_world *w, robot_safety_config *out);

/// A safety input for the robot as it is now: its pose, heading, the speed
/// last commanded and the world's time, and the world's static geometry as
/// the callbacks (ctx = w). No tracks: the caller adds them.
void robot_world_safety_input(robot_world *w, robot_safety_input *in);

/// Static geometry only (movers and the robot are not in it): the free
/// distance from the robot's disc along direction `dir` (radians), metres,
/// capped at `range`, from five rays across the disc's width; and 1 when the
/// segment (x0, y0)-(x1, y1) crosses no static shape, else 0.
double robot_world_free_along(const robot_world *w, double dir, double range);
int robot_world_sight(const robot_world *w, double x0, double y0, double x1, double y1);

/// The speed (m/s) commanded at the last step (0 after set_robot).
double robot_world_commanded_speed(const robot_world *w);

/// Scripted obstacles: how many, and the state of the i-th (0-based).
/// Returns 0, or -1 when i is out of range.
int robot_world_n_obstacles(const robot_world *w);
int robot_world_get_obstacle(const robot_world *w, int i, robot_world_obstacle *out);

/// Free distance ahead of the robot along its heading to the nearest static
/// shape, metres (capped at `range`), from the rays the safety rule casts.
double robot_world_free_ahead(const robot_world *w, double range);

/// The simulated lidar. A zero field means the default in brackets, the
/// figures of a small indoor robot's 2D lidar (the scenario's `lidar` line
/// sets them: maps/FORMAT.md).
typedef struct robot_lidar_config {
    int beams;              ///< beams per sweep, 1..ROBOT_SCAN_MAX_BEAMS [360]
    double fov;             ///< field of view centred on the heading, radians,
                            ///< up to 2 pi (a full turn: no beam repeated) [2 pi]
    double range_max;       ///< metres, up to 1000 [10]
    double rate;            ///< sweeps per second, up to 1 / dt [10]
    double noise;           ///< 1-sigma Gaussian range noise, metres [0.015]; negative: none
    double dropout;         ///< probability, below 1, that a beam returns nothing [0.01];
                            ///< negative: none
    unsigned seed;          ///< the generator's seed (the run's seed; 0 is a seed too)
} robot_lidar_config;

/// Sets the lidar (replacing the default one every world starts with) and
/// reseeds its generator. Returns 0, or -1 with a message naming the field
/// out of range (NaN, negative where a default is meant, too many beams).
int robot_world_set_lidar(robot_world *w, const robot_lidar_config *cfg, char *err,
                          size_t errlen);

/// The lidar in use, defaults filled in.
robot_lidar_config robot_world_lidar(const robot_world *w);

/// One sweep now, at the world's time and the robot's pose, into *out:
/// per beam one ray from the robot's centre to range_max against every
/// body but the robot (walls, static obstacles, movers that are present),
/// the nearest hit's distance plus noise, 0 when nothing is hit or the beam
/// drops out. Instantaneous (a real lidar turns through the period; at
/// 10 Hz a mover at 1.5 m/s moves 0.15 m meanwhile). Deterministic for a
/// seed and a sequence of calls. Not reentrant (the generator is the world's).
void robot_world_scan(robot_world *w, robot_scan *out);

#ifdef __cplusplus
}
#endif

#endif /* ROBOT_WORLD_H */
