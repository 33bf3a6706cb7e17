/*
 * sim.c - the inner loop: one dynamic run of the bearing model with SUNDIALS
 * CVODE 6 (BDF, Newton, a direct linear solver) from the quasi-static state
 * to steady state, then a measurement window (shared/MODEL.md sections 11,
 * 12, 16).
 *
 * The run loop is here; the run's state (sim_impl.h) is shared with
 * sim_linsys.c (Newton matrix, Jacobian, linear solver), sim_nvec.c
 * (optimised vector operations) and sim_output.c (JSON and output files).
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
 *   4. Measurement: floor(steady.measure_revolutions T_c f_s) samples.
 *      By default they follow the window that passed the test.  With
 *      steady.measure_last_block (off by default: issue 39's ensembles
 *      found the earlier window biased at two envelope points,
 *      docs/performance.md) they start at the first sample of the test's
 *      last block of k windows: the states of the last k windows are kept
 *      (CVodeGetDky's, the same interpolant the live samples take) and
 *      probed in time order when the test passes, then the live samples
 *      follow; with k = 2 and 8 measured revolutions the reference point
 *      then runs 10 cage revolutions instead of 6 + 8.
 *
 * Results (section 11)
 *   a_rms = sqrt(mean |a - mean a|^2), a = (ydd_i, zdd_i) over the window;
 *   with a band (steady.band_low/high) the mean-square of each component is
 *   taken from the spectrum (sig_band_ms, Parseval).  L = 20 log10(a_rms/a0),
 *   a0 = 9.81e-3 m/s^2.
 *   Transmitted force level (housing_level_dB; JSON
 *   housing_acceleration_level_dB, the name kept for its readers): the
 *   force the support passes to the housing, divided by
 *   the outer ring mass m_o (ring_init), i.e. h = F_c / m_o - a_o with
 *   F_c = sum_j Q_o,j n_j the roller normal loads on the outer race
 *   (n_j from the outer ring centre to roller j) and a_o the outer ring
 *   acceleration (0 on BRS).  It follows from m_o a_o = F_c + F_support; it
 *   is defined on both supports, so BRS and BES compare on the same footing.
 *   It omits the tangential raceway traction (mu ~ 0.01-0.07 of Q) and
 *   the cage land forces.  The plain outer ring acceleration level is
 *   outer_level_dB (NaN on BRS, where the ring does not move).  The output
 *   names it for what it is, the transmitted force level (F / m_o).
 *   Sensor level (a sensor section only): the acceleration an accelerometer
 *   on the housing reads, the transmitted force m_o h through the housing's
 *   accelerance in the level's band (src/signal/sensor.h).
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
#include "physics/geometry.h"
#include "solve/sim_impl.h"
#include "solve/sim_limits.h"

#include "base/alloc.h"
#include "base/units.h"
#include "base/util.h"
#include "physics/ring.h"
#include "physics/support.h"
#include "signal/sensor.h"
#include "solve/steady.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
  run *R = ud;
  const double t0 = gs_monotonic_s();
  int rc = model_rhs(R->m, t, NV_DATA_S(y), NV_DATA_S(ydot));
  R->t_rhs += gs_monotonic_s() - t0;
  return rc;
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
  r->sensor_level_dB = r->sensor_a_rms = nan;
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
  /* the interior modes' coordinates are mass-normalised (sqrt(kg) m): a
   * mode of the beams moves about one beam's share of the ring's mass,
   * m_o / n, so sqrt(m_o / n) turns a displacement into its coordinate */
  if (L->ninterior > 0) {
    model_masses ms;
    model_get_masses(R->m, &ms);
    const double sc = sqrt(ms.outer / (double)R->p->ges.arc_count);
    for (int r = 0; r < L->ninterior; r++) {
      a[L->interior + 2 * r] = s->atol_position * sc;
      a[L->interior + 2 * r + 1] = s->atol_velocity * sc;
    }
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
  if (R->p->steady.measure_last_block) {
    const int k = R->p->steady.windows;
    /* k windows of the block and the one being filled */
    R->nslot = (k < 1 ? 1 : (k > STEADY_MAX_K ? STEADY_MAX_K : k)) + 1;
    const size_t ns = (size_t)R->nslot * R->wcap;
    R->ys = gs_malloc(ns * (size_t)R->L->n * sizeof(double));
    R->yst = gs_malloc(ns * sizeof(double));
    if (!R->ys || !R->yst)
      return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (%zu settling states)", ns);
  }
  gs_status st = sig_fft_create(R->mcap, R->fs, &R->fft, err);
  if (st) return st;
  size_t nb = sig_fft_bins(R->fft);
  R->amp = gs_malloc(nb * sizeof(double));
  R->amp_tmp = gs_malloc(nb * sizeof(double));
  if (!R->amp || !R->amp_tmp) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory");
  if (gs_sensor_kind(&R->p->sensor) != SENSOR_NONE && isfinite(R->m_outer)) {
    R->sgain = gs_malloc(nb * sizeof(double));
    if (!R->sgain) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory");
    st = sensor_gains(&R->p->sensor, R->m_outer, nb, sig_fft_df(R->fft), R->sgain, err);
    if (st) return st;
  }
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
  gs_free(R->ys);
  gs_free(R->yst);
  double *arr[] = {R->mt, R->ay, R->az, R->oay, R->oaz, R->iy, R->iz,
                   R->oy, R->oz, R->cs, R->cy, R->cz, R->hy, R->hz};
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) gs_free(arr[i]);
  gs_free(R->amp);
  gs_free(R->amp_tmp);
  gs_free(R->sgain);
  sig_fft_destroy(R->fft);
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
    sim_nvec_fast_ops(R->y); /* the dense + DQ baseline keeps the library's */
  R->yi = N_VClone(R->y);
  R->atol = N_VClone(R->y);
  if (!R->yi || !R->atol) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory");
  gs_status st = qs_initial_state(R->m, &R->qs, N_VGetArrayPointer(R->y), err);
  if (st) return st;
  model_seed_flexure(R->m, R->qs.modes_a, R->qs.modes_b);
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
  if ((st = sim_linsys_setup(R, r, err))) return st;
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
  R->max_closing = fmax(R->max_closing, pr->groove_closing_max);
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
  if (R->sgain) {
    /* the accelerometer: the transmitted force m_o h through the housing's
     * accelerance, in the level's band (sensor.h) */
    const steady_params *s = &R->p->steady;
    r->sensor_a_rms = sqrt(sig_band_ms_gain(R->fft, R->hy, R->sgain, s->band_low, s->band_high) +
                           sig_band_ms_gain(R->fft, R->hz, R->sgain, s->band_low, s->band_high));
    r->sensor_level_dB = sig_level_dB(r->sensor_a_rms);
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
  r->groove_closing_max = R->max_closing;
  r->travel_stop_contact = R->max_closing > R->p->ges.groove_gap;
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
    r->jac_rhs_equiv = fels + R->jac_rhs_equiv; /* + the f(y) of jac_dense_dq */
  } else {
    r->jac_rhs_equiv = R->jac_rhs_equiv;
  }
  r->time_rhs_s = rhs_t;
  r->time_jac_s = jac_t;
  model_flexure_counters(R->m, &r->flexure_solves, &r->flexure_iterations);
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

