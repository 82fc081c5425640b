/*
 * planner_ga.c - the GA's operators on the sorted-list chromosome (paper
 * section 3.3): bit flip, one-point crossover, roulette-wheel selection.
 *
 * The paper's chromosome is a bit string with one gene per field cell. On a
 * 200 x 200 field that is 40000 genes, of which a path uses a few dozen; the
 * list of set genes, kept sorted by cell index, carries exactly the same
 * information, and every operator below is the paper's operator on the bit
 * string, written for the list:
 *  - flipping gene i inserts i into the list or removes it;
 *  - one-point crossover at j keeps the prefix of cells < j of one parent
 *    and the suffix of cells >= j of the other: a merge at the split point.
 */
#include <gadpp/planner.h>
#include "planner_ga.h"
#include <gadpp/error.h>
#include "util.h"

/* First position whose gene is >= cell. */
static int lower_bound(const gadpp_chrom *c, int32_t cell)
{
    int lo = 0, hi = c->n;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (c->genes[mid] < cell)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

int gadpp_chrom_has(const gadpp_chrom *c, int32_t cell)
{
    int i = lower_bound(c, cell);
    return i < c->n && c->genes[i] == cell;
}

int gadpp_chrom_flip(gadpp_chrom *c, int32_t cell)
{
    int i, k;
    if (!c || cell < 0)
        return GADPP_ERR_INVAL;
    i = lower_bound(c, cell);
    if (i < c->n && c->genes[i] == cell) {
        for (k = i; k + 1 < c->n; k++)
            c->genes[k] = c->genes[k + 1];
        c->n--;
        return 0;
    }
    if (c->n >= c->cap)
        return GADPP_ERR_NOSPC;
    for (k = c->n; k > i; k--)
        c->genes[k] = c->genes[k - 1];
    c->genes[i] = cell;
    c->n++;
    return 1;
}

/* Prefix of `lo` below j, then suffix of `hi` from j on, into out. */
static int splice(const gadpp_chrom *lo, const gadpp_chrom *hi, int32_t j, gadpp_chrom *out)
{
    int a = lower_bound(lo, j), b = lower_bound(hi, j), k, n = a + (hi->n - b);
    if (n > out->cap)
        return GADPP_ERR_NOSPC;
    for (k = 0; k < a; k++)
        out->genes[k] = lo->genes[k];
    for (k = b; k < hi->n; k++)
        out->genes[a + k - b] = hi->genes[k];
    out->n = n;
    return 0;
}

int gadpp_chrom_crossover(const gadpp_chrom *a, const gadpp_chrom *b, int32_t j,
                          gadpp_chrom *child1, gadpp_chrom *child2)
{
    int rc;
    if (!a || !b || !child1 || !child2)
        return GADPP_ERR_INVAL;
    rc = splice(a, b, j, child1);
    if (rc < 0)
        return rc;
    return splice(b, a, j, child2);
}

int gadpp_chrom_copy(gadpp_chrom *dst, const gadpp_chrom *src)
{
    int k;
    if (src->n > dst->cap)
        return GADPP_ERR_NOSPC;
    for (k = 0; k < src->n; k++)
        dst->genes[k] = src->genes[k];
    dst->n = src->n;
    return 0;
}

int gadpp_chrom_equal(const gadpp_chrom *a, const gadpp_chrom *b)
{
    int k;
    if (a->n != b->n)
        return 0;
    for (k = 0; k < a->n; k++)
        if (a->genes[k] != b->genes[k])
            return 0;
    return 1;
}

static gadpp_real weight(gadpp_real f)
{
    return (f > GADPP_REAL(0.0) && gadpp_isfinite(f)) ? f : GADPP_REAL(0.0);
}

int gadpp_roulette(const gadpp_real *fitness, int n, gadpp_rng *rng)
{
    gadpp_real sum = GADPP_REAL(0.0), spin, acc = GADPP_REAL(0.0);
    int i, last = -1;
    if (!fitness || !rng || n < 1)
        return -1;
    for (i = 0; i < n; i++)
        sum += weight(fitness[i]);
    if (!(sum > GADPP_REAL(0.0)))
        return (int)gadpp_rng_below(rng, (uint32_t)n);
    spin = gadpp_rng_uniform(rng) * sum;
    for (i = 0; i < n; i++) {
        gadpp_real w = weight(fitness[i]);
        if (w <= GADPP_REAL(0.0))
            continue;
        acc += w;
        last = i;
        if (spin < acc)
            return i;
    }
    /* Rounding can leave spin a hair above the running sum: the last slot
     * with a non-zero weight takes it. */
    return last;
}
