/*
 * summary.c - a run's verdict and summary.json (see summary.h).
 */
#include "summary.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/json.h>

#include "gadpp_robot_state_t.h"

static double num(const gadpp_json *o, const char *key, double dflt)
{
    const gadpp_json *v = o ? gadpp_json_get(o, key) : NULL;
    return v && v->type == GADPP_JSON_NUMBER ? v->number : dflt;
}

static sv_dist dist(const gadpp_json *o, const char *key)
{
    const gadpp_json *d = o ? gadpp_json_get(o, key) : NULL;
    sv_dist r;
    memset(&r, 0, sizeof r);
    if (!d || d->type != GADPP_JSON_OBJECT)
        return r;
    r.n = (int)num(d, "n", 0);
    r.median = num(d, "median", 0);
    r.p95 = num(d, "p95", 0);
    r.max = num(d, "max", 0);
    r.mean = num(d, "mean", 0);
    r.sum = r.mean * r.n;
    return r;
}

static void copy_str(char *dst, size_t cap, const gadpp_json *o, const char *key)
{
    const gadpp_json *v = gadpp_json_get(o, key);
    snprintf(dst, cap, "%s", v && v->type == GADPP_JSON_STRING ? v->string : "");
}

/* The robot's trajectory into x->traj; a malformed one is left out with
 * a warning (the run's other figures still stand). */
static void load_traj(sv_external *x, const gadpp_json *arr, char *warn, size_t warnlen)
{
    gadpp_map_point *pts = NULL;
    char err[256];
    int n;
    if (!arr)
        return;
    n = gadpp_json_points(arr, &pts, err, sizeof err);
    if (n < 0) {
        snprintf(warn, warnlen, "robot summary: trajectory: %s; ", err);
        return;
    }
    x->traj = malloc(sizeof *x->traj * (size_t)(2 * n + 1));
    if (!x->traj) {
        snprintf(warn, warnlen, "robot summary: trajectory: out of memory; ");
        free(pts);
        return;
    }
    for (int i = 0; i < n; i++) {
        x->traj[2 * i] = pts[i].x;
        x->traj[2 * i + 1] = pts[i].y;
    }
    x->traj_n = n;
    free(pts);
}

void sv_external_free(sv_external *x)
{
    free(x->traj);
    x->traj = NULL;
    x->traj_n = 0;
}

/* A boolean member: 1, 0, or -1 when absent. */
static int flag(const gadpp_json *o, const char *key)
{
    const gadpp_json *v = o ? gadpp_json_get(o, key) : NULL;
    return v && v->type == GADPP_JSON_BOOL ? v->boolean != 0 : -1;
}

