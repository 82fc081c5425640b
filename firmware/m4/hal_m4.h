/*
 * hal_m4.h - the firmware's HAL on a Cortex-M4F (QEMU mps2-an386):
 *  - radio: an external radio module on CMSDK APB UART0 (0x40004000),
 *    exchanging frames (fw/frame.h) whose payload is the encoded message and
 *    whose tag is the fw_chan. The same UART carries the sensor module's
 *    frames (tag FW_FRAME_TAG_SENSE), as on a board where one
 *    co-processor fronts both;
 *  - clock: SysTick through the port's 64-bit tick counter
 *    (lib/port/cortex-m4/port.h), 25 ticks per microsecond on mps2;
 *  - identity: provisioned at build time (FW_M4_ID, FW_M4_CLUSTER, FW_M4_X,
 *    FW_M4_Y), as a factory block would be;
 *  - config: one flash page at FW_M4_CONFIG_ADDR holding the fw_config with
 *    a magic and a CRC; a blank or torn page reads as defaults;
 *  - keys: from the key page below the config page (keypage.h says why
 *    there and not in the image), written at provisioning by
 *    gadpp-fw-keypage from the node's gadpp-keygen key file: the node's
 *    own key and its cluster's, handed to the node logic (fw/node.h), which
 *    signs and checks as on the host. No page, a damaged one, or one for
 *    another node or cluster stops the boot; a page holding the insecure
 *    record (gadpp-fw-keypage --insecure, the board's --insecure) runs
 *    without keys, and says so. Sensor frames (FW_FRAME_TAG_SENSE) are the
 *    wired sensor module's, not radio, and are not authenticated, as
 *    GADPP_TRUTH is not on the host.
 * Polling, not interrupts: the firmware sleeps only in radio_recv, which
 * drains the UART until its deadline, so no byte waits for an IRQ.
 * Single instance; not reentrant.
 */
#ifndef FW_HAL_M4_H
#define FW_HAL_M4_H

#include <fw/hal.h>
#include <fw/node.h>
#include "keypage.h"

/// fw_m4_key_status: a whole key record, but for another node or cluster.
#define FW_M4_KEYS_FOREIGN (-31)

/// Last 4 KiB page of the 4 MiB code memory (SSRAM1 on mps2, writable; a
/// real part would erase and program through its flash controller).
#define FW_M4_CONFIG_ADDR 0x003FF000u
#define FW_M4_CONFIG_PAGE 4096u

/// Loads the key page, fills *hal with the board's implementation and
/// starts the UART and SysTick. `run_us` > 0 makes should_stop true after
/// that much board time (for runs under QEMU); 0 runs forever. Returns 0
/// (keys, or the insecure record: see fw_m4_key_status), or
/// GADPP_ERR_INVAL when the page holds no usable record; then *hal is
/// untouched and the node must not run.
int fw_m4_hal_init(fw_hal *hal, int64_t run_us);

/// Frames with a bad CRC, oversize frames and bytes outside frames, as
/// counted by the UART's frame decoder.
void fw_m4_frame_stats(uint32_t *crc_errors, uint32_t *oversize, uint32_t *junk);

/// What the key page held: FW_M4_KEYPAGE_KEY, _INSECURE, _NONE, _CORRUPT
/// or FW_M4_KEYS_FOREIGN.
int fw_m4_key_status(void);

/// Hands the page's keys to *n (fw_node_set_keys; none for the insecure
/// record) and wipes the HAL's copy. Call after fw_node_init. Returns 0 or
/// fw_node_set_keys's error.
int fw_m4_take_keys(fw_node *n);

#endif /* FW_HAL_M4_H */
