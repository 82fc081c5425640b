/*
 * fuzz_msg_wire.c - the wire pre-check (gadpp_msgs/msg_wire.h) against
 * lcm-gen's own decoders, on every type at once: each input is judged as a
 * message of each of the thirteen types of msgs/gadpp.lcm.
 *
 * Properties, for every type:
 *  - passes => the generated _decode succeeds, consumes exactly the input,
 *    _encoded_size agrees, and encoding again gives back the same bytes
 *    (what every receiver relies on when it decodes after the check);
 *  - fails for the fingerprint or a truncation => _decode fails too, and
 *    fails for trailing bytes => _decode consumes exactly the one message
 *    the check found (so the check is not stricter than LCM's layout; a
 *    negative or over-limit count is the check's policy, and exactly what
 *    the decoder must not see, so those are not decoded);
 *  - at most one type passes (the fingerprints differ).
 * The decoders are the fuzz_alloc.h copies: what a failed decode leaks is
 * freed, so leak detection stays on.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_msgs/msg_wire.h>

#include "fuzz_alloc.h"
#include "fuzz_records.h"
#undef malloc

#include "gadpp_alert_t.h"
#include "gadpp_detection_t.h"
#include "gadpp_ground_truth_t.h"
#include "gadpp_header_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_obstacle_t.h"
#include "gadpp_path_t.h"
#include "gadpp_report_t.h"
#include "gadpp_robot_state_t.h"
#include "gadpp_scan_t.h"
#include "gadpp_track_event_t.h"
#include "gadpp_track_t.h"
#include "gadpp_tracks_t.h"

static uint8_t out[1 << 20];

/* Decodes `size` bytes as T. Returns what _decode returned; when it
 * succeeded, checks that _encoded_size and _encode give back the first
 * `want` input bytes exactly, then cleans up. */
#define ROUND_TRIP(T, data, size, want)                                                     \
    do {                                                                                    \
        T m_;                                                                               \
        memset(&m_, 0, sizeof m_);                                                          \
        fz_alloc_forget();                                                                  \
        r = T##_decode(data, 0, (int)(size), &m_);                                          \
        if (r < 0) {                                                                        \
            fz_alloc_release();                                                             \
            break;                                                                          \
        }                                                                                   \
        fz_alloc_forget();                                                                  \
        if (r == (want)) {                                                                  \
            int es_ = T##_encoded_size(&m_);                                                \
            int en_ = T##_encode(out, 0, (int)sizeof out, &m_);                             \
            FZ_CHECK(es_ == r, #T ": encoded_size %d, decoded %d", es_, r);                 \
            FZ_CHECK(en_ == r, #T ": re-encoded %d bytes, decoded %d", en_, r);             \
            FZ_CHECK(memcmp(out, data, (size_t)r) == 0, #T ": re-encoding differs");        \
        }                                                                                   \
        T##_decode_cleanup(&m_);                                                            \
    } while (0)

static int round_trip(gadpp_msg_type t, const uint8_t *data, size_t size, int want)
{
    int r = -1;
    switch (t) {
    case GADPP_MSG_HEADER: ROUND_TRIP(gadpp_header_t, data, size, want); break;
    case GADPP_MSG_OBSTACLE: ROUND_TRIP(gadpp_obstacle_t, data, size, want); break;
    case GADPP_MSG_GROUND_TRUTH: ROUND_TRIP(gadpp_ground_truth_t, data, size, want); break;
    case GADPP_MSG_DETECTION: ROUND_TRIP(gadpp_detection_t, data, size, want); break;
    case GADPP_MSG_REPORT: ROUND_TRIP(gadpp_report_t, data, size, want); break;
    case GADPP_MSG_HEARTBEAT: ROUND_TRIP(gadpp_heartbeat_t, data, size, want); break;
    case GADPP_MSG_TRACK_EVENT: ROUND_TRIP(gadpp_track_event_t, data, size, want); break;
    case GADPP_MSG_ALERT: ROUND_TRIP(gadpp_alert_t, data, size, want); break;
    case GADPP_MSG_ROBOT_STATE: ROUND_TRIP(gadpp_robot_state_t, data, size, want); break;
    case GADPP_MSG_PATH: ROUND_TRIP(gadpp_path_t, data, size, want); break;
    case GADPP_MSG_SCAN: ROUND_TRIP(gadpp_scan_t, data, size, want); break;
    case GADPP_MSG_TRACK: ROUND_TRIP(gadpp_track_t, data, size, want); break;
    case GADPP_MSG_TRACKS: ROUND_TRIP(gadpp_tracks_t, data, size, want); break;
    default: break;
    }
    return r;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int passed = 0;
    if (size > (1u << 20))
        return 0;
    for (int t = 0; t < GADPP_MSG_N_TYPES; t++) {
        const char *name = gadpp_msg_type_name((gadpp_msg_type)t);
        gadpp_wire_why why;
        int ok = gadpp_msg_wire_check((gadpp_msg_type)t, data, size, &why), r;
        FZ_CHECK(ok == gadpp_msg_wire_ok((gadpp_msg_type)t, data, size), "%s: check and ok differ",
                 name);
        FZ_CHECK(ok == (why.fault == GADPP_WIRE_OK), "%s: %d with fault %d", name, ok, why.fault);
        if (ok) {
            passed++;
            r = round_trip((gadpp_msg_type)t, data, size, (int)size);
            FZ_CHECK(r == (int)size, "%s passed the check, decode gave %d of %zu", name, r, size);
            continue;
        }
        FZ_CHECK(why.offset <= size, "%s: fault at byte %zu of %zu", name, why.offset, size);
        switch (why.fault) {
        case GADPP_WIRE_HASH:
        case GADPP_WIRE_TRUNCATED:
            r = round_trip((gadpp_msg_type)t, data, size, -1);
            FZ_CHECK(r < 0, "%s: check says %s, decode consumed %d of %zu", name, why.text, r,
                     size);
            break;
        case GADPP_WIRE_TRAILING:
            r = round_trip((gadpp_msg_type)t, data, size, (int)why.offset);
            FZ_CHECK(r == (int)why.offset, "%s: check says %s, decode consumed %d", name,
                     why.text, r);
            break;
        default:
            break;
        }
    }
    FZ_CHECK(passed <= 1, "%d types passed the check", passed);
    return 0;
}
