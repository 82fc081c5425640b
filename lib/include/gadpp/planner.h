/*
 * planner.h - GADPP: a genetic algorithm that chooses the control points of
 * a Bezier (or composite Bezier) path from start to goal (paper section
 * 3.2-3.3, Algorithm 1).
 *
 * No heap: the caller provides one workspace whose size comes from
 * gadpp_planner_workspace_size() (a documented formula in planner.c). Same
 * config, field and seed: the same result, bit for bit, on every platform.
 *
 * Two modes:
 *  - GADPP_MODE_PAPER: the paper's method as written (one Bezier curve whose
 *    control points are the chromosome's selected cells, ordered as the
 *    README and planner.c document).
 *  - GADPP_MODE_DEFAULT: the GA stays the optimiser, but it searches the
 *    control points of a composite Bezier path with a continuous tangent,
 *    guided so that spirals, U traps, rooms and mazes are solved.
 */
#ifndef GADPP_PLANNER_H
#define GADPP_PLANNER_H

#include <stddef.h>
#include <stdint.h>
#include "real.h"
#include "bezier.h"
#include "field.h"
#include "rng.h"

#ifdef __cplusplus
extern "C" {
#endif

/// GADPP_PLAN_MAX_CTRL, the most control points a result can hold
/// (composite curves included), comes from gadpp/config.h (through real.h):
/// the build chooses it, 2048 on the host and 256 for the Cortex-M4F, or
/// `make PLAN_MAX_CTRL=N`. A default-mode result uses 3 per selected cell,
/// plus 4; it is 8 bytes per point (float), and 2048 hold a route with ~680
/// turns (a 512 x 512 maze).

typedef enum gadpp_mode {
    GADPP_MODE_DEFAULT = 0,
    GADPP_MODE_PAPER = 1
} gadpp_mode;

/// Every parameter of the planner; a zero field means "use the default"
/// (given in brackets). Checked once by gadpp_planner_check_config().
typedef struct gadpp_planner_config {
    gadpp_mode mode;
    int population;            ///< P, chromosomes per generation, >= 2 [32]
    int generations;           ///< Z, generations at most, >= 0 [100]
    gadpp_real crossover;      ///< alpha, probability of one-point crossover per pair [0.8]
    gadpp_real mutation;       ///< beta, mutation probability per chromosome [paper 0.1, default 0.6]
    gadpp_real min_spacing;    ///< r, minimum distance between control points, metres [paper 2 cells, default 1 cell]
    uint32_t seed;             ///< random seed (0 is a valid seed)
    gadpp_real robot_radius;   ///< metres; obstacles are inflated by this [0]
    gadpp_real max_curvature;  ///< 1/m; 0 = unlimited [0]
    /// Selected cells per chromosome: paper mode [8], at most 61; default
    /// mode at most (GADPP_PLAN_MAX_CTRL-1)/3 - 1 (84 or 681), [0 = 84 on
    /// fields up to 65536 cells, the most allowed on larger ones].
    int max_control_points;
    long max_evaluations;      ///< fitness evaluations at most; 0 = unlimited
    /// Stop after this many generations without a gain of more than 0.1%
    /// in fitness [paper 20, default 14; a warm-started replan uses half,
    /// at least 7].
    int stall_generations;
    uint8_t obstacle_mask;     ///< cell bits that block [GADPP_CELL_OBSTACLE]
    /// Optional: polled once per generation; return non-zero to stop early
    /// (a time budget lives here, since the core has no clock).
    int (*should_stop)(void *ctx);
    void *stop_ctx;
    /// Default mode: open-list entries of the guide A* [cells/16, at least
    /// 256]; a plan fails with GADPP_ERR_NOSPC if the open list outgrows it
    /// (raise it, up to width*height, which can never run out).
    int open_list_max;
    /// Default mode: entries of the piece and projection caches (40 bytes
    /// each) [0 = what the guide A*'s memory leaves free, 256..4096]; a pure
    /// speed-up, results do not depend on it.
    int piece_cache;
} gadpp_planner_config;

/// A planned path and how it was found. The curve is ctrl[0..n_ctrl-1] with
/// the given degree (see gadpp_curve); ctrl[0] is the start, ctrl[n_ctrl-1]
/// the goal.
typedef struct gadpp_plan_result {
    gadpp_vec2 ctrl[GADPP_PLAN_MAX_CTRL];
    int n_ctrl;
    int degree;
    gadpp_real length;         ///< metres, the fitness denominator D
    gadpp_real fitness;        ///< 1/D as the GA ranked it (mode-dependent penalties included)
    int generations;           ///< generations run
    long evaluations;          ///< fitness evaluations made
    int valid;                 ///< 1 when the curve passed every constraint
} gadpp_plan_result;

/// Fills *cfg with the defaults of the given mode.
void gadpp_planner_default_config(gadpp_planner_config *cfg, gadpp_mode mode);

/// Returns 0 when cfg (after defaults) is usable, GADPP_ERR_INVAL otherwise.
int gadpp_planner_check_config(const gadpp_planner_config *cfg);

/// Workspace bytes needed to plan on a field of width x height cells.
/// Returns 0 when the config is invalid.
size_t gadpp_planner_workspace_size(const gadpp_planner_config *cfg, int width, int height);

/// Plans from start to goal (metres, in the field's frame) on `field`, which
/// is not modified (the inflated copy lives in the workspace). Returns 0 with
/// *out filled, GADPP_ERR_BLOCKED (start or goal in an inflated obstacle),
/// GADPP_ERR_RANGE, GADPP_ERR_NOSPC (workspace too small, or in default
/// mode the guide's open list outgrew open_list_max), GADPP_ERR_INVAL, or
/// GADPP_ERR_NOPATH (*out then holds the best invalid attempt, valid = 0;
/// in default mode also when the guide A* finds no route, or a route with
/// more turns than max_control_points can hold: *out is then the segment
/// start-goal).
/// Reentrant: all state is in the workspace.
int gadpp_plan(const gadpp_planner_config *cfg, const gadpp_field *field,
               gadpp_vec2 start, gadpp_vec2 goal,
               void *workspace, size_t workspace_len, gadpp_plan_result *out);

/// Plans again from the robot's current pose (position and heading: the new
/// path leaves along the heading, so the tangent stays continuous) on a
/// changed field, warm-started from `previous` (may be NULL). Budget and
/// errors as gadpp_plan.
int gadpp_replan(const gadpp_planner_config *cfg, const gadpp_field *field,
                 gadpp_pose pose, gadpp_vec2 goal, const gadpp_plan_result *previous,
                 void *workspace, size_t workspace_len, gadpp_plan_result *out);

/// The result as a gadpp_curve view (does not copy).
gadpp_curve gadpp_plan_curve(const gadpp_plan_result *r);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_PLANNER_H */
