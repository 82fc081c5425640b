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

/// Most control points a result can hold (composite curves included); a
/// default-mode result uses 3 per selected cell, plus 4. A result is 8 bytes
/// per point (float), so the default is 256 on ARM targets and 2048
/// elsewhere, which holds a route with ~680 turns (a 512 x 512 maze). Define
/// it the same for the library and its users.
#ifndef GADPP_PLAN_MAX_CTRL
#if defined(__arm__) || defined(__thumb__) || defined(__ARM_ARCH)
#define GADPP_PLAN_MAX_CTRL 256
#else
#define GADPP_PLAN_MAX_CTRL 2048
#endif
#endif

/// Clearance contract of a valid plan, for a robot of radius r (r = 0
/// included): the curve keeps at least r + GADPP_PLAN_TOL_CELLS cells from
/// every obstacle square and the grid's edge, by the exact Euclidean
/// distance, so any flattening of it at a tolerance of at most this many
/// cells (gadpp_curve_flatten) keeps r. Straight parts and positions are
/// judged exactly; curved parts with 2 x this of margin (planner.c).
#define GADPP_PLAN_TOL_CELLS GADPP_REAL(0.004)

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
    gadpp_real robot_radius;   ///< metres; the path keeps this exact clearance (GADPP_PLAN_TOL_CELLS) [0]
    gadpp_real max_curvature;  ///< 1/m; 0 = unlimited [0]
    /// Selected cells per chromosome: paper mode [8], at most 61; default
    /// mode at most (GADPP_PLAN_MAX_CTRL-1)/3 - 1 (84 or 681), [0 = 84 on
    /// fields up to 65536 cells, the most allowed on larger ones].
    int max_control_points;
    long max_evaluations;      ///< fitness evaluations at most; 0 = unlimited
    /// Stop after this many generations without a gain of more than 0.1%
    /// in fitness [20; a warm-started replan uses half, at least 10].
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

/* ---- the GA's pieces, public so that they can be tested on their own ---- */

/// A chromosome: the paper's binary string over the field's cells (one gene
/// per cell, row-major index), stored as the sorted list of the cells whose
/// gene is 1. A field has tens of thousands of cells and a path a few dozen
/// control points, so the list costs O(control points) to copy, cross and
/// decode instead of O(cells). genes[0..n-1] is strictly increasing; cap is
/// the room in genes. The struct does not own genes.
typedef struct gadpp_chrom {
    int32_t *genes;
    int n;
    int cap;
} gadpp_chrom;

/// 1 when the gene of `cell` is 1 (binary search), else 0.
int gadpp_chrom_has(const gadpp_chrom *c, int32_t cell);

/// Bit-flip mutation of one gene: removes `cell` when selected, adds it
/// otherwise. Returns 1 (added), 0 (removed), GADPP_ERR_NOSPC (full; c is
/// unchanged) or GADPP_ERR_INVAL (cell < 0).
int gadpp_chrom_flip(gadpp_chrom *c, int32_t cell);

/// One-point crossover at cell index j (paper section 3.3): child1 takes the
/// genes of cells < j from a and those >= j from b; child2 the other way
/// round. Children must not alias the parents. Returns 0, or GADPP_ERR_NOSPC
/// when a child would exceed its cap (the children are then unusable).
int gadpp_chrom_crossover(const gadpp_chrom *a, const gadpp_chrom *b, int32_t j,
                          gadpp_chrom *child1, gadpp_chrom *child2);

/// Copies src into dst. Returns 0 or GADPP_ERR_NOSPC.
int gadpp_chrom_copy(gadpp_chrom *dst, const gadpp_chrom *src);

/// 1 when both hold the same genes.
int gadpp_chrom_equal(const gadpp_chrom *a, const gadpp_chrom *b);

/// Roulette-wheel selection (equation 6): returns i with probability
/// fitness[i] / sum(fitness), so over n spins chromosome i is drawn
/// fitness[i] / mean(fitness) times on average (equation 7, the expected
/// count). Negative or NaN fitness counts as 0; when every fitness is 0 the
/// draw is uniform. The sum runs in index order, so the draw is the same on
/// every platform. Returns -1 for n < 1.
int gadpp_roulette(const gadpp_real *fitness, int n, gadpp_rng *rng);

/// Why gadpp_plan_validate rejects a structure (paper Fig. 5).
enum gadpp_invalid {
    GADPP_VALID = 0,
    GADPP_INVALID_OBSTACLE = 1, ///< 'Obstacles': a control point on a blocked cell (gene -1)
    GADPP_INVALID_SPACING = 2,  ///< 'Distance threshold': two control points closer than r
    GADPP_INVALID_PATH = 3,     ///< 'Valid path': the curve meets a blocked cell
    GADPP_INVALID_CURVATURE = 4 ///< |curvature| above cfg->max_curvature somewhere
};

/// The paper's three validation sub-processes (and the curvature limit) for
/// a curve whose chosen control points are points[0..n_points-1]: each must
/// lie on a cell without a cfg->obstacle_mask bit, every pair must be at
/// least cfg->min_spacing apart, and the curve, flattened at
/// GADPP_PLAN_TOL_CELLS of a cell, must keep cfg->robot_radius plus twice
/// that tolerance, chord by chord, from every square of a cell with a
/// cfg->obstacle_mask or GADPP_CELL_INFLATED bit and from the grid's edge,
/// by the exact clearance (gadpp_field_segment_clear): so a curve called
/// valid keeps the radius plus one tolerance. Returns a gadpp_invalid value,
/// or GADPP_ERR_INVAL for a bad config or a malformed curve. Reentrant.
int gadpp_plan_validate(const gadpp_planner_config *cfg, const gadpp_field *field,
                        const gadpp_curve *curve, const gadpp_vec2 *points, int n_points);

#endif /* GADPP_PLANNER_H */
