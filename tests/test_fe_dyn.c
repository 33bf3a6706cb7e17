/* test_fe_dyn.c - the FE-reduced support in the dynamics (ges.coupling fe,
 * src/fe/fe_support.c, src/physics/support.c): against the finite elements
 * it came from, which the reduction does not use for these checks.
 *
 *   - the model's ring block (the reduced stiffness, its diagonal mass and
 *     the Craig-Bampton interior modes) has the FE's lowest mode of each
 *     k = 1..6 and its first beam-local mode within 3 %;
 *   - the static model under fe gives the FE's raceway displacement at the
 *     most loaded roller (the FE loaded by the static model's roller
 *     loads) within 5 %, and its change as the beams turn by half a roller
 *     pitch within 20 %;
 *   - the beam and post stress at the hot spots is the FE's von Mises
 *     maximum under the same loads within 5 %;
 *   - one build per design (the cache), the slot in the hash under fe only.
 */
#include "helpers.h"
#include "fe/fe_ges.h"
#include "fe/fe_support.h"
#include "io/config.h"
#include "physics/model_impl.h"
#include "physics/support.h"
#include "solve/qs.h"
#include "solve/sim.h"

#include <criterion/criterion.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void fe_params(gs_params *p, int flexure)
{
  cfg_defaults(p);
  p->model.support = SUPPORT_GES;
  p->ges.coupling = GES_COUPLING_FE;
  p->ring.flexure = flexure;
}

