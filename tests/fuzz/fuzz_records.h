/*
 * fuzz_records.h - how the stateful fuzz targets read their input: a
 * sequence of records, each a selector byte, a 16-bit little-endian length
 * and that many payload bytes. A length past the end takes what is left, so
 * truncated messages come for free; the selector says what the record is
 * (which channel, a clock tick, ...) modulo the target's choices.
 *
 * One input is a whole episode (a node hearing several messages, a robot
 * judging several paths), which is what reaches replay tracking, elections
 * and plan ordering. Header-only, static functions: one copy per target.
 */
#ifndef GADPP_FUZZ_RECORDS_H
#define GADPP_FUZZ_RECORDS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct fz_reader {
    const uint8_t *p;
    size_t left;
} fz_reader;

typedef struct fz_record {
    uint8_t sel;
    const uint8_t *data;
    size_t len;
} fz_record;

/* A big-endian int64 (the LCM wire order) at p: header fields of a record
 * read straight from its bytes (offsets in gadpp/auth.h). */
static int64_t fz_be64(const uint8_t *p)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; i++)
        v = v << 8 | p[i];
    return (int64_t)v;
}

/* 1 with the next record in *r, 0 at the end of the input. */
static int fz_next(fz_reader *in, fz_record *r)
{
    size_t n;
    if (in->left < 3)
        return 0;
    r->sel = in->p[0];
    n = (size_t)in->p[1] | ((size_t)in->p[2] << 8);
    in->p += 3;
    in->left -= 3;
    if (n > in->left)
        n = in->left;
    r->data = in->p;
    r->len = n;
    in->p += n;
    in->left -= n;
    return 1;
}

/* A property of the code under test does not hold: report and abort, so
 * that libFuzzer keeps the input as a crash. */
#define FZ_CHECK(cond, ...)                                          \
    do {                                                             \
        if (!(cond)) {                                               \
            fprintf(stderr, "fuzz property failed: %s: ", #cond);    \
            fprintf(stderr, __VA_ARGS__);                            \
            fputc('\n', stderr);                                     \
            abort();                                                 \
        }                                                            \
    } while (0)

#endif /* GADPP_FUZZ_RECORDS_H */
