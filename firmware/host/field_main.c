/*
 * field_main.c - gadpp-field: starts one gadpp-node per node line of a
 * scenario (the field description, maps/FORMAT.md), all on one simulation
 * clock, and stops every one of them when it is told to stop.
 *
 *   gadpp-field --scenario FILE [--lcm-url URL] [--speedup K] [--epoch-us US]
 *               [--duration S] [--pidfile FILE] [--stats-dir DIR] [--state-dir DIR]
 *               [--node PATH] [--seed S] [--insecure]
 *
 * Keys: each node finds its own key file in $GADPP_KEY_DIR (node-ID.key,
 * gadpp-keygen --deploy), which it inherits; without that folder the field
 * refuses to start unless told --insecure, which it passes to every node.
 * The nodes inherit GADPP_EPOCH_US / GADPP_SPEEDUP from it (one epoch for
 * the whole field). --pidfile gets one "id pid cluster" line per node, so a
 * test can kill a chosen one. A node that dies is reported and not
 * restarted. --state-dir gives each node a persistent config file
 * (node-ID.cfg: its "flash", so boot_count survives restarts). On Linux a
 * node also gets SIGTERM if the launcher itself dies. On SIGINT/SIGTERM, or after --duration, every node gets
 * SIGTERM, then SIGKILL after 2 s if it has not gone.
 */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/types.h>
#include <sys/wait.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <gadpp_host/cli.h>
#include <gadpp_host/scenario.h>
#include <gadpp_host/simclock.h>

#define FIELD_MAX 999

static volatile sig_atomic_t stop_flag;
static void on_signal(int sig) { (void)sig; stop_flag = 1; }

typedef struct child {
    int id, cluster;
    pid_t pid;      /* 0 once reaped */
} child;

static void sleep_ms(long ms)
{
    struct timespec ts;
    ts.tv_sec = ms / 1000;
    ts.tv_nsec = (ms % 1000) * 1000000L;
    nanosleep(&ts, NULL);
}

static int reap(child *c, int n, int verbose)
{
    int status, i, alive = 0;
    pid_t p;
    while ((p = waitpid(-1, &status, WNOHANG)) > 0)
        for (i = 0; i < n; i++)
            if (c[i].pid == p) {
                if (verbose) {
                    if (WIFSIGNALED(status))
                        fprintf(stderr, "gadpp-field: node %d (pid %ld) killed by signal %d\n",
                                c[i].id, (long)p, WTERMSIG(status));
                    else
                        fprintf(stderr, "gadpp-field: node %d (pid %ld) exited with %d\n",
                                c[i].id, (long)p, WEXITSTATUS(status));
                }
                c[i].pid = 0;
            }
    for (i = 0; i < n; i++)
        alive += c[i].pid != 0;
    return alive;
}

static void stop_all(child *c, int n)
{
    int i, waited;
    for (i = 0; i < n; i++)
        if (c[i].pid)
            kill(c[i].pid, SIGTERM);
    for (waited = 0; waited < 2000 && reap(c, n, 0); waited += 20)
        sleep_ms(20);
    for (i = 0; i < n; i++)
        if (c[i].pid) {
            fprintf(stderr, "gadpp-field: node %d ignored SIGTERM, killing\n", c[i].id);
            kill(c[i].pid, SIGKILL);
        }
    while (reap(c, n, 0))
        sleep_ms(10);
}

static const char help[] =
    "gadpp-field - starts one gadpp-node per node line of a scenario, on one clock\n"
    "usage: gadpp-field --scenario FILE [--lcm-url URL] [--speedup K] [--epoch-us US]\n"
    "                   [--duration S] [--pidfile FILE] [--stats-dir DIR] [--state-dir DIR]\n"
    "                   [--node PATH] [--seed S] [--insecure]\n"
    "  --scenario FILE   the field (node lines or a sensors grid)\n"
    "  --speedup K, --epoch-us US   the shared simulation clock\n"
    "  --duration S      stop every node after S seconds [run until SIGINT/SIGTERM]\n"
    "  --pidfile FILE    one \"id pid cluster\" line per node\n"
    "  --stats-dir DIR, --state-dir DIR   per-node counters and persistent config\n"
    "  --node PATH       the gadpp-node binary [the one beside this one]\n"
    "  --seed S          passed to every node\n"
    "  --insecure        nodes run without keys (else each takes $GADPP_KEY_DIR/node-ID.key)\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--scenario", 1}, {"--lcm-url", 1}, {"--pidfile", 1}, {"--stats-dir", 1}, {"--node", 1}, {"--state-dir", 1}, {"--seed", 1}, {"--speedup", 1}, {"--duration", 1}, {"--epoch-us", 1}, {"--insecure", 0}, {NULL, 0}};