void sv_external_load(sv_external *x, const char *bs_json, const char *robot_json, char *warn,
                      size_t warnlen)
{
    gadpp_json *j = NULL;
    char err[256];
    size_t used = 0;

    memset(x, 0, sizeof *x);
    x->bs_authenticated = x->robot_authenticated = -1;
    if (warnlen)
        warn[0] = '\0';
    if (bs_json) {
        if (gadpp_json_load(bs_json, &j, err, sizeof err) == 0 && j->type == GADPP_JSON_OBJECT) {
            const gadpp_json *msgs = gadpp_json_get(j, "messages");
            x->have_bs = 1;
            x->planner_runs = (long)num(j, "replans", 0);
            x->plan_failed = (long)num(j, "plan_failed", 0);
            x->published = (long)num(j, "published", 0);
            x->alerts_applied = (long)num(msgs, "alerts", 0);
            x->bs_authenticated = flag(j, "authenticated");
            x->bs_dropped_auth = (long)num(gadpp_json_get(msgs, "dropped_by"), "auth", 0);
            x->bs_dropped_cluster = (long)num(gadpp_json_get(msgs, "dropped_by"), "cluster", 0);
            x->latency_sim_ms = dist(j, "latency_ms");
            x->bs_plan_ms = dist(j, "plan_ms");
        } else {
            used += (size_t)snprintf(warn + used, warnlen - used, "base station summary: %s; ",
                                     j ? "not a JSON object" : err);
        }
        gadpp_json_free(j);
        j = NULL;
    }
    if (robot_json && used < warnlen) {
        if (gadpp_json_load(robot_json, &j, err, sizeof err) == 0 && j->type == GADPP_JSON_OBJECT) {
            const gadpp_json *a = gadpp_json_get(j, "arrived");
            x->have_robot = 1;
            x->arrived = a && a->type == GADPP_JSON_BOOL && a->boolean;
            x->collisions = (int)num(j, "collisions", 0);
            x->robot_authenticated = flag(j, "authenticated");
            x->robot_rejected_auth = (long)num(gadpp_json_get(j, "rejected_by"), "auth", 0);
            x->time_s = num(j, "time_s", 0);
            x->distance_m = num(j, "distance_m", 0);
            copy_str(x->status, sizeof x->status, j, "status");
            copy_str(x->reason, sizeof x->reason, j, "reason");
            copy_str(x->safety, sizeof x->safety, j, "safety");
            x->first_path_s = num(j, "first_path_s", -1);
            x->have_first_path = x->first_path_s >= 0;
            load_traj(x, gadpp_json_get(j, "trajectory"), warn + used, warnlen - used);
        } else {
            snprintf(warn + used, warnlen - used, "robot summary: %s",
                     j ? "not a JSON object" : err);
        }
        gadpp_json_free(j);
    }
}

static int fail(char why[SV_MAX_FAILURES][SV_FAILURE_LEN], int n, const char *fmt, ...)
{
    va_list ap;
    if (n >= SV_MAX_FAILURES)
        return n;
    va_start(ap, fmt);
    vsnprintf(why[n], SV_FAILURE_LEN, fmt, ap);
    va_end(ap);
    return n + 1;
}

static const char *status_name(int st)
{
    switch (st) {
    case GADPP_ROBOT_STATE_T_STATUS_WAITING: return "waiting";
    case GADPP_ROBOT_STATE_T_STATUS_DRIVING: return "driving";
    case GADPP_ROBOT_STATE_T_STATUS_HOLDING: return "holding";
    case GADPP_ROBOT_STATE_T_STATUS_ARRIVED: return "arrived";
    case GADPP_ROBOT_STATE_T_STATUS_STOPPED: return "stopped";
    default: return "unknown (no robot state logged)";
    }
}

sv_limits sv_limits_effective(const sv_limits *lim)
{
    sv_limits e = *lim;
    if (!(e.max_latency_ms > 0))
        e.max_latency_ms = 500;
    if (!(e.max_latency_p95_ms > 0))
        e.max_latency_p95_ms = 10000;
    if (e.min_alerts == 0)
        e.min_alerts = 1;
    return e;
}

