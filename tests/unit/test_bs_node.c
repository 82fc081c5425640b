/*
 * test_bs_node.c - the base station end to end without a network: encoded
 * messages in, paths out through the publish hook. The real planner runs
 * on a small map; every published path is checked against the obstacles,
 * its sequencing, and what it says it is based on.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_msgs/channels.h>

#include "../../basestation/bs_node.h"
#include "../../robot/tracks_accept.h"
#include "test_bs_fixtures.h"

#define S 1000000LL
#define TEST_PI 3.14159265358979323846

static bs_node N;
static gadpp_map M;
static gadpp_map_polygon POLY;
static gadpp_map_point WALL[4] = { { 9, 0 }, { 11, 0 }, { 11, 12 }, { 9, 12 } };
static char err[256];
static uint8_t buf[1 << 16];

/* The published paths, through the wire format (gadpp_path_t_copy hands
 * memcpy a NULL destination for empty arrays, which UBSan rejects). */
static gadpp_path_t PS[16], *P[16];
static int NP;
static uint8_t wire[1 << 18];

static int capture(void *ctx, const gadpp_path_t *msg)
{
    int n = gadpp_path_t_encode(wire, 0, sizeof wire, msg);
    (void)ctx;
    assert_true(n > 0);
    if (NP < 16) {
        assert_int_equal(gadpp_path_t_decode(wire, 0, n, &PS[NP]), n);
        P[NP] = &PS[NP];
        NP++;
    }
    return 0;
}

static void drop_paths(void)
{
    for (int i = 0; i < NP; i++)
        gadpp_path_t_decode_cleanup(&PS[i]);
    NP = 0;
}

/* The published tracks_t, as bytes (the robot's acceptance judges them). */
static uint8_t TW[8][4096];
static int TLEN[8], NT;

static int capture_tracks(void *ctx, const gadpp_tracks_t *msg)
{
    (void)ctx;
    if (NT < 8) {
        TLEN[NT] = gadpp_tracks_t_encode(TW[NT], 0, sizeof TW[NT], msg);
        assert_true(TLEN[NT] > 0);
        NT++;
    }
    return 0;
}

/* A 20 x 20 m field, 0.1 m cells, a wall from the bottom edge to y = 12. */
static void make_map(void)
{
    memset(&M, 0, sizeof M);
    snprintf(M.name, sizeof M.name, "node-test");
    M.width = M.height = 20;
    M.resolution = 0.1;
    POLY.n = 4;
    POLY.pts = WALL;
    M.n_polygons = 1;
    M.polygons = &POLY;
}

static int nodes[2] = { 5, 6 };

/* The test field's configuration: the goal at (18, 2), behind the wall. */
static void base_config(bs_node_config *c)
{
    make_map();
    memset(c, 0, sizeof *c);
    c->map = &M;
    c->goal_x = 18;
    c->goal_y = 2;
    c->robot_radius = 0.4;
    c->robot_speed = 1.5;
    c->node_ids = nodes;
    c->n_nodes = 2;
    c->seed = 7;
}

static void init_node(void)
{
    bs_node_config c;
    base_config(&c);
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), 0);
}

static int encode_alert(const gadpp_alert_t *a)
{
    int n = gadpp_alert_t_encode(buf, 0, sizeof buf, a);
    assert_true(n > 0);
    return n;
}

static int encode_robot(const gadpp_robot_state_t *r)
{
    int n = gadpp_robot_state_t_encode(buf, 0, sizeof buf, r);
    assert_true(n > 0);
    return n;
}

/* Every point of the path at least the robot radius from the wall and the
 * given discs (exact check with capsules of the radius less a millimetre). */
static void assert_path_clear(const gadpp_path_t *p, const bs_obstacle *obs, int n_obs)
{
    bs_exact_dyn d[4];
    for (int k = 0; k < n_obs; k++)
        bs_exact_still(&obs[k], &d[k]);
    assert_int_equal(bs_exact_check_polyline(&N.exact, d, n_obs, p->point_x, p->point_y, p->n_points,
                                             0, 0.4 - 1e-3, NULL), 0);
}