/* ---- the run ------------------------------------------------------------ */

typedef enum phase { PH_SETTLE, PH_MEASURE, PH_DONE } phase;

/* Where the sampling loop stands. */
typedef struct loop_state {
  steady_detector det;  /* the settling windows' steady detector          */
  int max_windows;      /* settling windows allowed                       */
  double tout;          /* CVODE's tout, s (one cage revolution: below)   */
  long k;               /* next sample index: t_k = k / f_s               */
  long cur_window;      /* settling window of the last sample             */
  int windows;          /* settling windows closed                        */
  phase ph;
  double t;             /* CVODE's time after its last step, s            */
} loop_state;

/* Procedure step 1 (file header): checks, the nominal cage period, the
 * outer ring mass, the quasi-static state, the model, the buffers and
 * CVODE.  *go = 1 when the integration can start; a quasi-static solve
 * that does not converge is a result (r->status, r->reason; GS_OK, *go 0). */
static gs_status run_prepare(run *R, sim_result *r, gs_error *err, int *go)
{
  const gs_params *p = R->p;
  *go = 0;
  gs_status st = check_params(p, err);
  /* the sample buffers' size from the settings, before any allocation, and
   * tolerances too loose for a meaningful level (sim_limits.h) */
  if (!st) st = sim_check_memory(p, R->opt ? R->opt->max_memory_bytes : 0.0, err);
  if (!st) st = sim_check_tolerances(p, NULL, 0, err);
  if (st) return st;
  R->omega_c0 = geometry_cage_speed(&p->bearing, p->operating.speed);
  R->Tc = 2.0 * GS_PI / R->omega_c0;
  R->fs = p->steady.sample_rate;
  r->cage_speed_nominal = R->omega_c0;
  {
    ring_modes rm;
    gs_error e2;
    gs_error_clear(&e2);
    if (ring_init(p, &rm, &e2) == GS_OK && rm.mass > 0.0) R->m_outer = rm.mass;
  }

  /* under modal / fe the dynamics' reduction first: the static start
   * reads its boundary (one build per design) */
  support_prefetch(p);
  st = qs_solve(p, &R->qs, err);
  if (st == GS_ESOLVER || (st == GS_OK && !R->qs.converged)) {
    r->status = GS_ESOLVER;
    snprintf(r->reason, sizeof r->reason, "quasi-static equilibrium did not converge: %.200s",
             st ? err->msg : "no convergence");
    gs_error_clear(err);
    return GS_OK;
  }
  if (st) return st;
  r->qs_q_max = R->qs.q_max;
  r->qs_loaded = R->qs.loaded;

  if ((st = model_create(p, &R->m, err))) return st;
  R->L = model_get_layout(R->m);
  model_reduced_support(R->m, &r->reduced_boundary, &r->reduced_interior,
                        &r->reduced_interface_Hz, &r->reduced_build_s);
  if ((st = alloc_buffers(R, err))) return st;
  if ((st = setup_cvode(R, r, err))) return st;
  *go = 1;
  return GS_OK;
}

