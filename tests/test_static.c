/* test_static.c - quasi-static equilibrium (src/solve/qs.c): Stribeck's load
 * distribution and Palmgren's deflection, slices of a straight roller,
 * residual and symmetry, rotation of the load, the GES on a rigid ring
 * against the closed-form support stiffness, the whole envelope on both
 * supports, the `gesopt static` command, and the failure path. */
#include "helpers.h"
#include "io/config.h"
#include "physics/contact.h"
#include "physics/ges.h"
#include "physics/ring.h"
#include "solve/qs.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static gs_params defaults(support_kind s)
{
  gs_params p;
  cfg_defaults(&p);
  p.model.support = s;
  return p;
}

/* The defaults in the ring-dynamics extension (modal / beam): the tests
 * that check the beams' full 2x2 stiffness and the ring's modal states
 * (the default quasi_static / seed ring has none) use it. */
static gs_params modal_defaults(support_kind s)
{
  gs_params p = defaults(s);
  p.ring.flexure = RING_MODAL;
  p.ges.coupling = GES_COUPLING_BEAM;
  return p;
}

static qs_result solve(const gs_params *p)
{
  qs_result r;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(p, &r, &e), GS_OK, "%s", e.msg);
  cr_assert(r.converged);
  return r;
}

/* Zero clearance, straight rollers, Z = 40, almost no speed, rigid
 * support: Q = Q_max cos^(10/9) psi, so F_r = Q_max sum cos^(19/9) psi_j
 * (exact for the discrete set) and Z Q_max / F_r -> 1/J = 4.08 (Stribeck's
 * number for line contact).  The deflection of the ring along the load is
 * the approach of the inner and the outer contact of the top roller, each
 * Palmgren's delta = 3.84e-5 Q^0.9 / l^0.8 (mm, N). */
Test(static_closed_form, stribeck_and_palmgren)
{
  gs_params p = defaults(SUPPORT_RIGID);
  p.bearing.roller_count = 40;
  p.bearing.pitch_diameter = 131.3e-3;   /* 40 rollers of 8 mm fit */
  p.bearing.bore = 100e-3;
  p.bearing.outside_diameter = 160e-3;
  p.bearing.clearance = 0.0;
  p.bearing.crown = CROWN_STRAIGHT;
  p.operating.speed = 0.37;               /* rad/s: centrifugal negligible */
  p.operating.radial_load = 1873.0;
  qs_result r = solve(&p);
  const int Z = 40;
  double sum = 0.0;
  for (int j = 0; j < Z; j++) {
    const double c = cos(2.0 * M_PI * j / Z);
    if (c > 0.0) sum += pow(c, 19.0 / 9.0);
  }
  const double Qmax_exact = p.operating.radial_load / sum;
  /* exact up to the tilt of the contact normals (delta / r ~ 1e-4) */
  cr_assert_lt(fabs(r.q_max / Qmax_exact - 1.0), 1e-4, "q_max %g exact %g", r.q_max, Qmax_exact);
  const double ratio = Z * r.q_max / p.operating.radial_load;
  cr_assert_lt(fabs(ratio / 4.08 - 1.0), 0.01, "Stribeck ratio %g", ratio);
  /* load pattern Q_max cos^(10/9) */
  for (int j = 0; j < Z; j++) {
    const double c = cos(2.0 * M_PI * j / Z);
    const double q = c > 0.0 ? Qmax_exact * pow(c, 10.0 / 9.0) : 0.0;
    cr_assert_lt(fabs(r.q_inner[j] - q), 1e-4 * Qmax_exact, "roller %d: %g vs %g", j,
                 r.q_inner[j], q);
  }
  cr_assert_eq(r.loaded, 19); /* |psi| < 90 deg: j = -9..9 */
  /* Palmgren (mm, N): two contacts in series at the top roller */
  const double dP = 2.0 * 3.84e-5 * pow(r.q_max, 0.9) / pow(p.bearing.roller_length * 1e3, 0.8);
  cr_assert_lt(fabs(r.inner_disp[0] * 1e3 / dP - 1.0), 0.005, "deflection %g mm, Palmgren %g mm",
               r.inner_disp[0] * 1e3, dP);
  cr_assert_lt(fabs(r.inner_disp[1]), 1e-6 * r.inner_disp[0]);
}

/* Crowned rollers, zero clearance, negligible speed: the ring deflection
 * along the load is the inner plus the outer approach of the top roller,
 * each the inverse of the slice law at its load (contact_line_approach). */
