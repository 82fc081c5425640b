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
 * the stack and is bounded by GADPP_BEZIER_MAX_POINTS (and, for flattening,
 * GADPP_BEZIER_FLATTEN_POOL).
 *
 * Bad input, for every function below: a piece with n outside
 * 1..GADPP_BEZIER_MAX_POINTS or a NULL pointer is a caller error. Functions
 * returning int return GADPP_ERR_INVAL for it (and for non-finite control
 * points or tolerances); functions returning a length return
 * (gadpp_real)GADPP_ERR_INVAL, which is negative and so never a length;
 * point evaluators return (0,0) and subdivide leaves its outputs untouched.
 * Parameters t (and u) are clamped to their range, and NaN counts as 0, so
 * no evaluator extrapolates beyond the convex hull of the control points.
 */
#ifndef GADPP_BEZIER_H
#define GADPP_BEZIER_H

#include "real.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Largest number of control points of one Bezier piece (degree + 1).
/// Stack use of the evaluators and of the quadrature is about
/// 2 * GADPP_BEZIER_MAX_POINTS * sizeof(gadpp_vec2); flattening needs more
/// (see GADPP_BEZIER_FLATTEN_POOL).
#ifndef GADPP_BEZIER_MAX_POINTS
#define GADPP_BEZIER_MAX_POINTS 64
#endif

/// Deepest midpoint subdivision gadpp_bezier_flatten goes to (2^depth
/// segments per piece at most; 1..32). A piece that is still not flat at
/// this depth is emitted as it is: that happens only for tolerances near the
/// rounding noise of gadpp_real at the curve's size.
#ifndef GADPP_BEZIER_FLATTEN_DEPTH
#define GADPP_BEZIER_FLATTEN_DEPTH 16
#endif

/// Control points of the polygons gadpp_bezier_flatten keeps: the current
/// subcurve and the subdivision's pending halves (at least 2 *
/// GADPP_BEZIER_MAX_POINTS). Its stack frame is about
/// GADPP_BEZIER_FLATTEN_POOL * sizeof(gadpp_vec2) + 4 *
/// GADPP_BEZIER_FLATTEN_DEPTH bytes (1.6 KiB for the defaults in float),
/// whatever the degree. A piece of n points keeps POOL / n - 1 halves; one
/// that needs more pending at once (never for n <= POOL / (FLATTEN_DEPTH +
/// 1), 11 by default, which covers the planner's cubics and its paper mode
/// up to 8 chosen cells) rebuilds the older ones from its control points
/// with the same operations, so the output is the same, only slower. Lower
/// it for a smaller stack, raise it for speed at high degree.
#ifndef GADPP_BEZIER_FLATTEN_POOL
#if GADPP_BEZIER_MAX_POINTS > 64
#define GADPP_BEZIER_FLATTEN_POOL (3 * GADPP_BEZIER_MAX_POINTS)
#else
#define GADPP_BEZIER_FLATTEN_POOL 192
#endif
#endif

/// Receives the points of a flattened curve one at a time. Return 0 to go on,
/// non-zero to stop the walk early (the walk then returns that value).
typedef int (*gadpp_point_sink)(void *ctx, gadpp_vec2 p);

/* ---- one Bezier piece: n control points p[0..n-1], degree n-1, 1 <= n <= MAX ---- */

/// Point at parameter t in [0,1] by de Casteljau (repeated linear interpolation).
gadpp_vec2 gadpp_bezier_eval(const gadpp_vec2 *p, int n, gadpp_real t);

/// Point at t in [0,1] in Bernstein form (equation 1), weights by ratio
/// recurrence: O(n) instead of O(n^2). Agrees with gadpp_bezier_eval and
/// with a long double reference to within 64 * GADPP_REAL_EPS times the
/// coordinates' size up to degree 63 (test_bezier measures about 30 eps in
/// float at degree 60, against 15 eps for de Casteljau).
gadpp_vec2 gadpp_bezier_eval_bernstein(const gadpp_vec2 *p, int n, gadpp_real t);

/// Derivative of the given order (1 or 2) with respect to t, at t in [0,1].
/// Order 0 is the point itself; other orders return (0,0).
gadpp_vec2 gadpp_bezier_derivative(const gadpp_vec2 *p, int n, gadpp_real t, int order);

