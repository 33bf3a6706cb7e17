/* test_fe.c - the finite-element reference (src/fe) against independent
 * values: the patch test (a linear field reproduced exactly, its constant
 * stress), a thick annulus under internal pressure against Lame, the free
 * thin ring's in-plane modes against k (k^2 - 1)/sqrt(k^2 + 1)
 * sqrt(EI/(m R^4)), one beam strip against the elastic-centre (Castigliano)
 * stiffness of physics/ges.h, rotational symmetry of the whole support (a
 * load turned by 2 pi/n gives the turned answer), mesh convergence, the
 * post widths and the post constraint by hand. */
#include "helpers.h"
#include "fe/fe.h"
#include "fe/fe_ges.h"
#include "io/config.h"
#include "optim/constraints.h"
#include "physics/ges.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const fe_material steel = {206e9, 0.3, 7850.0, 12.5e-3};

/* One solid layer over [t0, t0 + span] (or the full circle when periodic). */
static void annulus_mesh(fe_mesh *m, double a, double b, int nr, double t0, double span, int nt,
                         int periodic)
{
  const double r[2] = {a, b}, t[2] = {t0, t0 + span};
  const int rdiv[1] = {nr}, tdiv[1] = {nt};
  const unsigned char reg[1] = {FE_RING};
  const fe_grid_spec spec = {1, r, rdiv, 1, t, tdiv, periodic, reg, NULL, NULL};
  gs_error e;
  cr_assert_eq(fe_mesh_build(&spec, m, &e), GS_OK, "%s", e.msg);
}

static void all_steel(fe_material mat[FE_REGION_COUNT])
{
  for (int i = 0; i < FE_REGION_COUNT; i++) mat[i] = steel;
}

Test(fe, patch_test_linear_field_and_constant_stress)
{
  /* a curved 3 x 4 patch; the boundary nodes carry u = c + B x, the
   * interior ones must come out on the same field (isoparametric Q9) */
  fe_mesh m;
  annulus_mesh(&m, 31.7e-3, 38.3e-3, 3, 0.213, 0.61, 4, 0);
  const int nd = 2 * m.nnode;
  unsigned char *con = calloc((size_t)nd, 1);
  double *up = calloc((size_t)nd, sizeof *up), *u = calloc((size_t)nd, sizeof *u);
  const double c0 = 1.3e-6, c1 = -0.7e-6, B[2][2] = {{2.1e-4, -0.9e-4}, {0.4e-4, -1.7e-4}};
  for (int q = 0; q < m.nnode; q++) {
    const double ux = c0 + B[0][0] * m.x[q] + B[0][1] * m.y[q];
    const double uy = c1 + B[1][0] * m.x[q] + B[1][1] * m.y[q];
    const int edge = m.grow[q] == 0 || m.grow[q] == m.gr - 1 || m.gcol[q] == 0 || m.gcol[q] == m.gc - 1;
    if (edge) {
      con[2 * q] = con[2 * q + 1] = 1;
      up[2 * q] = ux;
      up[2 * q + 1] = uy;
    }
  }
  fe_material mat[FE_REGION_COUNT];
  all_steel(mat);
  fe_system s;
  gs_error e;
  cr_assert_eq(fe_system_create(&s, &m, mat, con, 0.0, &e), GS_OK, "%s", e.msg);
  cr_assert_gt(s.neq, 20);
  cr_assert_eq(fe_system_solve(&s, NULL, up, u, NULL, &e), GS_OK, "%s", e.msg);
  double worst = 0.0;
  for (int q = 0; q < m.nnode; q++) {
    const double ux = c0 + B[0][0] * m.x[q] + B[0][1] * m.y[q];
    const double uy = c1 + B[1][0] * m.x[q] + B[1][1] * m.y[q];
    worst = fmax(worst, fmax(fabs(u[2 * q] - ux), fabs(u[2 * q + 1] - uy)));
  }
  cr_assert_lt(worst, 1e-14, "interior off the linear field by %g m", worst);
  /* the constant stress of the field, plane stress */
  const double ex = B[0][0], ey = B[1][1], g = B[0][1] + B[1][0];
  const double c = steel.E / (1.0 - steel.nu * steel.nu);
  const double sx = c * (ex + steel.nu * ey), sy = c * (ey + steel.nu * ex);
  const double txy = c * 0.5 * (1.0 - steel.nu) * g;
  const double vm = sqrt(sx * sx - sx * sy + sy * sy + 3.0 * txy * txy);
  cr_assert_lt(helpers_relerr(fe_stress_vm_max(&s, FE_MASK(FE_RING), u), vm), 1e-9);
  fe_system_destroy(&s);
  fe_mesh_free(&m);
  free(con);
  free(up);
  free(u);
}

