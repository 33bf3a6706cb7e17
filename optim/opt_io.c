/*
 * opt_io.c - the outer loop's outputs: history.csv, best.json and the JSON
 * helpers that stage_io.c and the CLI share (see opt.h).
 */
#include "optim/opt_impl.h"
#include "solve/rotor_chain.h"
#include "base/units.h"
#include "base/alloc.h"
#include "base/util.h"

#include "signal/objective.h"
#include "optim/fidelity.h"
#include "optim/verdict.h"
#include "io/fileio.h"

#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- outputs ------------------------------------------------------------ */

static void csv_real(FILE *f, double v)
{
  if (isfinite(v)) fprintf(f, ",%.10g", v);
  else fputs(",", f);
}

int opt_history_critical(const gs_params *p)
{
  return p->design.critical_speed_margin > 0.0 && p->rotor.mass > 0.0;
}

void opt_history_header(FILE *f, int critical)
{
  fputs("index,n,H_mm,Hp_mm,alpha_deg,objective_dB", f);
  for (int i = 0; i < CON_STORED; i++) fprintf(f, ",g_%s", con_name(i));
  if (critical) fprintf(f, ",g_%s", con_name(CON_CRITICAL));
  /* names of docs/model.md section 14 */
  fputs(",k_radial_N_per_m,static_deflection_um,beam_stress_checked_MPa,feasible,status", f);
}

void opt_history_row(FILE *f, int index, const opt_design *d, double objective,
                     const con_values *con, int critical, int feasible, const char *status)
{
  fprintf(f, "%d,%d,%.4f,%.4f,%.4f", index, d->n, d->H * 1e3, d->Hp * 1e3,
          d->alpha * 180.0 / GS_PI);
  csv_real(f, objective);
  for (int i = 0; i < CON_STORED; i++) csv_real(f, con->set[i] ? con->g[i] : (double)NAN);
  if (critical) csv_real(f, con->set[CON_CRITICAL] ? con->g[CON_CRITICAL] : (double)NAN);
  const opt_static *s = &con->st;
  csv_real(f, con->static_done ? s->k_radial : (double)NAN);
  csv_real(f, con->static_done ? s->deflection * 1e6 : (double)NAN);
  csv_real(f, con->static_done ? s->stress_max * 1e-6 : (double)NAN);
  fprintf(f, ",%d,\"", feasible);
  for (const char *c = status; *c; c++) {
    if (*c == '"') fputc('"', f);
    fputc(*c == '\n' ? ' ' : *c, f);
  }
  fputc('"', f);
}

gs_status opt_write_history(const opt_run *o, const char *path, gs_error *err)
{
  /* atomic (src/io/fileio.h): a failed write leaves the previous file whole */
  fileio_atomic *a = fileio_open(path, err);
  if (!a) return err ? err->code : GS_EIO;
  FILE *f = fileio_file(a);
  const int critical = opt_history_critical(&o->base);
  opt_history_header(f, critical);
  fputc('\n', f);
  for (int k = 0; k < o->nevals; k++) {
    const opt_eval_rec *r = &o->evals[k];
    opt_history_row(f, r->e.index, &r->d, r->e.objective, &r->e.con, critical, r->e.feasible,
                    r->e.status);
    fputc('\n', f);
  }
  return fileio_commit(a, err);
}

json_t *opt_json_real(double v)
{
  return isfinite(v) ? json_real(v) : json_null();
}

json_t *opt_json_design(const opt_design *d)
{
  json_t *o = json_object();
  opt_key k = design_key(d);
  json_object_set_new(o, "arc_count", json_integer(d->n));
  json_object_set_new(o, "beam_thickness_mm", json_real(design_key_value(&k, OPT_H)));
  json_object_set_new(o, "groove_gap_mm", json_real(design_key_value(&k, OPT_HP)));
  json_object_set_new(o, "transition_angle_deg", json_real(design_key_value(&k, OPT_ALPHA)));
  return o;
}

gs_status opt_json_write(json_t *j, const char *path, gs_error *err)
{
  fileio_atomic *a = fileio_open(path, err);
  if (!a) {
    json_decref(j);
    return err ? err->code : GS_EIO;
  }
  int rc = json_dumpf(j, fileio_file(a), JSON_INDENT(2) | JSON_REAL_PRECISION(17));
  json_decref(j);
  if (rc != 0 || fputc('\n', fileio_file(a)) == EOF) {
    fileio_abort(a);
    return GS_FAIL(err, GS_EIO, "%s: cannot write", path);
  }
  return fileio_commit(a, err);
}

/* best.json's "constraints": each evaluated constraint as con_describe
 * states it, and the static response with the load case it is taken at. */
json_t *opt_json_constraints(const gs_params *base, const opt_design *d, const con_values *cv)
{
  gs_params *p = gs_malloc(sizeof *p);
  if (!p) return NULL;
  design_apply(base, d, p);
  json_t *c = opt_json_con_values(p, con_max_load(p), cv);
  gs_free(p);
  return c;
}

