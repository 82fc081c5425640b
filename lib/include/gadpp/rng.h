/*
 * rng.h - a deterministic random generator whose state the caller owns.
 *
 * xoshiro128** (Blackman and Vigna), seeded through splitmix32. It uses only
 * 32-bit integer operations, so it is fast on a Cortex-M and gives the same
 * sequence, bit for bit, on every platform. Never use rand() in the core.
 */
#ifndef GADPP_RNG_H
#define GADPP_RNG_H

#include <stdint.h>
#include "real.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gadpp_rng {
    uint32_t s[4];
} gadpp_rng;

/// Seeds the generator; every seed (0 included) gives a valid, distinct state.
void gadpp_rng_seed(gadpp_rng *rng, uint32_t seed);

/// Next 32 uniformly distributed bits.
uint32_t gadpp_rng_next(gadpp_rng *rng);

/// Uniform integer in [0, n) without modulo bias; n must be >= 1 (returns 0 for n <= 1).
uint32_t gadpp_rng_below(gadpp_rng *rng, uint32_t n);

/// Uniform real in [0, 1): 24 random bits, so the value is exact in float and double.
gadpp_real gadpp_rng_uniform(gadpp_rng *rng);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_RNG_H */
