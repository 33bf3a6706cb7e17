/* test_ring.c - thin outer ring (src/physics/ring.c): classical ring frequencies,
 * the pinched ring through the modal series, Maxwell-Betti reciprocity of
 * the modal loads, packed and indexed layouts, and the ring on the GES
 * beams (free limit, rigid-ring limit). */
#include "helpers.h"
#include "physics/ring.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Default bearing (MODEL.md section 14) filled by hand: only the fields the
 * ring and the GES read. */
static gs_params ring_test_params(int K)
{
  gs_params p;
  memset(&p, 0, sizeof p);
  p.bearing.roller_count = 20;
  p.bearing.roller_diameter = 8e-3;
  p.bearing.roller_length = 7.6e-3;
  p.bearing.pitch_diameter = 65e-3;
  p.bearing.clearance = 20e-6;
  p.bearing.E = 206e9;
  p.bearing.nu = 0.3;
  p.bearing.density = 7850.0;
  p.bearing.bore = 50e-3;
  p.bearing.outside_diameter = 80e-3;
  p.bearing.width = 16e-3;
  p.ges.arc_count = 24;
  p.ges.beam_thickness = 0.4e-3;
  p.ges.groove_gap = 1.2e-3;
  p.ges.transition_angle = 2.5 * M_PI / 180.0;
  p.ges.bore = 80e-3;
  p.ges.outside_diameter = 100e-3;
  p.ges.width = 16e-3;
  p.ges.E = 206e9;
  p.ges.nu = 0.3;
  p.ges.density = 7850.0;
  p.ges.first_azimuth = 0.0731;
  p.ges.shear_coefficient = 1.2;
  p.ring.modes = K;
  p.ring.damping_ratio = 0.02;
  return p;
}


Test(ring_modes, geometry_and_mass)
{
  gs_params p = ring_test_params(6);
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  const double R_or = 0.5 * (65e-3 + 8e-3) + 0.25 * 20e-6; /* 36.505 mm */
  cr_assert_lt(helpers_relerr(r.h, 40e-3 - R_or), 1e-12);
  cr_assert_lt(helpers_relerr(r.Rm, 0.5 * (R_or + 40e-3)), 1e-12);
  const double m = 7850.0 * M_PI * (40e-3 * 40e-3 - R_or * R_or) * 16e-3;
  cr_assert_lt(helpers_relerr(r.mass, m), 1e-12);
  /* M_k = rho A pi R_m (1 + 1/k^2) for the bare ring */
  cr_assert_lt(helpers_relerr(r.M[3], 7850.0 * r.A * M_PI * r.Rm * (1.0 + 1.0 / 9.0)), 1e-12);
  cr_assert_lt(helpers_relerr(r.C[4], 2.0 * 0.02 * sqrt(r.Kk[4] * r.M[4])), 1e-12);
  /* a sleeve of 1.3 mm moves with the ring (mass), and stiffens it only
   * when integrated */
  p.ges.sleeve_thickness = 1.3e-3;
  ring_modes r2;
  cr_assert_eq(ring_init(&p, &r2, &e), GS_OK);
  const double ms = 7850.0 * M_PI * (41.3e-3 * 41.3e-3 - 40e-3 * 40e-3) * 16e-3;
  cr_assert_lt(helpers_relerr(r2.mass, m + ms), 1e-12);
  cr_assert_lt(helpers_relerr(r2.h, r.h), 1e-12);
  p.ring.sleeve_integrated = 1;
  cr_assert_eq(ring_init(&p, &r2, &e), GS_OK);
  cr_assert_lt(helpers_relerr(r2.h, r.h + 1.3e-3), 1e-12);
  /* user-given ring mass */
  p.ges.sleeve_thickness = 0.0;
  p.ring.outer_ring_mass = 0.1234;
  cr_assert_eq(ring_init(&p, &r2, &e), GS_OK);
  cr_assert_lt(helpers_relerr(r2.mass, 0.1234), 1e-12);
}

