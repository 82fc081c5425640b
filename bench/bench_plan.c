/*
 * gadpp-bench-plan - the planning benchmarks behind `make bench`: tables
 * like the paper's Tables 2-4 on the ten maps, MovingAI scenarios against
 * their optima, scaling with field size and obstacle count, warm replans.
 *
 *   gadpp-bench-plan maps     --out DIR [--radius R] [--seeds N] MAP...
 *   gadpp-bench-plan movingai --out DIR [--every K] [--seed S] MAP...
 *   gadpp-bench-plan scaling  --out DIR [--seeds N]
 *   gadpp-bench-plan replan   --out DIR [--map FILE] [--trials N]
 *
 * Each part writes DIR/<part>.csv (one row per run), DIR/<part>.md (its
 * tables) and DIR/<part>.targets.md (the targets it measures, met or
 * missed); maps also draws SVGs. Progress goes to stderr. Every number is
 * measured here; nothing is tuned to a target.
 */
#include "../tools/plan/plan_job.h"
#include "baseline.h"
#include "ompl_log.h"

#include <gadpp/error.h>
#include <gadpp/field.h>
#include <gadpp/metrics.h>
#include <gadpp/planner.h>
#include <gadpp/rng.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/map.h>
#include <gadpp_host/stats.h>
#include <gadpp_host/svg.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "gadpp-bench-plan"
#define MAX_MAPS 16

/* --ompl-log DIR: the maps part's runs also go to OMPL benchmark logs. */
static ompl_log *g_ompl;

/* ---- small helpers ---- */

static void die(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, PROG ": ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(2);
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p)
        die("out of memory (%zu bytes)", n);
    return p;
}

static FILE *open_out(const char *dir, const char *name)
{
    char path[1024];
    FILE *fp;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    fp = fopen(path, "w");
    if (!fp)
        die("%s: %s", path, strerror(errno));
    return fp;
}

static void close_out(FILE *fp, const char *name)
{
    if (ferror(fp) | fclose(fp))
        die("%s: write failed", name);
}

/* A growable sample of doubles with order statistics. */
typedef struct sample {
    double *v;
    int n, cap;
} sample;

static void s_add(sample *s, double x)
{
    if (s->n == s->cap) {
        s->cap = s->cap ? 2 * s->cap : 16;
        s->v = realloc(s->v, (size_t)s->cap * sizeof *s->v);
        if (!s->v)
            die("out of memory");
    }
    s->v[s->n++] = x;
}

static double s_mean(const sample *s)
{
    double t = 0;
    int i;
    for (i = 0; i < s->n; i++)
        t += s->v[i];
    return s->n ? t / s->n : NAN;
}

/* Quantile q in [0,1] by the nearest-rank rule (gadpp_host/stats.h: p95 of
 * 20 values is the 19th, the median of an even count the lower middle one). */
static double s_quant(const sample *s, double q)
{
    double *c;
    double r;
    if (!s->n)
        return NAN;
    c = xmalloc((size_t)s->n * sizeof *c);
    memcpy(c, s->v, (size_t)s->n * sizeof *c);
    gadpp_stats_sort(c, s->n);
    r = gadpp_stats_rank(c, s->n, q);
    free(c);
    return r;
}

static double s_median(const sample *s)
{
    return s_quant(s, 0.5);
}

static double s_max(const sample *s)
{
    double m = -HUGE_VAL;
    int i;
    for (i = 0; i < s->n; i++)
        if (s->v[i] > m)
            m = s->v[i];
    return s->n ? m : NAN;
}

static void s_free(sample *s)
{
    free(s->v);
    memset(s, 0, sizeof *s);
}

/* "%.Nf" or an en dash for a missing number, into a rotating buffer. */
static const char *num(double v, int prec)
{
    static char buf[16][32];
    static int k;
    char *b = buf[k++ % 16];
    if (!isfinite(v))
        return "–";
    snprintf(b, 32, "%.*f", prec, v);
    return b;
}

