/*
 * bezier.h - Bezier curves of any degree the planner needs, and composite
 * (piecewise) Bezier curves.
 *
 * Paper section 3.1: a curve with control points x_0..x_n is
 *   x(t) = sum_k x_k C(n,k) t^k (1-t)^(n-k)          (equation 1-2)
 * evaluated here both in Bernstein form and by de Casteljau's construction.
 * The paper's curves can have dozens of control points, so nothing here forms
 * a binomial coefficient as an integer: Bernstein weights are built by a
 * ratio recurrence in gadpp_real, and stay accurate at degree 40 and beyond.
 *
 * All functions are reentrant and allocate nothing; scratch space lives on
 * the stack and is bounded by GADPP_BEZIER_MAX_POINTS.
 */
#ifndef GADPP_BEZIER_H
#define GADPP_BEZIER_H

#include "real.h"

/// Largest number of control points of one Bezier piece (degree + 1).
/// Stack use of the evaluators is about 2 * GADPP_BEZIER_MAX_POINTS * sizeof(gadpp_vec2).
#ifndef GADPP_BEZIER_MAX_POINTS
#define GADPP_BEZIER_MAX_POINTS 64
#endif

/// Receives the points of a flattened curve one at a time. Return 0 to go on,
/// non-zero to stop the walk early (the walk then returns that value).
typedef int (*gadpp_point_sink)(void *ctx, gadpp_vec2 p);

/* ---- one Bezier piece: n control points p[0..n-1], degree n-1, 1 <= n <= MAX ---- */

/// Point at parameter t in [0,1] by de Casteljau (repeated linear interpolation).
gadpp_vec2 gadpp_bezier_eval(const gadpp_vec2 *p, int n, gadpp_real t);

/// Point at t in [0,1] in Bernstein form (equation 1), weights by ratio recurrence.
gadpp_vec2 gadpp_bezier_eval_bernstein(const gadpp_vec2 *p, int n, gadpp_real t);

/// Derivative of the given order (1 or 2) with respect to t, at t in [0,1].
/// Order 0 is the point itself; other orders return (0,0).
gadpp_vec2 gadpp_bezier_derivative(const gadpp_vec2 *p, int n, gadpp_real t, int order);

/// Signed curvature (1/m, positive when turning left) at t in [0,1].
/// Returns 0 where the first derivative vanishes (a degenerate point).
gadpp_real gadpp_bezier_curvature(const gadpp_vec2 *p, int n, gadpp_real t);

/// Splits the curve at t into two curves of the same degree (the paper's
/// subdivision is t = 1/2). left[0..n-1] runs p[0] -> x(t), right[0..n-1]
/// runs x(t) -> p[n-1]. left/right may not alias p.
void gadpp_bezier_subdivide(const gadpp_vec2 *p, int n, gadpp_real t,
                            gadpp_vec2 *left, gadpp_vec2 *right);

/// Walks a polyline that stays within `tol` metres of the curve (adaptive
/// midpoint subdivision, flatness of the control polygon as the test), from
/// p[0] to p[n-1] inclusive. `emit_first` = 0 skips p[0] (for joining pieces).
/// Returns 0, the sink's non-zero value, or GADPP_ERR_INVAL.
int gadpp_bezier_flatten(const gadpp_vec2 *p, int n, gadpp_real tol,
                         int emit_first, gadpp_point_sink sink, void *ctx);

/// Arc length (equation 4) by adaptive Gauss-Legendre quadrature of |x'(t)|,
/// to a relative accuracy of about `rel_tol` (0 = 1e-4).
gadpp_real gadpp_bezier_length(const gadpp_vec2 *p, int n, gadpp_real rel_tol);

/* ---- composite curves ---- */

/// A composite Bezier curve: `pieces` pieces of the same degree d >= 1 stored
/// in one array of n_ctrl = pieces * d + 1 points; piece k uses ctrl[k*d .. k*d+d],
/// so consecutive pieces share their joint point. A single Bezier curve of n
/// points is { ctrl, n, n - 1 }. The struct does not own ctrl.
typedef struct gadpp_curve {
    const gadpp_vec2 *ctrl;
    int n_ctrl;
    int degree;
} gadpp_curve;

/// Number of pieces, or GADPP_ERR_INVAL when the shape is inconsistent
/// (degree < 1, degree + 1 > GADPP_BEZIER_MAX_POINTS, (n_ctrl-1) % degree != 0,
/// or a non-finite control point).
int gadpp_curve_pieces(const gadpp_curve *c);

/// Point at u in [0, pieces]: piece floor(u) at local parameter u - floor(u).
gadpp_vec2 gadpp_curve_eval(const gadpp_curve *c, gadpp_real u);

/// Flattens every piece in order into one polyline within `tol` of the curve
/// (the joints are emitted once). Returns as gadpp_bezier_flatten.
int gadpp_curve_flatten(const gadpp_curve *c, gadpp_real tol,
                        gadpp_point_sink sink, void *ctx);

/// Flattens into a caller buffer. Returns the number of points written, or
/// GADPP_ERR_NOSPC when more than `cap` points are needed (out is then partial).
int gadpp_curve_flatten_to(const gadpp_curve *c, gadpp_real tol,
                           gadpp_vec2 *out, int cap);

/// Arc length of the whole curve (sum of the pieces' gadpp_bezier_length).
gadpp_real gadpp_curve_length(const gadpp_curve *c, gadpp_real rel_tol);

#endif /* GADPP_BEZIER_H */
