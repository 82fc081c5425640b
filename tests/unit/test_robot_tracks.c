/* test_robot_tracks.c - which tracks_t messages (the base station's
 * tracked movers on GADPP_TRACKS) the robot believes (robot/tracks_accept.c),
 * and what the safety rule gets from them through the sim. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/auth.h>
#include <gadpp_msgs/channels.h>

#include "../../robot/sim.h"
#include "../../robot/tracks_accept.h"

static gadpp_track_t g_t[80];
static int64_t g_now_us;

static int64_t now_us(void *ctx)
{
    (void)ctx;
    return g_now_us;
}

/* n tracks around (5, 5), sighted at utime. */
static gadpp_tracks_t make(int64_t seq, int64_t boot, int64_t utime, int n)
{
    gadpp_tracks_t m;
    int i;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = GADPP_SENDER_BASESTATION;
    m.hdr.seq = seq;
    m.hdr.boot_id = boot;
    m.hdr.utime = utime;
    for (i = 0; i < n; i++) {
        memset(&g_t[i], 0, sizeof g_t[i]);
        g_t[i].id = 10 + i;
        g_t[i].x = 5 + 0.1 * i;
        g_t[i].y = 5;
        g_t[i].vx = 0.5;
        g_t[i].radius = 0.5;
        g_t[i].pos_sigma = 0.15;
        g_t[i].vel_sigma = 0.3;
        g_t[i].utime = utime - 200000;
    }
    m.n_tracks = (int16_t)n;
    m.tracks = g_t;
    return m;
}

static unsigned char *encode(const gadpp_tracks_t *m, size_t *len, const gadpp_auth_key *key)
{
    int n = gadpp_tracks_t_encoded_size(m);
    unsigned char *b = malloc((size_t)n);
    assert_non_null(b);
    assert_int_equal(gadpp_tracks_t_encode(b, 0, n, m), n);
    if (key)
        assert_int_equal(gadpp_auth_sign(key, b, (size_t)n), 0);
    *len = (size_t)n;
    return b;
}

static robot_tracks_verdict offer(robot_tracks_accept *a, const gadpp_tracks_t *m,
                                  const gadpp_auth_key *key)
{
    size_t len;
    unsigned char *b = encode(m, &len, key);
    robot_tracks_verdict v = robot_tracks_accept_bytes(a, b, len);
    free(b);
    return v;
}

static gadpp_auth_key g_key, g_other;
/* The robot's keyring holding g_key as its K_path (as a robot.key file would). */
static gadpp_keyring g_ring;

static void keys(void)
{
    uint8_t kb[GADPP_AUTH_KEY_LEN], ob[GADPP_AUTH_KEY_LEN];
    gadpp_keyset ks;
    char err[200];
    memset(kb, 0x42, sizeof kb);
    memset(ob, 0x17, sizeof ob);
    assert_int_equal(gadpp_auth_key_init(&g_key, kb, sizeof kb), 0);
    assert_int_equal(gadpp_auth_key_init(&g_other, ob, sizeof ob), 0);
    memset(&ks, 0, sizeof ks);
    ks.n = 1;
    ks.rec[0].kind = GADPP_KEY_PATH;
    memcpy(ks.rec[0].key, kb, sizeof kb);
    assert_int_equal(gadpp_keyring_init(&g_ring, &ks, err, sizeof err), 0);
}

static robot_tracks_accept *new_acc(const gadpp_auth_key *key)
{
    static robot_tracks_accept a;
    robot_tracks_accept_config k;
    char err[200];
    memset(&k, 0, sizeof k);
    k.field_x1 = 10;
    k.field_y1 = 10;
    assert_true(key == NULL || key == &g_key); /* the ring holds g_key only */
    k.keys = key ? &g_ring : NULL;
    assert_int_equal(robot_tracks_accept_init(&a, &k, err, sizeof err), 0);
    g_now_us = 20000000;
    robot_tracks_accept_set_clock(&a, now_us, NULL);
    return &a;
}

