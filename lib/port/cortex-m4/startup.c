/*
 * startup.c - reset and exception handling for the Cortex-M4F on QEMU
 * mps2-an386, with newlib and semihosting (librdimon) as the C library.
 *
 * Reset_Handler moves the thread onto the process stack (PSP, top of RAM),
 * leaving the main stack (MSP) to exceptions, enables the FPU, sets up
 * .data and .bss, turns on the MPU guard at the bottom of the thread stack
 * and the separate MemManage/BusFault/UsageFault exceptions, opens the
 * semihosting stdio handles, runs constructors and ends with
 * exit(main()), which reaches QEMU as the exit status (SYS_EXIT_EXTENDED).
 *
 * Every fault, and every exception or interrupt nobody claimed, prints what
 * happened on stderr and exits with status 99, so that a test run fails
 * loudly instead of hanging; a thread-stack overflow into the guard is
 * named as such. Programs claim an exception by defining the
 * handler (SVC_Handler, PendSV_Handler, SysTick_Handler, IRQ0_Handler ..
 * IRQ31_Handler): the defaults here are weak. port.c defines SysTick_Handler
 * for its instruction counter; a program that needs SysTick for itself
 * leaves port.o out.
 *
 * Link as mps2-an386.ld describes, with -nostartfiles.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
extern uint32_t __handler_stack_top, __stack_limit, __stack_guard_end, __stack_guard_size;
int main(void);
void __libc_init_array(void);
void initialise_monitor_handles(void); /* librdimon: semihosting stdin/stdout/stderr */

void Reset_Handler(void) __attribute__((naked, noreturn));
void gadpp_port_reset(void) __attribute__((noreturn, used));
void Exception_Entry(void) __attribute__((naked));
void gadpp_port_exception_report(const uint32_t *frame, uint32_t exc_return)
    __attribute__((noreturn, used));
void _init(void);
void _fini(void);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)
#define SCB_MMFAR (*(volatile uint32_t *)0xE000ED34u)
#define SCB_BFAR (*(volatile uint32_t *)0xE000ED38u)
#define SCB_SHCSR (*(volatile uint32_t *)0xE000ED24u)
#define MPU_CTRL (*(volatile uint32_t *)0xE000ED94u)
#define MPU_RNR (*(volatile uint32_t *)0xE000ED98u)
#define MPU_RBAR (*(volatile uint32_t *)0xE000ED9Cu)
#define MPU_RASR (*(volatile uint32_t *)0xE000EDA0u)

#define SHCSR_MEMFAULTENA (1u << 16)
#define SHCSR_BUSFAULTENA (1u << 17)
#define SHCSR_USGFAULTENA (1u << 18)
#define MPU_CTRL_ENABLE 0x1u
#define MPU_CTRL_PRIVDEFENA 0x4u /* the default map everywhere no region says otherwise */
#define MPU_RASR_ENABLE 0x1u
#define MPU_RASR_XN (1u << 28)
/* CFSR bits that say the fault happened while pushing or popping a frame. */
#define CFSR_MSTKERR (1u << 4)
#define CFSR_MUNSTKERR (1u << 3)
#define CFSR_STKERR (1u << 12)
#define CFSR_UNSTKERR (1u << 11)

#define GADPP_PORT_FAULT_STATUS 99

/* -nostartfiles drops crti.o, yet __libc_init_array() calls _init(). */
void _init(void) {}
void _fini(void) {}

/* Runs on the main stack the vector table gave (the handler stack); no C
 * before the switch, since C may keep values on whichever stack it began. */
void Reset_Handler(void)
{
    __asm volatile(
        "ldr r0, =_estack\n\t"
        "msr psp, r0\n\t"
        "movs r0, #2\n\t" /* CONTROL.SPSEL = 1: thread mode uses PSP */
        "msr control, r0\n\t"
        "isb\n\t"
        "b gadpp_port_reset\n\t");
}

/* log2 of a power of two, for the MPU's SIZE field. */
static uint32_t log2u(uint32_t x)
{
    uint32_t n = 0;
    while (x > 1u) {
        x >>= 1;
        n++;
    }
    return n;
}

