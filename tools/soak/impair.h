/*
 * impair.h - what gadpp-netem does to each packet: the loss, delay, jitter
 * and duplication of Linux's netem qdisc, decided in user space.
 *
 * The kernel of the test machines has no sch_netem (nor tc's gact action),
 * so gadpp-netem takes the packets of an NFQUEUE rule instead and this
 * module decides their fate: dropped, or released after delay +/- jitter
 * (uniform, as netem without a distribution table), and possibly repeated
 * once more at its own independent delay. Releasing each packet at its own
 * time reorders them exactly when netem would.
 *
 * Pure logic, no I/O: the random state lives in the struct, so one seed
 * gives one sequence of decisions. Not thread-safe per instance.
 */
#ifndef SOAK_IMPAIR_H
#define SOAK_IMPAIR_H

#include <stddef.h>
#include <stdint.h>

typedef struct soak_impair_config {
    double loss;        ///< probability in [0, 1] that a packet is dropped
    double duplicate;   ///< probability in [0, 1] that a kept packet is sent twice
    double delay_ms;    ///< mean added delay, milliseconds, >= 0
    double jitter_ms;   ///< half-width of the uniform delay spread, ms, 0 <= jitter <= delay
    uint64_t seed;      ///< 0 takes 1 (the generator needs a non-zero state)
} soak_impair_config;

typedef struct soak_impair {
    soak_impair_config cfg;
    uint64_t s;         ///< xorshift64* state
    /* counters since init */
    long packets, dropped, duplicated;
    double delay_sum_ms;    ///< over every released copy
    long delayed;           ///< copies released (originals kept + duplicates)
} soak_impair;

/// One packet's fate: how many copies go out (0 dropped, 1, or 2 with a
/// duplicate) and after how long each, in microseconds from arrival.
typedef struct soak_impair_fate {
    int copies;
    int64_t after_us[2];
} soak_impair_fate;

/// Checks cfg and starts the generator. Returns 0, or -1 with err naming
/// the bad field (NaN, out of range, jitter larger than the delay).
int soak_impair_init(soak_impair *im, const soak_impair_config *cfg, char *err, size_t errlen);

/// Decides the next packet's fate and counts it.
soak_impair_fate soak_impair_next(soak_impair *im);

/// A uniform double in [0, 1) from the instance's generator.
double soak_impair_uniform(soak_impair *im);

#endif /* SOAK_IMPAIR_H */
