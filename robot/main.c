/*
 * main.c - gadpp-robot: the robot and its world as one process.
 *
 *   gadpp-robot --scenario FILE [--lcm-url URL] [--summary OUT.json]
 *               [--speedup K] [--epoch-us US] [--safety MODE] [--quiet]
 *               [--straight] [--free-run] [--safety-margin M] [--safety-spread V]
 *               [--key FILE | --insecure] [--path-timeout S] [--seed N]
 *
 * Steps the world at a fixed 60 Hz of simulation time, paced to the shared
 * clock (simclock.h: GADPP_EPOCH_US / GADPP_SPEEDUP, or the flags), takes
 * paths from GADPP_PATH, publishes robot_state_t on GADPP_ROBOT_STATE at
 * 20 Hz and ground_truth_t on GADPP_TRUTH at the sensing rate (at least
 * 10 Hz), and every sweep of its lidar as scan_t on GADPP_SCAN with the
 * tracks its tracker made of it (tracks_t on GADPP_ROBOT_TRACKS, signed
 * like its states), so that the log holds what the robot sensed. --seed
 * seeds the lidar's noise (gadpp-sim passes the run's seed). Ends on arrival, the scenario's duration, or SIGINT/SIGTERM;
 * writes the summary; exits 0 only when it arrived without a collision.
 *
 * --straight gives the robot a straight path from start to goal (plan 0)
 * before any base station speaks; --free-run steps as fast as it can
 * instead of following the clock (with --lcm-url memq:// and --straight,
 * a benchmark of the world that needs no network).
 *
 * --path-timeout S: hold when no fresh path message (a new plan, or the
 * plan in use re-sent by the base station) has come for S simulation
 * seconds (default ROBOT_PATH_TIMEOUT_S; 0 turns it off, and --straight,
 * which has no base station behind it, starts with it off).
 *
 * --safety MODE: which tracks the safety rule (safety.h) is given: off (no
 * rule; --safety-off is the same), oracle (the world's true bodies, exact:
 * a reference no real robot has, marked in the summary as "safety":
 * "oracle"), net (the base station's tracks_t on GADPP_TRACKS), scan (the
 * robot's own tracker), both (net and scan). Default: ROBOT_SAFETY_MODE_DEFAULT_IS
 * (sim.h).
 *
 * Keys: the robot's key file (--key FILE, else $GADPP_KEY_DIR/robot.key;
 * gadpp-keygen --robot) holds K_path, which only it and the base station
 * hold (gadpp/kdf.h): a path must carry the base station's MAC under it
 * (else it is refused as "auth") and the robot's states are signed. Without
 * a key file the robot refuses to run unless given --insecure. On SIGHUP
 * it reads its key file again (a key rotation, gadpp/keysched.h: the next
 * epoch's K_path and the schedule); a file it cannot use is refused with
 * the reason, and the robot keeps its keys.
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/scenario.h>
#include <gadpp_host/simclock.h>

#include "gadpp_ground_truth_t.h"
#include "gadpp_path_t.h"
#include "gadpp_robot_state_t.h"
#include "gadpp_scan_t.h"
#include "gadpp_tracks_t.h"

#include "scan_wire.h"
#include "sim.h"

#define MAX_TRUTH 256
/* Steps run back to back at most before the process handles messages
 * again, when it has fallen behind the clock (10 s of sim time). */
#define MAX_CATCHUP 600

static volatile sig_atomic_t g_stop, g_reload;

static void on_signal(int sig)
{
    g_stop = sig;
}

static void on_hangup(int sig)
{
    (void)sig;
    g_reload = 1;
}

/* The robot's file: the path key, and never the master. */
static int robot_role(const gadpp_keyring *kr)
{
    return !kr->has_master && kr->ep[0].has_path && kr->node_id == 0;
}

