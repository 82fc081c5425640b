/*
 * map_parse.h - what the map readers of the host library share (map.c,
 * map_native.c, map_movingai.c, map_tri.c): the limits every reader
 * applies, the growable obstacle arrays, point and error helpers over
 * text.h's lines, and each format's parser. Internal to the host library:
 * users reach it through gadpp_host/map.h.
 *
 * Every parser reads a complete in-memory copy of a file into `m` (zeroed
 * by the caller) and returns 0, or -1 with "name:line: reason" in err; the
 * caller frees `m` either way (gadpp_map_parse does).
 */
#ifndef GADPP_HOST_MAP_PARSE_H
#define GADPP_HOST_MAP_PARSE_H

#include <stddef.h>
#include <gadpp_host/map.h>
#include "text.h"

/* Extents beyond a kilometre, or grids beyond 2^15 cells a side, are typos
 * in a planning benchmark; a bound keeps the rasteriser's products in range. */
#define MAP_MAX_EXTENT 1.0e6
#define MAP_MAX_GRID_SIDE 32768
#define MAP_MAX_FIELD_CELLS (256L * 1024L * 1024L)

/* Appends a copy of pts[0..n) as a polygon (m->polygons grows by doubling
 * from *cap). Returns 0, or -1 when out of memory. */
int gadpp_host_map_add_polygon(gadpp_map *m, int *cap, const gadpp_map_point *pts, int n);

/* Parses tokens [first, first+2k) of the current line as k points, each
 * coordinate finite and within MAP_MAX_EXTENT. Returns 0, or -1 with the
 * message ("name:line: what: ...") in err. */
int gadpp_host_map_points(const gadpp_host_lines *L, int first, gadpp_map_point *out, int k,
                          const char *name, const char *what, char *err, size_t errlen);

/* The message for gadpp_host_lines_next's error `rc` (-2: a NUL byte, else
 * out of memory) at the current line. Returns -1. */
int gadpp_host_lines_error(int rc, const gadpp_host_lines *L, const char *name, char *err, size_t errlen);

/* The readers, one per format (maps/FORMAT.md). */
int gadpp_host_map_parse_native(const char *name, const char *buf, size_t len, gadpp_map *m,
                                char *err, size_t errlen);
int gadpp_host_map_parse_movingai(const char *name, const char *buf, size_t len, gadpp_map *m,
                                  char *err, size_t errlen);
int gadpp_host_map_parse_tri(const char *name, const char *buf, size_t len, gadpp_map *m,
                             char *err, size_t errlen);

#endif /* GADPP_HOST_MAP_PARSE_H */
