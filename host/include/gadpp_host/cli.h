/*
 * cli.h - what every GADPP command-line process does the same way: parse
 * its options, read a number argument strictly, and stop cleanly on
 * SIGINT/SIGTERM.
 *
 * Host C + POSIX. Not thread-safe (processes call these from main).
 */
#ifndef GADPP_HOST_CLI_H
#define GADPP_HOST_CLI_H

#include <getopt.h>

#ifdef __cplusplus
extern "C" {
#endif

/// One option of a program: its name with the dashes ("--map", or a
/// one-letter "-o") and whether it takes a value.
typedef struct gadpp_cli_opt {
    const char *name;
    int has_value;      ///< 1: "--name VALUE" or "--name=VALUE"; 0: a flag
} gadpp_cli_opt;

/// Most options a program may declare.
#define GADPP_CLI_MAX_OPTS 48

/// The option parser of every GADPP binary, over getopt_long. Rules, the
/// same everywhere: `--opt value` and `--opt=value`; `--help` (and `-h`)
/// prints the program's help on stdout and `--version` prints
/// "PROG (GADPP) VERSION", both then exit 0; an unknown option, a missing
/// value, a value given to a flag and too many operands are usage errors:
/// "PROG: MESSAGE naming the option (see --help)" on stderr and exit 2.
/// Options and operands may come in any order; "--" ends the options.
typedef struct gadpp_cli {
    const char *prog;
    const char *help;               ///< the whole --help text
    int argc;
    char **argv;
    int max_operands;
    int status;                     ///< exit status after gadpp_cli_next returned -1
    int operand;                    ///< after 0: argv[operand..argc) are the operands
    const gadpp_cli_opt *opts;
    struct option lo[GADPP_CLI_MAX_OPTS + 3];
    char shortopts[2 * GADPP_CLI_MAX_OPTS + 4];
} gadpp_cli;

/// Prepares a parse of argv for program `prog` with the options opts[]
/// (terminated by {NULL, 0}) and at most max_operands operands. `help`
/// (static) is printed by --help. argv is permuted (operands move to the
/// end), as getopt_long does.
void gadpp_cli_begin(gadpp_cli *c, const char *prog, const char *help,
                     const gadpp_cli_opt *opts, int max_operands, int argc, char **argv);

/// The next option: returns 1 with *name = the table's name ("--map") and
/// *value (NULL for a flag); 0 when the options are over (operands are
/// argv[c->operand..argc)); -1 when the program should exit with
/// c->status (0 after --help or --version, 2 after a usage error, the
/// message already printed). Uses getopt_long's globals: not reentrant.
int gadpp_cli_next(gadpp_cli *c, const char **name, const char **value);

/// Prints "PROG: MESSAGE (see --help)" on stderr (printf-style) and
/// returns 2, the usage-error exit status.
int gadpp_cli_usage(const gadpp_cli *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/// Parses `s`, the value of option `opt`, as a finite number in [lo, hi]
/// (the whole string, no trailing text). Returns 0 with *out set, or -1
/// after printing "prog: opt "s": expected a number in [lo, hi]" on stderr.
int gadpp_cli_number(const char *prog, const char *opt, const char *s, double lo, double hi,
                     double *out);

/// As gadpp_cli_number for a whole number in [lo, hi] (decimal, no
/// fraction): 0 with *out set, or -1 after the same message.
int gadpp_cli_long(const char *prog, const char *opt, const char *s, long lo, long hi,
                   long *out);

/// Installs `handler` for SIGINT and SIGTERM (sigaction, no SA_RESTART, so
/// a blocking call returns EINTR and the loop sees the flag the handler
/// sets). Returns 0, or -1 when sigaction fails.
int gadpp_cli_catch_stop(void (*handler)(int));

/// Installs `handler` for SIGHUP the same way: the processes of this tree
/// read their key file again on it (gadpp_host/keyring.h). Returns 0, or -1
/// when sigaction fails.
int gadpp_cli_catch_hangup(void (*handler)(int));

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_CLI_H */