typedef struct app {
    robot_sim sim;
    lcm_t *lcm;
    int64_t boot_id;
    int64_t seq_state, seq_truth, seq_scan, seq_tracks;
    gadpp_keyring *keys;            /* NULL: unauthenticated */
    int n_epochs;                   /* keys->n_epochs when last looked at */
    uint8_t tx[4096];               /* a robot_state_t being signed */
    uint8_t tx_tracks[8192];        /* a tracks_t being signed (64 tracks: 5 KB) */
    gadpp_obstacle_t obs[MAX_TRUTH];
    double vx[MAX_TRUTH * GADPP_SCN_MAX_VERTICES], vy[MAX_TRUTH * GADPP_SCN_MAX_VERTICES];
    int quiet;
} app;

static void on_path(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    app *a = user;
    long refreshed = a->sim.n_refreshed;
    robot_path_verdict v = robot_sim_offer_bytes(&a->sim, rb->data, rb->data_size);
    (void)chan;
    /* A flood's drops are counted, not each logged: the log would cost
     * what the limit saves. The first and every 1000th say it. */
    if (v == ROBOT_PATH_FLOOD && a->sim.acc.counts[ROBOT_PATH_FLOOD] % 1000 != 1)
        return;
    if (!a->quiet && a->sim.n_refreshed == refreshed)
        fprintf(stderr, "gadpp-robot: t=%.2f path plan %lld: %s%s%s\n",
                robot_world_time(a->sim.world), (long long)a->sim.acc.msg_plan,
                robot_path_verdict_name(v), v == ROBOT_PATH_OK ? "" : ": ",
                v == ROBOT_PATH_OK ? "" : a->sim.acc.reason);
}

static void on_tracks(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    app *a = user;
    robot_tracks_verdict v = robot_sim_offer_tracks_bytes(&a->sim, rb->data, rb->data_size);
    (void)chan;
    /* Accepted ones come several times a second: only refusals are logged,
     * and a flood's only the first and every 1000th. */
    if (v == ROBOT_TRACKS_OK || a->quiet ||
        (v == ROBOT_TRACKS_FLOOD && a->sim.tacc.counts[ROBOT_TRACKS_FLOOD] % 1000 != 1))
        return;
    fprintf(stderr, "gadpp-robot: t=%.2f tracks: %s: %s\n", robot_world_time(a->sim.world),
            robot_tracks_verdict_name(v), a->sim.tacc.reason);
}

/* The path budget's clock: the robot's own simulation time. */
static int64_t sim_now_us(void *ctx)
{
    const app *a = ctx;
    return (int64_t)llround(robot_world_time(a->sim.world) * 1e6);
}

static gadpp_header_t header(const app *a, int32_t sender, int64_t seq)
{
    gadpp_header_t h;
    memset(&h, 0, sizeof h);
    h.version = GADPP_HEADER_T_VERSION;
    h.sender = sender;
    h.seq = seq;
    h.utime = (int64_t)llround(robot_world_time(a->sim.world) * 1e6);
    h.boot_id = a->boot_id;
    return h;
}

static void publish_state(app *a)
{
    gadpp_robot_state_t m;
    memset(&m, 0, sizeof m);
    m.hdr = header(a, GADPP_SENDER_ROBOT, ++a->seq_state);
    robot_sim_note_state(&a->sim, m.hdr.seq);
    robot_sim_fill_state(&a->sim, &m);
    if (a->keys) {
        int n = gadpp_robot_state_t_encode(a->tx, 0, (int)sizeof a->tx, &m);
        gadpp_keyring_set_time(a->keys, sim_now_us(a));
        if (n > 0 && gadpp_keyring_sign(a->keys, GADPP_CHAN_ROBOT_STATE, a->tx, (size_t)n) == 0)
            lcm_publish(a->lcm, GADPP_CHAN_ROBOT_STATE, a->tx, (unsigned)n);
        return;
    }
    gadpp_robot_state_t_publish(a->lcm, GADPP_CHAN_ROBOT_STATE, &m);
}

