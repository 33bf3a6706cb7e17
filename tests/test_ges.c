/* test_ges.c - GES beam and support (src/physics/ges.c) against the MODEL.md
 * section 9 check values, straight-beam limits, an independent cantilever
 * compliance by quadrature, isotropy of the assembled support, the static
 * load case, the error paths and the coupling table (every row's support,
 * translation block and radial stiffness agree). */
#include "helpers.h"
#include "physics/ges.h"

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

/* The MODEL.md check beam: R = 60 mm, phi = 40 deg, b = 20 mm, H = 2 mm,
 * steel.  R = D_i/2 + t_s + H' + H/2 with H' = 1.3 mm, t_s = 0.25 mm. */
static ges_params check_beam(void)
{
  ges_params g = {0};
  g.arc_count = 1;
  g.beam_thickness = 2e-3;
  g.groove_gap = 1.3e-3;
  g.sleeve_thickness = 0.25e-3;
  g.bore = 2.0 * (60e-3 - 0.25e-3 - 1.3e-3 - 1e-3);
  g.transition_angle = 2.0 * M_PI - 40.0 * M_PI / 180.0;
  g.width = 20e-3;
  g.E = 206e9;
  g.nu = 0.3;
  g.shear_coefficient = 1.2;
  g.stop_stiffness = 3.7e9;
  return g;
}

/* The default design of MODEL.md section 14 (n = 24, H = 0.4 mm,
 * H' = 1.2 mm, alpha = 2.5 deg, D_i = 80 mm, b = 16 mm), eps_1 non-zero. */
static ges_params default_design(void)
{
  ges_params g = {0};
  g.arc_count = 24;
  g.beam_thickness = 0.4e-3;
  g.groove_gap = 1.2e-3;
  g.transition_angle = 2.5 * M_PI / 180.0;
  g.bore = 80e-3;
  g.outside_diameter = 100e-3;
  g.width = 16e-3;
  g.E = 206e9;
  g.nu = 0.3;
  g.density = 7850.0;
  g.first_azimuth = 0.1371;
  g.shear_coefficient = 1.2;
  g.stop_stiffness = 5e9;
  return g;
}


Test(ges_beam, check_values)
{
  ges_params g = check_beam();
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
  cr_assert_lt(helpers_relerr(b.R, 60e-3), 1e-12);
  cr_assert_lt(helpers_relerr(b.phi, 40.0 * M_PI / 180.0), 1e-12);
  /* MODEL.md section 9: k_x = 4.2897e7 N/m, k_y = 4.5629e5 N/m. */
  cr_assert_lt(helpers_relerr(b.k_chord, 4.2897e7), 2e-5, "k_chord %.6e", b.k_chord);
  cr_assert_lt(helpers_relerr(b.k_bisector, 4.5629e5), 2e-5, "k_bisector %.6e", b.k_bisector);
  /* elastic centre = centroid of the arc */
  cr_assert_lt(helpers_relerr(b.ys, 2.0 * 60e-3 * sin(20.0 * M_PI / 180.0) / (40.0 * M_PI / 180.0)), 1e-12);
}

/* The beam matrix in B's frame and in the global frame against the
 * chord/bisector decomposition written out independently. */
Test(ges_beam, rotated_matrices)
{
  ges_params g = default_design();
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
  const double eps = 2.113;
  const double mid = eps + 0.5 * b.phi;
  const double r[2] = {cos(mid), sin(mid)}, t[2] = {-sin(mid), cos(mid)};
  double K[2][2];
  ges_beam_stiffness_global(&b, eps, K);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      const double ref = b.k_chord * t[i] * t[j] + b.k_bisector * r[i] * r[j];
      cr_assert_lt(fabs(K[i][j] - ref), 1e-9 * b.k_chord, "K[%d][%d]", i, j);
    }
  /* K_rt: the same tensor projected on e_r(eps), e_t(eps). */
  const double er[2] = {cos(eps), sin(eps)}, et[2] = {-sin(eps), cos(eps)};
  const double *base[2] = {er, et};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      double ref = 0.0;
      for (int m = 0; m < 2; m++)
        for (int n = 0; n < 2; n++) ref += base[i][m] * K[m][n] * base[j][n];
      cr_assert_lt(fabs(b.K_rt[i][j] - ref), 1e-9 * b.k_chord, "K_rt[%d][%d]", i, j);
    }
}

