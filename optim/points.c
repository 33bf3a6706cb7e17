/*
 * points.c - the point-evaluation service (see points.h): the store
 * lookup, one run per distinct store key, the runs in parallel batches
 * (par.h), the failed-point rule, each result stored as it ends.
 */
#include "optim/points.h"
#include "base/alloc.h"
#include "base/util.h"

#include <stdio.h>
#include <string.h>

/* The workspace of one call; indices i = 0..count-1 are the call's items. */
typedef struct points_ws {
  opt_store *store;
  const par_item *items;
  const opt_key *keys;
  points_answer *ans;
  points_stats *st;
  int *rep;             /* each item's run: the first equal item (itself when
                           it runs; -1 when served)                        */
  int *uniq;            /* the items that run, nu of them, in item order    */
  int nu;
  par_item *bitems;     /* one batch's items (GS_MAX_ENVELOPE)              */
  par_result *bres;     /* one batch's results                              */
  int b0;               /* the batch's first index into uniq                */
  gs_status store_st;   /* the first store error of the batch               */
  gs_error store_err;
} points_ws;

/* ---- the failed-point rule (points.h) ---------------------------------- */

/* 1 when res is a result: a run that ended with GS_OK (steady or not) or a
 * result failure (par_is_result_failure); 0 when it did not run, was
 * stopped by the cancel flag or failed for a reason of the run. */
static int is_result(const par_result *res)
{
  if (!res->done || res->status == GS_EINTR || res->r.status == GS_EINTR) return 0;
  return res->status == GS_OK || par_is_result_failure(res->status);
}

/* What is stored and answered of a result: its sim_result, a failure's
 * status and message folded in (not steady, the status, the message as
 * reason). */
static sim_result stored_of(const par_result *res)
{
  sim_result r = res->r;
  if (res->status != GS_OK) {
    r.steady = 0;
    r.status = res->status;
    snprintf(r.reason, sizeof r.reason, "%.255s", res->msg);
  }
  return r;
}

/* What a stored point answers: what it answered when it ran (a stored
 * failed point keeps its status, its reason the message).  A point that
 * did not reach a steady state answers as its run did, a result that is
 * not steady (status GS_OK): no evaluator returns GS_ENOTSTEADY, the
 * simulation records it in its result (sim.h), so a stored GS_ENOTSTEADY
 * is always that.  For GS_ESOLVER and GS_EMODEL the store cannot tell a
 * failure the evaluator returned from one the result recorded; they
 * answer as returned failures. */
static void answer_stored(const store_point *sp, points_answer *a)
{
  a->done = 1;
  a->served = 1;
  a->r = sp->r; /* the stored subset: every column the outputs read (store.h) */
  a->wall_s = sp->wall_s;
  a->status = par_is_result_failure(sp->r.status) && sp->r.status != GS_ENOTSTEADY ? sp->r.status
                                                                                    : GS_OK;
  if (a->status != GS_OK) snprintf(a->msg, sizeof a->msg, "%s", sp->r.reason);
  else a->msg[0] = '\0';
}

/* What a run that is a result answers: what is stored of it. */
static void answer_run(const par_result *res, points_answer *a)
{
  a->done = 1;
  a->served = 0;
  a->status = res->status;
  a->r = stored_of(res);
  a->wall_s = res->wall_s;
  snprintf(a->msg, sizeof a->msg, "%.255s", res->msg);
}

static void count_answer(points_stats *st, const points_answer *a)
{
  st->answered++;
  if (a->served) st->served++;
  else st->simulated++;
  if (a->status != GS_OK || !a->r.steady) st->failed++;
}

/* 1 when items i and j have one store key (one model: points.h). */
static int same_point(const points_ws *w, int i, int j)
{
  const par_item *a = &w->items[i], *b = &w->items[j];
  return a->support == b->support && design_key_equal(&w->keys[i], &w->keys[j]) &&
         a->load == b->load && a->speed == b->speed;
}

/* Each item answered from the store where it holds it; of the rest, the
 * first of each store key to w->uniq, the others to it (w->rep). */
static gs_status serve(points_ws *w, int count, gs_error *err)
{
  w->nu = 0;
  for (int i = 0; i < count; i++) {
    const par_item *it = &w->items[i];
    w->rep[i] = i;
    if (w->store) {
      store_point sp;
      int found = 0;
      gs_status st = store_find_point(w->store, &w->keys[i], it->load, it->speed, it->support,
                                      &sp, &found, err);
      if (st != GS_OK) return st;
      if (found) {
        answer_stored(&sp, &w->ans[i]);
        count_answer(w->st, &w->ans[i]);
        w->rep[i] = -1;
        continue;
      }
    }
    for (int u = 0; u < w->nu; u++)
      if (same_point(w, w->uniq[u], i)) {
        w->rep[i] = w->uniq[u];
        break;
      }
    if (w->rep[i] == i) w->uniq[w->nu++] = i;
  }
  return GS_OK;
}

/* par_done_fn: a run that is a result (a failed point too, with its
 * status and reason) stored the moment it ends. */
