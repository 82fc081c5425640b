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

#include <gadpp_host/cli.h>
#include <gadpp_host/scenario.h>

#include "soakgen.h"

static const char help[] =
    "gadpp-soakgen - writes one randomized dynamic scenario for the soak runs\n"
    "usage: gadpp-soakgen --seed N --maps DIR --out FILE.scn\n"
    "  --seed N        1..1000000000; the same seed writes the same scenario\n"
    "  --maps DIR      where the scenario's map files are\n"
    "  --out FILE.scn  the scenario to write\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--seed", 1}, {"--maps", 1}, {"--out", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    static char text[64 * 1024];
    const char *maps = NULL, *outp = NULL;
    unsigned long seed = 0;
    soak_gen_info info;
    gadpp_scenario scn;
    char err[600];
    FILE *f;
    int n, r;
    const char *a, *v;
    gadpp_cli cli;

    gadpp_cli_begin(&cli, "gadpp-soakgen", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        long x;
        if (!strcmp(a, "--maps")) {
            maps = v;
        } else if (!strcmp(a, "--out")) {
            outp = v;
        } else if (gadpp_cli_long("gadpp-soakgen", a, v, 1, 1000000000L, &x) < 0) {   /* --seed */
            return 2;
        } else {
            seed = (unsigned long)x;
        }
    }
    if (r < 0)
        return cli.status;
    if (!seed || !maps || !outp)
        return gadpp_cli_usage(&cli, "--seed, --maps and --out are required");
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
