/*
 * study.c - sweeps, envelope maps, tolerance Monte Carlo and sensitivity
 * ranking (see study.h for the evaluation path, the store files and the
 * grid order).
 *
 * Formulas used here:
 *   splitmix64 (seeding) and xoshiro256** (Blackman & Vigna, "Scrambled
 *   linear pseudorandom number generators", 2018), uniform doubles from the
 *   top 53 bits;
 *   Latin hypercube u_ij = (pi_j(i) + U_ij) / N, pi_j a uniform random
 *   permutation of 0..N-1 per dimension (McKay, Beckman & Conover 1979);
 *   inverse normal CDF: P. J. Acklam's rational approximation refined by one
 *   Halley step with erfc (relative error about 1e-15);
 *   percentiles of type 7 (Hyndman & Fan 1996): x_(h) with h = (n-1) p,
 *   linear between neighbours; std with n - 1;
 *   Morris (1991) elementary effects, mu* = mean |EE| (Campolongo, Cariboni
 *   & Saltelli 2007), sigma = sample std of EE.
 */
#include "studies/study.h"
#include "base/alloc.h"
#include "io/sim_hash.h"
#include "base/units.h"
#include "base/util.h"

#include "io/config.h"
#include "io/fileio.h"
#include "optim/objective.h"
#include "optim/store.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ------------------------------------------------------------------------ */
/* Hash and engine                                                          */
/* ------------------------------------------------------------------------ */


/* the one simulation hash (io/sim_hash.h): the same for optimise */
unsigned long long study_hash(const gs_params *p)
{
  return cfg_sim_hash(p);
}

gs_status study_mkdir(const char *dir, gs_error *err)
{
  return fileio_mkdir_p(dir, err);
}

static opt_key req_key(const study_req *q)
{
  opt_key k;
  memset(&k, 0, sizeof k);
  if (q->support == SUPPORT_GES) {
    opt_design d = {q->p->ges.arc_count, q->p->ges.beam_thickness, q->p->ges.groove_gap,
                    q->p->ges.transition_angle};
    k = design_key(&d);
  }
  return k;
}

static int same_request(const opt_key *ka, const study_req *a, const opt_key *kb,
                        const study_req *b)
{
  return a->support == b->support && design_key_equal(ka, kb) &&
         a->p->operating.radial_load == b->p->operating.radial_load &&
         a->p->operating.speed == b->p->operating.speed;
}

static void report_progress(const study_setup *s, const char *phase, int count,
                            const study_req *req, double t0)
{
  if (!s->progress) return;
  study_progress pr;
  memset(&pr, 0, sizeof pr);
  pr.phase = phase;
  pr.total = count;
  for (int i = 0; i < count; i++) {
    if (!req[i].done) continue;
    pr.done++;
    if (req[i].served) pr.served++;
    else pr.simulated++;
    if (req[i].status != GS_OK || !req[i].r.steady) pr.failed++;
  }
  pr.elapsed_s = gs_monotonic_s() - t0;
  s->progress(s->cb_ctx, &pr);
}

