/*
 * gadpp-plan - plans one path on a map with the GA planner and reports it.
 *
 *   gadpp-plan --map FILE (--start X,Y --goal X,Y | --scen FILE --scen-index N)
 *              [--seed N] [--mode paper|default] [--radius R] [--population N]
 *              [--generations N] [--resolution R] [--svg FILE] [--json]
 *
 * Exit status: 0 path found, 1 no path (or the planner failed), 2 bad
 * arguments or input files.
 */
#include "plan_job.h"

#include <gadpp/error.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/json.h>
#include <gadpp_host/map.h>
#include <gadpp_host/svg.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "gadpp-plan"

static const char help[] =
    PROG " - plans one path on a map with the GA planner and reports it\n"
    "usage: " PROG " --map FILE (--start X,Y --goal X,Y | --scen FILE --scen-index N)\n"
    "                  [--seed N] [--mode paper|default] [--radius R]\n"
    "                  [--population N] [--generations N] [--resolution R]\n"
    "                  [--svg FILE] [--json]\n"
    "  --map FILE    native .map (metres), MovingAI .map (cells), CTU .tri (centimetres)\n"
    "                or a ROS map_server .yaml (metres; maps/FORMAT.md)\n"
    "  --start X,Y, --goal X,Y   a point in the map's own frame; without them the map's own\n"
    "                start and goal are used when it has them\n"
    "  --scen FILE   MovingAI scenario; row N (0 = first row) gives start and goal at\n"
    "                cell centres: cell (c, r) is the point (c+0.5, r+0.5)\n"
    "  --scen-index N  the row of --scen\n"
    "  --seed N      random seed, 0..4294967295 [1]\n"
    "  --mode M      paper (one Bezier curve, as published) or default [default]\n"
    "  --radius R    robot radius in map units, >= 0 [0]\n"
    "  --population N, --generations N   GA sizes; 0 keeps the mode's default\n"
    "  --resolution R  cell size in map units for native and .tri maps [the map's]\n"
    "  --svg FILE    draw map, path and control points\n"
    "  --json        print one JSON object on stdout instead of text\n"
    "  --help, --version\n"
    "exit status: 0 path found, 1 no path, 2 bad arguments or input\n";

static const gadpp_cli_opt opts[] = {
    {"--map", 1}, {"--scen", 1}, {"--svg", 1}, {"--start", 1}, {"--goal", 1}, {"--mode", 1},
    {"--scen-index", 1}, {"--seed", 1}, {"--population", 1}, {"--generations", 1},
    {"--radius", 1}, {"--resolution", 1}, {"--json", 0}, {NULL, 0}};

static int bad(const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, PROG ": ");
    fprintf(stderr, fmt, a, b);
    fputc('\n', stderr);
    return 2;
}

static int parse_real(const char *opt, const char *s, double lo, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v) || v < lo) {
        char lim[32];
        snprintf(lim, sizeof lim, "%g", lo);
        fprintf(stderr, PROG ": %s \"%s\": expected a finite number >= %s\n", opt, s, lim);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_long(const char *opt, const char *s, long lo, long hi, long *out)
{
    return gadpp_cli_long(PROG, opt, s, lo, hi, out);
}

static int parse_point(const char *opt, const char *s, gadpp_vec2 *out)
{
    char *end;
    double x, y;
    errno = 0;
    x = strtod(s, &end);
    if (end == s || *end != ',' || errno || !isfinite(x))
        goto bad;
    s = end + 1;
    y = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(y))
        goto bad;
    out->x = (gadpp_real)x;
    out->y = (gadpp_real)y;
    return 0;
bad:
    fprintf(stderr, PROG ": %s: expected X,Y with two finite numbers\n", opt);
    return -1;
}

static void to_map_points(const gadpp_vec2 *p, int n, gadpp_map_point *out)
{
    int i;
    for (i = 0; i < n; i++) {
        out[i].x = p[i].x;
        out[i].y = p[i].y;
    }
}

static int write_svg(const char *path, const pj_map *pm, const pj_result *r,
                     gadpp_vec2 start, gadpp_vec2 goal)
{
    gadpp_svg svg;
    char err[512];
    gadpp_map m = pm->map;
    gadpp_map_point *pts;
    int n = r->n_path > r->plan.n_ctrl ? r->n_path : r->plan.n_ctrl;
    gadpp_svg_style ctrl_poly = {"#000000", NULL, 0.8, 0.5, 1};
    gadpp_svg_style path_st = {"#2166ac", NULL, 2.5, 0.9, 0};

    /* The map is drawn with the start and goal of this run. */
    m.has_start = m.has_goal = 1;
    m.start.x = start.x;
    m.start.y = start.y;
    m.goal.x = goal.x;
    m.goal.y = goal.y;
    pts = malloc((size_t)(n > 0 ? n : 1) * sizeof *pts);
    if (!pts) {
        fprintf(stderr, PROG ": %s: out of memory\n", path);
        return -1;
    }
    if (gadpp_svg_begin_map(&svg, path, &m, 900, err, sizeof err) < 0) {
        fprintf(stderr, PROG ": %s\n", err);
        free(pts);
        return -1;
    }
    gadpp_svg_map(&svg, &m);
    to_map_points(r->plan.ctrl, r->plan.n_ctrl, pts);
    gadpp_svg_polyline(&svg, pts, r->plan.n_ctrl, &ctrl_poly);
    gadpp_svg_points(&svg, pts, r->plan.n_ctrl, 3.0, "#000000");
    to_map_points(r->path, r->n_path, pts);
    gadpp_svg_polyline(&svg, pts, r->n_path, &path_st);
    free(pts);
    if (gadpp_svg_end(&svg, err, sizeof err) < 0) {
        fprintf(stderr, PROG ": %s\n", err);
        return -1;
    }
    return 0;
}

