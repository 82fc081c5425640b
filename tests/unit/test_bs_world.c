/*
 * test_bs_world.c - the base station's world model: tracks from alerts,
 * snapshots, disappearance, expiry, prediction, merging across clusters and
 * head terms.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "../../basestation/world_model.h"
#include "test_bs_fixtures.h"

#define S 1000000LL   /* one second in microseconds */

static bs_world W;
static bs_obstacle O[32];

static void init_world(void)
{
    assert_int_equal(bs_world_init(&W, NULL), 0);
}

static void test_config(void **state)
{
    bs_world_config c;
    (void)state;
    memset(&c, 0, sizeof c);
    c.expire_s = -1;
    assert_int_equal(bs_world_init(&W, &c), -1);
    c.expire_s = NAN;
    assert_int_equal(bs_world_init(&W, &c), -1);
    c.expire_s = 2;
    assert_int_equal(bs_world_init(&W, &c), 0);
    assert_true(W.cfg.expire_s == 2);
    assert_true(W.cfg.unseen_s == 10);            /* zero took the default */
}

static void test_appear_move_disappear(void **state)
{
    fx_alert f;
    bs_obstacle rm[4];
    uint64_t g;
    (void)state;
    init_world();
    assert_int_equal(bs_world_obstacles(&W, 0, O, 32), 0);

    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_APPEARED, 3, 10, 20, 1.5, 0, 0, 1 * S);
    fx_square(&f, GADPP_TRACK_EVENT_T_APPEARED, 4, 40, 40, 2, 1 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 1 * S), 2);
    assert_int_equal(bs_world_obstacles(&W, 1 * S, O, 32), 2);
    assert_int_equal(O[0].shape.kind, BS_SHAPE_DISC);
    assert_true(O[0].shape.radius == 1.5);
    assert_int_equal(O[1].shape.kind, BS_SHAPE_POLYGON);
    assert_int_equal(O[1].shape.n, 4);
    assert_int_equal(O[1].n_tracks, 1);

    /* A refresh that does not move anything is no change. */
    g = W.generation;
    fx_alert_init(&f, 5, 0, 2, 2 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_PRESENT, 3, 10, 20, 1.5, 0, 0, 2 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 2 * S), 0);
    assert_true(W.generation == g);

    fx_alert_init(&f, 5, 0, 3, 3 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_MOVED, 3, 12, 20, 1.5, 0, 0, 3 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 3 * S), 1);
    assert_true(W.generation > g);
    bs_world_obstacles(&W, 3 * S, O, 32);
    assert_true(O[0].shape.x == 12);

    fx_alert_init(&f, 5, 0, 4, 4 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_DISAPPEARED, 3, 12, 20, 1.5, 0, 0, 4 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 4 * S), 1);
    assert_int_equal(bs_world_obstacles(&W, 4 * S, O, 32), 1);
    assert_int_equal(bs_world_take_removed(&W, rm, 4), 1);
    assert_true(rm[0].shape.x == 12);
    assert_int_equal(bs_world_take_removed(&W, rm, 4), 0);   /* taken once */

    /* Disappearing what we never had changes nothing. */
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 4 * S), 0);
}

static void test_snapshot_replaces_cluster(void **state)
{
    fx_alert f;
    (void)state;
    init_world();
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 10, 10, 1, 0, 0, 1 * S);
    fx_disc(&f, 0, 2, 20, 10, 1, 0, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    fx_alert_init(&f, 6, 1, 1, 1 * S);                   /* another cluster */
    fx_disc(&f, 0, 1, 80, 80, 1, 0, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    assert_int_equal(bs_world_track_count(&W), 3);

    /* Cluster 0's snapshot holds only track 2: track 1 is gone, cluster 1
     * untouched. */
    fx_alert_init(&f, 5, 0, 2, 2 * S);
    f.a.snapshot = 1;
    fx_disc(&f, GADPP_TRACK_EVENT_T_PRESENT, 2, 20, 10, 1, 0, 0, 2 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 2 * S), 1);
    assert_int_equal(bs_world_track_count(&W), 2);
    assert_int_equal(bs_world_obstacles(&W, 2 * S, O, 32), 2);
    assert_true((O[0].shape.x == 20 && O[1].shape.x == 80) ||
                (O[0].shape.x == 80 && O[1].shape.x == 20));

    /* An empty snapshot clears the cluster (how a restarted station learns
     * nothing is left there). */
    fx_alert_init(&f, 5, 0, 3, 3 * S);
    f.a.snapshot = 1;
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 3 * S), 1);
    assert_int_equal(bs_world_track_count(&W), 1);
}

