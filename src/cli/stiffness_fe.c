/* stiffness_fe.c - the `fe` part of `gesopt stiffness --fe` (stiffness_fe.h):
 * the FE reference of the outer ring on the GES at mesh level 1 (and its
 * change at level 2), beside the beam, radial and seed couplings' values of
 * the same quantities, each from the tool's own reduced model:
 *
 *   k_radial           FE: F_r over the mass-weighted mean translation of
 *                      the ring (and sleeve) under a uniform body force (and
 *                      under a cos-law raceway pressure); couplings: their
 *                      radial stiffness on a rigid ring (physics/ges.h);
 *   one beam K_rr, K_tt FE: beam 0 with its posts, post B's foot moved as
 *                      a rigid ring moves it, post A's head fixed; couplings:
 *                      the translation block of their beam matrix;
 *   roller response    the operating point's roller loads from the static
 *                      model (solve/qs.h, under the config's own form):
 *                      FE: the ring's translation, its largest flexure and
 *                      the radial displacement of the ring's centre line
 *                      at each roller; couplings: the static model's own
 *                      solution under that coupling (translation plus the
 *                      ring flexure w at R_m); each again with the beams
 *                      turned by -pi/Z (ges.first_azimuth - 180/Z deg);
 *   modes              FE: the lowest supported mode of each wave number
 *                      k = 1..8, the rotation, breathing and first
 *                      beam-local modes (fe_ges.h); couplings: the ring on
 *                      the beams (ring_supported_modes_k), lowest per k;
 *   stress             FE: the largest von Mises stress in the beams and in
 *                      the posts under the static model's roller loads at
 *                      the largest envelope load; couplings: the checked
 *                      beam stress of the constraint (opt_static_ges).
 */
#include "cli/stiffness_fe.h"
#include "cli/cli.h"
#include "base/units.h"
#include "fe/fe_ges.h"
#include "optim/constraints.h"
#include "physics/ges.h"
#include "physics/ring.h"
#include "physics/support.h"
#include "solve/qs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define FE_NMODES 48

static double jv(const json_t *o, const char *k)
{
  const json_t *v = json_object_get(o, k);
  return json_is_number(v) ? json_number_value(v) : (double)NAN;
}

/* The static model of p at (load, speed) on the GES. */
static gs_status static_at(const gs_params *p, double load, double speed, qs_result *r,
                           gs_error *err)
{
  gs_params q = *p;
  q.operating.radial_load = load;
  q.operating.speed = speed;
  q.model.support = SUPPORT_GES;
  gs_status st = qs_solve(&q, r, err);
  if (st == GS_OK && !r->converged)
    st = GS_FAIL(err, GS_ESOLVER, "stiffness --fe: the static model at %.6g N did not converge",
                 load);
  return st;
}

static void loads_of(const gs_params *p, const qs_result *r, fe_ges_loads *ld)
{
  ld->count = p->bearing.roller_count;
  for (int j = 0; j < ld->count; j++) {
    ld->theta[j] = r->roller_theta[j];
    ld->q[j] = r->q_outer[j];
  }
  ld->roller_radius = 0.5 * p->bearing.roller_diameter;
  ld->roller_length = p->bearing.roller_length;
}

/* The largest envelope load and its speed (con_max_load's point). */
static void max_point(const gs_params *p, double *load, double *speed)
{
  *load = con_max_load(p);
  *speed = p->operating.speed;
  for (int i = 0; i < p->envelope.count; i++)
    if (p->envelope.point[i].weight > 0.0 && p->envelope.point[i].radial_load == *load) {
      *speed = p->envelope.point[i].speed;
      break;
    }
}

static double pct(double a, double ref)
{
  return isfinite(a) && isfinite(ref) && ref != 0.0 ? 100.0 * fabs(a - ref) / fabs(ref) : (double)NAN;
}

