/*
 * flange.h - roller-end / flange (rib) contact of an NU cylindrical roller
 * bearing (spatial model, docs/model.md section 12): both ribs on the outer
 * ring, one at each end face of the roller.
 *
 * Geometry (roller frame of model.h: X axial, e_r radial out, e_t ahead;
 * roller centre displaced x_a along X, tilt beta about e_t: axis X +
 * beta e_r, skew psi about -e_r: axis X + psi e_t).  The contact point sits
 * on each end face (axial +-l/2 in the roller) at the height h_f above the
 * roller axis towards the outer race, where the rib's slight taper puts it.
 * Its body position is c = (x_a +- l/2) X +- (l/2)(beta e_r + psi e_t) +
 * h_f e_r', e_r' = e_r - beta X (the end face's radial line turns with the
 * tilt), so its axial coordinate is x_a +- l/2 - h_f beta: to first order
 * the tilt moves both contact points by -h_f beta, skew moves them along
 * e_t only.  The ribs are planes X = +-(l/2 + s_e/2) (s_e the total axial
 * end clearance, both ribs on the outer ring, whose axial motion is not a
 * state), so with u = x_a - h_f beta the penetrations are
 *     d_+ = +u - s_e/2   (the +X rib)      d_- = -u - s_e/2   (the -X rib)
 * (d > 0 overlap, as contact.h).  Zero inside the clearance.
 *
 * Contact law: a sphere of radius R_f (the roller's slightly convex end
 * face, an equivalent radius) on the plane rib, Hertz point contact
 *     F = K_f <d>^(3/2),  K_f = (4/3) E* sqrt(R_f) = (2/3) E' sqrt(R_f),
 *     E' = 2 / [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]  (contact_eprime),
 *     V = (2/5) K_f <d>^(5/2)   (dV/dd = F),
 * (Johnson, Contact Mechanics, 1985, sec. 4.2; Harris & Kotzalas, Rolling
 * Bearing Analysis, 5th ed., vol. 1, ch. 6) with the smooth-onset normal
 * damping of the slice contacts (contact_damped, k_lin = dF/dd).
 *
 * Friction: regularised Coulomb against the in-plane sliding velocity v
 * (2 components, radial and tangential) of the end-face point relative to
 * the rib, on the body pressed:
 *     f = -mu F tanh(|v|/v_reg) v/|v|      (f -> -mu F v/v_reg at v -> 0),
 * v_reg = FLANGE_V_REG, so -f.v >= 0 always: it only dissipates.
 *
 * All functions are pure: no allocation, no I/O.
 */
#ifndef GS_FLANGE_H
#define GS_FLANGE_H

/* Friction regularisation speed, m/s: well below the sliding speeds of a
 * running roller end (~0.2 r thetadot, metres per second), so the friction
 * is saturated in operation and continuous at rest. */
#define FLANGE_V_REG 1e-2

/* K_f = (2/3) E' sqrt(R_f) (N/m^1.5) of a sphere of radius R (m) on a
 * plane, E' (Pa) as contact_eprime. */
double flange_stiffness(double Eprime, double R);

/* Elastic force K <d>^(3/2) (N) at penetration d (m); *dF (may be NULL)
 * gets dF/dd = (3/2) K <d>^(1/2) (N/m). */
double flange_elastic(double K, double d, double *dF);

/* Potential (2/5) K <d>^(5/2) (J). */
double flange_potential(double K, double d);

/* Total normal force (N, >= 0): the elastic force with the contact damping
 * of contact.h (damping ratio zeta on the mass (kg) of the roller, onset
 * width smooth m) at penetration d (m) and its rate ddot (m/s, > 0
 * closing). */
double flange_normal(double K, double d, double ddot, double mass, double zeta, double smooth);

/* Friction force (fr, ft) (N) on the body whose contact point slides at
 * (vr, vt) (m/s) relative to the other, normal force F (N), coefficient mu:
 * f = -mu F tanh(|v|/v_reg) v/|v|. */
void flange_friction(double mu, double F, double vr, double vt, double *fr, double *ft);

#endif
