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
#include <gadpp_host/cli.h>
#include <gadpp_host/map.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "gadpp-mapconv - converts MovingAI, CTU .tri and ROS map_server maps to the native format\n"
    "usage: gadpp-mapconv [--name NAME] [--cell METRES] IN OUT\n"
    "  IN            MovingAI .map (type octile), CTU .tri (centimetres) or ROS map_server\n"
    "                .yaml (with its PGM image; metres)\n"
    "  OUT           the native .map to write (maps/FORMAT.md)\n"
    "  --name NAME   the map's name, one word [the input's]\n"
    "  --cell METRES side of a MovingAI cell [1]\n"
    "  --help, --version\n"
    "exit status: 0 written, 1 bad input, 2 bad arguments\n";

static const gadpp_cli_opt opts[] = {{"--name", 1}, {"--cell", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *name = NULL;
    double cell = 1.0;
    char err[1024];
    gadpp_map m, grid_as_native;
    int r, rc = 1;
    const char *a, *v;
    gadpp_cli cli;

    gadpp_cli_begin(&cli, "gadpp-mapconv", help, opts, 2, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--name")) {
            name = v;
        } else if (gadpp_cli_number("gadpp-mapconv", a, v, 1e-9, 1e9, &cell) < 0) {   /* --cell */
            return 2;
        }
    }
    if (r < 0)
        return cli.status;
    if (argc - cli.operand != 2)
        return gadpp_cli_usage(&cli, "needs IN and OUT");
    in = argv[cli.operand];
    out = argv[cli.operand + 1];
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
    if (m.format == GADPP_MAP_ROS && cell != 1.0) {
        fprintf(stderr, "gadpp-mapconv: --cell is for MovingAI maps; %s is in metres already\n", in);
        goto done;
    }
    if (m.format == GADPP_MAP_TRI) {
        gadpp_map_scale(&m, 0.01);
        m.resolution = 0.1;
    } else if (m.format == GADPP_MAP_MOVINGAI && cell != 1.0) {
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
