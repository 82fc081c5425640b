/*
 * auth.c - SHA-256 (FIPS 180-4) and HMAC (RFC 2104) for message MACs.
 *
 * Written for small targets: byte-wise big-endian loads and stores (no
 * alignment or endianness assumptions), the 64-word schedule kept as a
 * 16-word ring so a compression needs about 100 bytes of stack, no tables
 * beyond the 64 round constants.
 */
#include <gadpp/auth.h>

#include "util.h"

static const uint32_t K256[64] = {
    0x428a2f98u, 0x71374491u, 0xb5c0fbcfu, 0xe9b5dba5u, 0x3956c25bu, 0x59f111f1u, 0x923f82a4u, 0xab1c5ed5u,
    0xd807aa98u, 0x12835b01u, 0x243185beu, 0x550c7dc3u, 0x72be5d74u, 0x80deb1feu, 0x9bdc06a7u, 0xc19bf174u,
    0xe49b69c1u, 0xefbe4786u, 0x0fc19dc6u, 0x240ca1ccu, 0x2de92c6fu, 0x4a7484aau, 0x5cb0a9dcu, 0x76f988dau,
    0x983e5152u, 0xa831c66du, 0xb00327c8u, 0xbf597fc7u, 0xc6e00bf3u, 0xd5a79147u, 0x06ca6351u, 0x14292967u,
    0x27b70a85u, 0x2e1b2138u, 0x4d2c6dfcu, 0x53380d13u, 0x650a7354u, 0x766a0abbu, 0x81c2c92eu, 0x92722c85u,
    0xa2bfe8a1u, 0xa81a664bu, 0xc24b8b70u, 0xc76c51a3u, 0xd192e819u, 0xd6990624u, 0xf40e3585u, 0x106aa070u,
    0x19a4c116u, 0x1e376c08u, 0x2748774cu, 0x34b0bcb5u, 0x391c0cb3u, 0x4ed8aa4au, 0x5b9cca4fu, 0x682e6ff3u,
    0x748f82eeu, 0x78a5636fu, 0x84c87814u, 0x8cc70208u, 0x90befffau, 0xa4506cebu, 0xbef9a3f7u, 0xc67178f2u
};

static uint32_t rotr(uint32_t x, unsigned n)
{
    return (x >> n) | (x << (32u - n));
}

static uint32_t load_be32(const uint8_t *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}

static void store_be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void compress(uint32_t h[8], const uint8_t block[GADPP_SHA256_BLOCK])
{
    uint32_t w[16];
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    unsigned i;
    for (i = 0; i < 16; i++)
        w[i] = load_be32(block + 4 * i);
    for (i = 0; i < 64; i++) {
        uint32_t t1, t2, wi;
        if (i < 16) {
            wi = w[i];
        } else {
            /* w[i] from w[i-2], w[i-7], w[i-15], w[i-16], all in the ring. */
            uint32_t w15 = w[(i - 15) & 15], w2 = w[(i - 2) & 15];
            uint32_t s0 = rotr(w15, 7) ^ rotr(w15, 18) ^ (w15 >> 3);
            uint32_t s1 = rotr(w2, 17) ^ rotr(w2, 19) ^ (w2 >> 10);
            wi = w[i & 15] + s0 + w[(i - 7) & 15] + s1;
            w[i & 15] = wi;
        }
        t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + K256[i] + wi;
        t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
        hh = g;
        g = f;
        f = e;
        e = d + t1;
        d = c;
        c = b;
        b = a;
        a = t1 + t2;
    }
    h[0] += a;
    h[1] += b;
    h[2] += c;
    h[3] += d;
    h[4] += e;
    h[5] += f;
    h[6] += g;
    h[7] += hh;
}

void gadpp_sha256_init(gadpp_sha256 *s)
{
    static const uint32_t iv[8] = {
        0x6a09e667u, 0xbb67ae85u, 0x3c6ef372u, 0xa54ff53au,
        0x510e527fu, 0x9b05688cu, 0x1f83d9abu, 0x5be0cd19u
    };
    gadpp_memcpy(s->h, iv, sizeof iv);
    s->bytes = 0;
    s->fill = 0;
}

void gadpp_sha256_update(gadpp_sha256 *s, const void *data, size_t len)
{
    const uint8_t *p = data;
    if (len == 0)
        return;     /* also keeps a NULL data pointer away from memcpy */
    s->bytes += len;
    if (s->fill > 0) {
        size_t take = GADPP_SHA256_BLOCK - s->fill;
        if (take > len)
            take = len;
        gadpp_memcpy(s->block + s->fill, p, take);
        s->fill += (uint32_t)take;
        p += take;
        len -= take;
        if (s->fill < GADPP_SHA256_BLOCK)
            return;
        compress(s->h, s->block);
        s->fill = 0;
    }
    while (len >= GADPP_SHA256_BLOCK) {
        compress(s->h, p);
        p += GADPP_SHA256_BLOCK;
        len -= GADPP_SHA256_BLOCK;
    }
    if (len > 0) {
        gadpp_memcpy(s->block, p, len);
        s->fill = (uint32_t)len;
    }
}