/* Replay across a restart: a station that heard the robot's state at 1 s
 * restarts (a new bs_node: no seq window for the robot) and, 20 s later,
 * hears that state again, recorded: with the freshness window it is dropped
 * as clock; a state stamped now is taken. Without the window (0) the
 * recording would be believed: what the window is for. A negative window is
 * a configuration error. */
static void test_fresh_window_across_restart(void **state)
{
    bs_node_config c;
    gadpp_robot_state_t r;
    int len;
    (void)state;
    base_config(&c);
    c.fresh_window_s = 10;
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), 0);
    fx_robot(&r, 10, 2, 2, 0);                  /* utime 1 s */
    r.goal_x = 18;
    r.goal_y = 2;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 1 * S), 0);
    bs_node_free(&N);

    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), 0);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 21 * S), 1);
    assert_int_equal(N.msgs.dropped[BS_DROP_CLOCK], 1);
    assert_int_equal(N.have_robot, 0);
    assert_string_equal(bs_drop_name(BS_DROP_CLOCK), "clock");
    /* From the future beyond the window too. */
    fx_robot(&r, 320, 2, 2, 0);                 /* utime 32 s */
    r.goal_x = 18;
    r.goal_y = 2;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 21 * S), 1);
    assert_int_equal(N.msgs.dropped[BS_DROP_CLOCK], 2);
    fx_robot(&r, 205, 2, 2, 0);                 /* utime 20.5 s: fresh */
    r.goal_x = 18;
    r.goal_y = 2;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 21 * S), 0);
    assert_int_equal(N.have_robot, 1);
    bs_node_free(&N);

    c.fresh_window_s = 0;
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), 0);
    fx_robot(&r, 10, 2, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 21 * S), 0);
    bs_node_free(&N);

    c.fresh_window_s = -1;
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "freshness"));
}

static void test_init_errors(void **state)
{
    bs_node_config c;
    (void)state;
    make_map();
    memset(&c, 0, sizeof c);
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), -1);
    c.map = &M;
    c.robot_radius = 0.4;
    c.robot_speed = 1;
    c.goal_x = 30;
    c.goal_y = 2;
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "outside"));
    c.goal_x = 18;
    nodes[1] = 1000;
    c.node_ids = nodes;
    c.n_nodes = 2;
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "1000"));
    nodes[1] = 6;
}

/* The world model's tracks go to the robot: at once, on every change (not
 * more often than BS_TRACKS_MIN_S), at least every BS_TRACKS_PERIOD_S; each
 * track at its last sighting with its velocity, extent and sigmas; one seq
 * per sender with the paths. The robot's own acceptance takes every one. */
static void test_tracks_published(void **state)
{
    gadpp_robot_state_t r;
    fx_alert f;
    robot_tracks_accept acc;
    robot_tracks_accept_config ak;
    gadpp_tracks_t m;
    int len, i;
    (void)state;
    init_node();
    NP = 0;
    NT = 0;
    N.publish_tracks = capture_tracks;
    assert_int_equal(bs_node_step(&N, 1 * S), 0);
    assert_int_equal(NT, 1); /* an empty picture, at once */
    fx_robot(&r, 1, 2, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    r.radius = 0.4;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 1 * S), 0);
    assert_int_equal(bs_node_step(&N, 1 * S + 50000), 1);
    assert_int_equal(NT, 1); /* no change to the movers, 50 ms on: nothing */
    fx_alert_init(&f, 5, 0, 1, 2 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_APPEARED, 1, 10, 13.5, 1.0, 0.5, -0.25, 2 * S - 300000);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 2 * S, 0), 0);
    bs_node_step(&N, 2 * S);
    assert_int_equal(NT, 2); /* a change: at once */
    bs_node_step(&N, 2 * S + 500000);
    assert_int_equal(NT, 2);
    bs_node_step(&N, 3 * S + 100000);
    assert_int_equal(NT, 3); /* a second without news: the picture again */
    assert_int_equal(N.stats.tracks_published, 3);

    memset(&m, 0, sizeof m);
    assert_int_equal(gadpp_tracks_t_decode(TW[1], 0, TLEN[1], &m), TLEN[1]);
    assert_int_equal(m.hdr.sender, GADPP_SENDER_BASESTATION);
    assert_int_equal(m.n_tracks, 1);
    assert_true(m.tracks[0].x == 10 && m.tracks[0].y == 13.5 && m.tracks[0].radius == 1.0);
    assert_true(m.tracks[0].vx == 0.5 && m.tracks[0].vy == -0.25);
    assert_int_equal(m.tracks[0].utime, 2 * S - 300000);
    assert_true(m.tracks[0].pos_sigma == BS_TRACK_POS_SIGMA &&
                m.tracks[0].vel_sigma == BS_TRACK_VEL_SIGMA);
    /* One seq counter: the first path took 2, after the empty picture's 1;
     * the alert's replan went out before the picture it changed. Then the
     * plan in use was re-sent (BS_PATH_REFRESH_S). */
    assert_int_equal(NP, 4);
    assert_int_equal(P[0]->hdr.seq, 2);
    assert_int_equal(P[1]->hdr.seq, 3);
    assert_int_equal(m.hdr.seq, 4);
    gadpp_tracks_t_decode_cleanup(&m);

    memset(&ak, 0, sizeof ak);
    ak.field_x1 = 20;
    ak.field_y1 = 20;
    assert_int_equal(robot_tracks_accept_init(&acc, &ak, err, sizeof err), 0);
    for (i = 0; i < NT; i++)
        assert_int_equal(robot_tracks_accept_bytes(&acc, TW[i], (size_t)TLEN[i]), ROBOT_TRACKS_OK);
    assert_int_equal(acc.n_tracks, 1);
    assert_int_equal(acc.tracks[0].source, ROBOT_TRACK_NET);
    drop_paths();
    bs_node_free(&N);
}