int sv_check(const sv_stats *s, const sv_external *x, const sv_limits *lim, double speedup,
             char why[SV_MAX_FAILURES][SV_FAILURE_LEN])
{
    int n = 0;
    sv_limits e = sv_limits_effective(lim);
    double max_med = e.max_latency_ms, max_p95 = e.max_latency_p95_ms;
    int min_alerts = e.min_alerts;
    int replans = s->plans > 0 ? s->plans - 1 : 0;

    if (!x->have_robot)
        n = fail(why, n, "the robot wrote no summary (did it crash or never start?)");
    if (!x->have_bs)
        n = fail(why, n, "the base station wrote no summary (did it crash or never start?)");
    if (!s->arrived)
        n = fail(why, n, "the robot did not reach the goal: last state %s at (%.2f, %.2f), t = %.1f s%s%s",
                 status_name(s->final_status), s->final_x, s->final_y, s->t_last,
                 x->have_robot && x->reason[0] ? ": " : "", x->have_robot ? x->reason : "");
    else if (x->have_robot && !x->arrived)
        n = fail(why, n, "the log says arrived but the robot's summary does not (%s)", x->reason);
    if (s->collisions > 0 || (x->have_robot && x->collisions > 0))
        n = fail(why, n, "%d collision(s)", s->collisions > x->collisions ? s->collisions : x->collisions);
    if (min_alerts > 0 && s->alerts < min_alerts)
        n = fail(why, n, "%ld alert(s) on the network, expected at least %d (is the sensor field up?)",
                 s->alerts, min_alerts);
    if (s->plans < 1)
        n = fail(why, n, "no path was published");
    if (lim->min_replans > 0 && replans < lim->min_replans)
        n = fail(why, n, "%d replan(s) published, expected at least %d", replans, lim->min_replans);
    if (x->have_bs && min_alerts > 0 && x->alerts_applied < 1)
        n = fail(why, n, "the base station applied no alert");
    if (x->have_bs && x->latency_sim_ms.n > 0 && speedup > 0) {
        if (x->latency_sim_ms.median / speedup > max_med)
            n = fail(why, n, "alert -> path latency median %.0f ms (wall) over the bound %.0f ms",
                     x->latency_sim_ms.median / speedup, max_med);
        if (x->latency_sim_ms.p95 / speedup > max_p95)
            n = fail(why, n, "alert -> path latency p95 %.0f ms (wall) over the bound %.0f ms",
                     x->latency_sim_ms.p95 / speedup, max_p95);
    }
    if (s->plans_missing > 0)
        n = fail(why, n, "%d followed plan(s) missing from the log (lost datagrams?)", s->plans_missing);
    return n;
}

int sv_check_reaction(const sv_extra *e, const sv_limits *lim, int n,
                      char why[SV_MAX_FAILURES][SV_FAILURE_LEN])
{
    const sv_reaction *r = &e->reaction;
    if (!(lim->max_reaction_p95_s > 0))
        return n;
    if (!e->have_reaction)
        return fail(why, n, "no reaction time could be measured (no ground truth or no path in the log)");
    if (r->all.n > 0 && r->all.p95 > lim->max_reaction_p95_s)
        n = fail(why, n, "reaction to a mover on the path p95 %.2f s (simulation) over the bound %.2f s",
                 r->all.p95, lim->max_reaction_p95_s);
    if (r->unresolved > lim->max_reaction_unresolved)
        n = fail(why, n, "%d mover event(s) on the path never got a clear path, at most %d allowed",
                 r->unresolved, lim->max_reaction_unresolved);
    return n;
}

static void jstr(FILE *f, const char *s)
{
    gadpp_json_write_string(f, s ? s : "");
}

static void jdist(FILE *f, const char *key, const sv_dist *d, double scale, const char *extra)
{
    /* No sample, no figure: null, never a 0 that reads as "instant". */
    if (d->n <= 0) {
        fprintf(f, "  \"%s\": {\"n\": 0, \"median\": null, \"p95\": null, \"max\": null, "
                   "\"mean\": null%s},\n", key, extra ? extra : "");
        return;
    }
    fprintf(f, "  \"%s\": {\"n\": %d, \"median\": %.3f, \"p95\": %.3f, \"max\": %.3f, \"mean\": %.3f%s},\n",
            key, d->n, d->median * scale, d->p95 * scale, d->max * scale, d->mean * scale,
            extra ? extra : "");
}

/* A distribution's median, p95 and max, or nulls when it is empty. */
static void jquant(FILE *f, const char *prefix, const sv_dist *d)
{
    if (d->n > 0)
        fprintf(f, ", \"%smedian\": %.3f, \"%sp95\": %.3f, \"%smax\": %.3f, \"%smean\": %.3f",
                prefix, d->median, prefix, d->p95, prefix, d->max, prefix, d->mean);
    else
        fprintf(f, ", \"%smedian\": null, \"%sp95\": null, \"%smax\": null, \"%smean\": null",
                prefix, prefix, prefix, prefix);
}