void gadpp_sha256_final(gadpp_sha256 *s, uint8_t out[GADPP_SHA256_LEN])
{
    uint64_t bits = s->bytes * 8u;
    unsigned i;
    s->block[s->fill++] = 0x80;
    if (s->fill > GADPP_SHA256_BLOCK - 8) {
        gadpp_memset(s->block + s->fill, 0, GADPP_SHA256_BLOCK - s->fill);
        compress(s->h, s->block);
        s->fill = 0;
    }
    gadpp_memset(s->block + s->fill, 0, GADPP_SHA256_BLOCK - 8 - s->fill);
    store_be32(s->block + 56, (uint32_t)(bits >> 32));
    store_be32(s->block + 60, (uint32_t)bits);
    compress(s->h, s->block);
    for (i = 0; i < 8; i++)
        store_be32(out + 4 * i, s->h[i]);
}

int gadpp_auth_key_init(gadpp_auth_key *k, const uint8_t *key, size_t len)
{
    uint8_t pad[GADPP_SHA256_BLOCK];
    unsigned i;
    if (!k)
        return GADPP_ERR_INVAL;
    k->ready = 0;
    if (!key || len == 0)
        return GADPP_ERR_INVAL;
    gadpp_memset(pad, 0, sizeof pad);
    if (len > GADPP_SHA256_BLOCK) {
        gadpp_sha256 t;
        gadpp_sha256_init(&t);
        gadpp_sha256_update(&t, key, len);
        gadpp_sha256_final(&t, pad);    /* K' = H(K), zero-padded */
    } else {
        gadpp_memcpy(pad, key, len);
    }
    for (i = 0; i < GADPP_SHA256_BLOCK; i++)
        pad[i] ^= 0x36;
    gadpp_sha256_init(&k->inner);
    gadpp_sha256_update(&k->inner, pad, sizeof pad);
    for (i = 0; i < GADPP_SHA256_BLOCK; i++)
        pad[i] ^= 0x36 ^ 0x5c;
    gadpp_sha256_init(&k->outer);
    gadpp_sha256_update(&k->outer, pad, sizeof pad);
    gadpp_memset(pad, 0, sizeof pad);
    k->ready = 1;
    return 0;
}

/* HMAC over up to three pieces, so that a message's mac field can be fed
 * as zeros without copying the message. */
static void hmac3(const gadpp_auth_key *k, const uint8_t *a, size_t na, const uint8_t *b, size_t nb,
                  const uint8_t *c, size_t nc, uint8_t out[GADPP_SHA256_LEN])
{
    gadpp_sha256 s = k->inner;
    uint8_t inner[GADPP_SHA256_LEN];
    gadpp_sha256_update(&s, a, na);
    gadpp_sha256_update(&s, b, nb);
    gadpp_sha256_update(&s, c, nc);
    gadpp_sha256_final(&s, inner);
    s = k->outer;
    gadpp_sha256_update(&s, inner, sizeof inner);
    gadpp_sha256_final(&s, out);
}

int gadpp_hmac_sha256(const gadpp_auth_key *k, const void *msg, size_t len,
                      uint8_t out[GADPP_SHA256_LEN])
{
    if (!k || !k->ready || !out || (!msg && len > 0))
        return GADPP_ERR_INVAL;
    hmac3(k, msg, len, NULL, 0, NULL, 0, out);
    return 0;
}

int gadpp_auth_mac(const gadpp_auth_key *k, const uint8_t *msg, size_t len,
                   uint8_t mac[GADPP_AUTH_MAC_LEN])
{
    static const uint8_t zeros[GADPP_AUTH_MAC_LEN] = {0};
    uint8_t full[GADPP_SHA256_LEN];
    if (!k || !k->ready || !msg || !mac || len < GADPP_AUTH_MIN_MSG)
        return GADPP_ERR_INVAL;
    hmac3(k, msg, GADPP_AUTH_MAC_OFFSET, zeros, sizeof zeros, msg + GADPP_AUTH_MIN_MSG,
          len - GADPP_AUTH_MIN_MSG, full);
    gadpp_memcpy(mac, full, GADPP_AUTH_MAC_LEN);
    return 0;
}

int gadpp_auth_sign(const gadpp_auth_key *k, uint8_t *msg, size_t len)
{
    uint8_t mac[GADPP_AUTH_MAC_LEN];
    int rc = gadpp_auth_mac(k, msg, len, mac);
    if (rc != 0)
        return rc;
    gadpp_memcpy(msg + GADPP_AUTH_MAC_OFFSET, mac, sizeof mac);
    return 0;
}

int gadpp_auth_equal(const uint8_t *a, const uint8_t *b, size_t n)
{
    /* Accumulate every difference; no early exit, no data-dependent branch.
     * volatile keeps the compiler from turning the loop into memcmp. */
    volatile uint8_t diff = 0;
    size_t i;
    for (i = 0; i < n; i++)
        diff |= (uint8_t)(a[i] ^ b[i]);
    return diff == 0;
}

int gadpp_auth_verify(const gadpp_auth_key *k, const uint8_t *msg, size_t len)
{
    uint8_t mac[GADPP_AUTH_MAC_LEN];
    int rc = gadpp_auth_mac(k, msg, len, mac);
    if (rc != 0)
        return rc;
    return gadpp_auth_equal(mac, msg + GADPP_AUTH_MAC_OFFSET, sizeof mac) ? 0 : GADPP_ERR_AUTH;
}
