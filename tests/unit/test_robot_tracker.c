/* test_robot_tracker.c - the robot's lidar tracker (robot/tracker.h) on
 * sweeps this test casts itself, without Box2D: a 20 x 20 m room with a
 * static box, discs moving through it, range noise and dropouts from a
 * seeded generator. Movers tracked at constant velocity, round a corner,
 * crossing each other; a static map giving no track; malformed sweeps
 * dropped and counted. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gadpp/rng.h>

#include "../../robot/scan_wire.h"
#include "../../robot/tracker.h"

#define PI 3.14159265358979323846
#define ROOM 20.0
#define CELL 0.1
#define NCELL 200

/* The room's static box, in the map and in the casts. */
static const double BOX[4] = {12, 12, 14, 15}; /* x0 y0 x1 y1 */

typedef struct disc {
    double x, y, r;
} disc;

/* The lidar as the scenario's defaults make it, over this room. */
typedef struct sensor {
    int beams;
    double range_max, noise, dropout;
    gadpp_rng rng;
} sensor;

static uint8_t g_cells[NCELL * NCELL];
/* A square mover (x0 y0 x1 y1) the casts see when g_have_mbox. */
static double g_mbox[4];
static int g_have_mbox;
static gadpp_field g_field;
static robot_tracker g_tk;
static robot_scan g_scan;

static void make_map(void)
{
    gadpp_vec2 o = {0, 0}, box[4];
    memset(g_cells, 0, sizeof g_cells);
    assert_int_equal(gadpp_field_init(&g_field, g_cells, sizeof g_cells, NCELL, NCELL, (gadpp_real)CELL, o), 0);
    box[0].x = (gadpp_real)BOX[0]; box[0].y = (gadpp_real)BOX[1];
    box[1].x = (gadpp_real)BOX[2]; box[1].y = (gadpp_real)BOX[1];
    box[2].x = (gadpp_real)BOX[2]; box[2].y = (gadpp_real)BOX[3];
    box[3].x = (gadpp_real)BOX[0]; box[3].y = (gadpp_real)BOX[3];
    assert_true(gadpp_field_fill_polygon(&g_field, box, 4, GADPP_CELL_STATIC) > 0);
}

static void sensor_init(sensor *se, uint32_t seed)
{
    se->beams = 360;
    se->range_max = 10;
    se->noise = 0.015;
    se->dropout = 0.01;
    gadpp_rng_seed(&se->rng, seed);
}

static double gauss(gadpp_rng *r)
{
    for (;;) {
        double u = 2.0 * (double)gadpp_rng_uniform(r) - 1, v = 2.0 * (double)gadpp_rng_uniform(r) - 1;
        double s = u * u + v * v;
        if (s > 0 && s < 1)
            return u * sqrt(-2 * log(s) / s);
    }
}

/* Distance along the unit ray (c, s) from (x, y) to the circle, or INFINITY. */
static double ray_disc(double x, double y, double c, double s, const disc *d)
{
    double fx = x - d->x, fy = y - d->y, b = fx * c + fy * s;
    double q = fx * fx + fy * fy - d->r * d->r, disc2 = b * b - q, t;
    if (disc2 < 0)
        return INFINITY;
    t = -b - sqrt(disc2);
    return t > 0 ? t : INFINITY;
}

/* Distance to an axis-aligned box from outside it (slabs), or INFINITY. */
static double ray_box(double x, double y, double c, double s, const double *b)
{
    double t0 = -INFINITY, t1 = INFINITY, p[2] = {x, y}, u[2] = {c, s};
    int k;
    for (k = 0; k < 2; k++) {
        double lo = b[k], hi = b[k + 2];
        if (fabs(u[k]) < 1e-12) {
            if (p[k] < lo || p[k] > hi)
                return INFINITY;
            continue;
        }
        {
            double a = (lo - p[k]) / u[k], e = (hi - p[k]) / u[k];
            if (a > e) {
                double w = a; a = e; e = w;
            }
            t0 = fmax(t0, a);
            t1 = fmin(t1, e);
        }
    }
    return t0 <= t1 && t0 > 0 ? t0 : INFINITY;
}

