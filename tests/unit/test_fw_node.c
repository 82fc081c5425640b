/* test_fw_node.c - the node state machine on the fake HAL: boot and config,
 * the sensor model (range, noise, detection probability, determinism),
 * head election, failover within the stated bound, split brain, and every
 * kind of bad input dropped and counted. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "fake_hal.h"
#include <fw/wire.h>
#include <gadpp/kdf.h>

#define MS 1000
#define SEC 1000000

static fake_net NET;

static void test_config_defaults_and_check(void **state)
{
    fw_config c;
    (void)state;
    memset(&c, 0, sizeof c);
    fw_config_defaults(&c);
    assert_int_equal(fw_config_check(&c), 0);
    assert_int_equal(c.sense_period_us, 200 * MS);
    assert_int_equal(c.hb_timeout_us, 600 * MS);
    assert_true(c.sense_noise == 0);
    c.sense_pdetect = 1.5f;
    assert_int_equal(fw_config_check(&c), GADPP_ERR_INVAL);
    c.sense_pdetect = 1;
    c.agg_delay_us = c.sense_period_us;
    assert_int_equal(fw_config_check(&c), GADPP_ERR_INVAL);
    c.agg_delay_us = 1;
    c.hb_timeout_us = c.hb_period_us;
    assert_int_equal(fw_config_check(&c), GADPP_ERR_INVAL);
    c.hb_timeout_us = 3 * c.hb_period_us;
    c.sense_noise = -0.1f;
    assert_int_equal(fw_config_check(&c), GADPP_ERR_INVAL);
    c.sense_noise = (gadpp_real)NAN;
    assert_int_equal(fw_config_check(&c), GADPP_ERR_INVAL);
}

static void test_init_rejects_bad_identity_and_config(void **state)
{
    fw_config c = fake_config();
    int rc = 0;
    (void)state;
    fake_net_init(&NET);
    assert_null(fake_add(&NET, 0, 0, 0, 0, &c, &rc));
    assert_int_equal(rc, GADPP_ERR_INVAL);
    assert_null(fake_add(&NET, 1000, 0, 0, 0, &c, &rc));
    assert_null(fake_add(&NET, 5, -1, 0, 0, &c, &rc));
    assert_null(fake_add(&NET, 5, 0, NAN, 0, &c, &rc));
    c.sense_pdetect = 2;
    assert_null(fake_add(&NET, 5, 0, 0, 0, &c, &rc));
    assert_int_equal(rc, GADPP_ERR_INVAL);
    fake_net_free(&NET);
}

/* Blank or corrupt flash reads as defaults; every boot counts, is saved, and
 * gives a new boot_id. */
static void test_boot_count_persists(void **state)
{
    fw_config junk;
    fake_node *n;
    int64_t b1;
    (void)state;
    fake_net_init(&NET);
    memset(&junk, 0xA5, sizeof junk);
    n = fake_add(&NET, 7, 0, 0, 0, &junk, NULL);
    assert_non_null(n);
    assert_int_equal(n->flash.magic, FW_CONFIG_MAGIC);
    assert_int_equal(n->flash.boot_count, 1);
    assert_int_equal(n->fw.cfg.sense_period_us, 200 * MS);
    assert_int_equal(n->flash.sense_period_us, 0); /* zeros saved, not defaults */
    b1 = n->fw.boot_id;
    assert_int_equal(fake_reboot(n), 0);
    assert_int_equal(n->flash.boot_count, 2);
    assert_int_equal(n->flash_saves, 2);
    assert_true(n->fw.boot_id != b1);
    assert_int_equal(n->fw.state, FW_STATE_LISTEN);
    fake_net_free(&NET);
}

static int decode_report(int i, gadpp_report_t *r, gadpp_detection_t *d)
{
    return fw_wire_decode_report(NET.reports[i].buf, (size_t)NET.reports[i].len, r, d, FW_DET_MAX);
}

/* Perfect sensor: exactly the obstacles whose edge is in range, at their
 * true place, reported at multiples of the period. */
