/*
 * main.c - gadpp-basestation: parse the command line, load the scenario or
 * map, run the base station (bs_node.c), write the summary.
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/keyring.h>
#include <gadpp_host/scenario.h>
#include <gadpp_host/simclock.h>

#include "bs_lcm.h"

static volatile int g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static volatile sig_atomic_t g_reload;

static void on_hangup(int sig)
{
    (void)sig;
    g_reload = 1;
}

/* The base station's file: the master of every epoch it holds. */
static int master_role(const gadpp_keyring *kr)
{
    return kr->has_master;
}

/* bs_lcm_run's tick: on SIGHUP the key file again (a key rotation,
 * gadpp/keysched.h; a file that cannot be used leaves the keys as they
 * are), and a line when a rotation's overlap ends, with what was refused
 * as auth until then. */
typedef struct keys_ctx {
    bs_node *node;
    const char *path;
    int n_epochs;
} keys_ctx;

static void keys_tick(void *ctx)
{
    keys_ctx *k = ctx;
    gadpp_keyring *kr = k->node->cfg.keys;
    double t = (double)gadpp_simclock_now_us(k->node->clock) / 1e6;
    char err[600], what[160];
    if (!kr)
        return;
    gadpp_keyring_set_time(kr, gadpp_simclock_now_us(k->node->clock));
    if (g_reload) {
        g_reload = 0;
        if (gadpp_keyring_reload(kr, k->path, master_role, err, sizeof err) != 0)
            fprintf(stderr, "gadpp-basestation: keys: reload refused, keeping %s: %s\n",
                    gadpp_keyring_describe(kr, what, sizeof what), err);
        else
            fprintf(stderr, "gadpp-basestation: keys: t=%.2f reloaded %s: %s\n", t, k->path,
                    gadpp_keyring_describe(kr, what, sizeof what));
    } else if (k->n_epochs == 2 && kr->n_epochs == 1) {
        fprintf(stderr, "gadpp-basestation: keys: t=%.2f the old epoch is no longer accepted, "
                "epoch %u alone; refused as auth so far: %ld\n", t, kr->ep[0].epoch,
                k->node->msgs.dropped[BS_DROP_AUTH]);
    }
    k->n_epochs = kr->n_epochs;
}

static const char help[] =
    "gadpp-basestation - the base station: alerts -> world model -> replanning -> paths\n"
    "usage: gadpp-basestation (--scenario FILE | --map FILE --goal X,Y --radius R)\n"
    "         [--speed V] [--lcm-url URL] [--summary OUT.json] [--duration S]\n"
    "         [--seed N] [--evals N] [--resolution M] [--horizon S] [--max-motion M]\n"
    "         [--patrol-window S] [--quiet] [--key FILE | --insecure] [--refresh S]\n"
    "         [--m4-planner SOCKET [--m4-timeout S]]\n"
    "Subscribes to GADPP_ALERT, GADPP_HEARTBEAT and GADPP_ROBOT_STATE, replans with\n"
    "GADPP and publishes GADPP_PATH. Stops on SIGINT/SIGTERM or after --duration\n"
    "seconds and writes the JSON summary. Time comes from GADPP_EPOCH_US/GADPP_SPEEDUP.\n"
    "Keys: the deployment's master key (--key FILE, else $GADPP_KEY_DIR/master.key;\n"
    "gadpp-keygen): every received message must carry a valid MAC under its sender's\n"
    "key, alerts and heartbeats only for the node's own cluster, and paths are signed.\n"
    "Without a key the base station refuses to run unless given --insecure. On SIGHUP it\n"
    "reads the key file again (a key rotation: SECURITY.md).\n"
    "The plan in use is re-sent every\n"
    "--refresh simulation seconds (0.5; 0 turns it off) while the robot is heard.\n"
    "  --scenario FILE   the scenario (map, goal, robot, sensor nodes)\n"
    "  --map FILE        a map instead (native, MovingAI, .tri or ROS .yaml), with --goal and --radius\n"
    "  --patrol-window S a mover seen turning back within S s is planned round with the\n"
    "                    region it patrols [off]\n"
    "  --m4-planner SOCKET plan on the emulated Cortex-M4F: QEMU's serial socket of\n"
    "                    build/cortex-m4/gadpp-bs-m4.elf (make sim BS=m4); a failed request\n"
    "                    is planned on the host instead and counted (summary \"m4\")\n"
    "  --m4-timeout S    wall seconds the board may take per plan [10]\n"
    "  --help, --version\n"
    "exit status: 0 ran, 1 failed, 2 bad arguments\n";

