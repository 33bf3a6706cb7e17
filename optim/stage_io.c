/*
 * stage_io.c - the staged strategy's outputs: history.csv (every design of
 * every stage with its stage, fidelity and role) and best.json's object
 * (opt_best_json's, with the staged verdict in its place, plus the seed's
 * reference, the stages, the candidates and the model-form spread; see
 * stage.h), built once.
 */
#include "optim/stage_impl.h"
#include "base/units.h"
#include "base/alloc.h"

#include "io/fileio.h"
#include "signal/objective.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- outputs ------------------------------------------------------------ */

static void csv_text(FILE *f, const char *s)
{
  fputs(",\"", f);
  for (const char *c = s; *c; c++) {
    if (*c == '"') fputc('"', f);
    fputc(*c == '\n' ? ' ' : *c, f);
  }
  fputc('"', f);
}

gs_status stage_write_history(const stage_run *r, const char *path, gs_error *err)
{
  fileio_atomic *a = fileio_open(path, err);
  if (!a) return err ? err->code : GS_EIO;
  FILE *f = fileio_file(a);
  const int critical = opt_history_critical(opt_get_params(r->run[RUN_SCREEN]));
  opt_history_header(f, critical);
  fputs(",stage,fidelity,role\n", f);
  for (int k = 0; k < r->nh; k++) {
    const hist_rec *h = &r->h[k];
    const opt_eval_info *e = &h->info;
    opt_history_row(f, k, &e->d, e->objective, &e->con, critical, e->feasible, e->status);
    fprintf(f, ",%s", stage_names[h->stage]);
    csv_text(f, r->fid_text[h->run]);
    csv_text(f, h->role);
    fputc('\n', f);
  }
  return fileio_commit(a, err);
}

static json_t *jverdict(const stage_result *res);

/* The confirmation run's best.json object (opt_best_json) of the staged
 * result: the counts summed over the stages, the envelope points with the
 * rigid support's levels, and the staged verdict (jverdict) in its place;
 * no NLopt algorithm (none ran).  NULL with err out of memory. */
static json_t *base_best(const stage_run *r, const stage_result *res, gs_error *err)
{
  const opt_run *cr = r->run[RUN_CONFIRM];
  opt_result *o = gs_calloc(1, sizeof *o);
  if (!o) {
    GS_FAIL(err, GS_ENOMEM, "optimise: out of memory");
    return NULL;
  }
  o->found = res->found;
  o->best = res->best;
  o->objective = res->objective;
  o->feasible = res->feasible;
  o->con = res->con;
  snprintf(o->status, sizeof o->status, "%s", res->status);
  for (int k = 0; k < STAGE_COUNT; k++) {
    o->evaluations += res->stage[k].designs;
    o->simulated_designs += res->stage[k].simulated;
    o->simulations += res->stage[k].simulations;
    o->served += res->stage[k].served;
  }
  o->interrupted = res->interrupted;
  snprintf(o->stop_reason, sizeof o->stop_reason, "%s",
           res->out_of_time ? "staged: time budget (design.max_time_s) used up: stages ended early"
                            : "staged: screening, search and confirmation finished");
  o->point_count = res->npts;
  for (int i = 0; i < res->npts; i++) {
    o->point[i].load = res->point[i].load;
    o->point[i].speed = res->point[i].speed;
    o->point[i].weight = res->point[i].weight;
    o->point[i].level_dB = res->point[i].level_dB;
    o->point[i].steady = isfinite(res->point[i].level_dB);
    o->point[i].rigid_level_dB = res->point[i].rigid_dB;
    o->point[i].rigid_steady = isfinite(res->point[i].rigid_dB);
  }
  json_t *j = opt_best_json(cr, o, jverdict(res), err);
  gs_free(o);
  return j;
}

/* best.json's "verdict": the chosen design against the rigid support and
 * the seed's design, over the envelope and at each point. */

/* One form's level at each envelope point against the rigid support's
 * (best.json form_spread[].points): the one table of every form at every
 * point. */