static double uniform_pressure(void *ctx, double theta)
{
  (void)theta;
  return *(const double *)ctx;
}

Test(fe, thick_annulus_under_internal_pressure_matches_lame)
{
  const double a = 23.9e-3, b = 41.3e-3, p = 7.3e6;
  fe_mesh m;
  annulus_mesh(&m, a, b, 6, 0.0, 2.0 * M_PI, 48, 1);
  /* the rigid motions held by three tangential constraints the symmetric
   * answer does not load: u_y at theta = 0 and pi, u_x at pi/2 */
  const int nd = 2 * m.nnode;
  unsigned char *con = calloc((size_t)nd, 1);
  double *f = calloc((size_t)nd, sizeof *f), *u = calloc((size_t)nd, sizeof *u);
  const int n0 = fe_mesh_node_at(&m, m.gr - 1, 0), n90 = fe_mesh_node_at(&m, m.gr - 1, m.gc / 4),
            n180 = fe_mesh_node_at(&m, m.gr - 1, m.gc / 2);
  con[2 * n0 + 1] = con[2 * n180 + 1] = con[2 * n90] = 1;
  fe_material mat[FE_REGION_COUNT];
  all_steel(mat);
  fe_system s;
  gs_error e;
  cr_assert_eq(fe_system_create(&s, &m, mat, con, 0.0, &e), GS_OK, "%s", e.msg);
  double pv = p;
  fe_inner_traction(&s, 0.0, 2.0 * M_PI, uniform_pressure, &pv, 2, f);
  cr_assert_eq(fe_system_solve(&s, f, NULL, u, NULL, &e), GS_OK, "%s", e.msg);
  /* plane stress: u(r) = p a^2 / (E (b^2 - a^2)) ((1 - nu) r + (1 + nu) b^2 / r) */
  const double E = steel.E, nu = steel.nu;
  for (int i = 0; i < 3; i++) {
    const double r = a + (b - a) * (0.5 * i), th = 0.4173 + 1.1 * i;
    const double lame = p * a * a / (E * (b * b - a * a)) * ((1.0 - nu) * r + (1.0 + nu) * b * b / r);
    double v[2];
    cr_assert(fe_eval(&m, u, r, th, v));
    const double ur = v[0] * cos(th) + v[1] * sin(th), ut = -v[0] * sin(th) + v[1] * cos(th);
    cr_assert_lt(helpers_relerr(ur, lame), 2e-4, "r = %g: u_r %.6e against Lame %.6e", r, ur, lame);
    /* no tangential displacement but the interpolation of the Cartesian
     * components between the nodes (cos, sin of theta on a quadratic) */
    cr_assert_lt(fabs(ut), 1e-4 * lame, "u_t %g against u_r %g", ut, ur);
  }
  fe_system_destroy(&s);
  fe_mesh_free(&m);
  free(con);
  free(f);
  free(u);
}

