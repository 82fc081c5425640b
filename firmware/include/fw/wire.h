/*
 * wire.h - the firmware's side of msgs/gadpp.lcm: encoding with the code
 * lcm-gen generates, and decoding into static storage.
 *
 * Decoding: lcm-gen's top-level _decode mallocs every variable-length array,
 * which the firmware may not do. So wire.c checks the type hash itself,
 * then runs the generated per-field decoders that allocate nothing
 * (__gadpp_header_t_decode_array, __gadpp_detection_t_decode_array, ...),
 * after bounding each count against the caller's array. The bytes are
 * therefore read by the same generated code the other processes use.
 * A message must be consumed exactly: trailing bytes are malformed too.
 *
 * Reentrant: no state outside the arguments (the generated hash caches
 * are computed once and idempotent).
 */
#ifndef FW_WIRE_H
#define FW_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include "gadpp_report_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_alert_t.h"
#include "track.h"

/// Why a message was refused (negative, distinct from gadpp_error codes).
typedef enum fw_wire_status {
    FW_WIRE_OK = 0,
    FW_WIRE_MALFORMED = -20,    ///< wrong type hash, truncated, trailing bytes, bad count
    FW_WIRE_VERSION = -21,      ///< header.version is not one this firmware knows
    FW_WIRE_INVALID = -22,      ///< decodes, but a value is out of range (NaN, bad sender)
    FW_WIRE_NOSPC = -23         ///< encoding: the buffer is too small
} fw_wire_status;

#ifndef FW_DET_MAX
#define FW_DET_MAX 16           ///< detections per report
#endif

/// Header fields the firmware fills in on sending.
typedef struct fw_wire_hdr {
    int32_t sender;
    int64_t seq;
    int64_t utime;
    int64_t boot_id;
} fw_wire_hdr;

/// Decodes a report_t into *r, its detections into dets[0..cap). r->detections
/// points into dets afterwards. Returns FW_WIRE_OK, MALFORMED (also when
/// n_detections > cap or < 0), VERSION, or INVALID (sender not a node id,
/// node_id != sender, non-finite or negative values).
int fw_wire_decode_report(const uint8_t *buf, size_t len, gadpp_report_t *r,
                          gadpp_detection_t *dets, int cap);

/// Decodes a heartbeat_t. Same statuses as fw_wire_decode_report; INVALID also
/// for an unknown role or a negative term.
int fw_wire_decode_heartbeat(const uint8_t *buf, size_t len, gadpp_heartbeat_t *h);

/// Encodes a report; returns the length, or FW_WIRE_NOSPC / FW_WIRE_INVALID
/// (n > FW_DET_MAX).
int fw_wire_encode_report(uint8_t *buf, size_t cap, const fw_wire_hdr *h, int32_t cluster,
                          int64_t sense_utime, const gadpp_detection_t *dets, int n);

/// Encodes a heartbeat; returns the length or FW_WIRE_NOSPC.
int fw_wire_encode_heartbeat(uint8_t *buf, size_t cap, const fw_wire_hdr *h, int32_t cluster,
                             int8_t role, int32_t head_id, gadpp_real x, gadpp_real y,
                             int64_t head_term);

/// Encodes an alert of n events, using scratch[0..n) (the caller's static
/// storage for the generated structs). Returns the length, FW_WIRE_NOSPC, or
/// FW_WIRE_INVALID (n < 0 or > FW_TRACK_MAX).
int fw_wire_encode_alert(uint8_t *buf, size_t cap, const fw_wire_hdr *h, int32_t cluster,
                         int32_t head_id, int64_t head_term, int snapshot,
                         const fw_event *ev, int n, gadpp_track_event_t *scratch);

#endif /* FW_WIRE_H */
