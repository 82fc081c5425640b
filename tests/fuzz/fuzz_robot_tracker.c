/*
 * fuzz_robot_tracker.c - the robot's lidar tracker (robot/tracker.h) on
 * hostile sweeps. Each record (fuzz_records.h) is one sweep: selector 0 an
 * encoded scan_t through robot_scan_from_bytes (the wire pre-check, then
 * LCM's decoder; robot/scan_wire.h), selector 1 a compact sweep the fuzzer
 * can shape easily (int16 x, y in centimetres, then one byte a beam: range
 * in 5 cm steps, 0 none; 0.1 s after the last; angle step 2 pi / beams).
 * A fresh tracker per input, with a 20 x 20 m map holding one box.
 *
 * Properties: nothing crashes or leaks; every sweep the decoder passes gets
 * exactly one verdict, counted once (taken or dropped by its fault); a
 * dropped sweep changes no track; the tracks reported are at most
 * ROBOT_TRACK_MAX, finite, with a positive extent and non-negative sigmas,
 * distinct positive ids, source ROBOT_TRACK_SCAN, and a time no later than
 * the last sweep taken.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "scan_wire.h"
#include "tracker.h"

#include "fuzz_records.h"

#define FZ_PI 3.14159265358979323846

static robot_tracker tk;
static robot_scan sc;
static uint8_t cells[200 * 200];
static gadpp_field field;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader in = { data, size };
    fz_record r;
    char err[256];
    gadpp_vec2 o = { 0, 0 }, box[4] = { { 12, 12 }, { 14, 12 }, { 14, 15 }, { 12, 15 } };
    long offered = 0;
    double t = 0;
    static robot_track before[ROBOT_TRACK_MAX], after[ROBOT_TRACK_MAX];
    memset(cells, 0, sizeof cells);
    FZ_CHECK(gadpp_field_init(&field, cells, sizeof cells, 200, 200, 0.1f, o) == 0, "field");
    FZ_CHECK(gadpp_field_fill_polygon(&field, box, 4, GADPP_CELL_STATIC) > 0, "box");
    FZ_CHECK(robot_tracker_init(&tk, NULL, err, sizeof err) == 0, "init: %s", err);
    FZ_CHECK(robot_tracker_set_map(&tk, &field, err, sizeof err) == 0, "map: %s", err);
    while (fz_next(&in, &r)) {
        robot_scan_fault f;
        int nb, na, i, j;
        if (r.sel % 2 == 0) {
            if (robot_scan_from_bytes(r.data, r.len, &sc, err, sizeof err) != 0) {
                FZ_CHECK(err[0] != '\0', "refused without a reason");
                continue;
            }
        } else {
            if (r.len < 5)
                continue;
            t += 0.1;
            sc.t = t;
            sc.x = (int16_t)(r.data[0] | r.data[1] << 8) / 100.0;
            sc.y = (int16_t)(r.data[2] | r.data[3] << 8) / 100.0;
            sc.heading = 0;
            sc.n_ranges = (int)(r.len - 4) < ROBOT_SCAN_MAX_BEAMS ? (int)(r.len - 4) : ROBOT_SCAN_MAX_BEAMS;
            sc.angle_min = -FZ_PI;
            sc.angle_step = 2 * FZ_PI / sc.n_ranges;
            sc.range_max = 12.75;
            for (i = 0; i < sc.n_ranges; i++)
                sc.ranges[i] = 0.05f * r.data[4 + i];
        }
        nb = robot_tracker_tracks(&tk, before, ROBOT_TRACK_MAX);
        f = robot_tracker_update(&tk, &sc);
        offered++;
        FZ_CHECK(f >= 0 && f < ROBOT_SCAN_N_FAULTS, "fault %d", (int)f);
        FZ_CHECK(tk.n_scans + robot_tracker_dropped(&tk) == offered, "%ld taken + %ld dropped of %ld",
                 tk.n_scans, robot_tracker_dropped(&tk), offered);
        na = robot_tracker_tracks(&tk, after, ROBOT_TRACK_MAX);
        FZ_CHECK(na >= 0 && na <= ROBOT_TRACK_MAX, "%d tracks", na);
        if (f != ROBOT_SCAN_OK) {
            FZ_CHECK(tk.reason[0] != '\0', "fault %s without a reason", robot_scan_fault_name(f));
            FZ_CHECK(na == nb && memcmp(before, after, sizeof before[0] * (size_t)na) == 0,
                     "a dropped sweep (%s) changed the tracks", robot_scan_fault_name(f));
            continue;
        }
        for (i = 0; i < na; i++) {
            const robot_track *k = &after[i];
            FZ_CHECK(isfinite(k->x) && isfinite(k->y) && isfinite(k->vx) && isfinite(k->vy) &&
                     isfinite(k->t) && isfinite(k->pos_sigma) && isfinite(k->vel_sigma),
                     "track %d not finite", k->id);
            FZ_CHECK(k->radius > 0 && isfinite(k->radius), "track %d radius %g", k->id, k->radius);
            FZ_CHECK(k->pos_sigma >= 0 && k->vel_sigma >= 0, "track %d sigmas %g %g", k->id,
                     k->pos_sigma, k->vel_sigma);
            FZ_CHECK(k->id > 0 && k->source == ROBOT_TRACK_SCAN, "track id %d source %d", k->id,
                     k->source);
            FZ_CHECK(k->t <= tk.last_t, "track %d at %g after the last sweep %g", k->id, k->t,
                     tk.last_t);
            for (j = 0; j < i; j++)
                FZ_CHECK(after[j].id != k->id, "id %d twice", k->id);
        }
    }
    return 0;
}