static void test_sensing_range_perfect(void **state)
{
    fw_config c = fake_config();
    gadpp_report_t r;
    gadpp_detection_t d[FW_DET_MAX];
    int i;
    (void)state;
    fake_net_init(&NET);
    assert_non_null(fake_add(&NET, 3, 1, 10, 10, &c, NULL));
    fake_obstacle(&NET, 0, 13, 10, 0.5);    /* 3 m: in */
    fake_obstacle(&NET, 1, 10, 15.4, 0.5);  /* edge at 4.9 m: in */
    fake_obstacle(&NET, 2, 10, 15.6, 0.5);  /* edge at 5.1 m: out */
    fake_obstacle(&NET, 3, 30, 30, 1);      /* far */
    fake_run(&NET, SEC, 1 * MS);
    /* booted at 1.0 s: senses at 1.2, 1.4, 1.6, 1.8 */
    assert_int_equal(NET.n_reports, 4);
    for (i = 0; i < NET.n_reports; i++) {
        assert_int_equal(decode_report(i, &r, d), FW_WIRE_OK);
        assert_int_equal(r.node_id, 3);
        assert_int_equal(r.cluster_id, 1);
        assert_int_equal(r.sense_utime % (200 * MS), 0);
        assert_int_equal(r.n_detections, 2);
        assert_float_equal(d[0].x, 13, 1e-5);
        assert_float_equal(d[0].y, 10, 1e-5);
        assert_float_equal(d[0].range, 3, 1e-5);
        assert_float_equal(d[1].y, 15.4, 1e-5);
        assert_float_equal(d[1].radius, 0.5, 1e-6);
    }
    assert_int_equal(NET.nodes[0]->fw.stats.reports, 4);
    fake_net_free(&NET);
}

/* Noise and detection probability as configured, and the same stream for
 * the same seed and id. */
static void test_sensing_noise_and_pdetect(void **state)
{
    fw_config c = fake_config();
    gadpp_report_t r;
    gadpp_detection_t d[FW_DET_MAX];
    double sum = 0, sum2 = 0;
    int i, det = 0;
    (void)state;
    c.sense_noise = 0.1f;
    c.sense_pdetect = 0.5f;
    c.sense_period_us = 10 * MS;
    c.agg_delay_us = 2 * MS;
    c.lost_timeout_us = 30 * MS;
    c.seed = 99;
    fake_net_init(&NET);
    assert_non_null(fake_add(&NET, 4, 0, 0, 0, &c, NULL));
    fake_obstacle(&NET, 0, 1, 0, 0.2);
    fake_run(&NET, 20 * SEC, 1 * MS); /* 2000 samples */
    assert_in_range(NET.n_reports, 1990, 2010);
    for (i = 0; i < NET.n_reports; i++) {
        assert_int_equal(decode_report(i, &r, d), FW_WIRE_OK);
        if (r.n_detections) {
            double e = d[0].x - 1;
            det++;
            sum += e;
            sum2 += e * e;
        }
    }
    assert_in_range(det * 1000 / NET.n_reports, 450, 550);
    assert_true(fabs(sum / det) < 0.015);
    assert_true(fabs(sqrt(sum2 / det) - 0.1) < 0.012);

    {   /* determinism: a second node with the same id and seed, fresh net */
        int n1 = NET.n_reports, k1 = 0, k2 = 0, same = 1;
        uint8_t counts[4096];
        for (i = 0; i < n1 && i < 4096; i++) {
            decode_report(i, &r, d);
            counts[i] = (uint8_t)r.n_detections;
            k1 += r.n_detections;
        }
        fake_net_free(&NET);
        fake_net_init(&NET);
        assert_non_null(fake_add(&NET, 4, 0, 0, 0, &c, NULL));
        fake_obstacle(&NET, 0, 1, 0, 0.2);
        fake_run(&NET, 20 * SEC, 1 * MS);
        for (i = 0; i < NET.n_reports && i < n1; i++) {
            decode_report(i, &r, d);
            same &= counts[i] == r.n_detections;
            k2 += r.n_detections;
        }
        assert_true(same);
        assert_int_equal(k1, k2);
        fake_net_free(&NET);
        c.seed = 100;
        fake_net_init(&NET);
        assert_non_null(fake_add(&NET, 4, 0, 0, 0, &c, NULL));
        fake_obstacle(&NET, 0, 1, 0, 0.2);
        fake_run(&NET, 20 * SEC, 1 * MS);
        same = 1;
        for (i = 0; i < NET.n_reports && i < n1; i++) {
            decode_report(i, &r, d);
            same &= counts[i] == r.n_detections;
        }
        assert_false(same);
    }
    fake_net_free(&NET);
}

