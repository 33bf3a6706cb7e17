/*
 * robust.c - the tolerance Monte Carlo: a Latin hypercube over (H, H',
 * alpha) around the nominal design, uniform (half-range) or normal (one
 * sigma) tolerances, each sample simulated over the envelope and scored by
 * the study objective; robust.csv, robust_stats.csv, robust.json.
 */
#include "studies/study_impl.h"
#include "base/alloc.h"
#include "base/units.h"
#include "io/config.h"
#include "signal/objective.h"
#include "optim/sample.h"

#include <gsl/gsl_cdf.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Tolerance study                                                          */
/* ------------------------------------------------------------------------ */

static opt_design quantised(const opt_design *d)
{
  opt_key k = design_key(d);
  return design_from_key(&k);
}

gs_status study_robust_designs(const opt_design *nominal, double tol_H, double tol_Hp,
                               double tol_alpha, study_dist dist, int n, uint64_t seed,
                               opt_design *design, double *u, gs_error *err)
{
  if (n < 1) return gs_error_set(err, GS_EINPUT, "robust: --samples must be >= 1");
  if (!(tol_H >= 0.0) || !(tol_Hp >= 0.0) || !(tol_alpha >= 0.0))
    return gs_error_set(err, GS_EINPUT, "robust: tolerances must be >= 0");
  double *uu = u ? u : gs_malloc((size_t)n * 3 * sizeof *uu);
  if (!uu) return gs_error_set(err, GS_ENOMEM, "robust: out of memory");
  gsl_rng *g = sample_rng((unsigned long)seed);
  gs_status st = g ? sample_lhs(g, n, 3, uu, err) : gs_error_set(err, GS_ENOMEM, "robust: out of memory");
  gsl_rng_free(g);
  if (st == GS_OK) {
    design[0] = quantised(nominal);
    const double tol[3] = {tol_H, tol_Hp, tol_alpha};
    for (int i = 0; i < n; i++) {
      double z[3];
      for (int j = 0; j < 3; j++) {
        double x = uu[i * 3 + j];
        z[j] = tol[j] * (dist == STUDY_UNIFORM ? 2.0 * x - 1.0 : gsl_cdf_ugaussian_Pinv(x));
      }
      opt_design d = *nominal;
      d.H += z[0];
      d.Hp += z[1];
      d.alpha += z[2];
      design[i + 1] = quantised(&d);
    }
  }
  if (!u) gs_free(uu);
  return st;
}

double study_objective(const gs_params *base, int npts, const double *level_ges,
                       const double *level_rigid, const double *weight)
{
  double L[GS_MAX_ENVELOPE];
  int rel = base->design.relative_to_rigid;
  for (int i = 0; i < npts; i++) {
    if (!(weight[i] > 0.0)) {
      L[i] = 0.0;
      continue;
    }
    double v = level_ges[i] - (rel ? level_rigid[i] : 0.0);
    if (!isfinite(v)) return (double)NAN;
    L[i] = v;
  }
  double out = (double)NAN;
  gs_error e;
  gs_error_clear(&e);
  if (obj_aggregate(base->design.objective, base->design.kappa, npts, L, weight, &out, &e) != GS_OK)
    return (double)NAN;
  return out;
}

gs_status study_design_objective(void *ctx, int count, const opt_design *d, double *J, int *ok,
                                 gs_error *err)
{
  study_design_ctx *c = ctx;
  const gs_params *base = c->base;
  double L[GS_MAX_ENVELOPE], S[GS_MAX_ENVELOPE], W[GS_MAX_ENVELOPE];
  int np = study_envelope_points(base, L, S, W);
  gs_status st = GS_OK;
  gs_params *pp = gs_malloc((size_t)(count * np) * sizeof *pp);
  study_req *req = gs_calloc((size_t)(count * np), sizeof *req);
  int *valid = gs_calloc((size_t)count, sizeof *valid);
  double *lev = gs_malloc((size_t)np * sizeof *lev);
  if (!pp || !req || !valid || !lev) {
    st = gs_error_set(err, GS_ENOMEM, "sensitivity: out of memory");
    goto cleanup;
  }
  int nreq = 0;
  for (int i = 0; i < count; i++) {
    gs_params q;
    opt_design dq = quantised(&d[i]);
    design_apply(base, &dq, &q);
    gs_error e;
    gs_error_clear(&e);
    valid[i] = cfg_check(&q, &e) == GS_OK;
    if (!valid[i]) continue;
    for (int k = 0; k < np; k++) {
      pp[nreq] = q;
      pp[nreq].operating.radial_load = L[k];
      pp[nreq].operating.speed = S[k];
      req[nreq].p = &pp[nreq];
      req[nreq].support = SUPPORT_GES;
      nreq++;
    }
  }
  st = study_evaluate(c->setup, study_hash(base), "sensitivity", nreq, req, err);
  if (st != GS_OK) goto cleanup;
  int k0 = 0;
  for (int i = 0; i < count; i++) {
    J[i] = (double)NAN;
    ok[i] = 0;
    if (!valid[i]) continue;
    for (int k = 0; k < np; k++) lev[k] = study_req_level(&req[k0 + k]);
    k0 += np;
    J[i] = study_objective(base, np, lev, c->rigid, W);
    ok[i] = isfinite(J[i]);
  }
  c->evaluations += count;
cleanup:
  gs_free(pp);
  gs_free(req);
  gs_free(valid);
  gs_free(lev);
  return st;
}

