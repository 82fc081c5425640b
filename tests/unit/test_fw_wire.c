/* test_fw_wire.c - the firmware's message codec: round trips against the
 * generated (allocating) host decoders, the bounded decoders' refusals, and
 * encoding into buffers that are too small. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>
#include <fw/hal.h>
#include <fw/wire.h>

static uint8_t buf[FW_RADIO_MTU];

static fw_wire_hdr hdr(int32_t sender, int64_t seq)
{
    fw_wire_hdr h;
    h.sender = sender;
    h.seq = seq;
    h.utime = 123456789;
    h.boot_id = ((int64_t)sender << 32) | 3;
    return h;
}

static void test_report_round_trip_0_1_max(void **state)
{
    static const int counts[] = {0, 1, 7, FW_DET_MAX};
    gadpp_detection_t d[FW_DET_MAX], out[FW_DET_MAX];
    gadpp_report_t r, g;
    fw_wire_hdr h = hdr(12, 99);
    size_t k;
    int i, len;
    (void)state;
    for (i = 0; i < FW_DET_MAX; i++) {
        d[i].x = i * 1.5;
        d[i].y = -i;
        d[i].radius = 0.25 * i;
        d[i].range = (float)i;
    }
    for (k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        len = fw_wire_encode_report(buf, sizeof buf, &h, 4, 5550000, d, counts[k]);
        assert_true(len > 0);
        assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, FW_DET_MAX), FW_WIRE_OK);
        assert_int_equal(r.hdr.version, GADPP_HEADER_T_VERSION);
        assert_int_equal(r.hdr.sender, 12);
        assert_int_equal(r.hdr.seq, 99);
        assert_int_equal(r.hdr.boot_id, h.boot_id);
        assert_int_equal(r.cluster_id, 4);
        assert_int_equal(r.sense_utime, 5550000);
        assert_int_equal(r.n_detections, counts[k]);
        for (i = 0; i < counts[k]; i++) /* fields: the struct has padding */
            assert_true(out[i].x == d[i].x && out[i].y == d[i].y &&
                        out[i].radius == d[i].radius && out[i].range == d[i].range);
        /* the generated host decoder reads the same bytes the same way */
        assert_int_equal(gadpp_report_t_decode(buf, 0, len, &g), len);
        assert_int_equal(g.n_detections, counts[k]);
        if (counts[k])
            assert_true(g.detections[counts[k] - 1].x == d[counts[k] - 1].x);
        gadpp_report_t_decode_cleanup(&g);
    }
    /* more detections than the caller's array: refused, not overrun */
    len = fw_wire_encode_report(buf, sizeof buf, &h, 4, 0, d, 7);
    assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, 6), FW_WIRE_MALFORMED);
    assert_int_equal(fw_wire_encode_report(buf, sizeof buf, &h, 4, 0, d, FW_DET_MAX + 1), FW_WIRE_INVALID);
    assert_int_equal(fw_wire_encode_report(buf, sizeof buf, &h, 4, 0, d, -1), FW_WIRE_INVALID);
    assert_int_equal(fw_wire_encode_report(buf, 20, &h, 4, 0, d, 1), FW_WIRE_NOSPC);
}

static void test_report_refusals(void **state)
{
    gadpp_detection_t d[2], out[FW_DET_MAX];
    gadpp_report_t r;
    fw_wire_hdr h = hdr(12, 1);
    int len;
    (void)state;
    memset(d, 0, sizeof d);
    d[1].radius = -1; /* negative extent */
    len = fw_wire_encode_report(buf, sizeof buf, &h, 0, 0, d, 2);
    assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, FW_DET_MAX), FW_WIRE_INVALID);
    d[1].radius = 0;
    d[0].y = INFINITY;
    len = fw_wire_encode_report(buf, sizeof buf, &h, 0, 0, d, 2);
    assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, FW_DET_MAX), FW_WIRE_INVALID);
    d[0].y = 2e6; /* finite but not in any field */
    len = fw_wire_encode_report(buf, sizeof buf, &h, 0, 0, d, 2);
    assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, FW_DET_MAX), FW_WIRE_INVALID);
    d[0].y = 0;
    len = fw_wire_encode_report(buf, sizeof buf, &h, -3, 0, d, 2);
    assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, FW_DET_MAX), FW_WIRE_INVALID);
    h.seq = -1;
    len = fw_wire_encode_report(buf, sizeof buf, &h, 0, 0, d, 2);
    assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, FW_DET_MAX), FW_WIRE_INVALID);
    /* negative count on the wire: patch n_detections (int16 before the array) */
    h.seq = 1;
    len = fw_wire_encode_report(buf, sizeof buf, &h, 0, 0, d, 0);
    buf[len - 2] = 0xff;
    buf[len - 1] = 0xfe;
    assert_int_equal(fw_wire_decode_report(buf, (size_t)len, &r, out, FW_DET_MAX), FW_WIRE_MALFORMED);
    assert_int_equal(fw_wire_decode_report(NULL, 10, &r, out, FW_DET_MAX), FW_WIRE_MALFORMED);
    assert_int_equal(fw_wire_decode_report(buf, 0, &r, out, FW_DET_MAX), FW_WIRE_MALFORMED);
}

