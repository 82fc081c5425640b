/*
 * field.h - the occupancy grid the planner searches ("the field", paper
 * section 3: each cell is a gene; obstacle cells are -1).
 *
 * The caller owns the cell buffer (one byte per cell, row-major). Cell
 * (ix, iy) covers the square [origin.x + ix*res, origin.x + (ix+1)*res] x
 * [origin.y + iy*res, origin.y + (iy+1)*res]. Row iy = 0 is at origin.y; the
 * grid makes no claim about "up": a MovingAI map with y = row down the page
 * is the same grid.
 *
 * Each cell holds flag bits, so static obstacles, dynamic obstacles and the
 * inflation margin can be set and cleared independently; every query takes
 * a mask of the bits it treats as blocked. Everything outside the grid is
 * blocked for every query.
 */
#ifndef GADPP_FIELD_H
#define GADPP_FIELD_H

#include <stddef.h>
#include <stdint.h>
#include "real.h"
#include "bezier.h"

#ifdef __cplusplus
extern "C" {
#endif

enum gadpp_cell_flag {
    GADPP_CELL_STATIC = 0x01,   ///< part of the map
    GADPP_CELL_DYNAMIC = 0x02,  ///< an alerted, moving obstacle
    GADPP_CELL_INFLATED = 0x04, ///< within the robot's radius of a blocked cell
    GADPP_CELL_USER = 0x08,     ///< free for the caller
    GADPP_CELL_OBSTACLE = GADPP_CELL_STATIC | GADPP_CELL_DYNAMIC,
    GADPP_CELL_ANY = 0xff
};

/// Largest width or height accepted by gadpp_field_init. It keeps every
/// squared distance of the clearance map (at most 2 * (side+1)^2) inside an
/// int32_t, and grid coordinates far inside the range of a float.
#ifndef GADPP_FIELD_MAX_SIDE
#define GADPP_FIELD_MAX_SIDE 16383
#endif

typedef struct gadpp_field {
    int width;              ///< cells along x, >= 1
    int height;             ///< cells along y, >= 1
    gadpp_real resolution;  ///< metres per cell side, > 0
    gadpp_vec2 origin;      ///< world position of the corner of cell (0,0), metres
    uint8_t *cells;         ///< width*height flag bytes, owned by the caller
} gadpp_field;

/// Binds a zeroed grid to `cells` (len bytes, >= width*height). Returns 0,
/// GADPP_ERR_INVAL (NULL pointer, size < 1 or > GADPP_FIELD_MAX_SIDE,
/// resolution not finite and > 0, NaN origin) or GADPP_ERR_NOSPC (buffer too
/// small). All functions below take an initialised field (NULL is a
/// programmer error, not checked); they are reentrant, and those that write
/// take the field non-const and must not run concurrently on the same cells.
int gadpp_field_init(gadpp_field *f, uint8_t *cells, size_t len,
                     int width, int height, gadpp_real resolution, gadpp_vec2 origin);

/// Clears `mask` bits in every cell.
void gadpp_field_clear(gadpp_field *f, uint8_t mask);

/// Flags of cell (ix, iy); GADPP_CELL_ANY outside the grid.
uint8_t gadpp_field_get(const gadpp_field *f, int ix, int iy);

/// ORs `flags` into cell (ix, iy). Returns 0 or GADPP_ERR_RANGE.
int gadpp_field_set(gadpp_field *f, int ix, int iy, uint8_t flags);

/// Cell containing world point p (a point on a cell edge belongs to the cell
/// above/right of it). Returns 0, or GADPP_ERR_RANGE when p is outside the
/// grid (ix/iy are then still the unclamped indices, except that a NaN or a
/// point more than 2^24 cells away reports -1 or width/height). ix/iy may be NULL.
int gadpp_field_cell_of(const gadpp_field *f, gadpp_vec2 p, int *ix, int *iy);

/// World position of the centre of cell (ix, iy).
gadpp_vec2 gadpp_field_cell_center(const gadpp_field *f, int ix, int iy);

/// ORs `flags` into every cell the closed polygon touches (its interior or
/// its boundary: conservative, so no sliver of an obstacle is lost). Convex
/// and concave simple polygons; n >= 3 vertices in either winding.
/// Cells are closed squares: a polygon whose edge lies on a grid line marks
/// the cells on both sides. Parts outside the grid are ignored.
/// Returns the number of cells that gained a bit of `flags` (so a second
/// identical fill returns 0), or GADPP_ERR_INVAL (pts NULL, n < 3, a NaN or
/// infinite vertex, or one more than 2^24 cells from the origin).
int gadpp_field_fill_polygon(gadpp_field *f, const gadpp_vec2 *pts, int n, uint8_t flags);

/// ORs `flags` into every cell the closed disc touches (radius in metres; 0
/// marks the one to four cells containing the point). Returns the number of
/// cells that gained a bit of `flags`, or GADPP_ERR_INVAL (radius < 0, NaN or
/// infinite; centre not finite).
int gadpp_field_fill_circle(gadpp_field *f, gadpp_vec2 center, gadpp_real radius, uint8_t flags);

/// Bytes of scratch gadpp_field_clearance needs for this grid.
size_t gadpp_field_clearance_scratch_size(const gadpp_field *f);

/// Clearance map: dist[i] (row-major, metres) is a lower bound on the
/// distance from the centre of cell i to the nearest square of a cell with
/// any `mask` bit (0 for such cells). It is the exact Euclidean distance
/// transform between cell centres minus half a cell diagonal (res/sqrt 2),
/// clamped at 0: every point of a square lies within that of its centre, so
/// it never overstates, and it understates by at most (sqrt 2 - 1)/2 cell
/// (documented in field.c). Cells beyond the grid's edge count as blocked.
/// `dist` has width*height entries; `scratch` (any alignment) has
/// gadpp_field_clearance_scratch_size bytes. Returns 0, GADPP_ERR_NOSPC or
/// GADPP_ERR_INVAL (NULL pointer).
int gadpp_field_clearance(const gadpp_field *f, uint8_t mask, gadpp_real *dist,
                          size_t dist_len, void *scratch, size_t scratch_len);

/// Marks with `flag` every `mask` cell and every cell whose square lies
/// closer than `radius` metres to a `mask` square or to the grid's edge, so
/// that every point of an unmarked cell (not only its centre) is at least
/// `radius` from them: the grid a disc robot of that radius may drive
/// through on any segment of unmarked cells. Exact for cells as squares;
/// the planner inflates its copy of the field with it (by its radius plus
/// its flattening tolerance). `flag` must share no bit with `mask`. Uses no
/// scratch; cost grows with the radius squared per obstacle boundary cell.
/// Returns the number of cells newly marked, or GADPP_ERR_INVAL (radius < 0,
/// NaN or infinite; flag & mask not 0; NULL pointer). Reentrant.
int gadpp_field_inflate(gadpp_field *f, gadpp_real radius, uint8_t mask, uint8_t flag);

/// 1 when the closed segment a-b touches no cell with a `mask` bit and stays
/// inside the grid, else 0 (also for NaN input). Every cell the segment
/// meets is visited (a supercover walk), so a one-cell wall is never skipped
/// and a segment through the shared corner of two blocked diagonal cells
/// counts as blocked. Cells are closed squares, so a segment along a cell
/// edge tests both sides, and one touching the grid's outer edge is blocked.
/// Passing within about 16 float ulps of the coordinates' magnitude of a
/// blocked square also counts as touching (rounding slack; see field.c).
/// a == b tests the one to four cells containing the point.
int gadpp_field_segment_free(const gadpp_field *f, gadpp_vec2 a, gadpp_vec2 b, uint8_t mask);

/// 1 when every segment of the polyline is free (see segment_free), else 0;
/// n == 1 tests the point, and pts NULL or n < 1 gives 0.
int gadpp_field_polyline_free(const gadpp_field *f, const gadpp_vec2 *pts, int n, uint8_t mask);

/// 1 when the curve's flattening at tolerance `tol` (metres) is free, else
/// 0; GADPP_ERR_INVAL when the curve is malformed (see gadpp_curve_pieces)
/// or tol is not finite and > 0. Each segment is tested as the flattening
/// produces it, so a blocked curve stops early and nothing is buffered; the
/// first point is tested as the start of the first segment, as
/// gadpp_field_polyline_free does for a polyline of two points or more.
/// The curve itself lies within `tol` of what was checked: pass a field
/// inflated by at least `tol` more than the robot radius when that matters.
int gadpp_field_curve_free(const gadpp_field *f, const gadpp_curve *c, gadpp_real tol, uint8_t mask);

/// The same test for one Bezier piece p[0..n-1] (1 <= n <=
/// GADPP_BEZIER_MAX_POINTS, see gadpp_bezier_flatten): 1 when every chord
/// of its flattening at `tol` is free, else 0, testing each chord as it is
/// produced and stopping at the first blocked one. The first point is
/// tested as the start of the first chord; n == 1 tests the point alone.
/// GADPP_ERR_INVAL for NULL p, a bad n, a non-finite point, or tol not
/// finite and > 0. gadpp_field_curve_free is this over every piece, and
/// it is the planner's collision test of a piece. Reentrant.
int gadpp_field_piece_free(const gadpp_field *f, const gadpp_vec2 *p, int n, gadpp_real tol,
                           uint8_t mask);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_FIELD_H */