/* Answer the requests idx[0..m-1] (one group, same study hash). */
static gs_status eval_group(const study_setup *s, unsigned long long hash,
                            unsigned long long base_hash, const char *phase, int count,
                            study_req *req, const int *idx, int m, double t0, gs_error *err)
{
  gs_status st = GS_OK;
  opt_store *store = NULL;
  par_ctx *par = NULL;
  opt_key *key = gs_malloc((size_t)m * sizeof *key);
  int *rep = gs_malloc((size_t)m * sizeof *rep);      /* representative (local index) */
  int *uniq = gs_malloc((size_t)m * sizeof *uniq);    /* local indices to simulate     */
  par_item *items = gs_malloc(GS_MAX_ENVELOPE * sizeof *items);
  par_result *res = gs_malloc(GS_MAX_ENVELOPE * sizeof *res);
  store_point *pts = gs_malloc(GS_MAX_ENVELOPE * sizeof *pts);
  char *cfg_json = NULL;
  if (!key || !rep || !uniq || !items || !res || !pts) {
    st = gs_error_set(err, GS_ENOMEM, "study: out of memory");
    goto cleanup;
  }
  const gs_params *gbase = req[idx[0]].p;
  if (s->out_dir) {
    char path[4096];
    if (hash == base_hash) snprintf(path, sizeof path, "%s/store.sqlite", s->out_dir);
    else snprintf(path, sizeof path, "%s/store-%016llx.sqlite", s->out_dir, hash);
    json_t *cj = cfg_to_json(gbase);
    if (cj) cfg_json = json_dumps(cj, JSON_COMPACT);
    json_decref(cj);
    st = store_open(path, access(path, F_OK) == 0, hash, cfg_json, STORE_BUSY_MS, &store, err);
    if (st != GS_OK) goto cleanup;
  }
  int nu = 0;
  for (int j = 0; j < m; j++) {
    study_req *q = &req[idx[j]];
    key[j] = req_key(q);
    rep[j] = j;
    if (store) {
      store_point sp;
      int found = 0;
      st = store_find_point(store, &key[j], q->p->operating.radial_load, q->p->operating.speed,
                            q->support, &sp, &found, err);
      if (st != GS_OK) goto cleanup;
      if (found) {
        q->done = 1;
        q->served = 1;
        q->status = GS_OK;
        q->r = sp.r;
        for (int k = 0; k < SIM_PEAKS; k++) q->r.peaks[k] = (double)NAN;
        q->wall_s = sp.wall_s;
        continue;
      }
    }
    for (int u = 0; u < nu; u++)
      if (same_request(&key[uniq[u]], &req[idx[uniq[u]]], &key[j], q)) {
        rep[j] = uniq[u];
        break;
      }
    if (rep[j] == j) uniq[nu++] = j;
  }
  report_progress(s, phase, count, req, t0);

  if (nu > 0 && s->mpi_base && hash != study_hash(s->mpi_base)) {
    st = gs_error_set(err, GS_EINPUT,
                      "%s: under MPI the worker ranks hold the config as loaded, so only design "
                      "variables, radial load and speed may vary; run this study without mpirun",
                      phase);
    goto cleanup;
  }
  if (nu > 0) {
    st = par_create(s->mpi_base ? s->mpi_base : gbase, s->point_fn, s->point_ctx, s->jobs,
                    s->cancel, &par, err);
    if (st != GS_OK) goto cleanup;
  }
  for (int b0 = 0; b0 < nu; b0 += GS_MAX_ENVELOPE) {
    if (s->cancel && *s->cancel) {
      st = gs_error_set(err, GS_EINTR, "%s: interrupted; run it again to resume", phase);
      goto cleanup;
    }
    int nb = nu - b0 < GS_MAX_ENVELOPE ? nu - b0 : GS_MAX_ENVELOPE;
    for (int i = 0; i < nb; i++) {
      const study_req *q = &req[idx[uniq[b0 + i]]];
      memset(&items[i], 0, sizeof items[i]);
      if (q->support == SUPPORT_GES) items[i].d = design_from_key(&key[uniq[b0 + i]]);
      items[i].load = q->p->operating.radial_load;
      items[i].speed = q->p->operating.speed;
      items[i].support = q->support;
    }
    st = par_evaluate(par, nb, items, res, err);
    if (st != GS_OK) goto cleanup;
    int np = 0;
    for (int i = 0; i < nb; i++) {
      study_req *q = &req[idx[uniq[b0 + i]]];
      /* a run stopped by the cancel flag is no result: leave it unanswered
       * (not stored), so that re-running the study simulates it */
      if (!res[i].done || res[i].status == GS_EINTR || res[i].r.status == GS_EINTR) continue;
      q->done = 1;
      q->served = 0;
      q->status = res[i].status;
      q->r = res[i].r;
      q->wall_s = res[i].wall_s;
      snprintf(q->msg, sizeof q->msg, "%.255s", res[i].msg);
      if (res[i].status == GS_OK && store) {
        store_point *sp = &pts[np++];
        memset(sp, 0, sizeof *sp);
        sp->key = key[uniq[b0 + i]];
        sp->load = items[i].load;
        sp->speed = items[i].speed;
        sp->support = items[i].support;
        sp->r = res[i].r;
        sp->wall_s = res[i].wall_s;
      }
    }
    if (store && np > 0) {
      st = store_put_points(store, pts, np, err);
      if (st != GS_OK) goto cleanup;
    }
    for (int j = 0; j < m; j++) {
      if (rep[j] == j) continue;
      const study_req *r0 = &req[idx[rep[j]]];
      study_req *q = &req[idx[j]];
      if (!r0->done || q->done) continue;
      q->done = 1;
      q->served = 0;
      q->status = r0->status;
      q->r = r0->r;
      q->wall_s = 0.0;
      memcpy(q->msg, r0->msg, sizeof q->msg);
    }
    report_progress(s, phase, count, req, t0);
  }
  for (int j = 0; j < m; j++)
    if (!req[idx[j]].done) {
      st = gs_error_set(err, GS_EINTR, "%s: interrupted; run it again to resume", phase);
      break;
    }

cleanup:
  par_destroy(par);
  store_destroy(store);
  free(cfg_json); /* jansson: malloc */
  gs_free(key);
  gs_free(rep);
  gs_free(uniq);
  gs_free(items);
  gs_free(res);
  gs_free(pts);
  return st;
}

/* The group hash of a request.  The rigid support reads no ges.* value
 * (src/physics/model.c builds the support only on the GES), so its hash is
 * taken with the ges section of the first request (ges0): a sweep of any ges
 * key (beam width, modulus, ...) simulates the rigid bearing once per
 * operating point, not once per grid row, and where the ges keys are not
 * hashed (the design variables) the rigid runs stay in the first request's
 * group and store. */
static unsigned long long req_hash(const study_req *q, const ges_params *ges0, gs_params *tmp)
{
  if (q->support != SUPPORT_RIGID) return study_hash(q->p);
  *tmp = *q->p;
  tmp->ges = *ges0;
  return study_hash(tmp);
}