static void test_sensor_failure_is_reported(void **state)
{
    fw_config c = fake_config();
    fake_node *n;
    (void)state;
    fake_net_init(&NET);
    n = fake_add(&NET, 4, 0, 0, 0, &c, NULL);
    n->fail_sense = GADPP_ERR_RANGE;
    NET.now = n->fw.next_sense_us;
    assert_int_equal(fw_node_tick(&n->fw), GADPP_ERR_RANGE);
    fake_net_free(&NET);
}

static fake_node *three_nodes(fw_config *c, fake_node **n)
{
    fake_net_init(&NET);
    n[0] = fake_add(&NET, 5, 0, 0, 0, c, NULL);
    n[1] = fake_add(&NET, 3, 0, 2, 0, c, NULL);
    n[2] = fake_add(&NET, 9, 0, 4, 0, c, NULL);
    /* another cluster on the same air: must not interfere */
    n[3] = fake_add(&NET, 1, 1, 50, 50, c, NULL);
    return n[1];
}

/* After listening, the lowest live id leads with term 1; the others
 * follow it; the other cluster elects its own. */
static void test_election_lowest_id(void **state)
{
    fw_config c = fake_config();
    fake_node *n[4];
    (void)state;
    three_nodes(&c, n);
    fake_run(&NET, 300 * MS, 5 * MS);
    assert_int_equal(n[1]->fw.state, FW_STATE_LISTEN); /* still listening */
    fake_run(&NET, 700 * MS, 5 * MS);
    assert_int_equal(n[1]->fw.state, FW_STATE_HEAD);
    assert_int_equal(n[1]->fw.head_term, 1);
    assert_int_equal(n[0]->fw.state, FW_STATE_MEMBER);
    assert_int_equal(n[0]->fw.head_id, 3);
    assert_int_equal(n[2]->fw.head_id, 3);
    assert_int_equal(n[2]->fw.head_term, 1);
    assert_int_equal(n[3]->fw.state, FW_STATE_HEAD);
    assert_int_equal(n[1]->fw.stats.takeovers, 1);
    assert_int_equal(n[0]->fw.stats.takeovers, 0);
    assert_true(n[0]->fw.stats.rx_foreign > 0);
    assert_int_equal(n[0]->fw.stats.rx_malformed + n[0]->fw.stats.rx_replayed, 0);
    fake_net_free(&NET);
}

/* The head dies: the next lowest id takes over within hb_period +
 * hb_timeout + FW_TICK_US, with a higher term, announces itself with a
 * snapshot that carries the shadowed track, and keeps alerting. A restarted
 * old head does not depose it. */
