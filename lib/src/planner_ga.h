/*
 * planner_ga.h - the GA's pieces (chromosome, operators, roulette, the
 * paper's validation), private to the core: planner.c uses them, and the
 * unit tests (tests/unit/test_planner.c) and the QEMU vectors
 * (tests/vectors/vectors.c) test them on their own. Not installed; the
 * symbols keep the gadpp_ prefix because the archive exports them.
 */
#ifndef GADPP_PLANNER_GA_H
#define GADPP_PLANNER_GA_H

#include <stdint.h>
#include <gadpp/planner.h>
#include <gadpp/rng.h>

#ifdef __cplusplus
extern "C" {
#endif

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
/// least cfg->min_spacing apart, and the curve, flattened at a tolerance of
/// 5% of a cell, must touch no cell with a cfg->obstacle_mask or
/// GADPP_CELL_INFLATED bit (pass a field inflated by the robot radius plus
/// that tolerance when the radius matters). Returns a gadpp_invalid value,
/// or GADPP_ERR_INVAL for a bad config or a malformed curve. Reentrant.
int gadpp_plan_validate(const gadpp_planner_config *cfg, const gadpp_field *field,
                        const gadpp_curve *curve, const gadpp_vec2 *points, int n_points);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_PLANNER_GA_H */
