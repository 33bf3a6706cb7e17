/*
 * sensitivity.c - ranking of the four design variables: Morris (1991)
 * elementary effects, mu* = mean |EE| (Campolongo, Cariboni & Saltelli
 * 2007), sigma = sample std of EE; or central finite differences around a
 * design; sensitivity.csv.
 */
#include "studies/study_impl.h"
#include "base/alloc.h"
#include "base/units.h"
#include "optim/sample.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Sensitivity                                                              */
/* ------------------------------------------------------------------------ */

static const char *const var_names[OPT_NVAR] = {"n", "H", "H'", "alpha"};

static void rank_effects(study_sens *s)
{
  for (int i = 0; i < OPT_NVAR; i++) s->rank[i] = i;
  for (int i = 1; i < OPT_NVAR; i++) /* insertion sort, stable, NaN last */
    for (int j = i; j > 0; j--) {
      double a = s->effect[s->rank[j - 1]], b = s->effect[s->rank[j]];
      double va = isfinite(a) ? a : -1.0, vb = isfinite(b) ? b : -1.0;
      if (vb > va) {
        int t = s->rank[j];
        s->rank[j] = s->rank[j - 1];
        s->rank[j - 1] = t;
      } else {
        break;
      }
    }
}

/* Design at unit coordinates x (n rounded); xa receives the actual units. */
static opt_design unit_design(const double lo[OPT_NVAR], const double hi[OPT_NVAR],
                              const double x[OPT_NVAR], double xa[OPT_NVAR])
{
  opt_design d;
  for (int i = 0; i < OPT_NVAR; i++) {
    double w = hi[i] - lo[i];
    double v = lo[i] + x[i] * w;
    if (i == OPT_N) v = (double)lround(v);
    xa[i] = w > 0.0 ? (v - lo[i]) / w : 0.0;
    design_set(&d, i, v);
  }
  return d;
}

/* r Morris trajectories of K + 1 designs each on a grid of p levels into d
 * (their unit coordinates, n rounded, into ua, K per design): a random
 * start, then one variable at a time (random order) moved by +-delta;
 * moved[j] is the variable design j moved, -1 at a trajectory's start. */
static void morris_trajectories(const double lo[OPT_NVAR], const double hi[OPT_NVAR], int r, int p,
                                double delta, gsl_rng *rng, opt_design *d, double *ua, int *moved)
{
  const int K = OPT_NVAR;
  for (int t = 0; t < r; t++) {
    double x[OPT_NVAR];
    for (int i = 0; i < K; i++) x[i] = (double)(int)gsl_rng_uniform_int(rng, (unsigned long)p) / (double)(p - 1);
    int order[OPT_NVAR];
    for (int i = 0; i < K; i++) order[i] = i;
    for (int i = K - 1; i > 0; i--) {
      int k = (int)gsl_rng_uniform_int(rng, (unsigned long)(i + 1));
      int tmp = order[i];
      order[i] = order[k];
      order[k] = tmp;
    }
    int b = t * (K + 1);
    d[b] = unit_design(lo, hi, x, &ua[b * K]);
    moved[b] = -1;
    for (int s = 0; s < K; s++) {
      int v = order[s];
      x[v] += x[v] + delta <= 1.0 + 1e-12 ? delta : -delta;
      d[b + s + 1] = unit_design(lo, hi, x, &ua[(b + s + 1) * K]);
      moved[b + s + 1] = v;
    }
  }
}

/* Each variable's elementary effects from the trajectories' objectives J
 * (ok where evaluated) into out: mu, mu* (effect), sigma, the count used
 * and the step; ee is workspace of r. */
static void morris_effects(int r, double delta, const double *ua, const int *moved, const double *J,
                           const int *ok, double *ee, study_sens *out)
{
  const int K = OPT_NVAR;
  for (int i = 0; i < K; i++) {
    double sum = 0.0, sabs = 0.0;
    int c = 0;
    for (int t = 0; t < r; t++)
      for (int s = 1; s <= K; s++) {
        int j = t * (K + 1) + s;
        if (moved[j] != i || !ok[j] || !ok[j - 1]) continue;
        double du = ua[j * K + i] - ua[(j - 1) * K + i];
        if (fabs(du) < 1e-12) continue;
        double e = (J[j] - J[j - 1]) / du;
        ee[c++] = e;
        sum += e;
        sabs += fabs(e);
      }
    out->used[i] = c;
    out->step[i] = delta;
    if (c == 0) {
      out->effect[i] = out->mu[i] = out->sigma[i] = (double)NAN;
      continue;
    }
    out->mu[i] = sum / c;
    out->effect[i] = sabs / c;
    double ss = 0.0;
    for (int k = 0; k < c; k++) ss += (ee[k] - out->mu[i]) * (ee[k] - out->mu[i]);
    out->sigma[i] = c > 1 ? sqrt(ss / (c - 1)) : 0.0;
  }
}