/* omega_k^2 = E I k^2 (k^2 - 1)^2 / (rho A R^4 (k^2 + 1)); and the default
 * ring's first mode near 1.5 kHz (MODEL.md section 14). */
Test(ring_modes, classical_frequencies)
{
  gs_params p = ring_test_params(12);
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  const double h = 40e-3 - 36.505e-3, Rm = 0.5 * (36.505e-3 + 40e-3);
  const double EI_rhoA = 206e9 * h * h / 12.0 / 7850.0; /* E I/(rho A) = E h^2/(12 rho) */
  for (int k = 2; k <= 12; k++) {
    const double k2 = (double)(k * k);
    const double w2 = EI_rhoA * k2 * (k2 - 1.0) * (k2 - 1.0) / (pow(Rm, 4) * (k2 + 1.0));
    cr_assert_lt(helpers_relerr(r.omega_free[k], sqrt(w2)), 1e-10, "k=%d", k);
  }
  const double f2 = r.omega_free[2] / (2.0 * M_PI);
  cr_assert(f2 > 1450.0 && f2 < 1560.0, "f2 = %g Hz", f2);
}

/* Two opposite inward loads P: the diameter between them shortens by
 * (pi/4 - 2/pi) P R^3 / EI (static modal solution, K = 48). */
Test(ring_modes, pinched_ring)
{
  gs_params p = ring_test_params(48);
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  const double P = 843.0, th0 = 0.6127;
  double Qa[GS_MAX_MODES + 1] = {0}, Qb[GS_MAX_MODES + 1] = {0};
  ring_modal_load(&r, th0, -P, 0.0, Qa, Qb);
  ring_modal_load(&r, th0 + M_PI, -P, 0.0, Qa, Qb);
  double a[GS_MAX_MODES + 1] = {0}, b[GS_MAX_MODES + 1] = {0};
  for (int k = 2; k <= r.K; k++) {
    a[k] = Qa[k] / r.Kk[k];
    b[k] = Qb[k] / r.Kk[k];
  }
  const double dD = ring_radial(&r, a, b, th0) + ring_radial(&r, a, b, th0 + M_PI);
  const double ref = -(M_PI / 4.0 - 2.0 / M_PI) * P * pow(r.Rm, 3) / (r.E * r.Isec);
  cr_assert_lt(helpers_relerr(dD, ref), 1e-4, "dD %g vs %g", dD, ref);
  /* symmetry: no tangential motion under the loads */
  cr_assert_lt(fabs(ring_tangential(&r, a, b, th0)), 1e-9 * fabs(ref));
  /* the perpendicular diameter grows by (2/pi - 1/2) P R^3/EI (Roark) */
  const double dD90 =
      ring_radial(&r, a, b, th0 + 0.5 * M_PI) + ring_radial(&r, a, b, th0 + 1.5 * M_PI);
  cr_assert_lt(helpers_relerr(dD90, (2.0 / M_PI - 0.5) * P * pow(r.Rm, 3) / (r.E * r.Isec)), 1e-4,
               "dD90 %g", dD90);
}

/* Maxwell-Betti: the radial flexure at theta1 from a tangential load at
 * theta2 equals the tangential flexure at theta2 from the same radial load
 * at theta1 (symmetric modal flexibility). */