static void store_one(void *ctx, int b, const par_result *res)
{
  points_ws *w = ctx;
  if (!w->store || w->store_st != GS_OK || !is_result(res)) return;
  const int i = w->uniq[w->b0 + b];
  store_point sp;
  memset(&sp, 0, sizeof sp);
  sp.key = w->keys[i];
  sp.load = w->items[i].load;
  sp.speed = w->items[i].speed;
  sp.support = w->items[i].support;
  sp.r = stored_of(res);
  sp.wall_s = res->wall_s;
  w->store_st = store_put_points(w->store, &sp, 1, &w->store_err);
}

/* Run the items w->uniq[b0 .. b0+nb-1] (nb <= GS_MAX_ENVELOPE) and answer
 * those that are results.  GS_OK; par's error; the first (in item order)
 * run that failed for a reason of the run; the first store error. */
static gs_status run_batch(points_ws *w, par_ctx *par, int b0, int nb, gs_error *err)
{
  for (int b = 0; b < nb; b++) w->bitems[b] = w->items[w->uniq[b0 + b]];
  w->b0 = b0;
  w->store_st = GS_OK;
  gs_error_clear(&w->store_err);
  const double t0 = gs_monotonic_s();
  gs_status st = par_evaluate_each(par, nb, w->bitems, w->bres, store_one, w, err);
  w->st->par_wall_s += gs_monotonic_s() - t0;
  if (st != GS_OK) return st;
  gs_status fault = GS_OK;
  for (int b = 0; b < nb; b++) {
    const par_result *res = &w->bres[b];
    const int i = w->uniq[b0 + b];
    /* a run stopped by the cancel flag is no result: left unanswered */
    if (!res->done || res->status == GS_EINTR || res->r.status == GS_EINTR) continue;
    if (!is_result(res)) {
      if (fault == GS_OK)
        fault = GS_FAIL(err, res->status, "point %d (load %g N, speed %g rad/s): %s", i + 1,
                        w->items[i].load, w->items[i].speed, res->msg);
      continue;
    }
    answer_run(res, &w->ans[i]);
    count_answer(w->st, &w->ans[i]);
    w->st->runs++;
    w->st->run_wall_s += res->wall_s;
  }
  if (fault != GS_OK) return fault;
  if (w->store_st != GS_OK) {
    if (err) *err = w->store_err;
    return w->store_st;
  }
  return GS_OK;
}

/* The items whose run has answered get its answer (not served, wall 0). */
static void copy_runs(points_ws *w, int count)
{
  for (int i = 0; i < count; i++) {
    const int r = w->rep[i];
    if (r < 0 || r == i || !w->ans[r].done || w->ans[i].done) continue;
    w->ans[i] = w->ans[r];
    w->ans[i].served = 0;
    w->ans[i].wall_s = 0.0;
    count_answer(w->st, &w->ans[i]);
  }
}

gs_status points_evaluate(par_ctx *par, opt_store *store, int count, const par_item *items,
                          const opt_key *keys, points_answer *ans, points_stats *stats,
                          points_progress_fn progress, void *progress_ctx, gs_error *err)
{
  points_stats local;
  points_stats *st_out = stats ? stats : &local;
  memset(st_out, 0, sizeof *st_out);
  for (int i = 0; i < count; i++) {
    ans[i].done = 0;
    ans[i].served = 0;
    ans[i].status = GS_OK;
    ans[i].wall_s = 0.0;
    ans[i].msg[0] = '\0';
  }
  if (count <= 0) return GS_OK;
  points_ws w = {.store = store, .items = items, .keys = keys, .ans = ans, .st = st_out};
  gs_status st = GS_OK;
  w.rep = gs_malloc((size_t)count * sizeof *w.rep);
  w.uniq = gs_malloc((size_t)count * sizeof *w.uniq);
  w.bitems = gs_malloc(GS_MAX_ENVELOPE * sizeof *w.bitems);
  w.bres = gs_malloc(GS_MAX_ENVELOPE * sizeof *w.bres);
  if (!w.rep || !w.uniq || !w.bitems || !w.bres) {
    st = GS_FAIL(err, GS_ENOMEM, "points: out of memory");
    goto cleanup;
  }
  if ((st = serve(&w, count, err)) != GS_OK) goto cleanup;
  if (progress) progress(progress_ctx, st_out);
  for (int b0 = 0; b0 < w.nu && !par_cancelled(par); b0 += GS_MAX_ENVELOPE) {
    const int nb = w.nu - b0 < GS_MAX_ENVELOPE ? w.nu - b0 : GS_MAX_ENVELOPE;
    st = run_batch(&w, par, b0, nb, err);
    copy_runs(&w, count);
    if (st != GS_OK) goto cleanup;
    if (progress) progress(progress_ctx, st_out);
  }
  for (int i = 0; i < count; i++)
    if (!ans[i].done) {
      st = GS_FAIL(err, GS_EINTR, "points: interrupted");
      break;
    }

cleanup:
  gs_free(w.rep);
  gs_free(w.uniq);
  gs_free(w.bitems);
  gs_free(w.bres);
  return st;
}
