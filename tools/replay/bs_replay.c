/*
 * bs_replay.c - gadpp-bs-replay: the base station's planner, replayed
 * offline over a logged run.
 *
 *   gadpp-bs-replay --scenario FILE --log RUN.lcmlog [--every S] [--from T]
 *                   [--to T] [--max-curvature K] [--seed N] [--verbose]
 *
 * For every robot state of the log (one each --every simulation seconds, 0.5
 * by default, between --from and --to), it asks the base station's planner
 * (basestation/bs_plan.c, exactly as the process runs it) for a plan from
 * that pose, around the scenario's obstacles as they truly are at that time
 * (no sensing, no tracking: what the planner would do with a perfect world
 * model), warm-started from its own last plan. It prints how many requests
 * failed and why, the plan time, and the plans' curvature and smoothness.
 * A way to compare planner changes on the situations a real run met,
 * without running the system again (the robot's poses stay those of the
 * log).
 *
 * Exit status: 0 when it ran (whatever the plans), 2 on bad arguments or
 * an unreadable scenario or log.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp/metrics.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/scenario.h>

#include "bs_plan.h"
#include "exact_check.h"
#include "runlog.h"
#include "world_model.h"

#define REPLAY_MAX_OBSTACLES BS_WORLD_MAX_TRACKS
/* A plan with curvature above this somewhere counts as a near-cusp. */
#define REPLAY_CUSP_KAPPA 5.0

static const char help[] =
    "gadpp-bs-replay - asks the base station's planner again at every logged robot pose\n"
    "usage: gadpp-bs-replay --scenario FILE --log RUN.lcmlog [--every S] [--from T]\n"
    "                       [--to T] [--max-curvature K] [--seed N] [--verbose]\n"
    "  --scenario FILE     the run's scenario (true obstacles)\n"
    "  --log RUN.lcmlog    the run's log (lcm-logger)\n"
    "  --every S           seconds between replayed poses [0.5]\n"
    "  --from T, --to T    replay only logged times in [T, T] (seconds)\n"
    "  --max-curvature K   planner curvature limit, 1/m [the base station's]\n"
    "  --seed N            planner seed [1]\n"
    "  --verbose           one line per replayed plan\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--scenario", 1}, {"--log", 1}, {"--every", 1}, {"--from", 1},
                                     {"--to", 1}, {"--max-curvature", 1}, {"--seed", 1},
                                     {"--verbose", 0}, {NULL, 0}};

/* The scenario's obstacles present at time t, as the world model would
 * report them (true position, velocity and shape). */
static int truth_at(const gadpp_scenario *s, double t, bs_obstacle *obs, int cap)
{
    int n = 0;
    for (int k = 0; k < s->n_obstacles && n < cap; k++) {
        const gadpp_scn_obstacle *o = &s->obstacles[k];
        bs_obstacle *b = &obs[n];
        double x, y, vx, vy;
        if (!gadpp_scn_obstacle_at(o, t, &x, &y, &vx, &vy))
            continue;
        memset(b, 0, sizeof *b);
        b->uid = (uint32_t)o->id;
        b->shape.kind = o->shape ? BS_SHAPE_POLYGON : BS_SHAPE_DISC;
        b->shape.x = x;
        b->shape.y = y;
        b->shape.radius = o->radius;
        b->shape.n = o->shape ? o->n_vertices : 0;
        if (b->shape.n > BS_MAX_VERTICES)
            b->shape.n = BS_MAX_VERTICES;
        for (int v = 0; v < b->shape.n; v++) {
            b->shape.px[v] = o->vertices[v].x;
            b->shape.py[v] = o->vertices[v].y;
        }
        b->vx = vx;
        b->vy = vy;
        n++;
    }
    return n;
}