/* The room's walls from inside. */
static double ray_room(double x, double y, double c, double s)
{
    double t = INFINITY;
    if (c > 1e-12) t = fmin(t, (ROOM - x) / c);
    if (c < -1e-12) t = fmin(t, -x / c);
    if (s > 1e-12) t = fmin(t, (ROOM - y) / s);
    if (s < -1e-12) t = fmin(t, -y / s);
    return t;
}

/* One sweep at time t from (x, y, heading) over the room, the box and the discs. */
static void cast(sensor *se, double t, double x, double y, double heading, const disc *d, int nd,
                 robot_scan *sc)
{
    int i, k;
    sc->t = t;
    sc->x = x;
    sc->y = y;
    sc->heading = heading;
    sc->angle_min = -PI;
    sc->angle_step = 2 * PI / se->beams;
    sc->range_max = se->range_max;
    sc->n_ranges = se->beams;
    for (i = 0; i < se->beams; i++) {
        double a = heading + sc->angle_min + i * sc->angle_step, c = cos(a), s = sin(a);
        double r = fmin(ray_room(x, y, c, s), ray_box(x, y, c, s, BOX));
        double drop = (double)gadpp_rng_uniform(&se->rng), e = se->noise * gauss(&se->rng);
        for (k = 0; k < nd; k++)
            r = fmin(r, ray_disc(x, y, c, s, &d[k]));
        if (g_have_mbox)
            r = fmin(r, ray_box(x, y, c, s, g_mbox));
        if (r > se->range_max || drop < se->dropout)
            r = 0;
        else
            r = fmin(fmax(r + e, 1e-3), se->range_max);
        sc->ranges[i] = (float)r;
    }
}

static void tracker_with_map(void)
{
    char err[200];
    make_map();
    assert_int_equal(robot_tracker_init(&g_tk, NULL, err, sizeof err), 0);
    assert_int_equal(robot_tracker_set_map(&g_tk, &g_field, err, sizeof err), 0);
}

/* The confirmed track nearest (x, y), or NULL; *d its distance. */
static const robot_track *nearest(const robot_track *tr, int n, double x, double y, double *d)
{
    const robot_track *best = NULL;
    int i;
    *d = INFINITY;
    for (i = 0; i < n; i++) {
        double e = hypot(tr[i].x - x, tr[i].y - y);
        if (e < *d) {
            *d = e;
            best = &tr[i];
        }
    }
    return best;
}

/* A robot driving round the room past the box, with only the map in view:
 * every return is the map's, no track is ever confirmed. */
static void test_static_map_gives_no_tracks(void **state)
{
    sensor se;
    robot_track tr[ROBOT_TRACK_MAX];
    int k;
    (void)state;
    tracker_with_map();
    sensor_init(&se, 1);
    for (k = 0; k < 300; k++) {
        double t = k * 0.1, x = 3 + 0.5 * t, y = 3 + 0.3 * t;
        cast(&se, t, x, y, 0.5 + 0.01 * k, NULL, 0, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
        assert_int_equal(robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX), 0);
    }
    print_message("static map: %ld sweeps, %ld returns, %ld the map's, %ld clusters\n",
                  g_tk.n_scans, g_tk.n_returns, g_tk.n_static, g_tk.n_clusters_total);
    assert_int_equal(g_tk.n_scans, 300);
    assert_true(g_tk.n_returns > 300 * 100); /* about half the beams reach a wall within 10 m */
    assert_int_equal(g_tk.n_static, g_tk.n_returns);
    assert_int_equal(g_tk.n_confirmed, 0);
}

/* A post so thin that one or two beams hit it: clusters, but never a
 * track (a polygon's edge seen along its face gives such strays). */
