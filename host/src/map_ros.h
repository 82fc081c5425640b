/*
 * map_ros.h - the ROS map_server reader behind gadpp_map_load (a `.yaml`
 * path), and its PGM decoder. Internal to the host library: users reach it
 * through gadpp_host/map.h. Format: maps/FORMAT.md; details in map_ros.c.
 */
#ifndef GADPP_HOST_MAP_ROS_H
#define GADPP_HOST_MAP_ROS_H

#include <stddef.h>
#include <gadpp_host/map.h>

/// A grey image: w x h pixels, row 0 at the top, values 0..maxval.
typedef struct gadpp_host_pgm {
    int w, h, maxval;
    unsigned char *px;          ///< owned, w*h bytes
} gadpp_host_pgm;

/// Decodes a P5 or P2 PGM (maxval 1..255) held in buf[0..len). Returns 0
/// with *img filled (free img->px), or -1 with "name:line: reason" in err
/// and nothing to free.
int gadpp_host_pgm_parse(const char *name, const unsigned char *buf, size_t len, gadpp_host_pgm *img,
                         char *err, size_t errlen);

/// Loads the map_server YAML at `path` and the image it names into *m
/// (format GADPP_MAP_ROS, metres, blocked pixels as rectangles). Returns 0,
/// or -1 with "file:line: reason" (the YAML's line; an image error names
/// the YAML's `image` line and the image's own) and *m empty.
int gadpp_host_map_load_ros(const char *path, gadpp_map *m, char *err, size_t errlen);

#endif /* GADPP_HOST_MAP_ROS_H */
