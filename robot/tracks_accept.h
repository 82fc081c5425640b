/*
 * tracks_accept.h - which tracks_t messages (GADPP_TRACKS: the base
 * station's tracked movers, from alerts only) the robot believes, and the
 * robot_track they become (source ROBOT_TRACK_NET).
 *
 * The same defences as paths (path_accept.h, SECURITY.md), in order:
 *  1. the bytes are one well-formed tracks_t (gadpp_msgs/msg_wire.h: type
 *     hash, every count in range, exact length) before LCM's decoder runs;
 *  1r. with a clock, the sender's MAC budget (gadpp/ratelimit.h): over
 *      ROBOT_TRACKS_MAC_PER_S a second (as many in a burst) a message is
 *      dropped as "flood" before its MAC is computed;
 *  1a. with a key (K_path: the base station signs tracks like paths), the
 *      MAC, before anything in the bytes is believed;
 *  1f. with a clock, the header's utime (now authentic) within
 *      ROBOT_TRACKS_FRESH_S of the clock either way ("clock");
 *  2. header.version known, sender the base station;
 *  3. header.seq newer than the last of that sender's boot_id (a boot id
 *     never seen before is a restart, believed only when its utime is not
 *     older than the newest message of the current boot; else "replay");
 *  4. at most ROBOT_TRACK_MAX tracks, each with finite fields, a radius in
 *     (0, 100] m, sigmas in [0, 100], a speed of at most 100 m/s, a centre
 *     inside the field grown by 100 m, and a sighting no later than the
 *     message's utime plus ROBOT_TRACKS_FRESH_S ("content").
 * A message that fails 4 still consumes its seq (a replay of it is a
 * replay). An accepted message replaces the picture: it is the base
 * station's whole world model (tracks_t is a snapshot).
 *
 * Host C, no heap. Not thread-safe; one instance per robot.
 */
#ifndef ROBOT_TRACKS_ACCEPT_H
#define ROBOT_TRACKS_ACCEPT_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/auth.h>
#include <gadpp/ratelimit.h>

#include "gadpp_tracks_t.h"

#include "boot_window.h"
#include "path_accept.h" /* robot_clock_fn */
#include "track.h"

typedef enum robot_tracks_verdict {
    ROBOT_TRACKS_OK = 0,
    ROBOT_TRACKS_DECODE,    ///< not a well-formed tracks_t
    ROBOT_TRACKS_VERSION,   ///< header.version unknown
    ROBOT_TRACKS_SENDER,    ///< not from the base station
    ROBOT_TRACKS_REPLAY,    ///< header.seq not newer, or an older boot
    ROBOT_TRACKS_AUTH,      ///< MAC does not verify under K_path
    ROBOT_TRACKS_FLOOD,     ///< over its sender's MAC budget (before the MAC)
    ROBOT_TRACKS_CLOCK,     ///< header.utime too far from the robot's clock
    ROBOT_TRACKS_CONTENT,   ///< too many tracks, or one out of range / not finite
    ROBOT_TRACKS_N_VERDICTS
} robot_tracks_verdict;

/// The sender's MAC budget, messages a second of the accept clock (and
/// burst): the base station sends at most 10 a second (bs_node.h,
/// BS_TRACKS_MIN_S), and the budget is 250 times that, as for paths.
#define ROBOT_TRACKS_MAC_PER_S 2500
/// The freshness window on the header, seconds of simulation time either way.
#define ROBOT_TRACKS_FRESH_S 10.0
/// Net tracks older than this (since their last sighting, simulation
/// seconds) are no longer given to the safety rule: the base station's own
/// world model drops a track without news after 6 s (basestation/world.h).
#define ROBOT_NET_TRACK_MAX_AGE_S 6.0

/// A zero field means the default in brackets.
typedef struct robot_tracks_accept_config {
    double field_x0, field_y0;  ///< lower corner of the field, metres
    double field_x1, field_y1;  ///< upper corner; x1 > x0 and y1 > y0 required
    int32_t sender;             ///< accepted sender id [GADPP_SENDER_BASESTATION]
    gadpp_keyring *keys;        ///< the robot's keys (K_path, in every epoch of a rotation),
                                ///< not owned [NULL: no MAC check]
} robot_tracks_accept_config;

typedef struct robot_tracks_accept {
    robot_tracks_accept_config cfg;
    robot_clock_fn clock;       ///< optional (NULL: no budget, no freshness window)
    void *clock_ctx;
    gadpp_ratelimit rate;
    gadpp_rate_bucket rate_slots[ROBOT_PATH_RATE_SENDERS];
    robot_boot_window win;      ///< the base station's replay window (boot_window.h)
    long counts[ROBOT_TRACKS_N_VERDICTS];   ///< messages per verdict
    char reason[200];           ///< why the last message was refused ("" when accepted)
    /* the accepted picture, valid until the next accepted message */
    robot_track tracks[ROBOT_TRACK_MAX];
    int n_tracks;
    double msg_t;               ///< header utime of the accepted picture, seconds
} robot_tracks_accept;

/// Initialises; returns 0, or -1 with the bad field named in err.
int robot_tracks_accept_init(robot_tracks_accept *a, const robot_tracks_accept_config *cfg,
                             char *err, size_t errlen);

/// Gives the receiver's clock (simulation microseconds), which turns the
/// budget and the freshness window on.
void robot_tracks_accept_set_clock(robot_tracks_accept *a, robot_clock_fn clock, void *ctx);

/// Judges an encoded tracks_t of `len` bytes; counts the verdict. On
/// ROBOT_TRACKS_OK a->tracks[0..n_tracks-1] hold the new picture (source
/// NET, t the sighting's simulation seconds); otherwise the picture is
/// unchanged and a->reason says why.
robot_tracks_verdict robot_tracks_accept_bytes(robot_tracks_accept *a, const void *buf,
                                               size_t len);

/// Total messages judged, and total refused.
long robot_tracks_accept_total(const robot_tracks_accept *a);
long robot_tracks_accept_rejected(const robot_tracks_accept *a);

/// Static lower-case name of a verdict ("ok", "decode", ...); never NULL.
const char *robot_tracks_verdict_name(robot_tracks_verdict v);

#endif /* ROBOT_TRACKS_ACCEPT_H */