static void test_stray_returns_start_no_track(void **state)
{
    sensor se;
    robot_track tr[ROBOT_TRACK_MAX];
    disc d = {9, 5, 0.04};
    int k;
    (void)state;
    tracker_with_map();
    sensor_init(&se, 10);
    for (k = 0; k < 30; k++) {
        cast(&se, k * 0.1, 4, 5, 0, &d, 1, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
        assert_int_equal(robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX), 0);
    }
    assert_true(g_tk.n_clusters_total >= 20);
    assert_int_equal(g_tk.n_tracks, 0);
}

/* Without the map the same sweeps are all clusters: the filter above is
 * what removed them (the assertion above can fail). */
static void test_without_map_walls_are_clusters(void **state)
{
    sensor se;
    char err[200];
    (void)state;
    assert_int_equal(robot_tracker_init(&g_tk, NULL, err, sizeof err), 0);
    sensor_init(&se, 1);
    cast(&se, 0, 3, 3, 0.5, NULL, 0, &g_scan);
    assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
    assert_int_equal(g_tk.n_static, 0);
    assert_true(g_tk.n_clusters_total + g_tk.n_too_wide >= 1);
}

/* A disc of 0.5 m at 1.2 m/s across the room, the robot driving too:
 * confirmed after 3 sweeps; from 2 s on, every sweep's track within
 * 0.15 m and 0.2 m/s of the truth (0.08 m/s on average), its radius within
 * 0.15 m, and its sigmas honest (the errors below 3 sigma + 5 cm). */
static void test_constant_velocity_disc(void **state)
{
    sensor se;
    robot_track tr[ROBOT_TRACK_MAX];
    disc d = {4, 12, 0.5};
    const double vx = 1.2, vy = -0.4;
    double emax = 0, vmax = 0, esum = 0, vsum = 0;
    int k, n, ne = 0, id = -1;
    (void)state;
    tracker_with_map();
    sensor_init(&se, 2);
    for (k = 0; k <= 80; k++) {
        double t = k * 0.1, e, ev;
        const robot_track *m;
        d.x = 4 + vx * t;
        d.y = 12 + vy * t;
        cast(&se, t, 4 + 0.3 * t, 5, 0.0, &d, 1, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
        n = robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX);
        if (k < 2) {
            assert_int_equal(n, 0); /* tentative for its first two sweeps */
            continue;
        }
        assert_int_equal(n, 1);
        m = nearest(tr, n, d.x, d.y, &e);
        assert_int_equal(m->source, ROBOT_TRACK_SCAN);
        assert_true(fabs(m->t - t) < 1e-9);
        if (id < 0)
            id = m->id;
        assert_int_equal(m->id, id); /* one track all along */
        if (t < 2.0)
            continue;
        ev = hypot(m->vx - vx, m->vy - vy);
        emax = fmax(emax, e);
        vmax = fmax(vmax, ev);
        esum += e;
        vsum += ev;
        ne++;
        assert_true(e < 0.15);
        assert_true(ev < 0.2);
        assert_true(ev < 3 * m->vel_sigma + 0.05);
        assert_true(fabs(m->radius - d.r) < 0.15);
        assert_true(e < 3 * m->pos_sigma + 0.05);
        assert_true(m->pos_sigma < 0.1 && m->vel_sigma < 0.5);
    }
    print_message("constant velocity: from 2 s, position error mean %.3f max %.3f m, "
                  "velocity error mean %.3f max %.3f m/s\n", esum / ne, emax, vsum / ne, vmax);
    assert_true(vsum / ne < 0.08);
    assert_int_equal(ne, 61);
}

/* A disc at 1.5 m/s along x turns a corner at t = 4 s, the script's
 * instant turn: to +y (90 degrees), or back along -x (a bounce's reversal,
 * a 3 m/s change of velocity). A confirmed track stays within 0.4 m of it
 * at every sweep from 0.5 s after the turn, and its velocity within
 * 0.3 m/s from 1.5 s after it. */
