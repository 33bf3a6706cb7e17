/* test_steady.c - steady-state detector (src/solve/steady.h) on synthetic window
 * sequences whose answer was worked out independently (a separate
 * two-block-test script over the same sequences): a noise-free geometric
 * transient, a slower metric, a pure drift, stationary scatter, a decaying
 * transient under scatter, an alternating sequence, and non-finite input. */
#include "solve/steady.h"

#include <criterion/criterion.h>
#include <math.h>

/* First window (0-based) at which the detector says steady, -1 if never. */
static int first_steady(int k, double tol, int count, double (*f)(int, int, void *), void *ctx)
{
  steady_detector d;
  steady_init(&d, k, tol, NULL);
  for (int i = 0; i < count; i++) {
    double m[STEADY_METRICS] = {f(i, 0, ctx), f(i, 1, ctx), f(i, 2, ctx)};
    if (steady_push(&d, m)) return i;
  }
  return -1;
}

static double geometric(int i, int j, void *ctx)
{
  (void)ctx;
  return j == 0 ? 50.0 * (1.0 + 0.5 * pow(0.6, i)) : (j == 1 ? 100.0 : 1e-5);
}

static double two_rates(int i, int j, void *ctx)
{
  (void)ctx;
  return j == 0 ? 50.0 * (1.0 + 0.5 * pow(0.6, i)) : (j == 1 ? 100.0 * (1.0 + 0.3 * pow(0.8, i)) : 1e-5);
}

static double drift(int i, int j, void *ctx)
{
  (void)ctx;
  return j == 0 ? 50.0 * (1.0 + 0.02 * i) : (j == 1 ? 100.0 : 1e-5);
}

/* Deterministic uniform scatter u in [-1/2, 1/2) from an LCG, +-7%. */
static double lcg_u(int i)
{
  unsigned long long x = 12345;
  for (int n = 0; n <= i; n++) x = (1103515245ULL * x + 12345ULL) % 2147483648ULL;
  return (double)x / 2147483648.0 - 0.5;
}

static double scatter(int i, int j, void *ctx)
{
  (void)ctx;
  return j == 0 ? 50.0 * (1.0 + 0.14 * lcg_u(i)) : (j == 1 ? 100.0 : 1e-5);
}

static double decay_scatter(int i, int j, void *ctx)
{
  (void)ctx;
  return j == 0 ? 50.0 * (1.0 + 2.0 * pow(0.5, i) + 0.14 * lcg_u(i)) : (j == 1 ? 100.0 : 1e-5);
}

static double alternating(int i, int j, void *ctx)
{
  (void)ctx;
  return j == 0 ? 50.0 * (i % 2 == 0 ? 1.2 : 0.8) : (j == 1 ? 100.0 : 1e-5);
}

Test(steady_detector, geometric_transient_waits_then_stops)
{
  cr_assert_eq(first_steady(3, 0.01, 40, geometric, NULL), 12);
}

Test(steady_detector, slowest_metric_decides)
{
  cr_assert_eq(first_steady(3, 0.01, 60, two_rates, NULL), 17);
}

Test(steady_detector, drift_is_never_steady)
{
  cr_assert_eq(first_steady(3, 0.01, 40, drift, NULL), -1);
}

Test(steady_detector, stationary_scatter_is_steady_at_first_test)
{
  /* 2k = 6 windows are needed: window index 5 */
  cr_assert_eq(first_steady(3, 0.01, 40, scatter, NULL), 5);
  cr_assert_eq(first_steady(3, 0.01, 40, alternating, NULL), 5);
}

Test(steady_detector, transient_under_scatter_waits)
{
  cr_assert_eq(first_steady(3, 0.01, 40, decay_scatter, NULL), 7);
}

Test(steady_detector, reports_the_worst_metric)
{
  steady_detector d;
  steady_init(&d, 2, 0.01, NULL);
  for (int i = 0; i < 4; i++) {
    double m[STEADY_METRICS] = {50.0, 100.0 * (1.0 + 0.1 * i), 1e-5};
    steady_push(&d, m);
  }
  /* cage speed 100, 110 | 120, 130: |B - A| / B = 20 / 125 */
  cr_assert_eq(d.worst_metric, 1);
  cr_assert_float_eq(d.worst, 20.0 / 125.0, 1e-12);
  cr_assert_eq(d.steady, 0);
  cr_assert_eq(steady_min_windows(&d), 4);
}

Test(steady_detector, nan_restarts_count)
{
  steady_detector d;
  steady_init(&d, 1, 0.01, NULL);
  double good[STEADY_METRICS] = {50.0, 100.0, 1e-5};
  double bad[STEADY_METRICS] = {NAN, 100.0, 1e-5};
  cr_assert_eq(steady_push(&d, good), 0);
  cr_assert_eq(steady_push(&d, bad), 0);
  cr_assert_eq(steady_push(&d, good), 0, "a NaN window must restart the history");
  cr_assert_eq(steady_push(&d, good), 1);
}

Test(steady_detector, floor_keeps_near_zero_metric_steady)
{
  /* an offset jittering about zero by 2e-9 m is steady against a 1 um floor */
  double fl[STEADY_METRICS] = {0.0, 0.0, 1e-6};
  steady_detector a;
  steady_init(&a, 1, 0.01, fl);
  double m0[STEADY_METRICS] = {50.0, 100.0, 2e-9};
  double m1[STEADY_METRICS] = {50.0, 100.0, -2e-9};
  cr_assert_eq(steady_push(&a, m0), 0);
  cr_assert_eq(steady_push(&a, m1), 1);
}