static void publish_truth(app *a)
{
    gadpp_ground_truth_t m;
    memset(&m, 0, sizeof m);
    m.hdr = header(a, GADPP_SENDER_WORLD, ++a->seq_truth);
    m.n_obstacles = (int16_t)robot_sim_fill_truth(&a->sim, a->obs, a->vx, a->vy, MAX_TRUTH);
    m.obstacles = a->obs;
    gadpp_ground_truth_t_publish(a->lcm, GADPP_CHAN_TRUTH, &m);
}

/* The sweep just taken, as the world's lidar sent it (sender world,
 * unsigned like the truth: in the simulation the sensor is part of the
 * world process), and the robot's tracks after it. */
static void publish_scan(app *a, const robot_scan *s)
{
    gadpp_scan_t m;
    gadpp_tracks_t tm;
    robot_track tr[ROBOT_TRACK_MAX];
    gadpp_track_t out[ROBOT_TRACK_MAX];
    int i, n;
    memset(&m, 0, sizeof m);
    m.hdr = header(a, GADPP_SENDER_WORLD, ++a->seq_scan);
    if (robot_scan_to_msg(s, &m) == 0)
        gadpp_scan_t_publish(a->lcm, GADPP_CHAN_SCAN, &m);
    n = robot_sim_tracks(&a->sim, tr, ROBOT_TRACK_MAX);
    memset(&tm, 0, sizeof tm);
    tm.hdr = header(a, GADPP_SENDER_ROBOT, ++a->seq_tracks);
    for (i = 0; i < n; i++) {
        out[i].id = tr[i].id;
        out[i].x = tr[i].x;
        out[i].y = tr[i].y;
        out[i].vx = tr[i].vx;
        out[i].vy = tr[i].vy;
        out[i].radius = tr[i].radius;
        out[i].pos_sigma = tr[i].pos_sigma;
        out[i].vel_sigma = tr[i].vel_sigma;
        out[i].utime = (int64_t)llround(tr[i].t * 1e6);
    }
    tm.n_tracks = (int16_t)n;
    tm.tracks = out;
    if (a->keys) {
        int len = gadpp_tracks_t_encode(a->tx_tracks, 0, (int)sizeof a->tx_tracks, &tm);
        gadpp_keyring_set_time(a->keys, sim_now_us(a));
        if (len > 0 &&
            gadpp_keyring_sign(a->keys, GADPP_CHAN_ROBOT_TRACKS, a->tx_tracks, (size_t)len) == 0)
            lcm_publish(a->lcm, GADPP_CHAN_ROBOT_TRACKS, a->tx_tracks, (unsigned)len);
        return;
    }
    gadpp_tracks_t_publish(a->lcm, GADPP_CHAN_ROBOT_TRACKS, &tm);
}

/* Plan 0 from start to goal, through the same rules as any other path. */
static robot_path_verdict offer_straight(app *a, const gadpp_scenario *s)
{
    gadpp_path_t m;
    double x[2], y[2];
    unsigned char *buf;
    int n;
    robot_path_verdict v;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = GADPP_SENDER_BASESTATION;
    m.hdr.utime = sim_now_us(a);   /* the freshness window (path_accept.h) */
    x[0] = s->start.x;
    y[0] = s->start.y;
    x[1] = s->goal.x;
    y[1] = s->goal.y;
    m.degree = 1;
    m.n_points = 2;
    m.point_x = x;
    m.point_y = y;
    n = gadpp_path_t_encoded_size(&m);
    buf = malloc((size_t)n);
    /* Signed as the base station would, so that it passes the same rules. */
    if (!buf || gadpp_path_t_encode(buf, 0, n, &m) != n ||
        (a->keys && (gadpp_keyring_set_time(a->keys, sim_now_us(a)),
                     gadpp_keyring_sign(a->keys, GADPP_CHAN_PATH, buf, (size_t)n) != 0))) {
        free(buf);
        return ROBOT_PATH_DECODE;
    }
    v = robot_sim_offer_bytes(&a->sim, buf, (size_t)n);
    free(buf);
    return v;
}

/* Between steps: SIGHUP's reload of the key file, and the end of a key
 * rotation's overlap, each logged with the paths refused as auth so far. */