Test(static_closed_form, crowned_top_roller_approach)
{
  for (int ns = 13; ns <= 14; ns++) {
    gs_params p = defaults(SUPPORT_RIGID);
    p.bearing.clearance = 0.0;
    p.bearing.crown = CROWN_LOG;
    p.bearing.crown_drop = 4.37e-6;
    p.model.slices = ns;
    p.operating.speed = 0.41;
    p.operating.radial_load = 1437.0;
    qs_result r = solve(&p);
    contact_line line;
    contact_line_init(&line, &p.bearing, ns,
                      contact_eprime(p.bearing.E, p.bearing.nu, p.bearing.E, p.bearing.nu));
    const double d = contact_line_approach(&line, r.q_inner[0]) +
                     contact_line_approach(&line, r.q_outer[0]);
    cr_assert_lt(fabs(r.inner_disp[0] / d - 1.0), 1e-4, "%d slices: deflection %g m, approaches %g m",
                 ns, r.inner_disp[0], d);
  }
}

/* The slices of a straight roller sum to the whole-roller law: 1 slice and
 * 17 slices give the same equilibrium. */
Test(static_closed_form, straight_slices_sum_to_palmgren)
{
  gs_params p = defaults(SUPPORT_RIGID);
  p.bearing.crown = CROWN_STRAIGHT;
  p.operating.radial_load = 1234.5;
  p.model.slices = 1;
  qs_result a = solve(&p);
  p.model.slices = 17;
  qs_result b = solve(&p);
  cr_assert_lt(fabs(a.q_max - b.q_max), 1e-8 * a.q_max);
  cr_assert_lt(fabs(a.inner_disp[0] - b.inner_disp[0]), 1e-8 * a.inner_disp[0]);
  /* a crowned roller is softer: larger deflection for the same load */
  p.bearing.crown = CROWN_LOG;
  p.bearing.crown_drop = 5e-6;
  qs_result c = solve(&p);
  cr_assert_gt(c.inner_disp[0], b.inner_disp[0] * 1.01);
}

/* Residual below tolerance; load zone symmetric about the load direction
 * (rigid support; rollers at load_angle + 2 pi j / Z); rotating the load
 * rotates the solution. */
Test(static_solution, residual_symmetry_rotation)
{
  gs_params p = defaults(SUPPORT_RIGID);
  p.operating.radial_load = 1000.0;
  p.operating.speed = 10000.0 * M_PI / 30.0;
  qs_result r = solve(&p);
  cr_assert_lt(r.residual, 1e-9);
  const int Z = p.bearing.roller_count;
  for (int j = 1; j < Z; j++) {
    cr_assert_lt(fabs(r.q_inner[j] - r.q_inner[Z - j]), 1e-7 * r.q_max, "roller %d", j);
    cr_assert_lt(fabs(r.q_outer[j] - r.q_outer[Z - j]), 1e-7 * r.q_max, "roller %d", j);
  }
  cr_assert_lt(fabs(r.inner_disp[1]), 1e-7 * r.inner_disp[0]);
  /* outer minus inner load: the centrifugal force m_b r w_c^2 of the
   * rolling roller, with w_c = w_i R_ir / (2 r) */
  const double D = p.bearing.roller_diameter, dm = p.bearing.pitch_diameter;
  const double mb = p.bearing.density * M_PI * D * D * p.bearing.roller_length / 4.0;
  const double Rir = 0.5 * (dm - D) - 0.25 * p.bearing.clearance;
  for (int j = 0; j < Z; j++) {
    const double wc = p.operating.speed * Rir / (2.0 * r.roller_r[j]);
    const double fc = mb * r.roller_r[j] * wc * wc;
    cr_assert_lt(fabs(r.q_outer[j] - r.q_inner[j] - fc), 2e-3 * fc, "roller %d: %g vs %g", j,
                 r.q_outer[j] - r.q_inner[j], fc);
  }
  const double la = 0.7319;
  p.operating.load_angle = la;
  qs_result q = solve(&p);
  for (int j = 0; j < Z; j++)
    cr_assert_lt(fabs(q.q_inner[j] - r.q_inner[j]), 1e-7 * r.q_max, "roller %d", j);
  const double yr = r.inner_disp[0] * cos(la) - r.inner_disp[1] * sin(la);
  const double zr = r.inner_disp[0] * sin(la) + r.inner_disp[1] * cos(la);
  cr_assert_lt(hypot(q.inner_disp[0] - yr, q.inner_disp[1] - zr), 1e-7 * r.inner_disp[0]);
}

/* GES on a rigid ring (K = 1): the outer ring deflects by F_r / k_radial,
 * k_radial = (n/2)(k_x + k_y) of the ges module; the flexible ring deflects
 * more at the rollers and shares the load over more rollers. */
