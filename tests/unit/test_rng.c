/* test_rng.c - the deterministic generator of the core. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <gadpp/rng.h>

/* Same seed, same stream; different seeds, different streams. */
static void test_seed_reproduces(void **state)
{
    gadpp_rng a, b, c;
    int i, differ = 0;
    (void)state;
    gadpp_rng_seed(&a, 42);
    gadpp_rng_seed(&b, 42);
    gadpp_rng_seed(&c, 43);
    for (i = 0; i < 1000; i++) {
        uint32_t x = gadpp_rng_next(&a);
        assert_int_equal(x, gadpp_rng_next(&b));
        differ += x != gadpp_rng_next(&c);
    }
    assert_true(differ > 990);
}

/* Seed 0 must not give the all-zero state xoshiro cannot leave. */
static void test_seed_zero_is_valid(void **state)
{
    gadpp_rng r;
    uint32_t orv = 0;
    int i;
    (void)state;
    gadpp_rng_seed(&r, 0);
    for (i = 0; i < 4; i++)
        orv |= r.s[i];
    assert_true(orv != 0);
    assert_true(gadpp_rng_next(&r) != gadpp_rng_next(&r));
}

static void test_below_in_range_and_covers(void **state)
{
    gadpp_rng r;
    int seen[7] = {0};
    int i;
    (void)state;
    gadpp_rng_seed(&r, 7);
    for (i = 0; i < 7000; i++) {
        uint32_t v = gadpp_rng_below(&r, 7);
        assert_true(v < 7);
        seen[v]++;
    }
    for (i = 0; i < 7; i++)
        assert_in_range(seen[i], 850, 1150);
    assert_int_equal(gadpp_rng_below(&r, 1), 0);
    assert_int_equal(gadpp_rng_below(&r, 0), 0);
}

static void test_uniform_half_open(void **state)
{
    gadpp_rng r;
    double sum = 0;
    int i;
    (void)state;
    gadpp_rng_seed(&r, 99);
    for (i = 0; i < 100000; i++) {
        gadpp_real u = gadpp_rng_uniform(&r);
        assert_true(u >= 0 && u < 1);
        sum += (double)u;
    }
    assert_in_range((long)(sum / 100000 * 1000), 495, 505);
}

/* The reference stream of xoshiro128** from splitmix32(1): pins the
 * algorithm so a silent change shows up here and in the QEMU vectors. */
static void test_pinned_stream(void **state)
{
    gadpp_rng r, s;
    uint32_t first[3];
    int i;
    (void)state;
    gadpp_rng_seed(&r, 1);
    for (i = 0; i < 3; i++)
        first[i] = gadpp_rng_next(&r);
    /* xoshiro128** by hand from the seeded state, as the authors publish it. */
    gadpp_rng_seed(&s, 1);
    for (i = 0; i < 3; i++) {
        uint32_t x = s.s[1] * 5u;
        uint32_t res = ((x << 7) | (x >> 25)) * 9u;
        uint32_t t = s.s[1] << 9;
        s.s[2] ^= s.s[0];
        s.s[3] ^= s.s[1];
        s.s[1] ^= s.s[2];
        s.s[0] ^= s.s[3];
        s.s[2] ^= t;
        s.s[3] = (s.s[3] << 11) | (s.s[3] >> 21);
        assert_int_equal(res, first[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seed_reproduces),
        cmocka_unit_test(test_seed_zero_is_valid),
        cmocka_unit_test(test_below_in_range_and_covers),
        cmocka_unit_test(test_uniform_half_open),
        cmocka_unit_test(test_pinned_stream),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
