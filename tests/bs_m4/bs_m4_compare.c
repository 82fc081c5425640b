/*
 * bs_m4_compare.c - the base station's planner on the emulated Cortex-M4F
 * against the host's, on a fixed set of requests (tests/sim/bs_m4.sh runs
 * it against QEMU): each request is drawn as the base station draws it
 * (bs_planner_draw: the map, two discs, one of them moving) and planned on
 * both with the same config, alternately gadpp_plan and gadpp_replan warm-
 * started from the previous result; every result must match bit for bit.
 * Then the link's failures: a corrupt frame is dropped by the board (no
 * answer, and the next request is answered), a request of another link
 * version is refused with an error frame, a reply that comes too late
 * times out and is not taken for the next request's. With --expect-closed
 * (after QEMU was killed) a request must fail as "closed" at once.
 *
 *   bs_m4_compare --socket PATH --map FILE [--requests N] [--expect-closed]
 * Prints one line per request: identical or not, instructions, emulated
 * ms at 168 MHz. Exit 0 when every check held, 1 otherwise.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

#include <gadpp/error.h>
#include <gadpp_host/map.h>
#include <gadpp_host/simclock.h>

#include "../../basestation/bs_link.h"
#include "../../basestation/bs_m4link.h"
#include "../../basestation/bs_plan.h"

static unsigned char host_ws[32u << 20];
static gadpp_plan_result host_res, m4_res, prev;
static bs_planner planner;
static bs_m4link link_;
static uint8_t frame[4u << 20];

static int same(const gadpp_plan_result *a, const gadpp_plan_result *b)
{
    return a->n_ctrl == b->n_ctrl && a->degree == b->degree && a->valid == b->valid
           && a->generations == b->generations && a->evaluations == b->evaluations
           && !memcmp(&a->length, &b->length, sizeof a->length)
           && !memcmp(&a->fitness, &b->fitness, sizeof a->fitness)
           && !memcmp(a->ctrl, b->ctrl, sizeof a->ctrl[0] * (size_t)a->n_ctrl);
}

static gadpp_vec2 v2(double x, double y)
{
    gadpp_vec2 v;
    v.x = (gadpp_real)x;
    v.y = (gadpp_real)y;
    return v;
}

static int fails;
static void check(int ok, const char *what)
{
    printf("bs_m4_compare: %s: %s\n", ok ? "ok" : "FAIL", what);
    fails += !ok;
}

/* Request i: the robot partway along the diagonal, two discs ahead of it. */
static void request(int i, gadpp_pose *pose, bs_obstacle obs[2])
{
    double t = 0.1 + 0.07 * (i % 10);
    memset(obs, 0, 2 * sizeof obs[0]);
    pose->p = v2(50 * t, 50 * t + (i % 3) - 1);
    pose->heading = (gadpp_real)(0.25 * 3.14159265358979 * (1 + i % 3) / 2);
    for (int k = 0; k < 2; k++) {
        obs[k].uid = (uint32_t)(k + 1);
        obs[k].shape.kind = BS_SHAPE_DISC;
        obs[k].shape.x = 50 * t + 6 + 5 * k + (i % 4);
        obs[k].shape.y = 50 * t + 5 - 4 * k;
        obs[k].shape.radius = 1.0 + 0.5 * k;
        obs[k].vx = k ? -0.5 : 0;
        obs[k].last_seen_us = 0;
        obs[k].n_tracks = 1;
    }
}

