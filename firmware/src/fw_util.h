/*
 * fw_util.h - the only firmware file that touches libc (as lib/src/util.h
 * does for the core): sqrt, fabs, memset, memcpy. The firmware logic uses
 * nothing else from the C library, so the same objects link on the host and
 * on a bare Cortex-M4F with newlib.
 */
#ifndef FW_UTIL_H
#define FW_UTIL_H

#include <math.h>
#include <string.h>
#include <gadpp/real.h>

#ifdef GADPP_DOUBLE
#define fw_sqrt(x) sqrt(x)
#define fw_fabs(x) fabs(x)
#else
#define fw_sqrt(x) sqrtf(x)
#define fw_fabs(x) fabsf(x)
#endif
#define fw_memset memset
#define fw_memcpy memcpy

static inline int fw_finite(gadpp_real x)
{
    return (x - x) == (x - x); /* NaN and infinities give NaN */
}

static inline int fw_finite_d(double x)
{
    return (x - x) == (x - x);
}

static inline gadpp_real fw_dist2(gadpp_real ax, gadpp_real ay, gadpp_real bx, gadpp_real by)
{
    gadpp_real dx = ax - bx, dy = ay - by;
    return dx * dx + dy * dy;
}

#endif /* FW_UTIL_H */
