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
  s->kphi = gs_calloc(dd, sizeof(double));
  if (!s->phi || !s->del0 || !s->q || !s->Q || !s->k || !s->del || !s->J || !s->dinv || !s->R || !s->dq ||
      !s->Qe || !s->ke || !s->de || !s->kphi)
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
  gs_free(s->kphi);
  gs_free(s->kffd);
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

int qsr_set_kff(qsr *s, int nz, const int *i, const int *j, const double *v)
{
  const int d = s->d;
  gs_free(s->kffd);
  s->kffd = gs_calloc((size_t)(d > 0 ? d * d : 1), sizeof(double));
  if (!s->kffd) return 1;
  for (int e = 0; e < nz; e++) s->kffd[j[e] * d + i[e]] = v[e];
  return 0;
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
  const int d = s->d;
  for (int i = 0; i < d; i++) R[i] = ft[i];
  /* down K_ff's columns: each R_i sums its row in the order of the list
   * (j ascending), the places the list leaves out adding zeros */
  for (int j = 0; j < d; j++) {
    const double qj = q[j];
    const double *restrict cj = s->kffd + (size_t)j * (size_t)d;
    for (int i = 0; i < d; i++) R[i] += cj[i] * qj;
  }
}

/* J = K_ff + sum_j k_j phi_j phi_j^T, its lower triangle by columns
 * (entry (i, c), i >= c, at J[c d + i]: every loop below runs down a
 * column, so that it vectorises) with the slopes k. */
static void jacobian(const qsr *s, const double *k)
{
  const int d = s->d;
  double *restrict J = s->J, *restrict kp = s->kphi;
  memcpy(J, s->kffd, (size_t)(d * d) * sizeof *J); /* the lower triangle is read */
  for (int j = 0; j < s->Z; j++) {
    if (!(k[j] > 0.0)) continue;
    const double *restrict ph = s->phi + (size_t)j * (size_t)d;
    for (int i = 0; i < d; i++) kp[i] = k[j] * ph[i];
    for (int c = 0; c < d; c++) {
      const double pc = ph[c];
      double *restrict Jc = J + c * d;
      for (int i = c; i < d; i++) Jc[i] += kp[i] * pc;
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

/* Cholesky factorisation in place of the lower triangle by columns (entry
 * (i, j) at A[j n + i], as jacobian builds it), the reciprocal pivots into
 * dinv; 1 when a pivot is not positive.  Left-looking: column j takes
 * L(i, k) L(j, k) off every entry for k = 0, 1, .., j - 1 in turn (each
 * entry's sum in that order, the diagonal's included), loops down the
 * columns that vectorise.  chol_column: column j with the updates from
 * k0 on. */
static int chol_column(double *A, double *dinv, int n, int j, int k0)
{
  double *restrict cj = A + j * n;
  for (int k = k0; k < j; k++) {
    const double *restrict ck = A + k * n;
    const double a = ck[j];
    for (int i = j; i < n; i++) cj[i] -= ck[i] * a;
  }
  double dd = cj[j];
  if (!(dd > 0.0)) return 1;
  dd = sqrt(dd);
  cj[j] = dd;
  const double inv = 1.0 / dd;
  dinv[j] = inv;
  for (int i = j + 1; i < n; i++) cj[i] *= inv;
  return 0;
}

static int chol_factor(double *A, double *dinv, int n)
{
  int j = 0;
  /* four columns at a time: the updates from the columns before them
   * share each load of column k (rows from the first of the four down:
   * the few places above the diagonal this touches are never read), then
   * each of the four takes the ones before it within the block */
  for (; j + 4 <= n; j += 4) {
    double *restrict c0 = A + j * n, *restrict c1 = c0 + n, *restrict c2 = c1 + n,
                     *restrict c3 = c2 + n;
    for (int k = 0; k < j; k++) {
      const double *restrict ck = A + k * n;
      const double a0 = ck[j], a1 = ck[j + 1], a2 = ck[j + 2], a3 = ck[j + 3];
      for (int i = j; i < n; i++) {
        const double l = ck[i];
        c0[i] -= l * a0;
        c1[i] -= l * a1;
        c2[i] -= l * a2;
        c3[i] -= l * a3;
      }
    }
    for (int b = 0; b < 4; b++)
      if (chol_column(A, dinv, n, j + b, j)) return 1;
  }
  for (; j < n; j++)
    if (chol_column(A, dinv, n, j, 0)) return 1;
  return 0;
}

/* Solve L L^T x = b in place with the factor of chol_factor: the forward
 * sweep down L's columns (b_i takes L(i, k) y_k off in the order k = 0,
 * 1, ..), the backward sweep along its rows (b_k takes L(i, k) x_i off in
 * the order i = n - 1, n - 2, ..). */
static void chol_solve(const double *L, const double *dinv, int n, double *b)
{
  for (int k = 0; k < n; k++) {
    b[k] *= dinv[k];
    const double yk = b[k];
    const double *restrict ck = L + k * n;
    for (int i = k + 1; i < n; i++) b[i] -= ck[i] * yk;
  }
  for (int i = n - 1; i >= 0; i--) {
    const double xi = b[i] * dinv[i];
    b[i] = xi;
    for (int k = 0; k < i; k++) b[k] -= L[k * n + i] * xi;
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