static void loop_init(const run *R, loop_state *S)
{
  const gs_params *p = R->p;
  {
    double fl[STEADY_METRICS] = {SIG_A0, 1e-3 * R->omega_c0, 1e-7};
    steady_init(&S->det, p->steady.windows, p->steady.tolerance, fl);
  }
  /* steady.max_revolutions caps the whole simulated time, measurement
   * window included (as config_check.c checks it) */
  S->max_windows = (int)floor(p->steady.max_revolutions - p->steady.measure_revolutions + 1e-9);
  /* CV_ONE_STEP: tout only sets the first step's estimate (CVODE's cvHin
   * bounds h0 by |tout - t0|), so it must be a quantity every run uses, one
   * nominal cage revolution, never the cap steady.max_revolutions, which
   * changed the trajectory of runs that never reach it (docs/optimiser.md,
   * the decimal grid) */
  S->tout = R->Tc;
  S->k = 0;
  S->cur_window = 0;
  S->windows = 0;
  S->ph = PH_SETTLE;
  S->t = 0.0;
}

/* The reason of a run that did not become steady within its cap. */
static void not_steady_reason(const run *R, sim_result *r, const loop_state *S)
{
  const gs_params *p = R->p;
  const steady_detector *det = &S->det;
  const int windows = S->windows;
  /* the metric that failed by the largest factor, not the one that moved
   * most (steady.h) */
  if (det->failed_metric >= 0)
    snprintf(r->reason, sizeof r->reason,
             "not steady after %d cage revolutions: %s differs by %.3g%% between the last "
             "two blocks of %d windows (allowed %.3g%%: tolerance %.3g%% or the scatter; "
             "cap %g revolutions incl. %g measured)",
             windows, steady_metric_name(det->failed_metric),
             100.0 * det->change[det->failed_metric], p->steady.windows,
             100.0 * det->allowance[det->failed_metric],
             100.0 * p->steady.tolerance, p->steady.max_revolutions,
             p->steady.measure_revolutions);
  else
    snprintf(r->reason, sizeof r->reason,
             "not steady after %d cage revolution%s (steady.max_revolutions = %g incl. %g "
             "measured): at least %d windows are needed",
             windows, windows == 1 ? "" : "s", p->steady.max_revolutions,
             p->steady.measure_revolutions, steady_min_windows(det));
}

/* steady.measure_last_block: the measurement opens at the start of the
 * block of k windows (w - k .. w - 1) that has just passed the steady
 * test: their kept states are probed in time order (the full probe, as in
 * the measurement), up to the window's mcap samples; the live samples
 * follow from t_k on (procedure step 4). */
