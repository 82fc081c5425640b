/*
 * stats.h - percentiles and the median of measured samples, one definition
 * for every figure the tree reports: the benchmark (bench/), the
 * firmware check (tests/actors/fwcheck), run logs (tools/simview/runlog.c) and the
 * base station's summary.json (basestation/bs_node.c).
 *
 * The definition is the nearest rank: the p-quantile of n sorted values is
 * the value of rank ceil(p * n) (clamped to 1..n), so the median of an even
 * count is the lower of the middle pair, not their mean. Chosen because a
 * reported latency or plan time is then always one that was measured (a
 * mean of two may fall in a gap no run ever had), because three of the four
 * earlier copies already used it (the bench alone averaged the middle pair),
 * and because tools/sim/paper-tables' medians over runs use it too. For an
 * odd count both definitions agree.
 *
 * Reentrant; nothing here allocates.
 */
#ifndef GADPP_HOST_STATS_H
#define GADPP_HOST_STATS_H

#ifdef __cplusplus
extern "C" {
#endif

/// Sorts v[0..n) ascending in place (n <= 0: nothing). v must hold no NaN.
void gadpp_stats_sort(double *v, int n);

/// The nearest-rank p-quantile (p in [0, 1]; 0.95 for a p95) of values
/// already sorted ascending: sorted[ceil(p * n) - 1], the rank clamped to
/// 1..n. Returns NAN for n <= 0, a NULL array or p outside [0, 1] (or NaN).
double gadpp_stats_rank(const double *sorted, int n, double p);

/// gadpp_stats_rank(sorted, n, 0.5): the lower middle value for even n.
double gadpp_stats_median(const double *sorted, int n);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_STATS_H */