static const char *basename_of(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* A copy of f whose cells within `radius` of an obstacle carry
 * GADPP_CELL_INFLATED: the grid the baselines search for a disc robot,
 * inflated by the planner's own function (gadpp_field_inflate). */
static uint8_t *inflated_copy(const gadpp_field *f, double radius, gadpp_field *out)
{
    size_t n = (size_t)f->width * f->height;
    uint8_t *cells = xmalloc(n);
    /* gadpp_field_init zeroes the cells: copy them after. */
    if (gadpp_field_init(out, cells, n, f->width, f->height, f->resolution, f->origin) < 0)
        die("field copy failed");
    memcpy(cells, f->cells, n);
    if (gadpp_field_inflate(out, (gadpp_real)radius, GADPP_CELL_OBSTACLE, GADPP_CELL_INFLATED) < 0)
        die("inflation failed");
    return cells;
}

typedef struct base_run {
    int rc;
    gadpp_baseline_path p;
    double ms;
} base_run;

static void run_astar(const gadpp_field *f, uint8_t mask, gadpp_vec2 s, gadpp_vec2 g, base_run *r)
{
    double t0 = pj_now_ms();
    r->rc = gadpp_baseline_astar(f, mask, s, g, &r->p);
    r->ms = pj_now_ms() - t0;
}

static void run_theta(const gadpp_field *f, uint8_t mask, gadpp_vec2 s, gadpp_vec2 g, base_run *r)
{
    double t0 = pj_now_ms();
    r->rc = gadpp_baseline_theta(f, mask, s, g, &r->p);
    r->ms = pj_now_ms() - t0;
}

static void run_vis(const gadpp_field *f, uint8_t mask, gadpp_vec2 s, gadpp_vec2 g, double ub,
                    base_run *r)
{
    double t0 = pj_now_ms();
    r->rc = gadpp_baseline_visibility(f, mask, s, g, ub, &r->p);
    r->ms = pj_now_ms() - t0;
}

static double blen(const base_run *r)
{
    return r->rc == 0 ? r->p.length : NAN;
}

/* Paths collide when the clearance metric, which may understate by
 * resolution/64, is below the radius by more than that. */
static int clear_of(const pj_result *r, double radius, double res)
{
    return r->min_clearance >= radius - res / 64;
}

static void csv_plan_row(FILE *fp, const char *part, const char *map, int row, const char *mode,
                         double radius, unsigned seed, const pj_result *r, int ok, double res,
                         double optimum)
{
    fprintf(fp, "%s,%s,%d,%s,%g,%u,%d,%d,", part, map, row, mode, radius, seed, ok,
            ok && r->plan.valid);
    if (ok)
        fprintf(fp, "%.6f,%.3f,%.6g,%.6g,%.6f,%d,", r->length, r->grid_length * res, r->smoothness,
                r->max_curvature, r->min_clearance, clear_of(r, radius, res));
    else
        fprintf(fp, ",,,,,,");
    fprintf(fp, "%.4f,%.4f,%d,%ld,%zu,", r->time_ms, r->cpu_ms, r->plan.generations,
            r->plan.evaluations, r->workspace_bytes);
    if (ok && isfinite(optimum) && optimum > 0)
        fprintf(fp, "%.6f", r->length / optimum);
    fprintf(fp, ",%s\n", ok ? "" : gadpp_strerror(r->rc));
}

static void csv_base_row(FILE *fp, const char *part, const char *map, int row, const char *name,
                         double radius, const base_run *b, double optimum)
{
    fprintf(fp, "%s,%s,%d,%s,%g,0,%d,%d,", part, map, row, name, radius, b->rc == 0, b->rc == 0);
    if (b->rc == 0)
        fprintf(fp, "%.6f,,,,,,", b->p.length);
    else
        fprintf(fp, ",,,,,,");
    fprintf(fp, "%.4f,,0,%ld,0,", b->ms, b->p.expanded);
    if (b->rc == 0 && isfinite(optimum) && optimum > 0)
        fprintf(fp, "%.6f", b->p.length / optimum);
    fprintf(fp, ",%s\n", b->rc == 0 ? "" : gadpp_strerror(b->rc));
}

static const char CSV_HEADER[] =
    "part,map,row,planner,radius,seed,ok,valid,length,grid_length_m,smoothness,max_curvature,"
    "min_clearance,collision_free,time_ms,cpu_ms,generations,evaluations_or_expanded,workspace_bytes,"
    "length_over_optimum,error\n";

static void plan_cfg(gadpp_planner_config *c, gadpp_mode mode, unsigned seed, double radius)
{
    gadpp_planner_default_config(c, mode);
    c->seed = seed;
    c->robot_radius = (gadpp_real)radius;
}

static void target(FILE *fp, int met, const char *fmt, ...)
{
    va_list ap;
    fprintf(fp, "| %s | ", met ? "met" : "**MISSED**");
    va_start(ap, fmt);
    vfprintf(fp, fmt, ap);
    va_end(ap);
    fprintf(fp, " |\n");
}

/* ---- the paper's published numbers (Tables 2-4), maps 1..10 ---- */

static const char *const PAPER_METHODS[4] = {"DRAPP", "IFGM", "DSFCC", "GADPP"};
static const double PAPER_LEN[4][10] = {
    {25, 54, 28, 39, 41, 46, 51, 62, 47, 62},
    {27, 50, 33, 29, 46, 42, 38, 71, 62, 59},
    {22, 56, 41, 40, 37, 33, 42, 69, 52, 68},
    {19, 37, 25, 27, 23, 31, 29, 42, 24, 33}};
static const double PAPER_SMOOTH[4][10] = {
    {6, 3.5, 3, 2.4, 2.6, 3.9, 5, 3.5, 6, 5.2},
    {7, 4.6, 4.8, 5, 3.1, 3, 7, 4.4, 7, 6.7},
    {6.8, 5.1, 3.3, 2.7, 2.9, 4.7, 5.2, 4.4, 4.2, 5.1},
    {8, 7.8, 6.6, 5.9, 3.4, 5.5, 7.6, 6.2, 8.4, 7.3}};
static const double PAPER_TIME[4][10] = {
    {1.50, 3.62, 1.92, 2.09, 2.54, 1.91, 2.74, 3.01, 2.80, 2.94},
    {1.26, 2.78, 1.81, 2.00, 2.03, 3.24, 2.88, 2.98, 2.22, 2.47},
    {0.90, 1.94, 1.09, 2.14, 1.41, 1.92, 0.98, 2.24, 1.05, 1.04},
    {0.52, 1.05, 0.75, 1.05, 0.94, 1.27, 0.79, 2.10, 0.79, 0.76}};
/* Table 1's order, by map name. */
static const char *const PAPER_ORDER[10] = {"T_30", "back_and_forth", "Clasp_Center", "Complex",
                                            "Gaps", "Geometry", "Hidden_U", "Slits_easy",
                                            "square_spiral", "Jari_huge"};

static int paper_id(const char *name)
{
    int i;
    for (i = 0; i < 10; i++)
        if (!strcmp(name, PAPER_ORDER[i]))
            return i;
    return -1;
}

/* ---- SVG drawings ---- */

static void to_pts(const gadpp_vec2 *p, int n, gadpp_map_point *o)
{
    int i;
    for (i = 0; i < n; i++) {
        o[i].x = p[i].x;
        o[i].y = p[i].y;
    }
}

static void draw_path_svg(const char *path, const pj_map *pm, const pj_result *r,
                          const base_run *opt)
{
    gadpp_svg svg;
    char err[512];
    int n = r->n_path;
    gadpp_map_point *pts;
    gadpp_svg_style ctrl = {"#000000", NULL, 0.6, 0.45, 1};
    gadpp_svg_style best = {"#d6604d", NULL, 1.5, 0.9, 1};
    gadpp_svg_style gst = {"#2166ac", NULL, 2.5, 0.9, 0};
    if (opt && opt->rc == 0 && opt->p.n > n)
        n = opt->p.n;
    if (r->plan.n_ctrl > n)
        n = r->plan.n_ctrl;
    pts = xmalloc((size_t)(n + 1) * sizeof *pts);
    if (gadpp_svg_begin_map(&svg, path, &pm->map, 700, err, sizeof err) < 0) {
        fprintf(stderr, PROG ": %s\n", err);
        free(pts);
        return;
    }
    gadpp_svg_map(&svg, &pm->map);
    if (opt && opt->rc == 0) {
        to_pts(opt->p.pts, opt->p.n, pts);
        gadpp_svg_polyline(&svg, pts, opt->p.n, &best);
    }
    if (r->n_path) {
        to_pts(r->plan.ctrl, r->plan.n_ctrl, pts);
        gadpp_svg_polyline(&svg, pts, r->plan.n_ctrl, &ctrl);
        gadpp_svg_points(&svg, pts, r->plan.n_ctrl, 2.0, "#000000");
        to_pts(r->path, r->n_path, pts);
        gadpp_svg_polyline(&svg, pts, r->n_path, &gst);
    }
    if (gadpp_svg_end(&svg, err, sizeof err) < 0)
        fprintf(stderr, PROG ": %s\n", err);
    free(pts);
}

/* Grouped bar chart of length / optimum, hand-written SVG. */
static void bar_chart(const char *path, const char *title, int n, const char *const *labels,
                      int nser, const char *const *series, const char *const *colors,
                      const double *val /* [n][nser] */)
{
    FILE *fp = fopen(path, "w");
    double lo = 1.0, hi = 1.0, W = 60.0 * n + 200, H = 360, x0 = 70, y0 = 40, ph = 260;
    int i, k;
    if (!fp) {
        fprintf(stderr, PROG ": %s: %s\n", path, strerror(errno));
        return;
    }
    for (i = 0; i < n * nser; i++)
        if (isfinite(val[i]) && val[i] > hi)
            hi = val[i];
    hi = ceil(hi * 20 + 0.5) / 20;
    fprintf(fp, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                "font-family=\"sans-serif\" font-size=\"11\">\n", W, H + 40);
    fprintf(fp, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    fprintf(fp, "<text x=\"%.0f\" y=\"20\" font-size=\"14\">%s</text>\n", x0, title);
    for (k = 0; k <= 4; k++) {
        double v = lo + (hi - lo) * k / 4, y = y0 + ph - ph * (v - lo) / (hi - lo);
        fprintf(fp, "<line x1=\"%.0f\" x2=\"%.0f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                    "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\">%.3f</text>\n",
                x0, x0 + 60.0 * n, y, y, x0 - 4, y + 4, v);
    }
    for (i = 0; i < n; i++) {
        double bw = 48.0 / nser;
        for (k = 0; k < nser; k++) {
            double v = val[i * nser + k], h;
            if (!isfinite(v))
                continue;
            h = ph * (v - lo) / (hi - lo);
            fprintf(fp, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\">"
                        "<title>%s %s %.4f</title></rect>\n",
                    x0 + 60.0 * i + 6 + bw * k, y0 + ph - h, bw - 1, h > 0 ? h : 0.5, colors[k],
                    labels[i], series[k], v);
        }
        fprintf(fp, "<text x=\"%.1f\" y=\"%.0f\" text-anchor=\"end\" transform=\"rotate(-35 %.1f %.0f)\">%s</text>\n",
                x0 + 60.0 * i + 40, y0 + ph + 14, x0 + 60.0 * i + 40, y0 + ph + 14, labels[i]);
    }
    for (k = 0; k < nser; k++)
        fprintf(fp, "<rect x=\"%.0f\" y=\"%.0f\" width=\"10\" height=\"10\" fill=\"%s\"/>"
                    "<text x=\"%.0f\" y=\"%.0f\">%s</text>\n",
                x0 + 60.0 * n + 5, y0 + 16.0 * k, colors[k], x0 + 60.0 * n + 19, y0 + 16.0 * k + 9,
                series[k]);
    fprintf(fp, "</svg>\n");
    if (ferror(fp) | fclose(fp))
        fprintf(stderr, PROG ": %s: write failed\n", path);
}

/* ---- part 1: the ten maps ---- */

typedef struct map_stats {
    char name[64];
    int id;                       /* paper's Table 1 id - 1, or -1 */
    double res;
    base_run a0, t0, v0, ar, tr;  /* baselines at radius 0 and at the design radius */
    /* [mode][radius index]: 0 default, 1 paper; 0 design radius, 1 radius 0 */
    sample len[2][2], glen[2][2], smooth[2][2], ms[2][2], cpu[2][2], ratio[2][2], evals[2][2];
    int ok[2][2], clear[2][2], runs[2][2];
} map_stats;

/* Runs the baselines and every planner run of one map into *s, writes their
 * CSV rows and the drawing of the first default-mode path (path_<map>.svg). */
static void maps_run_one(map_stats *s, const char *map_file, const char *out, double radius,
                         int seeds, FILE *csv, int *done, int total)
{
    const char *mode_name[2] = {"default", "paper"};
    double radii[2] = {radius, 0};
    int mode, ri, seed;
    pj_map pm;
    gadpp_field fr;
    uint8_t *frc;
    char err[1024];
    gadpp_vec2 start, goal;
    const uint8_t infl = GADPP_CELL_OBSTACLE | GADPP_CELL_INFLATED;
    pj_result first;
    int have_first = 0;

    memset(&first, 0, sizeof first);
    memset(s, 0, sizeof *s);
    if (pj_map_load(&pm, map_file, 0, err, sizeof err) < 0)
        die("%s", err);
    if (!pm.map.has_start || !pm.map.has_goal)
        die("%s: no start and goal", map_file);
    snprintf(s->name, sizeof s->name, "%s", pm.map.name);
    s->id = paper_id(s->name);
    s->res = pm.field.resolution;
    start.x = (gadpp_real)pm.map.start.x;
    start.y = (gadpp_real)pm.map.start.y;
    goal.x = (gadpp_real)pm.map.goal.x;
    goal.y = (gadpp_real)pm.map.goal.y;
    fprintf(stderr, "[maps] %s (%d x %d cells): baselines...\n", s->name, pm.field.width,
            pm.field.height);
    run_astar(&pm.field, GADPP_CELL_OBSTACLE, start, goal, &s->a0);
    run_theta(&pm.field, GADPP_CELL_OBSTACLE, start, goal, &s->t0);
    run_vis(&pm.field, GADPP_CELL_OBSTACLE, start, goal, blen(&s->t0), &s->v0);
    frc = inflated_copy(&pm.field, radius, &fr);
    run_astar(&fr, infl, start, goal, &s->ar);
    run_theta(&fr, infl, start, goal, &s->tr);
    free(frc);
    csv_base_row(csv, "maps", s->name, 0, "astar", 0, &s->a0, blen(&s->v0));
    csv_base_row(csv, "maps", s->name, 0, "theta", 0, &s->t0, blen(&s->v0));
    csv_base_row(csv, "maps", s->name, 0, "visibility", 0, &s->v0, blen(&s->v0));
    csv_base_row(csv, "maps", s->name, 0, "astar", radius, &s->ar, NAN);
    csv_base_row(csv, "maps", s->name, 0, "theta", radius, &s->tr, NAN);
    fprintf(stderr, "[maps] %s: optimum %s (%.0f ms), A* %s, Theta* %s\n", s->name,
            num(blen(&s->v0), 3), s->v0.ms, num(blen(&s->a0), 3), num(blen(&s->t0), 3));
    for (ri = 0; ri < 2; ri++) {
        for (mode = 0; mode < 2; mode++) {
            for (seed = 1; seed <= seeds; seed++) {
                gadpp_planner_config cfg;
                pj_result r;
                int ok;
                plan_cfg(&cfg, mode ? GADPP_MODE_PAPER : GADPP_MODE_DEFAULT, (unsigned)seed,
                         radii[ri]);
                ok = pj_plan(&pm, &cfg, start, goal, &r, err, sizeof err) == 0;
                (*done)++;
                s->runs[mode][ri]++;
                s_add(&s->ms[mode][ri], r.time_ms);
                s_add(&s->cpu[mode][ri], r.cpu_ms);
                if (ok) {
                    s->ok[mode][ri]++;
                    s_add(&s->len[mode][ri], r.length);
                    s_add(&s->glen[mode][ri], r.grid_length * s->res);
                    s_add(&s->smooth[mode][ri], r.smoothness);
                    s_add(&s->evals[mode][ri], (double)r.plan.evaluations);
                    s->clear[mode][ri] += clear_of(&r, radii[ri], s->res);
                    if (ri == 1 && s->v0.rc == 0)
                        s_add(&s->ratio[mode][ri], r.length / s->v0.p.length);
                }
                csv_plan_row(csv, "maps", s->name, 0, mode_name[mode], radii[ri],
                             (unsigned)seed, &r, ok, s->res, ri == 1 ? blen(&s->v0) : NAN);
                if (ompl_log_add(g_ompl, s->name, radii[ri], mode_name[mode], (unsigned)seed, &r,
                                 ok, ok && clear_of(&r, radii[ri], s->res), s->res) < 0)
                    die("--ompl-log: out of memory");
                fprintf(stderr, "[maps %3d/%d] %-15s %-7s r=%.2g seed %2d: %s %s m, %.1f ms\n",
                        *done, total, s->name, mode_name[mode], radii[ri], seed,
                        ok ? "ok  " : "FAIL", ok ? num(r.length, 3) : "–", r.time_ms);
                if (ok && !have_first && mode == 0 && ri == 0) {
                    first = r;
                    have_first = 1;
                } else {
                    pj_result_free(&r);
                }
            }
        }
    }
    {
        char svg[1100];
        snprintf(svg, sizeof svg, "%.900s/path_%.63s.svg", out, s->name);
        if (have_first) {
            draw_path_svg(svg, &pm, &first, &s->v0);
            pj_result_free(&first);
        }
    }
    pj_map_free(&pm);
}

/* maps.md: Tables 2-4 at the design radius (part A) and the point robot
 * against the exact optimum (part B), columns in `order`. */
static void maps_write_md(const char *out, const map_stats *st, const int *order, int no,
                          double radius, int seeds)
{
    FILE *md;
    int i;

    md = open_out(out, "maps.md");
    fprintf(md, "## The ten maps (Table 1, redrawn)\n\n");
    fprintf(md, "Maps `maps/*.map` (0.1 m cells; redrawn, not the CTU originals: see "
                "maps/README.md), start and goal from each file. GA seeds 1..%d for each mode "
                "and radius (%d runs per cell of the tables below). Raw runs: `maps.csv`.\n\n",
            seeds, seeds);
    fprintf(md, "### Part A: robot radius %g m (the radius the maps are designed for)\n\n", radius);
    fprintf(md, "Every path is checked collision-free for a disc of radius %g m: the clearance "
                "metric (gadpp_metric_min_clearance, to the rasterised obstacle cells) must be at "
                "least the radius, less its documented understatement of resolution/64. A* and "
                "Theta* search the grid inflated by the radius (gadpp_field_inflate).\n\n", radius);
    fprintf(md, "**Table 2 (path length).** Ours in metres (mean over successful runs); the "
                "paper's in its own grid-length units (+1 per straight, +1.5 per diagonal step, "
                "cell size not stated), so compare rankings, not numbers. \"grid length\" is our "
                "gadpp_metric_grid_length (the paper's count) times the 0.1 m cell.\n\n| |");
    for (i = 0; i < no; i++)
        fprintf(md, " %d %s |", st[order[i]].id + 1, st[order[i]].name);
    fprintf(md, "\n|---|");
    for (i = 0; i < no; i++)
        fprintf(md, "---|");
#define ROW(label, expr)                         \
    do {                                         \
        fprintf(md, "\n| %s |", label);          \
        for (i = 0; i < no; i++) {               \
            const map_stats *s = &st[order[i]];  \
            (void)s;                             \
            fprintf(md, " %s |", expr);          \
        }                                        \
    } while (0)
    ROW("default mode, m", num(s_mean(&s->len[0][0]), 2));
    ROW("default mode, grid length, m", num(s_mean(&s->glen[0][0]), 2));
    ROW("paper mode, m", num(s_mean(&s->len[1][0]), 2));
    ROW("A* (inflated), m", num(blen(&s->ar), 2));
    ROW("Theta* (inflated), m", num(blen(&s->tr), 2));
    {
        int k;
        for (k = 0; k < 4; k++) {
            char lab[64];
            snprintf(lab, sizeof lab, "paper: %s (Table 2)", PAPER_METHODS[k]);
            ROW(lab, s->id >= 0 ? num(PAPER_LEN[k][s->id], 0) : "–");
        }
    }
    fprintf(md, "\n\n**Success and collision-free runs** (out of %d):\n\n| |", seeds);
    for (i = 0; i < no; i++)
        fprintf(md, " %d |", st[order[i]].id + 1);
    fprintf(md, "\n|---|");
    for (i = 0; i < no; i++)
        fprintf(md, "---|");
    {
        char (*cellbuf)[32] = xmalloc(sizeof(char[32]) * (size_t)no * 4);
        for (i = 0; i < no; i++) {
            const map_stats *s = &st[order[i]];
            snprintf(cellbuf[i * 4 + 0], 32, "%d / %d", s->ok[0][0], s->clear[0][0]);
            snprintf(cellbuf[i * 4 + 1], 32, "%d / %d", s->ok[1][0], s->clear[1][0]);
            snprintf(cellbuf[i * 4 + 2], 32, "%d", s->ok[0][1]);
            snprintf(cellbuf[i * 4 + 3], 32, "%d", s->ok[1][1]);
        }
        fprintf(md, "\n| default mode: found / collision-free |");
        for (i = 0; i < no; i++)
            fprintf(md, " %s |", cellbuf[i * 4 + 0]);
        fprintf(md, "\n| paper mode: found / collision-free |");
        for (i = 0; i < no; i++)
            fprintf(md, " %s |", cellbuf[i * 4 + 1]);
        fprintf(md, "\n| default mode, radius 0: found |");
        for (i = 0; i < no; i++)
            fprintf(md, " %s |", cellbuf[i * 4 + 2]);
        fprintf(md, "\n| paper mode, radius 0: found |");
        for (i = 0; i < no; i++)
            fprintf(md, " %s |", cellbuf[i * 4 + 3]);
        free(cellbuf);
    }
    fprintf(md, "\n\n**Table 3 (smoothness).** Ours: integral of squared curvature along the "
                "path, 1/m, mean over successful runs, lower is smoother (0 for a straight "
                "line). The paper's numbers are a different measure (\"integral of squared "
                "derivative\", higher is better there) and are listed only for reference. A* "
                "and Theta* polylines have kinks: no finite value.\n\n| |");
    for (i = 0; i < no; i++)
        fprintf(md, " %d |", st[order[i]].id + 1);
    fprintf(md, "\n|---|");
    for (i = 0; i < no; i++)
        fprintf(md, "---|");
    ROW("default mode", num(s_mean(&s->smooth[0][0]), 2));
    ROW("paper mode", num(s_mean(&s->smooth[1][0]), 2));
    {
        int k;
        for (k = 0; k < 4; k++) {
            char lab[64];
            snprintf(lab, sizeof lab, "paper: %s (Table 3)", PAPER_METHODS[k]);
            ROW(lab, s->id >= 0 ? num(PAPER_SMOOTH[k][s->id], 1) : "–");
        }
    }
    fprintf(md, "\n\n**Table 4 (run time).** Ours: wall time of one gadpp_plan call on this "
                "machine (2 cores shared with other work), milliseconds, and the CPU time of the planning thread (what the plan costs whatever else runs); the paper's in seconds on its own "
                "hardware.\n\n| |");
    for (i = 0; i < no; i++)
        fprintf(md, " %d |", st[order[i]].id + 1);
    fprintf(md, "\n|---|");
    for (i = 0; i < no; i++)
        fprintf(md, "---|");
    ROW("default mode, median ms", num(s_median(&s->ms[0][0]), 1));
    ROW("default mode, median CPU ms", num(s_median(&s->cpu[0][0]), 1));
    ROW("default mode, max ms", num(s_max(&s->ms[0][0]), 1));
    ROW("default mode, mean evaluations", num(s_mean(&s->evals[0][0]), 0));
    ROW("paper mode, median ms", num(s_median(&s->ms[1][0]), 1));
    ROW("A* (inflated), ms", num(s->ar.ms, 1));
    ROW("Theta* (inflated), ms", num(s->tr.ms, 1));
    {
        int k;
        for (k = 0; k < 4; k++) {
            char lab[64];
            snprintf(lab, sizeof lab, "paper: %s (Table 4), s", PAPER_METHODS[k]);
            ROW(lab, s->id >= 0 ? num(PAPER_TIME[k][s->id], 2) : "–");
        }
    }
    fprintf(md, "\n\n### Part B: point robot (radius 0), length / exact optimum\n\n");
    fprintf(md, "The optimum is the shortest path for a point among the blocked cells "
                "(gadpp_baseline_visibility: visibility graph of the convex obstacle corners, "
                "exact for this grid world). Ratios over successful runs of seeds 1..%d.\n\n| |",
            seeds);
    for (i = 0; i < no; i++)
        fprintf(md, " %d |", st[order[i]].id + 1);
    fprintf(md, "\n|---|");
    for (i = 0; i < no; i++)
        fprintf(md, "---|");
    ROW("optimum, m", num(blen(&s->v0), 3));
    ROW("default mode, mean ratio", num(s_mean(&s->ratio[0][1]), 4));
    ROW("default mode, worst ratio", num(s_max(&s->ratio[0][1]), 4));
    ROW("default mode, median ms", num(s_median(&s->ms[0][1]), 1));
    ROW("paper mode, mean ratio", num(s_mean(&s->ratio[1][1]), 4));
    ROW("A* / optimum", num(blen(&s->a0) / blen(&s->v0), 4));
    ROW("Theta* / optimum", num(blen(&s->t0) / blen(&s->v0), 4));
    ROW("optimum search, ms", num(s->v0.ms, 1));
#undef ROW
    fprintf(md, "\n\nPaper mode is the method as published: one Bezier curve through control "
                "points ordered by x (lib/src/planner.c), which cannot wind back on itself, so "
                "maps whose route doubles back end without a path; that is the method, not a "
                "failure of the run.\n\n"
                "Drawings: `path_<map>.svg`: the default-mode path of seed 1 at radius %g (blue), "
                "its control points (black) and the point-robot optimum (red, dashed) over the "
                "map; `maps_ratio.svg`: length / optimum per map (radius 0).\n\n", radius);
    close_out(md, "maps.md");
}

/* maps_ratio.svg: length / point-robot optimum per map (radius 0). */
static void maps_write_chart(const char *out, const map_stats *st, const int *order, int no)
{
    int i;
    const char *labels[MAX_MAPS];
    const char *series[4] = {"default mean", "default worst", "Theta*", "A*"};
    const char *colors[4] = {"#2166ac", "#67a9cf", "#ef8a62", "#b2182b"};
    double *val = xmalloc(sizeof(double) * (size_t)no * 4);
    char path[1024];
    for (i = 0; i < no; i++) {
        const map_stats *s = &st[order[i]];
        labels[i] = s->name;
        val[i * 4 + 0] = s_mean(&s->ratio[0][1]);
        val[i * 4 + 1] = s_max(&s->ratio[0][1]);
        val[i * 4 + 2] = blen(&s->t0) / blen(&s->v0);
        val[i * 4 + 3] = blen(&s->a0) / blen(&s->v0);
    }
    snprintf(path, sizeof path, "%s/maps_ratio.svg", out);
    bar_chart(path, "Length / point-robot optimum (radius 0), ten maps", no, labels, 4,
              series, colors, val);
    free(val);
}

/* maps.targets.md: the default mode's targets over all maps. */
static void maps_write_targets(const char *out, const map_stats *st, int nmaps, double radius)
{
    FILE *tg;
    sample all_ms_r, all_cpu_r, all_ratio;
    int m, i, def_ok = 0, def_runs = 0, def_clear = 0, def_ok_r = 0;

    memset(&all_ms_r, 0, sizeof all_ms_r);
    memset(&all_cpu_r, 0, sizeof all_cpu_r);
    memset(&all_ratio, 0, sizeof all_ratio);
    for (m = 0; m < nmaps; m++) {
        const map_stats *s = &st[m];
        def_ok += s->ok[0][0] + s->ok[0][1];
        def_ok_r += s->ok[0][0];
        def_runs += s->runs[0][0] + s->runs[0][1];
        def_clear += s->clear[0][0];
        for (i = 0; i < s->ms[0][0].n; i++) {
            s_add(&all_ms_r, s->ms[0][0].v[i]);
            s_add(&all_cpu_r, s->cpu[0][0].v[i]);
        }
        for (i = 0; i < s->ratio[0][1].n; i++)
            s_add(&all_ratio, s->ratio[0][1].v[i]);
    }
    tg = open_out(out, "maps.targets.md");
    target(tg, def_ok == def_runs, "ten maps, default mode: %d / %d plans found (radius %g and 0; target 100%%)",
           def_ok, def_runs, radius);
    target(tg, def_clear == def_ok_r && def_ok_r > 0,
           "ten maps, default mode: %d / %d paths collision-free at radius %g", def_clear, def_ok_r,
           radius);
    target(tg, s_mean(&all_ratio) <= 1.03, "ten maps, default mode, radius 0: mean length / optimum %s (target <= 1.03)",
           num(s_mean(&all_ratio), 4));
    target(tg, s_max(&all_ratio) <= 1.08, "ten maps, default mode, radius 0: worst length / optimum %s (target <= 1.08)",
           num(s_max(&all_ratio), 4));
    target(tg, s_median(&all_ms_r) <= 20, "ten maps, default mode, radius %g: median plan %s ms wall "
           "(target <= 20 ms; max %s ms); CPU time median %s ms", radius, num(s_median(&all_ms_r), 1),
           num(s_max(&all_ms_r), 1), num(s_median(&all_cpu_r), 1));
    close_out(tg, "maps.targets.md");
    s_free(&all_ms_r);
    s_free(&all_cpu_r);
    s_free(&all_ratio);
}

static void map_stats_free(map_stats *s)
{
    int a, b;
    for (a = 0; a < 2; a++)
        for (b = 0; b < 2; b++) {
            s_free(&s->len[a][b]);
            s_free(&s->glen[a][b]);
            s_free(&s->smooth[a][b]);
            s_free(&s->ms[a][b]);
            s_free(&s->cpu[a][b]);
            s_free(&s->ratio[a][b]);
            s_free(&s->evals[a][b]);
        }
    gadpp_baseline_path_free(&s->a0.p);
    gadpp_baseline_path_free(&s->t0.p);
    gadpp_baseline_path_free(&s->v0.p);
    gadpp_baseline_path_free(&s->ar.p);
    gadpp_baseline_path_free(&s->tr.p);
}

/* The ten maps: runs first (maps_run_one), then the reports, each from the
 * collected statistics alone. */
static int part_maps(const char *out, double radius, int seeds, int nmaps, char **maps)
{
    static map_stats st[MAX_MAPS];
    FILE *csv;
    int m, i, total = 2 * 2 * seeds * nmaps, done = 0, order[MAX_MAPS], no = 0;

    if (nmaps > MAX_MAPS)
        die("at most %d maps", MAX_MAPS);
    csv = open_out(out, "maps.csv");
    fputs(CSV_HEADER, csv);
    for (m = 0; m < nmaps; m++)
        maps_run_one(&st[m], maps[m], out, radius, seeds, csv, &done, total);
    close_out(csv, "maps.csv");

    /* Columns in Table 1's order where the maps are the paper's. */
    for (i = 0; i < 10; i++)
        for (m = 0; m < nmaps; m++)
            if (st[m].id == i)
                order[no++] = m;
    for (m = 0; m < nmaps; m++)
        if (st[m].id < 0)
            order[no++] = m;
    maps_write_md(out, st, order, no, radius, seeds);
    maps_write_chart(out, st, order, no);
    maps_write_targets(out, st, nmaps, radius);
    for (m = 0; m < nmaps; m++)
        map_stats_free(&st[m]);
    return 0;
}

/* ---- part 2: MovingAI scenarios ---- */

static int part_movingai(const char *out, int every, unsigned seed, int nmaps, char **maps)
{
    FILE *csv = open_out(out, "movingai.csv"), *md = open_out(out, "movingai.md"), *tg;
    int m, fails_total = 0, rows_total = 0, big_fail = 0;
    sample big_ms, big_cpu, all_ratio;
    char *notes = NULL;
    size_t notes_len = 0;
    memset(&big_ms, 0, sizeof big_ms);
    memset(&big_cpu, 0, sizeof big_cpu);
    memset(&all_ratio, 0, sizeof all_ratio);
    fputs(CSV_HEADER, csv);
    fprintf(md, "## MovingAI scenarios\n\n");
    fprintf(md, "`maps/movingai/` (unmodified benchmark grids, one unit per cell). Rows sampled: "
                "every %dth row of each `.scen` file (rows 0, %d, %d, ...; row 0 is the first "
                "problem after the header), start and goal at cell centres. Radius 0 (the "
                "benchmarks are for a point agent); GA seed %u; one run per row. Raw runs: "
                "`movingai.csv` (column `row`).\n\n", every, every, 2 * every, seed);
    fprintf(md, "| map | cells | rows | A* = .scen optimum | default: found | default: length / optimum, mean (worst) | "
                "default: median / p95 / max ms | default: median CPU ms | paper: found | Theta* / optimum | A* / optimum | optimum search, median ms |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (m = 0; m < nmaps; m++) {
        pj_map pm;
        gadpp_movingai_scen sc;
        char err[1024], spath[1024], rows[4096];
        const char *name = basename_of(maps[m]);
        int i, n = 0, found = 0, pfound = 0, astar_ok = 0, big, rl = 0;
        sample ratio, ms, cpu, tr, ar, vms;
        memset(&ratio, 0, sizeof ratio);
        memset(&cpu, 0, sizeof cpu);
        memset(&ms, 0, sizeof ms);
        memset(&tr, 0, sizeof tr);
        memset(&ar, 0, sizeof ar);
        memset(&vms, 0, sizeof vms);
        snprintf(spath, sizeof spath, "%s.scen", maps[m]);
        if (pj_map_load(&pm, maps[m], 0, err, sizeof err) < 0)
            die("%s", err);
        if (gadpp_movingai_scen_load(spath, &sc, err, sizeof err) < 0)
            die("%s", err);
        big = pm.field.width >= 512 || pm.field.height >= 512;
        rows[0] = 0;
        for (i = 0; i < sc.n; i += every) {
            const gadpp_movingai_scen_entry *e = &sc.entries[i];
            gadpp_vec2 s, g;
            base_run a, t, v;
            gadpp_planner_config cfg;
            pj_result r, rp;
            int ok, pok;
            s.x = (gadpp_real)(e->start_x + 0.5);
            s.y = (gadpp_real)(e->start_y + 0.5);
            g.x = (gadpp_real)(e->goal_x + 0.5);
            g.y = (gadpp_real)(e->goal_y + 0.5);
            run_astar(&pm.field, GADPP_CELL_OBSTACLE, s, g, &a);
            run_theta(&pm.field, GADPP_CELL_OBSTACLE, s, g, &t);
            run_vis(&pm.field, GADPP_CELL_OBSTACLE, s, g, blen(&t), &v);
            s_add(&vms, v.ms);
            if (a.rc == 0 && fabs(a.p.length - e->optimal) <= 1e-5 * e->optimal + 1e-6)
                astar_ok++;
            plan_cfg(&cfg, GADPP_MODE_DEFAULT, seed, 0);
            ok = pj_plan(&pm, &cfg, s, g, &r, err, sizeof err) == 0;
            plan_cfg(&cfg, GADPP_MODE_PAPER, seed, 0);
            pok = pj_plan(&pm, &cfg, s, g, &rp, err, sizeof err) == 0;
            n++;
            rows_total++;
            s_add(&ms, r.time_ms);
            s_add(&cpu, r.cpu_ms);
            if (big) {
                s_add(&big_ms, r.time_ms);
                s_add(&big_cpu, r.cpu_ms);
            }
            if (ok) {
                found++;
                if (v.rc == 0) {
                    s_add(&ratio, r.length / v.p.length);
                    s_add(&all_ratio, r.length / v.p.length);
                }
            } else {
                fails_total++;
                big_fail += big;
                if (rl < (int)sizeof rows - 64)
                    rl += snprintf(rows + rl, sizeof rows - (size_t)rl, "%s%d (%s)", rl ? ", " : "",
                                   i, gadpp_strerror(r.rc));
            }
            pfound += pok;
            if (v.rc == 0) {
                s_add(&tr, blen(&t) / v.p.length);
                s_add(&ar, blen(&a) / v.p.length);
            }
            csv_base_row(csv, "movingai", name, i, "astar", 0, &a, blen(&v));
            csv_base_row(csv, "movingai", name, i, "theta", 0, &t, blen(&v));
            csv_base_row(csv, "movingai", name, i, "visibility", 0, &v, blen(&v));
            csv_plan_row(csv, "movingai", name, i, "default", 0, seed, &r, ok, 1, blen(&v));
            csv_plan_row(csv, "movingai", name, i, "paper", 0, seed, &rp, pok, 1, blen(&v));
            fprintf(stderr, "[movingai] %-18s row %4d: optimum %s (.scen octile %.2f, A* %s), "
                    "default %s %.1f ms, paper %s\n", name, i, num(blen(&v), 2), e->optimal,
                    num(blen(&a), 2), ok ? num(r.length, 2) : "FAIL", r.time_ms, pok ? "ok" : "fail");
            pj_result_free(&r);
            pj_result_free(&rp);
            gadpp_baseline_path_free(&a.p);
            gadpp_baseline_path_free(&t.p);
            gadpp_baseline_path_free(&v.p);
        }
        fprintf(md, "| %s | %d x %d | %d | %d / %d | %d / %d | %s (%s) | %s / %s / %s | %s | %d / %d | %s | %s | %s |\n",
                name, pm.field.width, pm.field.height, n, astar_ok, n, found, n,
                num(s_mean(&ratio), 4), num(s_max(&ratio), 4), num(s_median(&ms), 1),
                num(s_quant(&ms, 0.95), 1), num(s_max(&ms), 1), num(s_median(&cpu), 1), pfound, n,
                num(s_mean(&tr), 4), num(s_mean(&ar), 4), num(s_median(&vms), 1));
        if (rows[0])
            fprintf(stderr, "[movingai] %s: default mode failed on rows %s\n", name, rows);
        if (rows[0]) {
            size_t add = strlen(name) + strlen(rows) + 64;
            char *nn = realloc(notes, notes_len + add);
            if (!nn)
                die("out of memory");
            notes = nn;
            notes_len += (size_t)snprintf(notes + notes_len, add,
                                          "- %s: default mode found no path on rows %s\n", name, rows);
        }
        s_free(&ratio);
        s_free(&ms);
        s_free(&cpu);
        s_free(&tr);
        s_free(&ar);
        s_free(&vms);
        gadpp_movingai_scen_free(&sc);
        pj_map_free(&pm);
    }
    fprintf(md, "\n\"A* = .scen optimum\": rows where the core A* (gadpp/astar.h) reproduces the "
                "published octile optimum to 1e-5. Optimum: the exact any-angle shortest path for a "
                "point (visibility graph, gadpp_baseline_visibility).\n\n");
    if (notes)
        fputs(notes, md);
    free(notes);
    fputc('\n', md);
    close_out(md, "movingai.md");
    close_out(csv, "movingai.csv");
    tg = open_out(out, "movingai.targets.md");
    target(tg, fails_total == 0, "MovingAI sample, default mode: %d / %d plans found (target 100%%)",
           rows_total - fails_total, rows_total);
    target(tg, s_mean(&all_ratio) <= 1.03, "MovingAI sample, default mode: mean length / optimum %s (target <= 1.03)",
           num(s_mean(&all_ratio), 4));
    target(tg, s_max(&all_ratio) <= 1.08, "MovingAI sample, default mode: worst length / optimum %s (target <= 1.08)",
           num(s_max(&all_ratio), 4));
    target(tg, s_median(&big_ms) <= 100 && big_fail == 0,
           "MovingAI 512 x 512 maps, default mode: median plan %s ms wall over %d rows, %d without a path "
           "(target <= 100 ms, all found); CPU time median %s ms", num(s_median(&big_ms), 1), big_ms.n,
           big_fail, num(s_median(&big_cpu), 1));
    close_out(tg, "movingai.targets.md");
    s_free(&big_ms);
    s_free(&big_cpu);
    s_free(&all_ratio);
    return 0;
}

/* ---- part 3: scaling ---- */

/* n random discs of radius 1-3% of the side on an L x L field at 1 m
 * cells, none within 3 m of start or goal. Returns the number of redraws
 * needed until start and goal were connected (A*), or -1 when 50 were not
 * enough. */
static int random_discs(gadpp_field *f, double L, int n, gadpp_rng *rng, gadpp_vec2 s, gadpp_vec2 g)
{
    int redraw;
    for (redraw = 0; redraw < 50; redraw++) {
        base_run a;
        int k = 0, tries = 0;
        gadpp_field_clear(f, GADPP_CELL_ANY);
        while (k < n && tries++ < 100000) {
            gadpp_vec2 c;
            double r = L * (0.01 + 0.02 * (double)gadpp_rng_uniform(rng));
            c.x = (gadpp_real)(L * (double)gadpp_rng_uniform(rng));
            c.y = (gadpp_real)(L * (double)gadpp_rng_uniform(rng));
            if (hypot((double)c.x - s.x, (double)c.y - s.y) < r + 3 ||
                hypot((double)c.x - g.x, (double)c.y - g.y) < r + 3)
                continue;
            gadpp_field_fill_circle(f, c, (gadpp_real)r, GADPP_CELL_STATIC);
            k++;
        }
        run_astar(f, GADPP_CELL_OBSTACLE, s, g, &a);
        gadpp_baseline_path_free(&a.p);
        if (a.rc == 0)
            return redraw;
    }
    return -1;
}

static int part_scaling(const char *out, int seeds)
{
    static const double SIDES[3] = {50, 100, 1000};
    static const int DISCS[3] = {5, 10, 100};
    FILE *csv = open_out(out, "scaling.csv"), *md = open_out(out, "scaling.md");
    int si, di, seed;
    fputs(CSV_HEADER, csv);
    fprintf(md, "## Scaling\n\nSquare fields at 1 m cells, start (1.5, 1.5), goal (L-1.5, L-1.5) "
                "(the paper's Fig. 8 corners), random discs of radius 1-3%% of the side (none "
                "within 3 m of start or goal; a field whose start and goal A* cannot connect is "
                "drawn again, the \"redrawn\" column counts such fields), default mode, radius 0, seeds 1..%d (the field's "
                "discs and the GA use the same seed). Workspace: gadpp_planner_workspace_size.\n\n"
                "| field | discs | redrawn | found | median ms | median CPU ms | max ms | mean evaluations | mean generations | workspace bytes | length / straight line |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n", seeds);
    for (si = 0; si < 3; si++) {
        for (di = 0; di < 3; di++) {
            sample ms, cpu, ev, gen, ratio;
            int found = 0, redraws = 0;
            size_t ws = 0;
            memset(&ms, 0, sizeof ms);
            memset(&cpu, 0, sizeof cpu);
            memset(&ev, 0, sizeof ev);
            memset(&gen, 0, sizeof gen);
            memset(&ratio, 0, sizeof ratio);
            for (seed = 1; seed <= seeds; seed++) {
                pj_map pm;
                int side = (int)SIDES[si];
                size_t n = (size_t)side * side;
                gadpp_vec2 o = {0, 0}, s, g;
                gadpp_rng rng;
                gadpp_planner_config cfg;
                pj_result r;
                char err[512], name[64];
                int ok;
                memset(&pm, 0, sizeof pm);
                pm.field.cells = NULL;
                if (gadpp_field_init(&pm.field, xmalloc(n), n, side, side, 1, o) < 0)
                    die("field init");
                memset(pm.field.cells, 0, n);
                s.x = s.y = (gadpp_real)1.5;
                g.x = g.y = (gadpp_real)(SIDES[si] - 1.5);
                gadpp_rng_seed(&rng, (uint32_t)(seed * 7919 + si * 31 + di));
                redraws += random_discs(&pm.field, SIDES[si], DISCS[di], &rng, s, g) != 0;
                plan_cfg(&cfg, GADPP_MODE_DEFAULT, (unsigned)seed, 0);
                ok = pj_plan(&pm, &cfg, s, g, &r, err, sizeof err) == 0;
                ws = r.workspace_bytes;
                s_add(&ms, r.time_ms);
                s_add(&cpu, r.cpu_ms);
                if (ok) {
                    found++;
                    s_add(&ev, (double)r.plan.evaluations);
                    s_add(&gen, (double)r.plan.generations);
                    s_add(&ratio, r.length / hypot((double)g.x - s.x, (double)g.y - s.y));
                }
                snprintf(name, sizeof name, "square%d-discs%d", side, DISCS[di]);
                csv_plan_row(csv, "scaling", name, 0, "default", 0, (unsigned)seed, &r, ok, 1, NAN);
                fprintf(stderr, "[scaling] %4d m, %3d discs, seed %d: %s %.1f ms, %ld evaluations, %zu bytes%s%s\n",
                        side, DISCS[di], seed, ok ? "ok" : "FAIL", r.time_ms, r.plan.evaluations, ws,
                        ok ? "" : ": ", ok ? "" : err);
                pj_result_free(&r);
                free(pm.field.cells);
            }
            fprintf(md, "| %.0f m (%.0f x %.0f) | %d | %d | %d / %d | %s | %s | %s | %s | %s | %zu | %s |\n",
                    SIDES[si], SIDES[si], SIDES[si], DISCS[di], redraws, found, seeds, num(s_median(&ms), 1),
                    num(s_median(&cpu), 1),
                    num(s_max(&ms), 1), num(s_mean(&ev), 0), num(s_mean(&gen), 1), ws,
                    num(s_mean(&ratio), 4));
            s_free(&ms);
            s_free(&cpu);
            s_free(&ev);
            s_free(&gen);
            s_free(&ratio);
        }
    }
    fputc('\n', md);
    close_out(md, "scaling.md");
    close_out(csv, "scaling.csv");
    return 0;
}

/* ---- part 4: warm replans ---- */

/* Point at arc-length fraction u of a polyline, and the direction there. */
static gadpp_vec2 along(const gadpp_vec2 *p, int n, double u, double *heading)
{
    double total = 0, want, acc = 0;
    int i;
    for (i = 1; i < n; i++)
        total += hypot((double)p[i].x - p[i - 1].x, (double)p[i].y - p[i - 1].y);
    want = u * total;
    for (i = 1; i < n; i++) {
        double d = hypot((double)p[i].x - p[i - 1].x, (double)p[i].y - p[i - 1].y);
        if (acc + d >= want && d > 0) {
            double t = (want - acc) / d;
            gadpp_vec2 q;
            q.x = (gadpp_real)(p[i - 1].x + t * ((double)p[i].x - p[i - 1].x));
            q.y = (gadpp_real)(p[i - 1].y + t * ((double)p[i].y - p[i - 1].y));
            *heading = atan2((double)p[i].y - p[i - 1].y, (double)p[i].x - p[i - 1].x);
            return q;
        }
        acc += d;
    }
    *heading = 0;
    return p[n - 1];
}

static int part_replan(const char *out, const char *map_path, int trials)
{
    FILE *csv = open_out(out, "replan.csv"), *md = open_out(out, "replan.md"), *tg;
    pj_map pm;
    char err[1024];
    gadpp_vec2 s, g;
    gadpp_planner_config cfg;
    pj_result base;
    gadpp_rng rng;
    sample warm, cold, wev, wcpu, ccpu;
    int k, wok = 0, cok = 0, clear_w = 0;
    size_t wsz;
    void *ws;
    const double radius = 0.3;

    memset(&warm, 0, sizeof warm);
    memset(&cold, 0, sizeof cold);
    memset(&wev, 0, sizeof wev);
    memset(&wcpu, 0, sizeof wcpu);
    memset(&ccpu, 0, sizeof ccpu);
    if (pj_map_load(&pm, map_path, 0, err, sizeof err) < 0)
        die("%s", err);
    if (!pm.map.has_start || !pm.map.has_goal)
        die("%s: no start and goal", map_path);
    s.x = (gadpp_real)pm.map.start.x;
    s.y = (gadpp_real)pm.map.start.y;
    g.x = (gadpp_real)pm.map.goal.x;
    g.y = (gadpp_real)pm.map.goal.y;
    gadpp_rng_seed(&rng, 100);
    /* Ten static discs as in the paper's Fig. 8a, clear of start and goal. */
    {
        int n = 0, tries = 0;
        while (n < 10 && tries++ < 10000) {
            gadpp_vec2 c;
            double r = 2 + 3 * (double)gadpp_rng_uniform(&rng);
            c.x = (gadpp_real)(100 * (double)gadpp_rng_uniform(&rng));
            c.y = (gadpp_real)(100 * (double)gadpp_rng_uniform(&rng));
            if (hypot((double)c.x - s.x, (double)c.y - s.y) < r + 5 ||
                hypot((double)c.x - g.x, (double)c.y - g.y) < r + 5)
                continue;
            gadpp_field_fill_circle(&pm.field, c, (gadpp_real)r, GADPP_CELL_STATIC);
            n++;
        }
    }
    plan_cfg(&cfg, GADPP_MODE_DEFAULT, 1, radius);
    if (pj_plan(&pm, &cfg, s, g, &base, err, sizeof err) < 0)
        die("%s: initial plan: %s", map_path, err);
    wsz = gadpp_planner_workspace_size(&cfg, pm.field.width, pm.field.height);
    ws = xmalloc(wsz);
    fputs(CSV_HEADER, csv);
    for (k = 0; k < trials; k++) {
        double hd, u = 0.1 + 0.15 * (double)gadpp_rng_uniform(&rng);
        double v = u + 0.15 + 0.4 * (double)gadpp_rng_uniform(&rng);
        double rr = 1.5 + 2.5 * (double)gadpp_rng_uniform(&rng), dummy;
        gadpp_pose pose;
        gadpp_vec2 c;
        gadpp_plan_result wr, cr;
        double t0, c0, tw, tc, cw, cc;
        int rw, rc2;
        pose.p = along(base.path, base.n_path, u, &hd);
        pose.heading = (gadpp_real)hd;
        c = along(base.path, base.n_path, v, &dummy);
        if (hypot((double)c.x - pose.p.x, (double)c.y - pose.p.y) < rr + radius + 1.5 ||
            hypot((double)c.x - g.x, (double)c.y - g.y) < rr + radius + 1.5) {
            k--;
            continue;
        }
        gadpp_field_fill_circle(&pm.field, c, (gadpp_real)rr, GADPP_CELL_DYNAMIC);
        cfg.seed = (uint32_t)(k + 1);
        c0 = pj_cpu_ms();
        t0 = pj_now_ms();
        rw = gadpp_replan(&cfg, &pm.field, pose, g, &base.plan, ws, wsz, &wr);
        tw = pj_now_ms() - t0;
        cw = pj_cpu_ms() - c0;
        s_add(&wcpu, cw);
        c0 = pj_cpu_ms();
        t0 = pj_now_ms();
        rc2 = gadpp_plan(&cfg, &pm.field, pose.p, g, ws, wsz, &cr);
        tc = pj_now_ms() - t0;
        cc = pj_cpu_ms() - c0;
        s_add(&ccpu, cc);
        s_add(&warm, tw);
        s_add(&cold, tc);
        if (rw == 0) {
            gadpp_curve cv = gadpp_plan_curve(&wr);
            double cl = gadpp_metric_min_clearance(&cv, &pm.field, GADPP_CELL_OBSTACLE, 10);
            wok++;
            s_add(&wev, (double)wr.evaluations);
            clear_w += cl >= radius - pm.field.resolution / 64;
        }
        cok += rc2 == 0;
        fprintf(csv, "replan,%s,%d,warm,%g,%d,%d,%d,,,,,,,%.4f,%.4f,%d,%ld,%zu,,%s\n", pm.map.name, k,
                radius, k + 1, rw == 0, rw == 0 && wr.valid, tw, cw, wr.generations, wr.evaluations, wsz,
                rw == 0 ? "" : gadpp_strerror(rw));
        fprintf(csv, "replan,%s,%d,cold,%g,%d,%d,%d,,,,,,,%.4f,%.4f,%d,%ld,%zu,,%s\n", pm.map.name, k,
                radius, k + 1, rc2 == 0, rc2 == 0 && cr.valid, tc, cc, cr.generations, cr.evaluations, wsz,
                rc2 == 0 ? "" : gadpp_strerror(rc2));
        if (k % 10 == 0 || k == trials - 1)
            fprintf(stderr, "[replan %2d/%d] disc r=%.1f m at (%.1f, %.1f): warm %s %.1f ms, cold %s %.1f ms\n",
                    k + 1, trials, rr, (double)c.x, (double)c.y, rw == 0 ? "ok" : "FAIL", tw,
                    rc2 == 0 ? "ok" : "FAIL", tc);
        gadpp_field_clear(&pm.field, GADPP_CELL_DYNAMIC);
    }
    fprintf(md, "## Warm-started replanning\n\n`%s` (%.0f x %.0f m, %g m cells: %d x %d) with ten "
                "random static discs (radius 2-5 m, rng seed 100), robot radius %g m. A first plan "
                "from start to goal; then %d trials: the robot stands on that path at 10-25%% of "
                "its length, heading along it, and a disc of radius 1.5-4 m is dropped onto the "
                "path 15-55%% further on (flagged dynamic). gadpp_replan from the pose, warm-started "
                "from the first plan, against a cold gadpp_plan from the same point. Raw: `replan.csv`.\n\n",
            map_path, pm.map.width, pm.map.height, (double)pm.field.resolution, pm.field.width,
            pm.field.height, radius, trials);
    fprintf(md, "| | found | collision-free | median ms | p95 ms | max ms | median CPU ms | p95 CPU ms | mean evaluations |\n|---|---|---|---|---|---|---|---|---|\n");
    fprintf(md, "| warm gadpp_replan | %d / %d | %d | %s | %s | %s | %s | %s | %s |\n", wok, trials, clear_w,
            num(s_median(&warm), 2), num(s_quant(&warm, 0.95), 2), num(s_max(&warm), 2),
            num(s_median(&wcpu), 2), num(s_quant(&wcpu, 0.95), 2), num(s_mean(&wev), 0));
    fprintf(md, "| cold gadpp_plan | %d / %d | | %s | %s | %s | %s | %s | |\n\n", cok, trials,
            num(s_median(&cold), 2), num(s_quant(&cold, 0.95), 2), num(s_max(&cold), 2),
            num(s_median(&ccpu), 2), num(s_quant(&ccpu, 0.95), 2));
    close_out(md, "replan.md");
    close_out(csv, "replan.csv");
    tg = open_out(out, "replan.targets.md");
    target(tg, s_median(&warm) <= 5, "warm replan on the 100 m field: median %s ms wall, p95 %s ms "
           "(target median <= 5 ms); %d / %d found; CPU time median %s ms, p95 %s ms",
           num(s_median(&warm), 2), num(s_quant(&warm, 0.95), 2), wok, trials,
           num(s_median(&wcpu), 2), num(s_quant(&wcpu, 0.95), 2));
    close_out(tg, "replan.targets.md");
    free(ws);
    pj_result_free(&base);
    pj_map_free(&pm);
    s_free(&warm);
    s_free(&cold);
    s_free(&wev);
    s_free(&wcpu);
    s_free(&ccpu);
    return 0;
}

/* ---- main ---- */

static long arg_long(const char *opt, const char *v, long lo, long hi)
{
    char *end;
    long x;
    errno = 0;
    x = strtol(v, &end, 10);
    if (end == v || *end || errno || x < lo || x > hi)
        die("%s \"%s\": expected a whole number in %ld..%ld", opt, v, lo, hi);
    return x;
}

static const char help[] =
    PROG " - planning benchmarks: the paper's tables, MovingAI, scaling, replanning\n"
    "usage: " PROG " maps|movingai|scaling|replan --out DIR [options] [MAP...]\n"
    "  maps:     [--radius R (0.3)] [--seeds N (10)] MAP...\n"
    "  movingai: [--every K (50)] [--seed S (1)] MAP... (each with MAP.scen)\n"
    "  scaling:  [--seeds N (3)]\n"
    "  replan:   [--map FILE (maps/scenarios/field-100.map)] [--trials N (60)]\n"
    "  --out DIR   where the tables (and raw results) go\n"
    "  --ompl-log DIR  maps: also write one OMPL benchmark log per map and radius\n"
    "              (DIR/MAP_rR.log, for ompl_benchmark_statistics.py and Planner Arena)\n"
    "  --help, --version\n";

int main(int argc, char **argv)
{
    const char *part, *out = NULL, *map = "maps/scenarios/field-100.map";
    double radius = 0.3;
    int seeds = 0, every = 50, trials = 60, i, nfiles = 0;
    unsigned seed = 1;
    char *files[MAX_MAPS];

    static const gadpp_cli_opt opts[] = {{"--out", 1}, {"--radius", 1}, {"--seeds", 1}, {"--seed", 1},
                                         {"--every", 1}, {"--trials", 1}, {"--map", 1}, {"--ompl-log", 1},
                                         {NULL, 0}};
    const char *a, *v, *ompl_dir = NULL;
    char err[1100];
    gadpp_cli cli;
    int r;
    gadpp_cli_begin(&cli, PROG, help, opts, MAX_MAPS + 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--out"))
            out = v;
        else if (!strcmp(a, "--radius")) {
            if (gadpp_cli_number(PROG, a, v, 0, 1e6, &radius) < 0)
                return 2;
        } else if (!strcmp(a, "--seeds"))
            seeds = (int)arg_long(a, v, 1, 1000);
        else if (!strcmp(a, "--seed"))
            seed = (unsigned)arg_long(a, v, 0, 2147483647L);
        else if (!strcmp(a, "--every"))
            every = (int)arg_long(a, v, 1, 1000000);
        else if (!strcmp(a, "--trials"))
            trials = (int)arg_long(a, v, 1, 100000);
        else if (!strcmp(a, "--ompl-log"))
            ompl_dir = v;
        else
            map = v;
    }
    if (r < 0)
        return cli.status;
    if (argc == cli.operand)
        return gadpp_cli_usage(&cli, "needs a part: maps, movingai, scaling or replan");
    part = argv[cli.operand];
    for (i = cli.operand + 1; i < argc; i++)
        files[nfiles++] = argv[i];
    if (!seeds)   /* not given: 3 for scaling, 10 for the rest */
        seeds = strcmp(part, "scaling") ? 10 : 3;
    if (!out)
        die("--out DIR is required");
    if (ompl_dir && strcmp(part, "maps"))
        return gadpp_cli_usage(&cli, "--ompl-log goes with the maps part");
    if (ompl_dir && !(g_ompl = ompl_log_open(ompl_dir, err, sizeof err)))
        die("%s", err);
    if (!strcmp(part, "maps")) {
        if (!nfiles)
            die("maps: no map files");
        r = part_maps(out, radius, seeds, nfiles, files);
        if (ompl_log_close(g_ompl, err, sizeof err) < 0)
            die("%s", err);
        return r;
    }
    if (!strcmp(part, "movingai")) {
        if (!nfiles)
            die("movingai: no map files");
        return part_movingai(out, every, seed, nfiles, files);
    }
    if (!strcmp(part, "scaling"))
        return part_scaling(out, seeds);
    if (!strcmp(part, "replan"))
        return part_replan(out, map, trials);
    die("unknown part \"%s\" (maps, movingai, scaling, replan)", part);
    return 2;
}
