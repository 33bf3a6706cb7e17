/* test_perf_paths.c - the fast paths of the inner loop against the
 * baseline (docs/performance.md):
 *   - the arrowhead Schur-complement solver (linsol_arrow.h) solves the
 *     real Newton matrices I - gamma J of both supports as a dense LU with
 *     partial pivoting does (written out here, independent of SUNDIALS);
 *     its pattern analysis finds the kinematic rows; it rejects a pattern
 *     that couples two rollers;
 *   - the structured Jacobian (model_jacobian, solver.jacobian = structured)
 *     against CVODE's own difference-quotient Jacobian, caught inside a
 *     CVODE run (J = (I - A) / gamma from the Newton matrix A that CVODE
 *     hands to its linear solver) at the state and time CVODE formed it;
 *   - the settling windows' light probe (one rhs) gives the accelerations
 *     of model_probe_state;
 *   - a short coarse run: arrowhead + structured Jacobian against dense +
 *     CVODE DQ agree on the level and the cage slip within the natural
 *     scatter of the level (measured: docs/performance.md).
 */
#include "io/config.h"
#include "solve/linsol_arrow.h"
#include "physics/model.h"
#include "physics/model_jac.h"
#include "solve/sim.h"
#include "solve/qs.h"

#include <criterion/criterion.h>
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

typedef struct fixture {
  gs_params p;
  model *m;
  const model_layout *L;
  int n;
  double *y;
} fixture;

/* model at its quasi-static initial state, some rollers moving radially
 * and slipping so that damping and traction terms are non-zero */
/* arcs > 0: that many beams (K follows, ring_mode_count) */
static void fixture_make_arcs(fixture *f, support_kind s, int arcs)
{
  cfg_defaults(&f->p);
  /* the ring-dynamics extension (modal / beam): the fast paths' exact
   * Jacobian and the ring's modal rows are what these tests check; the
   * default quasi_static ring has no ring rows */
  f->p.ring.flexure = RING_MODAL;
  f->p.ges.coupling = GES_COUPLING_BEAM;
  f->p.model.support = s;
  if (arcs > 0) f->p.ges.arc_count = arcs;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(model_create(&f->p, &f->m, &e), GS_OK, "%s", e.msg);
  f->L = model_get_layout(f->m);
  f->n = f->L->n;
  qs_result q;
  cr_assert_eq(qs_solve(&f->p, &q, &e), GS_OK, "%s", e.msg);
  f->y = malloc((size_t)f->n * sizeof *f->y);
  cr_assert_eq(qs_initial_state(f->m, &q, f->y, &e), GS_OK, "%s", e.msg);
  for (int j = 0; j < f->L->rollers; j++) {
    f->y[f->L->roller0 + 5 * j + 1] = 0.73e-3 * sin(1.7 * j);
    f->y[f->L->roller0 + 5 * j + 4] *= 1.0 + 0.0137 * cos(j);
  }
}

static void fixture_make(fixture *f, support_kind s) { fixture_make_arcs(f, s, 0); }

static void fixture_free(fixture *f)
{
  model_destroy(f->m);
  free(f->y);
}

/* CSC pattern of I - gamma J: model_jacobian_pattern plus the diagonal */
static int csc_pattern(model *m, int n, int **colptr, int **rowind)
{
  const int nz = model_jacobian_pattern(m, NULL, NULL, 0);
  int *rows = malloc((size_t)nz * sizeof *rows), *cols = malloc((size_t)nz * sizeof *cols);
  cr_assert_eq(model_jacobian_pattern(m, rows, cols, nz), nz);
  int *cp = calloc((size_t)n + 1, sizeof *cp), *ri = malloc((size_t)(nz + n) * sizeof *ri);
  char *have = calloc((size_t)n * (size_t)n, 1);
  for (int k = 0; k < nz; k++) have[(size_t)cols[k] * (size_t)n + (size_t)rows[k]] = 1;
  for (int c = 0; c < n; c++) have[(size_t)c * (size_t)n + (size_t)c] = 1;
  int k = 0;
  for (int c = 0; c < n; c++) {
    cp[c] = k;
    for (int r = 0; r < n; r++)
      if (have[(size_t)c * (size_t)n + (size_t)r]) ri[k++] = r;
  }
  cp[n] = k;
  free(rows);
  free(cols);
  free(have);
  *colptr = cp;
  *rowind = ri;
  return k;
}

