/* test_simclock.c - the shared simulation clock. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gadpp_host/simclock.h>

static void clear_env(void)
{
    unsetenv("GADPP_EPOCH_US");
    unsetenv("GADPP_SPEEDUP");
}

static void test_defaults(void **state)
{
    gadpp_simclock c;
    char err[128];
    int64_t before = gadpp_wall_us(), now;
    (void)state;
    clear_env();
    assert_int_equal(gadpp_simclock_from_env(&c, err, sizeof err), 0);
    assert_true(c.speedup == 1.0);
    assert_true(c.epoch_us >= before && c.epoch_us <= gadpp_wall_us());
    now = gadpp_simclock_now_us(&c);
    assert_in_range(now, 0, 1000000);     /* just started */
    assert_int_equal(gadpp_simclock_wall_for(&c, 5000), 5000);
}

static void test_from_env(void **state)
{
    gadpp_simclock c;
    char err[128], buf[32];
    int64_t past = gadpp_wall_us() - 2000000, now;
    (void)state;
    snprintf(buf, sizeof buf, "%lld", (long long)past);
    setenv("GADPP_EPOCH_US", buf, 1);
    setenv("GADPP_SPEEDUP", "4", 1);
    assert_int_equal(gadpp_simclock_from_env(&c, err, sizeof err), 0);
    assert_true(c.epoch_us == past && c.speedup == 4.0);
    /* Two wall seconds ago at 4x: eight sim seconds now (within 0.5 s). */
    now = gadpp_simclock_now_us(&c);
    assert_in_range(now, 8000000, 8500000);
    assert_int_equal(gadpp_simclock_wall_for(&c, 1000000), 250000);
    assert_int_equal(gadpp_simclock_wall_for(&c, -4), -1);
    clear_env();
}

static void test_bad_env(void **state)
{
    static const struct { const char *var, *val, *msg; } cases[] = {
        {"GADPP_EPOCH_US", "12abc", "GADPP_EPOCH_US=\"12abc\""},
        {"GADPP_EPOCH_US", "-5", "non-negative"},
        {"GADPP_EPOCH_US", "99999999999999999999999", "GADPP_EPOCH_US"},
        {"GADPP_SPEEDUP", "0", "GADPP_SPEEDUP=\"0\""},
        {"GADPP_SPEEDUP", "-2", "GADPP_SPEEDUP"},
        {"GADPP_SPEEDUP", "nan", "GADPP_SPEEDUP=\"nan\""},
        {"GADPP_SPEEDUP", "fast", "expected a number"},
        {"GADPP_SPEEDUP", "1e9", "GADPP_SPEEDUP"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gadpp_simclock c;
        char err[128] = "";
        clear_env();
        setenv(cases[i].var, cases[i].val, 1);
        assert_int_equal(gadpp_simclock_from_env(&c, err, sizeof err), -1);
        if (!strstr(err, cases[i].msg))
            fail_msg("case %d: \"%s\" lacks \"%s\"", (int)i, err, cases[i].msg);
    }
    clear_env();
    /* An empty variable counts as unset. */
    setenv("GADPP_SPEEDUP", "", 1);
    {
        gadpp_simclock c;
        assert_int_equal(gadpp_simclock_from_env(&c, NULL, 0), 0);
        assert_true(c.speedup == 1.0);
    }
    clear_env();
}

static void test_monotonic(void **state)
{
    int64_t a, b;
    struct timespec ts = {0, 20 * 1000 * 1000};
    (void)state;
    a = gadpp_mono_us();
    nanosleep(&ts, NULL);
    b = gadpp_mono_us();
    assert_in_range(b - a, 19000, 2000000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_from_env),
        cmocka_unit_test(test_bad_env),
        cmocka_unit_test(test_monotonic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
