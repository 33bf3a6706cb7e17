/* test_model.c - assembly of the bearing model (src/physics/model.c): no-slip
 * kinematics, energy conservation of the undamped model (RK4 written here),
 * symmetry of the contact stiffness, agreement with the quasi-static
 * solution, the Jacobian pattern against finite differences, and the
 * error paths.  The force laws themselves are tested in test_contact.c,
 * test_lube.c, test_cage.c, test_ges.c and test_ring.c. */
#include "io/config.h"
#include "physics/model.h"
#include "physics/ring.h"
#include "physics/model_jac.h"
#include "solve/qs.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static gs_params defaults(support_kind s)
{
  gs_params p;
  cfg_defaults(&p);
  p.model.support = s;
  return p;
}

/* The defaults in the ring-dynamics extension (ring.flexure modal,
 * ges.coupling beam): its ring carries 2 (K - 1) modal states and its
 * structured Jacobian is exact, which the layout and Jacobian tests below
 * check; the default form (quasi_static / seed) condenses the flexure (no
 * ring states) and its Newton matrix holds the flexure fixed. */
static gs_params modal_defaults(support_kind s)
{
  gs_params p = defaults(s);
  p.ring.flexure = RING_MODAL;
  p.ges.coupling = GES_COUPLING_BEAM;
  return p;
}

/* Everything that dissipates or feeds energy switched off. */
static void conservative(gs_params *p)
{
  p->lube.traction_A = p->lube.traction_B = p->lube.traction_D = 0.0;
  p->lube.film_damping_ratio = 0.0;
  p->lube.drag_coefficient = 0.0;
  p->lube.viscosity = 0.0;        /* no land film, no Martin force */
  p->lube.oil_fraction = 0.0;
  p->lube.air_density = 0.0;      /* no windage */
  p->cage.contact_damping_ratio = 0.0;
  p->cage.pocket_friction = 0.0;
  p->cage.land_friction = 0.0;
  p->cage.hydrodynamic_pocket = 0;
  p->ges.damping_ratio = 0.0;
  p->ring.damping_ratio = 0.0;
  p->operating.unbalance = 0.0;
}