/* Straight-beam limits at fixed L = R phi = 13.7 mm as R grows: the chord
 * stiffness tends to EA/L, the bisector stiffness to the guided Timoshenko
 * beam 1/(L^3/(12 EI) + mu L/(G A)).  Also exercises the small-phi series. */
Test(ges_beam, straight_limit)
{
  const double L = 13.7e-3;
  const double Rs[3] = {1.0, 10.0, 100.0};
  double err_x[3], err_y[3];
  for (int i = 0; i < 3; i++) {
    ges_params g = default_design();
    g.arc_count = 1;
    g.groove_gap = 1.2e-3;
    g.bore = 2.0 * (Rs[i] - g.groove_gap - 0.5 * g.beam_thickness);
    g.transition_angle = 2.0 * M_PI - L / Rs[i];
    ges_beam b;
    gs_error e;
    cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
    const double A = g.width * g.beam_thickness;
    const double I = g.width * pow(g.beam_thickness, 3) / 12.0;
    const double G = g.E / (2.0 * (1.0 + g.nu));
    const double kx = g.E * A / L;
    const double ky = 1.0 / (L * L * L / (12.0 * g.E * I) + 1.2 * L / (G * A));
    err_x[i] = fabs(b.k_chord / kx - 1.0);
    err_y[i] = fabs(b.k_bisector / ky - 1.0);
  }
  /* the curvature correction falls like (L/R)^2 */
  cr_assert_lt(err_x[2], 1e-6, "chord %g %g %g", err_x[0], err_x[1], err_x[2]);
  cr_assert_lt(err_y[2], 1e-6, "bisector %g %g %g", err_y[0], err_y[1], err_y[2]);
  cr_assert_gt(err_x[0], 50.0 * err_x[1]);
  cr_assert_gt(err_x[1], 50.0 * err_x[2]);
  cr_assert_gt(err_x[0], 1e-4); /* at R = 1 m the arc is measurably softer */
}

/* The series and the closed form agree where they hand over (phi = 0.5). */
Test(ges_beam, series_handover_continuous)
{
  ges_beam b[2];
  for (int i = 0; i < 2; i++) {
    ges_params g = check_beam();
    g.transition_angle = 2.0 * M_PI - (0.5 + (i ? 1e-12 : -1e-12));
    gs_error e;
    cr_assert_eq(ges_beam_init(&g, &b[i], &e), GS_OK);
  }
  cr_assert_lt(helpers_relerr(b[0].k_chord, b[1].k_chord), 1e-9);
  cr_assert_lt(helpers_relerr(b[0].k_bisector, b[1].k_bisector), 1e-9);
}

/* Independent check: the cantilever compliance of the arc (fixed at A,
 * loads Fx, Fy, M0 at B) by Simpson quadrature of the unit-load integrals,
 * inverted; with B not rotating the translation block must be
 * diag(k_chord, k_bisector), and the reaction moment at B and the moment at
 * A (from statics) must match the elastic-centre internal forces. */
