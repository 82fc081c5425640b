/*
 * polygon.h - the one home of polygon geometry on the host: segment
 * crossing, the simple-polygon check and ear clipping, used by the map
 * readers (map_native.c and map_tri.c reject non-simple polygons at load),
 * the base station's exact check (basestation/exact_check.c) and the
 * robot's Box2D world (robot/world.cpp), so all three accept the same
 * polygons and cut them into the same triangles.
 *
 * Portable C99 like the core: no heap, no I/O, no globals; the caller
 * provides every buffer. It lives in host/ rather than lib/ because its
 * coordinates are the maps' doubles (lib computes in gadpp_real, float by
 * default) and only host-side parts use it.
 *
 * Collinear vertices (one decision, everywhere): a vertex whose two edges
 * lie on one straight line, going on in the same direction (their cross
 * product is exactly 0 in double), is allowed; the map keeps it, and ear
 * clipping drops it without a triangle, so it never yields a zero-area
 * piece. A vertex whose next edge turns straight back over the previous
 * one (a spike of zero width) makes the polygon non-simple: with 4 or more
 * vertices the fold always makes two non-adjacent edges touch. Area is not
 * judged here: 3 vertices on one line pass the check and give no triangle;
 * callers refuse zero area with their own tolerance (gadpp_polygon_area2).
 *
 * Every function is reentrant: it reads only its arguments.
 */
#ifndef GADPP_HOST_POLYGON_H
#define GADPP_HOST_POLYGON_H

#include <gadpp_host/map.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Why gadpp_polygon_check found a polygon not simple.
typedef enum gadpp_polygon_fault {
    GADPP_POLYGON_SIMPLE = 0,     ///< no fault
    GADPP_POLYGON_SHORT = 1,      ///< fewer than 3 vertices
    GADPP_POLYGON_NOT_FINITE = 2, ///< a coordinate is NaN or infinite (edge_a: the vertex)
    GADPP_POLYGON_REPEAT = 3,     ///< two consecutive vertices coincide (edge_a has length 0)
    GADPP_POLYGON_CROSS = 4,      ///< non-adjacent edges edge_a and edge_b cross
    GADPP_POLYGON_TOUCH = 5       ///< non-adjacent edges edge_a and edge_b touch (share a point)
} gadpp_polygon_fault;

/// Where a polygon fails the check: edge i runs from vertex i to vertex
/// (i + 1) mod n, 0-based; -1 where the fault names fewer edges.
typedef struct gadpp_polygon_where {
    gadpp_polygon_fault fault;
    int edge_a, edge_b;
} gadpp_polygon_where;

/// 1 when segments ab and cd cross properly: each one's ends lie strictly
/// on opposite sides of the other's line. Touching at a point and
/// collinear overlap return 0. Exact for finite doubles up to rounding of
/// the cross products.
int gadpp_polygon_segments_cross(const gadpp_map_point *a, const gadpp_map_point *b,
                                 const gadpp_map_point *c, const gadpp_map_point *d);

/// Checks that the closed polygon pts[0..n) is simple: at least 3 finite
/// vertices, no edge of length 0, no two non-adjacent edges sharing any
/// point (so no crossing, no vertex on another edge, no fold for n >= 4).
/// Either winding. O(n^2).
/// Returns 1 when simple, 0 when not; *where (may be NULL) gets the first
/// fault found, in the order of gadpp_polygon_fault.
int gadpp_polygon_check(const gadpp_map_point *pts, int n, gadpp_polygon_where *where);

/// A static English phrase for a fault ("edges cross", ...); never NULL.
const char *gadpp_polygon_fault_str(gadpp_polygon_fault fault);

/// Twice the signed area of pts[0..n) (> 0 counter-clockwise).
double gadpp_polygon_area2(const gadpp_map_point *pts, int n);

/// Ear clipping of a simple polygon (checked first with gadpp_polygon_check:
/// this function trusts it) of either winding. work: n ints of scratch.
/// tri: room for 3 * (n - 2) ints; triangle t is written to tri[3t..3t+2]
/// as three indices into pts in counter-clockwise order. Ears are taken in a fixed order (the first ear
/// from vertex 0 of the counter-clockwise sequence), so one polygon always
/// gives the same triangles. Collinear vertices are dropped without a
/// triangle (see the top of this file). Returns the number of triangles
/// (0 .. n - 2), or GADPP_ERR_INVAL for n < 3, a NULL buffer or when no
/// ear can be found (the polygon was not simple).
int gadpp_polygon_triangulate(const gadpp_map_point *pts, int n, int *work, int *tri);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_POLYGON_H */
