/*
 * calib.c - the calibration fit of calib.h: hypercube samples of the
 * parameter box, a quadratic response surface per measured row (GSL's
 * linear least squares), the weighted sum of squares of the surface
 * minimised in the box (NLopt SLSQP), the linearised covariance
 * sigma_hat^2 (J^T J)^-1 (gsl_multifit_nlinear_covar) with the t quantile
 * (gsl_cdf_tdist_Pinv), the profile of every parameter, AIC.
 *
 * Coordinates.  u_j in [0, 1] spans parameter j's box (linear, or in
 * ln(theta) for a log-scale box); a surface is written in v = (u - c) / h
 * of the box it was fitted in (centre c, half-width h), so its normal
 * equations stay well conditioned whatever the box.
 */
#include "studies/calib.h"
#include "base/alloc.h"
#include "optim/sample.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <nlopt.h>
#include <string.h>

/* ---- coordinates ------------------------------------------------------- */

static double theta_of(const calib_param *q, double u)
{
  if (q->log_scale) return q->lo * exp(u * log(q->hi / q->lo));
  return q->lo + u * (q->hi - q->lo);
}

/* d theta / d u at u */
static double dtheta_du(const calib_param *q, double u)
{
  if (q->log_scale) return theta_of(q, u) * log(q->hi / q->lo);
  return q->hi - q->lo;
}

/* ---- the response surface ---------------------------------------------- */

/* A quadratic in v = (u - c) / h: coefficients per row, nq of them:
 * 1, v_1..v_p, v_j v_k (j <= k). */
typedef struct surface {
  int np, nq, nrows;
  double c[CALIB_MAX_PARAMS], h[CALIB_MAX_PARAMS];
  double *beta;    /* nrows x nq                                        */
  double rms;      /* rms of the fitted levels about the surface, dB     */
} surface;

static int surface_terms(int np)
{
  return 1 + np + np * (np + 1) / 2;
}

/* The basis at u into phi (nq) and, when dphi != NULL, its derivatives
 * d phi / d u_j into dphi[j * nq + t]. */
static void surface_basis(const surface *s, const double *u, double *phi, double *dphi)
{
  double v[CALIB_MAX_PARAMS];
  for (int j = 0; j < s->np; j++) v[j] = (u[j] - s->c[j]) / s->h[j];
  int t = 0;
  phi[t++] = 1.0;
  for (int j = 0; j < s->np; j++) phi[t++] = v[j];
  for (int j = 0; j < s->np; j++)
    for (int k = j; k < s->np; k++) phi[t++] = v[j] * v[k];
  if (!dphi) return;
  memset(dphi, 0, (size_t)(s->np * s->nq) * sizeof *dphi);
  for (int j = 0; j < s->np; j++) dphi[j * s->nq + 1 + j] = 1.0 / s->h[j];
  t = 1 + s->np;
  for (int j = 0; j < s->np; j++)
    for (int k = j; k < s->np; k++, t++) {
      dphi[j * s->nq + t] += v[k] / s->h[j];
      dphi[k * s->nq + t] += v[j] / s->h[k];
    }
}

/* Row i's level at u and, when grad != NULL, d level / d u_j. */
static double surface_eval(const surface *s, int i, const double *u, double *grad)
{
  double phi[64], dphi[CALIB_MAX_PARAMS * 64];
  surface_basis(s, u, phi, grad ? dphi : NULL);
  const double *b = &s->beta[i * s->nq];
  double L = 0.0;
  for (int t = 0; t < s->nq; t++) L += b[t] * phi[t];
  if (grad)
    for (int j = 0; j < s->np; j++) {
      grad[j] = 0.0;
      for (int t = 0; t < s->nq; t++) grad[j] += b[t] * dphi[j * s->nq + t];
    }
  return L;
}

/* Fit the surface of every row to the points k < npts whose u lies in
 * [blo, bhi] (a small tolerance admits points on its faces): u[k * np + j],
 * L[k * nrows + i] (NaN skipped).  GS_EINPUT when a row has fewer usable
 * points than coefficients. */