static void test_failover_within_bound(void **state)
{
    fw_config c = fake_config();
    fake_node *n[4];
    int64_t t_kill, bound;
    int a, from, found = -1, e;
    int32_t track;
    (void)state;
    three_nodes(&c, n);
    fake_obstacle(&NET, 0, 2, 1, 0.3);
    fake_run(&NET, 2 * SEC, 5 * MS);
    assert_int_equal(n[1]->fw.state, FW_STATE_HEAD);
    assert_true(NET.n_alerts > 0);
    track = NET.alerts[0].id[0];
    from = NET.n_alerts;
    n[1]->dead = 1;
    t_kill = NET.now;
    bound = n[0]->fw.cfg.hb_period_us + n[0]->fw.cfg.hb_timeout_us + FW_TICK_US;
    fake_run(&NET, 2 * SEC, 1 * MS);
    assert_int_equal(n[0]->fw.state, FW_STATE_HEAD);
    assert_int_equal(n[0]->fw.head_term, 2);
    assert_int_equal(n[2]->fw.head_id, 5);
    assert_int_equal(n[2]->fw.head_term, 2);
    for (a = from; a < NET.n_alerts; a++)
        if (NET.alerts[a].sender == 5) {
            found = a;
            break;
        }
    assert_true(found >= 0);
    assert_int_equal(NET.alerts[found].snapshot, 1);
    assert_int_equal(NET.alerts[found].term, 2);
    assert_true(NET.alerts[found].t - t_kill <= bound);
    assert_true(NET.alerts[found].t - t_kill >= n[0]->fw.cfg.hb_timeout_us - n[0]->fw.cfg.hb_period_us);
    assert_int_equal(NET.alerts[found].n, 1);
    assert_int_equal(NET.alerts[found].id[0], track); /* the shadow knew it */
    /* alerts continue from the new head: the obstacle moves */
    from = NET.n_alerts;
    fake_obstacle(&NET, 0, 2.6, 1, 0.3);
    fake_run(&NET, SEC, 5 * MS);
    for (e = -1, a = from; a < NET.n_alerts && e < 0; a++)
        if (!NET.alerts[a].snapshot && NET.alerts[a].kind[0] == FW_EV_MOVED)
            e = a;
    assert_true(e >= 0);
    assert_int_equal(NET.alerts[e].sender, 5);
    assert_int_equal(NET.alerts[e].term, 2);
    assert_int_equal(NET.alerts[e].id[0], track);
    /* the old head comes back: it follows, it does not take over */
    assert_int_equal(fake_reboot(n[1]), 0);
    fake_run(&NET, 2 * SEC, 5 * MS);
    assert_int_equal(n[1]->fw.state, FW_STATE_MEMBER);
    assert_int_equal(n[1]->fw.head_id, 5);
    assert_int_equal(n[0]->fw.state, FW_STATE_HEAD);
    assert_int_equal(n[0]->fw.stats.rx_replayed, 0); /* new boot_id accepted */
    fake_net_free(&NET);
}

/* A partition makes two heads of the same term; when it heals, the higher
 * id steps down and exactly one head remains. */
static void test_split_brain_resolves(void **state)
{
    fw_config c = fake_config();
    fake_node *a, *b;
    (void)state;
    fake_net_init(&NET);
    a = fake_add(&NET, 3, 0, 0, 0, &c, NULL);
    b = fake_add(&NET, 6, 0, 1, 0, &c, NULL);
    b->side = 1;
    fake_run(&NET, SEC, 5 * MS);
    assert_int_equal(a->fw.state, FW_STATE_HEAD);
    assert_int_equal(b->fw.state, FW_STATE_HEAD);
    assert_int_equal(a->fw.head_term, b->fw.head_term);
    b->side = 0;
    fake_run(&NET, SEC, 5 * MS);
    assert_int_equal(a->fw.state, FW_STATE_HEAD);
    assert_int_equal(b->fw.state, FW_STATE_MEMBER);
    assert_int_equal(b->fw.head_id, 3);
    assert_int_equal(b->fw.stats.stepdowns, 1);
    fake_net_free(&NET);
}

/* ---- bad input ---- */

static int make_report(uint8_t *buf, int32_t sender, int64_t seq, int64_t utime, int64_t boot,
                       int32_t cluster, double x)
{
    fw_wire_hdr h;
    gadpp_detection_t d;
    h.sender = sender;
    h.seq = seq;
    h.utime = utime;
    h.boot_id = boot;
    d.x = x;
    d.y = 1;
    d.radius = 0.5;
    d.range = 1;
    return fw_wire_encode_report(buf, FW_RADIO_MTU, &h, cluster, utime, &d, 1);
}