Test(ring_modes, reciprocity)
{
  gs_params p = ring_test_params(17);
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  const double t1 = 0.311, t2 = 2.047, F = 91.3;
  double Qa[GS_MAX_MODES + 1] = {0}, Qb[GS_MAX_MODES + 1] = {0};
  double a[GS_MAX_MODES + 1] = {0}, b[GS_MAX_MODES + 1] = {0};
  ring_modal_load(&r, t2, 0.0, F, Qa, Qb);
  for (int k = 2; k <= r.K; k++) {
    a[k] = Qa[k] / r.Kk[k];
    b[k] = Qb[k] / r.Kk[k];
  }
  const double w12 = ring_radial(&r, a, b, t1);
  memset(Qa, 0, sizeof Qa);
  memset(Qb, 0, sizeof Qb);
  ring_modal_load(&r, t1, F, 0.0, Qa, Qb);
  for (int k = 2; k <= r.K; k++) {
    a[k] = Qa[k] / r.Kk[k];
    b[k] = Qb[k] / r.Kk[k];
  }
  const double v21 = ring_tangential(&r, a, b, t2);
  cr_assert_gt(fabs(w12), 0.0);
  cr_assert_lt(fabs(w12 - v21), 1e-10 * fabs(w12), "%g vs %g", w12, v21);
  /* inextensional: w + dv/dtheta = 0 (central difference) */
  const double d = 1e-5;
  const double dv = (ring_tangential(&r, a, b, t2 + d) - ring_tangential(&r, a, b, t2 - d)) / (2 * d);
  cr_assert_lt(fabs(ring_radial(&r, a, b, t2) + dv), 1e-6 * fabs(ring_radial(&r, a, b, t2)));
}

/* The packed-state functions agree with the indexed ones; the modal
 * right-hand side is zero at static equilibrium. */
Test(ring_modes, packed_layout)
{
  gs_params p = ring_test_params(9);
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  double a[GS_MAX_MODES + 1] = {0}, b[GS_MAX_MODES + 1] = {0};
  double ym[4 * GS_MAX_MODES] = {0};
  for (int k = 2; k <= r.K; k++) {
    a[k] = 1e-6 * sin(1.3 * k);
    b[k] = 1e-6 * cos(0.7 * k + 0.2);
    ym[4 * (k - 2)] = a[k];
    ym[4 * (k - 2) + 1] = b[k];
  }
  for (double th = -0.3; th < 6.5; th += 0.41) {
    double w, v;
    ring_displacement_state(&r, ym, th, &w, &v);
    double wd = 0.0, vd = 0.0;
    for (int k = 2; k <= r.K; k++) {
      wd += a[k] * cos(k * th) + b[k] * sin(k * th);
      vd += (-a[k] * sin(k * th) + b[k] * cos(k * th)) / k;
    }
    cr_assert_lt(fabs(w - wd), 1e-18);
    cr_assert_lt(fabs(v - vd), 1e-18);
    cr_assert_lt(fabs(ring_radial(&r, a, b, th) - wd), 1e-18);
    cr_assert_lt(fabs(ring_tangential(&r, a, b, th) - vd), 1e-18);
    cr_assert_lt(fabs(ring_radial_state(&r, ym, th) - wd), 1e-18);
  }
  double Q[2 * GS_MAX_MODES] = {0};
  double Qa[GS_MAX_MODES + 1] = {0}, Qb[GS_MAX_MODES + 1] = {0};
  ring_modal_load_state(&r, 1.234, 57.0, -12.0, Q);
  ring_modal_load(&r, 1.234, 57.0, -12.0, Qa, Qb);
  for (int k = 2; k <= r.K; k++) {
    cr_assert_lt(fabs(Q[2 * (k - 2)] - Qa[k]), 1e-12);
    cr_assert_lt(fabs(Q[2 * (k - 2) + 1] - Qb[k]), 1e-12);
    ym[4 * (k - 2)] = Qa[k] / r.Kk[k];
    ym[4 * (k - 2) + 1] = Qb[k] / r.Kk[k];
  }
  double yd[4 * GS_MAX_MODES];
  ring_modal_rhs(&r, ym, Q, yd);
  for (int k = 2; k <= r.K; k++) {
    cr_assert_lt(fabs(yd[4 * (k - 2) + 2]), 1e-6, "k=%d", k);
    cr_assert_lt(fabs(yd[4 * (k - 2) + 3]), 1e-6);
  }
}

