/*
 * svg.h - draws maps and runs as SVG, for tools and the simulation.
 *
 * One drawing is a gadpp_svg writing to a file: begin with the world window
 * (map units), draw in world coordinates, end. The writer maps world to
 * pixels itself (y up unless the window says y_down), so text is never
 * mirrored. Colours are CSS colour strings (`#1f77b4`, `red`,
 * `rgb(10,20,30)`); anything else is replaced by black rather than written
 * into the file. Drawing calls after a write error do nothing; the error is
 * reported by gadpp_svg_end. Not thread-safe per drawing; no globals.
 */
#ifndef GADPP_HOST_SVG_H
#define GADPP_HOST_SVG_H

#include <stddef.h>
#include <stdio.h>
#include "map.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gadpp_svg {
    FILE *fp;
    double x0, y0, w, h;    ///< world window, map units
    int y_down;             ///< 1: world y grows down the page (MovingAI)
    double scale;           ///< pixels per map unit
    double margin;          ///< pixels around the window
    int failed;
} gadpp_svg;

/// Line and fill settings. NULL colour means none; width in pixels;
/// opacity in [0, 1] (out-of-range values are clamped).
typedef struct gadpp_svg_style {
    const char *stroke;
    const char *fill;
    double width;
    double opacity;
    int dashed;
} gadpp_svg_style;

/// Opens `path` and writes the header for the world window [x0, x0+w] x
/// [y0, y0+h] drawn `px_wide` pixels wide. Returns 0, or -1 with err set
/// (unwritable path, empty window, NaN).
int gadpp_svg_begin(gadpp_svg *s, const char *path, double x0, double y0, double w, double h,
                    int y_down, double px_wide, char *err, size_t errlen);

/// begin() on the map's own extent and orientation.
int gadpp_svg_begin_map(gadpp_svg *s, const char *path, const gadpp_map *m, double px_wide,
                        char *err, size_t errlen);

/// Draws the map: free area, its boundary, polygons, circles, the blocked
/// cells of a grid as merged rectangles, start (green) and goal (red), and
/// the map's name as a caption.
void gadpp_svg_map(gadpp_svg *s, const gadpp_map *m);

void gadpp_svg_polyline(gadpp_svg *s, const gadpp_map_point *pts, int n, const gadpp_svg_style *st);
void gadpp_svg_polygon(gadpp_svg *s, const gadpp_map_point *pts, int n, const gadpp_svg_style *st);
/// Circle of radius r in map units (sensor ranges, obstacles).
void gadpp_svg_circle(gadpp_svg *s, double x, double y, double r, const gadpp_svg_style *st);
/// Dots of radius r_px pixels (control points), the same size at any zoom.
void gadpp_svg_points(gadpp_svg *s, const gadpp_map_point *pts, int n, double r_px, const char *color);
/// Text at (x, y), size in pixels; XML special characters are escaped.
void gadpp_svg_label(gadpp_svg *s, double x, double y, const char *text, const char *color, double size_px);

/// Draws a scenario at time t: its map, the sensor nodes coloured by
/// cluster with their sensing range, each obstacle's scripted track (thin)
/// and its shape at t (hidden obstacles dashed), and the robot's start and
/// goal with a disc of its radius.
void gadpp_svg_scenario(gadpp_svg *s, const gadpp_scenario *sc, double t);

/// Closes the drawing. Returns 0, or -1 with err set when a write failed.
int gadpp_svg_end(gadpp_svg *s, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_SVG_H */
