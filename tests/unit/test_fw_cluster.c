/* test_fw_cluster.c - the cluster head's tracker: de-duplication, track
 * events (appeared, moved, disappeared, reappeared), capacities, snapshots,
 * and the same events arriving as alerts from a head over the fake air. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "fake_hal.h"
#include <fw/track.h>

#define MS 1000
#define SEC 1000000

static fw_tracker_config tcfg(void)
{
    fw_tracker_config c;
    c.gate = 1.0f;
    c.move_threshold = 0.3f;
    c.lost_timeout_us = 600 * MS;
    return c;
}

static fw_tracker T; /* static, as on the board */

static void test_init_rejects_bad_config(void **state)
{
    fw_tracker_config c = tcfg();
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    assert_int_equal(fw_tracker_init(&T, &c, -1), GADPP_ERR_INVAL);
    c.gate = 0;
    assert_int_equal(fw_tracker_init(&T, &c, 0), GADPP_ERR_INVAL);
    c = tcfg();
    c.move_threshold = (gadpp_real)NAN;
    assert_int_equal(fw_tracker_init(&T, &c, 0), GADPP_ERR_INVAL);
    c = tcfg();
    c.lost_timeout_us = 0;
    assert_int_equal(fw_tracker_init(&T, &c, 0), GADPP_ERR_INVAL);
    assert_int_equal(fw_tracker_init(NULL, &c, 0), GADPP_ERR_INVAL);
}

static void test_add_rejects_bad_detection(void **state)
{
    fw_tracker_config c = tcfg();
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    assert_int_equal(fw_tracker_add(&T, (gadpp_real)NAN, 0, 1), GADPP_ERR_INVAL);
    assert_int_equal(fw_tracker_add(&T, 0, (gadpp_real)INFINITY, 1), GADPP_ERR_INVAL);
    assert_int_equal(fw_tracker_add(&T, 0, 0, -1), GADPP_ERR_INVAL);
    assert_int_equal(T.n_window, 0);
}

/* Three nodes see one obstacle with different errors: one track, at the
 * mean, one event. */
static void test_dedup_one_obstacle_three_nodes(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 2), 0);
    fw_tracker_add(&T, 10.1f, 5.0f, 1.0f);
    fw_tracker_add(&T, 9.9f, 5.2f, 1.0f);
    fw_tracker_add(&T, 10.0f, 4.8f, 1.3f);
    assert_int_equal(fw_tracker_flush(&T, 1 * SEC, ev, FW_TRACK_MAX), 1);
    assert_int_equal(ev[0].kind, FW_EV_APPEARED);
    assert_int_equal(ev[0].track_id, 2 * FW_TRACK_ID_STRIDE + 1);
    assert_float_equal(ev[0].x, 10.0, 1e-4);
    assert_float_equal(ev[0].y, 5.0, 1e-4);
    assert_float_equal(ev[0].radius, 1.1, 1e-4);
    assert_int_equal(fw_tracker_live(&T), 1);
    /* the same again next instant: nothing new */
    fw_tracker_add(&T, 10.05f, 5.0f, 1.0f);
    fw_tracker_add(&T, 9.95f, 5.1f, 1.0f);
    assert_int_equal(fw_tracker_flush(&T, 1 * SEC + 200 * MS, ev, FW_TRACK_MAX), 0);
    assert_int_equal(fw_tracker_live(&T), 1);
}

static void test_two_obstacles_two_tracks(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    fw_tracker_add(&T, 0, 0, 0.5f);
    fw_tracker_add(&T, 3, 0, 0.5f);
    fw_tracker_add(&T, 0.1f, 0, 0.5f);
    fw_tracker_add(&T, 3.1f, 0, 0.5f);
    assert_int_equal(fw_tracker_flush(&T, SEC, ev, FW_TRACK_MAX), 2);
    assert_int_equal(ev[0].kind, FW_EV_APPEARED);
    assert_int_equal(ev[1].kind, FW_EV_APPEARED);
    assert_int_not_equal(ev[0].track_id, ev[1].track_id);
    assert_float_equal(ev[0].x, 0.05, 1e-4);
    assert_float_equal(ev[1].x, 3.05, 1e-4);
}

/* Drift below the threshold says nothing; beyond it, MOVED once, with the
 * velocity pointing the way it went, and the reference moves along. */
