/*
 * keysched.h - key rotation: two key epochs valid at once for a short
 * overlap, and which of them signs and which are accepted at a given time.
 *
 * A rotation replaces every key of a deployment (kdf.h: a fresh master per
 * epoch, so the keys of epoch e say nothing about those of e + 1). To do it
 * during a run without refusing genuine traffic, it goes in three steps on
 * the deployment's shared clock:
 *
 *   t < accept_from                 old epoch signs; only the old is accepted
 *   accept_from <= t < sign_from    old signs; old and new are accepted
 *   sign_from <= t < old_until      new signs; new and old are accepted
 *   old_until <= t                  new signs; only the new is accepted
 *
 * Every receiver installs the new keys before sign_from (from then on a
 * sender may use them), and keeps the old ones until old_until (a message
 * signed just before sign_from may still be in flight, and a sender's clock
 * may lag). The operator's schedule must leave time for each process to
 * install its keys between accept_from and sign_from.
 *
 * The wire carries no key id (header_t has none, and adding one would move
 * GADPP_AUTH_MAC_OFFSET and the Cortex-M4F firmware). A receiver tries the
 * key senders are expected to use now, then, only during the overlap, the
 * other one: a genuine message costs one MAC, a failing one at most two.
 * The MAC budgets before the MAC (ratelimit.h) are counted per message, so a
 * flood during an overlap costs at most twice the MACs it costs otherwise.
 *
 * Portable C99, no heap, no I/O. Reentrant: functions touch only their
 * arguments.
 */
#ifndef GADPP_KEYSCHED_H
#define GADPP_KEYSCHED_H

#include <stddef.h>
#include <stdint.h>
#include <gadpp/auth.h>

#ifdef __cplusplus
extern "C" {
#endif

/// One rotation's times, microseconds of the deployment's shared clock
/// (the simulation clock in a run, gadpp_host/simclock.h).
typedef struct gadpp_key_schedule {
    int64_t accept_from_us;     ///< the new epoch is accepted from here
    int64_t sign_from_us;       ///< senders sign with the new epoch from here
    int64_t old_until_us;       ///< the old epoch is refused from here
} gadpp_key_schedule;

/// The two epochs of a rotation, as slots.
enum { GADPP_KEYSCHED_OLD = 0, GADPP_KEYSCHED_NEW = 1 };

/// Returns 0 when accept_from <= sign_from <= old_until, else GADPP_ERR_INVAL
/// (also for NULL). A schedule that breaks this order would leave a moment
/// when senders sign with a key no receiver accepts.
int gadpp_key_schedule_check(const gadpp_key_schedule *s);

/// The slot that signs at now_us: GADPP_KEYSCHED_NEW from sign_from on,
/// else GADPP_KEYSCHED_OLD. A NULL schedule (no rotation) always gives OLD.
int gadpp_key_schedule_signer(const gadpp_key_schedule *s, int64_t now_us);

/// 1 when `slot`'s MACs are accepted at now_us (the table above), else 0.
/// A NULL schedule accepts OLD only.
int gadpp_key_schedule_accepts(const gadpp_key_schedule *s, int slot, int64_t now_us);

/// Checks msg[0..len) (auth.h's gadpp_auth_verify) under the slot that
/// signs at now_us, then, if that fails and the other slot is accepted
/// too, under the other. A NULL key stands for a slot not held (no MAC is
/// computed for it); a NULL schedule means no rotation: old_key only.
/// *macs (may be NULL) gets the number of MACs computed, 0..2. Returns the
/// slot that matched (GADPP_KEYSCHED_OLD or _NEW), GADPP_ERR_AUTH when none
/// did, or GADPP_ERR_INVAL (a message too short to hold a header).
int gadpp_key_schedule_verify(const gadpp_key_schedule *s, int64_t now_us,
                              const gadpp_auth_key *old_key, const gadpp_auth_key *new_key,
                              const uint8_t *msg, size_t len, int *macs);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_KEYSCHED_H */
