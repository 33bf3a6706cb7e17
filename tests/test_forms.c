/* test_forms.c - the model forms of the outer ring and the GES coupling
 * (ring.flexure modal | quasi_static | rigid, ges.coupling beam | radial |
 * seed; docs/model.md "Model forms", shared/MODEL.md section 17):
 *
 *   - the quasi-static ring's condensation at the static solution gives the
 *     flexure that `gesopt static` solves for (the modal balance), 1e-6;
 *   - a rigid ring on the radial coupling is carried by (n/2) K_rr, K_rr =
 *     k_chord sin^2(phi/2) + k_bisector cos^2(phi/2) from the closed-form
 *     beam flexibilities, on the model's ring forces and in ges.h;
 *   - the seed coupling carries the translation by the full beams:
 *     (n/2)(k_chord + k_bisector);
 *   - a slow, heavily loaded quasi-static run has the static mean roller
 *     load (5 %).
 * Energy conservation of every form: test_model.c.
 */
#include "io/config.h"
#include "physics/ges.h"
#include "physics/model.h"
#include "solve/sim.h"
#include "solve/qs.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RPM (2.0 * M_PI / 60.0)

static void form(gs_params *p, int flexure, int coupling)
{
  cfg_defaults(p);
  p->ring.flexure = flexure;
  p->ges.coupling = coupling;
}

Test(forms, quasi_static_flexure_equals_static_solution, .timeout = 60)
{
  for (int c = GES_COUPLING_BEAM; c <= GES_COUPLING_SEED; c++) {
    gs_params p;
    form(&p, RING_QUASI_STATIC, c);
    p.operating.radial_load = 2385.0;
    gs_error e;
    gs_error_clear(&e);
    qs_result r;
    cr_assert_eq(qs_solve(&p, &r, &e), GS_OK, "%s", e.msg);
    model *m = NULL;
    cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
    const model_layout *L = model_get_layout(m);
    cr_assert_eq(L->nmodes, 0, "the quasi-static ring has no mode states");
    double *y = calloc((size_t)L->n, sizeof *y);
    cr_assert_eq(qs_initial_state(m, &r, y, &e), GS_OK, "%s", e.msg);
    double a[GS_MAX_MODES + 1], b[GS_MAX_MODES + 1];
    cr_assert_eq(model_flexure(m, y, a, b), 0);
    double amax = 0.0, dmax = 0.0;
    for (int k = 2; k <= p.ring.modes; k++) {
      amax = fmax(amax, fmax(fabs(r.modes_a[k]), fabs(r.modes_b[k])));
      dmax = fmax(dmax, fmax(fabs(a[k] - r.modes_a[k]), fabs(b[k] - r.modes_b[k])));
    }
    cr_assert(amax > 1e-9, "coupling %d: the static flexure is not trivial (%g m)", c, amax);
    cr_assert(dmax <= 1e-6 * amax, "coupling %d: condensation %g m from the static flexure %g m",
              c, dmax, amax);
    free(y);
    model_destroy(m);
  }
}

/* (n/2) K_rr from the section 9 flexibilities, independently of ges.c. */
static double radial_closed(const gs_params *p, double *kx_ky_half)
{
  const ges_params *g = &p->ges;
  const double n = (double)g->arc_count;
  const double phi = 2.0 * M_PI / n - g->transition_angle;
  const double H = g->beam_thickness, b = g->width;
  const double R = 0.5 * g->bore + g->sleeve_thickness + g->groove_gap + 0.5 * H;
  const double E = g->E, G = E / (2.0 * (1.0 + g->nu));
  const double EI = E * b * H * H * H / 12.0, EA = E * b * H, GA = G * b * H;
  const double mu = g->shear_coefficient, s = sin(phi), s2 = sin(0.5 * phi);
  const double d22 = R * R * R / EI * (0.5 * phi + 0.5 * s - 4.0 * s2 * s2 / phi) +
                     R / EA * 0.5 * (phi + s) + mu * R / GA * 0.5 * (phi - s);
  const double d33 = R * R * R / EI * 0.5 * (phi - s) + R / EA * 0.5 * (phi - s) +
                     mu * R / GA * 0.5 * (phi + s);
  const double kx = 1.0 / d22, ky = 1.0 / d33, c2 = cos(0.5 * phi);
  *kx_ky_half = 0.5 * n * (kx + ky);
  return 0.5 * n * (kx * s2 * s2 + ky * c2 * c2);
}