/* The FE's own answer for the loads of a static solution. */
static void fe_of(const gs_params *p, const qs_result *q, int nmodes, fe_ges_result *fe)
{
  fe_ges_loads ld = {0};
  ld.count = p->bearing.roller_count;
  for (int j = 0; j < ld.count; j++) {
    ld.theta[j] = q->roller_theta[j];
    ld.q[j] = q->q_outer[j];
  }
  ld.roller_radius = 0.5 * p->bearing.roller_diameter;
  ld.roller_length = p->bearing.roller_length;
  fe_ges_layout L;
  gs_error e;
  cr_assert_eq(fe_ges_layout_init(p, &L, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(fe_ges_analyse(&L, 1, p->operating.load_angle, &ld, &ld, nmodes, fe, &e), GS_OK,
               "%s", e.msg);
}

/* The model's raceway displacement at roller j of a static solution. */
static double model_w(const gs_params *p, const qs_result *q, int j)
{
  ring_modes r;
  gs_error e;
  cr_assert_eq(ring_init_model(p, &r, &e), GS_OK, "%s", e.msg);
  const double th = q->roller_theta[j];
  return q->outer_disp[0] * cos(th) + q->outer_disp[1] * sin(th) +
         ring_radial(&r, q->modes_a, q->modes_b, th);
}

Test(fe_dyn, ring_block_has_the_fe_modes_and_its_beam_local_mode, .timeout = 180)
{
  gs_params p;
  fe_params(&p, RING_MODAL);
  model *m;
  gs_error e;
  cr_assert_eq(model_create(&p, &m, &e), GS_OK, "%s", e.msg);
  const int d = m->dimr;
  cr_assert_eq(m->K, 24 + 10, "K = n + Z/2");
  cr_assert_gt(m->ni, 0, "interior modes below 1.5 x 25.6 kHz");
  cr_assert_eq(d, 2 + 2 * (m->K - 1) + m->ni);
  double *A = calloc((size_t)(d * d), sizeof *A), *B = calloc((size_t)(d * d), sizeof *B);
  double *lam = malloc((size_t)d * sizeof *lam);
  cr_assert(A && B && lam);
  for (int i = 0; i < m->nkc; i++) A[m->kc[i].i * d + m->kc[i].j] = m->kc[i].k;
  B[0] = B[d + 1] = m->mass.outer;
  for (int k = 2; k <= m->K; k++) {
    const int i = 2 + 2 * (k - 2);
    B[i * d + i] = B[(i + 1) * d + i + 1] = m->mass.modal[k];
  }
  for (int r = 0; r < m->ni; r++) B[(d - m->ni + r) * (d + 1)] = 1.0;
  cr_assert_eq(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', d, A, d, B, d, lam), 0);
  qs_result q;
  cr_assert_eq(qs_solve(&p, &q, &e), GS_OK, "%s", e.msg);
  fe_ges_result fe;
  fe_of(&p, &q, 60, &fe);
  /* each FE value has a model mode within 3 % */
  double want[8];
  int nw = 0;
  for (int k = 1; k <= 6; k++) want[nw++] = fe.lowest_Hz[k];
  want[nw++] = fe.beam_local_Hz;
  for (int w = 0; w < nw; w++) {
    cr_assert(isfinite(want[w]), "FE value %d", w);
    double best = INFINITY;
    for (int i = 0; i < d; i++) {
      const double f = sqrt(lam[i] > 0.0 ? lam[i] : 0.0) / (2.0 * M_PI);
      if (fabs(f / want[w] - 1.0) < best) best = fabs(f / want[w] - 1.0);
    }
    cr_expect_lt(best, 0.03, "FE %.0f Hz (%s): nearest model mode %.2f %% away", want[w],
                 w < 6 ? "lowest of its k" : "first beam-local", 100.0 * best);
  }
  /* and the lowest model mode is the FE's lowest ring mode (k = 2) */
  cr_expect_lt(helpers_relerr(sqrt(lam[0]) / (2.0 * M_PI), fe.lowest_Hz[2]), 0.03);
  free(A);
  free(B);
  free(lam);
  model_destroy(m);
}

Test(fe_dyn, static_raceway_and_its_change_as_the_beams_pass_match_the_fe, .timeout = 240)
{
  gs_params p[2];
  fe_params(&p[0], RING_QUASI_STATIC);
  p[1] = p[0];
  p[1].ges.first_azimuth -= M_PI / p[0].bearing.roller_count; /* half a roller pitch */
  qs_result q[2];
  fe_ges_result fe[2];
  gs_error e;
  for (int t = 0; t < 2; t++) {
    cr_assert_eq(qs_solve(&p[t], &q[t], &e), GS_OK, "%s", e.msg);
    cr_assert(q[t].converged);
    fe_of(&p[t], &q[t], 0, &fe[t]);
  }
  int jm = 0;
  for (int j = 1; j < p[0].bearing.roller_count; j++)
    if (q[0].q_outer[j] > q[0].q_outer[jm]) jm = j;
  const double w0 = model_w(&p[0], &q[0], jm), w1 = model_w(&p[1], &q[1], jm);
  cr_expect_lt(helpers_relerr(w0, fe[0].w_roller[jm]), 0.05, "model %.4f um, FE %.4f um",
               w0 * 1e6, fe[0].w_roller[jm] * 1e6);
  const double dm = w1 - w0, df = fe[1].w_roller[jm] - fe[0].w_roller[jm];
  cr_assert_gt(fabs(df), 1e-9, "the FE feels the beams pass (%.3g um)", df * 1e6);
  cr_expect_lt(helpers_relerr(dm, df), 0.20, "change: model %.5f um, FE %.5f um", dm * 1e6,
               df * 1e6);
  /* the stress at the hot spots: the FE's largest von Mises of the beams
   * and the posts under the same loads */
  const double sf = fmax(fe[0].stress_beams, fe[0].stress_posts);
  cr_expect_lt(helpers_relerr(q[0].beam_stress_max, sf), 0.05, "hot spots %.1f MPa, FE %.1f MPa",
               q[0].beam_stress_max * 1e-6, sf * 1e-6);
}

Test(fe_dyn, one_build_per_design_and_form, .timeout = 120)
{
  gs_params p;
  fe_params(&p, RING_QUASI_STATIC);
  p.ges.beam_thickness = 0.43e-3; /* a design no other test of this process builds */
  long b0, h0, b1, h1;
  fe_support_counters(&b0, &h0, NULL);
  fe_support a, b;
  gs_error e;
  cr_assert_eq(support_fe(&p, &a, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(support_fe(&p, &b, &e), GS_OK, "%s", e.msg);
  fe_support_counters(&b1, &h1, NULL);
  cr_expect_eq(b1 - b0, 1);
  cr_expect_eq(h1 - h0, 1);
  cr_expect_eq(a.cached, 0);
  cr_expect_eq(b.cached, 1);
  cr_expect_eq(memcmp(a.Kd, b.Kd, (size_t)(a.d * a.d) * sizeof *a.Kd), 0, "the same doubles");
  cr_expect_eq(a.ni, 0, "no interior under quasi_static");
  /* the radial stiffness every command reads is the reduction's */
  double k;
  cr_assert_eq(support_radial_stiffness(&p, &k, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(k, a.k_radial);
  fe_support_free(&a);
  fe_support_free(&b);
}

Test(fe_dyn, the_slot_enters_the_hash_under_fe_only)
{
  gs_params p, q;
  cfg_defaults(&p);
  p.ges.coupling = GES_COUPLING_SEED;
  q = p;
  q.ges.slot_width = 0.9e-3;
  cr_expect_eq(cfg_model_hash(&p), cfg_model_hash(&q), "seed does not read the slot");
  p.ges.coupling = q.ges.coupling = GES_COUPLING_FE;
  cr_expect_neq(cfg_model_hash(&p), cfg_model_hash(&q), "fe does");
  q = p;
  q.ges.fe_interior_cutoff = 2.0;
  cr_expect_neq(cfg_model_hash(&p), cfg_model_hash(&q));
}

/* The copy on disk (fe_support_set_dir): a new process (the cache
 * emptied) reads the design back instead of building it, the same
 * doubles; a short file is a miss and is rebuilt. */
Test(fe_dyn, a_resumed_run_reads_the_reduction_from_its_folder, .timeout = 180)
{
  char dir[] = "/tmp/gesopt_fecache_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  fe_support_set_dir(dir);
  gs_params p;
  fe_params(&p, RING_MODAL);
  p.ges.beam_thickness = 0.47e-3; /* a design no other test builds */
  long b0, h0, l0, b1, h1, l1;
  fe_support a, b;
  gs_error e;
  fe_support_counters(&b0, &h0, &l0);
  cr_assert_eq(support_fe(&p, &a, &e), GS_OK, "%s", e.msg);
  cr_assert_gt(a.ni, 0);
  fe_support_clear();
  cr_assert_eq(support_fe(&p, &b, &e), GS_OK, "%s", e.msg);
  fe_support_counters(&b1, &h1, &l1);
  cr_expect_eq(b1 - b0, 1, "built once");
  cr_expect_eq(l1 - l0, 1, "read back once");
  const size_t dd = (size_t)(a.d * a.d);
  cr_expect_eq(memcmp(a.Kd, b.Kd, 3 * dd * sizeof *a.Kd), 0);
  cr_expect_eq(memcmp(a.Mib, b.Mib, (size_t)(a.ni * a.d) * sizeof *a.Mib), 0);
  cr_expect_eq(memcmp(a.lam, b.lam, (size_t)a.ni * sizeof *a.lam), 0);
  cr_expect_eq(a.np, b.np);
  cr_expect_eq(memcmp(a.S, b.S, (size_t)a.np * 3 * (size_t)(a.d + a.ni) * sizeof *a.S), 0);
  cr_expect_eq(a.k_radial, b.k_radial);
  fe_support_free(&b);
  /* a short file: a miss, rebuilt */
  char cmd[256];
  snprintf(cmd, sizeof cmd, "for f in %s/fe-cache/fe-*.bin; do truncate -s 100 $f; done", dir);
  cr_assert_eq(system(cmd), 0);
  fe_support_clear();
  cr_assert_eq(support_fe(&p, &b, &e), GS_OK, "%s", e.msg);
  long b2, h2, l2;
  fe_support_counters(&b2, &h2, &l2);
  cr_expect_eq(b2 - b1, 1);
  cr_expect_eq(l2 - l1, 0);
  cr_expect_eq(memcmp(a.Kd, b.Kd, 3 * dd * sizeof *a.Kd), 0, "the rebuild gives the same doubles");
  fe_support_free(&a);
  fe_support_free(&b);
  fe_support_set_dir(NULL);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

/* A build with an interior leaves its boundary alone in the cache: the
 * static start of a modal run reads it instead of building the design
 * again, and it is, to the bit, what a build without the interior gives
 * (the boundary matrices, the hot spots' boundary columns, the radial
 * stiffness and the interface frequency). */
Test(fe_dyn, a_modal_build_leaves_the_boundary_build_to_the_bit, .timeout = 180)
{
  gs_params p, q;
  fe_params(&p, RING_MODAL);
  p.ges.beam_thickness = 0.41e-3; /* a design no other test builds */
  q = p;
  q.ring.flexure = RING_QUASI_STATIC;
  fe_support_set_dir(NULL); /* the process cache alone: the last build a real one */
  long b0, h0, b1, h1, b2, h2;
  fe_support a, t, f;
  gs_error e;
  fe_support_counters(&b0, &h0, NULL);
  cr_assert_eq(support_fe(&p, &a, &e), GS_OK, "%s", e.msg);
  cr_assert_gt(a.ni, 0);
  cr_assert_eq(support_fe(&q, &t, &e), GS_OK, "%s", e.msg);
  fe_support_counters(&b1, &h1, NULL);
  cr_expect_eq(b1 - b0, 1, "one build for both");
  cr_expect_eq(h1 - h0, 1, "the boundary served from the cache");
  cr_expect_eq(t.ni, 0);
  fe_support_clear();
  cr_assert_eq(support_fe(&q, &f, &e), GS_OK, "%s", e.msg);
  fe_support_counters(&b2, &h2, NULL);
  cr_expect_eq(b2 - b1, 1, "the boundary alone built");
  cr_expect_eq(t.K, f.K);
  cr_expect_eq(t.d, f.d);
  cr_expect_eq(t.ni, f.ni);
  cr_expect_eq(t.capped, f.capped);
  cr_expect_eq(t.f_cut, f.f_cut);
  cr_expect_eq(t.k_radial, f.k_radial);
  cr_expect_eq(t.interface_Hz, f.interface_Hz, "%.17g against %.17g", t.interface_Hz, f.interface_Hz);
  cr_expect_eq(a.interface_Hz, f.interface_Hz);
  cr_assert_eq(t.np, f.np);
  const size_t dd = (size_t)(t.d * t.d);
  cr_expect_eq(memcmp(t.Kd, f.Kd, 3 * dd * sizeof *t.Kd), 0, "Kd, Kring, M");
  cr_expect_eq(memcmp(t.S, f.S, (size_t)t.np * 3 * (size_t)t.d * sizeof *t.S), 0, "hot spots");
  fe_support_free(&a);
  fe_support_free(&t);
  fe_support_free(&f);
}

/* A simulation under modal / fe builds its design once: the dynamics'
 * reduction first (support_prefetch), whose boundary the static start then
 * reads (without it the start builds the boundary and the dynamics builds
 * it again with the interior). */
Test(fe_dyn, a_modal_run_builds_its_design_once, .timeout = 240)
{
  gs_params p;
  fe_params(&p, RING_MODAL);
  p.ges.beam_thickness = 0.39e-3; /* a design no other test builds */
  p.model.slices = 6;
  p.steady.measure_revolutions = 1.0;
  p.steady.max_revolutions = 2.0; /* short: steady or not does not matter here */
  fe_support_set_dir(NULL);
  long b0, h0, b1, h1;
  fe_support_counters(&b0, &h0, NULL);
  sim_options o;
  memset(&o, 0, sizeof o);
  sim_result r;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(sim_run(&p, &o, &r, &e), GS_OK, "%s", e.msg);
  fe_support_counters(&b1, &h1, NULL);
  cr_expect_eq(b1 - b0, 1, "%ld builds", b1 - b0);
  cr_expect_gt(r.reduced_interior, 0);
  cr_expect_gt(r.reduced_build_s, 0.0, "the build's time, though the model was served it");
}