Test(ges_beam, cantilever_quadrature)
{
  ges_params g = check_beam();
  g.transition_angle = 2.0 * M_PI - 0.6283; /* 36 deg */
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
  const double R = b.R, phi = b.phi;
  const double EI = b.EI, EA = b.EA;
  const double GAmu = g.E / (2.0 * (1.0 + g.nu)) * b.A / g.shear_coefficient;
  const double Bx = R * sin(-0.5 * phi), By = R * cos(-0.5 * phi);
  double C[3][3] = {{0}};
  const int N = 2000; /* even */
  for (int i = 0; i <= N; i++) {
    const double psi = -0.5 * phi + phi * i / N;
    const double w = (i == 0 || i == N) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double Px = R * sin(psi), Py = R * cos(psi);
    /* unit loads: Fx, Fy, M0 */
    const double m[3] = {-(By - Py), Bx - Px, 1.0};
    const double n[3] = {cos(psi), -sin(psi), 0.0};
    const double q[3] = {sin(psi), cos(psi), 0.0};
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++)
        C[a][c] += w * (m[a] * m[c] / EI + n[a] * n[c] / EA + q[a] * q[c] / GAmu) * R * phi /
                   (3.0 * N);
  }
  /* invert C (3x3) by cofactors */
  double Kc[3][3];
  const double det = C[0][0] * (C[1][1] * C[2][2] - C[1][2] * C[2][1]) -
                     C[0][1] * (C[1][0] * C[2][2] - C[1][2] * C[2][0]) +
                     C[0][2] * (C[1][0] * C[2][1] - C[1][1] * C[2][0]);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      Kc[i][j] = (C[i1][j1] * C[i2][j2] - C[i1][j2] * C[i2][j1]) / det;
    }
  cr_assert_lt(helpers_relerr(Kc[0][0], b.k_chord), 1e-8, "%.8e vs %.8e", Kc[0][0], b.k_chord);
  cr_assert_lt(helpers_relerr(Kc[1][1], b.k_bisector), 1e-8, "%.8e vs %.8e", Kc[1][1], b.k_bisector);
  cr_assert_lt(fabs(Kc[0][1]), 1e-8 * b.k_bisector);

  /* a translation of B given in the local frame, converted to B's
   * radial/tangential frame: e_r(B) = (-s, c), e_t(B) = (c, s) */
  const double ux = 3.17e-6, uy = -2.21e-5;
  const double c = cos(0.5 * phi), s = sin(0.5 * phi);
  const double ur = -s * ux + c * uy, ut = c * ux + s * uy;
  ges_forces f;
  ges_beam_internal(&b, &g, ur, ut, &f);
  const double Fx = Kc[0][0] * ux + Kc[0][1] * uy, Fy = Kc[1][0] * ux + Kc[1][1] * uy;
  const double M0 = Kc[2][0] * ux + Kc[2][1] * uy;
  const double Ax = -Bx, Ay = By;
  const double MA = M0 + (Bx - Ax) * Fy - (By - Ay) * Fx;
  cr_assert_lt(fabs(f.M_B - M0), 1e-6 * fabs(M0), "M_B %g vs %g", f.M_B, M0);
  cr_assert_lt(fabs(f.M_A - MA), 1e-6 * fabs(MA), "M_A %g vs %g", f.M_A, MA);
  /* |N| is largest where the force is along the tangent; bounded by |F| */
  cr_assert_leq(f.N_max, hypot(Fx, Fy) * (1.0 + 1e-12));
  cr_assert_leq(f.Q_max, hypot(Fx, Fy) * (1.0 + 1e-12));
}

/* Pure bisector translation: M = -X3 R sin psi and N = -X3 sin psi are
 * largest at the ends, so sigma_max = X3 s (1/A + R (H/2)/I). */
Test(ges_beam, bisector_stress_closed_form)
{
  ges_params g = default_design();
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
  const double uy = 4.33e-5;
  const double c = cos(0.5 * b.phi), s = sin(0.5 * b.phi);
  ges_forces f;
  ges_beam_internal(&b, &g, c * uy, s * uy, &f);
  const double X3 = b.k_bisector * uy;
  const double ref = X3 * s * (1.0 / b.A + b.R * 0.5 * b.H / b.Isec);
  cr_assert_lt(helpers_relerr(f.stress_max, ref), 1e-10, "%g vs %g", f.stress_max, ref);
  cr_assert_lt(helpers_relerr(f.M_max, X3 * b.R * s), 1e-10);
  cr_assert_lt(helpers_relerr(f.Q_max, X3), 1e-10); /* Q = X3 cos psi, largest at psi = 0 */
  cr_assert(f.theta_at_max < 1e-12 || fabs(f.theta_at_max - b.phi) < 1e-12);
}

