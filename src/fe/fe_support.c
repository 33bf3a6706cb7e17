/*
 * fe_support.c - the FE-reduced support, built once per design and kept
 * in a small process-wide cache (fe_support.h).
 */
#include "fe/fe_support.h"
#include "base/alloc.h"
#include "base/util.h"
#include "fe/fe.h"
#include "fe/fe_ges.h"
#include "physics/params.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The key of a reduction, in the process cache and on disk: the model
 * revision, K, the cap, the hot-spot count, the cutoff and the layout's
 * bytes. */
typedef struct disk_key {
  int32_t revision, K, ni_max, hot;
  double f_cut;
  fe_ges_layout L;
} disk_key;

/* A cached reduction, under the same key as its copy on disk. */
typedef struct entry {
  disk_key key;      /* zeroed before it is filled: padding too            */
  int used;
  unsigned long stamp;
  fe_support S;      /* its own copy (cached = 0, build_s of the build)    */
} entry;

static entry cache[FE_SUPPORT_CACHE];
static unsigned long clock_;

static long n_builds, n_hits, n_loads;
static char disk_dir[4096]; /* "" : no copy on disk */

void fe_support_clear(void)
{
#pragma omp critical(fe_support)
  {
    for (int i = 0; i < FE_SUPPORT_CACHE; i++) {
      fe_support_free(&cache[i].S);
      memset(&cache[i], 0, sizeof cache[i]);
    }
  }
}

void fe_support_set_dir(const char *dir)
{
#pragma omp critical(fe_support)
  {
    disk_dir[0] = '\0';
    if (dir && dir[0] && strlen(dir) + 16 < sizeof disk_dir)
      snprintf(disk_dir, sizeof disk_dir, "%s/%s", dir, FE_SUPPORT_DIR);
  }
}

/* --- the copy on disk: DIR/fe-cache/fe-HASH.bin ------------------------- *
 * magic, the key (model revision, the layout's bytes, K, the cap, the
 * cutoff, the hot-spot count), then d, ni, np, capped, k_radial,
 * interface_Hz and the arrays as raw doubles: read back, the same doubles.
 * A file whose key differs (a hash collision, another revision) or that is
 * short is a miss; a write goes to a temporary file renamed into place
 * (two ranks writing the same design leave one whole file).  Errors are
 * misses: the copy is a cache, the build its fallback. */
/* '2': the interface frequency of a build with an interior is the one-mode
 * solve's (fe_ges_reduce), as in a build without */
static const char disk_magic[8] = {'G', 'S', 'F', 'E', 'S', 'U', 'P', '2'};

static void key_of(const fe_ges_layout *L, int K, double f_cut, int ni_max, disk_key *k)
{
  memset(k, 0, sizeof *k);
  k->revision = GS_MODEL_REVISION;
  k->K = K;
  k->ni_max = ni_max;
  k->hot = FE_SUPPORT_HOT;
  k->f_cut = f_cut;
  k->L = *L;
}

static void disk_path(const disk_key *k, char *path, size_t n)
{
  const unsigned long long h = gs_fnv1a(14695981039346656037ULL, k, sizeof *k);
  snprintf(path, n, "%s/fe-%016llx.bin", disk_dir, h);
}

/* S's arrays for its d, ni and np (Kring and M inside Kd's block);
 * 0 when out of memory (S's arrays freed). */
static int alloc_arrays(fe_support *S)
{
  const size_t dd = (size_t)S->d * (size_t)S->d, ni = (size_t)S->ni;
  const size_t ns = (size_t)S->np * 3 * ((size_t)S->d + ni);
  S->Kd = gs_malloc(3 * dd * sizeof *S->Kd);
  S->lam = ni ? gs_malloc(ni * sizeof *S->lam) : NULL;
  S->Mib = ni ? gs_malloc(ni * (size_t)S->d * sizeof *S->Mib) : NULL;
  S->S = ns ? gs_malloc(ns * sizeof *S->S) : NULL;
  if (!S->Kd || (ni && (!S->lam || !S->Mib)) || (ns && !S->S)) {
    fe_support_free(S);
    return 0;
  }
  S->Kring = S->Kd + dd;
  S->M = S->Kd + 2 * dd;
  return 1;
}

/* 1: read; 0: a miss (no file, another key, short or damaged: the build
 * follows); -1: out of memory for the arrays (an error, as in the build). */
