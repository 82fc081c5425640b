/*
 * fuzz_decode.c - one libFuzzer target per LCM type of msgs/gadpp.lcm:
 * the decoder lcm-gen generates, built with -DFUZZ_TYPE=<type> (alert,
 * path, ...). Properties: a decode that succeeds consumed at most the
 * input, its encoded size is what it consumed, and encoding it again gives
 * back exactly those bytes (the receivers' checks rely on decode and encode
 * agreeing, and the MAC is computed over the bytes).
 *
 * Known and not ours (lcm-gen 1.3.1, reported): its decoders
 *  - leak the arrays they have allocated when they meet a truncated
 *    message (and _decode_cleanup after a failed decode would free
 *    uninitialised pointers): this target builds the generated code with
 *    its malloc recorded (fuzz_alloc.h) and frees what a failed decode
 *    left, so leak detection stays on; the processes have no such help and
 *    must check the wire format first, which the handler targets test;
 *  - malloc count x size before checking that the input holds that much
 *    (up to 16 GB for a 32-bit count; fz_malloc refuses above 16 MB);
 *  - compute an array's byte size as int count * 8, which overflows for a
 *    32-bit count above 268435455 or below -268435456 and defeats the
 *    length check: above, the decoder writes through the NULL (or huge)
 *    array it got (a crash); below, the wrapped size can come out small
 *    and positive, and the message "decodes" with a negative n_points and
 *    24 unread bytes. Only path_t has an int32 count (n_points). A 100-byte
 *    message crashes any process that hands it to gadpp_path_t_decode
 *    unchecked, so this target skips such inputs to keep looking for other
 *    faults; the wire pre-check every process runs first (gadpp_host/
 *    msg_wire.h) is fuzzed against the same inputs (regress/msg_wire/,
 *    regress/robot_accept/).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_records.h"
#include "fuzz_alloc.h"
#undef malloc

#define FZ_CAT3(a, b, c) a##b##c
#define FZ_T(t) FZ_CAT3(gadpp_, t, _t)
#define FZ_F(t, f) FZ_CAT3(gadpp_, t, _t_##f)
#define FZ_STR2(x) #x
#define FZ_STR(x) FZ_STR2(x)
#define FZ_HDR(t) FZ_STR(FZ_T(t).h)

#ifndef FUZZ_TYPE
#error "build with -DFUZZ_TYPE=<lcm type without gadpp_ and _t>"
#endif
#include FZ_HDR(FUZZ_TYPE)

typedef FZ_T(FUZZ_TYPE) fz_msg;

#ifdef FUZZ_PATH_T
static int64_t be(const uint8_t *p, int n)
{
    int64_t v = 0;
    int i;
    for (i = 0; i < n; i++)
        v = v << 8 | p[i];
    return v;
}

/* 1 when the path_t's n_points would overflow LCM's int byte count. */
static int path_count_overflows(const uint8_t *d, size_t size)
{
    size_t pos = 8 + 46 + 8 + 8, n;
    if (size < pos + 2)
        return 0;
    n = (size_t)(int16_t)be(d + pos, 2);
    pos += 2 + n * 12 + 5 * 8 + 2;      /* alert arrays, start, goal, degree */
    if (n > 0x7fff || size < pos + 2)
        return 0;
    n = (size_t)(int16_t)be(d + pos, 2);
    pos += 2 + n * 16;                  /* control points */
    if (n > 0x7fff || size < pos + 4)
        return 0;
    {
        int64_t v = be(d + pos, 4);
        if (v >= 0x80000000LL)
            v -= 0x100000000LL;     /* the int32 as sent */
        return v > 0x7fffffff / 8 || v < -0x7fffffff / 8 - 1;
    }
}
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t out[1 << 20];
    fz_msg m;
    int n, es, en;
    if (size > (1u << 20))
        return 0;
#ifdef FUZZ_PATH_T
    if (path_count_overflows(data, size))
        return 0;
#endif
    memset(&m, 0, sizeof m);
    fz_alloc_forget();
    n = FZ_F(FUZZ_TYPE, decode)(data, 0, (int)size, &m);
    if (n < 0) {
        fz_alloc_release();
        return 0;
    }
    fz_alloc_forget();
    FZ_CHECK((size_t)n <= size, "decoded %d bytes of %zu", n, size);
    es = FZ_F(FUZZ_TYPE, encoded_size)(&m);
    FZ_CHECK(es == n, "encoded_size %d, decoded %d", es, n);
    en = FZ_F(FUZZ_TYPE, encode)(out, 0, (int)sizeof out, &m);
    FZ_CHECK(en == n, "re-encoded %d bytes, decoded %d", en, n);
    FZ_CHECK(memcmp(out, data, (size_t)n) == 0, "re-encoding differs from the input");
    FZ_F(FUZZ_TYPE, decode_cleanup)(&m);
    return 0;
}
