/* test_scenario.c - the scenario format and scripted obstacle motion. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/scenario.h>

#define MAPDIR GADPP_TEST_DATA "/maps"

static char err[512];

/* A valid scenario body on tests/data/maps/valid.map (10 x 8 m); tests
 * append or replace lines to break it. */
static const char *const BASE =
    "gadpp-scenario 1\n"
    "name base\n"
    "map valid.map\n"
    "duration 60\n"
    "start 1 1\n"
    "goal 9 7\n"
    "robot radius 0.3 speed 2 accel 1 turn 2\n"
    "sensing range 4 period 0.5 noise 0.05 pdetect 0.9\n"
    "heartbeat 2\n";

static int parse(const char *text, gadpp_scenario *s)
{
    err[0] = '\0';
    return gadpp_scenario_parse("t.scn", MAPDIR, text, strlen(text), s, err, sizeof err);
}

static int parse_base_plus(const char *extra, gadpp_scenario *s)
{
    static char buf[8192];
    snprintf(buf, sizeof buf, "%s%s", BASE, extra);
    return parse(buf, s);
}

static void expect_error(const char *extra, const char *msg)
{
    gadpp_scenario s;
    if (parse_base_plus(extra, &s) != -1)
        fail_msg("accepted: %s", extra);
    assert_null(s.obstacles);
    assert_null(s.nodes);
    assert_null(s.map.polygons);
    if (!strstr(err, "t.scn:") || !strstr(err, msg))
        fail_msg("\"%s\" lacks \"%s\" (input: %s)", err, msg, extra);
}

static void test_base(void **state)
{
    gadpp_scenario s;
    (void)state;
    assert_int_equal(parse(BASE, &s), 0);
    assert_string_equal(s.name, "base");
    assert_non_null(strstr(s.map_path, "tests/data/maps/valid.map"));
    assert_int_equal(s.map.n_polygons, 2);
    assert_true(s.duration == 60 && s.robot_radius == 0.3 && s.robot_speed == 2);
    assert_true(s.robot_accel == 1 && s.robot_turn == 2);
    assert_true(s.sense_range == 4 && s.sense_period == 0.5 && s.sense_noise == 0.05);
    assert_true(s.sense_pdetect == 0.9 && s.heartbeat_period == 2);
    assert_int_equal(s.n_nodes, 0);
    assert_int_equal(s.n_obstacles, 0);
    gadpp_scenario_free(&s);
    gadpp_scenario_free(NULL);
}

static void test_grid_nodes(void **state)
{
    gadpp_scenario s;
    int i, per[4] = {0};
    (void)state;
    assert_int_equal(parse_base_plus("sensors grid 4 4 clusters 2 2\n", &s), 0);
    assert_int_equal(s.n_nodes, 16);
    for (i = 0; i < 16; i++) {
        assert_int_equal(s.nodes[i].id, i + 1);
        assert_in_range(s.nodes[i].cluster, 0, 3);
        per[s.nodes[i].cluster]++;
    }
    for (i = 0; i < 4; i++)
        assert_int_equal(per[i], 4);
    /* Node 1 is the lower left, centred in its 2.5 x 2 m share. */
    assert_true(s.nodes[0].x == 1.25 && s.nodes[0].y == 1.0);
    assert_int_equal(s.nodes[0].cluster, 0);
    assert_int_equal(s.nodes[3].cluster, 1);    /* lower right */
    assert_int_equal(s.nodes[15].cluster, 3);   /* upper right */
    assert_int_equal(s.nodes[12].cluster, 2);   /* upper left */
    gadpp_scenario_free(&s);

    assert_int_equal(parse_base_plus("sensors grid 2 1 clusters 1 1 over 2 2 6 4\n", &s), 0);
    assert_int_equal(s.n_nodes, 2);
    assert_true(s.nodes[0].x == 3 && s.nodes[1].x == 5 && s.nodes[0].y == 3);
    gadpp_scenario_free(&s);
}

