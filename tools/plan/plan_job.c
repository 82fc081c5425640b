/*
 * plan_job.c - map -> field -> gadpp_plan -> measures, for gadpp-plan and
 * the benchmark (plan_job.h).
 */
#include "plan_job.h"

#include <gadpp/error.h>
#include <gadpp/metrics.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (err && errlen) {
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return -1;
}

double pj_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

double pj_cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

int pj_map_load(pj_map *pm, const char *path, double resolution, char *err, size_t errlen)
{
    memset(pm, 0, sizeof *pm);
    if (gadpp_map_load(path, &pm->map, err, errlen) < 0)
        return -1;
    /* A MovingAI grid's cells are the benchmark: a different resolution
     * would resample the obstacles and change every published optimum. */
    if (pm->map.format == GADPP_MAP_MOVINGAI && resolution > 0 && resolution != 1.0) {
        gadpp_map_free(&pm->map);
        return fail(err, errlen, "%s: --resolution %g: a MovingAI grid is one unit per cell "
                    "(resolution applies to native and .tri maps)", path, resolution);
    }
    if (gadpp_map_to_field(&pm->map, resolution, &pm->field, err, errlen) < 0) {
        gadpp_map_free(&pm->map);
        return -1;
    }
    return 0;
}

void pj_map_free(pj_map *pm)
{
    if (!pm)
        return;
    free(pm->field.cells);
    gadpp_map_free(&pm->map);
    memset(pm, 0, sizeof *pm);
}

int pj_point_check(const pj_map *pm, const char *what, gadpp_vec2 p, char *err, size_t errlen)
{
    const gadpp_field *f = &pm->field;
    int ix, iy;
    double x1 = f->origin.x + (double)f->width * f->resolution;
    double y1 = f->origin.y + (double)f->height * f->resolution;
    if (!isfinite(p.x) || !isfinite(p.y))
        return fail(err, errlen, "%s is not a finite point", what);
    if (gadpp_field_cell_of(f, p, &ix, &iy) < 0)
        return fail(err, errlen, "%s (%g, %g) is outside the map [%g, %g] x [%g, %g]", what,
                    (double)p.x, (double)p.y, (double)f->origin.x, x1, (double)f->origin.y, y1);
    if (gadpp_field_get(f, ix, iy) & GADPP_CELL_OBSTACLE)
        return fail(err, errlen, "%s (%g, %g) lies in an obstacle (cell %d, %d)", what,
                    (double)p.x, (double)p.y, ix, iy);
    return 0;
}

typedef struct sink_buf {
    gadpp_vec2 *pts;
    int n, cap;
} sink_buf;

static int sink_push(void *ctx, gadpp_vec2 p)
{
    sink_buf *b = ctx;
    if (b->n == b->cap) {
        int cap = b->cap ? 2 * b->cap : 256;
        gadpp_vec2 *np = realloc(b->pts, (size_t)cap * sizeof *np);
        if (!np)
            return 1;
        b->pts = np;
        b->cap = cap;
    }
    b->pts[b->n++] = p;
    return 0;
}

int pj_plan(const pj_map *pm, const gadpp_planner_config *cfg, gadpp_vec2 start,
            gadpp_vec2 goal, pj_result *out, char *err, size_t errlen)
{
    const gadpp_field *f = &pm->field;
    gadpp_planner_config c = *cfg;
    gadpp_curve curve;
    void *ws = NULL;
    sink_buf sb = {NULL, 0, 0};
    double t0, c0, horizon;
    int rc;

    memset(out, 0, sizeof *out);
    out->rc = GADPP_ERR_INVAL;
    if (pj_point_check(pm, "start", start, err, errlen) < 0 ||
        pj_point_check(pm, "goal", goal, err, errlen) < 0)
        return -1;
    if (gadpp_planner_check_config(&c) < 0)
        return fail(err, errlen, "invalid planner configuration (population >= 2, "
                    "generations >= 0, radius >= 0, all finite)");
    out->workspace_bytes = gadpp_planner_workspace_size(&c, f->width, f->height);
    if (out->workspace_bytes == 0)
        return fail(err, errlen, "invalid planner configuration for %d x %d cells",
                    f->width, f->height);
    ws = malloc(out->workspace_bytes);
    if (!ws) {
        out->rc = 0;
        return fail(err, errlen, "out of memory for a %zu-byte planner workspace",
                    out->workspace_bytes);
    }
    c0 = pj_cpu_ms();
    t0 = pj_now_ms();
    rc = gadpp_plan(&c, f, start, goal, ws, out->workspace_bytes, &out->plan);
    out->time_ms = pj_now_ms() - t0;
    out->cpu_ms = pj_cpu_ms() - c0;
    free(ws);
    out->rc = rc;
    if (rc == GADPP_ERR_BLOCKED)
        return fail(err, errlen, "start or goal lies within the robot radius %g of an obstacle",
                    (double)c.robot_radius);
    if (rc == GADPP_ERR_NOPATH)
        return fail(err, errlen, "no path found (%d generations, %ld evaluations)",
                    out->plan.generations, out->plan.evaluations);
    if (rc < 0)
        return fail(err, errlen, "planner failed: %s", gadpp_strerror(rc));

    curve = gadpp_plan_curve(&out->plan);
    out->length = gadpp_metric_length(&curve);
    out->grid_length = gadpp_metric_grid_length(&curve, f);
    out->smoothness = gadpp_metric_smoothness(&curve);
    out->max_curvature = gadpp_metric_max_curvature(&curve);
    horizon = (f->width > f->height ? f->width : f->height) * (double)f->resolution;
    out->min_clearance = gadpp_metric_min_clearance(&curve, f, GADPP_CELL_OBSTACLE,
                                                    (gadpp_real)horizon);
    out->path_tol = 0.01 * (c.robot_radius > 0 ? (double)c.robot_radius : (double)f->resolution);
    rc = gadpp_curve_flatten(&curve, (gadpp_real)out->path_tol, sink_push, &sb);
    if (rc != 0) {
        free(sb.pts);
        out->rc = rc < 0 ? rc : 0;
        return fail(err, errlen, rc > 0 ? "out of memory for the path polyline"
                                        : "path flattening failed: %s", gadpp_strerror(rc));
    }
    out->path = sb.pts;
    out->n_path = sb.n;
    if (out->length < 0 || out->grid_length < 0 || out->smoothness < 0 ||
        out->max_curvature < 0 || out->min_clearance < 0)
        return fail(err, errlen, "a path measure failed (malformed curve)");
    return 0;
}

void pj_result_free(pj_result *r)
{
    if (!r)
        return;
    free(r->path);
    r->path = NULL;
    r->n_path = 0;
}
