/*
 * hal_host.h - the firmware's HAL on the host, one node per process:
 *  - radio: LCM. A frame is one message on GADPP_REPORT / GADPP_HEARTBEAT /
 *    GADPP_ALERT, carrying the encoded bytes the firmware built; received
 *    frames are queued raw and decoded by the firmware itself.
 *  - sensor: the last GADPP_TRUTH message (decoded here: host code may
 *    allocate), as the obstacles' centres and bounding radii.
 *  - clock: the shared simulation clock (gadpp_host/simclock.h); deadlines
 *    are waited for with select() on LCM's socket, so a speed-up divides
 *    every wait.
 *  - identity: from the command line.
 *  - config: in memory, from the command line and scenario; with a state
 *    file, the block (and so boot_count) survives restarts, like flash.
 *    Without one, boot_count starts from the wall clock in milliseconds, so
 *    every process start is still a new boot to the peers.
 *  - authentication: none here. The firmware logic signs and checks
 *    (fw/node.h), so that the host and the board run the same rules.
 * Not thread-safe; one instance per process (the stop flag is global,
 * set from SIGINT/SIGTERM by fw_host_install_signals).
 */
#ifndef FW_HAL_HOST_H
#define FW_HAL_HOST_H

#include <stdint.h>
#include <lcm/lcm.h>
#include <fw/hal.h>
#include <fw/node.h>
#include <gadpp_host/simclock.h>

#define FW_HOST_QUEUE 512           ///< frames waiting for the firmware
#define FW_HOST_TRUTH_MAX FW_SENSE_MAX

typedef struct fw_host_frame {
    fw_chan chan;
    int len;                        ///< -1: longer than FW_RADIO_MTU
    uint8_t data[FW_RADIO_MTU];
} fw_host_frame;

typedef struct fw_host {
    lcm_t *lcm;
    gadpp_simclock clock;
    fw_identity id;
    fw_config flash;                ///< the config block
    const char *state_path;         ///< NULL: no persistence
    int head, count;
    fw_host_frame *queue;           ///< FW_HOST_QUEUE frames
    int n_truth;
    fw_obstacle truth[FW_HOST_TRUTH_MAX];
    int64_t truth_utime;
    uint32_t truth_msgs, truth_malformed, queue_full;
} fw_host;

/// Opens LCM at `url` (NULL: GADPP_LCM_URL_DEFAULT), subscribes with
/// unbounded-enough queues (LCM's default of 30 messages per subscription
/// loses most of a burst on a loaded host) and fills the HAL. `cfg` is the
/// config block to start from. Returns 0, or -1 with a message in err.
int fw_host_open(fw_host *h, const char *url, const fw_identity *id, const fw_config *cfg,
                 const gadpp_simclock *clock, const char *state_path, fw_hal *hal,
                 char *err, int errlen);

/// Unsubscribes, closes LCM, frees the queue. NULL-safe.
void fw_host_close(fw_host *h);

/// SIGINT and SIGTERM make should_stop return 1.
void fw_host_install_signals(void);

#endif /* FW_HAL_HOST_H */