static gs_status surface_fit(surface *s, int np, int nrows, const double *blo, const double *bhi,
                             int npts, const double *u, const double *L, gs_error *err)
{
  s->np = np;
  s->nq = surface_terms(np);
  s->nrows = nrows;
  for (int j = 0; j < np; j++) {
    s->c[j] = 0.5 * (blo[j] + bhi[j]);
    s->h[j] = 0.5 * (bhi[j] - blo[j]);
  }
  gs_status st = GS_OK;
  int nq = s->nq;
  gsl_matrix *X = gsl_matrix_alloc((size_t)npts, (size_t)nq);
  gsl_vector *y = gsl_vector_alloc((size_t)npts);
  gsl_vector *b = gsl_vector_alloc((size_t)nq);
  gsl_matrix *cov = gsl_matrix_alloc((size_t)nq, (size_t)nq);
  int *use = gs_malloc((size_t)npts * sizeof *use);
  s->beta = gs_calloc((size_t)(nrows * nq), sizeof *s->beta);
  if (!X || !y || !b || !cov || !use || !s->beta) {
    st = gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
    goto cleanup;
  }
  int inbox = 0;
  for (int k = 0; k < npts; k++) {
    use[k] = 1;
    for (int j = 0; j < np; j++)
      if (u[k * np + j] < blo[j] - 1e-12 || u[k * np + j] > bhi[j] + 1e-12) use[k] = 0;
    inbox += use[k];
  }
  double ss = 0.0;
  long nss = 0;
  for (int i = 0; i < nrows && st == GS_OK; i++) {
    int m = 0;
    for (int k = 0; k < npts; k++)
      if (use[k] && isfinite(L[k * nrows + i])) m++;
    if (m < nq) {
      st = gs_error_set(err, GS_EINPUT,
                        "calibrate: row %d has %d steady simulations of %d in the box, fewer than "
                        "the %d coefficients of its response surface (more --samples, or a "
                        "narrower --fit box)",
                        i + 1, m, inbox, nq);
      break;
    }
    gsl_matrix_view Xm = gsl_matrix_submatrix(X, 0, 0, (size_t)m, (size_t)nq);
    gsl_vector_view ym = gsl_vector_subvector(y, 0, (size_t)m);
    int r = 0;
    double phi[64];
    for (int k = 0; k < npts; k++) {
      if (!use[k] || !isfinite(L[k * nrows + i])) continue;
      surface_basis(s, &u[k * np], phi, NULL);
      for (int t = 0; t < nq; t++) gsl_matrix_set(&Xm.matrix, (size_t)r, (size_t)t, phi[t]);
      gsl_vector_set(&ym.vector, (size_t)r, L[k * nrows + i]);
      r++;
    }
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc((size_t)m, (size_t)nq);
    if (!w) {
      st = gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
      break;
    }
    double chisq = 0.0;
    int gst = gsl_multifit_linear(&Xm.matrix, &ym.vector, b, cov, &chisq, w);
    gsl_multifit_linear_free(w);
    if (gst != GSL_SUCCESS) {
      st = gs_error_set(err, GS_EINTERNAL, "calibrate: row %d: response surface: %s", i + 1,
                        gsl_strerror(gst));
      break;
    }
    for (int t = 0; t < nq; t++) s->beta[i * nq + t] = gsl_vector_get(b, (size_t)t);
    ss += chisq;
    nss += m;
  }
  s->rms = nss > 0 ? sqrt(ss / (double)nss) : (double)NAN;
cleanup:
  gsl_matrix_free(X);
  gsl_vector_free(y);
  gsl_vector_free(b);
  gsl_matrix_free(cov);
  gs_free(use);
  return st;
}

static void surface_free(surface *s)
{
  gs_free(s->beta);
  s->beta = NULL;
}

/* ---- the objective ------------------------------------------------------- */

/* What the NLopt objective reads: the surface, the data, and (profiles)
 * one coordinate held fixed. */
typedef struct objective_ctx {
  const calib_problem *pb;
  const surface *s;
  int fixed;        /* index of the fixed coordinate, -1: none          */
  double fixed_u;
} objective_ctx;

/* S(u) = sum_i ((s_i(u) - m_i) / sigma_i)^2 and dS/du. */
static double rss_at(const calib_problem *pb, const surface *s, const double *u, double *grad)
{
  double S = 0.0, g[CALIB_MAX_PARAMS];
  if (grad)
    for (int j = 0; j < pb->np; j++) grad[j] = 0.0;
  for (int i = 0; i < pb->nrows; i++) {
    double Li = surface_eval(s, i, u, grad ? g : NULL);
    double r = (Li - pb->measured[i]) / pb->sigma[i];
    S += r * r;
    if (grad)
      for (int j = 0; j < pb->np; j++) grad[j] += 2.0 * r * g[j] / pb->sigma[i];
  }
  return S;
}

