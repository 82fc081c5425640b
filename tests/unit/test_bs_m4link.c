/* test_bs_m4link.c - the host end of the M4F planner link and the base
 * station's fallback (basestation/bs_m4link.c, bs_plan.c): a link that is
 * closed (QEMU gone) makes bs_planner_run plan on the host, with the same
 * result as a planner without a link, each attempt counted as "closed" and
 * the summary saying so; bs_m4link_open names the socket it could not
 * reach and refuses a path too long for a unix socket, without hanging. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/simclock.h>
#include "../../basestation/bs_m4link.h"
#include "../../basestation/bs_plan.h"

static gadpp_map M;
static gadpp_map_polygon POLY;
static gadpp_map_point WALL[4] = { { 9, 0 }, { 11, 0 }, { 11, 12 }, { 9, 12 } };
static bs_planner P;
static bs_exact_map EX;
static bs_plan_out OUT_HOST, OUT_FALLBACK;
static bs_m4link L;
static char err[512];

/* A 20 x 20 m field at 0.2 m cells, a wall from the bottom edge to y = 12. */
static void make_map(void)
{
    memset(&M, 0, sizeof M);
    snprintf(M.name, sizeof M.name, "m4link-test");
    M.width = M.height = 20;
    M.resolution = 0.2;
    POLY.n = 4;
    POLY.pts = WALL;
    M.n_polygons = 1;
    M.polygons = &POLY;
}

static void init_planner(void)
{
    bs_plan_config pc;
    memset(&pc, 0, sizeof pc);
    pc.robot_radius = 0.3;
    pc.robot_speed = 1.0;
    pc.seed = 3;
    pc.max_evaluations = 600;
    assert_int_equal(bs_planner_init(&P, &pc, &M, &EX, err, sizeof err), 0);
}

static void test_closed_link_falls_back_to_the_host(void **state)
{
    gadpp_pose pose;
    gadpp_vec2 goal;
    char *text = NULL;
    size_t text_len = 0;
    FILE *f;
    int rc_host, rc_fb;
    (void)state;
    make_map();
    assert_int_equal(bs_exact_map_build(&EX, &M, err, sizeof err), 0);
    pose.p.x = 2;
    pose.p.y = 2;
    pose.heading = 0;
    goal.x = 18;
    goal.y = 2;

    init_planner();
    /* The cap the M4F link sets, so that both runs plan with one config. */
    P.pcfg.max_control_points = BS_M4_MAX_CONTROL_POINTS;
    rc_host = bs_planner_run(&P, pose, 1.0, goal, NULL, 0, &OUT_HOST);

    init_planner();
    memset(&L, 0, sizeof L);
    L.fd = -1;        /* what a link is after QEMU closed it */
    L.timeout_s = 1;
    bs_planner_use_m4(&P, &L);
    assert_int_equal(P.pcfg.max_control_points, BS_M4_MAX_CONTROL_POINTS);
    rc_fb = bs_planner_run(&P, pose, 1.0, goal, NULL, 0, &OUT_FALLBACK);

    assert_int_equal(rc_host, 0);
    assert_int_equal(rc_fb, rc_host);
    assert_int_equal(OUT_FALLBACK.attempts, OUT_HOST.attempts);
    assert_int_equal(OUT_FALLBACK.res.n_ctrl, OUT_HOST.res.n_ctrl);
    assert_memory_equal(OUT_FALLBACK.res.ctrl, OUT_HOST.res.ctrl,
                        sizeof OUT_HOST.res.ctrl[0] * (size_t)OUT_HOST.res.n_ctrl);
    assert_int_equal(L.requests, OUT_FALLBACK.attempts);
    assert_int_equal(L.answered, 0);
    assert_int_equal(L.by_err[BS_M4_CLOSED], OUT_FALLBACK.attempts);

    f = open_memstream(&text, &text_len);
    assert_non_null(f);
    bs_m4link_write_summary(&L, f);
    fclose(f);
    assert_non_null(strstr(text, "\"m4\": {\"requests\": 1, \"answered\": 0, \"fallbacks\": 1"));
    assert_non_null(strstr(text, "\"closed\": 1"));
    assert_non_null(strstr(text, "\"insns\": {\"n\": 0}"));
    free(text);
    bs_exact_map_free(&EX);
}

static void test_open_errors(void **state)
{
    char longpath[200];
    int64_t t0;
    (void)state;
    t0 = gadpp_mono_us();
    assert_int_equal(bs_m4link_open(&L, "/nonexistent/gadpp-m4.sock", 0.3, 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/gadpp-m4.sock"));
    assert_true(gadpp_mono_us() - t0 < 3000000);
    assert_int_equal(L.fd, -1);
    memset(longpath, 'a', sizeof longpath - 1);
    longpath[0] = '/';
    longpath[sizeof longpath - 1] = 0;
    assert_int_equal(bs_m4link_open(&L, longpath, 0.1, 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "longer than"));
    assert_string_equal(bs_m4_err_name(BS_M4_TIMEOUT), "timeout");
    assert_string_equal(bs_m4_err_name(BS_M4_N_ERR), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_link_falls_back_to_the_host),
        cmocka_unit_test(test_open_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
