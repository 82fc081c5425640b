/*
 * ompl_log.c - OMPL benchmark logs from gadpp-bench-plan (see ompl_log.h).
 *
 * What each field holds, since OMPL's names carry OMPL's meanings:
 *  - time REAL: wall time of gadpp_plan, seconds (pj_result.time_ms);
 *  - memory REAL: the planner's workspace, MB (10^6 bytes): all the memory
 *    a plan uses besides its stack, known exactly rather than sampled;
 *  - solved BOOLEAN: a valid path was returned; approximate solution is
 *    always 0 (GADPP returns no partial paths as solutions);
 *  - correct solution BOOLEAN: the bench's own clearance check (the path
 *    keeps the robot radius, within resolution/64) on solved runs;
 *  - solution length REAL, solution clearance REAL (distance to the nearest
 *    obstacle cell), in map units;
 *  - GADPP's own measures under their own names: curvature squared
 *    integral (gadpp_metric_smoothness, lower is smoother; not OMPL's
 *    "solution smoothness", which is another measure), max curvature,
 *    grid length (the paper's step count), bezier pieces, control points,
 *    generations, evaluations, cpu time;
 *  - status ENUM: exact solution, no path, start or goal blocked, other
 *    error (the planner's return code).
 * Unsolved runs leave the solution fields empty, as OMPL's logs do.
 * The time and memory limits are written as inf: GADPP's budget is an
 * evaluation count, not a time or memory limit.
 */
#include "ompl_log.h"

#include <gadpp/error.h>
#include <gadpp/version.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef struct ol_run {
    unsigned seed;
    int ok, collision_free, rc, n_ctrl, degree, generations;
    long evaluations;
    double time_s, cpu_s, mem_mb, length, clearance, smoothness, max_curv, grid_len;
} ol_run;

typedef struct ol_planner {
    char mode[16];
    ol_run *runs;
    int n, cap;
} ol_planner;

typedef struct ol_exp {
    char name[64];
    double radius, cell;
    double t_start_ms, t_end_ms;
    char date[32];
    ol_planner planners[2];
    int n_planners;
} ol_exp;

struct ompl_log {
    char dir[1024];
    ol_exp *exps;
    int n, cap;
};

static void fmt_err(char *err, size_t errlen, const char *fmt, const char *a, const char *b)
{
    if (err && errlen)
        snprintf(err, errlen, fmt, a, b);
}

ompl_log *ompl_log_open(const char *dir, char *err, size_t errlen)
{
    ompl_log *L;
    if (!dir || !*dir || strlen(dir) >= sizeof L->dir) {
        fmt_err(err, errlen, "--ompl-log: a folder name of 1..1023 characters%s%s", "", "");
        return NULL;
    }
    if (access(dir, W_OK) != 0) {
        fmt_err(err, errlen, "--ompl-log %s: %s", dir, strerror(errno));
        return NULL;
    }
    L = calloc(1, sizeof *L);
    if (!L) {
        fmt_err(err, errlen, "--ompl-log: out of memory%s%s", "", "");
        return NULL;
    }
    strcpy(L->dir, dir);
    return L;
}

static ol_exp *find_exp(ompl_log *L, const char *name, double radius, double cell)
{
    ol_exp *e;
    int i;
    for (i = 0; i < L->n; i++)
        if (!strcmp(L->exps[i].name, name) && L->exps[i].radius == radius)
            return &L->exps[i];
    if (L->n == L->cap) {
        int ncap = L->cap ? 2 * L->cap : 8;
        ol_exp *ne = realloc(L->exps, (size_t)ncap * sizeof *ne);
        if (!ne)
            return NULL;
        L->exps = ne;
        L->cap = ncap;
    }
    e = &L->exps[L->n++];
    memset(e, 0, sizeof *e);
    snprintf(e->name, sizeof e->name, "%s", name);
    e->radius = radius;
    e->cell = cell;
    return e;
}

int ompl_log_add(ompl_log *L, const char *experiment, double radius, const char *mode,
                 unsigned seed, const pj_result *r, int ok, int collision_free, double cell)
{
    ol_exp *e;
    ol_planner *p = NULL;
    ol_run *run;
    double now = pj_now_ms();
    int i;
    if (!L)
        return 0;
    if (!(e = find_exp(L, experiment, radius, cell)))
        return -1;
    if (!e->t_start_ms) {
        time_t t = time(NULL);
        e->t_start_ms = now - r->time_ms;
        strftime(e->date, sizeof e->date, "%Y-%m-%dT%H:%M:%S", gmtime(&t));
    }
    e->t_end_ms = now;
    for (i = 0; i < e->n_planners; i++)
        if (!strcmp(e->planners[i].mode, mode))
            p = &e->planners[i];
    if (!p) {
        if (e->n_planners == 2)
            return -1;   /* two modes exist; a third is the caller's bug */
        p = &e->planners[e->n_planners++];
        snprintf(p->mode, sizeof p->mode, "%s", mode);
    }
    if (p->n == p->cap) {
        int ncap = p->cap ? 2 * p->cap : 16;
        ol_run *nr = realloc(p->runs, (size_t)ncap * sizeof *nr);
        if (!nr)
            return -1;
        p->runs = nr;
        p->cap = ncap;
    }
    run = &p->runs[p->n++];
    memset(run, 0, sizeof *run);
    run->seed = seed;
    run->ok = ok;
    run->collision_free = collision_free;
    run->rc = r->rc;
    run->time_s = r->time_ms / 1000.0;
    run->cpu_s = r->cpu_ms / 1000.0;
    run->mem_mb = (double)r->workspace_bytes / 1e6;
    run->generations = r->plan.generations;
    run->evaluations = r->plan.evaluations;
    if (ok) {
        run->n_ctrl = r->plan.n_ctrl;
        run->degree = r->plan.degree;
        run->length = r->length;
        run->clearance = r->min_clearance;
        run->smoothness = r->smoothness;
        run->max_curv = r->max_curvature;
        run->grid_len = r->grid_length;
    }
    return 0;
}

