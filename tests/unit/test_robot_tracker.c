/* test_robot_tracker.c - the robot's lidar tracker (robot/tracker.h) and
 * the sensing messages (robot/sensing_msgs.h) on synthetic sweeps: scans
 * ray-cast here in plain C against a wall and moving discs and squares,
 * with the tracker's results checked against the truth that made them. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/auth.h>
#include <gadpp_host/channels.h>

#include "../../robot/sensing_msgs.h"
#include "../../robot/tracker.h"

#include "gadpp_scan_t.h"
#include "gadpp_tracks_t.h"

#define PI 3.14159265358979323846

/* ---- a tiny world: one static wall (x = WALL_X), movers ---- */

#define WALL_X 20.0

typedef struct mover {
    int square;             /* 0 disc of radius r, 1 axis-aligned square of half-side r */
    double x, y, vx, vy, r;
} mover;

/* Distance along the ray (ox, oy) + t (c, s) to the disc or square, or INFINITY. */
static double hit_mover(const mover *m, double ox, double oy, double c, double s)
{
    if (!m->square) {
        double fx = ox - m->x, fy = oy - m->y, b = fx * c + fy * s;
        double q = fx * fx + fy * fy - m->r * m->r, d = b * b - q;
        if (d < 0)
            return INFINITY;
        d = -b - sqrt(d);
        return d > 0 ? d : INFINITY;
    }
    {
        /* slab test */
        double t0 = -INFINITY, t1 = INFINITY, lo, hi, a, b;
        if (fabs(c) < 1e-12) {
            if (ox < m->x - m->r || ox > m->x + m->r)
                return INFINITY;
        } else {
            a = (m->x - m->r - ox) / c;
            b = (m->x + m->r - ox) / c;
            lo = fmin(a, b);
            hi = fmax(a, b);
            t0 = fmax(t0, lo);
            t1 = fmin(t1, hi);
        }
        if (fabs(s) < 1e-12) {
            if (oy < m->y - m->r || oy > m->y + m->r)
                return INFINITY;
        } else {
            a = (m->y - m->r - oy) / s;
            b = (m->y + m->r - oy) / s;
            lo = fmin(a, b);
            hi = fmax(a, b);
            t0 = fmax(t0, lo);
            t1 = fmin(t1, hi);
        }
        return t0 <= t1 && t0 > 0 ? t0 : INFINITY;
    }
}

/* The static map: the wall alone. */
static double wall_ray(void *ctx, double x0, double y0, double x1, double y1)
{
    (void)ctx;
    (void)y0;
    (void)y1;
    if ((x0 - WALL_X) * (x1 - WALL_X) > 0 || x0 == x1)
        return 1.0;
    return (WALL_X - x0) / (x1 - x0);
}

static uint64_t rng_state = 88172645463325252ull;

