/*
 * linsol_arrow.c - block-arrowhead Schur-complement direct solver (see
 * linsol_arrow.h for the structure and the elimination order).
 *
 * Storage (allocated once; "work" is zeroed once and then written only at
 * the pattern's positions by the scatter, so it needs no clearing):
 *   work = D | B | C | S, the scattered matrix, read-only after the scatter:
 *     D_j  bs x bs   block j (column-major)
 *     B_j  bs x ns   block rows, shared columns (column-major)
 *     C_j  ns x bs   shared rows, block columns (column-major)
 *     S    ns x ns   shared rows and columns (column-major)
 *   per block, written by setup:
 *     Di_j bs x bs   D_j^-1 (explicit: the solve is then two 5 x 5 products)
 *     BR_j nr x nv   B'_j[R, V] = B_j[R, V] with the kinematic columns
 *                    folded in (row-major)
 *     BP_j nr x np   B_j[R, P] (row-major)
 *     CT_j nt x bs   C_j[T, :] (column-major: the solve's axpy)
 *   SVP nv x np = S[V, P]; Sv nv x nv the Schur complement, LU in place;
 *   W nt x (nb nr), ST nt x nv: the update ST = W BR as one product.
 * Shared states are numbered 0..ns-1 in index order; V and P (the kinematic
 * rows, partner k_q, diagonal d_q, partner entry a_q) are lists of shared
 * numbers, R local block rows, T shared rows (T is part of V).
 *
 * Setup:  scatter A; Sv = S[V,V] with column k_q -= S[V,P_q] a_q / d_q;
 *         per block: Di_j, BR_j (same folding), BP_j, CT_j,
 *         W[:, j nr + r] = C_j[T,:] Di_j[:, R_r];
 *         Sv[T, V] -= W BR;  LU of Sv.
 * Solve:  bP = b_P / d;  b_V -= S[V,P] bP;  per block: t = b_j - B_j[:,P] bP
 *         (rows R), z_j = Di_j t, b_V[T] -= C_j[T,:] z_j;  x_V = Sv^-1 b_V;
 *         x_j = z_j - Di_j[:, R] (BR_j x_V);  x_P = (b_P - a x_k) / d.
 */
#include "solve/linsol_arrow.h"
#include "base/alloc.h"

#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

typedef struct arrow {
  int n, nb, bs, b0, ns;
  int nnz;
  int *colptr, *rowind;      /* the pattern (copy)                          */
  long *dst;                 /* pattern entry -> offset in work             */
  int *blk;                  /* state -> block, -1 shared                   */
  int *loc;                  /* state -> local index in block / shared no.  */
  int *sidx;                 /* shared no. -> state                         */
  int np, nv, nr, nt;        /* |P|, |V|, |R|, |T|                          */
  int *P, *kP;               /* kinematic shared rows and their partner     */
  int *V, *vpos;             /* Schur states; shared no. -> position in V   */
  int *R, *T;                /* coupled block rows; coupled shared rows     */
  double *work;              /* D | B | C | S, one array (scatter target)   */
  size_t nwork;
  double *D, *B, *C, *S;
  double *dP, *aP;           /* diagonal and partner entry of P rows        */
  double *Sv, *bV, *bP, *bT, *ST, *W;
  /* compact copies for the solve (setup writes them), per block j:
   *   Di_j  bs x bs     D_j^-1 (column-major)
   *   BR_j  nr x nv     B'_j[R, V] (row-major)
   *   BP_j  nr x np     B_j[R, P]  (row-major)
   *   CT_j  nt x bs     C_j[T, :]  (row-major)
   * SVP nv x np = S[V, P] (row-major); tpos[t] = position of T[t] in V */
  double *Di, *BR, *BP, *CT, *SVP;
  int ldt;                   /* leading dimension of CT's columns: nt
                                rounded up to a multiple of 8 (zero-padded)
                                when nt <= AR_TPAD, else nt                 */
  int *tpos;
  int *pivv;
  const sunindextype *seen_ptr; /* last sparse pattern verified (pointer)  */
  long lastflag;
} arrow;

#define AR(S) ((arrow *)(S)->content)

/* The solve accumulates the shared rows T in registers when |T| <= this,
 * padded to the next multiple of 8 (one AVX-512 vector): 29 -> 32 at the
 * default (cage, rings and the 11 ring modes' velocity rows), 5 -> 8 on
 * the rigid support, up to 37 -> 40 at n = 32 (K = 16). */
#define AR_TPAD 48