static void test_config_errors(void **state)
{
    robot_tracks_accept a;
    robot_tracks_accept_config k;
    char err[200];
    (void)state;
    memset(&k, 0, sizeof k);
    assert_int_equal(robot_tracks_accept_init(&a, &k, err, sizeof err), -1);
    assert_non_null(strstr(err, "field"));
    k.field_x1 = NAN;
    k.field_y1 = 10;
    assert_int_equal(robot_tracks_accept_init(&a, &k, err, sizeof err), -1);
}

/* A signed, fresh message is accepted and becomes NET tracks in seconds. */
static void test_valid_accepted(void **state)
{
    robot_tracks_accept *a;
    gadpp_tracks_t m;
    (void)state;
    keys();
    a = new_acc(&g_key);
    m = make(1, 7, g_now_us, 3);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_OK);
    assert_int_equal(a->n_tracks, 3);
    assert_int_equal(a->tracks[2].id, 12);
    assert_int_equal(a->tracks[0].source, ROBOT_TRACK_NET);
    assert_true(fabs(a->tracks[1].x - 5.1) < 1e-12);
    assert_true(a->tracks[0].vel_sigma == 0.3 && a->tracks[0].pos_sigma == 0.15);
    assert_true(fabs(a->tracks[0].t - 19.8) < 1e-9);
    assert_int_equal(a->counts[ROBOT_TRACKS_OK], 1);
    assert_int_equal(robot_tracks_accept_rejected(a), 0);
    /* an empty field is a picture too: it replaces the old one */
    m = make(2, 7, g_now_us, 0);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_OK);
    assert_int_equal(a->n_tracks, 0);
}

/* Unsigned, signed with another key, or altered after signing: refused as
 * auth and counted; the picture and the replay window stay as they were
 * (a forged seq far ahead does not silence the genuine sender). */
static void test_forged_refused(void **state)
{
    robot_tracks_accept *a;
    gadpp_tracks_t m;
    size_t len;
    unsigned char *b;
    (void)state;
    keys();
    a = new_acc(&g_key);
    m = make(1, 7, g_now_us, 2);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_OK);
    m = make(1000, 7, g_now_us, 5);
    assert_int_equal(offer(a, &m, NULL), ROBOT_TRACKS_AUTH);
    assert_int_equal(offer(a, &m, &g_other), ROBOT_TRACKS_AUTH);
    b = encode(&m, &len, &g_key);
    b[len / 2] ^= 1; /* a bit flipped in a track after signing */
    assert_int_equal(robot_tracks_accept_bytes(a, b, len), ROBOT_TRACKS_AUTH);
    free(b);
    assert_int_equal(a->counts[ROBOT_TRACKS_AUTH], 3);
    assert_int_equal(a->n_tracks, 2);
    assert_non_null(strstr(a->reason, "MAC"));
    m = make(2, 7, g_now_us, 1);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_OK);
    assert_int_equal(a->n_tracks, 1);
}

/* The same message again, an older seq, an older boot after a restart, and
 * a recording replayed after the freshness window: refused and counted. */
static void test_replayed_refused(void **state)
{
    robot_tracks_accept *a;
    gadpp_tracks_t m;
    size_t len;
    unsigned char *rec;
    (void)state;
    keys();
    a = new_acc(&g_key);
    m = make(5, 7, g_now_us, 2);
    rec = encode(&m, &len, &g_key);
    assert_int_equal(robot_tracks_accept_bytes(a, rec, len), ROBOT_TRACKS_OK);
    assert_int_equal(robot_tracks_accept_bytes(a, rec, len), ROBOT_TRACKS_REPLAY);
    m = make(4, 7, g_now_us, 2);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_REPLAY);
    /* a restart of the base station (a new boot id, later) is believed... */
    m = make(1, 8, g_now_us + 1000, 2);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_OK);
    /* ...and the old boot's recording is not, even with a newer seq */
    m = make(6, 7, g_now_us, 2);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_REPLAY);
    assert_int_equal(a->counts[ROBOT_TRACKS_REPLAY], 3);
    /* at a restarted robot (no window), 20 s later: the freshness window */
    a = new_acc(&g_key);
    g_now_us += 20000000;
    assert_int_equal(robot_tracks_accept_bytes(a, rec, len), ROBOT_TRACKS_CLOCK);
    assert_int_equal(a->counts[ROBOT_TRACKS_CLOCK], 1);
    assert_int_equal(a->n_tracks, 0);
    free(rec);
}

