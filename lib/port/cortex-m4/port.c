/*
 * port.c - SysTick instruction counter and stack high-water meter for the
 * Cortex-M4F port (see port.h).
 */
#include "port.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)
#define SYST_CSR_ENABLE 0x1u
#define SYST_CSR_TICKINT 0x2u
#define SYST_CSR_CLKSOURCE 0x4u
#define SCB_ICSR_PENDSTSET (1u << 26)
#define SYST_RELOAD 0x00FFFFFFu

#define STACK_PATTERN 0xC5A5C5A5u

extern uint32_t __stack_guard_end, _estack;

static volatile uint32_t tick_wraps;
static uint32_t *paint_top; /* highest painted word + 1 */
static uint32_t *paint_sp;  /* stack pointer inside gadpp_port_stack_paint */

void SysTick_Handler(void);
void SysTick_Handler(void)
{
    tick_wraps++;
}

void gadpp_port_ticks_start(void)
{
    SYST_CSR = 0;
    SYST_RVR = SYST_RELOAD;
    SYST_CVR = 0; /* any write clears it; it reloads on the next tick */
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    /* Wait for that reload, so that the count starts at RELOAD with no
     * wrap seen: a written 0 is not a 1 -> 0 transition and raises nothing. */
    while (SYST_CVR == 0)
        ;
    tick_wraps = 0;
}

uint64_t gadpp_port_ticks(void)
{
    uint32_t wraps, cvr;
    /* With interrupts masked the wrap count cannot move under us; a wrap
     * that happened but is still pending shows as PENDSTSET, and then the
     * counter value must be read again, after it. */
    __asm volatile("cpsid i" ::: "memory");
    wraps = tick_wraps;
    cvr = SYST_CVR;
    if (SCB_ICSR & SCB_ICSR_PENDSTSET) {
        wraps++;
        cvr = SYST_CVR;
    }
    __asm volatile("cpsie i" ::: "memory");
    /* The interrupt (and so a wrap) comes on the 1 -> 0 step, tick R of
     * each period of R + 1 ticks; the reload to R is the next tick. So 0
     * with w wraps is tick w(R+1) - 1, and c > 0 is tick w(R+1) + R - c. */
    if (cvr == 0)
        return (uint64_t)wraps * (SYST_RELOAD + 1u) - 1u;
    return (uint64_t)wraps * (SYST_RELOAD + 1u) + (SYST_RELOAD - cvr);
}

static uint32_t *current_sp(void)
{
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

void gadpp_port_stack_paint(void)
{
    /* Below the stack pointer nothing is live (AAPCS has no red zone), so
     * everything from there down to the limit can be overwritten; stop a
     * few words short so this function's own pushes are not in the way. */
    volatile uint32_t *p = &__stack_guard_end;
    uint32_t *top;
    paint_sp = current_sp();
    top = paint_sp - 8;
    paint_top = top;
    while (p < top)
        *p++ = STACK_PATTERN;
}

/* Lowest word that lost the pattern, or paint_top when none did. */
static const volatile uint32_t *lowest_touched(void)
{
    const volatile uint32_t *p = &__stack_guard_end;
    while (p < paint_top && *p == STACK_PATTERN)
        p++;
    return p;
}

uint32_t gadpp_port_stack_peak(void)
{
    if (paint_top == 0)
        return 0;
    /* Counted from the stack pointer the painter saw, which is its
     * caller's less the painter's own few pushed words. */
    return (uint32_t)((const char *)paint_sp - (const volatile char *)lowest_touched());
}

uint32_t gadpp_port_stack_depth(void)
{
    if (paint_top == 0)
        return 0;
    return (uint32_t)((const char *)&_estack - (const volatile char *)lowest_touched());
}

uint32_t gadpp_port_stack_size(void)
{
    return (uint32_t)((char *)&_estack - (char *)&__stack_guard_end);
}