static void test_bad_input_dropped_and_counted(void **state)
{
    fw_config c = fake_config();
    fake_node *n;
    fw_node *fw;
    static uint8_t buf[FW_RADIO_MTU], junk[300];
    int len, i, rc;
    int64_t t;
    (void)state;
    fake_net_init(&NET);
    n = fake_add(&NET, 2, 0, 0, 0, &c, NULL);
    fw = &n->fw;
    t = fw->window_us; /* reports of the instant being collected */

    /* a good report from node 8 */
    len = make_report(buf, 8, 10, t, 77, 0, 1.0);
    assert_true(len > 0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), 0);
    assert_int_equal(fw->stats.rx_ok, 1);
    /* the same bytes again, and an older seq: replays */
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) < 0);
    len = make_report(buf, 8, 9, t, 77, 0, 1.0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) < 0);
    assert_int_equal(fw->stats.rx_replayed, 2);
    /* a new boot_id with an older utime: a replay of an old boot */
    len = make_report(buf, 8, 1, t - 5 * SEC, 76, 0, 1.0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) < 0);
    assert_int_equal(fw->stats.rx_replayed, 3);
    /* a new boot with a newer utime resets the seq: accepted */
    len = make_report(buf, 8, 1, t + 1, 78, 0, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), 0);
    assert_int_equal(fw->stats.rx_ok, 2);
    /* back to the older boot 77 with a newer utime: its seqs stay closed
     * (else seq 10 of boot 77 would be accepted a second time) */
    len = make_report(buf, 8, 10, t + 2, 77, 0, 1.0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) < 0);
    assert_int_equal(fw->stats.rx_replayed, 4);
    assert_int_equal(fw->stats.rx_ok, 2);

    /* every truncation of a valid report */
    len = make_report(buf, 8, 100, t + 2, 78, 0, 1.0);
    for (i = 0; i < len; i++)
        assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)i), FW_WIRE_MALFORMED);
    assert_int_equal(fw->stats.rx_malformed, (uint32_t)len);
    /* trailing byte; wrong channel; random garbage */
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len + 1), FW_WIRE_MALFORMED);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_HEARTBEAT, buf, (size_t)len), FW_WIRE_MALFORMED);
    assert_int_equal(fw_node_on_message(fw, (fw_chan)42, buf, (size_t)len), FW_WIRE_MALFORMED);
    for (i = 0; i < (int)sizeof junk; i++)
        junk[i] = (uint8_t)(i * 151 + 7);
    for (i = 0; i < 50; i++) {
        rc = fw_node_on_message(fw, i % 2 ? FW_CHAN_REPORT : FW_CHAN_HEARTBEAT, junk + i, sizeof junk - (size_t)i);
        assert_int_equal(rc, FW_WIRE_MALFORMED);
    }
    assert_int_equal(fw->stats.rx_malformed, (uint32_t)len + 3 + 50);
    /* a valid type hash followed by garbage */
    memcpy(junk, buf, 8);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, junk, sizeof junk), FW_WIRE_MALFORMED);

    /* unknown version: patch the version field (right after the hash) */
    len = make_report(buf, 8, 101, t + 3, 78, 0, 1.0);
    buf[9] = 2;
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), FW_WIRE_VERSION);
    assert_int_equal(fw->stats.rx_bad_version, 1);
    /* out-of-range values */
    len = make_report(buf, 8, 102, t + 3, 78, 0, NAN);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), FW_WIRE_INVALID);
    len = make_report(buf, 1000, 1, t + 3, 78, 0, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), FW_WIRE_INVALID);
    len = make_report(buf, 0, 1, t + 3, 78, 0, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), FW_WIRE_INVALID);
    assert_int_equal(fw->stats.rx_invalid, 3);
    /* another cluster's report and our own looped back: ignored, not drops */
    len = make_report(buf, 8, 103, t + 3, 78, 5, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), 0);
    len = make_report(buf, 2, 1, t + 3, fw->boot_id, 0, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), 0);
    assert_int_equal(fw->stats.rx_foreign, 1);
    assert_int_equal(fw->stats.rx_self, 1);
    /* oversize frame reported by the HAL */
    n->recv_nospc = 1;
    assert_int_equal(fw_node_step(fw), 0);
    assert_int_equal(fw->stats.rx_oversize, 1);
    /* the two accepted reports are the only detections in the window */
    assert_int_equal(fw->tracker.n_window, 2);
    assert_int_equal(fw->stats.rx_ok, 2);
    fake_net_free(&NET);
}


/* With keys (fw_node_set_keys), the node logic signs what it sends under
 * the cluster key (reports, heartbeats) and refuses its cluster's messages
 * without a valid MAC under it, before anything in them is believed: a
 * forged seq does not move the replay window, and a forgery in the node's
 * own name counts as one. Another cluster's traffic stays unchecked. */