static const gadpp_cli_opt opts[] = {{"--scenario", 1}, {"--map", 1}, {"--lcm-url", 1}, {"--summary", 1}, {"--key", 1}, {"--goal", 1}, {"--radius", 1}, {"--speed", 1}, {"--duration", 1}, {"--resolution", 1}, {"--horizon", 1}, {"--seed", 1}, {"--max-motion", 1}, {"--patrol-window", 1}, {"--evals", 1}, {"--refresh", 1}, {"--quiet", 0}, {"--insecure", 0}, {"--m4-planner", 1}, {"--m4-timeout", 1}, {NULL, 0}};

static int parse_double(const char *opt, const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(*out)) {
        fprintf(stderr, "gadpp-basestation: %s \"%s\": expected a number\n", opt, s);
        return -1;
    }
    return 0;
}

static int parse_pair(const char *opt, const char *s, double *x, double *y)
{
    char *end;
    errno = 0;
    *x = strtod(s, &end);
    if (end == s || *end != ',' || errno || !isfinite(*x))
        goto bad;
    s = end + 1;
    *y = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(*y))
        goto bad;
    return 0;
bad:
    fprintf(stderr, "gadpp-basestation: %s: expected X,Y\n", opt);
    return -1;
}

int main(int argc, char **argv)
{
    const char *scn_path = NULL, *map_path = NULL, *url = NULL, *summary = NULL, *key_path = NULL;
    static gadpp_keyring keys;
    keys_ctx kctx;
    static int clusters[1000];
    char key_buf[4200];
    int insecure = 0;
    double goal_x = NAN, goal_y = NAN, radius = 0, speed = 0, duration = 0, resolution = 0,
           horizon = 0, max_motion = 0, patrol = 0, refresh = 0, num;
    long evals = 0;
    unsigned long seed = 1;
    const char *m4_path = NULL;
    double m4_timeout = 0;
    static bs_m4link m4;
    int quiet = 0, rc = 1, have_scn = 0, r;
    const char *a, *v;
    gadpp_cli cli;
    static gadpp_scenario scn;
    static gadpp_map map;
    static bs_node node;
    static int ids[1000];
    bs_node_config cfg;
    gadpp_simclock clock;
    char err[512];

    gadpp_cli_begin(&cli, "gadpp-basestation", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--quiet")) {
            quiet = 1;
            continue;
        }
        if (!strcmp(a, "--insecure")) {
            insecure = 1;
            continue;
        }
        if (!strcmp(a, "--scenario"))
            scn_path = v;
        else if (!strcmp(a, "--map"))
            map_path = v;
        else if (!strcmp(a, "--lcm-url"))
            url = v;
        else if (!strcmp(a, "--summary"))
            summary = v;
        else if (!strcmp(a, "--key"))
            key_path = v;
        else if (!strcmp(a, "--m4-planner"))
            m4_path = v;
        else if (!strcmp(a, "--goal")) {
            if (parse_pair(a, v, &goal_x, &goal_y))
                return 2;
        } else if (!strcmp(a, "--radius") || !strcmp(a, "--speed") || !strcmp(a, "--duration") ||
                   !strcmp(a, "--resolution") || !strcmp(a, "--horizon") || !strcmp(a, "--seed") ||
                   !strcmp(a, "--max-motion") || !strcmp(a, "--patrol-window") ||
                   !strcmp(a, "--evals") || !strcmp(a, "--refresh") || !strcmp(a, "--m4-timeout")) {
            if (parse_double(a, v, &num))
                return 2;
            if (num < 0) {
                fprintf(stderr, "gadpp-basestation: %s must not be negative\n", a);
                return 2;
            }
            if (!strcmp(a, "--radius"))
                radius = num;
            else if (!strcmp(a, "--speed"))
                speed = num;
            else if (!strcmp(a, "--duration"))
                duration = num;
            else if (!strcmp(a, "--resolution"))
                resolution = num;
            else if (!strcmp(a, "--m4-timeout"))
                m4_timeout = num;
            else if (!strcmp(a, "--horizon"))
                horizon = num;
            else if (!strcmp(a, "--max-motion"))
                max_motion = num;
            else if (!strcmp(a, "--patrol-window"))
                patrol = num;
            else if (!strcmp(a, "--seed"))
                seed = (unsigned long)num;
            else if (!strcmp(a, "--refresh")) {
                if (num > 3600) {
                    fprintf(stderr, "gadpp-basestation: --refresh must be at most 3600 s\n");
                    return 2;
                }
                refresh = num > 0 ? num : -1; /* 0 on the command line: never */
            }
            else
                evals = (long)num;
        }
    }
    if (r < 0)
        return cli.status;
    if (!!scn_path == !!map_path)
        return gadpp_cli_usage(&cli, "give either --scenario or --map");
    memset(&cfg, 0, sizeof cfg);
    if (scn_path) {
        if (gadpp_scenario_load(scn_path, &scn, err, sizeof err) != 0) {
            fprintf(stderr, "gadpp-basestation: %s\n", err);
            return 1;
        }
        have_scn = 1;
        cfg.map = &scn.map;
        cfg.goal_x = scn.goal.x;
        cfg.goal_y = scn.goal.y;
        cfg.robot_radius = scn.robot_radius;
        cfg.robot_speed = scn.robot_speed;
        for (int i = 0; i < scn.n_nodes && i < 1000; i++) {
            ids[i] = scn.nodes[i].id;
            clusters[i] = scn.nodes[i].cluster;
        }
        cfg.node_ids = ids;
        cfg.node_clusters = clusters;
        cfg.n_nodes = scn.n_nodes;
    } else {
        if (gadpp_map_load(map_path, &map, err, sizeof err) != 0) {
            fprintf(stderr, "gadpp-basestation: %s\n", err);
            return 1;
        }
        cfg.map = &map;
        cfg.goal_x = goal_x;
        cfg.goal_y = goal_y;
        if (isnan(goal_x) && map.has_goal) {
            cfg.goal_x = map.goal.x;
            cfg.goal_y = map.goal.y;
        }
        cfg.robot_radius = radius;
        cfg.robot_speed = 1.0;
    }
    /* Command-line values override the scenario's. */
    if (!isnan(goal_x)) {
        cfg.goal_x = goal_x;
        cfg.goal_y = goal_y;
    }
    if (radius > 0)
        cfg.robot_radius = radius;
    if (speed > 0)
        cfg.robot_speed = speed;
    cfg.seed = (uint32_t)seed;
    cfg.max_evaluations = evals;
    cfg.resolution = resolution;
    cfg.horizon_s = horizon;
    cfg.refresh_s = refresh;
    cfg.fresh_window_s = BS_FRESH_WINDOW_S;
    cfg.max_motion_m = max_motion;
    cfg.patrol_window_s = patrol;
    cfg.log = quiet ? NULL : stderr;
    if (key_path && insecure) {
        rc = gadpp_cli_usage(&cli, "--key and --insecure exclude each other");
        goto out;
    }
    key_path = insecure ? NULL : gadpp_keyfile_path(key_path, GADPP_KEY_NAME_MASTER, key_buf,
                                                    sizeof key_buf);
    if (gadpp_keyfile_require("gadpp-basestation", key_path, insecure) != 0) {
        rc = 2;
        goto out;
    }
    if (key_path) {
        if (gadpp_keyring_load(&keys, key_path, err, sizeof err) != 0) {
            fprintf(stderr, "gadpp-basestation: %s\n", err);
            goto out;
        }
        if (!keys.has_master) {
            fprintf(stderr, "gadpp-basestation: %s: not a master key file (the base station "
                    "derives every link's key from the master: gadpp-keygen OUT)\n", key_path);
            gadpp_keyring_free(&keys);
            goto out;
        }
        cfg.keys = &keys;
    }
    if (isnan(cfg.goal_x) || !(cfg.robot_radius > 0)) {
        fprintf(stderr, "gadpp-basestation: --map needs --goal X,Y (or a map goal) and --radius R\n");
        goto out;
    }
    if (gadpp_simclock_from_env(&clock, err, (int)sizeof err) != 0) {
        fprintf(stderr, "gadpp-basestation: %s\n", err);
        goto out;
    }
    if (bs_node_init(&node, &cfg, NULL, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-basestation: %s\n", err);
        goto out;
    }
    if (m4_path) {
        if (bs_m4link_open(&m4, m4_path, 20.0, m4_timeout, err, sizeof err) != 0) {
            fprintf(stderr, "gadpp-basestation: %s\n", err);
            bs_node_free(&node);
            goto out;
        }
        bs_planner_use_m4(&node.planner, &m4);
        if (!quiet)
            fprintf(stderr, "gadpp-basestation: planning on the emulated Cortex-M4F (%s)\n", m4_path);
    }
    gadpp_cli_catch_stop(on_signal);
    gadpp_cli_catch_hangup(on_hangup);
    kctx.node = &node;
    kctx.path = key_path;
    kctx.n_epochs = keys.n_epochs;

    if (bs_lcm_run(&node, url, &clock, duration, &g_stop, keys_tick, &kctx, err,
                   sizeof err) != 0) {
        fprintf(stderr, "gadpp-basestation: %s\n", err);
    } else {
        rc = 0;
    }
    if (summary) {
        FILE *f = fopen(summary, "w");
        if (!f || bs_node_write_summary(&node, f) != 0) {
            fprintf(stderr, "gadpp-basestation: cannot write %s: %s\n", summary, strerror(errno));
            rc = 1;
        }
        if (f)
            fclose(f);
    }
    bs_node_free(&node);
    if (m4_path)
        bs_m4link_close(&m4);
out:
    gadpp_keyring_free(&keys);
    if (have_scn)
        gadpp_scenario_free(&scn);
    else
        gadpp_map_free(&map);
    return rc;
}
