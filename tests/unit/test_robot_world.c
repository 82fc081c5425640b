/* test_robot_world.c - the Box2D world, the safety rule and the robot's run
 * logic (sim.c) on hand-built worlds: tracking, collisions, scripted
 * obstacles on time, stopping for a crossing obstacle, path messages. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_msgs/channels.h>
#include <gadpp_host/simclock.h>

#include "../../robot/sim.h"

#define DT (1.0 / 60.0)

/* ---- hand-built scenarios ---- */

/* An open W x H field, robot r 0.3 m, 2 m/s, 1 m/s^2, 2 rad/s. */
static void scn_open(gadpp_scenario *s, double w, double h, double sx, double sy,
                     double gx, double gy)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "unit");
    snprintf(s->map.name, sizeof s->map.name, "open");
    s->map.width = w;
    s->map.height = h;
    s->map.resolution = 0.1;
    s->duration = 120;
    s->start.x = sx;
    s->start.y = sy;
    s->goal.x = gx;
    s->goal.y = gy;
    s->robot_radius = 0.3;
    s->robot_speed = 2.0;
    s->robot_accel = 1.0;
    s->robot_turn = 2.0;
    s->sense_period = 0.1;
}

static void circle_obstacle(gadpp_scn_obstacle *o, int id, double r, gadpp_scn_motion mo,
                            gadpp_scn_waypoint *wp, int nwp, gadpp_scn_interval *hid, int nh)
{
    memset(o, 0, sizeof *o);
    o->id = id;
    o->shape = 0;
    o->radius = r;
    o->motion = mo;
    o->waypoints = wp;
    o->n_waypoints = nwp;
    o->hidden = hid;
    o->n_hidden = nh;
}

/* Encodes a path_t with the given polyline, planned from robot state
 * `based_on` (-1: unknown). */
static unsigned char *path_msg_from(int64_t plan, int64_t seq, int64_t based_on, const double *x,
                                    const double *y, int n, size_t *len)
{
    gadpp_path_t m;
    int sz;
    unsigned char *b;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = GADPP_SENDER_BASESTATION;
    m.hdr.seq = seq;
    m.hdr.boot_id = 42;
    m.plan_id = plan;
    m.based_on_robot_seq = based_on;
    m.degree = 1;
    m.n_points = n;
    m.point_x = (double *)x;
    m.point_y = (double *)y;
    sz = gadpp_path_t_encoded_size(&m);
    b = malloc((size_t)sz);
    assert_non_null(b);
    assert_int_equal(gadpp_path_t_encode(b, 0, sz, &m), sz);
    *len = (size_t)sz;
    return b;
}

static unsigned char *path_msg(int64_t plan, int64_t seq, const double *x, const double *y,
                               int n, size_t *len)
{
    return path_msg_from(plan, seq, -1, x, y, n, len);
}

static robot_path_verdict offer(robot_sim *m, int64_t plan, int64_t seq, const double *x,
                                const double *y, int n)
{
    size_t len;
    unsigned char *b = path_msg(plan, seq, x, y, n, &len);
    robot_path_verdict v = robot_sim_offer_bytes(m, b, len);
    free(b);
    return v;
}

static int run_until_done(robot_sim *m, double t_max, int *saw_holding)
{
    double t0 = robot_world_time(m->world);
    while (!m->done && robot_world_time(m->world) - t0 < t_max) {
        robot_sim_step(m);
        if (saw_holding && m->status == GADPP_ROBOT_STATE_T_STATUS_HOLDING)
            *saw_holding = 1;
    }
    return m->done;
}

/* ---- tests ---- */

static void test_config_errors(void **state)
{
    robot_world_config k;
    char err[200];
    (void)state;
    memset(&k, 0, sizeof k);
    k.radius = -0.3;
    assert_null(robot_world_create(&k, err, sizeof err));
    assert_non_null(strstr(err, "radius"));
    k.radius = 0;
    k.dt = NAN;
    assert_null(robot_world_create(&k, err, sizeof err));
    assert_non_null(strstr(err, "dt"));
}

/* An S-shaped path (sine of 2 m amplitude over 16 m, tightest radius 3.2 m)
 * through an empty field (walls only): the robot arrives, tracking error
 * mean < 5 cm and max < 10 cm (pure pursuit with a 1.6 m lookahead at 2 m/s
 * cuts the bends by a few centimetres), no collision. Also reports the
 * world's steps per second. */
static void test_follows_path_in_empty_world(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    double x[161], y[161];
    int i;
    int64_t t0, t1;
    (void)state;
    scn_open(&s, 20, 20, 2, 10, 18, 10);
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_WAITING);
    /* 4 bodies: ground, robot, nothing else; 4 wall fixtures */
    assert_int_equal(robot_world_body_count(m.world), 2);
    for (i = 0; i <= 160; i++) {
        x[i] = 2 + 0.1 * i;
        y[i] = 10 + 2 * sin(2 * ROBOT_PI * (x[i] - 2) / 16);
    }
    /* waiting: no path, the robot stays where it is */
    for (i = 0; i < 30; i++)
        robot_sim_step(&m);
    assert_true(fabs(robot_world_pose(m.world).x - 2) < 1e-6);
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_WAITING);

    assert_int_equal(offer(&m, 1, 1, x, y, 161), ROBOT_PATH_OK);
    t0 = gadpp_mono_us();
    assert_true(run_until_done(&m, 60, NULL));
    t1 = gadpp_mono_us();
    print_message("empty world: arrived %d at %.2f s, tracking error mean %.4f m, max %.4f m, "
                  "%.0f steps/s (sanitized build)\n", m.status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED,
                  m.t_end, m.err_sum / (double)m.err_n, m.err_max,
                  (double)m.steps / ((double)(t1 - t0) / 1e6));
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_ARRIVED);
    assert_true(robot_sim_success(&m));
    assert_int_equal(robot_world_collisions(m.world), 0);
    assert_true(m.err_sum / (double)m.err_n < 0.05);
    assert_true(m.err_max < 0.10);
    assert_true(robot_world_distance(m.world) > 16.0);
    robot_sim_free(&m);
}

/* A path that is not re-sent goes stale: after path_timeout the robot
 * brakes to a stop and holds (status HOLDING, counted as a stale hold); the
 * plan in use re-sent with a newer seq makes it fresh and the robot drives
 * on; a replayed copy (old seq) does not. Without a timeout it never holds. */