void gadpp_port_reset(void)
{
    uint32_t *s, *d;
    /* CP10 and CP11 (the FPU) full access before any FP instruction, or the
     * first one faults with NOCP; the compiler may emit FP code for any C
     * below, so this comes first and is fenced. */
    SCB_CPACR |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
    for (s = &_sidata, d = &_sdata; d < &_edata;)
        *d++ = *s++;
    for (d = &_sbss; d < &_ebss;)
        *d++ = 0;
    /* Region 0: the stack guard, no access at any privilege, never code.
     * SIZE encodes 2^(SIZE+1) bytes; the linker script keeps the base
     * aligned to the size. */
    MPU_RNR = 0;
    MPU_RBAR = (uint32_t)(uintptr_t)&__stack_limit;
    MPU_RASR = MPU_RASR_XN | ((log2u((uint32_t)(uintptr_t)&__stack_guard_size) - 1u) << 1) |
               MPU_RASR_ENABLE;
    MPU_CTRL = MPU_CTRL_PRIVDEFENA | MPU_CTRL_ENABLE;
    SCB_SHCSR |= SHCSR_MEMFAULTENA | SHCSR_BUSFAULTENA | SHCSR_USGFAULTENA;
    __asm volatile("dsb\n\tisb" ::: "memory");
    initialise_monitor_handles();
    __libc_init_array();
    exit(main());
}

/* Finds the stacked exception frame (MSP or PSP, bit 2 of EXC_RETURN) and
 * hands it to the C reporter; no C here, since the stack may be the problem. */
void Exception_Entry(void)
{
    __asm volatile(
        "tst lr, #4\n\t"
        "ite eq\n\t"
        "mrseq r0, msp\n\t"
        "mrsne r0, psp\n\t"
        "mov r1, lr\n\t"
        "b gadpp_port_exception_report\n\t");
}

static const char *exception_name(uint32_t n)
{
    switch (n) {
    case 2: return "NMI";
    case 3: return "HardFault";
    case 4: return "MemManage";
    case 5: return "BusFault";
    case 6: return "UsageFault";
    case 11: return "SVCall";
    case 12: return "DebugMonitor";
    case 14: return "PendSV";
    case 15: return "SysTick";
    default: return n >= 16 ? "IRQ" : "reserved";
    }
}

void gadpp_port_exception_report(const uint32_t *frame, uint32_t exc_return)
{
    uint32_t ipsr, cfsr = SCB_CFSR;
    uintptr_t sp = (uintptr_t)frame;
    __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
    ipsr &= 0x1FFu;
    /* A frame that could not be pushed, or that lies in or below the guard,
     * must not be read: that would fault again, inside the handler. */
    if ((cfsr & (CFSR_MSTKERR | CFSR_STKERR)) ||
        (sp < (uintptr_t)&__stack_guard_end && sp >= (uintptr_t)&__stack_limit - 64u)) {
        fprintf(stderr,
                "FAULT: stack overflow: the thread stack ran into its guard at %08lx "
                "(exception %lu, %s; sp=%08lx CFSR=%08lx MMFAR=%08lx); raise __stack_size\n",
                (unsigned long)(uintptr_t)&__stack_limit, (unsigned long)ipsr,
                exception_name(ipsr), (unsigned long)sp, (unsigned long)cfsr,
                (unsigned long)SCB_MMFAR);
        _Exit(GADPP_PORT_FAULT_STATUS);
    }
    /* Frame: r0 r1 r2 r3 r12 lr pc xpsr (ARMv7-M B1.5.6). */
    fprintf(stderr,
            "FAULT: exception %lu (%s%s) pc=%08lx lr=%08lx xpsr=%08lx sp=%08lx "
            "exc_return=%08lx CFSR=%08lx HFSR=%08lx MMFAR=%08lx BFAR=%08lx\n",
            (unsigned long)ipsr, exception_name(ipsr), ipsr >= 16 ? ", unhandled" : "",
            (unsigned long)frame[6], (unsigned long)frame[5], (unsigned long)frame[7],
            (unsigned long)sp, (unsigned long)exc_return, (unsigned long)cfsr,
            (unsigned long)SCB_HFSR, (unsigned long)SCB_MMFAR, (unsigned long)SCB_BFAR);
    _Exit(GADPP_PORT_FAULT_STATUS);
}

