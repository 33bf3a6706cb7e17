/*
 * sim.h - the inner loop: one dynamic simulation of an operating point with
 * SUNDIALS CVODE (BDF, Newton) from the quasi-static state to steady state,
 * then a measurement window (shared/MODEL.md sections 11-12).
 *
 * Thread-safe: each run owns its SUNContext, so runs may go in parallel
 * threads.  The operating point and support are p->operating and
 * p->model.support.
 */
#ifndef GS_SIM_H
#define GS_SIM_H

#include "err.h"
#include "params.h"

#define SIM_PEAKS 5

typedef struct sim_result {
  int steady;                  /* 1 only when the level below is valid     */
  gs_status status;            /* GS_OK, GS_ENOTSTEADY, GS_ESOLVER, ...    */
  char reason[256];            /* why not steady / why it failed           */
  double level_dB;             /* inner ring acceleration level (seed eq 7)*/
  double a_rms;                /* m/s^2                                    */
  double housing_level_dB;     /* outer ring / housing level               */
  double cage_speed_rpm;
  double cage_slip;            /* fraction                                 */
  double f_vc;                 /* Z x simulated cage frequency, Hz         */
  double peaks[SIM_PEAKS];     /* spectrum amplitude at k f_vc, m/s^2      */
  double mean_q_max;           /* N                                        */
  double loaded_mean;
  double p_max;                /* Pa                                       */
  double film_min;             /* m                                        */
  double ges_deflection;       /* mean outer ring displacement, m          */
  double beam_stress_max;      /* Pa                                       */
  double simulated_s;
  double wall_s;
  int windows;                 /* steady-state windows integrated          */
  long steps, rhs_evals, jac_evals, lin_setups, lin_solves;
  long nonlin_iters, nonlin_fails, err_test_fails;
} sim_result;

typedef struct sim_options {
  const char *out_dir;         /* write CSV/JSON files here, NULL = none   */
  int progress;                /* 1: progress lines on stderr (the CLI
                                  sets this only when stderr is a tty)     */
  volatile int *cancel;        /* set non-zero to stop (signals), or NULL  */
} sim_options;

/* Run one simulation.  Returns GS_OK when the run produced a result (steady
 * or not: see r->steady and r->reason); an error status only for problems
 * that are not results (bad parameters, out of memory, unwritable out_dir).
 * opt may be NULL. */
gs_status sim_run(const gs_params *p, const sim_options *opt, sim_result *r,
                  gs_error *err);

#endif
