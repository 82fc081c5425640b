/* test_keysched.c - key rotation's schedule (gadpp/keysched.h): which epoch
 * signs and which are accepted on each side of every boundary, the order
 * in which a receiver tries the two keys and the MACs it spends. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include <gadpp/error.h>
#include <gadpp/keysched.h>

static const gadpp_key_schedule S = {10000000, 20000000, 30000000};

static void test_check_order(void **state)
{
    gadpp_key_schedule s = S;
    (void)state;
    assert_int_equal(gadpp_key_schedule_check(&s), 0);
    s.sign_from_us = s.accept_from_us;              /* equal times are allowed */
    assert_int_equal(gadpp_key_schedule_check(&s), 0);
    s.sign_from_us = s.accept_from_us - 1;          /* sign before anyone accepts */
    assert_int_equal(gadpp_key_schedule_check(&s), GADPP_ERR_INVAL);
    s = S;
    s.old_until_us = s.sign_from_us - 1;            /* old refused before the switch */
    assert_int_equal(gadpp_key_schedule_check(&s), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_key_schedule_check(NULL), GADPP_ERR_INVAL);
}

static void test_phases_at_each_boundary(void **state)
{
    (void)state;
    /* before accept_from: old only, old signs */
    assert_int_equal(gadpp_key_schedule_signer(&S, S.accept_from_us - 1), GADPP_KEYSCHED_OLD);
    assert_true(gadpp_key_schedule_accepts(&S, GADPP_KEYSCHED_OLD, S.accept_from_us - 1));
    assert_false(gadpp_key_schedule_accepts(&S, GADPP_KEYSCHED_NEW, S.accept_from_us - 1));
    /* from accept_from: both accepted, old still signs */
    assert_true(gadpp_key_schedule_accepts(&S, GADPP_KEYSCHED_NEW, S.accept_from_us));
    assert_true(gadpp_key_schedule_accepts(&S, GADPP_KEYSCHED_OLD, S.accept_from_us));
    assert_int_equal(gadpp_key_schedule_signer(&S, S.sign_from_us - 1), GADPP_KEYSCHED_OLD);
    /* from sign_from: new signs, both accepted */
    assert_int_equal(gadpp_key_schedule_signer(&S, S.sign_from_us), GADPP_KEYSCHED_NEW);
    assert_true(gadpp_key_schedule_accepts(&S, GADPP_KEYSCHED_OLD, S.old_until_us - 1));
    /* from old_until: new only */
    assert_false(gadpp_key_schedule_accepts(&S, GADPP_KEYSCHED_OLD, S.old_until_us));
    assert_true(gadpp_key_schedule_accepts(&S, GADPP_KEYSCHED_NEW, S.old_until_us));
    assert_int_equal(gadpp_key_schedule_signer(&S, S.old_until_us), GADPP_KEYSCHED_NEW);
    /* no schedule: the one key, always */
    assert_int_equal(gadpp_key_schedule_signer(NULL, S.old_until_us), GADPP_KEYSCHED_OLD);
    assert_true(gadpp_key_schedule_accepts(NULL, GADPP_KEYSCHED_OLD, 0));
    assert_false(gadpp_key_schedule_accepts(NULL, GADPP_KEYSCHED_NEW, S.old_until_us));
    assert_false(gadpp_key_schedule_accepts(&S, 2, S.sign_from_us));
}

static gadpp_auth_key k_old, k_new, k_other;

static void keys(void)
{
    uint8_t b[GADPP_AUTH_KEY_LEN];
    memset(b, 0x11, sizeof b);
    assert_int_equal(gadpp_auth_key_init(&k_old, b, sizeof b), 0);
    memset(b, 0x22, sizeof b);
    assert_int_equal(gadpp_auth_key_init(&k_new, b, sizeof b), 0);
    memset(b, 0x33, sizeof b);
    assert_int_equal(gadpp_auth_key_init(&k_other, b, sizeof b), 0);
}

/* A header-sized message signed with k. */
static void msg(uint8_t *m, size_t len, const gadpp_auth_key *k)
{
    for (size_t i = 0; i < len; i++)
        m[i] = (uint8_t)(7 * i + 1);
    assert_int_equal(gadpp_auth_sign(k, m, len), 0);
}

static int verify(int64_t t, const uint8_t *m, size_t len, int *macs)
{
    return gadpp_key_schedule_verify(&S, t, &k_old, &k_new, m, len, macs);
}

static void test_verify_tries_the_signer_first(void **state)
{
    uint8_t mo[80], mn[80], mx[80];
    int macs = -1;
    (void)state;
    keys();
    msg(mo, sizeof mo, &k_old);
    msg(mn, sizeof mn, &k_new);
    msg(mx, sizeof mx, &k_other);
    /* before the overlap: old only, one MAC even for a failure */
    assert_int_equal(verify(S.accept_from_us - 1, mo, sizeof mo, &macs), GADPP_KEYSCHED_OLD);
    assert_int_equal(macs, 1);
    assert_int_equal(verify(S.accept_from_us - 1, mn, sizeof mn, &macs), GADPP_ERR_AUTH);
    assert_int_equal(macs, 1);
    /* overlap, old signing: old costs one MAC, new two, a forgery two */
    assert_int_equal(verify(S.accept_from_us, mo, sizeof mo, &macs), GADPP_KEYSCHED_OLD);
    assert_int_equal(macs, 1);
    assert_int_equal(verify(S.accept_from_us, mn, sizeof mn, &macs), GADPP_KEYSCHED_NEW);
    assert_int_equal(macs, 2);
    assert_int_equal(verify(S.accept_from_us, mx, sizeof mx, &macs), GADPP_ERR_AUTH);
    assert_int_equal(macs, 2);
    /* overlap, new signing: the other way round */
    assert_int_equal(verify(S.sign_from_us, mn, sizeof mn, &macs), GADPP_KEYSCHED_NEW);
    assert_int_equal(macs, 1);
    assert_int_equal(verify(S.sign_from_us, mo, sizeof mo, &macs), GADPP_KEYSCHED_OLD);
    assert_int_equal(macs, 2);
    /* after: the old key is refused with one MAC spent */
    assert_int_equal(verify(S.old_until_us, mo, sizeof mo, &macs), GADPP_ERR_AUTH);
    assert_int_equal(macs, 1);
    assert_int_equal(verify(S.old_until_us, mn, sizeof mn, &macs), GADPP_KEYSCHED_NEW);
    /* a slot not held costs nothing; no schedule: the old key alone */
    assert_int_equal(gadpp_key_schedule_verify(&S, S.sign_from_us, &k_old, NULL, mo, sizeof mo,
                                               &macs), GADPP_KEYSCHED_OLD);
    assert_int_equal(macs, 1);
    assert_int_equal(gadpp_key_schedule_verify(NULL, S.sign_from_us, &k_old, &k_new, mn, sizeof mn,
                                               &macs), GADPP_ERR_AUTH);
    assert_int_equal(macs, 1);
    /* too short for a header: no MAC at all */
    assert_int_equal(verify(S.sign_from_us, mn, GADPP_AUTH_MIN_MSG - 1, &macs), GADPP_ERR_INVAL);
    assert_int_equal(macs, 0);
    assert_int_equal(verify(S.sign_from_us, mn, sizeof mn, NULL), GADPP_KEYSCHED_NEW);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_check_order),
        cmocka_unit_test(test_phases_at_each_boundary),
        cmocka_unit_test(test_verify_tries_the_signer_first),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
