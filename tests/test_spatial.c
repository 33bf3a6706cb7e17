/* test_spatial.c - the spatial bearing model (roller tilt and skew, inner
 * ring misalignment; src/physics/model.c, src/solve/qs.c, docs/model.md section 12):
 * reduction to the planar model at zero misalignment, edge loading of a
 * misaligned ring against a slice sum and a tilt balance solved here by
 * bisection, crown relief, a damped dynamic run (RK4 written here) whose
 * tilt disturbance decays, energy conservation of the undamped model, and
 * the structured Jacobian of the 11-state roller block, the roller-end /
 * rib contacts (axial traction against the ribs, the skew-guiding couple
 * of the two-point rib band by hand, energy with the ribs engaged) and the
 * spatial model against the planar one at the simulate level, under every
 * model form at zero misalignment (spatial_forms). */
#include "io/config.h"
#include "physics/contact.h"
#include "physics/flange.h"
#include "physics/ges.h"
#include "physics/model.h"
#include "physics/model_jac.h"
#include "solve/sim.h"
#include "solve/qs.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* states per roller in the spatial model (model.h) */
#define SR 11
/* rib band half-width of the default roller when the skew couple is on
 * (config.c: 0.8 mm; the default is 0, one point per end) */
#define SP_BAND 0.8e-3

static gs_params sp_defaults(support_kind s, dof_kind d)
{
  gs_params p;
  cfg_defaults(&p);
  /* the ring-dynamics extension (modal / beam): the spatial model's
   * Jacobian, flange and planar-agreement checks were made on its ring
   * states; the default quasi_static ring is checked in the planar tests */
  p.ring.flexure = RING_MODAL;
  p.ges.coupling = GES_COUPLING_BEAM;
  p.model.support = s;
  p.model.dof = d;
  return p;
}

static void sp_solve(const gs_params *p, qs_result *r)
{
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(p, r, &e), GS_OK, "%s", e.msg);
  cr_assert(r->converged);
}

static double *sp_state(model *m, const qs_result *r)
{
  gs_error e;
  gs_error_clear(&e);
  const model_layout *L = model_get_layout(m);
  double *y = calloc((size_t)L->n, sizeof *y);
  cr_assert_eq(qs_initial_state(m, r, y, &e), GS_OK, "%s", e.msg);
  return y;
}

Test(spatial_layout, stride_and_sizes)
{
  for (int s = 0; s < 2; s++) {
    gs_params pp = sp_defaults(s ? SUPPORT_GES : SUPPORT_RIGID, DOF_PLANAR);
    gs_params ps = pp;
    ps.model.dof = DOF_SPATIAL;
    model *mp = NULL, *ms = NULL;
    gs_error e;
    cr_assert_eq(model_create(&pp, &mp, &e), GS_OK, "%s", e.msg);
    cr_assert_eq(model_create(&ps, &ms, &e), GS_OK, "%s", e.msg);
    const model_layout *Lp = model_get_layout(mp), *Ls = model_get_layout(ms);
    const int Z = pp.bearing.roller_count;
    cr_assert_eq(Lp->roller_stride, 5);
    cr_assert_eq(Ls->roller_stride, SR);
    cr_assert_eq(Lp->cage, 5 * Z);
    cr_assert_eq(Ls->cage, SR * Z);
    cr_assert_eq(Ls->n - Lp->n, (SR - 5) * Z);
    cr_assert_eq(Ls->n - Ls->cage, Lp->n - Lp->cage);
    model_masses mm;
    model_get_masses(ms, &mm);
    const double D = pp.bearing.roller_diameter, l = pp.bearing.roller_length;
    const double mb = pp.bearing.density * M_PI * D * D * l / 4.0;
    cr_assert_lt(fabs(mm.roller_inertia_diametral - mb * (D * D / 16.0 + l * l / 12.0)),
                 1e-12 * mm.roller_inertia_diametral);
    model_destroy(mp);
    model_destroy(ms);
  }
}

/* Zero misalignment: the spatial quasi-static solution is the planar one
 * (no tilt), and the dynamic right-hand side there agrees with the planar
 * one in the shared rows, with the tilt and skew accelerations zero. */
Test(spatial_static, zero_misalignment_equals_planar, .timeout = 30)
{
  for (int s = 0; s < 2; s++) {
    gs_params pp = sp_defaults(s ? SUPPORT_GES : SUPPORT_RIGID, DOF_PLANAR);
    pp.operating.radial_load = 1137.0;
    pp.operating.speed = 9311.0 * M_PI / 30.0;
    gs_params ps = pp;
    ps.model.dof = DOF_SPATIAL;
    qs_result rp, rs;
    sp_solve(&pp, &rp);
    sp_solve(&ps, &rs);
    cr_assert_lt(fabs(rs.q_max - rp.q_max), 1e-6 * rp.q_max, "q_max %.12g vs %.12g", rs.q_max,
                 rp.q_max);
    cr_assert_lt(rs.tilt_max, 1e-15, "tilt %g", rs.tilt_max);
    cr_assert_lt(fabs(rs.inner_disp[0] - rp.inner_disp[0]), 1e-9 * fabs(rp.inner_disp[0]));
    for (int k = 0; k < rs.slices; k++)
      cr_assert_lt(fabs(rs.q_slices[k] - rp.q_slices[k]), 1e-6 * rp.q_max);

    model *mp = NULL, *ms = NULL;
    gs_error e;
    cr_assert_eq(model_create(&pp, &mp, &e), GS_OK, "%s", e.msg);
    cr_assert_eq(model_create(&ps, &ms, &e), GS_OK, "%s", e.msg);
    const model_layout *Lp = model_get_layout(mp), *Ls = model_get_layout(ms);
    double *yp = sp_state(mp, &rp), *ys = sp_state(ms, &rs);
    /* some slip and a cage offset so that traction and pockets act */
    for (int j = 0; j < Lp->rollers; j++) {
      yp[5 * j + 4] *= 1.0 + 0.0071 * cos(j);
      ys[SR * j + 4] *= 1.0 + 0.0071 * cos(j);
    }
    yp[Lp->cage + 4] += 3.37e-3; /* 0.11 mm at the pitch radius */
    ys[Ls->cage + 4] += 3.37e-3;
    double *fp = calloc((size_t)Lp->n, sizeof *fp), *fs = calloc((size_t)Ls->n, sizeof *fs);
    cr_assert_eq(model_rhs(mp, 0.0, yp, fp), 0);
    cr_assert_eq(model_rhs(ms, 0.0, ys, fs), 0);
    model_probe pr;
    model_probe_state(ms, 0.0, ys, &pr);
    cr_assert_gt(pr.pocket_force_max, 0.1, "no pocket contact");
    double worst = 0.0;
    for (int j = 0; j < Lp->rollers; j++)
      for (int i = 0; i < 5; i++) {
        const double a = fp[5 * j + i], b = fs[SR * j + i];
        worst = fmax(worst, fabs(a - b) / fmax(fabs(a), 1.0));
      }
    for (int i = 0; i < Lp->n - Lp->cage; i++) {
      const double a = fp[Lp->cage + i], b = fs[Ls->cage + i];
      worst = fmax(worst, fabs(a - b) / fmax(fabs(a), 1e-3));
    }
    cr_log_info("support %d: q_max %.12g vs planar %.12g, shared rows within %.3g", s, rs.q_max,
                rp.q_max, worst);
    /* the two quasi-static solves converge independently (the spatial one
     * has the tilts as extra unknowns): the states agree to the solver's
     * tolerance, about 1e-10 F_r, which on the GES's nearly balanced modal
     * rows (floor 1e-3 m/s^2 here) reads as up to ~1e-3 */
    cr_assert_lt(worst, 1e-3, "support %d: shared rows differ by %g", s, worst);
    /* tilt and skew: zero rates, and accelerations far below what 1 urad
     * of tilt gives (about 1e5 rad/s^2 for the default roller) */
    for (int j = 0; j < Lp->rollers; j++) {
      cr_assert_eq(fs[SR * j + 5], 0.0);
      cr_assert_eq(fs[SR * j + 7], 0.0);
      cr_assert_lt(fabs(fs[SR * j + 6]), 1e-1, "roller %d beta'' %g", j, fs[SR * j + 6]);
      cr_assert_lt(fabs(fs[SR * j + 8]), 1e-1, "roller %d psi'' %g", j, fs[SR * j + 8]);
    }
    free(fp);
    free(fs);
    free(yp);
    free(ys);
    model_destroy(mp);
    model_destroy(ms);
  }
}

