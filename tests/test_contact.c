/*
 * test_contact.c - slice-method line contact (src/contact.h) against
 * Palmgren's law, hand-computed crown profiles, finite differences and the
 * inverse.
 */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "contact.h"

/* NU1010-class roller, non-round crown numbers. */
static bearing_params roller(crown_profile crown)
{
  bearing_params b;
  memset(&b, 0, sizeof b);
  b.roller_diameter = 8e-3;
  b.roller_length = 7.6e-3;
  b.crown = crown;
  b.crown_drop = 1.37e-5;
  b.crown_flat_length = 3.8e-3;
  b.E = 206e9;
  b.nu = 0.3;
  return b;
}

static double relerr(double a, double b) { return fabs(a - b) / fabs(b); }

Test(contact_eprime, steel_on_steel)
{
  /* E' = E/(1 - nu^2) for equal bodies: 206e9/0.91 = 2.263736e11 Pa. */
  cr_assert(relerr(contact_eprime(206e9, 0.3, 206e9, 0.3), 2.2637363e11) <
            1e-7);
  /* steel on brass (E 105 GPa, nu 0.34): 2/(0.91/206e9 + 0.8844/105e9)
   * = 2/(4.41748e-12 + 8.42286e-12) = 1.55759e11 Pa. */
  cr_assert(relerr(contact_eprime(206e9, 0.3, 105e9, 0.34), 1.55759e11) <
            1e-5);
}

Test(contact_line, straight_matches_palmgren)
{
  bearing_params b = roller(CROWN_STRAIGHT);
  const double Ep = contact_eprime(b.E, b.nu, b.E, b.nu);
  contact_line c;
  contact_line_init(&c, &b, 23, Ep);
  const double delta = 7.35e-6;                 /* m                       */
  /* Palmgren, delta_mm = 3.84e-5 Q^0.9 / l_mm^0.8  =>
   * Q = (delta_mm l_mm^0.8 / 3.84e-5)^(1/0.9)   (= 2081.86 N here). */
  const double Qp = pow(7.35e-3 * pow(7.6, 0.8) / 3.84e-5, 1.0 / 0.9);
  const double Q = contact_line_load(&c, delta, NULL, NULL);
  cr_assert(relerr(Q, Qp) < 0.01, "Q %g vs Palmgren %g", Q, Qp);
  cr_assert(relerr(Qp, 2081.86) < 1e-5);
}

Test(contact_line, straight_slices_sum_exactly)
{
  bearing_params b = roller(CROWN_STRAIGHT);
  const double Ep = 2.2637e11;
  contact_line c;
  contact_line_init(&c, &b, 31, Ep);
  const double K = 0.356 * Ep * pow(7.6e-3, 8.0 / 9.0);
  cr_assert(relerr(c.K, K) < 1e-13);
  double q[GS_MAX_SLICES];
  const double delta = 4.17e-6;
  const double Q = contact_line_load(&c, delta, NULL, q);
  const double QK = K * pow(delta, 10.0 / 9.0);
  cr_assert(relerr(Q, QK) < 1e-12, "Q %.17g vs %.17g", Q, QK);
  double sum = 0.0;
  for (int k = 0; k < 31; ++k) {
    cr_assert(relerr(q[k], QK / 31.0) < 1e-12);
    sum += q[k];
  }
  cr_assert(relerr(sum, Q) < 1e-14);
  /* widths and centres */
  cr_assert(relerr(c.width, 7.6e-3 / 31.0) < 1e-14);
  cr_assert(fabs(c.x[15]) < 1e-18);
  cr_assert(relerr(c.x[30], 0.5 * 7.6e-3 - 0.5 * 7.6e-3 / 31.0) < 1e-13);
}

Test(contact_crown, logarithmic_by_hand)
{
  bearing_params b = roller(CROWN_LOG);
  cr_assert(fabs(contact_crown(&b, 0.0)) < 1e-20);
  cr_assert(relerr(contact_crown(&b, 3.8e-3), 1.37e-5) < 1e-13);
  cr_assert(relerr(contact_crown(&b, -3.8e-3), 1.37e-5) < 1e-13);
  /* x = 2.85 mm, u = 0.75: c = 1.37e-5 ln(1/(1 - 0.6321206 * 0.5625))
   * = 1.37e-5 ln(1/0.6444321) = 1.37e-5 * 0.4393857 = 6.019584e-6 m. */
  cr_assert(relerr(contact_crown(&b, 2.85e-3), 6.019584e-6) < 1e-6);
  cr_assert(relerr(contact_crown(&b, -2.85e-3), 6.019584e-6) < 1e-6);
  /* beyond the end: the end value */
  cr_assert(relerr(contact_crown(&b, 4.1e-3), 1.37e-5) < 1e-13);
}

