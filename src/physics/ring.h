/*
 * ring.h - the outer ring as a thin in-plane ring: rigid translation plus
 * inextensional flexural modes k = 2..K (shared/MODEL.md section 8), and
 * the ring on the n GES beams (section 9).
 *
 * Flexure (radial outward +, tangential along e_t(theta)):
 *
 *   w(theta) = sum_{k=2..K} a_k cos k theta + b_k sin k theta
 *   v(theta) = sum_{k=2..K} (-a_k sin k theta + b_k cos k theta) / k
 *
 * (inextensional: w + dv/dtheta = 0).  Modal equations, by virtual work of
 * loads (F_r outward, F_t along e_t) at azimuths theta:
 *
 *   M_k a_k'' + C_k a_k' + K_k a_k = sum (F_r cos k theta - F_t sin k theta / k)
 *   M_k b_k'' + C_k b_k' + K_k b_k = sum (F_r sin k theta + F_t cos k theta / k)
 *
 *   M_k = rho A pi R_m (1 + 1/k^2),  K_k = pi E I (k^2 - 1)^2 / R_m^3,
 *   C_k = 2 zeta sqrt(K_k M_k),
 *
 * so omega_k^2 = E I k^2 (k^2 - 1)^2 / (rho A R_m^4 (k^2 + 1)) (classical
 * in-plane ring frequencies) and two opposite pinching loads P shorten the
 * diameter by (pi/4 - 2/pi) P R_m^3 / EI.
 *
 * Section: width bearing.width, thickness h from the outer raceway radius
 * R_or = (d_m + D)/2 + P_d/4 to bearing.outside_diameter/2, plus
 * ges.sleeve_thickness when ring.sleeve_integrated; R_m = R_or + h/2.
 * A GES sleeve of thickness t_s always moves with the ring: its mass adds
 * to the rigid-body mass and (as mass per length at R_m) to the modal
 * masses, whether or not it adds to the section stiffness.
 *
 * Two layouts of the modal coordinates:
 *   - arrays indexed by k (length GS_MAX_MODES + 1, entries 0 and 1 unused):
 *     ring_modal_load, ring_radial, ring_tangential;
 *   - the model's packed state (model.h): for k = 2..K, at ym + 4 (k - 2):
 *     a_k, b_k [m], adot_k, bdot_k [m/s]: the *_state functions.  They use
 *     the Chebyshev recurrence for cos/sin k theta (one cos and one sin).
 */
#ifndef GS_RING_H
#define GS_RING_H

#include "base/err.h"
#include "physics/ges.h"
#include "physics/params.h"

#include <stddef.h>

typedef struct ring_modes {
  int K;                           /* highest mode; 1 = rigid ring         */
  double Rm;                       /* mean radius, m                       */
  double b;                        /* section width, m                     */
  double h;                        /* section thickness, m                 */
  double A;                        /* b h, m^2                             */
  double Isec;                     /* b h^3 / 12, m^4 (`I` clashes with
                                   * <complex.h>, which lapacke.h includes) */
  double E;                        /* Pa                                   */
  double rho;                      /* density of the ring, kg/m^3          */
  double mass_per_length;          /* incl. sleeve, kg/m (at R_m)          */
  double sleeve_mass;              /* GES sleeve share, kg                 */
  double mass;                     /* rigid-body moving mass, kg           */
  double zeta;                     /* modal damping ratio                  */
  double M[GS_MAX_MODES + 1];      /* modal mass, kg (index k)             */
  double Kk[GS_MAX_MODES + 1];     /* modal stiffness, N/m                 */
  double C[GS_MAX_MODES + 1];      /* modal damping, N s/m                 */
  double omega_free[GS_MAX_MODES + 1]; /* free ring frequency, rad/s       */
} ring_modes;

/* The ring flexure forms, one row per ring_flexure (params.h), in enum
 * order: the config name of ring.flexure and its meaning (the key's help
 * lists them).  The physics of each form is in model.c / src/physics/qs_ring.c
 * (the spread: params.h ges_form_kind). */
typedef struct ring_flexure_form {
  const char *name;  /* ring.flexure's spelling                            */
  const char *help;  /* what the form is, a few words ("" when the name says it) */
} ring_flexure_form;
extern const ring_flexure_form ring_flexures[RING_FLEXURE_COUNT];

/* The number K of ring modes the model uses (modes k = 2..K): 1 for a
 * rigid ring (ring.flexure = rigid, or ring.modes = 1), else ring.modes
 * raised to ceil(n/2) for the n = ges.arc_count beams, so that the
 * flexure resolves the support spacing (shared/MODEL.md section 8,
 * K >~ n/2).  At n = 32, K = 12 instead of 16 puts the level 0.27 dB
 * (6.6 SE) low (docs/model.md section 13).  Under ges.coupling fe it is
 * raised further to n + ceil(Z/2) (at most GS_MAX_MODES): the reduced
 * support couples harmonic k with k +- n, and the roller loads' own
 * harmonics reach Z/2 (docs/model.md "The FE-reduced support").  The model
 * and the stiffness command build their ring with it (ring_init_model). */