static void keys_tick(app *a, const char *key_path)
{
    char err[600], what[160];
    int was = a->n_epochs;
    gadpp_keyring_set_time(a->keys, sim_now_us(a));
    if (g_reload) {
        g_reload = 0;
        if (gadpp_keyring_reload(a->keys, key_path, robot_role, err, sizeof err) != 0)
            fprintf(stderr, "gadpp-robot: keys: reload refused, keeping %s: %s\n",
                    gadpp_keyring_describe(a->keys, what, sizeof what), err);
        else
            fprintf(stderr, "gadpp-robot: keys: t=%.2f reloaded %s: %s\n",
                    robot_world_time(a->sim.world), key_path,
                    gadpp_keyring_describe(a->keys, what, sizeof what));
    } else if (was == 2 && a->keys->n_epochs == 1) {
        fprintf(stderr, "gadpp-robot: keys: t=%.2f the old epoch is no longer accepted, epoch %u "
                "alone; refused as auth so far: %ld\n", robot_world_time(a->sim.world),
                a->keys->ep[0].epoch, a->sim.acc.counts[ROBOT_PATH_AUTH]);
    }
    a->n_epochs = a->keys->n_epochs;
}

static const char help[] =
    "gadpp-robot - the robot and the world it drives in (Box2D), one process on the LCM bus\n"
    "usage: gadpp-robot --scenario FILE [--lcm-url URL] [--summary OUT.json]\n"
    "                   [--speedup K] [--epoch-us US] [--safety MODE] [--quiet]\n"
    "                   [--straight] [--free-run] [--safety-margin M] [--safety-spread V]\n"
    "                   [--key FILE | --insecure] [--path-timeout S] [--seed N]\n"
    "Follows the paths of GADPP_PATH, publishes GADPP_ROBOT_STATE (20 Hz),\n"
    "GADPP_TRUTH (the sensing rate), its lidar's sweeps (GADPP_SCAN) and its\n"
    "tracks of them (GADPP_ROBOT_TRACKS). Ends on arrival, the scenario's duration or\n"
    "SIGINT/SIGTERM; exits 0 only when it arrived without a collision.\n"
    "  --scenario FILE     the scenario: map, robot, scripted obstacles\n"
    "  --lcm-url URL       the bus [$LCM_DEFAULT_URL, else ttl=0 multicast]\n"
    "  --summary OUT.json  write the run's summary there at the end\n"
    "  --speedup K, --epoch-us US  the shared clock [$GADPP_SPEEDUP, $GADPP_EPOCH_US]\n"
    "  --safety MODE       the tracks the safety rule sees: off (no rule), oracle (the\n"
    "                      world's true bodies: a reference, marked in the summary), net\n"
    "                      (the base station's GADPP_TRACKS), scan (the robot's own\n"
    "                      tracker), both (net and scan) [oracle]\n"
    "  --safety-off        the same as --safety off\n"
    "  --safety-margin M   metres kept free beyond the stopping distance [0.25]\n"
    "  --safety-spread V   predicted clearance growth, times a mover's speed per second [1]\n"
    "  --straight          a straight path from start to goal before any base station speaks\n"
    "  --free-run          step as fast as possible instead of following the clock\n"
    "  --path-timeout S    hold after S s without a fresh path [2.5; 0: never]\n"
    "  --seed N            the lidar's noise seed, the run's seed [1]\n"
    "  --key FILE          the robot's key file (gadpp-keygen --robot) [$GADPP_KEY_DIR/robot.key]\n"
    "  --insecure          run without keys: paths unchecked, states unsigned\n"
    "  --quiet             no log lines\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {
    {"--scenario", 1},      {"--lcm-url", 1},       {"--summary", 1},     {"--key", 1},
    {"--speedup", 1},       {"--safety-margin", 1}, {"--safety-spread", 1},
    {"--path-timeout", 1},  {"--epoch-us", 1},      {"--safety", 1},      {"--seed", 1},
    {"--safety-off", 0},    {"--quiet", 0},         {"--straight", 0},    {"--free-run", 0},
    {"--insecure", 0},      {NULL, 0}};