static void print_json(const char *map_path, const char *mode, unsigned long seed, double radius,
                       const pj_result *r)
{
    gadpp_map_point *pts;
    int n = r->n_path > r->plan.n_ctrl ? r->n_path : r->plan.n_ctrl;
    pts = malloc((size_t)(n > 0 ? n : 1) * sizeof *pts);
    printf("{\"ok\":true,\"map\":");
    gadpp_json_write_string(stdout, map_path);
    printf(",\"mode\":\"%s\",\"seed\":%lu,\"radius\":%.9g", mode, seed, radius);
    printf(",\"length\":%.9g,\"grid_length\":%.9g,\"smoothness\":%.9g,\"max_curvature\":%.9g",
           r->length, r->grid_length, r->smoothness, r->max_curvature);
    printf(",\"min_clearance\":%.9g,\"time_ms\":%.6g,\"cpu_ms\":%.6g,\"generations\":%d,"
           "\"evaluations\":%ld", r->min_clearance, r->time_ms, r->cpu_ms, r->plan.generations,
           r->plan.evaluations);
    printf(",\"degree\":%d,\"control_points\":", r->plan.degree);
    if (pts) {
        to_map_points(r->plan.ctrl, r->plan.n_ctrl, pts);
        gadpp_json_write_points(stdout, pts, r->plan.n_ctrl);
        printf(",\"path_tolerance\":%.9g,\"path\":", r->path_tol);
        to_map_points(r->path, r->n_path, pts);
        gadpp_json_write_points(stdout, pts, r->n_path);
    }
    printf("}\n");
    free(pts);
}