gs_status study_morris(const double lo[OPT_NVAR], const double hi[OPT_NVAR], int r, int p,
                       uint64_t seed, study_design_fn fn, void *ctx, study_sens *out,
                       gs_error *err)
{
  if (r < 1 || p < 2 || p % 2 != 0)
    return gs_error_set(err, GS_EINPUT, "morris: need r >= 1 trajectories and an even p >= 2 levels");
  const int K = OPT_NVAR, m = r * (K + 1);
  gs_status st = GS_OK;
  gsl_rng *rng = NULL;
  opt_design *d = gs_malloc((size_t)m * sizeof *d);
  double *ua = gs_malloc((size_t)m * (size_t)K * sizeof *ua);
  int *moved = gs_malloc((size_t)m * sizeof *moved);
  double *J = gs_malloc((size_t)m * sizeof *J);
  int *ok = gs_malloc((size_t)m * sizeof *ok);
  double *ee = gs_malloc((size_t)r * (size_t)K * sizeof *ee);
  if (!d || !ua || !moved || !J || !ok || !ee) {
    st = gs_error_set(err, GS_ENOMEM, "morris: out of memory");
    goto cleanup;
  }
  memset(out, 0, sizeof *out);
  out->method = STUDY_MORRIS;
  const double delta = (double)p / (2.0 * (double)(p - 1));
  rng = sample_rng((unsigned long)seed);
  if (!rng) {
    st = gs_error_set(err, GS_ENOMEM, "morris: out of memory");
    goto cleanup;
  }
  morris_trajectories(lo, hi, r, p, delta, rng, d, ua, moved);
  st = fn(ctx, m, d, J, ok, err);
  if (st != GS_OK) goto cleanup;
  out->evaluations = m;
  morris_effects(r, delta, ua, moved, J, ok, ee, out);
  rank_effects(out);
cleanup:
  gsl_rng_free(rng);
  gs_free(d);
  gs_free(ua);
  gs_free(moved);
  gs_free(J);
  gs_free(ok);
  gs_free(ee);
  return st;
}

void study_fd_default_steps(double h[OPT_NVAR])
{
  h[OPT_N] = 2.0;
  h[OPT_H] = 0.05e-3;
  h[OPT_HP] = 0.2e-3;
  h[OPT_ALPHA] = 0.5 * GS_PI / 180.0;
}

gs_status study_fd(const opt_design *center, const double h[OPT_NVAR], study_design_fn fn,
                   void *ctx, study_sens *out, gs_error *err)
{
  opt_design d[2 * OPT_NVAR + 1];
  double J[2 * OPT_NVAR + 1];
  int ok[2 * OPT_NVAR + 1];
  memset(out, 0, sizeof *out);
  out->method = STUDY_FD;
  d[0] = *center;
  for (int i = 0; i < OPT_NVAR; i++) {
    double x = design_get(center, i);
    d[1 + 2 * i] = *center;
    d[2 + 2 * i] = *center;
    design_set(&d[1 + 2 * i], i, x + h[i]);
    design_set(&d[2 + 2 * i], i, x - h[i]);
  }
  gs_status st = fn(ctx, 2 * OPT_NVAR + 1, d, J, ok, err);
  if (st != GS_OK) return st;
  out->evaluations = 2 * OPT_NVAR + 1;
  for (int i = 0; i < OPT_NVAR; i++) {
    int p = 1 + 2 * i, m = 2 + 2 * i;
    out->step[i] = h[i];
    out->sigma[i] = (double)NAN;
    if (ok[p] && ok[m]) {
      out->mu[i] = 0.5 * (J[p] - J[m]);
      out->used[i] = 2;
    } else if (ok[0] && (ok[p] || ok[m])) {
      out->mu[i] = ok[p] ? J[p] - J[0] : J[0] - J[m];
      out->used[i] = 1;
    } else {
      out->mu[i] = (double)NAN;
      out->used[i] = 0;
    }
    out->effect[i] = fabs(out->mu[i]);
  }
  rank_effects(out);
  return GS_OK;
}

gs_status study_sens_write(const study_sens *s, const char *dir, gs_error *err)
{
  char path[4096];
  fileio_atomic *fa = NULL;
  FILE *f = study_open_out(dir, "sensitivity.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("variable,step,effect_dB,mu_dB,sigma_dB,used,rank,method\n", f);
  int rank_of[OPT_NVAR];
  for (int k = 0; k < OPT_NVAR; k++) rank_of[s->rank[k]] = k + 1;
  for (int i = 0; i < OPT_NVAR; i++) {
    double step = s->step[i];
    const char *unit = "";
    if (s->method == STUDY_FD) {
      if (i == OPT_H || i == OPT_HP) {
        step *= 1e3;
        unit = " mm";
      } else if (i == OPT_ALPHA) {
        step *= 180.0 / GS_PI;
        unit = " deg";
      } else {
        unit = " arcs";
      }
    } else {
      unit = " of range";
    }
    fprintf(f, "%s,%.6g%s", var_names[i], step, unit);
    study_csv_num(f, s->effect[i]);
    study_csv_num(f, s->mu[i]);
    study_csv_num(f, s->sigma[i]);
    fprintf(f, ",%d,%d,%s\n", s->used[i], rank_of[i], s->method == STUDY_FD ? "fd" : "morris");
  }
  return study_close_out(fa, err);
}
