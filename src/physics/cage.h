/*
 * cage.h - roller-cage pocket forces, cage land guidance (short journal
 * bearing plus land contact), roller orbital drag and windage
 * (shared/MODEL.md sections 6 and 7).
 *
 * Pocket (MODEL.md section 6).  s = (p_j - q_j) . e_t is the offset of the
 * roller centre from the pocket centre along e_t(theta_c + 2 pi j/Z); C_p the
 * total circumferential clearance.  With d = |s| - C_p/2:
 *     P = 0                                               (d <= 0)
 *     P = max(0, K_p d^(10/9) + c_n d_dot f(d/smooth))    (d > 0)
 *     c_n = 2 zeta sqrt(k_lin m),  k_lin = dP/dd = (10/9) K_p d^(1/9),
 *     d_dot = sign(s) s_dot, f the C1 fade of contact.h;
 * the force on the ROLLER along e_t is -sign(s) P (pushes it back into the
 * pocket, never pulls); the bar gets +sign(s) P.
 * Martin's rigid-cylinder-plane hydrodynamic force (Harris & Kotzalas
 * vol. 2, ch. 5; Gupta ch. 3): P_h = 4.9 eta0 |ubar| (D/2) l / h with
 * h >= CAGE_MARTIN_H_MIN.
 *
 * Land guidance (MODEL.md section 7; Ocvirk short bearing, pi-film, as in
 * San Andres' notes on short-length journal bearings).  The cage is the
 * journal inside the outer-ring lands.  e = c_c - c_o, e_hat = e/|e|,
 * t_hat = e_hat turned +90 deg about +X; c_g = guide_clearance/2,
 * R_g = land_diameter/2, L_g = land_width (one land of that width; split
 * lands 2 x L_g/2 would carry 1/4 of the force: configure L_g accordingly);
 * eta = lube viscosity eta0.  eps = |e|/c_g, capped smoothly:
 *     eps_eff = eps                                         (eps <= 0.85)
 *     eps_eff = 0.85 + 0.10 tanh((eps - 0.85)/0.10)         (above; < 0.95)
 * (C1 at the knee).  Whirl Omega = (e x edot)/|e|^2, squeeze edot_r =
 * e_hat . edot, omega_s = omega_cage + omega_land, S = eta R_g L_g^3/c_g^2:
 *     F_r = -S [ eps^2 (w_s - 2 Omega)/(1-eps^2)^2
 *                + pi (1 + 2 eps^2) edot_r / (2 c_g (1-eps^2)^(5/2)) ]
 *     F_t =  S [ pi eps (w_s - 2 Omega)/(4 (1-eps^2)^(3/2))
 *                + 2 eps edot_r / (c_g (1-eps^2)^2) ]
 * forces ON THE CAGE.  For pure spin (no whirl, no squeeze) F_r < 0 (back
 * towards the land centre) and F_t > 0 for w_s > 0 (along +90 deg, the
 * classical attitude of a journal bearing).  The products eps Omega =
 * (eps_eff/eps) v_t/c_g (v_t = t_hat . edot) are evaluated without dividing
 * by |e|; at e = 0 the film is an isotropic damper
 * F = -(pi S/(2 c_g)) edot.
 * Land contact when |e| > c_g: normal N = max(0, k_g d + c d_dot f(d/s_g)),
 * d = |e| - c_g, c = 2 zeta sqrt(k_g m_c) (zeta = contact_damping_ratio,
 * m_c = cage mass), s_g = CAGE_LAND_SMOOTH_FRACTION c_g, acting along
 * -e_hat; Coulomb friction -mu_g N sgn_s(v_s) along t_hat at the contact
 * point R_g e_hat, v_s = (omega_cage - omega_land) R_g + v_t the sliding
 * speed of the cage surface over the land, sgn_s(v) = tanh(v /
 * CAGE_FRICTION_V_REG); its torque on the cage about +X is R_g times it.
 * Drag torque of the land film on the cage, opposing the relative spin:
 *     M = -2 pi eta R_g^3 L_g (omega_cage - omega_land)/(c_g sqrt(1-eps^2)).
 *
 * Drag and windage (MODEL.md section 7; Harris & Kotzalas vol. 2 ch. 5,
 * Schlichting's rotating disk for C_m):
 *     F_D = -1/2 C_D rho_e D l v |v|  (v the orbital speed theta_dot d_m/2)
 *     T   = -1/2 C_m rho_e omega |omega| (r_o^5 - r_i^5),
 *     Re  = rho_e |omega| r_o^2 / mu_e,
 *     C_m = 3.87 Re^-1/2 (laminar), 0.146 Re^-1/5 (turbulent), blended C1
 *     by a smoothstep in ln Re over Re in [2e5, 4.5e5] around the
 *     transition 3e5 (the two laws differ by 1.66x there).
 * The disk coefficients are Schlichting's for a disk wetted on both sides.
 *
 * Units SI; torques about +X; pure functions (no allocation, I/O, globals).
 */