/* Truncated, padded, garbage, a wrong type, and bad contents: refused and
 * counted, never decoded past the bytes. */
static void test_malformed_refused(void **state)
{
    robot_tracks_accept *a;
    gadpp_tracks_t m;
    size_t len, cut;
    unsigned char *b, *c;
    long decode = 0;
    (void)state;
    keys();
    a = new_acc(&g_key);
    m = make(1, 7, g_now_us, 4);
    b = encode(&m, &len, &g_key);
    for (cut = 0; cut < len; cut += 7) {
        assert_int_equal(robot_tracks_accept_bytes(a, b, cut), ROBOT_TRACKS_DECODE);
        decode++;
    }
    c = malloc(len + 1);
    assert_non_null(c);
    memcpy(c, b, len);
    c[len] = 0;
    assert_int_equal(robot_tracks_accept_bytes(a, c, len + 1), ROBOT_TRACKS_DECODE);
    decode++;
    c[0] ^= 0xff; /* the type fingerprint */
    assert_int_equal(robot_tracks_accept_bytes(a, c, len), ROBOT_TRACKS_DECODE);
    decode++;
    free(c);
    free(b);
    assert_int_equal(a->counts[ROBOT_TRACKS_DECODE], decode);
    assert_non_null(strstr(a->reason, "does not decode"));
    /* well-formed and signed, but not a picture to believe */
    {
        int seq = 2;
        struct {
            double *field, value;
        } bad[] = {{&g_t[1].x, NAN}, {&g_t[1].radius, 0}, {&g_t[1].radius, 1e3},
                   {&g_t[1].pos_sigma, -1}, {&g_t[1].vel_sigma, INFINITY},
                   {&g_t[1].vx, 500}, {&g_t[1].y, 1e6}};
        size_t i;
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            m = make(seq++, 7, g_now_us, 3);
            *bad[i].field = bad[i].value;
            assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_CONTENT);
            assert_non_null(strstr(a->reason, "track 1"));
        }
        m = make(seq++, 7, g_now_us, ROBOT_TRACK_MAX + 1);
        assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_CONTENT);
        m = make(seq++, 7, g_now_us, 2);
        m.tracks[0].utime = g_now_us + 60000000; /* sighted in a minute */
        assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_CONTENT);
        assert_int_equal(a->counts[ROBOT_TRACKS_CONTENT], 9);
        m = make(seq++, 7, g_now_us, 2);
        m.hdr.sender = GADPP_SENDER_ROBOT;
        assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_SENDER);
        m = make(seq++, 7, g_now_us, 2);
        m.hdr.version = 99;
        assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_VERSION);
    }
    assert_int_equal(a->n_tracks, 0);
    assert_int_equal(a->counts[ROBOT_TRACKS_OK], 0);
}

/* Over the MAC budget in one instant: dropped as flood without a MAC; the
 * budget refills with the clock. */
static void test_flood_before_mac(void **state)
{
    robot_tracks_accept *a;
    gadpp_tracks_t m;
    int i, ok = 0, flood = 0;
    (void)state;
    keys();
    a = new_acc(&g_key);
    for (i = 0; i < ROBOT_TRACKS_MAC_PER_S + 10; i++) {
        robot_tracks_verdict v;
        m = make(i + 1, 7, g_now_us, 1);
        v = offer(a, &m, &g_key);
        ok += v == ROBOT_TRACKS_OK;
        flood += v == ROBOT_TRACKS_FLOOD;
    }
    assert_int_equal(ok, ROBOT_TRACKS_MAC_PER_S);
    assert_int_equal(flood, 10);
    g_now_us += 1000000;
    m = make(i + 1, 7, g_now_us, 1);
    assert_int_equal(offer(a, &m, &g_key), ROBOT_TRACKS_OK);
}

/* ---- the tracks reach the safety rule (robot_sim, modes net and scan) ---- */