static void test_stale_path_holds_until_refreshed(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    robot_sim_options o;
    char err[300];
    double x[2] = { 2, 18 }, y[2] = { 10, 10 }, v, w, x_held;
    (void)state;
    scn_open(&s, 20, 20, 2, 10, 18, 10);
    memset(&o, 0, sizeof o);
    o.path_timeout = -1;
    assert_int_equal(robot_sim_init(&m, &s, &o, err, sizeof err), -1);
    assert_non_null(strstr(err, "path_timeout"));
    o.path_timeout = 1.0;
    assert_int_equal(robot_sim_init(&m, &s, &o, err, sizeof err), 0);
    assert_int_equal(offer(&m, 1, 1, x, y, 2), ROBOT_PATH_OK);
    /* Fresh for 1 s: driving. */
    while (robot_world_time(m.world) < 0.9)
        robot_sim_step(&m);
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_DRIVING);
    assert_false(m.stale);
    /* Stale from 1 s: holding, and stopped within v^2 / 2a of braking. */
    while (robot_world_time(m.world) < 4.0)
        robot_sim_step(&m);
    assert_true(m.stale);
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_HOLDING);
    robot_world_velocity(m.world, &v, &w);
    assert_true(fabs(v) < 0.01);
    assert_int_equal(m.n_stale, 1);
    assert_true(m.hold_stale_s > 1.5);
    x_held = robot_world_pose(m.world).x;
    assert_true(x_held > 2.3 && x_held < 6.0);
    /* A replay of the first message is no sign of life. */
    assert_int_equal(offer(&m, 1, 1, x, y, 2), ROBOT_PATH_REPLAY);
    robot_sim_step(&m);
    assert_true(m.stale);
    assert_int_equal(m.n_events, 2);
    /* The plan in use re-sent: fresh, counted as a refresh, not an event
     * nor a rejection. */
    assert_int_equal(offer(&m, 1, 2, x, y, 2), ROBOT_PATH_DUPLICATE);
    assert_int_equal(m.n_refreshed, 1);
    assert_int_equal(m.acc.counts[ROBOT_PATH_DUPLICATE], 0);
    assert_int_equal(m.n_events, 2);
    for (int i = 0; i < 30; i++)
        robot_sim_step(&m);
    assert_false(m.stale);
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_DRIVING);
    assert_true(robot_world_pose(m.world).x > x_held);
    robot_sim_free(&m);

    /* path_timeout 0: the same single message carries the robot home. */
    o.path_timeout = 0;
    assert_int_equal(robot_sim_init(&m, &s, &o, err, sizeof err), 0);
    assert_int_equal(offer(&m, 1, 1, x, y, 2), ROBOT_PATH_OK);
    assert_true(run_until_done(&m, 30, NULL));
    assert_true(robot_sim_success(&m));
    assert_int_equal(m.n_stale, 0);
    robot_sim_free(&m);
}

/* A box across the route. Safety off: the robot drives into it and the
 * contact is counted. Safety on: it stops short, holding, no contact. */
static void box_run(int safety_off, int *collisions, double *x_end, int *holding)
{
    gadpp_scenario s;
    robot_sim m;
    robot_sim_options o;
    char err[300];
    double px[2] = {2, 18}, py[2] = {10, 10};
    memset(&o, 0, sizeof o);
    o.world.safety_off = safety_off;
    scn_open(&s, 20, 20, 2, 10, 18, 10);
    s.duration = 15;
    assert_int_equal(robot_sim_init(&m, &s, &o, err, sizeof err), 0);
    assert_int_equal(robot_world_add_box(m.world, 10, 8, 11, 12, err, sizeof err), 1);
    assert_int_equal(offer(&m, 1, 1, px, py, 2), ROBOT_PATH_OK);
    *holding = 0;
    run_until_done(&m, 20, holding);
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_STOPPED);
    assert_non_null(strstr(m.reason, "timeout"));
    assert_false(robot_sim_success(&m));
    *collisions = robot_world_collisions(m.world);
    *x_end = robot_world_pose(m.world).x;
    robot_sim_free(&m);
}

static void test_forced_collision_is_counted(void **state)
{
    int c_off, c_on, h_off, h_on;
    double x_off, x_on;
    (void)state;
    box_run(1, &c_off, &x_off, &h_off);
    box_run(0, &c_on, &x_on, &h_on);
    print_message("box: safety off %d contact(s), x %.3f; safety on %d, stopped at x %.3f\n",
                  c_off, x_off, c_on, x_on);
    assert_true(c_off >= 1);
    assert_true(x_off > 9.6 && x_off < 9.75); /* pressed against the face at x = 10 */
    assert_int_equal(c_on, 0);
    assert_true(h_on);
    /* stops within its margin (0.25 m) plus a little before the face */
    assert_true(x_on < 10 - 0.3 - 0.1 && x_on > 10 - 0.3 - 0.4);
}

/* Scripted obstacles: the kinematic bodies are where the script says at
 * every step, and appear, disappear and reappear at the scripted times. */
static void test_scripted_obstacles_on_time(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    gadpp_scn_obstacle ob[3];
    gadpp_scn_waypoint wa[2] = {{0, 5, 5}, {4, 9, 5}};
    gadpp_scn_interval ha[2] = {{1.0, 2.0}, {3.0, 3.5}};
    gadpp_scn_waypoint wb[2] = {{0, 15, 2}, {2, 15, 6}};
    gadpp_scn_waypoint wc[4] = {{1, 3, 15}, {2, 5, 15}, {3, 5, 17}, {4, 3, 15}};
    gadpp_scn_interval hc[1] = {{0, 0.5}};
    robot_world_obstacle q;
    int i, k, checked = 0;
    struct {
        double t;
        int present;
        double x, y;
    } marks[] = {{0.5, 1, 5.5, 5},  {1.5, 0, 6.5, 5}, {2.5, 1, 7.5, 5},
                 {3.25, 0, 8.25, 5}, {3.75, 1, 8.75, 5}, {6.0, 1, 9, 5}};
    (void)state;
    scn_open(&s, 20, 20, 18, 18, 19, 19);
    circle_obstacle(&ob[0], 1, 0.5, GADPP_SCN_ONCE, wa, 2, ha, 2);
    circle_obstacle(&ob[1], 2, 0.0, GADPP_SCN_BOUNCE, wb, 2, NULL, 0);
    ob[1].shape = 1;
    ob[1].radius = sqrt(2.0) * 0.5;
    ob[1].n_vertices = 4;
    ob[1].vertices[0].x = -0.5; ob[1].vertices[0].y = -0.5;
    ob[1].vertices[1].x = 0.5;  ob[1].vertices[1].y = -0.5;
    ob[1].vertices[2].x = 0.5;  ob[1].vertices[2].y = 0.5;
    ob[1].vertices[3].x = -0.5; ob[1].vertices[3].y = 0.5;
    circle_obstacle(&ob[2], 3, 0.4, GADPP_SCN_LOOP, wc, 4, hc, 1);
    s.obstacles = ob;
    s.n_obstacles = 3;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    assert_int_equal(robot_world_n_obstacles(m.world), 3);
    assert_int_equal(robot_world_get_obstacle(m.world, 3, &q), -1);
    /* obstacle 3 appears at 0.5 s: absent at the start */
    assert_int_equal(robot_world_get_obstacle(m.world, 2, &q), 0);
    assert_int_equal(q.present, 0);
    k = 0;
    for (i = 1; i <= 7 * 60; i++) {
        double t, sx, sy;
        int j;
        robot_sim_step(&m); /* no path: the robot waits in its corner */
        t = robot_world_time(m.world);
        for (j = 0; j < 3; j++) {
            int pres = gadpp_scn_obstacle_at(&ob[j], t, &sx, &sy, NULL, NULL);
            assert_int_equal(robot_world_get_obstacle(m.world, j, &q), 0);
            assert_int_equal(q.present, pres);
            if (pres) {
                assert_true(fabs(q.x - sx) < 1e-3 && fabs(q.y - sy) < 1e-3);
                checked++;
            }
        }
        if (k < (int)(sizeof marks / sizeof marks[0]) && fabs(t - marks[k].t) < 0.5 * DT) {
            assert_int_equal(robot_world_get_obstacle(m.world, 0, &q), 0);
            assert_int_equal(q.present, marks[k].present);
            assert_true(fabs(q.x - marks[k].x) < 0.02 && fabs(q.y - marks[k].y) < 1e-3);
            k++;
        }
    }
    assert_int_equal(k, (int)(sizeof marks / sizeof marks[0]));
    assert_true(checked > 1000);
    /* bounce: at t = 3 s the block is on its way back, at (15, 4) */
    assert_int_equal(robot_world_get_obstacle(m.world, 1, &q), 0);
    assert_true(q.present && fabs(q.x - 15) < 1e-3);
    assert_int_equal(robot_world_collisions(m.world), 0);
    robot_sim_free(&m);
}

