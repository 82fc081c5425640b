/*
 * bs_msgs.h - what the base station accepts from the network.
 *
 * Every message a base station receives is checked here before any of it
 * reaches the world model or the planner: the header (version, known
 * sender, a seq newer than the last one seen from that sender and boot),
 * every number finite, every position inside the field, every count within
 * the static capacities. A message that fails is dropped whole and counted
 * by reason; nothing of it is used.
 *
 * Clusters (issue 20, SECURITY.md): when the scenario says which cluster
 * each node belongs to (bs_msgs_add_node_cluster), a node's alerts and
 * heartbeats are accepted only for its own cluster ("cluster" drops), so a
 * captured node or head, which holds only its own keys, cannot speak for
 * another cluster even with a valid MAC. (The term rule, a cluster's alerts
 * taken from its newest head only, is the world model's: world_model.h,
 * stale_term.)
 *
 * Floods (issue 20, SECURITY.md threat 5), two budgets per sender and
 * channel (gadpp/ratelimit.h), in simulation time:
 *  - before the MAC, the MAC budget (bs_msgs_within_mac_budget): about 250
 *    times the normal rate, so that a flood in a sender's name at 100x is
 *    still checked message by message (a forgery cannot silence the
 *    sender it names) while a larger one is dropped as "flood" without the
 *    MAC computation;
 *  - after the MAC, the rate budget (bs_msgs_within_rate): about ten times
 *    the normal rate (a head sends about 2 alerts and 2 heartbeats a
 *    second, the robot 20 states); a sender over it, a captured node
 *    flooding under its own key, is dropped as "rate" before anything of
 *    its messages reaches the world model or the planner. Only it is
 *    silenced, by its own flood.
 *
 * Plain C, no heap; not reentrant per bs_msgs object (one per process).
 */
#ifndef BS_MSGS_H
#define BS_MSGS_H

#include <stddef.h>
#include <stdint.h>

#include <gadpp/ratelimit.h>

#include "gadpp_alert_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_robot_state_t.h"

/// Senders tracked for seq ordering (cluster heads, members, the robot).
#ifndef BS_MSGS_MAX_SENDERS
#define BS_MSGS_MAX_SENDERS 1024
#endif
/// Vertices of an alerted polygon (matches the scenario format's limit).
#ifndef BS_MAX_VERTICES
#define BS_MAX_VERTICES 16
#endif
/// Track events in one alert.
#ifndef BS_MSGS_MAX_EVENTS
#define BS_MSGS_MAX_EVENTS 128
#endif

/// Senders with a budget of their own per channel (more share one).
#ifndef BS_MSGS_RATE_SENDERS
#define BS_MSGS_RATE_SENDERS 256
#endif
/// Budgets per sender, messages per second of simulation time and burst:
/// the rate budget (after the MAC)...
#define BS_RATE_ALERT_PER_S 20
#define BS_RATE_ALERT_BURST 40
#define BS_RATE_HEARTBEAT_PER_S 20
#define BS_RATE_HEARTBEAT_BURST 40
#define BS_RATE_ROBOT_PER_S 100
#define BS_RATE_ROBOT_BURST 100
/// ... and the MAC budget (before it).
#define BS_MAC_ALERT_PER_S 500
#define BS_MAC_HEARTBEAT_PER_S 500
#define BS_MAC_ROBOT_PER_S 5000

/// The channels with a budget.
typedef enum bs_rate_channel {
    BS_RATE_ALERT = 0,
    BS_RATE_HEARTBEAT,
    BS_RATE_ROBOT,
    BS_RATE_N
} bs_rate_channel;

/// Why a message was dropped; BS_DROP_NONE means accepted.
typedef enum bs_drop_reason {
    BS_DROP_NONE = 0,
    BS_DROP_MALFORMED,      ///< did not decode (truncated, wrong type hash)
    BS_DROP_VERSION,        ///< header.version unknown
    BS_DROP_SENDER,         ///< sender not a node of the scenario (or not the robot)
    BS_DROP_STALE,          ///< seq not newer for that sender and boot, or an old boot
    BS_DROP_NONFINITE,      ///< NaN or infinity in a number
    BS_DROP_OUTSIDE,        ///< a position outside the field
    BS_DROP_INVALID,        ///< a count, shape, kind, radius or speed out of range
    BS_DROP_AUTH,           ///< MAC does not verify under the sender's key (gadpp/kdf.h)
    BS_DROP_CLUSTER,        ///< a node speaking for a cluster not its own
    BS_DROP_RATE,           ///< an authentic sender over its rate budget on the channel
    BS_DROP_CLOCK,          ///< header utime outside the freshness window (bs_node.h)
    BS_DROP_FLOOD,          ///< over the claimed sender's MAC budget (before the MAC)
    BS_DROP_COUNT
} bs_drop_reason;

