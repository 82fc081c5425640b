/* impair.c - see impair.h. */
#include "impair.h"

#include <math.h>
#include <stdio.h>

static int bad(char *err, size_t errlen, const char *what, double v)
{
    snprintf(err, errlen, "%s %g is out of range", what, v);
    return -1;
}

int soak_impair_init(soak_impair *im, const soak_impair_config *cfg, char *err, size_t errlen)
{
    /* The comparisons are written so that NaN fails every one of them. */
    if (!(cfg->loss >= 0.0 && cfg->loss <= 1.0))
        return bad(err, errlen, "loss probability", cfg->loss);
    if (!(cfg->duplicate >= 0.0 && cfg->duplicate <= 1.0))
        return bad(err, errlen, "duplicate probability", cfg->duplicate);
    if (!(cfg->delay_ms >= 0.0 && cfg->delay_ms <= 10000.0))
        return bad(err, errlen, "delay (ms, 0..10000)", cfg->delay_ms);
    if (!(cfg->jitter_ms >= 0.0 && cfg->jitter_ms <= cfg->delay_ms)) {
        snprintf(err, errlen, "jitter %g ms must lie in [0, delay %g ms]", cfg->jitter_ms,
                 cfg->delay_ms);
        return -1;
    }
    im->cfg = *cfg;
    im->s = cfg->seed ? cfg->seed : 1;
    im->packets = im->dropped = im->duplicated = im->delayed = 0;
    im->delay_sum_ms = 0.0;
    return 0;
}

double soak_impair_uniform(soak_impair *im)
{
    uint64_t x = im->s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    im->s = x;
    /* The top 53 bits of xorshift64*, scaled into [0, 1). */
    return (double)((x * 0x2545F4914F6CDD1DULL) >> 11) * (1.0 / 9007199254740992.0);
}

static int64_t one_delay(soak_impair *im)
{
    double ms = im->cfg.delay_ms;
    if (im->cfg.jitter_ms > 0.0)
        ms += (2.0 * soak_impair_uniform(im) - 1.0) * im->cfg.jitter_ms;
    if (ms < 0.0)
        ms = 0.0;
    im->delay_sum_ms += ms;
    im->delayed++;
    return (int64_t)llround(ms * 1000.0);
}

soak_impair_fate soak_impair_next(soak_impair *im)
{
    soak_impair_fate f = {0, {0, 0}};
    im->packets++;
    if (im->cfg.loss > 0.0 && soak_impair_uniform(im) < im->cfg.loss) {
        im->dropped++;
        return f;
    }
    f.copies = 1;
    f.after_us[0] = one_delay(im);
    if (im->cfg.duplicate > 0.0 && soak_impair_uniform(im) < im->cfg.duplicate) {
        f.copies = 2;
        f.after_us[1] = one_delay(im);
        im->duplicated++;
    }
    return f;
}