int main(int argc, char **argv)
{
    const char *sock = NULL, *map_path = NULL;
    int n_req = 8, expect_closed = 0, have_prev = 0;
    static gadpp_map map;
    bs_plan_config pc;
    gadpp_vec2 goal = v2(50, 50);
    char err[512];
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--socket") && i + 1 < argc)
            sock = argv[++i];
        else if (!strcmp(argv[i], "--map") && i + 1 < argc)
            map_path = argv[++i];
        else if (!strcmp(argv[i], "--requests") && i + 1 < argc)
            n_req = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--expect-closed"))
            expect_closed = 1;
        else {
            fprintf(stderr, "usage: bs_m4_compare --socket PATH --map FILE [--requests N] "
                            "[--expect-closed]\n");
            return 2;
        }
    }
    if (!sock || !map_path || n_req < 1) {
        fprintf(stderr, "bs_m4_compare: --socket and --map are required, --requests >= 1\n");
        return 2;
    }
    if (gadpp_map_load(map_path, &map, err, sizeof err) != 0) {
        fprintf(stderr, "bs_m4_compare: %s\n", err);
        return 1;
    }
    memset(&pc, 0, sizeof pc);
    pc.robot_radius = 0.3;
    pc.robot_speed = 2.0;
    pc.seed = 1;
    if (bs_planner_init(&planner, &pc, &map, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "bs_m4_compare: %s\n", err);
        return 1;
    }
    if (bs_m4link_open(&link_, sock, 20.0, 60.0, err, sizeof err) != 0) {
        fprintf(stderr, "bs_m4_compare: %s\n", err);
        return 1;
    }
    bs_planner_use_m4(&planner, &link_);

    if (expect_closed) {
        gadpp_pose pose;
        bs_obstacle obs[2];
        int rc;
        int64_t t0;
        bs_m4_err e;
        /* The caller kills QEMU once the ready frame came: wait for that. */
        printf("bs_m4_compare: connected\n");
        fflush(stdout);
        (void)getchar();
        request(0, &pose, obs);
        bs_planner_draw(&planner, pose, goal, obs, 2, 1.0, 0.15);
        t0 = gadpp_mono_us();
        e = bs_m4link_plan(&link_, 0, &planner.pcfg, &planner.field, pose, goal, NULL, &m4_res, &rc,
                           err, sizeof err);
        printf("bs_m4_compare: after QEMU died: %s (%s), %.1f ms\n", bs_m4_err_name(e), err,
               (double)(gadpp_mono_us() - t0) / 1000.0);
        check(e == BS_M4_CLOSED && gadpp_mono_us() - t0 < 2000000,
              "a request to a dead QEMU fails as closed within 2 s, no hang");
        e = bs_m4link_plan(&link_, 0, &planner.pcfg, &planner.field, pose, goal, NULL, &m4_res, &rc,
                           err, sizeof err);
        check(e == BS_M4_CLOSED, "and so does the next, without trying the socket");
        return fails ? 1 : 0;
    }

    for (int i = 0; i < n_req; i++) {
        gadpp_pose pose;
        bs_obstacle obs[2];
        gadpp_planner_config c = planner.pcfg;
        int replan = i % 2 == 1, rc_host, rc_m4 = 0, ok;
        size_t need;
        bs_m4_err e;
        request(i, &pose, obs);
        if (bs_planner_draw(&planner, pose, goal, obs, 2, 1.0, 0.15) != 0) {
            check(0, "bs_planner_draw");
            continue;
        }
        c.robot_radius = (gadpp_real)(0.3 + 0.15);
        c.seed = 1u + 16u * (uint32_t)i;
        c.max_curvature = 4;
        need = gadpp_planner_workspace_size(&c, planner.field.width, planner.field.height);
        if (need == 0 || need > sizeof host_ws) {
            check(0, "host workspace");
            return 1;
        }
        rc_host = replan ? gadpp_replan(&c, &planner.field, pose, goal, have_prev ? &prev : NULL,
                                        host_ws, need, &host_res)
                         : gadpp_plan(&c, &planner.field, pose.p, goal, host_ws, need, &host_res);
        e = bs_m4link_plan(&link_, replan, &c, &planner.field, pose, goal, have_prev ? &prev : NULL,
                           &m4_res, &rc_m4, err, sizeof err);
        if (e != BS_M4_OK) {
            printf("bs_m4_compare: FAIL: request %d: %s\n", i, err);
            fails++;
            continue;
        }
        ok = rc_host == rc_m4 && same(&host_res, &m4_res);
        printf("bs_m4_compare: request %d %s rc %d n_ctrl %d length %.4f: %s; M4 %.0f instructions, "
               "%.2f ms at 168 MHz\n", i, replan ? "replan" : "plan  ", rc_host, host_res.n_ctrl,
               (double)host_res.length, ok ? "identical" : "DIFFERENT",
               link_.insns[link_.n_insns - 1], link_.insns[link_.n_insns - 1] / 168e3);
        fails += !ok;
        if (rc_host == 0) {
            prev = host_res;
            have_prev = 1;
        }
    }

    /* A corrupt frame: one payload byte flipped after encoding. */
    {
        gadpp_pose pose;
        bs_obstacle obs[2];
        int n, rc;
        bs_m4_err e;
        request(0, &pose, obs);
        bs_planner_draw(&planner, pose, goal, obs, 2, 1.0, 0.15);
        n = bs_link_encode_request(frame, sizeof frame, 999999u, 0, &planner.pcfg, &planner.field,
                                   pose, goal, NULL);
        frame[40] ^= 0x10;
        check(n > 0 && send(link_.fd, frame, (size_t)n, MSG_NOSIGNAL) == n, "sent a corrupt frame");
        e = bs_m4link_plan(&link_, 0, &planner.pcfg, &planner.field, pose, goal, NULL, &m4_res, &rc,
                           err, sizeof err);
        check(e == BS_M4_OK, "the board dropped the corrupt frame and answered the next request");
        /* Another version: refused with an error frame naming the code. */
        n = bs_link_encode_request(frame, sizeof frame, link_.seq + 1, 0, &planner.pcfg, &planner.field,
                                   pose, goal, NULL);
        frame[6] ^= 0x80; /* the version word */
        {
            uint32_t crc = bs_link_crc32(0, frame + 1, (size_t)n - 5);
            frame[n - 4] = (uint8_t)crc;
            frame[n - 3] = (uint8_t)(crc >> 8);
            frame[n - 2] = (uint8_t)(crc >> 16);
            frame[n - 1] = (uint8_t)(crc >> 24);
        }
        {
            /* Sent raw, then a request through the link, which must see the
             * error frame of the raw one first (seq + 1 is its own seq). */
            long refused = link_.by_err[BS_M4_REFUSED];
            check(send(link_.fd, frame, (size_t)n, MSG_NOSIGNAL) == n, "sent a request of another version");
            e = bs_m4link_plan(&link_, 0, &planner.pcfg, &planner.field, pose, goal, NULL, &m4_res, &rc,
                               err, sizeof err);
            printf("bs_m4_compare: %s\n", err);
            check(e == BS_M4_REFUSED && link_.by_err[BS_M4_REFUSED] == refused + 1,
                  "the board refused it with an error frame (counted as refused)");
        }
        /* A reply later than the timeout: timed out, and not taken as the
         * answer to the request after it. */
        link_.timeout_s = 0.001;
        e = bs_m4link_plan(&link_, 0, &planner.pcfg, &planner.field, pose, goal, NULL, &m4_res, &rc,
                           err, sizeof err);
        check(e == BS_M4_TIMEOUT, "a reply later than the timeout: timeout");
        link_.timeout_s = 60;
        request(3, &pose, obs);
        bs_planner_draw(&planner, pose, goal, obs, 2, 1.0, 0.15);
        {
            gadpp_planner_config c = planner.pcfg;
            c.seed = 4242u;
            e = bs_m4link_plan(&link_, 0, &c, &planner.field, pose, goal, NULL, &m4_res, &rc, err,
                               sizeof err);
            (void)gadpp_plan(&c, &planner.field, pose.p, goal, host_ws,
                             gadpp_planner_workspace_size(&c, planner.field.width, planner.field.height),
                             &host_res);
            check(e == BS_M4_OK && same(&host_res, &m4_res),
                  "the next request gets its own answer, not the late one");
        }
    }
    printf("bs_m4_compare: %d requests; M4 answered %ld, timeouts %ld, refused %ld, crc errors %ld\n",
           n_req, link_.answered, link_.by_err[BS_M4_TIMEOUT], link_.by_err[BS_M4_REFUSED],
           link_.crc_errors);
    bs_m4link_write_summary(&link_, stdout);
    printf("\n");
    return fails ? 1 : 0;
}
