/*
 * cli.c - shared command-line helpers (see gadpp_host/cli.h).
 */
#include <gadpp_host/cli.h>

#include <errno.h>
#include <math.h>
#include <signal.h>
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