/* A free roller (both races and the pocket open) turning rigidly with
 * the frame, omega = thetadot, tilted by beta: a tilted body of revolution
 * spinning about a fixed axis needs the moment Omega x J Omega =
 * (J_x - J_d) thetadot^2 beta about e_t; without it
 * J_d beta'' = (J_d - J_x) thetadot^2 beta.  A tilt rate with spin couples
 * into skew: J_d psi'' = J_x omega betadot - 2 J_d thetadot betadot. */
Test(spatial_dynamics, free_roller_euler_terms)
{
  gs_params p = sp_defaults(SUPPORT_RIGID, DOF_SPATIAL);
  p.operating.radial_load = 0.0;
  p.operating.speed = 0.0;
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  double *y = calloc((size_t)L->n, sizeof *y), *yd = calloc((size_t)L->n, sizeof *yd);
  const double r = 0.5 * p.bearing.pitch_diameter; /* P_d/4 = 5 um from both races */
  for (int j = 0; j < L->rollers; j++) {
    y[SR * j] = r;
    y[SR * j + 2] = 2.0 * M_PI * j / L->rollers;
  }
  const double thd = 413.7, beta = 2.13e-4, betad = 0.731;
  y[3] = thd;
  y[4] = thd;
  y[5] = beta;
  y[SR + 3] = thd;
  y[SR + 4] = -3.71 * thd;
  y[SR + 6] = betad;
  y[L->cage + 5] = thd;
  cr_assert_eq(model_rhs(m, 0.0, y, yd), 0);
  model_probe pr;
  model_probe_state(m, 0.0, y, &pr);
  cr_assert_eq(pr.pocket_force_max, 0.0);
  cr_assert_eq(pr.q_max, 0.0);
  const double D = p.bearing.roller_diameter, l = p.bearing.roller_length;
  const double mb = p.bearing.density * M_PI * D * D * l / 4.0;
  const double Jx = mb * D * D / 8.0, Jd = mb * (D * D / 16.0 + l * l / 12.0);
  const double want0 = (Jd - Jx) * thd * thd * beta / Jd;
  cr_assert_lt(fabs(yd[6] - want0), 1e-12 * fabs(want0), "beta'' %.12g vs %.12g", yd[6], want0);
  cr_assert_lt(fabs(yd[8]), 1e-12 * fabs(want0));
  const double om = -3.71 * thd;
  const double want1 = (Jx * om - 2.0 * Jd * thd) * betad / Jd;
  cr_assert_lt(fabs(yd[SR + 8] - want1), 1e-12 * fabs(want1), "psi'' %.12g vs %.12g", yd[SR + 8], want1);
  free(y);
  free(yd);
  model_destroy(m);
}

/* Independent slice sum of a straight roller: sum_k f <d + tau x_k>^(10/9)
 * x_k, f = K_l/N, K_l = 0.356 E' l^(8/9), x_k = -l/2 + (k + 1/2) l/N. */
/* Hand law of a straight roller under a linear approach d + tau x: the line
 * load (K/l) <d + tau x>^(10/9) per unit length integrated by Simpson's rule
 * (400 panels per slice), independently of contact.c's closed form.  Slice
 * load of slice k, and the tilting moment of the whole roller. */
static double hand_slice(double K, double l, int N, double d, double tau, int k, double xpow)
{
  const double w = l / (double)N, xa = -0.5 * l + (double)k * w;
  const int n = 400;
  double s = 0.0;
  for (int i = 0; i <= n; i++) {
    const double x = xa + w * (double)i / (double)n;
    const double a = d + tau * x;
    const double v = (a > 0.0 ? pow(a, 10.0 / 9.0) : 0.0) * pow(x, xpow);
    s += v * (i == 0 || i == n ? 1.0 : (i & 1) ? 4.0 : 2.0);
  }
  return K / l * s * w / (3.0 * (double)n);
}

static double hand_moment(double K, double l, int N, double d, double tau)
{
  double M = 0.0;
  for (int k = 0; k < N; k++) M += hand_slice(K, l, N, d, tau, k, 1.0);
  return M;
}

typedef struct edge_case {
  double q[GS_MAX_SLICES];
  int N;
  double beta_top, beta_hand, gamma, q_end_ratio, p_max;
  double qhand[GS_MAX_SLICES];
} edge_case;

/* Rigid support, misaligned inner ring (0.0537 deg about the axis normal
 * to the load): the top roller (theta = load angle) and its tilt balance
 * redone by hand from the solved radius and ring offset. */
static void edge_run(crown_profile crown, double mis_deg, edge_case *ec)
{
  gs_params p = sp_defaults(SUPPORT_RIGID, DOF_SPATIAL);
  p.bearing.crown = crown;
  p.model.slices = 12;
  p.operating.radial_load = 1237.0;
  p.operating.speed = 7311.0 * M_PI / 30.0;
  p.operating.misalignment = mis_deg * M_PI / 180.0;
  qs_result r;
  sp_solve(&p, &r);
  ec->p_max = r.p_max;
  if (!(mis_deg != 0.0)) return;
  cr_assert_eq(r.slice_roller, 0, "most loaded roller %d", r.slice_roller);
  ec->N = r.slices;
  memcpy(ec->q, r.q_slices, sizeof ec->q);
  ec->beta_top = r.roller_tilt[0];
  ec->gamma = p.operating.misalignment;
  ec->q_end_ratio = r.q_slices[r.slices - 1] / (r.q_max / (double)r.slices);
  if (crown != CROWN_STRAIGHT) return;
  /* hand calculation: approaches from the geometry, tilt from the moment
   * balance M_i(gamma - beta) - M_o(beta) + k_g beta = 0 by bisection */
  const bearing_params *b = &p.bearing;
  const double D = b->roller_diameter, l = b->roller_length, dm = b->pitch_diameter;
  const double Rir = 0.5 * (dm - D) - 0.25 * b->clearance, Ror = 0.5 * (dm + D) + 0.25 * b->clearance;
  const double rr = r.roller_r[0], th = r.roller_theta[0];
  const double py = rr * cos(th), pz = rr * sin(th);
  const double di = Rir + 0.5 * D - hypot(py - r.inner_disp[0], pz - r.inner_disp[1]);
  const double dout = rr + 0.5 * D - Ror;
  const double Ep = b->E / (1.0 - b->nu * b->nu);
  const double K = 0.356 * Ep * pow(l, 8.0 / 9.0);
  const double mb = b->density * M_PI * D * D * l / 4.0;
  const double thd = p.operating.speed * Rir / (2.0 * rr), om = -p.operating.speed * Rir / D;
  const double kg = mb * (D * D / 16.0 + l * l / 12.0) * thd * thd - mb * D * D / 8.0 * om * thd;
  const double g = ec->gamma * cos(th - p.operating.load_angle);
  double lo = -g, hi = 2.0 * g;
  for (int it = 0; it < 200; it++) {
    const double bm = 0.5 * (lo + hi);
    const double f = hand_moment(K, l, ec->N, di, g - bm) - hand_moment(K, l, ec->N, dout, bm) + kg * bm;
    if (f > 0.0) lo = bm; /* f decreases in beta */
    else hi = bm;
  }
  ec->beta_hand = 0.5 * (lo + hi);
  for (int k = 0; k < ec->N; k++) ec->qhand[k] = hand_slice(K, l, ec->N, di, g - ec->beta_hand, k, 0.0);
}

