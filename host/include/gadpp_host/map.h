/*
 * map.h - maps as files describe them, on the host (the core never parses).
 *
 * Four formats, told apart by extension and checked by content:
 *  - native `.map` text in metres (first line `gadpp-map 1`; maps/FORMAT.md),
 *  - MovingAI `.map` grids (first line `type octile`): x = column, y = row,
 *    cell (c, r) covers [c, c+1] x [r, r+1], one unit per cell,
 *  - CTU `.tri`: one obstacle triangle per line, `x1 y1 x2 y2 x3 y3`, in
 *    centimetres, kept in the file's units,
 *  - ROS map_server `.yaml` (or `.yml`) naming a PGM image, in metres: the
 *    blocked pixels (occupied or unknown) become rectangles (map_ros.c).
 *
 * A loader never crashes on a malformed file and never returns a silently
 * empty map: it fails with "FILE:LINE: reason" in the caller's buffer.
 */
#ifndef GADPP_HOST_MAP_H
#define GADPP_HOST_MAP_H

#include <stddef.h>
#include <stdint.h>
#include <gadpp/field.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gadpp_map_point {
    double x;
    double y;
} gadpp_map_point;

typedef struct gadpp_map_polygon {
    int n;                      ///< vertices, >= 3
    gadpp_map_point *pts;       ///< owned by the map
} gadpp_map_polygon;

typedef struct gadpp_map_circle {
    gadpp_map_point c;
    double r;
} gadpp_map_circle;

typedef enum gadpp_map_format {
    GADPP_MAP_NATIVE = 0,
    GADPP_MAP_MOVINGAI = 1,
    GADPP_MAP_TRI = 2,
    GADPP_MAP_ROS = 3           ///< read only by gadpp_map_load: the YAML names an image file
} gadpp_map_format;

typedef struct gadpp_map {
    char name[64];
    gadpp_map_format format;
    double origin_x, origin_y;  ///< lower corner of the field, map units
    double width, height;       ///< extent of the field, map units
    double resolution;          ///< suggested cell size, map units (1 for MovingAI)
    int has_start, has_goal;
    gadpp_map_point start, goal;
    int y_down;                 ///< 1 when y grows down the page (MovingAI rows)
    int n_polygons;
    gadpp_map_polygon *polygons;
    int n_circles;
    gadpp_map_circle *circles;
    int grid_w, grid_h;         ///< raw blocked cells (MovingAI), 0 otherwise
    uint8_t *grid;              ///< grid_w*grid_h, 1 = blocked, row-major, owned
} gadpp_map;

/// Loads `path` into *m (zeroed first). Returns 0, or -1 with a message
/// "path:line: reason" in err[errlen]. *m holds nothing to free on failure.
int gadpp_map_load(const char *path, gadpp_map *m, char *err, size_t errlen);

/// Parses an in-memory buffer as the given format; `name` is used in errors.
int gadpp_map_parse(const char *name, const char *buf, size_t len,
                    gadpp_map_format fmt, gadpp_map *m, char *err, size_t errlen);

/// Writes the map in the native format. Returns 0 or -1 with err set.
int gadpp_map_save_native(const gadpp_map *m, const char *path, char *err, size_t errlen);

/// Frees what the map owns and zeroes it. NULL-safe.
void gadpp_map_free(gadpp_map *m);

/// Rasterises the map into a newly allocated field at `resolution` (<= 0:
/// the map's own), marking GADPP_CELL_STATIC. The caller frees f->cells.
/// Returns 0 or -1 with err set (for example a grid too large to allocate).
int gadpp_map_to_field(const gadpp_map *m, double resolution, gadpp_field *f,
                       char *err, size_t errlen);

/// Multiplies every coordinate, length and the resolution by `factor` (> 0;
/// otherwise nothing changes): a `.tri` map in centimetres becomes metres
/// with 0.01. The grid is left as it is (its cells stay one unit each).
void gadpp_map_scale(gadpp_map *m, double factor);

/// MovingAI benchmark problems (`.scen`, version 1): start/goal pairs with
/// their optimal lengths. Not a GADPP scenario (gadpp_host/scenario.h,
/// `.scn`: a map with moving obstacles and sensor nodes, gadpp_scn_*).
typedef struct gadpp_movingai_scen_entry {
    int bucket;
    int map_w, map_h;
    int start_x, start_y, goal_x, goal_y;   ///< cells
    double optimal;                          ///< octile optimum, cells
} gadpp_movingai_scen_entry;

typedef struct gadpp_movingai_scen {
    int n;
    gadpp_movingai_scen_entry *entries;   ///< owned
} gadpp_movingai_scen;

/// Loads a `.scen` file. Returns 0, or -1 with "path:line: reason".
int gadpp_movingai_scen_load(const char *path, gadpp_movingai_scen *s, char *err, size_t errlen);
/// Parses a `.scen` file held in memory; `name` is used in errors.
int gadpp_movingai_scen_parse(const char *name, const char *buf, size_t len,
                              gadpp_movingai_scen *s, char *err, size_t errlen);
void gadpp_movingai_scen_free(gadpp_movingai_scen *s);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_MAP_H */
