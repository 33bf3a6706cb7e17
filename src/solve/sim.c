/*
 * sim.c - the inner loop: one dynamic run of the bearing model with SUNDIALS
 * CVODE 6 (BDF, Newton, a direct linear solver) from the quasi-static state
 * to steady state, then a measurement window (shared/MODEL.md sections 11,
 * 12, 16).
 *
 * Linear solver and Jacobian (solver.linear_solver / solver.jacobian;
 * docs/performance.md has the measurements):
 *   dense + fd        SUNLinSol_Dense with CVODE's difference-quotient
 *                     Jacobian: the baseline, CVODE as shipped;
 *   dense + structured SUNLinSol_Dense with the structured finite-difference
 *                     Jacobian model_jacobian ("structured" in the config
 *                     names that: per-roller contributions, about 25 rhs
 *                     instead of n);
 *   klu               SUNLinSol_KLU (SuiteSparse) on a CSC SUNSparseMatrix
 *                     of model_jacobian_pattern plus the diagonal;
 *   arrow (value 2, SIM_LINSOL_ARROW)  the block-arrowhead Schur-complement
 *                     solver of linsol_arrow.h on the same CSC matrix: the
 *                     fastest (O(Z)).
 *   With the structured Jacobian a linear-system callback (CVodeSetLinSysFn)
 *   forms I - gamma J from the saved J itself, J is renewed every 200
 *   steps and the Newton matrix every 50 (CVODE: 51 and 20), see
 *   setup_cvode.  With klu/arrow and fd, J is plain forward differences
 *   over all columns (CVODE has no DQ Jacobian for sparse matrices).
 *   r->linear_solver names what ran.
 * Performance (not numerics): every path but the baseline gets -O2 vector
 * operations (the Debian SUNDIALS is built -O0); the settling windows read
 * the inner ring acceleration from one rhs instead of model_probe_state
 * (same numbers, test_perf_paths.c); wall-clock accumulators give
 * r->time_rhs_s, time_jac_s, time_linsol_s, time_sample_s (CVODE's DQ
 * Jacobian calls the rhs itself: its share of the rhs time, lin_rhs_evals
 * of rhs_evals, is booked as Jacobian time).
 *
 * Procedure
 *   1. qs_solve() at the operating point; model_create(); the initial state
 *      from qs_initial_state() (rollers at their quasi-static radii and
 *      no-slip speeds: section 16 explains why not the pitch circle).
 *   2. CVODE in one-step mode.  After each internal step the samples on the
 *      fixed grid t_k = k / f_s (f_s = steady.sample_rate) that the step
 *      passed are taken from the dense output (CVodeGetDky, order 0) and
 *      probed (model_probe_state: accelerations from the force balance at
 *      the interpolated state).  Samples never depend on the step sizes.
 *   3. Settling: windows of one nominal cage revolution T_c = 2 pi / omega_c0,
 *      omega_c0 = (omega_i / 2)(1 - D / d_m).  Per window: a_rms of the inner
 *      ring radial acceleration, mean cage speed, |mean inner ring offset|;
 *      the steady detector (steady.h) decides.  Cap: steady.max_revolutions
 *      windows.
 *   4. Measurement: the next floor(steady.measure_revolutions T_c f_s)
 *      samples.
 *
 * Results (section 11)
 *   a_rms = sqrt(mean |a - mean a|^2), a = (ydd_i, zdd_i) over the window;
 *   with a band (steady.band_low/high) the mean-square of each component is
 *   taken from the spectrum (sig_band_ms, Parseval).  L = 20 log10(a_rms/a0),
 *   a0 = 9.81e-3 m/s^2.
 *   Housing level: the force the support passes to the housing, divided by
 *   the outer ring mass m_o (ring_init), i.e. h = F_c / m_o - a_o with
 *   F_c = sum_j Q_o,j n_j the roller normal loads on the outer race
 *   (n_j from the outer ring centre to roller j) and a_o the outer ring
 *   acceleration (0 on BRS).  It follows from m_o a_o = F_c + F_support; it
 *   is defined on both supports, so BRS and BES compare on the same footing.
 *   It omits the tangential raceway traction (mu ~ 0.01-0.07 of Q) and
 *   the cage land forces.  The plain outer ring acceleration level is
 *   outer_level_dB (NaN on BRS, where the ring does not move).
 *   Spectrum: single-sided Hann amplitude of the vector (y, z), combined per
 *   bin; peaks at k f_vc (k = 1..5) with f_vc = Z f_c, f_c the simulated
 *   mean cage speed / 2 pi.  Cage slip S_c = (omega_c0 - mean thetadot_c) /
 *   omega_c0.
 *
 * Failure is a result: r->steady = 0, r->status (GS_ENOTSTEADY, GS_ESOLVER,
 * GS_EMODEL, GS_EINTR) and r->reason; every measured field is NaN.
 * sim_run's own return value is an error only for what is no result (bad
 * parameters, memory, unwritable out_dir).
 *
 * CVODE counters: rhs_evals includes CVODE's DQ Jacobian evaluations
 * (lin_rhs_evals); a user Jacobian's cost is jac_rhs_equiv (full-rhs
 * equivalents; jac_evals counted by sim.c then); lin_solves = Newton
 * iterations (one direct solve each).
 * Step budget: solver.max_steps is the budget of the whole run (one-step
 * mode makes CVODE's own per-call mxstep moot, so sim.c enforces it).
 *
 * Thread safety: each run owns its SUNContext, CVODE memory, model and
 * buffers; CVODE's error handler writes into the run, never to stderr.
 */
#include "solve/sim.h"
#include "base/units.h"
#include "base/alloc.h"
#include "base/util.h"

#include "solve/linsol_arrow.h"
#include "solve/model_jac.h"
#include "physics/model.h"
#include "physics/ring.h"
#include "signal/sig.h"
#include "solve/static.h"
#include "solve/steady.h"

#include <cvode/cvode.h>
#include <errno.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>


