/*
 * optimise_damping.c - the break-even support damping of the model-form
 * spread over the envelope (optimise_staged.h, optimise_envelope_damping),
 * after optimise_envelope_spread: under each of the eight forms, the
 * difference D(zeta) = J_GES(zeta) - J_rigid of the chosen design's
 * envelope objective (aggregated like the verdict's: the config's
 * objective over the points steady on both supports, the robust objective
 * as its energy mean) with ges.damping_ratio = ring.damping_ratio = zeta,
 * and the zeta* where D crosses zero (optim/breakeven.h).
 *
 * Cost.  Each D is one simulation per envelope point; the search takes
 * 2 per form and about 5 more for each form whose D changes sign over the
 * range, so hundreds of simulations over a nine-point envelope.  It runs
 * at the screening fidelity (design.screen_*: 6 slices, a 2-revolution
 * window by default) against the rigid levels at the same fidelity, which
 * keeps it to a few minutes of CPU at the make-run budget; the words say
 * so, and the verdict's scatter is that of the screening window.  The
 * runs go through the study engine into DIR/forms/damping-envelope (apart
 * from the operating point's DIR/forms/damping, whose base hash differs;
 * a resumed run serves every stored point and asks for the same dampings
 * again).  The
 * assumed damping's difference is not used to narrow the brackets: it is
 * at the confirmation fidelity.
 */
#include "cli/optimise_staged.h"

#include "base/alloc.h"
#include "io/fileio.h"
#include "optim/breakeven.h"
#include "optim/design.h"
#include "optim/fidelity.h"
#include "signal/objective.h"
#include "optim/stage.h"
#include "studies/study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct env_damping {
  const gs_params *ps;        /* screening params with the chosen design   */
  const stage_result *res;    /* points and weights                         */
  study_setup s;
  double rigid[GS_MAX_ENVELOPE];
  int rigid_ok[GS_MAX_ENVELOPE];
  double rigid_objective;     /* dB                                          */
  int runs, served, failed;
} env_damping;

/* The verdict's aggregate of levels L over the points ok (weights of res). */
static double aggregate(const gs_params *p, const stage_result *res, const double *L,
                        const int *ok)
{
  double LL[GS_MAX_ENVELOPE], w[GS_MAX_ENVELOPE];
  int any = 0;
  for (int i = 0; i < res->npts; i++) {
    w[i] = ok[i] && isfinite(L[i]) && res->point[i].weight > 0.0 ? res->point[i].weight : 0.0;
    LL[i] = w[i] > 0.0 ? L[i] : 0.0;
    any |= w[i] > 0.0;
  }
  if (!any) return (double)NAN;
  objective_kind k = p->design.objective;
  if (k == OBJ_ROBUST) k = OBJ_ENERGY_MEAN;
  double f = (double)NAN;
  gs_error e;
  gs_error_clear(&e);
  if (obj_aggregate(k, p->design.kappa, res->npts, LL, w, &f, &e) != GS_OK) return (double)NAN;
  return f;
}

/* The requests of one batch: count (form, zeta) pairs x npts points, or
 * the rigid points (count 0).  Fills lev / ok (npts per pair). */
static gs_status env_batch(env_damping *c, int count, const int *item, const double *zeta,
                           double *lev, int *ok, gs_error *err)
{
  const int npts = c->res->npts, nreq = (count > 0 ? count : 1) * npts;
  gs_params *q = gs_malloc((size_t)nreq * sizeof *q);
  study_req *req = gs_calloc((size_t)nreq, sizeof *req);
  gs_status st = GS_OK;
  if (!q || !req) {
    st = GS_FAIL(err, GS_ENOMEM, "optimise: break-even damping: out of memory");
    goto cleanup;
  }
  for (int r = 0; r < nreq; r++) {
    const int pair = r / npts, i = r % npts;
    q[r] = *c->ps;
    q[r].operating.radial_load = c->res->point[i].load;
    q[r].operating.speed = c->res->point[i].speed;
    if (count > 0) {
      int fl, cp;
      ges_form_kind(item[pair], &fl, &cp);
      q[r].ring.flexure = fl;
      q[r].ges.coupling = cp;
      q[r].ges.damping_ratio = zeta[pair];
      q[r].ring.damping_ratio = zeta[pair];
      q[r].model.support = SUPPORT_GES;
    } else {
      q[r].model.support = SUPPORT_RIGID;
    }
    req[r].p = &q[r];
    req[r].support = (int)q[r].model.support;
  }
  st = study_evaluate(&c->s, study_hash(c->ps), "form spread damping", nreq, req, err);
  if (st != GS_OK) goto cleanup;
  for (int r = 0; r < nreq; r++) {
    c->runs++;
    c->served += req[r].served;
    c->failed += !(req[r].status == GS_OK && req[r].r.steady);
    ok[r] = req[r].status == GS_OK && req[r].r.steady && isfinite(req[r].r.level_dB);
    lev[r] = ok[r] ? req[r].r.level_dB : (double)NAN;
  }
  /* one line per batch (the ends, then each bisection step): the search
   * is long at the make-run budget, and its batches are few */
  fprintf(stderr, "gesopt optimise: break-even damping: %d runs done (%d from the store, %d not "
                  "steady)\n", c->runs, c->served, c->failed);
cleanup:
  gs_free(q);
  gs_free(req);
  return st;
}

