/*
 * path_accept.h - which path_t messages the robot follows.
 *
 * The rules of msgs/gadpp.lcm and the robot's own sanity checks, in order:
 *  1. the bytes are a path_t: type hash, every count in range, exact length
 *     (checked before LCM's decoder runs, because that decoder mallocs the
 *     counts it reads and leaks on a truncated buffer);
 *  1r. with a clock (robot_accept_set_clock), the sender's MAC budget
 *      (gadpp/ratelimit.h): over ROBOT_PATH_MAC_PER_S a second of the
 *      clock (as many in a burst), a path is dropped as "flood" before its
 *      MAC is computed (SECURITY.md, threat 5). The base station sends
 *      about 2 a second; the budget is 250 times that, so that a flood of
 *      forgeries in its name at 100x is still checked one by one and
 *      cannot silence it, while a larger flood costs no MACs beyond the
 *      budget (500 MACs a second of simulation time at most);
 *  1a. with the robot's keys (cfg.keys), the bytes carry the base station's
 *     MAC (gadpp/auth.h) under K_path, checked before anything in them is
 *     believed; during a key rotation under either epoch's K_path
 *     (gadpp_host/keyring.h), judged at the clock's time when there is one;
 *  1f. with a clock, the header's utime (now authentic) within
 *      ROBOT_PATH_FRESH_S of the clock, either way ("clock"): the base
 *      station stamps its paths with the shared simulation clock, so a path
 *      recorded before the robot restarted, which a restarted robot has no
 *      seq window to refuse, is refused as old (SECURITY.md, threat 4);
 *  2. header.version is known and the sender is the base station;
 *  3. header.seq is newer than the last one from that sender's boot_id (a
 *     new boot_id resets seq and plan tracking: the base station restarted,
 *     which is believed only for a boot_id not seen before whose utime is
 *     not older than the newest message of the current boot; else it is a
 *     late or replayed message of an earlier boot, refused as a replay);
 *  4. plan_id is newer than the last plan accepted (equal = a duplicate);
 *  5. the polyline has 2..ROBOT_PATH_MAX_POINTS finite points (when it has
 *     none, the control points are flattened with the core's
 *     gadpp_curve_flatten_to instead), all inside the field;
 *  6. it passes within start_tol of the robot in its first start_window
 *     metres, plus however far the robot has driven since the state the
 *     path was planned from (based_on_robot_seq, when the travel hook
 *     knows it): a path planned from somewhere else is not this robot's.
 * A message that fails 3 or later still consumes its seq, so a replay of
 * it is caught as a replay.
 *
 * Host C, heap for the polyline buffer (grown at init only). Not
 * thread-safe; one instance per robot.
 */
#ifndef ROBOT_PATH_ACCEPT_H
#define ROBOT_PATH_ACCEPT_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/auth.h>
#include <gadpp/ratelimit.h>
#include <gadpp_host/keyring.h>

#include "gadpp_path_t.h"

#include "boot_window.h"

typedef enum robot_path_verdict {
    ROBOT_PATH_OK = 0,
    ROBOT_PATH_DECODE,      ///< not a well-formed path_t
    ROBOT_PATH_VERSION,     ///< header.version unknown
    ROBOT_PATH_SENDER,      ///< not from the base station
    ROBOT_PATH_REPLAY,      ///< header.seq not newer (duplicate or replay)
    ROBOT_PATH_STALE,       ///< plan_id older than the plan in use
    ROBOT_PATH_DUPLICATE,   ///< plan_id equal to the plan in use
    ROBOT_PATH_SHAPE,       ///< fewer than 2 points, too many, or bad control points
    ROBOT_PATH_NONFINITE,   ///< NaN or infinity in the points
    ROBOT_PATH_FIELD,       ///< a point outside the field
    ROBOT_PATH_FAR,         ///< does not start near the robot
    ROBOT_PATH_AUTH,        ///< MAC does not verify under the deployment key
    ROBOT_PATH_FLOOD,       ///< over its sender's MAC budget (before the MAC)
    ROBOT_PATH_CLOCK,       ///< header.utime too far from the robot's clock (a recording)
    ROBOT_PATH_N_VERDICTS
} robot_path_verdict;