static void write_extra(FILE *f, const sv_extra *e)
{
    if (e && e->have_reaction) {
        const sv_reaction *r = &e->reaction;
        fprintf(f, "  \"reaction_s\": {\"mover_events\": %d, \"resolved\": %d, \"by_new_path\": %d, "
                   "\"by_mover\": %d, \"unresolved\": %d", r->events, r->resolved, r->by_new_path,
                r->by_mover, r->unresolved);
        jquant(f, "", &r->all);
        jquant(f, "replan_", &r->replan);
        fprintf(f, ", \"clock\": \"sim\"},\n");
    } else {
        fprintf(f, "  \"reaction_s\": null,\n");
    }
    if (e && e->have_clearance && e->clearance.samples > 0)
        fprintf(f, "  \"min_clearance_m\": %.3f,\n  \"min_clearance_at\": {\"t\": %.3f, "
                   "\"obstacle\": %d, \"robot_states\": %d},\n", e->clearance.min_m,
                e->clearance.t, e->clearance.obstacle_id, e->clearance.samples);
    else
        fprintf(f, "  \"min_clearance_m\": null,\n  \"min_clearance_at\": null,\n");
    if (e && e->have_traj && e->traj.points >= 2)
        fprintf(f, "  \"driven\": {\"points\": %d, \"length_m\": %.3f, \"length_grid\": %.2f, "
                   "\"smoothness\": %.6g, \"max_turn_rad\": %.4f},\n", e->traj.points,
                e->traj.length_m, e->traj.grid_length, e->traj.smoothness, e->traj.max_turn_rad);
    else
        fprintf(f, "  \"driven\": null,\n");
}

