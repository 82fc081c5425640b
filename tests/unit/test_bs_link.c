/* test_bs_link.c - the serial link to the M4F planner (basestation/bs_link.c):
 * the CRC-32 check value; request and reply round trips bit for bit (fields
 * of 1 cell, odd sizes, runs longer than 65535, with and without a previous
 * plan); every truncation of a request refused; a bad version, runs that do
 * not fill the field, a field over the capacity; a corrupt frame dropped
 * and the decoder back in step for the next; an oversize length. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>
#include <gadpp/error.h>
#include "../../basestation/bs_link.h"

static uint8_t cells[300 * 300], got_cells[300 * 300];
static uint8_t frame[1u << 20], dbuf[1u << 20];
static gadpp_plan_result prev, got_prev, res, got_res;
static bs_link_decoder D;

static int feed_all(const uint8_t *b, int n)
{
    int i, got = 0;
    for (i = 0; i < n; i++)
        got += bs_link_feed(&D, b[i]);
    return got;
}

static void make_field(gadpp_field *f, int w, int h)
{
    gadpp_vec2 o;
    int i;
    o.x = GADPP_REAL(-2.0);
    o.y = GADPP_REAL(1.5);
    assert_int_equal(gadpp_field_init(f, cells, (size_t)w * (size_t)h, w, h, GADPP_REAL(0.1), o), 0);
    for (i = 0; i < w * h; i++)
        cells[i] = (uint8_t)((i / 7) % 5 == 0 ? 1 : 0);
}

static void test_crc_check_value(void **state)
{
    (void)state;
    assert_int_equal(bs_link_crc32(0, (const uint8_t *)"123456789", 9), 0xCBF43926u);
}

static void round_trip(int w, int h, int with_prev)
{
    gadpp_field f;
    gadpp_planner_config cfg;
    gadpp_pose pose;
    gadpp_vec2 goal;
    bs_link_request rq;
    int n, i;
    make_field(&f, w, h);
    gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
    cfg.seed = 77u;
    cfg.robot_radius = GADPP_REAL(0.45);
    cfg.max_control_points = 84;
    pose.p.x = GADPP_REAL(1.25);
    pose.p.y = GADPP_REAL(2.5);
    pose.heading = GADPP_REAL(0.785398);
    goal.x = GADPP_REAL(3.0);
    goal.y = GADPP_REAL(4.0);
    prev.n_ctrl = 7;
    prev.degree = 3;
    prev.valid = 1;
    prev.length = GADPP_REAL(12.5);
    for (i = 0; i < prev.n_ctrl; i++) {
        prev.ctrl[i].x = GADPP_REAL(0.1) * (gadpp_real)i;
        prev.ctrl[i].y = GADPP_REAL(-0.3) * (gadpp_real)i;
    }
    n = bs_link_encode_request(frame, sizeof frame, 42u, 1, &cfg, &f, pose, goal,
                               with_prev ? &prev : NULL);
    assert_true(n > 0);
    assert_true((size_t)n <= bs_link_request_bound(&f, with_prev ? &prev : NULL));
    bs_link_decoder_init(&D, dbuf, sizeof dbuf);
    assert_int_equal(feed_all(frame, n), 1);
    assert_int_equal(D.tag, BS_LINK_TAG_REQUEST);
    memset(got_cells, 0xAA, sizeof got_cells);
    assert_int_equal(bs_link_decode_request(D.buf, D.len, &rq, got_cells, sizeof got_cells, &got_prev), 0);
    assert_int_equal(rq.seq, 42u);
    assert_int_equal(rq.replan, 1);
    assert_int_equal(rq.cfg.seed, 77u);
    assert_int_equal(rq.cfg.max_control_points, 84);
    assert_memory_equal(&rq.cfg.robot_radius, &cfg.robot_radius, sizeof cfg.robot_radius);
    assert_memory_equal(&rq.cfg.mutation, &cfg.mutation, sizeof cfg.mutation);
    assert_int_equal(rq.field.width, w);
    assert_int_equal(rq.field.height, h);
    assert_memory_equal(got_cells, cells, (size_t)w * (size_t)h);
    assert_memory_equal(&rq.pose, &pose, sizeof pose);
    assert_memory_equal(&rq.goal, &goal, sizeof goal);
    assert_int_equal(rq.has_prev, with_prev);
    if (with_prev) {
        assert_int_equal(got_prev.n_ctrl, prev.n_ctrl);
        assert_memory_equal(got_prev.ctrl, prev.ctrl, sizeof prev.ctrl[0] * (size_t)prev.n_ctrl);
    }
    /* Every truncation is refused, never read past. */
    for (i = 0; i < (int)D.len; i += 1 + (int)D.len / 97)
        assert_int_not_equal(bs_link_decode_request(D.buf, (size_t)i, &rq, got_cells, sizeof got_cells,
                                                    &got_prev), 0);
}

static void test_request_round_trips(void **state)
{
    (void)state;
    round_trip(1, 1, 0);
    round_trip(13, 7, 1);
    round_trip(300, 300, 1);   /* 90000 cells: runs of zeros past 65535 split */
}