static void test_plan_block_replan(void **state)
{
    gadpp_robot_state_t r;
    fx_alert f;
    bs_obstacle disc;
    int len;
    (void)state;
    init_node();
    NP = 0;
    /* Nothing happens before the robot has reported. */
    assert_int_equal(bs_node_step(&N, 1 * S), 0);

    fx_robot(&r, 1, 2, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    r.radius = 0.4;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 1 * S), 0);
    assert_int_equal(bs_node_step(&N, 1 * S), 1);
    assert_int_equal(NP, 1);
    assert_int_equal(P[0]->hdr.sender, 1000);
    assert_int_equal(P[0]->hdr.seq, 1);
    assert_true(P[0]->plan_id > 0);
    assert_int_equal(P[0]->based_on_robot_seq, 1);
    assert_true(fabs(P[0]->point_x[0] - 2) < 1e-3 && fabs(P[0]->point_y[0] - 2) < 1e-3);
    assert_true(fabs(P[0]->point_x[P[0]->n_points - 1] - 18) < 1e-3);
    assert_true((P[0]->n_ctrl - 1) % P[0]->degree == 0);
    assert_true(P[0]->length > 2 * hypot(8, 10.4) - 0.1);   /* over the wall's top, not through */
    assert_path_clear(P[0], NULL, 0);

    /* A head reports a disc on the way over the wall. */
    fx_alert_init(&f, 5, 0, 1, 2 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_APPEARED, 1, 10, 13.5, 1.0, 0, 0, 2 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 2 * S, 0), 0);
    assert_int_equal(bs_node_step(&N, 2 * S), 1);
    assert_int_equal(NP, 2);
    assert_true(P[1]->plan_id > P[0]->plan_id);
    assert_int_equal(P[1]->hdr.seq, 2);
    assert_int_equal(P[1]->n_alerts, 1);
    assert_int_equal(P[1]->alert_sender[0], 5);
    assert_int_equal(P[1]->alert_seq[0], 1);
    memset(&disc, 0, sizeof disc);
    disc.shape.kind = BS_SHAPE_DISC;
    disc.shape.x = 10;
    disc.shape.y = 13.5;
    disc.shape.radius = 1.0;
    assert_path_clear(P[1], &disc, 1);
    assert_int_equal(N.stats.n_latency, 1);
    assert_int_equal(N.replan.n_reason[BS_REPLAN_BLOCKED], 1);

    /* The same alert again is a duplicate: dropped, nothing replanned. */
    assert_int_equal(bs_node_on_alert(&N, buf, len, 2 * S + 1, 0), 1);
    assert_int_equal(N.msgs.dropped[BS_DROP_STALE], 1);
    assert_int_equal(bs_node_step(&N, 2 * S + 100000), 0);
    assert_int_equal(NP, 2);
    drop_paths();
    bs_node_free(&N);
}