static void test_explicit_nodes_and_obstacles(void **state)
{
    gadpp_scenario s;
    (void)state;
    assert_int_equal(parse_base_plus("node 7 1 2 0\nnode 3 4 5 1\n"
                                     "obstacle 2 polygon loop 1 1 -1 1 -1 -1 1 -1\n"   /* clockwise on purpose */
                                     "waypoint 2 0 5 5\nwaypoint 2 2 7 5\nwaypoint 2 4 5 5\n"
                                     "obstacle 9 circle 0.5 bounce\nwaypoint 9 1 2 2\nwaypoint 9 3 4 2\n"
                                     "hidden 9 0 1\nhidden 9 5 6\n", &s), 0);
    assert_int_equal(s.n_nodes, 2);
    assert_int_equal(s.nodes[0].id, 7);
    assert_int_equal(s.nodes[1].cluster, 1);
    assert_int_equal(s.n_obstacles, 2);
    {
        const gadpp_scn_obstacle *o = &s.obstacles[0];
        double a = 0;
        int i;
        assert_int_equal(o->shape, 1);
        assert_int_equal(o->n_vertices, 4);
        assert_true(fabs(o->radius - sqrt(2.0)) < 1e-12);
        for (i = 0; i < 4; i++)
            a += o->vertices[i].x * o->vertices[(i + 1) % 4].y - o->vertices[(i + 1) % 4].x * o->vertices[i].y;
        assert_true(a > 0);     /* stored counter-clockwise */
        assert_int_equal(o->motion, GADPP_SCN_LOOP);
        assert_int_equal(o->n_waypoints, 3);
    }
    assert_int_equal(s.obstacles[1].n_hidden, 2);
    assert_int_equal(s.obstacles[1].motion, GADPP_SCN_BOUNCE);
    gadpp_scenario_free(&s);
    /* Clear of the start by more than the robot's radius, or hidden at
     * t = 0, or arriving later: all fine. */
    assert_int_equal(parse_base_plus("obstacle 4 circle 0.5 once\nwaypoint 4 0 1.9 1.1\n"
                                     "obstacle 5 circle 2 once\nwaypoint 5 0 1 1\nhidden 5 0 3\n"
                                     "obstacle 6 circle 1 once\nwaypoint 6 0 5 5\nwaypoint 6 4 1 1\n", &s), 0);
    assert_int_equal(s.n_obstacles, 3);
    gadpp_scenario_free(&s);
}

static void test_motion(void **state)
{
    gadpp_scn_waypoint w[3] = {{2, 0, 0}, {4, 4, 0}, {6, 4, 2}};
    gadpp_scn_interval h[1] = {{5, 7}};
    gadpp_scn_obstacle o;
    double x, y, vx, vy;
    (void)state;
    memset(&o, 0, sizeof o);
    o.id = 1;
    o.radius = 1;
    o.n_waypoints = 3;
    o.waypoints = w;

    o.motion = GADPP_SCN_ONCE;
    assert_int_equal(gadpp_scn_obstacle_at(&o, 0, &x, &y, &vx, &vy), 1);   /* waits at the first */
    assert_true(x == 0 && y == 0 && vx == 0 && vy == 0);
    gadpp_scn_obstacle_at(&o, 3, &x, &y, &vx, &vy);
    assert_true(x == 2 && y == 0 && vx == 2 && vy == 0);
    gadpp_scn_obstacle_at(&o, 5, &x, &y, &vx, &vy);
    assert_true(x == 4 && y == 1 && vx == 0 && vy == 1);
    gadpp_scn_obstacle_at(&o, 100, &x, &y, &vx, &vy);
    assert_true(x == 4 && y == 2 && vx == 0 && vy == 0);

    /* Bounce: period 8; t = 9 is 7 into it, on the way back at 1 s before
     * the start: (2, 0) moving -x. */
    o.motion = GADPP_SCN_BOUNCE;
    gadpp_scn_obstacle_at(&o, 9, &x, &y, &vx, &vy);
    assert_true(fabs(x - 2) < 1e-12 && y == 0 && vx == -2 && vy == 0);
    gadpp_scn_obstacle_at(&o, 2 + 8 * 10 + 3, &x, &y, &vx, &vy);
    assert_true(fabs(x - 4) < 1e-12 && fabs(y - 1) < 1e-12 && vy == 1);

    /* Loop: period 4; t = 7 is 1 s into the second lap. */
    w[2].x = 0;
    w[2].y = 0;
    o.motion = GADPP_SCN_LOOP;
    gadpp_scn_obstacle_at(&o, 7, &x, &y, &vx, &vy);
    assert_true(fabs(x - 2) < 1e-12 && y == 0 && vx == 2);
    gadpp_scn_obstacle_at(&o, 9, &x, &y, &vx, &vy);
    assert_true(fabs(x - 2) < 1e-12 && vx == -2);

    /* Hidden during [5, 7): still moves, reported absent. */
    o.n_hidden = 1;
    o.hidden = h;
    assert_int_equal(gadpp_scn_obstacle_at(&o, 4.999, &x, &y, NULL, NULL), 1);
    assert_int_equal(gadpp_scn_obstacle_at(&o, 5, &x, &y, NULL, NULL), 0);
    assert_true(fabs(x - 2) < 1e-12 && y == 0);   /* 3 s into the 4 s lap, on the way back */
    assert_int_equal(gadpp_scn_obstacle_at(&o, 7, NULL, NULL, NULL, NULL), 1);
    assert_int_equal(gadpp_scn_obstacle_at(&o, NAN, &x, &y, NULL, NULL), 0);

    /* One waypoint: a static obstacle. */
    o.n_waypoints = 1;
    o.n_hidden = 0;
    assert_int_equal(gadpp_scn_obstacle_at(&o, 50, &x, &y, &vx, &vy), 1);
    assert_true(x == 0 && y == 0 && vx == 0);
    assert_int_equal(gadpp_scn_obstacle_at(NULL, 1, &x, &y, &vx, &vy), 0);
}