int main(int argc, char **argv)
{
    const char *map_path = NULL, *scen_path = NULL, *svg_path = NULL, *mode_s = "default";
    long scen_index = -1, seed = 1, population = 0, generations = 0;
    double radius = 0, resolution = 0;
    int has_start = 0, has_goal = 0, json = 0, r, rc = 2;
    const char *a, *v;
    gadpp_cli cli;
    gadpp_vec2 start = {0, 0}, goal = {0, 0};
    gadpp_planner_config cfg;
    gadpp_mode mode = GADPP_MODE_DEFAULT;
    char err[1024];
    pj_map pm;
    pj_result res;

    if (argc < 2) {
        fputs(help, stderr);
        return 2;
    }
    gadpp_cli_begin(&cli, PROG, help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--json")) {
            json = 1;
            continue;
        }
        if (!strcmp(a, "--map")) {
            map_path = v;
        } else if (!strcmp(a, "--scen")) {
            scen_path = v;
        } else if (!strcmp(a, "--svg")) {
            svg_path = v;
        } else if (!strcmp(a, "--start")) {
            if (parse_point(a, v, &start) < 0)
                return 2;
            has_start = 1;
        } else if (!strcmp(a, "--goal")) {
            if (parse_point(a, v, &goal) < 0)
                return 2;
            has_goal = 1;
        } else if (!strcmp(a, "--mode")) {
            if (!strcmp(v, "paper"))
                mode = GADPP_MODE_PAPER;
            else if (!strcmp(v, "default"))
                mode = GADPP_MODE_DEFAULT;
            else
                return bad("--mode \"%s\": unknown mode%s (paper or default)", v, "");
            mode_s = v;
        } else if (!strcmp(a, "--scen-index")) {
            if (parse_long(a, v, 0, INT_MAX, &scen_index) < 0)
                return 2;
        } else if (!strcmp(a, "--seed")) {
            if (parse_long(a, v, 0, 4294967295L, &seed) < 0)
                return 2;
        } else if (!strcmp(a, "--population")) {
            if (parse_long(a, v, 0, 1000000, &population) < 0)
                return 2;
        } else if (!strcmp(a, "--generations")) {
            if (parse_long(a, v, 0, 100000000, &generations) < 0)
                return 2;
        } else if (!strcmp(a, "--radius")) {
            if (parse_real(a, v, 0, &radius) < 0)
                return 2;
        } else if (!strcmp(a, "--resolution")) {
            if (parse_real(a, v, 0, &resolution) < 0)
                return 2;
            if (!(resolution > 0))
                return bad("--resolution \"%s\": must be > 0%s", v, "");
        }
    }
    if (r < 0)
        return cli.status;
    if (!map_path)
        return bad("--map FILE is required%s%s", "", "");
    if (scen_path && (has_start || has_goal))
        return bad("give either --scen or --start/--goal, not both%s%s", "", "");
    if (scen_path && scen_index < 0)
        return bad("--scen needs --scen-index N%s%s", "", "");
    if (!scen_path && scen_index >= 0)
        return bad("--scen-index needs --scen FILE%s%s", "", "");
    if (has_start != has_goal)
        return bad("give both --start and --goal%s%s", "", "");

    if (pj_map_load(&pm, map_path, resolution, err, sizeof err) < 0) {
        fprintf(stderr, PROG ": %s\n", err);
        return 2;
    }
    if (scen_path) {
        gadpp_movingai_scen sc;
        const gadpp_movingai_scen_entry *e;
        if (gadpp_movingai_scen_load(scen_path, &sc, err, sizeof err) < 0) {
            fprintf(stderr, PROG ": %s\n", err);
            goto out;
        }
        if (scen_index >= sc.n) {
            fprintf(stderr, PROG ": --scen-index %ld: %s has rows 0..%d\n", scen_index, scen_path,
                    sc.n - 1);
            gadpp_movingai_scen_free(&sc);
            goto out;
        }
        e = &sc.entries[scen_index];
        if (pm.map.format != GADPP_MAP_MOVINGAI || e->map_w != pm.map.grid_w ||
            e->map_h != pm.map.grid_h) {
            fprintf(stderr, PROG ": %s row %ld is for a %d x %d MovingAI map, %s is not one\n",
                    scen_path, scen_index, e->map_w, e->map_h, map_path);
            gadpp_movingai_scen_free(&sc);
            goto out;
        }
        start.x = (gadpp_real)(e->start_x + 0.5);
        start.y = (gadpp_real)(e->start_y + 0.5);
        goal.x = (gadpp_real)(e->goal_x + 0.5);
        goal.y = (gadpp_real)(e->goal_y + 0.5);
        gadpp_movingai_scen_free(&sc);
    } else if (!has_start) {
        if (!pm.map.has_start || !pm.map.has_goal) {
            fprintf(stderr, PROG ": %s has no start and goal: give --start X,Y --goal X,Y\n",
                    map_path);
            goto out;
        }
        start.x = (gadpp_real)pm.map.start.x;
        start.y = (gadpp_real)pm.map.start.y;
        goal.x = (gadpp_real)pm.map.goal.x;
        goal.y = (gadpp_real)pm.map.goal.y;
    }

    gadpp_planner_default_config(&cfg, mode);
    cfg.seed = (uint32_t)seed;
    cfg.robot_radius = (gadpp_real)radius;
    if (population)
        cfg.population = (int)population;
    if (generations)
        cfg.generations = (int)generations;
    if (pj_point_check(&pm, "start", start, err, sizeof err) < 0 ||
        pj_point_check(&pm, "goal", goal, err, sizeof err) < 0) {
        fprintf(stderr, PROG ": %s: %s\n", map_path, err);
        goto out;
    }
    if (pj_plan(&pm, &cfg, start, goal, &res, err, sizeof err) < 0) {
        fprintf(stderr, PROG ": %s: %s\n", map_path, err);
        rc = res.rc == GADPP_ERR_INVAL ? 2 : 1;
        if (json) {
            printf("{\"ok\":false,\"error\":");
            gadpp_json_write_string(stdout, err);
            printf("}\n");
        }
        pj_result_free(&res);
        goto out;
    }
    /* The drawing first, so that a failed one leaves no report behind. */
    if (svg_path && write_svg(svg_path, &pm, &res, start, goal) < 0) {
        pj_result_free(&res);
        goto out;
    }
    rc = 0;
    if (json) {
        print_json(map_path, mode_s, (unsigned long)seed, radius, &res);
    } else {
        printf("map %s (%d x %d cells of %g), %s mode, seed %ld, radius %g\n", map_path,
               pm.field.width, pm.field.height, (double)pm.field.resolution, mode_s, seed, radius);
        printf("start (%g, %g) goal (%g, %g)\n", (double)start.x, (double)start.y,
               (double)goal.x, (double)goal.y);
        printf("length %.4f, grid length %.1f cells, smoothness %.4g, max curvature %.4g, "
               "min clearance %.4f\n", res.length, res.grid_length, res.smoothness,
               res.max_curvature, res.min_clearance);
        printf("%d control points (degree %d), %d generations, %ld evaluations, %.2f ms\n",
               res.plan.n_ctrl, res.plan.degree, res.plan.generations, res.plan.evaluations,
               res.time_ms);
    }
    pj_result_free(&res);
out:
    pj_map_free(&pm);
    return rc;
}