/* x = M^-1 b by Gaussian elimination with partial pivoting (M column-major,
 * copied) */
static void dense_solve(const double *M, int n, const double *b, double *x)
{
  double *a = malloc((size_t)n * (size_t)n * sizeof *a);
  memcpy(a, M, (size_t)n * (size_t)n * sizeof *a);
  memcpy(x, b, (size_t)n * sizeof *x);
#define A_(i, j) a[(size_t)(j) * (size_t)n + (size_t)(i)]
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A_(i, k)) > fabs(A_(p, k))) p = i;
    for (int j = 0; j < n; j++) {
      const double t = A_(k, j);
      A_(k, j) = A_(p, j);
      A_(p, j) = t;
    }
    const double t = x[k];
    x[k] = x[p];
    x[p] = t;
    for (int i = k + 1; i < n; i++) {
      const double f = A_(i, k) / A_(k, k);
      if (f == 0.0) continue;
      for (int j = k; j < n; j++) A_(i, j) -= f * A_(k, j);
      x[i] -= f * x[k];
    }
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = x[i];
    for (int j = i + 1; j < n; j++) s -= A_(i, j) * x[j];
    x[i] = s / A_(i, i);
  }
#undef A_
  free(a);
}

static void arrow_vs_dense(support_kind s, int expect_p, int expect_v, int arcs)
{
  fixture f;
  fixture_make_arcs(&f, s, arcs);
  const int n = f.n;
  double *J = calloc((size_t)n * (size_t)n, sizeof *J);
  cr_assert_eq(model_jacobian(f.m, 0.0, f.y, NULL, J), 0);
  int *cp, *ri;
  const int nnz = csc_pattern(f.m, n, &cp, &ri);
  SUNContext sun;
  cr_assert_eq(SUNContext_Create(NULL, &sun), 0);
  N_Vector x = N_VNew_Serial(n, sun), b = N_VNew_Serial(n, sun);
  SUNMatrix A = SUNSparseMatrix(n, n, nnz, CSC_MAT, sun);
  SUNLinearSolver LS = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(linsol_arrow_create(x, n, f.L->rollers, 5, f.L->roller0, cp, ri, sun, &LS, &e),
               GS_OK, "%s", e.msg);
  int np, nv, nr, nt;
  linsol_arrow_sizes(LS, &np, &nv, &nr, &nt);
  /* kinematic rows: cage y, z, theta, inner y, z (+ outer y, z and the
   * 2 (K - 1) modal amplitudes on GES); block rows rdot, thetadot, omega */
  cr_assert_eq(np, expect_p);
  cr_assert_eq(nv, expect_v);
  cr_assert_eq(nr, 3);
  double *M = calloc((size_t)n * (size_t)n, sizeof *M), *xr = malloc((size_t)n * sizeof *xr);
  const double gammas[2] = {3.71e-7, 2.29e-6};
  for (int g = 0; g < 2; g++) {
    sunindextype *ip = SUNSparseMatrix_IndexPointers(A), *iv = SUNSparseMatrix_IndexValues(A);
    double *v = SUNSparseMatrix_Data(A);
    for (int c = 0; c <= n; c++) ip[c] = cp[c];
    for (int c = 0; c < n; c++)
      for (int k = cp[c]; k < cp[c + 1]; k++) {
        iv[k] = ri[k];
        const size_t at = (size_t)c * (size_t)n + (size_t)ri[k];
        v[k] = (ri[k] == c ? 1.0 : 0.0) - gammas[g] * J[at];
        M[at] = v[k];
      }
    double *bd = N_VGetArrayPointer(b);
    for (int i = 0; i < n; i++) bd[i] = sin(0.37 + 1.3 * i) * (i % 5 == 1 ? 1e3 : 1.0);
    cr_assert_eq(SUNLinSolSetup(LS, A), 0);
    cr_assert_eq(SUNLinSolSolve(LS, A, x, b, 0.0), 0);
    dense_solve(M, n, bd, xr);
    const double *xa = N_VGetArrayPointer(x);
    double dmax = 0.0, xmax = 0.0;
    for (int i = 0; i < n; i++) {
      dmax = fmax(dmax, fabs(xa[i] - xr[i]));
      xmax = fmax(xmax, fabs(xr[i]));
    }
    cr_log_info("support %d gamma %g: |x_arrow - x_dense| / |x| = %g", (int)s, gammas[g],
                dmax / xmax);
    cr_assert_lt(dmax / xmax, 1e-10, "support %d gamma %g: relative difference %g", (int)s,
                 gammas[g], dmax / xmax);
  }
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(x);
  N_VDestroy(b);
  SUNContext_Free(&sun);
  free(M);
  free(xr);
  free(J);
  free(cp);
  free(ri);
  fixture_free(&f);
}