static void test_errors(void **state)
{
    gadpp_scenario s;
    (void)state;
    expect_error("sensors grid 4 4 clusters 3 2\n", "do not divide");
    expect_error("sensors grid 40 40 clusters 2 2\n", "exceed 999 nodes");
    expect_error("sensors grid 4 4\n", "expected `sensors grid NX NY clusters CX CY");
    expect_error("sensors grid 2 2 clusters 1 1 over 0 0 20 20\n", "outside the map");
    expect_error("node 1 1 1 0\nsensors grid 2 2 clusters 1 1\n", "cannot be mixed");
    expect_error("node 1 1 1 0\nnode 1 2 2 0\n", "t.scn:11: node id 1 used twice");
    expect_error("node 1000 1 1 0\n", "node id 1000 is out of range");
    expect_error("node 1 1 1 -1\n", "node cluster -1 is out of range");
    expect_error("node 1 11 1 0\n", "outside the map");
    expect_error("obstacle 1 circle 1 once\n", "t.scn:10: obstacle 1 has no waypoint");
    expect_error("obstacle 1 circle 0 once\nwaypoint 1 0 5 5\n", "radius 0 must be positive");
    expect_error("obstacle 1 circle 1 spin\n", "motion \"spin\"");
    expect_error("obstacle 1 square 1 once\n", "shape \"square\"");
    expect_error("obstacle 1 polygon once 0 0 1 1\n", "2 vertices");
    expect_error("obstacle 1 polygon once 0 0 1 0 1 1 0.9 0.1\n", "not convex");
    expect_error("obstacle 1 polygon once 0 0 1 0 2 0\n", "collinear");
    expect_error("obstacle 1 polygon once 0 2 1.2 -1.6 -1.9 0.6 1.9 0.6 -1.2 -1.6\n", "winds more than once");
    expect_error("obstacle 1 circle 1 once\nobstacle 1 circle 1 once\n", "obstacle id 1 used twice");
    expect_error("waypoint 3 0 1 1\n", "obstacle 3, which is not declared");
    expect_error("obstacle 1 circle 1 once\nwaypoint 1 2 5 5\nwaypoint 1 2 3 3\n", "t.scn:12:");
    expect_error("obstacle 1 circle 1 once\nwaypoint 1 2 5 5\nwaypoint 1 1 3 3\n", "not after the previous");
    expect_error("obstacle 1 circle 1 once\nwaypoint 1 -1 1 1\n", "waypoint time -1");
    expect_error("obstacle 1 circle 1 once\nwaypoint 1 0 nan 1\n", "\"nan\" is not finite");
    expect_error("obstacle 1 circle 1 loop\nwaypoint 1 0 5 5\nwaypoint 1 2 3 3\n", "must repeat the first");
    expect_error("obstacle 1 circle 1 once\nwaypoint 1 0 5 5\nhidden 1 3 2\n", "FROM < TO");
    expect_error("obstacle 1 circle 1 once\nwaypoint 1 0 5 5\nhidden 1 1 3\nhidden 1 2 4\n", "before the previous one ends");
    expect_error("robot radius 1 speed 1 accel 1 turn 1\n", "duplicate `robot` line");
    expect_error("obstacle 4 circle 0.5 once\nwaypoint 4 0 1.6 1.4\n", "t.scn:10: obstacle 4 covers the robot's start");
    expect_error("obstacle 4 polygon once -1 -1 1 -1 1 1 -1 1\nwaypoint 4 0 2 2\n", "covers the robot's start");
    expect_error("obstacle 4 polygon once -1 -1 1 -1 1 1 -1 1\nwaypoint 4 0 2.2 1\n", "covers the robot's start");
    expect_error("teleport 1 2\n", "t.scn:10: unknown keyword \"teleport\"");

    /* Lines of the base that are broken or missing. */
    assert_int_equal(parse("", &s), -1);
    assert_non_null(strstr(err, "t.scn:1: empty file"));
    assert_int_equal(parse("gadpp-scenario 2\n", &s), -1);
    assert_non_null(strstr(err, "version"));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration 5\n", &s), -1);
    assert_non_null(strstr(err, "missing `robot"));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nduration 5\nrobot radius 1 speed 1 accel 1 turn 1\n", &s), -1);
    assert_non_null(strstr(err, "missing `map PATH`"));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration -5\n", &s), -1);
    assert_non_null(strstr(err, "t.scn:4: duration -5"));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration 5\n"
                           "robot radius 1 speed 1 accel 1\n", &s), -1);
    assert_non_null(strstr(err, "t.scn:5: robot: missing key \"turn\""));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration 5\n"
                           "robot radius 1 speed -1 accel 1 turn 1\n", &s), -1);
    assert_non_null(strstr(err, "robot speed -1 must be positive"));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration 5\n"
                           "robot radius 1 speed 1 accel 1 turn 1 mass 3\n", &s), -1);
    assert_non_null(strstr(err, "unknown key \"mass\""));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration 5\n"
                           "robot radius 1 speed 1 accel 1 turn 1\nsensors grid 1 1 clusters 1 1\n", &s), -1);
    assert_non_null(strstr(err, "no `sensing"));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration 5\nstart 1 1\ngoal 1 20\n"
                           "robot radius 1 speed 1 accel 1 turn 1\n", &s), -1);
    assert_non_null(strstr(err, "t.scn:6: goal (1,20) lies outside"));
    /* A broken map is reported through the scenario line that names it. */
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap truncated.map\nduration 5\n"
                           "robot radius 1 speed 1 accel 1 turn 1\n", &s), -1);
    assert_non_null(strstr(err, "t.scn:3: map: "));
    assert_non_null(strstr(err, "truncated.map:4: polygon"));
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap nowhere.map\nduration 5\n"
                           "robot radius 1 speed 1 accel 1 turn 1\n", &s), -1);
    assert_non_null(strstr(err, "nowhere.map: cannot open"));
    /* Start and goal come from the map when the scenario has none. */
    assert_int_equal(parse("gadpp-scenario 1\nname a\nmap valid.map\nduration 5\n"
                           "robot radius 1 speed 1 accel 1 turn 1\n", &s), 0);
    assert_true(s.start.x == 1 && s.goal.x == 9);
    gadpp_scenario_free(&s);
    assert_int_equal(gadpp_scenario_load(MAPDIR "/no.scn", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "no.scn: cannot open"));
}