Test(static_ges, rigid_ring_closed_form_stiffness)
{
  gs_params p = defaults(SUPPORT_GES);
  p.ges.coupling = GES_COUPLING_SEED; /* the closed form is the analytic beams' */
  p.ring.modes = 1;
  p.operating.radial_load = 1517.0;
  p.operating.speed = 6131.0 * M_PI / 30.0;
  qs_result r = solve(&p);
  ges_beam b;
  gs_error e;
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  const double k = ges_radial_stiffness_closed(&b, p.ges.arc_count);
  const double u = p.operating.radial_load / k;
  cr_assert_lt(fabs(r.ges_deflection / u - 1.0), 1e-4, "deflection %g m, F/k %g m",
               r.ges_deflection, u);
  cr_assert_lt(fabs(r.outer_disp[1]), 1e-4 * u);
  cr_assert_eq(r.flexure_max, 0.0);
  cr_assert_gt(r.beam_stress_max, 0.0);
  /* flexible ring */
  p.ring.modes = 12;
  qs_result f = solve(&p);
  cr_assert_gt(f.flexure_max, 0.0);
  cr_assert_geq(f.loaded, r.loaded);
  cr_assert_lt(f.q_max, r.q_max);
  /* rigid support: stiffer overall, inner ring moves less */
  p.model.support = SUPPORT_RIGID;
  qs_result g = solve(&p);
  cr_assert_lt(g.inner_disp[0], r.inner_disp[0]);
}

/* The flexible ring on the beams: at the static solution the outer ring is
 * in equilibrium when its loads are summed independently of model.c's
 * assembled ring matrices: roller loads Q_o along (p_j - c_o)/|p_j - c_o|
 * (translation) and radially at theta_j (modes, ring_modal_load), beam
 * forces -K_rt u at every eps_p (ges.h) with u from the translation and the
 * flexure (ring_radial / ring_tangential), and the modal stiffness K_k. */
Test(static_ges, flexible_ring_equilibrium_independent)
{
  gs_params p = modal_defaults(SUPPORT_GES);
  p.ring.modes = 9;
  p.ges.first_azimuth = 0.1933;
  p.operating.radial_load = 1187.0;
  qs_result r = solve(&p);
  ring_modes rm;
  ges_beam b;
  gs_error e;
  cr_assert_eq(ring_init(&p, &rm, &e), GS_OK);
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  double Qa[GS_MAX_MODES + 1] = {0}, Qb[GS_MAX_MODES + 1] = {0};
  double Fy = 0.0, Fz = 0.0;
  for (int j = 0; j < p.bearing.roller_count; j++) {
    const double th = r.roller_theta[j], rj = r.roller_r[j];
    const double dy = rj * cos(th) - r.outer_disp[0], dz = rj * sin(th) - r.outer_disp[1];
    const double rho = hypot(dy, dz);
    Fy += r.q_outer[j] * dy / rho;
    Fz += r.q_outer[j] * dz / rho;
    ring_modal_load(&rm, th, r.q_outer[j], 0.0, Qa, Qb);
  }
  for (int q = 0; q < p.ges.arc_count; q++) {
    const double ep = ges_beam_azimuth(&p.ges, q), c = cos(ep), s = sin(ep);
    const double ur = r.outer_disp[0] * c + r.outer_disp[1] * s + ring_radial(&rm, r.modes_a, r.modes_b, ep);
    const double ut = -r.outer_disp[0] * s + r.outer_disp[1] * c +
                      ring_tangential(&rm, r.modes_a, r.modes_b, ep);
    const double Fr = -(b.K_rt[0][0] * ur + b.K_rt[0][1] * ut);
    const double Ft = -(b.K_rt[1][0] * ur + b.K_rt[1][1] * ut);
    Fy += Fr * c - Ft * s;
    Fz += Fr * s + Ft * c;
    ring_modal_load(&rm, ep, Fr, Ft, Qa, Qb);
  }
  const double F = p.operating.radial_load;
  cr_assert_lt(hypot(Fy, Fz), 1e-7 * F, "translation residual %g N", hypot(Fy, Fz));
  for (int k = 2; k <= 9; k++) {
    cr_assert_lt(fabs(Qa[k] - rm.Kk[k] * r.modes_a[k]), 1e-7 * F, "a_%d", k);
    cr_assert_lt(fabs(Qb[k] - rm.Kk[k] * r.modes_b[k]), 1e-7 * F, "b_%d", k);
  }
  cr_assert_gt(fabs(r.modes_a[2]), 1e-7); /* the ring does ovalise (m) */
}