static void test_expiry(void **state)
{
    fx_alert f;
    bs_obstacle rm[4];
    (void)state;
    init_world();                                        /* expire 6 s, unseen 10 s */
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 10, 10, 1, 0, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    assert_int_equal(bs_world_expire(&W, 6 * S), 0);
    assert_int_equal(bs_world_expire(&W, 7 * S + 1), 1);  /* no news for > 6 s */
    assert_int_equal(bs_world_track_count(&W), 0);
    assert_int_equal(bs_world_take_removed(&W, rm, 4), 1);
    assert_int_equal(W.n_expired, 1);

    /* Refreshed, but the head has not seen it for more than unseen_s. */
    fx_alert_init(&f, 5, 0, 2, 12 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_PRESENT, 1, 10, 10, 1, 0, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 12 * S);
    assert_int_equal(bs_world_expire(&W, 12 * S), 1);
}

static void test_prediction_capped(void **state)
{
    fx_alert f;
    (void)state;
    init_world();                                        /* max_predict 3 s */
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 10, 10, 1, 1.0, -0.5, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    bs_world_obstacles(&W, 3 * S, O, 32);
    assert_float_equal(O[0].shape.x, 12.0, 1e-9);
    assert_float_equal(O[0].shape.y, 9.0, 1e-9);
    bs_world_obstacles(&W, 60 * S, O, 32);
    assert_float_equal(O[0].shape.x, 13.0, 1e-9);
    /* Asking for a time before the sighting does not run it backwards. */
    bs_world_obstacles(&W, 0, O, 32);
    assert_float_equal(O[0].shape.x, 10.0, 1e-9);
}

static void test_merge_across_clusters(void **state)
{
    fx_alert f;
    (void)state;
    init_world();
    /* Two heads see the same obstacle near their border, 0.3 m apart. */
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 11, 50.0, 50, 1.0, 0.5, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    fx_alert_init(&f, 6, 1, 1, 1 * S + 100000);
    fx_disc(&f, 0, 21, 50.3, 50, 1.2, 0.4, 0, 1 * S + 100000);
    bs_world_apply_alert(&W, &f.a, 1 * S + 100000);
    assert_int_equal(bs_world_track_count(&W), 2);
    assert_int_equal(bs_world_obstacles(&W, 1 * S + 100000, O, 32), 1);
    assert_int_equal(O[0].n_tracks, 2);
    /* The newer sighting (cluster 1) leads; the pad covers the other disc:
     * distance 0.3 - 0.05 travelled... the merged extent covers both. */
    assert_int_equal(O[0].cluster_id, 1);
    assert_true(O[0].shape.radius + O[0].pad + 1e-9 >=
                hypot(O[0].shape.x - 50.05, O[0].shape.y - 50) + 1.0);
    assert_int_equal(O[0].uid, 1);                       /* the older track's uid */

    /* Two tracks of one head are two obstacles, however close. */
    init_world();
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 50, 50, 1, 0, 0, 1 * S);
    fx_disc(&f, 0, 2, 50.5, 50, 1, 0, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    assert_int_equal(bs_world_obstacles(&W, 1 * S, O, 32), 2);

    /* Far apart, or crossing each other at different velocities: distinct. */
    init_world();
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 50, 50, 1, 0, 0, 1 * S);
    fx_disc(&f, 0, 2, 10, 10, 1, 1.5, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    fx_alert_init(&f, 6, 1, 1, 1 * S);
    fx_disc(&f, 0, 1, 53, 50, 1, 0, 0, 1 * S);            /* 3 m > 1 + 1 */
    fx_disc(&f, 0, 2, 10.2, 10, 1, -1.5, 0, 1 * S);       /* 3 m/s apart */
    bs_world_apply_alert(&W, &f.a, 1 * S);
    assert_int_equal(bs_world_obstacles(&W, 1 * S, O, 32), 4);
}