/* Hidden means absent: an obstacle hidden where the robot stands makes no
 * contact until it reappears there, which counts. */
static void test_hidden_obstacle_has_no_contact(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    gadpp_scn_obstacle ob;
    gadpp_scn_waypoint w[1] = {{0, 5, 5}};
    gadpp_scn_interval h[1] = {{0, 1.0}};
    int i;
    (void)state;
    scn_open(&s, 10, 10, 5, 5, 8, 8);
    circle_obstacle(&ob, 1, 0.5, GADPP_SCN_ONCE, w, 1, h, 1);
    s.obstacles = &ob;
    s.n_obstacles = 1;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    for (i = 0; i < 55; i++)
        robot_sim_step(&m);
    assert_int_equal(robot_world_collisions(m.world), 0);
    assert_int_equal(robot_world_touching(m.world), 0);
    for (i = 0; i < 10; i++)
        robot_sim_step(&m);
    assert_int_equal(robot_world_collisions(m.world), 1);
    {
        robot_world_collision e;
        assert_int_equal(robot_world_collision_at(m.world, 0, &e), 0);
        assert_int_equal(e.obstacle_id, 1);
        assert_true(fabs(e.t - 1.0) < 0.05 && fabs(e.x - 5) < 0.01);
        assert_int_equal(robot_world_collision_at(m.world, 1, &e), -1);
    }
    robot_sim_free(&m);
}

/* An obstacle crossing the route at the robot's speed, timed to hit it.
 * Safety off: a collision. Safety on: the robot holds, lets it pass,
 * resumes and arrives without contact. */
static void crossing_run(int safety_off, int *collisions, int *holding, int *arrived,
                         double *hold_s)
{
    gadpp_scenario s;
    robot_sim m;
    robot_sim_options o;
    char err[300];
    gadpp_scn_obstacle ob;
    gadpp_scn_waypoint w[2] = {{0, 8, 2}, {8, 8, 18}};
    double px[2] = {2, 18}, py[2] = {10, 10};
    memset(&o, 0, sizeof o);
    o.world.safety_off = safety_off;
    scn_open(&s, 20, 20, 2, 10, 18, 10);
    s.duration = 40;
    circle_obstacle(&ob, 1, 0.5, GADPP_SCN_ONCE, w, 2, NULL, 0);
    s.obstacles = &ob;
    s.n_obstacles = 1;
    assert_int_equal(robot_sim_init(&m, &s, &o, err, sizeof err), 0);
    assert_int_equal(offer(&m, 1, 1, px, py, 2), ROBOT_PATH_OK);
    *holding = 0;
    run_until_done(&m, 60, holding);
    *collisions = robot_world_collisions(m.world);
    *arrived = m.status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED;
    *hold_s = m.hold_s;
    robot_sim_free(&m);
}

static void test_safety_stops_for_crossing_obstacle(void **state)
{
    int c_off, h_off, a_off, c_on, h_on, a_on;
    double t_off, t_on;
    (void)state;
    crossing_run(1, &c_off, &h_off, &a_off, &t_off);
    crossing_run(0, &c_on, &h_on, &a_on, &t_on);
    print_message("crossing: safety off %d collision(s); on: %d, arrived %d, held %.2f s\n",
                  c_off, c_on, a_on, t_on);
    assert_true(c_off >= 1);
    assert_false(h_off);
    assert_int_equal(c_on, 0);
    assert_true(h_on);
    assert_true(a_on);
    assert_true(t_on > 0.5);
    assert_true(t_off == 0.0);
}

/* A wide, fast disc coming down across the route when the robot, at full
 * speed, is already too close to stop clear of its track. Braking (what a
 * stop-only rule does) gets the robot hit; the rule sees that stopping
 * cannot avoid it and drives on out of its way (hazard ESCAPE), no contact. */
static int escape_run(int brake_only, int *saw_escape)
{
    robot_world *w;
    robot_ctrl c;
    robot_world_config k;
    char err[300];
    gadpp_scn_obstacle ob;
    /* 2 m/s down x = 6: the robot, at 2 m/s from x = 4, cannot stop short
     * of its track (2 m to stop, 1.8 m of clearance), but passes it first */
    gadpp_scn_waypoint wp[2] = {{0, 6, 16}, {8, 6, 0}};
    double px[2] = {4, 30}, py[2] = {10, 10};
    robot_pose p = {4, 10, 0};
    robot_ctrl_config kc;
    int i, n;
    memset(&k, 0, sizeof k);
    k.max_speed = 2;
    memset(&kc, 0, sizeof kc);
    kc.max_speed = 2;
    kc.max_turn = 2;
    w = robot_world_create(&k, err, sizeof err);
    assert_non_null(w);
    circle_obstacle(&ob, 1, 1.5, GADPP_SCN_ONCE, wp, 2, NULL, 0);
    assert_int_equal(robot_world_add_obstacle(w, &ob, err, sizeof err), 0);
    robot_world_set_robot(w, p);
    assert_int_equal(robot_ctrl_init(&c, &kc, NULL, 0), 0);
    assert_int_equal(robot_ctrl_set_path(&c, px, py, 2, 1, p), 0);
    c.v = 2.0; /* already at full speed */
    robot_world_step(w, 2.0, 0.0);
    *saw_escape = 0;
    for (i = 0; i < 8 * 60; i++) {
        robot_hazard h;
        double cap = robot_world_speed_cap(w, &h);
        robot_cmd cmd;
        if (h == ROBOT_HAZARD_ESCAPE)
            *saw_escape = 1;
        if (brake_only && h != ROBOT_HAZARD_NONE)
            cap = 0;
        cmd = robot_ctrl_update(&c, robot_world_pose(w), cap, DT);
        robot_world_step(w, cmd.v, cmd.omega);
    }
    n = robot_world_collisions(w);
    robot_ctrl_free(&c);
    robot_world_destroy(w);
    return n;
}

static void test_safety_drives_out_of_the_way(void **state)
{
    int esc_rule, esc_brake;
    int c_rule = escape_run(0, &esc_rule);
    int c_brake = escape_run(1, &esc_brake);
    (void)state;
    print_message("out of the way: %d collision(s) with the rule (escape %d), %d braking only\n",
                  c_rule, esc_rule, c_brake);
    assert_true(esc_rule);
    assert_int_equal(c_rule, 0);
    assert_true(c_brake >= 1);
}