static void measure_last_block(run *R, loop_state *S, long w)
{
  const size_t n = (size_t)R->L->n;
  const long k = R->nslot - 1, ns = R->nslot;
  for (long v = w - k; v < w && R->mn < R->mcap; v++) {
    if (v < 0) continue;
    const size_t slot = (size_t)(v % ns);
    for (size_t i = 0; i < R->ysn[slot] && R->mn < R->mcap; i++) {
      const size_t at = slot * R->wcap + i;
      const double *y = R->ys + at * n;
      model_probe_state(R->m, R->yst[at], y, &R->pr);
      measure_sample(R, R->yst[at], y);
    }
  }
  if (R->mn >= R->mcap) S->ph = PH_DONE;
}

/* Procedure step 3: close settling window w (the sample at tk is the first
 * of the next one) and ask the detector; steady starts the measurement,
 * the last allowed window without it ends the run (GS_ENOTSTEADY). */
static void close_window(run *R, sim_result *r, loop_state *S, double tk, long w)
{
  double n = (double)R->wn;
  double mtr[STEADY_METRICS] = {sig_rms2(R->wy, R->wz, R->wn), R->wcage / n,
                                hypot(R->wiy / n, R->wiz / n)};
  S->windows++;
  int s = steady_push(&S->det, mtr);
  progress(R, tk, S->windows, s, mtr[0], S->det.worst, mtr[1]);
  R->wn = 0;
  R->wcage = R->wiy = R->wiz = 0.0;
  S->cur_window = w;
  if (R->nslot) R->ysn[w % R->nslot] = 0;
  if (s) {
    S->ph = PH_MEASURE;
    if (R->nslot) measure_last_block(R, S, w);
  } else if (S->windows >= S->max_windows) {
    r->status = GS_ENOTSTEADY;
    not_steady_reason(R, r, S);
    S->ph = PH_DONE;
  }
}

/* The sample at tk (state in R->yi): the light probe while settling, the
 * full one in the measurement window (procedure steps 2-4). */
static void take_sample(run *R, sim_result *r, loop_state *S, double tk)
{
  double *yi = N_VGetArrayPointer(R->yi);
  int light = S->ph == PH_SETTLE;
  if (light) settle_probe(R, tk, yi);
  else model_probe_state(R->m, tk, yi, &R->pr);
  if (S->ph == PH_SETTLE) {
    long w = (long)floor(tk / R->Tc);
    if (w > S->cur_window) {
      close_window(R, r, S, tk, w);
      if (S->ph == PH_DONE) return;
    }
  }
  if (S->ph == PH_SETTLE) {
    if (R->wn < R->wcap) {
      R->wy[R->wn] = R->pr.inner_acc[0];
      R->wz[R->wn] = R->pr.inner_acc[1];
      R->wn++;
    }
    R->wcage += R->pr.cage_speed;
    R->wiy += R->pr.inner_pos[0];
    R->wiz += R->pr.inner_pos[1];
    if (R->nslot) {
      const size_t slot = (size_t)(S->cur_window % R->nslot), i = R->ysn[slot];
      if (i < R->wcap) {
        const size_t n = (size_t)R->L->n, at = slot * R->wcap + i;
        memcpy(R->ys + at * n, yi, n * sizeof(double));
        R->yst[at] = tk;
        R->ysn[slot] = i + 1;
      }
    }
  } else if (S->ph == PH_MEASURE) {
    if (light) model_probe_state(R->m, tk, yi, &R->pr); /* the window just became steady */
    measure_sample(R, tk, yi);
    if (R->mn >= R->mcap) S->ph = PH_DONE;
  }
}

/* The samples t_k <= t that CVODE's last step passed, from its dense
 * output. */
static void take_samples(run *R, sim_result *r, loop_state *S)
{
  while (S->ph != PH_DONE && (double)S->k / R->fs <= S->t) {
    double tk = (double)S->k / R->fs;
    if (CVodeGetDky(R->cv, tk, 0, R->yi) != CV_SUCCESS) {
      r->status = GS_EINTERNAL;
      snprintf(r->reason, sizeof r->reason, "CVodeGetDky failed at t = %.6g s: %.150s", tk, R->cvmsg);
      S->ph = PH_DONE;
      return;
    }
    take_sample(R, r, S, tk);
    S->k++;
  }
}

/* CVODE in one-step mode until the measurement window is full or the run
 * ends otherwise: a CVODE failure (GS_EMODEL for the right-hand side,
 * GS_ESOLVER), the step budget, an interrupt (GS_EINTR). */