static json_t *jform_points(const stage_result *res, const stage_form *o)
{
  json_t *a = json_array();
  for (int i = 0; i < res->npts; i++) {
    const stage_point_verdict *p = &res->point[i];
    const double d = o->level_dB[i] - p->rigid_dB;
    json_t *q = json_object();
    json_object_set_new(q, "radial_load_N", json_real(p->load));
    json_object_set_new(q, "speed_rpm", json_real(p->speed * 60.0 / (2.0 * GS_PI)));
    json_object_set_new(q, "level_dB", opt_json_real(o->level_dB[i]));
    json_object_set_new(q, "difference_dB", opt_json_real(d));
    json_object_set_new(q, "kind", json_string(verdict_name(verdict_classify(d, res->scatter_dB))));
    json_array_append_new(a, q);
  }
  return a;
}

static json_t *jforms(const stage_run *r, const stage_result *res)
{
  json_t *a = json_array();
  gs_params *pf = gs_malloc(sizeof *pf);
  for (int f = 0; f < STAGE_FORMS; f++) {
    const stage_form *o = &res->form[f];
    if (!o->done) continue;
    json_t *q = json_object();
    json_object_set_new(q, "ring_flexure", json_string(ring_flexure_name(o->flexure)));
    json_object_set_new(q, "ges_coupling", json_string(ges_coupling_name(o->coupling)));
    json_object_set_new(q, "default", json_boolean(o->project_default));
    json_object_set_new(q, "config", json_boolean(o->own));
    json_object_set_new(q, "objective_dB", opt_json_real(o->objective_dB));
    json_object_set_new(q, "rigid_objective_dB", opt_json_real(o->rigid_objective_dB));
    json_object_set_new(q, "difference_dB", opt_json_real(o->diff_dB));
    json_t *v = json_object();
    json_object_set_new(v, "kind", json_string(verdict_name(o->kind)));
    json_object_set_new(v, "words", json_string(o->words));
    json_object_set_new(q, "verdict", v);
    json_object_set_new(q, "status", json_string(o->status));
    json_object_set_new(q, "steady_points", json_integer(o->nsteady));
    json_object_set_new(q, "beam_stress_static_MPa", opt_json_real(o->stress_max * 1e-6));
    json_object_set_new(q, "stress_constraint_holds", json_boolean(o->stress_ok));
    json_object_set_new(q, "points", jform_points(res, o));
    if (o->con_done && pf) {
      design_apply(stage_confirm_params(r), &res->best, pf);
      pf->ring.flexure = o->flexure;
      pf->ges.coupling = o->coupling;
      json_object_set_new(q, "constraints", opt_json_con_values(pf, con_max_load(pf), &o->con));
      json_object_set_new(q, "feasible", json_boolean(o->con.feasible));
    }
    if (res->damping_searched) {
      const breakeven *b = &o->damping;
      char dw[600];
      breakeven_words(b, res->damping_scatter_dB, dw, sizeof dw);
      json_object_set_new(q, "damping_break_even", opt_json_real(b->zeta));
      json_object_set_new(q, "damping_break_even_state",
                          json_string(breakeven_state_name(b->state)));
      json_object_set_new(q, "difference_at_damping_low_dB", opt_json_real(b->d_low));
      json_object_set_new(q, "difference_at_damping_high_dB", opt_json_real(b->d_high));
      json_object_set_new(q, "damping_runs", json_integer(b->evaluations));
      json_object_set_new(q, "damping_words", json_string(dw));
    }
    json_array_append_new(a, q);
  }
  gs_free(pf);
  return a;
}