static void test_head_terms(void **state)
{
    fx_alert f;
    (void)state;
    init_world();
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    f.a.head_term = 2;
    fx_disc(&f, 0, 1, 30, 30, 1, 0, 0, 1 * S);
    bs_world_apply_alert(&W, &f.a, 1 * S);
    /* The cluster's deposed head (older term) is ignored. */
    fx_alert_init(&f, 6, 0, 1, 2 * S);
    f.a.head_term = 1;
    fx_disc(&f, 0, 9, 70, 70, 1, 0, 0, 2 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 2 * S), -1);
    assert_int_equal(W.n_stale_term, 1);
    /* The newly elected head renumbers: its track of the same obstacle
     * merges with the old head's until the old one expires or a snapshot
     * replaces it. */
    fx_alert_init(&f, 6, 0, 2, 2 * S);
    f.a.head_term = 3;
    fx_disc(&f, 0, 100, 30.2, 30, 1, 0, 0, 2 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 2 * S), 1);
    assert_int_equal(bs_world_obstacles(&W, 2 * S, O, 32), 1);
    assert_int_equal(O[0].n_tracks, 2);
    f.a.hdr.seq = 3;
    f.a.snapshot = 1;
    bs_world_apply_alert(&W, &f.a, 2 * S);
    assert_int_equal(bs_world_track_count(&W), 1);
}

static void test_capacity_and_alert_seqs(void **state)
{
    fx_alert f;
    int32_t snd[4];
    int64_t seq[4];
    (void)state;
    init_world();
    /* Fill the table: the overflow is counted, nothing is corrupted. */
    for (int k = 0; k < BS_WORLD_MAX_TRACKS / 8 + 1; k++) {
        fx_alert_init(&f, 5, 0, k + 1, 1 * S);
        for (int j = 0; j < 8; j++)
            fx_disc(&f, 0, k * 8 + j, 1 + (k * 8 + j) % 90, 1 + (k * 8 + j) / 90 * 4, 0.5, 0, 0, 1 * S);
        bs_world_apply_alert(&W, &f.a, 1 * S);
    }
    assert_int_equal(bs_world_track_count(&W), BS_WORLD_MAX_TRACKS);
    assert_int_equal(W.n_dropped_full, 8);
    /* Obstacles beyond cap are counted, not written. */
    assert_int_equal(bs_world_obstacles(&W, 1 * S, O, 32), BS_WORLD_MAX_TRACKS);
    assert_int_equal(bs_world_alert_seqs(&W, snd, seq, 4), 1);
    assert_int_equal(snd[0], 5);
    assert_int_equal(seq[0], BS_WORLD_MAX_TRACKS / 8 + 1);
}

static void test_late_sighting_only_refreshes(void **state)
{
    fx_alert f;
    (void)state;
    init_world();
    fx_alert_init(&f, 5, 0, 1, 5 * S);
    fx_disc(&f, 0, 1, 40, 40, 1, 0, 0, 5 * S);
    bs_world_apply_alert(&W, &f.a, 5 * S);
    /* An alert carrying an older sighting must not move it back. */
    fx_alert_init(&f, 5, 0, 2, 6 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_MOVED, 1, 30, 40, 1, 0, 0, 4 * S);
    assert_int_equal(bs_world_apply_alert(&W, &f.a, 6 * S), 0);
    bs_world_obstacles(&W, 6 * S, O, 32);
    assert_true(O[0].shape.x == 40);
    assert_true(O[0].last_seen_us == 5 * S);
}

