/*
 * keypage.c - the key record of the board's config flash (keypage.h).
 */
#include "keypage.h"

static const char DOMAIN[] = "gadpp-fw-keypage";

/* The layout of keypage.h adds up (a negative array size fails the build). */
typedef char fw_m4_keypage_layout[FW_M4_KEY_RECORD == 88 ? 1 : -1];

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

/* The check over length and body (body_len bytes); out gets FW_M4_KEY_CHECK bytes. */
static void record_check(const uint8_t *rec, uint32_t body_len, uint8_t *out)
{
    gadpp_sha256 s;
    uint8_t d[GADPP_SHA256_LEN];
    unsigned i;
    gadpp_sha256_init(&s);
    gadpp_sha256_update(&s, DOMAIN, sizeof DOMAIN - 1);
    gadpp_sha256_update(&s, rec + 4, 4 + body_len);
    gadpp_sha256_final(&s, d);
    for (i = 0; i < FW_M4_KEY_CHECK; i++)
        out[i] = d[i];
}

void fw_m4_keypage_encode(uint8_t rec[FW_M4_KEY_RECORD], const fw_m4_keys *k)
{
    unsigned i;
    uint32_t body = k ? FW_M4_KEY_BODY : 0;
    put_le32(rec, FW_M4_KEY_MAGIC);
    put_le32(rec + 4, body);
    if (k) {
        put_le32(rec + 8, k->node_id);
        put_le32(rec + 12, k->cluster);
        for (i = 0; i < GADPP_AUTH_KEY_LEN; i++) {
            rec[16 + i] = k->node[i];
            rec[16 + GADPP_AUTH_KEY_LEN + i] = k->cluster_key[i];
        }
    }
    record_check(rec, body, rec + 8 + body);
}

int fw_m4_keypage_decode(const uint8_t rec[FW_M4_KEY_RECORD], fw_m4_keys *k)
{
    uint8_t check[FW_M4_KEY_CHECK];
    uint32_t body;
    unsigned i;
    if (get_le32(rec) != FW_M4_KEY_MAGIC)
        return FW_M4_KEYPAGE_NONE;
    body = get_le32(rec + 4);
    if (body != FW_M4_KEY_BODY && body != 0)
        return FW_M4_KEYPAGE_CORRUPT;
    record_check(rec, body, check);
    if (!gadpp_auth_equal(check, rec + 8 + body, FW_M4_KEY_CHECK))
        return FW_M4_KEYPAGE_CORRUPT;
    if (body == 0)
        return FW_M4_KEYPAGE_INSECURE;
    k->node_id = get_le32(rec + 8);
    k->cluster = get_le32(rec + 12);
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++) {
        k->node[i] = rec[16 + i];
        k->cluster_key[i] = rec[16 + GADPP_AUTH_KEY_LEN + i];
    }
    return FW_M4_KEYPAGE_KEY;
}
