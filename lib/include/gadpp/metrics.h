/*
 * metrics.h - how good a path is, each measure defined once for the whole
 * project (tools, benchmarks, base station and tests all call these).
 */
#ifndef GADPP_METRICS_H
#define GADPP_METRICS_H

#include "bezier.h"
#include "field.h"

/// Euclidean arc length in metres (gadpp_curve_length at rel_tol 1e-5).
gadpp_real gadpp_metric_length(const gadpp_curve *c);

/// The paper's grid length (section 4, Tables 2 and 7): walk the cells the
/// curve passes through in order, counting +1 for each step to a 4-neighbour
/// and +1.5 for each diagonal step; in cells (multiply by resolution for m).
gadpp_real gadpp_metric_grid_length(const gadpp_curve *c, const gadpp_field *f);

/// Smoothness as integrated squared curvature, integral of kappa^2 ds (1/m);
/// lower is smoother (0 for a straight line).
gadpp_real gadpp_metric_smoothness(const gadpp_curve *c);

/// Largest |curvature| along the curve (1/m), sampled densely per piece.
gadpp_real gadpp_metric_max_curvature(const gadpp_curve *c);

/// Smallest distance in metres from the curve to any cell with a `mask` bit
/// (the cells as squares, the grid's outside as blocked), looking no further
/// than `horizon` metres (returns `horizon` when nothing is closer).
gadpp_real gadpp_metric_min_clearance(const gadpp_curve *c, const gadpp_field *f,
                                      uint8_t mask, gadpp_real horizon);

/// Same measures for a polyline (for baselines such as A*): length in metres;
/// smoothness and grid length are not defined for it here.
gadpp_real gadpp_metric_polyline_length(const gadpp_vec2 *pts, int n);

#endif /* GADPP_METRICS_H */
