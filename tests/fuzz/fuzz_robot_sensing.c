/*
 * fuzz_robot_sensing.c - the robot's senses on hostile bytes: each record
 * (fuzz_records.h) is an encoded scan_t for the lidar tracker (selector 0),
 * an encoded tracks_t from "the base station" (1), or a clock tick (2:
 * payload[0] tenths of a second), against a fresh tracker over a map with
 * one wall, and a fresh network picture without a key.
 *
 * Properties: nothing crashes or leaks (the wire check keeps LCM's decoder
 * off truncated input); a refused sweep changes nothing; every track the
 * tracker or the network picture hands the safety rule is finite, with a
 * non-negative extent, sigmas and age; the tracker never holds more than
 * ROBOT_TRACKER_MAX_TRACKS; no tracks_t (boot, seq) is accepted twice.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "sensing_msgs.h"
#include "tracker.h"

#include "fuzz_records.h"

static double wall_ray(void *ctx, double x0, double y0, double x1, double y1)
{
    (void)ctx;
    (void)y0;
    (void)y1;
    if ((x0 - 20.0) * (x1 - 20.0) > 0 || x0 == x1)
        return 1.0;
    return (20.0 - x0) / (x1 - x0);
}

static void check_tracks(const robot_track *t, int n, const char *who)
{
    int i;
    for (i = 0; i < n; i++)
        FZ_CHECK(isfinite(t[i].x) && isfinite(t[i].y) && isfinite(t[i].vx) && isfinite(t[i].vy) &&
                     t[i].radius >= 0 && t[i].pos_sigma >= 0 && t[i].vel_sigma >= 0 &&
                     t[i].age >= 0,
                 "%s track %d: (%g, %g) v (%g, %g) r %g sigma %g/%g age %g", who, i, t[i].x,
                 t[i].y, t[i].vx, t[i].vy, t[i].radius, t[i].pos_sigma, t[i].vel_sigma, t[i].age);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static robot_tracker tr;
    static robot_net_tracks net;
    static float ranges[ROBOT_TRACKER_MAX_BEAMS];
    static robot_track out[ROBOT_NET_MAX_TRACKS];
    static int64_t acc_boot[4096], acc_seq[4096];
    char err[200];
    fz_reader in = {data, size};
    fz_record r;
    double now = 0;
    int n_acc = 0, n, i;
    FZ_CHECK(robot_tracker_init(&tr, NULL, wall_ray, NULL, err, sizeof err) == 0, "init: %s", err);
    robot_net_tracks_init(&net, NULL);
    while (fz_next(&in, &r)) {
        int sel = r.sel % 3;
        if (sel == 0) {
            robot_scan s;
            long scans = tr.scans;
            if (robot_scan_from_bytes(r.data, r.len, &s, ranges, ROBOT_TRACKER_MAX_BEAMS, err,
                                      sizeof err) == 0) {
                int k = robot_tracker_update(&tr, &s);
                FZ_CHECK(k < 0 ? tr.scans == scans : tr.scans == scans + 1,
                         "a sweep was %s but scans went %ld -> %ld", k < 0 ? "refused" : "taken",
                         scans, tr.scans);
                if (k >= 0 && s.t > now)
                    now = s.t;
            }
            FZ_CHECK(tr.n_tracks >= 0 && tr.n_tracks <= ROBOT_TRACKER_MAX_TRACKS, "%d tracks",
                     tr.n_tracks);
        } else if (sel == 1) {
            robot_tracks_verdict v = robot_net_tracks_offer(&net, r.data, r.len);
            if (v == ROBOT_TRACKS_OK) {
                int64_t boot = fz_be64(r.data + 30), seq = fz_be64(r.data + 14);
                for (i = 0; i < n_acc; i++)
                    FZ_CHECK(acc_boot[i] != boot || acc_seq[i] != seq,
                             "tracks boot %lld seq %lld accepted twice", (long long)boot,
                             (long long)seq);
                if (n_acc < 4096) {
                    acc_boot[n_acc] = boot;
                    acc_seq[n_acc++] = seq;
                }
            }
        } else if (r.len >= 1) {
            now += r.data[0] / 10.0;
        }
        n = robot_tracker_tracks(&tr, now, out, ROBOT_NET_MAX_TRACKS);
        check_tracks(out, n, "lidar");
        n = robot_net_tracks_at(&net, now, 3.0, out, ROBOT_NET_MAX_TRACKS);
        check_tracks(out, n, "network");
    }
    return 0;
}