/* The tabulated flexure maximum equals the scan of ring_radial_state over
 * the same azimuths to the bit, and a single k = 3 mode's maximum is its
 * amplitude sqrt(a^2 + b^2) to the scan's resolution. */
Test(ring_modes, flexure_table_equals_scan)
{
  gs_params p = ring_test_params(9);
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  enum { NS = 256 };
  double *tab = malloc(sizeof(double) * 2 * (size_t)(r.K - 1) * NS);
  cr_assert_not_null(tab);
  ring_azimuth_table(&r, NS, tab);
  double ym[4 * GS_MAX_MODES] = {0};
  for (int k = 2; k <= r.K; k++) {
    ym[4 * (k - 2)] = 1e-6 * sin(1.3 * k);
    ym[4 * (k - 2) + 1] = 1e-6 * cos(0.7 * k + 0.2);
  }
  double scan = 0.0;
  for (int i = 0; i < NS; i++)
    scan = fmax(scan, fabs(ring_radial_state(&r, ym, 2.0 * M_PI * (double)i / (double)NS)));
  cr_assert_eq(ring_flexure_max_state(&r, ym, NS, tab), scan);
  double y3[4 * GS_MAX_MODES] = {0};
  y3[4] = 2.1e-6;
  y3[5] = -0.9e-6;
  const double amp = hypot(2.1e-6, 0.9e-6), got = ring_flexure_max_state(&r, y3, NS, tab);
  /* 256 azimuths on a 3-lobe shape: within 1 - cos(3 pi / 256) */
  cr_assert(got <= amp * (1.0 + 1e-15) && got >= amp * cos(3.0 * M_PI / NS), "%g vs %g", got, amp);
  free(tab);
}

/* Beams of zero stiffness: two zero rigid-body frequencies and every free
 * flexural frequency twice (cos and sin). */
Test(ring_supported, zero_beams_equal_free)
{
  gs_params p = ring_test_params(10);
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  ges_beam b;
  memset(&b, 0, sizeof b);
  double f[2 * GS_MAX_MODES];
  int n = 0;
  cr_assert_eq(ring_supported_modes(&r, &p.ges, &b, f, &n, &e), GS_OK);
  cr_assert_eq(n, 20);
  cr_assert_lt(f[0], 1e-6);
  cr_assert_lt(f[1], 1e-6);
  for (int k = 2; k <= 10; k++) {
    const double fk = r.omega_free[k] / (2.0 * M_PI);
    cr_assert_lt(helpers_relerr(f[2 * (k - 1)], fk), 1e-9, "k=%d", k);
    cr_assert_lt(helpers_relerr(f[2 * (k - 1) + 1], fk), 1e-9, "k=%d", k);
  }
}

/* Rigid ring (K = 1): both frequencies sqrt(k_radial/m)/(2 pi).  A very
 * stiff flexible ring (E x 1e4) comes close to it, and the real ring's
 * translation mode is lower (the ring flexes between the beams). */
Test(ring_supported, rigid_body_frequency)
{
  gs_params p = ring_test_params(1);
  ring_modes r;
  gs_error e;
  ges_beam b;
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  const double k = ges_radial_stiffness_closed(&b, p.ges.arc_count);
  const double f0 = sqrt(k / r.mass) / (2.0 * M_PI);
  double f[2 * GS_MAX_MODES];
  int n = 0;
  cr_assert_eq(ring_supported_modes(&r, &p.ges, &b, f, &n, &e), GS_OK);
  cr_assert_eq(n, 2);
  cr_assert_lt(helpers_relerr(f[0], f0), 1e-9);
  cr_assert_lt(helpers_relerr(f[1], f0), 1e-9);

  p.ring.modes = 16;
  p.bearing.E = 206e13;
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  cr_assert_eq(ring_supported_modes(&r, &p.ges, &b, f, &n, &e), GS_OK);
  cr_assert_eq(n, 32);
  cr_assert_lt(helpers_relerr(f[0], f0), 2e-3, "%g vs %g", f[0], f0);
  cr_assert_lt(helpers_relerr(f[1], f0), 2e-3);
  /* flexural modes stiffened by the beams: above the free ones */
  cr_assert_gt(f[2], r.omega_free[2] / (2.0 * M_PI));
}