int main(int argc, char **argv)
{
    const char *scn = NULL, *url = NULL, *pidfile = NULL, *statsdir = NULL, *node = NULL;
    const char *seed = NULL, *statedir = NULL;
    double speedup = 0, duration = 0;
    long long epoch = -1;
    char err[512], nodebuf[PATH_MAX], buf[64];
    gadpp_scenario s;
    struct sigaction sa;
    child *kids;
    int i, n, r, insecure = 0;
    const char *a, *v, *keydir;
    gadpp_cli cli;
    int64_t t_end = 0;

    gadpp_cli_begin(&cli, "gadpp-field", help, opts, 0, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        char *end = NULL;
        if (!strcmp(a, "--scenario")) scn = v;
        else if (!strcmp(a, "--lcm-url")) url = v;
        else if (!strcmp(a, "--pidfile")) pidfile = v;
        else if (!strcmp(a, "--stats-dir")) statsdir = v;
        else if (!strcmp(a, "--node")) node = v;
        else if (!strcmp(a, "--state-dir")) statedir = v;
        else if (!strcmp(a, "--seed")) seed = v;
        else if (!strcmp(a, "--insecure")) insecure = 1;
        else if (!strcmp(a, "--speedup")) {
            speedup = strtod(v, &end);
            if (end == v || *end || !(speedup >= 1e-3 && speedup <= 1e4)) {
                fprintf(stderr, "gadpp-field: --speedup \"%s\": expected a number in [0.001, 10000]\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--duration")) {
            duration = strtod(v, &end);
            if (end == v || *end || !(duration > 0 && duration < 1e6)) {
                fprintf(stderr, "gadpp-field: --duration \"%s\": expected seconds > 0\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--epoch-us")) {
            epoch = strtoll(v, &end, 10);
            if (end == v || *end || epoch < 0) {
                fprintf(stderr, "gadpp-field: --epoch-us \"%s\": expected a non-negative integer\n", v);
                return 2;
            }
        }
    }
    if (r < 0)
        return cli.status;
    if (!scn) {
        fprintf(stderr, "gadpp-field: --scenario FILE is required\n");
        return 2;
    }
    keydir = getenv("GADPP_KEY_DIR");
    if (!insecure && (!keydir || !keydir[0])) {
        fprintf(stderr, "gadpp-field: no keys: set GADPP_KEY_DIR to the folder of gadpp-keygen "
                "--deploy, or run with --insecure\n");
        return 2;
    }
    if (gadpp_scenario_load(scn, &s, err, sizeof err) < 0) {
        fprintf(stderr, "gadpp-field: %s\n", err);
        return 2;
    }
    if (s.n_nodes < 1 || s.n_nodes > FIELD_MAX) {
        fprintf(stderr, "gadpp-field: %s: no node lines (or a sensors grid) to start\n", scn);
        gadpp_scenario_free(&s);
        return 2;
    }
    if (!node) {
        /* the node binary beside this one */
        const char *slash = strrchr(argv[0], '/');
        if (slash)
            snprintf(nodebuf, sizeof nodebuf, "%.*s/gadpp-node", (int)(slash - argv[0]), argv[0]);
        else
            snprintf(nodebuf, sizeof nodebuf, "gadpp-node");
        node = nodebuf;
    }
    if (epoch < 0) {
        const char *e = getenv("GADPP_EPOCH_US");
        epoch = e && *e ? strtoll(e, NULL, 10) : (long long)gadpp_wall_us();
    }
    snprintf(buf, sizeof buf, "%lld", epoch);
    setenv("GADPP_EPOCH_US", buf, 1);
    if (speedup > 0) {
        snprintf(buf, sizeof buf, "%.17g", speedup);
        setenv("GADPP_SPEEDUP", buf, 1);
    }

    gadpp_cli_catch_stop(on_signal);
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGHUP, &sa, NULL);

    n = s.n_nodes;
    kids = calloc((size_t)n, sizeof *kids);
    if (!kids) {
        fprintf(stderr, "gadpp-field: out of memory\n");
        gadpp_scenario_free(&s);
        return 1;
    }
    for (i = 0; i < n && !stop_flag; i++) {
        const gadpp_scn_node *nd = &s.nodes[i];
        char sid[16], sx[32], sy[32], sc[16], stats[PATH_MAX], state[PATH_MAX];
        const char *av[24];
        int k = 0;
        pid_t p;
        snprintf(sid, sizeof sid, "%d", nd->id);
        snprintf(sx, sizeof sx, "%.9g", nd->x);
        snprintf(sy, sizeof sy, "%.9g", nd->y);
        snprintf(sc, sizeof sc, "%d", nd->cluster);
        av[k++] = node;
        av[k++] = "--id"; av[k++] = sid;
        av[k++] = "--x"; av[k++] = sx;
        av[k++] = "--y"; av[k++] = sy;
        av[k++] = "--cluster"; av[k++] = sc;
        av[k++] = "--scenario"; av[k++] = scn;
        if (url) { av[k++] = "--lcm-url"; av[k++] = url; }
        if (seed) { av[k++] = "--seed"; av[k++] = seed; }
        if (statsdir) {
            snprintf(stats, sizeof stats, "%s/node-%d.stats", statsdir, nd->id);
            av[k++] = "--stats"; av[k++] = stats;
        }
        if (statedir) {
            snprintf(state, sizeof state, "%s/node-%d.cfg", statedir, nd->id);
            av[k++] = "--state"; av[k++] = state;
        }
        if (insecure) av[k++] = "--insecure";
        av[k] = NULL;
        kids[i].id = nd->id;
        kids[i].cluster = nd->cluster;
        p = fork();
        if (p < 0) {
            fprintf(stderr, "gadpp-field: fork: %s\n", strerror(errno));
            stop_flag = 1;
            break;
        }
        if (p == 0) {
#ifdef __linux__
            /* even a SIGKILLed launcher takes its nodes with it */
            prctl(PR_SET_PDEATHSIG, SIGTERM);
            if (getppid() == 1)
                _exit(1);
#endif
            execv(node, (char *const *)av);
            fprintf(stderr, "gadpp-field: cannot run %s: %s\n", node, strerror(errno));
            _exit(127);
        }
        kids[i].pid = p;
    }
    if (pidfile && !stop_flag) {
        char tmp[PATH_MAX];
        FILE *f;
        snprintf(tmp, sizeof tmp, "%s.tmp", pidfile);
        if ((f = fopen(tmp, "w"))) {
            for (i = 0; i < n; i++)
                fprintf(f, "%d %ld %d\n", kids[i].id, (long)kids[i].pid, kids[i].cluster);
            fclose(f);
            rename(tmp, pidfile); /* readers never see half a file */
        } else {
            fprintf(stderr, "gadpp-field: cannot write %s: %s\n", pidfile, strerror(errno));
        }
    }
    fprintf(stderr, "gadpp-field: %d nodes of %s started\n", n, s.name);
    if (duration > 0)
        t_end = gadpp_wall_us() + (int64_t)(duration * 1e6);
    while (!stop_flag) {
        if (!reap(kids, n, 1)) {
            fprintf(stderr, "gadpp-field: every node has gone\n");
            break;
        }
        if (t_end && gadpp_wall_us() >= t_end)
            break;
        sleep_ms(20);
    }
    stop_all(kids, n);
    fprintf(stderr, "gadpp-field: stopped\n");
    free(kids);
    gadpp_scenario_free(&s);
    return 0;
}