/* Everything one run owns. */
typedef struct run {
  const gs_params *p;
  const sim_options *opt;
  model *m;
  const model_layout *L;
  SUNContext sun;
  void *cv;
  N_Vector y, yi, atol;
  SUNMatrix A;
  SUNLinearSolver LS;         /* what CVODE calls: the timing wrapper     */
  SUNLinearSolver LSin;       /* the solver it wraps                      */
  int sparse;                 /* A is the CSC SUNSparseMatrix             */
  int jac_kind;               /* 0 CVODE DQ, 1 structured (model_jacobian),
                                 2 plain forward differences (sim.c)      */
  int *colptr, *rowind;       /* CSC pattern of A (diagonal included)     */
  int nnz;
  double *Jd;                 /* dense n x n Jacobian scratch (sparse A)  */
  N_Vector ewv;               /* error weights scratch (plain FD)         */
  double *Jv;                 /* saved J: CSC values (sparse A)           */
  int *diagpos;               /* CSC position of each diagonal entry      */
  long njac;                  /* Jacobian evaluations (linsys_cb)         */
  double *ftmp;               /* rhs scratch (plain FD)                   */
  double *ydl;                /* rhs scratch (settle_probe)               */
  /* time shares (monotonic clock), s, and Jacobian cost */
  double t_rhs, t_jac, t_lin, t_sample;
  long jac_rhs_equiv;
  char cvmsg[400];            /* last CVODE error message (handler)      */
  model_probe pr;
  qs_result qs;
  double Tc;                  /* nominal cage period, s                  */
  double fs;                  /* sample rate, Hz                         */
  double omega_c0;            /* rad/s                                   */
  double m_outer;             /* outer ring mass, kg (NaN if unknown)    */
  double t0_wall;
  /* settling window */
  double *wy, *wz;            /* inner ring acceleration of the window   */
  size_t wcap, wn;
  double wcage, wiy, wiz;     /* sums of cage speed, inner offset y, z   */
  /* measurement window, mcap samples */
  size_t mcap, mn;
  double *mt, *ay, *az, *oay, *oaz, *iy, *iz, *oy, *oz, *cs, *cy, *cz, *hy, *hz;
  double *amp, *amp_tmp;
  sig_fft *fft;
  double bin_qi[SIM_AZIMUTH_BINS], bin_qo[SIM_AZIMUTH_BINS];
  long bin_n[SIM_AZIMUTH_BINS];
  double sum_qmax, sum_loaded, max_qmax, max_pmax, min_film, sum_defl, max_stress, max_flex;
  double max_tilt, max_skew;      /* spatial model, rad                     */
  double max_axial, max_flange;   /* spatial model, m and N                 */
  double qsl[GS_MAX_SLICES];      /* slice loads at the largest q_max, N    */
  int nsl;
} run;


double sim_nominal_cage_speed(const gs_params *p)
{
  return 0.5 * p->operating.speed * (1.0 - p->bearing.roller_diameter / p->bearing.pitch_diameter);
}

/* ---- vector operations ----------------------------------------------------
 * The Debian SUNDIALS 6.4 libraries are built without optimisation (-O0:
 * every element of N_VWSqrSumLocal_Serial goes through the stack), and
 * CVODE's vector operations on n = 110..160 states took a third of a run.
 * The serial vectors of a run get these -O2 versions of the hot operations
 * instead (same definitions as nvector_serial.c; every clone inherits the
 * table, N_VCopyOps).  The data layout stays NVECTOR_SERIAL's. */

/* the serial content directly (NV_DATA_S, NV_LENGTH_S): the accessor
 * functions are calls into the -O0 library */
#define VD(v) NV_DATA_S(v)
#define VN(v) ((size_t)NV_LENGTH_S(v))

/* z = a z + b y and z = a x + b y with the pointers declared unaliased, so
 * that the loops vectorise: CVODE mostly calls the in-place form (z = x,
 * cvPredict), where gcc's run-time alias check would fall back to the
 * scalar loop. */
static void axpby_inplace(size_t n, double a, double *restrict z, double b,
                          const double *restrict y)
{
  for (size_t i = 0; i < n; i++) z[i] = a * z[i] + b * y[i];
}

static void axpby(size_t n, double a, const double *restrict x, double b, const double *restrict y,
                  double *restrict z)
{
  for (size_t i = 0; i < n; i++) z[i] = a * x[i] + b * y[i];
}

static void fv_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
  const double *xd = VD(x), *yd = VD(y);
  double *zd = VD(z);
  const size_t n = VN(x);
  if (zd == xd && zd == yd)
    for (size_t i = 0; i < n; i++) zd[i] = (a + b) * zd[i];
  else if (zd == xd) axpby_inplace(n, a, zd, b, yd);
  else if (zd == yd) axpby_inplace(n, b, zd, a, xd);
  else axpby(n, a, xd, b, yd, zd);
}

static void fv_const(sunrealtype c, N_Vector z)
{
  double *zd = VD(z);
  const size_t n = VN(z);
  for (size_t i = 0; i < n; i++) zd[i] = c;
}

