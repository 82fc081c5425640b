/*
 * track.h - what a cluster head does with its members' reports: merge the
 * detections of one sensing instant (several nodes see the same obstacle),
 * associate them with tracks, and turn changes into events.
 *
 * A window collects the detections of one sensing instant from every node
 * of the cluster; fw_tracker_flush then
 *  1. de-duplicates: detections closer than `gate` to a group's centroid join
 *     it (greedy, in arrival order); a group's position is the mean of its
 *     members, so k nodes seeing one obstacle cut the noise by sqrt(k);
 *  2. associates groups with tracks, closest pair first, within `gate` of
 *     where each track should be by now (live tracks coast at their
 *     estimated velocity, for at most lost_timeout):
 *     a live track that is matched is refreshed, and gives MOVED when its
 *     estimate is more than `move_threshold` from the position last alerted;
 *     an unmatched group that falls on a lost track gives REAPPEARED, any
 *     other gives APPEARED with a new track id;
 *  3. times out: a live track unmatched for `lost_timeout_us` gives
 *     DISAPPEARED and is kept, lost, so that it can reappear; lost tracks are
 *     recycled oldest first when a new track needs the slot.
 * Track ids are cluster * FW_TRACK_ID_STRIDE + n, unique across the field.
 *
 * Every node of a cluster runs a tracker on the same reports (the members
 * in shadow, discarding the events), so a member that takes over as head
 * already knows the tracks. No heap; a fw_tracker may be static.
 * Not reentrant per instance; distinct instances are independent.
 */
#ifndef FW_TRACK_H
#define FW_TRACK_H

#include <stdint.h>
#include <gadpp/real.h>

#ifndef FW_TRACK_MAX
#define FW_TRACK_MAX 32         ///< tracks per cluster, live and lost
#endif
#ifndef FW_WINDOW_MAX
#define FW_WINDOW_MAX 256       ///< detections per sensing instant, whole cluster
#endif
#define FW_TRACK_ID_STRIDE 100000

typedef enum fw_event_kind {    /* = gadpp_track_event_t kinds */
    FW_EV_APPEARED = 0,
    FW_EV_MOVED = 1,
    FW_EV_DISAPPEARED = 2,
    FW_EV_REAPPEARED = 3,
    FW_EV_PRESENT = 4
} fw_event_kind;

typedef struct fw_event {
    int8_t kind;                ///< fw_event_kind
    int32_t track_id;
    gadpp_real x, y;            ///< estimate, metres (last known for DISAPPEARED)
    gadpp_real vx, vy;          ///< m/s
    gadpp_real radius;          ///< metres
    int64_t last_seen_us;
} fw_event;

typedef enum fw_track_state { FW_TRACK_FREE = 0, FW_TRACK_LIVE = 1, FW_TRACK_LOST = 2 } fw_track_state;

typedef struct fw_track {
    int32_t id;
    int8_t state;               ///< fw_track_state
    gadpp_real x, y;            ///< current estimate
    gadpp_real rx, ry;          ///< position in the last alert about it
    gadpp_real vx, vy;
    gadpp_real radius;
    int64_t last_seen_us;
} fw_track;

typedef struct fw_tracker_config {
    gadpp_real gate;            ///< metres, > 0
    gadpp_real move_threshold;  ///< metres, > 0
    int64_t lost_timeout_us;    ///< > 0
} fw_tracker_config;

typedef struct fw_detection {
    gadpp_real x, y, radius;
} fw_detection;

typedef struct fw_tracker {
    fw_tracker_config cfg;
    int32_t cluster;
    int32_t next_n;             ///< next local track number
    fw_track tracks[FW_TRACK_MAX];
    int n_window;
    fw_detection window[FW_WINDOW_MAX];
    fw_detection groups[FW_WINDOW_MAX];   /* flush scratch, kept here: no big stack frames */
    int16_t group_n[FW_WINDOW_MAX];
    int16_t group_track[FW_WINDOW_MAX];
    uint32_t window_full;       ///< detections dropped: window at capacity
    uint32_t tracks_full;       ///< new obstacles dropped: every slot live
} fw_tracker;

/// Initialises an empty tracker for `cluster`. Returns 0, or GADPP_ERR_INVAL
/// when a config value is not finite and positive or cluster < 0.
int fw_tracker_init(fw_tracker *t, const fw_tracker_config *cfg, int32_t cluster);

/// Adds one detection to the current window. Returns 0, GADPP_ERR_INVAL for
/// a non-finite or negative value, GADPP_ERR_NOSPC when the window is full
/// (counted in window_full).
int fw_tracker_add(fw_tracker *t, gadpp_real x, gadpp_real y, gadpp_real radius);

/// Processes the window at time `now_us` (see the file comment) and empties
/// it. Writes at most `max` events to out; returns how many. Never more
/// than FW_TRACK_MAX events arise in one flush.
int fw_tracker_flush(fw_tracker *t, int64_t now_us, fw_event *out, int max);

/// Writes one PRESENT event per live track to out (at most max); returns
/// how many.
int fw_tracker_snapshot(const fw_tracker *t, fw_event *out, int max);

/// Number of live tracks.
int fw_tracker_live(const fw_tracker *t);

#endif /* FW_TRACK_H */
