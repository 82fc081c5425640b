/*
 * cli.c - shared command-line helpers (see gadpp_host/cli.h).
 */
#include <gadpp_host/cli.h>

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int gadpp_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi,
                     double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(*out) || *out < lo || *out > hi) {
        fprintf(stderr, "%s: %s \"%s\": expected a number in [%g, %g]\n", prog, opt, s, lo, hi);
        return -1;
    }
    return 0;
}

int gadpp_cli_long(const char *prog, const char *opt, const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    *out = strtol(s, &end, 10);
    if (end == s || *end || errno || *out < lo || *out > hi) {
        fprintf(stderr, "%s: %s \"%s\": expected a whole number in [%ld, %ld]\n", prog, opt, s, lo,
                hi);
        return -1;
    }
    return 0;
}

/* The version printed by --version: passed by host/host.mk from lib/lib.mk
 * (GADPP_VERSION), so that this file needs no core header and programs
 * that do not link the core can still use it. */
#ifndef GADPP_HOST_VERSION
#error "GADPP_HOST_VERSION must be defined (host/host.mk passes it)"
#endif

enum { KEY_HELP = 'h', KEY_VERSION = 256, KEY_OPT0 = 257 };

void gadpp_cli_begin(gadpp_cli *c, const char *prog, const char *help,
                     const gadpp_cli_opt *opts, int max_operands, int argc, char **argv)
{
    int n = 0;
    memset(c, 0, sizeof *c);
    c->prog = prog;
    c->help = help;
    c->opts = opts;
    c->max_operands = max_operands;
    c->argc = argc;
    c->argv = argv;
    int nl = 0, ns = 0;
    c->shortopts[ns++] = ':';   /* ':' for a missing value, '?' for the rest */
    c->shortopts[ns++] = 'h';
    for (n = 0; opts && opts[n].name; n++) {
        /* A table longer than the room is the program's bug, found by the
         * --help test of every binary: the options past it are unknown. */
        if (n >= GADPP_CLI_MAX_OPTS)
            break;
        if (opts[n].name[1] != '-') {
            c->shortopts[ns++] = opts[n].name[1];
            if (opts[n].has_value)
                c->shortopts[ns++] = ':';
            continue;
        }
        c->lo[nl].name = opts[n].name + 2;
        c->lo[nl].has_arg = opts[n].has_value ? required_argument : no_argument;
        c->lo[nl].val = KEY_OPT0 + n;
        nl++;
    }
    c->shortopts[ns] = 0;
    n = nl;
    c->lo[n].name = "help";
    c->lo[n].val = KEY_HELP;
    n++;
    c->lo[n].name = "version";
    c->lo[n].val = KEY_VERSION;
    optind = 0;   /* glibc: a full restart of getopt's scan */
    opterr = 0;   /* every message is ours, in one form */
}

int gadpp_cli_usage(const gadpp_cli *c, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", c->prog);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, " (see %s --help)\n", c->prog);
    return 2;
}

/* The name of the option argv[optind-1] spelled, up to any '=' ("--name"). */
static void spelled(const gadpp_cli *c, char *buf, size_t len)
{
    const char *a = optind >= 1 && optind - 1 < c->argc ? c->argv[optind - 1] : "?";
    size_t n = strcspn(a, "=");
    if (n >= len)
        n = len - 1;
    memcpy(buf, a, n);
    buf[n] = 0;
}

static int stop(gadpp_cli *c, int status)
{
    c->status = status;
    return -1;
}

int gadpp_cli_next(gadpp_cli *c, const char **name, const char **value)
{
    char opt[64];
    int k = getopt_long(c->argc, c->argv, c->shortopts, c->lo, NULL);
    *name = *value = NULL;
    if (k == -1) {
        c->operand = optind;
        if (c->argc - optind > c->max_operands) {
            const char *extra = c->argv[optind + c->max_operands];
            if (c->max_operands == 0)
                return stop(c, gadpp_cli_usage(c, "unexpected argument \"%s\"", extra));
            return stop(c, gadpp_cli_usage(c, "unexpected argument \"%s\" (at most %d operands)",
                                           extra, c->max_operands));
        }
        return 0;
    }
    if (k == KEY_HELP) {
        fputs(c->help, stdout);
        return stop(c, 0);
    }
    if (k == KEY_VERSION) {
        printf("%s (GADPP) %s\n", c->prog, GADPP_HOST_VERSION);
        return stop(c, 0);
    }
    if (k == ':') {
        spelled(c, opt, sizeof opt);
        return stop(c, gadpp_cli_usage(c, "%s needs a value", opt));
    }
    if (k == '?') {
        /* getopt_long says only "not an option"; tell the two cases apart. */
        const gadpp_cli_opt *o;
        spelled(c, opt, sizeof opt);
        if (strncmp(opt, "--", 2) != 0)
            return stop(c, gadpp_cli_usage(c, "unknown option \"-%c\"", optopt ? optopt : '?'));
        for (o = c->opts; o && o->name; o++)
            if (!strcmp(o->name, opt) && !o->has_value)
                return stop(c, gadpp_cli_usage(c, "%s takes no value", opt));
        if (!strcmp(opt, "--help") || !strcmp(opt, "--version"))
            return stop(c, gadpp_cli_usage(c, "%s takes no value", opt));
        return stop(c, gadpp_cli_usage(c, "unknown option \"%s\"", opt));
    }
    if (k < KEY_OPT0) {   /* a one-letter option of the table */
        const gadpp_cli_opt *o;
        for (o = c->opts; o->name; o++)
            if (o->name[1] == k && !o->name[2])
                break;
        *name = o->name;
    } else {
        *name = c->opts[k - KEY_OPT0].name;
    }
    *value = optarg;
    return 1;
}

int gadpp_cli_catch_stop(void (*handler)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0)
        return -1;
    return 0;
}

int gadpp_cli_catch_hangup(void (*handler)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    return sigaction(SIGHUP, &sa, NULL) != 0 ? -1 : 0;
}
