/*
 * robot_replay.c - gadpp-robot-replay: the robot of a logged run, driven
 * again offline by the same path messages.
 *
 *   gadpp-robot-replay --scenario FILE --log RUN.lcmlog [--from T --to T]
 *                      [--path-timeout S] [--key FILE] [--safety MODE] [--seed N]
 *
 * Every GADPP_PATH message of the log is offered to a fresh robot_sim (the
 * robot process without its transport: the same world, controller, path
 * rules and safety rule) when the simulation clock reaches the time it was
 * sent, and the world is stepped at 60 Hz to the end of the run. Between
 * --from and --to it prints the robot's state every 0.05 s (pose, speed,
 * what the safety rule is doing); at the end, whether it arrived and every
 * collision. The robot's side of a run is deterministic given its paths, so
 * while the replayed robot stays on the logged one's track it shows why a
 * contact happened; a changed robot departs from the poses the paths were
 * planned from, and from then on the replay only hints at what it would do.
 * The logged paths' based_on_robot_seq refers to states of the run, not of
 * the replay, so the start window of each path is the default one. The
 * stale-path hold is off unless --path-timeout is given: lcm-logger drops
 * datagrams under load, and a gap in the record is not one the robot saw.
 *
 * The log's GADPP_TRACKS messages (the base station's tracked movers) are
 * offered the same way; --safety MODE (gadpp-robot's) chooses what the
 * safety rule sees [the robot's default]: a run recorded in one mode can be
 * driven again in another.
 *
 * Exit status: 0 arrived without a collision, 1 not, 2 bad arguments or an
 * unreadable scenario or log.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/keyring.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/scenario.h>

#include "gadpp_path_t.h"
#include "gadpp_tracks_t.h"
#include "sim.h"

/* Offered this long after the header's send time: what delivery takes. */
#define REPLAY_DELIVERY_S 0.03

typedef struct replay_path {
    double t;
    int tracks;             /* 1: a tracks_t, 0: a path_t */
    int len;
    unsigned char *bytes;
} replay_path;

static const char *const hazard_name[] = { "none", "static", "moving", "escape", "backoff" };

static const char help[] =
    "gadpp-robot-replay - drives the robot again by the paths of a logged run\n"
    "usage: gadpp-robot-replay --scenario FILE --log RUN.lcmlog [--from T --to T]\n"
    "                          [--path-timeout S] [--key FILE] [--safety MODE] [--seed N]\n"
    "  --scenario FILE     the run's scenario\n"
    "  --log RUN.lcmlog    the run's log (lcm-logger)\n"
    "  --from T, --to T    print what the safety rule did between these times (seconds)\n"
    "  --path-timeout S    the robot's stale-path timeout [the robot's]\n"
    "  --key FILE          deployment key: verify the logged paths' MACs\n"
    "  --safety MODE       off, oracle, net, scan or both (gadpp-robot --safety) [oracle]\n"
    "  --seed N            the lidar's seed, the run's (gadpp-sim --seed) [1]\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--scenario", 1}, {"--log", 1}, {"--key", 1}, {"--from", 1},
                                     {"--to", 1}, {"--path-timeout", 1}, {"--safety", 1},
                                     {"--seed", 1},
                                     {NULL, 0}};

static int by_time(const void *a, const void *b)
{
    double x = ((const replay_path *)a)->t, y = ((const replay_path *)b)->t;
    return x < y ? -1 : x > y;
}

