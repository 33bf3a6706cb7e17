/*
 * test_contact.c - slice-method line contact (src/physics/contact.h) against
 * Palmgren's law, hand-computed crown profiles, finite differences and the
 * inverse.
 */
#include "helpers.h"
#include <criterion/criterion.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "physics/contact.h"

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


Test(contact_eprime, steel_on_steel)
{
  /* E' = E/(1 - nu^2) for equal bodies: 206e9/0.91 = 2.263736e11 Pa. */
  cr_assert(helpers_relerr(contact_eprime(206e9, 0.3, 206e9, 0.3), 2.2637363e11) <
            1e-7);
  /* steel on brass (E 105 GPa, nu 0.34): 2/(0.91/206e9 + 0.8844/105e9)
   * = 2/(4.41748e-12 + 8.42286e-12) = 1.55759e11 Pa. */
  cr_assert(helpers_relerr(contact_eprime(206e9, 0.3, 105e9, 0.34), 1.55759e11) <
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
  cr_assert(helpers_relerr(Q, Qp) < 0.01, "Q %g vs Palmgren %g", Q, Qp);
  cr_assert(helpers_relerr(Qp, 2081.86) < 1e-5);
}

Test(contact_line, straight_slices_sum_exactly)
{
  bearing_params b = roller(CROWN_STRAIGHT);
  const double Ep = 2.2637e11;
  contact_line c;
  contact_line_init(&c, &b, 31, Ep);
  const double K = 0.356 * Ep * pow(7.6e-3, 8.0 / 9.0);
  cr_assert(helpers_relerr(c.K, K) < 1e-13);
  double q[GS_MAX_SLICES];
  const double delta = 4.17e-6;
  const double Q = contact_line_load(&c, delta, NULL, q);
  const double QK = K * pow(delta, 10.0 / 9.0);
  cr_assert(helpers_relerr(Q, QK) < 1e-12, "Q %.17g vs %.17g", Q, QK);
  double sum = 0.0;
  for (int k = 0; k < 31; ++k) {
    cr_assert(helpers_relerr(q[k], QK / 31.0) < 1e-12);
    sum += q[k];
  }
  cr_assert(helpers_relerr(sum, Q) < 1e-14);
  /* widths and centres */
  cr_assert(helpers_relerr(c.width, 7.6e-3 / 31.0) < 1e-14);
  cr_assert(fabs(c.x[15]) < 1e-18);
  cr_assert(helpers_relerr(c.x[30], 0.5 * 7.6e-3 - 0.5 * 7.6e-3 / 31.0) < 1e-13);
}

Test(contact_crown, logarithmic_by_hand)
{
  bearing_params b = roller(CROWN_LOG);
  cr_assert(fabs(contact_crown(&b, 0.0)) < 1e-20);
  cr_assert(helpers_relerr(contact_crown(&b, 3.8e-3), 1.37e-5) < 1e-13);
  cr_assert(helpers_relerr(contact_crown(&b, -3.8e-3), 1.37e-5) < 1e-13);
  /* x = 2.85 mm, u = 0.75: c = 1.37e-5 ln(1/(1 - 0.6321206 * 0.5625))
   * = 1.37e-5 ln(1/0.6444321) = 1.37e-5 * 0.4393857 = 6.019584e-6 m. */
  cr_assert(helpers_relerr(contact_crown(&b, 2.85e-3), 6.019584e-6) < 1e-6);
  cr_assert(helpers_relerr(contact_crown(&b, -2.85e-3), 6.019584e-6) < 1e-6);
  /* beyond the end: the end value */
  cr_assert(helpers_relerr(contact_crown(&b, 4.1e-3), 1.37e-5) < 1e-13);
}

Test(contact_crown, circular_by_hand)
{
  bearing_params b = roller(CROWN_CIRCULAR);
  /* flat |x| <= 1.9 mm */
  cr_assert(fabs(contact_crown(&b, 0.0)) < 1e-20);
  cr_assert(fabs(contact_crown(&b, 1.83e-3)) < 1e-20);
  cr_assert(helpers_relerr(contact_crown(&b, 3.8e-3), 1.37e-5) < 1e-12);
  /* a = 1.9 mm, R = (a^2 + c^2)/(2c) = (3.61e-6 + 1.8769e-10)/2.74e-5
   * = 0.1317587 m; x = 2.85 mm, xi = 0.95 mm:
   * c = R - sqrt(R^2 - xi^2) = 3.424866e-6 m. */
  cr_assert(helpers_relerr(contact_crown(&b, 2.85e-3), 3.424866e-6) < 1e-6);
  cr_assert(helpers_relerr(contact_crown(&b, -2.85e-3), 3.424866e-6) < 1e-6);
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
      cr_assert(helpers_relerr(dQ, fd) < 1e-6, "dQ %g fd %g", dQ, fd);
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
      cr_assert(helpers_relerr(Q, loads[i]) < 1e-10, "profile %d Q %g got %g", p,
                loads[i], Q);
    }
    cr_assert(contact_line_load(&c, contact_line_approach(&c, 0.0), NULL,
                                NULL) == 0.0);
  }
  /* straight: closed form (Q/K)^0.9 */
  bearing_params b = roller(CROWN_STRAIGHT);
  contact_line c;
  contact_line_init(&c, &b, 5, 2.2637e11);
  cr_assert(helpers_relerr(contact_line_approach(&c, 412.9), pow(412.9 / c.K, 0.9)) <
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
  cr_assert(helpers_relerr(contact_damped(Q, K * dk, d, v, m, zeta, smooth), expect) <
            1e-14);
  /* half-way in the onset the fade is 1/2 */
  const double dh = 0.5 * smooth;
  const double Qh = K * contact_pow109(dh, &dk);
  const double eh = Qh + 0.5 * 2.0 * zeta * sqrt(K * dk * m) * v;
  cr_assert(helpers_relerr(contact_damped(Qh, K * dk, dh, v, m, zeta, smooth), eh) <
            1e-14);
  cr_assert(contact_damped(0.0, 0.0, -2e-7, 5.0, m, zeta, smooth) == 0.0);
}

