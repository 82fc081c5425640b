/* test_robot_accept.c - which path_t messages the robot follows: wire
 * checks, seq/boot/plan rules, shape and field checks. */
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

#include "../../robot/path_accept.h"

static double g_x[16], g_y[16];

/* A straight path from (1,1) to (9,1) by default. */
static gadpp_path_t make(int64_t plan, int64_t seq, int64_t boot)
{
    gadpp_path_t m;
    int i;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = GADPP_SENDER_BASESTATION;
    m.hdr.seq = seq;
    m.hdr.boot_id = boot;
    m.plan_id = plan;
    m.degree = 1;
    for (i = 0; i < 5; i++) {
        g_x[i] = 1 + 2 * i;
        g_y[i] = 1;
    }
    m.n_points = 5;
    m.point_x = g_x;
    m.point_y = g_y;
    return m;
}

/* Encodes m into a malloc'd buffer; *len gets the size. */
static unsigned char *encode(const gadpp_path_t *m, size_t *len)
{
    int n = gadpp_path_t_encoded_size(m);
    unsigned char *b = malloc((size_t)n);
    assert_non_null(b);
    assert_int_equal(gadpp_path_t_encode(b, 0, n, m), n);
    *len = (size_t)n;
    return b;
}

static robot_accept *new_acc(void)
{
    static robot_accept a;
    robot_accept_config k;
    char err[200];
    memset(&k, 0, sizeof k);
    k.field_x1 = 10;
    k.field_y1 = 10;
    assert_int_equal(robot_accept_init(&a, &k, err, sizeof err), 0);
    return &a;
}

static robot_path_verdict offer(robot_accept *a, const gadpp_path_t *m, double rx, double ry)
{
    size_t len;
    unsigned char *b = encode(m, &len);
    robot_path_verdict v = robot_accept_bytes(a, b, len, rx, ry);
    free(b);
    return v;
}

static void test_config_errors(void **state)
{
    robot_accept a;
    robot_accept_config k;
    char err[200];
    (void)state;
    memset(&k, 0, sizeof k);
    assert_int_equal(robot_accept_init(&a, &k, err, sizeof err), -1); /* empty field */
    assert_non_null(strstr(err, "field"));
    k.field_x1 = 10;
    k.field_y1 = NAN;
    assert_int_equal(robot_accept_init(&a, &k, err, sizeof err), -1);
    k.field_y1 = 10;
    k.start_tol = -1;
    assert_int_equal(robot_accept_init(&a, &k, err, sizeof err), -1);
    assert_non_null(strstr(err, "start_tol"));
}

/* Newer plans are taken; an older plan_id (even with a newer seq), the same
 * plan again, and a replayed seq are not; each is counted by kind. */
static void test_order_rules(void **state)
{
    robot_accept *a = new_acc();
    gadpp_path_t m;
    (void)state;
    m = make(1, 10, 77);
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    assert_int_equal(a->plan_id, 1);
    assert_int_equal(a->n, 5);
    m = make(2, 11, 77);
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    assert_int_equal(a->plan_id, 2);
    m = make(1, 12, 77); /* stale plan, fresh seq */
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_STALE);
    assert_non_null(strstr(a->reason, "older"));
    m = make(2, 13, 77); /* same plan again */
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_DUPLICATE);
    m = make(3, 11, 77); /* replayed seq, even though the plan would be new */
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_REPLAY);
    assert_non_null(strstr(a->reason, "seq"));
    m = make(3, 13, 77); /* seq 13 was consumed by the duplicate */
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_REPLAY);
    m = make(3, 14, 77);
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    /* the base station restarted: a new boot_id resets seq and plan ids */
    m = make(1, 1, 78);
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    assert_int_equal(a->plan_id, 1);
    assert_int_equal(a->counts[ROBOT_PATH_OK], 4);
    assert_int_equal(a->counts[ROBOT_PATH_STALE], 1);
    assert_int_equal(a->counts[ROBOT_PATH_DUPLICATE], 1);
    assert_int_equal(a->counts[ROBOT_PATH_REPLAY], 2);
    assert_int_equal(robot_accept_total(a), 8);
    assert_int_equal(robot_accept_rejected(a), 4);
    robot_accept_free(a);
}

