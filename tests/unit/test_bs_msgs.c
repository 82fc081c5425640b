/*
 * test_bs_msgs.c - the base station's message validation: what is accepted,
 * what is dropped and under which reason, and the seq/boot ordering rule.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>

#include "../../basestation/bs_msgs.h"
#include "test_bs_fixtures.h"

static void init_msgs(bs_msgs *m)
{
    bs_msgs_config c;
    memset(&c, 0, sizeof c);
    c.max_x = 100;
    c.max_y = 100;
    assert_int_equal(bs_msgs_init(m, &c), 0);
    assert_int_equal(bs_msgs_add_node(m, 5), 0);
    assert_int_equal(bs_msgs_add_node(m, 6), 0);
}

static bs_msgs M;

static void test_config_rejected(void **state)
{
    bs_msgs_config c;
    (void)state;
    memset(&c, 0, sizeof c);
    assert_int_equal(bs_msgs_init(&M, &c), -1);          /* empty field */
    c.max_x = 10;
    c.max_y = NAN;
    assert_int_equal(bs_msgs_init(&M, &c), -1);
    c.max_y = 10;
    c.max_speed = -1;
    assert_int_equal(bs_msgs_init(&M, &c), -1);
    c.max_speed = 0;
    assert_int_equal(bs_msgs_init(&M, &c), 0);
    assert_int_equal(bs_msgs_add_node(&M, 0), -1);
    assert_int_equal(bs_msgs_add_node(&M, 1000), -1);
}

static void test_good_alert_accepted_once(void **state)
{
    fx_alert f;
    (void)state;
    init_msgs(&M);
    fx_alert_init(&f, 5, 0, 10, 1000000);
    fx_disc(&f, GADPP_TRACK_EVENT_T_APPEARED, 1, 50, 50, 1, 0.5, 0, 900000);
    fx_square(&f, GADPP_TRACK_EVENT_T_MOVED, 2, 20, 20, 1, 900000);
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONE);
    /* The same message again is a duplicate: stale. */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_STALE);
    assert_int_equal(M.dropped[BS_DROP_STALE], 1);
    assert_non_null(strstr(M.last_error, "seq 10"));
    f.a.hdr.seq = 9;                           /* out of order */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_STALE);
    f.a.hdr.seq = 11;
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONE);
    assert_int_equal(M.accepted, 2);
}

static void test_boot_id_rules(void **state)
{
    fx_alert f;
    (void)state;
    init_msgs(&M);
    fx_alert_init(&f, 5, 0, 100, 5000000);
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONE);
    /* A restarted head starts its seq again under a new boot id. */
    f.a.hdr.boot_id = 8;
    f.a.hdr.seq = 1;
    f.a.hdr.utime = 6000000;
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONE);
    /* A late packet of the old boot (older time) is stale, not a restart. */
    f.a.hdr.boot_id = 7;
    f.a.hdr.seq = 101;
    f.a.hdr.utime = 5100000;
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_STALE);
    assert_non_null(strstr(M.last_error, "boot"));
}

static void test_unknown_senders(void **state)
{
    fx_alert f;
    gadpp_robot_state_t r;
    (void)state;
    init_msgs(&M);
    fx_alert_init(&f, 7, 0, 1, 100);                 /* 7 not in the scenario */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_SENDER);
    fx_alert_init(&f, 1000, 0, 1, 100);              /* the base station's own id */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_SENDER);
    fx_alert_init(&f, 5, 0, 1, 100);
    f.a.head_id = 6;                                 /* claims another head */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_SENDER);
    fx_robot(&r, 1, 10, 10, 0);
    r.hdr.sender = 5;
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_SENDER);
    assert_int_equal(M.dropped[BS_DROP_SENDER], 4);
    assert_int_equal(bs_msgs_total_dropped(&M), 4);
}

static void test_bad_content(void **state)
{
    fx_alert f;
    gadpp_track_event_t *e;
    (void)state;
    init_msgs(&M);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, 150, 50, 1, 0, 0, 0);              /* outside the field */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_OUTSIDE);
    assert_non_null(strstr(M.last_error, "outside"));

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, NAN, 50, 1, 0, 0, 0);
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONFINITE);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, 50, 50, 1, INFINITY, 0, 0);
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONFINITE);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, 50, 50, 0, 0, 0, 0);               /* zero radius */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, 50, 50, 1, 30, 0, 0);              /* 30 m/s */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 9, 1, 50, 50, 1, 0, 0, 0);               /* unknown kind */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, 50, 50, 1, 0, 0, 2000);            /* seen after it was sent */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, 50, 50, 1, 0, 0, 0);
    fx_disc(&f, 0, 1, 60, 50, 1, 0, 0, 0);               /* same track twice */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);

    fx_alert_init(&f, 5, 0, 1, 1000);
    e = fx_square(&f, 0, 1, 50, 50, 1, 0);
    e->track.n_vertices = 2;                             /* not a polygon */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_square(&f, 0, 1, 50, 50, 1, 0);
    f.vx[0][0] = 5;                                      /* beyond bounding radius */
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);
    assert_non_null(strstr(M.last_error, "bounding radius"));

    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_square(&f, 0, 1, 50, 50, 1, 0);
    f.vx[0][1] = -1;                                     /* clockwise twist */
    f.vx[0][0] = 1;
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);
    assert_non_null(strstr(M.last_error, "convex"));

    fx_alert_init(&f, 5, 0, 1, 1000);
    f.a.hdr.version = 2;
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_VERSION);

    fx_alert_init(&f, 5, 0, 1, 1000);
    f.a.n_events = -1;
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_INVALID);

    /* None of the bad ones recorded a seq: a good seq 1 still goes through. */
    fx_alert_init(&f, 5, 0, 1, 1000);
    fx_disc(&f, 0, 1, 50, 50, 1, 0, 0, 0);
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONE);
}