/* A disc coming head-on at a robot that has stopped for it: staying put or
 * driving on into it both end in contact; the rule backs off (in reverse, as
 * fast as the space behind allows) until the disc has stopped and braking
 * is safe again. A robot that only ever brakes is hit. */
static int backoff_run(int brake_only, int *saw_backoff, double *x_end, double *x_max)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    gadpp_scn_obstacle ob;
    gadpp_scn_waypoint w[2] = {{0, 17, 10}, {8, 11, 10}}; /* 0.75 m/s west, stops */
    double px[2] = {8, 19}, py[2] = {10, 10};
    int i, n;
    scn_open(&s, 20, 20, 8, 10, 19, 10);
    circle_obstacle(&ob, 1, 0.5, GADPP_SCN_ONCE, w, 2, NULL, 0);
    s.obstacles = &ob;
    s.n_obstacles = 1;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    assert_int_equal(offer(&m, 1, 1, px, py, 2), ROBOT_PATH_OK);
    *saw_backoff = 0;
    *x_max = 0;
    for (i = 0; i < 12 * 60; i++) {
        *x_max = fmax(*x_max, robot_world_pose(m.world).x);
        if (brake_only) {
            /* the same robot with a rule that can only stop */
            robot_hazard h;
            double cap = robot_world_speed_cap(m.world, &h);
            robot_cmd c = robot_ctrl_update(&m.ctrl, robot_world_pose(m.world),
                                            h != ROBOT_HAZARD_NONE ? 0.0 : fmax(cap, 0.0), DT);
            robot_world_step(m.world, c.v, c.omega);
        } else {
            robot_sim_step(&m);
            *saw_backoff |= m.hazard == ROBOT_HAZARD_BACKOFF;
        }
    }
    n = robot_world_collisions(m.world);
    *x_end = robot_world_pose(m.world).x;
    robot_sim_free(&m);
    return n;
}

static void test_safety_backs_off_from_head_on(void **state)
{
    int b_rule, b_brake;
    double x_rule, x_brake, m_rule, m_brake;
    int c_rule = backoff_run(0, &b_rule, &x_rule, &m_rule);
    int c_brake = backoff_run(1, &b_brake, &x_brake, &m_brake);
    (void)state;
    print_message("head-on: %d collision(s) backing off (from x %.2f to %.2f), %d braking only\n",
                  c_rule, m_rule, x_rule, c_brake);
    assert_true(b_rule);
    assert_int_equal(c_rule, 0);
    assert_true(x_rule < m_rule - 0.3); /* it went backwards */
    assert_true(c_brake >= 1);
}

/* A disc coming head-on at 0.75 x the robot's speed (the fastest mover the
 * robot is specified for) and not stopping for 18 m: backing off at half
 * speed, the robot is run down from behind; it must reverse faster than
 * the disc comes while the space behind it is free, and be untouched. The
 * path ahead goes through the disc's track, so driving on is no way out. */
static void test_safety_outruns_a_chasing_mover(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    gadpp_scn_obstacle ob;
    gadpp_scn_waypoint w[2] = {{0, 46, 10}, {12, 28, 10}}; /* 1.5 m/s west for 12 s */
    double px[2] = {40, 58}, py[2] = {10, 10}, x_min = 1e9, gap_min = 1e9;
    int i, backed = 0;
    (void)state;
    scn_open(&s, 60, 20, 40, 10, 58, 10);
    circle_obstacle(&ob, 1, 0.5, GADPP_SCN_ONCE, w, 2, NULL, 0);
    s.obstacles = &ob;
    s.n_obstacles = 1;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    assert_int_equal(offer(&m, 1, 1, px, py, 2), ROBOT_PATH_OK);
    for (i = 0; i < 14 * 60; i++) {
        robot_world_obstacle o;
        robot_pose p = robot_world_pose(m.world);
        robot_sim_step(&m);
        backed |= m.hazard == ROBOT_HAZARD_BACKOFF;
        x_min = fmin(x_min, p.x);
        assert_int_equal(robot_world_get_obstacle(m.world, 0, &o), 0);
        gap_min = fmin(gap_min, hypot(o.x - p.x, o.y - p.y) - o.radius - s.robot_radius);
    }
    print_message("chased: %d collision(s), backed off to x %.2f, smallest gap %.2f m\n",
                  robot_world_collisions(m.world), x_min, gap_min);
    assert_true(backed);
    assert_int_equal(robot_world_collisions(m.world), 0);
    assert_true(gap_min > 0.1);
    robot_sim_free(&m);
}

/* A robot that stands 0.15 m inside the safety margin of a disc that
 * stands still (it stopped a few centimetres late, or the disc appeared
 * beside it), with a path that leads along the disc and away. Every
 * manoeuvre starts with the same negative gap; the rule used to tie them,
 * hold, and never move again (paper-100: 175 s beside obstacle 7). It must
 * get out without touching the disc and arrive. */
static void test_safety_gets_out_of_a_margin(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    gadpp_scn_obstacle ob;
    gadpp_scn_waypoint w[1] = {{0, 10, 10}};
    double px[3] = {10, 12.5, 18}, py[3] = {8.6, 8.4, 4};
    int arrived;
    (void)state;
    scn_open(&s, 20, 20, 10, 8.6, 18, 4);
    s.duration = 40;
    circle_obstacle(&ob, 1, 1.0, GADPP_SCN_ONCE, w, 1, NULL, 0);
    s.obstacles = &ob;
    s.n_obstacles = 1;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    assert_int_equal(offer(&m, 1, 1, px, py, 3), ROBOT_PATH_OK);
    run_until_done(&m, 40, NULL);
    arrived = m.status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED;
    print_message("out of a margin: arrived %d, %d collision(s), held %.1f s\n", arrived,
                  robot_world_collisions(m.world), m.hold_s);
    assert_true(arrived);
    assert_int_equal(robot_world_collisions(m.world), 0);
    robot_sim_free(&m);
}

/* A mover passing in the next corridor, 1.6 m away across a wall: out of
 * sight, so the robot drives on; the same mover in the open makes it hold
 * (the prediction's clearance grows with its age). */
static double wall_run(int with_wall, int *collisions)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    gadpp_scn_obstacle ob;
    gadpp_scn_waypoint w[2] = {{0, 16, 11.6}, {10, 6, 11.6}};
    double px[2] = {2, 18}, py[2] = {10, 10}, held;
    scn_open(&s, 20, 20, 2, 10, 18, 10);
    circle_obstacle(&ob, 1, 0.4, GADPP_SCN_ONCE, w, 2, NULL, 0);
    s.obstacles = &ob;
    s.n_obstacles = 1;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    if (with_wall)
        assert_int_equal(robot_world_add_box(m.world, 0, 10.8, 20, 11.0, err, sizeof err), 1);
    assert_int_equal(offer(&m, 1, 1, px, py, 2), ROBOT_PATH_OK);
    run_until_done(&m, 40, NULL);
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_ARRIVED);
    *collisions = robot_world_collisions(m.world);
    held = m.hold_moving_s;
    robot_sim_free(&m);
    return held;
}

static void test_mover_behind_a_wall_is_no_threat(void **state)
{
    int c_wall, c_open;
    double h_wall = wall_run(1, &c_wall), h_open = wall_run(0, &c_open);
    (void)state;
    print_message("behind a wall: held %.2f s; in the open: held %.2f s\n", h_wall, h_open);
    assert_true(h_wall == 0.0);
    assert_true(h_open > 0.0);
    assert_int_equal(c_wall, 0);
    assert_int_equal(c_open, 0);
}