Test(perf_paths, arrow_solves_like_dense_lu_rigid, .timeout = 60)
{
  arrow_vs_dense(SUPPORT_RIGID, 5, 5, 0);
}

Test(perf_paths, arrow_solves_like_dense_lu_ges, .timeout = 60)
{
  /* default K = 12: 11 modes; P = 3 + 2 + 2 + 22, V the same number;
   * |T| = 29, padded to 32: the solve's register-accumulated path */
  arrow_vs_dense(SUPPORT_GES, 29, 29, 0);
}

Test(perf_paths, arrow_solves_like_dense_lu_ges_many_modes, .timeout = 60)
{
  /* n = 32: K = 16, 15 modes; P = 3 + 2 + 2 + 30; |T| = 37, padded to
   * 40; n = 64: K = 32, |T| = 69 > AR_TPAD: the solve's general path */
  arrow_vs_dense(SUPPORT_GES, 37, 37, 32);
  arrow_vs_dense(SUPPORT_GES, 69, 69, 64);
}

/* A pattern entry between two blocks is an input error, not a wrong solve. */
Test(perf_paths, arrow_rejects_coupled_blocks)
{
  SUNContext sun;
  cr_assert_eq(SUNContext_Create(NULL, &sun), 0);
  /* n = 7: blocks {0,1}, {2,3}, shared {4,5,6}; entry (row 2, col 1) */
  const int cp[8] = {0, 2, 4, 5, 6, 7, 8, 9};
  const int ri[9] = {0, 1, 1, 2, 2, 3, 4, 5, 6};
  SUNLinearSolver LS = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(linsol_arrow_create(NULL, 7, 2, 2, 0, cp, ri, sun, &LS, &e), GS_EINPUT);
  cr_assert_null(LS);
  cr_assert(strstr(e.msg, "couples blocks") != NULL, "%s", e.msg);
  gs_error_clear(&e);
  cr_assert_eq(linsol_arrow_create(NULL, 7, 4, 2, 0, cp, ri, sun, &LS, &e), GS_EINPUT);
  SUNContext_Free(&sun);
}

/* ---- CVODE's DQ Jacobian, caught at its linear-solver setup ------------- */

typedef struct catcher {
  SUNLinearSolver in;
  void *cv;
  int setups, want;           /* catch the want-th setup with a new J     */
  long nje;                   /* Jacobian evaluations seen                */
  int n;
  double gamma, t;
  double *y, *A, *ewt;
} catcher;

#define CAT(S) ((catcher *)(S)->content)
static SUNLinearSolver_Type cat_gettype(SUNLinearSolver S) { return SUNLinSolGetType(CAT(S)->in); }
static int cat_init(SUNLinearSolver S) { return SUNLinSolInitialize(CAT(S)->in); }
static int cat_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
  return SUNLinSolSolve(CAT(S)->in, A, x, b, tol);
}
static int cat_setup(SUNLinearSolver S, SUNMatrix A)
{
  catcher *c = CAT(S);
  long nje = 0;
  CVodeGetNumJacEvals(c->cv, &nje);
  /* only a setup that evaluated J (at the current t and state) counts:
   * the others reuse CVODE's saved J of an earlier state */
  const int fresh = nje > c->nje;
  c->nje = nje;
  if (fresh && ++c->setups == c->want) {
    N_Vector y = NULL;
    CVodeGetCurrentGamma(c->cv, &c->gamma);
    CVodeGetCurrentTime(c->cv, &c->t);
    CVodeGetCurrentState(c->cv, &y);
    N_Vector w = N_VClone(y);
    CVodeGetErrWeights(c->cv, w);
    memcpy(c->ewt, N_VGetArrayPointer(w), (size_t)c->n * sizeof *c->ewt);
    N_VDestroy(w);
    memcpy(c->y, N_VGetArrayPointer(y), (size_t)c->n * sizeof *c->y);
    memcpy(c->A, SUNDenseMatrix_Data(A), (size_t)c->n * (size_t)c->n * sizeof *c->A);
  }
  return SUNLinSolSetup(c->in, A);
}

