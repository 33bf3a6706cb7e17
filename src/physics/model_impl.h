/*
 * model_impl.h - the inside of a model, shared by the right-hand side
 * (src/physics/model.c), its probe (model_probe.c), its energy
 * (model_energy.c) and its finite-difference Jacobian
 * (src/physics/model_jac.c).  Nothing else includes it.
 *
 * The invariant: model_create() fills every field once from the validated
 * parameters, and after that only the workspace block at the end changes
 * (ring coordinates and forces, the cos/sin k theta and modal-load scratch
 * of one roller, the scratch derivative vectors, the last inner ring
 * force) and, on the quasi-static ring (ring.flexure = quasi_static), the
 * flexure solver's state (qs: src/physics/qs_ring.h).  Under every other
 * form an evaluation depends on (t, y), the flags and the load scale
 * alone.  The quasi-static ring's evaluation does depend on the earlier
 * ones: its flexure solve starts from the tangent prediction of the last
 * solution, keeps a Cholesky factor across solves and stops at an update
 * below QSR_TOL, so the flexure it returns for a given y is the solution
 * to within that tolerance, and the bits of it (and of the derivatives)
 * depend on which states were evaluated before.  A run is still
 * reproducible to the bit (the same sequence of evaluations gives the same
 * bits), but the same state evaluated in another order (a Jacobian column,
 * a probe, a second simulation on the same model) can differ in the last
 * digits.  Two threads must not evaluate one model at the same time (each
 * simulation builds its own).
 *
 * The roller evaluation model_roller_eval() is the seam both files use: a
 * roller's derivatives depend on its own state and on the border states
 * (rings, cage) only, and it returns its loads on those bodies instead of
 * adding them, so the Jacobian can perturb one roller at a time.
 */
#ifndef GS_MODEL_IMPL_H
#define GS_MODEL_IMPL_H

#include "fe/fe_support.h"
#include "physics/contact.h"
#include "physics/ges.h"
#include "physics/model.h"
#include "physics/ring.h"
#include "physics/qs_ring.h"

/* A nonzero of the constant ring stiffness / damping matrices. */
typedef struct ring_entry {
  int i, j;         /* row, column in the ring coordinates               */
  double k;         /* stiffness, N/m                                    */
  double c;         /* damping, N s/m                                    */
} ring_entry;

