/*
 * forms.c - the model-form spread of one design (forms.h).
 */
#include "studies/forms.h"
#include "base/units.h"

#include "io/config.h"
#include "io/fileio.h"
#include "optim/opt.h"
#include "optim/verdict.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

gs_status forms_spread_run(const gs_params *p, const study_setup *s, forms_spread *out,
                           gs_error *err)
{
  memset(out, 0, sizeof *out);
  gs_params ps[FORMS_COUNT + 1];
  study_req req[FORMS_COUNT + 1];
  memset(req, 0, sizeof req);
  out->default_row = -1;
  out->project_row = -1;
  gs_params dflt;
  cfg_defaults(&dflt);
  for (int i = 0; i < FORMS_COUNT; i++) {
    ps[i] = *p;
    ges_form_kind(i, &ps[i].ring.flexure, &ps[i].ges.coupling);
    ps[i].model.support = SUPPORT_GES;
    req[i].p = &ps[i];
    req[i].support = SUPPORT_GES;
    out->row[i].flexure = ps[i].ring.flexure;
    out->row[i].coupling = ps[i].ges.coupling;
    if (p->ring.flexure == ps[i].ring.flexure && p->ges.coupling == ps[i].ges.coupling)
      out->default_row = i;
    if (dflt.ring.flexure == ps[i].ring.flexure && dflt.ges.coupling == ps[i].ges.coupling)
      out->project_row = i;
  }
  ps[FORMS_COUNT] = *p;
  ps[FORMS_COUNT].model.support = SUPPORT_RIGID;
  req[FORMS_COUNT].p = &ps[FORMS_COUNT];
  req[FORMS_COUNT].support = SUPPORT_RIGID;
  out->load_N = p->operating.radial_load;
  out->speed_rpm = p->operating.speed * 30.0 / GS_PI;
  const gs_status st = study_evaluate(s, study_hash(p), "forms", FORMS_COUNT + 1, req, err);
  if (st != GS_OK) return st;
  const study_req *rr = &req[FORMS_COUNT];
  out->rigid_steady = rr->status == GS_OK && rr->r.steady;
  out->rigid_dB = out->rigid_steady ? rr->r.level_dB : (double)NAN;
  out->scatter_dB = verdict_difference_scatter(p->design.level_scatter, p->steady.measure_revolutions);
  out->allowable_stress = p->ges.allowable_stress;
  out->stress_limit = p->design.safety_factor > 0.0 ? p->ges.allowable_stress / p->design.safety_factor
                                                    : p->ges.allowable_stress;
  out->max_load = con_max_load(p);
  out->base = *p;
  out->over_allowable = 0;
  for (int i = 0; i < FORMS_COUNT; i++) {
    forms_row *f = &out->row[i];
    const study_req *q = &req[i];
    f->steady = q->status == GS_OK && q->r.steady;
    f->level_dB = f->steady ? q->r.level_dB : (double)NAN;
    f->difference_dB = f->steady && out->rigid_steady ? f->level_dB - out->rigid_dB : (double)NAN;
    verdict_make(f->difference_dB, out->scatter_dB, "the rigid support", &f->v);
    f->cage_slip = f->steady ? q->r.cage_slip : (double)NAN;
    f->f_vc = f->steady ? q->r.f_vc : (double)NAN;
    f->beam_stress_max = f->steady ? q->r.beam_stress_max : (double)NAN;
    f->travel_stop_contact = q->status == GS_OK && q->r.travel_stop_contact;
    /* the constraints under this form as the optimiser checks them: the
     * stress flag is the stress constraint's (one rule for every flag) */
    gs_error ce;
    gs_error_clear(&ce);
    f->con_done = con_evaluate(&ps[i], out->max_load, opt_static_ges, NULL, &f->con, &ce) == GS_OK;
    f->over_allowable = f->con_done && f->con.set[CON_STRESS] && f->con.g[CON_STRESS] > 0.0;
    out->over_allowable += f->over_allowable;
    out->infeasible += f->con_done && !f->con.feasible;
    if (!f->steady)
      snprintf(f->reason, sizeof f->reason, "%s",
               q->status != GS_OK ? q->msg : q->r.reason);
  }
  return GS_OK;
}