static void test_heartbeat_round_trip_and_refusals(void **state)
{
    gadpp_heartbeat_t b;
    fw_wire_hdr h = hdr(5, 7);
    int len, i;
    (void)state;
    len = fw_wire_encode_heartbeat(buf, sizeof buf, &h, 2, GADPP_HEARTBEAT_T_ROLE_HEAD, 5, 1.5f, 2.5f, 9);
    assert_true(len > 0);
    assert_int_equal(fw_wire_decode_heartbeat(buf, (size_t)len, &b), FW_WIRE_OK);
    assert_int_equal(b.node_id, 5);
    assert_int_equal(b.cluster_id, 2);
    assert_int_equal(b.role, GADPP_HEARTBEAT_T_ROLE_HEAD);
    assert_int_equal(b.head_term, 9);
    assert_true(b.x == 1.5 && b.y == 2.5);
    for (i = 0; i < 16; i++)
        assert_int_equal(b.hdr.mac[i], 0);
    for (i = 0; i < len; i++)
        assert_int_equal(fw_wire_decode_heartbeat(buf, (size_t)i, &b), FW_WIRE_MALFORMED);
    len = fw_wire_encode_heartbeat(buf, sizeof buf, &h, 2, 5, 5, 1.5f, 2.5f, 9); /* bad role */
    assert_int_equal(fw_wire_decode_heartbeat(buf, (size_t)len, &b), FW_WIRE_INVALID);
    len = fw_wire_encode_heartbeat(buf, sizeof buf, &h, 2, 0, 5, 1.5f, 2.5f, -1); /* bad term */
    assert_int_equal(fw_wire_decode_heartbeat(buf, (size_t)len, &b), FW_WIRE_INVALID);
    len = fw_wire_encode_heartbeat(buf, sizeof buf, &h, 2, 0, 5000, 1.5f, 2.5f, 1); /* bad head */
    assert_int_equal(fw_wire_decode_heartbeat(buf, (size_t)len, &b), FW_WIRE_INVALID);
    len = fw_wire_encode_heartbeat(buf, sizeof buf, &h, 2, 0, 5, (gadpp_real)NAN, 2.5f, 1);
    assert_int_equal(fw_wire_decode_heartbeat(buf, (size_t)len, &b), FW_WIRE_INVALID);
    assert_int_equal(fw_wire_encode_heartbeat(buf, 10, &h, 2, 0, 5, 1, 1, 1), FW_WIRE_NOSPC);
}

/* An alert the firmware encodes is what the base station's generated
 * decoder reads: every field, for 0, 1 and the most events. */
static void test_alert_round_trip(void **state)
{
    static fw_event ev[FW_TRACK_MAX];
    static gadpp_track_event_t scratch[FW_TRACK_MAX];
    static const int counts[] = {0, 1, FW_TRACK_MAX};
    gadpp_alert_t a;
    fw_wire_hdr h = hdr(3, 40);
    size_t k;
    int i, len;
    (void)state;
    for (i = 0; i < FW_TRACK_MAX; i++) {
        ev[i].kind = (int8_t)(i % 5);
        ev[i].track_id = 100000 + i;
        ev[i].x = (gadpp_real)i;
        ev[i].y = (gadpp_real)(2 * i);
        ev[i].vx = 0.5f;
        ev[i].vy = -0.25f;
        ev[i].radius = 0.75f;
        ev[i].last_seen_us = 1000 * i;
    }
    for (k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        len = fw_wire_encode_alert(buf, sizeof buf, &h, 1, 3, 7, (int)k == 2, ev, counts[k], scratch);
        assert_true(len > 0);
        assert_int_equal(gadpp_alert_t_decode(buf, 0, len, &a), len);
        assert_int_equal(a.hdr.sender, 3);
        assert_int_equal(a.cluster_id, 1);
        assert_int_equal(a.head_id, 3);
        assert_int_equal(a.head_term, 7);
        assert_int_equal(a.snapshot, (int)k == 2);
        assert_int_equal(a.n_events, counts[k]);
        for (i = 0; i < counts[k]; i++) {
            assert_int_equal(a.events[i].kind, ev[i].kind);
            assert_int_equal(a.events[i].track.id, ev[i].track_id);
            assert_int_equal(a.events[i].track.shape, GADPP_OBSTACLE_T_SHAPE_CIRCLE);
            assert_true(a.events[i].track.y == 2.0 * i);
            assert_true(a.events[i].track.vy == -0.25);
            assert_true(a.events[i].track.radius == 0.75);
            assert_int_equal(a.events[i].track.n_vertices, 0);
            assert_int_equal(a.events[i].last_seen_utime, 1000 * i);
        }
        gadpp_alert_t_decode_cleanup(&a);
    }
    assert_true(len < FW_RADIO_MTU); /* the most events fit the radio */
    assert_int_equal(fw_wire_encode_alert(buf, 100, &h, 1, 3, 7, 0, ev, 4, scratch), FW_WIRE_NOSPC);
    assert_int_equal(fw_wire_encode_alert(buf, sizeof buf, &h, 1, 3, 7, 0, ev, FW_TRACK_MAX + 1, scratch),
                     FW_WIRE_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_report_round_trip_0_1_max),
        cmocka_unit_test(test_report_refusals),
        cmocka_unit_test(test_heartbeat_round_trip_and_refusals),
        cmocka_unit_test(test_alert_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
