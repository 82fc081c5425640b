/*
 * baseline.h - the planners GADPP is measured against, on the host: grid A*
 * (the core's gadpp/astar.h, wrapped to return a polyline), Theta* on the
 * same grid, and the exact any-angle optimum for a point robot (a
 * visibility graph over the obstacles' convex corners, searched by A*).
 *
 * All three see the world the same way: a cell is blocked when cell & mask
 * != 0, cells are closed squares, everything outside the grid is blocked,
 * and line of sight is gadpp_field_segment_free (the supercover query the
 * planner itself checks paths with). So on one field, for the same start
 * and goal, visibility <= Theta* <= A* (up to float rounding), and
 * "length / visibility optimum" is exact for that grid world.
 *
 * Host code: each call allocates its own working memory with malloc and
 * frees it before returning (except the path handed back). Reentrant: no
 * globals; the field is only read.
 */
#ifndef GADPP_HOST_BASELINE_H
#define GADPP_HOST_BASELINE_H

#include <stddef.h>
#include <stdint.h>
#include <gadpp/field.h>

#ifdef __cplusplus
extern "C" {
#endif

/// A baseline's answer. pts is a collision-free polyline (every segment
/// passes gadpp_field_segment_free for the mask searched), start first and
/// goal last, owned by the struct: free it with gadpp_baseline_path_free.
typedef struct gadpp_baseline_path {
    gadpp_vec2 *pts;
    int n;
    double length;      ///< map units; see each planner for what is measured
    long expanded;      ///< search nodes expanded
    long los_checks;    ///< gadpp_field_segment_free calls (0 for A*)
} gadpp_baseline_path;

/// Frees pts and zeroes the struct. NULL-safe.
void gadpp_baseline_path_free(gadpp_baseline_path *p);

/// Grid A* (gadpp/astar.h: 8-connected, no corner cutting) between the cells
/// containing start and goal. The polyline is start, the centres of the
/// cells in between, goal, and length is its length: between cell centres
/// exactly the octile length MovingAI's .scen files list as optimal (times
/// the resolution). Returns 0, GADPP_ERR_RANGE (a point outside the grid),
/// GADPP_ERR_BLOCKED (start or goal on a blocked cell), GADPP_ERR_NOPATH,
/// GADPP_ERR_NOSPC (out of memory) or GADPP_ERR_INVAL (NULL pointer, mask 0,
/// a point not finite). *out is zeroed on failure.
int gadpp_baseline_astar(const gadpp_field *f, uint8_t mask, gadpp_vec2 start, gadpp_vec2 goal,
                         gadpp_baseline_path *out);

/// Theta* (Nash et al. 2007) on the same 8-connected cell graph: a node's
/// parent may be any earlier node in line of sight, so paths bend anywhere
/// at cell centres. The start and goal nodes sit at the given points, the
/// others at cell centres. length is the polyline's length (map units).
/// Returns as gadpp_baseline_astar.
int gadpp_baseline_theta(const gadpp_field *f, uint8_t mask, gadpp_vec2 start, gadpp_vec2 goal,
                         gadpp_baseline_path *out);

/// The shortest path for a point robot among the blocked squares: taut
/// paths bend only at convex obstacle corners (grid vertices where exactly
/// one of the four cells around is blocked), so A* over the visibility
/// graph of those corners, start and goal finds it. A path touching a
/// blocked square is not free (closed cells), so the optimum is an infimum:
/// the search runs on corners moved 1/128 cell diagonally into free space
/// (well beyond the segment query's rounding slack), pts is that
/// collision-free polyline, and length is the length of the same path
/// through the exact corners, i.e. the infimum itself.
///
/// `upper_bound` (map units; <= 0 or NaN for none) is the length of any
/// known free path from start to goal, such as Theta*'s: only corners that
/// can lie on a path no longer than it are visited, which is what keeps
/// this fast on large grids. A bound below the optimum is detected and the
/// search repeated without it. Returns as gadpp_baseline_astar.
int gadpp_baseline_visibility(const gadpp_field *f, uint8_t mask, gadpp_vec2 start,
                              gadpp_vec2 goal, double upper_bound, gadpp_baseline_path *out);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_BASELINE_H */
