/*
 * par.c - serial, OpenMP and MPI evaluation of the points of one design
 * (see par.h).
 */
#include "optim/par.h"
#include "base/alloc.h"
#include "base/util.h"

#include <mpi.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int par_is_result_failure(gs_status st)
{
  return st == GS_EINPUT || st == GS_ESOLVER || st == GS_ENOTSTEADY || st == GS_EMODEL;
}

#define PAR_TAG_WORK 11
#define PAR_TAG_RESULT 12
#define PAR_TAG_BASE 13   /* the base config of the items that follow      */

struct par_ctx {
  const gs_params *base;
  par_point_fn fn;
  void *fn_ctx;
  int jobs;                /* OpenMP threads                               */
  int mpi_size;            /* > 1: MPI mode (this is rank 0)               */
  volatile int *cancel;
  gs_params *work;         /* GS_MAX_ENVELOPE parameter copies             */
  int base_sent;           /* MPI: the workers hold this context's base    */
};

typedef struct par_msg_work {
  int index;               /* item index, -1 = stop                        */
  par_item item;
} par_msg_work;

typedef struct par_msg_result {
  int index;
  par_result res;
} par_msg_result;


void par_item_params(const gs_params *base, const par_item *it, gs_params *out)
{
  if (it->support == SUPPORT_GES) design_apply(base, &it->d, out);
  else *out = *base;
  fidelity_apply(out, &it->fid);
  out->model.support = (support_kind)it->support;
  out->operating.radial_load = it->load;
  out->operating.speed = it->speed;
}

/* Evaluate one item into res with the parameter workspace p. */
static void eval_one(par_point_fn fn, void *fn_ctx, const gs_params *base,
                     const par_item *it, gs_params *p, par_result *res)
{
  gs_error e;
  gs_error_clear(&e);
  memset(res, 0, sizeof *res);
  par_item_params(base, it, p);
  double t0 = gs_monotonic_s();
  res->status = fn(fn_ctx, p, &res->r, &e);
  res->wall_s = gs_monotonic_s() - t0;
  res->done = 1;
  if (res->status != GS_OK) snprintf(res->msg, sizeof res->msg, "%.511s", e.msg);
}

gs_status par_create(const gs_params *base, par_point_fn fn, void *fn_ctx, int jobs,
                     volatile int *cancel, par_ctx **out, gs_error *err)
{
  *out = NULL;
  par_ctx *c = gs_calloc(1, sizeof *c);
  if (!c) return GS_FAIL(err, GS_ENOMEM, "par: out of memory");
  c->work = gs_malloc(GS_MAX_ENVELOPE * sizeof *c->work);
  if (!c->work) {
    gs_free(c);
    return GS_FAIL(err, GS_ENOMEM, "par: out of memory");
  }
  c->base = base;
  c->fn = fn;
  c->fn_ctx = fn_ctx;
  c->jobs = jobs < 1 ? 1 : jobs;
  c->cancel = cancel;
  c->mpi_size = 1;
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (init && !fin) {
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (rank == 0 && size > 1) c->mpi_size = size;
  }
  *out = c;
  return GS_OK;
}

void par_destroy(par_ctx *c)
{
  if (!c) return;
  gs_free(c->work);
  gs_free(c);
}

int par_workers(const par_ctx *c)
{
  return c->mpi_size > 1 ? c->mpi_size - 1 : c->jobs;
}

int par_cancelled(const par_ctx *c)
{
  return c->cancel && *c->cancel;
}

/* The context's base config to every worker, once, before its first
 * items: a worker evaluates an item on the base it last received, so that
 * a context may hold any config (a study's group with other model keys, a
 * calibration's parameter point), not only the one the ranks loaded. */
static gs_status send_base(par_ctx *c, gs_error *err)
{
  if (c->base_sent) return GS_OK;
  for (int w = 1; w < c->mpi_size; w++)
    if (MPI_Send(c->base, (int)sizeof *c->base, MPI_BYTE, w, PAR_TAG_BASE, MPI_COMM_WORLD) !=
        MPI_SUCCESS)
      return GS_FAIL(err, GS_EINTERNAL, "par: MPI_Send of the config to rank %d failed", w);
  c->base_sent = 1;
  return GS_OK;
}

static gs_status evaluate_mpi(par_ctx *c, int count, const par_item *items, par_result *res,
                              par_done_fn on_done, void *done_ctx, gs_error *err)
{
  int next = 0, outstanding = 0;
  gs_status bs = send_base(c, err);
  if (bs != GS_OK) return bs;
  for (int w = 1; w < c->mpi_size && next < count && !par_cancelled(c); w++) {
    par_msg_work m;
    memset(&m, 0, sizeof m);
    m.index = next;
    m.item = items[next++];
    if (MPI_Send(&m, (int)sizeof m, MPI_BYTE, w, PAR_TAG_WORK, MPI_COMM_WORLD) != MPI_SUCCESS)
      return GS_FAIL(err, GS_EINTERNAL, "par: MPI_Send to rank %d failed", w);
    outstanding++;
  }
  while (outstanding > 0) {
    par_msg_result m;
    MPI_Status st;
    if (MPI_Recv(&m, (int)sizeof m, MPI_BYTE, MPI_ANY_SOURCE, PAR_TAG_RESULT, MPI_COMM_WORLD,
                 &st) != MPI_SUCCESS)
      return GS_FAIL(err, GS_EINTERNAL, "par: MPI_Recv failed");
    outstanding--;
    if (m.index < 0 || m.index >= count)
      return GS_FAIL(err, GS_EINTERNAL, "par: rank %d answered for item %d of %d",
                     st.MPI_SOURCE, m.index, count);
    res[m.index] = m.res;
    if (on_done) on_done(done_ctx, m.index, &res[m.index]);
    if (next < count && !par_cancelled(c)) {
      par_msg_work w;
      memset(&w, 0, sizeof w);
      w.index = next;
      w.item = items[next++];
      if (MPI_Send(&w, (int)sizeof w, MPI_BYTE, st.MPI_SOURCE, PAR_TAG_WORK, MPI_COMM_WORLD) !=
          MPI_SUCCESS)
        return GS_FAIL(err, GS_EINTERNAL, "par: MPI_Send to rank %d failed", st.MPI_SOURCE);
      outstanding++;
    }
  }
  return GS_OK;
}

