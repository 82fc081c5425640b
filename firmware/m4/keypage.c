/*
 * keypage.c - the key record of the board's config flash (keypage.h).
 */
#include "keypage.h"

static const char DOMAIN[] = "gadpp-fw-keypage";

/* The layout of keypage.h adds up (a negative array size fails the build). */
typedef char fw_m4_keypage_layout[FW_M4_KEY_RECORD == 8 + GADPP_AUTH_KEY_LEN + FW_M4_KEY_CHECK ? 1 : -1];

static void put_le32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t get_le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* The check over length and key; out gets FW_M4_KEY_CHECK bytes. */
static void record_check(const uint8_t *rec, uint8_t *out)
{
    gadpp_sha256 s;
    uint8_t d[GADPP_SHA256_LEN];
    unsigned i;
    gadpp_sha256_init(&s);
    gadpp_sha256_update(&s, DOMAIN, sizeof DOMAIN - 1);
    gadpp_sha256_update(&s, rec + 4, 4 + GADPP_AUTH_KEY_LEN);
    gadpp_sha256_final(&s, d);
    for (i = 0; i < FW_M4_KEY_CHECK; i++)
        out[i] = d[i];
}

void fw_m4_keypage_encode(uint8_t rec[FW_M4_KEY_RECORD], const uint8_t key[GADPP_AUTH_KEY_LEN])
{
    unsigned i;
    put_le32(rec, FW_M4_KEY_MAGIC);
    put_le32(rec + 4, GADPP_AUTH_KEY_LEN);
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++)
        rec[8 + i] = key[i];
    record_check(rec, rec + 8 + GADPP_AUTH_KEY_LEN);
}

int fw_m4_keypage_decode(const uint8_t rec[FW_M4_KEY_RECORD], uint8_t key[GADPP_AUTH_KEY_LEN])
{
    uint8_t check[FW_M4_KEY_CHECK];
    unsigned i;
    if (get_le32(rec) != FW_M4_KEY_MAGIC)
        return FW_M4_KEYPAGE_NONE;
    if (get_le32(rec + 4) != GADPP_AUTH_KEY_LEN)
        return FW_M4_KEYPAGE_CORRUPT;
    record_check(rec, check);
    if (!gadpp_auth_equal(check, rec + 8 + GADPP_AUTH_KEY_LEN, FW_M4_KEY_CHECK))
        return FW_M4_KEYPAGE_CORRUPT;
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++)
        key[i] = rec[8 + i];
    return FW_M4_KEYPAGE_KEY;
}