static json_t *modes_json(const fe_ges_result *r)
{
  json_t *a = json_array();
  for (int k = 1; k <= FE_GES_KMAX; k++) {
    if (isnan(r->lowest_Hz[k])) continue;
    json_t *m = json_object();
    json_object_set_new(m, "k", json_integer(k));
    json_object_set_new(m, "frequency_Hz", json_real(r->lowest_Hz[k]));
    json_object_set_new(m, "kind", json_string(fe_ges_mode_kind_name(k == 1 ? FE_MODE_TRANSLATION
                                                                            : FE_MODE_FLEXURE)));
    json_array_append_new(a, m);
  }
  const struct { double f; int kind; } other[3] = {{r->rotation_Hz, FE_MODE_ROTATION},
                                                  {r->breathing_Hz, FE_MODE_BREATHING},
                                                  {r->beam_local_Hz, FE_MODE_BEAM_LOCAL}};
  for (int i = 0; i < 3; i++) {
    if (isnan(other[i].f)) continue;
    json_t *m = json_object();
    json_object_set_new(m, "k", json_integer(0));
    json_object_set_new(m, "frequency_Hz", json_real(other[i].f));
    json_object_set_new(m, "kind", json_string(fe_ges_mode_kind_name(other[i].kind)));
    json_array_append_new(a, m);
  }
  return a;
}

static json_t *K_json(const double K[2][2])
{
  json_t *o = json_object();
  json_object_set_new(o, "K_rr_N_per_m", json_real(K[0][0]));
  json_object_set_new(o, "K_tt_N_per_m", json_real(K[1][1]));
  json_object_set_new(o, "K_rt_N_per_m", json_real(0.5 * (K[0][1] + K[1][0])));
  return o;
}

/* The largest modal-frequency change between two levels over k = 1..6 and
 * the rotation mode, %. */
static double modes_change(const fe_ges_result *a, const fe_ges_result *b)
{
  double c = pct(a->rotation_Hz, b->rotation_Hz);
  if (!isfinite(c)) c = 0.0;
  for (int k = 1; k <= 6; k++) {
    const double d = pct(a->lowest_Hz[k], b->lowest_Hz[k]);
    if (isfinite(d) && d > c) c = d;
  }
  return c;
}

/* One coupling's values: radial stiffness, beam block, modes by k, the
 * static response at the rollers and its change with the beams turned. */