int forms_spread_words(const forms_spread *f, double scatter_dB, char *buf, size_t len)
{
  const int ref = f->default_row >= 0 ? f->default_row : f->project_row;
  if (ref < 0 || !f->row[ref].steady || !f->rigid_steady) {
    snprintf(buf, len, "no verdict: the reference form or the rigid support is not steady");
    return 0;
  }
  char w[200], dis[1800], names[FORMS_COUNT][48], notes[FORMS_COUNT][320];
  const char *np[FORMS_COUNT], *nt[FORMS_COUNT];
  verdict_kind ki[FORMS_COUNT];
  double d[FORMS_COUNT];
  const verdict_kind k = verdict_words(f->row[ref].level_dB - f->rigid_dB, scatter_dB,
                                       "the rigid support", w, sizeof w);
  for (int i = 0; i < FORMS_COUNT; i++) {
    const forms_row *r = &f->row[i];
    snprintf(names[i], sizeof names[i], "%s / %s", ring_flexure_name(r->flexure),
             ges_coupling_name(r->coupling));
    np[i] = names[i];
    d[i] = r->steady ? r->level_dB - f->rigid_dB : (double)NAN;
    ki[i] = r->steady ? verdict_classify(d[i], scatter_dB) : VERDICT_NA;
    nt[i] = notes[i];
    notes[i][0] = '\0';
    if (f->damping_searched && r->steady) {
      char ph[240];
      breakeven_phrase(&r->damping, scatter_dB, ph, sizeof ph);
      if (f->damping_ges == f->damping_ring)
        snprintf(notes[i], sizeof notes[i], "at the assumed damping %.3g, %s", f->damping_ges, ph);
      else
        snprintf(notes[i], sizeof notes[i], "at the config's damping (ges %.3g, ring %.3g), %s",
                 f->damping_ges, f->damping_ring, ph);
    }
  }
  const int agree = verdict_disagreement(k, FORMS_COUNT, ki, d, np, nt, "not steady", dis,
                                         sizeof dis);
  if (agree == FORMS_COUNT)
    snprintf(buf, len, "%s; it holds under %d of %d model forms", w, agree, FORMS_COUNT);
  else
    snprintf(buf, len, "%s; it holds under %d of %d model forms, the others disagree: %s", w,
             agree, FORMS_COUNT, dis);
  return agree;
}

static json_t *num(double v) { return isfinite(v) ? json_real(v) : json_null(); }

