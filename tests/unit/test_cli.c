/* test_cli.c - the option parser every host binary shares (gadpp_cli_*):
 * both value spellings, flags, operands in any order, and each usage error
 * with its message and exit status 2. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <gadpp_host/cli.h>

static const gadpp_cli_opt opts[] = {{"--map", 1}, {"--seed", 1}, {"--json", 0}, {"-o", 1},
                                     {NULL, 0}};

/* Runs the parser over words[] (argv[0] added); returns the last
 * gadpp_cli_next result, and the options seen as "name=value;" in seen. */
static int parse(const char *const *words, int max_operands, gadpp_cli *c, char *seen, size_t len)
{
    static char store[16][64];
    static char *argv[17];
    const char *name, *value;
    int argc = 1, r;
    argv[0] = "prog";
    for (; words[argc - 1]; argc++) {
        snprintf(store[argc], sizeof store[argc], "%s", words[argc - 1]);
        argv[argc] = store[argc];
    }
    argv[argc] = NULL;
    seen[0] = 0;
    gadpp_cli_begin(c, "prog", "prog - a test\nusage: prog\n", opts, max_operands, argc, argv);
    while ((r = gadpp_cli_next(c, &name, &value)) > 0) {
        size_t n = strlen(seen);
        snprintf(seen + n, len - n, "%s=%s;", name, value ? value : "(flag)");
    }
    return r;
}

/* The stderr of the call in between, as a string (through a pipe). */
static int err_fd = -1, saved_fd = -1;
static char err_buf[512];
static void capture_begin(void)
{
    int p[2];
    assert_int_equal(pipe(p), 0);
    fflush(stderr);
    saved_fd = dup(2);
    dup2(p[1], 2);
    close(p[1]);
    err_fd = p[0];
}
static const char *capture_end(void)
{
    ssize_t n;
    fflush(stderr);
    dup2(saved_fd, 2);
    close(saved_fd);
    n = read(err_fd, err_buf, sizeof err_buf - 1);
    close(err_fd);
    err_buf[n > 0 ? n : 0] = 0;
    return err_buf;
}

static void test_both_spellings_and_operands(void **state)
{
    const char *w[] = {"in.map", "--map", "a.map", "--seed=7", "--json", "-o", "x.svg", "out", NULL};
    gadpp_cli c;
    char seen[256];
    (void)state;
    assert_int_equal(parse(w, 2, &c, seen, sizeof seen), 0);
    assert_string_equal(seen, "--map=a.map;--seed=7;--json=(flag);-o=x.svg;");
    /* operands moved behind the options, in their order */
    assert_int_equal(c.argc - c.operand, 2);
    assert_string_equal(c.argv[c.operand], "in.map");
    assert_string_equal(c.argv[c.operand + 1], "out");
}

static void test_value_may_look_like_an_option(void **state)
{
    const char *w[] = {"--seed", "-3", "--map=", "--", "--json", NULL};
    gadpp_cli c;
    char seen[256];
    (void)state;
    assert_int_equal(parse(w, 1, &c, seen, sizeof seen), 0);
    assert_string_equal(seen, "--seed=-3;--map=;");
    assert_string_equal(c.argv[c.operand], "--json");   /* after "--": an operand */
}

static void expect_usage_error(const char *const *w, int max_operands, const char *msg)
{
    gadpp_cli c;
    char seen[256];
    const char *e;
    capture_begin();
    assert_int_equal(parse(w, max_operands, &c, seen, sizeof seen), -1);
    e = capture_end();
    assert_int_equal(c.status, 2);
    if (!strstr(e, msg) || strncmp(e, "prog: ", 6) || !strstr(e, "(see prog --help)")) {
        print_error("stderr was \"%s\", wanted \"%s\"\n", e, msg);
        fail();
    }
}

static void test_usage_errors_name_the_option(void **state)
{
    const char *unknown[] = {"--mapp", "x", NULL};
    const char *unknown_short[] = {"-q", NULL};
    const char *missing[] = {"--json", "--map", NULL};
    const char *missing_short[] = {"-o", NULL};
    const char *flag_value[] = {"--json=1", NULL};
    const char *help_value[] = {"--help=x", NULL};
    const char *operand[] = {"--json", "stray", NULL};
    const char *operands[] = {"a", "b", "c", NULL};
    (void)state;
    expect_usage_error(unknown, 0, "unknown option \"--mapp\"");
    expect_usage_error(unknown_short, 0, "unknown option \"-q\"");
    expect_usage_error(missing, 0, "--map needs a value");
    expect_usage_error(missing_short, 0, "-o needs a value");
    expect_usage_error(flag_value, 0, "--json takes no value");
    expect_usage_error(help_value, 0, "--help takes no value");
    expect_usage_error(operand, 0, "unexpected argument \"stray\"");
    expect_usage_error(operands, 2, "unexpected argument \"c\" (at most 2 operands)");
}

static void test_help_and_version_exit_zero(void **state)
{
    const char *help[] = {"--seed", "1", "--help", "--bogus", NULL};
    const char *version[] = {"--version", NULL};
    const char *h[] = {"-h", NULL};
    gadpp_cli c;
    char seen[256];
    (void)state;
    /* --help wins over what follows it: the parse stops there. */
    assert_int_equal(parse(help, 0, &c, seen, sizeof seen), -1);
    assert_int_equal(c.status, 0);
    assert_string_equal(seen, "--seed=1;");
    assert_int_equal(parse(version, 0, &c, seen, sizeof seen), -1);
    assert_int_equal(c.status, 0);
    assert_int_equal(parse(h, 0, &c, seen, sizeof seen), -1);
    assert_int_equal(c.status, 0);
}

static void test_strict_numbers(void **state)
{
    double d;
    long l;
    (void)state;
    capture_begin();
    assert_int_equal(gadpp_cli_number("prog", "--r", "1.5", 0, 2, &d), 0);
    assert_true(d == 1.5);
    assert_int_equal(gadpp_cli_number("prog", "--r", "1.5x", 0, 2, &d), -1);
    assert_int_equal(gadpp_cli_number("prog", "--r", "nan", 0, 2, &d), -1);
    assert_int_equal(gadpp_cli_number("prog", "--r", "3", 0, 2, &d), -1);
    assert_int_equal(gadpp_cli_long("prog", "--n", "12", 0, 20, &l), 0);
    assert_int_equal(l, 12);
    assert_int_equal(gadpp_cli_long("prog", "--n", "1.0", 0, 20, &l), -1);
    assert_int_equal(gadpp_cli_long("prog", "--n", "", 0, 20, &l), -1);
    assert_int_equal(gadpp_cli_long("prog", "--n", "99999999999999999999", 0, 20, &l), -1);
    assert_non_null(strstr(capture_end(), "prog: --n \"1.0\": expected a whole number in [0, 20]"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_both_spellings_and_operands),
        cmocka_unit_test(test_value_may_look_like_an_option),
        cmocka_unit_test(test_usage_errors_name_the_option),
        cmocka_unit_test(test_help_and_version_exit_zero),
        cmocka_unit_test(test_strict_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