/// Signed curvature (1/m, positive when turning left) at t in [0,1]:
/// cross(x', x'') / |x'|^3. Returns 0 for n <= 2 and where the first
/// derivative vanishes, i.e. |x'| is below the rounding noise of its own
/// computation (64 * GADPP_REAL_EPS * (n-1) * the control polygon's extent).
gadpp_real gadpp_bezier_curvature(const gadpp_vec2 *p, int n, gadpp_real t);

/// Splits the curve at t into two curves of the same degree (the paper's
/// subdivision is t = 1/2). left[0..n-1] runs p[0] -> x(t), right[0..n-1]
/// runs x(t) -> p[n-1]. left/right may not alias p.
void gadpp_bezier_subdivide(const gadpp_vec2 *p, int n, gadpp_real t,
                            gadpp_vec2 *left, gadpp_vec2 *right);

/// Walks a polyline that stays within `tol` metres of the curve (adaptive
/// midpoint subdivision, flatness of the control polygon as the test), from
/// p[0] to p[n-1] inclusive. `emit_first` = 0 skips p[0] (for joining pieces).
/// Returns 0, the sink's non-zero value, or GADPP_ERR_INVAL (tol <= 0 or not
/// finite, NULL sink, bad n, non-finite point).
///
/// The bound: a (sub)curve with control points b_0..b_m is emitted as the
/// chord b_0-b_m once every b_i lies within tol of that chord. The curve lies
/// in the convex hull of the b_i and distance to a segment is convex, so the
/// whole subcurve is within tol of its chord; and since the subcurve runs
/// from b_0 to b_m, every chord point is within tol of the curve too (the
/// Hausdorff distance between curve and polyline is <= tol). n = 1 emits
/// p[0] (if emit_first) and nothing else.
int gadpp_bezier_flatten(const gadpp_vec2 *p, int n, gadpp_real tol,
                         int emit_first, gadpp_point_sink sink, void *ctx);

/// Arc length (equation 4) by adaptive Gauss-Legendre quadrature of |x'(t)|,
/// to a relative accuracy of about `rel_tol` (0 = 1e-4; values below
/// 16 * GADPP_REAL_EPS are raised to it). Metres; (gadpp_real)GADPP_ERR_INVAL
/// for a bad n, a non-finite point or a negative/NaN rel_tol.
gadpp_real gadpp_bezier_length(const gadpp_vec2 *p, int n, gadpp_real rel_tol);

/// Integrand of gadpp_bezier_integrate: gets x'(t) and x''(t) of the piece
/// (x'' is (0,0) when only order 1 was asked for).
typedef gadpp_real (*gadpp_bezier_integrand)(void *ctx, gadpp_vec2 d1, gadpp_vec2 d2);

/// Integral over t in [0,1] of f(x'(t), x''(t)) by adaptive Gauss-Legendre
/// quadrature (5 points per interval, an interval is split until its two
/// halves agree with it to rel_tol times the whole integral). `order` is 1
/// when f needs only x', 2 when it needs x'' too. Used for arc length and for
/// integrated squared curvature (metrics.h). Returns the integral, or
/// (gadpp_real)GADPP_ERR_INVAL for bad arguments as gadpp_bezier_length.
/// The derivatives come from the hodograph in Bernstein form (O(n) per
/// point), so high degrees cost little more than cubics.
gadpp_real gadpp_bezier_integrate(const gadpp_vec2 *p, int n, int order,
                                  gadpp_bezier_integrand f, void *ctx,
                                  gadpp_real rel_tol);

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

/// Number of pieces (>= 1), or GADPP_ERR_INVAL when the shape is
/// inconsistent (NULL c or ctrl, degree < 1, degree + 1 >
/// GADPP_BEZIER_MAX_POINTS, n_ctrl < degree + 1, (n_ctrl-1) % degree != 0,
/// or a non-finite control point). Every gadpp_curve_* function below checks
/// this first and fails the same way (points: (0,0); lengths: negative).
int gadpp_curve_pieces(const gadpp_curve *c);

/// Point at u in [0, pieces] (clamped): piece floor(u) at local parameter
/// u - floor(u); u = pieces is the last point.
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

#ifdef __cplusplus
}
#endif

#endif /* GADPP_BEZIER_H */
