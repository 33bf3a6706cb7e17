/*
 * constraints.c - design constraints of shared/MODEL.md section 13 (see
 * constraints.h for the normalised forms).
 */
#include "optim/constraints.h"
#include "base/units.h"
#include "solve/qs.h"
#include "solve/rotor_chain.h"

#include "physics/geometry.h"
#include "physics/ges.h"
#include "physics/support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *con_name(int i)
{
  static const char *const names[CON_COUNT] = {"stress", "deflection", "k_min", "k_max",
                                               "fit", "span", "gap", "thickness",
                                               "critical_speed", "post"};
  return (i >= 0 && i < CON_COUNT) ? names[i] : "unknown";
}

static void con_put(con_values *c, int i, double g)
{
  c->g[i] = g;
  c->set[i] = 1;
  if (g > 0.0) c->violation += g;
  if (g > 0.0 || (i == CON_SPAN && g >= 0.0) || !isfinite(g)) c->feasible = 0;
}

gs_status con_evaluate(const gs_params *p, double max_load, opt_static_fn fn, void *ctx,
                       con_values *c, gs_error *err)
{
  const design_params *d = &p->design;
  const ges_params *g = &p->ges;
  for (int i = 0; i < CON_COUNT; i++) {
    c->g[i] = 0.0;
    c->set[i] = 0;
  }
  c->feasible = 1;
  c->static_done = 0;
  c->violation = 0.0;
  c->st = (opt_static){0};
  c->critical_margin = (double)NAN;
  c->critical_worst = -1;

  /* geometry first: the static model needs phi > 0 and a beam that fits */
  double R = geometry_beam_radius(g);
  double room = (g->outside_diameter - g->bore) / 2.0;
  if (room <= 0.0) room = 1.0;
  con_put(c, CON_FIT, (R + g->beam_thickness / 2.0 + g->groove_gap -
                       (g->outside_diameter / 2.0 - d->min_wall)) / room);
  con_put(c, CON_SPAN, g->arc_count > 0 ? g->transition_angle * g->arc_count / (2.0 * GS_PI) - 1.0
                                        : 1.0);
  if (d->min_gap > 0.0) con_put(c, CON_GAP, 1.0 - g->groove_gap / d->min_gap);
  if (d->min_thickness > 0.0) con_put(c, CON_THICKNESS, 1.0 - g->beam_thickness / d->min_thickness);
  if (d->min_post > 0.0) {
    double w_A, w_B;
    geometry_post_widths(g, &w_A, &w_B);
    con_put(c, CON_POST, 1.0 - fmin(w_A, w_B) / d->min_post);
  }
  if (!c->feasible) return GS_OK;

  gs_status st = fn(ctx, p, max_load, &c->st, err);
  if (st != GS_OK) return st;
  c->static_done = 1;
  double allow = d->safety_factor > 0.0 ? g->allowable_stress / d->safety_factor
                                        : g->allowable_stress;
  double dyn = d->dynamic_factor > 0.0 ? d->dynamic_factor : 1.0;
  if (allow > 0.0) con_put(c, CON_STRESS, dyn * c->st.stress_max / allow - 1.0);
  double travel = g->groove_gap * (1.0 - d->deflection_margin);
  if (travel > 0.0) con_put(c, CON_DEFLECTION, c->st.deflection / travel - 1.0);
  else con_put(c, CON_DEFLECTION, 1.0);
  if (d->k_min > 0.0) con_put(c, CON_K_MIN, 1.0 - c->st.k_radial / d->k_min);
  if (d->k_max > 0.0) con_put(c, CON_K_MAX, c->st.k_radial / d->k_max - 1.0);
  if (d->critical_speed_margin > 0.0 && p->rotor.mass > 0.0) {
    /* the GES damping of the chain, scaled to the static evaluator's k
     * (c_g = 2 zeta sqrt(k m_o) grows as sqrt(k)) */
    double k_ges, c_ges;
    st = rotor_chain_ges(p, &k_ges, &c_ges, err);
    if (st != GS_OK) return st;
    if (k_ges > 0.0) c_ges *= sqrt(c->st.k_radial / k_ges);
    st = rotor_chain_worst_margin(p, c->st.k_radial, c_ges, &c->critical_margin,
                                  &c->critical_worst, err);
    if (st != GS_OK) return st;
    con_put(c, CON_CRITICAL, 1.0 - fmin(c->critical_margin, 10.0) / d->critical_speed_margin);
  }
  return GS_OK;
}

