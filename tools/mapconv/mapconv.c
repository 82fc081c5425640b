/*
 * gadpp-mapconv - converts a MovingAI grid (.map, `type octile`) or a CTU
 * triangle map (.tri, centimetres) to the native format (maps/FORMAT.md).
 *
 *   gadpp-mapconv [--name NAME] [--cell METRES] IN OUT
 *
 * MovingAI cells become merged rectangles, one unit per cell unless --cell
 * gives a side in metres (the map keeps y_down 1, so it draws the same way
 * up); .tri triangles become polygons, scaled from centimetres to metres.
 */
#include <gadpp_host/map.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *fp)
{
    fputs("usage: gadpp-mapconv [--name NAME] [--cell METRES] IN OUT\n"
          "  IN: MovingAI .map (type octile) or CTU .tri (centimetres); OUT: native .map\n",
          fp);
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *name = NULL;
    double cell = 1.0;
    char err[1024];
    gadpp_map m, grid_as_native;
    int i, rc = 1;

    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--name") && i + 1 < argc) {
            name = argv[++i];
        } else if (!strcmp(argv[i], "--cell") && i + 1 < argc) {
            char *end;
            cell = strtod(argv[++i], &end);
            if (*end || !isfinite(cell) || !(cell > 0)) {
                fprintf(stderr, "gadpp-mapconv: --cell \"%s\": expected a positive number of metres\n", argv[i]);
                return 2;
            }
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "gadpp-mapconv: unknown option \"%s\"\n", argv[i]);
            usage(stderr);
            return 2;
        } else if (!in) {
            in = argv[i];
        } else if (!out) {
            out = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (!in || !out) {
        usage(stderr);
        return 2;
    }
    if (gadpp_map_load(in, &m, err, sizeof err)) {
        fprintf(stderr, "gadpp-mapconv: %s\n", err);
        return 1;
    }
    if (name) {
        if (strlen(name) >= sizeof m.name || strpbrk(name, " \t#")) {
            fprintf(stderr, "gadpp-mapconv: --name \"%s\": one word of at most %d characters\n", name,
                    (int)sizeof m.name - 1);
            goto done;
        }
        strcpy(m.name, name);
    }
    if (m.format == GADPP_MAP_NATIVE) {
        fprintf(stderr, "gadpp-mapconv: %s is already a native map\n", in);
        goto done;
    }
    if (m.format == GADPP_MAP_TRI) {
        gadpp_map_scale(&m, 0.01);
        m.resolution = 0.1;
    } else if (cell != 1.0) {
        /* Write the grid once at one unit per cell, read it back as
         * rectangles, then scale those: the grid itself cannot scale. */
        if (gadpp_map_save_native(&m, out, err, sizeof err) ||
            gadpp_map_load(out, &grid_as_native, err, sizeof err)) {
            fprintf(stderr, "gadpp-mapconv: %s\n", err);
            goto done;
        }
        gadpp_map_free(&m);
        m = grid_as_native;
        gadpp_map_scale(&m, cell);
    }
    if (gadpp_map_save_native(&m, out, err, sizeof err)) {
        fprintf(stderr, "gadpp-mapconv: %s\n", err);
        goto done;
    }
    if (m.grid)
        printf("%s: %s %g x %g, %d x %d grid -> %s\n", in, m.name, m.width, m.height, m.grid_w, m.grid_h, out);
    else
        printf("%s: %s %g x %g, %d polygons -> %s\n", in, m.name, m.width, m.height, m.n_polygons, out);
    rc = 0;
done:
    gadpp_map_free(&m);
    return rc;
}
