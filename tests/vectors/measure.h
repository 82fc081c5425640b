/*
 * measure.h - what the test-vector program asks of the machine it runs on
 * besides printf: the cost of one call (stack high-water mark and
 * instructions). The Cortex-M4F build measures (measure_m4.c, through the
 * port); the host build has nothing comparable and says so (measure_none.c).
 * Whatever these return is printed on "info" lines only, which the
 * host/target comparison skips.
 */
#ifndef VEC_MEASURE_H
#define VEC_MEASURE_H

/// Name of the machine, for the info lines.
const char *vec_measure_target(void);

/// 1 when vec_measure_begin/end report real figures, else 0.
int vec_measure_available(void);

/// Starts a measurement: paints the free stack and reads the counter. Call
/// from the function that then makes the call to measure.
void vec_measure_begin(void);

/// Ends it: *stack_call = peak stack used below the caller since begin,
/// *stack_total = deepest the stack has been from its top (the region the
/// whole program needs for it), *insns = instructions executed since begin.
/// All 0 when not available. Returns 0, or -1 when the stack region was
/// used to its very end (the figure is then a floor, and memory below the
/// stack may have been overwritten).
int vec_measure_end(unsigned long *stack_call, unsigned long *stack_total,
                     unsigned long *insns);

#endif
