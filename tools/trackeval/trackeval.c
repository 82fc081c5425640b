/*
 * trackeval.c - gadpp-trackeval: the robot's own tracks of a logged run
 * against the world's truth, offline.
 *
 *   gadpp-trackeval RUN_DIR [--log FILE] [--gate M] [--range M] [--json OUT] [--mover ID]
 *
 * Reads the run's log (tools/viewer/viewlog.h: checked framing, the wire
 * check before every decoder) and, at every GADPP_ROBOT_TRACKS message,
 * compares the tracks with the movers of GADPP_TRUTH: truth from the frame
 * nearest in time, moved on by its velocity to the tracks' time; each
 * track moved on from the time it holds (track_t.utime) the same way. A
 * mover is "in range" when its near side lies within the lidar's range of
 * the robot's logged pose (line of sight is not checked: a mover behind a
 * wall counts as in range and unseen, so coverage is a lower bound). Each
 * mover in range is matched to the nearest track within
 * max(gate, its radius) of it, a track at most once; the others are missed,
 * and a track matched to no mover within that distance is false.
 *
 * Prints: frames, mover-frames in range, coverage (matched / in range),
 * position, velocity and radius errors of the matched (mean, median, p95,
 * max), false tracks per frame, track ids per mover (fragmentation), and
 * the same per mover. Exit 0, or 2 on bad arguments or an unreadable log.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/cli.h>

#include "viewlog.h"

#define TE_MAX_MOVERS 256
#define TE_MAX_IDS 64

static const char help[] =
    "gadpp-trackeval - the robot's lidar tracks of a logged run against the truth\n"
    "usage: gadpp-trackeval RUN_DIR [--log FILE] [--gate M] [--range M] [--json OUT]\n"
    "                       [--mover ID]\n"
    "  RUN_DIR       the run's folder (gadpp-sim --out) with run.lcmlog\n"
    "  --log FILE    the log [RUN_DIR/run.lcmlog]\n"
    "  --gate M      a track within max(M, the mover's radius) of a mover matches it [1.0]\n"
    "  --range M     the lidar's range [from the log's scans, else 10]\n"
    "  --json OUT    the figures as JSON too\n"
    "  --mover ID    print every frame of that mover: truth, robot distance, track, error;\n"
    "                0: every false track instead\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--log", 1}, {"--gate", 1}, {"--range", 1}, {"--json", 1},
                                     {"--mover", 1}, {NULL, 0}};

typedef struct series {
    double *v;
    long n, cap;
} series;

static int push(series *s, double x)
{
    if (s->n == s->cap) {
        long cap = s->cap ? 2 * s->cap : 1024;
        double *v = realloc(s->v, (size_t)cap * sizeof *v);
        if (!v)
            return -1;
        s->v = v;
        s->cap = cap;
    }
    s->v[s->n++] = x;
    return 0;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* mean, median, p95, max of s (sorted in place); all NAN when empty. */
static void stats(series *s, double out[4])
{
    long i;
    double sum = 0;
    if (s->n == 0) {
        out[0] = out[1] = out[2] = out[3] = NAN;
        return;
    }
    qsort(s->v, (size_t)s->n, sizeof s->v[0], cmp_d);
    for (i = 0; i < s->n; i++)
        sum += s->v[i];
    out[0] = sum / (double)s->n;
    out[1] = s->v[s->n / 2];
    out[2] = s->v[(long)floor(0.95 * (double)(s->n - 1))];
    out[3] = s->v[s->n - 1];
}

typedef struct mover_stat {
    int id;
    long in_range, matched;
    int n_ids;
    int ids[TE_MAX_IDS];
    double err_sum;
} mover_stat;

static mover_stat *mover(mover_stat *ms, int *n, int id)
{
    int i;
    for (i = 0; i < *n; i++)
        if (ms[i].id == id)
            return &ms[i];
    if (*n >= TE_MAX_MOVERS)
        return NULL;
    memset(&ms[*n], 0, sizeof ms[*n]);
    ms[*n].id = id;
    return &ms[(*n)++];
}

/* Index of the truth frame nearest t, -1 without any. */
static int truth_at(const vw_run *r, double t)
{
    int lo = 0, hi = r->truth.n_frames - 1;
    if (hi < 0)
        return -1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (r->truth.frames[mid].t <= t)
            lo = mid;
        else
            hi = mid;
    }
    return fabs(r->truth.frames[hi].t - t) < fabs(r->truth.frames[lo].t - t) ? hi : lo;
}

