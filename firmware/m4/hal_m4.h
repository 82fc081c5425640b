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
 *  - authentication: the deployment key comes from the key page below the
 *    config page (keypage.h says why there and not in the image), written
 *    at provisioning by gadpp-fw-keypage from a gadpp-keygen key file. With
 *    a key, as hal_host.c with one: every frame sent is signed with
 *    gadpp_auth_sign (the same bytes, so a host receiver verifies it), and
 *    a received radio frame whose MAC fails is dropped and counted
 *    (auth_failed) before the firmware sees it; one too short to hold a
 *    header is left to the firmware's decoder (malformed). Without a key
 *    (no marker in the page), as gadpp-node without --key: frames go out
 *    unsigned (mac all zero) and every received frame is accepted. A page
 *    with the marker but a bad record stops the boot, as a bad key file
 *    stops gadpp-node. Sensor frames (FW_FRAME_TAG_SENSE) are the wired
 *    sensor module's, not radio, and are not authenticated, as GADPP_TRUTH
 *    is not on the host.
 * Polling, not interrupts: the firmware sleeps only in radio_recv, which
 * drains the UART until its deadline, so no byte waits for an IRQ.
 * Single instance; not reentrant.
 */
#ifndef FW_HAL_M4_H
#define FW_HAL_M4_H

#include <fw/hal.h>
#include "keypage.h"

/// Last 4 KiB page of the 4 MiB code memory (SSRAM1 on mps2, writable; a
/// real part would erase and program through its flash controller).
#define FW_M4_CONFIG_ADDR 0x003FF000u
#define FW_M4_CONFIG_PAGE 4096u

/// Loads the key page, fills *hal with the board's implementation and
/// starts the UART and SysTick. `run_us` > 0 makes should_stop true after
/// that much board time (for runs under QEMU); 0 runs forever. Returns 0
/// (keyed or not: see fw_m4_auth_stats), or GADPP_ERR_INVAL when the key
/// page holds a damaged record; then *hal is untouched and the node must
/// not run.
int fw_m4_hal_init(fw_hal *hal, int64_t run_us);

/// Frames with a bad CRC, oversize frames and bytes outside frames, as
/// counted by the UART's frame decoder.
void fw_m4_frame_stats(uint32_t *crc_errors, uint32_t *oversize, uint32_t *junk);

/// Returns 1 when the node signs and verifies (a key was provisioned), 0
/// when it runs unauthenticated; *auth_failed gets the received frames
/// dropped because their MAC did not verify (hal_host.c's auth_failed).
int fw_m4_auth_stats(uint32_t *auth_failed);

#endif /* FW_HAL_M4_H */
