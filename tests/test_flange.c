/* test_flange.c - the roller-end / rib contact law (src/physics/flange.c): Hertz
 * sphere-on-plane against Johnson's closed form at a hand-computed point,
 * the potential as the force's integral, zero inside the clearance, a C1
 * onset, the regularised friction's direction and magnitude, and the
 * two-point rib band's penetrations and skew couple (-dV/dpsi). */
#include "physics/contact.h"
#include "physics/flange.h"

#include <criterion/criterion.h>
#include <math.h>

/* Steel on steel, E = 206 GPa, nu = 0.3: E* = E / (2 (1 - nu^2)) =
 * 113.1868 GPa; sphere R = 21.3 mm pressed d = 0.737 um into a plane:
 * F = (4/3) E* sqrt(R) d^1.5 = 13.9356 N (hand), contact radius a =
 * sqrt(R d) with a^3 = 3 F R / (4 E*) (Johnson, Contact Mechanics, 4.2). */
Test(flange_law, hertz_closed_form)
{
  const double E = 206e9, nu = 0.3, R = 0.0213, d = 0.737e-6;
  const double K = flange_stiffness(contact_eprime(E, nu, E, nu), R);
  cr_assert_lt(fabs(K - 2.20254287e10), 1e-8 * K, "K_f %.10g", K);
  double dF = 0.0;
  const double F = flange_elastic(K, d, &dF);
  cr_assert_lt(fabs(F - 13.9355978), 1e-7 * F, "F %.10g N", F);
  const double Es = E / (2.0 * (1.0 - nu * nu));
  const double a = sqrt(R * d);
  cr_assert_lt(fabs(a * a * a - 3.0 * F * R / (4.0 * Es)), 1e-12 * a * a * a);
  /* dF/dd = (3/2) F / d */
  cr_assert_lt(fabs(dF - 1.5 * F / d), 1e-12 * dF);
  /* the potential is the integral of the force: dV/dd = F (central
   * difference) and V = (2/5) F d */
  const double h = 1e-12;
  const double dV = (flange_potential(K, d + h) - flange_potential(K, d - h)) / (2.0 * h);
  cr_assert_lt(fabs(dV - F), 1e-6 * F, "dV/dd %.10g vs F %.10g", dV, F);
  cr_assert_lt(fabs(flange_potential(K, d) - 0.4 * F * d), 1e-12 * F * d);
}

/* Inside the clearance (d <= 0) nothing, also with a closing rate; the
 * onset is C1: F ~ d^1.5, dF/dd ~ d^0.5 -> 0, and with damping the total
 * force still vanishes continuously (contact_damped's fade). */
Test(flange_law, zero_inside_and_smooth_onset)
{
  const double K = 2.137e10, mass = 3.02e-3, zeta = 0.08, smooth = 1e-7;
  double dF = 1.0;
  cr_assert_eq(flange_elastic(K, -3.1e-6, &dF), 0.0);
  cr_assert_eq(dF, 0.0);
  cr_assert_eq(flange_elastic(K, 0.0, NULL), 0.0);
  cr_assert_eq(flange_potential(K, -1e-9), 0.0);
  cr_assert_eq(flange_normal(K, -2.3e-9, 0.71, mass, zeta, smooth), 0.0);
  cr_assert_eq(flange_normal(K, 0.0, 0.71, mass, zeta, smooth), 0.0);
  /* continuity: F and dF/dd shrink with d; the slope is the force's
   * derivative (forward difference over a tiny step) */
  double prev = INFINITY;
  for (double d = 1e-7; d > 1e-13; d *= 0.1) {
    double k;
    const double F = flange_elastic(K, d, &k);
    cr_assert_lt(fabs(F - K * pow(d, 1.5)), 1e-12 * F);
    cr_assert_lt(k, prev);
    prev = k;
    const double Fd = flange_normal(K, d, 0.71, mass, zeta, smooth);
    cr_assert_geq(Fd, F);
    /* the damping part fades in with the smoothstep of d / smooth */
    const double t = d / smooth, fade = t >= 1.0 ? 1.0 : t * t * (3.0 - 2.0 * t);
    const double cn = 2.0 * zeta * sqrt(k * mass);
    cr_assert_lt(fabs(Fd - (F + cn * 0.71 * fade)), 1e-9 * (F + cn * 0.71 * fade) + 1e-300);
  }
  double k;
  (void)flange_elastic(K, 1e-13, &k);
  cr_assert_lt(k, 1.5 * K * 4e-7, "slope at 1e-13 m: %g", k);
  cr_assert_lt(flange_normal(K, 1e-13, 0.71, mass, zeta, smooth), 1e-6);
}

/* Friction opposes the sliding velocity; saturated at mu F for a fast
 * slide, linear (mu F v / v_reg) near rest; it never does positive work. */