/* The stress-only scan equals ges_beam_internal's stress_max to the bit,
 * and the closed form of the pure bisector translation above. */
Test(ges_beam, stress_scan_equals_internal_forces)
{
  ges_params g = default_design();
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
  const double u[][2] = {{3.1e-6, -1.7e-6}, {-2.3e-7, 4.9e-6}, {1.3e-5, 0.0}, {0.0, -8.6e-7}};
  for (int k = 0; k < 4; k++) {
    ges_forces f;
    ges_beam_internal(&b, &g, u[k][0], u[k][1], &f);
    cr_assert_eq(ges_beam_stress_max(&b, u[k][0], u[k][1]), f.stress_max, "case %d", k);
    cr_assert_gt(f.stress_max, 0.0);
  }
  const double uy = 4.33e-5, c = cos(0.5 * b.phi), s = sin(0.5 * b.phi);
  const double X3 = b.k_bisector * uy;
  const double ref = X3 * s * (1.0 / b.A + b.R * 0.5 * b.H / b.Isec);
  cr_assert_lt(helpers_relerr(ges_beam_stress_max(&b, c * uy, s * uy), ref), 1e-10);
}

/* The stress bound the probe prunes with is an upper bound of the scan
 * for end displacements in every direction, on three designs (the box's
 * corners in n, H, alpha), and it is attained for the pure bisector
 * translation (N and M both largest at the span's ends: the bound is
 * exact there, up to its 1e-9 rounding allowance); the skip only pays
 * when it is tight, so its worst ratio to the scan is asserted too. */
Test(ges_beam, stress_bound_is_an_upper_bound)
{
  static const double d[][3] = {{24, 0.4e-3, 2.5}, {16, 0.2e-3, 1.0}, {32, 0.8e-3, 5.0}};
  for (int c = 0; c < 3; c++) {
    ges_params g = default_design();
    g.arc_count = (int)d[c][0];
    g.beam_thickness = d[c][1];
    g.transition_angle = d[c][2] * M_PI / 180.0;
    ges_beam b;
    gs_error e;
    cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK, "%s", e.msg);
    double worst = 0.0;
    for (int k = 0; k < 360; k++) {
      const double a = (double)k * M_PI / 180.0, u = 1e-6 * (1.0 + 0.5 * sin(7.0 * a));
      const double ur = u * cos(a), ut = u * sin(a);
      const double smax = ges_beam_stress_max(&b, ur, ut), bound = ges_beam_stress_bound(&b, ur, ut);
      cr_assert_geq(bound, smax, "design %d, direction %d deg: bound %.17g < %.17g", c, k, bound,
                    smax);
      worst = fmax(worst, bound / smax);
    }
    cr_log_info("design %d: bound / scan at most %.3f", c, worst);
    cr_assert_lt(worst, 1.05, "design %d: bound %.3f x the scan", c, worst);
    const double uy = 4.33e-5;
    const double smax = ges_beam_stress_max(&b, b.chalf * uy, b.shalf * uy);
    cr_assert_lt(ges_beam_stress_bound(&b, b.chalf * uy, b.shalf * uy) / smax - 1.0, 2e-9);
  }
}