void study_robust_destroy(study_robust *r)
{
  if (!r) return;
  gs_free(r->design);
  gs_free(r->u);
  gs_free(r->level);
  gs_free(r->objective);
  gs_free(r->pt_stats);
  gs_free(r);
}

/* The requests of a robust study into pp / req: the rigid reference first
 * (requests 0..npts-1), then every design x point; first[i] is design i's
 * first request, -1 for a sample whose geometry fails cfg_check (left
 * unevaluated, NaN).  Returns the number of requests. */
static int robust_requests(const gs_params *base, const study_robust *r, gs_params *pp,
                           study_req *req, int *first)
{
  const int nd = r->nsamples + 1, np = r->npts;
  int nreq = 0;
  for (int k = 0; k < np; k++) {
    pp[nreq] = *base;
    pp[nreq].operating.radial_load = r->load[k];
    pp[nreq].operating.speed = r->speed[k];
    req[nreq].p = &pp[nreq];
    req[nreq].support = SUPPORT_RIGID;
    nreq++;
  }
  for (int i = 0; i < nd; i++) {
    gs_params q;
    design_apply(base, &r->design[i], &q);
    gs_error e;
    gs_error_clear(&e);
    first[i] = -1;
    if (cfg_check(&q, &e) != GS_OK) continue;
    first[i] = nreq;
    for (int k = 0; k < np; k++) {
      pp[nreq] = q;
      pp[nreq].operating.radial_load = r->load[k];
      pp[nreq].operating.speed = r->speed[k];
      req[nreq].p = &pp[nreq];
      req[nreq].support = SUPPORT_GES;
      nreq++;
    }
  }
  return nreq;
}

/* The evaluated requests into r: the rigid levels, each design's levels and
 * objective, the failed count and the statistics over the samples (col is
 * workspace of nsamples). */
static void robust_collect(const gs_params *base, study_robust *r, const study_req *req,
                           const int *first, double *col)
{
  const int nsamples = r->nsamples, nd = nsamples + 1, np = r->npts;
  for (int k = 0; k < np; k++) r->rigid[k] = study_req_level(&req[k]);
  for (int i = 0; i < nd; i++) {
    for (int k = 0; k < np; k++)
      r->level[i * np + k] = first[i] >= 0 ? study_req_level(&req[first[i] + k]) : (double)NAN;
    r->objective[i] = study_objective(base, np, &r->level[i * np], r->rigid, r->weight);
  }
  r->failed = 0;
  for (int i = 1; i < nd; i++)
    if (!isfinite(r->objective[i])) r->failed++;
  study_stats_of(r->objective + 1, nsamples, &r->obj_stats);
  for (int k = 0; k < np; k++) {
    for (int i = 0; i < nsamples; i++) col[i] = r->level[(i + 1) * np + k];
    study_stats_of(col, nsamples, &r->pt_stats[k]);
  }
}

