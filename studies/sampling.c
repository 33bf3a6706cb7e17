/*
 * sampling.c - statistics for the studies.  Their random numbers and
 * Latin hypercubes are the optimiser's (optim/sample.h: GSL mt19937,
 * sample_lhs), the normal quantile GSL's gsl_cdf_ugaussian_Pinv.
 *
 * Formulas used here:
 *   percentiles of type 7 (Hyndman & Fan 1996): x_(h) with h = (n-1) p,
 *   linear between neighbours; std with n - 1.
 */
#include "studies/study_impl.h"
#include "base/alloc.h"
#include "base/units.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Statistics                                                               */
/* ------------------------------------------------------------------------ */

int study_cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double percentile_sorted(const double *v, int n, double p)
{
  if (n == 1) return v[0];
  double h = (double)(n - 1) * p;
  int lo = (int)floor(h);
  if (lo >= n - 1) return v[n - 1];
  return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

void study_stats_of(const double *v, int n, study_stats *st)
{
  const double nan = (double)NAN;
  st->count = 0;
  st->mean = st->std = st->min = st->max = st->p05 = st->p50 = st->p95 = nan;
  double *s = gs_malloc((size_t)(n > 0 ? n : 1) * sizeof *s);
  if (!s) return;
  int m = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) s[m++] = v[i];
  if (m > 0) {
    qsort(s, (size_t)m, sizeof *s, study_cmp_double);
    double sum = 0.0;
    for (int i = 0; i < m; i++) sum += s[i];
    double mean = sum / (double)m, ss = 0.0;
    for (int i = 0; i < m; i++) ss += (s[i] - mean) * (s[i] - mean);
    st->count = m;
    st->mean = mean;
    st->std = m > 1 ? sqrt(ss / (double)(m - 1)) : 0.0;
    st->min = s[0];
    st->max = s[m - 1];
    st->p05 = percentile_sorted(s, m, 0.05);
    st->p50 = percentile_sorted(s, m, 0.50);
    st->p95 = percentile_sorted(s, m, 0.95);
  }
  gs_free(s);
}
