/* test_ratelimit.c - the per-sender token buckets of gadpp/ratelimit.h:
 * argument checks, burst then limit, refill at the rate and not faster,
 * senders independent of each other, the shared overflow bucket beyond the
 * table's capacity, no overflow after a long silence, no refill from a
 * clock going backwards, and a flood at 100x a sender's budget admitting
 * exactly the budget while a normal sender beside it loses nothing. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <gadpp/error.h>
#include <gadpp/ratelimit.h>

static void test_init_checks_arguments(void **state)
{
    gadpp_ratelimit r;
    gadpp_rate_bucket s[4];
    (void)state;
    assert_int_equal(gadpp_ratelimit_init(NULL, s, 4, 10, 20), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_ratelimit_init(&r, NULL, 4, 10, 20), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_ratelimit_init(&r, s, 0, 10, 20), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_ratelimit_init(&r, s, 4, 0, 20), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_ratelimit_init(&r, s, 4, 1000001, 20), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_ratelimit_init(&r, s, 4, 10, 0), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_ratelimit_init(&r, s, 4, 10, 1000001), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_ratelimit_init(&r, s, 4, 10, 20), GADPP_OK);
    assert_int_equal(r.n, 0);
}

static void test_burst_then_rate(void **state)
{
    gadpp_ratelimit r;
    gadpp_rate_bucket s[4];
    int i;
    (void)state;
    assert_int_equal(gadpp_ratelimit_init(&r, s, 4, 10, 5), GADPP_OK);
    for (i = 0; i < 5; i++)
        assert_int_equal(gadpp_ratelimit_take(&r, 7, 1000), 1);
    assert_int_equal(gadpp_ratelimit_take(&r, 7, 1000), 0);
    /* 10 a second: one token per 100 ms, not before. */
    assert_int_equal(gadpp_ratelimit_take(&r, 7, 1000 + 99999), 0);
    assert_int_equal(gadpp_ratelimit_take(&r, 7, 1000 + 100000), 1);
    assert_int_equal(gadpp_ratelimit_take(&r, 7, 1000 + 100000), 0);
    /* Half a second refills 5, the burst, no more. */
    for (i = 0; i < 5; i++)
        assert_int_equal(gadpp_ratelimit_take(&r, 7, 1000 + 10000000), 1);
    assert_int_equal(gadpp_ratelimit_take(&r, 7, 1000 + 10000000), 0);
    assert_int_equal(r.allowed, 11);
    assert_int_equal(r.limited, 4);
}

static void test_senders_independent(void **state)
{
    gadpp_ratelimit r;
    gadpp_rate_bucket s[4];
    int i;
    (void)state;
    assert_int_equal(gadpp_ratelimit_init(&r, s, 4, 1, 3), GADPP_OK);
    for (i = 0; i < 100; i++)
        (void)gadpp_ratelimit_take(&r, 1, 0);
    assert_int_equal(gadpp_ratelimit_take(&r, 1, 0), 0);
    for (i = 0; i < 3; i++)
        assert_int_equal(gadpp_ratelimit_take(&r, 2, 0), 1);
    assert_int_equal(gadpp_ratelimit_take(&r, 2, 0), 0);
    assert_int_equal(r.n, 2);
}

static void test_overflow_shared_beyond_capacity(void **state)
{
    gadpp_ratelimit r;
    gadpp_rate_bucket s[2];
    int id, allowed = 0;
    (void)state;
    assert_int_equal(gadpp_ratelimit_init(&r, s, 2, 1, 4), GADPP_OK);
    assert_int_equal(gadpp_ratelimit_take(&r, 1, 0), 1);
    assert_int_equal(gadpp_ratelimit_take(&r, 2, 0), 1);
    /* 100 other ids, one message each: one budget (4) between them. */
    for (id = 100; id < 200; id++)
        allowed += gadpp_ratelimit_take(&r, id, 0);
    assert_int_equal(allowed, 4);
    assert_int_equal(r.n, 2);
    /* The table's own senders keep theirs. */
    assert_int_equal(gadpp_ratelimit_take(&r, 1, 0), 1);
    assert_int_equal(gadpp_ratelimit_take(&r, 2, 0), 1);
}

static void test_long_silence_and_clock_backwards(void **state)
{
    gadpp_ratelimit r;
    gadpp_rate_bucket s[1];
    int i, allowed = 0;
    (void)state;
    assert_int_equal(gadpp_ratelimit_init(&r, s, 1, 1000000, 1000000), GADPP_OK);
    for (i = 0; i < 1000000; i++)
        (void)gadpp_ratelimit_take(&r, 5, 0);
    assert_int_equal(gadpp_ratelimit_take(&r, 5, 0), 0);
    /* Centuries later the bucket is full, not overflowed into negative. */
    for (i = 0; i < 1000001; i++)
        allowed += gadpp_ratelimit_take(&r, 5, INT64_MAX / 2);
    assert_int_equal(allowed, 1000000);
    /* Backwards refills nothing; forwards again counts from INT64_MAX / 2. */
    assert_int_equal(gadpp_ratelimit_take(&r, 5, 0), 0);
    assert_int_equal(gadpp_ratelimit_take(&r, 5, INT64_MAX / 2), 0);
    assert_int_equal(gadpp_ratelimit_take(&r, 5, INT64_MAX / 2 + 1), 1);
}

/* Budget 10 a second, burst 20. A flood at 1000 a second (100x the rate)
 * for 10 s gets exactly burst + 10 s x rate through; a sender at its normal
 * 2 a second beside it gets everything through. */
static void test_flood_at_100x_admits_the_budget(void **state)
{
    gadpp_ratelimit r;
    gadpp_rate_bucket s[8];
    int64_t t;
    long flood_ok = 0, normal_ok = 0, normal_sent = 0;
    (void)state;
    assert_int_equal(gadpp_ratelimit_init(&r, s, 8, 10, 20), GADPP_OK);
    for (t = 0; t < 10000000; t += 1000) {
        flood_ok += gadpp_ratelimit_take(&r, 3, t);
        if (t % 500000 == 0) {
            normal_sent++;
            normal_ok += gadpp_ratelimit_take(&r, 4, t);
        }
    }
    assert_int_equal(flood_ok, 20 + 10 * 10 - 1);   /* the last 1 ms refills no token */
    assert_int_equal(normal_ok, normal_sent);
    assert_int_equal(normal_sent, 20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_checks_arguments),
        cmocka_unit_test(test_burst_then_rate),
        cmocka_unit_test(test_senders_independent),
        cmocka_unit_test(test_overflow_shared_beyond_capacity),
        cmocka_unit_test(test_long_silence_and_clock_backwards),
        cmocka_unit_test(test_flood_at_100x_admits_the_budget),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
