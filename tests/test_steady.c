/* test_steady.c - steady-state detector on synthetic window sequences whose
 * changes are computed by hand. */
#include "steady.h"

#include <criterion/criterion.h>
#include <math.h>

/* m_i / base = 1 + 0.5^(i+1): relative changes (to the larger, previous
 * value) 0.1667, 0.1, 0.0556, 0.0294, 0.01515, 0.00769, 0.00388, 0.00195 at
 * windows 1..8 (window 8: 0.5^9 / (1 + 0.5^8) = 0.00194553).  With tol 1%
 * and k = 3 the changes of windows 6, 7, 8 are the first three below it:
 * steady at window 8 (the 9th pushed). */
static double decay(int i) { return 1.0 + pow(0.5, (double)(i + 1)); }

Test(steady_detector, geometric_transient_stops_at_expected_window)
{
  steady_detector d;
  steady_init(&d, 3, 0.01, NULL);
  int at = -1;
  for (int i = 0; i < 20 && at < 0; i++) {
    double m[STEADY_METRICS] = {2.371 * decay(i), 612.3, 3.17e-5};
    if (steady_push(&d, m)) at = i;
  }
  cr_assert_eq(at, 8, "steady at window %d", at);
  cr_assert_float_eq(d.change[0], 0.00194552529183, 1e-12, "%.12g", d.change[0]);
  cr_assert_eq(d.worst_metric, 0);
}

Test(steady_detector, slowest_metric_decides)
{
  /* a_rms settles at once; the cage speed follows the same decay shifted by
   * four windows: steady four windows later (window 12). */
  steady_detector d;
  steady_init(&d, 3, 0.01, NULL);
  int at = -1;
  for (int i = 0; i < 30 && at < 0; i++) {
    double m[STEADY_METRICS] = {0.883, 612.3 * decay(i < 4 ? 0 : i - 4), 3.17e-5 * decay(i)};
    if (steady_push(&d, m)) at = i;
  }
  cr_assert_eq(at, 12, "steady at window %d", at);
}

Test(steady_detector, oscillation_never_steady)
{
  steady_detector d;
  steady_init(&d, 3, 0.01, NULL);
  for (int i = 0; i < 50; i++) {
    double m[STEADY_METRICS] = {1.13, 612.3 * (1.0 + (i % 2 ? 0.0213 : -0.0213)), 3.17e-5};
    cr_assert_eq(steady_push(&d, m), 0, "steady at %d", i);
  }
  cr_assert_eq(d.worst_metric, 1);
  cr_assert_float_eq(d.worst, 0.0426 / 1.0213, 1e-12, "%.12g", d.worst);
}

Test(steady_detector, floor_and_k_equal_one)
{
  /* an offset that jitters around zero by 2e-9 m is steady against a 1 um
   * floor; without the floor it never is */
  double fl[STEADY_METRICS] = {0.0, 0.0, 1e-6};
  steady_detector a, b;
  steady_init(&a, 1, 0.01, fl);
  steady_init(&b, 1, 0.01, NULL);
  int sa = 0, sb = 0;
  for (int i = 0; i < 10; i++) {
    double m[STEADY_METRICS] = {0.517, 1044.0, (i % 2 ? 1.0 : -1.0) * 1.1e-9};
    sa |= steady_push(&a, m) << i;
    sb |= steady_push(&b, m);
  }
  cr_assert_eq(sa & 1, 0, "one window alone cannot be steady");
  cr_assert_eq((sa >> 1) & 1, 1, "k = 1: steady at the second window");
  cr_assert_eq(sb, 0);
}

Test(steady_detector, nan_restarts_count)
{
  steady_detector d;
  steady_init(&d, 2, 0.01, NULL);
  double good[STEADY_METRICS] = {0.31, 700.0, 1e-5};
  double bad[STEADY_METRICS] = {NAN, 700.0, 1e-5};
  cr_assert_eq(steady_push(&d, good), 0);
  cr_assert_eq(steady_push(&d, good), 0);
  cr_assert_eq(steady_push(&d, bad), 0);
  cr_assert_eq(steady_push(&d, good), 0);
  cr_assert_eq(steady_push(&d, good), 0);
  cr_assert_eq(steady_push(&d, good), 1);
}
