/*
 * sim_linsys.c - the linear algebra of a run's Newton iterations
 * (sim_impl.h): the dense or CSC Newton matrix I - gamma J, the Jacobian
 * (structured model_jacobian, or plain forward differences on a sparse
 * matrix), CVODE's linear-system callback that forms I - gamma J from the
 * saved J, and a timing wrapper around the linear solver.  The choices
 * and their measurements: sim.c's header and docs/performance.md.
 */
#include "solve/sim_impl.h"

#include "base/alloc.h"
#include "base/util.h"
#include "solve/linsol_arrow.h"
#include "physics/model_jac.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

/* Plain forward differences over all n columns with CVODE's increments
 * (cvLsDenseDQJac: inc_j = max(sqrt(u) |y_j|, minInc / ewt_j), minInc =
 * 1000 |h| u n ||f||_wrms): what solver.jacobian = fd means on a sparse
 * matrix, where CVODE has no difference-quotient Jacobian of its own. */
static int jac_plain_fd(run *R, double t, N_Vector yv, N_Vector fy)
{
  const int n = R->L->n;
  double *y = N_VGetArrayPointer(yv);
  const double *f0 = N_VGetArrayPointer(fy);
  if (CVodeGetErrWeights(R->cv, R->ewv) != CV_SUCCESS) return -1;
  const double *ewt = N_VGetArrayPointer(R->ewv);
  double h = 0.0;
  CVodeGetCurrentStep(R->cv, &h);
  const double u = SUN_UNIT_ROUNDOFF, srur = sqrt(u);
  const double fnorm = N_VWrmsNorm(fy, R->ewv);
  int rc = 0;
  const double minInc = fnorm != 0.0 ? 1000.0 * fabs(h) * u * (double)n * fnorm : 1.0;
  for (int j = 0; j < n; j++) {
    const double ys = y[j];
    const double inc = fmax(srur * fabs(ys), minInc / ewt[j]);
    y[j] = ys + inc;
    rc = model_rhs(R->m, t, y, R->ftmp);
    y[j] = ys;
    if (rc != 0) return rc;
    double *col = R->Jd + (size_t)j * (size_t)n;
    for (int i = 0; i < n; i++) col[i] = (R->ftmp[i] - f0[i]) / inc;
  }
  return 0;
}

/* CVODE's own difference-quotient Jacobian of a dense matrix (SUNDIALS 6
 * cvode_ls.c; exported by libsundials_cvode, declared only in its private
 * cvode_ls_impl.h): the baseline's Jacobian, called as shipped. */
int cvLsDenseDQJac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jac, void *cvode_mem,
                   N_Vector tmp1);

/* The dense baseline's Jacobian: CVODE's cvLsDenseDQJac with the model's
 * inner solves (the quasi-static ring's condensation) to rounding, f(y)
 * included, so that each column's difference is that of the model and not
 * of the inner Newton's stopping error (1e-11 m against increments that
 * move q by ~1e-15 m: the level was 120 dB against 68 dB before).  CVODE
 * counts the n column evaluations as lin_rhs_evals; the one at y is booked
 * in the Jacobian's rhs equivalents. */
static int jac_dense_dq(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                        N_Vector t2, N_Vector t3)
{
  (void)fy;
  (void)t3;
  run *R = ud;
  model_set_exact_flexure(R->m, 1);
  int rc = model_rhs(R->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(t2));
  if (rc == 0) rc = cvLsDenseDQJac(t, y, t2, J, R->cv, t1);
  model_set_exact_flexure(R->m, 0);
  R->jac_rhs_equiv += 1;
  return rc;
}

/* J at (t, y) into R->Jd (dense, column-major), and for a sparse A its
 * pattern's values into R->Jv.  solver.jacobian = structured: the structured
 * finite-difference Jacobian of the model (model_jacobian); = fd with a
 * sparse matrix: jac_plain_fd. */