/* Static shapes: concave polygons triangulated, large convex ones split,
 * degenerate and self-crossing ones refused; ray distances through them. */
static void test_polygons_and_rays(void **state)
{
    robot_world *w;
    char err[300];
    double ux[8] = {0, 6, 6, 4, 4, 2, 2, 0}, uy[8] = {0, 0, 6, 6, 2, 2, 6, 6};
    double gx[12], gy[12];
    double bx[4] = {0, 3, 3, 0}, by[4] = {0, 3, 0, 2}; /* a bow tie */
    double lx[3] = {0, 1, 2}, ly[3] = {0, 1, 2};
    double nx[3] = {0, NAN, 1}, ny[3] = {0, 0, 1};
    robot_pose p;
    int i, r;
    (void)state;
    w = robot_world_create(NULL, err, sizeof err);
    assert_non_null(w);
    r = robot_world_add_polygon(w, ux, uy, 8, err, sizeof err);
    assert_int_equal(r, 6); /* a U of 8 vertices: 6 triangles */
    p.x = 3; p.y = 8; p.heading = -ROBOT_PI / 2;
    robot_world_set_robot(w, p);
    /* down the notch to its floor at y = 2, minus the radius */
    assert_true(fabs(robot_world_free_ahead(w, 20) - 5.7) < 0.02);
    p.x = 1;
    robot_world_set_robot(w, p);
    assert_true(fabs(robot_world_free_ahead(w, 20) - 1.7) < 0.02);
    assert_true(fabs(robot_world_free_ahead(w, 1.0) - 1.0) < 1e-9); /* capped */
    for (i = 0; i < 12; i++) {
        gx[i] = 10 + 2 * cos(-ROBOT_PI / 2 + i * ROBOT_PI / 6);
        gy[i] = 10 + 2 * sin(-ROBOT_PI / 2 + i * ROBOT_PI / 6);
    }
    r = robot_world_add_polygon(w, gx, gy, 12, err, sizeof err);
    assert_int_equal(r, 2); /* 12 vertices: two fans of <= 8 */
    p.x = 10; p.y = 4; p.heading = ROBOT_PI / 2;
    robot_world_set_robot(w, p);
    assert_true(fabs(robot_world_free_ahead(w, 20) - 3.7) < 0.02);
    assert_int_equal(robot_world_add_polygon(w, bx, by, 4, err, sizeof err), -1);
    assert_non_null(strstr(err, "not simple"));
    assert_int_equal(robot_world_add_polygon(w, lx, ly, 3, err, sizeof err), -1);
    assert_non_null(strstr(err, "zero area"));
    assert_int_equal(robot_world_add_polygon(w, nx, ny, 3, err, sizeof err), -1);
    assert_non_null(strstr(err, "not finite"));
    assert_int_equal(robot_world_add_polygon(w, lx, ly, 2, err, sizeof err), -1);
    assert_int_equal(robot_world_add_box(w, 1, 1, 1, 2, err, sizeof err), -1);
    assert_int_equal(robot_world_add_circle(w, 1, 1, 0, err, sizeof err), -1);
    assert_int_equal(robot_world_add_circle(w, 16, 4, 1, err, sizeof err), 1);
    p.x = 16; p.y = 0; p.heading = ROBOT_PI / 2;
    robot_world_set_robot(w, p);
    assert_true(fabs(robot_world_free_ahead(w, 20) - 2.7) < 0.02);
    robot_world_destroy(w);
}

/* Range of beam i of a scan, from its pose and angles: the beam nearest
 * the world direction `dir`. */
static double beam_towards(const robot_scan *sc, double dir)
{
    double rel = robot_wrap_angle(dir - sc->heading - sc->angle_min);
    int i;
    if (rel < 0)
        rel += 2 * ROBOT_PI;
    i = (int)lround(rel / sc->angle_step) % sc->n_ranges;
    return sc->ranges[i];
}

/* The lidar: a wall and a mover at the ranges the geometry gives, the
 * robot's own disc never seen, a hidden mover never seen, nothing beyond
 * range_max, noise of the configured size, dropouts at their rate, the same
 * sweeps for the same seed and other ones for another, and bad settings
 * refused by name. */