/* NLopt's objective over the free coordinates x (all, or all but fixed). */
static double nl_objective(unsigned n, const double *x, double *grad, void *data)
{
  objective_ctx *c = data;
  double u[CALIB_MAX_PARAMS], g[CALIB_MAX_PARAMS];
  int t = 0;
  for (int j = 0; j < c->pb->np; j++) u[j] = j == c->fixed ? c->fixed_u : x[t++];
  double S = rss_at(c->pb, c->s, u, grad ? g : NULL);
  if (grad) {
    t = 0;
    for (int j = 0; j < c->pb->np; j++)
      if (j != c->fixed) grad[t++] = g[j];
  }
  (void)n;
  return S;
}

/* Minimise S over u in [blo, bhi] (coordinate fixed held at fixed_u when
 * fixed >= 0) from each of nstart starts (start[k * np + j]); the best u
 * into u_best, its S returned (inf when NLopt failed from every start). */
static double minimise(const calib_problem *pb, const surface *s, const double *blo,
                       const double *bhi, int fixed, double fixed_u, int nstart,
                       const double *start, double *u_best)
{
  int np = pb->np, nf = fixed >= 0 ? np - 1 : np;
  objective_ctx c = {pb, s, fixed, fixed_u};
  double best = INFINITY;
  if (nf == 0) {
    double u[1] = {fixed_u};
    best = rss_at(pb, s, u, NULL);
    u_best[0] = fixed_u;
    return best;
  }
  double lb[CALIB_MAX_PARAMS], ub[CALIB_MAX_PARAMS], x[CALIB_MAX_PARAMS];
  int t = 0;
  for (int j = 0; j < np; j++)
    if (j != fixed) {
      lb[t] = blo[j];
      ub[t] = bhi[j];
      t++;
    }
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, (unsigned)nf);
  if (!opt) return INFINITY;
  nlopt_set_lower_bounds(opt, lb);
  nlopt_set_upper_bounds(opt, ub);
  nlopt_set_min_objective(opt, nl_objective, &c);
  nlopt_set_xtol_rel(opt, 1e-12);
  nlopt_set_ftol_abs(opt, 1e-14);
  nlopt_set_maxeval(opt, 5000);
  for (int k = 0; k < nstart; k++) {
    t = 0;
    for (int j = 0; j < np; j++)
      if (j != fixed) {
        double v = start[k * np + j];
        x[t] = v < lb[t] ? lb[t] : v > ub[t] ? ub[t] : v;
        t++;
      }
    double f = INFINITY;
    nlopt_result res = nlopt_optimize(opt, x, &f);
    if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED) continue;
    if (f < best) {
      best = f;
      t = 0;
      for (int j = 0; j < np; j++) u_best[j] = j == fixed ? fixed_u : x[t++];
    }
  }
  nlopt_destroy(opt);
  return best;
}

/* ---- covariance ----------------------------------------------------------- */

/* C = sigma_hat^2 (J^T J)^-1 of the surface at u (physical units) into
 * cov (np x np; a flat direction: its row and column NaN) and, in u
 * units, sd_u.  Returns GS_OK or GS_ENOMEM. */
static gs_status covariance(const calib_problem *pb, const surface *s, const double *u,
                            double sigma2, double *cov, double *sd_u, gs_error *err)
{
  int np = pb->np, n = pb->nrows;
  gsl_matrix *J = gsl_matrix_alloc((size_t)n, (size_t)np);
  gsl_matrix *C = gsl_matrix_alloc((size_t)np, (size_t)np);
  if (!J || !C) {
    gsl_matrix_free(J);
    gsl_matrix_free(C);
    return gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
  }
  double g[CALIB_MAX_PARAMS], scale[CALIB_MAX_PARAMS];
  for (int j = 0; j < np; j++) scale[j] = dtheta_du(&pb->par[j], u[j]);
  for (int i = 0; i < n; i++) {
    surface_eval(s, i, u, g);
    for (int j = 0; j < np; j++)
      gsl_matrix_set(J, (size_t)i, (size_t)j, g[j] / scale[j] / pb->sigma[i]);
  }
  /* columns whose norm is below 1e-10 of the largest are dependent: GSL
   * zeroes their rows and columns of the inverse */
  gsl_multifit_nlinear_covar(J, 1e-10, C);
  /* a flat direction: across the whole box the surface moves the weighted
   * residuals by less than 1e-6 (rounding, not information) */
  int flatj[CALIB_MAX_PARAMS];
  for (int j = 0; j < np; j++) {
    double nrm = 0.0;
    for (int i = 0; i < n; i++) {
      double v = gsl_matrix_get(J, (size_t)i, (size_t)j);
      nrm += v * v;
    }
    flatj[j] = sqrt(nrm) * (pb->par[j].hi - pb->par[j].lo) < 1e-6;
  }
  for (int j = 0; j < np; j++) {
    double cjj = gsl_matrix_get(C, (size_t)j, (size_t)j);
    int flat = flatj[j] || !(cjj > 0.0) || !isfinite(cjj);
    for (int k = 0; k < np; k++) {
      double ckk = gsl_matrix_get(C, (size_t)k, (size_t)k);
      cov[j * np + k] = flat || flatj[k] || !(ckk > 0.0) ? (double)NAN
                                             : sigma2 * gsl_matrix_get(C, (size_t)j, (size_t)k);
    }
    sd_u[j] = flat ? (double)INFINITY : sqrt(sigma2 * cjj) / scale[j];
  }
  gsl_matrix_free(J);
  gsl_matrix_free(C);
  return GS_OK;
}