static void corner_run(int reverse, uint32_t seed)
{
    sensor se;
    robot_track tr[ROBOT_TRACK_MAX];
    disc d = {3, 8, 0.4};
    double worst_after = 0, vworst = 0, t_ok = -1;
    int k, id_before = -1, id_after = -1;
    tracker_with_map();
    sensor_init(&se, seed);
    for (k = 0; k <= 80; k++) {
        double t = k * 0.1, e, vx, vy;
        const robot_track *m;
        int n;
        if (t < 4) {
            vx = 1.5;
            vy = 0;
            d.x = 3 + 1.5 * t;
            d.y = 8;
        } else {
            vx = reverse ? -1.5 : 0;
            vy = reverse ? 0 : 1.5;
            d.x = 9 + vx * (t - 4);
            d.y = 8 + vy * (t - 4);
        }
        cast(&se, t, 9, 4, PI / 2, &d, 1, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
        n = robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX);
        m = nearest(tr, n, d.x, d.y, &e);
        if (fabs(t - 3.9) < 1e-9) {
            assert_non_null(m);
            id_before = m->id;
        }
        if (t < 4.5 - 1e-9)
            continue;
        assert_non_null(m);
        id_after = m->id;
        worst_after = fmax(worst_after, e);
        assert_true(e < 0.4);
        if (hypot(m->vx - vx, m->vy - vy) < 0.3 && t_ok < 0)
            t_ok = t;
        if (t >= 5.5 - 1e-9) {
            vworst = fmax(vworst, hypot(m->vx - vx, m->vy - vy));
            assert_true(hypot(m->vx - vx, m->vy - vy) < 0.3);
        }
    }
    print_message("%s: from 0.5 s after it, position error max %.3f m; velocity within "
                  "0.3 m/s from %.1f s after it, max %.3f m/s from 1.5 s; track %s\n",
                  reverse ? "reversal" : "corner", worst_after, t_ok - 4, vworst,
                  id_before == id_after ? "kept" : "re-acquired as a new one");
}

static void test_corner_is_reacquired(void **state)
{
    (void)state;
    corner_run(0, 3);
}

static void test_reversal_is_reacquired(void **state)
{
    (void)state;
    corner_run(1, 3);
}

/* A 2 x 2 m block standing at (10, 7): seen square on (a flat face) and
 * from a corner, its track's centre within the stated error and its extent
 * covering the block (bounding radius 1.41 m, within 0.4 m over). */
static void block_run(double rx, double ry, double tol, const char *what)
{
    sensor se;
    robot_track tr[ROBOT_TRACK_MAX];
    double e;
    const robot_track *m;
    int k, n;
    tracker_with_map();
    sensor_init(&se, 9);
    g_mbox[0] = 9; g_mbox[1] = 6; g_mbox[2] = 11; g_mbox[3] = 8;
    g_have_mbox = 1;
    for (k = 0; k < 20; k++) {
        cast(&se, k * 0.1, rx, ry, 0, NULL, 0, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
    }
    g_have_mbox = 0;
    n = robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX);
    assert_int_equal(n, 1);
    m = nearest(tr, n, 10, 7, &e);
    print_message("block %s: centre %.3f m off, radius %.2f (bounding 1.41), speed %.3f m/s\n",
                  what, e, m->radius, hypot(m->vx, m->vy));
    assert_true(e < tol);
    assert_true(m->radius > 1.41 - 0.2 && m->radius < 1.41 + 0.4);
    assert_true(hypot(m->vx, m->vy) < 0.1);
}

static void test_block_seen_square_on_and_from_a_corner(void **state)
{
    (void)state;
    block_run(10, 2, 0.15, "square on");
    block_run(5, 2, 0.3, "from a corner");
}

/* Two discs crossing each other's path (closest 1.4 m apart, centre to
 * centre) keep their own tracks: the track following each before the
 * crossing is the one following it after. */
