/*
 * sample.c - Sobol screening sample with n stratified by rank, the sliced
 * and the plain Latin hypercube, normal tolerance samples, and the one
 * random generator (sample.h).
 */
#include "optim/sample.h"

#include "base/alloc.h"
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <string.h>

typedef struct rank_item {
  double u;
  int i;
} rank_item;

static int rank_cmp(const void *a, const void *b)
{
  const rank_item *x = a, *y = b;
  if (x->u < y->u) return -1;
  if (x->u > y->u) return 1;
  return x->i - y->i;
}

gs_status sample_screen(const opt_space *s, int count, double *u, gs_error *err)
{
  int d = s->nfree;
  if (count < 1 || d < 1) return GS_OK;
  gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)d);
  rank_item *r = gs_malloc((size_t)count * sizeof *r);
  gs_status st = GS_OK;
  if (!q || !r) {
    st = GS_FAIL(err, GS_ENOMEM, "sample: out of memory");
    goto cleanup;
  }
  double x[OPT_NVAR];
  gsl_qrng_get(q, x); /* the first point is the centre: skipped */
  for (int i = 0; i < count; i++) {
    gsl_qrng_get(q, x);
    memcpy(&u[i * d], x, (size_t)d * sizeof *x);
  }
  const int jn = design_free_index(s, OPT_N);
  if (jn >= 0) {
    int N = (int)(s->hi[OPT_N] - s->lo[OPT_N]) + 1;
    for (int i = 0; i < count; i++) {
      r[i].u = u[i * d + jn];
      r[i].i = i;
    }
    qsort(r, (size_t)count, sizeof *r, rank_cmp);
    for (int k = 0; k < count; k++) {
      long cell = (long)k * N / count;
      u[r[k].i * d + jn] = ((double)cell + 0.5) / N;
    }
  }

cleanup:
  gsl_qrng_free(q);
  gs_free(r);
  return st;
}

gs_status sample_screen_sliced(const opt_space *s, int count_per_n, unsigned seed, double *u,
                               gs_error *err)
{
  const int d = s->nfree, m = count_per_n, jn = design_free_index(s, OPT_N);
  if (jn < 0 || m < 1)
    return GS_FAIL(err, GS_EINPUT, "sample: sliced design needs n free and m >= 1");
  int N = (int)(s->hi[OPT_N] - s->lo[OPT_N]) + 1, T = N * m;
  gsl_rng *g = sample_rng(seed);
  int *perm = gs_malloc((size_t)(N > m ? N : m) * sizeof *perm);
  int *lev = gs_malloc((size_t)T * sizeof *lev);
  gs_status st = GS_OK;
  if (!g || !perm || !lev) {
    st = GS_FAIL(err, GS_ENOMEM, "sample: out of memory");
    goto cleanup;
  }
  for (int c = 0; c < N; c++)
    for (int k = 0; k < m; k++) u[(c * m + k) * d + jn] = ((double)c + 0.5) / N;
  for (int j = 0; j < d; j++) {
    if (j == jn) continue;
    /* lev[c * m + k]: slice c's level from coarse stratum k */
    for (int k = 0; k < m; k++) {
      for (int c = 0; c < N; c++) perm[c] = c;
      gsl_ran_shuffle(g, perm, (size_t)N, sizeof *perm);
      for (int c = 0; c < N; c++) lev[c * m + k] = k * N + perm[c];
    }
    /* pair the levels of a slice across variables at random */
    for (int c = 0; c < N; c++) {
      for (int k = 0; k < m; k++) perm[k] = k;
      gsl_ran_shuffle(g, perm, (size_t)m, sizeof *perm);
      for (int k = 0; k < m; k++) {
        int i = lev[c * m + perm[k]];
        u[(c * m + k) * d + j] = T > 1 ? (double)i / (double)(T - 1) : 0.5;
      }
    }
  }

cleanup:
  gsl_rng_free(g);
  gs_free(perm);
  gs_free(lev);
  return st;
}

gs_status sample_normal3(int count, double *z, gs_error *err)
{
  if (count < 1) return GS_OK;
  gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, 3);
  if (!q) return GS_FAIL(err, GS_ENOMEM, "sample: out of memory");
  double x[3];
  gsl_qrng_get(q, x); /* (0, 0, 0): skipped (the inverse CDF is -inf there) */
  for (int i = 0; i < count; i++) {
    gsl_qrng_get(q, x);
    for (int j = 0; j < 3; j++) {
      double p = x[j];
      if (p < 1e-6) p = 1e-6;
      if (p > 1.0 - 1e-6) p = 1.0 - 1e-6;
      z[i * 3 + j] = gsl_cdf_ugaussian_Pinv(p);
    }
  }
  gsl_qrng_free(q);
  return GS_OK;
}

gsl_rng *sample_rng(unsigned long seed)
{
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  if (g) gsl_rng_set(g, seed);
  return g;
}

gs_status sample_lhs(gsl_rng *g, int n, int dim, double *u, gs_error *err)
{
  if (n < 1 || dim < 1) return GS_FAIL(err, GS_EINPUT, "lhs: need n >= 1 and dim >= 1");
  int *perm = gs_malloc((size_t)n * sizeof *perm);
  if (!perm) return GS_FAIL(err, GS_ENOMEM, "lhs: out of memory");
  for (int j = 0; j < dim; j++) {
    for (int i = 0; i < n; i++) perm[i] = i;
    gsl_ran_shuffle(g, perm, (size_t)n, sizeof *perm);
    /* (0, 1): never on a stratum's edge */
    for (int i = 0; i < n; i++) u[i * dim + j] = ((double)perm[i] + gsl_rng_uniform_pos(g)) / (double)n;
  }
  gs_free(perm);
  return GS_OK;
}
