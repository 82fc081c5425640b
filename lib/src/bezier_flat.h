/*
 * bezier_flat.h - the flattening walk of bezier.c with a way to skip whole
 * subcurves, private to the core (field.c's piece test uses it).
 */
#ifndef GADPP_BEZIER_FLAT_H
#define GADPP_BEZIER_FLAT_H

#include <gadpp/bezier.h>

/// Asked about each subcurve that is not flat yet, before it is split:
/// return 1 when the caller needs none of its points (it then gets none,
/// and the walk goes on after it, exactly as after a leaf), 0 to split it.
/// p[0..n-1] is the subcurve's control polygon: the subcurve, and every
/// point the walk would emit from it, lies in their bounding box, since
/// the midpoints (a+b)/2 of two floats never leave [min, max].
typedef int (*gadpp_subcurve_skip)(void *ctx, const gadpp_vec2 *p, int n);

/// gadpp_bezier_flatten with `skip` (may be NULL: then it is
/// gadpp_bezier_flatten). The points that are emitted are the same bits as
/// gadpp_bezier_flatten's, in the same order, less those of the skipped
/// subcurves.
int gadpp_bezier_flatten_pruned(const gadpp_vec2 *p, int n, gadpp_real tol, int emit_first,
                                gadpp_point_sink sink, gadpp_subcurve_skip skip, void *ctx);

#endif