static void test_header_rules(void **state)
{
    robot_accept *a = new_acc();
    gadpp_path_t m;
    (void)state;
    m = make(1, 1, 5);
    m.hdr.version = 2;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_VERSION);
    m = make(1, 1, 5);
    m.hdr.sender = 3; /* a sensor node cannot send paths */
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_SENDER);
    assert_non_null(strstr(a->reason, "sender"));
    /* neither consumed the seq */
    m = make(1, 1, 5);
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    robot_accept_free(a);
}

/* Malformed messages: bytes that are not a path_t, and path_t that are no
 * usable path. None crashes, each is named. */
static void test_malformed(void **state)
{
    robot_accept *a = new_acc();
    gadpp_path_t m;
    unsigned char *b, *c;
    size_t len;
    int64_t seq = 1;
    (void)state;

    m = make(1, seq++, 9);
    b = encode(&m, &len);
    assert_int_equal(robot_accept_bytes(a, b, len - 3, 1, 1), ROBOT_PATH_DECODE);
    assert_non_null(strstr(a->reason, "truncated"));
    assert_int_equal(robot_accept_bytes(a, b, 5, 1, 1), ROBOT_PATH_DECODE);
    c = malloc(len + 4);
    memcpy(c, b, len);
    memset(c + len, 0, 4);
    assert_int_equal(robot_accept_bytes(a, c, len + 4, 1, 1), ROBOT_PATH_DECODE);
    assert_non_null(strstr(a->reason, "trailing"));
    c[0] ^= 0xff; /* not the path_t type hash */
    assert_int_equal(robot_accept_bytes(a, c, len, 1, 1), ROBOT_PATH_DECODE);
    assert_non_null(strstr(a->reason, "hash"));
    /* n_points patched to a huge and to a negative count: the decoder would
     * malloc what it reads; the pre-check stops it first. n_points sits 4+16n
     * +16 bytes from the end. */
    memcpy(c, b, len);
    {
        size_t at = len - 16 - 16 * 5 - 4;
        c[at] = 0x7f;
        assert_int_equal(robot_accept_bytes(a, c, len, 1, 1), ROBOT_PATH_DECODE);
        assert_non_null(strstr(a->reason, "n_points"));
        c[at] = 0xff;
        assert_int_equal(robot_accept_bytes(a, c, len, 1, 1), ROBOT_PATH_DECODE);
    }
    assert_int_equal(robot_accept_bytes(a, NULL, 0, 1, 1), ROBOT_PATH_DECODE);
    free(c);
    free(b);
    assert_int_equal(a->counts[ROBOT_PATH_DECODE], 7);
    assert_int_equal(a->msg_plan, -1);

    m = make(1, seq++, 9);
    m.n_points = 1;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_SHAPE);
    assert_non_null(strstr(a->reason, "n_points"));
    m = make(1, seq++, 9);
    g_y[2] = NAN;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_NONFINITE);
    m = make(1, seq++, 9);
    g_y[4] = 10.5;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_FIELD);
    assert_non_null(strstr(a->reason, "leaves the field"));
    m = make(1, seq++, 9);
    assert_int_equal(offer(a, &m, 1, 4), ROBOT_PATH_FAR); /* robot 3 m off the path */
    /* a robot 1 m from the start, or already a little along it, is fine */
    m = make(1, seq++, 9);
    assert_int_equal(offer(a, &m, 1, 2), ROBOT_PATH_OK);
    m = make(2, seq++, 9);
    assert_int_equal(offer(a, &m, 4, 1.5), ROBOT_PATH_OK);
    /* beyond the first start_window (4 m) the path does not count */
    m = make(3, seq++, 9);
    assert_int_equal(offer(a, &m, 8, 1.2), ROBOT_PATH_FAR);
    /* the window cuts through a segment: one 8 m leg counts only 4 m of it */
    m = make(3, seq++, 9);
    g_x[1] = 9;
    m.n_points = 2;
    assert_int_equal(offer(a, &m, 8, 1.2), ROBOT_PATH_FAR);
    assert_int_equal(offer(a, &m, 4.5, 1.2), ROBOT_PATH_REPLAY);
    m.hdr.seq = seq++;
    assert_int_equal(offer(a, &m, 4.5, 1.2), ROBOT_PATH_OK);
    assert_true(fabs(a->window - 4.0) < 1e-12);
    assert_int_equal(a->plan_id, 3);
    robot_accept_free(a);
}