Test(contact_pow109, values)
{
  double d;
  cr_assert(helpers_relerr(contact_pow109(3.71e-6, &d), pow(3.71e-6, 10.0 / 9.0)) <
            1e-14);
  cr_assert(helpers_relerr(d, (10.0 / 9.0) * pow(3.71e-6, 1.0 / 9.0)) < 1e-14);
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
  cr_assert(helpers_relerr(Q1, Q0) < 1e-13 && helpers_relerr(dQ1, dQ0) < 1e-13);
  /* the moment is summed pairwise over mirrored slices (contact_odd_sum):
   * 0 exactly, or the spatial model's roller tilt and skew would start from
   * its residue at zero misalignment (docs/model.md section 12) */
  cr_assert(M == 0.0, "moment at zero tilt %g N m", M);
  /* a positive tilt loads the +x end: positive moment, mirror image of -tilt */
  double Mp, Mm;
  const double Qp = contact_line_load_tilt(&c, d, 1.7e-3, NULL, &Mp, NULL);
  const double Qm = contact_line_load_tilt(&c, d, -1.7e-3, NULL, &Mm, NULL);
  cr_assert(Mp > 0.0 && helpers_relerr(Mm, -Mp) < 1e-12 && helpers_relerr(Qm, Qp) < 1e-12);
  /* The moment is the exact integral of x q(x) (not sum q_k x_k): it lies
   * within the slice-centre sum's error of it, and it is the tilt
   * derivative of the potential (finite differences, below). */
  double q[GS_MAX_SLICES], Ms = 0.0;
  contact_line_load_tilt(&c, d, 1.7e-3, NULL, NULL, q);
  for (int k = 0; k < 19; ++k)
    Ms += q[k] * (-3.8e-3 + ((double)k + 0.5) * 7.6e-3 / 19.0);
  cr_assert(helpers_relerr(Mp, Ms) < 1e-2, "M %g, centre sum %g", Mp, Ms);
  const double ht = 1e-7, hd = 1e-6 * d;
  const double Mfd = (contact_line_potential(&c, d, 1.7e-3 + ht) -
                      contact_line_potential(&c, d, 1.7e-3 - ht)) /
                     (2.0 * ht);
  const double Qfd = (contact_line_potential(&c, d + hd, 1.7e-3) -
                      contact_line_potential(&c, d - hd, 1.7e-3)) /
                     (2.0 * hd);
  cr_assert(helpers_relerr(Mfd, Mp) < 1e-6, "M %.10g vs dV/dtilt %.10g", Mp, Mfd);
  cr_assert(helpers_relerr(Qfd, Qp) < 1e-6, "Q %.10g vs dV/ddelta %.10g", Qp, Qfd);
}