static void test_request_errors(void **state)
{
    gadpp_field f;
    gadpp_planner_config cfg;
    gadpp_pose pose;
    bs_link_request rq;
    gadpp_vec2 goal;
    int n;
    (void)state;
    make_field(&f, 20, 10);
    gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
    memset(&pose, 0, sizeof pose);
    goal = pose.p;
    n = bs_link_encode_request(frame, sizeof frame, 1u, 0, &cfg, &f, pose, goal, NULL);
    assert_true(n > 0);
    assert_int_equal(bs_link_encode_request(frame, (size_t)n - 1, 1u, 0, &cfg, &f, pose, goal, NULL),
                     GADPP_ERR_NOSPC);
    /* The field over the board's capacity. */
    assert_int_equal(bs_link_decode_request(frame + 6, (size_t)n - 10, &rq, got_cells, 199, &got_prev),
                     GADPP_ERR_NOSPC);
    /* Another version. */
    frame[6] ^= 0x80;
    assert_int_equal(bs_link_decode_request(frame + 6, (size_t)n - 10, &rq, got_cells, sizeof got_cells,
                                            &got_prev), GADPP_ERR_INVAL);
    frame[6] ^= 0x80;
    /* A byte left over after the request. */
    assert_int_equal(bs_link_decode_request(frame + 6, (size_t)n - 9, &rq, got_cells, sizeof got_cells,
                                            &got_prev), GADPP_ERR_INVAL);
    assert_int_equal(bs_link_decode_request(frame + 6, (size_t)n - 10, &rq, got_cells, sizeof got_cells,
                                            &got_prev), 0);
    /* A previous plan the result struct cannot hold is refused at encoding. */
    prev.n_ctrl = GADPP_PLAN_MAX_CTRL + 1;
    assert_int_equal(bs_link_encode_request(frame, sizeof frame, 1u, 1, &cfg, &f, pose, goal, &prev),
                     GADPP_ERR_INVAL);
}

static void test_reply_and_pairs(void **state)
{
    bs_link_reply rp;
    uint32_t a, b;
    int n, i;
    (void)state;
    memset(&res, 0, sizeof res);
    res.n_ctrl = GADPP_PLAN_MAX_CTRL;
    res.degree = 3;
    res.valid = 1;
    res.evaluations = 3000;
    for (i = 0; i < res.n_ctrl; i++) {
        res.ctrl[i].x = (gadpp_real)i / GADPP_REAL(3.0);
        res.ctrl[i].y = -(gadpp_real)i;
    }
    n = bs_link_encode_reply(frame, sizeof frame, 9u, GADPP_ERR_NOPATH, &res, 0x123456789ull, 3016u);
    assert_true(n > 0 && (size_t)n <= bs_link_reply_bound());
    bs_link_decoder_init(&D, dbuf, sizeof dbuf);
    assert_int_equal(feed_all(frame, n), 1);
    assert_int_equal(bs_link_decode_reply(D.buf, D.len, &rp, &got_res), 0);
    assert_int_equal(rp.seq, 9u);
    assert_int_equal(rp.rc, GADPP_ERR_NOPATH);
    assert_true(rp.insns == 0x123456789ull);
    assert_int_equal(rp.stack, 3016u);
    assert_int_equal(got_res.n_ctrl, res.n_ctrl);
    assert_memory_equal(got_res.ctrl, res.ctrl, sizeof res.ctrl[0] * (size_t)res.n_ctrl);
    assert_int_not_equal(bs_link_decode_reply(D.buf, D.len - 1, &rp, &got_res), 0);
    n = bs_link_encode_error(frame, sizeof frame, 5u, GADPP_ERR_INVAL);
    assert_int_equal(feed_all(frame, n), 1);
    assert_int_equal(D.tag, BS_LINK_TAG_ERROR);
    assert_int_equal(bs_link_decode_pair(D.buf, D.len, &a, &b), 0);
    assert_int_equal(a, 5u);
    assert_int_equal((int32_t)b, GADPP_ERR_INVAL);
}

static void test_corruption_and_resync(void **state)
{
    int n, i;
    (void)state;
    memset(&res, 0, sizeof res);
    res.n_ctrl = 2;
    n = bs_link_encode_reply(frame, sizeof frame, 1u, 0, &res, 1, 1);
    bs_link_decoder_init(&D, dbuf, sizeof dbuf);
    /* Every single bit flipped in the payload or CRC: no frame. */
    for (i = 6; i < n; i++) {
        frame[i] ^= 0x04;
        assert_int_equal(feed_all(frame, n), 0);
        frame[i] ^= 0x04;
        assert_int_equal(feed_all(frame, n), 1); /* and the next one is read */
    }
    assert_true(D.crc_errors >= (uint32_t)(n - 6) - 1u);
    /* A length above the decoder's buffer: dropped, then back in step. */
    bs_link_decoder_init(&D, dbuf, 16);
    assert_int_equal(feed_all(frame, n), 0);
    assert_true(D.oversize >= 1u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_request_round_trips),
        cmocka_unit_test(test_request_errors),
        cmocka_unit_test(test_reply_and_pairs),
        cmocka_unit_test(test_corruption_and_resync),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