json_t *forms_spread_json(const forms_spread *f)
{
  json_t *j = json_object();
  json_object_set_new(j, "radial_load_N", json_real(f->load_N));
  json_object_set_new(j, "speed_rpm", json_real(f->speed_rpm));
  json_object_set_new(j, "level_reference", json_string("dB re 9.81e-3 m/s^2"));
  json_object_set_new(j, "rigid_level_dB", num(f->rigid_dB));
  json_object_set_new(j, "scatter_dB", num(f->scatter_dB));
  json_object_set_new(j, "allowable_stress_MPa", num(f->allowable_stress * 1e-6));
  json_object_set_new(j, "stress_limit_MPa", num(f->stress_limit * 1e-6));
  json_object_set_new(j, "forms_over_allowable_stress", json_integer(f->over_allowable));
  json_object_set_new(j, "forms_infeasible", json_integer(f->infeasible));
  json_t *rows = json_array();
  for (int i = 0; i < FORMS_COUNT; i++) {
    const forms_row *r = &f->row[i];
    json_t *o = json_object();
    json_object_set_new(o, "ring_flexure", json_string(ring_flexure_name(r->flexure)));
    json_object_set_new(o, "ges_coupling", json_string(ges_coupling_name(r->coupling)));
    json_object_set_new(o, "default", json_boolean(i == f->project_row));
    json_object_set_new(o, "config", json_boolean(i == f->default_row));
    json_object_set_new(o, "steady", json_boolean(r->steady));
    json_object_set_new(o, "level_dB", num(r->level_dB));
    json_object_set_new(o, "difference_dB", num(r->difference_dB));
    json_object_set_new(o, "verdict", verdict_json(&r->v));
    json_object_set_new(o, "cage_slip", num(r->cage_slip));
    json_object_set_new(o, "f_vc_Hz", num(r->f_vc));
    json_object_set_new(o, "beam_stress_max_MPa", num(r->beam_stress_max * 1e-6));
    json_object_set_new(o, "over_allowable_stress", json_boolean(r->over_allowable));
    if (r->con_done) {
      gs_params q = f->base;
      ges_form_kind(i, &q.ring.flexure, &q.ges.coupling);
      json_object_set_new(o, "constraints", opt_json_con_values(&q, f->max_load, &r->con));
      json_object_set_new(o, "feasible", json_boolean(r->con.feasible));
    }
    json_object_set_new(o, "travel_stop_contact", json_boolean(r->travel_stop_contact));
    if (!r->steady) json_object_set_new(o, "reason", json_string(r->reason));
    if (f->damping_searched) {
      const breakeven *b = &r->damping;
      char dw[600];
      breakeven_words(b, f->scatter_dB, dw, sizeof dw);
      json_object_set_new(o, "damping_break_even", num(b->zeta));
      json_object_set_new(o, "damping_break_even_state", json_string(breakeven_state_name(b->state)));
      json_t *br = json_array();
      json_array_append_new(br, num(b->bracket_lo));
      json_array_append_new(br, num(b->bracket_hi));
      json_object_set_new(o, "damping_bracket", br);
      json_object_set_new(o, "difference_at_damping_low_dB", num(b->d_low));
      json_object_set_new(o, "difference_at_damping_high_dB", num(b->d_high));
      json_object_set_new(o, "damping_runs", json_integer(b->evaluations));
      json_object_set_new(o, "damping_words", json_string(dw));
    }
    json_array_append_new(rows, o);
  }
  json_object_set_new(j, "forms", rows);
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < FORMS_COUNT; i++)
    if (f->row[i].steady) {
      lo = fmin(lo, f->row[i].level_dB);
      hi = fmax(hi, f->row[i].level_dB);
    }
  json_object_set_new(j, "spread_dB", isfinite(lo) ? json_real(hi - lo) : json_null());
  if (f->damping_searched) {
    json_t *dm = json_object();
    json_object_set_new(dm, "damping_low", json_real(f->damping_low));
    json_object_set_new(dm, "damping_high", json_real(f->damping_high));
    json_object_set_new(dm, "tolerance", json_real(f->damping_tolerance));
    json_object_set_new(dm, "assumed_ges_damping_ratio", json_real(f->damping_ges));
    json_object_set_new(dm, "assumed_ring_damping_ratio", json_real(f->damping_ring));
    /* the runs asked for; how many the store served goes to the terminal
     * only, so that a resumed run writes the same file */
    json_object_set_new(dm, "runs", json_integer(f->damping_runs));
    json_object_set_new(dm, "batches", json_integer(f->damping_batches));
    json_object_set_new(dm, "what",
                        json_string("under each form, D = L_GES - L_rigid with ges.damping_ratio = "
                                    "ring.damping_ratio = zeta at the operating point and the "
                                    "config's fidelity; damping_break_even: the zeta where D "
                                    "crosses zero (bisection in ln zeta), null where D has one "
                                    "sign over the range; the rigid level does not depend on zeta"));
    json_object_set_new(j, "damping", dm);
  } else {
    json_object_set_new(j, "damping", json_null());
  }
  return j;
}

gs_status forms_spread_write(const forms_spread *f, const char *dir, gs_error *err)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/forms.json", dir);
  json_t *j = forms_spread_json(f);
  char *text = j ? json_dumps(j, JSON_INDENT(2) | JSON_REAL_PRECISION(10)) : NULL;
  const gs_status st = text ? fileio_write_file(path, text, strlen(text), err)
                            : GS_FAIL(err, GS_ENOMEM, "%s: out of memory", path);
  free(text); /* jansson's allocation */
  json_decref(j);
  return st;
}
