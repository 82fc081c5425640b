/*
 * gadpp-render - draws a map or a scenario, with optional paths and points
 * from a JSON run file or the command line, as SVG.
 *
 *   gadpp-render --map FILE [--path RUN.json] [--points "x,y;x,y"] [--t SECONDS]
 *                [--width PX] -o OUT.svg
 *
 * FILE is a map (.map native or MovingAI, .tri) or a scenario (.scn; drawn
 * at time --t). RUN.json is an object whose members are arrays of points
 * ([x, y] or {"x":..,"y":..}); "path", "trajectory", "control_points" /
 * "points" get their own colours, any other point array is drawn grey. A
 * top-level array is one path.
 */
#include <gadpp_host/cli.h>
#include <gadpp_host/json.h>
#include <gadpp_host/map.h>
#include <gadpp_host/scenario.h>
#include <gadpp_host/svg.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "gadpp-render - draws a map, a scenario or a plan to SVG\n"
    "usage: gadpp-render --map FILE [--path RUN.json] [--points \"x,y;x,y;...\"] [--t SECONDS]\n"
    "                    [--width PX] -o OUT.svg\n"
    "  --map FILE     native or MovingAI .map, CTU .tri, ROS map_server .yaml, or a .scn\n"
    "                 scenario (drawn at time --t)\n"
    "  --path RUN.json  draw the paths of a gadpp-plan --json or a run summary\n"
    "  --points P     control points to draw, \"x,y;x,y;...\"\n"
    "  --t SECONDS    scenario time to draw [0]\n"
    "  --width PX     picture width [900]\n"
    "  -o OUT.svg     the picture to write\n"
    "  --help, --version\n"
    "exit status: 0 written, 1 bad input file, 2 bad arguments\n";

static const gadpp_cli_opt opts[] = {{"--map", 1}, {"--path", 1}, {"--points", 1}, {"-o", 1},
                                     {"--t", 1}, {"--width", 1}, {NULL, 0}};

/* "x,y;x,y;..." into a new array. Returns the count, or -1 naming the bad pair. */
static int parse_points_arg(const char *arg, gadpp_map_point **out)
{
    int n = 1, k = 0;
    const char *c;
    char *dup, *save = NULL, *tok;
    gadpp_map_point *p;
    for (c = arg; *c; c++)
        n += *c == ';';
    p = malloc((size_t)n * sizeof *p);
    dup = strdup(arg);
    if (!p || !dup) {
        free(p);
        free(dup);
        return -1;
    }
    for (tok = strtok_r(dup, ";", &save); tok; tok = strtok_r(NULL, ";", &save)) {
        char *end;
        double x = strtod(tok, &end), y;
        if (end == tok || *end != ',') {
            fprintf(stderr, "gadpp-render: --points: \"%s\" is not x,y\n", tok);
            goto bad;
        }
        tok = end + 1;
        y = strtod(tok, &end);
        if (end == tok || (*end && *end != ' ') || !isfinite(x) || !isfinite(y)) {
            fprintf(stderr, "gadpp-render: --points: \"%s\" is not a finite y\n", tok);
            goto bad;
        }
        p[k].x = x;
        p[k].y = y;
        k++;
    }
    free(dup);
    if (k == 0) {
        free(p);
        fprintf(stderr, "gadpp-render: --points: no points\n");
        return -1;
    }
    *out = p;
    return k;
bad:
    free(dup);
    free(p);
    return -1;
}