static int rhs_f(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
  return model_rhs(ud, t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
}

static void jac_vs_cvode_dq(support_kind s, int want, double tol_median, double tol_p90)
{
  fixture f;
  fixture_make(&f, s);
  const int n = f.n;
  SUNContext sun;
  cr_assert_eq(SUNContext_Create(NULL, &sun), 0);
  N_Vector y = N_VMake_Serial(n, f.y, sun);
  void *cv = CVodeCreate(CV_BDF, sun);
  cr_assert_eq(CVodeInit(cv, rhs_f, 0.0, y), 0);
  cr_assert_eq(CVodeSStolerances(cv, 1e-5, 1e-10), 0);
  cr_assert_eq(CVodeSetUserData(cv, f.m), 0);
  SUNMatrix A = SUNDenseMatrix(n, n, sun);
  catcher c = {SUNLinSol_Dense(y, A, sun), cv, 0, want, 0, n, 0.0, 0.0,
               malloc((size_t)n * sizeof(double)), malloc((size_t)n * (size_t)n * sizeof(double)),
               malloc((size_t)n * sizeof(double))};
  SUNLinearSolver LS = SUNLinSolNewEmpty(sun);
  LS->content = &c;
  LS->ops->gettype = cat_gettype;
  LS->ops->initialize = cat_init;
  LS->ops->setup = cat_setup;
  LS->ops->solve = cat_solve;
  cr_assert_eq(CVodeSetLinearSolver(cv, LS, A), 0);
  double t = 0.0;
  for (int k = 0; k < 200000 && c.setups < want; k++)
    cr_assert_geq(CVode(cv, 1.0, y, &t, CV_ONE_STEP), 0);
  cr_assert_geq(c.setups, want);
  double *Js = calloc((size_t)n * (size_t)n, sizeof *Js);
  cr_assert_eq(model_jacobian(f.m, c.t, c.y, NULL, Js), 0);
  double *rel = malloc((size_t)n * sizeof *rel), *rowrel = malloc((size_t)n * sizeof *rowrel);
  double *rowmax = calloc((size_t)n, sizeof *rowmax);
  for (int col = 0; col < n; col++)
    for (int i = 0; i < n; i++) {
      const size_t at = (size_t)col * (size_t)n + (size_t)i;
      const double jdq = ((i == col ? 1.0 : 0.0) - c.A[at]) / c.gamma;
      rowmax[i] = fmax(rowmax[i], fmax(fabs(jdq), fabs(Js[at])));
    }
  double rowworst = 0.0;
  int rw_i = -1, rw_c = -1;
  int nc = 0, worst_c = -1, wi = -1, wj = -1;
  double worst = 0.0, wmax = 0.0;
  for (int col = 0; col < n; col++) {
    double dmax = 0.0, scale = 0.0;
    for (int i = 0; i < n; i++) {
      const size_t at = (size_t)col * (size_t)n + (size_t)i;
      const double jdq = ((i == col ? 1.0 : 0.0) - c.A[at]) / c.gamma;
      dmax = fmax(dmax, fabs(Js[at] - jdq));
      if (rowmax[i] > 0.0 && fabs(Js[at] - jdq) / rowmax[i] > rowworst) {
        rowworst = fabs(Js[at] - jdq) / rowmax[i];
        rw_i = i;
        rw_c = col;
      }
      /* what the difference does to the Newton matrix, in CVODE's
       * error-weighted norm: gamma |dJ_ij| ewt_i / ewt_j */
      const double wd = c.gamma * fabs(Js[at] - jdq) * c.ewt[i] / c.ewt[col];
      if (wd > wmax) {
        wmax = wd;
        wi = i;
        wj = col;
      }
      scale = fmax(scale, fmax(fabs(jdq), fabs(Js[at])));
    }
    double rr = 0.0;
    for (int i = 0; i < n; i++) {
      const size_t at = (size_t)col * (size_t)n + (size_t)i;
      const double jdq = ((i == col ? 1.0 : 0.0) - c.A[at]) / c.gamma;
      if (rowmax[i] > 0.0) rr = fmax(rr, fabs(Js[at] - jdq) / rowmax[i]);
    }
    rowrel[col] = rr;
    if (scale == 0.0) continue;
    rel[nc++] = dmax / scale;
    if (dmax / scale > worst) {
      worst = dmax / scale;
      worst_c = col;
    }
  }
  /* sort for the median and the 90th percentile */
  for (int i = 1; i < nc; i++)
    for (int k = i; k > 0 && rel[k] < rel[k - 1]; k--) {
      const double tt = rel[k];
      rel[k] = rel[k - 1];
      rel[k - 1] = tt;
    }
  const double med = rel[nc / 2], p90 = rel[(9 * nc) / 10];
  cr_assert_gt(nc, n / 2);
  for (int i = 1; i < n; i++)
    for (int k = i; k > 0 && rowrel[k] < rowrel[k - 1]; k--) {
      const double tt = rowrel[k];
      rowrel[k] = rowrel[k - 1];
      rowrel[k - 1] = tt;
    }
  cr_log_info("row-scaled: median %g, p90 %g, p99 %g, worst %g at (%d, %d)", rowrel[n / 2],
              rowrel[(9 * n) / 10], rowrel[(99 * n) / 100], rowworst, rw_i, rw_c);
  cr_log_info("support %d, setup %d at t = %g s (gamma %g): column differences median %g, "
              "p90 %g, worst %g (column %d); weighted Newton-matrix difference %g at (%d, %d)",
              (int)s, want, c.t, c.gamma, med, p90, worst, worst_c, wmax, wi, wj);
  /* The bulk agrees to the accuracy of forward differences; a few entries
   * differ outright where the state sits on a kink (a cage land or slice
   * contact at its onset: the two increments, 1e-8 (|y| + typ) here and
   * max(sqrt(u) |y|, minInc / ewt) in CVODE, see different sides). */
  cr_assert_lt(med, tol_median, "median column difference %g", med);
  cr_assert_lt(rowrel[n / 2], 1e-6, "median row-scaled difference %g", rowrel[n / 2]);
  cr_assert_lt(rowrel[(9 * n) / 10], tol_p90, "90th percentile row-scaled difference %g",
               rowrel[(9 * n) / 10]);
  CVodeFree(&cv);
  LS->content = NULL;
  SUNLinSolFreeEmpty(LS);
  SUNLinSolFree(c.in);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&sun);
  free(c.y);
  free(c.A);
  free(c.ewt);
  free(Js);
  free(rel);
  free(rowrel);
  free(rowmax);
  fixture_free(&f);
}

