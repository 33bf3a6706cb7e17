/*
 * optimise_forms.c - the model-form spread over the whole envelope, the last
 * step of a staged optimise (optimise_staged.h): the chosen design's
 * envelope objective and verdict under each of the eight model forms
 * (ring.flexure modal | quasi_static x ges.coupling beam | radial | seed,
 * docs/model.md section 13), so that best.json and the report say whether
 * the verdict depends on the form.
 *
 * The simulations are the confirmation's: the same envelope points, the
 * same fidelity (stage_confirm_params), the design applied by design_apply
 * exactly as the evaluation engine applies it.  The config's own form is
 * not simulated again: its levels are the confirmed ones, so its objective
 * in the spread is best.json's objective to the bit.  The rigid support has
 * neither ring flexure nor beams, so the verdict's rigid objective serves
 * every form.  The five other forms go through the study engine into
 * DIR/forms (its store serves a resumed run).  Each form's quasi-static
 * beam stress at the largest envelope load (its coupling changes the beams'
 * loads) is checked against the stress constraint.
 */
#include "cli/optimise_staged.h"

#include "base/alloc.h"
#include "base/util.h"
#include "io/fileio.h"
#include "optim/constraints.h"
#include "optim/design.h"
#include "optim/stage.h"
#include "physics/support.h"
#include "studies/study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The other forms' envelope levels from their requests (slot[f]: their
 * rows in req, -1 for the config's own form) into res (stage_form_set).
 * GS_OK or its error. */
static gs_status set_forms(const stage_run *run, stage_result *res, const study_req *req,
                           const int *slot, const con_values *con, const int *con_ok,
                           gs_error *err)
{
  const int npts = res->npts;
  for (int f = 0; f < STAGE_FORMS; f++) {
    if (slot[f] < 0) continue;
    double lev[GS_MAX_ENVELOPE];
    int ok[GS_MAX_ENVELOPE];
    const char *why[GS_MAX_ENVELOPE];
    for (int i = 0; i < npts; i++) {
      const study_req *q = &req[slot[f] * npts + i];
      ok[i] = q->status == GS_OK && q->r.steady && isfinite(q->r.level_dB);
      lev[i] = ok[i] ? q->r.level_dB : (double)NAN;
      why[i] = q->status != GS_OK ? q->msg : q->r.reason;
    }
    gs_status st = stage_form_set(run, res, f, lev, ok, why, con_ok[f] ? &con[f] : NULL, err);
    if (st != GS_OK) return st;
  }
  return GS_OK;
}

/* The spread's lines in the run's log. */
static void log_forms(FILE *log, const stage_result *res)
{
  for (int f = 0; f < STAGE_FORMS; f++) {
    const stage_form *o = &res->form[f];
    if (o->done)
      fprintf(log, "form spread %s/%s: objective %.4f dB, rigid %.4f dB: %s\n",
            ring_flexure_name(o->flexure), ges_coupling_name(o->coupling), o->objective_dB,
            o->rigid_objective_dB, o->words);
  }
  fprintf(log, "form spread: %s\n", res->forms_words);
}

/* The constraints of the design under params pf (form applied) at the
 * largest envelope load, as the optimiser checks them: 1 when *c holds
 * them, 0 when the static model failed under this form. */
static int form_constraints(const optimise_ctx *x, const gs_params *pf, double max_load,
                            con_values *c)
{
  gs_error e;
  gs_error_clear(&e);
  support_prefetch(pf); /* under modal / fe: one build for the checks and the runs */
  return con_evaluate(pf, max_load, x->static_fn, NULL, c, &e) == GS_OK && c->static_done;
}

