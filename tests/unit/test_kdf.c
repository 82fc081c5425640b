/* test_kdf.c - HKDF-SHA256 against RFC 5869 appendix A.1-A.3 (the SHA-256
 * cases), its argument checks, and the key hierarchy of gadpp/kdf.h: every
 * role's key differs from every other's, from the master, and between ids;
 * derivation is deterministic; a different master gives different keys. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp/kdf.h>

static size_t hex(const char *h, uint8_t *out, size_t cap)
{
    size_t i, n = strlen(h) / 2;
    assert_true(n <= cap);
    assert_int_equal(strlen(h) % 2, 0);
    for (i = 0; i < n; i++) {
        unsigned v;
        assert_int_equal(sscanf(h + 2 * i, "%2x", &v), 1);
        out[i] = (uint8_t)v;
    }
    return n;
}

static void range(uint8_t *out, size_t n, unsigned first)
{
    size_t i;
    for (i = 0; i < n; i++)
        out[i] = (uint8_t)(first + i);
}

/* One RFC case: checks the PRK and the OKM, and the one-shot gadpp_hkdf. */
static void rfc_case(const uint8_t *ikm, size_t nikm, const uint8_t *salt, size_t nsalt,
                     const uint8_t *info, size_t ninfo, const char *prk_hex, const char *okm_hex)
{
    uint8_t prk[32], want_prk[32], okm[128], want_okm[128], again[128];
    size_t nokm = hex(okm_hex, want_okm, sizeof want_okm);
    assert_int_equal(hex(prk_hex, want_prk, sizeof want_prk), 32);
    assert_int_equal(gadpp_hkdf_extract(salt, nsalt, ikm, nikm, prk), 0);
    assert_memory_equal(prk, want_prk, 32);
    memset(okm, 0xAA, sizeof okm);
    assert_int_equal(gadpp_hkdf_expand(prk, sizeof prk, info, ninfo, okm, nokm), 0);
    assert_memory_equal(okm, want_okm, nokm);
    assert_int_equal(okm[nokm], 0xAA);  /* not one byte beyond L */
    assert_int_equal(gadpp_hkdf(salt, nsalt, ikm, nikm, info, ninfo, again, nokm), 0);
    assert_memory_equal(again, want_okm, nokm);
}

static void test_rfc5869_a1(void **state)
{
    uint8_t ikm[22], salt[13], info[10];
    (void)state;
    memset(ikm, 0x0b, sizeof ikm);
    range(salt, sizeof salt, 0x00);
    range(info, sizeof info, 0xf0);
    rfc_case(ikm, sizeof ikm, salt, sizeof salt, info, sizeof info,
             "077709362c2e32df0ddc3f0dc47bba6390b6c73bb50f9c3122ec844ad7c2b3e5",
             "3cb25f25faacd57a90434f64d0362f2a2d2d0a90cf1a5a4c5db02d56ecc4c5bf"
             "34007208d5b887185865");
}

static void test_rfc5869_a2(void **state)
{
    uint8_t ikm[80], salt[80], info[80];
    (void)state;
    range(ikm, sizeof ikm, 0x00);
    range(salt, sizeof salt, 0x60);
    range(info, sizeof info, 0xb0);
    rfc_case(ikm, sizeof ikm, salt, sizeof salt, info, sizeof info,
             "06a6b88c5853361a06104c9ceb35b45cef760014904671014a193f40c15fc244",
             "b11e398dc80327a1c8e7f78c596a49344f012eda2d4efad8a050cc4c19afa97c"
             "59045a99cac7827271cb41c65e590e09da3275600c2f09b8367793a9aca3db71"
             "cc30c58179ec3e87c14c01d5c1f3434f1d87");
}

static void test_rfc5869_a3(void **state)
{
    uint8_t ikm[22];
    (void)state;
    memset(ikm, 0x0b, sizeof ikm);
    rfc_case(ikm, sizeof ikm, NULL, 0, NULL, 0,
             "19ef24a32c717b167f33a91d6f648bdf96596776afdb6377ac434c1c293ccb04",
             "8da4e775a563c18f715f802a063c5a31b8a11f5c5ee1879ec3454e5f3c738d2d"
             "9d201395faa4b61a96c8");
}

