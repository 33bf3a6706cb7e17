/*
 * ges.h - groove elastic support (GES): stiffness, internal forces and
 * stress of one curved beam, the assembled support of n beams, and the
 * travel stop (shared/MODEL.md section 9).
 *
 * Geometry.  A cylinder of bore D_i (sitting on the outer ring) and outside
 * diameter D_o, width b, carries n equal arc beams of radial thickness H at
 * the mean radius
 *
 *     R = D_i/2 + t_s + H' + H/2,
 *
 * separated from the sleeve (inside) and from the body (outside) by grooves
 * of radial gap H'.  Consecutive beams are joined by rigid transition zones
 * of angle alpha, so the free span of one beam is phi = 2 pi / n - alpha.
 *
 * Convention (beam p, p = 0..n-1).  End B_p sits on the sleeve (moves with
 * the outer ring) at azimuth eps_p = eps_1 + 2 pi p / n, eps_1 =
 * ges.first_azimuth.  The beam runs counter-clockwise (towards +theta) over
 * the span phi to end A_p at eps_p + phi, which sits on the body (fixed).
 * The bisector of beam p is at azimuth eps_p + phi/2.  Local beam frame:
 * x along the chord from B to A (= e_t(eps_p + phi/2)), y along the
 * bisector (= e_r(eps_p + phi/2)), arc angle psi from the bisector, B at
 * psi = -phi/2, A at psi = +phi/2.
 *
 * Stiffness.  B translates by u without rotation (the ring does not turn);
 * the elastic-centre method with bending, axial and shear flexibility
 * (mu = ges.shear_coefficient, G = E / (2 (1 + nu)), A_s = b H,
 * I = b H^3 / 12) gives, at the elastic centre y_s = 2 R sin(phi/2) / phi,
 *
 *   d11 = R phi / EI
 *   d22 = (R^3/EI)[phi/2 + sin(phi)/2 - 4 sin^2(phi/2)/phi]
 *         + (R/EA)(phi + sin phi)/2 + (mu R/GA)(phi - sin phi)/2
 *   d33 = (R^3/EI)(phi - sin phi)/2 + (R/EA)(phi - sin phi)/2
 *         + (mu R/GA)(phi + sin phi)/2
 *
 * k_chord = 1/d22 (along x), k_bisector = 1/d33 (along y), uncoupled in
 * those axes.  The redundants X2 = u_x/d22, X3 = u_y/d33 are the force the
 * sleeve applies to the beam (at the elastic centre, through a rigid arm
 * from B); the beam pushes the sleeve (the ring) with -K u.
 *
 * Sign of forces: every stiffness matrix K here gives the force ON THE RING
 * as F = -K u, u the displacement of the sleeve at B relative to the body.
 *
 * Travel stop.  Going outward at any azimuth one crosses sleeve, groove,
 * beam, groove, body; the two groove closings add up to the radial
 * displacement of the sleeve relative to the body.  At the beam ends one
 * groove takes all of it (over B the outer groove between the sleeve-borne
 * end and the body; under A the inner groove between the sleeve and the
 * body-borne end), so the largest closing of a groove is the outward radial
 * sleeve displacement u_r (rigid translation plus ring flexure) at the
 * azimuths eps_p (B_p) and eps_p + phi (A_p).  Inward motion opens those
 * grooves.  Contact (the stop) when the closing exceeds H': see
 * ges_stop_force().
 */
#ifndef GS_GES_H
#define GS_GES_H

#include "base/err.h"
#include "physics/params.h"

/* Stations along a beam where the internal forces are evaluated. */
#define GES_SAMPLES 181

typedef struct ges_beam {
  int n;               /* number of beams                                  */
  double R;            /* mean radius of the beam, m                       */
  double phi;          /* free span, rad                                   */
  double ys;           /* elastic centre from the arc centre, m            */
  double EI;           /* bending stiffness, N m^2                         */
  double EA;           /* axial stiffness, N                               */
  double GAs;          /* shear stiffness G A_s / mu (effective), N        */
  double A;            /* section area b H, m^2                            */
  double Isec;         /* second moment b H^3 / 12, m^4 (not `I`: that is
                        * a macro of <complex.h>, pulled in by lapacke.h) */
  double H;            /* beam thickness, m                                */
  double d11;          /* rotation flexibility, 1/(N m)                    */
  double d22;          /* chord flexibility, m/N                           */
  double d33;          /* bisector flexibility, m/N                        */
  double k_chord;      /* 1/d22, N/m                                       */
  double k_bisector;   /* 1/d33, N/m                                       */
  /* Translation stiffness at end B in B's radial/tangential frame
   * (e_r(eps_p), e_t(eps_p)), N/m; force ON the ring = -K_rt u.
   * With c = cos(phi/2), s = sin(phi/2):
   *   K_rr = k_chord s^2 + k_bisector c^2
   *   K_rt = K_tr = (k_bisector - k_chord) s c
   *   K_tt = k_chord c^2 + k_bisector s^2                                 */
  double K_rt[2][2];
  double chalf, shalf; /* cos(phi/2), sin(phi/2): the chord and bisector  */
  /* cos and sin of the GES_SAMPLES stations psi_i in [-phi/2, phi/2] where
   * ges_beam_internal scans the internal forces (built once by
   * ges_beam_init: the scan runs at every output sample of a simulation) */
  double cpsi[GES_SAMPLES];
  double spsi[GES_SAMPLES];
} ges_beam;

