/*
 * engine.c - the evaluation path of every study (study.h: evaluation path,
 * study hash, store files): requests grouped by their study hash, each
 * group answered by the point service of the optimiser (optim/points.h:
 * served from the group's evaluation store where it holds them, identical
 * requests simulated once, the rest simulated in parallel and stored, one
 * rule for failed points).
 */
#include "fe/fe_support.h"
#include "studies/study.h"
#include "base/alloc.h"
#include "base/util.h"
#include "io/config.h"
#include "io/fileio.h"
#include "io/sim_hash.h"
#include "optim/points.h"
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

/* The progress of a phase: the counts of the groups answered before the
 * current one, to which the point service's counts of the current one
 * are added. */
typedef struct phase_progress {
  const study_setup *s;
  const char *phase;
  int total;            /* requests of the phase                            */
  study_progress before;
  double t0;            /* monotonic s when the phase began                 */
} phase_progress;

/* points_progress_fn: the phase's progress with the group's counts g. */
static void report_progress(void *ctx, const points_stats *g)
{
  const phase_progress *pp = ctx;
  if (!pp->s->progress) return;
  study_progress pr = pp->before;
  pr.phase = pp->phase;
  pr.total = pp->total;
  pr.done += g->answered;
  pr.served += g->served;
  pr.simulated += g->simulated;
  pr.failed += g->failed;
  pr.elapsed_s = gs_monotonic_s() - pp->t0;
  pp->s->progress(pp->s->cb_ctx, &pr);
}

/* With an out folder: the group's store, DIR/store.sqlite for the
 * command's own config (hash == base_hash), else DIR/store-HASH.sqlite;
 * with s->one_store DIR/store.sqlite for every group, a store of many
 * models (optim/store.h store_open_models).  *cfg_json: the group's config
 * as JSON (free() it after the store). */
static gs_status group_open_store(const study_setup *s, unsigned long long hash,
                                  unsigned long long base_hash, const gs_params *gbase,
                                  opt_store **store, char **cfg_json, gs_error *err)
{
  if (!s->out_dir) return GS_OK;
  /* the FE-reduced support's builds beside the store (fe_support.h) */
  fe_support_set_dir(s->out_dir);
  char path[4096];
  if (hash == base_hash || s->one_store) snprintf(path, sizeof path, "%s/store.sqlite", s->out_dir);
  else snprintf(path, sizeof path, "%s/store-%016llx.sqlite", s->out_dir, hash);
  json_t *cj = cfg_to_json(gbase);
  if (cj) *cfg_json = json_dumps(cj, JSON_COMPACT);
  json_decref(cj);
  const int exists = access(path, F_OK) == 0;
  if (s->one_store)
    return store_open_models(path, exists, hash, *cfg_json, STORE_BUSY_MS, store, err);
  return store_open(path, exists, hash, *cfg_json, STORE_BUSY_MS, store, err);
}

/* The point service's answer a into request q. */
static void answer_req(study_req *q, const points_answer *a)
{
  q->done = 1;
  q->served = a->served;
  q->status = a->status;
  q->r = a->r;
  q->wall_s = a->wall_s;
  snprintf(q->msg, sizeof q->msg, "%s", a->msg);
}

/* Answer the requests idx[0..m-1] (one group, same study hash) through the
 * point service (optim/points.h: the group's store, equal requests run
 * once, the rest in parallel, the failed-point rule); the group's counts
 * added to pp->before. */
static gs_status eval_group(const study_setup *s, unsigned long long hash,
                            unsigned long long base_hash, study_req *req, const int *idx, int m,
                            phase_progress *pp, gs_error *err)
{
  gs_status st = GS_OK;
  par_ctx *par = NULL;
  opt_store *store = NULL;
  char *cfg_json = NULL;
  points_stats ps;
  memset(&ps, 0, sizeof ps);
  opt_key *keys = gs_malloc((size_t)m * sizeof *keys);
  par_item *items = gs_calloc((size_t)m, sizeof *items);
  points_answer *ans = gs_malloc((size_t)m * sizeof *ans);
  if (!keys || !items || !ans) {
    st = gs_error_set(err, GS_ENOMEM, "study: out of memory");
    goto cleanup;
  }
  const gs_params *gbase = req[idx[0]].p;
  if ((st = group_open_store(s, hash, base_hash, gbase, &store, &cfg_json, err)) != GS_OK)
    goto cleanup;
  for (int j = 0; j < m; j++) {
    const study_req *q = &req[idx[j]];
    keys[j] = req_key(q);
    if (q->support == SUPPORT_GES) items[j].d = design_from_key(&keys[j]);
    items[j].load = q->p->operating.radial_load;
    items[j].speed = q->p->operating.speed;
    items[j].support = q->support;
  }
  /* under MPI the group's config goes to the worker ranks first (par.h),
   * so a group of any model keys runs there too */
  st = par_create(gbase, s->point_fn, s->point_ctx, s->jobs, s->cancel, &par, err);
  if (st != GS_OK) goto cleanup;
  st = points_evaluate(par, store, m, items, keys, ans, &ps, report_progress, pp, err);
  for (int j = 0; j < m; j++)
    if (ans[j].done) answer_req(&req[idx[j]], &ans[j]);
  if (st == GS_EINTR)
    st = gs_error_set(err, GS_EINTR, "%s: interrupted; run it again to resume", pp->phase);

cleanup:
  pp->before.done += ps.answered;
  pp->before.served += ps.served;
  pp->before.simulated += ps.simulated;
  pp->before.failed += ps.failed;
  par_destroy(par);
  store_destroy(store);
  free(cfg_json); /* jansson: malloc */
  gs_free(keys);
  gs_free(items);
  gs_free(ans);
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
  phase_progress pp;
  memset(&pp, 0, sizeof pp);
  pp.s = s;
  pp.phase = phase;
  pp.total = count;
  pp.t0 = gs_monotonic_s();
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
    st = eval_group(s, h[i], base_hash, req, idx, m, &pp, err);
  }
cleanup:
  gs_free(h);
  gs_free(grouped);
  gs_free(idx);
  gs_free(tmp);
  return st;
}
