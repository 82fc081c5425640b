/*
 * metrics.h - how good a path is, each measure defined once for the whole
 * project (tools, benchmarks, base station and tests all call these).
 *
 * Common rules: all functions are reentrant, allocate nothing and read the
 * field only through its documented struct fields (no call into field.c).
 * A malformed curve (see gadpp_curve_pieces), a NULL or malformed field
 * (size < 1, resolution <= 0 or not finite, non-finite origin, NULL cells
 * where cells are read) or a bad argument returns (gadpp_real)GADPP_ERR_INVAL,
 * which is negative and so never a valid measure.
 */
#ifndef GADPP_METRICS_H
#define GADPP_METRICS_H

#include "bezier.h"
#include "field.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Euclidean arc length in metres (gadpp_curve_length at rel_tol 1e-5).
gadpp_real gadpp_metric_length(const gadpp_curve *c);

/// The paper's grid length (section 4, Tables 2 and 7): walk the cells the
/// curve passes through in order, counting +1 for each step to a 4-neighbour
/// and +1.5 for each diagonal step; in cells (multiply by resolution for m).
///
/// Definition used here, so that the count does not depend on how the curve
/// is sampled: the curve is flattened within resolution/16 and every segment
/// is walked exactly through the cells it crosses (a supercover walk; a
/// segment through a cell corner takes the diagonal step). Where that walk
/// goes A -> B -> C with A and C diagonal neighbours (the curve clips the
/// corner of B), the two 4-steps count as the one diagonal move the paper's
/// 8-connected robot makes: 1.5, not 2. Cells outside the grid are counted
/// like any other (only origin and resolution are used). A curve that stays
/// in one cell has grid length 0; a horizontal run across n+1 cells is n, a
/// 45-degree run across n+1 diagonal cells is 1.5 n. INVAL also when the
/// curve reaches more than 2^30 cells from the origin.
gadpp_real gadpp_metric_grid_length(const gadpp_curve *c, const gadpp_field *f);

/// Smoothness as integrated squared curvature, integral of kappa^2 ds (1/m);
/// lower is smoother (0 for a straight line). Each piece is integrated by
/// gadpp_bezier_integrate (rel_tol 1e-4) as kappa^2 |x'(t)| dt; points where
/// x' vanishes contribute 0 as in gadpp_bezier_curvature. Kinks at joints
/// between pieces are not counted (their curvature is a delta, not a
/// function): the planner's composite curves are C1 at their joints. Near a
/// cusp (x' almost 0 but above that threshold) the integral is huge and
/// ill-conditioned in float; treat values beyond ~1e4 as "has a cusp".
gadpp_real gadpp_metric_smoothness(const gadpp_curve *c);

/// Largest |curvature| along the curve (1/m), sampled densely per piece:
/// 16 * degree + 16 uniform samples of t, then a golden-section refinement
/// around the largest sample. Pieces of degree 1 have curvature 0.
gadpp_real gadpp_metric_max_curvature(const gadpp_curve *c);

/// Smallest distance in metres from the curve to any cell with a `mask` bit
/// (the cells as squares, the grid's outside as blocked), looking no further
/// than `horizon` metres (returns `horizon` when nothing is closer; 0 when
/// the curve touches a blocked cell or leaves the grid). horizon < 0 or NaN
/// is INVAL.
///
/// Accuracy: the curve is flattened within e = resolution/64 and points are
/// taken along the polyline; at each one the distance to the blocked squares
/// is exact (rings of cells searched outwards). The distance is 1-Lipschitz
/// along the polyline, so after a point at distance d, with `best` the
/// smallest so far, the next one is taken d - best + 2h further on
/// (h = resolution/32): nothing in between can be below best - h. Hence
///   true - resolution/64 <= result <= true + 3 * resolution/64
/// (the flattening error, plus h); points are resolution/16 apart where the
/// curve runs closest to obstacles and far sparser in open space.
gadpp_real gadpp_metric_min_clearance(const gadpp_curve *c, const gadpp_field *f,
                                      uint8_t mask, gadpp_real horizon);

/// Same measures for a polyline (for baselines such as A*): length in metres
/// (0 for n <= 1; INVAL for n < 0, NULL pts with n > 0 or a non-finite
/// point); smoothness and grid length are not defined for it here.
gadpp_real gadpp_metric_polyline_length(const gadpp_vec2 *pts, int n);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_METRICS_H */