/* breakeven_fn over the envelope objective. */
static gs_status env_eval(void *vctx, int count, const int *item, const double *zeta,
                          double *diff, gs_error *err)
{
  env_damping *c = vctx;
  const int npts = c->res->npts;
  double *lev = gs_malloc((size_t)(count * npts) * sizeof *lev);
  int *ok = gs_malloc((size_t)(count * npts) * sizeof *ok);
  gs_status st = GS_OK;
  if (!lev || !ok) {
    st = GS_FAIL(err, GS_ENOMEM, "optimise: break-even damping: out of memory");
    goto cleanup;
  }
  if ((st = env_batch(c, count, item, zeta, lev, ok, err)) != GS_OK) goto cleanup;
  for (int k = 0; k < count; k++) {
    /* a point steady on the rigid support but not on the GES leaves no
     * like-with-like objective: no D at this damping */
    int all = 1;
    for (int i = 0; i < npts; i++)
      if (c->rigid_ok[i] && c->res->point[i].weight > 0.0 && !ok[k * npts + i]) all = 0;
    int both[GS_MAX_ENVELOPE];
    for (int i = 0; i < npts; i++) both[i] = c->rigid_ok[i];
    diff[k] = all ? aggregate(c->ps, c->res, lev + k * npts, both) - c->rigid_objective
                  : (double)NAN;
  }
cleanup:
  gs_free(lev);
  gs_free(ok);
  return st;
}

gs_status optimise_envelope_damping(const optimise_ctx *x, const stage_run *run,
                                    stage_result *res, gs_error *err)
{
  const design_params *d = &x->p->design;
  res->damping_searched = 0;
  if (res->nforms <= 0 || res->npts <= 0) return GS_OK;
  gs_params *ps = gs_malloc(sizeof *ps);
  if (!ps) return GS_FAIL(err, GS_ENOMEM, "optimise: break-even damping: out of memory");
  design_apply(stage_screen_params(run), &res->best, ps);
  env_damping c;
  memset(&c, 0, sizeof c);
  c.ps = ps;
  c.res = res;
  char out[4200];
  snprintf(out, sizeof out, "%s/forms/damping-envelope", x->dir);
  gs_status st = fileio_mkdir_p(out, err);
  if (st != GS_OK) goto cleanup;
  c.s.point_fn = x->point_fn;
  c.s.point_ctx = x->point_ctx;
  c.s.out_dir = out;
  c.s.jobs = x->jobs > 0 ? x->jobs : 1;
  c.s.cancel = x->stop;
  c.s.progress = x->pg ? cli_study_progress_line : NULL;
  c.s.cb_ctx = x->pg;
  /* model keys change: under MPI each group's config goes to the worker
   * ranks with its items (par.h) */
  fprintf(stderr, "gesopt optimise: break-even support damping over the envelope: %d forms "
                  "over %.3g-%.3g at the screening fidelity (%s)\n", GES_FORM_COUNT, d->damping_low,
          d->damping_high, out);
  double none[1] = {0.0};
  if ((st = env_batch(&c, 0, NULL, none, c.rigid, c.rigid_ok, err)) != GS_OK) goto cleanup;
  c.rigid_objective = aggregate(ps, res, c.rigid, c.rigid_ok);
  breakeven be[STAGE_FORMS];
  st = breakeven_search(STAGE_FORMS, NULL, NULL, d->damping_low, d->damping_high,
                        d->damping_tolerance, env_eval, &c, be, NULL, err);
  if (st != GS_OK) goto cleanup;
  for (int f = 0; f < STAGE_FORMS; f++) res->form[f].damping = be[f];
  res->damping_low = d->damping_low;
  res->damping_high = d->damping_high;
  res->damping_tolerance = d->damping_tolerance;
  res->damping_assumed = x->p->ges.damping_ratio == x->p->ring.damping_ratio
                             ? x->p->ges.damping_ratio
                             : (double)NAN;
  res->damping_rigid_objective = c.rigid_objective;
  res->damping_scatter_dB = verdict_difference_scatter(d->level_scatter,
                                                       ps->steady.measure_revolutions);
  res->damping_runs = c.runs;
  res->damping_served = c.served;
  fidelity_describe(ps, res->damping_fidelity, sizeof res->damping_fidelity);
  res->damping_searched = 1;
  stage_forms_summary(res);
  if (x->log) {
    for (int f = 0; f < STAGE_FORMS; f++) {
      char w[600];
      breakeven_words(&res->form[f].damping, res->damping_scatter_dB, w, sizeof w);
      fprintf(x->log, "form spread damping %s/%s: %s\n", ring_flexure_name(res->form[f].flexure),
              ges_coupling_name(res->form[f].coupling), w);
    }
    fprintf(x->log, "form spread damping: %d runs (%d served from the store) at %s\n", c.runs,
            c.served, res->damping_fidelity);
  }
cleanup:
  gs_free(ps);
  return st;
}