struct model {
  gs_params p;                 /* private copy of the parameters          */
  model_layout L;
  unsigned flags;              /* MODEL_QUASISTATIC, ...                  */
  double load_scale;           /* multiplies F_r (static continuation)    */
  int Z, K, nm;                /* rollers, highest mode, K - 1 (GES)       */
  int ges;                     /* 1: outer ring states exist              */
  int sp;                      /* 1: spatial model (tilt and skew states) */
  int stride;                  /* states per roller: 5 or 11              */
  double mis;                  /* inner ring misalignment gamma_m, rad    */
  double cla, sla;             /* cos, sin of the load angle lambda       */
  int dimr;                    /* ring coordinates 2 + 2 nm + ni (GES)     */
  int ni;                      /* interior modes of the FE-reduced support
                                  (coordinates 2 + 2 nm .. dimr - 1, unit
                                  mass; fes)                              */
  /* geometry, m */
  double D, len, dm, R_ir, R_or, halfD;
  /* a roller's spin windage in its laminar branch (cage_windage_torque with
   * Re = rho |w| r^2 / mu <= 2e5): M = wind_lam w sqrt|w| for |w| <=
   * wind_wlam (rad/s); N m s^1.5 and rad/s */
  double wind_lam, wind_wlam;
  /* masses */
  model_masses mass;
  /* loads */
  double Fr_y, Fr_z;           /* radial load components, N              */
  double g_y, g_z;             /* gravity, m/s^2                          */
  double w_i;                  /* inner ring speed, rad/s                 */
  double unbalance;            /* m_u e_u, kg m                           */
  /* contacts */
  contact_line line;           /* roller-raceway slices (steel-steel)     */
  double Rx_i, Rx_o;           /* reduced radii for film and Hertz, m     */
  double Kp;                   /* roller-cage pocket stiffness             */
  double Kf;                   /* roller end / rib Hertz constant K_f,
                                  N/m^1.5 (spatial; flange.h)             */
  double hf, se2;              /* contact height h_f, half end clearance
                                  s_e/2, m                                */
  double bf;                   /* rib band half-width b_f (points at
                                  y = +-b_f on each end face), m          */
  double zeta_c, smooth;       /* film damping ratio, onset width m       */
  double cage_ri;              /* cage face inner radius (windage), m     */
  double cos_pocket[GS_MAX_ROLLERS], sin_pocket[GS_MAX_ROLLERS];
  /* ring and support */
  ring_modes ring;
  ges_beam beam;
  int nbeam;
  double beam_eps[GS_MAX_ARCS];
  double *ends_c;              /* cos k e at the 2n beam ends, [2n][nm]   */
  double *ends_s;              /* sin k e                                  */
  double ends_cos1[2 * GS_MAX_ARCS], ends_sin1[2 * GS_MAX_ARCS];
  ring_entry *kc;              /* nonzeros of the ring K and C matrices   */
  int nkc;
  double *kcd_k, *kcd_c;       /* kc as dense column-major dimr x dimr
                                  matrices (dropped entries 0) when it
                                  fills more than a quarter; else NULL    */
  double beta;                 /* stiffness-proportional beam damping, s  */
  /* ges.coupling fe: the reduced support (its stiffness replaces the
   * ring's bending and the beams; the diagonal of its mass gives the
   * translation and modal masses) */
  fe_support fes;
  /* rhs workspace */
  double *xr, *vr, *fr;        /* ring coordinates, rates, forces [dimr]  */
  double *ck, *sk;             /* cos k th, sin k th of one roller [nm]   */
  double *tab_c, *tab_s;       /* cos k th_j, sin k th_j of every roller [Z][nm] (model_eval) */
  double roll_c[GS_MAX_ROLLERS], roll_s[GS_MAX_ROLLERS]; /* cos, sin th_j of the last y */
  double *qm, *qm2;            /* modal loads of one roller [2 nm]        */
  double *ydot_ws;             /* a scratch derivative vector [n]         */
  int flex_ns;                 /* azimuths of the flexure maximum (probe) */
  double *flex_tab;            /* their cos/sin k theta [2 nm][flex_ns]   */
  double inner_force[2];       /* last total force on the inner ring, N   */
  double *jy, *jf0, *jf1;      /* Jacobian workspace [n]                  */
  /* quasi-static ring (RING_QUASI_STATIC): the flexure q = (a_2, b_2, ..,
   * a_K, b_K) is no state but the solution of K_ff q + K_ft x_t =
   * sum_j Q_j phi(theta_j) at every evaluation (model.c qs_flexure, solved
   * by src/physics/qs_ring.c) */
  int qsr;                     /* 1: quasi-static ring                    */
  int coupling;                /* ges_coupling                            */
  int nkff, nkft;              /* nonzeros of the flexure blocks K_ff and */
  int *kff_i, *kff_j, *kft_i, *kft_j; /* K_ft of the ring matrix (rows and */
  double *kff_v, *kft_v;       /* columns from 0 = a_2), N/m              */
  qsr qs;                      /* its solver (src/physics/qs_ring.h)       */
  double *qs_ft;               /* K_ft x_t [d], N                          */
  double *qs_tilt;             /* roller tilts [Z] (the spatial law)       */
  double *qs_ym;               /* q packed as mode states (rates 0) [4 nm] */
};

/* cos k th_j, sin k th_j (k = 2..nm+1) of Z angles by the Chebyshev
 * recurrence from (c1[j], s1[j]) = (cos th_j, sin th_j), into
 * oc[j ldj + (k-2) ldk], os[..]: the angles side by side, so that their
 * recurrences interleave instead of each waiting on its own chain (each
 * angle's operations are those of one alone: the same doubles whatever Z). */