/* The scenarios shipped in maps/scenarios/ load, and their obstacles keep
 * clear of the robot's start and goal at all times. */
/* The lidar line: defaults without it, any subset of keys with it, and
 * every malformed value named with its line (the line after BASE is 10). */
static void test_lidar(void **state)
{
    gadpp_scenario s;
    (void)state;
    assert_int_equal(parse_base_plus("", &s), 0);
    assert_int_equal(s.lidar.beams, GADPP_SCN_LIDAR_BEAMS);
    assert_true(s.lidar.fov_deg == 360.0 && s.lidar.range == 10.0 && s.lidar.rate == 10.0);
    assert_true(s.lidar.noise == 0.015 && s.lidar.dropout == 0.01);
    gadpp_scenario_free(&s);

    assert_int_equal(parse_base_plus("lidar range 6 beams 720\n", &s), 0);
    assert_int_equal(s.lidar.beams, 720);
    assert_true(s.lidar.range == 6.0 && s.lidar.fov_deg == 360.0 && s.lidar.noise == 0.015);
    gadpp_scenario_free(&s);

    assert_int_equal(parse_base_plus("lidar beams 1 fov 90 range 1000 rate 60 noise 0 dropout 0 # all\n", &s), 0);
    assert_int_equal(s.lidar.beams, 1);
    assert_true(s.lidar.fov_deg == 90.0 && s.lidar.range == 1000.0 && s.lidar.rate == 60.0);
    assert_true(s.lidar.noise == 0.0 && s.lidar.dropout == 0.0);
    gadpp_scenario_free(&s);

    expect_error("lidar\n", "t.scn:10: expected `lidar [beams N]");
    expect_error("lidar beams\n", "t.scn:10: expected `lidar [beams N]");
    expect_error("lidar beams 3 fov\n", "t.scn:10: lidar: expected KEY VALUE pairs");
    expect_error("lidar beams 0\n", "t.scn:10: lidar beams 0 is out of range [1, 4096]");
    expect_error("lidar beams 4097\n", "lidar beams 4097 is out of range");
    expect_error("lidar beams 360.5\n", "t.scn:10: lidar beams: \"360.5\" is not an integer");
    expect_error("lidar beams -3\n", "out of range");
    expect_error("lidar fov 0\n", "t.scn:10: lidar fov 0 must be in (0, 360] degrees");
    expect_error("lidar fov 361\n", "lidar fov 361 must be in (0, 360]");
    expect_error("lidar range 0\n", "t.scn:10: lidar range 0 must be in (0, 1000] metres");
    expect_error("lidar range -1\n", "lidar range -1 must be");
    expect_error("lidar rate 61\n", "t.scn:10: lidar rate 61 must be in (0, 60]");
    expect_error("lidar rate 0\n", "lidar rate 0 must be");
    expect_error("lidar noise -0.01\n", "t.scn:10: lidar noise -0.01 must be in [0, 10]");
    expect_error("lidar dropout 1\n", "t.scn:10: lidar dropout 1 must be in [0, 1)");
    expect_error("lidar dropout -0.1\n", "lidar dropout -0.1 must be");
    expect_error("lidar noise nan\n", "t.scn:10: noise: \"nan\" is not finite");
    expect_error("lidar range 8m\n", "t.scn:10: range: \"8m\" is not a number");
    expect_error("lidar speed 3\n", "t.scn:10: lidar: unknown key \"speed\"");
    expect_error("lidar range 3 range 4\n", "t.scn:10: lidar: key \"range\" given twice");
    expect_error("lidar range 3\nlidar rate 4\n", "t.scn:11: duplicate `lidar` line (first on line 10)");
}

