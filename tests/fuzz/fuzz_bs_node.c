/*
 * fuzz_bs_node.c - the base station's receiving side: each record
 * (fuzz_records.h) is an LCM payload for bs_node_on_alert (selector 0),
 * bs_node_on_robot (1) or bs_node_on_heartbeat (2), or a decision step
 * bs_node_step (3, at most a few per input since each may run the
 * planner). The node is built afresh for every input on a 20 x 20 m map
 * with one wall, nodes 5 and 6 known, and a small planner budget.
 *
 * Properties: nothing crashes or leaks (the generated decoder's leak on
 * truncated input must be kept away by bs_msgs_alert_wire_ok, that is
 * gadpp_msg_wire_ok of gadpp_msgs/msg_wire.h), every
 * message is either used or counted as dropped, no message (channel,
 * sender, boot_id, seq) is used twice whatever came between, and every
 * path published is finite and encodes.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "bs_node.h"
#include "gadpp_path_t.h"

#include "fuzz_records.h"

static bs_node N;
static gadpp_map M;
static gadpp_map_polygon POLY;
static gadpp_map_point WALL[4] = { { 9, 0 }, { 11, 0 }, { 11, 12 }, { 9, 12 } };
static uint8_t wire[1 << 18];
static long published;

/* The header of every used message (offsets in gadpp/auth.h). */
typedef struct used_msg {
    int sel;
    int32_t sender;
    int64_t seq, boot;
} used_msg;
static used_msg used_log[4096];

static int capture(void *ctx, const gadpp_path_t *p)
{
    int i;
    (void)ctx;
    FZ_CHECK(p->n_points >= 2, "published a path of %d points", p->n_points);
    for (i = 0; i < p->n_points; i++)
        FZ_CHECK(isfinite(p->point_x[i]) && isfinite(p->point_y[i]), "point %d not finite", i);
    FZ_CHECK(gadpp_path_t_encode(wire, 0, sizeof wire, p) > 0, "path does not encode");
    published++;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const int nodes[2] = { 5, 6 };
    bs_node_config c;
    char err[256];
    fz_reader in = { data, size };
    fz_record r;
    long handled = 0, used = 0;
    int64_t now = 1000000;
    int steps = 0;

    memset(&M, 0, sizeof M);
    snprintf(M.name, sizeof M.name, "fuzz");
    M.width = M.height = 20;
    M.resolution = 0.25;
    POLY.n = 4;
    POLY.pts = WALL;
    M.n_polygons = 1;
    M.polygons = &POLY;
    memset(&c, 0, sizeof c);
    c.map = &M;
    c.goal_x = 18;
    c.goal_y = 2;
    c.robot_radius = 0.4;
    c.robot_speed = 1.5;
    c.node_ids = nodes;
    c.n_nodes = 2;
    c.seed = 7;
    c.max_evaluations = 300;
    FZ_CHECK(bs_node_init(&N, &c, capture, NULL, err, sizeof err) == 0, "init: %s", err);
    while (fz_next(&in, &r)) {
        int sel = r.sel % 4, rc = 0;
        now += 50000;
        if (sel == 3) {
            if (steps++ < 3)
                (void)bs_node_step(&N, now);
            continue;
        }
        if (sel == 0)
            rc = bs_node_on_alert(&N, r.data, (int)r.len, now, now);
        else if (sel == 1)
            rc = bs_node_on_robot(&N, r.data, (int)r.len, now);
        else
            rc = bs_node_on_heartbeat(&N, r.data, (int)r.len, now);
        FZ_CHECK(rc == 0 || rc == 1, "handler returned %d", rc);
        handled++;
        used += rc == 0;
        if (rc == 0 && r.len >= 38) {
            used_msg u;
            long i;
            u.sel = sel;
            u.sender = (int32_t)((uint32_t)r.data[10] << 24 | (uint32_t)r.data[11] << 16 |
                                 (uint32_t)r.data[12] << 8 | r.data[13]);
            u.seq = fz_be64(r.data + 14);
            u.boot = fz_be64(r.data + 30);
            for (i = 0; i < used - 1 && i < 4096; i++)
                FZ_CHECK(used_log[i].sel != u.sel || used_log[i].sender != u.sender ||
                         used_log[i].seq != u.seq || used_log[i].boot != u.boot,
                         "channel %d sender %d boot %lld seq %lld used twice", sel, (int)u.sender,
                         (long long)u.boot, (long long)u.seq);
            if (used - 1 < 4096)
                used_log[used - 1] = u;
        }
        FZ_CHECK(N.msgs.accepted + bs_msgs_total_dropped(&N.msgs) == handled,
                 "%ld handled, %ld accepted + %ld dropped", handled, N.msgs.accepted,
                 bs_msgs_total_dropped(&N.msgs));
    }
    FZ_CHECK(used == N.msgs.accepted, "%ld used, %ld accepted", used, N.msgs.accepted);
    bs_node_free(&N);
    return 0;
}