static gs_status coupling_json(const gs_params *p, int c, const qs_result *r0, json_t **out,
                               gs_error *err)
{
  gs_params q = *p;
  q.ges.coupling = c;
  q.model.support = SUPPORT_GES;
  ges_beam b;
  ring_modes ring;
  gs_status st = ges_beam_init(&q.ges, &b, err);
  if (st == GS_OK) st = ring_init_model(&q, &ring, err);
  if (st != GS_OK) return st;
  double kr;
  if ((st = support_radial_stiffness(&q, &kr, err)) != GS_OK) return st;
  json_t *o = json_object();
  *out = o;
  json_object_set_new(o, "k_radial_N_per_m", json_real(kr));
  if (!ges_couplings[c].reduced) { /* the fe form has no beam of its own */
    double K[2][2];
    ges_coupling_K(&b, c, 0, K);
    json_object_set_new(o, "beam", K_json(K));
  }

  /* modes on the beams, lowest per k (the ring model with K >= 8 modes) */
  gs_params qm = q;
  if (qm.ring.flexure == RING_RIGID) qm.ring.flexure = RING_MODAL;
  if (qm.ring.modes < FE_GES_KMAX) qm.ring.modes = FE_GES_KMAX;
  double f[2 * GS_MAX_MODES];
  int kof[2 * GS_MAX_MODES], nf = 0;
  st = support_modes(&qm, c, f, kof, &nf, err);
  if (st != GS_OK) return st;
  json_t *ma = json_array();
  for (int k = 1; k <= FE_GES_KMAX; k++)
    for (int i = 0; i < nf; i++)
      if (kof[i] == k) {
        json_t *m = json_object();
        json_object_set_new(m, "k", json_integer(k));
        json_object_set_new(m, "frequency_Hz", json_real(f[i]));
        json_array_append_new(ma, m);
        break;
      }
  json_object_set_new(o, "modes", ma);

  /* the static response, as it is and with the beams turned by -pi/Z */
  qs_result r[2];
  const int Z = q.bearing.roller_count;
  for (int t = 0; t < 2 && st == GS_OK; t++) {
    gs_params qt = q;
    if (t == 1) qt.ges.first_azimuth -= GS_PI / Z;
    st = static_at(&qt, q.operating.radial_load, q.operating.speed, &r[t], err);
  }
  if (st != GS_OK) return st;
  double flex[2] = {0.0, 0.0};
  for (int t = 0; t < 2; t++)
    for (int i = 0; i < 1440; i++) {
      const double w = ring_radial(&ring, r[t].modes_a, r[t].modes_b, 2.0 * GS_PI * i / 1440.0);
      if (fabs(w) > flex[t]) flex[t] = fabs(w);
    }
  json_t *tr = json_array();
  json_array_append_new(tr, json_real(r[0].outer_disp[0] * 1e6));
  json_array_append_new(tr, json_real(r[0].outer_disp[1] * 1e6));
  json_object_set_new(o, "translation_um", tr);
  json_object_set_new(o, "translation_change_um",
                      json_real(hypot(r[1].outer_disp[0] - r[0].outer_disp[0],
                                      r[1].outer_disp[1] - r[0].outer_disp[1]) * 1e6));
  json_object_set_new(o, "flexure_max_um", json_real(flex[0] * 1e6));
  json_object_set_new(o, "flexure_change_um", json_real((flex[1] - flex[0]) * 1e6));
  json_t *ra = json_array();
  for (int j = 0; j < Z; j++) {
    double w[2];
    for (int t = 0; t < 2; t++) {
      const double th = r0->roller_theta[j];
      w[t] = r[t].outer_disp[0] * cos(th) + r[t].outer_disp[1] * sin(th) +
             ring_radial(&ring, r[t].modes_a, r[t].modes_b, th);
    }
    json_t *e = json_object();
    json_object_set_new(e, "azimuth_deg", json_real(r0->roller_theta[j] * GS_DEG_PER_RAD));
    json_object_set_new(e, "load_N", json_real(r[0].q_outer[j]));
    json_object_set_new(e, "raceway_displacement_um", json_real(w[0] * 1e6));
    json_object_set_new(e, "change_um", json_real((w[1] - w[0]) * 1e6));
    json_array_append_new(ra, e);
  }
  json_object_set_new(o, "rollers", ra);

  double Fmax, wmax;
  max_point(p, &Fmax, &wmax);
  gs_params qs = q;
  qs.operating.speed = wmax;
  opt_static os;
  st = opt_static_ges(NULL, &qs, Fmax, &os, err);
  if (st != GS_OK) return st;
  json_object_set_new(o, "beam_stress_checked_MPa", json_real(os.stress_max * 1e-6));
  return GS_OK;
}

/* The reduced model against its FE (the reduction a coupling of the
 * dynamics would carry, fe_ges_reduce): deviations in % of the FE. */
static json_t *reduced_json(const fe_ges_result *r, const fe_ges_reduced *rd, const fe_ges_loads *ld)
{
  json_t *o = json_object();
  json_object_set_new(o, "basis", json_string("raceway radial harmonics k = 1..K (translation and "
                                              "flexure), tangential displacement free"));
  json_object_set_new(o, "K", json_integer(rd->K));
  json_object_set_new(o, "coordinates", json_integer(rd->d));
  json_object_set_new(o, "k_radial_cos_law_N_per_m", json_real(rd->k_radial_cos));
  json_object_set_new(o, "k_radial_flexure_free_N_per_m", json_real(rd->k_radial));
  json_t *ma = json_array();
  double dm = 0.0;
  for (int k = 1; k <= FE_GES_KMAX; k++) {
    if (isnan(rd->lowest_Hz[k])) continue;
    json_t *m = json_object();
    json_object_set_new(m, "k", json_integer(k));
    json_object_set_new(m, "frequency_Hz", json_real(rd->lowest_Hz[k]));
    json_array_append_new(ma, m);
    const double e = pct(rd->lowest_Hz[k], r->lowest_Hz[k]);
    if (k <= 6 && isfinite(e) && e > dm) dm = e;
  }
  json_object_set_new(o, "modes", ma);
  int jm = 0, jc = 0;
  double cmax = -1.0;
  json_t *ra = json_array();
  for (int j = 0; j < ld->count; j++) {
    json_t *e = json_object();
    json_object_set_new(e, "raceway_displacement_um", json_real(rd->w_roller[j] * 1e6));
    json_object_set_new(e, "change_um", json_real((rd->w_roller_turned[j] - rd->w_roller[j]) * 1e6));
    json_array_append_new(ra, e);
    if (ld->q[j] > ld->q[jm]) jm = j;
    const double c = fabs(r->w_roller_turned[j] - r->w_roller[j]);
    if (ld->q[j] > 0.0 && c > cmax) {
      cmax = c;
      jc = j;
    }
  }
  json_object_set_new(o, "rollers", ra);
  json_t *dv = json_object();
  json_object_set_new(dv, "k_radial_cos_law", cli_jnum(pct(rd->k_radial_cos, r->k_radial_cos)));
  json_object_set_new(dv, "modes_k1_to_6", cli_jnum(dm));
  json_object_set_new(dv, "raceway_at_most_loaded_roller",
                      cli_jnum(pct(rd->w_roller[jm], r->w_roller[jm])));
  json_object_set_new(dv, "largest_change_as_the_beams_pass",
                      cli_jnum(pct(rd->w_roller_turned[jc] - rd->w_roller[jc],
                                       r->w_roller_turned[jc] - r->w_roller[jc])));
  json_object_set_new(o, "deviation_from_fe_percent", dv);
  json_object_set_new(o, "wall_s", json_real(rd->wall_s));
  return o;
}