Test(contact_crown, circular_by_hand)
{
  bearing_params b = roller(CROWN_CIRCULAR);
  /* flat |x| <= 1.9 mm */
  cr_assert(fabs(contact_crown(&b, 0.0)) < 1e-20);
  cr_assert(fabs(contact_crown(&b, 1.83e-3)) < 1e-20);
  cr_assert(relerr(contact_crown(&b, 3.8e-3), 1.37e-5) < 1e-12);
  /* a = 1.9 mm, R = (a^2 + c^2)/(2c) = (3.61e-6 + 1.8769e-10)/2.74e-5
   * = 0.1317587 m; x = 2.85 mm, xi = 0.95 mm:
   * c = R - sqrt(R^2 - xi^2) = 3.424866e-6 m. */
  cr_assert(relerr(contact_crown(&b, 2.85e-3), 3.424866e-6) < 1e-6);
  cr_assert(relerr(contact_crown(&b, -2.85e-3), 3.424866e-6) < 1e-6);
  /* straight */
  b.crown = CROWN_STRAIGHT;
  cr_assert(contact_crown(&b, 3.7e-3) == 0.0);
}

Test(contact_line, crowned_carries_less_and_derivative)
{
  const crown_profile prof[2] = {CROWN_LOG, CROWN_CIRCULAR};
  bearing_params bs = roller(CROWN_STRAIGHT);
  contact_line cs;
  contact_line_init(&cs, &bs, 24, 2.2637e11);
  for (int p = 0; p < 2; ++p) {
    bearing_params b = roller(prof[p]);
    contact_line c;
    contact_line_init(&c, &b, 24, 2.2637e11);
    const double deltas[3] = {2.3e-6, 8.9e-6, 2.71e-5};
    for (int i = 0; i < 3; ++i) {
      const double d = deltas[i];
      double dQ;
      const double Q = contact_line_load(&c, d, &dQ, NULL);
      const double Qs = contact_line_load(&cs, d, NULL, NULL);
      cr_assert(Q > 0.0 && Q < Qs, "crowned %g straight %g", Q, Qs);
      const double h = 1e-6 * d;
      const double fd = (contact_line_load(&c, d + h, NULL, NULL) -
                         contact_line_load(&c, d - h, NULL, NULL)) /
                        (2.0 * h);
      cr_assert(relerr(dQ, fd) < 1e-6, "dQ %g fd %g", dQ, fd);
    }
    /* no load at or below zero approach */
    double dQ = 1.0;
    cr_assert(contact_line_load(&c, -1.3e-6, &dQ, NULL) == 0.0);
    cr_assert(dQ == 0.0);
  }
}

Test(contact_line, approach_round_trip)
{
  const crown_profile prof[3] = {CROWN_STRAIGHT, CROWN_LOG, CROWN_CIRCULAR};
  const double loads[4] = {3.7, 412.9, 1873.0, 9264.0};
  for (int p = 0; p < 3; ++p) {
    bearing_params b = roller(prof[p]);
    contact_line c;
    contact_line_init(&c, &b, 17, 2.2637e11);
    for (int i = 0; i < 4; ++i) {
      const double d = contact_line_approach(&c, loads[i]);
      const double Q = contact_line_load(&c, d, NULL, NULL);
      cr_assert(relerr(Q, loads[i]) < 1e-10, "profile %d Q %g got %g", p,
                loads[i], Q);
    }
    cr_assert(contact_line_load(&c, contact_line_approach(&c, 0.0), NULL,
                                NULL) == 0.0);
  }
  /* straight: closed form (Q/K)^0.9 */
  bearing_params b = roller(CROWN_STRAIGHT);
  contact_line c;
  contact_line_init(&c, &b, 5, 2.2637e11);
  cr_assert(relerr(contact_line_approach(&c, 412.9), pow(412.9 / c.K, 0.9)) <
            1e-13);
}