static void draw_run(gadpp_svg *svg, const gadpp_json *root)
{
    char err[256];
    gadpp_map_point *pts;
    int i, n;
    if (root->type == GADPP_JSON_ARRAY) {
        gadpp_svg_style st = {"#2166ac", NULL, 2.5, 0.9, 0};
        n = gadpp_json_points(root, &pts, err, sizeof err);
        if (n >= 0) {
            gadpp_svg_polyline(svg, pts, n, &st);
            free(pts);
        }
        return;
    }
    for (i = 0; i < root->n; i++) {
        const gadpp_json *m = &root->child[i];
        if (m->type != GADPP_JSON_ARRAY || (n = gadpp_json_points(m, &pts, err, sizeof err)) < 0)
            continue;
        if (!strcmp(m->key, "control_points") || !strcmp(m->key, "points")) {
            gadpp_svg_style poly = {"#000000", NULL, 0.8, 0.5, 1};
            gadpp_svg_polyline(svg, pts, n, &poly);
            gadpp_svg_points(svg, pts, n, 3.5, "#000000");
        } else {
            gadpp_svg_style st = {"#999999", NULL, 1.5, 0.8, 0};
            if (!strcmp(m->key, "path")) {
                st.stroke = "#2166ac";
                st.width = 2.5;
            } else if (!strcmp(m->key, "trajectory")) {
                st.stroke = "#f46d43";
                st.width = 2;
            }
            gadpp_svg_polyline(svg, pts, n, &st);
        }
        free(pts);
    }
}

int main(int argc, char **argv)
{
    const char *map_path = NULL, *run_path = NULL, *points_arg = NULL, *out = NULL;
    double t = 0, width = 900;
    char err[1024];
    gadpp_map map;
    gadpp_scenario scn;
    gadpp_json *run = NULL;
    gadpp_map_point *pts = NULL;
    gadpp_svg svg;
    int npts = 0, is_scn, r, rc = 1;
    const char *a, *v;
    gadpp_cli cli;
    const char *ext;

    gadpp_cli_begin(&cli, "gadpp-render", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--map")) {
            map_path = v;
        } else if (!strcmp(a, "--path")) {
            run_path = v;
        } else if (!strcmp(a, "--points")) {
            points_arg = v;
        } else if (!strcmp(a, "-o")) {
            out = v;
        } else {   /* --t, --width */
            double x;
            if (gadpp_cli_number("gadpp-render", a, v, 0, 1e9, &x) < 0)
                return 2;
            if (a[2] == 't')
                t = x;
            else
                width = x;
        }
    }
    if (r < 0)
        return cli.status;
    if (!map_path || !out)
        return gadpp_cli_usage(&cli, "%s is required", map_path ? "-o OUT.svg" : "--map FILE");
    ext = strrchr(map_path, '.');
    is_scn = ext && !strcmp(ext, ".scn");
    memset(&map, 0, sizeof map);
    memset(&scn, 0, sizeof scn);
    if (is_scn ? gadpp_scenario_load(map_path, &scn, err, sizeof err) : gadpp_map_load(map_path, &map, err, sizeof err)) {
        fprintf(stderr, "gadpp-render: %s\n", err);
        return 1;
    }
    if (run_path && gadpp_json_load(run_path, &run, err, sizeof err)) {
        fprintf(stderr, "gadpp-render: %s\n", err);
        goto done;
    }
    if (run && run->type != GADPP_JSON_OBJECT && run->type != GADPP_JSON_ARRAY) {
        fprintf(stderr, "gadpp-render: %s: expected an object of point arrays or an array of points\n", run_path);
        goto done;
    }
    if (points_arg && (npts = parse_points_arg(points_arg, &pts)) < 0)
        goto done;
    if (gadpp_svg_begin_map(&svg, out, is_scn ? &scn.map : &map, width, err, sizeof err)) {
        fprintf(stderr, "gadpp-render: %s\n", err);
        goto done;
    }
    if (is_scn)
        gadpp_svg_scenario(&svg, &scn, t);
    else
        gadpp_svg_map(&svg, &map);
    if (run)
        draw_run(&svg, run);
    if (npts > 0) {
        gadpp_svg_style poly = {"#000000", NULL, 0.8, 0.5, 1};
        gadpp_svg_polyline(&svg, pts, npts, &poly);
        gadpp_svg_points(&svg, pts, npts, 3.5, "#000000");
    }
    if (gadpp_svg_end(&svg, err, sizeof err)) {
        fprintf(stderr, "gadpp-render: %s: %s\n", out, err);
        goto done;
    }
    rc = 0;
done:
    free(pts);
    gadpp_json_free(run);
    gadpp_map_free(&map);
    gadpp_scenario_free(&scn);
    return rc;
}
