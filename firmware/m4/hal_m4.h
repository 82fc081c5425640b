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
 *    a magic and a CRC; a blank or torn page reads as defaults.
 * Polling, not interrupts: the firmware sleeps only in radio_recv, which
 * drains the UART until its deadline, so no byte waits for an IRQ.
 * Single instance; not reentrant.
 */
#ifndef FW_HAL_M4_H
#define FW_HAL_M4_H

#include <fw/hal.h>

/// Last 4 KiB page of the 4 MiB code memory (SSRAM1 on mps2, writable; a
/// real part would erase and program through its flash controller).
#define FW_M4_CONFIG_ADDR 0x003FF000u
#define FW_M4_CONFIG_PAGE 4096u

/// Fills *hal with the board's implementation and starts the UART and
/// SysTick. `run_us` > 0 makes should_stop true after that much board time
/// (for runs under QEMU); 0 runs forever.
void fw_m4_hal_init(fw_hal *hal, int64_t run_us);

/// Frames with a bad CRC, oversize frames and bytes outside frames, as
/// counted by the UART's frame decoder.
void fw_m4_frame_stats(uint32_t *crc_errors, uint32_t *oversize, uint32_t *junk);

#endif /* FW_HAL_M4_H */