static void test_bad_bytes_never_plan(void **state)
{
    gadpp_robot_state_t r;
    fx_alert f;
    int len;
    (void)state;
    init_node();
    NP = 0;
    /* Truncated, garbage, unknown sender, outside the field. */
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 5, 5, 1, 0, 0, 1 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len - 3, 1 * S, 0), 1);
    memset(buf, 0xa5, 64);
    assert_int_equal(bs_node_on_alert(&N, buf, 64, 1 * S, 0), 1);
    assert_int_equal(bs_node_on_alert(&N, buf, 0, 1 * S, 0), 1);
    fx_alert_init(&f, 9, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 5, 5, 1, 0, 0, 1 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 1 * S, 0), 1);
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_disc(&f, 0, 1, 25, 5, 1, 0, 0, 1 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 1 * S, 0), 1);
    assert_int_equal(N.msgs.dropped[BS_DROP_MALFORMED], 3);
    assert_int_equal(N.msgs.dropped[BS_DROP_SENDER], 1);
    assert_int_equal(N.msgs.dropped[BS_DROP_OUTSIDE], 1);
    assert_int_equal(bs_world_track_count(&N.world), 0);
    /* A heartbeat that does not decode, a robot outside the field. */
    assert_int_equal(bs_node_on_heartbeat(&N, buf, 5, 1 * S), 1);
    fx_robot(&r, 1, 40, 2, 0);
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 1 * S), 1);
    /* A good robot state with a byte behind it is not one message. */
    {
        long malformed = N.msgs.dropped[BS_DROP_MALFORMED];
        fx_robot(&r, 2, 2, 2, 0);
        len = encode_robot(&r);
        buf[len] = 0;
        assert_int_equal(bs_node_on_robot(&N, buf, len + 1, 1 * S), 1);
        assert_int_equal(N.msgs.dropped[BS_DROP_MALFORMED], malformed + 1);
        assert_false(N.have_robot);
    }
    assert_int_equal(bs_node_step(&N, 1 * S), 0);
    assert_int_equal(NP, 0);
    drop_paths();
    bs_node_free(&N);
}