/* -- exact slice integrals ------------------------------------------ */

/* Composite Simpson (n even) of K/l <d0 + s (x - x0)>^(10/9) over [xa, xb]
 * for an approach linear in x, split at its root so that each piece is
 * smooth inside (the x^(10/9) endpoint costs ~ h^(19/9): 1e-11 here). */
static double quad_linear(double K, double l, double xa, double xb,
                          double aa, double ab)
{
  double lo = xa, hi = xb;
  if (aa <= 0.0 && ab <= 0.0)
    return 0.0;
  if (aa < 0.0)
    lo = xa + (xb - xa) * (-aa) / (ab - aa);
  if (ab < 0.0)
    hi = xa + (xb - xa) * aa / (aa - ab);
  const int n = 200000;
  const double h = (hi - lo) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double x = lo + h * i;
    const double a = aa + (ab - aa) * (x - xa) / (xb - xa);
    const double g = a > 0.0 ? pow(a, 10.0 / 9.0) : 0.0;
    sum += g * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return K / l * sum * h / 3.0;
}

Test(contact_exact, slice_load_matches_quadrature)
{
  /* each slice against Simpson on its chord (the node values) */
  const crown_profile prof[2] = {CROWN_LOG, CROWN_CIRCULAR};
  const int counts[2] = {7, 8};
  const double deltas[2] = {4.33e-6, 1.171e-5};
  const double tilts[2] = {0.0, 1.3e-3};
  for (int p = 0; p < 2; ++p)
    for (int ic = 0; ic < 2; ++ic)
      for (int id = 0; id < 2; ++id)
        for (int it = 0; it < 2; ++it) {
          bearing_params b = roller(prof[p]);
          const int N = counts[ic];
          contact_line c;
          contact_line_init(&c, &b, N, 2.2637e11);
          cr_assert(c.nodes == N + 1);
          double q[GS_MAX_SLICES], qt[GS_MAX_SLICES];
          const double d = deltas[id], l = b.roller_length, w = l / N;
          const double t = tilts[it];
          double Q = contact_line_load(&c, d, NULL, q);
          Q = contact_line_load_tilt(&c, d, t, NULL, NULL, qt);
          double sum = 0.0;
          int touching = 0;
          for (int k = 0; k < N; ++k) {
            const double xa = -0.5 * l + k * w, xb = xa + w;
            cr_assert(fabs(c.node_x[k] - xa) < 1e-15);
            const double qq =
                quad_linear(c.K, l, xa, xb, d + t * xa - c.node_crown[k],
                            d + t * xb - c.node_crown[k + 1]);
            if (qq > 0.0) {
              ++touching;
              cr_assert(helpers_relerr(qt[k], qq) < 1e-9,
                        "p %d N %d k %d t %g: %.12g vs %.12g", p, N, k, t,
                        qt[k], qq);
              if (t == 0.0)
                cr_assert(helpers_relerr(q[k], qq) < 1e-9);
            } else {
              cr_assert(qt[k] == 0.0);
            }
            sum += qt[k];
          }
          cr_assert(helpers_relerr(sum, Q) < 1e-13);
          cr_assert(touching >= 2);
        }
}

