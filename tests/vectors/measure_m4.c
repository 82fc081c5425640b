/*
 * measure_m4.c - measure.h on the Cortex-M4F (QEMU mps2-an386), through the
 * port's stack meter and SysTick counter. The instruction count is exact to
 * GADPP_PORT_INSNS_PER_TICK instructions when QEMU runs with -icount shift=0
 * (tests/vectors/vectors.mk always does).
 */
#include <stdint.h>
#include "measure.h"
#include "port.h"

static uint64_t t0;

const char *vec_measure_target(void) { return "cortex-m4f-mps2-an386"; }
int vec_measure_available(void) { return 1; }

void vec_measure_begin(void)
{
    gadpp_port_ticks_start();
    gadpp_port_stack_paint();
    t0 = gadpp_port_ticks();
}

int vec_measure_end(unsigned long *stack_call, unsigned long *stack_total,
                     unsigned long *insns)
{
    uint64_t t1 = gadpp_port_ticks();
    *stack_call = (unsigned long)gadpp_port_stack_peak();
    *stack_total = (unsigned long)gadpp_port_stack_depth();
    *insns = (unsigned long)((t1 - t0) * GADPP_PORT_INSNS_PER_TICK);
    return *stack_total >= gadpp_port_stack_size() ? -1 : 0;
}
