/*
 * viewer.c - gadpp-viewer: a run's LCM log replayed as one self-contained
 * HTML page.
 *
 *   gadpp-viewer RUN_DIR [--scenario FILE] [--log FILE] [--out FILE] [--quiet]
 *
 * Reads RUN_DIR/run.lcmlog (--log), RUN_DIR/summary.json when it is there,
 * and the scenario named in it (--scenario overrides; without either the
 * page has no map); writes RUN_DIR/run.html (--out). The work is in
 * viewlog.c and viewpage.c.
 *
 * Exit status: 0 the page was written from a whole, clean log; 1 it was
 * written, but the log was damaged or held messages that failed the wire
 * check (the page and stderr say what); 2 no page (bad arguments, a log
 * that cannot be read, a scenario that does not load, a write error).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gadpp_host/cli.h>
#include <gadpp_host/json.h>
#include <gadpp_host/scenario.h>

#include "viewlog.h"
#include "viewpage.h"

static const char help[] =
    "gadpp-viewer - one self-contained HTML page that replays a run from its LCM log\n"
    "usage: gadpp-viewer RUN_DIR [--scenario FILE] [--log FILE] [--out FILE] [--quiet]\n"
    "  RUN_DIR           the run's folder (gadpp-sim --out): run.lcmlog, summary.json\n"
    "  --scenario FILE   the scenario [the summary's scenario_file]\n"
    "  --log FILE        the log [RUN_DIR/run.lcmlog]\n"
    "  --out FILE        the page [RUN_DIR/run.html]\n"
    "  --quiet           no report on stdout\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--scenario", 1}, {"--log", 1}, {"--out", 1},
                                     {"--quiet", 0},    {NULL, 0}};

/* RUN_DIR/name into buf; 0, or -1 when it does not fit. */
static int join(char *buf, size_t cap, const char *dir, const char *name)
{
    int n = snprintf(buf, cap, "%s/%s", dir, name);
    return n < 0 || (size_t)n >= cap ? -1 : 0;
}

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (buf = malloc((size_t)n + 1)) != NULL) {
        *len = fread(buf, 1, (size_t)n, f);
        buf[*len] = 0;
    }
    fclose(f);
    return buf;
}

int main(int argc, char **argv)
{
    const char *dir = NULL, *scn_path = NULL, *log_arg = NULL, *out_arg = NULL;
    char log_path[4096], out_path[4096], sum_path[4096], scn_buf[4096], title[160];
    char err[512], problem[4200] = "";
    char *sum_text = NULL;
    size_t sum_len = 0;
    int quiet = 0, rc = 2, have_scn = 0, r;
    const char *o, *v;
    gadpp_cli cli;
    gadpp_scenario scn;
    gadpp_json *sum = NULL;
    vw_run run;
    vw_page_input in;
    struct stat st;
    FILE *f;

    vw_run_init(&run);
    gadpp_cli_begin(&cli, "gadpp-viewer", help, opts, 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &o, &v)) > 0) {
        if (!strcmp(o, "--quiet"))
            quiet = 1;
        else if (!strcmp(o, "--scenario"))
            scn_path = v;
        else if (!strcmp(o, "--log"))
            log_arg = v;
        else if (!strcmp(o, "--out"))
            out_arg = v;
    }
    if (r < 0)
        return cli.status;
    if (cli.operand >= argc)
        return gadpp_cli_usage(&cli, "RUN_DIR is required");
    dir = argv[cli.operand];
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "gadpp-viewer: %s: not a directory\n", dir);
        return 2;
    }
    if ((log_arg ? snprintf(log_path, sizeof log_path, "%s", log_arg) < 0
                 : join(log_path, sizeof log_path, dir, "run.lcmlog") < 0) ||
        (out_arg ? snprintf(out_path, sizeof out_path, "%s", out_arg) < 0
                 : join(out_path, sizeof out_path, dir, "run.html") < 0) ||
        join(sum_path, sizeof sum_path, dir, "summary.json") < 0) {
        fprintf(stderr, "gadpp-viewer: %s: path too long\n", dir);
        return 2;
    }

    /* The summary is optional (a run that died has none); a bad one is
     * reported on the page, not fatal. */
    if (stat(sum_path, &st) == 0) {
        if (gadpp_json_load(sum_path, &sum, err, sizeof err) != 0) {
            snprintf(problem, sizeof problem, "%s", err);
        } else {
            sum_text = read_all(sum_path, &sum_len);
            if (!scn_path) {
                const gadpp_json *s = gadpp_json_get(sum, "scenario_file");
                if (s && s->type == GADPP_JSON_STRING && s->string[0]) {
                    snprintf(scn_buf, sizeof scn_buf, "%s", s->string);
                    scn_path = scn_buf;
                }
            }
        }
    } else {
        snprintf(problem, sizeof problem, "%s is not there (the run did not finish?)", sum_path);
    }
    if (scn_path) {
        if (gadpp_scenario_load(scn_path, &scn, err, sizeof err) != 0) {
            fprintf(stderr, "gadpp-viewer: scenario: %s\n", err);
            goto done;
        }
        have_scn = 1;
    } else if (!quiet) {
        fprintf(stderr, "gadpp-viewer: no scenario (none in summary.json; --scenario FILE): "
                        "the page has no map\n");
    }
    if (vw_run_load(&run, log_path, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-viewer: %s\n", err);
        goto done;
    }
    {
        const gadpp_json *seed = sum ? gadpp_json_get(sum, "seed") : NULL;
        const char *name = have_scn ? scn.name : "run";
        if (seed && seed->type == GADPP_JSON_NUMBER)
            snprintf(title, sizeof title, "%s, seed %.0f", name, seed->number);
        else
            snprintf(title, sizeof title, "%s", name);
    }
    memset(&in, 0, sizeof in);
    in.run = &run;
    in.scn = have_scn ? &scn : NULL;
    in.title = title;
    in.log_path = log_path;
    in.summary_json = sum_text;
    in.summary_problem = problem;
    f = fopen(out_path, "w");
    if (!f) {
        fprintf(stderr, "gadpp-viewer: cannot write %s: %s\n", out_path, strerror(errno));
        goto done;
    }
    if (vw_page_write(f, &in, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-viewer: %s: %s\n", out_path, err);
        fclose(f);
        goto done;
    }
    if (fclose(f) != 0) {
        fprintf(stderr, "gadpp-viewer: cannot write %s: %s\n", out_path, strerror(errno));
        goto done;
    }
    rc = 0;
    if (run.log_damaged) {
        fprintf(stderr, "gadpp-viewer: %s is damaged: %s; the page shows what could be read\n",
                log_path, run.log_problem);
        rc = 1;
    }
    if (run.n_bad > 0) {
        fprintf(stderr, "gadpp-viewer: %ld message(s) failed the wire check and were left out; "
                        "first: %s\n", run.n_bad, run.first_bad);
        rc = 1;
    }
    if (!quiet && stat(out_path, &st) == 0)
        printf("gadpp-viewer: wrote %s (%lld bytes; %ld events, %d robot states, %d plans)\n",
               out_path, (long long)st.st_size, run.n_events, run.n_poses, run.n_plans);
done:
    vw_run_free(&run);
    gadpp_json_free(sum);
    free(sum_text);
    if (have_scn)
        gadpp_scenario_free(&scn);
    return rc;
}