static void test_keys_sign_and_check(void **state)
{
    fw_config c = fake_config();
    fake_node *n;
    fw_node *fw;
    static uint8_t buf[FW_RADIO_MTU];
    uint8_t master[GADPP_AUTH_KEY_LEN], kn[GADPP_AUTH_KEY_LEN], kc[GADPP_AUTH_KEY_LEN],
        kc1[GADPP_AUTH_KEY_LEN];
    gadpp_auth_key cluster0, cluster1, node2;
    int len, i;
    int64_t t;
    (void)state;
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++)
        master[i] = (uint8_t)(i * 7 + 1);
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_NODE, 2, kn), 0);
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_CLUSTER, 0, kc), 0);
    assert_int_equal(gadpp_kdf_derive(master, GADPP_KEY_CLUSTER, 1, kc1), 0);
    assert_int_equal(gadpp_auth_key_init(&cluster0, kc, sizeof kc), 0);
    assert_int_equal(gadpp_auth_key_init(&cluster1, kc1, sizeof kc1), 0);
    assert_int_equal(gadpp_auth_key_init(&node2, kn, sizeof kn), 0);
    fake_net_init(&NET);
    n = fake_add(&NET, 2, 0, 0, 0, &c, NULL);
    fw = &n->fw;
    assert_int_equal(fw_node_set_keys(fw, kn, NULL), GADPP_ERR_INVAL);
    assert_int_equal(fw_node_set_keys(fw, kn, kc), 0);
    assert_int_equal(fw->keyed, 1);
    t = fw->window_us;

    /* unsigned, and signed under another cluster's key: refused */
    len = make_report(buf, 8, 1000, t, 77, 0, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_auth_sign(&cluster1, buf, (size_t)len), 0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), GADPP_ERR_AUTH);
    assert_int_equal(fw->stats.rx_auth_failed, 2);
    /* the forged seq 1000 did not move node 8's window: its seq 10 passes */
    len = make_report(buf, 8, 10, t, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&cluster0, buf, (size_t)len), 0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), 0);
    assert_int_equal(fw->stats.rx_ok, 1);
    /* one bit flipped after signing */
    len = make_report(buf, 8, 11, t, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&cluster0, buf, (size_t)len), 0);
    buf[len - 1] ^= 1;
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), GADPP_ERR_AUTH);
    /* a forgery in the node's own name: an auth failure, not a loopback */
    len = make_report(buf, 2, 5, t, fw->boot_id, 0, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), GADPP_ERR_AUTH);
    assert_int_equal(fw->stats.rx_auth_failed, 4);
    assert_int_equal(fw->stats.rx_self, 0);
    /* another cluster's, unsigned: foreign, not checked */
    len = make_report(buf, 9, 1, t, 78, 5, 1.0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), 0);
    assert_int_equal(fw->stats.rx_foreign, 1);
    assert_int_equal(fw->stats.rx_auth_failed, 4);
    assert_int_equal(fw->tracker.n_window, 1);

    /* what it sends verifies under the cluster key, not its node key */
    fake_run(&NET, 2 * SEC, 10000);
    assert_true(NET.n_reports > 0);
    for (i = 0; i < NET.n_reports; i++) {
        assert_int_equal(gadpp_auth_verify(&cluster0, NET.reports[i].buf, (size_t)NET.reports[i].len), 0);
        assert_int_equal(gadpp_auth_verify(&node2, NET.reports[i].buf, (size_t)NET.reports[i].len),
                         GADPP_ERR_AUTH);
    }
    /* keys off again: nothing checked */
    assert_int_equal(fw_node_set_keys(fw, NULL, NULL), 0);
    assert_int_equal(fw->keyed, 0);
    fake_net_free(&NET);
}

/* Key rotation (fw/node.h): the next epoch's keys are accepted from
 * accept_from, sign from sign_from, and the old ones are refused from
 * old_until on. */
