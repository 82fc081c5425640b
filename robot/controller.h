/*
 * controller.h - path tracking for a differential-drive disc robot.
 *
 * Pure pursuit with a speed-dependent lookahead, under the robot's limits
 * (maximum speed, acceleration, turn rate), with smooth switching between
 * paths: when a newer path arrives mid-drive the heading command does not
 * jump to the new path's pursuit point, it turns there from where it was
 * (a bearing offset that decays over blend_time). Blending bearings rather
 * than points matters: a point gliding from the old path to the new one can
 * pass right by the robot, where its bearing swings by radians per step.
 *
 * Plain C, no physics and no I/O: the world (world.h) or a test integrates
 * the commands. Host code: double precision, heap for path storage (only in
 * robot_ctrl_set_path, never in robot_ctrl_update). Not thread-safe; one
 * controller per robot.
 */
#ifndef ROBOT_CONTROLLER_H
#define ROBOT_CONTROLLER_H

#include <stddef.h>
#include <stdint.h>

/// pi; M_PI is an XSI extension, not C99 + POSIX.
#define ROBOT_PI 3.14159265358979323846

/// Largest polyline the controller stores, points.
#define ROBOT_PATH_MAX_POINTS 8192

typedef struct robot_pose {
    double x, y;        ///< metres
    double heading;     ///< radians, counter-clockwise from +x
} robot_pose;

/// Limits and tuning; a zero field means the default in brackets.
typedef struct robot_ctrl_config {
    double max_speed;       ///< m/s [1.0]
    double max_accel;       ///< m/s^2 [1.0]
    double max_turn;        ///< rad/s [1.5]
    double lookahead_min;   ///< metres [0.6]
    double lookahead_gain;  ///< seconds: lookahead = max(min, gain * v) [0.8], at most
                            ///< half the radius of the tightest bend just ahead (but
                            ///< not below CTRL_LD_FLOOR)
    double goal_tol;        ///< metres: arrival radius around the path's end [0.15]
    double blend_time;      ///< seconds the heading command takes to turn onto a new
                            ///< path [0.5]; longer for a large turn, so that the command
                            ///< never turns faster than max_turn
    double turn_in_place;   ///< radians of heading error at which forward speed is 0 [1.2]
    double join_window;     ///< metres of a new path searched for the robot [4.0]
} robot_ctrl_config;

typedef enum robot_ctrl_state {
    ROBOT_CTRL_NO_PATH = 0,
    ROBOT_CTRL_TRACKING = 1,
    ROBOT_CTRL_ARRIVED = 2
} robot_ctrl_state;

/// One control step's output.
typedef struct robot_cmd {
    double v;               ///< linear speed command, m/s, >= 0
    double omega;           ///< turn rate command, rad/s
    double heading_cmd;     ///< direction from the robot to the target point, radians
    double target_x, target_y; ///< the pursuit point, metres (while blending: at the
                               ///< pursuit distance along the blended heading)
    double cross_track;     ///< distance from the robot to the path, metres
    double remaining;       ///< path length left, metres
    robot_ctrl_state state;
} robot_cmd;

typedef struct robot_ctrl {
    robot_ctrl_config cfg;  ///< with defaults filled in
    /* the path being followed (owned) */
    int n, cap;
    double *px, *py, *ps;   ///< points and cumulative arc length
    int64_t plan_id;        ///< -1 when none
    double s;               ///< progress along the path, metres
    /* blending from the previous heading command */
    double off_h;           ///< bearing offset at the switch, radians
    double blend_left;      ///< seconds of blend remaining
    double blend_total;     ///< seconds this blend lasts
    int have_target;
    double last_heading;    ///< the last heading command, radians
    /* command memory for the limits */
    double v, omega;
    /// Cap on the lookahead from the tightest bend just ahead (half its
    /// radius), moved at a bounded rate; 0 = none yet.
    double ld_cap;
    double v_bend;          ///< speed allowed by the bends ahead (this step), m/s
    robot_ctrl_state state;
} robot_ctrl;

/// Fills a config with the defaults above.
robot_ctrl_config robot_ctrl_default_config(void);

/// Initialises `c` with `cfg` (NULL: defaults). Returns 0, or -1 with a
/// message naming the bad field in err (negative, NaN, or inconsistent).
int robot_ctrl_init(robot_ctrl *c, const robot_ctrl_config *cfg, char *err, size_t errlen);

/// Frees the path storage. NULL-safe; `c` may be initialised again after.
void robot_ctrl_free(robot_ctrl *c);

/// Makes (x, y)[0..n-1] the path to follow, copied, as plan `plan_id`, with
/// the robot at `pose`. The robot's place on the new path is searched in the
/// first join_window metres. If a path was being followed the target glides
/// from its last position onto the new path (see above). Consecutive
/// duplicate points are dropped. Returns 0, or -1 when the polyline is
/// unusable (n < 2 after dropping duplicates, n > ROBOT_PATH_MAX_POINTS,
/// non-finite) or out of memory; the previous path is kept then.
int robot_ctrl_set_path(robot_ctrl *c, const double *x, const double *y, int n,
                        int64_t plan_id, robot_pose pose);

/// The same, searching the first `window` metres (<= 0: join_window) for
/// the robot: a path planned from where the robot was a while ago starts
/// that much behind it.
int robot_ctrl_set_path_window(robot_ctrl *c, const double *x, const double *y, int n,
                               int64_t plan_id, robot_pose pose, double window);

/// Drops the path: the robot brakes to a stop (state NO_PATH).
void robot_ctrl_clear_path(robot_ctrl *c);

/// One control step of `dt` seconds from `pose`. `speed_cap` (m/s, >= 0; use
/// a large value for none) is the safety rule's limit; the command respects
/// it within the acceleration limit. Allocation-free.
robot_cmd robot_ctrl_update(robot_ctrl *c, robot_pose pose, double speed_cap, double dt);

/// Distance from (x, y) to the stored path and the arc length of the closest
/// point, searched over arc lengths [s_from, s_to]. Returns the distance
/// (INFINITY without a path); *s_out may be NULL.
double robot_ctrl_project(const robot_ctrl *c, double x, double y,
                          double s_from, double s_to, double *s_out);

/// Wraps an angle to [-pi, pi).
double robot_wrap_angle(double a);

#endif /* ROBOT_CONTROLLER_H */