int main(int argc, char **argv)
{
    static gadpp_scenario scn;
    static sv_run run;
    static bs_exact_map ex;
    static bs_planner pl;
    static bs_plan_out out;
    const char *scn_path = NULL, *log_path = NULL;
    double every = 0.5, from = 0, to = 1e12, kmax = 0, seed = 1, next = -INFINITY;
    double ms = 0, ksum = 0, ssum = 0;
    long n = 0, fails = 0, by[4] = {0}, planned = 0, cusps = 0;
    int verbose = 0, rc = 2, r;
    const char *o, *a;
    gadpp_cli cli;
    bs_plan_config pc;
    char err[512];

    gadpp_cli_begin(&cli, "gadpp-bs-replay", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &a)) > 0) {
        if (!strcmp(o, "--verbose")) {
            verbose = 1;
            continue;
        }
        if (!strcmp(o, "--scenario"))
            scn_path = a;
        else if (!strcmp(o, "--log"))
            log_path = a;
        else if (!strcmp(o, "--every")) {
            if (gadpp_cli_number("gadpp-bs-replay", o, a, 0, 3600, &every))
                return 2;
        } else if (!strcmp(o, "--from")) {
            if (gadpp_cli_number("gadpp-bs-replay", o, a, 0, 1e9, &from))
                return 2;
        } else if (!strcmp(o, "--to")) {
            if (gadpp_cli_number("gadpp-bs-replay", o, a, 0, 1e9, &to))
                return 2;
        } else if (!strcmp(o, "--max-curvature")) {
            if (gadpp_cli_number("gadpp-bs-replay", o, a, -1, 1e6, &kmax))
                return 2;
        } else if (!strcmp(o, "--seed")) {
            if (gadpp_cli_number("gadpp-bs-replay", o, a, 0, 4294967295.0, &seed))
                return 2;
        }
    }
    if (r < 0)
        return cli.status;
    if (!scn_path || !log_path) {
        return gadpp_cli_usage(&cli, "--scenario and --log are required");
    }
    if (gadpp_scenario_load(scn_path, &scn, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-bs-replay: %s\n", err);
        return 2;
    }
    sv_run_init(&run);
    if (sv_run_load(&run, log_path, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-bs-replay: %s\n", err);
        goto out_scn;
    }
    if (run.n_poses == 0) {
        fprintf(stderr, "gadpp-bs-replay: %s: no robot state in the log\n", log_path);
        goto out_run;
    }
    if (bs_exact_map_build(&ex, &scn.map, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-bs-replay: %s\n", err);
        goto out_run;
    }
    memset(&pc, 0, sizeof pc);
    pc.robot_radius = scn.robot_radius;
    pc.robot_speed = scn.robot_speed;
    pc.seed = (uint32_t)seed;
    pc.max_curvature = kmax;
    if (bs_planner_init(&pl, &pc, &scn.map, &ex, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-bs-replay: %s\n", err);
        goto out_ex;
    }
    for (int i = 0; i < run.n_poses; i++) {
        const sv_pose *q = &run.poses[i];
        bs_obstacle obs[REPLAY_MAX_OBSTACLES];
        gadpp_pose pose;
        gadpp_vec2 goal = { (gadpp_real)scn.goal.x, (gadpp_real)scn.goal.y };
        int no, r;
        if (q->t < from || q->t > to || q->t < next ||
            q->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED)
            continue;
        next = q->t + every;
        no = truth_at(&scn, q->t, obs, REPLAY_MAX_OBSTACLES);
        pose.p.x = (gadpp_real)q->x;
        pose.p.y = (gadpp_real)q->y;
        pose.heading = (gadpp_real)q->heading;
        r = bs_planner_run(&pl, pose, q->v, goal, obs, no, &out);
        n++;
        ms += out.plan_ms;
        if (r != 0) {
            fails++;
            by[r == BS_PLAN_ERR_EXACT ? 0 : r == GADPP_ERR_BLOCKED ? 1 : r == GADPP_ERR_NOPATH ? 2 : 3]++;
            if (verbose)
                printf("t=%.2f (%.2f, %.2f, heading %.2f): %s\n", q->t, q->x, q->y, q->heading,
                       r == BS_PLAN_ERR_EXACT ? "refused by the exact check" : gadpp_strerror(r));
        } else {
            gadpp_curve c = gadpp_plan_curve(&out.res);
            double k = gadpp_metric_max_curvature(&c);
            planned++;
            ksum += k;
            cusps += k > REPLAY_CUSP_KAPPA;
            ssum += gadpp_metric_smoothness(&c);
            bs_planner_adopt(&pl, &out);
        }
    }
    printf("gadpp-bs-replay: %ld requests, %ld failed (exact check %ld, start or goal blocked %ld, "
           "no path %ld, other %ld); plan %.1f ms mean; plans: max curvature %.2f 1/m mean, "
           "%ld of %ld above %.0f 1/m, smoothness %.2f mean\n",
           n, fails, by[0], by[1], by[2], by[3], n ? ms / (double)n : 0.0,
           planned ? ksum / (double)planned : 0.0, cusps, planned, REPLAY_CUSP_KAPPA,
           planned ? ssum / (double)planned : 0.0);
    rc = 0;
out_ex:
    bs_exact_map_free(&ex);
out_run:
    sv_run_free(&run);
out_scn:
    gadpp_scenario_free(&scn);
    return rc;
}