static void test_moved_beyond_threshold(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    int64_t t = SEC;
    int i, moved = 0;
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    fw_tracker_add(&T, 0, 0, 0.5f);
    assert_int_equal(fw_tracker_flush(&T, t, ev, FW_TRACK_MAX), 1);
    /* 0.1 m per 200 ms = 0.5 m/s along +x */
    for (i = 1; i <= 6; i++) {
        int k;
        t += 200 * MS;
        fw_tracker_add(&T, 0.1f * (gadpp_real)i, 0, 0.5f);
        k = fw_tracker_flush(&T, t, ev, FW_TRACK_MAX);
        if (i < 4) {
            assert_int_equal(k, 0); /* 0.1, 0.2, 0.3 m: not beyond 0.3 */
        } else if (k) {
            assert_int_equal(k, 1);
            assert_int_equal(ev[0].kind, FW_EV_MOVED);
            assert_true(ev[0].vx > 0.2f && ev[0].vx < 0.8f);
            assert_float_equal(ev[0].vy, 0, 1e-4);
            moved++;
        }
    }
    /* moved at 0.4 (from 0); next reference 0.4, so 0.5 and 0.6 are quiet */
    assert_int_equal(moved, 1);
}

/* A fast obstacle (4 m/s: 0.8 m per window, 1.6 m across a missed window)
 * keeps its track because association uses the coasted position. */
static void test_fast_obstacle_keeps_its_track(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    int64_t t = SEC;
    int i, k, e;
    int32_t id;
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    fw_tracker_add(&T, 0, 0, 0.5f);
    assert_int_equal(fw_tracker_flush(&T, t, ev, FW_TRACK_MAX), 1);
    id = ev[0].track_id;
    for (i = 1; i <= 10; i++) {
        t += 200 * MS;
        if (i != 6) /* one window where nobody saw it */
            fw_tracker_add(&T, 0.8f * (gadpp_real)i, 0, 0.5f);
        k = fw_tracker_flush(&T, t, ev, FW_TRACK_MAX);
        for (e = 0; e < k; e++) {
            assert_int_equal(ev[e].track_id, id);
            assert_int_equal(ev[e].kind, FW_EV_MOVED);
        }
        if (i >= 3)
            assert_true(i == 6 || k == 1);
    }
    assert_int_equal(fw_tracker_live(&T), 1);
    assert_float_equal(T.tracks[0].vx, 4.0, 0.5);
}

static void test_disappear_after_timeout_then_reappear(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    int32_t id;
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 1), 0);
    fw_tracker_add(&T, 5, 5, 0.5f);
    assert_int_equal(fw_tracker_flush(&T, SEC, ev, FW_TRACK_MAX), 1);
    id = ev[0].track_id;
    /* 400 ms unseen: not yet */
    assert_int_equal(fw_tracker_flush(&T, SEC + 200 * MS, ev, FW_TRACK_MAX), 0);
    assert_int_equal(fw_tracker_flush(&T, SEC + 400 * MS, ev, FW_TRACK_MAX), 0);
    /* 600 ms: gone, exactly once */
    assert_int_equal(fw_tracker_flush(&T, SEC + 600 * MS, ev, FW_TRACK_MAX), 1);
    assert_int_equal(ev[0].kind, FW_EV_DISAPPEARED);
    assert_int_equal(ev[0].track_id, id);
    assert_int_equal(ev[0].last_seen_us, SEC);
    assert_int_equal(fw_tracker_flush(&T, SEC + 800 * MS, ev, FW_TRACK_MAX), 0);
    assert_int_equal(fw_tracker_live(&T), 0);
    /* back near where it was: the same track reappears */
    fw_tracker_add(&T, 5.2f, 5.1f, 0.5f);
    assert_int_equal(fw_tracker_flush(&T, 3 * SEC, ev, FW_TRACK_MAX), 1);
    assert_int_equal(ev[0].kind, FW_EV_REAPPEARED);
    assert_int_equal(ev[0].track_id, id);
    assert_float_equal(ev[0].vx, 0, 1e-6);
    /* gone again, then something far away: a new track, not a reappearance */
    assert_int_equal(fw_tracker_flush(&T, 4 * SEC, ev, FW_TRACK_MAX), 1);
    assert_int_equal(ev[0].kind, FW_EV_DISAPPEARED);
    fw_tracker_add(&T, 15, 15, 0.5f);
    assert_int_equal(fw_tracker_flush(&T, 5 * SEC, ev, FW_TRACK_MAX), 1);
    assert_int_equal(ev[0].kind, FW_EV_APPEARED);
    assert_int_not_equal(ev[0].track_id, id);
}

static void test_window_full_is_counted(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    int i;
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    for (i = 0; i < FW_WINDOW_MAX; i++)
        assert_int_equal(fw_tracker_add(&T, 1, 1, 0.2f), 0);
    assert_int_equal(fw_tracker_add(&T, 1, 1, 0.2f), GADPP_ERR_NOSPC);
    assert_int_equal(fw_tracker_add(&T, 1, 1, 0.2f), GADPP_ERR_NOSPC);
    assert_int_equal(T.window_full, 2);
    assert_int_equal(fw_tracker_flush(&T, SEC, ev, FW_TRACK_MAX), 1);
    assert_int_equal(T.n_window, 0);
}