/* The run properties, in the order of every run line. */
static const char *const PROPS[] = {
    "time REAL", "memory REAL", "solved BOOLEAN", "approximate solution BOOLEAN",
    "correct solution BOOLEAN", "solution length REAL", "solution clearance REAL",
    "curvature squared integral REAL", "max curvature REAL", "grid length REAL",
    "bezier pieces INTEGER", "control points INTEGER", "generations INTEGER",
    "evaluations INTEGER", "cpu time REAL", "seed INTEGER", "status ENUM"};
#define N_PROPS (int)(sizeof PROPS / sizeof PROPS[0])

static int status_of(int rc)
{
    return rc == 0 ? 0 : rc == GADPP_ERR_NOPATH ? 1 : rc == GADPP_ERR_BLOCKED ? 2 : 3;
}

static void write_run(FILE *fp, const ol_run *r)
{
    fprintf(fp, "%.9g; %.9g; %d; ", r->time_s, r->mem_mb, r->ok);
    if (r->ok)
        fprintf(fp, "0; %d; %.9g; %.9g; %.9g; %.9g; %.9g; %d; %d; ", r->collision_free, r->length,
                r->clearance, r->smoothness, r->max_curv, r->grid_len,
                r->degree > 0 ? (r->n_ctrl - 1) / r->degree : 0, r->n_ctrl);
    else
        fprintf(fp, "; ; ; ; ; ; ; ; ; ");
    fprintf(fp, "%d; %ld; %.9g; %u; %d; \n", r->generations, r->evaluations, r->cpu_s, r->seed,
            status_of(r->rc));
}

static int write_exp(const ompl_log *L, const ol_exp *e, char *err, size_t errlen)
{
    char path[1200], host[256] = "unknown";
    FILE *fp;
    int i, j, runs = 0;
    snprintf(path, sizeof path, "%s/%s_r%g.log", L->dir, e->name, e->radius);
    fp = fopen(path, "w");
    if (!fp) {
        fmt_err(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (gethostname(host, sizeof host - 1) != 0 || !host[0])
        strcpy(host, "unknown");
    host[sizeof host - 1] = 0;
    for (i = 0; i < e->n_planners; i++)
        runs = e->planners[i].n > runs ? e->planners[i].n : runs;
    /* Names are one word each in the format: the map's name has none. */
    fprintf(fp, "GADPP version %s\n", gadpp_version());
    fprintf(fp, "Experiment %s_r%g\n", e->name, e->radius);
    fprintf(fp, "2 experiment properties\nrobot_radius REAL = %.9g\ncell_size REAL = %.6g\n",
            e->radius, e->cell);
    fprintf(fp, "Running on %s\nStarting at %s\n", host, e->date);
    fprintf(fp, "<<<|\ngadpp-bench-plan maps: map %s, robot radius %g, cell %g; each run is one "
                "gadpp_plan with the mode's default configuration and GA seed = its seed "
                "property\n|>>>\n",
            e->name, e->radius, e->cell);
    fprintf(fp, "1 is the random seed\ninf seconds per run\ninf MB per run\n%d runs per planner\n",
            runs);
    fprintf(fp, "%.6f seconds spent to collect the data\n", (e->t_end_ms - e->t_start_ms) / 1000.0);
    fprintf(fp, "1 enum type\nstatus|Exact solution|No path found|Start or goal blocked|Other error\n");
    fprintf(fp, "%d planners\n", e->n_planners);
    for (i = 0; i < e->n_planners; i++) {
        const ol_planner *p = &e->planners[i];
        fprintf(fp, "geometric_GADPP_%s\n2 common properties\nmode = %s\nrobot radius = %g\n",
                p->mode, p->mode, e->radius);
        fprintf(fp, "%d properties for each run\n", N_PROPS);
        for (j = 0; j < N_PROPS; j++)
            fprintf(fp, "%s\n", PROPS[j]);
        fprintf(fp, "%d runs\n", p->n);
        for (j = 0; j < p->n; j++)
            write_run(fp, &p->runs[j]);
        fprintf(fp, ".\n");
    }
    if (ferror(fp) | fclose(fp)) {
        fmt_err(err, errlen, "%s: write failed%s", path, "");
        return -1;
    }
    return 0;
}

int ompl_log_close(ompl_log *L, char *err, size_t errlen)
{
    int i, j, rc = 0;
    if (!L)
        return 0;
    for (i = 0; i < L->n; i++) {
        if (rc >= 0 && write_exp(L, &L->exps[i], err, errlen) < 0)
            rc = -1;
        else if (rc >= 0)
            rc++;
        for (j = 0; j < L->exps[i].n_planners; j++)
            free(L->exps[i].planners[j].runs);
    }
    free(L->exps);
    free(L);
    return rc;
}
