/*
 * gp.c - Gaussian-process surrogate with a nugget and expected improvement
 * (see gp.h for the model and its sources).
 */
#include "optim/gp.h"
#include "base/units.h"

#include "base/alloc.h"
#include <lapacke.h>
#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

#define GP_L_MIN 0.03
#define GP_L_MAX 4.0
#define GP_SF2_MIN 0.05
#define GP_SF2_MAX 20.0
#define GP_SN2_MAX 1.0

struct gp_model {
  int n, dim;
  double *x;                /* n x dim inputs, unit cube                     */
  double *y;                /* standardised outputs                          */
  double my, sy;            /* standardisation, dB                           */
  double l[GP_MAX_DIM];     /* length scales                                 */
  double sf2, sn2;          /* signal and noise variances (standardised)     */
  double sn2_min;
  double *L;                /* Cholesky factor of K_y (lower, column-major)  */
  double *alpha;            /* K_y^-1 y                                      */
  double *kv;               /* workspace n (prediction)                      */
};

static double matern52(const double *a, const double *b, const double *l, int dim, double sf2)
{
  double r2 = 0.0;
  for (int j = 0; j < dim; j++) {
    double t = (a[j] - b[j]) / l[j];
    r2 += t * t;
  }
  double r = sqrt(5.0 * r2);
  return sf2 * (1.0 + r + r * r / 3.0) * exp(-r);
}

/* K_y into g->L, factorised; alpha solved.  0 on success. */
static int factorise(gp_model *g)
{
  int n = g->n;
  for (int j = 0; j < n; j++)
    for (int i = j; i < n; i++) {
      double k = matern52(&g->x[i * g->dim], &g->x[j * g->dim], g->l, g->dim, g->sf2);
      if (i == j) k += g->sn2;
      g->L[(size_t)i + (size_t)j * (size_t)n] = k;
    }
  lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', n, g->L, n);
  if (info != 0) return 1;
  memcpy(g->alpha, g->y, (size_t)n * sizeof *g->alpha);
  info = LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', n, 1, g->L, n, g->alpha, n);
  return info != 0;
}

/* theta = (log l_1..l_d, log sf2, log sn2) into g. */
static void set_theta(gp_model *g, const double *th)
{
  for (int j = 0; j < g->dim; j++) g->l[j] = exp(th[j]);
  g->sf2 = exp(th[g->dim]);
  g->sn2 = exp(th[g->dim + 1]);
}

/* Negative log marginal likelihood (NLopt minimises). */
static double neg_lml(unsigned nth, const double *th, double *grad, void *data)
{
  (void)nth;
  (void)grad;
  gp_model *g = data;
  set_theta(g, th);
  if (factorise(g)) return 1e10;
  double q = 0.0, ld = 0.0;
  for (int i = 0; i < g->n; i++) {
    q += g->y[i] * g->alpha[i];
    ld += log(g->L[(size_t)i + (size_t)i * (size_t)g->n]);
  }
  return 0.5 * q + ld + 0.5 * g->n * log(2.0 * GS_PI);
}

/* y standardised into g->y (mean g->my, deviation g->sy) and the nugget's
 * floor g->sn2_min from the noise floor (dB). */
static void standardise(gp_model *g, const double *y, double noise_floor)
{
  int n = g->n;
  double m = 0.0, v = 0.0;
  for (int i = 0; i < n; i++) m += y[i];
  m /= n;
  for (int i = 0; i < n; i++) v += (y[i] - m) * (y[i] - m);
  v /= n;
  g->my = m;
  g->sy = v > 1e-12 ? sqrt(v) : 1.0;
  for (int i = 0; i < n; i++) g->y[i] = (y[i] - m) / g->sy;
  double fl = noise_floor / g->sy;
  g->sn2_min = fl * fl > 1e-8 ? fl * fl : 1e-8;
  if (g->sn2_min > 0.5 * GP_SN2_MAX) g->sn2_min = 0.5 * GP_SN2_MAX;
}

/* The hyperparameters theta (set_theta's order) of the least negative log
 * marginal likelihood over two BOBYQA starts into best[GP_MAX_DIM + 2]; the
 * largest nugget with medium length scales when neither start converges. */
static gs_status fit_theta(gp_model *g, double *best, gs_error *err)
{
  const int dim = g->dim, nth = dim + 2;
  double lo[GP_MAX_DIM + 2], hi[GP_MAX_DIM + 2], th[GP_MAX_DIM + 2];
  for (int j = 0; j < dim; j++) {
    lo[j] = log(GP_L_MIN);
    hi[j] = log(GP_L_MAX);
  }
  lo[dim] = log(GP_SF2_MIN);
  hi[dim] = log(GP_SF2_MAX);
  lo[dim + 1] = log(g->sn2_min);
  hi[dim + 1] = log(GP_SN2_MAX);
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)nth);
  if (!opt) return GS_FAIL(err, GS_ENOMEM, "gp: nlopt_create failed");
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, neg_lml, g);
  nlopt_set_xtol_abs1(opt, 1e-3);
  nlopt_set_maxeval(opt, 400 * nth);
  /* two starts: medium length scales, and short ones (a jagged response) */
  static const double l0[2] = {0.3, 0.08};
  double fbest = HUGE_VAL;
  for (int s = 0; s < 2; s++) {
    for (int j = 0; j < dim; j++) th[j] = log(l0[s]);
    th[dim] = 0.0;
    th[dim + 1] = log(g->sn2_min > 0.01 ? g->sn2_min : 0.01);
    double f = HUGE_VAL;
    nlopt_result r = nlopt_optimize(opt, th, &f);
    if (r > 0 || r == NLOPT_ROUNDOFF_LIMITED || r == NLOPT_MAXEVAL_REACHED)
      if (f < fbest) {
        fbest = f;
        memcpy(best, th, sizeof th);
      }
  }
  nlopt_destroy(opt);
  if (!(fbest < 1e9)) {
    /* fall back: the largest nugget, medium length scales */
    for (int j = 0; j < dim; j++) best[j] = log(0.3);
    best[dim] = 0.0;
    best[dim + 1] = log(GP_SN2_MAX);
  }
  return GS_OK;
}