Test(contact_exact, nodes_keep_slice_mean_crown)
{
  /* (c_a + c_b)/2 = mean of c over the slice, by a fine midpoint rule:
   * exact for a quadratic, so the log crown misses by O(w^4) */
  bearing_params b = roller(CROWN_LOG);
  const int N = 10;
  contact_line c;
  contact_line_init(&c, &b, N, 2.2637e11);
  const double l = b.roller_length, w = l / N;
  for (int k = 0; k < N; ++k) {
    double mean = 0.0;
    for (int i = 0; i < 20000; ++i)
      mean += contact_crown(&b, -0.5 * l + k * w + (i + 0.5) * w / 20000) /
              20000;
    const double chord = 0.5 * (c.node_crown[k] + c.node_crown[k + 1]);
    /* the end slices (one-sided correction, steepest crown) less so */
    const int edge = k <= 1 || k >= N - 2;
    const double tol = edge ? 1e-2 : 1e-3;
    cr_assert(fabs(chord - mean) < tol * b.crown_drop, "k %d: %g vs %g", k,
              chord, mean);
    /* the plain chord of c is off by about c'' w^2/12 > 0 */
    const double plain = 0.5 * (contact_crown(&b, -0.5 * l + k * w) +
                                contact_crown(&b, -0.5 * l + (k + 1) * w));
    if (!edge)
      cr_assert(plain - mean > 3.0 * fabs(chord - mean), "k %d", k);
  }
}

/* Continuous law (K/l) int <delta - c(x)>^(10/9) dx over the whole roller
 * with the true crown (midpoint rule, 4e5 points), and the former slice
 * rule (K/N) sum <delta - c(x_k)>^(10/9) at the slice centres. */
static double load_continuous(const bearing_params *b, double K, double d)
{
  const int M = 400000;
  const double l = b->roller_length;
  double s = 0.0;
  for (int i = 0; i < M; ++i) {
    const double a = d - contact_crown(b, -0.5 * l + (i + 0.5) * l / M);
    if (a > 0.0)
      s += pow(a, 10.0 / 9.0);
  }
  return K * s / M;
}

static double load_midpoint(const bearing_params *b, double K, int N,
                            double d)
{
  const double l = b->roller_length;
  double s = 0.0;
  for (int k = 0; k < N; ++k) {
    const double a = d - contact_crown(b, -0.5 * l + (k + 0.5) * l / N);
    if (a > 0.0)
      s += pow(a, 10.0 / 9.0);
  }
  return K * s / N;
}