/* Control points only: flattened by the core; bad shapes refused. */
static void test_control_points_only(void **state)
{
    robot_accept *a = new_acc();
    gadpp_path_t m;
    double cx[5] = {1, 3, 5, 7, 9}, cy[5] = {1, 5, 1, 5, 1};
    int i;
    (void)state;
    m = make(1, 1, 3);
    m.n_points = 0;
    m.point_x = m.point_y = NULL;
    m.degree = 2;
    m.n_ctrl = 5;
    m.ctrl_x = cx;
    m.ctrl_y = cy;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    assert_true(a->n > 10);
    assert_true(fabs(a->x[0] - 1) < 1e-6 && fabs(a->y[0] - 1) < 1e-6);
    assert_true(fabs(a->x[a->n - 1] - 9) < 1e-5 && fabs(a->y[a->n - 1] - 1) < 1e-5);
    for (i = 0; i < a->n; i++)
        assert_true(a->y[i] >= 1 - 1e-5 && a->y[i] <= 3 + 1e-5); /* inside the hull */
    m.hdr.seq = 2;
    m.plan_id = 2;
    m.degree = 3; /* 5 points do not make degree-3 pieces */
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_SHAPE);
    assert_non_null(strstr(a->reason, "degree"));
    m.hdr.seq = 3;
    m.degree = 2;
    cx[1] = INFINITY;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_NONFINITE);
    robot_accept_free(a);
}

static int64_t g_now_us;
static int64_t test_clock(void *ctx)
{
    (void)ctx;
    return g_now_us;
}

/* With a clock, the base station's budget is spent before the MAC: a flood
 * of forgeries at one instant takes the burst (each refused as auth), then
 * even a validly signed path is dropped as flood with no MAC computed; once
 * the clock has refilled a token the signed path is accepted. Without a
 * clock nothing is limited. */
static void test_rate_limit_before_mac(void **state)
{
    robot_accept *a;
    robot_accept_config k;
    gadpp_auth_key key, other;
    uint8_t kb[GADPP_AUTH_KEY_LEN], ob[GADPP_AUTH_KEY_LEN];
    gadpp_path_t m;
    unsigned char *b;
    size_t len;
    char err[200];
    int i;
    (void)state;
    memset(kb, 0x5a, sizeof kb);
    memset(ob, 0x33, sizeof ob);
    assert_int_equal(gadpp_auth_key_init(&key, kb, sizeof kb), 0);
    assert_int_equal(gadpp_auth_key_init(&other, ob, sizeof ob), 0);
    a = new_acc();
    k = a->cfg;
    robot_accept_free(a);
    {
        /* the robot's keys: K_path alone (no heap in a role keyring) */
        static gadpp_keyring ring;
        gadpp_keyset ks;
        memset(&ks, 0, sizeof ks);
        ks.n = 1;
        ks.rec[0].kind = GADPP_KEY_PATH;
        memcpy(ks.rec[0].key, kb, sizeof kb);
        assert_int_equal(gadpp_keyring_init(&ring, &ks, err, sizeof err), 0);
        k.keys = &ring;
    }
    assert_int_equal(robot_accept_init(a, &k, err, sizeof err), 0);
    robot_accept_set_clock(a, test_clock, NULL);
    g_now_us = 1000000;
    m = make(1, 1, 7);
    b = encode(&m, &len);
    assert_int_equal(gadpp_auth_sign(&other, b, len), 0);   /* forged: the wrong key */
    for (i = 0; i < ROBOT_PATH_MAC_PER_S; i++)
        assert_int_equal(robot_accept_bytes(a, b, len, 1, 1), ROBOT_PATH_AUTH);
    assert_int_equal(robot_accept_bytes(a, b, len, 1, 1), ROBOT_PATH_FLOOD);
    free(b);
    b = encode(&m, &len);
    assert_int_equal(gadpp_auth_sign(&key, b, len), 0);     /* genuine */
    assert_int_equal(robot_accept_bytes(a, b, len, 1, 1), ROBOT_PATH_FLOOD);
    assert_non_null(strstr(a->reason, "budget"));
    assert_int_equal(a->counts[ROBOT_PATH_FLOOD], 2);
    assert_int_equal(a->counts[ROBOT_PATH_AUTH], ROBOT_PATH_MAC_PER_S);
    g_now_us += 1000000 / ROBOT_PATH_MAC_PER_S;
    assert_int_equal(robot_accept_bytes(a, b, len, 1, 1), ROBOT_PATH_OK);
    free(b);
    assert_string_equal(robot_path_verdict_name(ROBOT_PATH_FLOOD), "flood");
    robot_accept_free(a);

    /* No clock: no limit. */
    a = new_acc();
    for (i = 0; i < 3 * ROBOT_PATH_MAC_PER_S; i++) {
        m = make(1 + i, 1 + i, 7);
        assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    }
    assert_int_equal(a->counts[ROBOT_PATH_FLOOD], 0);
    robot_accept_free(a);
}