/* Closed form for the ring on n equal beams when K < n/2 (no aliasing:
 * sums of cos(j e_p) over the beams vanish for 0 < j < n, so the modes do
 * not couple):  rigid  omega^2 = (n/2)(K_rr + K_tt)/m,
 *               mode k omega^2 = (K_k + (n/2)(K_rr + K_tt/k^2))/M_k,
 * each twice.  Checks the assembly G^T K_rt G, coupling terms included. */
Test(ring_supported, closed_form_without_aliasing)
{
  gs_params p = ring_test_params(11); /* n = 24, K = 11 < 12 */
  ring_modes r;
  gs_error e;
  ges_beam b;
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  double ref[2 * GS_MAX_MODES];
  const double n2 = 0.5 * p.ges.arc_count;
  ref[0] = ref[1] = sqrt(n2 * (b.K_rt[0][0] + b.K_rt[1][1]) / r.mass) / (2.0 * M_PI);
  for (int k = 2; k <= r.K; k++) {
    const double w2 = (r.Kk[k] + n2 * (b.K_rt[0][0] + b.K_rt[1][1] / (k * k))) / r.M[k];
    ref[2 * (k - 1)] = ref[2 * (k - 1) + 1] = sqrt(w2) / (2.0 * M_PI);
  }
  /* sort the reference (insertion sort; 22 values) */
  const int nd = 2 * r.K;
  for (int i = 1; i < nd; i++)
    for (int j = i; j > 0 && ref[j - 1] > ref[j]; j--) {
      const double t = ref[j];
      ref[j] = ref[j - 1];
      ref[j - 1] = t;
    }
  double f[2 * GS_MAX_MODES];
  int n = 0;
  cr_assert_eq(ring_supported_modes(&r, &p.ges, &b, f, &n, &e), GS_OK);
  cr_assert_eq(n, nd);
  for (int i = 0; i < nd; i++) cr_assert_lt(helpers_relerr(f[i], ref[i]), 1e-9, "%d: %g vs %g", i, f[i], ref[i]);
}

/* One beam on a rigid ring: the two frequencies are sqrt(eig(K)/m). */
Test(ring_supported, single_beam_rigid_ring)
{
  gs_params p = ring_test_params(1);
  p.ges.arc_count = 1;
  p.ges.transition_angle = 2.0 * M_PI - 0.4111;
  ring_modes r;
  gs_error e;
  ges_beam b;
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  cr_assert_eq(ring_init(&p, &r, &e), GS_OK);
  double f[2];
  int n = 0;
  cr_assert_eq(ring_supported_modes(&r, &p.ges, &b, f, &n, &e), GS_OK);
  /* eigenvalues of K_global are k_bisector and k_chord (invariants) */
  cr_assert_lt(helpers_relerr(f[0], sqrt(b.k_bisector / r.mass) / (2.0 * M_PI)), 1e-9);
  cr_assert_lt(helpers_relerr(f[1], sqrt(b.k_chord / r.mass) / (2.0 * M_PI)), 1e-9);
}

Test(ring_errors, refused)
{
  gs_error e;
  ring_modes r;
  gs_params p = ring_test_params(0);
  cr_assert_eq(ring_init(&p, &r, &e), GS_EINPUT);
  p = ring_test_params(GS_MAX_MODES + 1);
  cr_assert_eq(ring_init(&p, &r, &e), GS_EINPUT);
  p = ring_test_params(8);
  p.bearing.outside_diameter = 72e-3; /* inside the raceway */
  cr_assert_eq(ring_init(&p, &r, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "thickness") != NULL, "%s", e.msg);
}