/* For n >= 3 the summed matrix is isotropic and equals (n/2)(k_x + k_y). */
Test(ges_support, isotropy_and_closed_form)
{
  const int ns[3] = {3, 7, 24};
  for (int i = 0; i < 3; i++) {
    ges_params g = default_design();
    g.arc_count = ns[i];
    g.transition_angle = 0.0437;
    ges_beam b;
    gs_error e;
    cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
    double K[2][2];
    ges_support_stiffness(&g, &b, K);
    const double k = ges_radial_stiffness_closed(&b, ns[i]);
    cr_assert_lt(helpers_relerr(K[0][0], k), 1e-9, "n=%d", ns[i]);
    cr_assert_lt(helpers_relerr(K[1][1], k), 1e-9, "n=%d", ns[i]);
    cr_assert_lt(fabs(K[0][1]) / k, 1e-9, "n=%d", ns[i]);
    cr_assert_lt(fabs(K[1][0] - K[0][1]) / k, 1e-12);
  }
  /* n = 2 is not isotropic in general (sanity: the test can fail) */
  ges_params g = default_design();
  g.arc_count = 2;
  g.transition_angle = 0.3;
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
  double K[2][2];
  ges_support_stiffness(&g, &b, K);
  cr_assert_gt(fabs(K[0][0] - K[1][1]) / K[0][0], 1e-3);
}

/* Static load: deflection F/k along the load, margin 1 - u/H', stress
 * linear in the load, groove closing between u cos(pi/n) and u. */
Test(ges_support, static_load)
{
  ges_params g = default_design();
  ges_static s1, s2;
  gs_error e;
  const double F = 1037.0, ang = 0.4129;
  cr_assert_eq(ges_static_load(&g, F, ang, &s1, &e), GS_OK);
  cr_assert_eq(ges_static_load(&g, 2.0 * F, ang, &s2, &e), GS_OK);
  cr_assert_lt(helpers_relerr(s1.deflection, F / s1.k_radial), 1e-9);
  cr_assert_lt(fabs(atan2(s1.u[1], s1.u[0]) - ang), 1e-9);
  cr_assert_lt(fabs(s1.travel_margin - (1.0 - s1.deflection / g.groove_gap)), 1e-15);
  cr_assert_lt(helpers_relerr(s2.stress_max, 2.0 * s1.stress_max), 1e-9);
  cr_assert_leq(s1.closing_max, s1.deflection * (1.0 + 1e-12));
  cr_assert_geq(s1.closing_max, s1.deflection * cos(M_PI / g.arc_count));
  /* stress of the worst beam reproduced from its own end translation */
  ges_beam b;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK);
  const double ep = ges_beam_azimuth(&g, s1.beam_at_max);
  ges_forces f;
  ges_beam_internal(&b, &g, s1.u[0] * cos(ep) + s1.u[1] * sin(ep),
                    -s1.u[0] * sin(ep) + s1.u[1] * cos(ep), &f);
  cr_assert_lt(helpers_relerr(f.stress_max, s1.stress_max), 1e-12);
}

Test(ges_support, azimuths)
{
  ges_params g = default_design();
  cr_assert_lt(fabs(ges_beam_azimuth(&g, 0) - 0.1371), 1e-15);
  cr_assert_lt(fabs(ges_beam_azimuth(&g, 5) - (0.1371 + 2.0 * M_PI * 5.0 / 24.0)), 1e-14);
}

Test(ges_support, stop_force)
{
  ges_params g = default_design();
  double d;
  cr_assert_eq(ges_stop_force(&g, 0.9 * g.groove_gap, &d), 0.0);
  cr_assert_eq(d, 0.0);
  const double over = 3.3e-6;
  cr_assert_lt(helpers_relerr(ges_stop_force(&g, g.groove_gap + over, &d), g.stop_stiffness * over), 1e-6);
  cr_assert_eq(d, g.stop_stiffness);
  cr_assert_eq(ges_stop_force(&g, g.groove_gap, NULL), 0.0);
  cr_assert_eq(ges_groove_closing(-2e-6), 0.0);
  cr_assert_eq(ges_groove_closing(2.5e-6), 2.5e-6);
}

Test(ges_errors, refused_geometry)
{
  gs_error e;
  ges_beam b;
  ges_params g = default_design();
  g.transition_angle = 2.0 * M_PI / 24.0; /* span exactly zero */
  gs_error_clear(&e);
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "span") != NULL, "%s", e.msg);
  g = default_design();
  g.beam_thickness = 0.0;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_EINPUT);
  g = default_design();
  g.arc_count = 0;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_EINPUT);
  g = default_design();
  g.nu = 0.5;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_EINPUT);
  g = default_design();
  g.groove_gap = -1e-3;
  ges_static s;
  cr_assert_eq(ges_static_load(&g, 1000.0, 0.0, &s, &e), GS_EINPUT);
}

