/*
 * cli.h - what every GADPP command-line process does the same way: read a
 * number argument strictly, and stop cleanly on SIGINT/SIGTERM.
 *
 * Host C + POSIX. Not thread-safe (processes call these from main).
 */
#ifndef GADPP_HOST_CLI_H
#define GADPP_HOST_CLI_H

#ifdef __cplusplus
extern "C" {
#endif

/// Parses `s`, the value of option `opt`, as a finite number in [lo, hi]
/// (the whole string, no trailing text). Returns 0 with *out set, or -1
/// after printing "prog: opt "s": expected a number in [lo, hi]" on stderr.
int gadpp_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi,
                     double *out);

/// Installs `handler` for SIGINT and SIGTERM (sigaction, no SA_RESTART, so
/// a blocking call returns EINTR and the loop sees the flag the handler
/// sets). Returns 0, or -1 when sigaction fails.
int gadpp_cli_catch_stop(void (*handler)(int));

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_CLI_H */