/* All slots live: a new obstacle is counted, not crashed into. Once some
 * are lost, the oldest lost slot is recycled with a fresh id. */
static void test_tracks_full_and_recycling(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    int i, k;
    int32_t first_id;
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    for (i = 0; i < FW_TRACK_MAX; i++)
        fw_tracker_add(&T, 3.0f * (gadpp_real)i, 0, 0.2f);
    assert_int_equal(fw_tracker_flush(&T, SEC, ev, FW_TRACK_MAX), FW_TRACK_MAX);
    first_id = ev[0].track_id;
    for (i = 0; i < FW_TRACK_MAX; i++)
        fw_tracker_add(&T, 3.0f * (gadpp_real)i, 0, 0.2f);
    fw_tracker_add(&T, 0, 50, 0.2f);
    assert_int_equal(fw_tracker_flush(&T, SEC + 200 * MS, ev, FW_TRACK_MAX), 0);
    assert_int_equal(T.tracks_full, 1);
    /* let every track go */
    k = fw_tracker_flush(&T, 2 * SEC, ev, FW_TRACK_MAX);
    assert_int_equal(k, FW_TRACK_MAX);
    for (i = 0; i < k; i++)
        assert_int_equal(ev[i].kind, FW_EV_DISAPPEARED);
    fw_tracker_add(&T, 0, 50, 0.2f);
    assert_int_equal(fw_tracker_flush(&T, 3 * SEC, ev, FW_TRACK_MAX), 1);
    assert_int_equal(ev[0].kind, FW_EV_APPEARED);
    assert_true(ev[0].track_id > first_id + FW_TRACK_MAX - 1);
    /* the recycled lost track (x = 0) is no longer there to reappear; its
     * neighbour at x = 3 still is */
    fw_tracker_add(&T, 0, 0, 0.2f);
    fw_tracker_add(&T, 3, 0, 0.2f);
    assert_int_equal(fw_tracker_flush(&T, 3 * SEC + 200 * MS, ev, FW_TRACK_MAX), 2);
    assert_int_equal(ev[0].kind, FW_EV_APPEARED);
    assert_int_equal(ev[1].kind, FW_EV_REAPPEARED);
    assert_int_equal(ev[1].track_id, first_id + 1);
}

static void test_snapshot_lists_live_tracks(void **state)
{
    fw_tracker_config c = tcfg();
    fw_event ev[FW_TRACK_MAX];
    (void)state;
    assert_int_equal(fw_tracker_init(&T, &c, 0), 0);
    assert_int_equal(fw_tracker_snapshot(&T, ev, FW_TRACK_MAX), 0);
    fw_tracker_add(&T, 1, 1, 0.2f);
    fw_tracker_add(&T, 8, 8, 0.2f);
    fw_tracker_flush(&T, SEC, ev, FW_TRACK_MAX);
    fw_tracker_add(&T, 8, 8, 0.2f);
    fw_tracker_flush(&T, SEC + 500 * MS, ev, FW_TRACK_MAX);
    fw_tracker_flush(&T, SEC + 700 * MS, ev, FW_TRACK_MAX); /* (1,1) lost */
    assert_int_equal(fw_tracker_snapshot(&T, ev, FW_TRACK_MAX), 1);
    assert_int_equal(ev[0].kind, FW_EV_PRESENT);
    assert_float_equal(ev[0].x, 8, 1e-6);
    assert_int_equal(fw_tracker_snapshot(&T, ev, 0), 0);
}

/* ---- the same, end to end: nodes sensing, the head alerting ---- */

static fake_net NET;

static int find_event(const fake_net *net, int from, int8_t kind, int snapshot_ok, int *at)
{
    int a, e;
    for (a = from; a < net->n_alerts; a++)
        for (e = 0; e < net->alerts[a].n; e++)
            if (net->alerts[a].kind[e] == kind && (snapshot_ok || !net->alerts[a].snapshot)) {
                if (at)
                    *at = a;
                return e;
            }
    return -1;
}

/* A 2x2 cluster watches an obstacle appear, move, vanish and come back; the
 * head says so in that order, once each, and its snapshots carry it. */