Test(fe, free_thin_ring_modes_match_the_classical_in_plane_frequencies)
{
  /* R = 37.9 mm, h = 0.9 mm: h / R = 0.024; no constraint, a negative
   * shift factorises K - shift M; three rigid modes at 0 come first */
  const double R = 37.9e-3, h = 0.9e-3;
  fe_mesh m;
  annulus_mesh(&m, R - 0.5 * h, R + 0.5 * h, 2, 0.0, 2.0 * M_PI, 144, 1);
  fe_material mat[FE_REGION_COUNT];
  all_steel(mat);
  fe_system s;
  gs_error e;
  cr_assert_eq(fe_system_create(&s, &m, mat, NULL, -pow(2.0 * M_PI * 50.0, 2), &e), GS_OK, "%s",
               e.msg);
  const int nev = 12;
  double lam[12], *vec = malloc((size_t)nev * (size_t)s.ndof * sizeof *vec);
  int found = 0;
  cr_assert_eq(fe_system_modes(&s, nev, lam, vec, &found, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(found, nev);
  for (int i = 0; i < 3; i++) cr_assert_lt(sqrt(fabs(lam[i])) / (2.0 * M_PI), 1.0, "rigid %d", i);
  const double EI = steel.E * steel.thickness * h * h * h / 12.0;
  const double mline = steel.rho * steel.thickness * h;
  for (int k = 2; k <= 5; k++) {
    const double w = k * (k * k - 1.0) / sqrt(k * k + 1.0) * sqrt(EI / (mline * pow(R, 4)));
    for (int pair = 0; pair < 2; pair++) {
      const double fe = sqrt(lam[3 + 2 * (k - 2) + pair]);
      cr_assert_lt(helpers_relerr(fe, w), 5e-3, "k = %d: FE %.2f Hz, thin ring %.2f Hz", k,
                   fe / (2.0 * M_PI), w / (2.0 * M_PI));
    }
  }
  free(vec);
  fe_system_destroy(&s);
  fe_mesh_free(&m);
}

/* The MODEL.md section 9 check beam (R = 60 mm, phi = 40 deg, b = 20 mm,
 * H = 2 mm, steel) as a GES of ges_params and as an FE layout's strip. */
static ges_params check_beam(void)
{
  ges_params g = {0};
  g.arc_count = 1;
  g.beam_thickness = 2e-3;
  g.groove_gap = 1.3e-3;
  g.bore = 2.0 * (60e-3 - 1.3e-3 - 1e-3);
  g.transition_angle = 2.0 * M_PI - 40.0 * M_PI / 180.0;
  g.width = 20e-3;
  g.E = 206e9;
  g.nu = 0.3;
  g.shear_coefficient = 1.2;
  g.first_azimuth = 0.2871;
  return g;
}

Test(fe, beam_strip_matches_the_elastic_centre_stiffness)
{
  ges_params g = check_beam();
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&g, &b, &e), GS_OK, "%s", e.msg);
  fe_ges_layout L;
  memset(&L, 0, sizeof L);
  L.n = 1;
  L.eps1 = g.first_azimuth;
  L.phi = b.phi;
  L.R = b.R;
  L.H = g.beam_thickness;
  L.r[3] = b.R - 0.5 * L.H;
  L.r[4] = b.R + 0.5 * L.H;
  for (int i = 0; i < FE_REGION_COUNT; i++)
    L.mat[i] = (fe_material){g.E, g.nu, 7850.0, g.width};
  double K[2][2];
  cr_assert_eq(fe_ges_beam_stiffness(&L, FE_GES_BEAM_STRIP, 2, K, &e), GS_OK, "%s", e.msg);
  const double scale = fmax(fabs(b.K_rt[0][0]), fabs(b.K_rt[1][1]));
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      cr_assert_lt(fabs(K[i][j] - b.K_rt[i][j]) / scale, 5e-3, "K[%d][%d] FE %.5e, beam %.5e", i, j,
                   K[i][j], b.K_rt[i][j]);
  /* and chord / bisector: K_rr, K_tt each within 0.5 % of its own value */
  cr_assert_lt(helpers_relerr(K[0][0], b.K_rt[0][0]), 5e-3);
  cr_assert_lt(helpers_relerr(K[1][1], b.K_rt[1][1]), 5e-3);
}

static void default_params(gs_params *p)
{
  cfg_defaults(p);
  p->ges.first_azimuth = 0.0913;
}

