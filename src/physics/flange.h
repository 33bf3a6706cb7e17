/*
 * flange.h - roller-end / flange (rib) contact of an NU cylindrical roller
 * bearing (spatial model, docs/model.md section 12): both ribs on the outer
 * ring, one at each end face of the roller.
 *
 * Geometry (roller frame of model.h: X axial, e_r radial out, e_t ahead,
 * right-handed: X x e_r = e_t; roller centre displaced x_a along X, tilt
 * beta about e_t: axis X + beta e_r, e_r -> e_r - beta X; skew psi about
 * -e_r: v -> v + psi (-e_r) x v, so X -> X + psi e_t and e_t -> e_t -
 * psi X).  The roller end face touches the rib over a band that runs along
 * e_t about the height h_f above the roller axis (towards the outer race,
 * where the rib's slight taper puts it); each end's band is two points at
 * the tangential offsets y = -b_f, +b_f on the end face (b_f the band's
 * half-width), each with half the stiffness.  Point (e, y) (e = +1 the +X
 * end, -1 the -X end) has the body position
 *     c = x_a X + e (l/2)(X + beta e_r + psi e_t) + h_f (e_r - beta X)
 *         + y (e_t - psi X)
 * (first order), axial coordinate x_a + e l/2 - h_f beta - y psi: tilt
 * moves every point by -h_f beta, skew moves a point at offset y by
 * -y psi (the trailing corner y < 0 of the +X end moves towards the +X
 * rib for psi > 0).  The ribs are planes X = +-(l/2 + s_e/2) (s_e the
 * total axial end clearance, both ribs on the outer ring, whose axial
 * motion is not a state), so with u = x_a - h_f beta the penetrations are
 *     d_(e,y) = e (u - y psi) - s_e/2,   y = -b_f, +b_f   (flange_depth)
 * (d > 0 overlap, as contact.h), zero inside the clearance; at psi = 0 the
 * two points of an end carry equal halves, the single-point force.  A
 * centred roller (u = 0) touches with one corner of each end once
 * b_f |psi| > s_e/2.  Generalized forces (-dV/dq of V = sum (2/5)(K_f/2)
 * <d>^(5/2), F = (K_f/2) <d>^(3/2) per point):
 *     x_a: -sum e F,   beta: h_f sum e F,   psi: sum e y F,
 * the last the skew-guiding couple: for psi > 0 at u = 0 the points
 * (+1, -b_f) and (-1, +b_f) touch, M_psi = -2 b_f F: it restores psi.
 * Sliding velocity of a point relative to the rib (outer ring translation
 * v_o), spin omega about X: the point's in-plane velocity is
 *     v_r = rdot - v_o.e_r + e (l/2) betadot - omega y,
 *     v_t = r thetadot - v_o.e_t + omega h_f + e (l/2) psidot,
 * (omega X x (h_f e_r + y e_t) = omega (h_f e_t - y e_r); the skew rate
 * moves the point axially, e (udot - y psidot) is the closing rate of the
 * damping).  Friction (f_r, f_t) at the point does the virtual work
 * f_r (dr + e (l/2) dbeta) + f_t (r dtheta + e (l/2) dpsi + h_f dphi)
 * - y f_r dphi: spin moment h_f f_t - y f_r.
 * Contact law: a sphere of radius R_f (the roller's slightly convex end
 * face, an equivalent radius) on the plane rib, Hertz point contact
 *     F = K_f <d>^(3/2),  K_f = (4/3) E* sqrt(R_f) = (2/3) E' sqrt(R_f),
 *     E' = 2 / [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]  (contact_eprime),
 *     V = (2/5) K_f <d>^(5/2)   (dV/dd = F),
 * (Johnson, Contact Mechanics, 1985, sec. 4.2; Harris & Kotzalas, Rolling
 * Bearing Analysis, 5th ed., vol. 1, ch. 6) with the smooth-onset normal
 * damping of the slice contacts (contact_damped, k_lin = dF/dd); each point
 * of an end's pair takes K_f/2 and the damping on half the roller mass.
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

/* Penetration d_(e,y) = e (u - y psi) - s_e/2 (m) of the end-face point at
 * tangential offset y (m) of end e (+1: +X rib, -1: -X rib), u = x_a -
 * h_f beta (m), skew psi (rad), half clearance se2 = s_e/2 (m). */
double flange_depth(double e, double u, double y, double psi, double se2);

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