static void fv_prod(N_Vector x, N_Vector y, N_Vector z)
{
  const double *xd = VD(x), *yd = VD(y);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void fv_div(N_Vector x, N_Vector y, N_Vector z)
{
  const double *xd = VD(x), *yd = VD(y);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void scale_to(size_t n, double c, const double *restrict x, double *restrict z)
{
  for (size_t i = 0; i < n; i++) z[i] = c * x[i];
}

static void fv_scale(sunrealtype c, N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  if (zd == xd)
    for (size_t i = 0; i < n; i++) zd[i] *= c;
  else scale_to(n, c, xd, zd);
}

static void fv_abs(N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void fv_inv(N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void fv_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static sunrealtype fv_dotprod(N_Vector x, N_Vector y)
{
  const double *xd = VD(x), *yd = VD(y);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static sunrealtype fv_maxnorm(N_Vector x)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  double m = 0.0;
  for (size_t i = 0; i < n; i++) m = fmax(m, fabs(xd[i]));
  return m;
}

static sunrealtype fv_wsqrsum(N_Vector x, N_Vector w)
{
  const double *xd = VD(x), *wd = VD(w);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static sunrealtype fv_wrmsnorm(N_Vector x, N_Vector w)
{
  return sqrt(fv_wsqrsum(x, w) / (double)VN(x));
}

static sunrealtype fv_wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
  const double *xd = VD(x), *wd = VD(w), *idd = VD(id);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    if (idd[i] > 0.0) {
      const double p = xd[i] * wd[i];
      s += p * p;
    }
  return s;
}

static sunrealtype fv_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
  return sqrt(fv_wsqrsummask(x, w, id) / (double)VN(x));
}

static sunrealtype fv_min(N_Vector x)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  double m = xd[0];
  for (size_t i = 1; i < n; i++) m = fmin(m, xd[i]);
  return m;
}

static sunrealtype fv_wl2norm(N_Vector x, N_Vector w) { return sqrt(fv_wsqrsum(x, w)); }

static sunrealtype fv_l1norm(N_Vector x)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += fabs(xd[i]);
  return s;
}

static void fv_compare(sunrealtype c, N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static sunbooleantype fv_invtest(N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  sunbooleantype ok = SUNTRUE;
  for (size_t i = 0; i < n; i++) {
    if (xd[i] == 0.0) ok = SUNFALSE;
    else zd[i] = 1.0 / xd[i];
  }
  return ok;
}

/* z = sum_k c_k X_k (z may be X_0) */
static int fv_linearcombination(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
  double *zd = VD(z);
  const size_t n = VN(z);
  if (nv == 1) {
    fv_scale(c[0], X[0], z);
    return 0;
  }
  const double *x0 = VD(X[0]), *x1 = VD(X[1]);
  if (zd == x1) axpby_inplace(n, c[1], zd, c[0], x0);
  else if (zd == x0) axpby_inplace(n, c[0], zd, c[1], x1);
  else axpby(n, c[0], x0, c[1], x1, zd);
  for (int k = 2; k < nv; k++) axpby_inplace(n, 1.0, zd, c[k], VD(X[k]));
  return 0;
}

/* Z_k = a_k x + Y_k (Z_k may be Y_k) */
static int fv_scaleaddmulti(int nv, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  for (int k = 0; k < nv; k++) {
    double *zd = VD(Z[k]);
    const double *yd = VD(Y[k]);
    if (zd == yd) axpby_inplace(n, 1.0, zd, a[k], xd);
    else axpby(n, a[k], xd, 1.0, yd, zd);
  }
  return 0;
}

#undef VD
#undef VN

static void fast_vector_ops(N_Vector v)
{
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = fv_linearsum;
  o->nvconst = fv_const;
  o->nvprod = fv_prod;
  o->nvdiv = fv_div;
  o->nvscale = fv_scale;
  o->nvabs = fv_abs;
  o->nvinv = fv_inv;
  o->nvaddconst = fv_addconst;
  o->nvdotprod = fv_dotprod;
  o->nvmaxnorm = fv_maxnorm;
  o->nvwrmsnorm = fv_wrmsnorm;
  o->nvwrmsnormmask = fv_wrmsnormmask;
  o->nvmin = fv_min;
  o->nvwl2norm = fv_wl2norm;
  o->nvl1norm = fv_l1norm;
  o->nvcompare = fv_compare;
  o->nvinvtest = fv_invtest;
  o->nvlinearcombination = fv_linearcombination;
  o->nvscaleaddmulti = fv_scaleaddmulti;
  o->nvdotprodlocal = fv_dotprod;
  o->nvmaxnormlocal = fv_maxnorm;
  o->nvminlocal = fv_min;
  o->nvl1normlocal = fv_l1norm;
  o->nvinvtestlocal = fv_invtest;
  o->nvwsqrsumlocal = fv_wsqrsum;
  o->nvwsqrsummasklocal = fv_wsqrsummask;
}

static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
  run *R = ud;
  const double t0 = gs_monotonic_s();
  int rc = model_rhs(R->m, t, NV_DATA_S(y), NV_DATA_S(ydot));
  R->t_rhs += gs_monotonic_s() - t0;
  return rc;
}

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
     * roller columns cost about 9 roller sweeps (model.h) */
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

/* CVODE's messages go into the run (never stderr).  Warnings (code > 0)
 * are not kept: the last error is what a failed run reports. */
static void err_cb(int code, const char *module, const char *function, char *msg, void *ud)
{
  run *R = ud;
  if (code > 0) return;
  snprintf(R->cvmsg, sizeof R->cvmsg, "%s (%s): %s", function ? function : "?",
           module ? module : "CVODE", msg ? msg : "");
}

static void result_nan(sim_result *r)
{
  double nan = (double)NAN;
  r->level_dB = r->a_rms = r->housing_level_dB = r->cage_speed_rpm = r->cage_slip = nan;
  r->f_vc = r->mean_q_max = r->loaded_mean = r->p_max = r->film_min = nan;
  r->ges_deflection = r->beam_stress_max = nan;
  for (int k = 0; k < SIM_PEAKS; k++) r->peaks[k] = nan;
  r->outer_level_dB = r->housing_a_rms = r->cage_speed = r->f_c = r->q_max = nan;
  r->flexure_max = r->df = nan;
}

/* Absolute tolerances from the layout (model.h): positions, velocities,
 * angles, rates. */
static void fill_atol(const run *R, double *a)
{
  const solver_params *s = &R->p->solver;
  const model_layout *L = R->L;
  for (int i = 0; i < L->n; i++) a[i] = s->atol_position;
  for (int j = 0; j < L->rollers; j++) {
    int o = L->roller0 + L->roller_stride * j;
    a[o + 0] = s->atol_position;
    a[o + 1] = s->atol_velocity;
    a[o + 2] = s->atol_angle;
    a[o + 3] = s->atol_rate;
    a[o + 4] = s->atol_rate;
    /* spatial model (stride 11, model.h): tilt, tilt rate, skew, skew
     * rate, axial position, axial velocity */
    if (L->roller_stride > 5) {
      a[o + 5] = a[o + 7] = s->atol_angle;
      a[o + 6] = a[o + 8] = s->atol_rate;
      a[o + 9] = s->atol_position;
      a[o + 10] = s->atol_velocity;
    }
  }
  int c = L->cage;
  a[c + 0] = a[c + 1] = s->atol_position;
  a[c + 2] = a[c + 3] = s->atol_velocity;
  a[c + 4] = s->atol_angle;
  a[c + 5] = s->atol_rate;
  int i = L->inner;
  a[i + 0] = a[i + 1] = s->atol_position;
  a[i + 2] = a[i + 3] = s->atol_velocity;
  if (L->outer >= 0) {
    int o = L->outer;
    a[o + 0] = a[o + 1] = s->atol_position;
    a[o + 2] = a[o + 3] = s->atol_velocity;
  }
  for (int k = 0; L->modes >= 0 && k < L->nmodes; k++) {
    int o = L->modes + 4 * k;
    a[o + 0] = a[o + 1] = s->atol_position;
    a[o + 2] = a[o + 3] = s->atol_velocity;
  }
}

static gs_status check_params(const gs_params *p, gs_error *err)
{
  const steady_params *s = &p->steady;
  const solver_params *v = &p->solver;
  if (!(p->operating.speed > 0.0) || !isfinite(p->operating.speed))
    return GS_FAIL(err, GS_EINPUT, "simulate: operating speed must be > 0");
  if (!(v->rtol > 0.0) || !(v->atol_position > 0.0) || !(v->atol_velocity > 0.0) ||
      !(v->atol_angle > 0.0) || !(v->atol_rate > 0.0))
    return GS_FAIL(err, GS_EINPUT, "simulate: solver tolerances must be > 0");
  if (v->max_steps < 1) return GS_FAIL(err, GS_EINPUT, "simulate: solver.max_steps must be >= 1");
  if (!(s->sample_rate > 0.0) || !(s->tolerance > 0.0) || s->windows < 1 ||
      !(s->measure_revolutions > 0.0) || !(s->max_revolutions >= s->measure_revolutions + 1.0))
    return GS_FAIL(err, GS_EINPUT,
                   "simulate: steady needs sample_rate > 0, tolerance > 0, windows >= 1, "
                   "measure_revolutions > 0 and max_revolutions >= measure_revolutions + 1 "
                   "(the cap includes the measurement window)");
  if (s->band_high > 0.0 && s->band_low >= s->band_high)
    return GS_FAIL(err, GS_EINPUT, "simulate: steady.band_low must be below band_high");
  return GS_OK;
}

static gs_status alloc_buffers(run *R, gs_error *err)
{
  R->wcap = (size_t)ceil(R->Tc * R->fs) + 2;
  R->mcap = (size_t)floor(R->p->steady.measure_revolutions * R->Tc * R->fs);
  if (R->wcap < 10 || R->mcap < 16)
    return GS_FAIL(err, GS_EINPUT,
                   "simulate: steady.sample_rate %g Hz gives %zu samples per cage revolution and "
                   "%zu in the measurement window (need >= 8 and >= 16)",
                   R->fs, R->wcap - 2, R->mcap);
  R->ydl = gs_malloc((size_t)R->L->n * sizeof(double));
  if (!R->ydl) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory");
  R->wy = gs_malloc(R->wcap * sizeof(double));
  R->wz = gs_malloc(R->wcap * sizeof(double));
  double **arr[] = {&R->mt, &R->ay, &R->az, &R->oay, &R->oaz, &R->iy, &R->iz,
                    &R->oy, &R->oz, &R->cs, &R->cy, &R->cz, &R->hy, &R->hz};
  int ok = R->wy && R->wz;
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
    *arr[i] = gs_malloc(R->mcap * sizeof(double));
    ok = ok && *arr[i];
  }
  if (!ok) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (%zu samples)", R->mcap);
  gs_status st = sig_fft_create(R->mcap, R->fs, &R->fft, err);
  if (st) return st;
  size_t nb = sig_fft_bins(R->fft);
  R->amp = gs_malloc(nb * sizeof(double));
  R->amp_tmp = gs_malloc(nb * sizeof(double));
  if (!R->amp || !R->amp_tmp) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory");
  return GS_OK;
}

