/*
 * hal.h - the hardware a sensor node's firmware runs on, as seen by the
 * firmware logic (node.c, track.c, wire.c): a radio, an obstacle sensor, a
 * clock with a deadline wait, the node's identity and a persistent config
 * block. One struct of function pointers plus a context, as littlefs does
 * with its block device: the logic never knows whether it runs on the host
 * (host/hal_host.c: radio over LCM, sensor from GADPP_TRUTH, sim clock) or
 * on a Cortex-M4F (m4/hal_m4.c: radio module on a UART, SysTick, flash).
 *
 * Every callback receives `ctx`; none may be NULL. The firmware calls them
 * from its single thread only, so implementations need no locking against
 * the logic (the M4 HAL's UART interrupt is its own business).
 */
#ifndef FW_HAL_H
#define FW_HAL_H

#include <stddef.h>
#include <stdint.h>
#include <gadpp/real.h>

/// Logical radio channels; each HAL maps them to its medium (LCM channel
/// names GADPP_REPORT / GADPP_HEARTBEAT / GADPP_ALERT, or a frame tag).
typedef enum fw_chan {
    FW_CHAN_REPORT = 1,
    FW_CHAN_HEARTBEAT = 2,
    FW_CHAN_ALERT = 3
} fw_chan;

/// The largest radio payload the firmware sends or accepts, bytes. An alert
/// with FW_TRACK_MAX events fits (about 100 B per event).
#ifndef FW_RADIO_MTU
#define FW_RADIO_MTU 4096
#endif

/// What the sensor hardware perceives of one obstacle: its true centre and
/// extent. The firmware's sensor model (node.c) applies range, detection
/// probability and noise, so that a perfect sensor is one with zero noise.
typedef struct fw_obstacle {
    gadpp_real x, y;        ///< centre, metres
    gadpp_real radius;      ///< bounding radius, metres
} fw_obstacle;

/// Who and where the node is; fixed for the node's life.
typedef struct fw_identity {
    int32_t id;             ///< 1..999 (GADPP_SENDER_NODE_MAX)
    int32_t cluster;        ///< >= 0
    gadpp_real x, y;        ///< position, metres
} fw_identity;

/// The persistent config block. Zero in any field means "default" (see
/// fw_config_defaults in node.h); fw_node_init checks it once.
typedef struct fw_config {
    uint32_t magic;             ///< FW_CONFIG_MAGIC when the block is valid
    uint32_t boot_count;        ///< incremented and saved on every boot
    uint32_t seed;              ///< sensor-noise seed; mixed with the node id
    int64_t sense_period_us;    ///< sensing period, sim microseconds
    gadpp_real sense_range;     ///< sensing radius to the obstacle's edge, metres
    gadpp_real sense_noise;     ///< std deviation of position noise, metres
    gadpp_real sense_pdetect;   ///< probability of detecting an obstacle in range, (0, 1]
    int64_t hb_period_us;       ///< heartbeat period
    int64_t hb_timeout_us;      ///< a node unheard for this long is dead
    int64_t agg_delay_us;       ///< head waits this long after a sensing instant for reports
    int64_t lost_timeout_us;    ///< a track unseen for this long has disappeared
    int64_t snapshot_period_us; ///< period of snapshot alerts
    gadpp_real move_threshold;  ///< displacement that makes a MOVED event, metres
    gadpp_real gate;            ///< detections closer than this are one obstacle, metres
} fw_config;

#define FW_CONFIG_MAGIC 0x47434647u /* "GCFG" */

typedef struct fw_hal {
    void *ctx;
    /// Sends one encoded message. Returns 0, or a negative error (the
    /// firmware counts it and carries on: radios lose frames).
    int (*radio_send)(void *ctx, fw_chan chan, const uint8_t *buf, size_t len);
    /// Waits until a message arrives or the clock reaches `deadline_us`.
    /// Returns the message length (> 0) with *chan and buf[0..len) set, 0 at
    /// the deadline, or a negative error. A message longer than `cap` is
    /// dropped by the HAL and reported as GADPP_ERR_NOSPC. This wait is the
    /// firmware's only timer: it sleeps here between events.
    int (*radio_recv)(void *ctx, fw_chan *chan, uint8_t *buf, size_t cap, int64_t deadline_us);
    /// Fills out[0..max) with the obstacles the sensor can perceive now;
    /// returns how many (0..max), or a negative error.
    int (*sense)(void *ctx, fw_obstacle *out, int max);
    /// Current time, microseconds: simulation time on the host (shared by
    /// every process of a run), SysTick time on the board.
    int64_t (*now_us)(void *ctx);
    /// Fills *id. Returns 0 or a negative error.
    int (*identity)(void *ctx, fw_identity *id);
    /// Reads the config block into *cfg; a blank or corrupt block is not an
    /// error: it reads as all zero (defaults). Returns 0 or negative.
    int (*config_load)(void *ctx, fw_config *cfg);
    /// Writes the config block. Returns 0 or a negative error.
    int (*config_save)(void *ctx, const fw_config *cfg);
    /// Returns 1 when the firmware should leave its main loop (a signal on
    /// the host; never on the board).
    int (*should_stop)(void *ctx);
} fw_hal;

#endif /* FW_HAL_H */
