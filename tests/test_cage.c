/*
 * test_cage.c - pocket force, Martin force, Ocvirk land forces (against a
 * direct quadrature of the short-bearing pressure), land contact, drag and
 * windage (src/physics/cage.h).
 */
#include "helpers.h"
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "physics/cage.h"
#include "physics/lube.h"


static lube_params oil(void)
{
  lube_params l;
  memset(&l, 0, sizeof l);
  l.viscosity = 0.0047;
  l.pressure_viscosity = 1.2e-8;
  l.density = 950.0;
  l.air_density = 1.177;
  l.oil_fraction = 0.0137;
  l.drag_coefficient = 1.07;
  return l;
}

static cage_params cage(void)
{
  cage_params c;
  memset(&c, 0, sizeof c);
  c.mass = 0.0412;
  c.guide_clearance = 3.8e-4;           /* c_g = 0.19 mm                  */
  c.land_diameter = 0.0724;             /* R_g = 36.2 mm                  */
  c.land_width = 5.3e-3;
  c.land_friction = 0.11;
  c.land_contact_stiffness = 2.3e7;
  c.contact_damping_ratio = 0.07;
  return c;
}

Test(cage_pocket, clearance_sign_magnitude)
{
  const double Cp = 2e-4, Kp = 4.31e9, m = 2.9e-3, z = 0.07, sm = 1e-7;
  /* inside the clearance: nothing, whatever the rate */
  cr_assert(cage_pocket_force(0.93e-4, Cp, Kp, 3.1, m, z, sm) == 0.0);
  cr_assert(cage_pocket_force(-0.99e-4, Cp, Kp, -3.1, m, z, sm) == 0.0);
  /* beyond: d = 1.37e-4 - 1e-4 = 3.7e-5, P = Kp d^(10/9) opposing s */
  const double P = Kp * pow(3.7e-5, 10.0 / 9.0);
  cr_assert(helpers_relerr(cage_pocket_force(1.37e-4, Cp, Kp, 0.0, m, z, sm), -P) <
            1e-13);
  cr_assert(helpers_relerr(cage_pocket_force(-1.37e-4, Cp, Kp, 0.0, m, z, sm), P) <
            1e-13);
  /* damping while penetrating further: + 2 zeta sqrt(k m) |s_dot| */
  const double k = (10.0 / 9.0) * Kp * pow(3.7e-5, 1.0 / 9.0);
  const double Pd = P + 2.0 * z * sqrt(k * m) * 0.0213;
  cr_assert(helpers_relerr(cage_pocket_force(1.37e-4, Cp, Kp, 0.0213, m, z, sm),
                   -Pd) < 1e-13);
  cr_assert(helpers_relerr(cage_pocket_force(-1.37e-4, Cp, Kp, -0.0213, m, z, sm),
                   Pd) < 1e-13);
  /* fast return into the pocket: never pulls */
  cr_assert(cage_pocket_force(1.37e-4, Cp, Kp, -1e3, m, z, sm) == 0.0);
  cr_assert(cage_pocket_force(-1.37e-4, Cp, Kp, 1e3, m, z, sm) == 0.0);
  /* continuous at the clearance edge */
  cr_assert(fabs(cage_pocket_force(1e-4 + 1e-15, Cp, Kp, 0.5, m, z, sm)) <
            1e-6);
}

Test(cage_pocket, martin_by_hand)
{
  /* 4.9 * 0.005 * 7.3 * 4e-3 * 7.6e-3 / 5.3e-5 = 0.1025857 N */
  cr_assert(helpers_relerr(cage_martin_force(0.005, 7.3, 8e-3, 7.6e-3, 5.3e-5),
                   0.1025857) < 1e-6);
  cr_assert(helpers_relerr(cage_martin_force(0.005, -7.3, 8e-3, 7.6e-3, 5.3e-5),
                   0.1025857) < 1e-6);
  /* floored film */
  cr_assert(helpers_relerr(cage_martin_force(0.005, 7.3, 8e-3, 7.6e-3, 0.0),
                   0.1025857 * 5.3e-5 / CAGE_MARTIN_H_MIN) < 1e-6);
  /* net pocket force restoring, zero at the centre */
  cr_assert(fabs(cage_pocket_hydro_force(0.0, 2e-4, 0.005, 7.3, 8e-3,
                                         7.6e-3)) < 1e-15);
  const double f = cage_pocket_hydro_force(4.7e-5, 2e-4, 0.005, 7.3, 8e-3,
                                           7.6e-3);
  /* h- = 1.47e-4, h+ = 5.3e-5: F = K (1/1.47e-4 - 1/5.3e-5), K = 0.1025857 *
   * 5.3e-5 = 5.437042e-6 N m  ->  F = -0.0655996 N */
  cr_assert(helpers_relerr(f, -0.0655996) < 1e-5, "f %g", f);
  cr_assert(helpers_relerr(cage_pocket_hydro_force(-4.7e-5, 2e-4, 0.005, 7.3, 8e-3,
                                           7.6e-3), 0.0655996) < 1e-5);
}