static json_t *jverdict(const stage_result *res)
{
  json_t *v = json_object();
  json_object_set_new(v, "kind", json_string(verdict_name(res->kind)));
  json_object_set_new(v, "words", json_string(res->words));
  json_object_set_new(v, "difference_dB", opt_json_real(res->diff_dB));
  json_object_set_new(v, "scatter_dB", opt_json_real(res->scatter_dB));
  json_object_set_new(v, "window_revolutions", opt_json_real(res->window));
  json_object_set_new(v, "rigid_objective_dB", opt_json_real(res->rigid_objective));
  json_object_set_new(v, "objective_dB", opt_json_real(res->verdict_objective));
  json_object_set_new(v, "left_out_points", json_string(res->left_out_points));
  json_object_set_new(v, "against_seed", json_string(res->seed_vs_best));
  json_object_set_new(v, "caution", res->caution[0] ? json_string(res->caution) : json_null());
  json_t *pv = json_array();
  for (int i = 0; i < res->npts; i++) {
    const stage_point_verdict *p = &res->point[i];
    json_t *q = json_object();
    json_object_set_new(q, "radial_load_N", json_real(p->load));
    json_object_set_new(q, "speed_rpm", json_real(p->speed * 60.0 / (2.0 * GS_PI)));
    json_object_set_new(q, "level_dB", opt_json_real(p->level_dB));
    json_object_set_new(q, "rigid_level_dB", opt_json_real(p->rigid_dB));
    json_object_set_new(q, "seed_level_dB", opt_json_real(p->seed_dB));
    json_object_set_new(q, "difference_dB", opt_json_real(p->diff_dB));
    json_object_set_new(q, "kind", json_string(verdict_name(p->kind)));
    json_object_set_new(q, "words", json_string(p->words));
    json_array_append_new(pv, q);
  }
  json_object_set_new(v, "points", pv);
  return v;
}

/* best.json's "scenarios": the chosen design under each of
 * design.scenarios at the confirmation fidelity (stage_result.scenario). */
static json_t *jscenarios(const stage_result *res)
{
  json_t *a = json_array();
  for (int sc = 0; sc < res->nscenarios; sc++) {
    const stage_scenario *o = &res->scenario[sc];
    json_t *q = json_object();
    json_object_set_new(q, "name", json_string(o->name));
    json_object_set_new(q, "objective_dB", opt_json_real(o->objective_dB));
    json_object_set_new(q, "rigid_objective_dB", opt_json_real(o->rigid_objective_dB));
    json_object_set_new(q, "difference_dB", opt_json_real(o->diff_dB));
    json_object_set_new(q, "verdict", json_string(verdict_name(o->kind)));
    json_object_set_new(q, "words", json_string(o->words));
    json_object_set_new(q, "status", json_string(o->status));
    json_object_set_new(q, "rigid_reference",
                        json_string(res->scenario[o->rigid_from].name));
    json_array_append_new(a, q);
  }
  return a;
}

/* best.json's "seed_reference": the seed's design and its verdict. */
static json_t *jseed(const stage_result *res)
{
  json_t *sd = json_object();
  json_object_set_new(sd, "design", opt_json_design(&res->seed));
  json_object_set_new(sd, "feasible", json_boolean(res->seed_feasible));
  json_object_set_new(sd, "status", json_string(res->seed_status));
  json_object_set_new(sd, "objective_dB", opt_json_real(res->seed_objective));
  if (res->nscenarios > 0)
    json_object_set_new(sd, "scenarios_objective_dB", opt_json_real(res->seed_scenarios_objective));
  json_object_set_new(sd, "kind", json_string(verdict_name(res->seed_kind)));
  json_object_set_new(sd, "words", json_string(res->seed_words));
  return sd;
}

/* best.json's "stages": budget, counts, time and note of each stage. */
static json_t *jstages(const stage_result *res)
{
  json_t *sa = json_array();
  for (int k = 0; k < STAGE_COUNT; k++) {
    const stage_report *p = &res->stage[k];
    json_t *q = json_object();
    json_object_set_new(q, "stage", json_string(stage_names[k]));
    json_object_set_new(q, "fidelity", json_string(p->fidelity));
    json_object_set_new(q, "budget", json_integer(p->budget));
    json_object_set_new(q, "designs", json_integer(p->designs));
    json_object_set_new(q, "simulated_designs", json_integer(p->simulated));
    json_object_set_new(q, "simulations_run", json_integer(p->simulations));
    json_object_set_new(q, "served_from_store", json_integer(p->served));
    json_object_set_new(q, "wall_s", opt_json_real(p->wall_s));
    json_object_set_new(q, "note", json_string(p->note));
    json_array_append_new(sa, q);
  }
  return sa;
}

/* best.json's "candidates": each confirmed candidate's levels, the chosen
 * one marked. */
