/*
 * bezier.c - Bezier pieces and composite curves (paper section 3.1).
 *
 * Two evaluators on purpose: de Casteljau (O(n^2), only convex combinations,
 * the reference) and the Bernstein form (O(n)), which the quadrature uses on
 * the hodograph because arc length is needed for thousands of curves per
 * plan. Both avoid integer binomials: C(60,30) ~ 1.2e17 does not fit a
 * 32-bit int, and in float its rounding would swamp the weights, so the
 * weights are grown term by term from s^n with the exact ratio
 * (n-k)/(k+1) * t/s, from whichever end keeps t/s <= 1 (no overflow, and
 * the first weight s^n >= 2^-(n-1) is far from underflow).
 */
#include <stdint.h>
#include <gadpp/bezier.h>
#include "util.h"
#include "bezier_flat.h"

#define MAXP GADPP_BEZIER_MAX_POINTS
#define INVAL_REAL ((gadpp_real)GADPP_ERR_INVAL)

static int valid_n(int n) { return n >= 1 && n <= MAXP; }

static int points_finite(const gadpp_vec2 *p, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!gadpp_vec2_finite(p[i]))
            return 0;
    return 1;
}

/* NaN fails both comparisons and becomes 0, as the header promises. */
static gadpp_real clamp01(gadpp_real t)
{
    if (!(t > GADPP_REAL(0.0)))
        return GADPP_REAL(0.0);
    return t > GADPP_REAL(1.0) ? GADPP_REAL(1.0) : t;
}

/* x^k by squaring: log2(k) roundings instead of k. */
static gadpp_real pow_int(gadpp_real x, int k)
{
    gadpp_real r = GADPP_REAL(1.0);
    while (k > 0) {
        if (k & 1)
            r *= x;
        x *= x;
        k >>= 1;
    }
    return r;
}

/* Runs de Casteljau on w[0..n-1] in place until `keep` points are left. */
static void decasteljau_reduce(gadpp_vec2 *w, int n, gadpp_real t, int keep)
{
    gadpp_real s = GADPP_REAL(1.0) - t;
    int k, i;
    for (k = n - 1; k >= keep; k--)
        for (i = 0; i < k; i++) {
            w[i].x = s * w[i].x + t * w[i + 1].x;
            w[i].y = s * w[i].y + t * w[i + 1].y;
        }
}

gadpp_vec2 gadpp_bezier_eval(const gadpp_vec2 *p, int n, gadpp_real t)
{
    gadpp_vec2 w[MAXP];
    if (!p || !valid_n(n))
        return gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    gadpp_memcpy(w, p, (size_t)n * sizeof w[0]);
    decasteljau_reduce(w, n, clamp01(t), 1);
    return w[0];
}

gadpp_vec2 gadpp_bezier_eval_bernstein(const gadpp_vec2 *p, int n, gadpp_real t)
{
    gadpp_vec2 acc;
    gadpp_real s, r, w;
    int m, k;
    if (!p || !valid_n(n))
        return gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    t = clamp01(t);
    s = GADPP_REAL(1.0) - t;
    m = n - 1;
    /* Bernstein weights are unimodal in k, and each branch starts from the
     * end whose weight is at least 2^-m, so a weight that underflows on the
     * way is past the peak and truly negligible. */
    if (t <= GADPP_REAL(0.5)) {
        r = t / s;
        w = pow_int(s, m);
        acc = gadpp_v2_scale(p[0], w);
        for (k = 0; k < m; k++) {
            w *= (gadpp_real)(m - k) / (gadpp_real)(k + 1) * r;
            acc.x += w * p[k + 1].x;
            acc.y += w * p[k + 1].y;
        }
    } else {
        r = s / t;
        w = pow_int(t, m);
        acc = gadpp_v2_scale(p[m], w);
        for (k = m; k > 0; k--) {
            w *= (gadpp_real)k / (gadpp_real)(m - k + 1) * r;
            acc.x += w * p[k - 1].x;
            acc.y += w * p[k - 1].y;
        }
    }
    return acc;
}

/* Derivatives from the last levels of de Casteljau: with q the points left
 * after n-1-r levels, x^(r)(t) = (n-1)!/(n-1-r)! * (r-th forward difference
 * of q). Differences of nearby points are what float handles worst, and
 * these points are as close to each other as the construction gets. */