Test(spatial_misalignment, edge_load_matches_hand_calculation, .timeout = 30)
{
  edge_case ec, ea;
  edge_run(CROWN_STRAIGHT, 0.0537, &ec);
  edge_run(CROWN_STRAIGHT, 0.0, &ea);
  /* the reported peak pressure sees the edge: p ~ sqrt(q), end slice 2.09 x
   * the mean against the uniform load of the aligned roller */
  cr_log_info("p_max misaligned %.4g MPa, aligned %.4g MPa", ec.p_max * 1e-6, ea.p_max * 1e-6);
  cr_assert_gt(ec.p_max, 1.3 * ea.p_max);
  cr_log_info("straight: beta %.6g rad (hand %.6g), gamma %.6g, q_end/q_mean %.4g", ec.beta_top,
              ec.beta_hand, ec.gamma, ec.q_end_ratio);
  /* the +x end carries more, monotonically */
  for (int k = 0; k + 1 < ec.N; k++)
    cr_assert_gt(ec.q[k + 1], ec.q[k], "slice %d: %g then %g", k, ec.q[k], ec.q[k + 1]);
  /* the roller follows the ring part of the way: 0 < beta < gamma */
  cr_assert_gt(ec.beta_top, 0.05 * ec.gamma);
  cr_assert_lt(ec.beta_top, 0.95 * ec.gamma);
  cr_assert_lt(fabs(ec.beta_top - ec.beta_hand), 1e-6 * ec.gamma, "beta %.10g vs hand %.10g",
               ec.beta_top, ec.beta_hand);
  double qm = 0.0;
  for (int k = 0; k < ec.N; k++) qm = fmax(qm, ec.qhand[k]);
  for (int k = 0; k < ec.N; k++)
    cr_assert_lt(fabs(ec.q[k] - ec.qhand[k]), 1e-6 * qm, "slice %d: %.10g vs hand %.10g", k,
                 ec.q[k], ec.qhand[k]);
}

/* A crowned (logarithmic, default drop) roller relieves the edge. */
Test(spatial_misalignment, crown_relieves_edge_load, .timeout = 30)
{
  edge_case es, ecr;
  edge_run(CROWN_STRAIGHT, 0.0537, &es);
  edge_run(CROWN_LOG, 0.0537, &ecr);
  cr_log_info("end slice / mean slice load: straight %.4g, crowned %.4g", es.q_end_ratio,
              ecr.q_end_ratio);
  cr_assert_gt(es.q_end_ratio, 1.3, "straight roller not edge loaded: %g", es.q_end_ratio);
  cr_assert_lt(ecr.q_end_ratio, 0.8 * es.q_end_ratio, "crown %g vs straight %g", ecr.q_end_ratio,
               es.q_end_ratio);
  /* the crowned roller still leans towards the +x end */
  cr_assert_gt(ecr.q[ecr.N - 1], ecr.q[0]);
}