int main(int argc, char **argv)
{
    static app a; /* large (truth buffers): static, not on the stack */
    const char *scn_path = NULL, *url = NULL, *summary = NULL, *key_path = NULL;
    static gadpp_keyring keys;
    char key_buf[4200];
    int insecure = 0;
    double speedup = 0, epoch = -1, margin = 0, spread = 0, path_timeout = -1;
    robot_safety_mode safety = ROBOT_SAFETY_MODE_DEFAULT;
    int safety_off = 0, straight = 0, free_run = 0, i, rc = 1, r;
    long seed = 1;
    const char *o, *v;
    gadpp_cli cli;
    char err[512];
    gadpp_scenario scn;
    gadpp_simclock clk;
    robot_sim_options opt;
    lcm_subscription_t *sub;
    int64_t mono0;
    long state_every, truth_every;
    double dt, sense;
    FILE *f;

    gadpp_cli_begin(&cli, "gadpp-robot", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &v)) > 0) {
        if (!strcmp(o, "--safety-off")) {
            safety_off = 1;
        } else if (!strcmp(o, "--quiet")) {
            a.quiet = 1;
        } else if (!strcmp(o, "--straight")) {
            straight = 1;
        } else if (!strcmp(o, "--free-run")) {
            free_run = 1;
        } else if (!strcmp(o, "--insecure")) {
            insecure = 1;
        } else if (!strcmp(o, "--safety")) {
            if (robot_safety_mode_parse(v, &safety) < 0 || safety == ROBOT_SAFETY_MODE_DEFAULT) {
                fprintf(stderr, "gadpp-robot: --safety %s: expected off, oracle, net, scan or "
                        "both\n", v);
                return 2;
            }
        } else if (!strcmp(o, "--scenario")) {
            scn_path = v;
        } else if (!strcmp(o, "--lcm-url")) {
            url = v;
        } else if (!strcmp(o, "--summary")) {
            summary = v;
        } else if (!strcmp(o, "--key")) {
            key_path = v;
        } else if (!strcmp(o, "--speedup")) {
            if (gadpp_cli_number("gadpp-robot", o, v, 1e-3, 1e4, &speedup))
                return 2;
        } else if (!strcmp(o, "--safety-margin")) {
            if (gadpp_cli_number("gadpp-robot", o, v, 1e-6, 100, &margin))
                return 2;
        } else if (!strcmp(o, "--safety-spread")) {
            if (gadpp_cli_number("gadpp-robot", o, v, 0, 100, &spread))
                return 2;
            if (spread == 0)
                spread = -1; /* the world's "none" */
        } else if (!strcmp(o, "--path-timeout")) {
            if (gadpp_cli_number("gadpp-robot", o, v, 0, 1e6, &path_timeout))
                return 2;
        } else if (!strcmp(o, "--seed")) {
            if (gadpp_cli_long("gadpp-robot", o, v, 0, 4294967295L, &seed))
                return 2;
        } else if (!strcmp(o, "--epoch-us")) {
            if (gadpp_cli_number("gadpp-robot", o, v, 0, 9e18, &epoch))
                return 2;
        }
    }
    if (r < 0)
        return cli.status;
    if (!scn_path)
        return gadpp_cli_usage(&cli, "--scenario FILE is required");
    if (key_path && insecure)
        return gadpp_cli_usage(&cli, "--key and --insecure exclude each other");
    key_path = insecure ? NULL : gadpp_keyfile_path(key_path, GADPP_KEY_NAME_ROBOT, key_buf,
                                                    sizeof key_buf);
    if (gadpp_keyfile_require("gadpp-robot", key_path, insecure) != 0)
        return 2;
    if (gadpp_simclock_from_env(&clk, err, (int)sizeof err) < 0) {
        fprintf(stderr, "gadpp-robot: %s\n", err);
        return 2;
    }
    if (speedup > 0)
        clk.speedup = speedup;
    if (epoch >= 0)
        clk.epoch_us = (int64_t)epoch;
    if (gadpp_scenario_load(scn_path, &scn, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-robot: %s\n", err);
        return 2;
    }

    memset(&opt, 0, sizeof opt);
    if (key_path) {
        if (gadpp_keyring_load(&keys, key_path, err, sizeof err) < 0) {
            fprintf(stderr, "gadpp-robot: %s\n", err);
            gadpp_scenario_free(&scn);
            return 2;
        }
        if (!robot_role(&keys)) {
            fprintf(stderr, "gadpp-robot: %s: not the robot's key file (gadpp-keygen --master M "
                    "--robot OUT): the robot holds the path key, never the master\n", key_path);
            gadpp_keyring_free(&keys);
            gadpp_scenario_free(&scn);
            return 2;
        }
        a.keys = &keys;
        a.n_epochs = keys.n_epochs;
        opt.accept.keys = &keys;
    }
    if (safety_off && safety != ROBOT_SAFETY_MODE_DEFAULT && safety != ROBOT_SAFETY_MODE_OFF)
        return gadpp_cli_usage(&cli, "--safety-off and --safety %s exclude each other",
                               robot_safety_mode_name(safety));
    opt.safety = safety_off ? ROBOT_SAFETY_MODE_OFF : safety;
    opt.world.safety_margin = margin;
    opt.world.safety_spread = spread;
    opt.path_timeout = path_timeout >= 0 ? path_timeout : straight ? 0 : ROBOT_PATH_TIMEOUT_S;
    opt.lidar_seed = (unsigned)seed;
    /* The run starts now on the shared clock (a launcher may have set the
     * epoch a little earlier); scripted obstacles are placed for that time. */
    opt.t0 = fmax(0.0, (double)gadpp_simclock_now_us(&clk) / 1e6);
    if (robot_sim_init(&a.sim, &scn, &opt, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-robot: %s\n", err);
        gadpp_scenario_free(&scn);
        return 2;
    }
    /* On the shared clock only: a free run's world time is its own. */
    if (!free_run)
        robot_sim_set_clock(&a.sim, sim_now_us, &a);
    if (!url && !getenv("LCM_DEFAULT_URL"))
        url = GADPP_LCM_URL_DEFAULT;
    a.lcm = lcm_create(url);
    if (!a.lcm) {
        fprintf(stderr, "gadpp-robot: lcm_create(%s) failed (is there a multicast route?)\n",
                url ? url : getenv("LCM_DEFAULT_URL"));
        goto out;
    }
    /* Raw subscription: the bytes go through the robot's own checks before
     * LCM's decoder sees them (path_accept.h). */
    sub = lcm_subscribe(a.lcm, GADPP_CHAN_PATH, on_path, &a);
    if (!sub) {
        fprintf(stderr, "gadpp-robot: cannot subscribe to %s\n", GADPP_CHAN_PATH);
        goto out;
    }
    /* The network's tracks, raw too (tracks_accept.h). */
    if (!lcm_subscribe(a.lcm, GADPP_CHAN_TRACKS, on_tracks, &a)) {
        fprintf(stderr, "gadpp-robot: cannot subscribe to %s\n", GADPP_CHAN_TRACKS);
        goto out;
    }
    a.boot_id = gadpp_wall_us() ^ ((int64_t)getpid() << 40);

    gadpp_cli_catch_stop(on_signal);
    gadpp_cli_catch_hangup(on_hangup);

    dt = robot_world_dt(a.sim.world);
    sense = scn.sense_period > 0 && scn.sense_period < 0.1 ? scn.sense_period : 0.1;
    state_every = lround(1.0 / (20.0 * dt));
    truth_every = lround(sense / dt);
    if (state_every < 1)
        state_every = 1;
    if (truth_every < 1)
        truth_every = 1;
    if (!a.quiet)
        fprintf(stderr, "gadpp-robot: %s, start (%.2f, %.2f) goal (%.2f, %.2f), %d obstacles, "
                "%d bodies, t0 %.2f s, speed-up %g, safety %s%s\n", scn.name, scn.start.x,
                scn.start.y, scn.goal.x, scn.goal.y, scn.n_obstacles,
                robot_world_body_count(a.sim.world), opt.t0, clk.speedup,
                robot_safety_mode_name(a.sim.safety_mode),
                a.sim.safety_mode == ROBOT_SAFETY_MODE_ORACLE
                    ? " (REFERENCE: the world's true bodies)" : "");
    if (straight && offer_straight(&a, &scn) != ROBOT_PATH_OK) {
        fprintf(stderr, "gadpp-robot: the straight path was refused: %s\n", a.sim.acc.reason);
        goto out;
    }
    mono0 = gadpp_mono_us();
    publish_state(&a);
    publish_truth(&a);

    while (!a.sim.done && !g_stop) {
        double now = free_run ? robot_world_time(a.sim.world) + MAX_CATCHUP * dt
                              : (double)gadpp_simclock_now_us(&clk) / 1e6;
        int n = 0;
        int64_t next_wall, wait;
        int fd;
        fd_set rd;
        struct timeval tv;

        if (a.keys)
            keys_tick(&a, key_path);
        while (!a.sim.done && robot_world_time(a.sim.world) + dt <= now && n < MAX_CATCHUP) {
            int was_stale = a.sim.stale;
            robot_sim_step(&a.sim);
            n++;
            if (!a.quiet && a.sim.stale != was_stale)
                fprintf(stderr, "gadpp-robot: t=%.2f %s\n", robot_world_time(a.sim.world),
                        a.sim.stale ? "no fresh path: holding" : "fresh path: driving on");
            if (a.sim.steps % state_every == 0)
                publish_state(&a);
            if (a.sim.steps % truth_every == 0)
                publish_truth(&a);
            {
                const robot_scan *sc = robot_sim_take_scan(&a.sim);
                if (sc)
                    publish_scan(&a, sc);
            }
        }
        if (a.sim.done)
            break;
        next_wall = clk.epoch_us + gadpp_simclock_wall_for(
                        &clk, (int64_t)llround((robot_world_time(a.sim.world) + dt) * 1e6));
        wait = free_run ? 0 : next_wall - gadpp_wall_us();
        if (wait < 0)
            wait = 0;
        fd = lcm_get_fileno(a.lcm);
        FD_ZERO(&rd);
        FD_SET(fd, &rd);
        tv.tv_sec = (time_t)(wait / 1000000);
        tv.tv_usec = (suseconds_t)(wait % 1000000);
        if (select(fd + 1, &rd, NULL, NULL, &tv) > 0 && FD_ISSET(fd, &rd))
            lcm_handle(a.lcm);
    }
    if (g_stop)
        robot_sim_finish(&a.sim, g_stop == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM");
    /* Last word for the base station: three copies, multicast may drop one. */
    for (i = 0; i < 3; i++)
        publish_state(&a);

    if (summary) {
        f = fopen(summary, "w");
        if (!f) {
            fprintf(stderr, "gadpp-robot: cannot write %s: %s\n", summary, strerror(errno));
        } else {
            robot_sim_write_summary(&a.sim, f, (double)(gadpp_mono_us() - mono0) / 1e6);
            if (fclose(f) != 0)
                fprintf(stderr, "gadpp-robot: writing %s: %s\n", summary, strerror(errno));
        }
    }
    if (robot_sim_success(&a.sim)) {
        rc = 0;
        if (!a.quiet)
            fprintf(stderr, "gadpp-robot: arrived at t=%.2f s, %.2f m driven, no collision\n",
                    a.sim.t_end, robot_world_distance(a.sim.world));
    } else {
        fprintf(stderr, "gadpp-robot: failed: %s; status %s, %d collision(s)\n", a.sim.reason,
                robot_sim_status_name(a.sim.status), robot_world_collisions(a.sim.world));
    }
out:
    if (a.lcm)
        lcm_destroy(a.lcm);
    robot_sim_free(&a.sim);
    gadpp_scenario_free(&scn);
    gadpp_keyring_free(&keys);
    return rc;
}
