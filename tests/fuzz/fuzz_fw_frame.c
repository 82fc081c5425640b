/*
 * fuzz_fw_frame.c - the Cortex-M4F's UART byte stream: every input byte
 * goes through fw_frame_feed, and each frame it completes is decoded as the
 * board would (report / heartbeat by tag, through fw_wire's non-allocating
 * decoders). Properties: a completed frame fits the MTU, encoding it again
 * with fw_frame_encode and feeding that to a fresh decoder gives the same
 * frame back, and the decoder's counters never exceed the bytes fed.
 */
#include <stdint.h>
#include <string.h>

#include <fw/frame.h>
#include <fw/wire.h>

#include "fuzz_records.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static fw_frame_decoder d, d2;
    static uint8_t enc[FW_RADIO_MTU + FW_FRAME_OVERHEAD];
    static gadpp_detection_t dets[FW_DET_MAX];
    size_t i;
    uint32_t frames = 0;
    fw_frame_reset(&d);
    for (i = 0; i < size; i++) {
        int n, j, got = 0;
        if (!fw_frame_feed(&d, data[i]))
            continue;
        frames++;
        FZ_CHECK(d.len <= FW_RADIO_MTU, "frame of %u bytes", (unsigned)d.len);
        if (d.tag == FW_CHAN_REPORT) {
            gadpp_report_t r;
            (void)fw_wire_decode_report(d.buf, d.len, &r, dets, FW_DET_MAX);
        } else if (d.tag == FW_CHAN_HEARTBEAT) {
            gadpp_heartbeat_t h;
            (void)fw_wire_decode_heartbeat(d.buf, d.len, &h);
        }
        n = fw_frame_encode(enc, sizeof enc, d.tag, d.buf, d.len);
        FZ_CHECK(n == (int)d.len + FW_FRAME_OVERHEAD, "re-encoded frame of %d bytes", n);
        fw_frame_reset(&d2);
        for (j = 0; j < n; j++)
            got += fw_frame_feed(&d2, enc[j]);
        FZ_CHECK(got == 1 && d2.tag == d.tag && d2.len == d.len && memcmp(d2.buf, d.buf, d.len) == 0,
                 "a re-encoded frame does not decode to itself");
    }
    FZ_CHECK(d.frames == frames, "%u frames counted, %u seen", d.frames, frames);
    FZ_CHECK(d.junk_bytes <= size && d.crc_errors <= size, "counters beyond the input");
    return 0;
}