static void test_robot_state(void **state)
{
    gadpp_robot_state_t r;
    (void)state;
    init_msgs(&M);
    fx_robot(&r, 1, 10, 10, 0.3);
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_NONE);
    fx_robot(&r, 2, -1, 10, 0.3);
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_OUTSIDE);
    fx_robot(&r, 2, 10, 10, NAN);
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_NONFINITE);
    fx_robot(&r, 2, 10, 10, 0);
    r.goal_x = 200;
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_OUTSIDE);
    fx_robot(&r, 2, 10, 10, 0);
    r.status = 9;
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_INVALID);
    fx_robot(&r, 1, 10, 10, 0);
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_STALE);
    fx_robot(&r, 2, 10, 10, 0);
    assert_int_equal(bs_msgs_check_robot(&M, &r), BS_DROP_NONE);
}

static void test_heartbeat(void **state)
{
    gadpp_heartbeat_t h;
    (void)state;
    init_msgs(&M);
    memset(&h, 0, sizeof h);
    h.hdr.version = GADPP_HEADER_T_VERSION;
    h.hdr.sender = 6;
    h.hdr.seq = 1;
    h.node_id = 6;
    h.head_id = 5;
    h.x = 30;
    h.y = 30;
    assert_int_equal(bs_msgs_check_heartbeat(&M, &h), BS_DROP_NONE);
    h.hdr.seq = 2;
    h.head_id = 77;                      /* follows a head nobody knows */
    assert_int_equal(bs_msgs_check_heartbeat(&M, &h), BS_DROP_INVALID);
    h.head_id = 5;
    h.node_id = 5;                       /* speaks for another node */
    assert_int_equal(bs_msgs_check_heartbeat(&M, &h), BS_DROP_SENDER);
    h.node_id = 6;
    h.x = 101;
    assert_int_equal(bs_msgs_check_heartbeat(&M, &h), BS_DROP_OUTSIDE);
    /* Heartbeat and alert seqs of one node are ordered separately. */
    {
        fx_alert f;
        fx_alert_init(&f, 6, 1, 1, 1000);
        assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONE);
    }
}

static void test_malformed_and_names(void **state)
{
    (void)state;
    init_msgs(&M);
    bs_msgs_count_malformed(&M, "GADPP_ALERT", 3);
    assert_int_equal(M.dropped[BS_DROP_MALFORMED], 1);
    assert_non_null(strstr(M.last_error, "GADPP_ALERT"));
    assert_string_equal(bs_drop_name(BS_DROP_STALE), "stale");
    assert_string_equal(bs_drop_name((bs_drop_reason)99), "unknown");
}

/* The budgets per channel and sender: a burst then "rate" drops counted
 * with the channel and sender named; another sender and another channel
 * keep their own budgets; simulation time refills at the rate. The MAC
 * budget is its own, "flood", and holds a flood at 100x the normal rates
 * (2 alerts or heartbeats, 20 robot states a second) without a drop. */