Test(perf_paths, structured_jacobian_matches_cvode_dq_rigid, .timeout = 120)
{
  jac_vs_cvode_dq(SUPPORT_RIGID, 4, 1e-4, 1e-2);
}

Test(perf_paths, structured_jacobian_matches_cvode_dq_ges, .timeout = 120)
{
  jac_vs_cvode_dq(SUPPORT_GES, 4, 1e-4, 1e-2);
}

/* What sim.c's settling windows read from one rhs is what the full probe
 * reports. */
Test(perf_paths, light_probe_equals_probe)
{
  fixture f;
  fixture_make(&f, SUPPORT_GES);
  double *yd = malloc((size_t)f.n * sizeof *yd);
  cr_assert_eq(model_rhs(f.m, 1.3e-4, f.y, yd), 0);
  model_probe pr;
  model_probe_state(f.m, 1.3e-4, f.y, &pr);
  cr_assert_eq(pr.inner_acc[0], yd[f.L->inner + 2]);
  cr_assert_eq(pr.inner_acc[1], yd[f.L->inner + 3]);
  cr_assert_eq(pr.cage_speed, f.y[f.L->cage + 5]);
  cr_assert(fabs(pr.inner_acc[0]) + fabs(pr.inner_acc[1]) > 0.0);
  free(yd);
  fixture_free(&f);
}

/* ---- the whole run --------------------------------------------------------- */

