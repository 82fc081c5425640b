/*
 * ratelimit.h - token buckets per sender, to bound what a flood costs a
 * receiver (SECURITY.md, threat 5).
 *
 * A receiver keeps gadpp_ratelimit objects per channel and asks them for
 * every message that decoded. Two uses, two sizes:
 *  - before the MAC is checked, a MAC budget per claimed sender: a message
 *    over it is dropped without the MAC computation, so that a flood of
 *    forgeries beyond it costs a table lookup each. Because the sender id
 *    is not yet authentic, a flood in a sender's name spends that sender's
 *    budget; sized far above the normal rate (250 times in the processes),
 *    it takes a flood beyond that to silence the sender, as a jammer could;
 *  - after the MAC, a rate budget per authentic sender, a few times its
 *    normal rate: a sender flooding under its own key (a captured node) is
 *    stopped there, before its messages reach anything, and silences only
 *    itself.
 * Nothing a forgery does reaches a replay window.
 *
 * The table is bounded (the caller's storage, no heap): senders beyond its
 * capacity share one overflow bucket, so an attacker cycling through sender
 * ids gets one budget in all, not one per id.
 *
 * Time is the caller's clock in microseconds (the simulation clock in the
 * processes, so that budgets scale with the speed-up as the normal rates
 * do); a clock going backwards refills nothing.
 *
 * Portable C99, no heap, no I/O. Not reentrant per object.
 */
#ifndef GADPP_RATELIMIT_H
#define GADPP_RATELIMIT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// One sender's bucket.
typedef struct gadpp_rate_bucket {
    int32_t sender;
    int64_t tokens;     ///< millionths of a message
    int64_t last_us;    ///< when tokens were last refilled
} gadpp_rate_bucket;

typedef struct gadpp_ratelimit {
    gadpp_rate_bucket *slots;   ///< the caller's storage, `capacity` buckets
    int capacity;
    int n;
    gadpp_rate_bucket overflow; ///< shared by senders beyond the capacity
    int overflow_used;
    int64_t rate_per_s;         ///< messages a second, refilled
    int64_t burst;              ///< bucket size, messages
    long allowed, limited;      ///< counters
} gadpp_ratelimit;

/// Sets up a limiter over `slots` (capacity >= 1), every bucket empty of
/// senders. 1 <= rate_per_s <= 1000000 and 1 <= burst <= 1000000.
/// Returns GADPP_OK, or GADPP_ERR_INVAL (r unchanged).
int gadpp_ratelimit_init(gadpp_ratelimit *r, gadpp_rate_bucket *slots, int capacity,
                         int64_t rate_per_s, int64_t burst);

/// Takes one message of `sender` at `now_us`: 1 when within its budget
/// (counted as allowed), 0 when over it (counted as limited). A sender
/// seen first starts with a full bucket.
int gadpp_ratelimit_take(gadpp_ratelimit *r, int32_t sender, int64_t now_us);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_RATELIMIT_H */