#ifndef GS_CAGE_H
#define GS_CAGE_H

#include "physics/params.h"

#define CAGE_MARTIN_H_MIN         1e-6   /* m, floor of the Martin film  */
#define CAGE_LAND_SMOOTH_FRACTION 0.01   /* damping onset / c_g          */
#define CAGE_FRICTION_V_REG       1e-3   /* m/s, friction regularisation */
#define CAGE_EPS_KNEE             0.85
#define CAGE_EPS_MAX              0.95

/* Signed force (N) on the roller along e_t from the pocket: s offset (m),
 * clearance C_p (m, total), Kp (N/m^(10/9)), s_dot (m/s), mass (kg, the
 * effective mass for the damping), zeta, smooth (m, damping onset). */
double cage_pocket_force(double s, double clearance, double Kp, double s_dot,
                         double mass, double zeta, double smooth);

/* Martin hydrodynamic force magnitude (N): 4.9 eta0 |ubar| (D/2) l / h,
 * h floored at CAGE_MARTIN_H_MIN. */
double cage_martin_force(double eta0, double ubar, double D, double l,
                         double h);

/* Net signed Martin force (N) on the roller along e_t in a pocket of total
 * clearance C_p at offset s: P(h_-) - P(h_+), h_+ = C_p/2 - s (gap to the
 * bar on the +e_t side), h_- = C_p/2 + s.  Restoring (sign opposite s). */
double cage_pocket_hydro_force(double s, double clearance, double eta0,
                               double ubar, double D, double l);

typedef struct cage_land {
  double Fr;       /* N on the cage along e_hat = e/|e| (film + contact)  */
  double Ft;       /* N on the cage along e_hat + 90 deg                  */
  double torque;   /* N m on the cage about +X (film drag + friction)     */
  double eps;      /* smoothly capped eccentricity ratio used, -          */
  double contact;  /* normal land contact force (>= 0), N                 */
} cage_land;

/* Land forces on the cage.  ecc_y, ecc_z: e = c_c - c_o (m); vel_y, vel_z:
 * de/dt (m/s); omega_cage, omega_land (rad/s about +X).  out (may be NULL)
 * gets the eccentricity-frame values, *Fy, *Fz (may be NULL) the force in
 * Y-Z.  At e = 0, e_hat = +Y by convention. */
void cage_land_forces(const cage_params *c, const lube_params *l,
                      double ecc_y, double ecc_z, double vel_y, double vel_z,
                      double omega_cage, double omega_land, cage_land *out,
                      double *Fy, double *Fz);

/* Orbital drag on a roller (N, along the direction of v, opposing it):
 * -1/2 C_D rho_e D len v |v|. */
double cage_roller_drag(const lube_params *l, double D, double len,
                        double v_orbit);

/* Windage torque (N m about +X, opposing omega) on a disk/annulus of outer
 * radius r_outer and inner radius r_inner (0 for a full disk). */
double cage_windage_torque(const lube_params *l, double omega, double r_outer,
                           double r_inner);

/* The blended C_m(Re) above (Re >= 0; returns 0 for Re = 0). */
double cage_windage_coefficient(double Re);

#endif
