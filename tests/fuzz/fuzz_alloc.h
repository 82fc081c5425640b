/*
 * fuzz_alloc.h - force-included (-include) into lcm-gen's code for the
 * fuzz_decode_* targets only: its malloc calls go to fz_malloc, which
 * records every block, so that the harness can free what a failed decode
 * leaves behind (lcm-gen 1.3.1 leaks it; see fuzz_decode.c). Then leak
 * detection stays on for the decoders too, and long runs do not grow.
 * Blocks larger than FZ_ALLOC_MAX come back NULL, as from a machine without
 * that much memory: no input of the run's -max_len could fill one.
 */
#ifndef GADPP_FUZZ_ALLOC_H
#define GADPP_FUZZ_ALLOC_H

#include <stddef.h>
#include <stdlib.h>

#define FZ_ALLOC_MAX (16u << 20)

void *fz_malloc(size_t n);
/* Forgets every recorded block (a decode succeeded: its cleanup frees them). */
void fz_alloc_forget(void);
/* Frees every recorded block (a decode failed and leaked them). */
void fz_alloc_release(void);

#define malloc(n) fz_malloc(n)

#endif /* GADPP_FUZZ_ALLOC_H */