Test(contact_exact, crowned_total_converges_with_slices)
{
  /* validation study's case (docs/validation.md 1.3): log crown 5 um,
   * l = 7.6 mm, the most loaded roller at about 1.06 um; plus a lighter
   * roller at 0.47 um */
  bearing_params b = roller(CROWN_LOG);
  b.crown_drop = 5e-6;
  const double dl[2] = {1.063e-6, 0.471e-6};
  for (int i = 0; i < 2; ++i) {
    const double d = dl[i];
    contact_line c6, c48;
    contact_line_init(&c6, &b, 6, 2.2637e11);
    contact_line_init(&c48, &b, 48, 2.2637e11);
    const double K = c6.K;
    const double Qc = load_continuous(&b, K, d);
    const double Q6 = contact_line_load(&c6, d, NULL, NULL);
    const double Q48 = contact_line_load(&c48, d, NULL, NULL);
    const double M6 = load_midpoint(&b, K, 6, d);
    const double M48 = load_midpoint(&b, K, 48, d);
    cr_log_info("delta %g: continuous %.6g; exact-slice 6: %.6g (%+.2e) "
                "48: %.6g (%+.2e); midpoint 6: %.6g (%+.2e) 48: %.6g "
                "(%+.2e); 6 vs 48: exact %.2e, midpoint %.2e",
                d, Qc, Q6, Q6 / Qc - 1, Q48, Q48 / Qc - 1, M6, M6 / Qc - 1,
                M48, M48 / Qc - 1, helpers_relerr(Q6, Q48), helpers_relerr(M6, M48));
    contact_line c10, c16;
    contact_line_init(&c10, &b, 10, 2.2637e11);
    contact_line_init(&c16, &b, 16, 2.2637e11);
    const double Q10 = contact_line_load(&c10, d, NULL, NULL);
    const double Q16 = contact_line_load(&c16, d, NULL, NULL);
    const double M10 = load_midpoint(&b, K, 10, d);
    const double M16 = load_midpoint(&b, K, 16, d);
    cr_log_info("  vs continuous: exact 10 %+.2e 16 %+.2e; midpoint 10 "
                "%+.2e 16 %+.2e",
                Q10 / Qc - 1, Q16 / Qc - 1, M10 / Qc - 1, M16 / Qc - 1);
    /* second order in w: 48 slices within 1e-4 of the continuous law,
     * where the midpoint rule is off by 3e-4 (1.063 um) */
    cr_assert(helpers_relerr(Q48, Qc) < 1e-4, "48: %g vs %g", Q48, Qc);
    cr_assert(helpers_relerr(Q16, Qc) < 2e-3, "16: %g", helpers_relerr(Q16, Qc));
    cr_assert(helpers_relerr(Q10, Qc) < 1e-3 && helpers_relerr(Q10, Qc) < 0.5 * helpers_relerr(M10, Qc),
              "10: %g", helpers_relerr(Q10, Qc));
    /* 6 slices: the crown's contact spans about three of them */
    cr_assert(helpers_relerr(Q6, Q48) < 6e-2 && helpers_relerr(Q6, Q48) < helpers_relerr(M6, M48),
              "6 vs 48: %g", helpers_relerr(Q6, Q48));
  }
}


Test(contact_exact, stiffness_continuous_at_slice_engagement)
{
  /* delta* = the node crown where slice 2 (and its mirror) first touches,
   * 10 slices of the 5 um log crown: one-sided difference quotients of Q
   * on both sides of delta* agree with dQ/ddelta there (the new slice
   * adds ~ h^(19/9)), whereas the former rule, engaged at its slice's
   * centre crown c_k, jumps by (K/N) 2 h^(1/9) in the same quotients. */
  bearing_params b = roller(CROWN_LOG);
  b.crown_drop = 5e-6;
  const int N = 10;
  contact_line c;
  contact_line_init(&c, &b, N, 2.2637e11);
  const double ds = c.node_crown[2], h = 1e-12;
  cr_assert(ds > c.node_crown[3] && ds < c.node_crown[1]);
  double k0, km, kp;
  const double Q0 = contact_line_load(&c, ds, &k0, NULL);
  const double fl = (Q0 - contact_line_load(&c, ds - h, &km, NULL)) / h;
  const double fr = (contact_line_load(&c, ds + h, &kp, NULL) - Q0) / h;
  cr_assert(helpers_relerr(fl, k0) < 1e-5 && helpers_relerr(fr, k0) < 1e-5,
            "left %.10g right %.10g dQ %.10g", fl, fr, k0);
  cr_assert(helpers_relerr(kp, km) < 1e-5, "dQ %.10g -> %.10g", km, kp);
  /* the former midpoint law at delta = c(x_2) */
  const double K = c.K, cm = contact_crown(&b, c.x[2]);
  const double Mm = load_midpoint(&b, K, N, cm - h);
  const double M0 = load_midpoint(&b, K, N, cm);
  const double Mp = load_midpoint(&b, K, N, cm + h);
  const double jump = ((Mp - M0) - (M0 - Mm)) / h;
  /* two mirrored slices switching on: 2 (K/N) h^(1/9) */
  const double expect = 2.0 * K / N * pow(h, 1.0 / 9.0);
  cr_assert(helpers_relerr(jump, expect) < 0.05, "jump %g expect %g", jump, expect);
  cr_assert(jump > 0.02 * (M0 - Mm) / h, "jump %g of %g", jump,
            (M0 - Mm) / h);
}