Test(fe, post_widths_and_the_post_constraint_by_hand)
{
  gs_params p;
  default_params(&p);
  fe_ges_layout L;
  gs_error e;
  cr_assert_eq(fe_ges_layout_init(&p, &L, &e), GS_OK, "%s", e.msg);
  /* alpha R = 2.5 deg x 41.4 mm = 1.806416 mm; minus the slot H' = 1.2 mm,
   * half each side */
  const double room = 2.5 * M_PI / 180.0 * 41.4e-3 - 1.2e-3;
  cr_assert_lt(helpers_relerr(L.w_A, 0.5 * room), 1e-12);
  cr_assert_lt(helpers_relerr(L.w_B, 0.5 * room), 1e-12);
  con_values c;
  /* feasible under the seed's beams (under fe its post corners fail the
   * stress limit: docs/validation.md section 2.5a) */
  p.ges.coupling = GES_COUPLING_SEED;
  cr_assert_eq(con_evaluate(&p, con_max_load(&p), opt_static_ges, NULL, &c, &e), GS_OK, "%s", e.msg);
  cr_assert(c.set[CON_POST]);
  cr_assert_lt(fabs(c.g[CON_POST] - (1.0 - 0.5 * room / 0.25e-3)), 1e-12);
  cr_assert(c.feasible);
  /* slot position 0.3: w_A = 0.3 room, w_B = 0.7 room */
  p.ges.slot_position = 0.3;
  cr_assert_eq(fe_ges_layout_init(&p, &L, &e), GS_OK, "%s", e.msg);
  cr_assert_lt(helpers_relerr(L.w_A, 0.3 * room), 1e-12);
  cr_assert_lt(helpers_relerr(L.w_B, 0.7 * room), 1e-12);
  /* alpha = 1 deg, H' = 1.0 mm: alpha R = 0.719 mm < the slot: infeasible,
   * and the FE refuses it */
  default_params(&p);
  p.ges.transition_angle = 1.0 * M_PI / 180.0;
  p.ges.groove_gap = 1.0e-3;
  cr_assert_eq(con_evaluate(&p, con_max_load(&p), opt_static_ges, NULL, &c, &e), GS_OK, "%s", e.msg);
  cr_assert(c.set[CON_POST]);
  cr_assert_gt(c.g[CON_POST], 1.0);
  cr_assert_not(c.feasible);
  cr_assert_not(c.static_done);
  con_desc d;
  cr_assert(con_describe(&p, con_max_load(&p), &c, CON_POST, &d));
  cr_assert_str_eq(d.name, "post");
  cr_assert_not(d.pass);
  cr_assert_eq(fe_ges_layout_init(&p, &L, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "post constraint"), "%s", e.msg);
}

