/*
 * fuzz_robot_accept.c - the robot's path rules (robot/path_accept.h) on
 * hostile GADPP_PATH traffic: each record (fuzz_records.h) is an encoded
 * path_t for robot_accept_bytes (selector 0), moves the robot (1: int16
 * x, y in centimetres) or sets what the travel hook answers (2: payload[0]
 * decimetres driven since the state the path was planned from, 255:
 * unknown seq). A fresh acceptor per input, on a 20 x 20 m field.
 *
 * Properties: nothing crashes or leaks (the pre-check must keep LCM's
 * decoder off truncated input), every message gets exactly one verdict,
 * an accepted path has 2..ROBOT_PATH_MAX_POINTS finite points inside the
 * field, plan ids increase within a base-station boot, and no message
 * (boot_id, seq) is accepted twice: a replay stays a replay, whatever
 * came between (the MAC cannot help there, a replayed message is genuine).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "controller.h"
#include "path_accept.h"

#include "fuzz_records.h"

static double travel_m;

static double travel(void *ctx, int64_t seq)
{
    (void)ctx; (void)seq;
    return travel_m;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    robot_accept a;
    robot_accept_config c;
    char err[256];
    fz_reader in = { data, size };
    fz_record r;
    double rx = 2, ry = 2;
    long judged = 0;
    int64_t last_plan = INT64_MIN, last_boot = 0;
    int have_last = 0, n_acc = 0;
    static int64_t acc_boot[4096], acc_seq[4096];
    memset(&c, 0, sizeof c);
    c.field_x1 = 20;
    c.field_y1 = 20;
    FZ_CHECK(robot_accept_init(&a, &c, err, sizeof err) == 0, "init: %s", err);
    a.travel = travel;
    travel_m = -1;
    while (fz_next(&in, &r)) {
        int sel = r.sel % 3;
        if (sel == 1) {
            if (r.len >= 4) {
                rx = (int16_t)(r.data[0] | r.data[1] << 8) / 100.0;
                ry = (int16_t)(r.data[2] | r.data[3] << 8) / 100.0;
            }
        } else if (sel == 2) {
            travel_m = r.len && r.data[0] != 255 ? r.data[0] / 10.0 : -1;
        } else {
            robot_path_verdict v = robot_accept_bytes(&a, r.data, r.len, rx, ry);
            judged++;
            FZ_CHECK(v >= 0 && v < ROBOT_PATH_N_VERDICTS, "verdict %d", (int)v);
            FZ_CHECK(robot_accept_total(&a) == judged, "%ld judged, %ld counted", judged,
                     robot_accept_total(&a));
            if (v == ROBOT_PATH_OK) {
                int i;
                FZ_CHECK(a.n >= 2 && a.n <= ROBOT_PATH_MAX_POINTS, "accepted %d points", a.n);
                /* path_accept allows rounding slack at the border (1e-6 m);
                 * a millimetre is far beyond it and far below anything real. */
                for (i = 0; i < a.n; i++)
                    FZ_CHECK(isfinite(a.x[i]) && isfinite(a.y[i]) && a.x[i] >= -1e-3 &&
                             a.x[i] <= 20 + 1e-3 && a.y[i] >= -1e-3 && a.y[i] <= 20 + 1e-3,
                             "point %d (%g, %g)", i, a.x[i], a.y[i]);
                /* Within one base-station boot, plans only move forward. */
                FZ_CHECK(!have_last || a.win.boot_id != last_boot || a.plan_id > last_plan,
                         "plan %lld accepted after %lld", (long long)a.plan_id, (long long)last_plan);
                last_plan = a.plan_id;
                last_boot = a.win.boot_id;
                have_last = 1;
                for (i = 0; i < n_acc; i++)
                    FZ_CHECK(acc_boot[i] != a.win.boot_id || acc_seq[i] != a.msg_seq,
                             "boot %lld seq %lld accepted twice", (long long)a.win.boot_id,
                             (long long)a.msg_seq);
                if (n_acc < 4096) {
                    acc_boot[n_acc] = a.win.boot_id;
                    acc_seq[n_acc++] = a.msg_seq;
                }
            } else {
                FZ_CHECK(a.reason[0] != '\0', "verdict %s without a reason", robot_path_verdict_name(v));
            }
        }
    }
    robot_accept_free(&a);
    return 0;
}