/// A zero field means the default in brackets.
typedef struct robot_accept_config {
    double field_x0, field_y0;  ///< lower corner of the field, metres
    double field_x1, field_y1;  ///< upper corner; x1 > x0 and y1 > y0 required
    double start_tol;           ///< metres [2.5]: a robot manoeuvring around a mover drifts off the line it was planned on
    double start_window;        ///< metres [4.0]
    double flatten_tol;         ///< metres, for control-point-only paths [0.01]
    int32_t sender;             ///< accepted sender id [GADPP_SENDER_BASESTATION]
    gadpp_keyring *keys;        ///< the robot's keys (K_path), not owned [NULL: no MAC check]
} robot_accept_config;

/// How far the robot has driven since it published robot_state seq `seq`,
/// metres, or a negative value when it does not know that seq.
typedef double (*robot_travel_fn)(void *ctx, int64_t seq);

/// The sender's MAC budget, paths a second of the accept clock (and burst).
#define ROBOT_PATH_MAC_PER_S 500
/// The freshness window, seconds of simulation time either way: wide
/// enough for a loaded machine's delivery at speed-up 3 (a second of wall
/// time is 3 s), far below the time a restart takes to matter.
#define ROBOT_PATH_FRESH_S 10.0
/// Senders with a budget of their own (more share one).
#define ROBOT_PATH_RATE_SENDERS 16

/// The receiver's clock, microseconds.
typedef int64_t (*robot_clock_fn)(void *ctx);

typedef struct robot_accept {
    robot_accept_config cfg;
    robot_travel_fn travel;     ///< optional (NULL: the window is start_window)
    void *travel_ctx;
    robot_clock_fn clock;       ///< optional (NULL: no rate limit)
    void *clock_ctx;
    gadpp_ratelimit rate;
    gadpp_rate_bucket rate_slots[ROBOT_PATH_RATE_SENDERS];
    double window;              ///< the window the last accepted path was judged with, metres
    robot_boot_window win;      ///< the base station's replay window (boot_window.h)
    int64_t last_plan;
    int have_plan;
    long counts[ROBOT_PATH_N_VERDICTS];  ///< messages per verdict
    char reason[200];       ///< why the last message was rejected ("" when accepted)
    int64_t msg_seq, msg_plan;  ///< of the last message judged, -1 when it did not decode
    /* the accepted polyline, valid until the next call */
    int n;
    double *x, *y;
    int64_t plan_id;
    void *scratch;          ///< flattening buffers (gadpp_vec2[2 * ROBOT_PATH_MAX_POINTS])
} robot_accept;

/// Initialises; returns 0, or -1 with the bad field named in err.
int robot_accept_init(robot_accept *a, const robot_accept_config *cfg, char *err, size_t errlen);

/// Frees the buffers. NULL-safe.
void robot_accept_free(robot_accept *a);

/// Gives the receiver's clock (simulation microseconds, the base station's
/// clock), which turns the rate limit and the freshness window on.
void robot_accept_set_clock(robot_accept *a, robot_clock_fn clock, void *ctx);

/// Judges an encoded path_t of `len` bytes with the robot at (rx, ry).
/// On ROBOT_PATH_OK the polyline is in a->x/y[0..n-1] and the plan in
/// a->plan_id; otherwise a->reason says why. Counts the verdict.
robot_path_verdict robot_accept_bytes(robot_accept *a, const void *buf, size_t len,
                                      double rx, double ry);

/// The same for an already decoded message (rules 2-6).
robot_path_verdict robot_accept_msg(robot_accept *a, const gadpp_path_t *m,
                                    double rx, double ry);

/// Total messages judged, and total rejected.
long robot_accept_total(const robot_accept *a);
long robot_accept_rejected(const robot_accept *a);

/// Static lower-case name of a verdict ("ok", "decode", ...); never NULL.
const char *robot_path_verdict_name(robot_path_verdict v);

#endif /* ROBOT_PATH_ACCEPT_H */