static void test_key_rotation(void **state)
{
    fw_config c = fake_config();
    fake_node *n;
    fw_node *fw;
    static uint8_t buf[FW_RADIO_MTU];
    uint8_t m1[GADPP_AUTH_KEY_LEN], m2[GADPP_AUTH_KEY_LEN], kn1[GADPP_AUTH_KEY_LEN],
        kc1[GADPP_AUTH_KEY_LEN], kn2[GADPP_AUTH_KEY_LEN], kc2[GADPP_AUTH_KEY_LEN];
    gadpp_auth_key c1, c2;
    gadpp_key_schedule s;
    int len, i, first;
    int64_t seq = 1;
    (void)state;
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++) {
        m1[i] = (uint8_t)(i * 7 + 1);
        m2[i] = (uint8_t)(i * 11 + 5);
    }
    assert_int_equal(gadpp_kdf_derive(m1, GADPP_KEY_NODE, 2, kn1), 0);
    assert_int_equal(gadpp_kdf_derive(m1, GADPP_KEY_CLUSTER, 0, kc1), 0);
    assert_int_equal(gadpp_kdf_derive(m2, GADPP_KEY_NODE, 2, kn2), 0);
    assert_int_equal(gadpp_kdf_derive(m2, GADPP_KEY_CLUSTER, 0, kc2), 0);
    assert_int_equal(gadpp_auth_key_init(&c1, kc1, sizeof kc1), 0);
    assert_int_equal(gadpp_auth_key_init(&c2, kc2, sizeof kc2), 0);
    fake_net_init(&NET);
    n = fake_add(&NET, 2, 0, 0, 0, &c, NULL);
    fw = &n->fw;
    s.accept_from_us = NET.now + SEC;
    s.sign_from_us = NET.now + 2 * SEC;
    s.old_until_us = NET.now + 3 * SEC;
    /* not keyed yet, or a schedule out of order: refused */
    assert_int_equal(fw_node_set_next_keys(fw, kn2, kc2, &s), GADPP_ERR_INVAL);
    assert_int_equal(fw_node_set_keys(fw, kn1, kc1), 0);
    s.sign_from_us = s.old_until_us + 1;
    assert_int_equal(fw_node_set_next_keys(fw, kn2, kc2, &s), GADPP_ERR_INVAL);
    assert_int_equal(fw->rotating, 0);
    s.sign_from_us = NET.now + 2 * SEC;
    assert_int_equal(fw_node_set_next_keys(fw, kn2, kc2, &s), 0);
    assert_int_equal(fw->rotating, 1);

    /* before accept_from: the next key is refused, the current one taken */
    len = make_report(buf, 8, seq++, fw->window_us, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&c2, buf, (size_t)len), 0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), GADPP_ERR_AUTH);
    len = make_report(buf, 8, seq++, fw->window_us, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&c1, buf, (size_t)len), 0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) != GADPP_ERR_AUTH);
    assert_int_equal(fw->stats.rx_auth_failed, 1);

    /* overlap, old signing: both taken; what it sends is under the old key */
    first = NET.n_reports;
    fake_run(&NET, SEC + 500 * MS, 10000);
    assert_true(NET.now >= s.accept_from_us && NET.now < s.sign_from_us);
    assert_true(NET.n_reports > first);
    for (i = first; i < NET.n_reports; i++)
        assert_int_equal(gadpp_auth_verify(&c1, NET.reports[i].buf, (size_t)NET.reports[i].len), 0);
    len = make_report(buf, 8, seq++, fw->window_us, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&c2, buf, (size_t)len), 0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) != GADPP_ERR_AUTH);
    len = make_report(buf, 8, seq++, fw->window_us, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&c1, buf, (size_t)len), 0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) != GADPP_ERR_AUTH);

    /* after sign_from: it signs with the next key; a late old one is taken */
    fake_run(&NET, 600 * MS, 10000);
    assert_true(NET.now > s.sign_from_us);
    first = NET.n_reports;
    fake_run(&NET, 500 * MS, 10000);
    assert_true(NET.now < s.old_until_us);
    assert_true(NET.n_reports > first);
    for (i = first; i < NET.n_reports; i++)
        assert_int_equal(gadpp_auth_verify(&c2, NET.reports[i].buf, (size_t)NET.reports[i].len), 0);
    len = make_report(buf, 8, seq++, fw->window_us, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&c1, buf, (size_t)len), 0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) != GADPP_ERR_AUTH);
    assert_int_equal(fw->stats.rx_auth_failed, 1);

    /* from old_until: the old key is refused, the next one is the only one */
    fake_run(&NET, 500 * MS, 10000);
    assert_true(NET.now >= s.old_until_us);
    len = make_report(buf, 8, seq++, fw->window_us, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&c1, buf, (size_t)len), 0);
    assert_int_equal(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len), GADPP_ERR_AUTH);
    assert_int_equal(fw->rotating, 0);
    assert_int_equal(fw->stats.rx_auth_failed, 2);
    len = make_report(buf, 8, seq++, fw->window_us, 77, 0, 1.0);
    assert_int_equal(gadpp_auth_sign(&c2, buf, (size_t)len), 0);
    assert_true(fw_node_on_message(fw, FW_CHAN_REPORT, buf, (size_t)len) != GADPP_ERR_AUTH);
    assert_int_equal(fw->stats.rx_auth_failed, 2);
    fake_net_free(&NET);
}