#define WEAK_DEFAULT __attribute__((weak, alias("Exception_Entry")))
void SVC_Handler(void) WEAK_DEFAULT;
void PendSV_Handler(void) WEAK_DEFAULT;
void SysTick_Handler(void) WEAK_DEFAULT;
void IRQ0_Handler(void) WEAK_DEFAULT;
void IRQ1_Handler(void) WEAK_DEFAULT;
void IRQ2_Handler(void) WEAK_DEFAULT;
void IRQ3_Handler(void) WEAK_DEFAULT;
void IRQ4_Handler(void) WEAK_DEFAULT;
void IRQ5_Handler(void) WEAK_DEFAULT;
void IRQ6_Handler(void) WEAK_DEFAULT;
void IRQ7_Handler(void) WEAK_DEFAULT;
void IRQ8_Handler(void) WEAK_DEFAULT;
void IRQ9_Handler(void) WEAK_DEFAULT;
void IRQ10_Handler(void) WEAK_DEFAULT;
void IRQ11_Handler(void) WEAK_DEFAULT;
void IRQ12_Handler(void) WEAK_DEFAULT;
void IRQ13_Handler(void) WEAK_DEFAULT;
void IRQ14_Handler(void) WEAK_DEFAULT;
void IRQ15_Handler(void) WEAK_DEFAULT;
void IRQ16_Handler(void) WEAK_DEFAULT;
void IRQ17_Handler(void) WEAK_DEFAULT;
void IRQ18_Handler(void) WEAK_DEFAULT;
void IRQ19_Handler(void) WEAK_DEFAULT;
void IRQ20_Handler(void) WEAK_DEFAULT;
void IRQ21_Handler(void) WEAK_DEFAULT;
void IRQ22_Handler(void) WEAK_DEFAULT;
void IRQ23_Handler(void) WEAK_DEFAULT;
void IRQ24_Handler(void) WEAK_DEFAULT;
void IRQ25_Handler(void) WEAK_DEFAULT;
void IRQ26_Handler(void) WEAK_DEFAULT;
void IRQ27_Handler(void) WEAK_DEFAULT;
void IRQ28_Handler(void) WEAK_DEFAULT;
void IRQ29_Handler(void) WEAK_DEFAULT;
void IRQ30_Handler(void) WEAK_DEFAULT;
void IRQ31_Handler(void) WEAK_DEFAULT;

/* Word 0 is a data address, the rest are code: a struct keeps both types
 * honest (ISO C has no conversion between object and function pointers).
 * The AN386 image has 32 external interrupts. */
typedef void (*gadpp_port_handler)(void);
struct gadpp_port_vectors {
    uint32_t *initial_msp;
    gadpp_port_handler handler[15 + 32];
};

__attribute__((section(".isr_vector"), used))
const struct gadpp_port_vectors gadpp_port_vector_table = {
    &__handler_stack_top,
    {
        Reset_Handler,   /*  1 */
        Exception_Entry, /*  2 NMI */
        Exception_Entry, /*  3 HardFault */
        Exception_Entry, /*  4 MemManage */
        Exception_Entry, /*  5 BusFault */
        Exception_Entry, /*  6 UsageFault */
        0, 0, 0, 0,      /*  7-10 reserved */
        SVC_Handler,     /* 11 */
        Exception_Entry, /* 12 DebugMonitor */
        0,               /* 13 reserved */
        PendSV_Handler,  /* 14 */
        SysTick_Handler, /* 15 */
        IRQ0_Handler, IRQ1_Handler, IRQ2_Handler, IRQ3_Handler,
        IRQ4_Handler, IRQ5_Handler, IRQ6_Handler, IRQ7_Handler,
        IRQ8_Handler, IRQ9_Handler, IRQ10_Handler, IRQ11_Handler,
        IRQ12_Handler, IRQ13_Handler, IRQ14_Handler, IRQ15_Handler,
        IRQ16_Handler, IRQ17_Handler, IRQ18_Handler, IRQ19_Handler,
        IRQ20_Handler, IRQ21_Handler, IRQ22_Handler, IRQ23_Handler,
        IRQ24_Handler, IRQ25_Handler, IRQ26_Handler, IRQ27_Handler,
        IRQ28_Handler, IRQ29_Handler, IRQ30_Handler, IRQ31_Handler,
    },
};
