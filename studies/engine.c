/*
 * engine.c - the evaluation path of every study (study.h: evaluation path,
 * study hash, store files): requests grouped by their study hash, served
 * from the group's evaluation store where it holds them, identical requests
 * simulated once, the rest simulated in parallel (par.h) and stored.
 */
#include "studies/study.h"
#include "base/alloc.h"
#include "base/util.h"
#include "io/config.h"
#include "io/fileio.h"
#include "io/sim_hash.h"
#include "optim/store.h"

#include <jansson.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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
