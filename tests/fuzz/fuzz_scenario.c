/* fuzz_scenario.c - libFuzzer entry for the scenario parser; its map lines
 * resolve against tests/data/maps (GADPP_FUZZ_MAPDIR), and every obstacle of
 * an accepted scenario is sampled over its duration. */
#include <gadpp_host/scenario.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef GADPP_FUZZ_MAPDIR
#define GADPP_FUZZ_MAPDIR "tests/data/maps"
#endif

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    gadpp_scenario s;
    char err[512];
    if (gadpp_scenario_parse("fuzz", GADPP_FUZZ_MAPDIR, (const char *)data, size, &s, err, sizeof err) == 0) {
        int i, k;
        for (i = 0; i < s.n_obstacles; i++)
            for (k = 0; k <= 16; k++) {
                double x, y, vx, vy;
                gadpp_scn_obstacle_at(&s.obstacles[i], s.duration * k / 16.0, &x, &y, &vx, &vy);
                if (!isfinite(x) || !isfinite(y) || !isfinite(vx) || !isfinite(vy))
                    abort();
            }
        gadpp_scenario_free(&s);
    } else if (strncmp(err, "fuzz", 4) != 0) {
        abort();
    }
    return 0;
}