static void test_shipped(void **state)
{
    static const char *const names[] = {"paper-50", "paper-50-static", "paper-100", "paper-100-static",
                                        "jari-corridor", "spiral-blocker", "hidden-u-dynamic"};
    static const int nodes[] = {16, 16, 36, 36, 16, 16, 16}, obstacles[] = {5, 5, 10, 10, 3, 2, 2};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        char path[512];
        gadpp_scenario s;
        int k;
        double t;
        snprintf(path, sizeof path, "%s/maps/scenarios/%s.scn", GADPP_SRC_ROOT, names[i]);
        if (gadpp_scenario_load(path, &s, err, sizeof err))
            fail_msg("%s", err);
        assert_int_equal(s.n_nodes, nodes[i]);
        assert_int_equal(s.n_obstacles, obstacles[i]);
        for (k = 0; k < s.n_obstacles; k++)
            for (t = 0; t < s.duration; t += 0.25) {
                double x, y, ds, dg;
                gadpp_scn_obstacle_at(&s.obstacles[k], t, &x, &y, NULL, NULL);
                ds = hypot(x - s.start.x, y - s.start.y);
                dg = hypot(x - s.goal.x, y - s.goal.y);
                if (ds < s.obstacles[k].radius + 2 * s.robot_radius || dg < s.obstacles[k].radius + 2 * s.robot_radius)
                    fail_msg("%s: obstacle %d at t=%g is on the start or goal", names[i], s.obstacles[k].id, t);
            }
        gadpp_scenario_free(&s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_base),
        cmocka_unit_test(test_grid_nodes),
        cmocka_unit_test(test_explicit_nodes_and_obstacles),
        cmocka_unit_test(test_motion),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_lidar),
        cmocka_unit_test(test_shipped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