static inline void trig_fill_many(int Z, const double *c1, const double *s1, int nm, double *oc,
                                  double *os, size_t ldj, size_t ldk)
{
  double cp[GS_MAX_ROLLERS], sp[GS_MAX_ROLLERS], cc[GS_MAX_ROLLERS], sc[GS_MAX_ROLLERS],
      two[GS_MAX_ROLLERS];
  for (int j = 0; j < Z; j++) {
    cp[j] = 1.0;
    sp[j] = 0.0;
    cc[j] = c1[j];
    sc[j] = s1[j];
    two[j] = 2.0 * c1[j];
  }
  for (int q = 0; q < nm; q++)
    for (int j = 0; j < Z; j++) {
      const double cn = two[j] * cc[j] - cp[j], sn = two[j] * sc[j] - sp[j];
      cp[j] = cc[j];
      sp[j] = sc[j];
      cc[j] = cn;
      sc[j] = sn;
      oc[(size_t)j * ldj + (size_t)q * ldk] = cn;
      os[(size_t)j * ldj + (size_t)q * ldk] = sn;
    }
}

/* One angle: cos k th, sin k th into c[k-2], s[k-2]. */
static inline void trig_fill(double c1, double s1, int nm, double *c, double *s)
{
  trig_fill_many(1, &c1, &s1, nm, c, s, 0, 1);
}

/* The states other than the rollers, as one roller sees them. */
typedef struct border {
  double ci_y, ci_z, vi_y, vi_z;   /* inner ring centre and velocity     */
  double co_y, co_z, vo_y, vo_z;   /* outer ring (0 on BRS)              */
  double cc_y, cc_z, vc_y, vc_z;   /* cage centre and velocity           */
  double thcd, cthc, sthc;         /* cage speed, cos/sin theta_c        */
  const double *xr, *vr;           /* ring coordinates and rates [dimr]  */
  const qsr *qsl;                  /* NULL, or the quasi-static ring's
                                      solution whose outer loads the rhs
                                      reuses (model_eval only)          */
  const double *c1, *s1;           /* NULL, or cos/sin theta_j of the
                                      rollers of y [Z] (model_eval only) */
  const double *tc, *ts;           /* NULL, or cos/sin k theta_j of the
                                      rollers of y [Z][nm] (trig_fill_many;
                                      the modal ring, model_eval only)   */
} border;

/* What one roller does: its derivatives and the loads it puts on the
 * other bodies. */
typedef struct roller_res {
  double yd[11];       /* r', r'', theta', theta'', omega' (spatial:
                          beta', beta'', psi', psi'', x_a', x_a'')    */
  double tilt_i, tilt_o; /* relative tilts tau_i, tau_o (spatial), rad */
  double fi[2];        /* force on the inner ring, N                   */
  double fo[2];        /* force on the outer ring translation, N       */
  double fc[3];        /* force (N) and torque (N m) on the cage       */
  double Fin, Fon;     /* normal forces, N                             */
  double del_i, del_o; /* approaches, m                                */
  double ubar_i, ubar_o; /* entrainment speeds, m/s                    */
  double pocket;       /* |pocket contact force|, N                    */
  double flange;       /* larger rib normal force of the two ends, N   */
} roller_res;

/* Fill the border states from y (the ring coordinates into m->xr, m->vr). */
void model_fill_border(model *m, const double *y, border *B);

/* model_fill_border, and on the quasi-static ring the flexure that goes
 * with y (into m->xr[2..], rates 0).  Returns 0, or 1 (recoverable) when
 * the condensation does not converge. */
int model_fill_border_flexure(model *m, const double *y, border *B);

/* Roller j with state yr[0..stride-1] against the border states B.  qm
 * (2 nm, written) receives its generalized loads on the outer ring modes.
 * ds (NULL or 4 values) is added to the raceway flexure seen by the
 * roller, (w, dw/dtheta, dw/dt, dv/dt) at theta_j: the roller depends on
 * the modes only through these four (used by model_jacobian).  Returns 1
 * when the roller has left the bearing, else 0. */
int model_roller_eval(model *m, int j, const double *yr, const border *B, roller_res *o,
                      double *qm, const double *ds);

