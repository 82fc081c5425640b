/*
 * stats.c - nearest-rank percentiles (see gadpp_host/stats.h).
 */
#include <gadpp_host/stats.h>

#include <math.h>
#include <stdlib.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

void gadpp_stats_sort(double *v, int n)
{
    if (v && n > 1)
        qsort(v, (size_t)n, sizeof *v, cmp_double);
}

double gadpp_stats_rank(const double *sorted, int n, double p)
{
    /* The same expression every earlier copy used, so figures that were
     * nearest-rank keep their last bit (0.95 * 20 rounds to exactly 19). */
    int k;
    if (!sorted || n <= 0 || !(p >= 0 && p <= 1))
        return NAN;
    k = (int)ceil(p * n) - 1;
    if (k < 0)
        k = 0;
    if (k > n - 1)
        k = n - 1;
    return sorted[k];
}

double gadpp_stats_median(const double *sorted, int n)
{
    return gadpp_stats_rank(sorted, n, 0.5);
}