/* The ring translation's stiffness on the model: rollers at the pitch
 * radius inside the clearance (no contact), quasi-static flags (no cage),
 * the ring moved by u along Y; returns -F_y / u. */
static double model_translation_stiffness(const gs_params *p)
{
  gs_error e;
  gs_error_clear(&e);
  model *m = NULL;
  cr_assert_eq(model_create(p, &m, &e), GS_OK, "%s", e.msg);
  model_set_flags(m, MODEL_QUASISTATIC);
  model_set_load_scale(m, 0.0);
  const model_layout *L = model_get_layout(m);
  double *y = calloc((size_t)L->n, sizeof *y);
  for (int j = 0; j < L->rollers; j++) {
    y[L->roller0 + L->roller_stride * j] = 0.5 * p->bearing.pitch_diameter;
    y[L->roller0 + L->roller_stride * j + 2] = 2.0 * M_PI * (double)j / (double)L->rollers;
  }
  const double u = 1.37e-7;
  y[L->outer] = u;
  double f[4 + 2 * GS_MAX_MODES];
  cr_assert_eq(model_ring_forces(m, 0.0, y, f), 0);
  cr_assert(fabs(f[3]) <= 1e-9 * fabs(f[2]), "no cross stiffness: F_z %g, F_y %g", f[3], f[2]);
  free(y);
  model_destroy(m);
  return -f[2] / u;
}

Test(forms, rigid_ring_radial_coupling_stiffness)
{
  gs_params p;
  form(&p, RING_RIGID, GES_COUPLING_RADIAL);
  p.ges.arc_count = 22;
  p.ges.beam_thickness = 0.437e-3;
  double full;
  const double krr = radial_closed(&p, &full);
  ges_beam b;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(ges_beam_init(&p.ges, &b, &e), GS_OK);
  cr_assert(fabs(ges_support_radial_stiffness(&p.ges, &b) - krr) <= 1e-9 * krr, "ges.h %g, closed %g",
            ges_support_radial_stiffness(&p.ges, &b), krr);
  double K[2][2];
  ges_support_stiffness(&p.ges, &b, K);
  cr_assert(fabs(K[0][0] - krr) <= 1e-9 * krr && fabs(K[1][1] - krr) <= 1e-9 * krr,
            "summed radial springs %g %g, (n/2) K_rr %g", K[0][0], K[1][1], krr);
  const double km = model_translation_stiffness(&p);
  cr_assert(fabs(km - krr) <= 1e-9 * krr, "model %g N/m, (n/2) K_rr %g N/m", km, krr);
  cr_assert(krr < 0.2 * full, "the radial springs are far softer than the beams (%g, %g)", krr,
            full);
  /* the seed coupling carries the translation by the full beams */
  p.ges.coupling = GES_COUPLING_SEED;
  const double ks = model_translation_stiffness(&p);
  cr_assert(fabs(ks - full) <= 1e-9 * full, "seed %g N/m, (n/2)(k_x + k_y) %g N/m", ks, full);
}

/* As test_sim.c's slow heavy rigid run, on the quasi-static radial form. */
Test(forms, quasi_static_slow_heavy_mean_loads, .timeout = 240)
{
  gs_params p;
  form(&p, RING_QUASI_STATIC, GES_COUPLING_RADIAL);
  p.model.support = SUPPORT_GES;
  p.model.slices = 6;
  p.operating.speed = 2000.0 * RPM;
  p.operating.radial_load = 2000.0;
  p.solver.rtol = 1e-4;
  p.steady.sample_rate = 25600.0;
  p.steady.measure_revolutions = 2.0;
  p.steady.max_revolutions = 20.0;
  p.steady.windows = 2;
  p.steady.tolerance = 0.3;
  gs_error e;
  gs_error_clear(&e);
  sim_options o;
  memset(&o, 0, sizeof o);
  sim_result r;
  cr_assert_eq(sim_run(&p, &o, &r, &e), GS_OK, "%s", e.msg);
  cr_assert(r.steady, "not steady: %s", r.reason);
  qs_result q;
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "%s", e.msg);
  cr_assert(fabs(r.mean_q_max - q.q_max) < 0.05 * q.q_max, "mean q_max %g, quasi-static %g",
            r.mean_q_max, q.q_max);
  cr_assert(r.flexure_max > 0.0, "the ring flexes");
}