Test(flange_law, friction_sign_and_magnitude)
{
  const double mu = 0.047, F = 13.71;
  double fr, ft;
  flange_friction(mu, F, 0.31, -2.87, &fr, &ft);
  const double v = hypot(0.31, -2.87);
  cr_assert_lt(fabs(hypot(fr, ft) - mu * F * tanh(v / FLANGE_V_REG)), 1e-12 * mu * F);
  cr_assert_lt(fabs(hypot(fr, ft) - mu * F), 1e-9 * mu * F);
  cr_assert_lt(fabs(fr / ft - 0.31 / -2.87), 1e-12);
  cr_assert_lt(fr, 0.0);
  cr_assert_gt(ft, 0.0);
  cr_assert_lt(fr * 0.31 + ft * -2.87, 0.0);
  /* near rest: linear */
  flange_friction(mu, F, 0.0, 3.3e-6, &fr, &ft);
  cr_assert_eq(fr, 0.0);
  /* tanh(x)/x = 1 - x^2/3: 3.6e-8 at x = 3.3e-4 */
  cr_assert_lt(fabs(ft + mu * F * 3.3e-6 / FLANGE_V_REG), 1e-7 * mu * F * 3.3e-6 / FLANGE_V_REG);
  flange_friction(mu, F, 0.0, 0.0, &fr, &ft);
  cr_assert_eq(fr, 0.0);
  cr_assert_eq(ft, 0.0);
  /* no normal force or no friction coefficient: nothing */
  flange_friction(mu, 0.0, 1.0, 1.0, &fr, &ft);
  cr_assert_eq(fr + ft, 0.0);
  flange_friction(0.0, F, 1.0, 1.0, &fr, &ft);
  cr_assert_eq(fr + ft, 0.0);
}

/* The two-point rib band (flange.h): penetration d = e (u - y psi) - s_e/2
 * at hand values, and the generalized forces of the four points' potential
 * V = sum (2/5)(K/2) <d>^(5/2) against central differences: -dV/dpsi =
 * sum e y F (the skew couple), -dV/du = -sum e F; for psi > 0 at u = 0 the
 * couple is negative (restoring) and the axial force zero. */
Test(flange_law, band_depth_and_skew_couple)
{
  /* +X end, trailing corner y = -0.83 mm, psi = 13.7 mrad, u = 1.19 um,
   * s_e/2 = 9.7 um: d = 1.19 + 11.371 - 9.7 = 2.861 um (hand) */
  const double se2 = 9.7e-6, b = 0.83e-3, K = 2.137e10;
  cr_assert_lt(fabs(flange_depth(1.0, 1.19e-6, -b, 13.7e-3, se2) - 2.861e-6), 1e-18);
  /* -X end, leading corner: d = -(1.19 - 11.371) - 9.7 = 0.481 um */
  cr_assert_lt(fabs(flange_depth(-1.0, 1.19e-6, b, 13.7e-3, se2) - 0.481e-6), 1e-18);
  cr_assert_lt(flange_depth(1.0, 1.19e-6, b, 13.7e-3, se2), 0.0);
  cr_assert_lt(flange_depth(-1.0, 1.19e-6, -b, 13.7e-3, se2), 0.0);
  for (int c = 0; c < 2; c++) {
    const double u = c ? 0.0 : 1.19e-6, psi = 13.7e-3;
    double V[2][2], Mpsi = 0.0, Fu = 0.0;
    for (int e = -1; e <= 1; e += 2)
      for (int k = -1; k <= 1; k += 2) {
        const double F = flange_elastic(0.5 * K, flange_depth(e, u, k * b, psi, se2), NULL);
        Mpsi += (double)e * (double)k * b * F;
        Fu -= (double)e * F;
      }
    for (int q = 0; q < 2; q++)
      for (int sgn = 0; sgn < 2; sgn++) {
        const double hp = sgn ? 1e-9 : -1e-9, hu = sgn ? 1e-12 : -1e-12;
        double v = 0.0;
        for (int e = -1; e <= 1; e += 2)
          for (int k = -1; k <= 1; k += 2)
            v += flange_potential(0.5 * K, q ? flange_depth(e, u + hu, k * b, psi, se2)
                                             : flange_depth(e, u, k * b, psi + hp, se2));
        V[q][sgn] = v;
      }
    const double dVp = (V[0][1] - V[0][0]) / 2e-9, dVu = (V[1][1] - V[1][0]) / 2e-12;
    cr_assert_lt(fabs(-dVp - Mpsi), 1e-6 * fabs(Mpsi), "-dV/dpsi %.10g vs %.10g", -dVp, Mpsi);
    cr_assert_lt(Mpsi, 0.0, "the couple must restore psi > 0: %g", Mpsi);
    if (c) {
      cr_assert_eq(Fu, 0.0);
      /* u = 0: the two touching corners at b psi - s_e/2 = 1.671 um */
      const double F1 = 0.5 * K * pow(b * psi - se2, 1.5);
      cr_assert_lt(fabs(Mpsi + 2.0 * b * F1), 1e-12 * b * F1);
    } else {
      cr_assert_lt(fabs(-dVu - Fu), 1e-6 * fabs(Fu), "-dV/du %.10g vs %.10g", -dVu, Fu);
    }
  }
}