static void coarse(gs_params *p, int linsol, int jac, double rtol)
{
  cfg_defaults(p);
  p->model.support = SUPPORT_RIGID;
  p->model.slices = 4;
  p->solver.rtol = rtol;
  p->solver.linear_solver = linsol;
  p->solver.jacobian = jac;
  p->steady.sample_rate = 25600.0;
  p->steady.measure_revolutions = 2.0;
  p->steady.max_revolutions = 20.0;
  p->steady.windows = 2;
  p->steady.tolerance = 0.15;
}

static sim_result run(const gs_params *p)
{
  sim_result r;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(sim_run(p, NULL, &r, &e), GS_OK, "sim_run: %s", e.msg);
  cr_assert(r.steady, "not steady: %s", r.reason);
  return r;
}

/* Coarse rigid run (slices 4, rtol 1e-4, 2 measured revolutions).  The
 * level scatters from run to run with any change of the numerics (the
 * trajectories part after a few revolutions).  Eight runs at F_r = 1000 N
 * + k 1e-6 N per path (bench/ensemble.py, model revision 5, issue 39):
 * arrow 72.61 +- 0.29 dB, the dense baseline 72.35 +- 0.54, KLU 72.98 +-
 * 0.44 (sd), so two single coarse levels differ with an sd of about 0.6 dB;
 * the bound is 1.5 dB (2.5 sd; it was 0.8 dB, which the model revision's
 * new trajectories exceeded at 1.0 dB); the cage slip agrees within 10 %. */
#define COARSE_LEVEL_TOL_DB 1.5
Test(perf_paths, fast_path_agrees_with_baseline, .timeout = 240)
{
  gs_params p;
  coarse(&p, SIM_LINSOL_DENSE, 0, 1e-4);
  sim_result base = run(&p);
  coarse(&p, SIM_LINSOL_ARROW, 1, 1e-4);
  sim_result fast = run(&p);
  cr_log_info("level %.3f vs %.3f dB, slip %.5f vs %.5f, wall %.2f vs %.2f s, steps %ld vs %ld",
              fast.level_dB, base.level_dB, fast.cage_slip, base.cage_slip, fast.wall_s, base.wall_s,
              fast.steps, base.steps);
  cr_assert(strstr(base.linear_solver, "dense LU") && strstr(base.linear_solver, "CVODE DQ"), "%s",
            base.linear_solver);
  cr_assert(strstr(fast.linear_solver, "arrowhead") && strstr(fast.linear_solver, "model_jacobian"),
            "%s", fast.linear_solver);
  cr_assert_lt(fabs(fast.level_dB - base.level_dB), COARSE_LEVEL_TOL_DB, "level %.3f vs %.3f dB", fast.level_dB,
               base.level_dB);
  cr_assert_lt(fabs(fast.cage_slip - base.cage_slip), 0.1 * fabs(base.cage_slip),
               "slip %.5f vs %.5f", fast.cage_slip, base.cage_slip);
  /* the fast path spends fewer rhs evaluations: no n-column DQ Jacobians */
  cr_assert_lt(fast.rhs_evals + fast.jac_rhs_equiv, base.rhs_evals);
  cr_assert_gt(fast.time_linsol_s, 0.0);
  cr_assert_gt(fast.time_jac_s, 0.0);
  cr_assert_lt(fast.time_rhs_s + fast.time_jac_s + fast.time_linsol_s + fast.time_sample_s,
               fast.wall_s);
}

/* KLU (SuiteSparse) on the same CSC matrix runs and agrees as well. */
Test(perf_paths, klu_path_agrees, .timeout = 240)
{
  gs_params p;
  coarse(&p, SIM_LINSOL_ARROW, 1, 1e-4);
  sim_result a = run(&p);
  coarse(&p, SIM_LINSOL_KLU, 1, 1e-4);
  sim_result k = run(&p);
  cr_assert(strstr(k.linear_solver, "KLU"), "%s", k.linear_solver);
  cr_log_info("klu level %.3f vs arrow %.3f dB", k.level_dB, a.level_dB);
  cr_assert_lt(fabs(k.level_dB - a.level_dB), COARSE_LEVEL_TOL_DB);
  cr_assert_lt(fabs(k.cage_slip - a.cage_slip), 0.1 * fabs(a.cage_slip));
}
