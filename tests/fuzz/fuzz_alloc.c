/*
 * fuzz_alloc.c - the malloc recorder behind fuzz_alloc.h, shared by every
 * target that links the malloc-recording copy of lcm-gen's code (the
 * fuzz_decode_* targets and fuzz_msg_wire).
 */
#include "fuzz_alloc.h"
#undef malloc /* the recorder itself calls the real one */

#include <stdlib.h>

/* The blocks the generated decoder took during the current input. */
static void *blocks[1 << 16];
static size_t n_blocks;

void *fz_malloc(size_t n)
{
    void *p;
    if (n > FZ_ALLOC_MAX || n_blocks == sizeof blocks / sizeof blocks[0])
        return NULL;
    if ((p = malloc(n)) != NULL)
        blocks[n_blocks++] = p;
    return p;
}

void fz_alloc_forget(void)
{
    n_blocks = 0;
}

void fz_alloc_release(void)
{
    while (n_blocks > 0)
        free(blocks[--n_blocks]);
}