/* Every row of the coupling table against itself: on a rigid ring the
 * support of n beams is isotropic, so the summed one-beam matrices (the
 * row's support) must be k_radial I with the row's closed-form radial
 * stiffness, and each summed matrix must be the row's translation block K
 * rotated into Y-Z (Q K Q^T, Q = [e_r e_t] at eps_p).  A new row whose
 * columns disagree fails here. */
Test(ges_coupling, table_rows_consistent)
{
  ges_params g = default_design();
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK, "%s", e.msg);
  for (int c = 0; c < GES_COUPLING_COUNT; c++) {
    const ges_coupling_form *f = &ges_couplings[c];
    cr_assert_not_null(f->name);
    cr_assert_str_eq(ges_coupling_name(c), f->name);
    double S[2][2] = {{0, 0}, {0, 0}}, R[2][2] = {{0, 0}, {0, 0}}, K[2][2];
    f->stiffness(&b, 0, K);
    for (int p = 0; p < g.arc_count; p++) {
      const double ep = ges_beam_azimuth(&g, p), cs = cos(ep), sn = sin(ep);
      const double Q[2][2] = {{cs, -sn}, {sn, cs}};
      double Kp[2][2];
      f->support(&b, ep, Kp);
      for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
          S[i][j] += Kp[i][j];
          for (int k = 0; k < 2; k++)
            for (int l = 0; l < 2; l++) R[i][j] += Q[i][k] * K[k][l] * Q[j][l];
        }
    }
    const double kr = f->radial_stiffness(&b, g.arc_count);
    cr_assert(kr > 0.0, "%s: k_radial %g", f->name, kr);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) {
        cr_assert(fabs(S[i][j] - (i == j ? kr : 0.0)) <= 1e-9 * kr, "%s: S[%d][%d] %.12g, k_radial %.12g",
                  f->name, i, j, S[i][j], kr);
        cr_assert(fabs(S[i][j] - R[i][j]) <= 1e-9 * kr, "%s: support %.12g, rotated K %.12g",
                  f->name, S[i][j], R[i][j]);
      }
    /* the end mapping: u_r always sees translation plus flexure */
    double ur, ut;
    f->end(1e-6, 2e-6, 3e-6, 4e-6, &ur, &ut);
    cr_assert_float_eq(ur, 4e-6, 1e-18, "%s", f->name);
    /* the translation block's tangential coupling goes with the end's u_t */
    cr_assert((K[1][1] != 0.0) == (ut != 0.0), "%s: K_tt %g, u_t %g", f->name, K[1][1], ut);
  }
  /* the three rows of docs/model.md section 13 against their closed forms */
  double ur, ut;
  ges_couplings[GES_COUPLING_BEAM].end(1e-6, 2e-6, 3e-6, 4e-6, &ur, &ut);
  cr_assert_float_eq(ut, 6e-6, 1e-18);
  ges_couplings[GES_COUPLING_SEED].end(1e-6, 2e-6, 3e-6, 4e-6, &ur, &ut);
  cr_assert_float_eq(ut, 2e-6, 1e-18);
  ges_couplings[GES_COUPLING_RADIAL].end(1e-6, 2e-6, 3e-6, 4e-6, &ur, &ut);
  cr_assert_eq(ut, 0.0);
  cr_assert_float_eq(ges_couplings[GES_COUPLING_RADIAL].radial_stiffness(&b, 24),
                     12.0 * b.K_rt[0][0], 1e-6 * b.K_rt[0][0]);
  cr_assert_float_eq(ges_couplings[GES_COUPLING_BEAM].radial_stiffness(&b, 24),
                     12.0 * (b.k_chord + b.k_bisector), 1e-6 * b.k_chord);
}