static void test_head_alerts_in_order(void **state)
{
    fw_config c = fake_config();
    fake_node *n[4];
    int a0, a1, a2, a3, e, i, from;
    int32_t id;
    (void)state;
    c.sense_noise = 0.02f;
    c.sense_pdetect = 0.9f;
    fake_net_init(&NET);
    n[0] = fake_add(&NET, 11, 3, 0, 0, &c, NULL);
    n[1] = fake_add(&NET, 12, 3, 4, 0, &c, NULL);
    n[2] = fake_add(&NET, 13, 3, 0, 4, &c, NULL);
    n[3] = fake_add(&NET, 14, 3, 4, 4, &c, NULL);
    for (i = 0; i < 4; i++)
        assert_non_null(n[i]);
    fake_run(&NET, SEC, 5 * MS);
    assert_int_equal(n[0]->fw.state, FW_STATE_HEAD);

    from = NET.n_alerts;
    fake_obstacle(&NET, 0, 2, 2, 0.5);
    fake_run(&NET, SEC, 5 * MS);
    e = find_event(&NET, from, FW_EV_APPEARED, 0, &a0);
    assert_true(e >= 0);
    id = NET.alerts[a0].id[e];
    assert_float_equal(NET.alerts[a0].x[e], 2, 0.1);
    assert_int_equal(NET.alerts[a0].sender, 11);
    assert_int_equal(NET.alerts[a0].cluster, 3);
    /* exactly one APPEARED despite four nodes seeing it */
    assert_int_equal(find_event(&NET, a0 + 1, FW_EV_APPEARED, 0, NULL), -1);

    fake_obstacle(&NET, 0, 3, 2, 0.5);
    fake_run(&NET, SEC, 5 * MS);
    e = find_event(&NET, a0 + 1, FW_EV_MOVED, 0, &a1);
    assert_true(e >= 0);
    assert_int_equal(NET.alerts[a1].id[e], id);
    assert_float_equal(NET.alerts[a1].x[e], 3, 0.1);

    NET.n_obs = 0;
    fake_run(&NET, 2 * SEC, 5 * MS);
    e = find_event(&NET, a1 + 1, FW_EV_DISAPPEARED, 0, &a2);
    assert_true(e >= 0);
    assert_int_equal(NET.alerts[a2].id[e], id);
    /* it vanished at t0; the alert came between lost_timeout and that plus
     * one sensing period and the aggregation delay */
    fake_obstacle(&NET, 0, 3, 2, 0.5);
    fake_run(&NET, SEC, 5 * MS);
    e = find_event(&NET, a2 + 1, FW_EV_REAPPEARED, 0, &a3);
    assert_true(e >= 0);
    assert_int_equal(NET.alerts[a3].id[e], id);
    assert_true(NET.alerts[a0].t < NET.alerts[a1].t);
    assert_true(NET.alerts[a1].t < NET.alerts[a2].t);
    assert_true(NET.alerts[a2].t < NET.alerts[a3].t);

    /* snapshots arrive every 2 s and list the live track */
    fake_run(&NET, 2500 * MS, 5 * MS);
    e = find_event(&NET, a3 + 1, FW_EV_PRESENT, 1, &a0);
    assert_true(e >= 0);
    assert_int_equal(NET.alerts[a0].snapshot, 1);
    assert_int_equal(NET.alerts[a0].id[e], id);
    /* the members never alerted */
    for (i = 0; i < NET.n_alerts; i++)
        assert_int_equal(NET.alerts[i].sender, 11);
    fake_net_free(&NET);
}

/* Latency from a change in the world to its alert, in the fake: bounded by
 * one sensing period plus the aggregation delay (plus a 5 ms step). */
static void test_alert_latency_bound(void **state)
{
    fw_config c = fake_config();
    int i, a, e;
    int64_t t0;
    (void)state;
    fake_net_init(&NET);
    assert_non_null(fake_add(&NET, 1, 0, 0, 0, &c, NULL));
    assert_non_null(fake_add(&NET, 2, 0, 3, 0, &c, NULL));
    fake_run(&NET, SEC, 5 * MS);
    for (i = 0; i < 5; i++) {
        fake_run(&NET, 37 * MS, 1 * MS); /* change at arbitrary phases */
        t0 = NET.now;
        fake_obstacle(&NET, 0, 1 + 0.5 * i, 1, 0.3);
        fake_run(&NET, 400 * MS, 1 * MS);
        e = find_event(&NET, 0, i == 0 ? FW_EV_APPEARED : FW_EV_MOVED, 0, &a);
        assert_true(e >= 0);
        assert_true(NET.alerts[a].t - t0 <= 200 * MS + 50 * MS + 1 * MS);
        NET.n_alerts = 0;
    }
    fake_net_free(&NET);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_rejects_bad_config),
        cmocka_unit_test(test_add_rejects_bad_detection),
        cmocka_unit_test(test_dedup_one_obstacle_three_nodes),
        cmocka_unit_test(test_two_obstacles_two_tracks),
        cmocka_unit_test(test_moved_beyond_threshold),
        cmocka_unit_test(test_fast_obstacle_keeps_its_track),
        cmocka_unit_test(test_disappear_after_timeout_then_reappear),
        cmocka_unit_test(test_window_full_is_counted),
        cmocka_unit_test(test_tracks_full_and_recycling),
        cmocka_unit_test(test_snapshot_lists_live_tracks),
        cmocka_unit_test(test_head_alerts_in_order),
        cmocka_unit_test(test_alert_latency_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
