/* test_version.c - gadpp/config.h against the library it came with: the
 * version, the recorded real type and result capacity, the link guard's
 * name, and a message for every error code. (That a mismatched program
 * fails to link is checked by make test-install, which needs two builds.) */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include <gadpp/gadpp.h>

#define STR_(x) #x
#define STR(x) STR_(x)

static void test_version_matches_macros(void **state)
{
    char want[32];
    (void)state;
    snprintf(want, sizeof want, "%d.%d.%d", GADPP_VERSION_MAJOR, GADPP_VERSION_MINOR,
             GADPP_VERSION_PATCH);
    assert_string_equal(gadpp_version(), want);
    assert_string_equal(gadpp_version(), GADPP_VERSION_STRING);
    assert_int_equal(gadpp_version_number(),
                     GADPP_VERSION_MAJOR * 10000 + GADPP_VERSION_MINOR * 100 + GADPP_VERSION_PATCH);
}

/* The header's recorded configuration is the one the program compiles
 * with, and the one the library was compiled with. */
static void test_config_matches_library(void **state)
{
    (void)state;
    assert_int_equal(sizeof(gadpp_real), GADPP_CONFIG_DOUBLE ? sizeof(double) : sizeof(float));
#ifdef GADPP_DOUBLE
    assert_int_equal(GADPP_CONFIG_DOUBLE, 1);
#else
    assert_int_equal(GADPP_CONFIG_DOUBLE, 0);
#endif
    assert_int_equal(GADPP_PLAN_MAX_CTRL, GADPP_CONFIG_PLAN_MAX_CTRL);
    assert_int_equal(gadpp_config_real_size(), sizeof(gadpp_real));
    assert_int_equal(gadpp_config_result_size(), sizeof(gadpp_plan_result));
    assert_true(sizeof(gadpp_plan_result) >= GADPP_PLAN_MAX_CTRL * sizeof(gadpp_vec2));
}

/* The guard's name spells the configuration, so two builds that differ in
 * either setting define different symbols. */
static void test_link_guard_names_config(void **state)
{
    char want[64];
    (void)state;
    snprintf(want, sizeof want, "gadpp_config_%s_ctrl%d", GADPP_CONFIG_DOUBLE ? "double" : "float",
             GADPP_CONFIG_PLAN_MAX_CTRL);
    assert_string_equal(STR(GADPP_CONFIG_LINK_GUARD), want);
    assert_int_equal(GADPP_CONFIG_LINK_GUARD, 1);
}

/* Every code of error.h has its own message. */
static void test_every_error_has_a_message(void **state)
{
    static const int codes[] = {GADPP_OK, GADPP_ERR_INVAL, GADPP_ERR_NOSPC, GADPP_ERR_RANGE,
                                GADPP_ERR_BLOCKED, GADPP_ERR_NOPATH, GADPP_ERR_LIMIT,
                                GADPP_ERR_AUTH};
    size_t i, j, n = sizeof codes / sizeof codes[0];
    (void)state;
    for (i = 0; i < n; i++) {
        const char *m = gadpp_strerror(codes[i]);
        assert_non_null(m);
        assert_string_not_equal(m, "unknown error");
        for (j = 0; j < i; j++)
            assert_string_not_equal(m, gadpp_strerror(codes[j]));
    }
    assert_string_equal(gadpp_strerror(-16), "message authentication failed");
    assert_string_equal(gadpp_strerror(-7), "unknown error");
    assert_string_equal(gadpp_strerror(3), "count");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_version_matches_macros),
        cmocka_unit_test(test_config_matches_library),
        cmocka_unit_test(test_link_guard_names_config),
        cmocka_unit_test(test_every_error_has_a_message),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