gs_status study_evaluate(const study_setup *s, unsigned long long base_hash, const char *phase,
                         int count, study_req *req, gs_error *err)
{
  if (count <= 0) return GS_OK;
  gs_status st = GS_OK;
  double t0 = gs_monotonic_s();
  unsigned long long *h = gs_malloc((size_t)count * sizeof *h);
  int *grouped = gs_calloc((size_t)count, sizeof *grouped);
  int *idx = gs_malloc((size_t)count * sizeof *idx);
  gs_params *tmp = gs_malloc(sizeof *tmp);
  if (!h || !grouped || !idx || !tmp) {
    st = gs_error_set(err, GS_ENOMEM, "study: out of memory");
    goto cleanup;
  }
  for (int i = 0; i < count; i++) {
    req[i].done = 0;
    req[i].served = 0;
    req[i].status = GS_OK;
    req[i].msg[0] = '\0';
    h[i] = req_hash(&req[i], &req[0].p->ges, tmp);
  }
  for (int i = 0; i < count && st == GS_OK; i++) {
    if (grouped[i]) continue;
    int m = 0;
    for (int j = i; j < count; j++)
      if (!grouped[j] && h[j] == h[i]) {
        grouped[j] = 1;
        idx[m++] = j;
      }
    st = eval_group(s, h[i], base_hash, phase, count, req, idx, m, t0, err);
  }
cleanup:
  gs_free(h);
  gs_free(grouped);
  gs_free(idx);
  gs_free(tmp);
  return st;
}

/* ------------------------------------------------------------------------ */
/* Parsing                                                                  */
/* ------------------------------------------------------------------------ */

static int parse_double(const char *s, double *v)
{
  char *end = NULL;
  errno = 0;
  double x = strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x)) return 0;
  *v = x;
  return 1;
}

/* Split "FROM:TO:STEP" into numbers v (at most max); 1 ok, 0 bad (msg set). */
static int expand_range(const char *text, double *v, int max, int *count, char *msg,
                        size_t msgsize)
{
  char buf[256];
  if (strlen(text) >= sizeof buf) {
    snprintf(msg, msgsize, "range too long");
    return 0;
  }
  snprintf(buf, sizeof buf, "%s", text);
  char *c1 = strchr(buf, ':');
  char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c1 || !c2 || strchr(c2 + 1, ':')) {
    snprintf(msg, msgsize, "expected FROM:TO:STEP");
    return 0;
  }
  *c1 = '\0';
  *c2 = '\0';
  double from, to, step;
  if (!parse_double(buf, &from) || !parse_double(c1 + 1, &to) || !parse_double(c2 + 1, &step)) {
    snprintf(msg, msgsize, "FROM, TO and STEP must be numbers");
    return 0;
  }
  if (step == 0.0) {
    snprintf(msg, msgsize, "STEP must not be 0");
    return 0;
  }
  if ((to - from) * step < 0.0) {
    snprintf(msg, msgsize, "STEP %g goes away from TO (FROM %g, TO %g)", step, from, to);
    return 0;
  }
  double nsteps = (to - from) / step;
  if (nsteps + 1.0 > (double)max) {
    snprintf(msg, msgsize, "more than %d values", max);
    return 0;
  }
  int n = (int)floor(nsteps + 1e-9) + 1;
  for (int i = 0; i < n; i++) {
    double x = from + (double)i * step;
    if (fabs(x) < 1e-12 * fabs(step)) x = 0.0;
    v[i] = x;
  }
  *count = n;
  return 1;
}

gs_status study_parse_vary(const char *arg, study_axis *ax, gs_error *err)
{
  memset(ax, 0, sizeof *ax);
  const char *eq = strchr(arg, '=');
  if (!eq) return gs_error_set(err, GS_EINPUT, "--vary %s: expected KEY=LIST or KEY=FROM:TO:STEP", arg);
  size_t klen = (size_t)(eq - arg);
  if (klen == 0) return gs_error_set(err, GS_EINPUT, "--vary %s: empty key", arg);
  if (klen >= STUDY_KEY_LEN) return gs_error_set(err, GS_EINPUT, "--vary %s: key too long", arg);
  memcpy(ax->key, arg, klen);
  ax->key[klen] = '\0';
  const char *list = eq + 1;
  if (!*list) return gs_error_set(err, GS_EINPUT, "--vary %s: no values", arg);
  if (strchr(list, ':')) {
    double v[STUDY_MAX_VALUES];
    char msg[160];
    int n = 0;
    if (!expand_range(list, v, STUDY_MAX_VALUES, &n, msg, sizeof msg))
      return gs_error_set(err, GS_EINPUT, "--vary %s: %s", arg, msg);
    for (int i = 0; i < n; i++) {
      snprintf(ax->value[i], STUDY_VALUE_LEN, "%.10g", v[i]);
      ax->num[i] = v[i];
    }
    ax->count = n;
    return GS_OK;
  }
  const char *s = list;
  while (1) {
    const char *c = strchr(s, ',');
    size_t len = c ? (size_t)(c - s) : strlen(s);
    if (len == 0) return gs_error_set(err, GS_EINPUT, "--vary %s: empty value in the list", arg);
    if (len >= STUDY_VALUE_LEN)
      return gs_error_set(err, GS_EINPUT, "--vary %s: value longer than %d characters", arg,
                          STUDY_VALUE_LEN - 1);
    if (ax->count >= STUDY_MAX_VALUES)
      return gs_error_set(err, GS_EINPUT, "--vary %s: more than %d values", arg, STUDY_MAX_VALUES);
    memcpy(ax->value[ax->count], s, len);
    ax->value[ax->count][len] = '\0';
    double x;
    ax->num[ax->count] = parse_double(ax->value[ax->count], &x) ? x : (double)NAN;
    ax->count++;
    if (!c) break;
    s = c + 1;
  }
  return GS_OK;
}

