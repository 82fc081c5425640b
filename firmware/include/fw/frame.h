/*
 * frame.h - framing for byte streams (the radio module and sensor on the
 * Cortex-M4F's UART, m4/hal_m4.c): one encoded message per frame.
 *
 *   0x7E | tag (1) | length (2, little-endian) | payload | CRC-16 (2, LE)
 *
 * CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over tag, length and
 * payload. No byte stuffing: the length says where a frame ends, and a bad
 * CRC or an impossible length makes the decoder hunt for the next 0x7E, so
 * a lost or corrupted byte costs at most the frames it touches.
 * Reentrant per decoder; no heap.
 */
#ifndef FW_FRAME_H
#define FW_FRAME_H

#include <stddef.h>
#include <stdint.h>
#include "hal.h"

#define FW_FRAME_SOF 0x7E
#define FW_FRAME_OVERHEAD 6
/// Tag of sensor frames: u8 count, then count x (x, y, radius) as IEEE
/// float32 little-endian, metres. Radio frames use the fw_chan values.
#define FW_FRAME_TAG_SENSE 0x10

/// CRC-16/CCITT-FALSE of buf[0..len), continuing from `crc` (0xFFFF to start).
uint16_t fw_crc16(uint16_t crc, const uint8_t *buf, size_t len);

/// Writes a frame of `len` payload bytes into out[0..cap). Returns its total
/// length, or GADPP_ERR_NOSPC when cap is too small or len > FW_RADIO_MTU.
int fw_frame_encode(uint8_t *out, size_t cap, uint8_t tag, const uint8_t *payload, size_t len);

typedef struct fw_frame_decoder {
    uint8_t state, tag;
    uint16_t len, pos, crc_rx;
    uint32_t frames, crc_errors, oversize, junk_bytes;
    uint8_t buf[FW_RADIO_MTU];
} fw_frame_decoder;

/// Resets the decoder (counters included).
void fw_frame_reset(fw_frame_decoder *d);

/// Feeds one received byte. Returns 1 when it completes a valid frame: then
/// d->tag, d->len and d->buf[0..len) hold it until the next call. Else 0.
int fw_frame_feed(fw_frame_decoder *d, uint8_t byte);

#endif /* FW_FRAME_H */