gs_status opt_static_ges(void *ctx, const gs_params *p, double load, opt_static *s,
                         gs_error *err)
{
  (void)ctx;
  /* The support stiffness is the rigid-ring one (the closed form the
   * stiffness window is written for; under ges.coupling fe the FE's, and
   * both stresses the FE's at the hot spots of the beams and posts:
   * support.h).  Stress and groove closing are taken
   * from the bearing's quasi-static equilibrium on the flexible ring at this
   * load (and the config's speed): the ring bends between the beams, which
   * loads the beams near the load zone well above the rigid-ring share
   * (default design at 1000 N: 110 MPa against 45 MPa).  The larger of the
   * two estimates is used, so the check is never weaker than the rigid-ring
   * one. */
  ges_static gst;
  gs_status st = support_static_load(p, load, p->operating.load_angle, &gst, err);
  if (st != GS_OK) return st;
  s->k_radial = gst.k_radial;
  s->deflection = gst.deflection;
  s->stress_max = gst.stress_max;
  s->deflection_rigid_ring = gst.deflection;
  s->stress_rigid_ring = gst.stress_max;

  gs_params q = *p;
  q.operating.radial_load = load;
  q.model.support = SUPPORT_GES;
  qs_result r;
  st = qs_solve(&q, &r, err);
  if (st != GS_OK) return st;
  if (!r.converged)
    return GS_FAIL(err, GS_ESOLVER, "static constraint check: quasi-static equilibrium at "
                   "%.6g N did not converge", load);
  /* largest groove closing: ring translation plus its largest flexure (an
   * upper bound of the radial sleeve displacement at any beam end) */
  const double closing = r.ges_deflection + r.flexure_max;
  s->closing_flexible_ring = closing;
  s->stress_flexible_ring = r.beam_stress_max;
  if (closing > s->deflection) s->deflection = closing;
  if (r.beam_stress_max > s->stress_max) s->stress_max = r.beam_stress_max;
  return GS_OK;
}

double con_max_load(const gs_params *p)
{
  if (p->envelope.count <= 0) return p->operating.radial_load;
  double fmax = 0.0;
  for (int i = 0; i < p->envelope.count; i++)
    if (p->envelope.point[i].weight > 0.0 && p->envelope.point[i].radial_load > fmax)
      fmax = p->envelope.point[i].radial_load;
  return fmax;
}