gs_status study_parse_numbers(const char *option, const char *arg, double *v, int max,
                              int *count, gs_error *err)
{
  *count = 0;
  if (!*arg) return gs_error_set(err, GS_EINPUT, "%s: no values", option);
  if (strchr(arg, ':')) {
    char msg[160];
    if (!expand_range(arg, v, max, count, msg, sizeof msg))
      return gs_error_set(err, GS_EINPUT, "%s %s: %s", option, arg, msg);
  } else {
    const char *s = arg;
    while (1) {
      const char *c = strchr(s, ',');
      size_t len = c ? (size_t)(c - s) : strlen(s);
      char buf[64];
      if (len == 0 || len >= sizeof buf)
        return gs_error_set(err, GS_EINPUT, "%s %s: empty or too long value", option, arg);
      if (*count >= max) return gs_error_set(err, GS_EINPUT, "%s %s: more than %d values", option, arg, max);
      memcpy(buf, s, len);
      buf[len] = '\0';
      if (!parse_double(buf, &v[*count]))
        return gs_error_set(err, GS_EINPUT, "%s %s: '%s' is not a number", option, arg, buf);
      (*count)++;
      if (!c) break;
      s = c + 1;
    }
  }
  for (int i = 0; i < *count; i++)
    if (!(v[i] > 0.0))
      return gs_error_set(err, GS_EINPUT, "%s %s: values must be positive, found %g", option, arg, v[i]);
  return GS_OK;
}

gs_status study_grid_count(const study_axis *ax, int naxes, long limit, long *count,
                           gs_error *err)
{
  long n = 1;
  for (int i = 0; i < naxes; i++) {
    if (ax[i].count < 1) return gs_error_set(err, GS_EINPUT, "--vary %s: no values", ax[i].key);
    if (n > limit / ax[i].count)
      return gs_error_set(err, GS_EINPUT, "sweep: the grid has more than %ld points", limit);
    n *= ax[i].count;
  }
  *count = n;
  return GS_OK;
}

void study_grid_index(const study_axis *ax, int naxes, long k, int *idx)
{
  for (int i = naxes - 1; i >= 0; i--) {
    idx[i] = (int)(k % ax[i].count);
    k /= ax[i].count;
  }
}

/* ------------------------------------------------------------------------ */
/* CSV helpers                                                              */
/* ------------------------------------------------------------------------ */

static void csv_num(FILE *f, double v)
{
  if (isfinite(v)) fprintf(f, ",%.10g", v);
  else fputs(",", f);
}

static void csv_text(FILE *f, const char *s)
{
  fputs(",\"", f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s == '\n' || *s == '\r' ? ' ' : *s, f);
  }
  fputc('"', f);
}

/* Output files are written atomically (src/io/fileio.h): a reader, or a
 * failed write (full disk, unwritable folder), never leaves a truncated
 * file behind; an earlier complete file stays until the new one is whole. */
static gs_status close_file(fileio_atomic *a, gs_error *err)
{
  return fileio_commit(a, err);
}

static FILE *open_out(const char *dir, const char *name, char *path, size_t size,
                      fileio_atomic **a, gs_error *err)
{
  snprintf(path, size, "%s/%s", dir, name);
  *a = fileio_open(path, err);
  return *a ? fileio_file(*a) : NULL;
}

static json_t *jnum(double v)
{
  return isfinite(v) ? json_real(v) : json_null();
}

static gs_status write_json(json_t *j, const char *dir, const char *name, gs_error *err)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  if (!j) return gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
  fileio_atomic *a = fileio_open(path, err);
  if (!a) {
    json_decref(j);
    return err ? err->code : GS_EIO;
  }
  int rc = json_dumpf(j, fileio_file(a), JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(j);
  if (rc != 0) {
    fileio_abort(a);
    return gs_error_set(err, GS_EIO, "%s: cannot write: %s", path, strerror(errno));
  }
  return fileio_commit(a, err);
}

gs_status study_write_config(const gs_params *base, const char *dir, gs_error *err)
{
  return write_json(cfg_to_json(base), dir, "config.json", err);
}

static const char *support_name(int s)
{
  return s == SUPPORT_GES ? "ges" : "rigid";
}

/* The reason text of an answered request ("" when steady). */
static void req_reason(const study_req *q, char *out, size_t size)
{
  if (!q->done) snprintf(out, size, "not evaluated (interrupted)");
  else if (q->status != GS_OK) snprintf(out, size, "failed: %.200s", q->msg[0] ? q->msg : gs_status_name(q->status));
  else if (!q->r.steady) snprintf(out, size, "not steady: %.200s", q->r.reason);
  else out[0] = '\0';
}

/* ------------------------------------------------------------------------ */
/* Sweep                                                                    */
/* ------------------------------------------------------------------------ */

void study_sweep_destroy(study_sweep *sw)
{
  if (!sw) return;
  gs_free(sw->axis);
  gs_free(sw->row);
  gs_free(sw);
}

