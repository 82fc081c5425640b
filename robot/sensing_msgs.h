/*
 * sensing_msgs.h - the bytes of the robot's senses, judged before they are
 * believed: its lidar sweeps (scan_t, from the world) and the base
 * station's tracked movers (tracks_t, from the network).
 *
 * A tracks_t must pass, in order: the wire check (msg_wire.h) before LCM's
 * decoder; with a deployment key, the base station's MAC; a known
 * header.version; the base station as sender; the seq/boot replay window
 * (seq_window.h); finite, possible numbers in every track. An accepted
 * message replaces the picture the base station sent before, whole.
 *
 * Host C, no heap beyond LCM's decoder (freed before return). Not
 * thread-safe; one instance per robot.
 */
#ifndef ROBOT_SENSING_MSGS_H
#define ROBOT_SENSING_MSGS_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/auth.h>

#include "seq_window.h"
#include "tracker.h"

/// The base station's tracks kept at most (tracks_t beyond this are cut).
#define ROBOT_NET_MAX_TRACKS 128

/// Why a tracks_t was refused.
typedef enum robot_tracks_verdict {
    ROBOT_TRACKS_OK = 0,
    ROBOT_TRACKS_DECODE,        ///< not a well-formed tracks_t
    ROBOT_TRACKS_AUTH,          ///< MAC does not verify under the deployment key
    ROBOT_TRACKS_VERSION,       ///< header.version unknown
    ROBOT_TRACKS_SENDER,        ///< not from the base station
    ROBOT_TRACKS_REPLAY,        ///< seq not newer, or an old boot
    ROBOT_TRACKS_VALUE,         ///< a non-finite or impossible number
    ROBOT_TRACKS_N_VERDICTS
} robot_tracks_verdict;

/// Static lower-case name of a verdict; never NULL.
const char *robot_tracks_verdict_name(robot_tracks_verdict v);

typedef struct robot_net_tracks {
    const gadpp_auth_key *key;  ///< not owned; NULL: no MAC check
    robot_seq_window win;
    robot_track tracks[ROBOT_NET_MAX_TRACKS];   ///< as sighted (age 0)
    double seen[ROBOT_NET_MAX_TRACKS];          ///< each one's sighting, sim seconds
    int n;
    long counts[ROBOT_TRACKS_N_VERDICTS];
    char reason[160];           ///< why the last message was refused
} robot_net_tracks;

/// Empty picture; key may be NULL.
void robot_net_tracks_init(robot_net_tracks *a, const gadpp_auth_key *key);

/// Judges an encoded tracks_t; on OK it becomes the picture. Counted.
robot_tracks_verdict robot_net_tracks_offer(robot_net_tracks *a, const void *buf, size_t len);

/// The picture predicted to time `now` (seconds): each track moved along
/// its velocity since its sighting, its position uncertainty grown by its
/// velocity's, its age set; tracks older than max_age are left out.
/// Returns how many were written (at most cap).
int robot_net_tracks_at(const robot_net_tracks *a, double now, double max_age, robot_track *out,
                        int cap);

/// Decodes an encoded scan_t (wire check first) into *out, its ranges
/// copied into ranges[cap]. Returns 0, or -1 with why (when not NULL).
int robot_scan_from_bytes(const void *buf, size_t len, robot_scan *out, float *ranges, int cap,
                          char *why, size_t why_len);

#endif /* ROBOT_SENSING_MSGS_H */
