/*
 * scenario.h - dynamic scenarios: a map, the robot's task, the sensor
 * network watching the field, and scripted obstacles that move, appear,
 * disappear and reappear. The text format is specified in maps/FORMAT.md;
 * one scenario file is also the "field description" the firmware launcher
 * reads (its node lines).
 *
 * Times are simulation seconds from the start of the run. Its types are
 * gadpp_scenario and gadpp_scn_*; MovingAI's `.scen` benchmark problems are
 * something else (gadpp_movingai_scen_*, map.h).
 */
#ifndef GADPP_HOST_SCENARIO_H
#define GADPP_HOST_SCENARIO_H

#include <stddef.h>
#include "map.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GADPP_SCN_MAX_VERTICES 16

typedef enum gadpp_scn_motion {
    GADPP_SCN_ONCE = 0,     ///< follow the waypoints, then stay at the last
    GADPP_SCN_LOOP = 1,     ///< after the last waypoint, start again from the first
    GADPP_SCN_BOUNCE = 2    ///< run the waypoints forwards, then backwards, forever
} gadpp_scn_motion;

typedef struct gadpp_scn_waypoint {
    double t;               ///< seconds
    double x, y;            ///< centre, map units
} gadpp_scn_waypoint;

typedef struct gadpp_scn_interval {
    double from, to;        ///< seconds, from < to
} gadpp_scn_interval;

typedef struct gadpp_scn_obstacle {
    int id;                 ///< >= 1, unique in the scenario
    int shape;              ///< 0 circle, 1 convex polygon
    double radius;          ///< circle radius, or bounding radius of the polygon
    int n_vertices;         ///< polygon vertices relative to the centre (ccw)
    gadpp_map_point vertices[GADPP_SCN_MAX_VERTICES];
    gadpp_scn_motion motion;
    int n_waypoints;        ///< >= 1
    gadpp_scn_waypoint *waypoints;   ///< owned, strictly increasing t
    int n_hidden;           ///< intervals during which the obstacle is absent
    gadpp_scn_interval *hidden;      ///< owned
} gadpp_scn_obstacle;

typedef struct gadpp_scn_node {
    int id;                 ///< 1..999
    double x, y;            ///< map units
    int cluster;            ///< >= 0
} gadpp_scn_node;

/// The robot's own lidar (`lidar` line; maps/FORMAT.md). A scenario
/// without that line gets the defaults below, a small indoor robot's.
typedef struct gadpp_scn_lidar {
    int beams;              ///< beams per sweep, 1..GADPP_SCN_LIDAR_MAX_BEAMS
    double fov_deg;         ///< field of view centred on the heading, degrees, (0, 360]
    double range;           ///< maximum range, metres, (0, 1000]
    double rate;            ///< sweeps per second, (0, 60] (the world steps at 60 Hz)
    double noise;           ///< 1-sigma range noise, metres, [0, 10]
    double dropout;         ///< probability a beam returns nothing, [0, 1)
} gadpp_scn_lidar;

#define GADPP_SCN_LIDAR_MAX_BEAMS 4096
#define GADPP_SCN_LIDAR_BEAMS 360
#define GADPP_SCN_LIDAR_FOV_DEG 360.0
#define GADPP_SCN_LIDAR_RANGE 10.0
#define GADPP_SCN_LIDAR_RATE 10.0
#define GADPP_SCN_LIDAR_NOISE 0.015
#define GADPP_SCN_LIDAR_DROPOUT 0.01

typedef struct gadpp_scenario {
    char name[64];
    char map_path[512];     ///< resolved relative to the scenario file
    gadpp_map map;          ///< loaded with the scenario, owned
    double duration;        ///< seconds before the run counts as failed
    gadpp_map_point start, goal;
    double robot_radius;    ///< metres
    double robot_speed;     ///< maximum linear speed, m/s
    double robot_accel;     ///< maximum linear acceleration, m/s^2
    double robot_turn;      ///< maximum turn rate, rad/s
    /* sensor network */
    int n_nodes;
    gadpp_scn_node *nodes;  ///< owned
    double sense_range;     ///< metres
    double sense_period;    ///< seconds
    double sense_noise;     ///< standard deviation of position noise, metres
    double sense_pdetect;   ///< probability of detecting an obstacle in range
    double heartbeat_period;///< seconds
    /* the robot's own sensor */
    gadpp_scn_lidar lidar;  ///< always filled: the `lidar` line or the defaults
    /* dynamic obstacles */
    int n_obstacles;
    gadpp_scn_obstacle *obstacles;   ///< owned
} gadpp_scenario;

/// Loads a scenario and its map. Returns 0, or -1 with "path:line: reason".
int gadpp_scenario_load(const char *path, gadpp_scenario *s, char *err, size_t errlen);

/// Parses a scenario from memory; relative map paths resolve against `dir`.
int gadpp_scenario_parse(const char *name, const char *dir, const char *buf, size_t len,
                         gadpp_scenario *s, char *err, size_t errlen);

void gadpp_scenario_free(gadpp_scenario *s);

/// State of obstacle `o` at time t: position and velocity; returns 1 when it
/// is present at t, 0 when hidden.
int gadpp_scn_obstacle_at(const gadpp_scn_obstacle *o, double t,
                          double *x, double *y, double *vx, double *vy);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_SCENARIO_H */