static json_t *result_json(const fe_ges_result *r)
{
  json_t *o = json_object();
  json_object_set_new(o, "elements", json_integer(r->elements));
  json_object_set_new(o, "nodes", json_integer(r->nodes));
  json_object_set_new(o, "dof", json_integer(r->dof));
  json_object_set_new(o, "k_radial_N_per_m", json_real(r->k_radial));
  json_object_set_new(o, "k_radial_cos_law_N_per_m", json_real(r->k_radial_cos));
  json_object_set_new(o, "modes", modes_json(r));
  json_object_set_new(o, "wall_s", json_real(r->wall_s));
  return o;
}

gs_status stiffness_fe_compute(const gs_params *p, int levels, json_t **fe, gs_error *err)
{
  *fe = NULL;
  fe_ges_layout L;
  gs_status st = fe_ges_layout_init(p, &L, err);
  if (st != GS_OK) return st;

  /* the roller loads: the operating point, and the largest envelope load */
  qs_result rop, rmax;
  double Fmax, wmax;
  max_point(p, &Fmax, &wmax);
  st = static_at(p, p->operating.radial_load, p->operating.speed, &rop, err);
  if (st == GS_OK) st = static_at(p, Fmax, wmax, &rmax, err);
  if (st != GS_OK) return st;
  fe_ges_loads lop, lmax;
  loads_of(p, &rop, &lop);
  loads_of(p, &rmax, &lmax);

  fe_ges_result r1, r2;
  fe_ges_reduced rd;
  double K1[2][2], K2[2][2], Ks[2][2];
  /* the basis of the reduction resolves the beam spacing: K >= n + Z/2 */
  int Kred = p->ges.arc_count + (p->bearing.roller_count + 1) / 2;
  if (Kred > GS_MAX_MODES) Kred = GS_MAX_MODES;
  st = fe_ges_analyse(&L, 1, p->operating.load_angle, &lop, &lmax, FE_NMODES, &r1, err);
  if (st == GS_OK) st = fe_ges_reduce(&L, 1, Kred, 1, &lop, &rd, NULL, 1, err);
  if (st == GS_OK) st = fe_ges_beam_stiffness(&L, FE_GES_ONE_BEAM, 1, K1, err);
  if (st == GS_OK) st = fe_ges_beam_stiffness(&L, FE_GES_BEAM_STRIP, 1, Ks, err);
  if (st == GS_OK && levels >= 2) {
    st = fe_ges_analyse(&L, 2, p->operating.load_angle, NULL, NULL, FE_NMODES, &r2, err);
    if (st == GS_OK) st = fe_ges_beam_stiffness(&L, FE_GES_ONE_BEAM, 2, K2, err);
  }
  if (st != GS_OK) return st;

  json_t *o = json_object();
  *fe = o;
  json_object_set_new(o, "model", json_string("plane stress, Q9, body outside fixed (docs/model.md "
                                              "\"Finite-element reference\")"));
  json_t *pw = json_object();
  json_object_set_new(pw, "body_side_A", json_real(L.w_A * 1e3));
  json_object_set_new(pw, "sleeve_side_B", json_real(L.w_B * 1e3));
  json_object_set_new(o, "post_widths_mm", pw);
  json_object_set_new(o, "slot_width_mm", json_real(L.slot * 1e3));
  json_object_set_new(o, "k_radial_N_per_m", json_real(r1.k_radial));
  json_object_set_new(o, "k_radial_cos_law_N_per_m", json_real(r1.k_radial_cos));
  json_object_set_new(o, "beam", K_json(K1));
  json_object_set_new(o, "beam_strip", K_json(Ks));

  json_t *tr = json_array();
  json_array_append_new(tr, json_real(r1.translation[0] * 1e6));
  json_array_append_new(tr, json_real(r1.translation[1] * 1e6));
  json_object_set_new(o, "translation_um", tr);
  json_object_set_new(o, "translation_change_um",
                      json_real(hypot(r1.translation_turned[0] - r1.translation[0],
                                      r1.translation_turned[1] - r1.translation[1]) * 1e6));
  json_object_set_new(o, "flexure_max_um", json_real(r1.flexure_max * 1e6));
  json_object_set_new(o, "flexure_change_um", json_real((r1.flexure_max_turned - r1.flexure_max) * 1e6));
  json_t *ra = json_array();
  for (int j = 0; j < lop.count; j++) {
    json_t *e = json_object();
    json_object_set_new(e, "azimuth_deg", json_real(lop.theta[j] * GS_DEG_PER_RAD));
    json_object_set_new(e, "load_N", json_real(lop.q[j]));
    json_object_set_new(e, "raceway_displacement_um", json_real(r1.w_roller[j] * 1e6));
    json_object_set_new(e, "change_um", json_real((r1.w_roller_turned[j] - r1.w_roller[j]) * 1e6));
    json_array_append_new(ra, e);
  }
  json_object_set_new(o, "rollers", ra);
  json_t *sm = json_object();
  json_object_set_new(sm, "beams", json_real(r1.stress_beams * 1e-6));
  json_object_set_new(sm, "posts", json_real(r1.stress_posts * 1e-6));
  json_object_set_new(sm, "load_N", json_real(Fmax));
  json_object_set_new(sm, "speed_rpm", json_real(wmax * GS_RPM_PER_RAD_S));
  json_object_set_new(o, "stress_max_MPa", sm);
  json_object_set_new(o, "modes", modes_json(&r1));
  json_object_set_new(o, "mode_count", json_integer(r1.nmodes));

  json_t *mesh = json_object();
  json_object_set_new(mesh, "level", json_integer(1));
  json_object_set_new(mesh, "elements", json_integer(r1.elements));
  json_object_set_new(mesh, "nodes", json_integer(r1.nodes));
  json_object_set_new(mesh, "dof", json_integer(r1.dof));
  if (levels >= 2) {
    const double ck = pct(r1.k_radial, r2.k_radial), cc = pct(r1.k_radial_cos, r2.k_radial_cos);
    const double cm = modes_change(&r1, &r2), cb = pct(K1[1][1], K2[1][1]);
    json_t *ch = json_object();
    json_object_set_new(ch, "k_radial", cli_jnum(ck));
    json_object_set_new(ch, "k_radial_cos_law", cli_jnum(cc));
    json_object_set_new(ch, "modes_k1_to_6_and_rotation", cli_jnum(cm));
    json_object_set_new(ch, "beam_K_tt", cli_jnum(cb));
    json_object_set_new(mesh, "changes_percent", ch);
    json_object_set_new(mesh, "change_percent", cli_jnum(fmax(fmax(ck, cc), fmax(cm, cb))));
    json_t *fine = result_json(&r2);
    json_object_set_new(fine, "level", json_integer(2));
    json_object_set_new(fine, "beam", K_json(K2));
    json_object_set_new(mesh, "fine", fine);
  } else {
    json_object_set_new(mesh, "change_percent", json_null());
  }
  json_object_set_new(o, "mesh", mesh);
  json_object_set_new(o, "wall_s", json_real(r1.wall_s));
  if (levels >= 2) json_object_set_new(o, "wall_fine_s", json_real(r2.wall_s));

  json_object_set_new(o, "reduced", reduced_json(&r1, &rd, &lop));

  json_t *cp = json_object();
  for (int c = 0; c < GES_COUPLING_COUNT; c++) {
    json_t *cj = NULL;
    st = coupling_json(p, c, &rop, &cj, err);
    if (cj) json_object_set_new(cp, ges_coupling_name(c), cj);
    if (st != GS_OK) break;
  }
  json_object_set_new(o, "couplings", cp);
  if (st != GS_OK) {
    json_decref(o);
    *fe = NULL;
  }
  return st;
}