static void free_run(run *R)
{
  if (R->cv) CVodeFree(&R->cv);
  if (R->LS) SUNLinSolFree(R->LS);
  if (R->LSin) SUNLinSolFree(R->LSin);
  if (R->A) SUNMatDestroy(R->A);
  gs_free(R->colptr);
  gs_free(R->rowind);
  gs_free(R->Jd);
  gs_free(R->Jv);
  gs_free(R->diagpos);
  if (R->ewv) N_VDestroy(R->ewv);
  gs_free(R->ftmp);
  gs_free(R->ydl);
  if (R->y) N_VDestroy(R->y);
  if (R->yi) N_VDestroy(R->yi);
  if (R->atol) N_VDestroy(R->atol);
  if (R->sun) SUNContext_Free(&R->sun);
  model_destroy(R->m);
  gs_free(R->wy);
  gs_free(R->wz);
  double *arr[] = {R->mt, R->ay, R->az, R->oay, R->oaz, R->iy, R->iz,
                   R->oy, R->oz, R->cs, R->cy, R->cz, R->hy, R->hz};
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) gs_free(arr[i]);
  gs_free(R->amp);
  gs_free(R->amp_tmp);
  sig_fft_destroy(R->fft);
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
static gs_status setup_linear_solver(run *R, sim_result *r, gs_error *err)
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
  if (R->jac_kind != 0 && CVodeSetLinSysFn(R->cv, linsys_cb) != CVLS_SUCCESS)
    return GS_FAIL(err, GS_EINTERNAL, "simulate: CVodeSetLinSysFn failed: %s", R->cvmsg);
  static const char *const jac_names[] = {"CVODE DQ Jacobian", "structured FD Jacobian (model_jacobian)",
                                          "plain FD Jacobian (all columns)"};
  snprintf(r->linear_solver, sizeof r->linear_solver, "%s, %s", what, jac_names[R->jac_kind]);
  return GS_OK;
}

static gs_status setup_cvode(run *R, sim_result *r, gs_error *err)
{
  const solver_params *s = &R->p->solver;
  sunindextype n = (sunindextype)R->L->n;
  if (SUNContext_Create(NULL, &R->sun) != 0)
    return GS_FAIL(err, GS_ENOMEM, "simulate: SUNContext_Create failed");
  R->y = N_VNew_Serial(n, R->sun);
  if (!R->y) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory");
  if (R->p->solver.linear_solver != SIM_LINSOL_DENSE || R->p->solver.jacobian != 0)
    fast_vector_ops(R->y); /* the dense + DQ baseline keeps the library's */
  R->yi = N_VClone(R->y);
  R->atol = N_VClone(R->y);
  if (!R->yi || !R->atol) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory");
  gs_status st = qs_initial_state(R->m, &R->qs, N_VGetArrayPointer(R->y), err);
  if (st) return st;
  fill_atol(R, N_VGetArrayPointer(R->atol));
  R->cv = CVodeCreate(CV_BDF, R->sun);
  if (!R->cv) return GS_FAIL(err, GS_ENOMEM, "simulate: CVodeCreate failed");
  int f = CVodeSetErrHandlerFn(R->cv, err_cb, R);
  f = f ? f : CVodeInit(R->cv, rhs_cb, 0.0, R->y);
  f = f ? f : CVodeSVtolerances(R->cv, s->rtol, R->atol);
  f = f ? f : CVodeSetUserData(R->cv, R);
  f = f ? f : CVodeSetMaxNumSteps(R->cv, s->max_steps);
  if (!f && s->max_order >= 1) f = CVodeSetMaxOrd(R->cv, s->max_order < 5 ? s->max_order : 5);
  if (!f && s->max_step > 0.0) f = CVodeSetMaxStep(R->cv, s->max_step);
  f = f ? f : CVodeSetStabLimDet(R->cv, s->stability_limit ? SUNTRUE : SUNFALSE);
  if (f) return GS_FAIL(err, GS_EINPUT, "simulate: CVODE set-up failed: %s", R->cvmsg);
  if ((st = setup_linear_solver(R, r, err))) return st;
  /* Reuse (docs/performance.md, measured at the reference point): with the
   * structured Jacobian a new J every 200 steps instead of CVODE's 51
   * (msbj) and a new Newton matrix every 50 steps instead of 20 (msbp)
   * cut the Jacobians by 3.5x and the setups by a third with no more
   * Newton iterations; CVODE still renews both after a convergence
   * failure, and whenever gamma moved by more than 30 %.  The baseline
   * keeps CVODE's defaults. */
  if (R->jac_kind != 0) {
    int f2 = CVodeSetJacEvalFrequency(R->cv, 200);
    f2 = f2 ? f2 : CVodeSetLSetupFrequency(R->cv, 50);
    if (f2) return GS_FAIL(err, GS_EINTERNAL, "simulate: CVODE reuse set-up failed: %s", R->cvmsg);
  }
  return GS_OK;
}

/* What the settling windows use (inner ring acceleration and position, cage
 * speed), from one right-hand side: model_probe_state computes the same
 * accelerations (the same force balance) plus the report quantities (beam
 * stresses, the ring flexure at 256 azimuths), which cost 20 rhs on the GES
 * support and are needed only in the measurement window. */
