/*
 * node.h - a sensor node's firmware: sensing, reporting, heartbeats, the
 * election of its cluster's head, and (as head) alerts to the base station.
 *
 * Cluster scheme: fixed clusters, as in the paper's Fig. 1. Each node is
 * given its cluster id (a region of the field) at deployment; the head is
 * elected among the cluster's live nodes:
 *  - a node boots in LISTEN for hb_timeout, learning its peers and any head;
 *  - a live head keeps the role (sticky: a node that reboots with a lower id
 *    does not depose it); followers follow the live head with the highest
 *    head_term (ties: lowest id), and a head that hears such a better head
 *    steps down, which resolves the rare split brain;
 *  - with no live head, the lowest live id takes over with term = highest
 *    term ever heard + 1, and at once sends a heartbeat and a snapshot alert.
 * A node is live while heard (heartbeat or report) within hb_timeout.
 * Failover bound: when a head dies, its cluster has a new head, whose first
 * alert (a snapshot) is on the air, at most hb_timeout + FW_TICK_US after the
 * old head's last heartbeat, hence within hb_period + hb_timeout +
 * FW_TICK_US of its death (defaults: 200 + 600 + 10 ms = 810 ms sim time).
 *
 * Every node runs the tracker (track.h) on its cluster's reports, so a new
 * head continues from the same tracks. Sensing is aligned to multiples of
 * sense_period on the shared clock, so the reports of one instant arrive
 * together, and every node flushes its tracker agg_delay later.
 *
 * Received messages are checked (wire.h) and then against a per-sender
 * record: a seq not newer than the last accepted one from the same boot_id is
 * a replay; a new boot_id is accepted only when it is greater (boot ids
 * grow with the boot_count kept in config flash) and its utime newer, so an
 * old boot's traffic cannot be replayed either. A node whose config flash is
 * wiped restarts its boot ids low and is refused by peers that remember it
 * until they forget it (their reboot, or its slot reused while it is
 * silent): re-provision it with a boot_count above its old one. Everything
 * refused is counted in fw_stats, never fatal.
 *
 * Authentication (gadpp/kdf.h has the key scheme and why) is the node
 * logic's, not the HAL's, so every HAL (LCM on the host, the UART radio of
 * the board) gets it alike: with keys set (fw_node_set_keys) every message
 * sent carries its MAC (gadpp/auth.h) under the node's own key (alerts,
 * which only the base station reads) or its cluster's key (reports and
 * heartbeats, which the cluster reads), and a report or heartbeat of its
 * own cluster whose MAC does not verify under the cluster key is dropped
 * and counted (rx_auth_failed) before anything in it is believed, its
 * seq included. Other clusters' traffic is under keys this node does not
 * hold; it is ignored (rx_foreign) as before, unchecked.
 *
 * Key rotation (gadpp/keysched.h): fw_node_set_next_keys adds the next
 * epoch's two keys and the schedule, on hal.now_us()'s clock. Until
 * sign_from the node signs with the current keys, from then on with the
 * next; it accepts a report or heartbeat under either during the overlap
 * (the signing epoch's key tried first: one MAC per genuine message, two
 * for a failing one), and at old_until the next keys become the current
 * ones and the old are wiped.
 *
 * Memory: fw_node holds every buffer (26.8 KB on the Cortex-M4F with the
 * default capacities); declare it static. Single-threaded; distinct instances are independent.
 */
#ifndef FW_NODE_H
#define FW_NODE_H

#include <stdint.h>
#include <gadpp/auth.h>
#include <gadpp/keysched.h>
#include <gadpp/rng.h>
#include "hal.h"
#include "track.h"
#include "wire.h"

#ifndef FW_PEERS_MAX
#define FW_PEERS_MAX 64         ///< senders remembered (own cluster)
#endif
#ifndef FW_SENSE_MAX
#define FW_SENSE_MAX 64         ///< obstacles the sensor HAL may return at once
#endif
/// Longest the main loop sleeps, so a timer is never late by more.
#define FW_TICK_US 10000

typedef enum fw_state {
    FW_STATE_BOOT = 0,          ///< before fw_node_init
    FW_STATE_LISTEN = 1,        ///< learning peers and any head
    FW_STATE_MEMBER = 2,
    FW_STATE_HEAD = 3
} fw_state;

typedef struct fw_stats {
    uint32_t rx_ok;             ///< accepted messages of this cluster
    uint32_t rx_foreign;        ///< well-formed, another cluster's (ignored)
    uint32_t rx_self;           ///< our own messages looped back (ignored)
    uint32_t rx_malformed;      ///< dropped: garbage, truncated, wrong type
    uint32_t rx_bad_version;    ///< dropped: unknown header.version
    uint32_t rx_invalid;        ///< dropped: values out of range
    uint32_t rx_replayed;       ///< dropped: duplicated or replayed seq / boot
    uint32_t rx_stale;          ///< dropped: report of an already flushed instant
    uint32_t rx_oversize;       ///< dropped by the HAL: longer than the buffer
    uint32_t rx_errors;         ///< radio receive errors
    uint32_t peers_full;        ///< dropped: no room to remember a new sender
    uint32_t rx_auth_failed;    ///< dropped: own cluster's, MAC does not verify
    uint32_t tx_ok, tx_errors;
    uint32_t reports, detections;
    uint32_t alerts, snapshots, events;
    uint32_t takeovers, stepdowns;
} fw_stats;