static void test_crossing_movers_keep_their_tracks(void **state)
{
    sensor se;
    robot_track tr[ROBOT_TRACK_MAX];
    disc d[2] = {{4, 10, 0.3}, {10, 2, 0.3}};
    int k, id0 = -1, id1 = -1, n;
    (void)state;
    tracker_with_map();
    sensor_init(&se, 4);
    for (k = 0; k <= 120; k++) {
        double t = k * 0.1, e0, e1;
        const robot_track *m0, *m1;
        d[0].x = 4 + t;
        d[1].y = 2 + t;
        cast(&se, t, 12, 5, PI, d, 2, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
        n = robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX);
        if (t < 1.0)
            continue;
        m0 = nearest(tr, n, d[0].x, d[0].y, &e0);
        m1 = nearest(tr, n, d[1].x, d[1].y, &e1);
        if (!(e0 < 0.3 && e1 < 0.3))
            print_message("t %.1f n %d e0 %.3f e1 %.3f clusters %d\n", t, n, e0, e1, g_tk.n_clusters);
        assert_non_null(m0);
        assert_non_null(m1);
        assert_true(e0 < 0.3 && e1 < 0.3);
        assert_int_not_equal(m0->id, m1->id);
        if (id0 < 0) {
            id0 = m0->id;
            id1 = m1->id;
        }
        assert_int_equal(m0->id, id0);
        assert_int_equal(m1->id, id1);
        assert_int_equal(n, 2);
    }
    print_message("crossing: tracks %d and %d kept, %ld confirmed in all\n", id0, id1,
                  g_tk.n_confirmed);
    assert_int_equal(g_tk.n_confirmed, 2);
}

/* A mover that leaves the sensor's range is deleted within max_coast; a
 * fresh one in view later gets a new id. */
