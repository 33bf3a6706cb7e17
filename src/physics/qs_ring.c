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
  s->fphi = gs_calloc(zz * dd, sizeof(double));
  s->fw = gs_calloc(zz * dd, sizeof(double));
  s->fsk = gs_calloc(zz, sizeof(double));
  s->fc = gs_calloc(zz * zz, sizeof(double));
  s->fcd = gs_calloc(zz, sizeof(double));
  s->R = gs_calloc(dd, sizeof(double));
  s->dq = gs_calloc(dd, sizeof(double));
  s->Qe = gs_calloc(zz, sizeof(double));
  s->ke = gs_calloc(zz, sizeof(double));
  s->de = gs_calloc(zz, sizeof(double));
  s->t = gs_calloc(dd, sizeof(double));
  s->tz = gs_calloc(zz, sizeof(double));
  if (!s->phi || !s->del0 || !s->q || !s->Q || !s->k || !s->del || !s->fphi || !s->fw || !s->fsk ||
      !s->fc || !s->fcd || !s->R || !s->dq || !s->Qe || !s->ke || !s->de || !s->t || !s->tz)
    return 1;
  return 0;
}

static void free_kff(qsr *s)
{
  gs_free(s->kcp);
  gs_free(s->kri);
  gs_free(s->kv);
  gs_free(s->boff);
  gs_free(s->bidx);
  gs_free(s->bioff);
  gs_free(s->binv);
  gs_free(s->kffd);
  gs_free(s->J);
  gs_free(s->dinv);
  gs_free(s->kphi);
  s->kcp = s->kri = s->boff = s->bidx = s->bioff = NULL;
  s->kv = s->binv = s->kffd = s->J = s->dinv = s->kphi = NULL;
  s->nblk = 0;
  s->dense = 0;
}

void qsr_free(qsr *s)
{
  free_kff(s);
  gs_free(s->phi);
  gs_free(s->del0);
  gs_free(s->q);
  gs_free(s->Q);
  gs_free(s->k);
  gs_free(s->del);
  gs_free(s->fphi);
  gs_free(s->fw);
  gs_free(s->fsk);
  gs_free(s->fc);
  gs_free(s->fcd);
  gs_free(s->R);
  gs_free(s->dq);
  gs_free(s->Qe);
  gs_free(s->ke);
  gs_free(s->de);
  gs_free(s->t);
  gs_free(s->tz);
  memset(s, 0, sizeof *s);
}

void qsr_seed(qsr *s, const double *q)
{
  for (int i = 0; i < s->d; i++) s->q[i] = q[i];
  s->have = 0;
}

/* W_a = K_ff^-1 X_a for the m rows X_a of X [m][d], block by block (the
 * blocks outside, the rows inside; W is not X). */
static void kff_solve_rows(const qsr *s, const double *restrict X, double *restrict W, int m)
{
  const size_t d = (size_t)s->d;
  for (int bl = 0; bl < s->nblk; bl++) {
    const int o = s->boff[bl], n = s->boff[bl + 1] - o;
    const int *I = s->bidx + o;
    const double *restrict A = s->binv + s->bioff[bl];
    for (int a = 0; a < m; a++) {
      const double *restrict x = X + (size_t)a * d;
      double *restrict w = W + (size_t)a * d;
      for (int r = 0; r < n; r++) {
        double v = 0.0;
        for (int c = 0; c < n; c++) v += A[r * n + c] * x[I[c]];
        w[I[r]] = v;
      }
    }
  }
}

/* a^T b in eight interleaved partial sums (a fixed order, so that the
 * loop vectorises), added pairwise. */