int ring_mode_count(const gs_params *p);

/* Ring properties from the parameters (bearing, ring, ges sections) with
 * exactly K = p->ring.modes (1 for ring.flexure = rigid): the ring
 * module's own contract, which its tests use below n/2.  GS_EINPUT for K
 * outside 1..GS_MAX_MODES, h <= 0, non-positive width, modulus or
 * density. */
gs_status ring_init(const gs_params *p, ring_modes *r, gs_error *err);

/* The ring of the model: ring_init with K = ring_mode_count(p). */
gs_status ring_init_model(const gs_params *p, ring_modes *r, gs_error *err);

/* Add to Qa[k], Qb[k] (k = 2..K, N) the generalized forces of a force with
 * radial (outward) component Fr and tangential (e_t) component Ft, N,
 * applied at azimuth theta (rad). */
void ring_modal_load(const ring_modes *r, double theta, double Fr, double Ft,
                     double *Qa, double *Qb);

/* w(theta), v(theta) (m) from a[k], b[k] indexed by k. */
double ring_radial(const ring_modes *r, const double *a, const double *b,
                   double theta);
double ring_tangential(const ring_modes *r, const double *a, const double *b,
                       double theta);

/* Packed-state variants (ym = y + layout.modes; stride 4 per mode). */
void ring_displacement_state(const ring_modes *r, const double *ym, double theta,
                             double *w, double *v);
double ring_radial_state(const ring_modes *r, const double *ym, double theta);
/* The largest |w| over ns equally spaced azimuths 2 pi i / ns, from a
 * table tab (2 (K - 1) ns doubles, by harmonic: cos k theta_i at
 * [2 (k - 2) ns + i], sin at [(2 (k - 2) + 1) ns + i]) filled once by ring_azimuth_table:
 * equal to the last bit to the largest |ring_radial_state| over the same
 * azimuths (the table holds the same cos/sin values, summed in the same
 * order). */
void ring_azimuth_table(const ring_modes *r, int ns, double *tab);
double ring_flexure_max_state(const ring_modes *r, const double *ym, int ns, const double *tab);
/* Add the generalized forces of (Fr, Ft) at theta to Q (packed as
 * Q[2(k-2)] for a_k, Q[2(k-2)+1] for b_k, N). */
void ring_modal_load_state(const ring_modes *r, double theta, double Fr,
                           double Ft, double *Q);
/* Packed modal derivatives: ydm[4(k-2)..] = adot, bdot,
 * (Qa - C adot - K a)/M, (Qb - C bdot - K b)/M with Q packed as above. */
void ring_modal_rhs(const ring_modes *r, const double *ym, const double *Q,
                    double *ydm);

/* Natural frequencies (Hz, ascending) of the ring on the beams: DOFs
 * (y_o, z_o, a_2, b_2, .., a_K, b_K), mass diag(m, m, M_2, M_2, ..),
 * stiffness diag(0, 0, K_2, K_2, ..) plus, for every beam p at eps_p, the
 * beam matrix b->K_rt acting on u_r = y cos e + z sin e + w(e),
 * u_t = -y sin e + z cos e + v(e).  freq_Hz needs room for
 * 2 + 2 (K - 1) values; *count receives how many.  GS_ENOMEM, GS_ESOLVER
 * (LAPACKE_dsygv failure). */
gs_status ring_supported_modes(const ring_modes *r, const ges_params *g,
                               const ges_beam *b, double *freq_Hz, int *count,
                               gs_error *err);

/* ring_supported_modes under the coupling `coupling` (ges_coupling), and,
 * when k_of is not NULL, each mode's wave number: the k whose coordinates
 * (the translation for k = 1, a_k and b_k for k >= 2) hold most of its
 * kinetic energy.  k_of needs room for 2 K values. */
gs_status ring_supported_modes_k(const ring_modes *r, const ges_params *g,
                                 const ges_beam *b, int coupling, double *freq_Hz,
                                 int *k_of, int *count, gs_error *err);

/* The wave number of a mode: the k = 1..K whose coordinate pair
 * (2 (k - 1), 2 (k - 1) + 1) holds most of its kinetic energy
 * m_i v_i^2 + m_{i+1} v_{i+1}^2 (the first k on a tie), with v[i * vs] the
 * mode's coordinate i and m[i * ms] that coordinate's mass.  The one
 * classification of the analytic supported modes (ring_supported_modes_k),
 * the reduced FE boundary (support_modes) and the reduced FE body
 * (fe_ges_reduce). */
int ring_mode_wave_number(const double *v, ptrdiff_t vs, const double *m, ptrdiff_t ms, int K);

#endif
