/*
 * sim.h - the inner loop: one dynamic simulation of an operating point with
 * SUNDIALS CVODE (BDF, Newton) from the quasi-static state to steady state,
 * then a measurement window (shared/MODEL.md sections 11-12).
 *
 * Thread-safe: each run owns its SUNContext, so runs may go in parallel
 * threads.  The operating point and support are p->operating and
 * p->model.support.
 *
 * Definitions (details in sim.c's header):
 *   - windows of one nominal cage revolution T_c = 2 pi / omega_c0; steady
 *     when k = steady.windows consecutive window-to-window relative changes
 *     of the window a_rms, mean cage speed and |mean inner ring offset| are
 *     all below steady.tolerance (steady.h); steady.max_revolutions caps
 *     the whole simulated time, the measurement window included;
 *   - level_dB = 20 log10(a_rms / 9.81e-3), a_rms of the inner ring radial
 *     acceleration vector (both components, mean removed, optional band);
 *   - housing_level_dB: the force passed to the housing (roller normal loads
 *     on the outer race minus the outer ring's inertia force) divided by the
 *     outer ring mass: defined on both supports (on BRS it is the contact
 *     force resultant / m_o), the transmitted force level of the outputs,
 *     no accelerometer reading; outer_level_dB is the outer ring's own
 *     acceleration (NaN on BRS);
 *   - sensor_level_dB (a sensor section only): what an accelerometer on the
 *     housing reads, the transmitted force through the housing's
 *     accelerance (src/signal/sensor.h), in level_dB's band;
 *   - cage_slip = (omega_c0 - mean thetadot_c) / omega_c0; f_vc = Z f_c;
 *     peaks[k-1] = Hann amplitude of the (y, z) spectrum, combined per bin as
 *     sqrt(A_y^2 + A_z^2), at k f_vc (largest bin within +-1).
 * Every measured field is NaN unless r->steady.
 */
#ifndef GS_SIM_H
#define GS_SIM_H

#include "base/err.h"
#include "physics/params.h"

#include <jansson.h>

#define SIM_PEAKS 5
#define SIM_AZIMUTH_BINS 36       /* roller loads by azimuth, 10 deg bins */

typedef struct sim_result {
  int steady;                  /* 1 only when the level below is valid     */
  gs_status status;            /* GS_OK, GS_ENOTSTEADY, GS_ESOLVER, ...    */
  char reason[256];            /* why not steady / why it failed           */
  double level_dB;             /* inner ring acceleration level, dB re
                                  9.81e-3 m/s^2 (seed eq 7)                */
  double a_rms;                /* m/s^2                                    */
  double housing_level_dB;     /* transmitted force level F / m_o, dB re
                                  9.81e-3 m/s^2 (no accelerometer)         */
  double cage_speed_rpm;       /* mean cage speed, rpm                     */
  double cage_slip;            /* fraction                                 */
  double f_vc;                 /* Z x simulated cage frequency, Hz         */
  double peaks[SIM_PEAKS];     /* spectrum amplitude at k f_vc, m/s^2      */
  double mean_q_max;           /* N                                        */
  double loaded_mean;          /* mean number of loaded rollers            */
  double p_max;                /* Pa                                       */
  double film_min;             /* m                                        */
  double ges_deflection;       /* mean outer ring displacement, m          */
  double beam_stress_max;      /* Pa                                       */
  double simulated_s;          /* simulated time, s                        */
  double wall_s;               /* wall time of the run, s                  */
  int windows;                 /* steady-state windows integrated          */
  long steps, rhs_evals, jac_evals, lin_setups, lin_solves; /* CVODE      */
  long nonlin_iters, nonlin_fails, err_test_fails;          /* counters   */
  /* derived results and counters (definitions in sim.c's header) */
  long lin_rhs_evals;          /* rhs evals of the FD Jacobian (included in
                                  rhs_evals)                               */
  double outer_level_dB;       /* outer ring acceleration level; NaN on BRS */
  double housing_a_rms;        /* transmitted force / outer ring mass, m/s^2*/
  double cage_speed;           /* mean thetadot_c, rad/s                   */
  double cage_speed_nominal;   /* omega_c0, rad/s                          */
  double f_c;                  /* simulated cage frequency, Hz             */
  double q_max;                /* largest inner load in the window, N      */
  double qs_q_max;             /* quasi-static q_max at the same point, N  */
  int qs_loaded;               /* quasi-static loaded rollers              */
  double flexure_max;          /* largest |w_o| in the window, m           */
  double groove_closing_max;   /* largest groove closing at a beam end in
                                  the window, m (0 on BRS)                 */
  double groove_gap;           /* the run's H', m (0 on BRS)               */
  int travel_stop_contact;     /* 1: groove_closing_max > H': the design
                                  rested on its travel stop in the window  */
  double measure_s;            /* measurement window length, s             */
  double df;                   /* spectrum bin spacing, Hz                 */
  double last_change;          /* largest relative window change at the end*/
  int    last_change_metric;   /* which (steady.h order), -1 if none       */
  int    samples;              /* samples in the measurement window        */
  char linear_solver[96];      /* what ran, e.g. "dense, CVODE DQ Jacobian"*/
  /* where the wall time went (monotonic clock; sim.c's header) */
  double time_rhs_s;           /* right-hand sides outside the Jacobian, s */
  double time_jac_s;           /* Jacobian evaluations (their rhs incl.), s*/
  double time_linsol_s;        /* linear solver setups and solves, s       */
  double time_sample_s;        /* dense output and probes of the samples, s*/
  long jac_rhs_equiv;          /* Jacobian cost in full rhs evaluations    */
  int support;                 /* the run's support_kind, ring_flexure and */
  int ring_flexure, ges_coupling; /* ges_coupling (params.h): its model form */
  int ring_modes;              /* K used (ring_mode_count; 1 rigid ring)    */
  /* the FE-reduced support (ges.coupling fe; model_reduced_support):
   * boundary coordinates, interior modes, the lowest fixed-interface
   * mode (Hz) and the build's wall time (0 from the cache), s */
  int reduced_boundary, reduced_interior;
  double reduced_interface_Hz, reduced_build_s;
  long flexure_solves;         /* quasi-static ring: condensations, and    */
  long flexure_iterations;     /* their Newton iterations (0 otherwise)    */
  /* spatial model (model.dof = spatial; zero in the planar model) */
  double max_roller_tilt;      /* largest |beta_j| in the window, rad      */
  double max_roller_skew;      /* largest |psi_j| in the window, rad       */
  double max_roller_axial;     /* largest |x_a,j| in the window, m         */
  double flange_force_max;     /* largest roller end / rib force, N        */
  /* the accelerometer on the housing (a sensor section only; sensor.h):
   * the transmitted force through the housing's accelerance, same band and
   * reference as level_dB; has_sensor 0 and both NaN without one */
  int has_sensor;              /* the run's sensor_kind (0: none)          */
  double sensor_level_dB;      /* dB re 9.81e-3 m/s^2                      */
  double sensor_a_rms;         /* m/s^2                                    */
  int slices;                  /* slices of the distribution below         */
  double q_slices[GS_MAX_SLICES]; /* inner-race slice loads of the most
                                  loaded roller at the window's largest
                                  q_max (edge loading), N                  */
} sim_result;