Test(contact_exact, straight_roller_still_palmgren)
{
  bearing_params b = roller(CROWN_STRAIGHT);
  const int counts[3] = {1, 12, 48};
  for (int i = 0; i < 3; ++i) {
    contact_line c;
    contact_line_init(&c, &b, counts[i], 2.2637e11);
    const double d = 3.19e-6;
    double dQ, dQt, M, q[GS_MAX_SLICES];
    const double Q = contact_line_load(&c, d, &dQ, q);
    const double Qt = contact_line_load_tilt(&c, d, 0.0, &dQt, &M, NULL);
    const double QK = c.K * pow(d, 10.0 / 9.0);
    cr_assert(helpers_relerr(Q, QK) < 1e-13 && helpers_relerr(Qt, QK) < 1e-13);
    cr_assert(helpers_relerr(dQ, (10.0 / 9.0) * QK / d) < 1e-13);
    cr_assert(fabs(M) < 1e-13 * Q * 3.8e-3);
    for (int k = 0; k < counts[i]; ++k)
      cr_assert(helpers_relerr(q[k], QK / counts[i]) < 1e-13);
    cr_assert(helpers_relerr(contact_line_potential(&c, d, 0.0),
                     (9.0 / 19.0) * QK * d) < 1e-13);
  }
}

Test(contact_exact, lead_approach_is_where_the_load_starts)
{
  /* 4 slices of the default 5 um log crown (flat 3.8 of 7.6 mm): the
   * chord correction puts the centre node below the profile, so the
   * contact carries load at a negative centre approach.  The lead approach
   * is zero exactly where Q starts, and a damped force fed with it is
   * continuous; fed with the centre approach it would jump by Q(0). */
  bearing_params b = roller(CROWN_LOG);
  b.crown_drop = 5e-6;
  contact_line c;
  contact_line_init(&c, &b, 4, 2.2637e11);
  double mn = c.node_crown[0];
  for (int j = 1; j < c.nodes; j++)
    mn = fmin(mn, c.node_crown[j]);
  cr_assert_eq(c.onset, mn);
  cr_assert_lt(c.onset, 0.0, "centre node crown %g", c.onset);
  const double Q0 = contact_line_load(&c, 0.0, NULL, NULL);
  cr_assert_gt(Q0, 0.1, "Q(0) = %g N", Q0);
  const double h = 1e-13;
  cr_assert_eq(contact_line_load(&c, c.onset - h, NULL, NULL), 0.0);
  cr_assert_gt(contact_line_load(&c, c.onset + h, NULL, NULL), 0.0);
  cr_assert_eq(contact_line_lead(&c, 0.0, 0.0), -c.onset);
  /* damped force, closing at 0.013 m/s, 1.1 g roller, zeta 0.07, 10 nm
   * fade: continuous at the onset, and at delta = 0 it carries Q(0) plus
   * the faded damping, not 0 */
  double k;
  const double d = 1e-12;
  const double Qd = contact_line_load(&c, c.onset + d, &k, NULL);
  const double Fd = contact_damped(Qd, k, contact_line_lead(&c, c.onset + d, 0.0), 0.013, 1.1e-3,
                                   0.07, 1e-8);
  cr_assert_lt(Fd, 1e-9, "force just past the onset %g N", Fd);
  const double F0 = contact_damped(Q0, 1.0, contact_line_lead(&c, 0.0, 0.0), 0.0, 1.1e-3, 0.07,
                                   1e-8);
  cr_assert_eq(F0, Q0);
  /* tilted: the lead is the deepest node, found by hand at the +x end */
  const double tilt = 3.1e-5;
  double lead = -1.0;
  for (int j = 0; j < c.nodes; j++)
    lead = fmax(lead, 2e-7 + tilt * c.node_x[j] - c.node_crown[j]);
  cr_assert_eq(contact_line_lead(&c, 2e-7, tilt), lead);
  cr_assert_eq(contact_line_load_tilt(&c, -lead + 2e-7 - 1e-13, tilt, NULL, NULL, NULL), 0.0);
}