static void print_stats(FILE *f, const char *name, double s[4], const char *unit, int json)
{
    if (json)
        fprintf(f, "  \"%s\": {\"mean\": %.4f, \"median\": %.4f, \"p95\": %.4f, \"max\": %.4f},\n",
                name, s[0], s[1], s[2], s[3]);
    else
        fprintf(f, "  %-22s mean %.3f  median %.3f  p95 %.3f  max %.3f %s\n", name, s[0], s[1],
                s[2], s[3], unit);
}

int main(int argc, char **argv)
{
    const char *o, *v, *log_arg = NULL, *json_path = NULL;
    char log_path[4096], err[512];
    double gate = 1.0, range = 0;
    long watch = -1;
    gadpp_cli cli;
    static vw_run run;
    static mover_stat ms[TE_MAX_MOVERS];
    int n_ms = 0, r, fi, i, j;
    long frames = 0, in_range = 0, matched = 0, false_tracks = 0, tracks_seen = 0;
    series pos = {0}, vel = {0}, rad = {0}, age = {0};
    double sp[4], sv[4], sr[4], sa[4];

    vw_run_init(&run);
    gadpp_cli_begin(&cli, "gadpp-trackeval", help, opts, 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &v)) > 0) {
        if (!strcmp(o, "--log"))
            log_arg = v;
        else if (!strcmp(o, "--json"))
            json_path = v;
        else if (!strcmp(o, "--gate") && gadpp_cli_number("gadpp-trackeval", o, v, 1e-3, 100, &gate))
            return 2;
        else if (!strcmp(o, "--range") && gadpp_cli_number("gadpp-trackeval", o, v, 1e-3, 1000, &range))
            return 2;
        else if (!strcmp(o, "--mover") && gadpp_cli_long("gadpp-trackeval", o, v, 0, 1000000, &watch))
            return 2;
    }
    if (r < 0)
        return cli.status;
    if (cli.operand >= argc)
        return gadpp_cli_usage(&cli, "RUN_DIR is required");
    if (snprintf(log_path, sizeof log_path, "%s", log_arg ? log_arg : argv[cli.operand]) < 0 ||
        (!log_arg && strlen(log_path) + 12 >= sizeof log_path)) {
        fprintf(stderr, "gadpp-trackeval: path too long\n");
        return 2;
    }
    if (!log_arg)
        strcat(log_path, "/run.lcmlog");
    if (vw_run_load(&run, log_path, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-trackeval: %s\n", err);
        return 2;
    }
    if (run.robot_tracks.n_frames == 0 || run.truth.n_frames == 0 || run.n_poses == 0) {
        fprintf(stderr, "gadpp-trackeval: %s: needs GADPP_ROBOT_TRACKS, GADPP_TRUTH and robot "
                "states (%d, %d, %d found)\n", log_path, run.robot_tracks.n_frames,
                run.truth.n_frames, run.n_poses);
        vw_run_free(&run);
        return 2;
    }
    if (range == 0)
        range = run.n_scans ? run.scans[0].range_max : 10.0;

    for (fi = 0; fi < run.robot_tracks.n_frames; fi++) {
        const vw_frame *tf = &run.robot_tracks.frames[fi];
        const vw_body *tb = &run.robot_tracks.bodies[tf->first];
        int k = truth_at(&run, tf->t), used[1024] = {0};
        const vw_frame *gf = &run.truth.frames[k];
        vw_pose p;
        if (tf->n > 1024 || vw_pose_at(&run, tf->t, &p) != 0 || fabs(gf->t - tf->t) > 0.2)
            continue;
        frames++;
        tracks_seen += tf->n;
        for (i = 0; i < gf->n; i++) {
            const vw_body *g = &run.truth.bodies[gf->first + i];
            double gx = g->x + g->vx * (tf->t - gf->t), gy = g->y + g->vy * (tf->t - gf->t);
            double best = INFINITY, lim = fmax(gate, g->radius);
            int bj = -1;
            mover_stat *m;
            if (hypot(gx - p.x, gy - p.y) - g->radius > range)
                continue;
            in_range++;
            m = mover(ms, &n_ms, g->id);
            if (m)
                m->in_range++;
            for (j = 0; j < tf->n; j++) {
                double dt = tf->t - tb[j].t_est;
                double d = hypot(tb[j].x + tb[j].vx * dt - gx, tb[j].y + tb[j].vy * dt - gy);
                if (!used[j] && d < best) {
                    best = d;
                    bj = j;
                }
            }
            if (g->id == watch)
                printf("  t %7.2f mover %d at (%.2f, %.2f) r %.2f, %.2f m from the robot: track %d, "
                       "%.3f m off%s\n", tf->t, g->id, gx, gy, g->radius, hypot(gx - p.x, gy - p.y),
                       bj >= 0 ? tb[bj].id : -1, best, bj < 0 || best > lim ? " (missed)" : "");
            if (bj < 0 || best > lim)
                continue;
            used[bj] = 1;
            matched++;
            push(&pos, best);
            push(&vel, hypot(tb[bj].vx - g->vx, tb[bj].vy - g->vy));
            push(&rad, fabs(tb[bj].radius - g->radius));
            push(&age, tf->t - tb[bj].t_est);
            if (m) {
                int q, seen = 0;
                m->matched++;
                m->err_sum += best;
                for (q = 0; q < m->n_ids; q++)
                    seen |= m->ids[q] == tb[bj].id;
                if (!seen && m->n_ids < TE_MAX_IDS)
                    m->ids[m->n_ids++] = tb[bj].id;
            }
        }
        /* A track no mover claimed: false unless a mover (in range or not)
         * is near it. */
        for (j = 0; j < tf->n; j++) {
            double dt = tf->t - tb[j].t_est, near = INFINITY;
            if (used[j])
                continue;
            for (i = 0; i < gf->n; i++) {
                const vw_body *g = &run.truth.bodies[gf->first + i];
                double d = hypot(tb[j].x + tb[j].vx * dt - g->x - g->vx * (tf->t - gf->t),
                                 tb[j].y + tb[j].vy * dt - g->y - g->vy * (tf->t - gf->t)) -
                           fmax(gate, g->radius);
                near = fmin(near, d);
            }
            if (near > 0) {
                false_tracks++;
                if (watch == 0)
                    printf("  t %7.2f false track %d at (%.2f, %.2f) r %.2f, %.2f m from the robot, "
                           "%.2f m beyond the nearest mover's reach\n", tf->t, tb[j].id, tb[j].x,
                           tb[j].y, tb[j].radius, hypot(tb[j].x - p.x, tb[j].y - p.y), near);
            }
        }
    }
    stats(&pos, sp);
    stats(&vel, sv);
    stats(&rad, sr);
    stats(&age, sa);
    printf("gadpp-trackeval: %s\n", log_path);
    printf("  %ld track frames, %ld scans in the log, lidar range %.1f m, gate max(%.2f m, radius)\n",
           frames, (long)run.n_scans, range, gate);
    printf("  movers in range: %ld mover-frames, matched %ld (coverage %.1f %%; line of sight "
           "not checked)\n", in_range, matched, in_range ? 100.0 * matched / in_range : 0.0);
    print_stats(stdout, "position error", sp, "m", 0);
    print_stats(stdout, "velocity error", sv, "m/s", 0);
    print_stats(stdout, "radius error", sr, "m", 0);
    print_stats(stdout, "age of the estimate", sa, "s", 0);
    printf("  false tracks: %ld in %ld tracks reported (%.3f a frame)\n", false_tracks, tracks_seen,
           frames ? (double)false_tracks / frames : 0.0);
    for (i = 0; i < n_ms; i++)
        printf("  mover %3d: in range %5ld frames, matched %5ld (%5.1f %%), mean error %.3f m, "
               "%d track id(s)\n", ms[i].id, ms[i].in_range, ms[i].matched,
               ms[i].in_range ? 100.0 * ms[i].matched / ms[i].in_range : 0.0,
               ms[i].matched ? ms[i].err_sum / ms[i].matched : 0.0, ms[i].n_ids);
    if (json_path) {
        FILE *f = fopen(json_path, "w");
        if (!f) {
            fprintf(stderr, "gadpp-trackeval: cannot write %s\n", json_path);
        } else {
            fprintf(f, "{\n  \"frames\": %ld,\n  \"in_range\": %ld,\n  \"matched\": %ld,\n"
                    "  \"coverage\": %.4f,\n", frames, in_range, matched,
                    in_range ? (double)matched / in_range : 0.0);
            print_stats(f, "position_error_m", sp, "", 1);
            print_stats(f, "velocity_error_mps", sv, "", 1);
            print_stats(f, "radius_error_m", sr, "", 1);
            print_stats(f, "age_s", sa, "", 1);
            fprintf(f, "  \"false_tracks\": %ld,\n  \"tracks\": %ld\n}\n", false_tracks,
                    tracks_seen);
            fclose(f);
        }
    }
    free(pos.v);
    free(vel.v);
    free(rad.v);
    free(age.v);
    vw_run_free(&run);
    return 0;
}