gadpp_vec2 gadpp_bezier_derivative(const gadpp_vec2 *p, int n, gadpp_real t, int order)
{
    gadpp_vec2 w[MAXP];
    gadpp_real m = (gadpp_real)(n - 1);
    if (!p || !valid_n(n))
        return gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    if (order == 0)
        return gadpp_bezier_eval(p, n, t);
    if ((order != 1 && order != 2) || n <= order)
        return gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    gadpp_memcpy(w, p, (size_t)n * sizeof w[0]);
    decasteljau_reduce(w, n, clamp01(t), order + 1);
    if (order == 1)
        return gadpp_v2_scale(gadpp_v2_sub(w[1], w[0]), m);
    return gadpp_v2(m * (m - GADPP_REAL(1.0)) * (w[2].x - GADPP_REAL(2.0) * w[1].x + w[0].x),
                    m * (m - GADPP_REAL(1.0)) * (w[2].y - GADPP_REAL(2.0) * w[1].y + w[0].y));
}


gadpp_real gadpp_bezier_curvature(const gadpp_vec2 *p, int n, gadpp_real t)
{
    gadpp_vec2 w[MAXP], d1, d2;
    gadpp_real m, s, speed;
    if (!p || !valid_n(n) || n <= 2)
        return GADPP_REAL(0.0);
    t = clamp01(t);
    s = GADPP_REAL(1.0) - t;
    m = (gadpp_real)(n - 1);
    gadpp_memcpy(w, p, (size_t)n * sizeof w[0]);
    decasteljau_reduce(w, n, t, 3);
    d2 = gadpp_v2(m * (m - GADPP_REAL(1.0)) * (w[2].x - GADPP_REAL(2.0) * w[1].x + w[0].x),
                  m * (m - GADPP_REAL(1.0)) * (w[2].y - GADPP_REAL(2.0) * w[1].y + w[0].y));
    /* One more level gives the two points whose difference is x'. */
    d1 = gadpp_v2(m * ((s * w[1].x + t * w[2].x) - (s * w[0].x + t * w[1].x)),
                  m * ((s * w[1].y + t * w[2].y) - (s * w[0].y + t * w[1].y)));
    speed = gadpp_v2_len(d1);
    if (!(speed > gadpp_degenerate_speed(p, n)))
        return GADPP_REAL(0.0);
    return gadpp_v2_cross(d1, d2) / (speed * speed * speed);
}

void gadpp_bezier_subdivide(const gadpp_vec2 *p, int n, gadpp_real t,
                            gadpp_vec2 *left, gadpp_vec2 *right)
{
    gadpp_real s;
    int k, i;
    if (!p || !left || !right || !valid_n(n))
        return;
    t = clamp01(t);
    s = GADPP_REAL(1.0) - t;
    /* right doubles as the work array: after level k its entry n-1-k holds
     * the last point of that level, which later levels no longer touch. */
    gadpp_memcpy(right, p, (size_t)n * sizeof right[0]);
    for (k = 0; k < n; k++) {
        left[k] = right[0];
        for (i = 0; i < n - 1 - k; i++) {
            right[i].x = s * right[i].x + t * right[i + 1].x;
            right[i].y = s * right[i].y + t * right[i + 1].y;
        }
    }
}

/* The paper's t = 1/2 step: w becomes the right half in place and the left
 * half goes to `left`; (a+b)/2 is exact up to one rounding, like the
 * paper's midpoints. Level k of de Casteljau's construction overwrites
 * level k-1 from the front, each point still read before it is replaced,
 * and its first point is the left half's k-th. */
static void split_half(gadpp_vec2 *w, gadpp_vec2 *left, int n)
{
    int k, i;
    left[0] = w[0];
    for (k = 1; k < n; k++) {
        for (i = 0; i < n - k; i++) {
            w[i].x = GADPP_REAL(0.5) * (w[i].x + w[i + 1].x);
            w[i].y = GADPP_REAL(0.5) * (w[i].y + w[i + 1].y);
        }
        left[k] = w[0];
    }
}

/* One half of split_half, in place and bit for bit the same: every point
 * of either half is the same (a+b)/2 of the same two points of the level
 * before (a+b = b+a exactly), only stored where the other half's points
 * would have gone. The left half runs each level from the end, so that
 * w[i-1] is still the previous level's when w[i] is computed. Only the
 * replay needs the left half in place. */