static int eval_jacobian(run *R, double t, N_Vector y, N_Vector fy)
{
  const double t0 = gs_monotonic_s();
  int rc;
  if (R->jac_kind == 2) {
    rc = jac_plain_fd(R, t, y, fy);
    R->jac_rhs_equiv += R->L->n;
  } else {
    rc = model_jacobian(R->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy), R->Jd);
    /* full evaluations: cage, inner and outer translation columns; the
     * roller columns cost about 9 roller sweeps (model_jac.h) */
    R->jac_rhs_equiv += (R->L->modes > 0 ? R->L->modes : R->L->n) - R->L->cage + 9;
  }
  if (rc == 0 && R->sparse) {
    const size_t n = (size_t)R->L->n;
    for (int c = 0; c < R->L->n; c++)
      for (int k = R->colptr[c]; k < R->colptr[c + 1]; k++)
        R->Jv[k] = R->Jd[(size_t)c * n + (size_t)R->rowind[k]];
  }
  R->njac++;
  R->t_jac += gs_monotonic_s() - t0;
  return rc;
}

/* CVODE's linear-system callback: A = I - gamma J with J re-evaluated only
 * when CVODE says it is stale (jok false), else the saved one (the same
 * reuse rule as CVODE's own cvLsLinSys, without its copy of J and the
 * unoptimised SUNMatCopy / SUNMatScaleAddI of the library). */
static int linsys_cb(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok,
                     sunbooleantype *jcur, sunrealtype gamma, void *ud, N_Vector t1, N_Vector t2,
                     N_Vector t3)
{
  (void)t1;
  (void)t2;
  (void)t3;
  run *R = ud;
  if (!jok) {
    int rc = eval_jacobian(R, t, y, fy);
    if (rc != 0) return rc;
    *jcur = SUNTRUE;
  } else {
    *jcur = SUNFALSE;
  }
  const double t0 = gs_monotonic_s();
  const int n = R->L->n;
  if (R->sparse) {
    double *v = SUNSparseMatrix_Data(A);
    for (int k = 0; k < R->nnz; k++) v[k] = -gamma * R->Jv[k];
    for (int c = 0; c < n; c++) v[R->diagpos[c]] += 1.0;
  } else {
    double *a = SUNDenseMatrix_Data(A);
    const size_t nn = (size_t)n * (size_t)n;
    for (size_t k = 0; k < nn; k++) a[k] = -gamma * R->Jd[k];
    for (int c = 0; c < n; c++) a[(size_t)c * (size_t)n + (size_t)c] += 1.0;
  }
  R->t_lin += gs_monotonic_s() - t0;
  return 0;
}

/* ---- a timing wrapper around the linear solver -------------------------- */

typedef struct timed_ls {
  SUNLinearSolver in;
  double *acc;                /* seconds accumulator (run's t_lin)        */
} timed_ls;

#define TLS(S) ((timed_ls *)(S)->content)

static SUNLinearSolver_Type tls_gettype(SUNLinearSolver S) { return SUNLinSolGetType(TLS(S)->in); }
static SUNLinearSolver_ID tls_getid(SUNLinearSolver S) { return SUNLinSolGetID(TLS(S)->in); }
static int tls_initialize(SUNLinearSolver S) { return SUNLinSolInitialize(TLS(S)->in); }
static sunindextype tls_lastflag(SUNLinearSolver S) { return SUNLinSolLastFlag(TLS(S)->in); }
static int tls_space(SUNLinearSolver S, long *lrw, long *liw)
{
  return SUNLinSolSpace(TLS(S)->in, lrw, liw);
}

static int tls_setup(SUNLinearSolver S, SUNMatrix A)
{
  const double t0 = gs_monotonic_s();
  int rc = SUNLinSolSetup(TLS(S)->in, A);
  *TLS(S)->acc += gs_monotonic_s() - t0;
  return rc;
}

static int tls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
  const double t0 = gs_monotonic_s();
  int rc = SUNLinSolSolve(TLS(S)->in, A, x, b, tol);
  *TLS(S)->acc += gs_monotonic_s() - t0;
  return rc;
}

