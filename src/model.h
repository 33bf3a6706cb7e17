/*
 * model.h - planar dynamics of a cylindrical roller bearing on a rigid (BRS)
 * or groove elastic (GES/BES) support with a flexible outer ring
 * (shared/MODEL.md sections 2-10; docs/model.md for the equations as
 * implemented).
 *
 * A model is built once per simulation from validated gs_params (the
 * operating point and support kind are taken from p->operating and
 * p->model.support).  model_rhs() is a pure function of (t, y) and the
 * parameters: no allocation, no I/O.  It follows the SUNDIALS callback
 * contract: 0 success, > 0 recoverable (non-finite state: the integrator cuts
 * its step), < 0 fatal.
 *
 * State layout (SI):
 *   roller j, j = 0..Z-1, at roller0 + 5 j:
 *       r_j [m], rdot_j [m/s], theta_j [rad], thetadot_j [rad/s],
 *       omega_j [rad/s]  (absolute spin about +X; negative at no slip)
 *   cage at cage:   y_c, z_c [m], ydot_c, zdot_c [m/s], theta_c [rad],
 *                   thetadot_c [rad/s]
 *   inner ring at inner: y_i, z_i [m], ydot_i, zdot_i [m/s]
 *   outer ring at outer (GES support only; count 0 on the rigid support):
 *       y_o, z_o, ydot_o, zdot_o, then for k = 2..K:
 *       a_k, b_k [m], adot_k, bdot_k [m/s]  at modes + 4 (k - 2)
 */
#ifndef GS_MODEL_H
#define GS_MODEL_H

#include "err.h"
#include "params.h"

typedef struct model model;

typedef struct model_layout {
  int n;             /* total number of states                           */
  int rollers;       /* Z                                                */
  int roller0;       /* first roller state; roller j at roller0 + 5 j     */
  int cage;          /* first cage state                                 */
  int inner;         /* first inner ring state                           */
  int outer;         /* first outer ring state, -1 on the rigid support  */
  int modes;         /* first flexural mode state, -1 if none            */
  int nmodes;        /* number of flexural modes (K - 1), 0 if none       */
} model_layout;

/* What one state looks like, for outputs (computed, not integrated). */
typedef struct model_probe {
  double inner_acc[2];        /* inner ring acceleration (y, z), m/s^2     */
  double outer_acc[2];        /* outer ring acceleration, m/s^2 (0 on BRS) */
  double inner_pos[2];        /* m                                         */
  double outer_pos[2];        /* m                                         */
  double cage_pos[2];         /* cage centre (y, z), m                     */
  double cage_speed;          /* thetadot_c, rad/s                         */
  double q_inner[GS_MAX_ROLLERS];  /* inner contact load of roller j, N     */
  double q_outer[GS_MAX_ROLLERS];  /* outer contact load, N                 */
  double roller_azimuth[GS_MAX_ROLLERS]; /* theta_j wrapped to [0, 2 pi)    */
  double q_max;               /* largest inner-race load, N                */
  int loaded;                 /* rollers with an inner load > 0            */
  double p_max;               /* largest Hertz peak pressure, Pa           */
  double film_min;            /* smallest Dowson-Higginson h_min, m        */
  double ges_deflection;      /* outer ring centre displacement, m         */
  double beam_stress_max;     /* largest beam stress from deflection, Pa   */
  double flexure_max;         /* largest |w_o| of the ring flexure, m      */
  double pocket_force_max;    /* largest roller-cage force, N              */
} model_probe;

/* Build the model and its workspace.  Returns GS_EINPUT for parameters the
 * model cannot use (with the reason), GS_ENOMEM. */
gs_status model_create(const gs_params *p, model **out, gs_error *err);

/* Destroying NULL is a no-op. */
void model_destroy(model *m);

const model_layout *model_get_layout(const model *m);
const gs_params *model_get_params(const model *m);

/* dy/dt = f(t, y).  0 ok, > 0 recoverable, < 0 fatal. */
int model_rhs(model *m, double t, const double *y, double *ydot);

/* Loads, accelerations and report quantities at a state. */
void model_probe_state(model *m, double t, const double *y, model_probe *out);

#endif
