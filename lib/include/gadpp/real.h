/*
 * real.h - the one real-number type of the GADPP core, and the 2D vector.
 *
 * Like libccd's ccd_real_t: `float` by default because a Cortex-M4F has a
 * single-precision FPU and nothing else; build the library with
 * `make REAL=double` for double everywhere. Which one a library uses is
 * recorded in its generated gadpp/config.h, included here, so that users
 * never choose it on their own command line. Every literal in the core goes through GADPP_REAL() so
 * that a float build never silently promotes to double.
 */
#ifndef GADPP_REAL_H
#define GADPP_REAL_H

#include <gadpp/config.h>

#ifdef __cplusplus
extern "C" {
#endif

#ifdef GADPP_DOUBLE
typedef double gadpp_real;
#define GADPP_REAL(x) (x)
#define GADPP_REAL_EPS 2.220446049250313e-16
#define GADPP_REAL_MAX 1.7976931348623157e308
#else
typedef float gadpp_real;
#define GADPP_REAL(x) (x##f)
#define GADPP_REAL_EPS 1.1920929e-07f
#define GADPP_REAL_MAX 3.4028235e38f
#endif

#define GADPP_PI GADPP_REAL(3.14159265358979323846)

/// A point or vector in the plane, in metres unless a function says otherwise.
typedef struct gadpp_vec2 {
    gadpp_real x;
    gadpp_real y;
} gadpp_vec2;

/// A pose: position in metres, heading in radians counter-clockwise from +x.
typedef struct gadpp_pose {
    gadpp_vec2 p;
    gadpp_real heading;
} gadpp_pose;

#ifdef __cplusplus
}
#endif

#endif /* GADPP_REAL_H */