static inline __attribute__((always_inline)) double dot(const double *restrict a, const double *restrict b, int n)
{
  double w[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  int i = 0;
  for (; i + 8 <= n; i += 8)
    for (int l = 0; l < 8; l++) w[l] += a[i + l] * b[i + l];
  for (int l = 0; i < n; i++, l++) w[l] += a[i] * b[i];
  return ((w[0] + w[4]) + (w[2] + w[6])) + ((w[1] + w[5]) + (w[3] + w[7]));
}

/* Cholesky factorisation in place of the n x n matrix A (row-major, the
 * lower triangle read and written, by rows: L(j, c) from the dot product
 * of rows j and c), the reciprocal pivots into rinv; 1 when a pivot is
 * not positive. */
static int chol_dense(double *A, double *rinv, int n)
{
  for (int j = 0; j < n; j++) {
    double *restrict rj = A + (size_t)j * (size_t)n;
    for (int c = 0; c < j; c++) rj[c] = (rj[c] - dot(rj, A + (size_t)c * (size_t)n, c)) * rinv[c];
    const double v = rj[j] - dot(rj, rj, j);
    if (!(v > 0.0)) return 1;
    rj[j] = sqrt(v);
    rinv[j] = 1.0 / rj[j];
  }
  return 0;
}

/* Solve L L^T x = b in place with chol_dense's factor: forward by the
 * rows of L, backward down its columns (row i of L taken off b's first i
 * entries once x_i is known). */
static void chol_dense_solve(const double *L, const double *rinv, int n, double *b)
{
  for (int i = 0; i < n; i++) b[i] = (b[i] - dot(L + (size_t)i * (size_t)n, b, i)) * rinv[i];
  for (int i = n - 1; i >= 0; i--) {
    const double xi = b[i] * rinv[i];
    b[i] = xi;
    const double *restrict ri = L + (size_t)i * (size_t)n;
    for (int p = 0; p < i; p++) b[p] -= ri[p] * xi;
  }
}

/* The root of i in the union-find forest par (path halving). */
static int uf_root(int *par, int i)
{
  while (par[i] != i) {
    par[i] = par[par[i]];
    i = par[i];
  }
  return i;
}

/* K_ff's blocks: the connected components of its graph (union-find),
 * each in ascending index order, in the order of their smallest index;
 * each block's dense copy, its Cholesky factor and its inverse (boff,
 * bidx, bioff, binv). */
static int invert_blocks(qsr *s, int nz, const int *i, const int *j, const double *v)
{
  const int d = s->d, dd = d > 0 ? d : 1;
  int *par = gs_malloc((size_t)dd * sizeof(int));
  int *pos = gs_malloc((size_t)dd * sizeof(int));  /* place within its block */
  int *blk = gs_malloc((size_t)dd * sizeof(int));  /* block of a root       */
  double *A = gs_malloc((size_t)dd * (size_t)dd * sizeof(double));
  double *e = gs_malloc(2 * (size_t)dd * sizeof(double)); /* a column, the reciprocal pivots */
  s->boff = gs_calloc((size_t)d + 1, sizeof(int));
  s->bioff = gs_calloc((size_t)d + 1, sizeof(int));
  s->bidx = gs_malloc((size_t)dd * sizeof(int));
  int bad = !par || !pos || !blk || !A || !e || !s->boff || !s->bioff || !s->bidx;
  if (!bad) {
    for (int a = 0; a < d; a++) par[a] = a;
    for (int k = 0; k < nz; k++) {
      const int ra = uf_root(par, i[k]), rb = uf_root(par, j[k]);
      if (ra != rb) par[ra > rb ? ra : rb] = ra < rb ? ra : rb; /* the smaller index roots */
    }
    int nb = 0;
    for (int a = 0; a < d; a++)
      if (uf_root(par, a) == a) blk[a] = nb++;
    s->nblk = nb;
    for (int a = 0; a < d; a++) s->boff[blk[uf_root(par, a)] + 1]++;
    for (int b = 0; b < nb; b++) {
      const int n = s->boff[b + 1];
      s->boff[b + 1] += s->boff[b];
      s->bioff[b + 1] = s->bioff[b] + n * n;
    }
    for (int b = 0; b < nb; b++) pos[b] = s->boff[b]; /* the next place while filling */
    for (int a = 0; a < d; a++) s->bidx[pos[blk[uf_root(par, a)]]++] = a;
    for (int b = 0; b < nb; b++)
      for (int p = s->boff[b]; p < s->boff[b + 1]; p++) pos[s->bidx[p]] = p - s->boff[b];
    s->binv = gs_malloc((size_t)(s->bioff[nb] > 0 ? s->bioff[nb] : 1) * sizeof(double));
    bad = !s->binv;
  }
  for (int b = 0; !bad && b < s->nblk; b++) {
    const int o = s->boff[b], n = s->boff[b + 1] - o, r = s->bidx[o];
    memset(A, 0, (size_t)n * (size_t)n * sizeof *A);
    for (int k = 0; k < nz; k++)
      if (uf_root(par, i[k]) == r) A[pos[i[k]] * n + pos[j[k]]] = v[k];
    if (chol_dense(A, e + n, n)) {
      s->kbad = 1;
      continue;
    }
    double *Ai = s->binv + s->bioff[b];
    for (int c = 0; c < n; c++) {
      for (int p = 0; p < n; p++) e[p] = p == c ? 1.0 : 0.0;
      chol_dense_solve(A, e + n, n, e);
      for (int p = 0; p < n; p++) Ai[p * n + c] = e[p];
    }
  }
  gs_free(par);
  gs_free(pos);
  gs_free(blk);
  gs_free(A);
  gs_free(e);
  return bad;
}

int qsr_set_kff(qsr *s, int nz, const int *i, const int *j, const double *v)
{
  const int d = s->d;
  free_kff(s);
  s->kbad = 0;
  s->fact = 0;
  s->kcp = gs_calloc((size_t)d + 1, sizeof(int));
  s->kri = gs_malloc((size_t)(nz > 0 ? nz : 1) * sizeof(int));
  s->kv = gs_malloc((size_t)(nz > 0 ? nz : 1) * sizeof(double));
  if (!s->kcp || !s->kri || !s->kv) return 1;
  /* by columns, each column's rows in the order of the list */
  for (int e = 0; e < nz; e++) s->kcp[j[e] + 1]++;
  for (int c = 0; c < d; c++) s->kcp[c + 1] += s->kcp[c];
  int *fill = gs_malloc((size_t)(d > 0 ? d : 1) * sizeof(int));
  if (!fill) return 1;
  for (int c = 0; c < d; c++) fill[c] = s->kcp[c];
  for (int e = 0; e < nz; e++) {
    s->kri[fill[j[e]]] = i[e];
    s->kv[fill[j[e]]++] = v[e];
  }
  gs_free(fill);
  if (invert_blocks(s, nz, i, j, v)) return 1;
  /* the cheaper factorisation, by multiply-adds per factorisation and its
   * five solves (the ratio at the reference point) with every roller
   * loaded: the capacitance where the rollers are few against d (the FE
   * support, d = 66), the dense J where they are not (d = 22 at K = 12) */
  const double dd = (double)d, z = (double)s->Z, nk = (double)s->bioff[s->nblk];
  const double dense = dd * dd * dd / 6.0 + z * dd * dd / 2.0 + 5.0 * dd * dd;
  const double wood = z * nk + z * z * dd / 2.0 + z * z * z / 6.0 + 5.0 * (nk + 2.0 * z * dd + z * z);
  s->dense = dense < wood;
  if (!s->dense) return 0;
  const size_t d2 = (size_t)(d > 0 ? d * d : 1), d1 = (size_t)(d > 0 ? d : 1);
  s->kffd = gs_calloc(d2, sizeof(double));
  s->J = gs_calloc(d2, sizeof(double));
  s->dinv = gs_calloc(d1, sizeof(double));
  s->kphi = gs_calloc(d1, sizeof(double));
  if (!s->kffd || !s->J || !s->dinv || !s->kphi) return 1;
  for (int e = 0; e < nz; e++) s->kffd[j[e] * d + i[e]] = v[e];
  return 0;
}

/* R = K_ff q + f_t (the constant part of the residual). */
static void residual_linear(const qsr *s, const double *q, const double *ft, double *R)
{
  const int d = s->d;
  for (int i = 0; i < d; i++) R[i] = ft[i];
  for (int c = 0; c < d; c++) {
    const double qc = q[c];
    for (int e = s->kcp[c]; e < s->kcp[c + 1]; e++) R[s->kri[e]] += s->kv[e] * qc;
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

/* The dense path (qsr.dense): J = K_ff + sum_j k_j phi_j phi_j^T, its lower triangle by columns
 * (entry (i, c), i >= c, at J[c d + i]: every loop below runs down a
 * column, so that it vectorises) with the slopes k. */
static void dense_jacobian(const qsr *s, const double *k)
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

/* The factor of J = K_ff + sum_a k_a phi_a phi_a^T with the slopes k, at
 * the present phi (Woodbury: K_ff's block factor and the m x m
 * capacitance C = I + D^1/2 Phi K_ff^-1 Phi^T D^1/2 of the m loaded
 * rollers, D = diag k_a); 1 when K_ff or C is not positive definite. */
static int refactor(qsr *s, const double *k)
{
  const int d = s->d;
  s->factors++;
  s->age = 0;
  s->fact = 0;
  if (s->kbad) return 1;
  if (s->dense) {
    dense_jacobian(s, k);
    s->fact = !chol_factor(s->J, s->dinv, d);
    return !s->fact;
  }
  int m = 0;
  for (int j = 0; j < s->Z; j++) {
    if (!(k[j] > 0.0)) continue;
    memcpy(s->fphi + (size_t)m * (size_t)d, s->phi + (size_t)j * (size_t)d, (size_t)d * sizeof(double));
    s->fsk[m++] = sqrt(k[j]);
  }
  s->m = m;
  kff_solve_rows(s, s->fphi, s->fw, m);
  for (int a = 0; a < m; a++) {
    const double *pa = s->fphi + (size_t)a * (size_t)d;
    for (int b = 0; b <= a; b++)
      s->fc[a * m + b] = (a == b ? 1.0 : 0.0) + s->fsk[a] * s->fsk[b] * dot(pa, s->fw + (size_t)b * (size_t)d, d);
  }
  if (chol_dense(s->fc, s->fcd, m)) return 1;
  s->fact = 1;
  return 0;
}

/* Solve J x = b in place with the factor of refactor:
 * x = y - W D^1/2 C^-1 D^1/2 Phi y, y = K_ff^-1 b. */
static void jsolve(qsr *s, double *b)
{
  const int d = s->d, m = s->m;
  if (s->dense) {
    chol_solve(s->J, s->dinv, d, b);
    return;
  }
  double *y = s->t, *t = s->tz;
  kff_solve_rows(s, b, y, 1);
  for (int i = 0; i < d; i++) b[i] = y[i];
  for (int a = 0; a < m; a++) t[a] = s->fsk[a] * dot(s->fphi + (size_t)a * (size_t)d, b, d);
  chol_dense_solve(s->fc, s->fcd, m, t);
  for (int a = 0; a < m; a++) {
    const double ca = s->fsk[a] * t[a];
    const double *restrict w = s->fw + (size_t)a * (size_t)d;
    for (int i = 0; i < d; i++) b[i] -= ca * w[i];
  }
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
  jsolve(s, s->dq);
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
    jsolve(s, dq);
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
    jsolve(s, dq);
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
