/*
 * measure_none.c - measure.h for the host: an x86-64 instruction or stack
 * figure would not say anything about the target, so none is made.
 */
#include "measure.h"

const char *vec_measure_target(void) { return "host"; }
int vec_measure_available(void) { return 0; }
void vec_measure_begin(void) {}
int vec_measure_end(unsigned long *stack_call, unsigned long *stack_total,
                     unsigned long *insns)
{
    *stack_call = 0;
    *stack_total = 0;
    *insns = 0;
    return 0;
}