static void half_in_place(gadpp_vec2 *w, int n, int right)
{
    int k, i;
    for (k = 1; k < n; k++) {
        if (right) {
            for (i = 0; i < n - k; i++) {
                w[i].x = GADPP_REAL(0.5) * (w[i].x + w[i + 1].x);
                w[i].y = GADPP_REAL(0.5) * (w[i].y + w[i + 1].y);
            }
        } else {
            for (i = n - 1; i >= k; i--) {
                w[i].x = GADPP_REAL(0.5) * (w[i - 1].x + w[i].x);
                w[i].y = GADPP_REAL(0.5) * (w[i - 1].y + w[i].y);
            }
        }
    }
}

/* Every interior control point within sqrt(tol2) of the chord b0-b[n-1]
 * (see the bound in bezier.h). Squared, and the perpendicular case
 * multiplied out, so the test costs no sqrt and no division. */
static int polygon_flat(const gadpp_vec2 *b, int n, gadpp_real tol2)
{
    gadpp_vec2 a = b[0], v = gadpp_v2_sub(b[n - 1], b[0]);
    gadpp_real len2 = gadpp_v2_dot(v, v);
    int i;
    for (i = 1; i < n - 1; i++) {
        gadpp_vec2 w = gadpp_v2_sub(b[i], a);
        gadpp_real proj = gadpp_v2_dot(w, v);
        gadpp_real d2;
        if (proj <= GADPP_REAL(0.0)) {
            d2 = gadpp_v2_dot(w, w);
        } else if (proj >= len2) {
            gadpp_vec2 e = gadpp_v2_sub(b[i], b[n - 1]);
            d2 = gadpp_v2_dot(e, e);
        } else {
            gadpp_real c = gadpp_v2_cross(w, v);
            if (c * c > tol2 * len2)
                return 0;
            continue;
        }
        if (d2 > tol2)
            return 0;
    }
    return 1;
}

#if GADPP_BEZIER_FLATTEN_DEPTH < 1 || GADPP_BEZIER_FLATTEN_DEPTH > 32
#error "GADPP_BEZIER_FLATTEN_DEPTH must be 1..32: a subcurve's path is one 32-bit word"
#endif
#if GADPP_BEZIER_FLATTEN_POOL < 2 * GADPP_BEZIER_MAX_POINTS
#error "GADPP_BEZIER_FLATTEN_POOL must hold two pieces of GADPP_BEZIER_MAX_POINTS"
#endif
#define FLAT_DEPTH GADPP_BEZIER_FLATTEN_DEPTH
#define FLAT_POOL GADPP_BEZIER_FLATTEN_POOL

/* Rebuilds the pending right half of split depth-1 from the piece p, with
 * the halvings the walk made to reach it, so that it is the walk's own
 * polygon bit for bit. The way there is read off the stack: the entries
 * still pending below it are exactly the splits where the walk went left
 * (their right halves wait), and at every other level it went right. */
static void replay(const gadpp_vec2 *p, int n, const int *sdepth, int below, int depth,
                   gadpp_vec2 *w)
{
    uint_least32_t left = 0;
    int k;
    for (k = 0; k < below; k++)
        left |= ((uint_least32_t)1) << (sdepth[k] - 1);
    gadpp_memcpy(w, p, (size_t)n * sizeof w[0]);
    for (k = 0; k < depth - 1; k++)
        half_in_place(w, n, !((left >> k) & 1u));
    half_in_place(w, n, 1);
}

int gadpp_bezier_flatten(const gadpp_vec2 *p, int n, gadpp_real tol,
                         int emit_first, gadpp_point_sink sink, void *ctx)
{
    return gadpp_bezier_flatten_pruned(p, n, tol, emit_first, sink, 0, ctx);
}