/* A loaded dynamic state from the quasi-static solution. */
static double *qs_state(model *m, const gs_params *p, qs_result *r)
{
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(qs_solve(p, r, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  double *y = calloc((size_t)L->n, sizeof *y);
  cr_assert_eq(qs_initial_state(m, r, y, &e), GS_OK, "%s", e.msg);
  return y;
}

/* At no slip (r thetadot = w_i R_ir - r thetadot, w_j = -2 r thetadot/D)
 * both races have du = 0: with preload, every contact is loaded, but no
 * traction acts, so with drag, windage and pocket out of the way the
 * tangential and spin accelerations vanish; a 1 % spin error gives a
 * traction of the expected sign. */
Test(model_kinematics, no_slip_gives_no_traction)
{
  gs_params p = defaults(SUPPORT_RIGID);
  p.bearing.clearance = -7.3e-6; /* preload: all rollers loaded */
  p.lube.drag_coefficient = 0.0;
  p.lube.air_density = 0.0;
  p.lube.oil_fraction = 0.0;
  p.cage.hydrodynamic_pocket = 0;
  p.operating.speed = 9137.0 * M_PI / 30.0;
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  double *y = calloc((size_t)L->n, sizeof *y), *yd = calloc((size_t)L->n, sizeof *yd);
  const double D = p.bearing.roller_diameter, dm = p.bearing.pitch_diameter;
  const double Rir = 0.5 * (dm - D) - 0.25 * p.bearing.clearance;
  const double r = 0.5 * dm, w = p.operating.speed;
  const double thd = w * Rir / (2.0 * r);
  for (int j = 0; j < L->rollers; j++) {
    y[5 * j] = r;
    y[5 * j + 2] = 2.0 * M_PI * j / L->rollers + 0.1234;
    y[5 * j + 3] = thd;
    y[5 * j + 4] = -2.0 * r * thd / D;
  }
  y[L->cage + 4] = 0.1234;
  y[L->cage + 5] = thd;
  cr_assert_eq(model_rhs(m, 0.0, y, yd), 0);
  for (int j = 0; j < L->rollers; j++) {
    cr_assert_lt(fabs(yd[5 * j + 3]), 1e-6 * thd * thd, "roller %d thetaddot %g", j, yd[5 * j + 3]);
    cr_assert_lt(fabs(yd[5 * j + 4]), 1e-6 * thd * thd, "roller %d omegadot %g", j, yd[5 * j + 4]);
  }
  /* roller spinning 1 % too fast (more negative): the inner race is slower
   * than the roller surface there -> traction decelerates the spin */
  y[4] *= 1.01;
  cr_assert_eq(model_rhs(m, 0.0, y, yd), 0);
  cr_assert_gt(yd[4], 1e3, "spin acceleration %g", yd[4]);
  /* MODEL.md section 3 formula at zero clearance is the same no-slip point */
  const double wc0 = 0.5 * w * (1.0 - D / dm);
  cr_assert_lt(fabs(w * 0.5 * (dm - D) - 2.0 * r * wc0), 1e-12 * w * dm);
  cr_assert_lt(fabs(-(dm / D) * wc0 - (-2.0 * r * wc0 / D)), 1e-12 * w);
  free(y);
  free(yd);
  model_destroy(m);
}

/* RK4 step written here (independent of the project's integrator). */
static void rk4(model *m, double t, double h, double *y, int n, double *k1, double *k2,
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

static void energy_run_form(support_kind s, int modes, int flexure, int coupling, double *drift,
                            double *exchanged)
{
  gs_params p = defaults(s);
  conservative(&p);
  p.ring.modes = modes;
  p.ring.flexure = flexure;
  p.ges.coupling = coupling;
  p.operating.speed = 3217.0 * M_PI / 30.0;
  p.operating.radial_load = 873.0;
  p.model.slices = 5;
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  qs_result r;
  double *y = qs_state(m, &p, &r);
  const model_layout *L = model_get_layout(m);
  const int n = L->n;
  /* kick the rings and the cage so that contacts, the pocket and the land
   * exchange energy: inner ring velocity, cage velocity and spin offset */
  y[L->inner + 2] = 0.0213;
  y[L->inner + 3] = -0.0117;
  y[L->cage + 2] = 0.31;
  y[L->cage + 5] *= 1.05;
  if (L->outer >= 0) {
    y[L->outer + 3] = 0.0071;
    if (L->nmodes > 0) y[L->modes + 2] = 0.0043;
  }
  double *k1 = malloc((size_t)n * sizeof *k1), *k2 = malloc((size_t)n * sizeof *k2);
  double *k3 = malloc((size_t)n * sizeof *k3), *k4 = malloc((size_t)n * sizeof *k4);
  double *yt = malloc((size_t)n * sizeof *yt);
  double T0, V0;
  model_energy(m, y, &T0, &V0);
  const double E0 = T0 + V0;
  double Vmin = V0, Vmax = V0, dmax = 0.0;
  const double h = 2.5e-8;
  for (int it = 0; it < 24000; it++) {
    rk4(m, it * h, h, y, n, k1, k2, k3, k4, yt);
    double T, V;
    model_energy(m, y, &T, &V);
    Vmin = fmin(Vmin, V);
    Vmax = fmax(Vmax, V);
    dmax = fmax(dmax, fabs(T + V - E0));
  }
  *drift = dmax;
  *exchanged = Vmax - Vmin;
  free(k1);
  free(k2);
  free(k3);
  free(k4);
  free(yt);
  free(y);
  model_destroy(m);
}

static void energy_run(support_kind s, int modes, double *drift, double *exchanged)
{
  energy_run_form(s, modes, RING_MODAL, GES_COUPLING_BEAM, drift, exchanged);
}

/* Undamped, traction-free model (RK4, h = 25 ns, 0.6 ms): kinetic + contact potential (slices,
 * K w/l delta^(19/9)/(19/9)) + pocket + beams + ring strain - load work is
 * conserved; the drift is compared with the energy the potentials exchange. */
Test(model_energy, conserved_rigid_support, .timeout = 60)
{
  double drift, exch;
  energy_run(SUPPORT_RIGID, 1, &drift, &exch);
  cr_assert_gt(exch, 1e-6, "no exchange %g J", exch);
  cr_assert_lt(drift, 2e-6 * exch, "drift %g J of exchanged %g J", drift, exch);
}

Test(model_energy, conserved_flexible_ring_on_ges, .timeout = 60)
{
  double drift, exch;
  energy_run(SUPPORT_GES, 6, &drift, &exch);
  cr_assert_gt(exch, 1e-6, "no exchange %g J", exch);
  cr_assert_lt(drift, 2e-6 * exch, "drift %g J of exchanged %g J", drift, exch);
}

/* The other forms (docs/model.md "Model forms"): the radial and seed
 * couplings' ring matrices are the Hessian of their beam potential; the
 * quasi-static ring's flexure minimises the potential at every instant,
 * so it takes no work and the rest is conserved as before. */
Test(model_energy, conserved_other_forms, .timeout = 120)
{
  const int forms[3][2] = {{RING_MODAL, GES_COUPLING_RADIAL},
                           {RING_MODAL, GES_COUPLING_SEED},
                           {RING_QUASI_STATIC, GES_COUPLING_SEED}};
  for (int f = 0; f < 3; f++) {
    double drift, exch;
    energy_run_form(SUPPORT_GES, 6, forms[f][0], forms[f][1], &drift, &exch);
    cr_assert_gt(exch, 1e-6, "form %d: no exchange %g J", f, exch);
    cr_assert_lt(drift, 2e-6 * exch, "form %d: drift %g J of exchanged %g J", f, drift, exch);
  }
}

/* The inner ring contact stiffness (rollers held) is the Hessian of the
 * contact potential: symmetric, d F_y/d z = d F_z/d y, and negative
 * definite. */
Test(model_assembly, inner_ring_stiffness_symmetric)
{
  gs_params p = defaults(SUPPORT_GES);
  /* the seed's beams: under the FE support (ten times softer) the outer
   * ring's flexure spreads the load zone and the stiffness across the
   * load is as large as along it, so the last check is the stiff ring's */
  p.ges.coupling = GES_COUPLING_SEED;
  p.operating.radial_load = 1311.0;
  p.operating.load_angle = 0.4137;
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  model_set_flags(m, MODEL_QUASISTATIC);
  qs_result r;
  double *y = qs_state(m, &p, &r);
  const model_layout *L = model_get_layout(m);
  const int nf = 4 + 2 * L->nmodes;
  double *fp = calloc((size_t)nf, sizeof *fp), *fm = calloc((size_t)nf, sizeof *fm);
  double Kt[2][2];
  const double h = 2e-9;
  for (int c = 0; c < 2; c++) {
    const double y0 = y[L->inner + c];
    y[L->inner + c] = y0 + h;
    model_ring_forces(m, 0.0, y, fp);
    y[L->inner + c] = y0 - h;
    model_ring_forces(m, 0.0, y, fm);
    y[L->inner + c] = y0;
    for (int rr = 0; rr < 2; rr++) Kt[rr][c] = (fp[rr] - fm[rr]) / (2.0 * h);
  }
  const double kd = fmax(fabs(Kt[0][0]), fabs(Kt[1][1]));
  cr_assert_gt(kd, 1e7);
  cr_assert_lt(fabs(Kt[0][1] - Kt[1][0]), 1e-5 * kd, "Kyz %g Kzy %g", Kt[0][1], Kt[1][0]);
  cr_assert_lt(Kt[0][0], 0.0);
  cr_assert_lt(Kt[1][1], 0.0);
  cr_assert_gt(Kt[0][0] * Kt[1][1] - Kt[0][1] * Kt[1][0], 0.0);
  /* the load direction is the stiff one (load zone about 0.4137 rad) */
  const double c = cos(0.4137), s = sin(0.4137);
  const double kl = c * c * Kt[0][0] + 2 * s * c * Kt[0][1] + s * s * Kt[1][1];
  const double kp = s * s * Kt[0][0] - 2 * s * c * Kt[0][1] + c * c * Kt[1][1];
  cr_assert_gt(fabs(kl), fabs(kp));
  free(fp);
  free(fm);
  free(y);
  model_destroy(m);
}

/* model_rhs at the quasi-static state: the static code and the dynamic
 * code agree.  In the quasi-static mode the ring and roller radial
 * accelerations vanish to the solver tolerance; in the full model only the
 * damping of the orbiting rollers (approach rates from the ring offsets)
 * and the drag remain, a small fraction of F_r/m. */
Test(model_assembly, rhs_at_static_state)
{
  for (int s = 0; s < 2; s++) {
    gs_params p = defaults(s ? SUPPORT_GES : SUPPORT_RIGID);
    /* the seed's beams: under fe the quasi-static ring's 68 flexure
     * coordinates leave the outer ring's residual at 3e-8 F_r, the inner
     * Newton's 1e-11 m, above the 1e-8 this test holds */
    p.ges.coupling = GES_COUPLING_SEED;
    p.operating.radial_load = 1000.0;
    p.operating.speed = 10000.0 * M_PI / 30.0;
    model *m = NULL;
    gs_error e;
    cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
    qs_result r;
    double *y = qs_state(m, &p, &r);
    const model_layout *L = model_get_layout(m);
    double *yd = calloc((size_t)L->n, sizeof *yd);
    model_masses ms;
    model_get_masses(m, &ms);
    const double Fr = p.operating.radial_load;
    for (int mode = 0; mode < 2; mode++) {
      model_set_flags(m, mode == 0 ? MODEL_QUASISTATIC : 0u);
      cr_assert_eq(model_rhs(m, 0.0, y, yd), 0);
      const double tol = mode == 0 ? 1e-8 : 2e-2;
      const double ai = hypot(yd[L->inner + 2], yd[L->inner + 3]) * ms.inner / Fr;
      cr_assert_lt(ai, tol, "support %d mode %d inner %g", s, mode, ai);
      if (L->outer >= 0) {
        const double ao = hypot(yd[L->outer + 2], yd[L->outer + 3]) * ms.outer / Fr;
        cr_assert_lt(ao, tol, "outer %g", ao);
        for (int q = 0; q < L->nmodes; q++) {
          const double am = fabs(yd[L->modes + 4 * q + 2]) * ms.modal[q + 2] / Fr;
          cr_assert_lt(am, tol, "mode %d: %g", q + 2, am);
        }
      }
      for (int j = 0; j < L->rollers; j++) {
        const double ar = fabs(yd[5 * j + 1]) * ms.roller / Fr;
        cr_assert_lt(ar, tol, "roller %d radial %g", j, ar);
      }
    }
    free(yd);
    free(y);
    model_destroy(m);
  }
}

/* Every non-zero of a finite-difference Jacobian at a dynamic state (pocket
 * and land engaged) is inside model_jacobian_pattern, and the pattern is
 * sorted column-major. */
Test(model_assembly, jacobian_pattern_covers_fd)
{
  gs_params p = modal_defaults(SUPPORT_GES);
  p.ring.modes = 4;
  p.cage.hydrodynamic_pocket = 1;
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  qs_result r;
  double *y = qs_state(m, &p, &r);
  const model_layout *L = model_get_layout(m);
  const int n = L->n;
  /* push the cage against the land and shift it so that pockets touch */
  y[L->cage] += 0.21e-3;
  y[L->cage + 4] += 0.09e-3 / (0.5 * p.bearing.pitch_diameter);
  const int nnz = model_jacobian_pattern(m, NULL, NULL, 0);
  cr_assert_gt(nnz, n);
  cr_assert_lt(nnz, n * n);
  int *rows = malloc((size_t)nnz * sizeof *rows), *cols = malloc((size_t)nnz * sizeof *cols);
  cr_assert_eq(model_jacobian_pattern(m, rows, cols, nnz), nnz);
  char *in = calloc((size_t)(n * n), 1);
  for (int k = 0; k < nnz; k++) {
    in[cols[k] * n + rows[k]] = 1;
    if (k > 0)
      cr_assert(cols[k] > cols[k - 1] || (cols[k] == cols[k - 1] && rows[k] > rows[k - 1]));
  }
  double *f0 = malloc((size_t)n * sizeof *f0), *f1 = malloc((size_t)n * sizeof *f1);
  cr_assert_eq(model_rhs(m, 0.0, y, f0), 0);
  int found = 0;
  for (int c = 0; c < n; c++) {
    const double y0 = y[c];
    const double h = 1e-7 * fmax(fabs(y0), 1e-4);
    y[c] = y0 + h;
    cr_assert_eq(model_rhs(m, 0.0, y, f1), 0);
    y[c] = y0;
    for (int rr = 0; rr < n; rr++)
      if (f1[rr] != f0[rr]) {
        found++;
        cr_assert(in[c * n + rr], "d ydot[%d] / d y[%d] = %g outside the pattern", rr, c,
                  (f1[rr] - f0[rr]) / h);
      }
  }
  cr_assert_gt(found, n);
  free(in);
  free(rows);
  free(cols);
  free(f0);
  free(f1);
  free(y);
  model_destroy(m);
}

/* Error paths: bad parameters at creation, non-finite state and a roller
 * outside the bearing are recoverable (> 0) failures of model_rhs. */
Test(model_errors, create_and_rhs)
{
  gs_params p = defaults(SUPPORT_RIGID);
  model *m = NULL;
  gs_error e;
  p.bearing.roller_count = 2;
  cr_assert_eq(model_create(&p, &m, &e), GS_EINPUT);
  cr_assert_null(m);
  cr_assert(strstr(e.msg, "roller count") != NULL, "%s", e.msg);
  p = defaults(SUPPORT_GES);
  p.ges.transition_angle = 20.0 * M_PI / 180.0; /* span 2 pi/24 - alpha < 0 */
  cr_assert_eq(model_create(&p, &m, &e), GS_EINPUT);
  p = defaults(SUPPORT_GES);
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  model_destroy(NULL);
  qs_result r;
  double *y = qs_state(m, &p, &r);
  const model_layout *L = model_get_layout(m);
  double *yd = calloc((size_t)L->n, sizeof *yd);
  cr_assert_eq(model_rhs(m, 0.0, y, yd), 0);
  const double keep = y[L->cage + 1];
  y[L->cage + 1] = NAN;
  cr_assert_gt(model_rhs(m, 0.0, y, yd), 0);
  y[L->cage + 1] = keep;
  y[5 * 3] = 0.5 * p.bearing.pitch_diameter + 0.51 * p.bearing.roller_diameter;
  cr_assert_gt(model_rhs(m, 0.0, y, yd), 0);
  free(yd);
  free(y);
  model_destroy(m);
}

/* Layout: the rigid support has no outer ring states; GES has 4 + 4 (K-1). */
Test(model_layout, rigid_and_ges)
{
  gs_params p = defaults(SUPPORT_RIGID);
  model *m = NULL;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const model_layout *L = model_get_layout(m);
  const int Z = p.bearing.roller_count;
  cr_assert_eq(L->outer, -1);
  cr_assert_eq(L->n, 5 * Z + 6 + 4);
  model_destroy(m);
  p = modal_defaults(SUPPORT_GES);
  p.ring.modes = 7;
  p.ges.arc_count = 12; /* K = 7 >= n/2 = 6: kept (ring_mode_count) */
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  L = model_get_layout(m);
  cr_assert_eq(L->n, 5 * Z + 6 + 4 + 4 + 4 * 6);
  cr_assert_eq(L->nmodes, 6);
  cr_assert_eq(L->modes, L->outer + 4);
  model_masses ms;
  model_get_masses(m, &ms);
  const double D = 8e-3, l = 7.6e-3;
  cr_assert_lt(fabs(ms.roller - 7850.0 * M_PI * D * D * l / 4.0), 1e-12);
  cr_assert_lt(fabs(ms.roller_inertia - ms.roller * D * D / 8.0), 1e-15);
  const double Rir = 0.5 * (65e-3 - D) - 0.25 * 20e-6;
  cr_assert_lt(fabs(ms.inner - 7850.0 * M_PI * (Rir * Rir - 0.025 * 0.025) * 16e-3), 1e-9);
  model_destroy(m);
}

/* MODEL.md section 8: the flexure must resolve the support spacing,
 * K >= n/2.  ring.modes is raised to ceil(n/2) (ring_mode_count), never
 * lowered; the layout carries 4 (K - 1) modal states; a rigid ring has
 * none whatever n. */
Test(model_layout, ring_modes_follow_the_beams)
{
  static const struct { int n, modes, K; } c[] = {
      {16, 12, 12}, {24, 12, 12}, {25, 12, 13}, {26, 12, 13}, {32, 12, 16},
      {32, 20, 20}, {96, 2, 48}, {3, 2, 2}};
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    gs_params p = modal_defaults(SUPPORT_GES);
    p.ges.arc_count = c[i].n;
    p.ges.transition_angle = 0.25 * (2.0 * M_PI / c[i].n); /* a beam span > 0 at any n */
    p.ring.modes = c[i].modes;
    cr_assert_eq(ring_mode_count(&p), c[i].K, "n %d, ring.modes %d", c[i].n, c[i].modes);
    model *m = NULL;
    gs_error e;
    cr_assert_eq(model_create(&p, &m, &e), GS_OK, "n %d: %s", c[i].n, e.msg);
    const model_layout *L = model_get_layout(m);
    cr_assert_eq(L->nmodes, c[i].K - 1, "n %d", c[i].n);
    cr_assert_eq(L->n, L->outer + 4 + 4 * (c[i].K - 1), "n %d", c[i].n);
    model_destroy(m);
    p.ring.flexure = RING_RIGID;
    cr_assert_eq(ring_mode_count(&p), 1, "rigid ring, n %d", c[i].n);
  }
}

/* The structured Jacobian (per-roller contributions, modal columns by the
 * chain rule, stop and beams analytic) equals the plain
 * forward-difference Jacobian of model_rhs with the same increments
 * 1e-8 (|y_i| + typical size) (so only a wrong structure, not the
 * truncation error, can make them differ), and has no entry outside the
 * pattern; at a dynamic state with pocket, land and traction active. */
Test(model_assembly, structured_jacobian_matches_plain_fd, .timeout = 60)
{
  for (int s = 0; s < 3; s++) {
    gs_params p = modal_defaults(s ? SUPPORT_GES : SUPPORT_RIGID);
    p.ring.modes = 12; /* K = n/2 for the default n = 24 (ring_mode_count) */
    if (s == 2) p.ges.groove_gap = 1.3e-6; /* the travel stop engages */
    p.cage.hydrodynamic_pocket = 1;
    model *m = NULL;
    gs_error e;
    cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
    qs_result r;
    double *y = qs_state(m, &p, &r);
    const model_layout *L = model_get_layout(m);
    const int n = L->n;
    /* cage off centre in the land film and turned so that a few pockets
     * touch (offsets up to about 0.104 mm against half the clearance, 0.1) */
    y[L->cage] += 0.041e-3;
    y[L->cage + 4] += 0.062e-3 / (0.5 * p.bearing.pitch_diameter);
    for (int j = 0; j < L->rollers; j++) {
      y[5 * j + 1] = 1.3e-3 * sin(j);   /* radial rates */
      y[5 * j + 4] *= 1.0 + 0.01 * cos(j); /* some slip */
    }
    model_probe pr;
    model_probe_state(m, 0.0, y, &pr);
    cr_assert_gt(pr.pocket_force_max, 1.0, "no pocket contact: %g N", pr.pocket_force_max);
    if (s == 2) cr_assert_gt(pr.flexure_max + pr.ges_deflection, 1.3e-6);
    double *J = malloc((size_t)(n * n) * sizeof *J), *f0 = malloc((size_t)n * sizeof *f0);
    double *fp = malloc((size_t)n * sizeof *fp);
    cr_assert_eq(model_rhs(m, 0.0, y, f0), 0);
    cr_assert_eq(model_jacobian(m, 0.0, y, f0, J), 0);
    const int nnz = model_jacobian_pattern(m, NULL, NULL, 0);
    int *rows = malloc((size_t)nnz * sizeof *rows), *cols = malloc((size_t)nnz * sizeof *cols);
    model_jacobian_pattern(m, rows, cols, nnz);
    char *in = calloc((size_t)(n * n), 1);
    for (int k = 0; k < nnz; k++) in[cols[k] * n + rows[k]] = 1;
    double worst = 0.0, wj = 0.0, wd = 0.0;
    int wi = -1, wc = -1;
    for (int c = 0; c < n; c++) {
      const double y0 = y[c];
      /* typical sizes: positions 1e-3 m (rollers' r 1e-2 m), angles 1,
       * velocities 1 m/s, orbital and cage speeds 100 rad/s, spin 1000 */
      static const double roller_typ[5] = {1e-2, 1.0, 1.0, 100.0, 1000.0};
      static const double cage_typ[6] = {1e-3, 1e-3, 1.0, 1.0, 1.0, 100.0};
      const int ring_local = (c - L->inner) % 4; /* inner, outer, modes: stride 4 */
      const double typ = c < L->cage    ? roller_typ[c % 5]
                         : c < L->inner ? cage_typ[c - L->cage]
                                        : (ring_local < 2 ? 1e-3 : 1.0);
      const double h = 1e-8 * (fabs(y0) + typ);
      y[c] = y0 + h;
      cr_assert_eq(model_rhs(m, 0.0, y, fp), 0);
      y[c] = y0;
      double cmax = 0.0;
      for (int i = 0; i < n; i++) cmax = fmax(cmax, fabs(fp[i] - f0[i]) / h);
      for (int i = 0; i < n; i++) {
        const double d = (fp[i] - f0[i]) / h;
        if (!in[c * n + i]) cr_assert_eq(J[c * n + i], 0.0, "entry (%d, %d) outside the pattern", i, c);
        if (cmax > 0.0 && fabs(J[c * n + i] - d) / cmax > worst) {
          worst = fabs(J[c * n + i] - d) / cmax;
          wi = i;
          wc = c;
          wj = J[c * n + i];
          wd = d;
        }
      }
    }
    cr_log_info("support %d: worst %g at (%d, %d)", s, worst, wi, wc);
    /* modal columns: the structured Jacobian differentiates along w by the
     * chain rule, the plain one perturbs a_k, b_k; the two increments
     * differ, so their truncation errors do (measured at K = 12: 1.0e-5
     * on the GES, 1.5e-5 with the stop; a wrong entry is off by O(1)) */
    cr_assert_lt(worst, 2e-5, "support %d: largest column-relative difference %g at (%d, %d): %g vs %g",
                 s, worst, wi, wc, wj, wd);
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