static void test_rate_budgets(void **state)
{
    int i;
    (void)state;
    init_msgs(&M);
    for (i = 0; i < BS_RATE_ALERT_BURST; i++)
        assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_ALERT, 5, 1000000), 1);
    assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_ALERT, 5, 1000000), 0);
    assert_int_equal(M.dropped[BS_DROP_RATE], 1);
    assert_non_null(strstr(M.last_error, "GADPP_ALERT"));
    assert_non_null(strstr(M.last_error, "sender 5"));
    assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_ALERT, 6, 1000000), 1);
    assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_HEARTBEAT, 5, 1000000), 1);
    assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_ALERT, 5, 1000000 + 1000000 / BS_RATE_ALERT_PER_S), 1);
    assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_ALERT, 5, 1000000 + 1000000 / BS_RATE_ALERT_PER_S), 0);
    for (i = 0; i < BS_RATE_ROBOT_BURST; i++)
        assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_ROBOT, GADPP_SENDER_ROBOT, 0), 1);
    assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_ROBOT, GADPP_SENDER_ROBOT, 0), 0);
    assert_int_equal(bs_msgs_within_rate(&M, BS_RATE_N, 5, 0), 0);
    assert_int_equal(M.dropped[BS_DROP_RATE], 3);
    assert_string_equal(bs_drop_name(BS_DROP_RATE), "rate");
    /* The MAC budget is separate, far larger, and counted as flood. */
    for (i = 0; i < BS_MAC_ALERT_PER_S; i++)
        assert_int_equal(bs_msgs_within_mac_budget(&M, BS_RATE_ALERT, 5, 1000000), 1);
    assert_int_equal(bs_msgs_within_mac_budget(&M, BS_RATE_ALERT, 5, 1000000), 0);
    assert_int_equal(M.dropped[BS_DROP_FLOOD], 1);
    assert_int_equal(M.dropped[BS_DROP_RATE], 3);
    assert_non_null(strstr(M.last_error, "MAC budget"));
    assert_true(BS_MAC_ALERT_PER_S >= 100 * 2 && BS_MAC_HEARTBEAT_PER_S >= 100 * 2 &&
                BS_MAC_ROBOT_PER_S >= 100 * 20);
    assert_string_equal(bs_drop_name(BS_DROP_FLOOD), "flood");
}

static void test_alert_wire_walk(void **state)
{
    static uint8_t b[8192];
    fx_alert f;
    int n;
    (void)state;
    fx_alert_init(&f, 5, 0, 1, 1000);
    assert_int_equal(n = gadpp_alert_t_encode(b, 0, sizeof b, &f.a), gadpp_alert_t_encoded_size(&f.a));
    assert_int_equal(bs_msgs_alert_wire_ok(b, n), 1);
    fx_disc(&f, 0, 1, 50, 50, 1, 0, 0, 0);
    fx_square(&f, 0, 2, 20, 20, 1, 0);
    n = gadpp_alert_t_encode(b, 0, sizeof b, &f.a);
    assert_int_equal(bs_msgs_alert_wire_ok(b, n), 1);
    /* Every truncation and one byte too many are refused. */
    for (int cut = 0; cut < n; cut++)
        assert_int_equal(bs_msgs_alert_wire_ok(b, cut), 0);
    assert_int_equal(bs_msgs_alert_wire_ok(b, n + 1), 0);
    assert_int_equal(bs_msgs_alert_wire_ok(NULL, n), 0);
    assert_int_equal(bs_msgs_alert_wire_ok(b, -1), 0);
    /* Another type's bytes (the wrong type hash). */
    b[3] ^= 0x10;
    assert_int_equal(bs_msgs_alert_wire_ok(b, n), 0);
    b[3] ^= 0x10;
    assert_int_equal(bs_msgs_alert_wire_ok(b, n), 1);
    /* More events than an alert may carry, whatever follows. */
    b[8 + 46 + 17] = (uint8_t)((GADPP_MSG_MAX_EVENTS + 1) >> 8);
    b[8 + 46 + 18] = (uint8_t)(GADPP_MSG_MAX_EVENTS + 1);
    assert_int_equal(bs_msgs_alert_wire_ok(b, n), 0);
    /* A negative event or vertex count. */
    f.a.n_events = 0;
    n = gadpp_alert_t_encode(b, 0, sizeof b, &f.a);
    b[n - 2] = 0xff;
    b[n - 1] = 0xfe;
    assert_int_equal(bs_msgs_alert_wire_ok(b, n), 0);
    f.a.n_events = 1;
    f.ev[0].track.n_vertices = 0;
    n = gadpp_alert_t_encode(b, 0, sizeof b, &f.a);
    b[n - 8 - 2] = 0x80;
    assert_int_equal(bs_msgs_alert_wire_ok(b, n), 0);
}

static void test_any_node_when_scenario_lists_none(void **state)
{
    bs_msgs_config c;
    fx_alert f;
    (void)state;
    memset(&c, 0, sizeof c);
    c.max_x = c.max_y = 10;
    assert_int_equal(bs_msgs_init(&M, &c), 0);
    fx_alert_init(&f, 999, 0, 1, 10);
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_NONE);
    fx_alert_init(&f, 1000, 0, 1, 10);
    assert_int_equal(bs_msgs_check_alert(&M, &f.a), BS_DROP_SENDER);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_rejected),
        cmocka_unit_test(test_good_alert_accepted_once),
        cmocka_unit_test(test_boot_id_rules),
        cmocka_unit_test(test_unknown_senders),
        cmocka_unit_test(test_bad_content),
        cmocka_unit_test(test_robot_state),
        cmocka_unit_test(test_heartbeat),
        cmocka_unit_test(test_malformed_and_names),
        cmocka_unit_test(test_any_node_when_scenario_lists_none),
        cmocka_unit_test(test_alert_wire_walk),
        cmocka_unit_test(test_rate_budgets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
