/*
 * qs_ring.c - the quasi-static flexure of the outer ring (qs_ring.h).
 *
 * Cost model: the contact law (a slice integral with a power per node) is
 * the expensive part, so one solve aims at one evaluation of the loads.
 * The tangent predictor carries the last solution's loads to the new
 * state with their slopes (no contact law), the chord step at the
 * predicted q then corrects the second-order remainder, typically below
 * QSR_TOL at once; the loads of the solution are those of that
 * evaluation carried linearly by the last update (second-order error
 * k'/2 |phi^T dq|^2, below 1e-8 N at dq <= 1e-11 m), so the right-hand side
 * needs no contact law of its own on the outer race.
 */
#include "physics/qs_ring.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "base/alloc.h"

int qsr_init(qsr *s, int d, int Z)
{
  memset(s, 0, sizeof *s);
  s->d = d;
  s->Z = Z;
  const size_t dd = (size_t)(d > 0 ? d : 1), zz = (size_t)(Z > 0 ? Z : 1);
  s->phi = gs_calloc(zz * dd, sizeof(double));
  s->del0 = gs_calloc(zz, sizeof(double));
  s->q = gs_calloc(dd, sizeof(double));
  s->Q = gs_calloc(zz, sizeof(double));
  s->k = gs_calloc(zz, sizeof(double));
  s->del = gs_calloc(zz, sizeof(double));
  s->J = gs_calloc(dd * dd, sizeof(double));
  s->dinv = gs_calloc(dd, sizeof(double));
  s->R = gs_calloc(dd, sizeof(double));
  s->dq = gs_calloc(dd, sizeof(double));
  s->Qe = gs_calloc(zz, sizeof(double));
  s->ke = gs_calloc(zz, sizeof(double));
  s->de = gs_calloc(zz, sizeof(double));
  if (!s->phi || !s->del0 || !s->q || !s->Q || !s->k || !s->del || !s->J || !s->dinv || !s->R || !s->dq ||
      !s->Qe || !s->ke || !s->de)
    return 1;
  return 0;
}

void qsr_free(qsr *s)
{
  gs_free(s->phi);
  gs_free(s->del0);
  gs_free(s->q);
  gs_free(s->Q);
  gs_free(s->k);
  gs_free(s->del);
  gs_free(s->J);
  gs_free(s->dinv);
  gs_free(s->R);
  gs_free(s->dq);
  gs_free(s->Qe);
  gs_free(s->ke);
  gs_free(s->de);
  memset(s, 0, sizeof *s);
}

void qsr_seed(qsr *s, const double *q)
{
  for (int i = 0; i < s->d; i++) s->q[i] = q[i];
  s->have = 0;
}

static double dot(const double *a, const double *b, int n)
{
  double w = 0.0;
  for (int i = 0; i < n; i++) w += a[i] * b[i];
  return w;
}

/* R = K_ff q + f_t (the constant part of the residual). */
static void residual_linear(const qsr *s, const double *q, const double *ft, double *R)
{
  for (int i = 0; i < s->d; i++) R[i] = ft[i];
  for (int e = 0; e < s->nkff; e++) R[s->kff_i[e]] += s->kff_v[e] * q[s->kff_j[e]];
}

/* J = K_ff + sum_j k_j phi_j phi_j^T (lower triangle) with the slopes k. */
static void jacobian(const qsr *s, const double *k)
{
  const int d = s->d;
  double *J = s->J;
  for (int i = 0; i < d * d; i++) J[i] = 0.0;
  for (int e = 0; e < s->nkff; e++)
    if (s->kff_j[e] <= s->kff_i[e]) J[s->kff_i[e] * d + s->kff_j[e]] = s->kff_v[e];
  for (int j = 0; j < s->Z; j++) {
    if (!(k[j] > 0.0)) continue;
    const double *ph = s->phi + (size_t)j * (size_t)d;
    for (int i = 0; i < d; i++) {
      const double kp = k[j] * ph[i];
      double *Ji = J + i * d;
      for (int c = 0; c <= i; c++) Ji[c] += kp * ph[c];
    }
  }
}