static void integrate(run *R, sim_result *r, loop_state *S)
{
  const gs_params *p = R->p;
  const sim_options *opt = R->opt;
  while (S->ph != PH_DONE) {
    int flag = CVode(R->cv, S->tout, R->y, &S->t, CV_ONE_STEP);
    if (flag < 0) {
      char *name = CVodeGetReturnFlagName(flag);
      r->status = (flag == CV_RHSFUNC_FAIL || flag == CV_FIRST_RHSFUNC_ERR ||
                   flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR)
                      ? GS_EMODEL : GS_ESOLVER;
      snprintf(r->reason, sizeof r->reason, "CVODE %s at t = %.6g s (window %d): %.150s",
               name ? name : "failure", S->t, S->windows + 1, R->cvmsg);
      free(name); /* CVODE allocated it */
      break;
    }
    long nst = 0;
    CVodeGetNumSteps(R->cv, &nst);
    const double ts0 = gs_monotonic_s();
    take_samples(R, r, S);
    R->t_sample += gs_monotonic_s() - ts0;
    if (S->ph != PH_DONE && nst >= p->solver.max_steps) {
      r->status = GS_ESOLVER;
      snprintf(r->reason, sizeof r->reason,
               "CVODE: step budget spent (solver.max_steps = %ld) at t = %.6g s, window %d%s",
               p->solver.max_steps, S->t, S->windows + 1, S->ph == PH_MEASURE ? " (measuring)" : "");
      S->ph = PH_DONE;
    }
    if (S->ph != PH_DONE && opt && opt->cancel && *opt->cancel) {
      r->status = GS_EINTR;
      snprintf(r->reason, sizeof r->reason, "interrupted at t = %.6g s", S->t);
      S->ph = PH_DONE;
    }
  }
}

/* Counters, the measured results of a steady run (else NaN), the output
 * files. */
static gs_status run_finish(run *R, sim_result *r, const loop_state *S, gs_error *err)
{
  r->windows = S->windows;
  r->simulated_s = S->t;
  r->last_change = S->det.worst;
  r->last_change_metric = S->det.worst_metric;
  fill_counters(R, r);
  if (r->status == GS_OK) {
    finish_measurement(R, r);
    if (!isfinite(r->level_dB)) {
      r->status = GS_EMODEL;
      snprintf(r->reason, sizeof r->reason, "acceleration level is not finite (a_rms = %g m/s^2)",
               r->a_rms);
    } else {
      r->steady = 1;
    }
    progress(R, S->t, S->windows, 1, r->a_rms, S->det.worst, r->cage_speed);
  }
  if (!r->steady) result_nan(r);
  r->wall_s = gs_monotonic_s() - R->t0_wall;
  if (R->opt && R->opt->out_dir) return sim_output_write(R, r, R->opt->out_dir, err);
  return GS_OK;
}

gs_status sim_run(const gs_params *p, const sim_options *opt, sim_result *r, gs_error *err)
{
  run R;
  memset(&R, 0, sizeof R);

  memset(r, 0, sizeof *r);
  result_nan(r);
  r->status = GS_EINTERNAL;
  r->last_change = (double)NAN;
  r->last_change_metric = -1;
  r->support = p->model.support;
  r->has_sensor = gs_sensor_kind(&p->sensor);
  r->ring_flexure = p->ring.flexure;
  r->ges_coupling = p->ges.coupling;
  r->ring_modes = ring_mode_count(p);
  r->groove_gap = p->model.support == SUPPORT_GES ? p->ges.groove_gap : 0.0;
  R.p = p;
  R.opt = opt;
  R.t0_wall = gs_monotonic_s();
  R.min_film = (double)INFINITY;
  R.m_outer = (double)NAN;
  int go = 0;
  gs_status st = run_prepare(&R, r, err, &go);
  if (st == GS_OK && go) {
    loop_state S;
    loop_init(&R, &S);
    r->status = GS_OK;
    integrate(&R, r, &S);
    st = run_finish(&R, r, &S, err);
  }
  if (st != GS_OK && r->status == GS_EINTERNAL && r->reason[0] == '\0') {
    /* no run took place: the error is the result's reason too */
    r->status = st;
    snprintf(r->reason, sizeof r->reason, "%.250s", err ? err->msg : gs_status_name(st));
  }
  if (r->wall_s == 0.0) r->wall_s = gs_monotonic_s() - R.t0_wall;
  free_run(&R);
  return st;
}
