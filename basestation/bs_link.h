/*
 * bs_link.h - the serial link between the base station (host) and its
 * planner on a Cortex-M4F (basestation/m4/, on QEMU mps2-an386): one plan
 * request out, one reply back, each in one frame.
 *
 *   0x7E | tag (1) | length (4, little-endian) | payload | CRC-32 (4, LE)
 *
 * CRC-32 (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF) over tag,
 * length and payload. No byte stuffing: the length says where a frame ends;
 * a bad CRC or a length above the decoder's buffer makes it hunt for the
 * next 0x7E. Not firmware/src/frame.c's framing: a request carries a whole
 * field (tens of kilobytes, where the radio frames stop at FW_RADIO_MTU) and
 * CRC-16 is too weak for that; and basestation/ may not use firmware/.
 *
 * Every number goes byte by byte, little-endian; reals as their IEEE
 * float32 bit patterns, so the M4 plans on exactly the host's inputs and
 * the host gets exactly the M4's curve. The field's cells go run-length
 * coded (value, run of up to 65535). Plain C99 on the core only (no heap,
 * no I/O): the same file builds for the host and for the board.
 * Reentrant: all state is in the caller's structs and buffers.
 */
#ifndef BS_LINK_H
#define BS_LINK_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/planner.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BS_LINK_SOF 0x7E
#define BS_LINK_OVERHEAD 10u
#define BS_LINK_VERSION 1u
#define BS_LINK_TAG_REQUEST 0x51   ///< 'Q': host -> M4, a plan request
#define BS_LINK_TAG_REPLY 0x52     ///< 'R': M4 -> host, the planner's answer
#define BS_LINK_TAG_ERROR 0x45     ///< 'E': M4 -> host, a request it could not take
#define BS_LINK_TAG_READY 0x59     ///< 'Y': M4 -> host once at boot (version, capacities)

/// Bytes a request frame may need, at most, for this field and previous
/// plan (NULL: none).
size_t bs_link_request_bound(const gadpp_field *f, const gadpp_plan_result *prev);

/// Bytes a reply frame may need, at most.
size_t bs_link_reply_bound(void);

/// Writes one request frame into out[0..cap): plan (replan = 0, from
/// pose.p, heading unused) or replan (from pose, warm-started from prev,
/// which may be NULL). cfg->should_stop is not sent (the M4 has no wall
/// clock; its budget is max_evaluations). Returns the frame's length,
/// GADPP_ERR_NOSPC when cap is short, GADPP_ERR_INVAL on bad arguments.
int bs_link_encode_request(uint8_t *out, size_t cap, uint32_t seq, int replan,
                           const gadpp_planner_config *cfg, const gadpp_field *f, gadpp_pose pose,
                           gadpp_vec2 goal, const gadpp_plan_result *prev);

/// A decoded request. field.cells points into the caller's cell buffer,
/// prev (when has_prev) is the caller's result struct.
typedef struct bs_link_request {
    uint32_t seq;
    int replan;
    gadpp_planner_config cfg;
    gadpp_field field;
    gadpp_pose pose;
    gadpp_vec2 goal;
    int has_prev;
} bs_link_request;

/// Decodes a request payload. Returns 0, GADPP_ERR_INVAL (malformed: a bad
/// version, a count out of range, runs that do not fill the field, bytes
/// left over) or GADPP_ERR_NOSPC (the field outgrows cells_cap, or the
/// previous plan GADPP_PLAN_MAX_CTRL).
int bs_link_decode_request(const uint8_t *p, size_t len, bs_link_request *rq, uint8_t *cells,
                           size_t cells_cap, gadpp_plan_result *prev);

/// Writes one reply frame: the planner's return code, its result, the
/// instructions it took and its stack (bytes) as measured on the board.
int bs_link_encode_reply(uint8_t *out, size_t cap, uint32_t seq, int32_t rc,
                         const gadpp_plan_result *res, uint64_t insns, uint32_t stack);

typedef struct bs_link_reply {
    uint32_t seq;
    int32_t rc;            ///< gadpp_plan / gadpp_replan's return code
    uint64_t insns;        ///< instructions of that call on the board
    uint32_t stack;        ///< bytes of stack it used
} bs_link_reply;

/// Decodes a reply payload into *rp and *res. Returns 0, GADPP_ERR_INVAL or
/// GADPP_ERR_NOSPC (more control points than *res holds).
int bs_link_decode_reply(const uint8_t *p, size_t len, bs_link_reply *rp, gadpp_plan_result *res);

/// Error frame: the seq of the request (0 when it could not be read) and a
/// GADPP_ERR_* code. Returns the frame's length or GADPP_ERR_NOSPC.
int bs_link_encode_error(uint8_t *out, size_t cap, uint32_t seq, int32_t code);
/// Ready frame: the link version and the board's cell capacity.
int bs_link_encode_ready(uint8_t *out, size_t cap, uint32_t max_cells);
/// Decodes an error or ready payload: two u32. Returns 0 or GADPP_ERR_INVAL.
int bs_link_decode_pair(const uint8_t *p, size_t len, uint32_t *a, uint32_t *b);

/// Frame decoder over the caller's buffer (the largest payload accepted).
typedef struct bs_link_decoder {
    uint8_t *buf;
    size_t cap;
    uint8_t state, tag;
    uint32_t len, pos, crc_rx, hdr_n;
    uint8_t hdr[5];
    uint32_t frames, crc_errors, oversize, junk_bytes;
} bs_link_decoder;

void bs_link_decoder_init(bs_link_decoder *d, uint8_t *buf, size_t cap);

/// Feeds one byte. Returns 1 when it completes a frame with a good CRC:
/// d->tag, d->len and d->buf[0..len) hold it until the next call. Else 0.
int bs_link_feed(bs_link_decoder *d, uint8_t byte);

/// CRC-32 of buf[0..len) continuing from crc (0 to start).
uint32_t bs_link_crc32(uint32_t crc, const uint8_t *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* BS_LINK_H */