/* Beam properties from the GES parameters.  GS_EINPUT (with the reason)
 * for n < 1, phi = 2 pi/n - alpha <= 0, H, H', b, E <= 0, nu outside
 * (-1, 0.5), a negative shear coefficient or sleeve thickness. */
gs_status ges_beam_init(const ges_params *g, ges_beam *b, gs_error *err);

/* Azimuth of end B_p, rad: eps_1 + 2 pi p / n, p = 0..n-1. */
double ges_beam_azimuth(const ges_params *g, int p);

/* The beam stiffness K_rt of b rotated to the global Y-Z frame for a beam
 * whose end B is at azimuth eps_p (rad): K = Q K_rt Q^T, Q = [e_r e_t].
 * Force on the ring = -K u, N/m. */
void ges_beam_stiffness_global(const ges_beam *b, double eps_p, double K[2][2]);

/* Largest internal forces and stress along one beam. */
typedef struct ges_forces {
  double N_max;        /* largest |N| (axial), N                           */
  double M_max;        /* largest |M| (bending), N m                       */
  double Q_max;        /* largest |Q| (shear), N                           */
  double stress_max;   /* largest |N|/A + |M| (H/2)/I, Pa                  */
  double theta_at_max; /* arc angle of the stress maximum from end B, rad  */
  double M_B;          /* bending moment at end B (sign as in ges.c), N m  */
  double M_A;          /* bending moment at end A, N m                     */
} ges_forces;

/* Internal forces along the beam for a translation (u_r, u_t) (m) of end B
 * in B's radial/tangential frame.  Sampled at 181 points over the span
 * (ends included).  out->stress_max is the combined stress of MODEL.md
 * section 9 (no dynamic factor).  g is not read (the beam carries all it
 * needs); it may be NULL. */
void ges_beam_internal(const ges_beam *b, const ges_params *g, double u_r,
                       double u_t, ges_forces *out);

/* out->stress_max of ges_beam_internal alone (Pa), the same stations and
 * the same arithmetic (equal to the last bit), without the other maxima:
 * a branch-free scan for the outputs that need only the stress (the
 * simulation's probe, at every output sample). */
double ges_beam_stress_max(const ges_beam *b, double u_r, double u_t);

/* An upper bound of ges_beam_stress_max(b, u_r, u_t), Pa: each term of the
 * station stress |N|/A + |M| (H/2)/I at its largest over the span
 * (cos psi in [cos(phi/2), 1], |sin psi| <= sin(phi/2), the stations' own
 * cos/sin), plus 1e-9 relative for rounding.  A scan for the largest
 * stress over many beams skips a beam whose bound does not exceed the
 * maximum so far: the same maximum, to the last bit, for a fraction of the
 * stations (the probe's scan over the n beams). */
double ges_beam_stress_bound(const ges_beam *b, double u_r, double u_t);

/* Closed-form isotropic stiffness of n >= 3 beams on a rigid ring,
 * (n/2)(k_chord + k_bisector), N/m. */
double ges_radial_stiffness_closed(const ges_beam *b, int n);

/* Couplings (params.h ges_coupling; docs/model.md "Model forms").  The
 * ring coordinates are its translation (y, z) and its flexure; one beam's
 * force on the ring is -K [u_r, u_t] at B in B's radial/tangential frame,
 * with a K that depends on which coordinates the row and the column
 * belong to:
 *   beam:   K_rt everywhere (section 9);
 *   radial: [[K_rr, 0], [0, 0]] everywhere (the radial spring of MODEL.md
 *           section 17, K_rr = k_chord sin^2(phi/2) + k_bisector cos^2(phi/2));
 *   seed:   K_rt in the translation-translation block, the radial spring in
 *           every block that involves the flexure.
 * Each coupling is one row of ges_couplings[] (in enum order); the model,
 * the config schema (ges.coupling), the help and the model-form spread
 * iterate the table. */