/* The crossing of test_robot_world: a 0.5 m disc down x = 8 at 2 m/s, timed
 * to hit a robot driving (2, 10) -> (18, 10) at 2 m/s. The sensor side is
 * played by the test: `feed` 1 sends the disc's truth as the base station's
 * tracks_t every 0.1 s (NET), 2 hands it to the sim as scan tracks every
 * step (SCAN), 0 tells the robot nothing. Returns the collisions; *held
 * whether the rule ever stopped the robot for a mover. */
static int crossing(robot_safety_mode mode, int feed, int *held, long *accepted)
{
    gadpp_scenario sc;
    robot_sim m;
    robot_sim_options o;
    char err[300];
    gadpp_scn_obstacle ob;
    gadpp_scn_waypoint w[2] = {{0, 8, 2}, {8, 8, 18}};
    double px[2] = {2, 18}, py[2] = {10, 10};
    gadpp_path_t pm;
    unsigned char *b;
    size_t len;
    int i, n, seq = 1;
    memset(&sc, 0, sizeof sc);
    snprintf(sc.name, sizeof sc.name, "unit");
    snprintf(sc.map.name, sizeof sc.map.name, "open");
    sc.map.width = sc.map.height = 20;
    sc.map.resolution = 0.1;
    sc.duration = 40;
    sc.start.x = 2;
    sc.start.y = 10;
    sc.goal.x = 18;
    sc.goal.y = 10;
    sc.robot_radius = 0.3;
    sc.robot_speed = 2.0;
    sc.robot_accel = 1.0;
    sc.robot_turn = 2.0;
    memset(&ob, 0, sizeof ob);
    ob.id = 1;
    ob.radius = 0.5;
    ob.motion = GADPP_SCN_ONCE;
    ob.waypoints = w;
    ob.n_waypoints = 2;
    sc.obstacles = &ob;
    sc.n_obstacles = 1;
    memset(&o, 0, sizeof o);
    o.safety = mode;
    assert_int_equal(robot_sim_init(&m, &sc, &o, err, sizeof err), 0);
    assert_int_equal(m.safety_mode, mode);
    memset(&pm, 0, sizeof pm);
    pm.hdr.version = GADPP_HEADER_T_VERSION;
    pm.hdr.sender = GADPP_SENDER_BASESTATION;
    pm.hdr.seq = seq++;
    pm.hdr.boot_id = 42;
    pm.plan_id = 1;
    pm.degree = 1;
    pm.n_points = 2;
    pm.point_x = px;
    pm.point_y = py;
    n = gadpp_path_t_encoded_size(&pm);
    b = malloc((size_t)n);
    assert_non_null(b);
    assert_int_equal(gadpp_path_t_encode(b, 0, n, &pm), n);
    assert_int_equal(robot_sim_offer_bytes(&m, b, (size_t)n), ROBOT_PATH_OK);
    free(b);
    *held = 0;
    for (i = 0; i < 40 * 60 && !m.done; i++) {
        robot_world_obstacle q;
        robot_track t;
        double now = robot_world_time(m.world);
        assert_int_equal(robot_world_get_obstacle(m.world, 0, &q), 0);
        memset(&t, 0, sizeof t);
        t.id = q.id;
        t.x = q.x;
        t.y = q.y;
        t.vx = q.vx;
        t.vy = q.vy;
        t.radius = q.radius;
        t.pos_sigma = 0.05;
        t.vel_sigma = 0.05;
        t.t = now;
        if (feed == 1 && i % 6 == 0) {
            gadpp_tracks_t tm = make(seq++, 42, (int64_t)llround(now * 1e6), q.present ? 1 : 0);
            g_t[0].x = t.x;
            g_t[0].y = t.y;
            g_t[0].vx = t.vx;
            g_t[0].vy = t.vy;
            g_t[0].radius = t.radius;
            g_t[0].pos_sigma = t.pos_sigma;
            g_t[0].vel_sigma = t.vel_sigma;
            g_t[0].utime = tm.hdr.utime;
            b = encode(&tm, &len, NULL);
            assert_int_equal(robot_sim_offer_tracks_bytes(&m, b, len), ROBOT_TRACKS_OK);
            free(b);
        } else if (feed == 2) {
            assert_int_equal(robot_sim_set_scan_tracks(&m, &t, q.present ? 1 : 0), q.present);
        }
        robot_sim_step(&m);
        *held |= m.hazard == ROBOT_HAZARD_MOVING;
    }
    n = robot_world_collisions(m.world);
    *accepted = m.tacc.counts[ROBOT_TRACKS_OK];
    assert_true(m.tracks_max <= 1);
    robot_sim_free(&m);
    return n;
}

