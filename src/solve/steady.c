/*
 * steady.c - steady-state detector (see steady.h for the test and why;
 * shared/MODEL.md section 12).
 */
#include "solve/steady.h"

#include <math.h>

void steady_init(steady_detector *d, int k, double tol, const double *floor)
{
  d->k = k < 1 ? 1 : (k > STEADY_MAX_K ? STEADY_MAX_K : k);
  d->tol = tol;
  for (int j = 0; j < STEADY_METRICS; j++) {
    d->floor[j] = floor ? fabs(floor[j]) : 0.0;
    d->change[j] = NAN;
    d->allowance[j] = NAN;
  }
  d->windows = 0;
  d->head = 0;
  d->worst = NAN;
  d->worst_metric = -1;
  d->failed_metric = -1;
  d->steady = 0;
}

int steady_min_windows(const steady_detector *d) { return 2 * d->k; }

/* The test of steady.h on the last 2k windows; 1 when every metric passes. */
static int two_block_test(steady_detector *d)
{
  const int k = d->k, n = 2 * k;
  int pass = 1;
  double worst_ratio = 0.0;
  d->worst = 0.0;
  d->worst_metric = 0;
  d->failed_metric = -1;
  for (int j = 0; j < STEADY_METRICS; j++) {
    double a = 0.0, b = 0.0;
    /* slot (head + i) mod n holds the i-th oldest window */
    for (int i = 0; i < n; i++) {
      double v = d->hist[(d->head + i) % n][j];
      if (i < k) a += v;
      else b += v;
    }
    a /= k;
    b /= k;
    double ss = 0.0;
    for (int i = 0; i < n; i++) {
      double v = d->hist[(d->head + i) % n][j] - (i < k ? a : b);
      ss += v * v;
    }
    double s = n > 2 ? sqrt(ss / (n - 2)) : 0.0;
    double den = fmax(fmax(fabs(a), fabs(b)), d->floor[j]);
    double diff = fabs(b - a);
    double allow = fmax(d->tol * den, STEADY_Z * s * sqrt(2.0 / k));
    d->change[j] = den > 0.0 ? diff / den : 0.0;
    d->allowance[j] = den > 0.0 ? allow / den : 0.0;
    if (diff > allow) {
      pass = 0;
      double ratio = allow > 0.0 ? diff / allow : (double)INFINITY;
      if (d->failed_metric < 0 || ratio > worst_ratio) {
        worst_ratio = ratio;
        d->failed_metric = j;
      }
    }
    if (d->change[j] > d->worst) {
      d->worst = d->change[j];
      d->worst_metric = j;
    }
  }
  return pass;
}

int steady_push(steady_detector *d, const double m[STEADY_METRICS])
{
  if (d->steady) return 1;
  int finite = 1;
  for (int j = 0; j < STEADY_METRICS; j++) finite = finite && isfinite(m[j]);
  if (!finite) {
    d->windows = 0;
    d->head = 0;
    d->worst = INFINITY;
    return 0;
  }
  const int n = 2 * d->k;
  for (int j = 0; j < STEADY_METRICS; j++) d->hist[d->head][j] = m[j];
  d->head = (d->head + 1) % n;
  if (d->windows < n) d->windows++;
  if (d->windows == n && two_block_test(d)) d->steady = 1;
  return d->steady;
}

const char *steady_metric_name(int j)
{
  switch (j) {
  case 0: return "window a_rms";
  case 1: return "mean cage speed";
  case 2: return "mean inner ring offset";
  default: return "metric";
  }
}