int gadpp_bezier_flatten_pruned(const gadpp_vec2 *p, int n, gadpp_real tol, int emit_first,
                                gadpp_point_sink sink, gadpp_subcurve_skip skip, void *ctx)
{
    gadpp_vec2 pool[FLAT_POOL];
    int sdepth[FLAT_DEPTH];
    gadpp_vec2 *cur = pool, *pool_end;
    gadpp_real tol2;
    int top = 0, lost = 0, depth = 0, slots, rc;

    if (!p || !sink || !valid_n(n) || !gadpp_isfinite(tol) || !(tol > GADPP_REAL(0.0)) ||
        !points_finite(p, n))
        return GADPP_ERR_INVAL;
    if (emit_first && (rc = sink(ctx, p[0])) != 0)
        return rc;
    if (n == 1)
        return 0;
    tol2 = tol * tol;
    /* Depth-first over the subdivision tree, left half first, so points
     * come out in curve order; each pending right half (at most one per
     * level) is pushed with its depth. The pool is a ring of `slots`
     * polygons: the current one, and just behind it the most recent
     * pushes, entries lost..top-1, which are popped soon and often. A
     * split leaves the right half where it is (the push) and writes the
     * left half into the next slot, and a pop steps back onto its entry,
     * so nothing is copied. An older entry, whose slot a later split
     * took, is rebuilt from p when popped (replay). That costs `depth`
     * halvings, and happens only with `slots` - 1 halves pending at once:
     * never for pieces of up to FLAT_POOL / (FLAT_DEPTH + 1) points. */
    slots = FLAT_POOL / n;
    pool_end = pool + slots * n;
    gadpp_memcpy(cur, p, (size_t)n * sizeof cur[0]);
    for (;;) {
        int leaf = depth >= FLAT_DEPTH || polygon_flat(cur, n, tol2);
        /* A subcurve the caller skips is done as a leaf is, without its
         * points: the walk and its pending halves stay as they were. */
        if (leaf || (skip && skip(ctx, cur, n))) {
            if (leaf && (rc = sink(ctx, cur[n - 1])) != 0)
                return rc;
            if (top == 0)
                return 0;
            top--;
            depth = sdepth[top];
            if (top >= lost) {
                if (cur == pool)
                    cur = pool_end;
                cur -= n;
            } else {
                lost = top;
                replay(p, n, sdepth, top, depth, cur);
            }
        } else {
            gadpp_vec2 *next = cur + n == pool_end ? pool : cur + n;
            if (top - lost == slots - 1)
                lost++;
            split_half(cur, next, n);
            cur = next;
            sdepth[top++] = ++depth;
        }
    }
}

/* ---- quadrature ---- */

/* The derivatives of a piece in Bernstein form with the binomials folded
 * into the coefficients: a[k] = C(m,k) * (k-th hodograph point). */
typedef struct hodograph {
    int m1, m2;             /* degrees of x' and x'' (-1: identically 0) */
    gadpp_vec2 a1[MAXP];
    gadpp_vec2 a2[MAXP];
} hodograph;

static void scale_by_binomials(gadpp_vec2 *a, int m)
{
    gadpp_real c = GADPP_REAL(1.0);
    int k;
    for (k = 0; k <= m; k++) {
        a[k] = gadpp_v2_scale(a[k], c);
        c = c * (gadpp_real)(m - k) / (gadpp_real)(k + 1);
    }
}

static void hodograph_init(hodograph *h, const gadpp_vec2 *p, int n, int order)
{
    gadpp_real d = (gadpp_real)(n - 1);
    int i;
    h->m1 = n - 2;
    h->m2 = order >= 2 ? n - 3 : -1;
    for (i = 0; i + 1 < n; i++)
        h->a1[i] = gadpp_v2_scale(gadpp_v2_sub(p[i + 1], p[i]), d);
    for (i = 0; i <= h->m2; i++)
        h->a2[i] = gadpp_v2_scale(gadpp_v2_sub(h->a1[i + 1], h->a1[i]), d - GADPP_REAL(1.0));
    if (h->m1 >= 0)
        scale_by_binomials(h->a1, h->m1);
    if (h->m2 >= 0)
        scale_by_binomials(h->a2, h->m2);
}

/* sum a[k] t^k s^(m-k) by Horner in r = t/s or s/t, whichever is <= 1. */
static gadpp_vec2 bernstein_horner(const gadpp_vec2 *a, int m, gadpp_real t)
{
    gadpp_real s = GADPP_REAL(1.0) - t, r, f;
    gadpp_vec2 acc;
    int k;
    if (m < 0)
        return gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    if (t <= GADPP_REAL(0.5)) {
        r = t / s;
        acc = a[m];
        for (k = m - 1; k >= 0; k--) {
            acc.x = acc.x * r + a[k].x;
            acc.y = acc.y * r + a[k].y;
        }
        f = pow_int(s, m);
    } else {
        r = s / t;
        acc = a[0];
        for (k = 1; k <= m; k++) {
            acc.x = acc.x * r + a[k].x;
            acc.y = acc.y * r + a[k].y;
        }
        f = pow_int(t, m);
    }
    return gadpp_v2_scale(acc, f);
}