static void test_tracks_reach_the_safety_rule(void **state)
{
    int held_net, held_scan, held_blind, held_off, held_oracle;
    long acc_net, acc_scan, acc_blind, acc_off, acc_oracle;
    int c_net = crossing(ROBOT_SAFETY_MODE_NET, 1, &held_net, &acc_net);
    int c_scan = crossing(ROBOT_SAFETY_MODE_SCAN, 2, &held_scan, &acc_scan);
    int c_blind = crossing(ROBOT_SAFETY_MODE_NET, 0, &held_blind, &acc_blind);
    int c_off = crossing(ROBOT_SAFETY_MODE_OFF, 1, &held_off, &acc_off);
    int c_oracle = crossing(ROBOT_SAFETY_MODE_ORACLE, 0, &held_oracle, &acc_oracle);
    (void)state;
    print_message("crossing: net %d collision(s) (%ld tracks_t), scan %d, net with nothing "
                  "heard %d, off %d, oracle %d\n", c_net, acc_net, c_scan, c_blind, c_off,
                  c_oracle);
    assert_int_equal(c_net, 0);
    assert_true(held_net);
    assert_true(acc_net > 10);
    assert_int_equal(c_scan, 0);
    assert_true(held_scan);
    /* Tracks fed to the other source do not count: the mode chooses. */
    assert_true(c_blind >= 1);
    assert_false(held_blind);
    assert_true(c_off >= 1);
    assert_false(held_off);
    assert_int_equal(c_oracle, 0);
    assert_true(held_oracle);
    {
        int h;
        long a;
        /* Scan mode ignores the net tracks offered, and given no tracks
         * of its own from outside it takes its tracker's: its own lidar
         * sees the crossing mover, and the robot holds untouched. */
        assert_int_equal(crossing(ROBOT_SAFETY_MODE_SCAN, 1, &h, &a), 0);
        assert_true(h);
        assert_true(crossing(ROBOT_SAFETY_MODE_NET, 2, &h, &a) >= 1);  /* scan tracks, net mode */
    }
}

static void test_mode_names(void **state)
{
    robot_safety_mode m = ROBOT_SAFETY_MODE_OFF;
    (void)state;
    assert_string_equal(robot_safety_mode_name(ROBOT_SAFETY_MODE_DEFAULT), "oracle");
    assert_string_equal(robot_safety_mode_name(ROBOT_SAFETY_MODE_BOTH), "both");
    assert_int_equal(robot_safety_mode_parse("net", &m), 0);
    assert_int_equal(m, ROBOT_SAFETY_MODE_NET);
    assert_int_equal(robot_safety_mode_parse("Net", &m), -1);
    assert_int_equal(robot_safety_mode_parse(NULL, &m), -1);
    assert_int_equal(m, ROBOT_SAFETY_MODE_NET);
    assert_string_equal(robot_safety_mode_name(ROBOT_SAFETY_N_MODES), "unknown");
}

static void test_names(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < ROBOT_TRACKS_N_VERDICTS; i++)
        assert_string_not_equal(robot_tracks_verdict_name((robot_tracks_verdict)i), "unknown");
    assert_string_equal(robot_tracks_verdict_name(ROBOT_TRACKS_N_VERDICTS), "unknown");
    assert_string_equal(robot_tracks_verdict_name(ROBOT_TRACKS_AUTH), "auth");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_errors),     cmocka_unit_test(test_valid_accepted),
        cmocka_unit_test(test_forged_refused),    cmocka_unit_test(test_replayed_refused),
        cmocka_unit_test(test_malformed_refused), cmocka_unit_test(test_flood_before_mac),
        cmocka_unit_test(test_tracks_reach_the_safety_rule),
        cmocka_unit_test(test_mode_names),
        cmocka_unit_test(test_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