static void test_lidar_sees_walls_and_movers(void **state)
{
    static robot_scan sc, sc2;
    gadpp_scenario s;
    gadpp_scn_obstacle o;
    gadpp_scn_waypoint wp[2] = {{0, 8, 5}, {100, 8, 5}};
    gadpp_scn_interval hid[1] = {{50, 60}};
    robot_world *w, *w2;
    robot_lidar_config lc;
    robot_pose p;
    char err[300];
    double sum = 0, sum2 = 0;
    int i, n = 0, drops = 0, beams = 0, same = 1;
    (void)state;
    scn_open(&s, 20, 10, 2, 5, 18, 5);
    circle_obstacle(&o, 1, 0.5, GADPP_SCN_ONCE, wp, 2, hid, 1);
    s.obstacles = &o;
    s.n_obstacles = 1;
    w = robot_world_create(NULL, err, sizeof err);
    assert_non_null(w);
    assert_int_equal(robot_world_load_scenario(w, &s, err, sizeof err), 0);
    p.x = 2; p.y = 5; p.heading = 0.3;   /* not aligned with the beams' grid */
    robot_world_set_robot(w, p);
    /* Defaults: 360 beams over a full turn, 10 m, 10 Hz. */
    lc = robot_world_lidar(w);
    assert_int_equal(lc.beams, 360);
    assert_true(fabs(lc.range_max - 10) < 1e-12 && fabs(lc.rate - 10) < 1e-12);
    /* Exact ranges first: no noise, no dropouts. */
    memset(&lc, 0, sizeof lc);
    lc.noise = -1;
    lc.dropout = -1;
    assert_int_equal(robot_world_set_lidar(w, &lc, err, sizeof err), 0);
    robot_world_scan(w, &sc);
    assert_int_equal(sc.n_ranges, 360);
    assert_true(fabs(sc.x - 2) < 1e-6 && fabs(sc.y - 5) < 1e-6 && fabs(sc.heading - 0.3) < 1e-12);
    assert_true(fabs(sc.angle_step - 2 * ROBOT_PI / 360) < 1e-12);
    /* West wall at x = 0: 2 m; south wall at y = 0: 5 m; the mover's near
     * side, 6 m - 0.5 m east; north-east corner out of range (0). The
     * beam nearest a direction is within half a degree of it, which moves
     * a 2 m range by under a millimetre. */
    assert_true(fabs(beam_towards(&sc, ROBOT_PI) - 2.0) < 0.01);
    assert_true(fabs(beam_towards(&sc, -ROBOT_PI / 2) - 5.0) < 0.01);
    assert_true(fabs(beam_towards(&sc, 0.0) - 5.5) < 0.01);
    assert_true(beam_towards(&sc, atan2(5, 16)) == 0.0f);
    for (i = 0; i < sc.n_ranges; i++)
        assert_true(sc.ranges[i] == 0.0f || (sc.ranges[i] > 0.29f && sc.ranges[i] <= 10.0f));
    /* Hidden from t = 50: the beam east meets the east wall... beyond 10 m: none. */
    robot_world_set_time(w, 55);
    robot_world_set_robot(w, p);
    robot_world_scan(w, &sc);
    assert_true(beam_towards(&sc, 0.0) == 0.0f);
    assert_true(fabs(sc.t - 55) < 1e-9);
    robot_world_set_time(w, 0);
    /* Noise and dropouts: the wall west, 2 m, over 200 sweeps. */
    memset(&lc, 0, sizeof lc);
    lc.noise = 0.02;
    lc.dropout = 0.05;
    lc.seed = 7;
    assert_int_equal(robot_world_set_lidar(w, &lc, err, sizeof err), 0);
    for (int k = 0; k < 200; k++) {
        robot_world_scan(w, &sc);
        for (i = 0; i < sc.n_ranges; i++) {
            double dir = sc.heading + sc.angle_min + i * sc.angle_step;
            double c = cos(dir);
            if (c > -0.9)
                continue; /* beams within 25 degrees of west hit the west wall */
            beams++;
            if (sc.ranges[i] == 0.0f) {
                drops++;
                continue;
            }
            {
                double e = sc.ranges[i] - 2.0 / -c;
                sum += e;
                sum2 += e * e;
                n++;
            }
        }
    }
    print_message("lidar: %d beams on the west wall, %d dropped, range error mean %.4f sd %.4f m\n",
                  beams, drops, sum / n, sqrt(sum2 / n - (sum / n) * (sum / n)));
    assert_true(fabs((double)drops / beams - 0.05) < 0.01);
    assert_true(fabs(sum / n) < 0.002);
    assert_true(fabs(sqrt(sum2 / n) - 0.02) < 0.002);
    /* Same seed, same sweeps; another seed, others. */
    w2 = robot_world_create(NULL, err, sizeof err);
    assert_non_null(w2);
    assert_int_equal(robot_world_load_scenario(w2, &s, err, sizeof err), 0);
    robot_world_set_robot(w2, p);
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), 0);
    assert_int_equal(robot_world_set_lidar(w, &lc, err, sizeof err), 0);
    robot_world_scan(w, &sc);
    robot_world_scan(w2, &sc2);
    assert_memory_equal(sc.ranges, sc2.ranges, sizeof sc.ranges[0] * (size_t)sc.n_ranges);
    lc.seed = 8;
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), 0);
    robot_world_scan(w2, &sc2);
    for (i = 0; i < sc.n_ranges; i++)
        same &= sc.ranges[i] == sc2.ranges[i];
    assert_false(same);
    /* A narrow fan: first and last beam on its edges. */
    memset(&lc, 0, sizeof lc);
    lc.beams = 3;
    lc.fov = ROBOT_PI / 2;
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), 0);
    robot_world_scan(w2, &sc2);
    assert_int_equal(sc2.n_ranges, 3);
    assert_true(fabs(sc2.angle_min + ROBOT_PI / 4) < 1e-12 && fabs(sc2.angle_step - ROBOT_PI / 4) < 1e-12);
    /* Bad settings, each named. */
    memset(&lc, 0, sizeof lc);
    lc.beams = ROBOT_SCAN_MAX_BEAMS + 1;
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), -1);
    assert_non_null(strstr(err, "beams = 4097"));
    memset(&lc, 0, sizeof lc);
    lc.range_max = NAN;
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), -1);
    assert_non_null(strstr(err, "range_max = nan"));
    memset(&lc, 0, sizeof lc);
    lc.rate = 61;
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), -1);
    assert_non_null(strstr(err, "rate = 61"));
    memset(&lc, 0, sizeof lc);
    lc.dropout = 1;
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), -1);
    assert_non_null(strstr(err, "dropout = 1"));
    memset(&lc, 0, sizeof lc);
    lc.fov = -1;
    assert_int_equal(robot_world_set_lidar(w2, &lc, err, sizeof err), -1);
    assert_non_null(strstr(err, "fov = -1"));
    robot_world_destroy(w);
    robot_world_destroy(w2);
}

/* The run's perception chain: the world's lidar sweeps at its rate, each fed
 * to the tracker; a disc crossing in front of the waiting robot becomes one
 * confirmed track within 0.2 m and 0.25 m/s of the truth (read here from the
 * world only to judge), and the summary counts the sweeps. */
static void test_sim_tracks_a_crossing_mover(void **state)
{
    gadpp_scenario s;
    gadpp_scn_obstacle o;
    gadpp_scn_waypoint wp[2] = {{0, 6, 12}, {10, 6, 2}};   /* 1 m/s down x = 6 */
    robot_sim m;
    robot_track tr[ROBOT_TRACK_MAX];
    char err[300], *buf = NULL;
    size_t len = 0;
    FILE *f;
    int k, n = 0, sweeps = 0;
    (void)state;
    scn_open(&s, 20, 14, 2, 7, 18, 7);
    circle_obstacle(&o, 1, 0.5, GADPP_SCN_ONCE, wp, 2, NULL, 0);
    s.obstacles = &o;
    s.n_obstacles = 1;
    s.lidar.beams = 360;
    s.lidar.fov_deg = 360;
    s.lidar.range = 8;
    s.lidar.rate = 10;
    s.lidar.noise = 0.015;
    s.lidar.dropout = 0.01;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    for (k = 0; k < 5 * 60; k++) {
        robot_sim_step(&m);
        if (robot_sim_take_scan(&m)) {
            sweeps++;
            assert_null(robot_sim_take_scan(&m)); /* once */
        }
    }
    assert_int_equal(sweeps, 50);   /* 10 Hz over 5 s */
    n = robot_sim_tracks(&m, tr, ROBOT_TRACK_MAX);
    assert_int_equal(n, 1);
    {
        robot_world_obstacle ob;
        assert_int_equal(robot_world_get_obstacle(m.world, 0, &ob), 0);
        /* the track holds at its last sighting, the truth now: extrapolate */
        double dt = robot_world_time(m.world) - tr[0].t;
        double e = hypot(tr[0].x + tr[0].vx * dt - ob.x, tr[0].y + tr[0].vy * dt - ob.y);
        double ev = hypot(tr[0].vx - ob.vx, tr[0].vy - ob.vy);
        print_message("sim: track %d at (%.2f, %.2f), truth (%.2f, %.2f): %.3f m, %.3f m/s off\n",
                      tr[0].id, tr[0].x, tr[0].y, ob.x, ob.y, e, ev);
        assert_true(e < 0.2);
        assert_true(ev < 0.25);
        assert_true(fabs(tr[0].radius - 0.5) < 0.2);
    }
    f = open_memstream(&buf, &len);
    assert_non_null(f);
    robot_sim_write_summary(&m, f, 1.0);
    fclose(f);
    assert_non_null(strstr(buf, "\"scans\": 50,"));
    assert_non_null(strstr(buf, "\"scans_dropped\": 0,"));
    assert_non_null(strstr(buf, "\"scan_tracks_confirmed\": 1,"));
    assert_non_null(strstr(buf, "\"lidar\": {\"beams\": 360, \"fov_rad\": 6.2832, \"range_m\": 8.000"));
    free(buf);
    robot_sim_free(&m);
}