/* Replay across a restart: a robot accepts a path stamped at 1 s; it
 * restarts (a new robot_accept: no boot, no seq window) and at 21 s hears
 * that path again, recorded: refused as clock, not followed. A path
 * stamped within the window is accepted, one beyond it in the future is
 * refused. Without a clock (no window) the recording would be followed. */
static void test_fresh_window_across_restart(void **state)
{
    robot_accept *a;
    gadpp_path_t m;
    unsigned char *rec;
    size_t len;
    (void)state;
    a = new_acc();
    robot_accept_set_clock(a, test_clock, NULL);
    g_now_us = 1000000;
    m = make(1, 1, 7);
    m.hdr.utime = 1000000;
    rec = encode(&m, &len);
    assert_int_equal(robot_accept_bytes(a, rec, len, 1, 1), ROBOT_PATH_OK);
    robot_accept_free(a);

    a = new_acc();
    robot_accept_set_clock(a, test_clock, NULL);
    g_now_us = 21000000;
    assert_int_equal(robot_accept_bytes(a, rec, len, 1, 1), ROBOT_PATH_CLOCK);
    assert_non_null(strstr(a->reason, "-20.000 s"));
    m = make(2, 2, 7);
    m.hdr.utime = 21000000 + (int64_t)(ROBOT_PATH_FRESH_S * 1e6) + 1;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_CLOCK);
    m.hdr.utime = 21000000 - (int64_t)(ROBOT_PATH_FRESH_S * 1e6) + 1;
    assert_int_equal(offer(a, &m, 1, 1), ROBOT_PATH_OK);
    assert_int_equal(a->counts[ROBOT_PATH_CLOCK], 2);
    assert_string_equal(robot_path_verdict_name(ROBOT_PATH_CLOCK), "clock");
    robot_accept_free(a);

    a = new_acc();
    assert_int_equal(robot_accept_bytes(a, rec, len, 1, 1), ROBOT_PATH_OK);
    robot_accept_free(a);
    free(rec);
}

static void test_names(void **state)
{
    (void)state;
    assert_string_equal(robot_path_verdict_name(ROBOT_PATH_OK), "ok");
    assert_string_equal(robot_path_verdict_name(ROBOT_PATH_STALE), "stale");
    assert_string_equal(robot_path_verdict_name(ROBOT_PATH_N_VERDICTS), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_errors),
        cmocka_unit_test(test_order_rules),
        cmocka_unit_test(test_header_rules),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_control_points_only),
        cmocka_unit_test(test_rate_limit_before_mac),
        cmocka_unit_test(test_fresh_window_across_restart),
        cmocka_unit_test(test_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
