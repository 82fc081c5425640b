/*
 * gadpp-soakgen - writes the randomized dynamic scenario of one seed and
 * checks it loads.
 *
 *   gadpp-soakgen --seed N --maps DIR --out FILE.scn
 *
 * Prints "seed N map M obstacles K hidden H max_speed V duration D" on
 * success. Exit status 0, 1 when the generated scenario does not load (a
 * generator bug: the loader's message is printed), 2 on bad arguments.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/scenario.h>

#include "soakgen.h"

int main(int argc, char **argv)
{
    static char text[64 * 1024];
    const char *maps = NULL, *outp = NULL;
    unsigned long seed = 0;
    soak_gen_info info;
    gadpp_scenario scn;
    char err[600];
    FILE *f;
    int i, n;

    for (i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--seed")) {
            char *end;
            errno = 0;
            seed = strtoul(argv[i + 1], &end, 10);
            if (errno || *end || end == argv[i + 1] || seed == 0 || seed > 1000000000UL) {
                fprintf(stderr, "gadpp-soakgen: --seed '%s': expected 1..1000000000\n",
                        argv[i + 1]);
                return 2;
            }
        } else if (!strcmp(argv[i], "--maps")) {
            maps = argv[i + 1];
        } else if (!strcmp(argv[i], "--out")) {
            outp = argv[i + 1];
        } else {
            break;
        }
    }
    if (i != argc || !seed || !maps || !outp) {
        fprintf(stderr, "usage: gadpp-soakgen --seed N --maps DIR --out FILE.scn\n");
        return 2;
    }
    n = soak_gen((unsigned)seed, maps, text, sizeof text, &info, err, sizeof err);
    if (n < 0) {
        fprintf(stderr, "gadpp-soakgen: %s\n", err);
        return 2;
    }
    f = fopen(outp, "w");
    if (!f || fwrite(text, 1, (size_t)n, f) != (size_t)n || fclose(f)) {
        fprintf(stderr, "gadpp-soakgen: %s: %s\n", outp, strerror(errno));
        return 2;
    }
    if (gadpp_scenario_load(outp, &scn, err, sizeof err)) {
        fprintf(stderr, "gadpp-soakgen: seed %lu gave a scenario that does not load: %s\n", seed,
                err);
        return 1;
    }
    gadpp_scenario_free(&scn);
    printf("seed %lu map %s obstacles %d hidden %d max_speed %.2f duration %g\n", seed, info.map,
           info.n_obstacles, info.n_hidden, info.max_speed, info.duration);
    return 0;
}