static void test_lost_mover_is_deleted(void **state)
{
    sensor se;
    robot_track tr[ROBOT_TRACK_MAX];
    disc d = {6, 6, 0.4};
    int k, n = 0, first = -1;
    (void)state;
    tracker_with_map();
    sensor_init(&se, 5);
    for (k = 0; k < 20; k++) {
        cast(&se, k * 0.1, 4, 4, 0, &d, 1, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
    }
    n = robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX);
    assert_int_equal(n, 1);
    first = tr[0].id;
    /* It vanishes (a mover's hidden interval): misses in plain view. */
    for (k = 20; k < 30; k++) {
        cast(&se, k * 0.1, 4, 4, 0, NULL, 0, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
        n = robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX);
        if (k < 24)
            assert_int_equal(n, 1); /* coasting: reported, its time the last sighting */
    }
    assert_int_equal(n, 0);
    for (k = 30; k < 40; k++) {
        cast(&se, k * 0.1, 4, 4, 0, &d, 1, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
    }
    n = robot_tracker_tracks(&g_tk, tr, ROBOT_TRACK_MAX);
    assert_int_equal(n, 1);
    assert_int_not_equal(tr[0].id, first);
}

/* Every malformed sweep is dropped whole, counted by its fault with a
 * reason naming the field, and leaves the tracks as they were. */
static void test_malformed_scans_dropped(void **state)
{
    sensor se;
    robot_track before[ROBOT_TRACK_MAX], after[ROBOT_TRACK_MAX];
    disc d = {6, 6, 0.4};
    int k, nb, na;
    struct {
        robot_scan_fault f;
        const char *why;
    } cases[] = {{ROBOT_SCAN_BEAMS, "n_ranges = 0"},      {ROBOT_SCAN_BEAMS, "n_ranges = 4097"},
                 {ROBOT_SCAN_POSE, "pose"},               {ROBOT_SCAN_POSE, "pose"},
                 {ROBOT_SCAN_ANGLES, "angle_step 0"},     {ROBOT_SCAN_ANGLES, "angle_step -0.1"},
                 {ROBOT_SCAN_ANGLES, "at most one turn"}, {ROBOT_SCAN_RANGE_MAX, "range_max = 0"},
                 {ROBOT_SCAN_RANGE_MAX, "range_max = inf"}, {ROBOT_SCAN_RANGES, "ranges[7] = nan"},
                 {ROBOT_SCAN_RANGES, "ranges[8] = -1"},   {ROBOT_SCAN_RANGES, "ranges[9] = 10.5"},
                 {ROBOT_SCAN_TIME, "not after the last sweep's"}};
    char err[200];
    (void)state;
    tracker_with_map();
    sensor_init(&se, 6);
    for (k = 0; k < 10; k++) {
        cast(&se, k * 0.1, 4, 4, 0, &d, 1, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
    }
    nb = robot_tracker_tracks(&g_tk, before, ROBOT_TRACK_MAX);
    assert_int_equal(nb, 1);
    for (k = 0; k < (int)(sizeof cases / sizeof cases[0]); k++) {
        cast(&se, 1.0 + 0.1 * k, 4, 4, 0, &d, 1, &g_scan);
        switch (k) {
        case 0: g_scan.n_ranges = 0; break;
        case 1: g_scan.n_ranges = ROBOT_SCAN_MAX_BEAMS + 1; break;
        case 2: g_scan.x = NAN; break;
        case 3: g_scan.t = INFINITY; break;
        case 4: g_scan.angle_step = 0; break;
        case 5: g_scan.angle_step = -0.1; break;
        case 6: g_scan.angle_step = 0.1; break; /* 360 beams of 0.1 rad: 5.7 turns */
        case 7: g_scan.range_max = 0; break;
        case 8: g_scan.range_max = INFINITY; break;
        case 9: g_scan.ranges[7] = NAN; break;
        case 10: g_scan.ranges[8] = -1; break;
        case 11: g_scan.ranges[9] = 10.5f; break;
        case 12: g_scan.t = 0.5; break; /* before the last sweep (0.9 s) */
        }
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), cases[k].f);
        if (!strstr(g_tk.reason, cases[k].why))
            fail_msg("case %d: \"%s\" lacks \"%s\"", k, g_tk.reason, cases[k].why);
    }
    assert_int_equal(robot_tracker_dropped(&g_tk), (long)(sizeof cases / sizeof cases[0]));
    assert_int_equal(g_tk.n_dropped[ROBOT_SCAN_BEAMS], 2);
    assert_int_equal(g_tk.n_dropped[ROBOT_SCAN_ANGLES], 3);
    assert_int_equal(g_tk.n_dropped[ROBOT_SCAN_RANGES], 3);
    assert_int_equal(g_tk.n_dropped[ROBOT_SCAN_TIME], 1);
    assert_int_equal(g_tk.n_scans, 10);
    na = robot_tracker_tracks(&g_tk, after, ROBOT_TRACK_MAX);
    assert_int_equal(na, nb);
    assert_memory_equal(before, after, sizeof before[0] * (size_t)nb);
    assert_string_equal(robot_scan_fault_name(ROBOT_SCAN_RANGES), "ranges");
    assert_string_equal(robot_scan_fault_name((robot_scan_fault)99), "unknown");
    /* Config and map errors, named. */
    {
        robot_tracker_config c;
        memset(&c, 0, sizeof c);
        c.max_accel = NAN;
        assert_int_equal(robot_tracker_init(&g_tk, &c, err, sizeof err), -1);
        assert_non_null(strstr(err, "max_accel = nan"));
        memset(&c, 0, sizeof c);
        c.confirm_hits = -1;
        assert_int_equal(robot_tracker_init(&g_tk, &c, err, sizeof err), -1);
        assert_non_null(strstr(err, "confirm_hits = -1"));
        assert_int_equal(robot_tracker_init(&g_tk, NULL, err, sizeof err), 0);
        assert_int_equal(robot_tracker_set_map(&g_tk, NULL, err, sizeof err), -1);
        assert_non_null(strstr(err, "no field"));
    }
}

/* More movers than track slots: the table stays bounded, the overflow is
 * counted, nothing is written past the caller's capacity. */