/* The header's send time of a well-formed path_t or tracks_t, or -1. */
static int sent_at(const lcm_eventlog_event_t *ev, int *tracks, double *t)
{
    *tracks = !strcmp(ev->channel, GADPP_CHAN_TRACKS);
    if (!*tracks && strcmp(ev->channel, GADPP_CHAN_PATH))
        return -1;
    if (ev->datalen < 0 ||
        !gadpp_msg_wire_ok(*tracks ? GADPP_MSG_TRACKS : GADPP_MSG_PATH, ev->data,
                           (size_t)ev->datalen))
        return -1;
    if (*tracks) {
        gadpp_tracks_t m;
        if (gadpp_tracks_t_decode(ev->data, 0, ev->datalen, &m) < 0)
            return -1;
        *t = (double)m.hdr.utime / 1e6;
        gadpp_tracks_t_decode_cleanup(&m);
    } else {
        gadpp_path_t m;
        if (gadpp_path_t_decode(ev->data, 0, ev->datalen, &m) < 0)
            return -1;
        *t = (double)m.hdr.utime / 1e6;
        gadpp_path_t_decode_cleanup(&m);
    }
    return 0;
}

/* The log's path and tracks messages, in send order. Returns how many, -1
 * on error; *n_tracks of them are tracks. */
static int load_paths(const char *path, replay_path **out, long *bad, int *n_tracks)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    lcm_eventlog_event_t *ev;
    replay_path *v = NULL;
    int n = 0, cap = 0;
    if (!log) {
        fprintf(stderr, "gadpp-robot-replay: %s: cannot open the log: %s\n", path, strerror(errno));
        return -1;
    }
    *n_tracks = 0;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        int tracks;
        double t;
        if (sent_at(ev, &tracks, &t) < 0) {
            *bad += !strcmp(ev->channel, GADPP_CHAN_PATH);
            lcm_eventlog_free_event(ev);
            continue;
        }
        if (n == cap) {
            replay_path *g = realloc(v, sizeof *v * (size_t)(cap = cap ? 2 * cap : 64));
            if (!g) {
                lcm_eventlog_free_event(ev);
                break;
            }
            v = g;
        }
        v[n].t = t + REPLAY_DELIVERY_S;
        v[n].tracks = tracks;
        *n_tracks += tracks;
        v[n].len = ev->datalen;
        v[n].bytes = malloc((size_t)ev->datalen);
        if (!v[n].bytes) {
            lcm_eventlog_free_event(ev);
            break;
        }
        memcpy(v[n].bytes, ev->data, (size_t)ev->datalen);
        n++;
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    qsort(v, (size_t)n, sizeof *v, by_time);
    *out = v;
    return n;
}