static int disk_load(const disk_key *k, fe_support *S)
{
  if (!disk_dir[0]) return 0;
  char path[4200];
  disk_path(k, path, sizeof path);
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  char magic[8];
  disk_key fk;
  int32_t hdr[4];
  double val[3];
  int ok = fread(magic, 1, 8, f) == 8 && memcmp(magic, disk_magic, 8) == 0 &&
           fread(&fk, sizeof fk, 1, f) == 1 && memcmp(&fk, k, sizeof fk) == 0 &&
           fread(hdr, sizeof hdr, 1, f) == 1 && fread(val, sizeof val, 1, f) == 1;
  memset(S, 0, sizeof *S);
  if (ok) {
    S->K = k->K;
    S->d = hdr[0];
    S->ni = hdr[1];
    S->np = hdr[2];
    S->capped = hdr[3];
    S->k_radial = val[0];
    S->interface_Hz = val[1];
    S->f_cut = val[2];
    ok = S->d == 2 + 2 * (k->K - 1) && S->ni >= 0 && S->ni <= k->ni_max && S->np >= 0 &&
         S->np <= FE_SUPPORT_HOT;
  }
  if (ok) {
    const size_t dd = (size_t)S->d * (size_t)S->d, ni = (size_t)S->ni;
    const size_t ns = (size_t)S->np * 3 * ((size_t)S->d + ni);
    if (!alloc_arrays(S)) {
      fclose(f);
      return -1;
    }
    ok = fread(S->Kd, sizeof *S->Kd, 3 * dd, f) == 3 * dd &&
         (!ni || (fread(S->lam, sizeof *S->lam, ni, f) == ni &&
                  fread(S->Mib, sizeof *S->Mib, ni * (size_t)S->d, f) == ni * (size_t)S->d)) &&
         (!ns || fread(S->S, sizeof *S->S, ns, f) == ns) && fgetc(f) == EOF;
  }
  fclose(f);
  if (!ok) fe_support_free(S);
  return ok;
}

static void disk_store(const disk_key *k, const fe_support *S)
{
  if (!disk_dir[0]) return;
  (void)mkdir(disk_dir, 0777);
  char path[4200], tmp[4300];
  disk_path(k, path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.XXXXXX", path);
  const int fd = mkstemp(tmp);
  if (fd < 0) return;
  (void)fchmod(fd, 0644); /* as the run's other files */
  FILE *f = fdopen(fd, "wb");
  if (!f) {
    close(fd);
    unlink(tmp);
    return;
  }
  const size_t dd = (size_t)S->d * (size_t)S->d, ni = (size_t)S->ni;
  const size_t ns = (size_t)S->np * 3 * ((size_t)S->d + ni);
  const int32_t hdr[4] = {S->d, S->ni, S->np, S->capped};
  const double val[3] = {S->k_radial, S->interface_Hz, S->f_cut};
  int ok = fwrite(disk_magic, 1, 8, f) == 8 && fwrite(k, sizeof *k, 1, f) == 1 &&
           fwrite(hdr, sizeof hdr, 1, f) == 1 && fwrite(val, sizeof val, 1, f) == 1 &&
           fwrite(S->Kd, sizeof *S->Kd, 3 * dd, f) == 3 * dd &&
           (!ni || (fwrite(S->lam, sizeof *S->lam, ni, f) == ni &&
                    fwrite(S->Mib, sizeof *S->Mib, ni * (size_t)S->d, f) == ni * (size_t)S->d)) &&
           (!ns || fwrite(S->S, sizeof *S->S, ns, f) == ns);
  ok = fflush(f) == 0 && ok;
  ok = fclose(f) == 0 && ok;
  if (!ok || rename(tmp, path) != 0) unlink(tmp);
}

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
    /* the three stress rows side by side, each summed in column order */
    const double *restrict r0 = s->S + (size_t)i * 3 * (size_t)nc, *restrict r1 = r0 + nc,
                           *restrict r2 = r1 + nc;
    double v0 = 0.0, v1 = 0.0, v2 = 0.0;
    for (int c = 0; c < d; c++) {
      v0 += r0[c] * xb[c];
      v1 += r1[c] * xb[c];
      v2 += r2[c] * xb[c];
    }
    if (q)
      for (int c = 0; c < s->ni; c++) {
        v0 += r0[d + c] * q[c];
        v1 += r1[d + c] * q[c];
        v2 += r2[d + c] * q[c];
      }
    const double sg[3] = {v0, v1, v2};
    const double vm = fe_von_mises(sg);
    if (vm > vmax) vmax = vm;
  }
  return vmax;
}

