/*
 * qs.h - quasi-static equilibrium of the bearing at an operating point
 * (rings, rollers with centrifugal force, outer ring flexure, support
 * deflection), rollers and cage at their no-slip speeds; in the spatial
 * model also each roller's tilt (moment balance of its slice loads).  It
 * is the answer of `gesopt static` and the initial state of every dynamic
 * run.
 *
 * Module qs (quasi-static): file name and the prefix of every symbol, as
 * the results already name it (qs_q_max_N, qs_loaded); a static_ prefix
 * would read as the C keyword.
 */
#ifndef GS_QS_H
#define GS_QS_H

#include "base/err.h"
#include "physics/model.h"
#include "physics/params.h"

typedef struct qs_result {
  int converged;               /* 1 when the convergence test passed        */
  int iterations;
  double residual;             /* final scaled residual norm                */
  double inner_disp[2];        /* inner ring (y, z), m                      */
  double outer_disp[2];        /* outer ring (y, z), m (0 on BRS)           */
  double modes_a[GS_MAX_MODES + 1]; /* a_k, b_k of the ring flexure, m      */
  double modes_b[GS_MAX_MODES + 1]; /* (index k; 0 and 1 unused)            */
  double roller_r[GS_MAX_ROLLERS];  /* roller centre radius, m              */
  double roller_theta[GS_MAX_ROLLERS]; /* roller azimuth, rad               */
  double q_inner[GS_MAX_ROLLERS];   /* N                                    */
  double q_outer[GS_MAX_ROLLERS];   /* N                                    */
  double q_max;                /* largest inner load, N                     */
  int loaded;                  /* rollers with inner load > 0               */
  double p_max;                /* Pa                                        */
  double film_min;             /* m                                         */
  double flexure_max;          /* m                                         */
  double ges_deflection;       /* m                                         */
  double beam_stress_max;      /* Pa                                        */
  double cage_speed;           /* kinematic cage speed, rad/s               */
  double f_vc;                 /* Z x cage frequency, Hz                    */
  /* spatial model (zero in the planar one, except the slice loads) */
  double roller_tilt[GS_MAX_ROLLERS]; /* beta_j, rad (model.h sign)      */
  double tilt_max;             /* largest |beta_j|, rad                     */
  int slice_roller;            /* roller with the largest inner load        */
  int slices;                  /* N_s                                       */
  double q_slices[GS_MAX_SLICES]; /* its inner-race slice loads, N        */
} qs_result;

/* Solve the equilibrium at p->operating on p->model.support.  GS_ESOLVER with
 * a reason when it does not converge (r->converged = 0). */
gs_status qs_solve(const gs_params *p, qs_result *r, gs_error *err);

/* The bearing's radial contact stiffness dF_r/d delta (N/m) at radial load
 * `load` (N) and inner ring speed `speed` (rad/s), the other settings of p:
 * a central finite difference of the quasi-static solution on the rigid
 * support (outer ring fixed, so delta is the bearing's own deflection, the
 * inner ring's displacement along the load), at F (1 +- 5e-3) (forward
 * difference from F when F < 5e-3 x 1 N).  It carries the centrifugal
 * loading of the rollers at that speed, the clearance and the crown.
 * Errors: those of qs_solve, GS_ESOLVER when a solve does not converge or
 * the displacement does not grow with the load. */
gs_status qs_bearing_stiffness(const gs_params *p, double load, double speed, double *k,
                               gs_error *err);

/* Write the dynamic initial state of model m from a converged result. */
gs_status qs_initial_state(const model *m, const qs_result *r, double *y,
                           gs_error *err);

#endif
