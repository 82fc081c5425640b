/*
 * msg_wire.h - is this buffer exactly one well-formed GADPP message?
 *
 * LCM 1.3.1's generated C decoders (build/gen/gadpp_*_t.c) are not safe on
 * bytes from the network: _decode mallocs each array from the count it has
 * just read before checking that the buffer holds that much, leaks what it
 * allocated when it then meets a truncated message, and for path_t computes
 * 8 * n_points in int, which overflows. Every host process and tool runs
 * this check on the bytes first and hands the decoder only buffers that
 * pass it; then _decode cannot fail, allocates at most what the buffer
 * holds, and consumes exactly `len` bytes.
 *
 * The check walks the LCM wire layout of the type in msgs/gadpp.lcm: the
 * 8-byte type fingerprint (compared with the generated __gadpp_X_t_get_hash(),
 * never a copied constant), then every field big-endian in declaration
 * order, nested structs without a fingerprint, arrays sized by the count
 * field read before them. A buffer passes only when the fingerprint is the
 * type's, every count lies in 0..its limit below, and the fields end exactly
 * at `len`. gadpp.lcm declares no string field; should one be added, a
 * string is an int32 length (NUL included) and that many bytes ending in NUL,
 * and this walker must learn it (tests/unit/test_msg_wire.c refuses a type
 * it does not know).
 *
 * The counts' limits are the protocol's: no GADPP part sends more, and each
 * is at least what any receiver accepts, so a receiver's own tighter rule
 * (bs_msgs.h's BS_MAX_VERTICES, say) still reports its own reason.
 *
 * Host code, no heap, no I/O; reentrant (no state beyond the generated
 * code's cached fingerprints, which are idempotent).
 */
#ifndef GADPP_HOST_MSG_WIRE_H
#define GADPP_HOST_MSG_WIRE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// obstacle_t.n_vertices: polygon corners (the scenario format allows 16).
#define GADPP_MSG_MAX_VERTICES 64
/// ground_truth_t.n_obstacles: obstacles the world reports at once.
#define GADPP_MSG_MAX_OBSTACLES 1024
/// report_t.n_detections: one node's detections in one sensing period.
#define GADPP_MSG_MAX_DETECTIONS 256
/// alert_t.n_events: track events in one alert.
#define GADPP_MSG_MAX_EVENTS 1024
/// path_t.n_alerts: cluster heads a plan names the newest alert of.
#define GADPP_MSG_MAX_ALERTS 1024
/// path_t.n_ctrl: control points of the composite Bezier curve.
#define GADPP_MSG_MAX_CTRL 8192
/// path_t.n_points: polyline points (the robot and base station's limit).
#define GADPP_MSG_MAX_POINTS 8192
/// scan_t.n_ranges: beams of one sweep (a 0.25 degree lidar has 1440).
#define GADPP_MSG_MAX_BEAMS 4096
/// tracks_t.n_tracks: movers one tracker reports at once.
#define GADPP_MSG_MAX_TRACKS 1024

/// Every struct of msgs/gadpp.lcm, nested ones included (each can be
/// encoded on its own, with its own fingerprint).
typedef enum gadpp_msg_type {
    GADPP_MSG_HEADER = 0,
    GADPP_MSG_OBSTACLE,
    GADPP_MSG_GROUND_TRUTH,
    GADPP_MSG_DETECTION,
    GADPP_MSG_REPORT,
    GADPP_MSG_HEARTBEAT,
    GADPP_MSG_TRACK_EVENT,
    GADPP_MSG_ALERT,
    GADPP_MSG_ROBOT_STATE,
    GADPP_MSG_PATH,
    GADPP_MSG_SCAN,
    GADPP_MSG_TRACK,
    GADPP_MSG_TRACKS,
    GADPP_MSG_N_TYPES
} gadpp_msg_type;

/// Why a buffer failed; GADPP_WIRE_OK when it passed.
typedef enum gadpp_wire_fault {
    GADPP_WIRE_OK = 0,
    GADPP_WIRE_ARGS,        ///< NULL buffer, or a type outside gadpp_msg_type
    GADPP_WIRE_TOO_LONG,    ///< len above INT_MAX (LCM's decoders take an int)
    GADPP_WIRE_HASH,        ///< shorter than 8 bytes, or another type's fingerprint
    GADPP_WIRE_TRUNCATED,   ///< a field runs past len
    GADPP_WIRE_NEGATIVE,    ///< a count below zero
    GADPP_WIRE_COUNT,       ///< a count above its GADPP_MSG_MAX_* limit
    GADPP_WIRE_STRING,      ///< a string without its NUL (no such field today)
    GADPP_WIRE_TRAILING,    ///< bytes left after one complete message
    GADPP_WIRE_N_FAULTS
} gadpp_wire_fault;

/// What gadpp_msg_wire_check found; every field is set on every call.
typedef struct gadpp_wire_why {
    gadpp_wire_fault fault;
    const char *field;      ///< static "path_t.n_points" style name, "" when none
    size_t offset;          ///< byte of the buffer where the fault was found
    int64_t value;          ///< the count read, for NEGATIVE and COUNT; else 0
    char text[112];         ///< one line for a log, e.g. "path_t.n_points = 9000 at
                            ///< byte 102, limit 8192"; "" when OK
} gadpp_wire_why;

/// 1 when buf[0..len) is exactly one well-formed message of `type` (see
/// above), else 0. NULL buf gives 0. Reentrant; never reads outside
/// buf[0..len).
int gadpp_msg_wire_ok(gadpp_msg_type type, const void *buf, size_t len);

/// Same check; fills *why (when not NULL) with the reason. Returns 1 or 0
/// exactly as gadpp_msg_wire_ok.
int gadpp_msg_wire_check(gadpp_msg_type type, const void *buf, size_t len, gadpp_wire_why *why);

/// Static name of a type as in gadpp.lcm ("path_t"), "unknown" outside the enum.
const char *gadpp_msg_type_name(gadpp_msg_type type);

/// Static name of a fault ("truncated", "hash", ...), "unknown" outside the enum.
const char *gadpp_wire_fault_name(gadpp_wire_fault fault);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_MSG_WIRE_H */