/* Short-bearing (Ocvirk) force on the journal by direct quadrature of the
 * Reynolds equation in the inertial frame: h = c - e.(cos t, sin t),
 * p(t, z) = -(6 eta [w_s dh/dt_theta + 2 dh/dt]) (L^2/4 - z^2) / (2 h^3)
 * ... integrated over z: P(t) = -eta L^3 (w_s h_t + 2 h_dot)/(2 h^3);
 * pi-film: over the half theta in (phi + pi, phi + 2 pi); F = -int P n R dt. */
static void ocvirk_quadrature(double eta, double R, double L, double c,
                              double ey, double ez, double vy, double vz,
                              double ws, double *Fy, double *Fz)
{
  const double phi = atan2(ez, ey);
  const int n = 20000;                          /* Simpson, even           */
  const double a = phi + M_PI, hstep = M_PI / n;
  double sy = 0.0, sz = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = a + hstep * (double)i;
    const double h = c - ey * cos(t) - ez * sin(t);
    const double ht = ey * sin(t) - ez * cos(t);
    const double hdot = -vy * cos(t) - vz * sin(t);
    const double P = -eta * L * L * L * (ws * ht + 2.0 * hdot) /
                     (2.0 * h * h * h);
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sy += w * P * cos(t);
    sz += w * P * sin(t);
  }
  *Fy = -sy * R * hstep / 3.0;
  *Fz = -sz * R * hstep / 3.0;
}

Test(cage_land, ocvirk_matches_quadrature)
{
  cage_params c = cage();
  lube_params l = oil();
  const double cg = 1.9e-4, R = 0.0362, L = 5.3e-3;
  const double e = 0.53 * cg, ph = 0.713;
  const double ey = e * cos(ph), ez = e * sin(ph);
  /* (omega_cage, velocity): pure spin, whirl, squeeze, mixed */
  const double cases[4][3] = {{523.0, 0.0, 0.0},
                              {523.0, -97.0 * e * sin(ph), 97.0 * e * cos(ph)},
                              {523.0, 0.0137 * cos(ph), 0.0137 * sin(ph)},
                              {411.0, 0.0091, -0.0173}};
  for (int k = 0; k < 4; ++k) {
    double Fy, Fz, qy, qz;
    cage_land out;
    cage_land_forces(&c, &l, ey, ez, cases[k][1], cases[k][2], cases[k][0],
                     0.0, &out, &Fy, &Fz);
    ocvirk_quadrature(l.viscosity, R, L, cg, ey, ez, cases[k][1], cases[k][2],
                      cases[k][0], &qy, &qz);
    const double mag = hypot(qy, qz);
    cr_assert(fabs(Fy - qy) < 1e-8 * mag && fabs(Fz - qz) < 1e-8 * mag,
              "case %d: (%g, %g) vs quadrature (%g, %g)", k, Fy, Fz, qy, qz);
    cr_assert(out.contact == 0.0);
    cr_assert(helpers_relerr(out.eps, 0.53) < 1e-14);
  }
  /* pure spin, by hand (S = eta R L^3 / c^2 = 7.016602e-4 N s):
   * Fr = -S eps^2 w/(1-eps^2)^2 = -0.1993433 N,
   * Ft = S pi eps w /(4 (1-eps^2)^1.5) = +0.2505015 N */
  cage_land out;
  cage_land_forces(&c, &l, ey, ez, 0.0, 0.0, 523.0, 0.0, &out, NULL, NULL);
  cr_assert(helpers_relerr(out.Fr, -0.1993433) < 1e-6, "Fr %g", out.Fr);
  cr_assert(helpers_relerr(out.Ft, 0.2505015) < 1e-6, "Ft %g", out.Ft);
  /* half-frequency whirl (Omega = w_s/2, no squeeze): no film force */
  const double Om = 0.5 * 523.0;
  cage_land_forces(&c, &l, ey, ez, -Om * ez, Om * ey, 523.0, 0.0, &out, NULL,
                   NULL);
  cr_assert(fabs(out.Fr) < 1e-12 && fabs(out.Ft) < 1e-12);
  /* omega_s = omega_cage + omega_land: a land turning the other way at the
   * same speed gives no rotational force */
  cage_land_forces(&c, &l, ey, ez, 0.0, 0.0, 523.0, -523.0, &out, NULL, NULL);
  cr_assert(fabs(out.Fr) < 1e-15 && fabs(out.Ft) < 1e-15);
}