gs_status par_evaluate_each(par_ctx *c, int count, const par_item *items, par_result *res,
                            par_done_fn on_done, void *done_ctx, gs_error *err)
{
  if (count < 0 || count > GS_MAX_ENVELOPE)
    return GS_FAIL(err, GS_EINTERNAL, "par: %d items (at most %d)", count, GS_MAX_ENVELOPE);
  for (int i = 0; i < count; i++) {
    res[i].done = 0;
    res[i].status = GS_OK;
    res[i].msg[0] = '\0';
  }
  if (c->mpi_size > 1) return evaluate_mpi(c, count, items, res, on_done, done_ctx, err);
  if (c->jobs <= 1 || count <= 1) {
    for (int i = 0; i < count && !par_cancelled(c); i++) {
      eval_one(c->fn, c->fn_ctx, c->base, &items[i], &c->work[i], &res[i]);
      if (on_done) on_done(done_ctx, i, &res[i]);
    }
    return GS_OK;
  }
  int threads = c->jobs < count ? c->jobs : count;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < count; i++) {
    if (par_cancelled(c)) continue;
    eval_one(c->fn, c->fn_ctx, c->base, &items[i], &c->work[i], &res[i]);
    /* one item at a time: on_done may write the store */
    if (on_done) {
#pragma omp critical(par_on_done)
      on_done(done_ctx, i, &res[i]);
    }
  }
  return GS_OK;
}

gs_status par_evaluate(par_ctx *c, int count, const par_item *items, par_result *res,
                       gs_error *err)
{
  return par_evaluate_each(c, count, items, res, NULL, NULL, err);
}

gs_status par_point_sim(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  return sim_run(p, (const sim_options *)ctx, r, err);
}

static int under_launcher(void)
{
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

gs_status par_mpi_init(int *argc, char ***argv, int *rank, int *size, gs_error *err)
{
  *rank = 0;
  *size = 1;
  if (!under_launcher()) return GS_OK;
  int init = 0, provided = 0;
  MPI_Initialized(&init);
  if (!init && MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    return GS_FAIL(err, GS_EINTERNAL, "MPI_Init failed");
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return GS_OK;
}

void par_mpi_finalize(void)
{
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (init && !fin) MPI_Finalize();
}

gs_status par_mpi_worker(const gs_params *base, par_point_fn fn, void *fn_ctx,
                         volatile int *cancel, gs_error *err)
{
  (void)cancel; /* passed to the evaluator through fn_ctx (sim_options) */
  gs_params *p = gs_malloc(sizeof *p);
  gs_params *cur = gs_malloc(sizeof *cur); /* the base rank 0 last sent */
  if (!p || !cur) {
    gs_free(p);
    gs_free(cur);
    return GS_FAIL(err, GS_ENOMEM, "par: out of memory");
  }
  *cur = *base;
  gs_status status = GS_OK;
  for (;;) {
    MPI_Status st;
    if (MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st) != MPI_SUCCESS) {
      status = GS_FAIL(err, GS_EINTERNAL, "par: worker MPI_Probe failed");
      break;
    }
    if (st.MPI_TAG == PAR_TAG_BASE) {
      if (MPI_Recv(cur, (int)sizeof *cur, MPI_BYTE, 0, PAR_TAG_BASE, MPI_COMM_WORLD, &st) !=
          MPI_SUCCESS) {
        status = GS_FAIL(err, GS_EINTERNAL, "par: worker MPI_Recv of the config failed");
        break;
      }
      continue;
    }
    par_msg_work m;
    if (MPI_Recv(&m, (int)sizeof m, MPI_BYTE, 0, PAR_TAG_WORK, MPI_COMM_WORLD, &st) !=
        MPI_SUCCESS) {
      status = GS_FAIL(err, GS_EINTERNAL, "par: worker MPI_Recv failed");
      break;
    }
    if (m.index < 0) break;
    par_msg_result r;
    memset(&r, 0, sizeof r);
    r.index = m.index;
    eval_one(fn, fn_ctx, cur, &m.item, p, &r.res);
    if (MPI_Send(&r, (int)sizeof r, MPI_BYTE, 0, PAR_TAG_RESULT, MPI_COMM_WORLD) != MPI_SUCCESS) {
      status = GS_FAIL(err, GS_EINTERNAL, "par: worker MPI_Send failed");
      break;
    }
  }
  gs_free(p);
  gs_free(cur);
  return status;
}

void par_mpi_stop_workers(void)
{
  int init = 0, fin = 0, rank = 0, size = 1;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (!init || fin) return;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank != 0) return;
  par_msg_work m;
  memset(&m, 0, sizeof m);
  m.index = -1;
  for (int w = 1; w < size; w++)
    MPI_Send(&m, (int)sizeof m, MPI_BYTE, w, PAR_TAG_WORK, MPI_COMM_WORLD);
}
