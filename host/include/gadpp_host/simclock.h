/*
 * simclock.h - the simulation clock every process of a run shares.
 *
 * sim_us = (CLOCK_REALTIME_us - epoch_us) * speedup. The launcher picks one
 * epoch and one speed-up and passes both to every process (--epoch-us,
 * --speedup, or GADPP_EPOCH_US / GADPP_SPEEDUP in the environment), so
 * processes in different network namespaces still agree on time.
 */
#ifndef GADPP_HOST_SIMCLOCK_H
#define GADPP_HOST_SIMCLOCK_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gadpp_simclock {
    int64_t epoch_us;   ///< wall-clock microseconds at sim time 0
    double speedup;     ///< sim seconds per wall second, > 0
} gadpp_simclock;

/// Initialises from the environment (GADPP_EPOCH_US, GADPP_SPEEDUP); an
/// unset epoch means "now", an unset speed-up means 1. Returns 0, or -1 when
/// a variable is set but malformed (message in err).
int gadpp_simclock_from_env(gadpp_simclock *c, char *err, int errlen);

/// Wall-clock microseconds (CLOCK_REALTIME).
int64_t gadpp_wall_us(void);

/// Monotonic microseconds, for measuring durations inside one process.
int64_t gadpp_mono_us(void);

/// Current simulation time in microseconds.
int64_t gadpp_simclock_now_us(const gadpp_simclock *c);

/// Wall-clock microseconds to wait for `sim_us` of simulation time.
int64_t gadpp_simclock_wall_for(const gadpp_simclock *c, int64_t sim_us);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_SIMCLOCK_H */
