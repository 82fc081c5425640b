/*
 * port.h - what a program on the Cortex-M4F (QEMU mps2-an386) gets from the
 * port besides the startup code: an instruction counter and a stack meter,
 * for measuring what the core costs on the target.
 *
 * Link port.o and startup.o (see mps2-an386.ld for the full link line). Not
 * reentrant: one program, one main stack, one SysTick.
 */
#ifndef GADPP_PORT_CORTEX_M4_H
#define GADPP_PORT_CORTEX_M4_H

#include <stdint.h>

/* CMSDK APB UART (ARM DDI 0479), UART0 of the MPS2 FPGA images: the serial
 * line of every program on the board (the sensor node's radio, the base
 * station planner's link). */
#define UART0_BASE 0x40004000u
#define UART_DATA (*(volatile uint32_t *)(UART0_BASE + 0x000u))
#define UART_STATE (*(volatile uint32_t *)(UART0_BASE + 0x004u))
#define UART_CTRL (*(volatile uint32_t *)(UART0_BASE + 0x008u))
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0_BASE + 0x010u))
#define UART_STATE_TXFULL 0x1u
#define UART_STATE_RXFULL 0x2u
#define UART_CTRL_TXEN 0x1u
#define UART_CTRL_RXEN 0x2u

/// Instructions one SysTick tick stands for when QEMU runs with
/// `-icount shift=0` (1 ns per instruction, SysTick at 25 MHz on mps2:
/// a calibrated loop of 2 M instructions advanced SysTick by 50 000 ticks
/// in every run). Without -icount SysTick follows the host's
/// wall clock and the counts below are not instruction counts.
#define GADPP_PORT_INSNS_PER_TICK 40u

/// Starts SysTick from the core clock at full 24-bit reload with its
/// interrupt on, so gadpp_port_ticks() can count past 2^24 ticks (at 40
/// instructions per tick the counter alone would wrap every 671 M
/// instructions). Safe to call again: it restarts the count at 0.
void gadpp_port_ticks_start(void);

/// SysTick ticks since gadpp_port_ticks_start(), wraps included.
uint64_t gadpp_port_ticks(void);

/// Fills the unused part of the thread stack, from the top of its MPU guard
/// (__stack_guard_end) up to just
/// below the caller's stack pointer, with a known pattern. Call it right
/// before the code to measure, from the same function that then calls it.
void gadpp_port_stack_paint(void);

/// Bytes of stack used below the point where gadpp_port_stack_paint() was
/// called, found as the lowest word that lost the pattern (a high-water
/// mark, exact to 4 bytes; interrupts that ran meanwhile are included).
/// Returns the whole usable region when the pattern is gone down to the
/// guard (an overflow may have happened).
uint32_t gadpp_port_stack_peak(void);

/// Deepest the thread stack has been since gadpp_port_stack_paint(), in bytes
/// from its top (_estack): the stack region a program needs for what ran
/// since the paint, its callers' frames included. 0 before any paint.
uint32_t gadpp_port_stack_depth(void);

/// Usable bytes of the thread stack: __stack_size in the linker script less
/// the guard. gadpp_port_stack_depth() reaching it means the stack ran out.
uint32_t gadpp_port_stack_size(void);

#endif /* GADPP_PORT_CORTEX_M4_H */