/* The residual at q with the contact law: loads, slopes and approaches of
 * the evaluation into Qe, ke, de; its largest |entry| (returned). */
static double residual(qsr *s, const double *q, const double *ft)
{
  const int d = s->d;
  double *R = s->R;
  residual_linear(s, q, ft, R);
  s->evals++;
  for (int j = 0; j < s->Z; j++) {
    const double *ph = s->phi + (size_t)j * (size_t)d;
    s->de[j] = s->del0[j] - dot(ph, q, d);
    double kj = 0.0;
    const double Q = s->load(s->ctx, j, s->de[j], &kj);
    if (isnan(Q)) return NAN;
    if (!(Q > 0.0)) {
      s->Qe[j] = s->ke[j] = 0.0;
      continue;
    }
    s->Qe[j] = Q;
    s->ke[j] = kj;
    for (int i = 0; i < d; i++) R[i] -= Q * ph[i];
  }
  double rn = 0.0;
  for (int i = 0; i < d; i++) rn = fmax(rn, fabs(R[i]));
  return rn;
}

/* Cholesky factorisation in place (lower triangle of row-major A), the
 * reciprocal pivots into dinv; 1 when a pivot is not positive. */
static int chol_factor(double *A, double *dinv, int n)
{
  for (int j = 0; j < n; j++) {
    double *Aj = A + j * n;
    double dd = Aj[j];
    for (int k = 0; k < j; k++) dd -= Aj[k] * Aj[k];
    if (!(dd > 0.0)) return 1;
    dd = sqrt(dd);
    Aj[j] = dd;
    const double inv = 1.0 / dd;
    dinv[j] = inv;
    for (int i = j + 1; i < n; i++) {
      double *Ai = A + i * n;
      double sum = Ai[j];
      for (int k = 0; k < j; k++) sum -= Ai[k] * Aj[k];
      Ai[j] = sum * inv;
    }
  }
  return 0;
}

/* Solve L L^T x = b in place with the factor of chol_factor (both sweeps
 * along the rows of L). */
static void chol_solve(const double *L, const double *dinv, int n, double *b)
{
  for (int i = 0; i < n; i++) {
    const double *Li = L + i * n;
    double sum = b[i];
    for (int k = 0; k < i; k++) sum -= Li[k] * b[k];
    b[i] = sum * dinv[i];
  }
  for (int i = n - 1; i >= 0; i--) {
    const double *Li = L + i * n;
    const double xi = b[i] * dinv[i];
    b[i] = xi;
    for (int k = 0; k < i; k++) b[k] -= Li[k] * xi;
  }
}

/* Build J with the slopes k and factorise it; 1 when J is not SPD. */
static int refactor(qsr *s, const double *k)
{
  jacobian(s, k);
  s->factors++;
  s->age = 0;
  s->fact = !chol_factor(s->J, s->dinv, s->d);
  return !s->fact;
}

/* The tangent predictor: the last solution's loads carried to the new
 * phi, del0 by their slopes, one Newton step on that linear model. */
static int predict(qsr *s, const double *ft)
{
  const int d = s->d;
  double *R = s->R;
  if (!s->fact && refactor(s, s->k)) return 1;
  residual_linear(s, s->q, ft, R);
  for (int j = 0; j < s->Z; j++) {
    if (!(s->Q[j] > 0.0)) continue;
    const double *ph = s->phi + (size_t)j * (size_t)d;
    const double Ql = s->Q[j] + s->k[j] * ((s->del0[j] - dot(ph, s->q, d)) - s->del[j]);
    for (int i = 0; i < d; i++) R[i] -= Ql * ph[i];
  }
  for (int i = 0; i < d; i++) s->dq[i] = -R[i];
  chol_solve(s->J, s->dinv, d, s->dq);
  for (int i = 0; i < d; i++) {
    if (!isfinite(s->dq[i])) return 1;
    s->q[i] += s->dq[i];
  }
  return 0;
}

