/*
 * rng.c - xoshiro128** seeded by splitmix32.
 *
 * xoshiro128** 1.1 (D. Blackman, S. Vigna, public domain reference code):
 * 128 bits of state, period 2^128 - 1, 32-bit operations only.
 */
#include <gadpp/rng.h>
#include "util.h"

static uint32_t rotl32(uint32_t x, int k)
{
    return (x << k) | (x >> (32 - k));
}

/* splitmix32 (Steele, Lea, Flood): spreads one 32-bit seed over the state,
 * and never yields the all-zero state from which xoshiro cannot leave. */
static uint32_t splitmix32(uint32_t *x)
{
    uint32_t z = (*x += 0x9e3779b9u);
    z = (z ^ (z >> 16)) * 0x85ebca6bu;
    z = (z ^ (z >> 13)) * 0xc2b2ae35u;
    return z ^ (z >> 16);
}

void gadpp_rng_seed(gadpp_rng *rng, uint32_t seed)
{
    uint32_t x = seed;
    int i;
    for (i = 0; i < 4; i++)
        rng->s[i] = splitmix32(&x);
    if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0)
        rng->s[0] = 1; /* unreachable for splitmix32, kept as a guard */
}

uint32_t gadpp_rng_next(gadpp_rng *rng)
{
    uint32_t *s = rng->s;
    uint32_t result = rotl32(s[1] * 5u, 7) * 9u;
    uint32_t t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl32(s[3], 11);
    return result;
}

uint32_t gadpp_rng_below(gadpp_rng *rng, uint32_t n)
{
    uint32_t limit, x;
    if (n <= 1)
        return 0;
    /* Reject the top sliver so every residue is equally likely (Lemire's
     * threshold: 2^32 mod n values are rejected). */
    limit = (uint32_t)(0u - n) % n;
    do {
        x = gadpp_rng_next(rng);
    } while (x < limit);
    return x % n;
}

gadpp_real gadpp_rng_uniform(gadpp_rng *rng)
{
    /* 24 bits fit a float's significand exactly: the value is the same in
     * the float and the double build, and never rounds up to 1. */
    return (gadpp_real)(gadpp_rng_next(rng) >> 8) * (GADPP_REAL(1.0) / GADPP_REAL(16777216.0));
}