static void test_restart_keeps_plan_ids_increasing(void **state)
{
    gadpp_robot_state_t r;
    int len;
    int64_t first;
    (void)state;
    init_node();
    NP = 0;
    fx_robot(&r, 1, 2, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    len = encode_robot(&r);
    bs_node_on_robot(&N, buf, len, 1 * S);
    assert_int_equal(bs_node_step(&N, 1 * S), 1);
    first = P[0]->plan_id;
    bs_node_free(&N);

    /* A new station (as after a crash): the robot follows an id far above
     * the wall-clock one, from a run whose clock was ahead. */
    init_node();
    fx_robot(&r, 2, 3, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    r.plan_id = first + 1000000;
    r.status = GADPP_ROBOT_STATE_T_STATUS_DRIVING;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, 1 * S), 0);
    assert_int_equal(bs_node_step(&N, 1 * S), 1);
    assert_int_equal(NP, 2);
    assert_true(P[1]->plan_id > r.plan_id);
    assert_int_equal(P[1]->hdr.seq, 1);                  /* a new boot counts from 1 */
    assert_true(P[1]->hdr.boot_id != P[0]->hdr.boot_id || P[1]->hdr.boot_id > 0);

    /* A robot that has gone silent is no pose to plan from. */
    assert_int_equal(bs_node_step(&N, 10 * S), 0);
    assert_int_equal(N.stats.robot_stale_steps, 1);

    /* The robot at its goal: no more planning. */
    fx_robot(&r, 3, 18, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    r.status = GADPP_ROBOT_STATE_T_STATUS_ARRIVED;
    len = encode_robot(&r);
    bs_node_on_robot(&N, buf, len, 20 * S);
    assert_int_equal(bs_node_step(&N, 20 * S), 0);
    drop_paths();
    bs_node_free(&N);
}

static void test_periodic_keeps_equal_path_and_summary(void **state)
{
    gadpp_robot_state_t r;
    int len;
    FILE *f;
    char text[4096];
    size_t got;
    (void)state;
    init_node();
    NP = 0;
    fx_robot(&r, 1, 2, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    len = encode_robot(&r);
    bs_node_on_robot(&N, buf, len, 1 * S);
    assert_int_equal(bs_node_step(&N, 1 * S), 1);
    /* Periodic replans from the same pose find about the same path: the
     * robot keeps the one it has. */
    for (int k = 1; k <= 3; k++) {
        fx_robot(&r, 1 + k, 2, 2, 0);
        r.goal_x = 18;
        r.goal_y = 2;
        r.hdr.utime = (1 + 6 * k) * S;
        len = encode_robot(&r);
        assert_int_equal(bs_node_on_robot(&N, buf, len, (1 + 6 * k) * S), 0);
        bs_node_step(&N, (1 + 6 * k) * S);
    }
    assert_int_equal(N.replan.n_reason[BS_REPLAN_PERIODIC], 3);
    assert_true(N.stats.rejected_hysteresis + N.stats.published == 4);
    assert_true(N.stats.rejected_hysteresis >= 2);

    f = tmpfile();
    assert_non_null(f);
    assert_int_equal(bs_node_write_summary(&N, f), 0);
    rewind(f);
    got = fread(text, 1, sizeof text - 1, f);
    text[got] = '\0';
    fclose(f);
    assert_non_null(strstr(text, "\"replans\": 4"));
    assert_non_null(strstr(text, "\"plan_ms\": {\"n\": 4"));
    assert_non_null(strstr(text, "\"latency_ms\": {\"n\": 0}"));
    drop_paths();
    bs_node_free(&N);
}

/* Feeds robot state seq `seq` at simulation time t_us (the robot at (2, 2)). */
static void robot_at(long long seq, int64_t t_us, int8_t status)
{
    gadpp_robot_state_t r;
    int len;
    fx_robot(&r, seq, 2, 2, 0);
    r.goal_x = 18;
    r.goal_y = 2;
    r.hdr.utime = t_us;
    r.status = status;
    len = encode_robot(&r);
    assert_int_equal(bs_node_on_robot(&N, buf, len, t_us), 0);
}

/* The plan in use goes out again every refresh period, the same plan with
 * only the header new; not while the robot is unheard, not once it has
 * arrived, never with refresh_s < 0. */
static void test_refresh_resends_the_plan_in_use(void **state)
{
    int64_t t = 1 * S;
    long long seq = 1;
    (void)state;
    init_node();
    NP = 0;
    robot_at(seq++, t, GADPP_ROBOT_STATE_T_STATUS_WAITING);
    assert_int_equal(bs_node_step(&N, t), 1);
    assert_int_equal(NP, 1);
    /* Within the period: nothing. */
    t += S / 5;
    robot_at(seq++, t, GADPP_ROBOT_STATE_T_STATUS_DRIVING);
    assert_int_equal(bs_node_step(&N, t), 0);
    assert_int_equal(NP, 1);
    /* A period on: the same plan, a newer seq and utime. */
    t += S / 2;
    robot_at(seq++, t, GADPP_ROBOT_STATE_T_STATUS_DRIVING);
    assert_int_equal(bs_node_step(&N, t), 0);
    assert_int_equal(NP, 2);
    assert_int_equal(P[1]->plan_id, P[0]->plan_id);
    assert_int_equal(P[1]->hdr.seq, P[0]->hdr.seq + 1);
    assert_int_equal(P[1]->hdr.utime, t);
    assert_int_equal(P[1]->based_on_robot_seq, P[0]->based_on_robot_seq);
    assert_int_equal(P[1]->n_points, P[0]->n_points);
    assert_int_equal(P[1]->n_ctrl, P[0]->n_ctrl);
    assert_memory_equal(P[1]->point_x, P[0]->point_x, sizeof(double) * (size_t)P[0]->n_points);
    assert_memory_equal(P[1]->ctrl_y, P[0]->ctrl_y, sizeof(double) * (size_t)P[0]->n_ctrl);
    assert_true(P[1]->start_x == P[0]->start_x && P[1]->length == P[0]->length);
    assert_int_equal(N.stats.refreshed, 1);
    assert_int_equal(N.stats.published, 1);
    /* The robot unheard for longer than BS_ROBOT_STALE_S: silence. */
    t += (int64_t)((BS_ROBOT_STALE_S + 1) * 1e6);
    assert_int_equal(bs_node_step(&N, t), 0);
    assert_int_equal(NP, 2);
    /* Heard again: refreshed again (or replanned: either way a message). */
    robot_at(seq++, t, GADPP_ROBOT_STATE_T_STATUS_DRIVING);
    bs_node_step(&N, t);
    assert_int_equal(NP, 3);
    /* Arrived: nothing more. */
    t += 2 * S;
    robot_at(seq++, t, GADPP_ROBOT_STATE_T_STATUS_ARRIVED);
    assert_int_equal(bs_node_step(&N, t), 0);
    assert_int_equal(NP, 3);
    drop_paths();
    bs_node_free(&N);

    /* refresh_s < 0: never. */
    init_node();
    N.cfg.refresh_s = -1;
    t = 1 * S;
    robot_at(1, t, GADPP_ROBOT_STATE_T_STATUS_WAITING);
    assert_int_equal(bs_node_step(&N, t), 1);
    for (int k = 1; k <= 4; k++) {
        robot_at(1 + k, t + k * S / 2, GADPP_ROBOT_STATE_T_STATUS_DRIVING);
        bs_node_step(&N, t + k * S / 2);
    }
    assert_int_equal(N.stats.refreshed, 0);
    drop_paths();
    bs_node_free(&N);
}

static void test_refresh_period_checked(void **state)
{
    bs_node_config c;
    (void)state;
    base_config(&c);
    c.refresh_s = NAN;
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "refresh"));
    c.refresh_s = 1e9;
    assert_int_equal(bs_node_init(&N, &c, capture, NULL, err, sizeof err), -1);
}

