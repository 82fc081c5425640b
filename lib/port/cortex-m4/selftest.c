/*
 * selftest.c - checks that the port does what the measurements and tests
 * built on it assume (make test-port-m4, under QEMU with -icount shift=0):
 * .data copied and .bss zeroed, the FPU on, SysTick counting instructions
 * at GADPP_PORT_INSNS_PER_TICK across its 24-bit wrap, the stack meter
 * exact to a few words, and a fault reported with exit status 99.
 *
 * Prints "selftest: ok" and then faults on purpose (udf, a UsageFault): the
 * make target wants both that line and the fault report, and exit status
 * 99. Built with -DSELFTEST_OVERFLOW it instead recurses until the thread
 * stack hits its MPU guard, which must be reported as a stack overflow.
 */
#include <stdint.h>
#include <stdio.h>
#include "port.h"

#ifdef SELFTEST_OVERFLOW
/* Each level keeps 64 bytes live across the call, so it cannot become a
 * loop, and eventually writes into the guard. */
static __attribute__((noinline)) uint32_t recurse(uint32_t n)
{
    volatile uint32_t pad[16];
    pad[0] = n;
    pad[15] = n + 1u;
    return n == 0 ? pad[0] : recurse(n - 1u) + pad[15];
}

int main(void)
{
    printf("selftest: recursing into the stack guard\n");
    fflush(stdout);
    printf("selftest: recursion returned %lu: the guard did not stop it\n",
           (unsigned long)recurse(0xffffffffu));
    return 2;
}
#else

static int failures;
static uint32_t data_word = 0x12345678u;
static uint32_t bss_words[64];
static volatile float fpu_in = 1.5f;

static void check(int ok, const char *what, unsigned long got, unsigned long want)
{
    printf("selftest: %-40s got %10lu want %10lu %s\n", what, got, want, ok ? "ok" : "FAILED");
    failures += !ok;
}

/* "subs; bne" is 2 instructions per iteration. */
static uint64_t loop_insns(uint32_t n)
{
    uint64_t t0, t1;
    t0 = gadpp_port_ticks();
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    t1 = gadpp_port_ticks();
    return (t1 - t0) * GADPP_PORT_INSNS_PER_TICK;
}

/* Touches the top `n` bytes of a 4 KiB frame (the stack grows down, so
 * buf[0] is the deepest byte): the meter must see n plus saved registers. */
static __attribute__((noinline)) uint32_t use_stack(uint32_t n)
{
    volatile uint8_t buf[4096];
    uint32_t i, sum = 0;
    for (i = 0; i < n && i < sizeof buf; i++)
        buf[sizeof buf - 1 - i] = (uint8_t)i;
    for (i = 0; i < n && i < sizeof buf; i++)
        sum += buf[sizeof buf - 1 - i];
    return sum;
}

static unsigned long within(uint64_t got, uint64_t want, uint64_t slack)
{
    return got + slack >= want && got <= want + slack;
}

int main(void)
{
    uint32_t i, nonzero = 0, peak;
    uint64_t insns;

    for (i = 0; i < 64; i++)
        nonzero |= bss_words[i];
    check(data_word == 0x12345678u, ".data copied from flash", data_word, 0x12345678u);
    check(nonzero == 0, ".bss zeroed", nonzero, 0);
    check(fpu_in * fpu_in == 2.25f, "FPU enabled (1.5f * 1.5f == 2.25f)",
          (unsigned long)(fpu_in * fpu_in * 100.0f), 225);

    gadpp_port_ticks_start();
    /* Tick resolution is 40 instructions, plus the calls around the loop. */
    insns = loop_insns(1000000u);
    check(within(insns, 2000000u, 200), "SysTick: 2 M instructions", (unsigned long)insns,
          2000000ul);
    /* 2^24 ticks are 671 M instructions: 400 M iterations cross a wrap. */
    insns = loop_insns(400000000u);
    check(within(insns, 800000000u, 200), "SysTick across the 24-bit wrap",
          (unsigned long)insns, 800000000ul);

    check(gadpp_port_stack_size() == 32768u - 256u, "usable stack (32 KiB less the guard)",
          gadpp_port_stack_size(), 32768ul - 256ul);
    gadpp_port_stack_paint();
    (void)use_stack(3000u);
    peak = gadpp_port_stack_peak();
    /* Saved registers above the buffer, less the painter's own pushes:
     * the mark is within a few words of 3000. */
    check(peak >= 3000u - 16u && peak <= 3000u + 64u, "stack meter, 3000 bytes touched", peak,
          3000ul);
    check(gadpp_port_stack_depth() > peak, "stack depth from the top > peak",
          gadpp_port_stack_depth(), peak);

    if (failures) {
        printf("selftest: %d FAILED\n", failures);
        return 1;
    }
    printf("selftest: ok, now faulting on purpose\n");
    fflush(stdout);
    __asm volatile("udf #0");
    printf("selftest: the fault did not stop the program\n");
    return 2;
}
#endif
