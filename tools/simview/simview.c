/*
 * simview.c - gadpp-simview: reads a run's LCM event log, draws it, writes
 * its summary and says whether it passed.
 *
 *   gadpp-simview --log FILE --scenario FILE [--backup-log FILE] [--svg OUT.svg]
 *                 [--summary OUT.json]
 *                 [--bs-summary F] [--robot-summary F] [--seed N] [--speedup K]
 *                 [--hosts N] [--grid-cell M] [--max-latency-ms MS] [--max-latency-p95-ms MS]
 *                 [--min-replans N] [--min-alerts N] [--max-reaction-p95-s S]
 *                 [--max-reaction-unresolved N] [--key FILE] [--quiet]
 *
 * With the deployment's master key (--key FILE, else $GADPP_KEY_DIR/master.key) only messages
 * that carry a valid MAC count as the run (runlog.h): what the processes
 * refused, forgeries injected on the network among them, is left out.
 * --backup-log is a second record of the run (gadpp-simmon --record): paths
 * the first log lacks, and robot states after its last, are taken from it.
 * --max-latency-ms bounds the median alert -> path latency (wall, 500 ms),
 * --max-latency-p95-ms its 95th percentile (10 s): see summary.h for why.
 * --min-replans defaults to 1 when the scenario's obstacles move or hide,
 * else to none. --max-reaction-p95-s bounds the 95th percentile of the
 * reaction to movers on the path in use (simulation seconds, runlog.h's
 * sv_reaction; not checked unless given), --max-reaction-unresolved the
 * events that never got a clear path (default 0 with the p95 bound).
 *
 * Exit status: 0 the run passed every check, 1 it failed one (each reason is
 * printed), 2 bad arguments or an unreadable log, scenario or output.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/keyring.h>
#include <gadpp_host/scenario.h>

#include "runlog.h"
#include "runsvg.h"
#include "summary.h"

static const char help[] =
    "gadpp-simview - judges and draws one whole run from its LCM log\n"
    "usage: gadpp-simview --log FILE --scenario FILE [--backup-log FILE] [--svg OUT.svg]\n"
    "         [--summary OUT.json]\n"
    "         [--bs-summary F] [--robot-summary F] [--seed N] [--speedup K] [--hosts N]\n"
    "         [--grid-cell M] [--max-latency-ms MS] [--max-latency-p95-ms MS]\n"
    "         [--min-replans N] [--min-alerts N] [--max-reaction-p95-s S]\n"
    "         [--max-reaction-unresolved N] [--key FILE]\n"
    "         [--quiet]\n"
    "  (docs/summary.md: what summary.json holds; gadpp-sim runs this tool)\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {
    {"--log", 1},           {"--scenario", 1},      {"--backup-log", 1},
    {"--key", 1},           {"--svg", 1},           {"--summary", 1},
    {"--bs-summary", 1},    {"--robot-summary", 1}, {"--seed", 1},
    {"--speedup", 1},       {"--hosts", 1},         {"--grid-cell", 1},
    {"--max-latency-ms", 1}, {"--max-latency-p95-ms", 1}, {"--min-replans", 1},
    {"--max-reaction-p95-s", 1}, {"--max-reaction-unresolved", 1}, {"--min-alerts", 1},
    {"--quiet", 0},         {NULL, 0}};

static int parse_num(const char *opt, const char *s, double lo, double hi, double *out)
{
    return gadpp_cli_number("gadpp-simview", opt, s, lo, hi, out);
}

int main(int argc, char **argv)
{
    const char *log_path = NULL, *scn_path = NULL, *svg = NULL, *out = NULL, *bs = NULL,
               *robot = NULL, *backup = NULL, *key_path = NULL;
    static gadpp_keyring keys, keys2;
    gadpp_simclock clock;
    char key_buf[4200];
    double seed = 0, speedup = 1, hosts = 1, cell = 1, v;
    int quiet = 0, rc = 2, n_why = 0, have_scn = 0, replans_given = 0, r;
    int movers[256], n_movers = 0; /* ids of the scenario's moving or hiding obstacles */
    const char *o, *a;
    gadpp_cli cli;
    sv_limits lim;
    sv_run run;
    sv_stats st;
    sv_external ext;
    sv_extra extra;
    sv_meta meta;
    gadpp_scenario scn;
    char err[512], warn[600];
    char why[SV_MAX_FAILURES][SV_FAILURE_LEN];

    memset(&lim, 0, sizeof lim);
    memset(&ext, 0, sizeof ext);
    memset(&extra, 0, sizeof extra);
    sv_run_init(&run);
    gadpp_cli_begin(&cli, "gadpp-simview", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &a)) > 0) {
        if (!strcmp(o, "--quiet")) {
            quiet = 1;
            continue;
        }
        if (!strcmp(o, "--log")) log_path = a;
        else if (!strcmp(o, "--scenario")) scn_path = a;
        else if (!strcmp(o, "--backup-log")) backup = a;
        else if (!strcmp(o, "--key")) key_path = a;
        else if (!strcmp(o, "--svg")) svg = a;
        else if (!strcmp(o, "--summary")) out = a;
        else if (!strcmp(o, "--bs-summary")) bs = a;
        else if (!strcmp(o, "--robot-summary")) robot = a;
        else if (!strcmp(o, "--seed")) { if (parse_num(o, a, 0, 4294967295.0, &seed)) return 2; }
        else if (!strcmp(o, "--speedup")) { if (parse_num(o, a, 1e-3, 1e4, &speedup)) return 2; }
        else if (!strcmp(o, "--hosts")) { if (parse_num(o, a, 1, 64, &hosts)) return 2; }
        else if (!strcmp(o, "--grid-cell")) { if (parse_num(o, a, 1e-3, 1e3, &cell)) return 2; }
        else if (!strcmp(o, "--max-latency-ms")) {
            if (parse_num(o, a, 1e-3, 1e9, &v)) return 2;
            lim.max_latency_ms = v;
        } else if (!strcmp(o, "--max-latency-p95-ms")) {
            if (parse_num(o, a, 1e-3, 1e9, &v)) return 2;
            lim.max_latency_p95_ms = v;
        } else if (!strcmp(o, "--min-replans")) {
            if (parse_num(o, a, -1, 1e6, &v)) return 2;
            lim.min_replans = (int)v;
            replans_given = 1;
        } else if (!strcmp(o, "--max-reaction-p95-s")) {
            if (parse_num(o, a, 1e-3, 1e6, &v)) return 2;
            lim.max_reaction_p95_s = v;
        } else if (!strcmp(o, "--max-reaction-unresolved")) {
            if (parse_num(o, a, 0, 1e6, &v)) return 2;
            lim.max_reaction_unresolved = (int)v;
        } else if (!strcmp(o, "--min-alerts")) {
            if (parse_num(o, a, -1, 1e9, &v)) return 2;
            lim.min_alerts = (int)v;
        }
    }
    if (r < 0)
        return cli.status;
    if (!log_path || !scn_path)
        return gadpp_cli_usage(&cli, "--log and --scenario are required");
    if (gadpp_scenario_load(scn_path, &scn, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-simview: %s\n", err);
        return 2;
    }
    have_scn = 1;
    if (!replans_given) {
        /* Obstacles that move, hide or reappear must make the base station
         * replan at least once; a static field may be right the first time. */
        int dynamic = 0;
        for (int i = 0; i < scn.n_obstacles; i++)
            dynamic |= scn.obstacles[i].n_waypoints > 1 || scn.obstacles[i].n_hidden > 0;
        lim.min_replans = dynamic ? 1 : -1;
    }
    key_path = gadpp_keyfile_path(key_path, GADPP_KEY_NAME_MASTER, key_buf, sizeof key_buf);
    if (key_path) {
        if (gadpp_keyring_load(&keys, key_path, err, sizeof err) < 0 ||
            (!keys.has_master && snprintf(err, sizeof err, "%s: not a master key file (the run's "
                                          "record needs every link's key)", key_path) > 0)) {
            fprintf(stderr, "gadpp-simview: %s\n", err);
            goto done;
        }
        run.keys = &keys;
        /* a second keyring for the second log: a rotation is passed once */
        if (backup && gadpp_keyring_load(&keys2, key_path, err, sizeof err) < 0) {
            fprintf(stderr, "gadpp-simview: %s\n", err);
            goto done;
        }
        /* the launcher's clock, when it ran under one (key rotation) */
        if (gadpp_simclock_from_env(&clock, err, (int)sizeof err) == 0 && getenv("GADPP_EPOCH_US"))
            run.keys_clock = &clock;
    }
    if (sv_run_load(&run, log_path, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-simview: %s\n", err);
        goto done;
    }
    if (backup) {
        sv_run second;
        sv_run_init(&second);
        second.keys = run.keys ? &keys2 : NULL;
        second.keys_clock = run.keys_clock;
        /* A missing second record is not fatal: the first is the log. */
        if (sv_run_load(&second, backup, err, sizeof err) != 0)
            fprintf(stderr, "gadpp-simview: backup log: %s\n", err);
        else if (sv_run_merge(&run, &second, err, sizeof err) < 0) {
            fprintf(stderr, "gadpp-simview: %s\n", err);
            sv_run_free(&second);
            goto done;
        }
        run.n_unauthentic += second.n_unauthentic;
        sv_run_free(&second);
    }
    if (run.n_unauthentic > 0 && !quiet)
        printf("gadpp-simview: left out %ld message(s) without a valid MAC under the key\n",
               run.n_unauthentic);
    if (sv_run_stats(&run, cell, &st, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-simview: %s: %s\n", log_path, err);
        goto done;
    }
    sv_external_load(&ext, bs, robot, warn, sizeof warn);
    if (warn[0])
        fprintf(stderr, "gadpp-simview: %s\n", warn);
    n_why = sv_check(&st, &ext, &lim, speedup, why);
    /* Movers: the obstacles that move or hide (the static ones are the
     * map's business, not a reaction's or the clearance's: a contact with
     * them is counted as a collision all the same). */
    for (int i = 0; i < scn.n_obstacles && n_movers < 256; i++)
        if (scn.obstacles[i].n_waypoints > 1 || scn.obstacles[i].n_hidden > 0)
            movers[n_movers++] = scn.obstacles[i].id;
    if (run.n_truth_t > 0 && st.plans > 0) {
        if (sv_reaction_of(&run, scn.robot_radius, movers, n_movers, &extra.reaction, err,
                           sizeof err) != 0) {
            fprintf(stderr, "gadpp-simview: %s: %s\n", log_path, err);
            goto done;
        }
        extra.have_reaction = 1;
    }
    if (run.n_truth_t > 0) {
        if (sv_clearance_of(&run, scn.robot_radius, movers, n_movers, &extra.clearance, err,
                            sizeof err) != 0) {
            fprintf(stderr, "gadpp-simview: %s: %s\n", log_path, err);
            goto done;
        }
        extra.have_clearance = 1;
    }
    if (ext.traj_n >= 2) {
        if (sv_traj_measure(ext.traj, ext.traj_n, cell, &extra.traj, err, sizeof err) != 0)
            fprintf(stderr, "gadpp-simview: robot summary: %s\n", err);
        else
            extra.have_traj = 1;
    }
    n_why = sv_check_reaction(&extra, &lim, n_why, why);

    if (svg && sv_draw_run_safety(svg, &scn, &run, &st, ext.safety, 900, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-simview: %s\n", err);
        goto done;
    }
    memset(&meta, 0, sizeof meta);
    meta.scenario = scn.name;
    meta.scenario_file = scn_path;
    meta.seed = (long)seed;
    meta.speedup = speedup;
    meta.hosts = (int)hosts;
    meta.log_path = log_path;
    meta.svg_path = svg;
    meta.grid_cell_m = cell;
    meta.limits = &lim;
    meta.extra = &extra;
    if (out) {
        FILE *f = fopen(out, "w");
        int bad = !f || sv_summary_write(f, &meta, &run, &st, &ext, why, n_why) != 0;
        if (f && fclose(f) != 0)
            bad = 1;
        if (bad) {
            fprintf(stderr, "gadpp-simview: cannot write %s: %s\n", out, strerror(errno));
            goto done;
        }
    }
    if (!quiet) {
        printf("run: %s, %s, %d collision(s), %.1f s simulated; %ld alerts, %d plans "
               "(%d followed)\n", scn.name, st.arrived ? "arrived" : "did NOT arrive", st.collisions,
               st.t_last - st.t_first, st.alerts, st.plans, st.plans_followed);
        printf("run: path %.2f m (%.1f grid cells of %g m), smoothness %.4g /m, driven %.2f m; "
               "plan %.1f ms median, first %.1f ms\n", st.path_length_m, st.path_grid_length, cell,
               st.smoothness, st.driven_m, st.plan_ms.median, st.plan_ms_first);
        if (ext.have_bs)
            printf("run: alert -> path %.0f ms median, %.0f ms p95 (wall; %d samples); "
                   "%ld planner runs, %ld failed\n", ext.latency_sim_ms.median / speedup,
                   ext.latency_sim_ms.p95 / speedup, ext.latency_sim_ms.n, ext.planner_runs,
                   ext.plan_failed);
    }
    if (!quiet && extra.have_reaction)
        printf("run: reaction to a mover on the path: %d event(s), %d got a clear path "
               "(%d by a new one), median %.2f s, p95 %.2f s, max %.2f s (simulation); %d never\n",
               extra.reaction.events, extra.reaction.resolved, extra.reaction.by_new_path,
               extra.reaction.all.median, extra.reaction.all.p95, extra.reaction.all.max,
               extra.reaction.unresolved);
    if (!quiet && extra.have_traj)
        printf("run: driven %.2f m (%.1f grid cells), smoothness %.4g /m over %d samples\n",
               extra.traj.length_m, extra.traj.grid_length, extra.traj.smoothness,
               extra.traj.points);
    for (int i = 0; i < n_why; i++)
        printf("FAIL: %s\n", why[i]);
    rc = n_why ? 1 : 0;
done:
    sv_external_free(&ext);
    sv_run_free(&run);
    if (have_scn)
        gadpp_scenario_free(&scn);
    return rc;
}