void fe_support_counters(long *builds, long *hits, long *loads)
{
  long b, h, l;
#pragma omp critical(fe_support)
  {
    b = n_builds;
    h = n_hits;
    l = n_loads;
  }
  *builds = b;
  *hits = h;
  if (loads) *loads = l;
}

/* A deep copy of a (out's arrays allocated here). */
static gs_status copy(const fe_support *a, fe_support *out, gs_error *err)
{
  const size_t dd = (size_t)a->d * (size_t)a->d, ni = (size_t)a->ni;
  const size_t ns = (size_t)a->np * 3 * ((size_t)a->d + ni);
  *out = *a;
  if (!alloc_arrays(out)) return GS_FAIL(err, GS_ENOMEM, "fe: out of memory for the reduced support");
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

/* The boundary alone of a reduction a with an interior into b (arrays
 * allocated here): what a build with the cutoff 0 gives, to the bit.  The
 * boundary matrices, the hot spots (chosen from the translation fields)
 * and their boundary columns, k_radial and the interface frequency (a
 * one-mode solve in both) come from the same computations on the same
 * system (tests/test_fe_dyn.c checks it).  0 when out of memory. */
static int boundary_twin(const fe_support *a, fe_support *b)
{
  memset(b, 0, sizeof *b);
  b->K = a->K;
  b->d = a->d;
  b->np = a->np;
  b->k_radial = a->k_radial;
  b->interface_Hz = a->interface_Hz;
  if (!alloc_arrays(b)) return 0;
  const size_t d = (size_t)a->d, nc = d + (size_t)a->ni;
  memcpy(b->Kd, a->Kd, 3 * d * d * sizeof *b->Kd);
  for (size_t r = 0; r < 3 * (size_t)a->np; r++) memcpy(b->S + r * d, a->S + r * nc, d * sizeof *b->S);
  return 1;
}

/* The cache's entry under key k, or NULL. */
static entry *cache_find(const disk_key *k)
{
  for (int i = 0; i < FE_SUPPORT_CACHE; i++)
    if (cache[i].used && memcmp(&cache[i].key, k, sizeof *k) == 0) return &cache[i];
  return NULL;
}

/* S (taken over) under key k in a free entry, else in the least recently
 * used one but `keep` (NULL: any), whose reduction is freed; the entry. */
static entry *cache_put(const entry *keep, const disk_key *k, const fe_support *S)
{
  entry *e = NULL;
  for (int i = 0; i < FE_SUPPORT_CACHE; i++) {
    entry *c = &cache[i];
    if (c == keep) continue;
    if (!c->used) {
      e = c;
      break;
    }
    if (!e || c->stamp < e->stamp) e = c;
  }
  fe_support_free(&e->S);
  e->S = *S;
  e->key = *k;
  e->used = 1;
  e->stamp = ++clock_;
  return e;
}

/* After the build of a with an interior (key k): its boundary alone under
 * the key of the cutoff 0 too, in the cache and on disk, unless there, so
 * that the static start of the same run (qs_solve builds the static model
 * on the boundary alone) and the static commands never build the design
 * again (on disk only after a build: a loaded a found its twin there
 * too).  Best effort: out of memory only costs that build. */
static void cache_boundary_twin(const entry *a, const disk_key *k, int built)
{
  disk_key bk = *k;
  bk.f_cut = 0.0;
  fe_support T;
  if (cache_find(&bk) || !boundary_twin(&a->S, &T)) return;
  if (built) disk_store(&bk, &T);
  cache_put(a, &bk, &T);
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
  disk_key dk;
  key_of(&L, K, f_cut, ni_max, &dk);
#pragma omp critical(fe_support)
  {
    entry *hit = cache_find(&dk);
    int fresh = 0, built = 0;
    if (hit) {
      n_hits++;
    } else {
      fe_support S;
      const int loaded = disk_load(&dk, &S);
      if (loaded < 0)
        st = GS_FAIL(err, GS_ENOMEM, "fe: out of memory reading the reduced support");
      else if (loaded || (st = build(&L, K, f_cut, ni_max, &S, err)) == GS_OK) {
        if (loaded) {
          n_loads++;
          S.build_s = 0.0;
        } else {
          n_builds++;
          built = 1;
          disk_store(&dk, &S);
        }
        hit = cache_put(NULL, &dk, &S);
        fresh = 1;
      }
    }
    if (hit && fresh && f_cut > 0.0) cache_boundary_twin(hit, &dk, built);
    if (hit) {
      hit->stamp = ++clock_;
      st = copy(&hit->S, out, err);
      if (st == GS_OK && !fresh) out->cached = 1; /* build_s stays the build's */
    }
  }
  return st;
}