/* contact_root9 against exp(log(a)/9) and the ninth power over the whole
 * normal range (every r = e mod 9 and every table interval, both ends of
 * each), and at the approaches the model meets (1e-12 .. 1e-4 m). */
Test(contact_root9, within_3_ulp_of_the_ninth_root)
{
  double worst = 0.0;
  unsigned long seed = 2385u;
  for (int n = 0; n < 200000; n++) {
    seed = seed * 6364136223846793005ul + 1442695040888963407ul;
    double a;
    if (n % 2) {
      a = ldexp(1.0 + (double)(seed >> 11) * 0x1.0p-53, (int)((seed >> 3) % 2040u) - 1021);
    } else {
      a = 1e-12 * pow(1e8, (double)(seed >> 11) * 0x1.0p-53);
    }
    const double r = contact_root9(a);
    const long double r9 = powl((long double)r, 9.0L);
    const double rel = (double)fabsl(r9 / (long double)a - 1.0L) / 9.0;
    if (rel > worst) worst = rel;
    const double ref = exp(log(a) / 9.0);
    /* exp(log(a)/9) itself carries the rounding of log(a)/9, |log a|/9 ulp of 1 */
    cr_assert(fabs(r / ref - 1.0) < 4.0 * DBL_EPSILON * (1.0 + fabs(log(a)) / 9.0),
              "a = %a: %a against exp/log %a", a, r, ref);
  }
  cr_assert(worst < 3.0 * DBL_EPSILON, "worst relative error %g", worst);
  cr_assert(contact_root9(1.0) == 1.0);
  cr_assert(contact_root9(512.0) == 2.0);
  cr_assert(fabs(contact_root9(0x1p-1070) / exp(log(0x1p-1070) / 9.0) - 1.0) < 4.0 * DBL_EPSILON);
}

/* contact_line_max_slice equals the largest slice of contact_line_load
 * (the central slice for the crowns that fall towards the centre), for
 * even and odd slice counts, every crown, from first touch to heavy load. */
Test(contact_line, max_slice_is_the_largest_slice)
{
  static const crown_profile crowns[] = {CROWN_LOG, CROWN_CIRCULAR, CROWN_STRAIGHT};
  static const int ns[] = {1, 4, 7, 16, 17};
  for (size_t c = 0; c < sizeof crowns / sizeof crowns[0]; c++)
    for (size_t s = 0; s < sizeof ns / sizeof ns[0]; s++) {
      bearing_params b = roller(crowns[c]);
      contact_line ln;
      contact_line_init(&ln, &b, ns[s], contact_eprime(b.E, b.nu, b.E, b.nu));
      /* the default log crown falls to the centre (the short cut is taken);
       * a circular crown at 4 slices does not (the chord correction lowers
       * its flat centre's edge nodes): the full scan then */
      if (crowns[c] == CROWN_LOG) cr_assert(ln.centre_max, "%d slices", ns[s]);
      for (int i = 0; i <= 60; i++) {
        const double delta = ln.onset + 2.385e-7 * (double)i * (double)i / 36.0;
        double q[GS_MAX_SLICES];
        (void)contact_line_load(&ln, delta, NULL, q);
        double qmax = 0.0;
        for (int k = 0; k < ns[s]; k++) qmax = fmax(qmax, q[k]);
        cr_assert(contact_line_max_slice(&ln, delta) == qmax, "crown %d, %d slices, delta %g: %a against %a",
                  (int)crowns[c], ns[s], delta, contact_line_max_slice(&ln, delta), qmax);
      }
    }
}