static double uniform01(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static double gauss(void)
{
    double u = 1.0 - uniform01(), v = uniform01();
    return sqrt(-2 * log(u)) * cos(2 * PI * v);
}

static float ranges[720];

/* A 360-beam sweep from (x, y) at time t: wall and movers, noise, dropouts. */
static robot_scan sweep(double t, double x, double y, const mover *mv, int n, double noise,
                        double dropout)
{
    robot_scan s;
    int i, k;
    s.t = t;
    s.x = x;
    s.y = y;
    s.heading = 0;
    s.angle_step = 2 * PI / 360;
    s.angle_min = -PI + 0.5 * s.angle_step;
    s.range_max = 12;
    s.n = 360;
    s.ranges = ranges;
    for (i = 0; i < 360; i++) {
        double a = s.angle_min + i * s.angle_step, c = cos(a), sn = sin(a), best = INFINITY;
        if (c > 0)
            best = (WALL_X - x) / c;
        for (k = 0; k < n; k++)
            best = fmin(best, hit_mover(&mv[k], x, y, c, sn));
        if (best > s.range_max || uniform01() < dropout)
            ranges[i] = 0;
        else
            ranges[i] = (float)(best + noise * gauss());
    }
    return s;
}

static void tracker(robot_tracker *tr)
{
    char err[200];
    robot_tracker_config k;
    memset(&k, 0, sizeof k);
    k.range_noise = 0.02;
    assert_int_equal(robot_tracker_init(tr, &k, wall_ray, NULL, err, sizeof err), 0);
}

static void step_movers(mover *mv, int n, double dt)
{
    int k;
    for (k = 0; k < n; k++) {
        mv[k].x += mv[k].vx * dt;
        mv[k].y += mv[k].vy * dt;
    }
}

/* ---- tests ---- */

/* The wall alone: every return is on the map, nothing is tracked. */
static void test_static_wall_is_not_a_mover(void **state)
{
    static robot_tracker tr;
    robot_track out[8];
    int i;
    (void)state;
    tracker(&tr);
    for (i = 0; i < 20; i++) {
        robot_scan s = sweep(i * 0.1, 12, 5, NULL, 0, 0.02, 0.02);
        assert_int_equal(robot_tracker_update(&tr, &s), 0);
    }
    assert_true(tr.static_returns > 0);
    assert_int_equal(tr.static_returns, tr.returns);
    assert_int_equal(robot_tracker_tracks(&tr, 2.0, out, 8), 0);
}

/* A disc crossing at 1.2 m/s: one track, centre within 10 cm, velocity
 * within 0.15 m/s, extent covering the disc, and no identity from outside. */
static void test_moving_disc_is_tracked(void **state)
{
    static robot_tracker tr;
    mover mv = {0, 8, 0, 0, 1.2, 1.0};
    robot_track out[8];
    int i, n;
    (void)state;
    tracker(&tr);
    for (i = 0; i < 40; i++) {
        robot_scan s = sweep(i * 0.1, 5, 5, &mv, 1, 0.02, 0.02);
        assert_true(robot_tracker_update(&tr, &s) >= 0);
        step_movers(&mv, 1, 0.1);
    }
    step_movers(&mv, 1, -0.1); /* back to where the last sweep saw it */
    n = robot_tracker_tracks(&tr, 3.9, out, 8);
    assert_int_equal(n, 1);
    print_message("disc: (%.3f, %.3f) v (%.3f, %.3f) r %.3f sigma %.3f vsigma %.3f\n", out[0].x,
                  out[0].y, out[0].vx, out[0].vy, out[0].radius, out[0].pos_sigma,
                  out[0].vel_sigma);
    assert_true(hypot(out[0].x - mv.x, out[0].y - mv.y) < 0.10);
    assert_true(fabs(out[0].vx) < 0.15 && fabs(out[0].vy - 1.2) < 0.15);
    assert_true(out[0].radius >= 1.0 && out[0].radius < 1.25);
    assert_true(out[0].vel_sigma > 0 && out[0].vel_sigma < 0.5);
    assert_int_equal(out[0].source, ROBOT_TRACK_ONBOARD);
    assert_int_equal(tr.tracks_made, 1);
}

/* A square standing still while the robot drives past it: its centre
 * estimate would wander with the view; matched returns keep its velocity
 * near zero, and its capsule covers the face in view (a disc round the
 * whole square would bulge a metre in front of that face). */
static void test_still_square_seen_from_a_moving_robot(void **state)
{
    static robot_tracker tr;
    mover mv = {1, 10, 8, 0, 0, 1.5};
    robot_track out[8];
    double vmax = 0;
    int i, n;
    (void)state;
    tracker(&tr);
    for (i = 0; i < 60; i++) {
        robot_scan s = sweep(i * 0.1, 4 + 0.1 * i, 4, &mv, 1, 0.02, 0.02);
        assert_true(robot_tracker_update(&tr, &s) >= 0);
        n = robot_tracker_tracks(&tr, s.t, out, 8);
        if (n == 1 && i > 10)
            vmax = fmax(vmax, hypot(out[0].vx, out[0].vy));
    }
    n = robot_tracker_tracks(&tr, 5.9, out, 8);
    assert_int_equal(n, 1);
    print_message("square: (%.3f, %.3f) v (%.3f, %.3f) r %.3f, largest speed %.3f\n", out[0].x,
                  out[0].y, out[0].vx, out[0].vy, out[0].radius, vmax);
    assert_true(vmax < 0.3);
    /* The face the robot (at y = 4) sees, y = 6.5 from x = 8.5 to 11.5:
     * points along it lie within the capsule (to its sweep's spacing), the
     * square's far side does not bloat it. */
    {
        double fx;
        for (fx = 8.7; fx <= 11.31; fx += 0.3) {
            double ux = fx - out[0].x, uy = mv.y - mv.r - out[0].y;
            double hh = out[0].hx * out[0].hx + out[0].hy * out[0].hy;
            double f = hh > 0 ? (ux * out[0].hx + uy * out[0].hy) / hh : 0;
            f = f < -1 ? -1 : f > 1 ? 1 : f;
            assert_true(hypot(ux - f * out[0].hx, uy - f * out[0].hy) <= out[0].radius + 0.1);
        }
        assert_true(out[0].radius < 0.5);
    }
}

/* Two discs passing each other keep two tracks with their own velocities. */
static void test_two_movers_keep_their_tracks(void **state)
{
    static robot_tracker tr;
    mover mv[2] = {{0, 3, 10, 1.0, 0, 0.6}, {0, 13, 12, -1.0, 0, 0.6}};
    robot_track out[8];
    int i, n, k;
    (void)state;
    tracker(&tr);
    for (i = 0; i < 80; i++) {
        robot_scan s = sweep(i * 0.1, 8, 5, mv, 2, 0.02, 0.0);
        assert_true(robot_tracker_update(&tr, &s) >= 0);
        step_movers(mv, 2, 0.1);
    }
    n = robot_tracker_tracks(&tr, 7.9, out, 8);
    assert_int_equal(n, 2);
    for (k = 0; k < 2; k++) {
        /* whichever is moving right is the lower one */
        double want = out[k].vx > 0 ? 1.0 : -1.0;
        assert_true(fabs(out[k].vx - want) < 0.2);
        assert_true(fabs(out[k].y - (want > 0 ? 10 : 12)) < 0.2);
    }
    assert_int_equal(tr.tracks_made, 2);
}

/* A track not seen for lost_s is dropped; predicted meanwhile with growing
 * uncertainty. */
static void test_lost_track_is_dropped(void **state)
{
    static robot_tracker tr;
    mover mv = {0, 8, 5, 0, 0, 0.5};
    robot_track out[8];
    robot_scan s;
    int i;
    (void)state;
    tracker(&tr);
    for (i = 0; i < 10; i++) {
        s = sweep(i * 0.1, 5, 5, &mv, 1, 0.02, 0.0);
        robot_tracker_update(&tr, &s);
    }
    assert_int_equal(robot_tracker_tracks(&tr, 0.9, out, 8), 1);
    {
        double s0 = out[0].pos_sigma;
        assert_int_equal(robot_tracker_tracks(&tr, 1.6, out, 8), 1);
        assert_true(out[0].pos_sigma > s0);
        assert_true(fabs(out[0].age - 0.7) < 1e-9);
    }
    s = sweep(2.5, 5, 5, NULL, 0, 0.02, 0.0); /* gone */
    robot_tracker_update(&tr, &s);
    assert_int_equal(robot_tracker_tracks(&tr, 2.5, out, 8), 0);
    assert_int_equal(tr.tracks_lost, 1);
}

/* Malformed sweeps are refused and change nothing. */
static void test_bad_sweeps_are_refused(void **state)
{
    static robot_tracker tr;
    mover mv = {0, 8, 5, 0, 0, 0.5};
    robot_scan s;
    char err[200];
    robot_tracker_config k;
    (void)state;
    tracker(&tr);
    s = sweep(1.0, 5, 5, &mv, 1, 0.02, 0.0);
    assert_true(robot_tracker_update(&tr, &s) >= 0);
    s.t = 0.5; /* backwards */
    assert_int_equal(robot_tracker_update(&tr, &s), -1);
    s.t = 1.1;
    s.angle_step = 0;
    assert_int_equal(robot_tracker_update(&tr, &s), -1);
    s.angle_step = NAN;
    assert_int_equal(robot_tracker_update(&tr, &s), -1);
    s.angle_step = 2 * PI / 360;
    s.x = INFINITY;
    assert_int_equal(robot_tracker_update(&tr, &s), -1);
    s.x = 5;
    s.n = 1;
    assert_int_equal(robot_tracker_update(&tr, &s), -1);
    s.n = ROBOT_TRACKER_MAX_BEAMS + 1;
    assert_int_equal(robot_tracker_update(&tr, &s), -1);
    assert_int_equal(robot_tracker_update(&tr, NULL), -1);
    assert_int_equal(tr.scans, 1);
    memset(&k, 0, sizeof k);
    k.gate = -1;
    assert_int_equal(robot_tracker_init(&tr, &k, wall_ray, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "gate"));
    assert_int_equal(robot_tracker_init(&tr, NULL, NULL, NULL, err, sizeof err), -1);
}

/* ---- sensing messages ---- */

static int encode_tracks(uint8_t *b, int cap, int32_t sender, int64_t seq, int64_t boot,
                         double x, const gadpp_auth_key *key)
{
    gadpp_tracks_t m;
    gadpp_track_t t;
    int n;
    memset(&m, 0, sizeof m);
    memset(&t, 0, sizeof t);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = sender;
    m.hdr.seq = seq;
    m.hdr.boot_id = boot;
    m.hdr.utime = 1000000 * seq;
    t.id = 7;
    t.x = x;
    t.y = 2;
    t.vx = 1;
    t.radius = 0.5;
    t.pos_sigma = 0.2;
    t.vel_sigma = 0.3;
    t.utime = 1000000;
    m.n_tracks = 1;
    m.tracks = &t;
    n = gadpp_tracks_t_encode(b, 0, cap, &m);
    assert_true(n > 0);
    if (key)
        assert_int_equal(gadpp_auth_sign(key, b, (size_t)n), 0);
    return n;
}

static void test_network_tracks_rules(void **state)
{
    static robot_net_tracks a;
    static gadpp_auth_key key, other;
    uint8_t b[1024];
    uint8_t raw[32];
    robot_track out[4];
    int n, i;
    (void)state;
    for (i = 0; i < 32; i++)
        raw[i] = (uint8_t)(i * 7 + 1);
    assert_int_equal(gadpp_auth_key_init(&key, raw, sizeof raw), 0);
    raw[0] ^= 1;
    assert_int_equal(gadpp_auth_key_init(&other, raw, sizeof raw), 0);

    robot_net_tracks_init(&a, &key);
    n = encode_tracks(b, sizeof b, GADPP_SENDER_BASESTATION, 1, 5, 3.0, &key);
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n), ROBOT_TRACKS_OK);
    /* predicted: 1 s after its sighting at 1 m/s */
    assert_int_equal(robot_net_tracks_at(&a, 2.0, 3.0, out, 4), 1);
    assert_true(fabs(out[0].x - 4.0) < 1e-9 && fabs(out[0].age - 1.0) < 1e-9);
    assert_true(out[0].pos_sigma > 0.2);
    assert_int_equal(out[0].source, ROBOT_TRACK_NETWORK);
    /* too old */
    assert_int_equal(robot_net_tracks_at(&a, 5.0, 3.0, out, 4), 0);
    /* replay, forged, wrong sender, truncated, trailing byte */
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n), ROBOT_TRACKS_REPLAY);
    n = encode_tracks(b, sizeof b, GADPP_SENDER_BASESTATION, 2, 5, 3.0, &other);
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n), ROBOT_TRACKS_AUTH);
    n = encode_tracks(b, sizeof b, 12, 3, 5, 3.0, &key);
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n), ROBOT_TRACKS_SENDER);
    n = encode_tracks(b, sizeof b, GADPP_SENDER_BASESTATION, 4, 5, NAN, &key);
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n), ROBOT_TRACKS_VALUE);
    assert_non_null(strstr(a.reason, "track 0"));
    n = encode_tracks(b, sizeof b, GADPP_SENDER_BASESTATION, 5, 5, 6.0, &key);
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n - 3), ROBOT_TRACKS_DECODE);
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n + 1), ROBOT_TRACKS_DECODE);
    /* the picture is still the first one */
    assert_int_equal(robot_net_tracks_at(&a, 2.0, 3.0, out, 4), 1);
    assert_true(fabs(out[0].x - 4.0) < 1e-9);
    assert_int_equal(robot_net_tracks_offer(&a, b, (size_t)n), ROBOT_TRACKS_OK);
    assert_int_equal(robot_net_tracks_at(&a, 1.0, 3.0, out, 4), 1);
    assert_true(fabs(out[0].x - 6.0) < 1e-9);
    assert_int_equal(a.counts[ROBOT_TRACKS_OK], 2);
    assert_int_equal(a.counts[ROBOT_TRACKS_DECODE], 2);
    assert_int_equal(a.counts[ROBOT_TRACKS_REPLAY], 1);
    assert_int_equal(a.counts[ROBOT_TRACKS_AUTH], 1);
}

