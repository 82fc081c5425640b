/*
 * simclock.c - the shared simulation clock (see simclock.h).
 */
#include <gadpp_host/simclock.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

int64_t gadpp_wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

int64_t gadpp_mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Speed-ups outside this range are typing mistakes, not experiments: 1e-3
 * would make a 60 s run take 17 hours, 1e4 would outrun every process. */
#define SIMCLOCK_SPEEDUP_MIN 1e-3
#define SIMCLOCK_SPEEDUP_MAX 1e4

int gadpp_simclock_from_env(gadpp_simclock *c, char *err, int errlen)
{
    const char *e = getenv("GADPP_EPOCH_US");
    const char *s = getenv("GADPP_SPEEDUP");
    size_t elen = errlen > 0 ? (size_t)errlen : 0;

    c->epoch_us = gadpp_wall_us();
    c->speedup = 1.0;
    if (e && *e) {
        char *end;
        long long v;
        errno = 0;
        v = strtoll(e, &end, 10);
        if (end == e || *end != '\0' || errno == ERANGE || v < 0) {
            if (elen)
                snprintf(err, elen, "GADPP_EPOCH_US=\"%s\": expected wall-clock microseconds, "
                         "a non-negative integer", e);
            return -1;
        }
        c->epoch_us = (int64_t)v;
    }
    if (s && *s) {
        char *end;
        double v;
        errno = 0;
        v = strtod(s, &end);
        if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v) ||
            v < SIMCLOCK_SPEEDUP_MIN || v > SIMCLOCK_SPEEDUP_MAX) {
            if (elen)
                snprintf(err, elen, "GADPP_SPEEDUP=\"%s\": expected a number in [%g, %g]",
                         s, SIMCLOCK_SPEEDUP_MIN, SIMCLOCK_SPEEDUP_MAX);
            return -1;
        }
        c->speedup = v;
    }
    return 0;
}

int64_t gadpp_simclock_now_us(const gadpp_simclock *c)
{
    double d = (double)(gadpp_wall_us() - c->epoch_us);
    return (int64_t)llround(d * c->speedup);
}

int64_t gadpp_simclock_wall_for(const gadpp_simclock *c, int64_t sim_us)
{
    double sp = c->speedup > 0 ? c->speedup : 1.0;
    return (int64_t)llround((double)sim_us / sp);
}