/* --- text -------------------------------------------------------------- */

/* The frequency of wave number k (kind 0: any) in a modes list, NAN if none. */
static double mode_of(const json_t *modes, int k, const char *kind)
{
  for (size_t i = 0; i < json_array_size(modes); i++) {
    const json_t *m = json_array_get(modes, i);
    const json_t *kk = json_object_get(m, "kind");
    if (json_integer_value(json_object_get(m, "k")) != k) continue;
    if (kind && !(json_is_string(kk) && strcmp(json_string_value(kk), kind) == 0)) continue;
    return jv(m, "frequency_Hz");
  }
  return (double)NAN;
}

/* The most loaded roller of a rollers list. */
static size_t most_loaded(const json_t *rollers)
{
  size_t best = 0;
  for (size_t j = 1; j < json_array_size(rollers); j++)
    if (jv(json_array_get(rollers, j), "load_N") > jv(json_array_get(rollers, best), "load_N"))
      best = j;
  return best;
}

static void row(const char *name, const char *fmt, double fe, const double *c)
{
  printf("  %-34s", name);
  double v[1 + GES_COUPLING_COUNT];
  v[0] = fe;
  for (int i = 0; i < GES_COUPLING_COUNT; i++) v[1 + i] = c[i];
  for (int i = 0; i < 1 + GES_COUPLING_COUNT; i++) {
    if (isfinite(v[i])) printf(fmt, v[i]);
    else printf("%12s", "-");
  }
  printf("\n");
}

