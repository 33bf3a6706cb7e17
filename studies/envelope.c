/*
 * envelope.c - the envelope map: the level on both supports over the
 * distinct loads x distinct speeds of the config's envelope (or of the
 * command line), the difference L_GES - L_rigid per point, envelope.csv.
 */
#include "studies/study_impl.h"
#include "base/alloc.h"
#include "base/units.h"
#include "io/config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Envelope                                                                 */
/* ------------------------------------------------------------------------ */

int study_envelope_points(const gs_params *base, double *load, double *speed, double *weight)
{
  if (base->envelope.count <= 0) {
    load[0] = base->operating.radial_load;
    speed[0] = base->operating.speed;
    weight[0] = 1.0;
    return 1;
  }
  for (int i = 0; i < base->envelope.count; i++) {
    load[i] = base->envelope.point[i].radial_load;
    speed[i] = base->envelope.point[i].speed;
    weight[i] = base->envelope.point[i].weight;
  }
  return base->envelope.count;
}

/* Sorted distinct values of v[0..n-1] into out (at most max); count. */
static int distinct(const double *v, int n, double *out, int max)
{
  double tmp[GS_MAX_ENVELOPE];
  memcpy(tmp, v, (size_t)n * sizeof *v);
  qsort(tmp, (size_t)n, sizeof *tmp, study_cmp_double);
  int m = 0;
  for (int i = 0; i < n && m < max; i++)
    if (m == 0 || tmp[i] != out[m - 1]) out[m++] = tmp[i];
  return m;
}

void study_envelope_destroy(study_envelope *e)
{
  if (!e) return;
  gs_free(e->req[0]);
  gs_free(e->req[1]);
  gs_free(e);
}

gs_status study_envelope_run(const gs_params *base, const double *loads, int nl,
                             const double *speeds, int ns, const study_setup *s,
                             study_envelope **out, gs_error *err)
{
  gs_status st = GS_OK;
  gs_params *pp = NULL;
  study_req *all = NULL;
  *out = NULL;
  study_envelope *e = gs_calloc(1, sizeof *e);
  if (!e) return gs_error_set(err, GS_ENOMEM, "envelope: out of memory");
  double L[GS_MAX_ENVELOPE], S[GS_MAX_ENVELOPE], W[GS_MAX_ENVELOPE];
  int np = study_envelope_points(base, L, S, W);
  if (nl > 0) {
    if (nl > STUDY_MAX_ENV_AXIS) {
      st = gs_error_set(err, GS_EINPUT, "envelope: more than %d loads", STUDY_MAX_ENV_AXIS);
      goto cleanup;
    }
    memcpy(e->load, loads, (size_t)nl * sizeof *loads);
    e->nl = nl;
  } else {
    e->nl = distinct(L, np, e->load, STUDY_MAX_ENV_AXIS);
  }
  if (ns > 0) {
    if (ns > STUDY_MAX_ENV_AXIS) {
      st = gs_error_set(err, GS_EINPUT, "envelope: more than %d speeds", STUDY_MAX_ENV_AXIS);
      goto cleanup;
    }
    memcpy(e->speed, speeds, (size_t)ns * sizeof *speeds);
    e->ns = ns;
  } else {
    e->ns = distinct(S, np, e->speed, STUDY_MAX_ENV_AXIS);
  }
  int n = e->nl * e->ns;
  pp = gs_malloc((size_t)n * sizeof *pp);
  all = gs_calloc((size_t)(2 * n), sizeof *all);
  e->req[0] = gs_calloc((size_t)n, sizeof *e->req[0]);
  e->req[1] = gs_calloc((size_t)n, sizeof *e->req[1]);
  if (!pp || !all || !e->req[0] || !e->req[1]) {
    st = gs_error_set(err, GS_ENOMEM, "envelope: out of memory");
    goto cleanup;
  }
  for (int il = 0; il < e->nl; il++)
    for (int is = 0; is < e->ns; is++) {
      int k = il * e->ns + is;
      pp[k] = *base;
      pp[k].operating.radial_load = e->load[il];
      pp[k].operating.speed = e->speed[is];
      all[2 * k].p = &pp[k];
      all[2 * k].support = SUPPORT_RIGID;
      all[2 * k + 1].p = &pp[k];
      all[2 * k + 1].support = SUPPORT_GES;
    }
  {
    gs_error e2;
    gs_error_clear(&e2);
    if (cfg_check(base, &e2) != GS_OK) {
      st = gs_error_set(err, GS_EINPUT, "envelope: %s", e2.msg);
      goto cleanup;
    }
  }
  st = study_evaluate(s, study_hash(base), "envelope", 2 * n, all, err);
  for (int k = 0; k < n; k++) {
    e->req[0][k] = all[2 * k];
    e->req[1][k] = all[2 * k + 1];
    e->req[0][k].p = NULL; /* pp is freed below */
    e->req[1][k].p = NULL;
  }
  if (st == GS_OK || st == GS_EINTR) {
    *out = e;
    e = NULL;
  }
cleanup:
  study_envelope_destroy(e);
  gs_free(pp);
  gs_free(all);
  return st;
}

gs_status study_envelope_write(const study_envelope *e, const char *dir, gs_error *err)
{
  char path[4096];
  fileio_atomic *fa = NULL;
  FILE *f = study_open_out(dir, "envelope.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("radial_load_N,speed_rpm,rigid_level_dB,ges_level_dB,difference_dB,"
        "rigid_housing_level_dB,ges_housing_level_dB,rigid_steady,ges_steady,reason,"
        "travel_stop_contact\n", f);
  for (int il = 0; il < e->nl; il++)
    for (int is = 0; is < e->ns; is++) {
      int k = il * e->ns + is;
      const study_req *r = &e->req[0][k], *g = &e->req[1][k];
      double lr = study_req_level(r), lg = study_req_level(g);
      fprintf(f, "%.10g,%.10g", e->load[il], e->speed[is] * GS_RPM_PER_RAD_S);
      study_csv_num(f, lr);
      study_csv_num(f, lg);
      study_csv_num(f, lg - lr);
      study_csv_num(f, study_req_housing(r));
      study_csv_num(f, study_req_housing(g));
      fprintf(f, ",%d,%d", isfinite(lr), isfinite(lg));
      char a[256], b[256], both[600];
      study_req_reason(r, a, sizeof a);
      study_req_reason(g, b, sizeof b);
      snprintf(both, sizeof both, "%s%s%s%s%s", a[0] ? "rigid: " : "", a, a[0] && b[0] ? "; " : "",
               b[0] ? "ges: " : "", b);
      study_csv_text(f, both);
      /* the GES run rests on its travel stop (simulate's warning), 0 or 1 */
      fprintf(f, ",%d\n", g->done && g->status == GS_OK && g->r.travel_stop_contact);
    }
  return study_close_out(fa, err);
}