int sv_summary_write(FILE *f, const sv_meta *m, const sv_run *r, const sv_stats *s,
                     const sv_external *x, char why[][SV_FAILURE_LEN], int n_why)
{
    char extra[128];
    double k = m->speedup > 0 ? m->speedup : 1;
    int replans = s->plans > 0 ? s->plans - 1 : 0;
    fprintf(f, "{\n  \"scenario\": ");
    jstr(f, m->scenario);
    fprintf(f, ",\n  \"scenario_file\": ");
    jstr(f, m->scenario_file);
    fprintf(f, ",\n  \"seed\": %ld,\n  \"speedup\": %g,\n  \"hosts\": %d,\n", m->seed, m->speedup,
            m->hosts);
    /* Authenticated only when the record was read under the keys and
     * every process that said so ran with its own (issue 20). */
    fprintf(f, "  \"authenticated\": %s,\n",
            r->keys && x->bs_authenticated != 0 && x->robot_authenticated != 0 ? "true" : "false");
    /* "oracle": the robot's safety rule read the world's true bodies, a
     * reference no real robot has (robot/sim.h); null: it did not say. */
    if (x->safety[0]) {
        fprintf(f, "  \"safety\": ");
        jstr(f, x->safety);
        fprintf(f, ",\n");
    } else {
        fprintf(f, "  \"safety\": null,\n");
    }
    fprintf(f, "  \"auth_dropped\": {\"recorder\": %ld, \"basestation_auth\": %ld, "
               "\"basestation_cluster\": %ld, \"robot_auth\": %ld},\n",
            r->n_unauthentic, x->bs_dropped_auth, x->bs_dropped_cluster, x->robot_rejected_auth);
    fprintf(f, "  \"passed\": %s,\n  \"failures\": [", n_why ? "false" : "true");
    for (int i = 0; i < n_why; i++) {
        fputs(i ? ", " : "", f);
        jstr(f, why[i]);
    }
    fprintf(f, "],\n");
    if (m->limits) {
        sv_limits e = sv_limits_effective(m->limits);
        fprintf(f, "  \"checks\": {\"latency_median_ms\": %g, \"latency_p95_ms\": %g, "
                   "\"min_replans\": %d, \"min_alerts\": %d", e.max_latency_ms,
                e.max_latency_p95_ms, e.min_replans > 0 ? e.min_replans : 0,
                e.min_alerts > 0 ? e.min_alerts : 0);
        if (e.max_reaction_p95_s > 0)
            fprintf(f, ", \"reaction_p95_s\": %g, \"reaction_unresolved\": %d",
                    e.max_reaction_p95_s, e.max_reaction_unresolved);
        fprintf(f, "},\n");
    }
    fprintf(f, "  \"arrived\": %s,\n  \"collisions\": %d,\n", s->arrived ? "true" : "false",
            s->collisions > x->collisions ? s->collisions : x->collisions);
    fprintf(f, "  \"robot_status\": ");
    jstr(f, x->have_robot ? x->status : status_name(s->final_status));
    fprintf(f, ",\n  \"robot_reason\": ");
    jstr(f, x->reason);
    fprintf(f, ",\n  \"time_s\": %.3f,\n", x->have_robot ? x->time_s : s->t_last - s->t_first);
    fprintf(f, "  \"alerts\": %ld,\n  \"alert_changes\": %ld,\n  \"alerts_applied\": %ld,\n", s->alerts,
            s->alert_changes, x->alerts_applied);
    fprintf(f, "  \"replans\": %d,\n  \"plans\": %d,\n  \"plans_followed\": %d,\n", replans, s->plans,
            s->plans_followed);
    fprintf(f, "  \"planner_runs\": %ld,\n  \"plan_failed\": %ld,\n", x->planner_runs, x->plan_failed);
    /* Latency as the base station measured it, alert stamp to path stamp on
     * the shared clock; wall = simulation / speed-up. */
    jdist(f, "alert_to_path_ms", &x->latency_sim_ms, 1.0 / k, ", \"clock\": \"wall\"");
    jdist(f, "alert_to_path_sim_ms", &x->latency_sim_ms, 1.0, NULL);
    snprintf(extra, sizeof extra, ", \"first\": %.3f, \"total\": %.3f", s->plan_ms_first,
             s->plan_ms.sum);
    jdist(f, "plan_ms", &s->plan_ms, 1.0, extra);
    snprintf(extra, sizeof extra, ", \"total\": %.3f", x->bs_plan_ms.sum);
    jdist(f, "planner_run_ms", &x->bs_plan_ms, 1.0, extra);
    fprintf(f, "  \"path_length\": %.3f,\n  \"path_length_grid\": %.2f,\n  \"grid_cell_m\": %g,\n",
            s->path_length_m, s->path_grid_length, m->grid_cell_m);
    fprintf(f, "  \"smoothness\": %.6g,\n  \"driven_m\": %.3f,\n", s->smoothness, s->driven_m);
    /* What the robot took to be under way, from its first state (robot.json). */
    if (x->have_robot && x->have_first_path)
        fprintf(f, "  \"first_path_s\": %.3f,\n", x->first_path_s);
    else
        fprintf(f, "  \"first_path_s\": null,\n");
    write_extra(f, m->extra);
    fprintf(f, "  \"log\": {\"file\": ");
    jstr(f, m->log_path);
    fprintf(f, ", \"events\": %ld, \"robot_states\": %d, \"paths\": %d, \"truths\": %ld, "
               "\"reports\": %ld, \"heartbeats\": %ld, \"undecodable\": %ld, \"other\": %ld, "
               "\"paths_from_backup\": %d, \"states_from_backup\": %d},\n",
            r->n_events, r->n_poses, r->n_paths, r->n_truths, r->n_reports, r->n_heartbeats,
            r->n_undecodable, r->n_other, r->n_paths_merged, r->n_poses_merged);
    fprintf(f, "  \"picture\": ");
    jstr(f, m->svg_path);
    fprintf(f, "\n}\n");
    return ferror(f) ? -1 : 0;
}
