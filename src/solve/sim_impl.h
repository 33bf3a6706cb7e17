/*
 * sim_impl.h - the inside of one simulation run, shared by the run loop
 * (sim.c), its linear-system callbacks (sim_linsys.c) and its output files
 * (sim_output.c); the vector operations (sim_nvec.c) need none of it.
 * Nothing outside src/solve/sim*.c includes it.
 *
 * The invariant: a run struct belongs to one sim_run() call on one thread.
 * sim_run zeroes it, every set-up step fills its part or fails, and
 * free_run() (sim.c) releases whatever was filled (NULL members are skipped),
 * so any failure can jump to the one cleanup.  CVODE gets the run as its
 * user data; the callbacks write only the run's scratch, counters and
 * timers.
 */
#ifndef GS_SIM_IMPL_H
#define GS_SIM_IMPL_H

#include "physics/model.h"
#include "signal/sig.h"
#include "solve/sim.h"
#include "solve/qs.h"
#include "solve/steady.h"

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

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
  /* steady.measure_last_block: the states of the last k settling windows
   * and of the one being filled, slot w mod (k + 1) for window w, wcap
   * samples each (time, state) */
  int nslot;                  /* k + 1, or 0 when the states are not kept */
  double *ys, *yst;           /* [nslot][wcap][n] states, [nslot][wcap] s */
  size_t ysn[STEADY_MAX_K + 1]; /* samples held per slot                 */
  /* measurement window, mcap samples */
  size_t mcap, mn;
  double *mt, *ay, *az, *oay, *oaz, *iy, *iz, *oy, *oz, *cs, *cy, *cz, *hy, *hz;
  double *amp, *amp_tmp;
  double *sgain;               /* sensor: (m_o |a/F|)^2 per bin from h to the
                                  housing's acceleration (sensor.h); NULL
                                  without a sensor                         */
  sig_fft *fft;
  double bin_qi[SIM_AZIMUTH_BINS], bin_qo[SIM_AZIMUTH_BINS];
  long bin_n[SIM_AZIMUTH_BINS];
  double sum_qmax, sum_loaded, max_qmax, max_pmax, min_film, sum_defl, max_stress, max_flex;
  double max_closing; /* largest groove closing in the window, m */
  double max_tilt, max_skew;      /* spatial model, rad                     */
  double max_axial, max_flange;   /* spatial model, m and N                 */
  double qsl[GS_MAX_SLICES];      /* slice loads at the largest q_max, N    */
  int nsl;
} run;

/* Replace the hot vector operations of the serial vector v (and of every
 * later clone) by optimised ones with the same definitions (sim_nvec.c). */
void sim_nvec_fast_ops(N_Vector v);

/* The linear solver, the matrix and, unless CVODE's own difference
 * quotients are used, the linear-system callback of the run's CVODE memory
 * (solver.linear_solver, solver.jacobian); r->linear_solver gets its name.
 * GS_EINPUT, GS_ENOMEM, GS_EINTERNAL (sim_linsys.c). */
gs_status sim_linsys_setup(run *R, sim_result *r, gs_error *err);

/* The measurement window's files in dir (timeseries.csv, spectrum.csv,
 * rollers.csv, cage_orbit.csv; only when samples were taken) and
 * summary.json, each written atomically (io/fileio.h).  GS_EIO, GS_ENOMEM
 * (sim_output.c). */
gs_status sim_output_write(const run *R, const sim_result *r, const char *dir, gs_error *err);

#endif