Test(cage_land, centred_journal_petroff_and_no_nan)
{
  cage_params c = cage();
  lube_params l = oil();
  cage_land out;
  double Fy = 1.0, Fz = 1.0;
  cage_land_forces(&c, &l, 0.0, 0.0, 0.0, 0.0, 523.0, 0.0, &out, &Fy, &Fz);
  cr_assert(Fy == 0.0 && Fz == 0.0 && out.Fr == 0.0 && out.Ft == 0.0);
  /* Petroff: M = -2 pi eta R^3 L w / c
   *   = -2 pi 0.0047 * 4.743793e-5 * 5.3e-3 * 523 / 1.9e-4 = -0.0204375 N m
   *   (R^3 = 0.0362^3 = 4.743793e-5) */
  cr_assert(helpers_relerr(out.torque, -0.0204375) < 1e-5, "M %g", out.torque);
  /* centred but moving: isotropic squeeze damper F = -(pi S/(2 c)) v,
   * S/c = 7.016602e-4/1.9e-4 */
  const double C = M_PI * 7.016602e-4 / (2.0 * 1.9e-4);
  cage_land_forces(&c, &l, 0.0, 0.0, 0.0117, -0.0031, 523.0, 0.0, &out, &Fy,
                   &Fz);
  cr_assert(isfinite(Fy) && isfinite(Fz) && isfinite(out.torque));
  cr_assert(helpers_relerr(Fy, -C * 0.0117) < 1e-6, "Fy %g vs %g", Fy, -C * 0.0117);
  cr_assert(helpers_relerr(Fz, C * 0.0031) < 1e-6, "Fz %g", Fz);
  /* the limit |e| -> 0 is the same damper (no jump at the origin) */
  cage_land_forces(&c, &l, 1e-13, -2e-13, 0.0117, -0.0031, 523.0, 0.0, &out,
                   &Fy, &Fz);
  cr_assert(helpers_relerr(Fy, -C * 0.0117) < 1e-5 && helpers_relerr(Fz, C * 0.0031) < 1e-5);
}