void stiffness_fe_print(const json_t *fe)
{
  const json_t *mesh = json_object_get(fe, "mesh"), *cp = json_object_get(fe, "couplings");
  const json_t *pw = json_object_get(fe, "post_widths_mm");
  const json_t *cj[GES_COUPLING_COUNT];
  for (int c = 0; c < GES_COUPLING_COUNT; c++) cj[c] = json_object_get(cp, ges_coupling_name(c));
  printf("finite-element reference (plane stress, Q9; level 1: %d elements, %d dof, %.2f s",
         (int)json_integer_value(json_object_get(mesh, "elements")),
         (int)json_integer_value(json_object_get(mesh, "dof")), jv(fe, "wall_s"));
  const json_t *fine = json_object_get(mesh, "fine");
  if (fine)
    printf("; level 2: %d dof, %.2f s; change %.2f %%)\n",
           (int)json_integer_value(json_object_get(fine, "dof")), jv(fe, "wall_fine_s"),
           jv(mesh, "change_percent"));
  else printf(")\n");
  printf("  posts: w_A %.3f mm (body side), w_B %.3f mm (sleeve side), slot %.3f mm\n",
         jv(pw, "body_side_A"), jv(pw, "sleeve_side_B"), jv(fe, "slot_width_mm"));
  printf("  %-34s%12s", "", "FE");
  for (int i = 0; i < GES_COUPLING_COUNT; i++) printf("%12s", ges_coupling_name(i));
  printf("\n");
  double c[GES_COUPLING_COUNT];
#define COUPLINGS(expr) for (int i = 0; i < GES_COUPLING_COUNT; i++) { const json_t *o = cj[i]; c[i] = (expr); }
  COUPLINGS(jv(o, "k_radial_N_per_m"));
  row("k_radial N/m (body force)", "%12.4e", jv(fe, "k_radial_N_per_m"), c);
  for (int i = 0; i < GES_COUPLING_COUNT; i++) c[i] = (double)NAN;
  row("k_radial N/m (cos-law raceway load)", "%12.4e", jv(fe, "k_radial_cos_law_N_per_m"), c);
  COUPLINGS(jv(json_object_get(o, "beam"), "K_rr_N_per_m"));
  row("one beam K_rr N/m (posts included)", "%12.4e", jv(json_object_get(fe, "beam"), "K_rr_N_per_m"), c);
  COUPLINGS(jv(json_object_get(o, "beam"), "K_tt_N_per_m"));
  row("one beam K_tt N/m (posts included)", "%12.4e", jv(json_object_get(fe, "beam"), "K_tt_N_per_m"), c);
  const json_t *fm = json_object_get(fe, "modes");
  for (int k = 1; k <= FE_GES_KMAX; k++) {
    char name[48];
    snprintf(name, sizeof name, "lowest mode k = %d Hz", k);
    COUPLINGS(mode_of(json_object_get(o, "modes"), k, NULL));
    row(name, "%12.0f", mode_of(fm, k, k == 1 ? "translation" : "flexure"), c);
  }
  for (int i = 0; i < GES_COUPLING_COUNT; i++) c[i] = (double)NAN;
  row("rotation mode Hz", "%12.0f", mode_of(fm, 0, "rotation"), c);
  row("breathing mode Hz", "%12.0f", mode_of(fm, 0, "breathing"), c);
  row("first beam-local mode Hz", "%12.0f", mode_of(fm, 0, "beam_local"), c);
  COUPLINGS(jv(o, "flexure_max_um"));
  row("ring flexure max um (operating)", "%12.4f", jv(fe, "flexure_max_um"), c);
  COUPLINGS(json_real_value(json_array_get(json_object_get(o, "translation_um"), 0)));
  row("ring translation Y um", "%12.4f", json_real_value(json_array_get(json_object_get(fe, "translation_um"), 0)), c);
  const json_t *fr = json_object_get(fe, "rollers");
  const size_t jm = most_loaded(fr);
  COUPLINGS(jv(json_array_get(json_object_get(o, "rollers"), jm), "raceway_displacement_um"));
  row("raceway at the most loaded roller um", "%12.4f", jv(json_array_get(fr, jm), "raceway_displacement_um"), c);
  COUPLINGS(jv(json_array_get(json_object_get(o, "rollers"), jm), "change_um"));
  row("  its change, beams turned pi/Z um", "%12.5f", jv(json_array_get(fr, jm), "change_um"), c);
  COUPLINGS(jv(o, "beam_stress_checked_MPa"));
  const json_t *sm = json_object_get(fe, "stress_max_MPa");
  row("beam stress MPa (FE: von Mises)", "%12.1f", jv(sm, "beams"), c);
  for (int i = 0; i < GES_COUPLING_COUNT; i++) c[i] = (double)NAN;
  row("post stress MPa (FE: von Mises)", "%12.1f", jv(sm, "posts"), c);
#undef COUPLINGS
  printf("  (stress under the static model's roller loads at %.1f N, %.0f r/min; the posts' "
         "figure sits at\n   sharp re-entrant corners and grows with the mesh; raceway "
         "displacement on the ring's centre line)\n", jv(sm, "load_N"), jv(sm, "speed_rpm"));
  const json_t *rdj = json_object_get(fe, "reduced"), *dv = json_object_get(rdj, "deviation_from_fe_percent");
  printf("  reduced model (the FE condensed onto K = %d raceway harmonics, %d coordinates, tangential "
         "free; %.2f s):\n    k_radial (cos law) %.4e N/m (%.2f %% from the FE), modes k = 1..6 within "
         "%.2f %%, raceway at the most\n    loaded roller %.2f %% off, its largest change as the beams "
         "pass %.1f %% off\n",
         (int)json_integer_value(json_object_get(rdj, "K")),
         (int)json_integer_value(json_object_get(rdj, "coordinates")), jv(rdj, "wall_s"),
         jv(rdj, "k_radial_cos_law_N_per_m"), jv(dv, "k_radial_cos_law"), jv(dv, "modes_k1_to_6"),
         jv(dv, "raceway_at_most_loaded_roller"), jv(dv, "largest_change_as_the_beams_pass"));
  printf("  rollers (operating point): azimuth deg, load N, FE raceway um and its change um "
         "with the beams turned\n");
  for (size_t j = 0; j < json_array_size(fr); j++) {
    const json_t *e = json_array_get(fr, j);
    if (!(jv(e, "load_N") > 0.0)) continue;
    printf("    %7.2f %8.1f %10.4f %+10.5f\n", jv(e, "azimuth_deg"), jv(e, "load_N"),
           jv(e, "raceway_displacement_um"), jv(e, "change_um"));
  }
}
