/*
 * engine.c - the evaluation path of every study (study.h: evaluation path,
 * study hash, store files): requests grouped by their study hash, served
 * from the group's evaluation store where it holds them, identical requests
 * simulated once, the rest simulated in parallel (par.h) and stored.
 */
#include "fe/fe_support.h"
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

/* The workspace of one group of requests (eval_group); local indices
 * j = 0..m-1 stand for the requests req[idx[j]]. */
typedef struct group_ws {
  opt_key *key;     /* each request's design key                        */
  int *rep;         /* each request's representative (an equal request) */
  int *uniq;        /* the requests to simulate, nu of them             */
  int nu;
  par_item *items;  /* one batch's items (GS_MAX_ENVELOPE)              */
  par_result *res;  /* one batch's results                              */
  opt_store *store; /* the group's evaluation store, or NULL            */
  char *cfg_json;   /* the group's config as JSON (store_open)          */
} group_ws;

/* With an out folder: the group's store, DIR/store.sqlite for the
 * command's own config (hash == base_hash), else DIR/store-HASH.sqlite;
 * with s->one_store DIR/store.sqlite for every group, a store of many
 * models (optim/store.h store_open_models). */
static gs_status group_open_store(const study_setup *s, unsigned long long hash,
                                  unsigned long long base_hash, const gs_params *gbase, group_ws *w,
                                  gs_error *err)
{
  if (!s->out_dir) return GS_OK;
  /* the FE-reduced support's builds beside the store (fe_support.h) */
  fe_support_set_dir(s->out_dir);
  char path[4096];
  if (hash == base_hash || s->one_store) snprintf(path, sizeof path, "%s/store.sqlite", s->out_dir);
  else snprintf(path, sizeof path, "%s/store-%016llx.sqlite", s->out_dir, hash);
  json_t *cj = cfg_to_json(gbase);
  if (cj) w->cfg_json = json_dumps(cj, JSON_COMPACT);
  json_decref(cj);
  const int exists = access(path, F_OK) == 0;
  if (s->one_store)
    return store_open_models(path, exists, hash, w->cfg_json, STORE_BUSY_MS, &w->store, err);
  return store_open(path, exists, hash, w->cfg_json, STORE_BUSY_MS, &w->store, err);
}

/* Each request answered from the store where it holds it; of the rest,
 * identical requests share one representative (w->rep) and the
 * representatives go to w->uniq. */
static gs_status group_serve(group_ws *w, study_req *req, const int *idx, int m, gs_error *err)
{
  w->nu = 0;
  for (int j = 0; j < m; j++) {
    study_req *q = &req[idx[j]];
    w->key[j] = req_key(q);
    w->rep[j] = j;
    if (w->store) {
      store_point sp;
      int found = 0;
      gs_status st = store_find_point(w->store, &w->key[j], q->p->operating.radial_load,
                                      q->p->operating.speed, q->support, &sp, &found, err);
      if (st != GS_OK) return st;
      if (found) {
        q->done = 1;
        q->served = 1;
        q->r = sp.r; /* the stored subset: the outputs' every column (store.h) */
        q->wall_s = sp.wall_s;
        /* a stored failed point answers as it did when simulated */
        q->status = par_is_result_failure(sp.r.status) ? sp.r.status : GS_OK;
        if (q->status != GS_OK) snprintf(q->msg, sizeof q->msg, "%s", sp.r.reason);
        continue;
      }
    }
    for (int u = 0; u < w->nu; u++)
      if (same_request(&w->key[w->uniq[u]], &req[idx[w->uniq[u]]], &w->key[j], q)) {
        w->rep[j] = w->uniq[u];
        break;
      }
    if (w->rep[j] == j) w->uniq[w->nu++] = j;
  }
  return GS_OK;
}

/* What group_store_one needs: the batch being evaluated. */
typedef struct batch_ctx {
  group_ws *w;
  const par_item *items;
  int b0;
  gs_status st;     /* the first store error                 */
  gs_error err;
} batch_ctx;

/* par_done_fn: a run that is a result (par.h's rule: a failed point
 * too, with its status and reason) stored the moment it ends, so a killed
 * study loses only the points in flight (a re-run serves the rest). */
static void group_store_one(void *ctx, int i, const par_result *res)
{
  batch_ctx *b = ctx;
  group_ws *w = b->w;
  if (!w->store || b->st != GS_OK) return;
  if (!par_result_is_result(res)) return;
  store_point sp;
  memset(&sp, 0, sizeof sp);
  sp.key = w->key[w->uniq[b->b0 + i]];
  sp.load = b->items[i].load;
  sp.speed = b->items[i].speed;
  sp.support = b->items[i].support;
  sp.r = par_result_stored(res);
  sp.wall_s = res->wall_s;
  b->st = store_put_points(w->store, &sp, 1, &b->err);
}

/* Simulate the representatives w->uniq[b0 .. b0+nb-1] (nb <= GS_MAX_ENVELOPE)
 * in parallel, answer them and store each successful run as it ends. */