static void test_hkdf_rejects_bad_arguments(void **state)
{
    uint8_t prk[32] = {1}, out[32];
    static uint8_t big[GADPP_HKDF_MAX_OUT + 1];
    (void)state;
    assert_int_equal(gadpp_hkdf_expand(prk, sizeof prk, NULL, 0, out, 0), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_hkdf_expand(prk, 0, NULL, 0, out, 32), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_hkdf_expand(NULL, 32, NULL, 0, out, 32), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_hkdf_expand(prk, sizeof prk, NULL, 3, out, 32), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_hkdf_expand(prk, sizeof prk, NULL, 0, big, sizeof big), GADPP_ERR_INVAL);
    /* 255 blocks is the most the RFC allows, and works */
    assert_int_equal(gadpp_hkdf_expand(prk, sizeof prk, NULL, 0, big, GADPP_HKDF_MAX_OUT), 0);
    assert_int_equal(gadpp_hkdf_extract(NULL, 0, NULL, 5, out), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_hkdf_extract(NULL, 0, prk, 32, NULL), GADPP_ERR_INVAL);
}

#define N_IDS 4

static void test_hierarchy_separates_roles_and_ids(void **state)
{
    uint8_t master[32], other[32], keys[1 + 2 * N_IDS + 1][32], k[32];
    static const int32_t ids[N_IDS] = {0, 1, 12, 256};
    int n = 0, i, j;
    (void)state;
    range(master, sizeof master, 0x40);
    memcpy(other, master, sizeof other);
    other[31] ^= 1;
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_PATH, 0, keys[n++]), 0);
    for (i = 0; i < N_IDS; i++) {
        assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_NODE, ids[i], keys[n++]), 0);
        assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_CLUSTER, ids[i], keys[n++]), 0);
    }
    memcpy(keys[n++], master, 32);
    /* every pair distinct: no role, id or the master shares a key */
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++)
            assert_memory_not_equal(keys[i], keys[j], 32);
    /* deterministic: the base station and the provisioning tool agree */
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_NODE, 12, k), 0);
    assert_memory_equal(k, keys[1 + 2 * 2], 32);
    /* the path key ignores the id */
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_PATH, 7, k), 0);
    assert_memory_equal(k, keys[0], 32);
    /* another master, other keys */
    assert_int_equal(gadpp_kdf_derive(other, GADPP_KEY_NODE, 12, k), 0);
    assert_memory_not_equal(k, keys[1 + 2 * 2], 32);
    /* the derivation is HKDF with the documented salt and info */
    {
        static const uint8_t info[] = {'g', 'a', 'd', 'p', 'p', ' ', 'n', 'o', 'd', 'e', 0, 0, 0, 12};
        uint8_t want[32];
        assert_int_equal(gadpp_hkdf((const uint8_t *)"gadpp-kdf-v1", 12, master, 32, info,
                                    sizeof info, want, 32), 0);
        assert_memory_equal(want, keys[1 + 2 * 2], 32);
    }
}

static void test_derive_rejects_bad_arguments(void **state)
{
    uint8_t master[32] = {0}, k[32];
    (void)state;
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_MASTER, 1, k), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_kdf_derive(master, (gadpp_key_kind)99, 1, k), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_NODE, -1, k), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_kdf_derive(NULL, GADPP_KEY_NODE, 1, k), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_NODE, 1, NULL), GADPP_ERR_INVAL);
}

static void test_wipe(void **state)
{
    uint8_t b[17];
    static const uint8_t zero[17] = {0};
    (void)state;
    memset(b, 0x5a, sizeof b);
    gadpp_wipe(b, sizeof b);
    assert_memory_equal(b, zero, sizeof b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rfc5869_a1),
        cmocka_unit_test(test_rfc5869_a2),
        cmocka_unit_test(test_rfc5869_a3),
        cmocka_unit_test(test_hkdf_rejects_bad_arguments),
        cmocka_unit_test(test_hierarchy_separates_roles_and_ids),
        cmocka_unit_test(test_derive_rejects_bad_arguments),
        cmocka_unit_test(test_wipe),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