static void settle_probe(run *R, double t, const double *y)
{
  const model_layout *L = R->L;
  (void)model_rhs(R->m, t, y, R->ydl);
  R->pr.inner_acc[0] = R->ydl[L->inner + 2];
  R->pr.inner_acc[1] = R->ydl[L->inner + 3];
  R->pr.inner_pos[0] = y[L->inner];
  R->pr.inner_pos[1] = y[L->inner + 1];
  R->pr.cage_speed = y[L->cage + 5];
}

/* Transmitted-force acceleration (see the file header) at the probed state. */
static void housing_acc(const run *R, const double *y, double *h)
{
  const model_layout *L = R->L;
  const model_probe *pr = &R->pr;
  double Fy = 0.0, Fz = 0.0;
  for (int j = 0; j < L->rollers; j++) {
    const double *yr = y + L->roller0 + L->roller_stride * j;
    double r = yr[0], th = yr[2];
    double dy = r * cos(th) - pr->outer_pos[0], dz = r * sin(th) - pr->outer_pos[1];
    double d = hypot(dy, dz);
    if (d > 0.0) {
      Fy += pr->q_outer[j] * dy / d;
      Fz += pr->q_outer[j] * dz / d;
    }
  }
  h[0] = Fy / R->m_outer - pr->outer_acc[0];
  h[1] = Fz / R->m_outer - pr->outer_acc[1];
}

static void measure_sample(run *R, double t, const double *y)
{
  const model_probe *pr = &R->pr;
  size_t i = R->mn++;
  R->mt[i] = t;
  R->ay[i] = pr->inner_acc[0];
  R->az[i] = pr->inner_acc[1];
  R->oay[i] = pr->outer_acc[0];
  R->oaz[i] = pr->outer_acc[1];
  R->iy[i] = pr->inner_pos[0];
  R->iz[i] = pr->inner_pos[1];
  R->oy[i] = pr->outer_pos[0];
  R->oz[i] = pr->outer_pos[1];
  R->cs[i] = pr->cage_speed;
  R->cy[i] = pr->cage_pos[0];
  R->cz[i] = pr->cage_pos[1];
  double h[2] = {(double)NAN, (double)NAN};
  if (isfinite(R->m_outer)) housing_acc(R, y, h);
  R->hy[i] = h[0];
  R->hz[i] = h[1];
  for (int j = 0; j < R->L->rollers; j++) {
    double az = pr->roller_azimuth[j];
    int b = (int)floor(az / (2.0 * GS_PI) * SIM_AZIMUTH_BINS);
    b = b < 0 ? 0 : (b >= SIM_AZIMUTH_BINS ? SIM_AZIMUTH_BINS - 1 : b);
    R->bin_qi[b] += pr->q_inner[j];
    R->bin_qo[b] += pr->q_outer[j];
    R->bin_n[b]++;
  }
  R->sum_qmax += pr->q_max;
  R->sum_loaded += pr->loaded;
  if (pr->q_max > R->max_qmax && pr->slices > 0) {
    R->nsl = pr->slices;
    memcpy(R->qsl, pr->q_slices, (size_t)pr->slices * sizeof R->qsl[0]);
  }
  R->max_qmax = fmax(R->max_qmax, pr->q_max);
  R->max_tilt = fmax(R->max_tilt, pr->max_roller_tilt);
  R->max_skew = fmax(R->max_skew, pr->max_roller_skew);
  R->max_axial = fmax(R->max_axial, pr->max_roller_axial);
  R->max_flange = fmax(R->max_flange, pr->flange_force_max);
  R->max_pmax = fmax(R->max_pmax, pr->p_max);
  R->min_film = fmin(R->min_film, pr->film_min);
  R->sum_defl += pr->ges_deflection;
  R->max_stress = fmax(R->max_stress, pr->beam_stress_max);
  R->max_flex = fmax(R->max_flex, pr->flexure_max);
}

/* Mean square of a component, in the band when one is set. */
static double comp_ms(run *R, const double *x)
{
  const steady_params *s = &R->p->steady;
  if (s->band_low > 0.0 || s->band_high > 0.0) return sig_band_ms(R->fft, x, s->band_low, s->band_high);
  double r = sig_rms(x, R->mn);
  return r * r;
}

static void finish_measurement(run *R, sim_result *r)
{
  size_t n = R->mn;
  r->samples = (int)n;
  r->measure_s = (double)n / R->fs;
  r->a_rms = sqrt(comp_ms(R, R->ay) + comp_ms(R, R->az));
  r->level_dB = sig_level_dB(r->a_rms);
  if (R->L->outer >= 0) r->outer_level_dB = sig_level_dB(sqrt(comp_ms(R, R->oay) + comp_ms(R, R->oaz)));
  if (isfinite(R->m_outer)) {
    r->housing_a_rms = sqrt(comp_ms(R, R->hy) + comp_ms(R, R->hz));
    r->housing_level_dB = sig_level_dB(r->housing_a_rms);
  }
  double cs = 0.0;
  for (size_t i = 0; i < n; i++) cs += R->cs[i];
  cs /= (double)n;
  r->cage_speed = cs;
  r->cage_speed_rpm = cs * GS_RPM_PER_RAD_S;
  r->cage_slip = (R->omega_c0 - cs) / R->omega_c0;
  r->f_c = cs / (2.0 * GS_PI);
  r->f_vc = R->L->rollers * r->f_c;
  size_t nb = sig_fft_bins(R->fft);
  r->df = sig_fft_df(R->fft);
  sig_amplitude(R->fft, R->ay, R->amp, 0);
  sig_amplitude(R->fft, R->az, R->amp, 1);
  for (int k = 0; k < SIM_PEAKS; k++) r->peaks[k] = sig_peak_at(R->amp, nb, r->df, (k + 1) * r->f_vc);
  r->mean_q_max = R->sum_qmax / (double)n;
  r->loaded_mean = R->sum_loaded / (double)n;
  r->q_max = R->max_qmax;
  r->p_max = R->max_pmax;
  r->film_min = R->min_film;
  r->ges_deflection = R->sum_defl / (double)n;
  r->beam_stress_max = R->max_stress;
  r->flexure_max = R->max_flex;
  r->max_roller_tilt = R->max_tilt;
  r->max_roller_skew = R->max_skew;
  r->max_roller_axial = R->max_axial;
  r->flange_force_max = R->max_flange;
  r->slices = R->nsl;
  memcpy(r->q_slices, R->qsl, (size_t)R->nsl * sizeof r->q_slices[0]);
}

