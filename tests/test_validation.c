/*
 * test_validation.c - cheap assertions behind the trends and the convergence
 * study of docs/validation.md (no dynamic simulation: those are the studies
 * in results/).
 *
 * 1. Slice convergence of a crowned roller (src/physics/contact.h, MODEL.md
 *    section 4): the contact stiffness k(delta) = dQ/ddelta of N slices
 *    against the continuous slice law, written out here as a 4000-point
 *    midpoint rule of (K_l / l) int <delta - c(x)>^(10/9) dx with the
 *    logarithmic crown c = c_e ln(1 / (1 - (1 - 1/e) u^2)), u = 2|x|/l.
 *    Its rms deviation over the approaches of the reference point
 *    (0.05..1.1 um) falls faster than first order in 1/N: the exact
 *    per-slice integral (contact.h) leaves only the linear crown across a
 *    slice.  At N = 10 it stays below a quarter of the centre-point slice
 *    rule's, whose first-order numbers come independently from
 *    results/convergence/slice_stiffness.py: 0.143 (N = 10), 0.055 (24),
 *    0.019 (64) (docs/validation.md section 1).
 * 2. The GES stiffness trends (src/physics/ges.h, MODEL.md section 9) used to
 *    explain the H, H', alpha studies: H' enters only through the beam
 *    radius R = D_i/2 + t_s + H' + H/2 (moving H' by d and D_i by -2 d
 *    leaves the beam unchanged), and over the design box the radial
 *    stiffness ratio is ranked H > alpha > H' (seed: H matters more than
 *    alpha, alpha more than H').
 * 3. The first ring mode on the beams rises with n (src/physics/ring.h).
 */
#include "io/config.h"
#include "physics/contact.h"
#include "physics/ges.h"
#include "physics/params.h"
#include "physics/ring.h"

#include <criterion/criterion.h>
#include <math.h>

/* rms relative deviation of the N-slice stiffness from the continuous law */
static double slice_dev(int N)
{
  gs_params p;
  cfg_defaults(&p);
  bearing_params b = p.bearing;
  b.crown = CROWN_LOG;
  b.crown_drop = 5e-6;
  b.roller_length = 7.6e-3;
  const double Ep = contact_eprime(b.E, b.nu, b.E, b.nu);
  contact_line c;
  contact_line_init(&c, &b, N, Ep);
  const double l = b.roller_length, ce = b.crown_drop, Kl = contact_line_stiffness(Ep, l);
  const int M = 4000;
  double s2 = 0.0;
  int cnt = 0;
  for (int i = 0; i <= 525; i++) {
    const double delta = 50e-9 + 2e-9 * (double)i;
    double kc = 0.0;
    for (int m = 0; m < M; m++) {
      const double u = fabs(-1.0 + (2.0 * m + 1.0) / M);
      const double d = delta - ce * log(1.0 / (1.0 - (1.0 - exp(-1.0)) * u * u));
      if (d > 0) kc += (10.0 / 9.0) * pow(d, 1.0 / 9.0) / M;
    }
    kc *= Kl;
    double k = 0.0;
    contact_line_load(&c, delta, &k, NULL);
    s2 += (k / kc - 1.0) * (k / kc - 1.0);
    cnt++;
  }
  return sqrt(s2 / cnt);
}

Test(validation_slices, crowned_stiffness_converges_with_exact_slices)
{
  /* The rms deviation of the crowned contact's stiffness dQ/ddelta from the
   * continuous law over light to moderate approaches.  With the centre-point
   * slice rule each slice switched on as a step (docs/validation.md 1.3):
   * 0.143 at N = 10, 0.055 at 24, first order in 1/N.  The exact per-slice
   * integral (contact.h) makes the stiffness continuous; what remains is
   * the linear crown across a slice: second order. */
  const double d10 = slice_dev(10), d24 = slice_dev(24), d48 = slice_dev(48);
  cr_log_info("stiffness rms deviation: N=10 %g, 24 %g, 48 %g", d10, d24, d48);
  cr_assert_lt(d10, 0.143 / 4.0, "N = 10: %g", d10);
  cr_assert(d48 < d24 && d24 < d10);
  /* faster than first order: halving the slice width cuts it by > 2.5x */
  cr_assert_lt(d48, d24 / 2.5, "N = 24: %g, N = 48: %g", d24, d48);
}

