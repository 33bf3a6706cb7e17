/*
 * lube.h - lubrication of the roller-raceway contacts: traction curve,
 * slide-to-roll ratio, EHL film thickness, Hertz line contact, oil-air
 * mixture (shared/MODEL.md sections 5 and 7).
 *
 * Traction (Deng-school four-parameter curve, odd in s):
 *     mu(s) = sign(s) [ (A + B|s|) e^(-C|s|) + D ],
 * A = -D gives mu(0) = 0 (the coefficients are taken from the config as
 * given; with A != -D the curve jumps by 2(A + D) at s = 0).  Placeholder
 * ester-oil values A = -0.04, B = 2.5, C = 25, D = 0.04: peak where
 * B - C(A + B s) = 0, s* = (B - C A)/(B C) = 0.056, mu(s*) = 0.0647; slope
 * at 0: B - C A = 3.5.  Sign: mu > 0 when the race surface is faster than
 * the roller surface (s = du/ubar > 0); the force on the roller is then
 * along +t (MODEL.md section 5: the faster surface drags the slower).
 *
 * Slide-to-roll ratio: s = du / m(ubar), with the smooth maximum
 *     m(ubar) = sqrt(ubar^2 + umin^2)
 * in place of max(|ubar|, umin): C-infinity, >= max/sqrt(2), and equal to
 * |ubar| to within umin^2/(2 ubar^2) (2e-5 relative at 15 m/s, umin 0.1).
 *
 * Film thickness (Dowson-Higginson, line contact, in Hamrock's
 * dimensionless form, Hamrock & Dowson, Ball Bearing Lubrication, 1981;
 * Hamrock, Fundamentals of Fluid Film Lubrication, ch. 21):
 *     H = h_min / R_x = 2.65 U^0.70 G^0.54 W^-0.13,
 *     U = eta0 |ubar| / (E' R_x),  G = alpha E',  W = w_l / (E' R_x),
 * which is the dimensional form of MODEL.md section 5,
 *     h_min = 2.65 alpha^0.54 (eta0 ubar)^0.70 R_x^0.43 E'^-0.03 w_l^-0.13,
 * term by term (R_x: 1 - 0.70 + 0.13 = 0.43; E': -0.70 + 0.54 + 0.13 =
 * -0.03).  ubar is the mean entrainment speed (u_1 + u_2)/2, w_l = Q/l.
 *
 * Hertz line contact (Harris & Kotzalas vol. 1, ch. 6):
 *     b = sqrt(8 w_l R_x / (pi E')),  p_max = 2 w_l / (pi b)
 * (b half-width; the elliptical pressure integrates to pi b p_max / 2 = w_l).
 *
 * Oil-air mixture: rho_e = X rho_oil + (1 - X) rho_air.
 *
 * Units SI (Pa s, 1/Pa, m/s, m, N/m, Pa, kg/m^3).  Pure functions.
 */
#ifndef GS_LUBE_H
#define GS_LUBE_H

#include "physics/params.h"

/* Dynamic viscosity of air used for the oil-air mixture, Pa s. */
#define LUBE_AIR_VISCOSITY 1.8e-5

/* mu(s); odd in s, mu(0) = 0 when A = -D. */
double lube_traction(const lube_params *l, double s);

/* d mu / d s (even in s; at s = 0 the one-sided limit B - C A). */
double lube_traction_slope(const lube_params *l, double s);

/* s = du / sqrt(ubar^2 + umin^2) (smooth max, see above); umin > 0 m/s. */
double lube_slide_roll(double du, double ubar, double umin);

/* Dowson-Higginson minimum film thickness, m.  ubar m/s (its magnitude is
 * used), Rx m, Eprime Pa, wl N/m.  Returns 0 when ubar = 0, and 0 for
 * wl <= 0 (no contact: no EHL film is defined; callers report the film of
 * loaded contacts only). */
double lube_film_dh(const lube_params *l, double ubar, double Rx,
                    double Eprime, double wl);

/* Hertz half-width (m) and peak pressure (Pa) of a line contact carrying
 * wl (N/m) with reduced radius Rx (m); both 0 for wl <= 0.  Either output
 * may be NULL. */
void lube_hertz_line(double wl, double Rx, double Eprime, double *half_width,
                     double *p_max);

/* rho_e = X rho_oil + (1 - X) rho_air, kg/m^3. */
double lube_mixture_density(const lube_params *l);

/* mu_e = X eta0 + (1 - X) LUBE_AIR_VISCOSITY, Pa s (a linear mixing rule,
 * as crude as the density's; used for windage Reynolds numbers). */
double lube_mixture_viscosity(const lube_params *l);

#endif