gs_status study_sweep_run(const gs_params *base, const study_axis *ax, int naxes, int supports,
                          const study_setup *s, study_sweep **out, gs_error *err)
{
  gs_status st = GS_OK;
  gs_params *pp = NULL;
  study_req *req = NULL;
  study_sweep *sw = NULL;
  int *link = NULL; /* row -> its request, -1 for invalid points */
  *out = NULL;
  if (naxes < 1 || naxes > STUDY_MAX_AXES)
    return gs_error_set(err, GS_EINPUT, "sweep: expected 1 to %d --vary options, found %d",
                        STUDY_MAX_AXES, naxes);
  if (!(supports & STUDY_BOTH)) return gs_error_set(err, GS_EINPUT, "sweep: no support selected");
  long npts = 0;
  if ((st = study_grid_count(ax, naxes, STUDY_MAX_POINTS, &npts, err)) != GS_OK) return st;
  int nsup = (supports & STUDY_RIGID ? 1 : 0) + (supports & STUDY_GES ? 1 : 0);

  /* every value must be accepted by cfg_set on its own: a bad key or value
   * is a usage error, not an invalid grid point */
  for (int a = 0; a < naxes; a++)
    for (int v = 0; v < ax[a].count; v++) {
      gs_params q = *base;
      char assign[STUDY_KEY_LEN + STUDY_VALUE_LEN + 2];
      snprintf(assign, sizeof assign, "%s=%s", ax[a].key, ax[a].value[v]);
      gs_error e;
      gs_error_clear(&e);
      if (cfg_set(&q, assign, "--vary", &e) != GS_OK)
        return gs_error_set(err, GS_EINPUT, "%s", e.msg);
    }

  sw = gs_calloc(1, sizeof *sw);
  if (sw) sw->axis = gs_malloc((size_t)naxes * sizeof *sw->axis);
  if (sw) sw->row = gs_calloc((size_t)(npts * nsup), sizeof *sw->row);
  pp = gs_malloc((size_t)npts * sizeof *pp);
  req = gs_calloc((size_t)(npts * nsup), sizeof *req);
  link = gs_malloc((size_t)(npts * nsup) * sizeof *link);
  if (!sw || !sw->axis || !sw->row || !pp || !req || !link) {
    st = gs_error_set(err, GS_ENOMEM, "sweep: out of memory (%ld points)", npts);
    goto cleanup;
  }
  memcpy(sw->axis, ax, (size_t)naxes * sizeof *ax);
  sw->naxes = naxes;
  sw->supports = supports;
  sw->npoints = npts;
  sw->nrows = (int)(npts * nsup);

  int nreq = 0;
  for (long k = 0; k < npts; k++) {
    int idx[STUDY_MAX_AXES];
    study_grid_index(ax, naxes, k, idx);
    pp[k] = *base;
    gs_error e;
    gs_error_clear(&e);
    int valid = 1;
    for (int a = 0; a < naxes && valid; a++) {
      char assign[STUDY_KEY_LEN + STUDY_VALUE_LEN + 2];
      snprintf(assign, sizeof assign, "%s=%s", ax[a].key, ax[a].value[idx[a]]);
      if (cfg_set(&pp[k], assign, "--vary", &e) != GS_OK) valid = 0;
    }
    if (valid && cfg_check(&pp[k], &e) != GS_OK) valid = 0;
    int r0 = (int)(k * nsup);
    for (int j = 0; j < nsup; j++) {
      study_row *row = &sw->row[r0 + j];
      row->point = k;
      memcpy(row->idx, idx, sizeof idx);
      row->support = (nsup == 2 ? (j == 0 ? SUPPORT_RIGID : SUPPORT_GES)
                                : (supports & STUDY_GES ? SUPPORT_GES : SUPPORT_RIGID));
      row->valid = valid;
      link[r0 + j] = -1;
      if (!valid) {
        const char *nl = strchr(e.msg, '\n');
        int len = nl ? (int)(nl - e.msg) : (int)strlen(e.msg);
        snprintf(row->reason, sizeof row->reason, "invalid: %.*s", len > 240 ? 240 : len, e.msg);
        continue;
      }
      req[nreq].p = &pp[k];
      req[nreq].support = row->support;
      link[r0 + j] = nreq++;
    }
  }
  st = study_evaluate(s, study_hash(base), "sweep", nreq, req, err);
  for (int i = 0; i < sw->nrows; i++) {
    study_row *row = &sw->row[i];
    row->status = GS_OK;
    if (link[i] < 0) continue;
    const study_req *q = &req[link[i]];
    row->status = q->done ? q->status : GS_EINTR;
    row->served = q->served;
    row->r = q->r;
    req_reason(q, row->reason, sizeof row->reason);
  }
  if (st == GS_OK || st == GS_EINTR) {
    *out = sw;
    sw = NULL;
  }

cleanup:
  study_sweep_destroy(sw);
  gs_free(pp);
  gs_free(req);
  gs_free(link);
  return st;
}