gs_status gp_fit(int n, int dim, const double *x, const double *y, double noise_floor,
                 gp_model **out, gs_error *err)
{
  *out = NULL;
  if (n < 2 || dim < 1 || dim > GP_MAX_DIM || !(noise_floor >= 0.0))
    return GS_FAIL(err, GS_EINPUT, "gp: need n >= 2 points and 1..%d inputs (n %d, dim %d)",
                   GP_MAX_DIM, n, dim);
  for (int i = 0; i < n; i++)
    if (!isfinite(y[i]))
      return GS_FAIL(err, GS_EINPUT, "gp: output %d is not finite", i);
  gs_status st = GS_OK;
  gp_model *g = gs_calloc(1, sizeof *g);
  if (!g) return GS_FAIL(err, GS_ENOMEM, "gp: out of memory");
  g->n = n;
  g->dim = dim;
  g->x = gs_malloc((size_t)n * (size_t)dim * sizeof *g->x);
  g->y = gs_malloc((size_t)n * sizeof *g->y);
  g->L = gs_malloc((size_t)n * (size_t)n * sizeof *g->L);
  g->alpha = gs_malloc((size_t)n * sizeof *g->alpha);
  g->kv = gs_malloc((size_t)n * sizeof *g->kv);
  if (!g->x || !g->y || !g->L || !g->alpha || !g->kv) {
    st = GS_FAIL(err, GS_ENOMEM, "gp: out of memory");
    goto cleanup;
  }
  memcpy(g->x, x, (size_t)n * (size_t)dim * sizeof *g->x);
  standardise(g, y, noise_floor);
  double best[GP_MAX_DIM + 2];
  st = fit_theta(g, best, err);
  if (st != GS_OK) goto cleanup;
  set_theta(g, best);
  if (factorise(g)) {
    st = GS_FAIL(err, GS_ESOLVER, "gp: the covariance matrix is not positive definite");
    goto cleanup;
  }

cleanup:
  if (st != GS_OK) {
    gp_destroy(g);
    return st;
  }
  *out = g;
  return GS_OK;
}

void gp_destroy(gp_model *g)
{
  if (!g) return;
  gs_free(g->x);
  gs_free(g->y);
  gs_free(g->L);
  gs_free(g->alpha);
  gs_free(g->kv);
  gs_free(g);
}

void gp_predict(const gp_model *g, const double *x, double *mean, double *sd)
{
  int n = g->n;
  double *v = g->kv;
  double mu = 0.0;
  for (int i = 0; i < n; i++) {
    v[i] = matern52(x, &g->x[i * g->dim], g->l, g->dim, g->sf2);
    mu += v[i] * g->alpha[i];
  }
  /* v <- L^-1 k* (forward substitution) */
  for (int i = 0; i < n; i++) {
    double s = v[i];
    for (int j = 0; j < i; j++) s -= g->L[(size_t)i + (size_t)j * (size_t)n] * v[j];
    v[i] = s / g->L[(size_t)i + (size_t)i * (size_t)n];
  }
  double vv = 0.0;
  for (int i = 0; i < n; i++) vv += v[i] * v[i];
  double var = g->sf2 - vv;
  if (var < 0.0) var = 0.0;
  *mean = g->my + g->sy * mu;
  *sd = g->sy * sqrt(var);
}

double gp_norm_pdf(double z)
{
  return exp(-0.5 * z * z) / sqrt(2.0 * GS_PI);
}

double gp_norm_cdf(double z)
{
  return 0.5 * erfc(-z / sqrt(2.0));
}

double gp_ei(const gp_model *g, const double *x, double f_min)
{
  double mu, s;
  gp_predict(g, x, &mu, &s);
  double d = f_min - mu;
  if (s < 1e-12) return d > 0.0 ? d : 0.0;
  double z = d / s;
  return d * gp_norm_cdf(z) + s * gp_norm_pdf(z);
}

void gp_hyper(const gp_model *g, double *l, double *signal_sd, double *noise_sd)
{
  if (l)
    for (int j = 0; j < g->dim; j++) l[j] = g->l[j];
  if (signal_sd) *signal_sd = g->sy * sqrt(g->sf2);
  if (noise_sd) *noise_sd = g->sy * sqrt(g->sn2);
}