/* qsr_solve with s->exact (qs_ring.h): full Newton steps from the last
 * solution until the update no longer halves after falling below QSR_TOL
 * (or is below 4 ulp of q), then the loads of the law at that q. */
static int solve_exact(qsr *s, const double *ft)
{
  const int d = s->d;
  double *q = s->q, *dq = s->dq;
  double dprev = INFINITY;
  for (int it = 0; it < QSR_MAX_IT; it++) {
    s->iters++;
    if (!isfinite(residual(s, q, ft))) return 1;
    if (refactor(s, s->ke)) return 1;
    for (int i = 0; i < d; i++) dq[i] = -s->R[i];
    chol_solve(s->J, s->dinv, d, dq);
    double dmax = 0.0, qmax = 0.0;
    for (int i = 0; i < d; i++) {
      dmax = fmax(dmax, fabs(dq[i]));
      qmax = fmax(qmax, fabs(q[i]));
    }
    if (!isfinite(dmax)) return 1;
    const int rounding = dmax <= 4.0 * DBL_EPSILON * qmax || (dprev <= QSR_TOL && dmax > 0.5 * dprev);
    if (!rounding)
      for (int i = 0; i < d; i++) q[i] += dq[i];
    if (rounding || dmax == 0.0) {
      (void)residual(s, q, ft); /* the loads at the final q */
      for (int j = 0; j < s->Z; j++) {
        s->Q[j] = s->Qe[j];
        s->k[j] = s->ke[j];
        s->del[j] = s->Qe[j] > 0.0 ? s->de[j] : 0.0;
      }
      s->have = 1;
      return 0;
    }
    dprev = dmax;
  }
  return 1;
}

int qsr_solve(qsr *s, const double *ft)
{
  const int d = s->d;
  double *q = s->q, *dq = s->dq;
  s->solves++;
  if (s->exact) return solve_exact(s, ft);
  if (s->have) {
    s->have = 0;
    if (predict(s, ft)) return 1;
  }
  int force = !s->fact || s->age >= QSR_AGE;
  s->age++;
  double rnorm = INFINITY;
  int fresh = 0, chord = 0; /* a factor of this solve, chord steps on it */
  for (int it = 0; it < QSR_MAX_IT; it++) {
    s->iters++;
    const double rn = residual(s, q, ft);
    if (!isfinite(rn)) return 1;
    if (rn > rnorm) {
      /* the step went uphill: go back halfway (line search) */
      double dmax = 0.0;
      for (int i = 0; i < d; i++) {
        dq[i] *= 0.5;
        q[i] -= dq[i];
        dmax = fmax(dmax, fabs(dq[i]));
      }
      if (dmax <= 1e-3 * QSR_TOL) return 1;
      force = 1;
      continue;
    }
    rnorm = rn;
    /* a chord step that did not converge at once, or every fourth after
     * a factorisation: renew J at this q */
    if (force || (it > 0 && !fresh) || chord >= 4) {
      if (refactor(s, s->ke)) return 1;
      force = 0;
      fresh = 1;
      chord = 0;
    } else {
      chord++;
    }
    for (int i = 0; i < d; i++) dq[i] = -s->R[i];
    chol_solve(s->J, s->dinv, d, dq);
    double dmax = 0.0;
    for (int i = 0; i < d; i++) {
      q[i] += dq[i];
      dmax = fmax(dmax, fabs(dq[i]));
    }
    if (!(dmax <= QSR_TOL)) {
      if (!isfinite(dmax)) return 1;
      continue;
    }
    /* converged: the loads at q from the evaluation at q - dq */
    for (int j = 0; j < s->Z; j++) {
      s->k[j] = s->ke[j];
      if (!(s->Qe[j] > 0.0)) {
        s->Q[j] = s->del[j] = 0.0; /* out of contact: not read */
        continue;
      }
      const double *ph = s->phi + (size_t)j * (size_t)d;
      const double dl = s->de[j] - dot(ph, dq, d);
      s->del[j] = dl;
      s->Q[j] = s->Qe[j] + s->ke[j] * (dl - s->de[j]);
    }
    s->have = 1;
    return 0;
  }
  return 1;
}