json_t *opt_json_con_values(const gs_params *p, double fmax, const con_values *cv)
{
  json_t *c = json_object();
  if (!c) return NULL;
  for (int i = 0; i < CON_COUNT; i++) {
    con_desc cd;
    if (!con_describe(p, fmax, cv, i, &cd)) continue;
    json_t *q = json_object();
    json_object_set_new(q, "requirement", json_string(cd.requirement));
    json_object_set_new(q, "value", opt_json_real(cd.value));
    json_object_set_new(q, "limit", opt_json_real(cd.limit));
    json_object_set_new(q, "unit", json_string(cd.unit));
    json_object_set_new(q, "limit_kind", json_string(cd.upper ? "upper" : "lower"));
    json_object_set_new(q, "load_case", json_string(cd.load_case));
    json_object_set_new(q, "pass", json_boolean(cd.pass));
    json_object_set_new(q, "margin_percent", opt_json_real(cd.margin_pct));
    json_object_set_new(q, "active", json_boolean(cd.active));
    json_object_set_new(q, "g", opt_json_real(cv->g[i]));
    json_object_set_new(c, con_name(i), q);
  }
  if (cv->static_done) {
    json_t *s = json_object();
    char lc[CON_LOAD_CASE];
    snprintf(lc, sizeof lc, "static, F_r = %.6g N (largest envelope load), %.6g r/min, %d slices",
             fmax, p->operating.speed * 30.0 / GS_PI, p->model.slices);
    json_object_set_new(s, "load_case", json_string(lc));
    json_object_set_new(s, "k_radial_N_per_m", opt_json_real(cv->st.k_radial));
    json_object_set_new(s, "static_deflection_um", opt_json_real(cv->st.deflection * 1e6));
    /* names of docs/model.md section "Beam stress and deflection" */
    json_object_set_new(s, "beam_stress_checked_MPa", opt_json_real(cv->st.stress_max * 1e-6));
    json_object_set_new(s, "design_stress_MPa",
                        opt_json_real(cv->st.stress_max * p->design.dynamic_factor * 1e-6));
    json_object_set_new(c, "static", s);
  }
  return c;
}

/* best.json's "verdict" of any strategy (the staged one writes its own,
 * the same fields, with the seed's design): the objective's aggregation of
 * the GES and of the rigid levels over the points steady on both, and each
 * point, decided by verdict_make at the run's window. */
static json_t *opt_json_verdict(const opt_run *o, const opt_result *res)
{
  const gs_params *p = &o->base;
  const int n = res->point_count < GS_MAX_ENVELOPE ? res->point_count : GS_MAX_ENVELOPE;
  double lg[GS_MAX_ENVELOPE], lr[GS_MAX_ENVELOPE], w[GS_MAX_ENVELOPE];
  int ok[GS_MAX_ENVELOPE];
  for (int i = 0; i < n; i++) {
    const opt_point_report *q = &res->point[i];
    lg[i] = q->steady ? q->level_dB : (double)NAN;
    lr[i] = q->rigid_steady ? q->rigid_level_dB : (double)NAN;
    w[i] = q->weight;
    ok[i] = q->steady && q->rigid_steady;
  }
  const double S = verdict_difference_scatter(p->design.level_scatter, p->steady.measure_revolutions);
  const objective_kind k = p->design.objective;
  const double fg = obj_aggregate_steady(k, p->design.kappa, n, lg, ok, w);
  const double fr = obj_aggregate_steady(k, p->design.kappa, n, lr, ok, w);
  verdict v;
  verdict_make(fg - fr, S, "the rigid support", &v);
  json_t *j = verdict_json(&v);
  if (!j) return NULL;
  json_object_set_new(j, "window_revolutions", opt_json_real(p->steady.measure_revolutions));
  json_object_set_new(j, "rigid_objective_dB", opt_json_real(fr));
  json_t *pv = json_array();
  for (int i = 0; i < n; i++) {
    verdict vp;
    verdict_make(lg[i] - lr[i], S, "the rigid support", &vp);
    json_t *q = verdict_json(&vp);
    if (!q) continue;
    json_object_set_new(q, "radial_load_N", json_real(res->point[i].load));
    json_object_set_new(q, "speed_rpm", json_real(res->point[i].speed * 60.0 / (2.0 * GS_PI)));
    json_object_set_new(q, "level_dB", opt_json_real(lg[i]));
    json_object_set_new(q, "rigid_level_dB", opt_json_real(lr[i]));
    json_array_append_new(pv, q);
  }
  json_object_set_new(j, "points", pv);
  return j;
}

/* best.json's "at_bound": the free variables within VERDICT_BOUND_FRAC of
 * a bound (verdict_at_bound), each with the bound and the words. */
