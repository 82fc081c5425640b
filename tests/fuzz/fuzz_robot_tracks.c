/*
 * fuzz_robot_tracks.c - the robot's acceptance of the network's tracks
 * (robot/tracks_accept.h) on hostile GADPP_TRACKS traffic: each record
 * (fuzz_records.h) is an encoded tracks_t for robot_tracks_accept_bytes
 * (selector 0) or moves the receiver's clock on (1: payload[0] tenths of a
 * second), so that the MAC budget and the freshness window are in play. A
 * fresh acceptor per input, on a 20 x 20 m field, clock from 0.
 *
 * Properties: nothing crashes or leaks (the pre-check must keep LCM's
 * decoder off truncated input), every message gets exactly one verdict and
 * a refusal a reason, an accepted picture has at most ROBOT_TRACK_MAX
 * tracks, all NET, finite, with a positive radius and sigmas >= 0, and no
 * message (boot_id, seq) is accepted twice.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "tracks_accept.h"

#include "fuzz_records.h"

static int64_t clock_us;

static int64_t fz_clock(void *ctx)
{
    (void)ctx;
    return clock_us;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static robot_tracks_accept a;
    robot_tracks_accept_config c;
    char err[256];
    fz_reader in = { data, size };
    fz_record r;
    long judged = 0;
    int n_acc = 0;
    static int64_t acc_boot[4096], acc_seq[4096];
    memset(&c, 0, sizeof c);
    c.field_x1 = 20;
    c.field_y1 = 20;
    FZ_CHECK(robot_tracks_accept_init(&a, &c, err, sizeof err) == 0, "init: %s", err);
    clock_us = 0;
    robot_tracks_accept_set_clock(&a, fz_clock, NULL);
    while (fz_next(&in, &r)) {
        if (r.sel % 2 == 1) {
            clock_us += r.len ? (int64_t)r.data[0] * 100000 : 100000;
        } else {
            robot_tracks_verdict v = robot_tracks_accept_bytes(&a, r.data, r.len);
            judged++;
            FZ_CHECK(v >= 0 && v < ROBOT_TRACKS_N_VERDICTS, "verdict %d", (int)v);
            FZ_CHECK(robot_tracks_accept_total(&a) == judged, "%ld judged, %ld counted", judged,
                     robot_tracks_accept_total(&a));
            if (v == ROBOT_TRACKS_OK) {
                int i;
                FZ_CHECK(a.n_tracks >= 0 && a.n_tracks <= ROBOT_TRACK_MAX, "accepted %d tracks",
                         a.n_tracks);
                for (i = 0; i < a.n_tracks; i++) {
                    const robot_track *t = &a.tracks[i];
                    FZ_CHECK(t->source == ROBOT_TRACK_NET && isfinite(t->x) && isfinite(t->y) &&
                             isfinite(t->vx) && isfinite(t->vy) && t->radius > 0 &&
                             t->pos_sigma >= 0 && t->vel_sigma >= 0 && isfinite(t->t),
                             "track %d accepted with (%g, %g) r %g", i, t->x, t->y, t->radius);
                }
                for (i = 0; i < n_acc; i++)
                    FZ_CHECK(acc_boot[i] != a.win.boot_id || acc_seq[i] != a.win.last_seq,
                             "boot %lld seq %lld accepted twice", (long long)a.win.boot_id,
                             (long long)a.win.last_seq);
                if (n_acc < 4096) {
                    acc_boot[n_acc] = a.win.boot_id;
                    acc_seq[n_acc++] = a.win.last_seq;
                }
            } else {
                FZ_CHECK(a.reason[0] != '\0', "verdict %s without a reason",
                         robot_tracks_verdict_name(v));
            }
        }
    }
    return 0;
}
