/*
 * rotor.h - whirl frequencies and critical speeds of a rigid rotor on two
 * isotropic supports, one of them the GES bearing (docs/model.md "Rotor
 * critical speeds").
 *
 * Model.  A rigid rotor of mass m, transverse inertia I_d about its centre
 * of mass and polar inertia I_p spins at Omega about +z.  Coordinates: the
 * centre of mass translations (x, y) and the tilts alpha (about x) and beta
 * (about y); a point of the axis at the signed axial distance a from the
 * centre of mass moves by (x + a beta, y - a alpha).  Support i at a_i acts
 * with a radial spring k_i and a viscous damper c_i, the same in every
 * direction (isotropic).  With r = x + i y and psi = beta - i alpha (the
 * tilt written as the lateral motion per unit length of the axis) the four
 * real equations are two complex ones,
 *     M q'' + (C - i Omega I_p J) q' + K q = 0,    q = (r, psi),
 *     M = diag(m, I_d),  J = diag(0, 1),
 *     K = sum_i k_i [1 a_i; a_i a_i^2],  C = sum_i c_i [1 a_i; a_i a_i^2],
 * exact for isotropic supports (Euler's equations linearised about the spin:
 * I_d alpha'' + I_p Omega beta' = M_x, I_d beta'' - I_p Omega alpha' = M_y).
 * A solution q = v e^(s t) whirls forward (with the spin) when Im s > 0 and
 * backward when Im s < 0, so the 4 x 4 complex state matrix
 *     A = [0 I; -M^-1 K, -M^-1 (C - i Omega I_p J)]
 * (LAPACK zgeev) gives both directions without any classification of mode
 * shapes: the whirl frequencies are |Im s| of the eigenvalues of each sign
 * (overdamped ones, |Im s| <= 1e-9 |s|, are left out).
 *
 * The GES bearing (support 0) is the bearing's contact stiffness k_b in
 * series with the GES, a spring k_g with the viscous damper c_g of the
 * model's structural damping (docs/model.md): at whirl frequency w its
 * complex stiffness is
 *     Z(w) = k_b (k_g + i w c_g) / (k_b + k_g + i w c_g),
 *     k(w) = Re Z,   c(w) = Im Z / w = k_b^2 c_g / ((k_b + k_g)^2 + (w c_g)^2).
 * The support is evaluated at the spin frequency w = Omega at every speed
 * of the Campbell diagram, which is exact where the synchronous (1x)
 * critical speeds are read (whirl frequency = Omega) and an approximation
 * for the non-synchronous part of the diagram.
 *
 * Critical speeds.  A forward (backward) critical speed is a speed where a
 * forward (backward) whirl frequency equals Omega: the k-th smallest
 * frequency of a direction minus Omega changes sign.  The speed range
 * 0..Omega_top is scanned on ROTOR_GRID speeds and each sign change is
 * refined by Brent's method (GSL) to ROTOR_TOL_REL.  Omega_top is the
 * larger of the caller's top speed and 1.25 x the largest undamped
 * synchronous critical speed (the generalised eigenproblem
 * K v = Omega^2 diag(m, I_d -+ I_p) v at the static support stiffness), so
 * every critical speed lies inside the scanned range.  A forward conical
 * mode with I_d <= I_p never reaches 1x (its frequency stays above
 * I_p Omega / I_d >= Omega): it gives no critical speed.
 *
 * Units: SI (kg, kg m^2, m, N/m, N s/m, rad/s).  All functions are pure
 * (no allocation, no I/O); errors are values.
 */
#ifndef GS_ROTOR_H
#define GS_ROTOR_H

#include "base/err.h"

#define ROTOR_MODES 2        /* whirl frequencies of one direction        */
#define ROTOR_MAX_CRIT 8     /* critical speeds of one direction kept     */
#define ROTOR_GRID 400       /* speeds of the critical-speed scan         */
#define ROTOR_TOL_REL 1e-10  /* relative tolerance of a critical speed    */

typedef struct rotor_model {
  double mass;        /* m, kg                                            */
  double I_d;         /* transverse inertia about the centre of mass, kg m^2 */
  double I_p;         /* polar inertia, kg m^2                            */
  double a[2];        /* axial positions of support 0 (GES bearing) and 1
                         (the other support) from the centre of mass, m   */
  double k_b;         /* support 0: bearing contact stiffness, N/m
                         (INFINITY: the GES alone)                        */
  double k_g, c_g;    /* support 0: GES stiffness N/m, damping N s/m      */
  double k_o, c_o;    /* support 1: stiffness N/m, damping N s/m          */
} rotor_model;

typedef struct rotor_whirl {
  int nforward, nbackward;
  double forward[ROTOR_MODES];   /* rad/s, ascending                      */
  double backward[ROTOR_MODES];  /* rad/s (magnitudes), ascending         */
} rotor_whirl;

typedef struct rotor_criticals {
  int nforward, nbackward;
  double forward[ROTOR_MAX_CRIT];  /* forward critical speeds, rad/s, ascending */
  double backward[ROTOR_MAX_CRIT]; /* backward ones, rad/s, ascending          */
  double speed_max;                /* top of the scanned range, rad/s          */
} rotor_criticals;

/* k1 k2 / (k1 + k2): springs in series (0 when either is 0; the other one
 * when one is infinite). */
double rotor_series(double k1, double k2);

/* Stiffness *k (N/m) and damping *c (N s/m) of the GES bearing of r at
 * whirl frequency w (rad/s, >= 0): the bearing in series with the damped
 * GES (header). */
void rotor_ges_support(const rotor_model *r, double w, double *k, double *c);

/* Whirl frequencies at spin speed `speed` (rad/s), supports at w = speed.
 * GS_EINPUT for a non-positive mass or I_d; GS_ESOLVER if LAPACK fails. */
gs_status rotor_whirl_at(const rotor_model *r, double speed, rotor_whirl *w, gs_error *err);

/* Top of the Campbell range: the larger of top_speed and 1.25 x the largest
 * undamped synchronous critical speed (header), rad/s. */
double rotor_speed_range(const rotor_model *r, double top_speed);

/* Every forward and backward critical speed up to rotor_speed_range(r,
 * top_speed).  Errors as rotor_whirl_at. */
gs_status rotor_critical_speeds(const rotor_model *r, double top_speed, rotor_criticals *c,
                                gs_error *err);

/* Separation margin of the forward critical speeds from speed (rad/s > 0):
 * min_k |N_c,k - N| / N (API 684's separation margin, a fraction);
 * INFINITY when there is no forward critical speed. */
double rotor_margin(const rotor_criticals *c, double speed);

#endif