static void test_tables_are_bounded(void **state)
{
    sensor se;
    static disc d[70];
    robot_track tr[8];
    int k, i, n;
    (void)state;
    tracker_with_map();
    sensor_init(&se, 7);
    se.beams = 4096;
    /* 70 posts on a ring of 5 m round the robot, 0.35 m between them (more
     * than the 0.32 m that joins returns there): 70 clusters. */
    for (i = 0; i < 70; i++) {
        d[i].x = 7 + 5 * cos(2 * PI * i / 70);
        d[i].y = 7 + 5 * sin(2 * PI * i / 70);
        d[i].r = 0.05;
    }
    for (k = 0; k < 5; k++) {
        cast(&se, k * 0.1, 7, 7, 0, d, 70, &g_scan);
        assert_int_equal(robot_tracker_update(&g_tk, &g_scan), ROBOT_SCAN_OK);
    }
    print_message("bounded: %d tracks, %ld refused, %d clusters\n", g_tk.n_tracks, g_tk.n_full, g_tk.n_clusters);
    assert_int_equal(g_tk.n_clusters, 70);
    assert_int_equal(g_tk.n_tracks, ROBOT_TRACKER_MAX_TRACKS);
    assert_true(g_tk.n_full > 0);
    n = robot_tracker_tracks(&g_tk, tr, 8);
    assert_int_equal(n, 8);
}

/* A sweep through scan_t and back is the same sweep (ranges are float on
 * both sides, angles float on the wire); a truncated or foreign buffer is
 * refused with the wire check's reason; an empty sweep decodes and the
 * tracker drops it as "beams". */
static void test_scan_wire_round_trip(void **state)
{
    static robot_scan back;
    static uint8_t buf[20000];
    sensor se;
    gadpp_scan_t m;
    char why[200];
    disc d = {6, 6, 0.4};
    int n;
    (void)state;
    sensor_init(&se, 8);
    cast(&se, 12.345678, 4, 4, 0.5, &d, 1, &g_scan);
    memset(&m, 0, sizeof m);
    assert_int_equal(robot_scan_to_msg(&g_scan, &m), 0);
    assert_true(m.sense_utime == 12345678);
    n = gadpp_scan_t_encode(buf, 0, (int)sizeof buf, &m);
    assert_true(n > 360 * 4);
    assert_int_equal(robot_scan_from_bytes(buf, (size_t)n, &back, why, sizeof why), 0);
    assert_int_equal(back.n_ranges, 360);
    assert_memory_equal(back.ranges, g_scan.ranges, 360 * sizeof(float));
    assert_true(fabs(back.t - 12.345678) < 1e-9 && back.x == 4 && back.heading == 0.5);
    assert_true(fabs(back.angle_step - g_scan.angle_step) < 1e-6);
    assert_int_equal(robot_scan_from_bytes(buf, (size_t)n - 1, &back, why, sizeof why), -1);
    assert_non_null(strstr(why, "scan_t"));
    buf[0] ^= 0x55; /* another type's fingerprint */
    assert_int_equal(robot_scan_from_bytes(buf, (size_t)n, &back, why, sizeof why), -1);
    buf[0] ^= 0x55;
    g_scan.n_ranges = 0;
    assert_int_equal(robot_scan_to_msg(&g_scan, &m), -1);
    m.n_ranges = 0;
    n = gadpp_scan_t_encode(buf, 0, (int)sizeof buf, &m);
    assert_int_equal(robot_scan_from_bytes(buf, (size_t)n, &back, why, sizeof why), 0);
    assert_int_equal(back.n_ranges, 0);
    tracker_with_map();
    assert_int_equal(robot_tracker_update(&g_tk, &back), ROBOT_SCAN_BEAMS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_static_map_gives_no_tracks),
        cmocka_unit_test(test_without_map_walls_are_clusters),
        cmocka_unit_test(test_stray_returns_start_no_track),
        cmocka_unit_test(test_constant_velocity_disc),
        cmocka_unit_test(test_corner_is_reacquired),
        cmocka_unit_test(test_reversal_is_reacquired),
        cmocka_unit_test(test_block_seen_square_on_and_from_a_corner),
        cmocka_unit_test(test_crossing_movers_keep_their_tracks),
        cmocka_unit_test(test_lost_mover_is_deleted),
        cmocka_unit_test(test_malformed_scans_dropped),
        cmocka_unit_test(test_tables_are_bounded),
        cmocka_unit_test(test_scan_wire_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