/* solver.linear_solver values (params.h solver_params.linear_solver) */
#define SIM_LINSOL_DENSE 0     /* SUNLinSol_Dense on a SUNDenseMatrix      */
#define SIM_LINSOL_KLU 1       /* SUNLinSol_KLU (SuiteSparse) on a CSC
                                  SUNSparseMatrix of the model's pattern   */
#define SIM_LINSOL_ARROW 2     /* block-arrowhead Schur complement
                                  (linsol_arrow.h) on the same CSC matrix  */

/* Reported once per steady-state window and once after the measurement. */
typedef struct sim_progress {
  double t;                    /* simulated time, s                        */
  double t_cap;                /* simulated-time cap, s                    */
  int window;                  /* windows completed                        */
  int measuring;               /* 1 during / after the measurement window  */
  double a_rms;                /* a_rms of the last window, m/s^2          */
  double change;               /* its largest relative change (NaN first)  */
  double cage_speed_rpm;       /* mean cage speed of the last window       */
  long steps;                  /* CVODE steps so far                       */
  double wall_s;               /* wall time so far, s                      */
} sim_progress;

typedef struct sim_options {
  const char *out_dir;         /* write CSV/JSON files here, NULL = none   */
  volatile int *cancel;        /* set non-zero to stop (signals), or NULL  */
  /* Progress callback (nothing below the CLI prints: the CLI prints).
   * Called from the thread that runs sim_run. */
  void (*on_progress)(void *ctx, const sim_progress *p);
  void *progress_ctx;
  double max_memory_bytes;     /* refuse a run estimated above this (bytes;
                                  0: half the physical memory), sim_limits.h */
} sim_options;

/* Run one simulation.  Returns GS_OK when the run produced a result (steady
 * or not: see r->steady and r->reason); an error status only for problems
 * that are not results (bad parameters, out of memory, unwritable out_dir).
 * opt may be NULL. */
gs_status sim_run(const gs_params *p, const sim_options *opt, sim_result *r,
                  gs_error *err);

/* The result as JSON (new reference; NULL on allocation failure): the keys
 * of `gesopt simulate --json` (see cmd_simulate.c).  Values that are not
 * valid (run not steady, or NaN) are JSON null, never numbers. */
json_t *sim_result_json(const sim_result *r);

#endif