static SUNLinearSolver_Type ar_gettype(SUNLinearSolver S)
{
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID ar_getid(SUNLinearSolver S)
{
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}

static int ar_initialize(SUNLinearSolver S)
{
  AR(S)->lastflag = 0;
  return SUNLS_SUCCESS;
}

static sunindextype ar_lastflag(SUNLinearSolver S) { return (sunindextype)AR(S)->lastflag; }

static int ar_space(SUNLinearSolver S, long *lrw, long *liw)
{
  const arrow *a = AR(S);
  const long bs = a->bs, ns = a->ns;
  *lrw = (long)a->nwork + (long)a->nb * (bs * bs + 3L * bs * ns) + 3L * ns * ns + 5L * ns;
  *liw = 2L * a->nnz + 3L * a->n + 8L * ns + bs;
  return SUNLS_SUCCESS;
}

static void arrow_free_content(arrow *a)
{
  if (!a) return;
  gs_free(a->colptr);
  gs_free(a->rowind);
  gs_free(a->dst);
  gs_free(a->blk);
  gs_free(a->loc);
  gs_free(a->sidx);
  gs_free(a->P);
  gs_free(a->kP);
  gs_free(a->V);
  gs_free(a->vpos);
  gs_free(a->R);
  gs_free(a->T);
  gs_free(a->work);
  gs_free(a->dP);
  gs_free(a->aP);
  gs_free(a->Di);
  gs_free(a->BR);
  gs_free(a->BP);
  gs_free(a->CT);
  gs_free(a->SVP);
  gs_free(a->tpos);
  gs_free(a->Sv);
  gs_free(a->bT);
  gs_free(a->ST);
  gs_free(a->W);
  gs_free(a->bV);
  gs_free(a->bP);
  gs_free(a->pivv);
  gs_free(a);
}

static int ar_free(SUNLinearSolver S)
{
  if (!S) return SUNLS_SUCCESS;
  arrow_free_content(AR(S));
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

/* LU with partial pivoting of the m x m column-major a (leading dim m).
 * 0 ok, k + 1 when pivot k is zero. */
static inline __attribute__((always_inline)) int lu_factor(double *a, int m, int *piv)
{
  for (int k = 0; k < m; k++) {
    double *ck = a + (size_t)k * (size_t)m;
    int p = k;
    double best = fabs(ck[k]);
    for (int i = k + 1; i < m; i++)
      if (fabs(ck[i]) > best) {
        best = fabs(ck[i]);
        p = i;
      }
    piv[k] = p;
    if (best == 0.0) return k + 1;
    if (p != k)
      for (int c = 0; c < m; c++) {
        double *cc = a + (size_t)c * (size_t)m;
        double t = cc[k];
        cc[k] = cc[p];
        cc[p] = t;
      }
    const double inv = 1.0 / ck[k];
    for (int i = k + 1; i < m; i++) ck[i] *= inv;
    for (int c = k + 1; c < m; c++) {
      double *cc = a + (size_t)c * (size_t)m;
      const double f = cc[k];
      if (f != 0.0)
        for (int i = k + 1; i < m; i++) cc[i] -= f * ck[i];
    }
  }
  return 0;
}

/* Solve with the factors of lu_factor, b overwritten by x. */
static inline __attribute__((always_inline)) void lu_solve(const double *restrict a, int m,
                                                           const int *restrict piv,
                                                           double *restrict b)
{
  /* all interchanges first: lu_factor swaps whole rows, the stored L too */
  for (int k = 0; k < m; k++) {
    const int p = piv[k];
    if (p != k) {
      double t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
  }
  for (int k = 0; k < m; k++) {
    const double *ck = a + (size_t)k * (size_t)m;
    const double bk = b[k];
    if (bk != 0.0)
      for (int i = k + 1; i < m; i++) b[i] -= ck[i] * bk;
  }
  for (int k = m - 1; k >= 0; k--) {
    const double *ck = a + (size_t)k * (size_t)m;
    b[k] /= ck[k];
    const double bk = b[k];
    if (bk != 0.0)
      for (int i = 0; i < k; i++) b[i] -= ck[i] * bk;
  }
}

/* x . y with four partial sums: the single-chain loop is latency-bound
 * (one dependent add per element, no reassociation without -ffast-math);
 * the order of the additions is fixed, so results are reproducible. */
static inline __attribute__((always_inline)) double dot(const double *restrict x,
                                                        const double *restrict y, int m)
{
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int i = 0;
  for (; i + 4 <= m; i += 4) {
    s0 += x[i] * y[i];
    s1 += x[i + 1] * y[i + 1];
    s2 += x[i + 2] * y[i + 2];
    s3 += x[i + 3] * y[i + 3];
  }
  for (; i < m; i++) s0 += x[i] * y[i];
  return (s0 + s1) + (s2 + s3);
}

/* C (m x p, row-major, ldc p) = A (m x k, row-major) B (k x p, row-major),
 * in 4 x 4 tiles with 16 independent accumulators (the plain triple loop
 * runs at one dependent add per cycle). */
static void gemm_rm(int m, int p, int k, const double *A, const double *B, double *C)
{
  int i = 0;
  for (; i + 4 <= m; i += 4) {
    int j = 0;
    for (; j + 4 <= p; j += 4) {
      double c[4][4] = {{0.0}};
      for (int q = 0; q < k; q++) {
        const double *b = B + (size_t)q * (size_t)p + (size_t)j;
        for (int ii = 0; ii < 4; ii++) {
          const double aq = A[(size_t)(i + ii) * (size_t)k + (size_t)q];
          for (int jj = 0; jj < 4; jj++) c[ii][jj] += aq * b[jj];
        }
      }
      for (int ii = 0; ii < 4; ii++)
        for (int jj = 0; jj < 4; jj++) C[(size_t)(i + ii) * (size_t)p + (size_t)(j + jj)] = c[ii][jj];
    }
    for (; j < p; j++)
      for (int ii = 0; ii < 4; ii++) {
        double c = 0.0;
        for (int q = 0; q < k; q++)
          c += A[(size_t)(i + ii) * (size_t)k + (size_t)q] * B[(size_t)q * (size_t)p + (size_t)j];
        C[(size_t)(i + ii) * (size_t)p + (size_t)j] = c;
      }
  }
  for (; i < m; i++)
    for (int j = 0; j < p; j++) {
      double c = 0.0;
      for (int q = 0; q < k; q++) c += A[(size_t)i * (size_t)k + (size_t)q] * B[(size_t)q * (size_t)p + (size_t)j];
      C[(size_t)i * (size_t)p + (size_t)j] = c;
    }
}

/* Values of the pattern entries from A (dense, or sparse with the same
 * pattern), scattered into D, B, C, S.  0 ok, -1 wrong matrix. */
static int scatter(arrow *a, SUNMatrix A)
{
  const int n = a->n;
  if (SUNMatGetID(A) == SUNMATRIX_SPARSE) {
    if (SUNSparseMatrix_SparseType(A) != CSC_MAT || SUNSparseMatrix_Columns(A) != n) return -1;
    const sunindextype *cp = SUNSparseMatrix_IndexPointers(A);
    const sunindextype *ri = SUNSparseMatrix_IndexValues(A);
    if (cp[n] != a->nnz) return -1;
    /* the pattern is checked in full once per array; CVODE copies values
     * into the same arrays afterwards (SUNMatCopy keeps the structure) */
    if (ri != a->seen_ptr) {
      for (int c = 0; c <= n; c++)
        if (cp[c] != a->colptr[c]) return -1;
      for (int k = 0; k < a->nnz; k++)
        if (ri[k] != a->rowind[k]) return -1;
      a->seen_ptr = ri;
    }
    const double *v = SUNSparseMatrix_Data(A);
    for (int k = 0; k < a->nnz; k++) a->work[a->dst[k]] = v[k];
    return 0;
  }
  if (SUNMatGetID(A) == SUNMATRIX_DENSE) {
    if (SUNDenseMatrix_Rows(A) != n || SUNDenseMatrix_Columns(A) != n) return -1;
    const double *v = SUNDenseMatrix_Data(A);
    for (int c = 0; c < n; c++)
      for (int k = a->colptr[c]; k < a->colptr[c + 1]; k++)
        a->work[a->dst[k]] = v[(size_t)c * (size_t)n + (size_t)a->rowind[k]];
    return 0;
  }
  return -1;
}

/* Block j's part of the setup (ar_setup): Di_j, BR_j, BP_j, CT_j and its
 * columns of W; 0, or the failed pivot + 1 of D_j's LU. */
static inline __attribute__((always_inline)) int setup_block(arrow *a, int j, int bs)
{
  const int ns = a->ns, nv = a->nv, nr = a->nr, nt = a->nt, np = a->np;
  const int K = a->nb * nr;
  double lu[256];
  int piv[16];
  memcpy(lu, a->D + (size_t)j * (size_t)(bs * bs), (size_t)(bs * bs) * sizeof *lu);
  const int rc = lu_factor(lu, bs, piv);
  if (rc) return rc;
  double *Di = a->Di + (size_t)j * (size_t)(bs * bs);
  for (int l = 0; l < bs; l++) {
    double *e = Di + (size_t)l * (size_t)bs;
    for (int i = 0; i < bs; i++) e[i] = 0.0;
    e[l] = 1.0;
    lu_solve(lu, bs, piv, e);
  }
  const double *Bj = a->B + (size_t)j * (size_t)(ns * bs);
  double *BR = a->BR + (size_t)j * (size_t)(nr * nv);
  double *BP = a->BP + (size_t)j * (size_t)(nr * np);
  for (int r = 0; r < nr; r++) {
    double *br = BR + (size_t)r * (size_t)nv, *bp = BP + (size_t)r * (size_t)np;
    for (int v = 0; v < nv; v++) br[v] = Bj[(size_t)a->V[v] * (size_t)bs + (size_t)a->R[r]];
    for (int q = 0; q < np; q++) {
      bp[q] = Bj[(size_t)a->P[q] * (size_t)bs + (size_t)a->R[r]];
      br[a->vpos[a->kP[q]]] -= bp[q] * a->aP[q] / a->dP[q];
    }
  }
  const double *Cj = a->C + (size_t)j * (size_t)(ns * bs);
  const int ldt = a->ldt;
  double *CT = a->CT + (size_t)j * (size_t)(ldt * bs); /* column-major nt x bs, ld ldt */
  for (int l = 0; l < bs; l++)
    for (int t = 0; t < nt; t++)
      CT[(size_t)l * (size_t)ldt + (size_t)t] = Cj[(size_t)l * (size_t)ns + (size_t)a->T[t]];
  /* W[t][j nr + r] = C_j[T_t, :] . D_j^-1[:, R_r] */
  for (int t = 0; t < nt; t++)
    for (int r = 0; r < nr; r++) {
      const double *e = Di + (size_t)a->R[r] * (size_t)bs;
      double w = 0.0;
      for (int l = 0; l < bs; l++) w += CT[(size_t)l * (size_t)ldt + (size_t)t] * e[l];
      a->W[(size_t)t * (size_t)K + (size_t)(j * nr + r)] = w;
    }
  return 0;
}

static int ar_setup(SUNLinearSolver S, SUNMatrix A)
{
  arrow *a = AR(S);
  const int bs = a->bs, ns = a->ns, nv = a->nv, nr = a->nr, nt = a->nt, np = a->np;
  if (scatter(a, A) != 0) {
    a->lastflag = SUNLS_PACKAGE_FAIL_UNREC;
    return SUNLS_PACKAGE_FAIL_UNREC;
  }
  /* The scattered D, B, C, S are only read from here on (the pattern's
   * positions are rewritten by every scatter, all others stay zero). */
  for (int q = 0; q < np; q++) {
    const int i = a->P[q], k = a->kP[q];
    const double d = a->S[(size_t)i * (size_t)ns + (size_t)i];
    if (d == 0.0) {
      a->lastflag = (long)a->sidx[i] + 1;
      return SUNLS_LUFACT_FAIL;
    }
    a->dP[q] = d;
    a->aP[q] = a->S[(size_t)k * (size_t)ns + (size_t)i];
  }
  /* S[V, P] (solve) and S'[V, V]: column k_q -= column P_q a_q / d_q */
  for (int v = 0; v < nv; v++)
    for (int q = 0; q < np; q++)
      a->SVP[(size_t)v * (size_t)np + (size_t)q] =
          a->S[(size_t)a->P[q] * (size_t)ns + (size_t)a->V[v]];
  for (int c = 0; c < nv; c++)
    for (int r = 0; r < nv; r++)
      a->Sv[(size_t)c * (size_t)nv + (size_t)r] = a->S[(size_t)a->V[c] * (size_t)ns + (size_t)a->V[r]];
  for (int q = 0; q < np; q++) {
    const double f = a->aP[q] / a->dP[q];
    double *col = a->Sv + (size_t)a->vpos[a->kP[q]] * (size_t)nv;
    for (int v = 0; v < nv; v++) col[v] -= a->SVP[(size_t)v * (size_t)np + (size_t)q] * f;
  }
  /* ST (nt x nv, row-major) = sum over blocks of C_j[T,:] D_j^-1[:,R] B'_j[R,V]
   *                         = W (nt x nb nr) BR (nb nr x nv), one product */
  const int K = a->nb * nr;
  for (int j = 0; j < a->nb; j++) {
    /* the planar roller's block size as a literal: the 5 x 5 work unrolls */
    const int rc = bs == 5 ? setup_block(a, j, 5) : setup_block(a, j, bs);
    if (rc) {
      a->lastflag = (long)(a->b0 + bs * j + rc);
      return SUNLS_LUFACT_FAIL;
    }
  }
  gemm_rm(nt, nv, K, a->W, a->BR, a->ST);
  for (int t = 0; t < nt; t++) {
    const double *st = a->ST + (size_t)t * (size_t)nv;
    const size_t row = (size_t)a->tpos[t];
    for (int v = 0; v < nv; v++) a->Sv[(size_t)v * (size_t)nv + row] -= st[v];
  }
  int rc = lu_factor(a->Sv, nv, a->pivv);
  if (rc) {
    a->lastflag = (long)a->sidx[a->V[rc - 1]] + 1;
    return SUNLS_LUFACT_FAIL;
  }
  a->lastflag = 0;
  return SUNLS_SUCCESS;
}

/* Forward pass over block j: z = D_j^-1 (b_j - B_j[:, P] bP) into xj and
 * z.  The block's values live in locals while they are accumulated: a
 * store to x followed by a wider load of the same words stalls on store
 * forwarding, and the pointers may alias. */
static inline __attribute__((always_inline)) void block_forward(const arrow *a, int j,
                                                                double *restrict xj,
                                                                const double *restrict bP,
                                                                double *restrict z, int bs)
{
  const int nr = a->nr, np = a->np;
  const double *restrict BP = a->BP + (size_t)j * (size_t)(nr * np);
  const double *restrict Di = a->Di + (size_t)j * (size_t)(bs * bs);
  double t5[16];
  for (int l = 0; l < bs; l++) t5[l] = xj[l];
  for (int r = 0; r < nr; r++) t5[a->R[r]] -= dot(BP + (size_t)r * (size_t)np, bP, np);
  for (int l = 0; l < bs; l++) z[l] = 0.0;
  for (int c = 0; c < bs; c++) {
    const double *restrict col = Di + (size_t)c * (size_t)bs;
    const double tc = t5[c];
    for (int l = 0; l < bs; l++) z[l] += col[l] * tc;
  }
  for (int l = 0; l < bs; l++) xj[l] = z[l];
}

/* bT[0..m) += C_j[T, :] z_j over every block, column by column (axpys in
 * the order block, column: the same sums whatever m).  With m a
 * compile-time length (the padded ldt), bT is a local array the compiler
 * keeps in vector registers across the blocks (CT zero-padded to ldt
 * rows); the general path accumulates in memory. */
static inline __attribute__((always_inline)) void forward_all(const arrow *a, double *restrict xx,
                                                              const double *restrict bP,
                                                              double *restrict bT, int m, int bs)
{
  const int ldt = a->ldt;
  for (int j = 0; j < a->nb; j++) {
    double z[16];
    block_forward(a, j, xx + a->b0 + bs * j, bP, z, bs);
    const double *restrict CT = a->CT + (size_t)j * (size_t)(ldt * bs);
    for (int l = 0; l < bs; l++) {
      const double zl = z[l];
      if (zl == 0.0) continue;
      const double *restrict col = CT + (size_t)l * (size_t)ldt;
      for (int t = 0; t < m; t++) bT[t] += col[t] * zl;
    }
  }
}

/* Backward pass over block j: x_j = z_j - Di_j[:, R] (BR_j x_V). */
static inline __attribute__((always_inline)) void block_backward(const arrow *a, int j,
                                                                 double *restrict xj,
                                                                 const double *restrict xV, int bs)
{
  const int nv = a->nv, nr = a->nr;
  const double *restrict BR = a->BR + (size_t)j * (size_t)(nr * nv);
  const double *restrict Di = a->Di + (size_t)j * (size_t)(bs * bs);
  double z[16];
  for (int l = 0; l < bs; l++) z[l] = xj[l];
  for (int r = 0; r < nr; r++) {
    const double acc = dot(BR + (size_t)r * (size_t)nv, xV, nv);
    const double *restrict e = Di + (size_t)a->R[r] * (size_t)bs;
    for (int l = 0; l < bs; l++) z[l] -= e[l] * acc;
  }
  for (int l = 0; l < bs; l++) xj[l] = z[l];
}

/* The blocks' forward pass, the Schur solve and the backward pass for
 * the block size bs (a literal at the call, so that the 5 x 5 products
 * unroll; the same operations in the same order whatever bs is). */
static inline __attribute__((always_inline)) void solve_blocks(const arrow *a, double *restrict xx,
                                                               const double *restrict bP,
                                                               double *restrict bV, int bs)
{
  const int nt = a->nt, nv = a->nv;
  if (a->ldt <= AR_TPAD) { /* padded to a multiple of 8 (linsol_arrow_create) */
    double acc[AR_TPAD];
    for (int t = 0; t < AR_TPAD; t++) acc[t] = 0.0;
    switch (a->ldt) { /* a compile-time length per case: acc stays in registers */
    case 8: forward_all(a, xx, bP, acc, 8, bs); break;
    case 16: forward_all(a, xx, bP, acc, 16, bs); break;
    case 24: forward_all(a, xx, bP, acc, 24, bs); break;
    case 32: forward_all(a, xx, bP, acc, 32, bs); break;
    case 40: forward_all(a, xx, bP, acc, 40, bs); break;
    default: forward_all(a, xx, bP, acc, 48, bs); break;
    }
    for (int t = 0; t < nt; t++) bV[a->tpos[t]] -= acc[t];
  } else {
    double *restrict bT = a->bT;
    for (int t = 0; t < nt; t++) bT[t] = 0.0;
    forward_all(a, xx, bP, bT, nt, bs);
    for (int t = 0; t < nt; t++) bV[a->tpos[t]] -= bT[t];
  }
  lu_solve(a->Sv, nv, a->pivv, bV);
  for (int v = 0; v < nv; v++) xx[a->sidx[a->V[v]]] = bV[v];
  for (int j = 0; j < a->nb; j++) block_backward(a, j, xx + a->b0 + bs * j, bV, bs);
}

static int ar_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
  (void)A;
  (void)tol;
  arrow *a = AR(S);
  const int bs = a->bs, nv = a->nv, np = a->np;
  const double *bb = N_VGetArrayPointer(b);
  double *xx = N_VGetArrayPointer(x);
  if (xx != bb) memcpy(xx, bb, (size_t)a->n * sizeof *xx);
  /* x holds the right-hand side from here on, and the solution at the end */
  double *restrict bP = a->bP, *restrict bV = a->bV;
  for (int q = 0; q < np; q++) bP[q] = xx[a->sidx[a->P[q]]] / a->dP[q];
  for (int v = 0; v < nv; v++)
    bV[v] = xx[a->sidx[a->V[v]]] - dot(a->SVP + (size_t)v * (size_t)np, bP, np);
  if (bs == 5) solve_blocks(a, xx, bP, bV, 5); /* the planar roller: a compile-time size */
  else solve_blocks(a, xx, bP, bV, bs);
  for (int q = 0; q < np; q++) {
    const int i = a->sidx[a->P[q]], k = a->sidx[a->kP[q]];
    xx[i] = (xx[i] - a->aP[q] * xx[k]) / a->dP[q];
  }
  a->lastflag = 0;
  return SUNLS_SUCCESS;
}

/* The scatter map (pattern entry -> offset in work) with the row counts,
 * diagonals, partners and the coupled block rows (rmark) and shared rows
 * (tmark) it meets; fails on a column not ascending or two blocks coupled. */
static gs_status scatter_map(arrow *a, int *rowcount, int *partner, int *hasdiag, int *rmark,
                             int *tmark, gs_error *err)
{
  const int n = a->n, bs = a->bs, ns = a->ns;
  const size_t offB = (size_t)a->nb * (size_t)(bs * bs);
  const size_t offC = offB + (size_t)a->nb * (size_t)(bs * ns);
  const size_t offS = offC + (size_t)a->nb * (size_t)(ns * bs);
  for (int c = 0; c < n; c++) {
    for (int k = a->colptr[c]; k < a->colptr[c + 1]; k++) {
      const int r = a->rowind[k];
      if (r < 0 || r >= n || (k > a->colptr[c] && r <= a->rowind[k - 1]))
        return GS_FAIL(err, GS_EINPUT, "linsol_arrow: pattern column %d is not ascending", c);
      rowcount[r]++;
      if (r == c) hasdiag[r] = 1;
      else partner[r] = c;
      const int br = a->blk[r], bc = a->blk[c], lr = a->loc[r], lc = a->loc[c];
      size_t d;
      if (br >= 0 && bc >= 0) {
        if (br != bc)
          return GS_FAIL(err, GS_EINPUT,
                         "linsol_arrow: pattern couples blocks %d and %d (entry %d, %d)", br, bc,
                         r, c);
        d = (size_t)br * (size_t)(bs * bs) + (size_t)lc * (size_t)bs + (size_t)lr;
      } else if (br >= 0) {
        d = offB + (size_t)br * (size_t)(bs * ns) + (size_t)lc * (size_t)bs + (size_t)lr;
        rmark[lr] = 1;
      } else if (bc >= 0) {
        d = offC + (size_t)bc * (size_t)(ns * bs) + (size_t)lc * (size_t)ns + (size_t)lr;
        tmark[lr] = 1;
      } else {
        d = offS + (size_t)lc * (size_t)ns + (size_t)lr;
      }
      a->dst[k] = (long)d;
    }
  }
  return GS_OK;
}

/* The shared states sorted into the kinematic rows P (with their partner
 * kP) and the Schur states V, and the lists R and T of the coupled rows. */
static void classify_rows(arrow *a, const int *cand, const int *partner, const int *rmark,
                          const int *tmark)
{
  const int bs = a->bs, ns = a->ns;
  a->np = a->nv = 0;
  for (int s = 0; s < ns; s++) {
    const int ks = cand[s] ? a->loc[partner[a->sidx[s]]] : -1;
    if (cand[s] && !cand[ks]) {
      a->P[a->np] = s;
      a->kP[a->np] = ks;
      a->np++;
      a->vpos[s] = -1;
    } else {
      a->vpos[s] = a->nv;
      a->V[a->nv++] = s;
    }
  }
  a->nr = 0;
  for (int l = 0; l < bs; l++)
    if (rmark[l]) a->R[a->nr++] = l;
  a->nt = 0;
  for (int s = 0; s < ns; s++)
    if (tmark[s]) {
      a->tpos[a->nt] = a->vpos[s];
      a->T[a->nt++] = s;
    }
}

/* Kinematic rows, coupled rows and the scatter map from the pattern. */
static gs_status analyse(arrow *a, gs_error *err)
{
  const int n = a->n, bs = a->bs, ns = a->ns;
  int *rowcount = gs_calloc((size_t)n, sizeof *rowcount);
  int *partner = gs_malloc((size_t)n * sizeof *partner);
  int *hasdiag = gs_calloc((size_t)n, sizeof *hasdiag);
  int *rmark = gs_calloc((size_t)bs, sizeof *rmark);
  int *tmark = gs_calloc((size_t)ns, sizeof *tmark);
  int *cand = gs_calloc((size_t)ns, sizeof *cand);
  gs_status st = GS_OK;
  if (!rowcount || !partner || !hasdiag || !rmark || !tmark || !cand) {
    st = GS_FAIL(err, GS_ENOMEM, "linsol_arrow: out of memory");
    goto cleanup;
  }
  for (int i = 0; i < n; i++) partner[i] = -1;
  if ((st = scatter_map(a, rowcount, partner, hasdiag, rmark, tmark, err)) != GS_OK)
    goto cleanup;
  /* kinematic candidates: shared rows with the diagonal and one other
   * shared entry, no block entry */
  for (int s = 0; s < ns; s++) {
    const int i = a->sidx[s];
    cand[s] = rowcount[i] == 2 && hasdiag[i] && partner[i] >= 0 && a->blk[partner[i]] < 0 &&
              !tmark[s];
  }
  classify_rows(a, cand, partner, rmark, tmark);
  if (a->nr > 8 || bs > 16) {
    st = GS_FAIL(err, GS_EINPUT, "linsol_arrow: blocks of %d states with %d coupled rows "
                 "(at most 16 and 8)", bs, a->nr);
    goto cleanup;
  }
cleanup:
  gs_free(rowcount);
  gs_free(partner);
  gs_free(hasdiag);
  gs_free(rmark);
  gs_free(tmark);
  gs_free(cand);
  return st;
}

/* The arrays of the pattern, the scatter target and the setup's and the
 * solve's copies (sizes from n, nb, bs, ns and nnz, set before). */
static gs_status arrow_alloc(arrow *a, gs_error *err)
{
  const int n = a->n, nblk = a->nb, bs = a->bs, ns = a->ns, nnz = a->nnz;
  a->colptr = gs_malloc((size_t)(n + 1) * sizeof *a->colptr);
  a->rowind = gs_malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *a->rowind);
  a->dst = gs_malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *a->dst);
  a->blk = gs_malloc((size_t)n * sizeof *a->blk);
  a->loc = gs_malloc((size_t)n * sizeof *a->loc);
  const size_t ns1 = (size_t)(ns > 0 ? ns : 1);
  a->sidx = gs_malloc(ns1 * sizeof *a->sidx);
  a->P = gs_malloc(ns1 * sizeof *a->P);
  a->kP = gs_malloc(ns1 * sizeof *a->kP);
  a->V = gs_malloc(ns1 * sizeof *a->V);
  a->vpos = gs_malloc(ns1 * sizeof *a->vpos);
  a->R = gs_malloc((size_t)bs * sizeof *a->R);
  a->T = gs_malloc(ns1 * sizeof *a->T);
  a->nwork = (size_t)nblk * (size_t)(bs * bs + 2 * bs * ns) + (size_t)ns * (size_t)ns;
  /* zero once: the scatter writes only the pattern's positions */
  a->work = gs_calloc(a->nwork > 0 ? a->nwork : 1, sizeof *a->work);
  a->dP = gs_malloc(ns1 * sizeof *a->dP);
  a->aP = gs_malloc(ns1 * sizeof *a->aP);
  const size_t nb1 = (size_t)(nblk > 0 ? nblk : 1);
  a->Di = gs_malloc(nb1 * (size_t)(bs * bs) * sizeof *a->Di);
  a->BR = gs_malloc(nb1 * (size_t)bs * ns1 * sizeof *a->BR);
  a->BP = gs_malloc(nb1 * (size_t)bs * ns1 * sizeof *a->BP);
  /* zeroed: the padding rows of CT (ldt > nt) are never written */
  a->CT = gs_calloc(nb1 * (size_t)bs * (ns1 > AR_TPAD ? ns1 : AR_TPAD), sizeof *a->CT);
  a->SVP = gs_malloc(ns1 * ns1 * sizeof *a->SVP);
  a->tpos = gs_malloc(ns1 * sizeof *a->tpos);
  a->bT = gs_malloc(ns1 * sizeof *a->bT);
  a->ST = gs_malloc(ns1 * ns1 * sizeof *a->ST);
  a->W = gs_malloc(ns1 * nb1 * (size_t)bs * sizeof *a->W);
  a->Sv = gs_malloc(ns1 * ns1 * sizeof *a->Sv);
  a->bV = gs_malloc(ns1 * sizeof *a->bV);
  a->bP = gs_malloc(ns1 * sizeof *a->bP);
  a->pivv = gs_malloc(ns1 * sizeof *a->pivv);
  if (!a->colptr || !a->rowind || !a->dst || !a->blk || !a->loc || !a->sidx || !a->P || !a->kP ||
      !a->V || !a->vpos || !a->R || !a->T || !a->work || !a->dP || !a->aP || !a->bT || !a->ST || !a->W ||
      !a->Sv || !a->bV || !a->bP || !a->pivv || !a->Di || !a->BR ||
      !a->BP || !a->CT || !a->SVP || !a->tpos)
    return GS_FAIL(err, GS_ENOMEM, "linsol_arrow: out of memory (n = %d)", n);
  return GS_OK;
}

