/*
 * bs_plan.h - GADPP at the base station: the core planner used exactly as a
 * base-station microcontroller would use it (one static workspace sized by
 * gadpp_planner_workspace_size, a fixed evaluation budget, gadpp_replan from
 * the robot's pose warm-started from the previous plan), followed by the
 * flattening and the exact check. A plan that fails the exact check is
 * planned again with more inflation; after max_attempts it is not offered.
 *
 * Dynamic obstacles enter the planner's field inflated by the robot's
 * radius (the planner's own inflation), by any merge pad, and by how far
 * they may move before the robot passes them: speed x (time for the robot
 * to reach them and pass), with the time capped at horizon_s and the
 * distance at max_motion_m (the same caps as the exact check's sweeps).
 *
 * Host code; the workspace and the field cells are static, so there is one
 * bs_planner per process (not reentrant).
 */
#ifndef BS_PLAN_H
#define BS_PLAN_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/planner.h>
#include <gadpp_host/map.h>

#include "bs_m4link.h"
#include "exact_check.h"
#include "world_model.h"

/// Bytes of the one static planner workspace.
#ifndef BS_WORKSPACE_BYTES
#define BS_WORKSPACE_BYTES (32u << 20)
#endif
/// Cells of the static working field (1024 x 1024).
#ifndef BS_FIELD_MAX_CELLS
#define BS_FIELD_MAX_CELLS (1u << 20)
#endif
/// Points of a published polyline.
#ifndef BS_PLAN_MAX_POINTS
#define BS_PLAN_MAX_POINTS 8192
#endif

/// Returned by bs_planner_run when no attempt passed the exact check.
#define BS_PLAN_ERR_EXACT (-100)

/// Zero fields take the defaults in brackets.
typedef struct bs_plan_config {
    double robot_radius;        ///< metres, > 0 (required)
    double robot_speed;         ///< m/s, > 0 (required)
    double horizon_s;           ///< cap on the time obstacle motion is inflated for [8]
    double max_motion_m;        ///< cap on the distance, metres [5]
    double resolution;          ///< planner grid cell, metres [the map's]
    long max_evaluations;       ///< fitness evaluations per plan [3000]
    int population;             ///< [planner default]
    int generations;            ///< [planner default]
    uint32_t seed;              ///< base seed; plan k uses seed + k
    int max_attempts;           ///< plans tried per request [3]
    double time_budget_ms;      ///< wall-clock stop for one planner call [2000]
    double flatten_frac;        ///< chord error as a fraction of the radius [0.01]
    /// Extra clearance a new plan must keep beyond the robot radius, metres
    /// [0.15]: the replan decision calls a path blocked only when an
    /// obstacle comes within the radius itself, so a sensor's jitter on a
    /// fresh plan does not make it blocked at once.
    double clear_margin;
    /// Curvature the GA should keep under, 1/m [4: a 0.25 m radius]; < 0:
    /// none. A penalty, not a veto, and dropped on the last attempt. Why:
    /// unlimited, a plan from a moving robot left along its heading and
    /// looped straight back (curvature 30-50 1/m, a near-cusp no robot
    /// follows at speed: it swings wide, and twice into a wall in the soak).
    double max_curvature;
} bs_plan_config;

/// One plan, ready to publish.
typedef struct bs_plan_out {
    gadpp_plan_result res;      ///< control points as the planner returned them
    int n_points;
    double x[BS_PLAN_MAX_POINTS];   ///< the flattened curve
    double y[BS_PLAN_MAX_POINTS];
    double length;              ///< of the polyline, metres
    double tol;                 ///< flattening tolerance used, metres
    double plan_ms;             ///< wall time inside gadpp_replan, all attempts
    int attempts;
    int planner_rc;             ///< last planner return code
    bs_exact_hit hit;           ///< why the last rejected attempt failed
    long evaluations;
} bs_plan_out;

typedef struct bs_planner {
    bs_plan_config cfg;
    gadpp_planner_config pcfg;
    gadpp_field static_field;   ///< the map's cells (static copy)
    gadpp_field field;          ///< static + dynamic, rebuilt per plan
    size_t ws_need;
    bs_exact_map *exact;        ///< not owned
    gadpp_plan_result prev;
    int have_prev;
    uint32_t n_plans;
    long n_exact_fail;          ///< attempts the exact check rejected
    long n_carved;              ///< obstacles the robot's start had to be carved out of
    long n_heading_free;        ///< plan requests made heading-free (robot standing)
    bs_obstacle filtered[BS_WORLD_MAX_TRACKS];  ///< the obstacles without patrol regions
    bs_m4link *m4;              ///< the planner on the emulated M4F (not owned), or NULL
} bs_planner;

/// Chromosome capacity of the M4F build (GADPP_PLAN_MAX_CTRL 256 there:
/// (256 - 1) / 3 - 1), which the host uses too when it plans through the M4,
/// so that both plan with the same config.
#define BS_M4_MAX_CONTROL_POINTS 84

/// Plans through the M4F link from now on (l not owned, must outlive p):
/// every planner call of bs_planner_run goes to the board, with the host's
/// planner as the fallback when the link fails (bs_m4link.h). Caps
/// max_control_points at BS_M4_MAX_CONTROL_POINTS for both.
void bs_planner_use_m4(bs_planner *p, bs_m4link *l);

/// Rasterises the map, sizes and checks the workspace. `exact` (not owned)
/// must outlive the planner. Returns 0, or -1 with the reason in err.
int bs_planner_init(bs_planner *p, const bs_plan_config *cfg, const gadpp_map *map,
                    bs_exact_map *exact, char *err, size_t errlen);

/// Below this speed (m/s, as the robot reports it) a plan starts in
/// whatever direction is best, not along the robot's heading: a
/// differential drive turns on the spot (robot/controller.c turns in place
/// when the path leaves more than its turn-in-place angle off its heading),
/// where a curve tied to the heading would start with a loop back (a
/// near-cusp of huge curvature).
#ifndef BS_TURN_IN_PLACE_SPEED
#define BS_TURN_IN_PLACE_SPEED 0.2
#endif

/// Plans from pose (the robot moving at `speed` m/s) to goal around the
/// obstacles (as the world has them now). Returns 0 with *out a plan that
/// passed the exact check, a negative GADPP_ERR_* from the planner, or
/// BS_PLAN_ERR_EXACT.
int bs_planner_run(bs_planner *p, gadpp_pose pose, double speed, gadpp_vec2 goal,
                   const bs_obstacle *obs, int n_obs, bs_plan_out *out);

/// The plan that was published becomes the warm start of the next one.
void bs_planner_adopt(bs_planner *p, const bs_plan_out *out);

/// Draws the obstacles into p->field for a robot at pose (exposed for the
/// tests and the checker). extra_m grows every obstacle. Returns 0 or an error.
int bs_planner_draw(bs_planner *p, gadpp_pose pose, gadpp_vec2 goal, const bs_obstacle *obs,
                    int n_obs, double motion_factor, double extra_m);

#endif /* BS_PLAN_H */