/* Frees the wrapper only; the run frees the wrapped solver. */
static int tls_free(SUNLinearSolver S)
{
  if (!S) return 0;
  gs_free(S->content);
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return 0;
}

static SUNLinearSolver timed_ls_create(SUNLinearSolver in, double *acc, SUNContext sun)
{
  SUNLinearSolver S = SUNLinSolNewEmpty(sun);
  timed_ls *c = gs_malloc(sizeof *c);
  if (!S || !c) {
    gs_free(c);
    if (S) SUNLinSolFreeEmpty(S);
    return NULL;
  }
  c->in = in;
  c->acc = acc;
  S->content = c;
  S->ops->gettype = tls_gettype;
  S->ops->getid = tls_getid;
  S->ops->initialize = tls_initialize;
  S->ops->setup = tls_setup;
  S->ops->solve = tls_solve;
  S->ops->lastflag = tls_lastflag;
  S->ops->space = tls_space;
  S->ops->free = tls_free;
  return S;
}

/* CSC pattern of the Newton matrix: model_jacobian_pattern plus the
 * diagonal (I - gamma J has it; SUNMatScaleAddI then works in place). */
static gs_status build_pattern(run *R, gs_error *err)
{
  const int n = R->L->n;
  const int nz = model_jacobian_pattern(R->m, NULL, NULL, 0);
  int *rows = gs_malloc((size_t)nz * sizeof *rows), *cols = gs_malloc((size_t)nz * sizeof *cols);
  R->colptr = gs_calloc((size_t)n + 1, sizeof *R->colptr);
  R->rowind = gs_malloc(((size_t)nz + (size_t)n) * sizeof *R->rowind);
  gs_status st = GS_OK;
  if (!rows || !cols || !R->colptr || !R->rowind) {
    st = GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (pattern, %d non-zeros)", nz);
    goto cleanup;
  }
  if (model_jacobian_pattern(R->m, rows, cols, nz) != nz) {
    st = GS_FAIL(err, GS_EINTERNAL, "simulate: Jacobian pattern changed size");
    goto cleanup;
  }
  int k = 0, q = 0;
  for (int c = 0; c < n; c++) {
    int diag = 0;
    R->colptr[c] = k;
    for (; q < nz && cols[q] == c; q++) {
      if (!diag && rows[q] > c) {
        R->rowind[k++] = c;
        diag = 1;
      }
      if (rows[q] == c) diag = 1;
      R->rowind[k++] = rows[q];
    }
    if (!diag) R->rowind[k++] = c;
  }
  R->colptr[n] = k;
  R->nnz = k;
cleanup:
  gs_free(rows);
  gs_free(cols);
  return st;
}

/* The linear solver and the Jacobian (docs/performance.md):
 *   dense + fd        SUNLinSol_Dense, CVODE's difference-quotient Jacobian
 *                     (the baseline);
 *   dense + structured SUNLinSol_Dense, model_jacobian (the structured FD
 *                     Jacobian: "structured" in the config means that);
 *   klu / arrow       a CSC SUNSparseMatrix of the model's pattern with
 *                     SUNLinSol_KLU or the arrowhead Schur-complement solver
 *                     (linsol_arrow.h); Jacobian model_jacobian, or plain
 *                     forward differences over all columns for fd.
 * Every solver runs inside a timing wrapper (time_linsol_s). */
