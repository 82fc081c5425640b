/*
 * simmon.c - gadpp-simmon: the live view of a run. Listens on the robot's,
 * the base station's and the cluster heads' channels and prints one line
 * every few simulated seconds (sim time, robot position and status, alerts,
 * plans, collisions) plus one line per new path.
 *
 *   gadpp-simmon [--lcm-url URL] [--every S] [--prefix TEXT] [--record FILE] [--key FILE]
 *                [--silent]
 *
 * With the deployment's master key (--key FILE, else $GADPP_KEY_DIR/master.key) a message
 * without a valid MAC is not part of the run it shows.
 * Runs until SIGINT/SIGTERM. Decodes through runlog.c, the same code that
 * reads the log afterwards, so the live figures and the summary agree.
 *
 * --record FILE also writes what it hears (robot states, paths, alerts) to
 * an LCM event log: a second witness beside lcm-logger. lcm-logger keeps
 * LCM's default subscription queue of 30 messages and drops datagrams when
 * it is not scheduled for a while on a loaded machine; this listener's
 * queues are unbounded, so its record of the paths is complete
 * (gadpp-simview --backup-log fills the logger's gaps from it).
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/keyring.h>
#include <gadpp_host/simclock.h>

#include "gadpp_robot_state_t.h"
#include "runlog.h"

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

typedef struct mon {
    sv_run run;
    double every, next_print;
    int paths_seen;
    const char *prefix;
    int silent;
    lcm_eventlog_t *rec;
    int failed;
} mon;

static const char *status_word(int s)
{
    static const char *const w[] = {"waiting", "driving", "holding", "arrived", "stopped"};
    return s >= 0 && s <= 4 ? w[s] : "?";
}

static void on_any(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    mon *m = user;
    char err[128];
    if (sv_run_add(&m->run, chan, rb->data, (int)rb->data_size, rb->recv_utime, err, sizeof err)) {
        fprintf(stderr, "gadpp-simmon: %s\n", err);
        m->failed = 1;
        g_stop = 1;
        return;
    }
    if (m->rec) {
        lcm_eventlog_event_t ev;
        memset(&ev, 0, sizeof ev);
        ev.timestamp = rb->recv_utime;
        ev.channellen = (int32_t)strlen(chan);
        ev.channel = (char *)chan;
        ev.datalen = (int32_t)rb->data_size;
        ev.data = rb->data;
        if (lcm_eventlog_write_event(m->rec, &ev) != 0) {
            fprintf(stderr, "gadpp-simmon: writing the record failed\n");
            m->failed = 1;
            g_stop = 1;
        }
    }
    if (m->silent)
        return;
    while (m->paths_seen < m->run.n_paths) {
        const sv_path *p = &m->run.paths[m->paths_seen++];
        printf("%s  t=%6.1f s  new path plan %lld: %.1f m, planned in %.0f ms\n", m->prefix, p->t,
               (long long)p->plan_id, p->length, p->plan_ms);
    }
    if (m->run.n_poses > 0) {
        const sv_pose *p = &m->run.poses[m->run.n_poses - 1];
        if (p->t >= m->next_print || p->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED) {
            if (m->next_print < INFINITY)
                printf("%s  t=%6.1f s  robot (%6.2f, %6.2f) %-7s  alerts %4d  paths %3d  "
                       "collisions %d\n", m->prefix, p->t, p->x, p->y, status_word(p->status),
                       m->run.n_alerts, m->run.n_paths, p->collisions);
            m->next_print = p->status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED
                                ? INFINITY : (floor(p->t / m->every) + 1) * m->every;
        }
    }
    fflush(stdout);
}

static const char help[] =
    "gadpp-simmon - watches a running simulation on the bus: a line every few seconds, and a\n"
    "               record of its paths, states and alerts\n"
    "usage: gadpp-simmon [--lcm-url URL] [--every S] [--prefix TEXT] [--record FILE]\n"
    "                    [--key FILE] [--silent]\n"
    "  --every S       seconds between status lines [5]\n"
    "  --record FILE   keep every datagram heard there (an LCM log)\n"
    "  --key FILE      deployment key: messages without its MAC are no part of the run\n"
    "  --silent        record only\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--lcm-url", 1}, {"--record", 1}, {"--key", 1},
                                     {"--prefix", 1},  {"--every", 1},  {"--silent", 0},
                                     {NULL, 0}};

int main(int argc, char **argv)
{
    static mon m;
    const char *url = NULL, *record = NULL, *key_path = NULL;
    static gadpp_keyring keys;
    char key_buf[4200];
    lcm_subscription_t *subs[3];
    lcm_t *lcm;
    int rc = 0, r;
    const char *o, *a;
    gadpp_cli cli;

    m.every = 5;
    m.prefix = "sim";
    gadpp_cli_begin(&cli, "gadpp-simmon", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &a)) > 0) {
        if (!strcmp(o, "--silent"))
            m.silent = 1;
        else if (!strcmp(o, "--lcm-url"))
            url = a;
        else if (!strcmp(o, "--record"))
            record = a;
        else if (!strcmp(o, "--key"))
            key_path = a;
        else if (!strcmp(o, "--prefix"))
            m.prefix = a;
        else if (!strcmp(o, "--every") &&
                 gadpp_cli_number("gadpp-simmon", o, a, 0.1, 3600, &m.every))
            return 2;
    }
    if (r < 0)
        return cli.status;
    sv_run_init(&m.run);
    /* With the deployment key the monitor believes what the processes
     * would (runlog.h); the record keeps every datagram as heard. */
    key_path = gadpp_keyfile_path(key_path, GADPP_KEY_NAME_MASTER, key_buf, sizeof key_buf);
    if (key_path) {
        char err[256];
        if (gadpp_keyring_load(&keys, key_path, err, sizeof err) < 0 ||
            (!keys.has_master && snprintf(err, sizeof err, "%s: not a master key file (the run's "
                                          "record needs every link's key)", key_path) > 0)) {
            fprintf(stderr, "gadpp-simmon: %s\n", err);
            return 2;
        }
        m.run.keys = &keys;
    }
    if (!url && !getenv("LCM_DEFAULT_URL"))
        url = GADPP_LCM_URL_DEFAULT;
    lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "gadpp-simmon: lcm_create failed (is there a multicast route?)\n");
        return 1;
    }
    /* Not the reports and the truth: they are the bulk of the traffic and
     * the live line does not need them. */
    subs[0] = lcm_subscribe(lcm, GADPP_CHAN_ROBOT_STATE, on_any, &m);
    subs[1] = lcm_subscribe(lcm, GADPP_CHAN_PATH, on_any, &m);
    subs[2] = lcm_subscribe(lcm, GADPP_CHAN_ALERT, on_any, &m);
    for (int i = 0; i < 3; i++) {
        if (!subs[i]) {
            fprintf(stderr, "gadpp-simmon: cannot subscribe\n");
            lcm_destroy(lcm);
            return 1;
        }
        lcm_subscription_set_queue_capacity(subs[i], 0);
    }
    if (record) {
        m.rec = lcm_eventlog_create(record, "w");
        if (!m.rec) {
            fprintf(stderr, "gadpp-simmon: cannot write %s\n", record);
            lcm_destroy(lcm);
            return 1;
        }
    }

    gadpp_cli_catch_stop(on_signal);
    while (!g_stop)
        if (lcm_handle_timeout(lcm, 200) < 0) {
            if (!g_stop) {
                fprintf(stderr, "gadpp-simmon: lcm_handle failed\n");
                rc = 1;
            }
            break;
        }
    lcm_destroy(lcm);
    if (m.rec)
        lcm_eventlog_destroy(m.rec);
    sv_run_free(&m.run);
    return rc || m.failed;
}