int main(int argc, char **argv)
{
    static gadpp_scenario scn;
    static robot_sim m;
    static gadpp_keyring keys;
    char key_buf[4200];
    const char *scn_path = NULL, *log_path = NULL, *key_path = NULL;
    double from = -1, to = -1, timeout = 0;
    long seed = 1;
    replay_path *ps = NULL;
    robot_sim_options o;
    long bad = 0;
    int np, n_tracks = 0, next = 0, rc = 2, r;
    robot_safety_mode safety = ROBOT_SAFETY_MODE_DEFAULT;
    const char *op, *a;
    gadpp_cli cli;
    char err[512];

    gadpp_cli_begin(&cli, "gadpp-robot-replay", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &op, &a)) > 0) {
        if (!strcmp(op, "--scenario"))
            scn_path = a;
        else if (!strcmp(op, "--log"))
            log_path = a;
        else if (!strcmp(op, "--key"))
            key_path = a;
        else if (!strcmp(op, "--from")) {
            if (gadpp_cli_number("gadpp-robot-replay", op, a, 0, 1e9, &from))
                return 2;
        } else if (!strcmp(op, "--to")) {
            if (gadpp_cli_number("gadpp-robot-replay", op, a, 0, 1e9, &to))
                return 2;
        } else if (!strcmp(op, "--safety")) {
            if (robot_safety_mode_parse(a, &safety) < 0)
                return gadpp_cli_usage(&cli, "--safety %s: expected off, oracle, net, scan or both",
                                       a);
        } else if (!strcmp(op, "--seed")) {
            if (gadpp_cli_long("gadpp-robot-replay", op, a, 0, 4294967295L, &seed))
                return 2;
        } else if (!strcmp(op, "--path-timeout")) {
            if (gadpp_cli_number("gadpp-robot-replay", op, a, 0, 1e6, &timeout))
                return 2;
        }
    }
    if (r < 0)
        return cli.status;
    if (!scn_path || !log_path) {
        return gadpp_cli_usage(&cli, "--scenario and --log are required");
    }
    if ((from < 0) != (to < 0) || (from >= 0 && to < from)) {
        fprintf(stderr, "gadpp-robot-replay: --from and --to go together, from <= to\n");
        return 2;
    }
    if (gadpp_scenario_load(scn_path, &scn, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-robot-replay: %s\n", err);
        return 2;
    }
    memset(&o, 0, sizeof o);
    o.path_timeout = timeout;
    o.safety = safety;
    o.lidar_seed = (unsigned)seed;
    key_path = gadpp_keyfile_path(key_path, GADPP_KEY_NAME_MASTER, key_buf, sizeof key_buf);
    if (key_path) {
        if (gadpp_keyring_load(&keys, key_path, err, sizeof err) < 0) {
            fprintf(stderr, "gadpp-robot-replay: %s\n", err);
            goto out_scn;
        }
        o.accept.keys = &keys;
        if (!gadpp_keyring_key(&keys, GADPP_KEY_PATH, 0)) {
            fprintf(stderr, "gadpp-robot-replay: %s: holds no path key (give the master or the "
                    "robot's key file)\n", key_path);
            goto out_scn;
        }
    }
    if ((np = load_paths(log_path, &ps, &bad, &n_tracks)) < 0)
        goto out_scn;
    if (np == n_tracks) {
        fprintf(stderr, "gadpp-robot-replay: %s: no path message in the log\n", log_path);
        goto out_paths;
    }
    if (robot_sim_init(&m, &scn, &o, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-robot-replay: %s\n", err);
        goto out_paths;
    }
    if (n_tracks)
        printf("gadpp-robot-replay: %d path and %d tracks messages (%ld unreadable paths left out), "
               "safety %s\n", np - n_tracks, n_tracks, bad, robot_safety_mode_name(m.safety_mode));
    else
        printf("gadpp-robot-replay: %d path messages (%ld unreadable left out)\n", np, bad);
    while (!m.done) {
        double t = robot_world_time(m.world);
        while (next < np && ps[next].t <= t) {
            if (ps[next].tracks)
                robot_sim_offer_tracks_bytes(&m, ps[next].bytes, (size_t)ps[next].len);
            else
                robot_sim_offer_bytes(&m, ps[next].bytes, (size_t)ps[next].len);
            next++;
        }
        robot_sim_step(&m);
        if (from >= 0 && t >= from && t <= to && m.steps % 3 == 0) {
            robot_pose p = robot_world_pose(m.world);
            double v, w;
            robot_world_velocity(m.world, &v, &w);
            printf("t=%.2f (%.3f, %.3f) heading %.3f v %.2f safety %s status %s collisions %d\n", t,
                   p.x, p.y, p.heading, v, hazard_name[m.hazard], robot_sim_status_name(m.status),
                   robot_world_collisions(m.world));
        }
    }
    printf("gadpp-robot-replay: %s at t=%.2f s: %s; %d collision(s)", robot_sim_status_name(m.status),
           m.t_end, m.reason, robot_world_collisions(m.world));
    for (int i = 0; i < robot_world_collisions(m.world); i++) {
        robot_world_collision e;
        if (robot_world_collision_at(m.world, i, &e) == 0)
            printf("%s t=%.3f obstacle %d at (%.3f, %.3f)", i ? "," : ":", e.t, e.obstacle_id, e.x, e.y);
    }
    printf("\n");
    rc = robot_sim_success(&m) ? 0 : 1;
    robot_sim_free(&m);
out_paths:
    for (int i = 0; i < np; i++)
        free(ps[i].bytes);
    free(ps);
out_scn:
    gadpp_scenario_free(&scn);
    return rc;
}
