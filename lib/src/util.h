/*
 * util.h - the only place the core touches libc or compiler builtins
 * (littlefs style). Everything else in lib/src includes this instead of
 * <math.h> or <string.h>, so a port that lacks them has one file to change.
 *
 * Only sqrt is taken from libm: IEEE 754 requires it correctly rounded, so
 * it gives the same bits on glibc, newlib and the FPU's vsqrt. Other
 * functions whose results differ between C libraries are written here.
 */
#ifndef GADPP_UTIL_H
#define GADPP_UTIL_H

#include <math.h>
#include <string.h>
#include <gadpp/real.h>
#include <gadpp/error.h>

#ifndef GADPP_ASSERT
#define GADPP_ASSERT(x) ((void)0)   /* programmer errors only; override to trap */
#endif

#ifdef GADPP_DOUBLE
#define gadpp_sqrt(x) sqrt(x)
#define gadpp_fabs(x) fabs(x)
#define gadpp_floor(x) floor(x)
#else
#define gadpp_sqrt(x) sqrtf(x)
#define gadpp_fabs(x) fabsf(x)
#define gadpp_floor(x) floorf(x)
#endif

#define gadpp_memset memset
#define gadpp_memcpy memcpy

static inline int gadpp_isfinite(gadpp_real x)
{
    /* x - x is NaN for NaN and infinities, 0 otherwise; no libm needed. */
    return (x - x) == (x - x);
}

static inline int gadpp_vec2_finite(gadpp_vec2 v)
{
    return gadpp_isfinite(v.x) && gadpp_isfinite(v.y);
}

static inline gadpp_real gadpp_minr(gadpp_real a, gadpp_real b) { return a < b ? a : b; }
static inline gadpp_real gadpp_maxr(gadpp_real a, gadpp_real b) { return a > b ? a : b; }

static inline gadpp_vec2 gadpp_v2(gadpp_real x, gadpp_real y)
{
    gadpp_vec2 v;
    v.x = x;
    v.y = y;
    return v;
}
static inline gadpp_vec2 gadpp_v2_add(gadpp_vec2 a, gadpp_vec2 b) { return gadpp_v2(a.x + b.x, a.y + b.y); }
static inline gadpp_vec2 gadpp_v2_sub(gadpp_vec2 a, gadpp_vec2 b) { return gadpp_v2(a.x - b.x, a.y - b.y); }
static inline gadpp_vec2 gadpp_v2_scale(gadpp_vec2 a, gadpp_real s) { return gadpp_v2(a.x * s, a.y * s); }
static inline gadpp_real gadpp_v2_dot(gadpp_vec2 a, gadpp_vec2 b) { return a.x * b.x + a.y * b.y; }
static inline gadpp_real gadpp_v2_cross(gadpp_vec2 a, gadpp_vec2 b) { return a.x * b.y - a.y * b.x; }
static inline gadpp_real gadpp_v2_len(gadpp_vec2 a) { return gadpp_sqrt(a.x * a.x + a.y * a.y); }
static inline gadpp_real gadpp_v2_dist(gadpp_vec2 a, gadpp_vec2 b) { return gadpp_v2_len(gadpp_v2_sub(a, b)); }
/* (1-t)a + tb, the lerp of de Casteljau's construction. */
static inline gadpp_vec2 gadpp_v2_lerp(gadpp_vec2 a, gadpp_vec2 b, gadpp_real t)
{
    gadpp_real s = GADPP_REAL(1.0) - t;
    return gadpp_v2(s * a.x + t * b.x, s * a.y + t * b.y);
}

/* Speed |x'(t)| below which a Bezier piece counts as degenerate (its
 * curvature taken as 0): the rounding noise of a control polygon of this
 * extent. One definition, so bezier.c's curvature and metrics.c's
 * smoothness agree on what is degenerate. */
static inline gadpp_real gadpp_degenerate_speed(const gadpp_vec2 *p, int n)
{
    gadpp_real x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
    int i;
    for (i = 1; i < n; i++) {
        x0 = gadpp_minr(x0, p[i].x);
        x1 = gadpp_maxr(x1, p[i].x);
        y0 = gadpp_minr(y0, p[i].y);
        y1 = gadpp_maxr(y1, p[i].y);
    }
    return GADPP_REAL(64.0) * GADPP_REAL_EPS * (gadpp_real)(n - 1) * gadpp_maxr(x1 - x0, y1 - y0);
}

#endif /* GADPP_UTIL_H */