/* The whole duty envelope on both supports converges. */
Test(static_envelope, converges_everywhere, .timeout = 120)
{
  static const double loads[] = {200.0, 700.0, 1300.0, 2000.0};
  static const double rpm[] = {2000.0, 8000.0, 14000.0};
  for (int s = 0; s < 2; s++)
    for (int i = 0; i < 4; i++)
      for (int k = 0; k < 3; k++) {
        gs_params p = defaults(s ? SUPPORT_GES : SUPPORT_RIGID);
        p.operating.radial_load = loads[i];
        p.operating.speed = rpm[k] * M_PI / 30.0;
        qs_result r;
        gs_error e;
        gs_error_clear(&e);
        const gs_status st = qs_solve(&p, &r, &e);
        cr_assert_eq(st, GS_OK, "%g N %g rpm support %d: %s", loads[i], rpm[k], s, e.msg);
        cr_assert(r.converged);
        cr_assert_lt(r.residual, 1e-9);
        cr_assert_gt(r.loaded, 0);
        cr_assert_gt(r.q_max, loads[i] / p.bearing.roller_count);
        cr_assert_gt(r.film_min, 0.0);
      }
}

/* A load the bearing cannot carry is reported as not converged. */
Test(static_errors, not_converged_is_reported)
{
  gs_params p = defaults(SUPPORT_RIGID);
  p.operating.radial_load = 3e9;
  qs_result r;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(&p, &r, &e), GS_ESOLVER);
  cr_assert_eq(r.converged, 0);
  cr_assert(strstr(e.msg, "did not converge") != NULL, "%s", e.msg);
  model *m = NULL;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK);
  double *y = calloc((size_t)model_get_layout(m)->n, sizeof *y);
  cr_assert_eq(qs_initial_state(m, &r, y, &e), GS_EINPUT);
  free(y);
  model_destroy(m);
}

/* The dynamic start: rollers at their static radius and no-slip speeds,
 * cage centred on the outer ring at the rollers' mean orbital speed. */
Test(static_initial_state, layout_and_speeds)
{
  gs_params p = modal_defaults(SUPPORT_GES);
  qs_result r = solve(&p);
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK);
  const model_layout *L = model_get_layout(m);
  double *y = calloc((size_t)L->n, sizeof *y);
  cr_assert_eq(qs_initial_state(m, &r, y, &e), GS_OK);
  const double D = p.bearing.roller_diameter, dm = p.bearing.pitch_diameter;
  const double Rir = 0.5 * (dm - D) - 0.25 * p.bearing.clearance;
  for (int j = 0; j < L->rollers; j++) {
    cr_assert_eq(y[5 * j], r.roller_r[j]);
    const double thd = y[5 * j + 3], om = y[5 * j + 4];
    /* du = 0 at both races (MODEL.md section 5, rings at rest) */
    cr_assert_lt(fabs(p.operating.speed * Rir - y[5 * j] * thd + om * D / 2), 1e-9);
    cr_assert_lt(fabs(-y[5 * j] * thd - om * D / 2), 1e-9);
  }
  cr_assert_eq(y[L->cage], r.outer_disp[0]);
  cr_assert_lt(fabs(y[L->cage + 5] / r.cage_speed - 1.0), 2e-3);
  cr_assert_eq(y[L->modes], r.modes_a[2]);
  free(y);
  model_destroy(m);
}

/* `gesopt static` answers with JSON over the envelope corners, exit 0. */
Test(static_cli, json_and_exit_status, .timeout = 60)
{
  const char *g = helpers_gesopt();
  cr_assert_eq(access(g, X_OK), 0, "GESOPT binary %s not found", g);
  char dir[] = "/tmp/gesopt_static_XXXXXX", outp[64];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(outp, sizeof outp, "%s/out", dir);
  static const char *cases[] = {"--fr 200 --speed 2000 --support rigid",
                                "--fr 2000 --speed 14000 --support ges"};
  for (int i = 0; i < 2; i++) {
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s static configs/default.yaml %s --json >%s", g, cases[i], outp);
    int st = system(cmd);
    cr_assert(WIFEXITED(st));
    cr_assert_eq(WEXITSTATUS(st), 0, "%s", cmd);
    json_error_t je;
    json_t *j = json_load_file(outp, 0, &je);
    cr_assert_not_null(j, "not JSON: %s", je.text);
    cr_assert(json_is_true(json_object_get(j, "converged")));
    cr_assert_gt(json_real_value(json_object_get(j, "q_max_N")), 0.0);
    cr_assert_eq(json_array_size(json_object_get(j, "rollers")), 20);
    cr_assert_gt(json_real_value(json_object_get(j, "f_vc_Hz")), 0.0);
    json_decref(j);
  }
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "%s static configs/default.yaml --fr 9e6 >/dev/null 2>&1", g);
  int st = system(cmd);
  cr_assert(WIFEXITED(st));
  cr_assert_eq(WEXITSTATUS(st), 1);
  snprintf(cmd, sizeof cmd, "%s static configs/default.yaml --fr -3 >/dev/null 2>&1", g);
  st = system(cmd);
  cr_assert_eq(WEXITSTATUS(st), 2);
  remove(outp);
  rmdir(dir);
}
