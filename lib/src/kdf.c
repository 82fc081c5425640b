/*
 * kdf.c - HKDF-SHA256 (RFC 5869) over the HMAC of auth.c, and the key
 * hierarchy of kdf.h.
 */
#include <gadpp/kdf.h>

#include "util.h"

static const char SALT[] = "gadpp-kdf-v1";

void gadpp_wipe(void *p, size_t n)
{
    volatile uint8_t *v = p;
    size_t i;
    for (i = 0; i < n; i++)
        v[i] = 0;
}

int gadpp_hkdf_extract(const uint8_t *salt, size_t salt_len, const uint8_t *ikm, size_t ikm_len,
                       uint8_t prk[GADPP_SHA256_LEN])
{
    static const uint8_t zeros[GADPP_SHA256_LEN] = {0};
    gadpp_auth_key k;
    int rc;
    if (!prk || (!ikm && ikm_len > 0) || (!salt && salt_len > 0))
        return GADPP_ERR_INVAL;
    /* RFC 5869 2.2: no salt means HashLen zeros (a key of zeros and an
     * empty key give the same HMAC, but gadpp_auth_key_init wants >= 1). */
    if (salt_len == 0) {
        salt = zeros;
        salt_len = sizeof zeros;
    }
    if ((rc = gadpp_auth_key_init(&k, salt, salt_len)) != 0)
        return rc;
    rc = gadpp_hmac_sha256(&k, ikm, ikm_len, prk);
    gadpp_wipe(&k, sizeof k);
    return rc;
}

int gadpp_hkdf_expand(const uint8_t *prk, size_t prk_len, const uint8_t *info, size_t info_len,
                      uint8_t *out, size_t out_len)
{
    gadpp_auth_key k;
    uint8_t t[GADPP_SHA256_LEN];
    size_t done = 0, tlen = 0;
    uint8_t counter = 0;
    int rc;
    if (!prk || prk_len == 0 || !out || out_len == 0 || out_len > GADPP_HKDF_MAX_OUT ||
        (!info && info_len > 0))
        return GADPP_ERR_INVAL;
    if ((rc = gadpp_auth_key_init(&k, prk, prk_len)) != 0)
        return rc;
    while (done < out_len) {
        /* T(n) = HMAC(PRK, T(n-1) || info || n), streamed through the
         * prepared inner state so that nothing needs concatenating. */
        gadpp_sha256 s = k.inner;
        uint8_t inner[GADPP_SHA256_LEN];
        size_t take;
        counter++;
        gadpp_sha256_update(&s, t, tlen);
        gadpp_sha256_update(&s, info, info_len);
        gadpp_sha256_update(&s, &counter, 1);
        gadpp_sha256_final(&s, inner);
        s = k.outer;
        gadpp_sha256_update(&s, inner, sizeof inner);
        gadpp_sha256_final(&s, t);
        tlen = sizeof t;
        take = out_len - done < sizeof t ? out_len - done : sizeof t;
        gadpp_memcpy(out + done, t, take);
        done += take;
    }
    gadpp_wipe(t, sizeof t);
    gadpp_wipe(&k, sizeof k);
    return 0;
}

int gadpp_hkdf(const uint8_t *salt, size_t salt_len, const uint8_t *ikm, size_t ikm_len,
               const uint8_t *info, size_t info_len, uint8_t *out, size_t out_len)
{
    uint8_t prk[GADPP_SHA256_LEN];
    int rc = gadpp_hkdf_extract(salt, salt_len, ikm, ikm_len, prk);
    if (rc == 0)
        rc = gadpp_hkdf_expand(prk, sizeof prk, info, info_len, out, out_len);
    gadpp_wipe(prk, sizeof prk);
    return rc;
}

int gadpp_kdf_derive(const uint8_t master[GADPP_AUTH_KEY_LEN], gadpp_key_kind kind, int32_t id,
                     uint8_t out[GADPP_AUTH_KEY_LEN])
{
    uint8_t info[24];
    const char *label;
    size_t n = 0;
    if (!master || !out || id < 0)
        return GADPP_ERR_INVAL;
    switch (kind) {
    case GADPP_KEY_PATH: label = "gadpp path"; break;
    case GADPP_KEY_NODE: label = "gadpp node"; break;
    case GADPP_KEY_CLUSTER: label = "gadpp cluster"; break;
    default: return GADPP_ERR_INVAL;
    }
    while (label[n]) {
        info[n] = (uint8_t)label[n];
        n++;
    }
    if (kind != GADPP_KEY_PATH) {
        /* big-endian, fixed width: "node 1" || "2" can never read as "node 12" */
        info[n++] = (uint8_t)((uint32_t)id >> 24);
        info[n++] = (uint8_t)((uint32_t)id >> 16);
        info[n++] = (uint8_t)((uint32_t)id >> 8);
        info[n++] = (uint8_t)id;
    }
    return gadpp_hkdf((const uint8_t *)SALT, sizeof SALT - 1, master, GADPP_AUTH_KEY_LEN, info, n,
                      out, GADPP_AUTH_KEY_LEN);
}