Test(contact_damped, continuous_and_never_tensile)
{
  const double m = 2.9e-3, zeta = 0.083, smooth = 1.1e-7;
  const double K = 1.7e9 / 1.0;                 /* N/m^(10/9)              */
  /* continuity at delta = 0 from above, for closing and opening rates */
  const double rates[2] = {0.37, -0.37};
  for (int r = 0; r < 2; ++r) {
    /* F(delta) >= 0, falling to 0 as delta -> 0+ (monotonically while
     * closing), and 0 at delta = 0 */
    double prev = HUGE_VAL;
    for (int i = 7; i <= 16; ++i) {
      const double d = 3.3 * pow(10.0, -(double)i);
      double dk;
      const double Q = K * contact_pow109(d, &dk);
      const double F = contact_damped(Q, K * dk, d, rates[r], m, zeta, smooth);
      cr_assert(F >= 0.0, "F %g at %g", F, d);
      if (rates[r] > 0.0)
        cr_assert(F < prev, "F %g at %g not below %g", F, d, prev);
      prev = F;
    }
    cr_assert(contact_damped(0.0, 0.0, 0.0, rates[r], m, zeta, smooth) == 0.0);
    /* and F -> 0 as delta -> 0+ */
    double dk;
    const double d = 1e-15;
    const double F = contact_damped(K * contact_pow109(d, &dk), K * dk, d,
                                    rates[r], m, zeta, smooth);
    cr_assert(F < 1e-6);
  }
  /* never tensile: fast separation at full damping */
  double dk;
  const double d = 3.3e-6;
  const double Q = K * contact_pow109(d, &dk);
  cr_assert(contact_damped(Q, K * dk, d, -1e4, m, zeta, smooth) == 0.0);
  /* full damping beyond the onset: Q + 2 zeta sqrt(k m) v, by hand */
  const double v = 0.0213;
  const double expect = Q + 2.0 * zeta * sqrt(K * dk * m) * v;
  cr_assert(relerr(contact_damped(Q, K * dk, d, v, m, zeta, smooth), expect) <
            1e-14);
  /* half-way in the onset the fade is 1/2 */
  const double dh = 0.5 * smooth;
  const double Qh = K * contact_pow109(dh, &dk);
  const double eh = Qh + 0.5 * 2.0 * zeta * sqrt(K * dk * m) * v;
  cr_assert(relerr(contact_damped(Qh, K * dk, dh, v, m, zeta, smooth), eh) <
            1e-14);
  cr_assert(contact_damped(0.0, 0.0, -2e-7, 5.0, m, zeta, smooth) == 0.0);
}

Test(contact_pow109, values)
{
  double d;
  cr_assert(relerr(contact_pow109(3.71e-6, &d), pow(3.71e-6, 10.0 / 9.0)) <
            1e-14);
  cr_assert(relerr(d, (10.0 / 9.0) * pow(3.71e-6, 1.0 / 9.0)) < 1e-14);
  cr_assert(contact_pow109(0.0, &d) == 0.0 && d == 0.0);
  cr_assert(contact_pow109(-1.0, NULL) == 0.0);
}

Test(contact_line, tilt_consistent_and_moment)
{
  bearing_params b = roller(CROWN_LOG);
  contact_line c;
  contact_line_init(&c, &b, 19, 2.2637e11);
  for (int k = 0; k < 19; ++k)
    cr_assert(c.x[18 - k] == -c.x[k] && c.crown[18 - k] == c.crown[k]);
  double dQ0, dQ1, M;
  const double d = 1.13e-5;
  const double Q0 = contact_line_load(&c, d, &dQ0, NULL);
  const double Q1 = contact_line_load_tilt(&c, d, 0.0, &dQ1, &M, NULL);
  cr_assert(relerr(Q1, Q0) < 1e-13 && relerr(dQ1, dQ0) < 1e-13);
  cr_assert(fabs(M) < 1e-12 * Q0 * 3.8e-3);
  /* a positive tilt loads the +x end: positive moment, mirror image of -tilt */
  double Mp, Mm;
  const double Qp = contact_line_load_tilt(&c, d, 1.7e-3, NULL, &Mp, NULL);
  const double Qm = contact_line_load_tilt(&c, d, -1.7e-3, NULL, &Mm, NULL);
  cr_assert(Mp > 0.0 && relerr(Mm, -Mp) < 1e-12 && relerr(Qm, Qp) < 1e-12);
  /* moment by hand from the slice loads */
  double q[GS_MAX_SLICES], Ms = 0.0;
  contact_line_load_tilt(&c, d, 1.7e-3, NULL, NULL, q);
  for (int k = 0; k < 19; ++k)
    Ms += q[k] * (-3.8e-3 + ((double)k + 0.5) * 7.6e-3 / 19.0);
  cr_assert(relerr(Mp, Ms) < 1e-9);
}