/* RK4 step written here (independent of the project's integrator). */
static void sp_rk4(model *m, double t, double h, double *y, int n, double *k1, double *k2,
                   double *k3, double *k4, double *yt)
{
  cr_assert_eq(model_rhs(m, t, y, k1), 0);
  for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * h * k1[i];
  cr_assert_eq(model_rhs(m, t + 0.5 * h, yt, k2), 0);
  for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * h * k2[i];
  cr_assert_eq(model_rhs(m, t + 0.5 * h, yt, k3), 0);
  for (int i = 0; i < n; i++) yt[i] = y[i] + h * k3[i];
  cr_assert_eq(model_rhs(m, t + h, yt, k4), 0);
  for (int i = 0; i < n; i++) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* Damped model (defaults), misaligned ring: every roller is tilted 23 urad
 * off its static tilt; the disturbance decays, skew stays small. */
Test(spatial_dynamics, tilt_disturbance_decays, .timeout = 60)
{
  gs_params p = sp_defaults(SUPPORT_GES, DOF_SPATIAL);
  p.ring.modes = 4;
  p.model.slices = 6;
  p.operating.misalignment = 0.0;
  qs_result r;
  sp_solve(&p, &r);
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  const int n = L->n, Z = L->rollers;
  double *y = sp_state(m, &r);
  for (int j = 0; j < Z; j++) y[SR * j + 5] += 23e-6 * (j & 1 ? 1.0 : -1.0);
  double *k1 = malloc((size_t)n * sizeof *k1), *k2 = malloc((size_t)n * sizeof *k2);
  double *k3 = malloc((size_t)n * sizeof *k3), *k4 = malloc((size_t)n * sizeof *k4);
  double *yt = malloc((size_t)n * sizeof *yt);
  const double h = 2.5e-8;
  const int steps = 24000; /* 0.6 ms */
  double early = 0.0, late = 0.0, skew = 0.0;
  for (int it = 0; it < steps; it++) {
    sp_rk4(m, it * h, h, y, n, k1, k2, k3, k4, yt);
    for (int j = 0; j < Z; j++) {
      const double d = fabs(y[SR * j + 5] - r.roller_tilt[j]);
      if (it < steps / 10) early = fmax(early, d);
      if (it >= steps - steps / 10) late = fmax(late, d);
      skew = fmax(skew, fabs(y[SR * j + 7]));
    }
  }
  model_probe pr;
  model_probe_state(m, steps * h, y, &pr);
  cr_log_info("tilt disturbance early %.4g rad, late %.4g rad; max skew %.4g rad; probe tilt %.4g", early,
              late, skew, pr.max_roller_tilt);
  cr_assert_gt(early, 15e-6);
  cr_assert_lt(late, 0.25 * early, "tilt disturbance %g -> %g", early, late);
  cr_assert_lt(skew, 5e-3, "skew %g rad", skew);
  cr_assert(isfinite(pr.q_max) && pr.q_max > 0.0);
  free(k1);
  free(k2);
  free(k3);
  free(k4);
  free(yt);
  free(y);
  model_destroy(m);
}

/* Undamped, traction-free model with a misaligned ring (RK4, h = 25 ns,
 * 0.3 ms): kinetic (with (J_d/2)(beta'^2 + psi'^2)) + tilted-slice,
 * two-ended pocket and rotating-frame potentials is conserved.  The
 * rotating-frame potential is exact only at constant orbital speed
 * (docs/model.md section 12), so the pocket is reached by skew at rest, and
 * at speed the cage kick alone touches the pockets. */
static void sp_energy_run(double rpm, double skew, double cage_kick, double axial, double bf,
                          double *drift, double *exch, double *rib_max)
{
  gs_params p = sp_defaults(SUPPORT_RIGID, DOF_SPATIAL);
  p.bearing.flange_band_halfwidth = bf;
  p.lube.traction_A = p.lube.traction_B = p.lube.traction_D = 0.0;
  p.lube.film_damping_ratio = 0.0;
  p.lube.drag_coefficient = 0.0;
  p.lube.viscosity = 0.0;
  p.lube.oil_fraction = 0.0;
  p.lube.air_density = 0.0;
  p.cage.contact_damping_ratio = 0.0;
  p.cage.pocket_friction = 0.0;
  p.cage.land_friction = 0.0;
  p.cage.hydrodynamic_pocket = 0;
  p.bearing.flange_friction = 0.0;
  p.operating.unbalance = 0.0;
  p.operating.speed = rpm * M_PI / 30.0;
  p.operating.radial_load = 873.0;
  p.operating.misalignment = 0.0411 * M_PI / 180.0;
  p.model.slices = 5;
  qs_result r;
  sp_solve(&p, &r);
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  const int n = L->n, Z = L->rollers;
  double *y = sp_state(m, &r);
  y[L->inner + 2] = 0.0213;
  y[L->cage + 2] = cage_kick;
  for (int j = 0; j < Z; j++) {
    y[SR * j + 6] = 0.37 * sin(1.7 * j); /* tilt rates, rad/s */
    y[SR * j + 7] = skew * cos(0.9 * j); /* (l/2) psi up to 0.1007 mm */
    y[SR * j + 8] = 0.53 * cos(2.3 * j);
    /* axial: start 2 um short of alternate ribs, moving towards them */
    const double sg = (j & 1) ? 1.0 : -1.0;
    if (axial != 0.0) {
      y[SR * j + 9] = sg * (0.5 * p.bearing.flange_clearance - 2e-6) +
                      p.bearing.flange_height * y[SR * j + 5];
      y[SR * j + 10] = sg * axial * (1.0 + 0.3 * cos(1.1 * j));
    }
  }
  double *k1 = malloc((size_t)n * sizeof *k1), *k2 = malloc((size_t)n * sizeof *k2);
  double *k3 = malloc((size_t)n * sizeof *k3), *k4 = malloc((size_t)n * sizeof *k4);
  double *yt = malloc((size_t)n * sizeof *yt);
  double T0, V0;
  model_energy(m, y, &T0, &V0);
  const double E0 = T0 + V0;
  double Vmin = V0, Vmax = V0, dmax = 0.0, fmaxr = 0.0;
  const double h = 2.5e-8;
  for (int it = 0; it < 12000; it++) {
    sp_rk4(m, it * h, h, y, n, k1, k2, k3, k4, yt);
    double T, V;
    model_energy(m, y, &T, &V);
    Vmin = fmin(Vmin, V);
    Vmax = fmax(Vmax, V);
    dmax = fmax(dmax, fabs(T + V - E0));
    if (it % 20 == 0) {
      model_probe pr;
      model_probe_state(m, it * h, y, &pr);
      fmaxr = fmax(fmaxr, pr.flange_force_max);
    }
  }
  *drift = dmax;
  *exch = Vmax - Vmin;
  *rib_max = fmaxr;
  free(k1);
  free(k2);
  free(k3);
  free(k4);
  free(yt);
  free(y);
  model_destroy(m);
}

Test(spatial_energy, conserved_at_rest_with_skew_in_the_pocket, .timeout = 60)
{
  double drift, exch, rib;
  /* b_f = 0: one point per end on the radial line, no skew couple, so
   * the skew reaches the pocket */
  sp_energy_run(0.0, 0.0265, 0.0, 0.0, 0.0, &drift, &exch, &rib);
  cr_assert_eq(rib, 0.0);
  cr_log_info("at rest: energy drift %.4g J of exchanged %.4g J", drift, exch);
  cr_assert_gt(exch, 5e-5, "no exchange %g J", exch);
  cr_assert_lt(drift, 2e-6 * exch, "drift %g J of exchanged %g J", drift, exch);
}

Test(spatial_energy, conserved_at_speed, .timeout = 60)
{
  double drift, exch, rib;
  sp_energy_run(3217.0, 0.0, 0.31, 0.0, 0.8e-3, &drift, &exch, &rib);
  cr_assert_eq(rib, 0.0);
  cr_log_info("3217 rpm: energy drift %.4g J of exchanged %.4g J", drift, exch);
  cr_assert_gt(exch, 1e-5, "no exchange %g J", exch);
  cr_assert_lt(drift, 1e-6 * exch, "drift %g J of exchanged %g J", drift, exch);
}

/* Roller ends thrown against the ribs (axial rates 0.05-0.1 m/s, 2 um
 * from alternate ribs), tilt and skew rates kicked, misaligned ring, rib
 * friction off: the rib contacts (potential (2/5) K_f d^(5/2), the tilt
 * lever h_f) conserve energy with the rest. */
Test(spatial_energy, conserved_with_the_ribs_engaged, .timeout = 60)
{
  double drift, exch, rib;
  sp_energy_run(3217.0, 0.0, 0.31, 0.0713, 0.8e-3, &drift, &exch, &rib);
  cr_log_info("ribs engaged: energy drift %.4g J of exchanged %.4g J, rib force up to %.4g N", drift,
              exch, rib);
  cr_assert_gt(rib, 1.0, "ribs not reached: %g N", rib);
  cr_assert_gt(exch, 1e-5, "no exchange %g J", exch);
  cr_assert_lt(drift, 1e-6 * exch, "drift %g J of exchanged %g J", drift, exch);
}

/* The skew-guiding couple (two points per end at y = +-b_f, b_f =
 * 0.8 mm): skew up to 16.1 mrad (b_f psi up to 12.9 um > s_e/2 = 10 um)
 * at rest, so skewed rollers press one corner of each end into the ribs
 * while they also move axially (thrown at 0.05-0.1 m/s, 2 um from
 * alternate ribs) and tilt; rib friction off: V of the corner contacts,
 * (2/5)(K_f/2) d^(5/2) with d = e (x_a - h_f beta - y psi) - s_e/2,
 * conserves energy with the rest. */
Test(spatial_energy, conserved_with_the_skew_couple, .timeout = 60)
{
  double drift, exch, rib;
  sp_energy_run(0.0, 0.0161, 0.0, 0.0713, 0.8e-3, &drift, &exch, &rib);
  cr_log_info("skew couple: energy drift %.4g J of exchanged %.4g J, rib force up to %.4g N", drift,
              exch, rib);
  cr_assert_gt(rib, 5.0, "ribs not reached: %g N", rib);
  cr_assert_gt(exch, 1e-5, "no exchange %g J", exch);
  cr_assert_lt(drift, 1e-6 * exch, "drift %g J of exchanged %g J", drift, exch);
}

/* The structured Jacobian of the 11-state roller blocks against a plain
 * forward-difference Jacobian with the same increments, every entry inside
 * the pattern; rollers tilted, skewed into the pocket, slipping. */
Test(spatial_assembly, structured_jacobian_matches_plain_fd, .timeout = 60)
{
  for (int s = 0; s < 2; s++) {
    gs_params p = sp_defaults(s ? SUPPORT_GES : SUPPORT_RIGID, DOF_SPATIAL);
    p.bearing.flange_band_halfwidth = SP_BAND; /* the rib corners engaged */
    p.ring.modes = 4;
    p.operating.misalignment = 0.0537 * M_PI / 180.0;
    qs_result r;
    sp_solve(&p, &r);
    model *m = NULL;
    gs_error e;
    cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
    const model_layout *L = model_get_layout(m);
    const int n = L->n;
    double *y = sp_state(m, &r);
    y[L->cage] += 0.041e-3;
    y[L->cage + 4] += 0.062e-3 / (0.5 * p.bearing.pitch_diameter);
    for (int j = 0; j < L->rollers; j++) {
      y[SR * j + 1] = 1.3e-3 * sin(j);
      y[SR * j + 4] *= 1.0 + 0.01 * cos(j);
      y[SR * j + 6] = 0.21 * cos(j);
      y[SR * j + 7] = 0.017 * sin(1.3 * j);
      y[SR * j + 8] = 0.43 * sin(j);
      /* every third roller pressed 0.41 um into a rib (friction on) */
      const double sg = (j & 1) ? 1.0 : -1.0;
      if (j % 3 == 0)
        y[SR * j + 9] = sg * (0.5 * p.bearing.flange_clearance + 0.41e-6) +
                        p.bearing.flange_height * y[SR * j + 5];
      y[SR * j + 10] = 0.013 * sin(j + 0.5);
    }
    model_probe pr;
    model_probe_state(m, 0.0, y, &pr);
    cr_assert_gt(pr.pocket_force_max, 1.0);
    cr_assert_gt(pr.flange_force_max, 1.0);
    double *J = malloc((size_t)(n * n) * sizeof *J), *f0 = malloc((size_t)n * sizeof *f0);
    double *fp = malloc((size_t)n * sizeof *fp);
    cr_assert_eq(model_rhs(m, 0.0, y, f0), 0);
    cr_assert_eq(model_jacobian(m, 0.0, y, f0, J), 0);
    const int nnz = model_jacobian_pattern(m, NULL, NULL, 0);
    int *rows = malloc((size_t)nnz * sizeof *rows), *cols = malloc((size_t)nnz * sizeof *cols);
    model_jacobian_pattern(m, rows, cols, nnz);
    char *in = calloc((size_t)(n * n), 1);
    for (int k = 0; k < nnz; k++) in[cols[k] * n + rows[k]] = 1;
    double worst = 0.0, wd = 0.0;
    int wi = -1, wc = -1, outside = 0;
    for (int c = 0; c < n; c++) {
      static const double roller_typ[SR] = {1e-2, 1.0, 1.0, 100.0, 1000.0, 1e-3,
                                            1.0,  1e-3, 1.0, 1e-4,  1.0};
      static const double cage_typ[6] = {1e-3, 1e-3, 1.0, 1.0, 1.0, 100.0};
      const int ring_local = (c - L->inner) % 4;
      const double typ = c < L->cage    ? roller_typ[c % SR]
                         : c < L->inner ? cage_typ[c - L->cage]
                                        : (ring_local < 2 ? 1e-3 : 1.0);
      const double y0 = y[c];
      const double h = 1e-8 * (fabs(y0) + typ);
      y[c] = y0 + h;
      cr_assert_eq(model_rhs(m, 0.0, y, fp), 0);
      y[c] = y0;
      double cmax = 0.0;
      for (int i = 0; i < n; i++) cmax = fmax(cmax, fabs(fp[i] - f0[i]) / h);
      for (int i = 0; i < n; i++) {
        const double d = (fp[i] - f0[i]) / h;
        if (!in[c * n + i] && (J[c * n + i] != 0.0 || fp[i] != f0[i])) outside++;
        /* less the rounding noise of the plain difference of a large
         * derivative (about 45 eps |f_i| / h) */
        const double ex = fabs(J[c * n + i] - d) - 1e-14 * fabs(f0[i]) / h;
        if (cmax > 0.0 && ex / cmax > worst) {
          worst = ex / cmax;
          wi = i;
          wc = c;
          wd = d;
        }
      }
    }
    cr_log_info("support %d: worst %g at (%d, %d): J %g, plain %g", s, worst, wi, wc, J[wc * n + wi], wd);
    cr_assert_eq(outside, 0, "%d entries outside the pattern", outside);
    cr_assert_lt(worst, 1e-5, "support %d: column-relative difference %g at (%d, %d)", s, worst,
                 wi, wc);
    free(in);
    free(rows);
    free(cols);
    free(J);
    free(f0);
    free(fp);
    free(y);
    model_destroy(m);
  }
}

/* ---- roller ends and ribs (src/physics/flange.h) ------------------------------ */

/* Traction curve mu(s) = sign(s) [(A + B|s|) exp(-C|s|) + D] (MODEL.md
 * section 5), written here. */
static double hand_mu(const lube_params *l, double s)
{
  const double a = fabs(s);
  const double v = (l->traction_A + l->traction_B * a) * exp(-l->traction_C * a) + l->traction_D;
  return s < 0.0 ? -v : v;
}

/* Net axial traction (N, along +X) on roller j at rest in its pocket with
 * skew psi and no tilt, axial or skew rate: at each race the race-minus-
 * roller slip (s_t, s_x) = (du, dux)/sqrt(ubar^2 + u_min^2) with
 * dux = -+(D/2) omega psi (inner, outer: the spinning, skewed roller's
 * surface moves axially), T_x = mu(|s|) s_x/|s| F. */
static double hand_axial(const gs_params *p, const model_layout *L, const double *y, int j,
                         double Fi, double Fo)
{
  const bearing_params *b = &p->bearing;
  const lube_params *lu = &p->lube;
  const double *yr = y + SR * j;
  const double r = yr[0], th = yr[2], thd = yr[3], om = yr[4], ps = yr[7];
  const double hD = 0.5 * b->roller_diameter;
  const double Rir = 0.5 * (b->pitch_diameter - b->roller_diameter) - 0.25 * b->clearance;
  const double c = cos(th), s = sin(th);
  const double vy = -r * thd * s, vz = r * thd * c;
  double Tx = 0.0;
  for (int race = 0; race < 2; race++) {
    const double cy = race == 0 ? y[L->inner] : (L->outer >= 0 ? y[L->outer] : 0.0);
    const double cz = race == 0 ? y[L->inner + 1] : (L->outer >= 0 ? y[L->outer + 1] : 0.0);
    const double dy = r * c - cy, dz = r * s - cz, rho = hypot(dy, dz);
    const double ty = -dz / rho, tz = dy / rho;
    const double ur = -(vy * ty + vz * tz) + (race == 0 ? p->operating.speed * Rir : 0.0);
    const double ub = race == 0 ? -om * hD : om * hD;
    const double up = sqrt(0.25 * (ur + ub) * (ur + ub) + lu->min_entrainment * lu->min_entrainment);
    const double st = (ur - ub) / up, sx = (race == 0 ? -1.0 : 1.0) * hD * om * ps / up;
    const double sn = hypot(st, sx);
    Tx += hand_mu(lu, sn) * sx / sn * (race == 0 ? Fi : Fo);
  }
  return Tx;
}

/* Regularised Coulomb friction f = -mu F tanh(|v|/v_reg) v/|v| of a rib
 * contact point sliding at (vr, vt), written here. */
static void hand_rib_friction(double mu, double F, double vr, double vt, double *fr, double *ft)
{
  const double v = hypot(vr, vt), g = mu * F * tanh(v / FLANGE_V_REG) / v;
  *fr = -g * vr;
  *ft = -g * vt;
}

/* Rib Hertz constant K_f = (2/3) E' sqrt(R_f), E' = E/(1 - nu^2) for
 * steel on steel, written here. */
static double hand_Kf(const bearing_params *b)
{
  return (2.0 / 3.0) * b->E / (1.0 - b->nu * b->nu) * sqrt(b->flange_end_radius);
}

/* A skewed roller (GES support, modes 2..4, aligned ring, 7,311 r/min,
 * 1,237 N, at rest in its pocket): its net axial traction equals the hand value above
 * and, for psi > 0 with the outer load larger (centrifugal force), pushes
 * it towards -X.  Placed where the -X rib's two points (y = +-b_f,
 * penetrations D0 +- b_f psi, K_f/2 each, K_f written here; D0 found here
 * by bisection; here only the y = +b_f corner touches) carry exactly that
 * force, the axial acceleration
 * vanishes; the rib's tilt moment is -h_f F, its skew moment the couple
 * -b_f (F_+b - F_-b) (restoring) plus the friction's -(l/2) sum f_t, its
 * spin torque sum (h_f f_t - y f_r) with each point's friction on its own
 * force and sliding velocity (v_r = -omega y, v_t = r thetadot + omega h_f),
 * whose reaction the outer ring takes. */
Test(spatial_flange, skewed_roller_pushed_into_the_rib_hand_calculation, .timeout = 30)
{
  gs_params p = sp_defaults(SUPPORT_GES, DOF_SPATIAL);
  p.bearing.flange_band_halfwidth = SP_BAND; /* the skew couple on */
  p.ring.modes = 4;
  p.model.slices = 6;
  p.operating.radial_load = 1237.0;
  p.operating.speed = 7311.0 * M_PI / 30.0;
  qs_result r;
  sp_solve(&p, &r);
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  double *y = sp_state(m, &r), *f = calloc((size_t)L->n, sizeof *f);
  const double psi = 1.73e-3;
  y[7] = psi;
  model_masses ms;
  model_get_masses(m, &ms);
  cr_assert_eq(model_rhs(m, 0.0, y, f), 0);
  model_probe pr;
  model_probe_state(m, 0.0, y, &pr);
  cr_assert_eq(pr.flange_force_max, 0.0);
  cr_assert_eq(pr.pocket_force_max, 0.0);
  const double Fx = ms.roller * f[10];
  const double Fh = hand_axial(&p, L, y, 0, pr.q_inner[0], pr.q_outer[0]);
  cr_log_info("psi %.4g rad: F_x %.6g N (hand %.6g), Q_i %.5g N, Q_o %.5g N", psi, Fx, Fh,
              pr.q_inner[0], pr.q_outer[0]);
  cr_assert_lt(Fx, 0.0, "roller 0 should be pushed to -X: %g N", Fx);
  cr_assert_lt(fabs(Fx - Fh), 1e-9 * fabs(Fh), "F_x %.12g vs hand %.12g", Fx, Fh);
  /* the rib that balances it: -X end, points y = +b (depth D0 + eps) and
   * y = -b (D0 - eps), eps = b_f psi */
  const bearing_params *b = &p.bearing;
  const double Kh = 0.5 * hand_Kf(b), eps = b->flange_band_halfwidth * psi;
  double lo = -eps, hi = 1e-5;
  for (int it = 0; it < 200; it++) {
    const double mid = 0.5 * (lo + hi);
    const double Fs = Kh * (pow(mid + eps, 1.5) + (mid > eps ? pow(mid - eps, 1.5) : 0.0));
    if (Fs > fabs(Fx)) hi = mid;
    else lo = mid;
  }
  const double D0 = 0.5 * (lo + hi);
  /* a light push (0.064 N, ~0.03 um) against b_f psi = 1.38 um: only the
   * leading corner y = +b_f touches */
  cr_assert_lt(D0, eps, "D0 %g, eps %g", D0, eps);
  const double Fpb = Kh * pow(D0 + eps, 1.5), Fmb = D0 > eps ? Kh * pow(D0 - eps, 1.5) : 0.0;
  const double bd0 = f[6], od0 = f[4], pd0 = f[8], td0 = f[3];
  double ring0[4 + 2 * GS_MAX_MODES], ring1[4 + 2 * GS_MAX_MODES];
  cr_assert_eq(model_ring_forces(m, 0.0, y, ring0), 0);
  y[9] = -(0.5 * b->flange_clearance + D0) + b->flange_height * y[5];
  cr_assert_eq(model_rhs(m, 0.0, y, f), 0);
  model_probe_state(m, 0.0, y, &pr);
  cr_log_info("rib at x_a = %.6g um: depth %.4g um +- %.4g nm, force %.6g N (%.5g + %.5g), "
              "x_a'' %.3g m/s^2 (F_x/m_b = %.4g)", y[9] * 1e6, D0 * 1e6, eps * 1e9,
              pr.flange_force_max, Fpb, Fmb, f[10], Fx / ms.roller);
  cr_assert_lt(fabs(pr.flange_force_max - fabs(Fx)), 1e-9 * fabs(Fx));
  cr_assert_lt(fabs(ms.roller * f[10]), 1e-6 * fabs(Fx), "net axial %g N", ms.roller * f[10]);
  const double Jd = ms.roller_inertia_diametral, Jb = ms.roller_inertia;
  /* per-point friction: v_r = -omega y, v_t = r thetadot + omega h_f */
  const double bf = b->flange_band_halfwidth;
  const double vt = y[0] * y[3] + y[4] * b->flange_height;
  double frp, ftp, frm, ftm;
  hand_rib_friction(b->flange_friction, Fpb, -y[4] * bf, vt, &frp, &ftp);
  frm = ftm = 0.0;
  if (Fmb > 0.0) hand_rib_friction(b->flange_friction, Fmb, y[4] * bf, vt, &frm, &ftm);
  const double ft = ftp + ftm, fr = frp + frm;
  /* tilt: -h_f F of the normal force, -(l/2) f_r of the radial friction
   * (the spinning end face slides radially at -omega y) */
  const double dMb = Jd * (f[6] - bd0);
  const double want_b = -b->flange_height * fabs(Fx) - 0.5 * b->roller_length * fr;
  cr_assert_lt(fabs(dMb - want_b), 1e-6 * fabs(want_b), "rib tilt moment %g vs %g", dMb, want_b);
  const double mz = b->flange_height * ft - bf * frp + bf * frm;
  const double dMz = Jb * (f[4] - od0);
  cr_assert_lt(fabs(dMz - mz), 1e-6 * fabs(mz), "rib spin torque %g vs %g", dMz, mz);
  /* skew: the couple -b_f (F_+b - F_-b) < 0 restores psi > 0; the friction
   * at the -X end (lever -l/2, f_t < 0) skews it further */
  const double couple = -bf * (Fpb - Fmb), want_p = couple - 0.5 * b->roller_length * ft;
  cr_assert_lt(couple, 0.0);
  const double dMp = Jd * (f[8] - pd0);
  cr_log_info("skew moment %.6g N m: couple %.6g, friction %.6g (hand)", dMp, couple,
              -0.5 * b->roller_length * ft);
  cr_assert_lt(fabs(dMp - want_p), 1e-6 * fabs(want_p), "rib skew moment %g vs %g", dMp, want_p);
  const double dFt = ms.roller * y[0] * (f[3] - td0);
  cr_assert_lt(fabs(dFt - ft), 1e-6 * fabs(ft), "rib tangential force %g vs %g", dFt, ft);
  /* the outer ring takes the reaction -(f_r e_r + f_t e_t)(theta_0) */
  cr_assert_eq(model_ring_forces(m, 0.0, y, ring1), 0);
  const double c0 = cos(y[2]), s0 = sin(y[2]);
  const double fy = fr * c0 - ft * s0, fz = fr * s0 + ft * c0;
  cr_assert_lt(fabs(ring1[2] - ring0[2] + fy), 1e-6 * fabs(ft), "outer ring y %g vs %g",
               ring1[2] - ring0[2], -fy);
  cr_assert_lt(fabs(ring1[3] - ring0[3] + fz), 1e-6 * fabs(ft), "outer ring z %g vs %g",
               ring1[3] - ring0[3], -fz);
  free(f);
  free(y);
  model_destroy(m);
}

/* The skew-guiding couple by hand: one roller (GES, aligned, 7,311 r/min,
 * 1,237 N), tilt beta = 2.9e-5 rad, skew psi = 17.3 mrad, x_a = 1.37 um,
 * at rest in the frame (no rates).  Against the same model with the ribs
 * moved away (s_e = 1 mm) the rib contributions are: with u = x_a -
 * h_f beta the corners (+X, y = -b_f) at d1 = u + b_f psi - s_e/2 =
 * 5.117 um and (-X, y = +b_f) at d2 = -u + b_f psi - s_e/2 = 2.563 um
 * touch, the others are open; F = (K_f/2) d^(3/2) (K_f written here);
 * skew moment F1 y1 (+1) + F2 y2 (-1) = -b_f (F1 + F2) (restoring),
 * axial force -F1 + F2, tilt moment h_f (F1 - F2).  At x_a = 0 and
 * b_f psi = 0.98 s_e/2 nothing touches (right-hand side identical to the
 * ribless one); at 1.02 s_e/2 both ends touch and the couple restores. */
Test(spatial_flange, skew_couple_by_hand, .timeout = 30)
{
  gs_params p = sp_defaults(SUPPORT_GES, DOF_SPATIAL);
  p.bearing.flange_band_halfwidth = SP_BAND; /* the skew couple on */
  p.ring.modes = 4;
  p.model.slices = 6;
  p.operating.radial_load = 1237.0;
  p.operating.speed = 7311.0 * M_PI / 30.0;
  p.bearing.flange_friction = 0.0;
  qs_result r;
  sp_solve(&p, &r);
  gs_params p0 = p;
  p0.bearing.flange_clearance = 1e-3;
  model *m = NULL, *m0 = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(model_create(&p0, &m0, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  const int n = L->n;
  double *y = sp_state(m, &r), *f = calloc((size_t)n, sizeof *f),
         *f0 = calloc((size_t)n, sizeof *f0);
  model_masses ms;
  model_get_masses(m, &ms);
  const bearing_params *b = &p.bearing;
  const double Jd = ms.roller_inertia_diametral, bf = b->flange_band_halfwidth;
  const double hf = b->flange_height, se2 = 0.5 * b->flange_clearance;
  const double Kh = 0.5 * hand_Kf(b);
  const int j = 3, o = SR * j;
  y[o + 5] = 2.9e-5;
  y[o + 7] = 17.3e-3;
  y[o + 9] = 1.37e-6;
  cr_assert_eq(model_rhs(m, 0.0, y, f), 0);
  cr_assert_eq(model_rhs(m0, 0.0, y, f0), 0);
  const double u = 1.37e-6 - hf * 2.9e-5;
  const double d1 = u + bf * 17.3e-3 - se2, d2 = -u + bf * 17.3e-3 - se2;
  cr_assert_gt(d1, 0.0);
  cr_assert_gt(d2, 0.0);
  cr_assert_lt(u - bf * 17.3e-3 - se2, 0.0);
  const double F1 = Kh * pow(d1, 1.5), F2 = Kh * pow(d2, 1.5);
  const double Mh = F1 * (-bf) * 1.0 + F2 * bf * -1.0;
  const double dMp = Jd * (f[o + 8] - f0[o + 8]), dFx = ms.roller * (f[o + 10] - f0[o + 10]);
  const double dMb = Jd * (f[o + 6] - f0[o + 6]);
  cr_log_info("d1 %.5g um, d2 %.5g um: F1 %.6g N, F2 %.6g N; skew moment %.8g N m (hand %.8g), "
              "axial %.6g N (hand %.6g), tilt %.6g N m (hand %.6g)", d1 * 1e6, d2 * 1e6, F1, F2,
              dMp, Mh, dFx, F2 - F1, dMb, hf * (F1 - F2));
  cr_assert_lt(Mh, 0.0);
  cr_assert_lt(fabs(dMp - Mh), 1e-7 * fabs(Mh), "skew moment %.10g vs %.10g", dMp, Mh);
  cr_assert_lt(fabs(dFx - (F2 - F1)), 1e-7 * (F1 + F2), "axial %.10g vs %.10g", dFx, F2 - F1);
  cr_assert_lt(fabs(dMb - hf * (F1 - F2)), 1e-7 * hf * (F1 + F2), "tilt %.10g vs %.10g", dMb,
               hf * (F1 - F2));
  /* the other rollers and the rings see nothing of it */
  for (int i = 0; i < n; i++)
    if (i < o || i >= o + SR) cr_assert_eq(f[i], f0[i], "row %d", i);
  model_probe pr;
  model_probe_state(m, 0.0, y, &pr);
  cr_assert_lt(fabs(pr.flange_force_max - F1), 1e-9 * F1);
  /* centred, untilted, inside the rib limit s_e/(2 b_f): nothing touches */
  y[o + 5] = 0.0;
  y[o + 9] = 0.0;
  y[o + 7] = 0.98 * se2 / bf;
  cr_assert_eq(model_rhs(m, 0.0, y, f), 0);
  cr_assert_eq(model_rhs(m0, 0.0, y, f0), 0);
  for (int i = 0; i < n; i++) cr_assert_eq(f[i], f0[i], "row %d", i);
  model_probe_state(m, 0.0, y, &pr);
  cr_assert_eq(pr.flange_force_max, 0.0);
  /* just beyond it both ends touch with one corner each: equal forces,
   * no net axial force, restoring couple -2 b_f F */
  y[o + 7] = 1.02 * se2 / bf;
  cr_assert_eq(model_rhs(m, 0.0, y, f), 0);
  cr_assert_eq(model_rhs(m0, 0.0, y, f0), 0);
  const double Fc = Kh * pow(bf * y[o + 7] - se2, 1.5);
  const double dM2 = Jd * (f[o + 8] - f0[o + 8]);
  cr_assert_lt(fabs(dM2 + 2.0 * bf * Fc), 1e-7 * bf * Fc, "couple %g vs %g", dM2, -2.0 * bf * Fc);
  cr_assert_lt(fabs(ms.roller * (f[o + 10] - f0[o + 10])), 1e-9 * Fc);
  free(f);
  free(f0);
  free(y);
  model_destroy(m);
  model_destroy(m0);
}

/* The default ribs with the skew couple on (b_f = 0.8 mm) at the
 * reference point (GES, 10,000 r/min, 1,000 N), aligned ring: at the
 * static state (no skew) nothing pushes a roller axially (x_a'' = 0
 * exactly, ribs open).  In a simulation the rollers' skew is neutrally
 * stable against the races and drifts to the rib limit
 * b_f psi = s_e/2 (0.716 deg; 0.764 deg in `gesopt simulate` with the
 * corner compliance), where the skew couple stops it; with every roller
 * just inside it (ribs still open), its net axial traction (the hand
 * value) is the axial force a roller presses a rib with: light. */
Test(spatial_flange, default_ribs_lightly_loaded_at_zero_misalignment, .timeout = 30)
{
  gs_params p = sp_defaults(SUPPORT_GES, DOF_SPATIAL);
  p.bearing.flange_band_halfwidth = SP_BAND; /* the skew couple on */
  qs_result r;
  sp_solve(&p, &r);
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  double *y = sp_state(m, &r), *f = calloc((size_t)L->n, sizeof *f);
  cr_assert_eq(model_rhs(m, 0.0, y, f), 0);
  model_probe pr;
  model_probe_state(m, 0.0, y, &pr);
  cr_assert_eq(pr.flange_force_max, 0.0);
  for (int j = 0; j < L->rollers; j++) cr_assert_eq(f[SR * j + 10], 0.0, "roller %d", j);
  /* at the rib limit b_f psi = s_e/2 (0.716 deg): the ribs still open */
  const double psi = 0.999 * 0.5 * p.bearing.flange_clearance / p.bearing.flange_band_halfwidth;
  for (int j = 0; j < L->rollers; j++) y[SR * j + 7] = psi;
  cr_assert_eq(model_rhs(m, 0.0, y, f), 0);
  model_probe_state(m, 0.0, y, &pr);
  cr_assert_eq(pr.flange_force_max, 0.0);
  model_masses ms;
  model_get_masses(m, &ms);
  double worst = 0.0, Fmax = 0.0;
  for (int j = 0; j < L->rollers; j++) {
    const double Fx = ms.roller * f[SR * j + 10];
    const double Fh = hand_axial(&p, L, y, j, pr.q_inner[j], pr.q_outer[j]);
    worst = fmax(worst, fabs(Fx - Fh) / fabs(Fh));
    Fmax = fmax(Fmax, fabs(Fx));
  }
  cr_log_info("skew %.4g deg: largest net axial traction (rib force) %.4g N, hand within %.3g; "
              "q_max %.4g N", psi * 180.0 / M_PI, Fmax, worst, pr.q_max);
  cr_assert_lt(worst, 1e-9);
  cr_assert_gt(Fmax, 0.1);
  cr_assert_lt(Fmax, 0.02 * pr.q_max, "rib force %g N", Fmax);
  free(f);
  free(y);
  model_destroy(m);
}

/* The acceptance check at the simulate level: GES support at the
 * reference point (10,000 r/min, 1,000 N), aligned ring, reduced settings
 * (6 slices, modes 2..4, rtol 1e-4, 8 measured cage revolutions: the
 * window level of one revolution wanders by 0.5-1 dB): the spatial model's
 * inner ring level within 1.0 dB of the planar one and the same cage slip
 * within 0.002 (0.2 % of the cage speed).  The bound was 0.5 dB; at model
 * revision 5 (issue 39) six runs each at F_r = 1000 N + k 1e-6 N
 * (bench/ensemble.py, these settings) gave planar 75.06 +- 0.18 dB,
 * spatial 75.50 +- 0.33 dB (sd): a mean difference of 0.44 +- 0.16 dB,
 * and single runs whose difference scatters by 0.38 dB (sd), so one pair
 * (75.00 / 75.63 dB here) passes 0.5 dB by chance only; 1.0 dB is the
 * mean difference plus 1.5 sd.  That offset was the rounding-seeded skew
 * (spatial_forms below): since model revision 6 no roller skews here and
 * the run gives 74.90 against 75.17 dB (-0.27, 1.1 sd of a difference of
 * two planar draws), slip 0.00836 against 0.00837; the bound is kept. */
Test(spatial_sim, level_and_cage_slip_agree_with_planar, .timeout = 180)
{
  sim_result res[2];
  for (int d = 0; d < 2; d++) {
    gs_params p = sp_defaults(SUPPORT_GES, d ? DOF_SPATIAL : DOF_PLANAR);
    p.model.slices = 6;
    p.ring.modes = 4;
    p.solver.rtol = 1e-4;
    p.steady.sample_rate = 25600.0;
    p.steady.measure_revolutions = 8.0;
    p.steady.max_revolutions = 30.0;
    p.steady.windows = 2;
    p.steady.tolerance = 0.15;
    gs_error e;
    gs_error_clear(&e);
    cr_assert_eq(sim_run(&p, NULL, &res[d], &e), GS_OK, "%s", e.msg);
    cr_assert(res[d].steady, "%s not steady: %s", d ? "spatial" : "planar", res[d].reason);
  }
  cr_log_info("planar L %.4f dB slip %.5f (%.1f s); spatial L %.4f dB slip %.5f (%.1f s)",
              res[0].level_dB, res[0].cage_slip, res[0].wall_s, res[1].level_dB,
              res[1].cage_slip, res[1].wall_s);
  cr_assert_lt(fabs(res[1].level_dB - res[0].level_dB), 1.0, "level %g vs %g dB",
               res[1].level_dB, res[0].level_dB);
  cr_assert_lt(fabs(res[1].cage_slip - res[0].cage_slip), 2e-3, "cage slip %g vs %g",
               res[1].cage_slip, res[0].cage_slip);
}

/* Issue 36 (item 20): at zero misalignment the spatial model is the planar
 * one under every model form.  The state beta = psi = x_a = 0 (and rates)
 * is invariant there only if every per-slice sum that is odd in x is 0
 * exactly for an untilted, aligned roller (contact_odd_sum): before the
 * tilt and skew moments were summed pairwise, their rounding residue
 * (~1e-16 of the terms) seeded the skew, which is unstable at the load
 * zone's exit (growth ~1e4 /s, the same with BDF order 2 and with atol
 * 1e-16 rad, so a property of the equations), and every roller's skew
 * reached the pocket limit (1.51 deg) within ~12 ms; at the reference
 * point that moved the default form's level by +1.75 dB and modal / seed's
 * by +5.2 dB (docs/validation.md section 1.9).  Here, for each
 * form, a short run (6 slices, modes 2..4 or ceil(n/2), rtol 1e-4,
 * 2 measured cage revolutions): no roller tilts, skews or moves axially at
 * all, and the two levels agree within tol_dB, 5 sd of the difference
 * of two draws of the level at these settings (below): the spatial run
 * differs from the planar one only in the rounding of the slice law
 * against the line law (q_max to 12 digits), a perturbation no larger
 * than the ensemble's.  With the index-order sums all nine fail (skew
 * 0.0264 rad in each, the pocket limit; the levels differ by -1.59 to
 * +5.21 dB, five of them beyond tol_dB). */
/* 5 sd of the difference of two draws of the level at these settings,
 * 5 sqrt(2) sd = 7 sd, sd that of six planar runs at F_r = 1000 N +
 * k 1e-6 N, k = 1..6 (this build, 2026-12-25), dB.  The planar model is
 * the same to the last bit in every build, and with no roller skewed the
 * spatial one touches no rib (whose friction is where the native and the
 * portable builds were seen to differ, docs/model.md section 12), so the
 * other builds should draw the same levels (not checked). */
#define TOL_QS 0.61 /* quasi_static / seed: sd 0.087 */
#define TOL_QB 1.91 /* quasi_static / beam: sd 0.273 */
#define TOL_QR 0.58 /* quasi_static / radial: sd 0.083 */
#define TOL_QF 0.85 /* quasi_static / fe: sd 0.121 */
#define TOL_MB 1.77 /* modal / beam: sd 0.253 */
#define TOL_MR 0.64 /* modal / radial: sd 0.091 */
#define TOL_MS 0.35 /* modal / seed: sd 0.049 */
#define TOL_MF 0.92 /* modal / fe: sd 0.132 */
#define TOL_RS 1.84 /* rigid: sd 0.263 */

/* Cost on the shared 2-core VM (load ~7): 4-10 s per analytic form, 40 s
 * for quasi_static / fe (its FE build, ~20 s CPU, shared by the two runs)
 * and 84 s for modal / fe (34 ring modes and the interior modes: planar
 * 48 s, spatial 36 s); the timeouts leave room for the sanitizer build. */
static void forms_planar_spatial(ring_flexure fl, ges_coupling cp, double tol_dB)
{
  sim_result res[2];
  for (int d = 0; d < 2; d++) {
    gs_params p = sp_defaults(SUPPORT_GES, d ? DOF_SPATIAL : DOF_PLANAR);
    p.ring.flexure = fl;
    p.ges.coupling = cp;
    p.model.slices = 6;
    p.ring.modes = 4;
    p.solver.rtol = 1e-4;
    p.steady.sample_rate = 25600.0;
    p.steady.measure_revolutions = 2.0;
    p.steady.max_revolutions = 12.0;
    p.steady.windows = 2;
    p.steady.tolerance = 0.15;
    gs_error e;
    gs_error_clear(&e);
    cr_assert_eq(sim_run(&p, NULL, &res[d], &e), GS_OK, "%s", e.msg);
    cr_assert(res[d].steady, "%s not steady: %s", d ? "spatial" : "planar", res[d].reason);
  }
  cr_log_info("%s / %s: planar L %.4f dB (%.1f s); spatial L %.4f dB (%.1f s), skew %g rad",
              ring_flexure_name(fl), ges_coupling_name(cp), res[0].level_dB, res[0].wall_s,
              res[1].level_dB, res[1].wall_s, res[1].max_roller_skew);
  cr_assert(res[1].max_roller_skew == 0.0 && res[1].max_roller_tilt == 0.0 &&
                res[1].max_roller_axial == 0.0,
            "skew %g rad, tilt %g rad, axial %g m at zero misalignment", res[1].max_roller_skew,
            res[1].max_roller_tilt, res[1].max_roller_axial);
  cr_assert_lt(fabs(res[1].level_dB - res[0].level_dB), tol_dB, "level %.4f vs %.4f dB",
               res[1].level_dB, res[0].level_dB);
}

Test(spatial_forms, modal_beam_equals_planar, .timeout = 120)
{
  forms_planar_spatial(RING_MODAL, GES_COUPLING_BEAM, TOL_MB);
}

Test(spatial_forms, modal_radial_equals_planar, .timeout = 120)
{
  forms_planar_spatial(RING_MODAL, GES_COUPLING_RADIAL, TOL_MR);
}

Test(spatial_forms, modal_seed_equals_planar, .timeout = 120)
{
  forms_planar_spatial(RING_MODAL, GES_COUPLING_SEED, TOL_MS);
}

Test(spatial_forms, modal_fe_equals_planar, .timeout = 900)
{
  forms_planar_spatial(RING_MODAL, GES_COUPLING_FE, TOL_MF);
}

Test(spatial_forms, quasi_static_beam_equals_planar, .timeout = 120)
{
  forms_planar_spatial(RING_QUASI_STATIC, GES_COUPLING_BEAM, TOL_QB);
}

Test(spatial_forms, quasi_static_radial_equals_planar, .timeout = 120)
{
  forms_planar_spatial(RING_QUASI_STATIC, GES_COUPLING_RADIAL, TOL_QR);
}

Test(spatial_forms, quasi_static_seed_equals_planar, .timeout = 120)
{
  forms_planar_spatial(RING_QUASI_STATIC, GES_COUPLING_SEED, TOL_QS);
}

Test(spatial_forms, quasi_static_fe_equals_planar, .timeout = 600)
{
  forms_planar_spatial(RING_QUASI_STATIC, GES_COUPLING_FE, TOL_QF);
}

Test(spatial_forms, rigid_equals_planar, .timeout = 120)
{
  forms_planar_spatial(RING_RIGID, GES_COUPLING_SEED, TOL_RS);
}