static void test_scan_bytes(void **state)
{
    gadpp_scan_t m;
    float r[4] = {1, 0, 2.5f, 3}, got[8];
    uint8_t b[512];
    robot_scan s;
    char why[200];
    int n;
    (void)state;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = GADPP_SENDER_WORLD;
    m.sense_utime = 2500000;
    m.x = 1;
    m.y = 2;
    m.heading = 0.5;
    m.angle_min = -1;
    m.angle_step = 0.5f;
    m.range_max = 10;
    m.n_ranges = 4;
    m.ranges = r;
    n = gadpp_scan_t_encode(b, 0, sizeof b, &m);
    assert_true(n > 0);
    assert_int_equal(robot_scan_from_bytes(b, (size_t)n, &s, got, 8, why, sizeof why), 0);
    assert_true(s.t == 2.5 && s.x == 1 && s.n == 4 && got[2] == 2.5f && s.ranges == got);
    assert_int_equal(robot_scan_from_bytes(b, (size_t)n, &s, got, 3, why, sizeof why), -1);
    assert_non_null(strstr(why, "4 beams"));
    assert_int_equal(robot_scan_from_bytes(b, (size_t)n - 1, &s, got, 8, why, sizeof why), -1);
    assert_non_null(strstr(why, "truncated"));
    b[0] ^= 0xff;
    assert_int_equal(robot_scan_from_bytes(b, (size_t)n, &s, got, 8, why, sizeof why), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_static_wall_is_not_a_mover),
        cmocka_unit_test(test_moving_disc_is_tracked),
        cmocka_unit_test(test_still_square_seen_from_a_moving_robot),
        cmocka_unit_test(test_two_movers_keep_their_tracks),
        cmocka_unit_test(test_lost_track_is_dropped),
        cmocka_unit_test(test_bad_sweeps_are_refused),
        cmocka_unit_test(test_network_tracks_rules),
        cmocka_unit_test(test_scan_bytes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
