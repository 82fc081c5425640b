/*
 * exact_check.h - the last word on a path before it is published: the
 * curve's flattening, as capsules of the robot's radius, against the exact
 * obstacle shapes with libccd (GJK on shapes extruded to z = +-1, because
 * on flat z = 0 shapes libccd's MPR misses overlaps and its penetration
 * depths are wrong; extruded prisms give exact answers).
 *
 *  - the static map: polygons split into convex parts (ear clipping: every
 *    simple polygon, either winding, concave included), discs, and the
 *    blocked cells of a grid map merged into row runs; the field's outside
 *    is blocked as well;
 *  - each alerted obstacle: its convex shape swept over the time window in
 *    which the robot may be on each stretch of the path (a convex shape
 *    translated by d sweeps the convex hull of its start and end copies;
 *    its support function is the shape's plus d wherever d points along
 *    the query direction).
 *
 * The grid the GA searches is conservative but coarse; this check is exact.
 * Host code (libc, heap for the static parts); reentrant for distinct maps.
 */
#ifndef BS_EXACT_CHECK_H
#define BS_EXACT_CHECK_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp_host/map.h>

#include "world_model.h"

/// One convex part of the static map, absolute coordinates.
typedef struct bs_exact_part {
    bs_shape shape;         ///< disc, or a convex polygon (vertices relative to x, y)
    double lo_x, lo_y;      ///< bounding box
    double hi_x, hi_y;
    int source;             ///< index of the map polygon/circle it came from
} bs_exact_part;

typedef struct bs_exact_map {
    double min_x, min_y;    ///< the field; everything outside is blocked
    double max_x, max_y;
    int n_parts;
    bs_exact_part *parts;   ///< owned
    /* Uniform bins over the field, each listing the parts overlapping it, so
     * a capsule is tested against the parts near it only. */
    int bins_w, bins_h;
    double bin_size;
    int *bin_start;         ///< bins_w*bins_h + 1 offsets into bin_items, owned
    int *bin_items;         ///< owned
    uint32_t *stamp;        ///< per part, to test each part once per capsule, owned
    uint32_t stamp_now;
} bs_exact_map;

/// An alerted obstacle for the check: `shape` at the start of the window,
/// translated by (dx, dy) over it, grown by `pad` metres.
typedef struct bs_exact_dyn {
    bs_shape shape;
    double dx, dy;
    double pad;
    uint32_t uid;
} bs_exact_dyn;

typedef enum bs_exact_what {
    BS_EXACT_NONE = 0,
    BS_EXACT_STATIC = 1,    ///< index = part
    BS_EXACT_DYNAMIC = 2,   ///< index = dynamic obstacle
    BS_EXACT_OUTSIDE = 3    ///< index = point that leaves the field
} bs_exact_what;

typedef struct bs_exact_hit {
    bs_exact_what what;
    int index;
    int segment;            ///< segment i joins points i and i+1
} bs_exact_hit;

/// Splits the map's obstacles into convex parts. Returns 0, or -1 with the
/// reason in err (a polygon that is not simple, out of memory).
int bs_exact_map_build(bs_exact_map *m, const gadpp_map *map, char *err, size_t errlen);

/// Frees what the map owns and zeroes it. NULL-safe.
void bs_exact_map_free(bs_exact_map *m);

/// Checks the polyline x[i], y[i] (n >= 1 points; one point is a robot at
/// rest) from segment `first` on, as capsules of `radius` metres, against
/// the static map (m may be NULL) and n_dyn swept obstacles. Returns 0 when
/// clear, 1 on the first contact found (described in *hit when not NULL),
/// or -1 on bad input (NaN, negative radius, n < 1).
int bs_exact_check_polyline(bs_exact_map *m, const bs_exact_dyn *dyn, int n_dyn,
                            const double *x, const double *y, int n, int first,
                            double radius, bs_exact_hit *hit);

/// How the robot is expected to drive a path, for the time-aware check.
/// Zero fields take the defaults in brackets.
typedef struct bs_exact_timing {
    double speed;           ///< nominal top speed, m/s (required, > 0)
    double slow_factor;     ///< the robot may take this much longer than at top speed [2]
    double slack_s;         ///< seconds added on both sides of every window [1]
    double horizon_s;       ///< obstacle motion is extrapolated this far at most [8]
    double max_sweep_m;     ///< ... and this many metres at most (0: no cap) [0]
    double offset_m;        ///< the robot is this far along the path before `first` [0]
} bs_exact_timing;

/// Time-aware check against moving obstacles: the robot has passed segment
/// i of the polyline (from point `first`, where it is now) by s_i+1 / speed
/// * slow_factor + slack, s the arc length; the segment is checked against
/// each obstacle swept from where it is now to where it will be then (at
/// most its horizon). So the stretch just ahead sees a short sweep, far
/// stretches a long one, and no stretch may cross where an obstacle is now
/// (which is also what "blocked" means to the replan decision, so a fresh
/// plan is never blocked by the test that judges it). The static map (m,
/// may be NULL) is checked too. Returns and fills *hit as
/// bs_exact_check_polyline.
int bs_exact_check_timed(bs_exact_map *m, const bs_obstacle *obs, int n_obs, const double *x,
                         const double *y, int n, int first, double radius,
                         const bs_exact_timing *tm, bs_exact_hit *hit);

/// The same obstacle with no sweep (its shape now): what "blocked" means.
void bs_exact_still(const bs_obstacle *o, bs_exact_dyn *out);

#endif /* BS_EXACT_CHECK_H */