/// Static name of a reason ("malformed", "stale", ...), never NULL.
const char *bs_drop_name(bs_drop_reason r);

typedef struct bs_sender_track {
    int32_t sender;
    int kind;               ///< alert, heartbeat or robot state
    int64_t boot_id;
    int64_t last_seq;
    int64_t last_utime;     ///< header utime of the newest accepted message
} bs_sender_track;

/// Limits a message must respect; zero fields take the default in brackets.
typedef struct bs_msgs_config {
    double min_x, min_y;    ///< the field, metres (required: max > min)
    double max_x, max_y;
    double max_radius;      ///< largest believable obstacle extent, metres [20]
    double max_speed;       ///< largest believable obstacle speed, m/s [20]
    int32_t robot_sender;   ///< [GADPP_SENDER_ROBOT]
} bs_msgs_config;

typedef struct bs_msgs {
    bs_msgs_config cfg;
    /// Node ids of the scenario; a node sender outside this set is unknown.
    /// Indexed by id (1..999): 1 when known.
    uint8_t known_node[1000];
    int32_t node_cluster[1000];  ///< the node's cluster, -1: not known (any accepted)
    int any_node_known;     ///< 0: the scenario lists no nodes; then any 1..999 is accepted
    bs_sender_track senders[BS_MSGS_MAX_SENDERS];
    int n_senders;
    gadpp_ratelimit rate[BS_RATE_N];    ///< after the MAC
    gadpp_rate_bucket rate_slots[BS_RATE_N][BS_MSGS_RATE_SENDERS];
    gadpp_ratelimit mac[BS_RATE_N];     ///< before the MAC
    gadpp_rate_bucket mac_slots[BS_RATE_N][BS_MSGS_RATE_SENDERS];
    long dropped[BS_DROP_COUNT];
    long accepted;
    char last_error[160];   ///< what the last drop was about, for the log
} bs_msgs;

/// Initialises with the field's bounds. Returns 0, or -1 when the config is
/// unusable (bounds empty or non-finite, negative limits).
int bs_msgs_init(bs_msgs *m, const bs_msgs_config *cfg);

/// Declares node `id` (1..999) a member of the scenario. Returns 0 or -1.
int bs_msgs_add_node(bs_msgs *m, int id);

/// The same, and that it belongs to `cluster` (>= 0): its alerts and
/// heartbeats must say that cluster. Returns 0 or -1.
int bs_msgs_add_node_cluster(bs_msgs *m, int id, int cluster);

/// Checks an alert. On acceptance the sender's seq is recorded (so the same
/// message arriving twice is a stale duplicate). Returns BS_DROP_NONE or
/// the reason it was dropped (also counted, and described in last_error).
bs_drop_reason bs_msgs_check_alert(bs_msgs *m, const gadpp_alert_t *a);

/// Same for a robot state (sender must be the robot id; position inside).
bs_drop_reason bs_msgs_check_robot(bs_msgs *m, const gadpp_robot_state_t *s);

/// Same for a heartbeat (sender a known node).
bs_drop_reason bs_msgs_check_heartbeat(bs_msgs *m, const gadpp_heartbeat_t *h);

/// 1 when `len` bytes hold exactly one well-formed alert_t, else 0 (a
/// negative len or NULL buf gives 0): gadpp_msg_wire_ok(GADPP_MSG_ALERT, ...)
/// of gadpp_msgs/msg_wire.h, which every host receiver runs before LCM's
/// generated decoder (that one leaks and overflows on hostile bytes).
int bs_msgs_alert_wire_ok(const void *buf, int len);

/// Counts a message that did not decode at all.
void bs_msgs_count_malformed(bs_msgs *m, const char *channel, int len);

/// Counts a message whose MAC did not verify (forged, altered, or signed
/// under another key).
void bs_msgs_count_auth(bs_msgs *m, const char *channel, int len);

/// 1 when a message claiming `sender` on `channel` at simulation time now_us
/// is within that sender's MAC budget; 0 when not (a "flood" drop). Call it
/// once the message decoded, before its MAC is checked.
int bs_msgs_within_mac_budget(bs_msgs *m, bs_rate_channel channel, int32_t sender, int64_t now_us);

/// 1 when an authentic message of `sender` is within its rate budget; 0
/// when not (a "rate" drop). Call it after the MAC, before the other rules.
int bs_msgs_within_rate(bs_msgs *m, bs_rate_channel channel, int32_t sender, int64_t now_us);

/// Total drops over every reason.
long bs_msgs_total_dropped(const bs_msgs *m);

#endif /* BS_MSGS_H */