/* Derivatives yd of the state y at time t; when pr is not NULL also the
 * report values.  Returns 0, or 1 for a non-finite state/result or a
 * roller outside the bearing. */
int model_eval(model *m, double t, const double *y, double *yd, model_probe *pr);

/* -- shared by model.c, model_probe.c and model_energy.c -------------- */

/* Sums over the slices of one tilted contact: slice approach
 * d_k = delta + tau x_k - c(x_k), q_k = f <d_k>^(10/9), f = K_l/N_s. */
typedef struct slice_sums {
  double Q;   /* sum q_k, N                                          */
  double M;   /* sum q_k x_k, N m (dQ/dtau)                           */
  double A;   /* sum dq_k/dd_k, N/m (dQ/ddelta)                       */
  double B;   /* sum dq_k/dd_k x_k, N (dM/ddelta = dQ/dtau)            */
  double C;   /* sum dq_k/dd_k x_k^2, N m (dM/dtau)                    */
} slice_sums;

/* The moment M is summed pairwise over mirrored slices (x_{N-1-k} = -x_k
 * exactly, contact_line_init; contact_odd_sum), so an untilted, aligned
 * contact gives M = 0 exactly, as the tractions' skew moment in
 * model.c's spatial_race: at zero misalignment no roller tilts or skews
 * and the spatial model reduces to the planar one (B, a difference of
 * two loads, is not 0 exactly there; it enters only the quasi-static
 * tilt balance's Hessian, whose step is 0 at g = 0 whatever its slope).
 * q (NULL or N_s values) gets the slice loads. */
static inline void slice_eval(const contact_line *c, double delta, double tau, slice_sums *o, double *q)
{
  /* The load, its approach derivative and the tilting moment come from the
   * exact per-slice integral of the contact law (contact.h), the same law as
   * the planar model, so a spatial roller at zero tilt carries exactly the
   * planar load.  The tilt derivatives B = dQ/dtau = dM/ddelta and
   * C = dM/dtau by central differences in tau (the law is C1 in tau; h x
   * stays below 1e-5 of a typical approach). */
  double A = 0.0, M = 0.0, Mp = 0.0, Mm = 0.0, dummy = 0.0;
  const double Q = contact_line_load_tilt(c, delta, tau, &A, &M, q);
  const double h = 1e-9;
  const double Qp = contact_line_load_tilt(c, delta, tau + h, &dummy, &Mp, NULL);
  const double Qm = contact_line_load_tilt(c, delta, tau - h, &dummy, &Mm, NULL);
  o->Q = Q;
  o->M = M;
  o->A = A;
  o->B = (Qp - Qm) / (2.0 * h);
  o->C = (Mp - Mm) / (2.0 * h);
}

/* The flexural mode states the ring functions read (ring.h packed layout,
 * stride 4): the integrated ones, or the quasi-static solution (rates 0)
 * left by the last qs_flexure. */
static inline const double *mode_state(const model *m, const double *y)
{
  return m->qsr ? m->qs_ym : y + m->L.modes;
}

/* The probe (model_probe.c), filled by model_eval when its pr is not NULL:
 * the maxima and counters reset before the roller loop; roller j's loads,
 * azimuth, angles and contacts (the approach and tilt of the most loaded
 * inner contact so far into *del_top, *tilt_top); the elastic slice loads
 * of the most loaded roller's inner contact. */
void model_probe_reset(const model *m, model_probe *pr);
void model_probe_roller(const model *m, model_probe *pr, int j, const double *y,
                        const roller_res *o, double *del_top, double *tilt_top);
void model_probe_slices(const model *m, model_probe *pr, double del_top, double tilt_top);

/* Sleeve displacement (u_r, u_t) at azimuth e from the GES ring state
 * (the quasi-static flexure: the last qs_flexure), as the coupling imposes
 * it on a beam end there (ges_coupling_end; u_r is the full radial
 * displacement in every coupling); model_probe.c, used by the energy. */
void model_sleeve_displacement(const model *m, const double *y, double e, double *ur,
                               double *ut);

#endif