/* A stale report (an instant already flushed) is counted and not merged. */
static void test_stale_report(void **state)
{
    fw_config c = fake_config();
    static uint8_t buf[FW_RADIO_MTU];
    fake_node *n;
    int len;
    (void)state;
    fake_net_init(&NET);
    n = fake_add(&NET, 2, 0, 0, 0, &c, NULL);
    fake_run(&NET, SEC, 5 * MS);
    len = make_report(buf, 8, 1, n->fw.window_us - 200 * MS, 1, 0, 1.0);
    assert_int_equal(fw_node_on_message(&n->fw, FW_CHAN_REPORT, buf, (size_t)len), 0);
    assert_int_equal(n->fw.stats.rx_stale, 1);
    assert_int_equal(n->fw.tracker.n_window, 0);
    fake_net_free(&NET);
}

/* A garbage storm on the air while a cluster works changes nothing. */
static void test_garbage_storm_harmless(void **state)
{
    fw_config c = fake_config();
    fake_node *n[3];
    static uint8_t junk[64];
    int i, k;
    gadpp_rng r;
    (void)state;
    fake_net_init(&NET);
    n[0] = fake_add(&NET, 1, 0, 0, 0, &c, NULL);
    n[1] = fake_add(&NET, 2, 0, 2, 0, &c, NULL);
    n[2] = fake_add(&NET, 3, 0, 4, 0, &c, NULL);
    gadpp_rng_seed(&r, 5);
    for (k = 0; k < 200; k++) {
        for (i = 0; i < (int)sizeof junk; i++)
            junk[i] = (uint8_t)gadpp_rng_next(&r);
        for (i = 0; i < 3; i++)
            fw_node_on_message(&n[i]->fw, k % 2 ? FW_CHAN_REPORT : FW_CHAN_HEARTBEAT, junk,
                               1 + (size_t)(k % 63));
        fake_run(&NET, 10 * MS, 5 * MS);
    }
    assert_int_equal(n[0]->fw.state, FW_STATE_HEAD);
    for (i = 0; i < 3; i++) {
        assert_int_equal(n[i]->fw.stats.rx_malformed, 200);
        assert_int_equal(n[i]->fw.stats.rx_replayed, 0);
    }
    assert_int_equal(NET.alerts[NET.n_alerts - 1].n, 0); /* no phantom tracks */
    fake_net_free(&NET);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_defaults_and_check),
        cmocka_unit_test(test_init_rejects_bad_identity_and_config),
        cmocka_unit_test(test_boot_count_persists),
        cmocka_unit_test(test_sensing_range_perfect),
        cmocka_unit_test(test_sensing_noise_and_pdetect),
        cmocka_unit_test(test_sensor_failure_is_reported),
        cmocka_unit_test(test_election_lowest_id),
        cmocka_unit_test(test_failover_within_bound),
        cmocka_unit_test(test_split_brain_resolves),
        cmocka_unit_test(test_bad_input_dropped_and_counted),
        cmocka_unit_test(test_stale_report),
        cmocka_unit_test(test_garbage_storm_harmless),
        cmocka_unit_test(test_keys_sign_and_check),
        cmocka_unit_test(test_key_rotation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