gs_status study_sweep_write(const study_sweep *sw, const char *dir, gs_error *err)
{
  char path[4096];
  fileio_atomic *fa = NULL;
  FILE *f = open_out(dir, "sweep.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("point", f);
  for (int a = 0; a < sw->naxes; a++) fprintf(f, ",%s", sw->axis[a].key);
  fputs(",support,valid,steady,served,level_dB,housing_level_dB,a_rms_m_s2,cage_slip,f_vc_Hz", f);
  for (int k = 0; k < SIM_PEAKS; k++) fprintf(f, ",peak%d_m_s2", k + 1);
  fputs(",reason\n", f);
  json_t *rows = json_array();
  for (int i = 0; i < sw->nrows; i++) {
    const study_row *row = &sw->row[i];
    int ok = row->valid && row->status == GS_OK && row->r.steady;
    fprintf(f, "%ld", row->point);
    json_t *jr = json_object();
    json_t *jv = json_object();
    json_object_set_new(jr, "point", json_integer(row->point));
    for (int a = 0; a < sw->naxes; a++) {
      const study_axis *ax = &sw->axis[a];
      fprintf(f, ",%s", ax->value[row->idx[a]]);
      double x = ax->num[row->idx[a]];
      json_object_set_new(jv, ax->key, isfinite(x) ? json_real(x) : json_string(ax->value[row->idx[a]]));
    }
    json_object_set_new(jr, "values", jv);
    fprintf(f, ",%s,%d,%d,%d", support_name(row->support), row->valid, ok, row->served);
    const double nan = (double)NAN;
    csv_num(f, ok ? row->r.level_dB : nan);
    csv_num(f, ok ? row->r.housing_level_dB : nan);
    csv_num(f, ok ? row->r.a_rms : nan);
    csv_num(f, ok ? row->r.cage_slip : nan);
    csv_num(f, ok ? row->r.f_vc : nan);
    json_t *jp = json_array();
    for (int k = 0; k < SIM_PEAKS; k++) {
      csv_num(f, ok ? row->r.peaks[k] : nan);
      json_array_append_new(jp, jnum(ok ? row->r.peaks[k] : nan));
    }
    csv_text(f, row->reason);
    fputc('\n', f);
    json_object_set_new(jr, "support", json_string(support_name(row->support)));
    json_object_set_new(jr, "valid", json_boolean(row->valid));
    json_object_set_new(jr, "steady", json_boolean(ok));
    json_object_set_new(jr, "served_from_store", json_boolean(row->served));
    json_object_set_new(jr, "level_dB", jnum(ok ? row->r.level_dB : nan));
    json_object_set_new(jr, "housing_level_dB", jnum(ok ? row->r.housing_level_dB : nan));
    json_object_set_new(jr, "a_rms_m_s2", jnum(ok ? row->r.a_rms : nan));
    json_object_set_new(jr, "cage_slip", jnum(ok ? row->r.cage_slip : nan));
    json_object_set_new(jr, "f_vc_Hz", jnum(ok ? row->r.f_vc : nan));
    json_object_set_new(jr, "peaks_m_s2", jp);
    json_object_set_new(jr, "reason", json_string(row->reason));
    json_array_append_new(rows, jr);
  }
  gs_status st = close_file(fa, err);
  if (st != GS_OK) {
    json_decref(rows);
    return st;
  }
  json_t *j = json_object();
  json_t *axes = json_array();
  for (int a = 0; a < sw->naxes; a++) {
    json_t *ja = json_object();
    json_t *vals = json_array();
    for (int v = 0; v < sw->axis[a].count; v++) json_array_append_new(vals, json_string(sw->axis[a].value[v]));
    json_object_set_new(ja, "key", json_string(sw->axis[a].key));
    json_object_set_new(ja, "values", vals);
    json_array_append_new(axes, ja);
  }
  json_object_set_new(j, "study", json_string("sweep"));
  json_object_set_new(j, "axes", axes);
  json_object_set_new(j, "supports", json_string(sw->supports == STUDY_BOTH ? "both" : support_name(sw->supports == STUDY_GES ? SUPPORT_GES : SUPPORT_RIGID)));
  json_object_set_new(j, "points", json_integer(sw->npoints));
  json_object_set_new(j, "rows", rows);
  return write_json(j, dir, "sweep.json", err);
}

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

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Sorted distinct values of v[0..n-1] into out (at most max); count. */
static int distinct(const double *v, int n, double *out, int max)
{
  double tmp[GS_MAX_ENVELOPE];
  memcpy(tmp, v, (size_t)n * sizeof *v);
  qsort(tmp, (size_t)n, sizeof *tmp, cmp_double);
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

static double req_level(const study_req *q)
{
  return q->done && q->status == GS_OK && q->r.steady ? q->r.level_dB : (double)NAN;
}

static double req_housing(const study_req *q)
{
  return q->done && q->status == GS_OK && q->r.steady ? q->r.housing_level_dB : (double)NAN;
}

gs_status study_envelope_write(const study_envelope *e, const char *dir, gs_error *err)
{
  char path[4096];
  fileio_atomic *fa = NULL;
  FILE *f = open_out(dir, "envelope.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("radial_load_N,speed_rpm,rigid_level_dB,ges_level_dB,reduction_dB,"
        "rigid_housing_level_dB,ges_housing_level_dB,rigid_steady,ges_steady,reason\n", f);
  for (int il = 0; il < e->nl; il++)
    for (int is = 0; is < e->ns; is++) {
      int k = il * e->ns + is;
      const study_req *r = &e->req[0][k], *g = &e->req[1][k];
      double lr = req_level(r), lg = req_level(g);
      fprintf(f, "%.10g,%.10g", e->load[il], e->speed[is] * GS_RPM_PER_RAD_S);
      csv_num(f, lr);
      csv_num(f, lg);
      csv_num(f, lr - lg);
      csv_num(f, req_housing(r));
      csv_num(f, req_housing(g));
      fprintf(f, ",%d,%d", isfinite(lr), isfinite(lg));
      char a[256], b[256], both[600];
      req_reason(r, a, sizeof a);
      req_reason(g, b, sizeof b);
      snprintf(both, sizeof both, "%s%s%s%s%s", a[0] ? "rigid: " : "", a, a[0] && b[0] ? "; " : "",
               b[0] ? "ges: " : "", b);
      csv_text(f, both);
      fputc('\n', f);
    }
  return close_file(fa, err);
}

/* ------------------------------------------------------------------------ */
/* Random numbers, LHS, normal quantile, statistics                         */
/* ------------------------------------------------------------------------ */

static uint64_t splitmix64(uint64_t *x)
{
  uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void study_rng_seed(study_rng *r, uint64_t seed)
{
  uint64_t x = seed;
  for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k)
{
  return (x << k) | (x >> (64 - k));
}

uint64_t study_rng_next(study_rng *r)
{
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double study_rng_uniform(study_rng *r)
{
  return (double)(study_rng_next(r) >> 11) * 0x1.0p-53;
}

int study_rng_int(study_rng *r, int n)
{
  uint64_t un = (uint64_t)n;
  uint64_t lim = UINT64_MAX - UINT64_MAX % un;
  uint64_t x;
  do x = study_rng_next(r);
  while (x >= lim);
  return (int)(x % un);
}

gs_status study_lhs(study_rng *r, int n, int dim, double *u, gs_error *err)
{
  if (n < 1 || dim < 1) return gs_error_set(err, GS_EINPUT, "lhs: need n >= 1 and dim >= 1");
  int *perm = gs_malloc((size_t)n * sizeof *perm);
  if (!perm) return gs_error_set(err, GS_ENOMEM, "lhs: out of memory");
  for (int j = 0; j < dim; j++) {
    for (int i = 0; i < n; i++) perm[i] = i;
    for (int i = n - 1; i > 0; i--) {
      int k = study_rng_int(r, i + 1);
      int t = perm[i];
      perm[i] = perm[k];
      perm[k] = t;
    }
    for (int i = 0; i < n; i++) {
      double x = study_rng_uniform(r);
      if (x <= 0.0) x = 0x1.0p-54; /* open interval: never hit a stratum edge */
      u[i * dim + j] = ((double)perm[i] + x) / (double)n;
    }
  }
  gs_free(perm);
  return GS_OK;
}

double study_norm_inv(double p)
{
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                             -2.759285104469687e+02, 1.383577518672690e+02,
                             -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                             -1.556989798598866e+02, 6.680131188771972e+01,
                             -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                             -2.400758277161838e+00, -2.549732539343734e+00,
                             4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                             2.445134137142996e+00, 3.754408661907416e+00};
  if (!(p > 0.0 && p < 1.0)) return p == 0.0 ? -(double)INFINITY : p == 1.0 ? (double)INFINITY : (double)NAN;
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    double q = sqrt(-2.0 * log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - plow) {
    double q = p - 0.5, rr = q * q;
    x = (((((a[0] * rr + a[1]) * rr + a[2]) * rr + a[3]) * rr + a[4]) * rr + a[5]) * q /
        (((((b[0] * rr + b[1]) * rr + b[2]) * rr + b[3]) * rr + b[4]) * rr + 1.0);
  } else {
    double q = sqrt(-2.0 * log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  /* one Halley step on Phi(x) - p, Phi(x) = erfc(-x/sqrt 2)/2 */
  double e = 0.5 * erfc(-x / sqrt(2.0)) - p;
  double u = e * sqrt(2.0 * GS_PI) * exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

static double percentile_sorted(const double *v, int n, double p)
{
  if (n == 1) return v[0];
  double h = (double)(n - 1) * p;
  int lo = (int)floor(h);
  if (lo >= n - 1) return v[n - 1];
  return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

void study_stats_of(const double *v, int n, study_stats *st)
{
  const double nan = (double)NAN;
  st->count = 0;
  st->mean = st->std = st->min = st->max = st->p05 = st->p50 = st->p95 = nan;
  double *s = gs_malloc((size_t)(n > 0 ? n : 1) * sizeof *s);
  if (!s) return;
  int m = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) s[m++] = v[i];
  if (m > 0) {
    qsort(s, (size_t)m, sizeof *s, cmp_double);
    double sum = 0.0;
    for (int i = 0; i < m; i++) sum += s[i];
    double mean = sum / (double)m, ss = 0.0;
    for (int i = 0; i < m; i++) ss += (s[i] - mean) * (s[i] - mean);
    st->count = m;
    st->mean = mean;
    st->std = m > 1 ? sqrt(ss / (double)(m - 1)) : 0.0;
    st->min = s[0];
    st->max = s[m - 1];
    st->p05 = percentile_sorted(s, m, 0.05);
    st->p50 = percentile_sorted(s, m, 0.50);
    st->p95 = percentile_sorted(s, m, 0.95);
  }
  gs_free(s);
}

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
  study_rng r;
  study_rng_seed(&r, seed);
  gs_status st = study_lhs(&r, n, 3, uu, err);
  if (st == GS_OK) {
    design[0] = quantised(nominal);
    const double tol[3] = {tol_H, tol_Hp, tol_alpha};
    for (int i = 0; i < n; i++) {
      double z[3];
      for (int j = 0; j < 3; j++) {
        double x = uu[i * 3 + j];
        z[j] = tol[j] * (dist == STUDY_UNIFORM ? 2.0 * x - 1.0 : study_norm_inv(x));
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
    for (int k = 0; k < np; k++) lev[k] = req_level(&req[k0 + k]);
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

  /* rigid reference first (requests 0..np-1), then every design x point;
   * a sample whose geometry fails cfg_check is left unevaluated (NaN) */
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
  st = study_evaluate(s, study_hash(base), "robust", nreq, req, err);
  for (int k = 0; k < np; k++) r->rigid[k] = req_level(&req[k]);
  for (int i = 0; i < nd; i++) {
    for (int k = 0; k < np; k++)
      r->level[i * np + k] = first[i] >= 0 ? req_level(&req[first[i] + k]) : (double)NAN;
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
  csv_num(f, s->mean);
  csv_num(f, s->std);
  csv_num(f, s->min);
  csv_num(f, s->max);
  csv_num(f, s->p05);
  csv_num(f, s->p50);
  csv_num(f, s->p95);
  fputc('\n', f);
}

gs_status study_robust_write(const study_robust *r, const char *dir, gs_error *err)
{
  char path[4096];
  fileio_atomic *fa = NULL;
  FILE *f = open_out(dir, "robust.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("sample,n,H_mm,Hp_mm,alpha_deg,objective_dB", f);
  for (int k = 0; k < r->npts; k++) fprintf(f, ",L%d_dB", k);
  fputc('\n', f);
  for (int i = 0; i <= r->nsamples; i++) {
    const opt_design *d = &r->design[i];
    fprintf(f, "%d,%d,%.4f,%.4f,%.4f", i, d->n, d->H * 1e3, d->Hp * 1e3, d->alpha * 180.0 / GS_PI);
    csv_num(f, r->objective[i]);
    for (int k = 0; k < r->npts; k++) csv_num(f, r->level[i * r->npts + k]);
    fputc('\n', f);
  }
  gs_status st = close_file(fa, err);
  if (st != GS_OK) return st;
  f = open_out(dir, "robust_stats.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  fputs("quantity,count,mean_dB,std_dB,min_dB,max_dB,p05_dB,p50_dB,p95_dB\n", f);
  stats_row(f, "objective", &r->obj_stats);
  for (int k = 0; k < r->npts; k++) {
    char name[128];
    snprintf(name, sizeof name, "L%d (%.0f N; %.0f rpm)", k, r->load[k], r->speed[k] * GS_RPM_PER_RAD_S);
    stats_row(f, name, &r->pt_stats[k]);
  }
  st = close_file(fa, err);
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
  json_object_set_new(j, "nominal_objective_dB", jnum(r->objective[0]));
  json_object_set_new(j, "objective_mean_dB", jnum(r->obj_stats.mean));
  json_object_set_new(j, "objective_std_dB", jnum(r->obj_stats.std));
  return write_json(j, dir, "robust.json", err);
}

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

gs_status study_morris(const double lo[OPT_NVAR], const double hi[OPT_NVAR], int r, int p,
                       uint64_t seed, study_design_fn fn, void *ctx, study_sens *out,
                       gs_error *err)
{
  if (r < 1 || p < 2 || p % 2 != 0)
    return gs_error_set(err, GS_EINPUT, "morris: need r >= 1 trajectories and an even p >= 2 levels");
  const int K = OPT_NVAR, m = r * (K + 1);
  gs_status st = GS_OK;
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
  study_rng rng;
  study_rng_seed(&rng, seed);
  for (int t = 0; t < r; t++) {
    double x[OPT_NVAR];
    for (int i = 0; i < K; i++) x[i] = (double)study_rng_int(&rng, p) / (double)(p - 1);
    int order[OPT_NVAR];
    for (int i = 0; i < K; i++) order[i] = i;
    for (int i = K - 1; i > 0; i--) {
      int k = study_rng_int(&rng, i + 1);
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
  st = fn(ctx, m, d, J, ok, err);
  if (st != GS_OK) goto cleanup;
  out->evaluations = m;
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
  rank_effects(out);
cleanup:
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
  FILE *f = open_out(dir, "sensitivity.csv", path, sizeof path, &fa, err);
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
    csv_num(f, s->effect[i]);
    csv_num(f, s->mu[i]);
    csv_num(f, s->sigma[i]);
    fprintf(f, ",%d,%d,%s\n", s->used[i], rank_of[i], s->method == STUDY_FD ? "fd" : "morris");
  }
  return close_file(fa, err);
}