static void fill_counters(run *R, sim_result *r)
{
  long v = 0;
  if (!R->cv) return;
  if (CVodeGetNumSteps(R->cv, &v) == CV_SUCCESS) r->steps = v;
  long fe = 0, fels = 0;
  CVodeGetNumRhsEvals(R->cv, &fe);
  CVodeGetNumLinRhsEvals(R->cv, &fels);
  r->rhs_evals = fe + fels;
  r->lin_rhs_evals = fels;
  if (CVodeGetNumJacEvals(R->cv, &v) == CV_SUCCESS) r->jac_evals = v;
  if (R->jac_kind != 0) r->jac_evals = R->njac; /* linsys_cb: CVODE does not count */
  if (CVodeGetNumLinSolvSetups(R->cv, &v) == CV_SUCCESS) r->lin_setups = v;
  if (CVodeGetNumNonlinSolvIters(R->cv, &v) == CV_SUCCESS) r->nonlin_iters = v;
  r->lin_solves = r->nonlin_iters; /* direct solver: one solve per Newton iteration */
  if (CVodeGetNumNonlinSolvConvFails(R->cv, &v) == CV_SUCCESS) r->nonlin_fails = v;
  if (CVodeGetNumErrTestFails(R->cv, &v) == CV_SUCCESS) r->err_test_fails = v;
  /* rhs_cb times every rhs; CVODE's own DQ Jacobian calls it too, so its
   * share (lin_rhs_evals of rhs_evals) is moved to the Jacobian time */
  double rhs_t = R->t_rhs, jac_t = R->t_jac;
  if (R->jac_kind == 0 && r->rhs_evals > 0) {
    const double share = (double)fels / (double)r->rhs_evals;
    jac_t += share * rhs_t;
    rhs_t -= share * rhs_t;
    r->jac_rhs_equiv = fels;
  } else {
    r->jac_rhs_equiv = R->jac_rhs_equiv;
  }
  r->time_rhs_s = rhs_t;
  r->time_jac_s = jac_t;
  r->time_linsol_s = R->t_lin;
  r->time_sample_s = R->t_sample;
}

static void progress(run *R, double t, int windows, int measuring, double a_rms, double change,
                     double cage)
{
  if (!R->opt || !R->opt->on_progress) return;
  sim_progress pg;
  pg.t = t;
  pg.t_cap = R->p->steady.max_revolutions * R->Tc;
  pg.window = windows;
  pg.measuring = measuring;
  pg.a_rms = a_rms;
  pg.change = change;
  pg.cage_speed_rpm = cage * GS_RPM_PER_RAD_S;
  pg.steps = 0;
  CVodeGetNumSteps(R->cv, &pg.steps);
  pg.wall_s = gs_monotonic_s() - R->t0_wall;
  R->opt->on_progress(R->opt->progress_ctx, &pg);
}

/* ---- output files ---------------------------------------------------- */

typedef struct afile {
  FILE *f;
  char tmp[4096], dst[4096];
} afile;

static gs_status af_open(afile *a, const char *dir, const char *name, gs_error *err)
{
  int n1 = snprintf(a->dst, sizeof a->dst, "%s/%s", dir, name);
  int n2 = snprintf(a->tmp, sizeof a->tmp, "%s/.%s.tmp", dir, name);
  if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof a->dst || (size_t)n2 >= sizeof a->tmp)
    return GS_FAIL(err, GS_EIO, "simulate: output path too long: %s", dir);
  a->f = fopen(a->tmp, "w");
  if (!a->f) return GS_FAIL(err, GS_EIO, "simulate: cannot write %s: %s", a->tmp, strerror(errno));
  return GS_OK;
}

/* flush, fsync, close, rename: a reader sees the old file or the whole new
 * one, never half of it. */
static gs_status af_close(afile *a, gs_error *err)
{
  int bad = ferror(a->f) || fflush(a->f) != 0 || fsync(fileno(a->f)) != 0;
  bad = (fclose(a->f) != 0) || bad;
  a->f = NULL;
  if (bad || rename(a->tmp, a->dst) != 0) {
    int e = errno;
    remove(a->tmp);
    return GS_FAIL(err, GS_EIO, "simulate: cannot write %s: %s", a->dst, strerror(e));
  }
  return GS_OK;
}

