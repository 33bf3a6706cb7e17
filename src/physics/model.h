/*
 * model.h - planar or spatial dynamics of a cylindrical roller bearing on a
 * rigid (BRS) or groove elastic (GES/BES) support with a flexible outer ring
 * (shared/MODEL.md sections 2-10; docs/model.md for the equations as
 * implemented, section 12 for the spatial model).
 *
 * A model is built once per simulation from validated gs_params (the
 * operating point and support kind are taken from p->operating and
 * p->model.support).  model_rhs() does no allocation and no I/O.  Under
 * every ring form but the quasi-static one it is a function of (t, y), the
 * flags and the parameters alone; on the quasi-static ring (ring.flexure =
 * quasi_static) it also depends on the evaluation history: the flexure
 * solve is warm-started from the last solution (physics/qs_ring.h), so the
 * same state evaluated after other states can differ in its last digits,
 * while the same sequence of evaluations gives the same bits (the contract
 * stated in model_impl.h).  One model is evaluated by one thread at a time.
 * It follows the SUNDIALS callback contract: 0 success, > 0 recoverable
 * (non-finite state: the integrator cuts its step), < 0 fatal.
 *
 * State layout (SI):
 *   roller j, j = 0..Z-1, at roller0 + roller_stride j (stride 5 planar,
 *   11 spatial: one contiguous block per roller):
 *       r_j [m], rdot_j [m/s], theta_j [rad], thetadot_j [rad/s],
 *       omega_j [rad/s]  (absolute spin about +X; negative at no slip)
 *       spatial only, then: beta_j [rad], betadot_j [rad/s] (tilt about
 *       e_t: slice k at axial x_k sits x_k beta further out), psi_j [rad],
 *       psidot_j [rad/s] (skew about -e_r: slice k sits x_k psi ahead
 *       along e_t), x_a_j [m], xdot_a_j [m/s] (axial position of the
 *       roller centre along +X; the ends meet the outer ring ribs at
 *       +-s_e/2, src/physics/flange.h)
 *   cage at cage:   y_c, z_c [m], ydot_c, zdot_c [m/s], theta_c [rad],
 *                   thetadot_c [rad/s]
 *   inner ring at inner: y_i, z_i [m], ydot_i, zdot_i [m/s]
 *   outer ring at outer (GES support only; count 0 on the rigid support):
 *       y_o, z_o, ydot_o, zdot_o, then for k = 2..K:
 *       a_k, b_k [m], adot_k, bdot_k [m/s]  at modes + 4 (k - 2)
 */
#ifndef GS_MODEL_H
#define GS_MODEL_H

#include "base/err.h"
#include "physics/params.h"

typedef struct model model;