gs_status study_robust_run(const gs_params *base, int nsamples, uint64_t seed, study_dist dist,
                           const study_setup *s, study_robust **out, gs_error *err)
{
  gs_status st = GS_OK;
  gs_params *pp = NULL;
  study_req *req = NULL;
  double *col = NULL;
  int *first = NULL; /* design -> its first request, -1 when invalid */
  *out = NULL;
  if (nsamples < 1 || nsamples > 4096)
    return gs_error_set(err, GS_EINPUT, "robust: --samples must be in 1..4096, found %d", nsamples);
  study_robust *r = gs_calloc(1, sizeof *r);
  if (!r) return gs_error_set(err, GS_ENOMEM, "robust: out of memory");
  r->nsamples = nsamples;
  r->seed = seed;
  r->dist = dist;
  r->npts = study_envelope_points(base, r->load, r->speed, r->weight);
  int nd = nsamples + 1, np = r->npts;
  r->design = gs_malloc((size_t)nd * sizeof *r->design);
  r->u = gs_malloc((size_t)nsamples * 3 * sizeof *r->u);
  r->level = gs_malloc((size_t)(nd * np) * sizeof *r->level);
  r->objective = gs_malloc((size_t)nd * sizeof *r->objective);
  r->pt_stats = gs_calloc((size_t)np, sizeof *r->pt_stats);
  pp = gs_malloc((size_t)(nd * np + np) * sizeof *pp);
  req = gs_calloc((size_t)(nd * np + np), sizeof *req);
  col = gs_malloc((size_t)nd * sizeof *col);
  first = gs_malloc((size_t)nd * sizeof *first);
  if (!r->design || !r->u || !r->level || !r->objective || !r->pt_stats || !pp || !req || !col ||
      !first) {
    st = gs_error_set(err, GS_ENOMEM, "robust: out of memory");
    goto cleanup;
  }
  opt_design nom = {base->ges.arc_count, base->ges.beam_thickness, base->ges.groove_gap,
                    base->ges.transition_angle};
  st = study_robust_designs(&nom, base->design.tol_H, base->design.tol_Hp, base->design.tol_alpha,
                            dist, nsamples, seed, r->design, r->u, err);
  if (st != GS_OK) goto cleanup;

  int nreq = robust_requests(base, r, pp, req, first);
  st = study_evaluate(s, study_hash(base), "robust", nreq, req, err);
  robust_collect(base, r, req, first, col);
  if (st == GS_OK || st == GS_EINTR) {
    *out = r;
    r = NULL;
  }
cleanup:
  study_robust_destroy(r);
  gs_free(pp);
  gs_free(req);
  gs_free(col);
  gs_free(first);
  return st;
}

static void stats_row(FILE *f, const char *name, const study_stats *s)
{
  fprintf(f, "%s,%d", name, s->count);
  study_csv_num(f, s->mean);
  study_csv_num(f, s->std);
  study_csv_num(f, s->min);
  study_csv_num(f, s->max);
  study_csv_num(f, s->p05);
  study_csv_num(f, s->p50);
  study_csv_num(f, s->p95);
  fputc('\n', f);
}

gs_status study_robust_write(const study_robust *r, const char *dir, gs_error *err)
{
  char path[4096];
  fileio_atomic *fa = NULL;
  FILE *f = study_open_out(dir, "robust.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("sample,n,H_mm,Hp_mm,alpha_deg,objective_dB", f);
  for (int k = 0; k < r->npts; k++) fprintf(f, ",L%d_dB", k);
  fputc('\n', f);
  for (int i = 0; i <= r->nsamples; i++) {
    const opt_design *d = &r->design[i];
    fprintf(f, "%d,%d,%.4f,%.4f,%.4f", i, d->n, d->H * 1e3, d->Hp * 1e3, d->alpha * 180.0 / GS_PI);
    study_csv_num(f, r->objective[i]);
    for (int k = 0; k < r->npts; k++) study_csv_num(f, r->level[i * r->npts + k]);
    fputc('\n', f);
  }
  gs_status st = study_close_out(fa, err);
  if (st != GS_OK) return st;
  f = study_open_out(dir, "robust_stats.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("quantity,count,mean_dB,std_dB,min_dB,max_dB,p05_dB,p50_dB,p95_dB\n", f);
  stats_row(f, "objective", &r->obj_stats);
  for (int k = 0; k < r->npts; k++) {
    char name[128];
    snprintf(name, sizeof name, "L%d (%.0f N; %.0f rpm)", k, r->load[k], r->speed[k] * GS_RPM_PER_RAD_S);
    stats_row(f, name, &r->pt_stats[k]);
  }
  st = study_close_out(fa, err);
  if (st != GS_OK) return st;
  json_t *j = json_object();
  json_object_set_new(j, "study", json_string("robust"));
  json_object_set_new(j, "samples", json_integer(r->nsamples));
  json_object_set_new(j, "seed", json_integer((json_int_t)r->seed));
  json_object_set_new(j, "distribution", json_string(r->dist == STUDY_UNIFORM ? "uniform" : "normal"));
  json_object_set_new(j, "tolerance_meaning",
                      json_string(r->dist == STUDY_UNIFORM ? "half-range of a uniform distribution"
                                                           : "one standard deviation of a normal distribution"));
  json_object_set_new(j, "sampling", json_string("Latin hypercube over (H, H', alpha), xoshiro256** seeded by splitmix64"));
  json_object_set_new(j, "failed_samples", json_integer(r->failed));
  json_object_set_new(j, "nominal_objective_dB", study_json_num(r->objective[0]));
  json_object_set_new(j, "objective_mean_dB", study_json_num(r->obj_stats.mean));
  json_object_set_new(j, "objective_std_dB", study_json_num(r->obj_stats.std));
  return study_write_json(j, dir, "robust.json", err);
}
