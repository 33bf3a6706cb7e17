/*
 * testfn.h - an analytic stand-in for the simulator and the static GES
 * model, with a known optimum, for the optimiser's tests and for the test
 * build of the program (build/gesopt_test, -DGS_TESTING), whose switch
 * GESOPT_TEST_OBJECTIVE=1 tests the commands end to end, e.g. under mpirun,
 * without the dynamic model.  Not in the release binary.  It goes through the
 * same code path as the real evaluators (par_point_fn, opt_static_fn).
 *
 * Level of a GES design at load F (N) and speed w (rad/s), dB:
 *   L = 70 + 0.05 (n - 23)^2 + ((H - 0.43 mm)/0.1 mm)^2
 *          + 0.5 ((H' - 0.9 mm)/0.4 mm)^2 + 0.3 ((alpha - 2.7 deg)/1 deg)^2
 *          + 10 log10(F / 1000 N) + 2 w / (1000 rad/s)
 *   unconstrained optimum n = 23, H = 0.43 mm, H' = 0.9 mm, alpha = 2.7 deg;
 * rigid support: L = 75 + 10 log10(F / 1000 N) + 2 w / (1000 rad/s).
 * Static model:
 *   k_radial  = 1e7 N/m (n/24) (H / 0.4 mm)^3
 *   deflection = F / k_radial
 *   stress    = 100 MPa (F / 1000 N) (24 / n) (0.4 mm / H)^2
 * so a stress limit S at F_max gives H >= 0.4 mm sqrt(100 MPa F_max 24 /
 * (1000 N n S)), which moves the optimum (e.g. S = 100 MPa, F_max = 1500 N:
 * H_c(n) = 2.4 mm / sqrt(n), best n = 24, H = 0.48990 mm).
 *
 * Fidelity (optional, off when the fields below are 0, so that the default
 * function ignores the fidelity): with N_s = model.slices and
 * W = steady.measure_revolutions of the parameter set a call gets,
 *   L_GES += fidelity_dB (6 / N_s) + window_dB (2 / W)   (both supports' GES
 *            level; the rigid level gets the same terms, so the difference
 *            to the rigid support does not depend on the fidelity)
 *   stress *= 1 + stress_fidelity (N_s - 6) / 10
 * so that a design on the stress boundary at 6 slices is refused at 16
 * (H_c grows by sqrt(1 + stress_fidelity)).  With log != NULL each point
 * call is recorded (testfn_call, in call order; calls beyond log_cap are
 * counted but not recorded).
 *
 * Support damping (optional, off when damping_dB is 0): under the ring
 * forms with flexural inertia (ring.flexure modal), with zeta =
 * ges.damping_ratio,
 *   L_GES += damping_dB (damping_ref / zeta - 1)
 * so that D = L_GES - L_rigid = D0 + damping_dB (damping_ref / zeta - 1)
 * has the known zero zeta* = damping_dB damping_ref / (damping_dB - D0)
 * (D0 < 0: the damping-free difference), the break-even damping of
 * optim/breakeven.h; the quasi-static forms keep D = D0 at every zeta.
 * The test build's commands take it from GESOPT_TEST_DAMPING_DB (with
 * damping_ref 0.04).
 */
#ifndef GS_TESTFN_H
#define GS_TESTFN_H

#include "optim/constraints.h"
#include "base/err.h"
#include "physics/params.h"
#include "solve/sim.h"

/* What one point call was asked for. */
typedef struct testfn_call {
  int support;             /* support_kind                                  */
  int n;                   /* design (p->ges)                               */
  double H, Hp, alpha;     /* m, m, rad                                     */
  double load, speed;      /* N, rad/s                                      */
  int slices;              /* the fidelity: model.slices,                   */
  double measure_revolutions, max_revolutions; /* steady.*                  */
} testfn_call;

typedef struct testfn_ctx {
  long calls;              /* point evaluations so far (atomic)             */
  double fidelity_dB;      /* level term fidelity_dB * 6 / slices (0: off)   */
  double window_dB;        /* level term window_dB * 2 / measure_rev (0: off)*/
  double stress_fidelity;  /* stress factor 1 + this (slices - 6) / 10      */
  testfn_call *log;        /* NULL, or room for log_cap records             */
  long log_cap;
  long cancel_after;       /* > 0: set *cancel after this many calls        */
  volatile int *cancel;
  double fail_Hp_above;    /* m, > 0: GES points with H' above are not steady */
  double fail_speed_above; /* rad/s: ... and speed above this (0: any)       */
  double damping_dB;       /* dB, the support-damping term above (0: off)    */
  double damping_ref;      /* its zeta at which the term is 0                */
} testfn_ctx;

gs_status testfn_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err);
gs_status testfn_static(void *ctx, const gs_params *p, double load, opt_static *s,
                          gs_error *err);

/* The analytic GES level (the formula above) for a design and point. */
double testfn_level(int n, double H, double Hp, double alpha, double load, double speed);

/* The support-damping term of ctx's GES level for a parameter set (0 when
 * off or under a quasi-static ring), dB. */
double testfn_damping_dB(const testfn_ctx *ctx, const gs_params *p);

/* The test objective's sensor (a config with a sensor: section): its
 * sensor_level_dB is the level plus 20 log10(TESTFN_SENSOR_SCALE_KG |a/F|)
 * with a/F the config's housing at the roller pass frequency Z f_c
 * (sensor.h; f_c the nominal cage frequency), dB.  0 without a sensor. */
#define TESTFN_SENSOR_SCALE_KG 0.1055
double testfn_sensor_dB(const gs_params *p);

/* The fidelity term of ctx's level for slices and measured revolutions
 * (0 when ctx's fidelity_dB and window_dB are 0). */
double testfn_fidelity_dB(const testfn_ctx *ctx, int slices, double measure_revolutions);

#endif