Test(fe, whole_support_is_rotationally_symmetric)
{
  gs_params p;
  default_params(&p);
  fe_ges_layout L;
  gs_error e;
  cr_assert_eq(fe_ges_layout_init(&p, &L, &e), GS_OK, "%s", e.msg);
  /* three loads; the same set turned by one beam pitch 2 pi / n */
  fe_ges_loads a = {0}, b;
  a.count = 3;
  const double th[3] = {0.1234, 0.5317, 2.9001}, q[3] = {611.0, 287.0, 143.0};
  for (int j = 0; j < 3; j++) {
    a.theta[j] = th[j];
    a.q[j] = q[j];
  }
  a.roller_radius = 4e-3;
  a.roller_length = 7.6e-3;
  b = a;
  const double turn = 2.0 * M_PI / p.ges.arc_count;
  for (int j = 0; j < 3; j++) b.theta[j] += turn;
  fe_ges_result ra, rb;
  cr_assert_eq(fe_ges_analyse(&L, 1, 0.0, &a, NULL, 0, &ra, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(fe_ges_analyse(&L, 1, turn, &b, NULL, 0, &rb, &e), GS_OK, "%s", e.msg);
  for (int j = 0; j < 3; j++)
    cr_assert_lt(fabs(ra.w_roller[j] - rb.w_roller[j]), 1e-9 * fabs(ra.w_roller[0]), "roller %d", j);
  const double c = cos(turn), s = sin(turn);
  cr_assert_lt(fabs(c * ra.translation[0] - s * ra.translation[1] - rb.translation[0]),
               1e-9 * hypot(ra.translation[0], ra.translation[1]));
  cr_assert_lt(helpers_relerr(rb.k_radial, ra.k_radial), 1e-9);
  cr_assert_lt(helpers_relerr(rb.flexure_max, ra.flexure_max), 1e-3); /* sampled on 1440 azimuths */
}

Test(fe, mesh_converges_from_above_and_the_modes_are_classified)
{
  gs_params p;
  default_params(&p);
  fe_ges_layout L;
  gs_error e;
  cr_assert_eq(fe_ges_layout_init(&p, &L, &e), GS_OK, "%s", e.msg);
  fe_ges_result r1, r2;
  cr_assert_eq(fe_ges_analyse(&L, 1, 0.0, NULL, NULL, 40, &r1, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(fe_ges_analyse(&L, 2, 0.0, NULL, NULL, 0, &r2, &e), GS_OK, "%s", e.msg);
  /* a displacement model is stiff: the finer mesh is softer, and the two
   * levels agree within the documented 3 % */
  cr_assert_lt(r2.k_radial, r1.k_radial);
  cr_assert_lt(helpers_relerr(r1.k_radial, r2.k_radial), 0.03);
  cr_assert_lt(helpers_relerr(r1.k_radial_cos, r2.k_radial_cos), 0.03);
  /* the posts, not the beams, set the stiffness: an order of magnitude
   * below the beam coupling's (n/2)(k_chord + k_bisector) */
  ges_beam b;
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  cr_assert_lt(r1.k_radial, 0.1 * ges_radial_stiffness_closed(&b, p.ges.arc_count));
  /* the k = 1 mode is the ring's mass on that stiffness:
   * f = sqrt(k_radial / m_ring) / 2 pi within 5 % (the beams' own mass and
   * the ring's flexure move it a little) */
  cr_assert(isfinite(r1.lowest_Hz[1]));
  const double mring = 7850.0 * M_PI * (0.04 * 0.04 - pow(L.r[0], 2)) * 16e-3;
  const double f1 = sqrt(r1.k_radial / mring) / (2.0 * M_PI);
  cr_assert_lt(helpers_relerr(r1.lowest_Hz[1], f1), 0.05, "k = 1: %.0f Hz against %.0f Hz",
               r1.lowest_Hz[1], f1);
  for (int k = 2; k <= 4; k++) cr_assert(isfinite(r1.lowest_Hz[k]), "k = %d", k);
  cr_assert(isfinite(r1.rotation_Hz));
  /* modes come in pairs for k >= 1 (cyclic symmetry) */
  int pairs = 0;
  for (int i = 0; i + 1 < r1.nmodes; i++)
    if (r1.modes[i].kind == FE_MODE_FLEXURE && r1.modes[i + 1].k == r1.modes[i].k &&
        helpers_relerr(r1.modes[i + 1].frequency_Hz, r1.modes[i].frequency_Hz) < 1e-6)
      pairs++;
  cr_assert_geq(pairs, 3);
}

/* The FE condensed onto K = n + Z/2 raceway harmonics with the tangential
 * displacement free (fe_ges_reduce) reproduces its own FE on the FE's
 * measures: the cos-law stiffness, the lowest mode of each k = 1..6 within
 * 3 %, the raceway at the most loaded roller within 5 %, its largest change
 * as the beams pass within 20 % (docs/model.md section 16). */
#include "solve/qs.h"

Test(fe, reduction_onto_the_raceway_harmonics_reproduces_its_fe, .timeout = 120)
{
  gs_params p;
  default_params(&p);
  p.model.support = SUPPORT_GES;
  qs_result q;
  gs_error e;
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "%s", e.msg);
  fe_ges_loads ld = {0};
  ld.count = p.bearing.roller_count;
  for (int j = 0; j < ld.count; j++) {
    ld.theta[j] = q.roller_theta[j];
    ld.q[j] = q.q_outer[j];
  }
  ld.roller_radius = 0.5 * p.bearing.roller_diameter;
  ld.roller_length = p.bearing.roller_length;
  fe_ges_layout L;
  cr_assert_eq(fe_ges_layout_init(&p, &L, &e), GS_OK, "%s", e.msg);
  fe_ges_result fe;
  fe_ges_reduced rd;
  cr_assert_eq(fe_ges_analyse(&L, 1, 0.0, &ld, NULL, 40, &fe, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(fe_ges_reduce(&L, 1, 24 + 10, 1, &ld, &rd, NULL, 0, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(rd.d, 68);
  cr_assert_lt(helpers_relerr(rd.k_radial_cos, fe.k_radial_cos), 0.01);
  for (int k = 1; k <= 6; k++)
    cr_assert_lt(helpers_relerr(rd.lowest_Hz[k], fe.lowest_Hz[k]), 0.03, "k = %d: %.0f against %.0f Hz",
                 k, rd.lowest_Hz[k], fe.lowest_Hz[k]);
  int jm = 0, jc = 0;
  for (int j = 1; j < ld.count; j++)
    if (ld.q[j] > ld.q[jm]) jm = j;
  for (int j = 1; j < ld.count; j++)
    if (fabs(fe.w_roller_turned[j] - fe.w_roller[j]) > fabs(fe.w_roller_turned[jc] - fe.w_roller[jc])) jc = j;
  cr_assert_lt(helpers_relerr(rd.w_roller[jm], fe.w_roller[jm]), 0.05);
  cr_assert_lt(helpers_relerr(rd.w_roller_turned[jc] - rd.w_roller[jc],
                              fe.w_roller_turned[jc] - fe.w_roller[jc]), 0.20);
}