/* A disc reported every 0.5 s moving along x at vx (positions given by
 * the caller's motion function), from t0 to t1 seconds. */
static long long seq_patrol;

static void report(double t, double x, double y, double vx, double vy)
{
    fx_alert f;
    fx_alert_init(&f, 5, 0, ++seq_patrol, (long long)(t * S));
    fx_disc(&f, GADPP_TRACK_EVENT_T_MOVED, 1, x, y, 1.0, vx, vy, (long long)(t * S));
    bs_world_apply_alert(&W, &f.a, (long long)(t * S));
}

static void test_patrol_region(void **state)
{
    int n;
    bs_world_config pc;
    (void)state;
    bs_world_default_config(&pc);
    assert_true(pc.patrol_window_s == 0);                /* off unless asked for */
    pc.patrol_window_s = 12;
    assert_int_equal(bs_world_init(&W, &pc), 0);
    seq_patrol = 0;
    /* Bouncing between x = 10 and x = 20 at 2 m/s along y = 50. */
    for (double t = 0; t <= 8.01; t += 0.5) {
        double ph = fmod(t, 10.0), x = ph < 5 ? 10 + 2 * ph : 20 - 2 * (ph - 5);
        report(t, x, 50, ph < 5 ? 2 : -2, 0);
    }
    n = bs_world_obstacles(&W, 8 * S, O, 32);
    assert_int_equal(n, 2);
    assert_int_equal(O[1].uid, O[0].uid | BS_WORLD_REGION_UID);
    assert_true(O[1].vx == 0 && O[1].vy == 0);
    assert_true(O[1].pad == 1.0);
    assert_int_equal(O[1].shape.kind, BS_SHAPE_POLYGON);
    assert_true(O[1].shape.n >= 4);
    /* The region covers the track the ring remembers (the last 15
     * sightings, x = 12 .. 20) and the way back. */
    assert_true(O[1].shape.x - O[1].shape.radius <= 12.01);
    assert_true(O[1].shape.x + O[1].shape.radius >= 19.99);
    assert_true(fabs(O[1].shape.y - 50) < 0.02);

    /* One way only: no region. */
    assert_int_equal(bs_world_init(&W, &pc), 0);
    for (double t = 0; t <= 8.01; t += 0.5)
        report(t, 10 + t, 50, 1, 0);
    assert_int_equal(bs_world_obstacles(&W, 8 * S, O, 32), 1);

    /* Turned once, long ago: the region is forgotten after the window. */
    assert_int_equal(bs_world_init(&W, &pc), 0);
    for (double t = 0; t <= 4.01; t += 0.5)
        report(t, 10 + t, 50, 1, 0);
    for (double t = 4.5; t <= 30.01; t += 0.5)
        report(t, 14 - (t - 4) * 0.1, 50, -0.3, 0);
    assert_int_equal(bs_world_obstacles(&W, 30 * S, O, 32), 1);

    /* Off (the default): the same bouncing gives no region. */
    {
        init_world();
        for (double t = 0; t <= 8.01; t += 0.5) {
            double ph = fmod(t, 10.0), x = ph < 5 ? 10 + 2 * ph : 20 - 2 * (ph - 5);
            report(t, x, 50, ph < 5 ? 2 : -2, 0);
        }
        assert_int_equal(bs_world_obstacles(&W, 8 * S, O, 32), 1);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_appear_move_disappear),
        cmocka_unit_test(test_snapshot_replaces_cluster),
        cmocka_unit_test(test_expiry),
        cmocka_unit_test(test_prediction_capped),
        cmocka_unit_test(test_merge_across_clusters),
        cmocka_unit_test(test_head_terms),
        cmocka_unit_test(test_capacity_and_alert_seqs),
        cmocka_unit_test(test_late_sighting_only_refreshes),
        cmocka_unit_test(test_patrol_region),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