/* 5-point Gauss-Legendre: exact for degree 9, so a cubic's |x'| (a square
 * root of a quartic) converges in a few splits. */
static const gadpp_real gl_x[5] = {
    GADPP_REAL(-0.9061798459386640), GADPP_REAL(-0.5384693101056831), GADPP_REAL(0.0),
    GADPP_REAL(0.5384693101056831), GADPP_REAL(0.9061798459386640)
};
static const gadpp_real gl_w[5] = {
    GADPP_REAL(0.2369268850561891), GADPP_REAL(0.4786286704993665), GADPP_REAL(0.5688888888888889),
    GADPP_REAL(0.4786286704993665), GADPP_REAL(0.2369268850561891)
};

static gadpp_real gauss5(const hodograph *h, gadpp_bezier_integrand f, void *ctx,
                         gadpp_real a, gadpp_real b)
{
    gadpp_real c = GADPP_REAL(0.5) * (a + b), hw = GADPP_REAL(0.5) * (b - a), sum = GADPP_REAL(0.0);
    int i;
    for (i = 0; i < 5; i++) {
        gadpp_real t = c + hw * gl_x[i];
        sum += gl_w[i] * f(ctx, bernstein_horner(h->a1, h->m1, t), bernstein_horner(h->a2, h->m2, t));
    }
    return sum * hw;
}

/* Depth 20 halves t down to 1e-6, about float's resolution near t = 1;
 * the interval budget bounds the time a pathological integrand (a cusp)
 * can take, at the price of accuracy there only. */
#define QUAD_DEPTH 20
#define QUAD_START 4
#define QUAD_BUDGET 4096

typedef struct quad_item {
    gadpp_real a, b, whole;
    int depth;
} quad_item;

gadpp_real gadpp_bezier_integrate(const gadpp_vec2 *p, int n, int order,
                                  gadpp_bezier_integrand f, void *ctx,
                                  gadpp_real rel_tol)
{
    hodograph h;
    quad_item st[QUAD_DEPTH + QUAD_START + 1];
    gadpp_real est = GADPP_REAL(0.0), abs_tol, sum = GADPP_REAL(0.0);
    int top = 0, i, spent = 0;

    if (!p || !f || !valid_n(n) || (order != 1 && order != 2) || !points_finite(p, n) ||
        !gadpp_isfinite(rel_tol) || rel_tol < GADPP_REAL(0.0))
        return INVAL_REAL;
    if (rel_tol == GADPP_REAL(0.0))
        rel_tol = GADPP_REAL(1e-4);
    rel_tol = gadpp_maxr(rel_tol, GADPP_REAL(16.0) * GADPP_REAL_EPS);
    hodograph_init(&h, p, n, order);

    /* Four equal starting intervals, so that the scale of the integral is
     * not judged from five points that might all miss a narrow feature. */
    for (i = QUAD_START - 1; i >= 0; i--) {
        quad_item *q = &st[top++];
        q->a = (gadpp_real)i / (gadpp_real)QUAD_START;
        q->b = (gadpp_real)(i + 1) / (gadpp_real)QUAD_START;
        q->whole = gauss5(&h, f, ctx, q->a, q->b);
        q->depth = 0;
        est += gadpp_fabs(q->whole);
    }
    if (est == GADPP_REAL(0.0))
        return GADPP_REAL(0.0);
    abs_tol = rel_tol * est;

    while (top > 0) {
        quad_item q = st[--top];
        gadpp_real m = GADPP_REAL(0.5) * (q.a + q.b);
        gadpp_real l = gauss5(&h, f, ctx, q.a, m), r = gauss5(&h, f, ctx, m, q.b), diff;
        spent++;
        /* Accepted when the halves agree with the whole either to a
         * per-unit-t share of abs_tol or to rel_tol of their own size: the
         * error estimates then add up to at most rel_tol times (the
         * estimate + the integral of |f|), i.e. rel_tol relative for the
         * non-negative integrands used here. The second test matters at a
         * curvature spike, where a t-share alone would ask for more digits
         * than gadpp_real has. (The real error of a 5-point rule is far
         * below the difference it is judged by.) */
        diff = gadpp_fabs(l + r - q.whole);
        if (diff <= abs_tol * (q.b - q.a) || diff <= rel_tol * (gadpp_fabs(l) + gadpp_fabs(r)) ||
            q.depth >= QUAD_DEPTH || spent >= QUAD_BUDGET) {
            sum += l + r;
        } else {
            quad_item *hi = &st[top++], *lo = &st[top++];
            hi->a = m; hi->b = q.b; hi->whole = r; hi->depth = q.depth + 1;
            lo->a = q.a; lo->b = m; lo->whole = l; lo->depth = q.depth + 1;
        }
    }
    return sum;
}