/* Direction a published path leaves in (its first chord of 1 cm or more),
 * radians. */
static double first_bearing(const gadpp_path_t *p)
{
    int k = 1;
    while (k + 1 < p->n_points &&
           hypot(p->point_x[k] - p->point_x[0], p->point_y[k] - p->point_y[0]) < 0.01)
        k++;
    return atan2(p->point_y[k] - p->point_y[0], p->point_x[k] - p->point_x[0]);
}

/* A robot facing away from its way (west, the way out is north-east) gets
 * a path that leaves along its heading while it drives, and one that
 * leaves the way it should go when it stands still (it turns on the spot). */
static void test_standing_robot_plans_heading_free(void **state)
{
    gadpp_robot_state_t r;
    int len;
    (void)state;
    for (int standing = 0; standing <= 1; standing++) {
        init_node();
        NP = 0;
        fx_robot(&r, 1, 3, 3, TEST_PI);
        r.goal_x = 18;
        r.goal_y = 2;
        r.v = standing ? 0.0 : 1.0;
        len = encode_robot(&r);
        assert_int_equal(bs_node_on_robot(&N, buf, len, 1 * S), 0);
        assert_int_equal(bs_node_step(&N, 1 * S), 1);
        assert_int_equal(N.planner.n_heading_free, standing);
        /* driving: along the heading, west (then it loops round: the
         * near-cusp a standing robot is spared); standing: not west */
        if (standing)
            assert_true(cos(first_bearing(P[0]) - TEST_PI) < 0.5);
        else
            assert_true(cos(first_bearing(P[0]) - TEST_PI) > cos(30 * TEST_PI / 180));
        drop_paths();
        bs_node_free(&N);
    }
}

/* The latency clock of an alert whose replan failed. A mover seals the
 * way over the wall (no plan exists: the clock runs); it then moves off
 * the path, which is clear again, so the path in use is the answer and
 * the latch is dropped (counted as outlived, no sample). A later alert
 * that blocks the path is timed from its own stamp, not the first one's. */