/* A MovingAI grid becomes merged boxes: a 2 x 3 block, a run of 3 and a
 * single cell are 3 boxes, plus the 4 walls around the field. */
static void test_grid_cells_merged(void **state)
{
    robot_world *w;
    gadpp_map m;
    char err[300];
    uint8_t g[6 * 4] = {
        0, 1, 1, 1, 1, 1, /* row 0: block cols 1-2 and a run cols 3-5 */
        0, 1, 1, 0, 0, 0,
        0, 1, 1, 0, 0, 0,
        0, 0, 0, 0, 1, 0, /* row 3: one cell */
    };
    robot_pose p = {0.5, 3.5, 0};
    double x0, y0, x1, y1;
    (void)state;
    memset(&m, 0, sizeof m);
    snprintf(m.name, sizeof m.name, "grid");
    m.format = GADPP_MAP_MOVINGAI;
    m.width = 6;
    m.height = 4;
    m.resolution = 1;
    m.grid_w = 6;
    m.grid_h = 4;
    m.grid = g;
    w = robot_world_create(NULL, err, sizeof err);
    assert_non_null(w);
    assert_int_equal(robot_world_field(w, NULL, NULL, NULL, NULL), 0);
    assert_int_equal(robot_world_add_map(w, &m, err, sizeof err), 3 + 4);
    assert_int_equal(robot_world_field(w, &x0, &y0, &x1, &y1), 1);
    assert_true(x0 == 0 && y0 == 0 && x1 == 6 && y1 == 4);
    robot_world_set_robot(w, p);
    assert_true(fabs(robot_world_free_ahead(w, 20) - 3.2) < 0.02); /* cell (4, 3) */
    p.x = 0.5; p.y = 2.5;
    robot_world_set_robot(w, p);
    assert_true(fabs(robot_world_free_ahead(w, 20) - 0.2) < 0.02); /* the block */
    m.width = 0;
    assert_int_equal(robot_world_add_map(w, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "extent"));
    robot_world_destroy(w);
}

/* Every benchmark map of the tree becomes a world (no polygon refused as
 * degenerate or self-crossing), with at least one fixture per obstacle. */
static void test_every_benchmark_map_builds(void **state)
{
    const char *dirs[2] = {GADPP_SRC_ROOT "/maps", GADPP_SRC_ROOT "/maps/movingai"};
    int d, n_maps = 0;
    (void)state;
    for (d = 0; d < 2; d++) {
        DIR *dir = opendir(dirs[d]);
        struct dirent *e;
        assert_non_null(dir);
        while ((e = readdir(dir)) != NULL) {
            char path[1024], err[300];
            size_t len = strlen(e->d_name);
            gadpp_map m;
            robot_world *w;
            int r;
            if (len < 5 || strcmp(e->d_name + len - 4, ".map") != 0)
                continue;
            snprintf(path, sizeof path, "%s/%s", dirs[d], e->d_name);
            assert_int_equal(gadpp_map_load(path, &m, err, sizeof err), 0);
            w = robot_world_create(NULL, err, sizeof err);
            assert_non_null(w);
            r = robot_world_add_map(w, &m, err, sizeof err);
            if (r < 0)
                print_error("%s: %s\n", path, err);
            assert_true(r >= m.n_polygons + m.n_circles + 4);
            if (m.grid)
                assert_true(r > 4);
            robot_world_destroy(w);
            gadpp_map_free(&m);
            n_maps++;
        }
        closedir(dir);
    }
    print_message("benchmark maps built: %d\n", n_maps);
    assert_true(n_maps >= 10);
}

/* Every scenario of the tree loads into a run: map, scripted obstacles,
 * robot at its start, and a second of stepping with nothing touching. */
static void test_every_scenario_runs(void **state)
{
    const char *dirname = GADPP_SRC_ROOT "/maps/scenarios";
    DIR *dir = opendir(dirname);
    struct dirent *e;
    int n = 0;
    (void)state;
    assert_non_null(dir);
    while ((e = readdir(dir)) != NULL) {
        char path[1024], err[300];
        size_t len = strlen(e->d_name);
        gadpp_scenario s;
        robot_sim m;
        int i;
        if (len < 5 || strcmp(e->d_name + len - 4, ".scn") != 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", dirname, e->d_name);
        assert_int_equal(gadpp_scenario_load(path, &s, err, sizeof err), 0);
        i = robot_sim_init(&m, &s, NULL, err, sizeof err);
        if (i < 0)
            print_error("%s: %s\n", path, err);
        assert_int_equal(i, 0);
        assert_int_equal(robot_world_n_obstacles(m.world), s.n_obstacles);
        for (i = 0; i < 60; i++)
            robot_sim_step(&m);
        assert_int_equal(robot_world_collisions(m.world), 0);
        assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_WAITING);
        robot_sim_free(&m);
        gadpp_scenario_free(&s);
        n++;
    }
    closedir(dir);
    print_message("scenarios run: %d\n", n);
    assert_true(n >= 4);
}

/* Path messages through the run logic: a newer path mid-drive is taken
 * smoothly, a stale plan, a replayed seq and malformed messages are counted
 * and ignored, and the summary says all of it. */
static void test_path_messages_and_summary(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300], *text;
    double ax[3] = {2, 10, 18}, ay[3] = {10, 10, 10};
    double bx[4], by[4], fx[2] = {2, 18}, fy[2] = {15, 15}, nx[2] = {2, NAN};
    double one[1] = {5};
    gadpp_robot_state_t st;
    unsigned char junk[7] = {1, 2, 3, 4, 5, 6, 7};
    robot_pose p;
    FILE *f;
    long size;
    int i;
    (void)state;
    scn_open(&s, 20, 20, 2, 10, 18, 10);
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    assert_int_equal(offer(&m, 1, 1, ax, ay, 3), ROBOT_PATH_OK);
    for (i = 0; i < 150; i++)
        robot_sim_step(&m);
    p = robot_world_pose(m.world);
    assert_true(p.x > 3.5);
    /* plan 2: from a little behind the robot, bending up over (12, 13) */
    bx[0] = p.x - 0.5; by[0] = 10;
    bx[1] = 8; by[1] = 11;
    bx[2] = 12; by[2] = 13;
    bx[3] = 18; by[3] = 10;
    assert_int_equal(offer(&m, 2, 2, bx, by, 4), ROBOT_PATH_OK);
    assert_int_equal(offer(&m, 1, 3, ax, ay, 3), ROBOT_PATH_STALE);
    assert_int_equal(offer(&m, 3, 2, ax, ay, 3), ROBOT_PATH_REPLAY);
    assert_int_equal(robot_sim_offer_bytes(&m, junk, sizeof junk), ROBOT_PATH_DECODE);
    assert_int_equal(offer(&m, 4, 4, one, one, 1), ROBOT_PATH_SHAPE);
    assert_int_equal(offer(&m, 5, 5, nx, ay, 2), ROBOT_PATH_NONFINITE);
    assert_int_equal(offer(&m, 6, 6, fx, fy, 2), ROBOT_PATH_FAR);
    assert_int_equal(m.ctrl.plan_id, 2);
    assert_true(run_until_done(&m, 60, NULL));
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_ARRIVED);
    assert_true(robot_sim_success(&m));
    print_message("messages: arrived at %.2f s, heading-command max step %.4f rad, "
                  "tracking max %.3f m\n", m.t_end, m.heading_jump_max, m.err_max);
    assert_true(m.heading_jump_max < 0.05);
    assert_int_equal(robot_accept_total(&m.acc), 8);
    assert_int_equal(robot_accept_rejected(&m.acc), 6);

    memset(&st, 0, sizeof st);
    robot_sim_fill_state(&m, &st);
    assert_int_equal(st.plan_id, 2);
    assert_int_equal(st.status, GADPP_ROBOT_STATE_T_STATUS_ARRIVED);
    assert_int_equal(st.collisions, 0);
    assert_true(st.radius == 0.3 && st.goal_x == 18);

    f = tmpfile();
    assert_non_null(f);
    robot_sim_write_summary(&m, f, 1.0);
    size = ftell(f);
    rewind(f);
    text = calloc(1, (size_t)size + 1);
    assert_int_equal(fread(text, 1, (size_t)size, f), (size_t)size);
    fclose(f);
    assert_non_null(strstr(text, "\"arrived\": true"));
    assert_non_null(strstr(text, "\"plans_used\": [1, 2]"));
    assert_non_null(strstr(text, "\"paths_received\": 8"));
    assert_non_null(strstr(text, "\"paths_used\": 2"));
    assert_non_null(strstr(text, "\"paths_rejected\": 6"));
    assert_non_null(strstr(text, "\"stale\": 1"));
    assert_non_null(strstr(text, "\"replay\": 1"));
    assert_non_null(strstr(text, "\"decode\": 1"));
    assert_non_null(strstr(text, "\"far\": 1"));
    assert_non_null(strstr(text, "\"collisions\": 0"));
    assert_non_null(strstr(text, "\"trajectory\": ["));
    /* the trajectory is decimated: ~0.2 m between points over ~17 m */
    {
        int pts = 0;
        const char *q = strstr(text, "\"trajectory\"");
        for (; *q; q++)
            pts += *q == '[';
        assert_true(pts > 60 && pts < 110);
    }
    free(text);
    robot_sim_free(&m);
}