static gadpp_real speed_integrand(void *ctx, gadpp_vec2 d1, gadpp_vec2 d2)
{
    (void)ctx;
    (void)d2;
    return gadpp_v2_len(d1);
}

gadpp_real gadpp_bezier_length(const gadpp_vec2 *p, int n, gadpp_real rel_tol)
{
    if (!p || !valid_n(n) || !points_finite(p, n))
        return INVAL_REAL;
    /* A chord or a point needs no quadrature, and it is exact. */
    if (n <= 2 && gadpp_isfinite(rel_tol) && rel_tol >= GADPP_REAL(0.0))
        return n == 1 ? GADPP_REAL(0.0) : gadpp_v2_dist(p[0], p[1]);
    return gadpp_bezier_integrate(p, n, 1, speed_integrand, NULL, rel_tol);
}

/* ---- composite curves ---- */

int gadpp_curve_pieces(const gadpp_curve *c)
{
    if (!c || !c->ctrl || c->degree < 1 || c->degree + 1 > MAXP || c->n_ctrl < c->degree + 1 ||
        (c->n_ctrl - 1) % c->degree != 0 || !points_finite(c->ctrl, c->n_ctrl))
        return GADPP_ERR_INVAL;
    return (c->n_ctrl - 1) / c->degree;
}

gadpp_vec2 gadpp_curve_eval(const gadpp_curve *c, gadpp_real u)
{
    int pieces = gadpp_curve_pieces(c), k;
    if (pieces < 0)
        return gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    if (!(u > GADPP_REAL(0.0)))
        u = GADPP_REAL(0.0);
    if (u > (gadpp_real)pieces)
        u = (gadpp_real)pieces;
    k = (int)gadpp_floor(u);
    if (k >= pieces)
        k = pieces - 1;
    return gadpp_bezier_eval(c->ctrl + k * c->degree, c->degree + 1, u - (gadpp_real)k);
}

int gadpp_curve_flatten(const gadpp_curve *c, gadpp_real tol,
                        gadpp_point_sink sink, void *ctx)
{
    int pieces = gadpp_curve_pieces(c), k, rc;
    if (pieces < 0)
        return pieces;
    for (k = 0; k < pieces; k++) {
        rc = gadpp_bezier_flatten(c->ctrl + k * c->degree, c->degree + 1, tol, k == 0, sink, ctx);
        if (rc != 0)
            return rc;
    }
    return 0;
}

typedef struct buffer_sink {
    gadpp_vec2 *out;
    int cap;
    int count;
} buffer_sink;

static int buffer_put(void *ctx, gadpp_vec2 p)
{
    buffer_sink *b = (buffer_sink *)ctx;
    if (b->count >= b->cap)
        return GADPP_ERR_NOSPC;
    b->out[b->count++] = p;
    return 0;
}

int gadpp_curve_flatten_to(const gadpp_curve *c, gadpp_real tol,
                           gadpp_vec2 *out, int cap)
{
    buffer_sink b;
    int rc;
    if (cap < 0 || (!out && cap > 0))
        return GADPP_ERR_INVAL;
    b.out = out;
    b.cap = cap;
    b.count = 0;
    rc = gadpp_curve_flatten(c, tol, buffer_put, &b);
    return rc != 0 ? rc : b.count;
}

gadpp_real gadpp_curve_length(const gadpp_curve *c, gadpp_real rel_tol)
{
    int pieces = gadpp_curve_pieces(c), k;
    gadpp_real sum = GADPP_REAL(0.0);
    if (pieces < 0 || !gadpp_isfinite(rel_tol) || rel_tol < GADPP_REAL(0.0))
        return INVAL_REAL;
    for (k = 0; k < pieces; k++)
        sum += gadpp_bezier_length(c->ctrl + k * c->degree, c->degree + 1, rel_tol);
    return sum;
}