gs_status sim_linsys_setup(run *R, sim_result *r, gs_error *err)
{
  const solver_params *s = &R->p->solver;
  const int n = R->L->n;
  const int kind = s->linear_solver;
  const int structured = s->jacobian != 0;
  const char *what = NULL;
  if (kind == SIM_LINSOL_DENSE) {
    R->A = SUNDenseMatrix(n, n, R->sun);
    if (!R->A) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (dense %d x %d)", n, n);
    R->LSin = SUNLinSol_Dense(R->y, R->A, R->sun);
    R->jac_kind = structured ? 1 : 0;
    if (structured) {
      R->Jd = gs_malloc((size_t)n * (size_t)n * sizeof *R->Jd);
      if (!R->Jd) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (dense %d x %d)", n, n);
    }
    what = "dense LU (SUNLinSol_Dense)";
  } else if (kind == SIM_LINSOL_KLU || kind == SIM_LINSOL_ARROW) {
    gs_status st = build_pattern(R, err);
    if (st) return st;
    R->A = SUNSparseMatrix(n, n, R->nnz, CSC_MAT, R->sun);
    R->Jd = gs_malloc((size_t)n * (size_t)n * sizeof *R->Jd);
    R->Jv = gs_calloc((size_t)R->nnz, sizeof *R->Jv);
    R->diagpos = gs_malloc((size_t)n * sizeof *R->diagpos);
    R->ewv = N_VClone(R->y);
    R->ftmp = gs_malloc((size_t)n * sizeof *R->ftmp);
    if (!R->A || !R->Jd || !R->Jv || !R->diagpos || !R->ewv || !R->ftmp)
      return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (sparse %d x %d, %d non-zeros)",
                     n, n, R->nnz);
    R->sparse = 1;
    sunindextype *cp = SUNSparseMatrix_IndexPointers(R->A);
    sunindextype *ri = SUNSparseMatrix_IndexValues(R->A);
    for (int c = 0; c <= n; c++) cp[c] = R->colptr[c];
    for (int q = 0; q < R->nnz; q++) ri[q] = R->rowind[q];
    for (int c = 0; c < n; c++)
      for (int q = R->colptr[c]; q < R->colptr[c + 1]; q++)
        if (R->rowind[q] == c) R->diagpos[c] = q;
    memset(SUNSparseMatrix_Data(R->A), 0, (size_t)R->nnz * sizeof(double));
    R->jac_kind = structured ? 1 : 2;
    if (kind == SIM_LINSOL_KLU) {
      R->LSin = SUNLinSol_KLU(R->y, R->A, R->sun);
      what = "KLU sparse LU (SUNLinSol_KLU)";
    } else {
      st = linsol_arrow_create(R->y, n, R->L->rollers, R->L->roller_stride, R->L->roller0, R->colptr, R->rowind,
                               R->sun, &R->LSin, err);
      if (st) return st;
      what = "arrowhead Schur complement (linsol_arrow)";
    }
  } else {
    return GS_FAIL(err, GS_EINPUT, "simulate: unknown solver.linear_solver %d", kind);
  }
  if (!R->LSin) return GS_FAIL(err, GS_ENOMEM, "simulate: linear solver creation failed");
  R->LS = timed_ls_create(R->LSin, &R->t_lin, R->sun);
  if (!R->LS) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (linear solver)");
  if (CVodeSetLinearSolver(R->cv, R->LS, R->A) != CVLS_SUCCESS)
    return GS_FAIL(err, GS_EINTERNAL, "simulate: CVodeSetLinearSolver failed: %s", R->cvmsg);
  if (R->jac_kind == 0 && CVodeSetJacFn(R->cv, jac_dense_dq) != CVLS_SUCCESS)
    return GS_FAIL(err, GS_EINTERNAL, "simulate: CVodeSetJacFn failed: %s", R->cvmsg);
  if (R->jac_kind != 0 && CVodeSetLinSysFn(R->cv, linsys_cb) != CVLS_SUCCESS)
    return GS_FAIL(err, GS_EINTERNAL, "simulate: CVodeSetLinSysFn failed: %s", R->cvmsg);
  static const char *const jac_names[] = {"CVODE DQ Jacobian", "structured FD Jacobian (model_jacobian)",
                                          "plain FD Jacobian (all columns)"};
  snprintf(r->linear_solver, sizeof r->linear_solver, "%s, %s", what, jac_names[R->jac_kind]);
  return GS_OK;
}