json_t *opt_json_at_bound(const opt_space *sp, const opt_design *d)
{
  verdict_bound b[OPT_NVAR];
  int m = verdict_at_bound(sp, d, b);
  json_t *a = json_array();
  for (int i = 0; a && i < m; i++) {
    char w[VERDICT_WORDS];
    verdict_bound_words(&b[i], w, sizeof w);
    json_t *q = json_object();
    json_object_set_new(q, "variable", json_string(b[i].name));
    json_object_set_new(q, "side", json_string(b[i].side < 0 ? "lower" : "upper"));
    json_object_set_new(q, "value", opt_json_real(b[i].value));
    json_object_set_new(q, "bound", opt_json_real(b[i].bound));
    json_object_set_new(q, "unit", json_string(b[i].unit));
    json_object_set_new(q, "key", json_string(b[i].key));
    json_object_set_new(q, "words", json_string(w));
    json_array_append_new(a, q);
  }
  return a;
}

json_t *opt_best_json(const opt_run *o, const opt_result *res, json_t *own_verdict, gs_error *err)
{
  json_t *j = json_object();
  if (!j) {
    json_decref(own_verdict);
    GS_FAIL(err, GS_ENOMEM, "best.json: out of memory");
    return NULL;
  }
  json_object_set_new(j, "design", opt_json_design(&res->best));
  json_object_set_new(j, "found", json_boolean(res->found));
  json_object_set_new(j, "objective_dB", opt_json_real(res->objective));
  json_object_set_new(j, "objective", json_string(obj_kind_name(o->base.design.objective)));
  json_object_set_new(j, "relative_to_rigid", json_boolean(o->base.design.relative_to_rigid));
  {
    json_t *mf = json_object();
    json_object_set_new(mf, "ring_flexure", json_string(ring_flexure_name(o->base.ring.flexure)));
    json_object_set_new(mf, "ges_coupling", json_string(ges_coupling_name(o->base.ges.coupling)));
    json_object_set_new(j, "model_form", mf);
  }
  json_object_set_new(j, "feasible", json_boolean(res->feasible));
  json_object_set_new(j, "status", json_string(res->status));
  json_object_set_new(j, "evaluations", json_integer(res->evaluations));
  json_object_set_new(j, "simulated_designs", json_integer(res->simulated_designs));
  json_object_set_new(j, "simulations_run", json_integer(res->simulations));
  json_object_set_new(j, "served_from_store", json_integer(res->served));
  json_object_set_new(j, "interrupted", json_boolean(res->interrupted));
  json_object_set_new(j, "stop_reason", json_string(res->stop_reason));
  json_object_set_new(j, "strategy",
                      json_string(o->base.design.strategy == INT_GLOBAL   ? "global"
                                  : o->base.design.strategy == INT_STAGED ? "staged"
                                                                          : "sweep"));
  /* the NLopt algorithm that ran: none for the staged strategy */
  if (res->algorithm[0]) json_object_set_new(j, "algorithm", json_string(res->algorithm));
  json_t *pts = json_array();
  for (int i = 0; i < res->point_count; i++) {
    const opt_point_report *p = &res->point[i];
    json_t *q = json_object();
    json_object_set_new(q, "radial_load_N", json_real(p->load));
    json_object_set_new(q, "speed_rpm", json_real(p->speed * 60.0 / (2.0 * GS_PI)));
    json_object_set_new(q, "weight", json_real(p->weight));
    json_object_set_new(q, "level_dB", opt_json_real(p->level_dB));
    json_object_set_new(q, "steady", json_boolean(p->steady));
    json_object_set_new(q, "rigid_level_dB", opt_json_real(p->rigid_level_dB));
    json_object_set_new(q, "rigid_steady", json_boolean(p->rigid_steady));
    json_object_set_new(q, "difference_dB", opt_json_real(p->level_dB - p->rigid_level_dB));
    json_array_append_new(pts, q);
  }
  json_object_set_new(j, "points", pts);
  if (own_verdict) json_object_set_new(j, "verdict", own_verdict);
  else if (res->point_count > 0) json_object_set_new(j, "verdict", opt_json_verdict(o, res));
  json_object_set_new(j, "constraints", opt_json_constraints(&o->base, &res->best, &res->con));
  json_object_set_new(j, "at_bound", opt_json_at_bound(&o->space, &res->best));
  if (res->found && o->base.rotor.mass > 0.0) {
    /* the chosen design's stiffness chain and critical speeds at every
     * envelope point (solve/rotor_chain.h); a chain that cannot be
     * computed is named, not fatal */
    gs_params q;
    design_apply(&o->base, &res->best, &q);
    json_t *rj = NULL;
    gs_error re;
    gs_error_clear(&re);
    gs_status rst = rotor_chain_json(&q, 0, &rj, &re);
    if (rst == GS_ENOMEM) {
      json_decref(j);
      GS_FAIL(err, GS_ENOMEM, "best.json: out of memory");
      return NULL;
    }
    if (rst != GS_OK) rj = json_pack("{s:s}", "error", re.msg);
    json_object_set_new(j, "rotor", rj);
  }
  return j;
}

gs_status opt_write_best(const opt_run *o, const opt_result *res, const char *path,
                         gs_error *err)
{
  json_t *j = opt_best_json(o, res, NULL, err);
  return j ? opt_json_write(j, path, err) : (err ? err->code : GS_ENOMEM);
}