/* ---- sampling ------------------------------------------------------------ */

/* n hypercube points in [blo, bhi] appended at u[k0 * np ..] and their
 * parameters at theta, then evaluated into L[k0 * nrows ..]. */
static gs_status sample_stage(const calib_problem *pb, gsl_rng *rng, int n, const double *blo,
                              const double *bhi, int k0, double *u, double *theta, double *L,
                              gs_error *err)
{
  int np = pb->np;
  double *w = gs_malloc((size_t)(n * np) * sizeof *w);
  if (!w) return gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
  gs_status st = sample_lhs(rng, n, np, w, err);
  if (st == GS_OK) {
    for (int k = 0; k < n; k++)
      for (int j = 0; j < np; j++) {
        double uj = blo[j] + w[k * np + j] * (bhi[j] - blo[j]);
        u[(k0 + k) * np + j] = uj;
        theta[(k0 + k) * np + j] = theta_of(&pb->par[j], uj);
      }
    st = pb->eval(pb->ctx, n, &theta[k0 * np], &L[k0 * pb->nrows], err);
  }
  gs_free(w);
  return st;
}

/* The sample point of the least S on surface s inside [blo, bhi], into
 * start (the box centre when none is inside). */
static void best_sample(const calib_problem *pb, const surface *s, int npts, const double *u,
                        const double *blo, const double *bhi, double *start)
{
  double best = INFINITY;
  for (int j = 0; j < pb->np; j++) start[j] = 0.5 * (blo[j] + bhi[j]);
  for (int k = 0; k < npts; k++) {
    int in = 1;
    for (int j = 0; j < pb->np; j++)
      if (u[k * pb->np + j] < blo[j] || u[k * pb->np + j] > bhi[j]) in = 0;
    if (!in) continue;
    double S = rss_at(pb, s, &u[k * pb->np], NULL);
    if (S < best) {
      best = S;
      memcpy(start, &u[k * pb->np], (size_t)pb->np * sizeof *start);
    }
  }
}

/* ---- profile ---------------------------------------------------------------- */

/* Parameter j's profile on the surface g over the whole box, and its
 * interval {RSS <= RSS_min (1 + t^2 / dof)} (ends interpolated; a bound
 * where the set reaches it). */
static void profile(const calib_problem *pb, const surface *g, int j, double tq, int dof,
                    const double *u_est, calib_result *r)
{
  double blo[CALIB_MAX_PARAMS], bhi[CALIB_MAX_PARAMS], ub[CALIB_MAX_PARAMS];
  for (int k = 0; k < pb->np; k++) blo[k] = 0.0, bhi[k] = 1.0;
  int P = CALIB_PROFILE_POINTS, imin = 0;
  double umin = INFINITY;
  for (int q = 0; q < P; q++) {
    double uj = (double)q / (double)(P - 1);
    double S = minimise(pb, g, blo, bhi, j, uj, 1, u_est, ub);
    r->prof_x[j][q] = theta_of(&pb->par[j], uj);
    r->prof_rss[j][q] = S;
    if (S < umin) umin = S, imin = q;
  }
  double T = umin * (1.0 + tq * tq / (double)dof);
  const double *x = r->prof_x[j], *y = r->prof_rss[j];
  int a = imin, b = imin;
  while (a > 0 && y[a - 1] <= T) a--;
  while (b < P - 1 && y[b + 1] <= T) b++;
  r->prof_lo[j] = a == 0 ? x[0] : x[a - 1] + (x[a] - x[a - 1]) * (T - y[a - 1]) / (y[a] - y[a - 1]);
  r->prof_hi[j] =
      b == P - 1 ? x[P - 1] : x[b] + (x[b + 1] - x[b]) * (T - y[b]) / (y[b + 1] - y[b]);
}