static ges_params design(double H, double Hp, double alpha_deg, int n, double Di)
{
  gs_params p;
  cfg_defaults(&p);
  ges_params g = p.ges;
  g.arc_count = n;
  g.beam_thickness = H;
  g.groove_gap = Hp;
  g.transition_angle = alpha_deg * M_PI / 180.0;
  g.bore = Di;
  return g;
}

static double k_radial(ges_params g)
{
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK, "%s", e.msg);
  return ges_radial_stiffness_closed(&b, g.arc_count);
}

Test(validation_ges, groove_gap_acts_through_the_radius_only)
{
  const double H = 0.437e-3, a = 2.31;
  ges_beam b1, b2;
  gs_error e;
  ges_params g1 = design(H, 0.613e-3, a, 23, 80e-3);
  ges_params g2 = design(H, 1.377e-3, a, 23, 80e-3 - 2.0 * (1.377e-3 - 0.613e-3));
  cr_assert_eq(ges_beam_init(&g1, &b1, &e), GS_OK);
  cr_assert_eq(ges_beam_init(&g2, &b2, &e), GS_OK);
  cr_assert_float_eq(b1.R, b2.R, 1e-15);
  cr_assert(fabs(b1.k_chord / b2.k_chord - 1.0) < 1e-12);
  cr_assert(fabs(b1.k_bisector / b2.k_bisector - 1.0) < 1e-12);
}

Test(validation_ges, stiffness_ranking_H_alpha_Hp)
{
  /* ratio of the radial stiffness between the ends of each design range,
   * the others at the default design.  The expected ratios are copied from
   * results/stiffness.csv, the program's own output: they pin a regression
   * and are not a validation (the ranking below is the seed's claim) */
  const double D = 80e-3;
  const double rH = k_radial(design(0.8e-3, 1.2e-3, 2.5, 24, D)) / k_radial(design(0.2e-3, 1.2e-3, 2.5, 24, D));
  const double ra = k_radial(design(0.4e-3, 1.2e-3, 5.0, 24, D)) / k_radial(design(0.4e-3, 1.2e-3, 1.0, 24, D));
  const double rp = k_radial(design(0.4e-3, 0.4e-3, 2.5, 24, D)) / k_radial(design(0.4e-3, 1.6e-3, 2.5, 24, D));
  cr_assert_float_eq(rH, 3.1665e9 / 3.3607e8, 0.01 * rH, "H: %g", rH);
  cr_assert_float_eq(ra, 1.8767e9 / 9.5283e8, 0.01 * ra, "alpha: %g", ra);
  cr_assert_float_eq(rp, 1.2824e9 / 1.2251e9, 0.002 * rp, "H': %g", rp);
  cr_assert(rH > ra && ra > rp && rp < 1.05);
  /* H' over its whole range moves R by 1.2 mm of 41.4 mm: the chord
   * stiffness ~ 1/R at fixed span angle and section (thin arc) */
  cr_assert(rp > 1.0 && rp < (41.8 / 40.6) * (41.8 / 40.6));
}

Test(validation_ges, first_supported_mode_rises_with_n)
{
  gs_params p;
  cfg_defaults(&p);
  /* the full 2x2 beam coupling (the seed coupling's radial springs give
   * other frequencies); the values pin `gesopt stiffness --set
   * ges.coupling=beam`, a regression, and the rise with n is the check */
  p.ges.coupling = GES_COUPLING_BEAM;
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK, "%s", e.msg);
  double prev = 0.0;
  const int ns[] = {16, 20, 24, 28, 32};
  const double expect[] = {4834.0, 7195.0, 9213.0, 11254.0, 12881.0};
  for (int i = 0; i < 5; i++) {
    ges_params g = p.ges;
    g.arc_count = ns[i];
    ges_beam b;
    cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
    double f[2 + 2 * GS_MAX_MODES];
    int cnt = 0;
    cr_assert_eq(ring_supported_modes(&r, &g, &b, f, &cnt, &e), GS_OK, "%s", e.msg);
    cr_assert(cnt >= 4);
    cr_assert(f[0] > prev, "n = %d: %g", ns[i], f[0]);
    cr_assert_float_eq(f[0], expect[i], 1.0, "n = %d: %g", ns[i], f[0]);
    prev = f[0];
  }
}
