/*
 * fuzz_bs_link.c - the serial byte stream between the base station and its
 * M4F planner (basestation/bs_link.c), as both ends read it: every byte
 * through bs_link_feed, and each frame it completes decoded as a request
 * (the board's side), a reply and an error/ready pair (the host's side);
 * and the input itself as a payload of each, since a mutated frame rarely
 * keeps a good CRC-32 and the decoders would otherwise be reached little.
 * Properties: a completed frame fits the decoder's buffer; a request that
 * decodes encodes again into a frame that decodes to the same request; the
 * decoder's counters never exceed the bytes fed.
 */
#include <stdint.h>
#include <string.h>

#include "bs_link.h"
#include "fuzz_records.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t buf[1u << 16], cells[1u << 16], cells2[1u << 16], enc[(1u << 18)];
    static gadpp_plan_result prev, prev2, res;
    static bs_link_decoder d;
    size_t i;
    uint32_t frames = 0;
    {
        bs_link_request rq;
        bs_link_reply rp;
        uint32_t a, b;
        (void)bs_link_decode_request(data, size, &rq, cells, sizeof cells, &prev);
        (void)bs_link_decode_reply(data, size, &rp, &res);
        (void)bs_link_decode_pair(data, size, &a, &b);
    }
    bs_link_decoder_init(&d, buf, sizeof buf);
    for (i = 0; i < size; i++) {
        bs_link_request rq, rq2;
        bs_link_reply rp;
        uint32_t a, b;
        int n;
        if (!bs_link_feed(&d, data[i]))
            continue;
        frames++;
        FZ_CHECK(d.len <= sizeof buf, "frame of %u bytes", (unsigned)d.len);
        (void)bs_link_decode_reply(d.buf, d.len, &rp, &res);
        (void)bs_link_decode_pair(d.buf, d.len, &a, &b);
        if (bs_link_decode_request(d.buf, d.len, &rq, cells, sizeof cells, &prev) != 0)
            continue;
        n = bs_link_encode_request(enc, sizeof enc, rq.seq, rq.replan, &rq.cfg, &rq.field, rq.pose,
                                   rq.goal, rq.has_prev ? &prev : NULL);
        FZ_CHECK(n > 0, "a decoded request does not encode again (%d)", n);
        FZ_CHECK(bs_link_decode_request(enc + 6, (size_t)n - 10, &rq2, cells2, sizeof cells2, &prev2) == 0
                     && rq2.seq == rq.seq && rq2.field.width == rq.field.width
                     && rq2.field.height == rq.field.height
                     && memcmp(cells, cells2, (size_t)rq.field.width * (size_t)rq.field.height) == 0
                     && rq2.has_prev == rq.has_prev
                     && (!rq.has_prev || prev2.n_ctrl == prev.n_ctrl),
                 "a re-encoded request does not decode to itself");
    }
    FZ_CHECK(d.frames == frames, "%u frames counted, %u seen", d.frames, frames);
    FZ_CHECK(d.junk_bytes <= size && d.crc_errors <= size, "counters beyond the input");
    return 0;
}