/* ---- the fit ----------------------------------------------------------------- */

void calib_result_destroy(calib_result *r)
{
  if (!r) return;
  gs_free(r->surface);
  gs_free(r->simulated);
  gs_free(r);
}

gs_status calib_fit(const calib_problem *pb, calib_result **out, gs_error *err)
{
  *out = NULL;
  int np = pb->np, n = pb->nrows;
  if (np < 1 || np > CALIB_MAX_PARAMS || n < np + 1)
    return gs_error_set(err, GS_EINPUT, "calibrate: %d rows for %d parameters: need at least %d",
                        n, np, np + 1);
  int nq = surface_terms(np);
  int m = pb->samples > 0 ? pb->samples : 2 * nq + 1;
  if (m < nq + 1 || m > CALIB_MAX_SAMPLES)
    return gs_error_set(err, GS_EINPUT,
                        "calibrate: %d samples per stage: expected %d..%d for %d parameters", m,
                        nq + 1, CALIB_MAX_SAMPLES, np);
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  gs_status st = GS_OK;
  gsl_rng *rng = NULL;
  int cap = CALIB_MAX_STAGES * m;
  double *u = gs_malloc((size_t)(cap * np) * sizeof *u);
  double *theta = gs_malloc((size_t)(cap * np + np) * sizeof *theta);
  double *L = gs_malloc((size_t)(cap * n) * sizeof *L);
  calib_result *r = gs_calloc(1, sizeof *r);
  surface s1 = {0}, s2 = {0}, sg = {0};
  if (r) {
    r->surface = gs_calloc((size_t)n, sizeof *r->surface);
    r->simulated = gs_calloc((size_t)n, sizeof *r->simulated);
  }
  if (!u || !theta || !L || !r || !r->surface || !r->simulated) {
    st = gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
    goto cleanup;
  }
  r->np = np;
  r->nrows = n;
  r->dof = n - np;
  r->t_quantile = gsl_cdf_tdist_Pinv(0.975, (double)r->dof);
  rng = sample_rng((unsigned long)pb->seed);
  if (!rng) {
    st = gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
    goto cleanup;
  }
  double zero[CALIB_MAX_PARAMS], one[CALIB_MAX_PARAMS];
  for (int j = 0; j < np; j++) zero[j] = 0.0, one[j] = 1.0;

  /* stage 1: the whole box */
  if ((st = sample_stage(pb, rng, m, zero, one, 0, u, theta, L, err)) != GS_OK) goto cleanup;
  if ((st = surface_fit(&s1, np, n, zero, one, m, u, L, err)) != GS_OK) goto cleanup;
  double starts[2 * CALIB_MAX_PARAMS], u1[CALIB_MAX_PARAMS];
  best_sample(pb, &s1, m, u, zero, one, starts);
  for (int j = 0; j < np; j++) starts[np + j] = 0.5;
  double S1 = minimise(pb, &s1, zero, one, -1, 0.0, 2, starts, u1);
  if (!isfinite(S1)) {
    st = gs_error_set(err, GS_EINTERNAL, "calibrate: the minimiser failed on the stage-1 surface");
    goto cleanup;
  }
  double cov[CALIB_MAX_PARAMS * CALIB_MAX_PARAMS], sd_u[CALIB_MAX_PARAMS];
  if ((st = covariance(pb, &s1, u1, S1 / (double)r->dof, cov, sd_u, err)) != GS_OK) goto cleanup;

  /* stage 2: around the first estimate; again around the new one while
   * the minimum sits on a face of the refined box inside the full box
   * (the surface's minimum lies beyond it), CALIB_MAX_STAGES in all */
  double blo[CALIB_MAX_PARAMS], bhi[CALIB_MAX_PARAMS], uc[CALIB_MAX_PARAMS], ue[CALIB_MAX_PARAMS];
  memcpy(uc, u1, (size_t)np * sizeof *uc);
  int npts = m;
  for (r->stages = 2;; r->stages++) {
    for (int j = 0; j < np; j++) {
      double h = 3.0 * sd_u[j];
      if (!(h > 0.125)) h = 0.125; /* also a NaN */
      blo[j] = uc[j] - h < 0.0 ? 0.0 : uc[j] - h;
      bhi[j] = uc[j] + h > 1.0 ? 1.0 : uc[j] + h;
      r->box_lo[j] = theta_of(&pb->par[j], blo[j]);
      r->box_hi[j] = theta_of(&pb->par[j], bhi[j]);
    }
    if ((st = sample_stage(pb, rng, m, blo, bhi, npts, u, theta, L, err)) != GS_OK) goto cleanup;
    npts += m;
    surface_free(&s2);
    if ((st = surface_fit(&s2, np, n, blo, bhi, npts, u, L, err)) != GS_OK) goto cleanup;
    best_sample(pb, &s2, npts, u, blo, bhi, starts);
    memcpy(&starts[np], uc, (size_t)np * sizeof *uc);
    r->rss = minimise(pb, &s2, blo, bhi, -1, 0.0, 2, starts, ue);
    if (!isfinite(r->rss)) {
      st = gs_error_set(err, GS_EINTERNAL,
                        "calibrate: the minimiser failed on the stage-%d surface", r->stages);
      goto cleanup;
    }
    int inner_face = 0;
    for (int j = 0; j < np; j++)
      inner_face |= (blo[j] > 0.0 && ue[j] <= blo[j] + 1e-6) ||
                    (bhi[j] < 1.0 && ue[j] >= bhi[j] - 1e-6);
    if (!inner_face || r->stages == CALIB_MAX_STAGES) break;
    if ((st = covariance(pb, &s2, ue, r->rss / (double)r->dof, cov, sd_u, err)) != GS_OK)
      goto cleanup;
    memcpy(uc, ue, (size_t)np * sizeof *uc);
  }
  r->points = npts;
  r->surface_rms_dB = s2.rms;
  r->sigma_hat = sqrt(r->rss / (double)r->dof);
  r->aic = (double)n * log(r->rss / (double)n) + 2.0 * (double)(np + 1);
  if ((st = covariance(pb, &s2, ue, r->rss / (double)r->dof, cov, sd_u, err)) != GS_OK)
    goto cleanup;
  for (int i = 0; i < n; i++) r->surface[i] = surface_eval(&s2, i, ue, NULL);
  for (int j = 0; j < np; j++) {
    const calib_param *q = &pb->par[j];
    r->est[j] = theta_of(q, ue[j]);
    double cjj = cov[j * np + j];
    r->sd[j] = isfinite(cjj) ? sqrt(cjj) : (double)INFINITY;
    r->ci_lo[j] = r->est[j] - r->t_quantile * r->sd[j];
    r->ci_hi[j] = r->est[j] + r->t_quantile * r->sd[j];
    for (int k = 0; k < np; k++) {
      double ckk = cov[k * np + k];
      r->corr[j * np + k] = cov[j * np + k] / sqrt(cjj * ckk);
    }
    int edge = ue[j] <= 1e-6 || ue[j] >= 1.0 - 1e-6;
    r->at_bound[j] = edge || !(r->ci_lo[j] > q->lo) || !(r->ci_hi[j] < q->hi);
    r->identified[j] = isfinite(r->sd[j]) && !r->at_bound[j];
  }

  /* the model itself at the estimate: the residuals a reader checks */
  if ((st = pb->eval(pb->ctx, 1, r->est, r->simulated, err)) != GS_OK) goto cleanup;

  /* the profiles, on the surface of every simulation over the whole box */
  if ((st = surface_fit(&sg, np, n, zero, one, npts, u, L, err)) != GS_OK) goto cleanup;
  for (int j = 0; j < np; j++) profile(pb, &sg, j, r->t_quantile, r->dof, ue, r);

cleanup:
  gsl_rng_free(rng);
  surface_free(&s1);
  surface_free(&s2);
  surface_free(&sg);
  gs_free(u);
  gs_free(theta);
  gs_free(L);
  gsl_set_error_handler(old);
  if (st != GS_OK) calib_result_destroy(r);
  else *out = r;
  return st;
}

int calib_prefer(const double *aic, int nf, int *tied, double *margin)
{
  int best = -1;
  for (int f = 0; f < nf; f++)
    if (isfinite(aic[f]) && (best < 0 || aic[f] < aic[best])) best = f;
  *margin = INFINITY;
  for (int f = 0; f < nf; f++) {
    tied[f] = 0;
    if (best < 0 || f == best || !isfinite(aic[f])) continue;
    double d = aic[f] - aic[best];
    tied[f] = d <= CALIB_AIC_TIE;
    if (d < *margin) *margin = d;
  }
  return best;
}
