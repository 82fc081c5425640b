/*
 * soakgen.h - randomized dynamic scenarios for soak runs, one per seed.
 *
 * A seed picks the map (the paper's open 50 m field for most seeds, the
 * Hidden_U and Geometry benchmark maps for every fifth seed and every fifth
 * plus three), then 1..8 obstacles with random shape, size, motion (once,
 * loop, bounce), speed and appear/disappear times. No obstacle's swept path
 * ever comes within its radius + the robot's radius + SOAK_GEN_CLEARANCE of
 * the robot's start or goal, so no obstacle spawns on them, nor parks on
 * them later. On the benchmark maps obstacles keep moving or leave, so
 * that a corridor is never blocked for good.
 *
 * The text follows maps/FORMAT.md with the map given by absolute path; the
 * caller can load it with gadpp_scenario_parse. One seed always gives the
 * same text. Reentrant; reads the map file, no other I/O.
 */
#ifndef SOAK_SOAKGEN_H
#define SOAK_SOAKGEN_H

#include <stddef.h>

/// Metres kept free around start and goal beyond both radii.
#define SOAK_GEN_CLEARANCE 1.5

typedef struct soak_gen_info {
    char map[64];           ///< map name: field-50, Hidden_U or Geometry
    int n_obstacles;
    int n_hidden;           ///< obstacles that appear late or vanish for a while
    double max_speed;       ///< fastest obstacle, m/s
    double duration;        ///< scenario seconds
} soak_gen_info;

/// Writes the scenario of `seed` (>= 1) into buf (NUL-terminated). maps_dir
/// is the folder holding the benchmark maps and scenarios/field-50.map.
/// Returns the text's length, or -1 with err (bad seed, unreadable map,
/// buffer too small). info may be NULL.
int soak_gen(unsigned seed, const char *maps_dir, char *buf, size_t len, soak_gen_info *info,
             char *err, size_t errlen);

/// Distance from point (px, py) to the segment (ax, ay)-(bx, by).
double soak_seg_dist(double px, double py, double ax, double ay, double bx, double by);

#endif /* SOAK_SOAKGEN_H */