gs_status optimise_envelope_spread(const optimise_ctx *x, const stage_run *run, stage_result *res,
                                   gs_error *err)
{
  const gs_params *pc = stage_confirm_params(run);
  const int npts = res->npts, nother = STAGE_FORMS - 1;
  gs_params *ps = gs_malloc((size_t)(nother * npts + STAGE_FORMS) * sizeof *ps);
  study_req *req = gs_calloc((size_t)(nother * npts + 1), sizeof *req);
  int slot[STAGE_FORMS];
  gs_status st = GS_OK;
  if (!ps || !req) {
    st = gs_error_set(err, GS_ENOMEM, "optimise: model-form spread: out of memory");
    goto cleanup;
  }
  /* the load the optimiser checks the constraints at (best.json's) */
  const double max_load = con_max_load(pc);
  /* the forms' parameters, the stress of each, the requests of the others */
  gs_params *pf = &ps[nother * npts];
  int nreq = 0, k = 0, own = -1;
  con_values con[STAGE_FORMS];
  int con_ok[STAGE_FORMS];
  for (int f = 0; f < STAGE_FORMS; f++) {
    int fl, cp;
    ges_form_kind(f, &fl, &cp);
    design_apply(pc, &res->best, &pf[f]);
    pf[f].ring.flexure = fl;
    pf[f].ges.coupling = cp;
    pf[f].model.support = SUPPORT_GES;
    con_ok[f] = form_constraints(x, &pf[f], max_load, &con[f]);
    slot[f] = -1;
    if (fl == pc->ring.flexure && cp == pc->ges.coupling) {
      own = f;
      continue;
    }
    slot[f] = k++;
    for (int i = 0; i < npts; i++) {
      gs_params *q = &ps[slot[f] * npts + i];
      *q = pf[f];
      q->operating.radial_load = res->point[i].load;
      q->operating.speed = res->point[i].speed;
      req[nreq].p = q;
      req[nreq++].support = SUPPORT_GES;
    }
  }
  if (own >= 0 && stage_form_own(run, res, con_ok[own] ? &con[own] : NULL, err) < 0) {
    st = err->code;
    goto cleanup;
  }
  char out[4200];
  snprintf(out, sizeof out, "%s/forms", x->dir);
  st = fileio_mkdir_p(out, err);
  if (st != GS_OK) goto cleanup;
  study_setup s;
  memset(&s, 0, sizeof s);
  s.point_fn = x->point_fn;
  s.point_ctx = x->point_ctx;
  s.out_dir = out;
  s.jobs = x->jobs > 0 ? x->jobs : 1;
  s.cancel = x->stop;
  s.progress = x->pg ? cli_study_progress_line : NULL;
  s.cb_ctx = x->pg;
  /* the other forms change model keys: under MPI each group's config goes
   * to the worker ranks with its items (par.h) */
  fprintf(stderr, "gesopt optimise: model-form spread over the envelope: the chosen design "
                  "under %d other model forms at %d point%s: %d runs (%s)\n", nother, npts,
                  gs_plural(npts), nreq, out);
  st = study_evaluate(&s, study_hash(pc), "form spread", nreq, req, err);
  if (st != GS_OK) goto cleanup;
  st = set_forms(run, res, req, slot, con, con_ok, err);
  if (st != GS_OK) goto cleanup;
  stage_forms_summary(res);
  if (x->log) log_forms(x->log, res);
cleanup:
  if (st != GS_OK) res->nforms = 0;
  gs_free(ps);
  gs_free(req);
  return st;
}

/* The constraints that fail under form o, in con_fail_words's words into
 * buf ("" when all pass or they were not checked). */
static void form_fail_words(const stage_run *run, const stage_result *res, const stage_form *o,
                            char *buf, size_t len)
{
  buf[0] = '\0';
  gs_params *q = gs_malloc(sizeof *q);
  if (!q || !o->con_done) {
    gs_free(q);
    return;
  }
  design_apply(stage_confirm_params(run), &res->best, q);
  q->ring.flexure = o->flexure;
  q->ges.coupling = o->coupling;
  con_fail_words(q, con_max_load(q), &o->con, buf, len);
  gs_free(q);
}

void optimise_print_envelope_spread(const stage_run *run, const stage_result *res)
{
  if (res->nforms <= 0) return;
  printf("model-form spread over the envelope (objective at the confirmation fidelity, against "
         "the rigid support's %.2f dB):\n", res->rigid_objective);
  printf("  %-13s %-7s %12s %12s  %s\n", "ring.flexure", "coupling", "objective dB", "GES-rigid dB",
         "verdict");
  for (int f = 0; f < STAGE_FORMS; f++) {
    const stage_form *o = &res->form[f];
    if (!o->done) continue;
    char fails[600];
    form_fail_words(run, res, o, fails, sizeof fails);
    printf("  %-13s %-7s %12.2f %+12.2f  %s%s%s%s%s%s\n", ring_flexure_name(o->flexure),
           ges_coupling_name(o->coupling), o->objective_dB, o->diff_dB, o->words,
           o->project_default ? " [default]" : "", o->own && !o->project_default ? " [config]" : "",
           fails[0] ? " [FAILS under this form: " : "", fails, fails[0] ? "]" : "");
  }
  if (res->damping_searched) {
    printf("break-even support damping over the envelope (ges.damping_ratio = ring.damping_ratio "
           "= zeta over %.3g-%.3g; %s, against the rigid objective %.2f dB there; %d runs, %d "
           "from the store):\n", res->damping_low, res->damping_high, res->damping_fidelity,
           res->damping_rigid_objective, res->damping_runs, res->damping_served);
    printf("  %-13s %-7s %13s %13s %11s  %s\n", "ring.flexure", "coupling", "D at low dB",
           "D at high dB", "break-even", "verdict");
    for (int f = 0; f < STAGE_FORMS; f++) {
      const stage_form *o = &res->form[f];
      if (!o->done) continue;
      char ze[32], ph[320];
      if (isfinite(o->damping.zeta)) snprintf(ze, sizeof ze, "%.3g", o->damping.zeta);
      else snprintf(ze, sizeof ze, "none");
      breakeven_phrase(&o->damping, res->damping_scatter_dB, ph, sizeof ph);
      printf("  %-13s %-7s %+13.2f %+13.2f %11s  %s\n", ring_flexure_name(o->flexure),
             ges_coupling_name(o->coupling), o->damping.d_low, o->damping.d_high, ze, ph);
    }
  }
  printf("FORMS: %s\n", res->forms_words);
}