int con_describe(const gs_params *p, double max_load, const con_values *c, int i, con_desc *d)
{
  if (i < 0 || i >= CON_COUNT || !c->set[i]) return 0;
  const design_params *dp = &p->design;
  const ges_params *g = &p->ges;
  const double allow = dp->safety_factor > 0.0 ? g->allowable_stress / dp->safety_factor
                                               : g->allowable_stress;
  const double dyn = dp->dynamic_factor > 0.0 ? dp->dynamic_factor : 1.0;
  const double travel = g->groove_gap * (1.0 - dp->deflection_margin);
  *d = (con_desc){.name = con_name(i), .unit = "-", .upper = 1};
  int stat = 0;
  switch ((con_index)i) {
  case CON_STRESS:
    d->requirement = "design beam stress (dynamic factor x checked beam stress) <= allowable / "
                     "safety factor";
    d->unit = "MPa", d->value = dyn * c->st.stress_max * 1e-6, d->limit = allow * 1e-6;
    stat = 1;
    break;
  case CON_DEFLECTION:
    d->requirement = "static deflection (checked) <= H' (1 - deflection margin)";
    d->unit = "um", d->value = c->st.deflection * 1e6, d->limit = travel * 1e6;
    stat = 1;
    break;
  case CON_K_MIN:
    d->requirement = "radial stiffness >= design.k_min";
    d->unit = "N/m", d->value = c->st.k_radial, d->limit = dp->k_min, d->upper = 0;
    stat = 1;
    break;
  case CON_K_MAX:
    d->requirement = "radial stiffness <= design.k_max";
    d->unit = "N/m", d->value = c->st.k_radial, d->limit = dp->k_max;
    stat = 1;
    break;
  case CON_FIT:
    d->requirement = "outer radius of the groove band R + H/2 + H' <= D_o/2 - min wall";
    d->unit = "mm";
    d->value = (geometry_beam_radius(g) + g->beam_thickness / 2.0 + g->groove_gap) * 1e3;
    d->limit = (g->outside_diameter / 2.0 - dp->min_wall) * 1e3;
    break;
  case CON_SPAN:
    d->requirement = "alpha n / 2 pi < 1 (free span phi > 0)";
    d->value = c->g[i] + 1.0, d->limit = 1.0;
    break;
  case CON_GAP:
    d->requirement = "H' >= design.min_gap";
    d->unit = "mm", d->value = g->groove_gap * 1e3, d->limit = dp->min_gap * 1e3, d->upper = 0;
    break;
  case CON_THICKNESS:
    d->requirement = "H >= design.min_thickness";
    d->unit = "mm", d->value = g->beam_thickness * 1e3, d->limit = dp->min_thickness * 1e3,
    d->upper = 0;
    break;
  case CON_POST: {
    double w_A, w_B;
    geometry_post_widths(g, &w_A, &w_B);
    d->requirement = "narrower post beside the slot, min(w_A, w_B) with w = share of "
                     "(alpha R - slot width), >= design.min_post";
    d->unit = "mm", d->value = fmin(w_A, w_B) * 1e3, d->limit = dp->min_post * 1e3, d->upper = 0;
    break;
  }
  case CON_CRITICAL:
    d->requirement = "separation of every forward critical speed from every envelope speed >= "
                     "design.critical_speed_margin_pct (API 684)";
    d->unit = "%", d->value = c->critical_margin * 100.0,
    d->limit = dp->critical_speed_margin * 100.0, d->upper = 0;
    stat = 2;
    break;
  case CON_COUNT: return 0;
  }
  d->pass = i == CON_SPAN ? c->g[i] < 0.0 : c->g[i] <= 0.0;
  d->margin_pct = d->limit != 0.0 ? 100.0 * (d->upper ? d->limit - d->value : d->value - d->limit) /
                                        fabs(d->limit)
                                  : -100.0 * c->g[i];
  d->active = !(d->margin_pct >= CON_ACTIVE_PCT);
  if (stat == 2)
    snprintf(d->load_case, sizeof d->load_case, "rigid rotor on the stiffness chain (bearing at "
             "each envelope point in series with the GES)");
  else if (stat)
    snprintf(d->load_case, sizeof d->load_case, "static, F_r = %.6g N (largest envelope load), "
             "%.6g r/min, %d slices", max_load, p->operating.speed * 30.0 / GS_PI, p->model.slices);
  else
    snprintf(d->load_case, sizeof d->load_case, "geometry (no load)");
  return 1;
}

int con_fail_words(const gs_params *p, double max_load, const con_values *c, char *buf,
                   size_t len)
{
  int n = 0;
  size_t at = 0;
  if (len) buf[0] = '\0';
  for (int i = 0; i < CON_COUNT; i++) {
    con_desc d;
    if (!con_describe(p, max_load, c, i, &d) || d.pass) continue;
    const char *u = strcmp(d.unit, "-") ? d.unit : "";
    int k = snprintf(buf + at, len > at ? len - at : 0, "%s%s %.4g%s%s %s %.4g%s%s", n ? "; " : "",
                     d.name, d.value, *u ? " " : "", u, d.upper ? ">" : "<", d.limit, *u ? " " : "",
                     u);
    if (k > 0) at = at + (size_t)k < len ? at + (size_t)k : (len ? len - 1 : 0);
    n++;
  }
  return n;
}