static json_t *jcandidates(const stage_result *res)
{
  json_t *ca = json_array();
  for (int k = 0; k < res->ncand; k++) {
    const stage_candidate *c = &res->cand[k];
    json_t *q = json_object();
    json_object_set_new(q, "design", opt_json_design(&c->d));
    json_object_set_new(q, "screening_dB", opt_json_real(c->observed));
    json_object_set_new(q, "surrogate_dB", opt_json_real(c->search_mean));
    json_object_set_new(q, "confirmed_dB", opt_json_real(c->confirmed));
    json_object_set_new(q, "nominal_dB", opt_json_real(c->nominal));
    json_object_set_new(q, "robust_sd_dB", opt_json_real(c->sd));
    json_object_set_new(q, "tolerance_samples", json_integer(c->samples));
    json_object_set_new(q, "infeasible_samples", json_integer(c->infeasible_samples));
    json_object_set_new(q, "chosen", json_boolean(k == res->chosen));
    json_array_append_new(ca, q);
  }
  return ca;
}

json_t *stage_best_json(const stage_run *r, const stage_result *res, gs_error *err)
{
  json_t *j = base_best(r, res, err);
  if (!j) return NULL;
  /* the staged fields after the base ones */
  json_object_set_new(j, "objective_nominal_dB", opt_json_real(res->nominal));
  json_object_set_new(j, "fidelity", json_string(r->fid_text[RUN_CONFIRM]));
  if (res->nforms > 0) {
    json_object_set_new(j, "form_spread", jforms(r, res));
    json_object_set_new(j, "form_spread_words", json_string(res->forms_words));
    if (res->damping_searched) {
      json_t *dm = json_object();
      json_object_set_new(dm, "damping_low", json_real(res->damping_low));
      json_object_set_new(dm, "damping_high", json_real(res->damping_high));
      json_object_set_new(dm, "tolerance", json_real(res->damping_tolerance));
      json_object_set_new(dm, "assumed", opt_json_real(res->damping_assumed));
      json_object_set_new(dm, "fidelity", json_string(res->damping_fidelity));
      json_object_set_new(dm, "rigid_objective_dB", opt_json_real(res->damping_rigid_objective));
      json_object_set_new(dm, "scatter_dB", opt_json_real(res->damping_scatter_dB));
      json_object_set_new(dm, "runs", json_integer(res->damping_runs));
      json_object_set_new(dm, "served_from_store", json_integer(res->damping_served));
      json_object_set_new(dm, "simulated", json_integer(res->damping_runs - res->damping_served));
      json_object_set_new(dm, "what", json_string(
          "under each form, D = J_GES - J_rigid of the envelope objective with ges.damping_ratio "
          "= ring.damping_ratio = zeta, both at the screening fidelity (fidelity); "
          "damping_break_even: the zeta where D crosses zero (bisection in ln zeta), null where "
          "D has one sign over the range"));
      json_object_set_new(j, "form_spread_damping", dm);
    }
  }
  if (res->nscenarios > 0) {
    json_object_set_new(j, "scenario_aggregate",
                        json_string(obj_scenario_aggregate_name(res->aggregate)));
    json_object_set_new(j, "scenarios", jscenarios(res));
    json_object_set_new(j, "scenarios_quieter", json_integer(res->quieter_in));
    json_object_set_new(j, "scenarios_words", json_string(res->scenarios_words));
  }
  json_object_set_new(j, "seed_reference", jseed(res));
  json_object_set_new(j, "stages", jstages(res));
  json_object_set_new(j, "candidates", jcandidates(res));
  json_object_set_new(j, "ties_within_scatter", json_integer(res->ties));
  json_object_set_new(j, "coverage", json_string(res->coverage));
  json_object_set_new(j, "unexplored_variables", json_integer(res->unexplored));
  return j;
}

gs_status stage_write_best(const stage_run *r, const stage_result *res, const char *path,
                           gs_error *err)
{
  json_t *j = stage_best_json(r, res, err);
  return j ? opt_json_write(j, path, err) : (err ? err->code : GS_ENOMEM);
}