Test(cage_land, contact_beyond_clearance)
{
  cage_params c = cage();
  lube_params l = oil();
  const double cg = 1.9e-4, ph = -2.171;
  const double e = 1.043 * cg;                 /* 8.17 um penetration     */
  const double ey = e * cos(ph), ez = e * sin(ph);
  cage_land with, film;
  double Fy, Fz;
  cage_land_forces(&c, &l, ey, ez, 0.0, 0.0, 523.0, 0.0, &with, &Fy, &Fz);
  cage_params c0 = c;
  c0.land_contact_stiffness = 0.0;
  cage_land_forces(&c0, &l, ey, ez, 0.0, 0.0, 523.0, 0.0, &film, NULL, NULL);
  const double N = 2.3e7 * 0.043 * 1.9e-4;     /* k d = 187.91 N           */
  cr_assert(helpers_relerr(with.contact, N) < 1e-12, "N %g", with.contact);
  cr_assert(helpers_relerr(with.Fr - film.Fr, -N) < 1e-12);
  /* friction opposes the cage sliding forward (omega_c R_g > 0): -mu N */
  cr_assert(helpers_relerr(with.Ft - film.Ft, -0.11 * N) < 1e-9);
  cr_assert(helpers_relerr(with.torque - film.torque, -0.11 * N * 0.0362) < 1e-9);
  /* Y-Z resolution */
  cr_assert(helpers_relerr(Fy, with.Fr * cos(ph) - with.Ft * sin(ph)) < 1e-12);
  cr_assert(helpers_relerr(Fz, with.Fr * sin(ph) + with.Ft * cos(ph)) < 1e-12);
  /* eccentricity ratio capped below 0.95, smooth and finite far out */
  cr_assert(film.eps < CAGE_EPS_MAX && film.eps > CAGE_EPS_KNEE);
  cage_land_forces(&c, &l, 3.0 * cg, 0.0, 0.0, 0.0, 523.0, 0.0, &with, &Fy,
                   &Fz);
  cr_assert(isfinite(Fy) && isfinite(Fz) && with.eps <= CAGE_EPS_MAX);
  /* cap continuous across the knee */
  cage_land a, b;
  cage_land_forces(&c0, &l, 0.85 * cg * (1 - 1e-9), 0, 0, 0, 523.0, 0, &a,
                   NULL, NULL);
  cage_land_forces(&c0, &l, 0.85 * cg * (1 + 1e-9), 0, 0, 0, 523.0, 0, &b,
                   NULL, NULL);
  cr_assert(fabs(a.Fr - b.Fr) < 1e-6 * fabs(a.Fr));
  cr_assert(fabs(a.eps - b.eps) < 1e-8);
}

Test(cage_drag, roller_drag_by_hand)
{
  lube_params l = oil();
  /* rho_e = 0.0137*950 + 0.9863*1.177 = 14.1758751 kg/m^3;
   * F = 1/2 * 1.07 * 14.1758751 * 8e-3 * 7.6e-3 * 21.7^2 = 0.2171334 N */
  cr_assert(helpers_relerr(cage_roller_drag(&l, 8e-3, 7.6e-3, 21.7), -0.2171334) <
            1e-6);
  cr_assert(helpers_relerr(cage_roller_drag(&l, 8e-3, 7.6e-3, -21.7), 0.2171334) <
            1e-6);
  cr_assert(cage_roller_drag(&l, 8e-3, 7.6e-3, 0.0) == 0.0);
}

Test(cage_windage, laminar_turbulent_and_continuity)
{
  lube_params l = oil();
  l.viscosity = 0.005;
  /* mu_e = 0.0137*0.005 + 0.9863*1.8e-5 = 8.62534e-5 Pa s.
   * laminar: w 523.6 rad/s, r 21 mm: Re = 14.17588*523.6*4.41e-4/8.62534e-5
   * = 37950; C_m = 3.87/sqrt(37950) = 0.0198658;
   * T = 1/2 C_m rho w^2 r^5 = 1.576597e-4 N m */
  cr_assert(helpers_relerr(cage_windage_torque(&l, 523.6, 0.021, 0.0), -1.576597e-4) <
            1e-6);
  cr_assert(helpers_relerr(cage_windage_torque(&l, -523.6, 0.021, 0.0), 1.576597e-4) <
            1e-6);
  /* turbulent annulus: w 1466, r 50 / 36.5 mm: Re = 602348,
   * C_m = 0.146 Re^-0.2 = 0.0101949; T = 1/2 C_m rho w^2 (r_o^5 - r_i^5)
   * = 0.03847035 N m */
  cr_assert(helpers_relerr(cage_windage_torque(&l, 1466.0, 0.05, 0.0365),
                   -0.03847035) < 1e-6);
  cr_assert(cage_windage_torque(&l, 0.0, 0.05, 0.0) == 0.0);
  /* C_m continuous through the blend (steps of 0.1 % in Re change C_m by
   * less than 0.2 %), and the pure laws outside it */
  double prev = cage_windage_coefficient(1.5e5);
  cr_assert(helpers_relerr(prev, 3.87 / sqrt(1.5e5)) < 1e-14);
  for (double Re = 1.5e5 * 1.001; Re < 6e5; Re *= 1.001) {
    const double cm = cage_windage_coefficient(Re);
    cr_assert(fabs(cm - prev) < 2e-3 * prev, "jump at Re %g", Re);
    prev = cm;
  }
  cr_assert(helpers_relerr(cage_windage_coefficient(6e5), 0.146 * pow(6e5, -0.2)) <
            1e-14);
}