static gs_status group_batch(par_ctx *par, group_ws *w, study_req *req, const int *idx, int b0, int nb,
                             gs_error *err)
{
  par_item *items = w->items;
  par_result *res = w->res;
  for (int i = 0; i < nb; i++) {
    const study_req *q = &req[idx[w->uniq[b0 + i]]];
    memset(&items[i], 0, sizeof items[i]);
    if (q->support == SUPPORT_GES) items[i].d = design_from_key(&w->key[w->uniq[b0 + i]]);
    items[i].load = q->p->operating.radial_load;
    items[i].speed = q->p->operating.speed;
    items[i].support = q->support;
  }
  batch_ctx bc;
  memset(&bc, 0, sizeof bc);
  bc.w = w;
  bc.items = items;
  bc.b0 = b0;
  gs_error_clear(&bc.err);
  gs_status st = par_evaluate_each(par, nb, items, res, group_store_one, &bc, err);
  if (st != GS_OK) return st;
  if (bc.st != GS_OK) {
    *err = bc.err;
    return bc.st;
  }
  for (int i = 0; i < nb; i++) {
    study_req *q = &req[idx[w->uniq[b0 + i]]];
    /* a run stopped by the cancel flag is no result: leave it unanswered
     * (not stored), so that re-running the study simulates it */
    if (!res[i].done || res[i].status == GS_EINTR || res[i].r.status == GS_EINTR) continue;
    q->done = 1;
    q->served = 0;
    q->status = res[i].status;
    q->r = res[i].r;
    q->wall_s = res[i].wall_s;
    snprintf(q->msg, sizeof q->msg, "%.255s", res[i].msg);
  }
  return GS_OK;
}

/* The answered representatives' results copied to the requests equal to
 * them (simulated once, wall time 0). */
static void group_copy_duplicates(const group_ws *w, study_req *req, const int *idx, int m)
{
  for (int j = 0; j < m; j++) {
    if (w->rep[j] == j) continue;
    const study_req *r0 = &req[idx[w->rep[j]]];
    study_req *q = &req[idx[j]];
    if (!r0->done || q->done) continue;
    q->done = 1;
    q->served = 0;
    q->status = r0->status;
    q->r = r0->r;
    q->wall_s = 0.0;
    memcpy(q->msg, r0->msg, sizeof q->msg);
  }
}

/* Answer the requests idx[0..m-1] (one group, same study hash). */
static gs_status eval_group(const study_setup *s, unsigned long long hash,
                            unsigned long long base_hash, const char *phase, int count,
                            study_req *req, const int *idx, int m, double t0, gs_error *err)
{
  gs_status st = GS_OK;
  par_ctx *par = NULL;
  group_ws w;
  memset(&w, 0, sizeof w);
  w.key = gs_malloc((size_t)m * sizeof *w.key);
  w.rep = gs_malloc((size_t)m * sizeof *w.rep);
  w.uniq = gs_malloc((size_t)m * sizeof *w.uniq);
  w.items = gs_malloc(GS_MAX_ENVELOPE * sizeof *w.items);
  w.res = gs_malloc(GS_MAX_ENVELOPE * sizeof *w.res);
  if (!w.key || !w.rep || !w.uniq || !w.items || !w.res) {
    st = gs_error_set(err, GS_ENOMEM, "study: out of memory");
    goto cleanup;
  }
  const gs_params *gbase = req[idx[0]].p;
  if ((st = group_open_store(s, hash, base_hash, gbase, &w, err)) != GS_OK) goto cleanup;
  if ((st = group_serve(&w, req, idx, m, err)) != GS_OK) goto cleanup;
  report_progress(s, phase, count, req, t0);

  if (w.nu > 0) {
    /* under MPI the group's config goes to the worker ranks first (par.h),
     * so a group of any model keys runs there too */
    st = par_create(gbase, s->point_fn, s->point_ctx, s->jobs, s->cancel, &par, err);
    if (st != GS_OK) goto cleanup;
  }
  for (int b0 = 0; b0 < w.nu; b0 += GS_MAX_ENVELOPE) {
    if (s->cancel && *s->cancel) {
      st = gs_error_set(err, GS_EINTR, "%s: interrupted; run it again to resume", phase);
      goto cleanup;
    }
    int nb = w.nu - b0 < GS_MAX_ENVELOPE ? w.nu - b0 : GS_MAX_ENVELOPE;
    if ((st = group_batch(par, &w, req, idx, b0, nb, err)) != GS_OK) goto cleanup;
    group_copy_duplicates(&w, req, idx, m);
    report_progress(s, phase, count, req, t0);
  }
  for (int j = 0; j < m; j++)
    if (!req[idx[j]].done) {
      st = gs_error_set(err, GS_EINTR, "%s: interrupted; run it again to resume", phase);
      break;
    }

cleanup:
  par_destroy(par);
  store_destroy(w.store);
  free(w.cfg_json); /* jansson: malloc */
  gs_free(w.key);
  gs_free(w.rep);
  gs_free(w.uniq);
  gs_free(w.items);
  gs_free(w.res);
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
