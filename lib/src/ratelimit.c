/*
 * ratelimit.c - token buckets per sender (ratelimit.h).
 */
#include <gadpp/ratelimit.h>

#include <stddef.h>

#include <gadpp/error.h>

#define MICRO 1000000

int gadpp_ratelimit_init(gadpp_ratelimit *r, gadpp_rate_bucket *slots, int capacity,
                         int64_t rate_per_s, int64_t burst)
{
    if (!r || !slots || capacity < 1 || rate_per_s < 1 || rate_per_s > MICRO || burst < 1 ||
        burst > MICRO)
        return GADPP_ERR_INVAL;
    r->slots = slots;
    r->capacity = capacity;
    r->n = 0;
    r->overflow.sender = 0;
    r->overflow.tokens = 0;
    r->overflow.last_us = 0;
    r->overflow_used = 0;
    r->rate_per_s = rate_per_s;
    r->burst = burst;
    r->allowed = r->limited = 0;
    return GADPP_OK;
}

static void fill(gadpp_rate_bucket *b, int32_t sender, int64_t full, int64_t now_us)
{
    b->sender = sender;
    b->tokens = full;
    b->last_us = now_us;
}

int gadpp_ratelimit_take(gadpp_ratelimit *r, int32_t sender, int64_t now_us)
{
    const int64_t full = r->burst * MICRO;
    gadpp_rate_bucket *b = NULL;
    int i;
    for (i = 0; i < r->n; i++)
        if (r->slots[i].sender == sender) {
            b = &r->slots[i];
            break;
        }
    if (!b && r->n < r->capacity) {
        b = &r->slots[r->n++];
        fill(b, sender, full, now_us);
    } else if (!b) {
        b = &r->overflow;
        if (!r->overflow_used) {
            r->overflow_used = 1;
            fill(b, sender, full, now_us);
        }
    }
    if (now_us > b->last_us) {
        /* Compare before multiplying: a long silence (or a clock jump)
         * must fill the bucket, not overflow the product. */
        int64_t elapsed = now_us - b->last_us;
        int64_t missing = full - b->tokens;
        if (elapsed >= missing / r->rate_per_s + 1)
            b->tokens = full;
        else
            b->tokens += elapsed * r->rate_per_s;
        if (b->tokens > full)
            b->tokens = full;
        b->last_us = now_us;
    }
    /* A clock going backwards refills nothing and leaves last_us alone, so
     * going forwards again does not count the same time twice. */
    if (b->tokens >= MICRO) {
        b->tokens -= MICRO;
        r->allowed++;
        return 1;
    }
    r->limited++;
    return 0;
}