typedef struct model_layout {
  int n;             /* total number of states                           */
  int rollers;       /* Z                                                */
  int roller0;       /* first roller state; roller j at roller0 +
                        roller_stride j                                  */
  int cage;          /* first cage state                                 */
  int inner;         /* first inner ring state                           */
  int outer;         /* first outer ring state, -1 on the rigid support  */
  int modes;         /* first flexural mode state, -1 if none            */
  int nmodes;        /* number of flexural modes (K - 1), 0 if none       */
  int interior;      /* first interior mode state of the FE-reduced
                        support (ges.coupling fe, modal ring), -1 if none;
                        mode i: its coordinate at interior + 2 i, its
                        rate at interior + 2 i + 1                       */
  int ninterior;     /* number of interior modes, 0 if none             */
  int roller_stride; /* states per roller: 5 planar, 11 spatial           */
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
  double groove_closing_max;  /* largest groove closing at a beam end, m
                                 (the travel stop bears beyond H'; 0 BRS)  */
  double beam_stress_max;     /* largest beam stress from deflection, Pa   */
  double flexure_max;         /* largest |w_o| of the ring flexure, m      */
  double pocket_force_max;    /* largest roller-cage force, N              */
  /* spatial model (zero / the planar slice loads in the planar model) */
  double max_roller_tilt;     /* largest |beta_j|, rad                     */
  double max_roller_skew;     /* largest |psi_j|, rad                      */
  int slice_roller;           /* roller with the largest inner load        */
  int slices;                 /* N_s                                       */
  double q_slices[GS_MAX_SLICES]; /* its inner-race slice loads q_k, N,
                                 slice k at x_k = -l/2 + (k + 1/2) l/N_s   */
  double max_roller_axial;    /* largest |x_a,j|, m (spatial; else 0)      */
  double flange_force_max;    /* largest roller end / rib normal force, N  */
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

/* ---- masses, evaluation modes, ring forces, quasi-static balances, energy ---- */

/* Masses the model uses (from geometry unless given in the parameters). */
typedef struct model_masses {
  double roller;              /* m_b = rho pi D^2 l / 4, kg                */
  double roller_inertia;      /* J_b = m_b D^2 / 8, kg m^2                 */
  double inner;               /* inner ring (bore..R_ir annulus or given)
                                 plus the shaft share, kg                  */
  double outer;               /* outer ring + sleeve (ring.h), kg; 0 BRS   */
  double cage;                /* kg                                        */
  double cage_inertia;        /* kg m^2                                    */
  double modal[GS_MAX_MODES + 1]; /* M_k of the flexural modes, kg (index k)*/
  double roller_inertia_diametral; /* J_d = m_b (D^2/16 + l^2/12), kg m^2 */
} model_masses;

void model_get_masses(const model *m, model_masses *out);

/* Evaluation modes (model_set_flags).  MODEL_QUASISTATIC keeps only the
 * elastic normal roller contacts, the beams, the travel stop, gravity and
 * the radial load: no contact damping, traction, pocket, land, drag,
 * windage or unbalance.  It is what src/solve/qs.c balances; the cage
 * derivatives are then zero. */
#define MODEL_QUASISTATIC 1u
void model_set_flags(model *m, unsigned flags);
unsigned model_get_flags(const model *m);

/* Scale the radial load F_r by s (load continuation of the static solver;
 * default 1). */
void model_set_load_scale(model *m, double s);

/* The ring flexure at the state y: a[k], b[k] (m, k = 2..K, the rest 0):
 * the mode states of the modal ring, the static condensation on the outer
 * contact loads at y of the quasi-static ring (RING_QUASI_STATIC), zero on
 * a rigid ring or the rigid support.  Returns 0, or 1 when the
 * condensation does not converge. */
int model_flexure(model *m, const double *y, double *a, double *b);

/* Start the quasi-static ring's next condensation from a[k], b[k] (e.g.
 * the static solution); no effect on the other forms. */
void model_seed_flexure(model *m, const double *a, const double *b);

/* Condensations of the quasi-static ring so far and their Newton
 * iterations (0 on the other forms). */
void model_flexure_counters(const model *m, long *solves, long *iterations);

/* on = 1: the quasi-static ring's condensation is solved to rounding in
 * every later evaluation (qsr_solve's exact mode, qs_ring.h), 0: to its
 * ordinary tolerance.  For difference quotients of the right-hand side
 * (the dense baseline's CVODE DQ Jacobian); no effect on the other forms. */
void model_set_exact_flexure(model *m, int on);

/* Generalized forces on the rings at the state y (what model_rhs divides by
 * the masses), N: f[0..1] inner ring (y, z); on the GES support f[2..3]
 * outer ring (y, z) and f[4 + 2 (k-2)], f[5 + 2 (k-2)] the modal forces of
 * a_k, b_k.  f needs 2 + 2 + 2 (K - 1) entries (2 on BRS).  Returns as
 * model_rhs. */
int model_ring_forces(model *m, double t, const double *y, double *f);

/* Radial force on roller j from its two elastic normal contacts and gravity
 * (N, outward +), without the inertial term m_b r thetadot^2; *dfdr (may be
 * NULL) gets its derivative in r_j (N/m).  For the quasi-static balance
 * F + m_b r thetadot^2 = 0. */
double model_roller_radial_force(model *m, const double *y, int j, double *dfdr);

/* Spatial model: the quasi-static balance of roller j in r_j and beta_j
 * (at its current x_a, normally 0; the elastic rib contacts included).
 * g[0] = radial force as model_roller_radial_force (tilt and misalignment
 * included, N), g[1] = tilt moment (N m): the slice moments of the inner
 * and outer race plus the inertial stiffness (J_d thetadot^2 - J_x omega
 * thetadot) beta_j at the current thetadot_j, omega_j (so g[1] = J_d
 * betaddot at rest in the tilt).  H (may be NULL) gets [dg0/dr, dg0/dbeta;
 * dg1/dr, dg1/dbeta] (symmetric: the Hessian of the contact potential plus
 * the diagonal inertial term).  Planar model: g[1] = 0 and H[.][1] = 0. */
void model_roller_tilt_balance(model *m, const double *y, int j, double g[2], double H[2][2]);

/* Mechanical energy at y (J): kinetic (rollers incl. spin, cage, rings,
 * modes) and potential (slice contacts, pocket contacts, land contact,
 * beams, ring flexure, travel stop, minus the work potential of F_r and
 * gravity).  Conserved by model_rhs when damping, traction, friction,
 * drag, windage, the land film, the Martin force and unbalance are off.
 * Spatial model: plus (J_d/2)(betadot^2 + psidot^2) + m_b xdot_a^2/2, the
 * rib corner contact potentials (2/5)(K_f/2) <d>^(5/2) (flange.h) and the rotating-frame
 * potential -(J_d thetadot^2 - J_x omega thetadot)(beta^2 + psi^2)/2 at
 * the current speeds (exact while thetadot_j, omega_j stay constant,
 * second order in the angles otherwise; docs/model.md section 12). */
void model_energy(model *m, const double *y, double *kinetic, double *potential);

/* The Jacobian of model_rhs: src/physics/model_jac.h. */

/* The FE-reduced support's interior (ges.coupling fe under the modal
 * ring): fixed-interface modes below ges.fe_interior_cutoff times the top
 * of the level's band (steady.band_high_Hz, else half the sample rate), at
 * most FE_INTERIOR_MAX of them (docs/model.md "The FE-reduced support").
 * support_interior_cutoff (physics/support.h) gives that frequency, Hz. */
#define FE_INTERIOR_MAX 96

/* Set the interior states of y to their static values for the boundary
 * states y holds (the interior at rest in its own modes: qt = Mib x_b and
 * its rate Mib x_b'); nothing without interior modes. */
void model_interior_static(const model *m, double *y);

/* The FE-reduced support of m (ges.coupling fe): its boundary
 * coordinates, interior modes, lowest fixed-interface mode (Hz) and build
 * time (s, 0 when it came from the cache); 0, 0, NAN, 0 under every other
 * coupling. */
void model_reduced_support(const model *m, int *boundary, int *interior, double *interface_Hz,
                           double *build_s);

#endif