static void test_failed_replan_latch_outlived(void **state)
{
    fx_alert f;
    bs_obstacle disc;
    int len;
    (void)state;
    init_node();
    NP = 0;
    robot_at(1, 1 * S, 0);
    assert_int_equal(bs_node_step(&N, 1 * S), 1);
    assert_int_equal(NP, 1);

    fx_alert_init(&f, 5, 0, 1, 2 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_APPEARED, 1, 10, 16.5, 4.5, 0, 0, 2 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 2 * S, 0), 0);
    robot_at(2, 2 * S, 0);
    assert_int_equal(bs_node_step(&N, 2 * S), 0);
    assert_int_equal(N.stats.plan_failed, 1);
    assert_int_equal(N.stats.published, 1);     /* only the plan in use went out again */
    assert_int_equal(N.stats.n_latency, 0);

    /* Four seconds on, the mover has gone to the far corner. */
    fx_alert_init(&f, 5, 0, 2, 6 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_MOVED, 1, 2, 18.5, 1.0, 0, 0, 6 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 6 * S, 0), 0);
    robot_at(3, 6 * S, 0);
    bs_node_step(&N, 6 * S);
    assert_int_equal(N.stats.latency_outlived, 1);
    assert_int_equal(N.stats.n_latency, 0);

    /* A new mover on the path: timed from 7 s, published at 7.1 s. */
    fx_alert_init(&f, 5, 0, 3, 7 * S);
    fx_disc(&f, GADPP_TRACK_EVENT_T_APPEARED, 2, 10, 13.5, 1.0, 0, 0, 7 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 7 * S, 0), 0);
    robot_at(4, 7 * S, 0);
    assert_int_equal(bs_node_step(&N, 7 * S + 100000), 1);
    assert_int_equal(N.stats.n_latency, 1);
    assert_true(fabs(N.stats.latency_ms[0] - 100.0) < 1e-6);
    memset(&disc, 0, sizeof disc);
    disc.shape.kind = BS_SHAPE_DISC;
    disc.shape.x = 10;
    disc.shape.y = 13.5;
    disc.shape.radius = 1.0;
    assert_path_clear(P[NP - 1], &disc, 1);
    drop_paths();
    bs_node_free(&N);
}

/* A square reported right next to the robot (its side 0.1 m beyond the
 * robot's radius): the grid cannot draw it whole, or the start would be
 * inside it. Shrunk about its centre (as it was drawn before), the GA's
 * way out cut through the square as it is and the exact check refused
 * every attempt. Drawn whole with only a small disc about the start
 * carved out, the way out leads away from it and the path goes round the
 * square as it is (checked exactly at the robot's radius). */
static void test_way_out_past_an_obstacle_next_to_the_robot(void **state)
{
    static const double sx[4] = { -1, 1, 1, -1 }, sy[4] = { -1, -1, 1, 1 };
    fx_alert f;
    bs_obstacle sq;
    int len;
    (void)state;
    init_node();
    NP = 0;
    fx_alert_init(&f, 5, 0, 1, 1 * S);
    fx_square(&f, GADPP_TRACK_EVENT_T_APPEARED, 1, 2, 4.0, 1.5, 1 * S);
    len = encode_alert(&f.a);
    assert_int_equal(bs_node_on_alert(&N, buf, len, 1 * S, 0), 0);
    robot_at(1, 1 * S, 0);
    assert_int_equal(bs_node_step(&N, 1 * S), 1);
    assert_true(N.planner.n_carved >= 1);
    assert_int_equal(N.stats.plan_failed, 0);
    memset(&sq, 0, sizeof sq);
    sq.shape.kind = BS_SHAPE_POLYGON;
    sq.shape.x = 2;
    sq.shape.y = 4.0;
    sq.shape.radius = 1.5 * 1.41421356237;
    sq.shape.n = 4;
    for (int i = 0; i < 4; i++) {
        sq.shape.px[i] = 1.5 * sx[i];
        sq.shape.py[i] = 1.5 * sy[i];
    }
    assert_path_clear(P[NP - 1], &sq, 1);
    drop_paths();
    bs_node_free(&N);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_fresh_window_across_restart),
        cmocka_unit_test(test_plan_block_replan),
        cmocka_unit_test(test_bad_bytes_never_plan),
        cmocka_unit_test(test_restart_keeps_plan_ids_increasing),
        cmocka_unit_test(test_periodic_keeps_equal_path_and_summary),
        cmocka_unit_test(test_refresh_resends_the_plan_in_use),
        cmocka_unit_test(test_refresh_period_checked),
        cmocka_unit_test(test_standing_robot_plans_heading_free),
        cmocka_unit_test(test_failed_replan_latch_outlived),
        cmocka_unit_test(test_way_out_past_an_obstacle_next_to_the_robot),
        cmocka_unit_test(test_tracks_published),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