typedef struct ges_coupling_form {
  const char *name; /* ges.coupling's spelling                              */
  const char *help; /* what the beams do, a few words (the key's help)      */
  /* K for the translation block (flex = 0) or the flexure blocks (flex = 1) */
  void (*stiffness)(const ges_beam *b, int flex, double K[2][2]);
  /* the end-B displacement (u_r, u_t) the coupling imposes on a beam, for the
   * stress, from the ring's translation part (urt, utt) and flexure part
   * (w, v) at B; the groove closing always sees urt + w */
  void (*end)(double urt, double utt, double w, double v, double *ur, double *ut);
  /* one beam's translation matrix on a rigid ring at azimuth e, Y-Z, N/m */
  void (*support)(const ges_beam *b, double e, double K[2][2]);
  /* radial stiffness of n >= 3 beams on a rigid ring, N/m */
  double (*radial_stiffness)(const ges_beam *b, int n);
  /* energy term of the beams (model_energy): 1 their own quadratic form
   * (1/2) u^T K_rt u at B plus the ring's own bending; 0 (1/2) x^T K x of
   * the assembled ring matrix */
  int own_energy;
  /* 1: the support is the FE reduction (fe_support.h), which replaces the
   * ring's own bending and the beams in the model; the analytic members
   * above are then the beam coupling's and serve only what needs a beam
   * model (the static start guess, the beam-end stress of the probe) */
  int reduced;
} ges_coupling_form;
extern const ges_coupling_form ges_couplings[GES_COUPLING_COUNT];

/* ges_couplings[coupling].stiffness: K of the translation block (flex = 0)
 * or of the flexure blocks (flex = 1). */
void ges_coupling_K(const ges_beam *b, int coupling, int flex, double K[2][2]);

/* ges_couplings[coupling].end: beam (urt + w, utt + v); radial (urt + w, 0);
 * seed (urt + w, utt). */
void ges_coupling_end(int coupling, double urt, double utt, double w, double v, double *ur,
                      double *ut);

/* Radial stiffness of the support of g->arc_count >= 3 beams on a rigid
 * ring under g->coupling, N/m: (n/2)(k_chord + k_bisector) for beam and
 * seed, (n/2) K_rr for radial. */
double ges_support_radial_stiffness(const ges_params *g, const ges_beam *b);

/* Sum of the n rotated beam matrices (rigid ring), Y-Z frame, N/m, under
 * g->coupling (the translation block of ges_coupling_K). */
void ges_support_stiffness(const ges_params *g, const ges_beam *b, double K[2][2]);

/* Quasi-static rigid ring on the n beams under a radial load. */
typedef struct ges_static {
  double k_radial;       /* ges_support_radial_stiffness, N/m             */
  double u[2];           /* ring displacement (Y, Z), m                    */
  double deflection;     /* |u|, m                                         */
  double stress_max;     /* largest beam stress over all beams, Pa         */
  int beam_at_max;       /* beam index p of stress_max                     */
  double travel_margin;  /* 1 - deflection / H'                            */
  double closing_max;    /* largest groove closing (ends of all beams), m  */
} ges_static;

/* Rigid ring on the n beams loaded by Fr (N) in the direction load_angle
 * (rad from +Y): the ring deflects by u = K^-1 F with K the summed matrix;
 * stress is the largest over the beams.  GS_EINPUT for bad geometry. */
gs_status ges_static_load(const ges_params *g, double Fr, double load_angle,
                          ges_static *out, gs_error *err);

/* Groove closing (m) for an outward radial sleeve displacement w_r (m)
 * relative to the body at one azimuth (rigid translation plus flexure,
 * u_r = y cos e + z sin e + w(e)): max(w_r, 0).  Evaluate it at the beam
 * ends eps_p and eps_p + phi. */
double ges_groove_closing(double w_r);

/* Travel-stop contact force magnitude (N, >= 0) for a groove closing c (m):
 * stop_stiffness (c - H') when c > H', else 0.  The force acts on the ring
 * at that azimuth along -e_r (it pushes the sleeve back inwards).
 * *dF_dc (may be NULL) receives the slope, N/m.  The force is continuous
 * (linear penalty; the slope jumps at contact). */
double ges_stop_force(const ges_params *g, double closing, double *dF_dc);

#endif
