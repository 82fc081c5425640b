/*
 * gadpp-faultcheck - one injected fault as a run's LCM log saw it.
 *
 *   gadpp-faultcheck --log FILE --fault-at T [--recover-at T2] [--cluster C]
 *
 * T and T2 are simulation seconds (when the fault began and when it was
 * undone, e.g. the base station restarted). Prints one "key value" line per
 * figure of soak_fault_result (faultlog.h), -1 for an event that never
 * happened, for the fault scripts to check against their bounds, then
 * skipped_heartbeats and skipped_alerts: logged messages that failed
 * gadpp_msg_wire_check and were left out (the first one's reason and the
 * counts also go to stderr).
 * Exit status 0, or 2 on bad arguments or an unreadable log.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include <gadpp_host/cli.h>
#include <gadpp_msgs/channels.h>

#include "faultlog.h"
#include "runlog.h"

/* Heartbeats and alert senders, which sv_run summarises away. A logged
 * message that is not exactly one well-formed message of its channel's type
 * (an injector's garbage, a truncated write) is skipped and counted, never
 * decoded (soak_*_from_wire); the first one's reason goes to stderr. */
static int read_side(const char *path, soak_side *s)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    lcm_eventlog_event_t *ev;
    if (!log)
        return -1;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        gadpp_wire_why why;
        size_t len = ev->datalen > 0 ? (size_t)ev->datalen : 0;
        if (soak_side_add(s, ev->channel, ev->data, len, &why) == 0 && s->bad_hb + s->bad_al == 1)
            fprintf(stderr, "gadpp-faultcheck: %s: event %lld on %s skipped: %s\n", path,
                    (long long)ev->eventnum, ev->channel, why.text);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    return 0;
}

static int num(const char *opt, const char *v, double *out)
{
    char *end;
    if (!v) {
        fprintf(stderr, "gadpp-faultcheck: %s needs a value\n", opt);
        return -1;
    }
    errno = 0;
    *out = strtod(v, &end);
    if (errno || end == v || *end) {
        fprintf(stderr, "gadpp-faultcheck: %s '%s': expected a number\n", opt, v);
        return -1;
    }
    return 0;
}

static const char help[] =
    "gadpp-faultcheck - judges a fault run's log: detection and recovery times (test actor)\n"
    "usage: gadpp-faultcheck --log FILE --fault-at T [--recover-at T2] [--cluster C]\n"
    "  --log FILE        the run's log\n"
    "  --fault-at T      when the fault began, seconds (>= 0)\n"
    "  --recover-at T2   when it ended\n"
    "  --cluster C       the cluster whose head was killed\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--log", 1}, {"--fault-at", 1}, {"--recover-at", 1}, {"--cluster", 1}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *log = NULL;
    soak_fault_query q = {-1, -1, -1};
    soak_fault_result f;
    double cl = -1;
    sv_run run;
    soak_side s;
    char err[300];
    int rc = 2, pr;
    const char *a, *v;
    gadpp_cli cli;

    gadpp_cli_begin(&cli, "gadpp-faultcheck", help, opts, 0, argc, argv);
    while ((pr = gadpp_cli_next(&cli, &a, &v)) > 0) {
        int r = 0;
        if (!strcmp(a, "--log")) log = v;
        else if (!strcmp(a, "--fault-at")) r = num(a, v, &q.fault_at);
        else if (!strcmp(a, "--recover-at")) r = num(a, v, &q.recover_at);
        else r = num(a, v, &cl);   /* --cluster */
        if (r)
            return 2;
    }
    if (pr < 0)
        return cli.status;
    q.cluster = (int)cl;
    if (!log || q.fault_at < 0) {
        fprintf(stderr, "gadpp-faultcheck: --log FILE and --fault-at T (>= 0) are required\n");
        return 2;
    }
    memset(&s, 0, sizeof s);
    sv_run_init(&run);
    if (sv_run_load(&run, log, err, sizeof err)) {
        fprintf(stderr, "gadpp-faultcheck: %s\n", err);
        goto cleanup;
    }
    if (read_side(log, &s)) {
        fprintf(stderr, "gadpp-faultcheck: %s: cannot read the log\n", log);
        goto cleanup;
    }
    if (soak_fault_analyze(&run, s.hb, s.n_hb, s.al, s.n_al, &q, &f)) {
        fprintf(stderr, "gadpp-faultcheck: --recover-at %g is before --fault-at %g\n",
                q.recover_at, q.fault_at);
        goto cleanup;
    }
    printf("states %d\ncollisions %d\nfinal_status %d\n", f.n_states, f.collisions,
           f.final_status);
    printf("first_collision_t %.3f\nfirst_collision_at %.2f,%.2f\n", f.first_collision_t,
           f.first_collision_x, f.first_collision_y);
    printf("outage_states %d\noutage_driving %d\noutage_holding %d\noutage_waiting %d\n",
           f.outage_states, f.outage_driving, f.outage_holding, f.outage_waiting);
    printf("outage_max_v %.3f\noutage_driven_m %.3f\nmax_state_gap_s %.3f\n", f.outage_max_v,
           f.outage_driven_m, f.max_state_gap_s);
    printf("last_path_before %.3f\nnew_path_s %.3f\nfollow_s %.3f\n", f.last_path_before,
           f.new_path_s, f.follow_s);
    printf("head_before %d\nhead_after %d\nfailover_s %.3f\nalert_resume_s %.3f\n"
           "max_alert_gap_s %.3f\n", f.head_before, f.head_after, f.failover_s,
           f.alert_resume_s, f.max_alert_gap_s);
    printf("skipped_heartbeats %d\nskipped_alerts %d\n", s.bad_hb, s.bad_al);
    if (s.no_memory)
        fprintf(stderr, "gadpp-faultcheck: %s: out of memory, %d heartbeats/alerts left out\n", log,
                s.no_memory);
    if (s.bad_hb + s.bad_al)
        fprintf(stderr, "gadpp-faultcheck: %s: %d heartbeat_t and %d alert_t messages skipped "
                "(not one well-formed message each)\n", log, s.bad_hb, s.bad_al);
    rc = 0;
cleanup:
    sv_run_free(&run);
    soak_side_free(&s);
    return rc;
}
