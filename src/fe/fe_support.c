/*
 * fe_support.c - the FE-reduced support, built once per design and kept
 * in a small process-wide cache (fe_support.h).
 */
#include "fe/fe_support.h"
#include "base/alloc.h"
#include "base/util.h"
#include "fe/fe.h"
#include "fe/fe_ges.h"

#include <string.h>

typedef struct entry {
  fe_ges_layout L;   /* the key (with K, f_cut, ni_max); zeroed before
                        init, padding too                                  */
  int K, ni_max, used;
  double f_cut;
  unsigned long stamp;
  fe_support S;      /* its own copy (cached = 0, build_s of the build)    */
} entry;

static entry cache[FE_SUPPORT_CACHE];
static unsigned long clock_;
static long n_builds, n_hits;

void fe_support_free(fe_support *s)
{
  if (!s) return;
  gs_free(s->Kd);
  gs_free(s->lam);
  gs_free(s->Mib);
  gs_free(s->S);
  s->Kd = s->Kring = s->M = s->lam = s->Mib = s->S = NULL;
}

double fe_support_stress(const fe_support *s, const double *xb, const double *q)
{
  const int d = s->d, nc = d + s->ni;
  double vmax = 0.0;
  for (int i = 0; i < s->np; i++) {
    double sg[3];
    for (int r = 0; r < 3; r++) {
      const double *row = s->S + ((size_t)i * 3 + (size_t)r) * (size_t)nc;
      double v = 0.0;
      for (int c = 0; c < d; c++) v += row[c] * xb[c];
      if (q)
        for (int c = 0; c < s->ni; c++) v += row[d + c] * q[c];
      sg[r] = v;
    }
    const double vm = fe_von_mises(sg);
    if (vm > vmax) vmax = vm;
  }
  return vmax;
}

void fe_support_counters(long *builds, long *hits)
{
  long b, h;
#pragma omp critical(fe_support)
  {
    b = n_builds;
    h = n_hits;
  }
  *builds = b;
  *hits = h;
}

/* A deep copy of a (out's arrays allocated here). */
static gs_status copy(const fe_support *a, fe_support *out, gs_error *err)
{
  const size_t dd = (size_t)a->d * (size_t)a->d, ni = (size_t)a->ni;
  const size_t ns = (size_t)a->np * 3 * ((size_t)a->d + ni);
  *out = *a;
  out->Kd = gs_malloc(3 * dd * sizeof *out->Kd);
  out->lam = ni ? gs_malloc(ni * sizeof *out->lam) : NULL;
  out->Mib = ni ? gs_malloc(ni * (size_t)a->d * sizeof *out->Mib) : NULL;
  out->S = ns ? gs_malloc(ns * sizeof *out->S) : NULL;
  if (!out->Kd || (ni && (!out->lam || !out->Mib)) || (ns && !out->S)) {
    fe_support_free(out);
    return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the reduced support");
  }
  out->Kring = out->Kd + dd;
  out->M = out->Kd + 2 * dd;
  memcpy(out->Kd, a->Kd, 3 * dd * sizeof *out->Kd);
  if (ni) {
    memcpy(out->lam, a->lam, ni * sizeof *out->lam);
    memcpy(out->Mib, a->Mib, ni * (size_t)a->d * sizeof *out->Mib);
  }
  if (ns) memcpy(out->S, a->S, ns * sizeof *out->S);
  return GS_OK;
}

static gs_status build(const fe_ges_layout *L, int K, double f_cut, int ni_max, fe_support *S,
                       gs_error *err)
{
  const double t0 = gs_monotonic_s();
  const int d = 2 + 2 * (K - 1);
  const size_t dd = (size_t)d * (size_t)d;
  memset(S, 0, sizeof *S);
  S->Kd = gs_malloc(3 * dd * sizeof *S->Kd);
  if (!S->Kd) return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the reduced support");
  S->Kring = S->Kd + dd;
  S->M = S->Kd + 2 * dd;
  fe_ges_matrices mx = {S->Kd, S->Kring, S->M, f_cut, ni_max, 0, 0, NULL, NULL,
                        FE_SUPPORT_HOT, 0, NULL, NULL};
  fe_ges_reduced rd;
  gs_status st = fe_ges_reduce(L, 1, K, 1, NULL, &rd, &mx, 1, err);
  if (st != GS_OK) {
    fe_support_free(S);
    return st;
  }
  gs_free(mx.hot_e);
  S->np = mx.np;
  S->S = mx.S;
  S->K = K;
  S->d = d;
  S->ni = mx.ni;
  S->capped = mx.capped;
  S->f_cut = f_cut;
  S->lam = mx.lam;
  S->Mib = mx.Mib;
  S->k_radial = rd.k_radial;
  S->interface_Hz = rd.interface_Hz;
  S->build_s = gs_monotonic_s() - t0;
  return GS_OK;
}

gs_status fe_support_get(const gs_params *p, int K, double f_cut, int ni_max, fe_support *out,
                         gs_error *err)
{
  memset(out, 0, sizeof *out);
  fe_ges_layout L;
  memset(&L, 0, sizeof L);
  gs_status st = fe_ges_layout_init(p, &L, err);
  if (st != GS_OK) return st;
  if (K < 1 || K > GS_MAX_MODES)
    return GS_FAIL(err, GS_EINPUT, "fe: reduced support with K = %d outside 1..%d", K, GS_MAX_MODES);
  if (!(f_cut >= 0.0)) f_cut = 0.0;
  if (ni_max < 0) ni_max = 0;
#pragma omp critical(fe_support)
  {
    entry *hit = NULL, *old = &cache[0];
    for (int i = 0; i < FE_SUPPORT_CACHE; i++) {
      entry *e = &cache[i];
      if (e->used && e->K == K && e->f_cut == f_cut && e->ni_max == ni_max &&
          memcmp(&e->L, &L, sizeof L) == 0) {
        hit = e;
        break;
      }
      if (!e->used || (old->used && e->stamp < old->stamp)) old = e;
    }
    int fresh = 0;
    if (hit) {
      n_hits++;
    } else {
      fe_support S;
      if ((st = build(&L, K, f_cut, ni_max, &S, err)) == GS_OK) {
        n_builds++;
        fe_support_free(&old->S);
        old->S = S;
        old->L = L;
        old->K = K;
        old->f_cut = f_cut;
        old->ni_max = ni_max;
        old->used = 1;
        hit = old;
        fresh = 1;
      }
    }
    if (hit) {
      hit->stamp = ++clock_;
      st = copy(&hit->S, out, err);
      if (st == GS_OK && !fresh) {
        out->cached = 1;
        out->build_s = 0.0;
      }
    }
  }
  return st;
}