static gs_status write_outputs(run *R, const sim_result *r, const char *dir, gs_error *err)
{
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return GS_FAIL(err, GS_EIO, "simulate: cannot create %s: %s", dir, strerror(errno));
  afile a;
  gs_status st;
  const double um = 1e6;
  if (R->mn > 0) {
    if ((st = af_open(&a, dir, "timeseries.csv", err))) return st;
    fprintf(a.f, "t_s,inner_acc_y_m_s2,inner_acc_z_m_s2,inner_disp_y_um,inner_disp_z_um,"
                 "outer_acc_y_m_s2,outer_acc_z_m_s2,outer_disp_y_um,outer_disp_z_um,"
                 "housing_acc_y_m_s2,housing_acc_z_m_s2,cage_speed_rpm,cage_y_um,cage_z_um\n");
    for (size_t i = 0; i < R->mn; i++)
      fprintf(a.f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
              R->mt[i], R->ay[i], R->az[i], R->iy[i] * um, R->iz[i] * um, R->oay[i], R->oaz[i],
              R->oy[i] * um, R->oz[i] * um, R->hy[i], R->hz[i], R->cs[i] * GS_RPM_PER_RAD_S,
              R->cy[i] * um, R->cz[i] * um);
    if ((st = af_close(&a, err))) return st;

    if ((st = af_open(&a, dir, "spectrum.csv", err))) return st;
    fprintf(a.f, "f_Hz,amplitude_m_s2\n");
    size_t nb = sig_fft_bins(R->fft);
    for (size_t k = 0; k < nb; k++) fprintf(a.f, "%.9g,%.9g\n", (double)k * r->df, R->amp[k]);
    if ((st = af_close(&a, err))) return st;

    if ((st = af_open(&a, dir, "rollers.csv", err))) return st;
    fprintf(a.f, "azimuth_deg,inner_load_N,outer_load_N,samples\n");
    for (int b = 0; b < SIM_AZIMUTH_BINS; b++) {
      double c = (b + 0.5) * 360.0 / SIM_AZIMUTH_BINS;
      double n = (double)R->bin_n[b];
      fprintf(a.f, "%.6g,%.9g,%.9g,%ld\n", c, n > 0 ? R->bin_qi[b] / n : 0.0,
              n > 0 ? R->bin_qo[b] / n : 0.0, R->bin_n[b]);
    }
    if ((st = af_close(&a, err))) return st;

    if ((st = af_open(&a, dir, "cage_orbit.csv", err))) return st;
    fprintf(a.f, "t_s,y_um,z_um\n");
    for (size_t i = 0; i < R->mn; i++)
      fprintf(a.f, "%.9g,%.9g,%.9g\n", R->mt[i], R->cy[i] * um, R->cz[i] * um);
    if ((st = af_close(&a, err))) return st;
  }
  json_t *j = sim_result_json(r);
  if (!j) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (summary)");
  if ((st = af_open(&a, dir, "summary.json", err))) {
    json_decref(j);
    return st;
  }
  int jr = json_dumpf(j, a.f, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(j);
  if (jr != 0) {
    fclose(a.f);
    remove(a.tmp);
    return GS_FAIL(err, GS_EIO, "simulate: cannot write %s", a.dst);
  }
  fputc('\n', a.f);
  return af_close(&a, err);
}

/* ---- the run ------------------------------------------------------------ */

typedef enum phase { PH_SETTLE, PH_MEASURE, PH_DONE } phase;

gs_status sim_run(const gs_params *p, const sim_options *opt, sim_result *r, gs_error *err)
{
  run R;
  memset(&R, 0, sizeof R);

  memset(r, 0, sizeof *r);
  result_nan(r);
  r->status = GS_EINTERNAL;
  r->last_change = (double)NAN;
  r->last_change_metric = -1;
  R.p = p;
  R.opt = opt;
  R.t0_wall = gs_monotonic_s();
  R.min_film = (double)INFINITY;
  R.m_outer = (double)NAN;
  gs_status st = check_params(p, err);
  if (st) goto cleanup;
  R.omega_c0 = sim_nominal_cage_speed(p);
  R.Tc = 2.0 * GS_PI / R.omega_c0;
  R.fs = p->steady.sample_rate;
  r->cage_speed_nominal = R.omega_c0;
  {
    ring_modes rm;
    gs_error e2;
    gs_error_clear(&e2);
    if (ring_init(p, &rm, &e2) == GS_OK && rm.mass > 0.0) R.m_outer = rm.mass;
  }

  st = qs_solve(p, &R.qs, err);
  if (st == GS_ESOLVER || (st == GS_OK && !R.qs.converged)) {
    r->status = GS_ESOLVER;
    snprintf(r->reason, sizeof r->reason, "quasi-static equilibrium did not converge: %.200s",
             st ? err->msg : "no convergence");
    gs_error_clear(err);
    st = GS_OK;
    goto cleanup;
  }
  if (st) goto cleanup;
  r->qs_q_max = R.qs.q_max;
  r->qs_loaded = R.qs.loaded;

  if ((st = model_create(p, &R.m, err))) goto cleanup;
  R.L = model_get_layout(R.m);
  if ((st = alloc_buffers(&R, err))) goto cleanup;
  if ((st = setup_cvode(&R, r, err))) goto cleanup;

  steady_detector det;
  {
    double fl[STEADY_METRICS] = {SIG_A0, 1e-3 * R.omega_c0, 1e-7};
    steady_init(&det, p->steady.windows, p->steady.tolerance, fl);
  }
  /* steady.max_revolutions caps the whole simulated time, measurement
   * window included (as config.c checks it) */
  int max_windows = (int)floor(p->steady.max_revolutions - p->steady.measure_revolutions + 1e-9);
  double t_cap = (p->steady.max_revolutions + 1.0) * R.Tc;
  long k = 0;                 /* next sample index */
  long cur_window = 0;
  int windows = 0;
  phase ph = PH_SETTLE;
  double t = 0.0;
  double *yi = N_VGetArrayPointer(R.yi);
  r->status = GS_OK;

  while (ph != PH_DONE) {
    int flag = CVode(R.cv, t_cap, R.y, &t, CV_ONE_STEP);
    if (flag < 0) {
      char *name = CVodeGetReturnFlagName(flag);
      r->status = (flag == CV_RHSFUNC_FAIL || flag == CV_FIRST_RHSFUNC_ERR ||
                   flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR)
                      ? GS_EMODEL : GS_ESOLVER;
      snprintf(r->reason, sizeof r->reason, "CVODE %s at t = %.6g s (window %d): %.150s",
               name ? name : "failure", t, windows + 1, R.cvmsg);
      free(name); /* CVODE allocated it */
      break;
    }
    long nst = 0;
    CVodeGetNumSteps(R.cv, &nst);
    const double ts0 = gs_monotonic_s();
    while (ph != PH_DONE && (double)k / R.fs <= t) {
      double tk = (double)k / R.fs;
      if (CVodeGetDky(R.cv, tk, 0, R.yi) != CV_SUCCESS) {
        r->status = GS_EINTERNAL;
        snprintf(r->reason, sizeof r->reason, "CVodeGetDky failed at t = %.6g s: %.150s", tk, R.cvmsg);
        ph = PH_DONE;
        break;
      }
      int light = ph == PH_SETTLE;
      if (light) settle_probe(&R, tk, yi);
      else model_probe_state(R.m, tk, yi, &R.pr);
      if (ph == PH_SETTLE) {
        long w = (long)floor(tk / R.Tc);
        if (w > cur_window) {
          double n = (double)R.wn;
          double mtr[STEADY_METRICS] = {sig_rms2(R.wy, R.wz, R.wn), R.wcage / n,
                                        hypot(R.wiy / n, R.wiz / n)};
          windows++;
          int s = steady_push(&det, mtr);
          progress(&R, tk, windows, s, mtr[0], det.worst, mtr[1]);
          R.wn = 0;
          R.wcage = R.wiy = R.wiz = 0.0;
          cur_window = w;
          if (s) ph = PH_MEASURE;
          else if (windows >= max_windows) {
            r->status = GS_ENOTSTEADY;
            if (det.worst_metric >= 0)
              snprintf(r->reason, sizeof r->reason,
                       "not steady after %d cage revolutions: %s differs by %.3g%% between the last "
                       "two blocks of %d windows (allowed %.3g%%: tolerance %.3g%% or the scatter; "
                       "cap %g revolutions incl. %g measured)",
                       windows, steady_metric_name(det.worst_metric), 100.0 * det.worst,
                       p->steady.windows, 100.0 * det.allowance[det.worst_metric],
                       100.0 * p->steady.tolerance, p->steady.max_revolutions,
                       p->steady.measure_revolutions);
            else
              snprintf(r->reason, sizeof r->reason,
                       "not steady after %d cage revolution%s (steady.max_revolutions = %g incl. %g "
                       "measured): at least %d windows are needed",
                       windows, windows == 1 ? "" : "s", p->steady.max_revolutions,
                       p->steady.measure_revolutions, steady_min_windows(&det));
            ph = PH_DONE;
            break;
          }
        }
      }
      if (ph == PH_SETTLE) {
        if (R.wn < R.wcap) {
          R.wy[R.wn] = R.pr.inner_acc[0];
          R.wz[R.wn] = R.pr.inner_acc[1];
          R.wn++;
        }
        R.wcage += R.pr.cage_speed;
        R.wiy += R.pr.inner_pos[0];
        R.wiz += R.pr.inner_pos[1];
      } else if (ph == PH_MEASURE) {
        if (light) model_probe_state(R.m, tk, yi, &R.pr); /* the window just became steady */
        measure_sample(&R, tk, yi);
        if (R.mn >= R.mcap) ph = PH_DONE;
      }
      k++;
    }
    R.t_sample += gs_monotonic_s() - ts0;
    if (ph != PH_DONE && nst >= p->solver.max_steps) {
      r->status = GS_ESOLVER;
      snprintf(r->reason, sizeof r->reason,
               "CVODE: step budget spent (solver.max_steps = %ld) at t = %.6g s, window %d%s",
               p->solver.max_steps, t, windows + 1, ph == PH_MEASURE ? " (measuring)" : "");
      ph = PH_DONE;
    }
    if (ph != PH_DONE && opt && opt->cancel && *opt->cancel) {
      r->status = GS_EINTR;
      snprintf(r->reason, sizeof r->reason, "interrupted at t = %.6g s", t);
      ph = PH_DONE;
    }
  }
  r->windows = windows;
  r->simulated_s = t;
  r->last_change = det.worst;
  r->last_change_metric = det.worst_metric;
  fill_counters(&R, r);
  if (r->status == GS_OK) {
    finish_measurement(&R, r);
    if (!isfinite(r->level_dB)) {
      r->status = GS_EMODEL;
      snprintf(r->reason, sizeof r->reason, "acceleration level is not finite (a_rms = %g m/s^2)",
               r->a_rms);
    } else {
      r->steady = 1;
    }
    progress(&R, t, windows, 1, r->a_rms, det.worst, r->cage_speed);
  }
  if (!r->steady) result_nan(r);
  r->wall_s = gs_monotonic_s() - R.t0_wall;
  if (opt && opt->out_dir) st = write_outputs(&R, r, opt->out_dir, err);

cleanup:
  if (st != GS_OK && r->status == GS_EINTERNAL && r->reason[0] == '\0') {
    /* no run took place: the error is the result's reason too */
    r->status = st;
    snprintf(r->reason, sizeof r->reason, "%.250s", err ? err->msg : gs_status_name(st));
  }
  if (r->wall_s == 0.0) r->wall_s = gs_monotonic_s() - R.t0_wall;
  free_run(&R);
  return st;
}

/* ---- JSON ------------------------------------------------------------------ */

static json_t *num(double v, int valid)
{
  return valid && isfinite(v) ? json_real(v) : json_null();
}

json_t *sim_result_json(const sim_result *r)
{
  json_t *j = json_object();
  if (!j) return NULL;
  int ok = r->steady;
  json_object_set_new(j, "steady", json_boolean(r->steady));
  json_object_set_new(j, "status", json_string(gs_status_name(r->status)));
  if (!r->steady) json_object_set_new(j, "reason", json_string(r->reason));
  json_object_set_new(j, "acceleration_level_dB", num(r->level_dB, ok));
  json_object_set_new(j, "a_rms_m_s2", num(r->a_rms, ok));
  json_object_set_new(j, "housing_acceleration_level_dB", num(r->housing_level_dB, ok));
  json_object_set_new(j, "housing_a_rms_m_s2", num(r->housing_a_rms, ok));
  json_object_set_new(j, "outer_ring_level_dB", num(r->outer_level_dB, ok));
  json_object_set_new(j, "cage_speed_rpm", num(r->cage_speed_rpm, ok));
  json_object_set_new(j, "cage_speed_nominal_rpm", num(r->cage_speed_nominal * GS_RPM_PER_RAD_S, 1));
  json_object_set_new(j, "cage_slip", num(r->cage_slip, ok));
  json_object_set_new(j, "f_vc_Hz", num(r->f_vc, ok));
  json_t *pk = json_array();
  for (int k = 0; k < SIM_PEAKS; k++) json_array_append_new(pk, num(r->peaks[k], ok));
  json_object_set_new(j, "spectrum_peaks", pk);
  json_object_set_new(j, "spectrum_df_Hz", num(r->df, ok));
  json_object_set_new(j, "mean_q_max_N", num(r->mean_q_max, ok));
  json_object_set_new(j, "q_max_N", num(r->q_max, ok));
  json_object_set_new(j, "qs_q_max_N", num(r->qs_q_max, r->qs_q_max > 0.0));
  json_object_set_new(j, "loaded_rollers_mean", num(r->loaded_mean, ok));
  json_object_set_new(j, "p_max_MPa", num(r->p_max * 1e-6, ok));
  json_object_set_new(j, "film_min_um", num(r->film_min * 1e6, ok));
  json_object_set_new(j, "ges_deflection_um", num(r->ges_deflection * 1e6, ok));
  json_object_set_new(j, "beam_stress_max_MPa", num(r->beam_stress_max * 1e-6, ok));
  json_object_set_new(j, "flexure_max_um", num(r->flexure_max * 1e6, ok));
  json_object_set_new(j, "max_roller_tilt_deg", num(r->max_roller_tilt * 180.0 / GS_PI, ok));
  json_object_set_new(j, "max_roller_skew_deg", num(r->max_roller_skew * 180.0 / GS_PI, ok));
  json_object_set_new(j, "max_roller_axial_um", num(r->max_roller_axial * 1e6, ok));
  json_object_set_new(j, "flange_force_max_N", num(r->flange_force_max, ok));
  if (ok && r->slices > 0) {
    json_t *qs = json_array();
    for (int k = 0; k < r->slices; k++) json_array_append_new(qs, json_real(r->q_slices[k]));
    json_object_set_new(j, "slice_loads_N", qs);
  }
  json_object_set_new(j, "windows", json_integer(r->windows));
  json_object_set_new(j, "measure_s", num(r->measure_s, ok));
  json_object_set_new(j, "simulated_s", json_real(r->simulated_s));
  json_object_set_new(j, "wall_s", json_real(r->wall_s));
  json_t *c = json_object();
  json_object_set_new(c, "steps", json_integer(r->steps));
  json_object_set_new(c, "rhs_evals", json_integer(r->rhs_evals));
  json_object_set_new(c, "lin_rhs_evals", json_integer(r->lin_rhs_evals));
  json_object_set_new(c, "jac_evals", json_integer(r->jac_evals));
  json_object_set_new(c, "lin_setups", json_integer(r->lin_setups));
  json_object_set_new(c, "lin_solves", json_integer(r->lin_solves));
  json_object_set_new(c, "nonlin_iters", json_integer(r->nonlin_iters));
  json_object_set_new(c, "nonlin_fails", json_integer(r->nonlin_fails));
  json_object_set_new(c, "err_test_fails", json_integer(r->err_test_fails));
  json_object_set_new(c, "jac_rhs_equiv", json_integer(r->jac_rhs_equiv));
  json_object_set_new(j, "cvode", c);
  json_t *tm = json_object();
  json_object_set_new(tm, "rhs_s", json_real(r->time_rhs_s));
  json_object_set_new(tm, "jacobian_s", json_real(r->time_jac_s));
  json_object_set_new(tm, "linear_solver_s", json_real(r->time_linsol_s));
  json_object_set_new(tm, "sampling_s", json_real(r->time_sample_s));
  json_object_set_new(j, "time_shares", tm);
  json_object_set_new(j, "linear_solver", json_string(r->linear_solver));
  return j;
}