/* The parts D | B | C | S of work, and each state's block and local index
 * (blocks b0 .. b0 + nb bs - 1; the rest shared, numbered in index order). */
static void number_states(arrow *a)
{
  const int n = a->n, nblk = a->nb, bs = a->bs, ns = a->ns, b0 = a->b0;
  a->D = a->work;
  a->B = a->D + (size_t)nblk * (size_t)(bs * bs);
  a->C = a->B + (size_t)nblk * (size_t)(bs * ns);
  a->S = a->C + (size_t)nblk * (size_t)(ns * bs);
  for (int i = 0, s = 0; i < n; i++) {
    if (i >= b0 && i < b0 + nblk * bs) {
      a->blk[i] = (i - b0) / bs;
      a->loc[i] = (i - b0) % bs;
    } else {
      a->blk[i] = -1;
      a->loc[i] = s;
      a->sidx[s++] = i;
    }
  }
}

gs_status linsol_arrow_create(N_Vector y, int n, int nblk, int bs, int b0, const int *colptr,
                              const int *rowind, SUNContext sun, SUNLinearSolver *out,
                              gs_error *err)
{
  *out = NULL;
  if (n < 1 || nblk < 0 || bs < 1 || b0 < 0 || b0 + nblk * bs > n || !colptr || !rowind ||
      (y && N_VGetLength(y) != n))
    return GS_FAIL(err, GS_EINPUT,
                   "linsol_arrow: inconsistent sizes (n %d, %d blocks of %d from %d)", n, nblk,
                   bs, b0);
  arrow *a = gs_calloc(1, sizeof *a);
  SUNLinearSolver S = NULL;
  gs_status st = GS_OK;
  if (!a) return GS_FAIL(err, GS_ENOMEM, "linsol_arrow: out of memory");
  a->n = n;
  a->nb = nblk;
  a->bs = bs;
  a->b0 = b0;
  a->ns = n - nblk * bs;
  a->nnz = colptr[n];
  if ((st = arrow_alloc(a, err)) != GS_OK) goto cleanup;
  memcpy(a->colptr, colptr, (size_t)(n + 1) * sizeof *colptr);
  memcpy(a->rowind, rowind, (size_t)a->nnz * sizeof *rowind);
  number_states(a);
  if ((st = analyse(a, err))) goto cleanup;
  a->ldt = a->nt <= AR_TPAD ? (a->nt + 7) / 8 * 8 : a->nt;
  S = SUNLinSolNewEmpty(sun);
  if (!S) {
    st = GS_FAIL(err, GS_ENOMEM, "linsol_arrow: SUNLinSolNewEmpty failed");
    goto cleanup;
  }
  S->ops->gettype = ar_gettype;
  S->ops->getid = ar_getid;
  S->ops->initialize = ar_initialize;
  S->ops->setup = ar_setup;
  S->ops->solve = ar_solve;
  S->ops->lastflag = ar_lastflag;
  S->ops->space = ar_space;
  S->ops->free = ar_free;
  S->content = a;
  *out = S;
  return GS_OK;
cleanup:
  arrow_free_content(a);
  return st;
}

void linsol_arrow_sizes(SUNLinearSolver S, int *n_kinematic, int *n_schur, int *n_block_rows,
                        int *n_shared_rows)
{
  const arrow *a = AR(S);
  if (n_kinematic) *n_kinematic = a->np;
  if (n_schur) *n_schur = a->nv;
  if (n_block_rows) *n_block_rows = a->nr;
  if (n_shared_rows) *n_shared_rows = a->nt;
}
