/* test_fw_frame.c - the UART framing of the Cortex-M4F HAL: round trips of
 * 0, 1, odd and maximal payloads, the CRC's check value, corruption,
 * truncation, oversize lengths and resynchronisation. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>
#include <fw/frame.h>
#include <gadpp/error.h>

static fw_frame_decoder D;
static uint8_t out[FW_RADIO_MTU + FW_FRAME_OVERHEAD + 16];
static uint8_t payload[FW_RADIO_MTU];
static const uint8_t filler[FW_RADIO_MTU + 8]; /* zeros: longer than any frame */

static int feed_all(const uint8_t *b, int n)
{
    int i, got = 0;
    for (i = 0; i < n; i++)
        got += fw_frame_feed(&D, b[i]);
    return got;
}

static void test_crc_check_value(void **state)
{
    (void)state;
    /* CRC-16/CCITT-FALSE of "123456789" is 0x29B1 */
    assert_int_equal(fw_crc16(0xFFFF, (const uint8_t *)"123456789", 9), 0x29B1);
}

static void test_round_trip_sizes(void **state)
{
    static const int sizes[] = {0, 1, 7, 126, 127, 1000, FW_RADIO_MTU};
    size_t k;
    int i;
    (void)state;
    for (i = 0; i < FW_RADIO_MTU; i++)
        payload[i] = (uint8_t)(i * 37 + (i >> 3)); /* includes 0x7E bytes */
    fw_frame_reset(&D);
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int n = fw_frame_encode(out, sizeof out, 3, payload, (size_t)sizes[k]);
        assert_int_equal(n, sizes[k] + FW_FRAME_OVERHEAD);
        assert_int_equal(feed_all(out, n), 1);
        assert_int_equal(D.tag, 3);
        assert_int_equal(D.len, sizes[k]);
        assert_memory_equal(D.buf, payload, (size_t)sizes[k] ? (size_t)sizes[k] : 1u);
    }
    assert_int_equal(D.frames, 7);
    assert_int_equal(D.crc_errors, 0);
}

static void test_encode_errors(void **state)
{
    (void)state;
    assert_int_equal(fw_frame_encode(out, 5, 1, payload, 0), GADPP_ERR_NOSPC);
    assert_int_equal(fw_frame_encode(out, sizeof out, 1, payload, FW_RADIO_MTU + 1), GADPP_ERR_NOSPC);
    assert_int_equal(fw_frame_encode(out, 6 + 9, 1, payload, 10), GADPP_ERR_NOSPC);
}

/* Every single-bit flip of a frame is caught (CRC-16 detects them all), and
 * the next good frame still gets through. */
static void test_corruption_detected_then_resync(void **state)
{
    uint8_t good[64 + FW_FRAME_OVERHEAD], bad[sizeof good];
    int n, i, b, total = 0;
    (void)state;
    memset(payload, 0x55, 64);
    n = fw_frame_encode(good, sizeof good, 1, payload, 64);
    for (i = 1; i < n; i++) /* byte 0 is the SOF: flipping it just loses the frame */
        for (b = 0; b < 8; b++) {
            fw_frame_reset(&D);
            memcpy(bad, good, (size_t)n);
            bad[i] ^= (uint8_t)(1 << b);
            total += feed_all(bad, n);
            /* a flipped length may leave the decoder waiting for more bytes;
             * a good frame after enough filler must come through */
            feed_all(filler, (int)sizeof filler);
            assert_int_equal(feed_all(good, n), 1);
        }
    assert_int_equal(total, 0);
}

static void test_truncated_and_oversize(void **state)
{
    uint8_t f[32];
    int n;
    (void)state;
    fw_frame_reset(&D);
    n = fw_frame_encode(f, sizeof f, 2, (const uint8_t *)"hello", 5);
    assert_int_equal(feed_all(f, n - 1), 0);          /* CRC byte missing */
    assert_int_equal(feed_all(f, n), 0);              /* completes garbage, CRC fails */
    assert_int_equal(D.crc_errors, 1);
    assert_int_equal(feed_all(f, n), 1);              /* then back in step */
    fw_frame_reset(&D);
    f[0] = FW_FRAME_SOF; f[1] = 1; f[2] = 0xff; f[3] = 0xff; /* 65535 > MTU */
    assert_int_equal(feed_all(f, 4), 0);
    assert_int_equal(D.oversize, 1);
    n = fw_frame_encode(f, sizeof f, 2, (const uint8_t *)"ok", 2);
    assert_int_equal(feed_all(f, n), 1);
    /* junk before a frame is skipped and counted */
    fw_frame_reset(&D);
    assert_int_equal(feed_all((const uint8_t *)"abc", 3), 0);
    assert_int_equal(D.junk_bytes, 3);
    assert_int_equal(feed_all(f, n), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_round_trip_sizes),
        cmocka_unit_test(test_encode_errors),
        cmocka_unit_test(test_corruption_detected_then_resync),
        cmocka_unit_test(test_truncated_and_oversize),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
