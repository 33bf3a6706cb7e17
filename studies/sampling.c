/*
 * sampling.c - random numbers, Latin hypercube, normal quantile and
 * statistics for the studies.
 *
 * Formulas used here:
 *   splitmix64 (seeding) and xoshiro256** (Blackman & Vigna, "Scrambled
 *   linear pseudorandom number generators", 2018), uniform doubles from the
 *   top 53 bits;
 *   Latin hypercube u_ij = (pi_j(i) + U_ij) / N, pi_j a uniform random
 *   permutation of 0..N-1 per dimension (McKay, Beckman & Conover 1979);
 *   inverse normal CDF: P. J. Acklam's rational approximation refined by one
 *   Halley step with erfc (relative error about 1e-15);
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
/* Random numbers, LHS, normal quantile, statistics                         */
/* ------------------------------------------------------------------------ */

static uint64_t splitmix64(uint64_t *x)
{
  uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void study_rng_seed(study_rng *r, uint64_t seed)
{
  uint64_t x = seed;
  for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k)
{
  return (x << k) | (x >> (64 - k));
}

uint64_t study_rng_next(study_rng *r)
{
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double study_rng_uniform(study_rng *r)
{
  return (double)(study_rng_next(r) >> 11) * 0x1.0p-53;
}

int study_rng_int(study_rng *r, int n)
{
  uint64_t un = (uint64_t)n;
  uint64_t lim = UINT64_MAX - UINT64_MAX % un;
  uint64_t x;
  do x = study_rng_next(r);
  while (x >= lim);
  return (int)(x % un);
}

gs_status study_lhs(study_rng *r, int n, int dim, double *u, gs_error *err)
{
  if (n < 1 || dim < 1) return gs_error_set(err, GS_EINPUT, "lhs: need n >= 1 and dim >= 1");
  int *perm = gs_malloc((size_t)n * sizeof *perm);
  if (!perm) return gs_error_set(err, GS_ENOMEM, "lhs: out of memory");
  for (int j = 0; j < dim; j++) {
    for (int i = 0; i < n; i++) perm[i] = i;
    for (int i = n - 1; i > 0; i--) {
      int k = study_rng_int(r, i + 1);
      int t = perm[i];
      perm[i] = perm[k];
      perm[k] = t;
    }
    for (int i = 0; i < n; i++) {
      double x = study_rng_uniform(r);
      if (x <= 0.0) x = 0x1.0p-54; /* open interval: never hit a stratum edge */
      u[i * dim + j] = ((double)perm[i] + x) / (double)n;
    }
  }
  gs_free(perm);
  return GS_OK;
}

double study_norm_inv(double p)
{
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                             -2.759285104469687e+02, 1.383577518672690e+02,
                             -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                             -1.556989798598866e+02, 6.680131188771972e+01,
                             -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                             -2.400758277161838e+00, -2.549732539343734e+00,
                             4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                             2.445134137142996e+00, 3.754408661907416e+00};
  if (!(p > 0.0 && p < 1.0)) return p == 0.0 ? -(double)INFINITY : p == 1.0 ? (double)INFINITY : (double)NAN;
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    double q = sqrt(-2.0 * log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - plow) {
    double q = p - 0.5, rr = q * q;
    x = (((((a[0] * rr + a[1]) * rr + a[2]) * rr + a[3]) * rr + a[4]) * rr + a[5]) * q /
        (((((b[0] * rr + b[1]) * rr + b[2]) * rr + b[3]) * rr + b[4]) * rr + 1.0);
  } else {
    double q = sqrt(-2.0 * log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  /* one Halley step on Phi(x) - p, Phi(x) = erfc(-x/sqrt 2)/2 */
  double e = 0.5 * erfc(-x / sqrt(2.0)) - p;
  double u = e * sqrt(2.0 * GS_PI) * exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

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
