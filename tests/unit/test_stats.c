/* test_stats.c - nearest-rank percentiles and the median (gadpp_host/stats.h),
 * the one definition behind every reported median and p95. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include <gadpp_host/stats.h>

static void test_sort(void **state)
{
    double v[7] = { 3, -1, 2.5, 0, 2.5, 10, -7 };
    int i;
    (void)state;
    gadpp_stats_sort(v, 7);
    for (i = 1; i < 7; i++)
        assert_true(v[i - 1] <= v[i]);
    assert_true(v[0] == -7 && v[6] == 10);
    gadpp_stats_sort(NULL, 0);      /* nothing to do, no crash */
    gadpp_stats_sort(v, -3);
}

static void test_median_nearest_rank(void **state)
{
    double odd[5] = { 1, 2, 3, 4, 5 }, even[4] = { 1, 2, 3, 10 }, one[1] = { 42 };
    (void)state;
    assert_true(gadpp_stats_median(odd, 5) == 3);
    /* Even count: the lower middle value, a measured one, not (2 + 3) / 2. */
    assert_true(gadpp_stats_median(even, 4) == 2);
    assert_true(gadpp_stats_median(one, 1) == 42);
    assert_true(isnan(gadpp_stats_median(odd, 0)));
    assert_true(isnan(gadpp_stats_median(NULL, 3)));
}

static void test_rank(void **state)
{
    double v[20], w[100];
    int i;
    (void)state;
    for (i = 0; i < 20; i++)
        v[i] = i + 1;               /* 1..20 */
    for (i = 0; i < 100; i++)
        w[i] = i + 1;
    assert_true(gadpp_stats_rank(v, 20, 0.95) == 19);   /* rank ceil(19.0) */
    assert_true(gadpp_stats_rank(w, 100, 0.95) == 95);
    assert_true(gadpp_stats_rank(w, 19, 0.95) == 19);   /* ceil(18.05): the largest */
    assert_true(gadpp_stats_rank(v, 20, 0) == 1);       /* clamped to rank 1 */
    assert_true(gadpp_stats_rank(v, 20, 1) == 20);
    assert_true(gadpp_stats_rank(v, 20, 0.05) == 1);
    assert_true(gadpp_stats_rank(v, 20, 0.051) == 2);
    assert_true(isnan(gadpp_stats_rank(v, 20, 1.5)));
    assert_true(isnan(gadpp_stats_rank(v, 20, -0.1)));
    assert_true(isnan(gadpp_stats_rank(v, 20, NAN)));
    assert_true(isnan(gadpp_stats_rank(v, -1, 0.5)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sort),
        cmocka_unit_test(test_median_nearest_rank),
        cmocka_unit_test(test_rank),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