/* A path planned from a robot state the robot published a while ago starts
 * where the robot was then: it is accepted because the robot knows how far
 * it has driven since that state, and the robot joins it where it is now,
 * not at its start. The same path from an unknown state is too far. */
static void test_path_from_an_old_state(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    double ax[2] = {2, 18}, ay[2] = {10, 10};
    double bx[3] = {2, 12, 18}, by[3] = {10, 10.5, 10};
    unsigned char *b;
    size_t len;
    int i;
    (void)state;
    scn_open(&s, 20, 20, 2, 10, 18, 10);
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    robot_sim_note_state(&m, 5);
    assert_int_equal(offer(&m, 1, 1, ax, ay, 2), ROBOT_PATH_OK);
    for (i = 0; i < 5 * 60; i++) {
        robot_sim_step(&m);
        if (i % 3 == 0)
            robot_sim_note_state(&m, 6 + i);
    }
    assert_true(robot_world_pose(m.world).x > 9.5); /* > 7.5 m from the start */
    b = path_msg_from(2, 2, 999, bx, by, 3, &len);
    assert_int_equal(robot_sim_offer_bytes(&m, b, len), ROBOT_PATH_FAR);
    free(b);
    b = path_msg_from(3, 3, 5, bx, by, 3, &len);
    assert_int_equal(robot_sim_offer_bytes(&m, b, len), ROBOT_PATH_OK);
    free(b);
    assert_int_equal(m.ctrl.plan_id, 3);
    assert_true(m.ctrl.s > 7.0);
    assert_true(run_until_done(&m, 30, NULL));
    assert_int_equal(m.status, GADPP_ROBOT_STATE_T_STATUS_ARRIVED);
    robot_sim_free(&m);
}

/* Ground truth holds only the present obstacles, with their shapes. */
static void test_ground_truth(void **state)
{
    gadpp_scenario s;
    robot_sim m;
    char err[300];
    gadpp_scn_obstacle ob[2];
    gadpp_scn_waypoint w1[1] = {{0, 5, 5}}, w2[2] = {{0, 12, 12}, {10, 12, 2}};
    gadpp_scn_interval h1[1] = {{0, 100}};
    gadpp_obstacle_t out[4];
    double vx[4 * GADPP_SCN_MAX_VERTICES], vy[4 * GADPP_SCN_MAX_VERTICES];
    (void)state;
    scn_open(&s, 20, 20, 1, 1, 2, 2);
    circle_obstacle(&ob[0], 7, 0.5, GADPP_SCN_ONCE, w1, 1, h1, 1);
    circle_obstacle(&ob[1], 9, 0, GADPP_SCN_ONCE, w2, 2, NULL, 0);
    ob[1].shape = 1;
    ob[1].radius = 1;
    ob[1].n_vertices = 3;
    ob[1].vertices[0].x = 1;  ob[1].vertices[0].y = 0;
    ob[1].vertices[1].x = -0.5; ob[1].vertices[1].y = 0.8;
    ob[1].vertices[2].x = -0.5; ob[1].vertices[2].y = -0.8;
    s.obstacles = ob;
    s.n_obstacles = 2;
    assert_int_equal(robot_sim_init(&m, &s, NULL, err, sizeof err), 0);
    robot_sim_step(&m);
    assert_int_equal(robot_sim_fill_truth(&m, out, vx, vy, 4), 1);
    assert_int_equal(out[0].id, 9);
    assert_int_equal(out[0].shape, GADPP_OBSTACLE_T_SHAPE_POLYGON);
    assert_int_equal(out[0].n_vertices, 3);
    assert_true(out[0].vertex_x[0] == 1 && out[0].vertex_y[1] == 0.8);
    assert_true(fabs(out[0].vy + 1.0) < 1e-9); /* 10 m down in 10 s */
    assert_int_equal(robot_sim_fill_truth(&m, out, vx, vy, 0), 0);
    robot_sim_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_errors),
        cmocka_unit_test(test_follows_path_in_empty_world),
        cmocka_unit_test(test_stale_path_holds_until_refreshed),
        cmocka_unit_test(test_forced_collision_is_counted),
        cmocka_unit_test(test_scripted_obstacles_on_time),
        cmocka_unit_test(test_hidden_obstacle_has_no_contact),
        cmocka_unit_test(test_safety_stops_for_crossing_obstacle),
        cmocka_unit_test(test_safety_drives_out_of_the_way),
        cmocka_unit_test(test_safety_backs_off_from_head_on),
        cmocka_unit_test(test_safety_outruns_a_chasing_mover),
        cmocka_unit_test(test_safety_gets_out_of_a_margin),
        cmocka_unit_test(test_mover_behind_a_wall_is_no_threat),
        cmocka_unit_test(test_polygons_and_rays),
        cmocka_unit_test(test_lidar_sees_walls_and_movers),
        cmocka_unit_test(test_sim_tracks_a_crossing_mover),
        cmocka_unit_test(test_grid_cells_merged),
        cmocka_unit_test(test_every_benchmark_map_builds),
        cmocka_unit_test(test_every_scenario_runs),
        cmocka_unit_test(test_path_messages_and_summary),
        cmocka_unit_test(test_path_from_an_old_state),
        cmocka_unit_test(test_ground_truth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