typedef struct fw_peer {
    int32_t id;                 ///< 0: slot free
    int64_t boot_id, seq, utime;///< last accepted message
    int64_t heard_us;           ///< local time it was accepted
    int64_t term;               ///< from its last heartbeat
    int8_t role;
} fw_peer;

typedef struct fw_node {
    fw_hal hal;
    fw_identity me;
    fw_config cfg;
    fw_state state;
    int64_t boot_id, seq;
    gadpp_rng rng;
    int32_t head_id;            ///< head followed (self when head), 0 none
    int64_t head_term;          ///< its term
    int64_t max_term;           ///< highest term heard in the cluster
    int64_t listen_until_us;
    int64_t next_sense_us, next_flush_us, next_hb_us, next_snapshot_us;
    int64_t window_us;          ///< sensing instant the tracker window collects
    fw_peer peers[FW_PEERS_MAX];
    fw_tracker tracker;
    fw_stats stats;
    int keyed;                  ///< 1 after fw_node_set_keys with keys
    int rotating;               ///< 1 after fw_node_set_next_keys, until old_until
    gadpp_key_schedule schedule;///< of the rotation, when rotating
    gadpp_auth_key next_node;   ///< the next epoch's K_node, when rotating
    gadpp_auth_key next_cluster;///< the next epoch's K_cluster, when rotating
    gadpp_auth_key key_node;    ///< K_node: signs this node's alerts
    gadpp_auth_key key_cluster; ///< K_cluster: signs and checks reports, heartbeats
    fw_obstacle seen[FW_SENSE_MAX];
    gadpp_detection_t dets[FW_DET_MAX];
    gadpp_detection_t rx_dets[FW_DET_MAX];
    fw_event events[FW_TRACK_MAX];
    gadpp_track_event_t ev_scratch[FW_TRACK_MAX];
    uint8_t tx[FW_RADIO_MTU];
    uint8_t rx[FW_RADIO_MTU];
} fw_node;

/// Fills every zero field of *cfg with its default (sense 200 ms, range 5 m,
/// pdetect 0.95; noise stays 0, a perfect sensor; heartbeat 200 ms, timeout 600 ms,
/// aggregation 50 ms, lost after 600 ms, snapshot 2 s, move 0.3 m, gate 1 m).
void fw_config_defaults(fw_config *cfg);

/// Checks a config after defaults. Returns 0 or GADPP_ERR_INVAL (pdetect
/// outside (0, 1], negative noise, agg_delay >= sense_period, timeout not
/// above the heartbeat period, ...).
int fw_config_check(const fw_config *cfg);

/// Boots the node: reads identity and config through the HAL, applies
/// defaults, bumps and saves boot_count, and enters LISTEN. Copies *hal.
/// Returns 0, GADPP_ERR_INVAL (bad identity or config), or the HAL's error.
int fw_node_init(fw_node *n, const fw_hal *hal);

/// Sets the node's keys (raw, GADPP_AUTH_KEY_LEN bytes each; the caller
/// may wipe them afterwards), or with both NULL turns authentication off.
/// Call after fw_node_init (which clears them) and before the first step.
/// Returns 0, or GADPP_ERR_INVAL (only one of the two given, a NULL node).
int fw_node_set_keys(fw_node *n, const uint8_t *node_key, const uint8_t *cluster_key);

/// Starts a rotation to the next key epoch's keys (32 bytes each, which the
/// caller may wipe afterwards) on *schedule (gadpp/keysched.h, times of
/// hal.now_us()). The node must be keyed; a rotation under way is replaced
/// (its next keys dropped, its old ones kept). Returns 0, or GADPP_ERR_INVAL
/// (NULL pointers, not keyed, a schedule out of order, a key rejected),
/// the node's keys unchanged.
int fw_node_set_next_keys(fw_node *n, const uint8_t *node_key, const uint8_t *cluster_key,
                          const gadpp_key_schedule *schedule);

/// Handles one received message. Returns 0 when accepted or ignored, else
/// the (negative) reason it was dropped; it is counted either way.
int fw_node_on_message(fw_node *n, fw_chan chan, const uint8_t *buf, size_t len);

/// Runs every timer due at hal.now_us(): sensing, flush, heartbeats,
/// snapshots and the election. Returns 0 or a negative HAL error from sensing.
int fw_node_tick(fw_node *n);

/// When the next timer is due (never more than FW_TICK_US from now).
int64_t fw_node_next_deadline(const fw_node *n);

/// One loop iteration: waits for a message or the next deadline, handles
/// what came, then ticks. Returns 0, or a negative HAL error.
int fw_node_step(fw_node *n);

/// The main loop: steps until hal.should_stop. Returns 0, or the first
/// fatal error (the sensor failing).
int fw_node_run(fw_node *n);

/// The peer record of `id`, or NULL.
const fw_peer *fw_node_peer(const fw_node *n, int32_t id);

#endif /* FW_NODE_H */
