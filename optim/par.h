/*
 * par.h - parallel evaluation of the operating points of one design.
 *
 * A work item is (design, radial load, speed, support, fidelity); the point's
 * parameters are the base config with the design applied (GES support only;
 * the rigid support ignores the design), the fidelity (fidelity.h) and the
 * operating point written into
 * p->operating (par_item_params, the one place that does this, used by every
 * path).  Three dispatchers give the same results in the same order:
 *
 *   serial     jobs = 1;
 *   OpenMP     jobs > 1: `omp parallel for schedule(dynamic, 1)` over the
 *              items; each evaluation owns its parameter copy (and sim_run
 *              its SUNDIALS context); the store is written inside the
 *              loop only through par_evaluate_each's on_done, one item at
 *              a time;
 *   MPI        when the process runs under an MPI launcher with more than one
 *              rank: rank 0 drives the optimiser and the store and sends
 *              work items (MPI_Send of a packed struct, MPI_BYTE: the ranks
 *              must share one architecture) to ranks 1..N-1, which evaluate
 *              them (par_mpi_worker) and send back the packed result.
 *              Before a context's first items rank 0 sends its base config
 *              (the whole gs_params, which holds no pointers), and a
 *              worker evaluates on the base it last received: a context
 *              may hold any config, not only the one the ranks loaded.
 *
 * Cancellation: *cancel (set by a signal handler) is checked before each
 * item; items not started are returned with done = 0.
 */
#ifndef GS_PAR_H
#define GS_PAR_H

#include "optim/design.h"
#include "optim/fidelity.h"
#include "base/err.h"
#include "physics/params.h"
#include "solve/sim.h"

/* One point evaluation: the real one calls sim_run (par_point_sim), tests
 * plug analytic ones.  Same contract as sim_run: GS_OK when r holds a
 * result (steady or not); an error status for what is not a result.  Must be
 * thread-safe (it is called from OpenMP threads). */
typedef gs_status (*par_point_fn)(void *ctx, const gs_params *p, sim_result *r,
                                  gs_error *err);

typedef struct par_item {
  opt_design d;         /* design (ignored on the rigid support)            */
  double load;          /* radial load, N                                   */
  double speed;         /* inner ring speed, rad/s                          */
  int support;          /* support_kind                                     */
  opt_fidelity fid;     /* stage fidelity (zeros: the base config's)        */
} par_item;

typedef struct par_result {
  int done;             /* 1 when the evaluator ran on this item            */
  gs_status status;     /* its return status                                */
  double wall_s;        /* wall time of the evaluation, s                   */
  sim_result r;
  char msg[512];        /* first line(s) of its error message               */
} par_result;

/* A status that is a property of the design or point (a failed result:
 * GS_EINPUT, GS_ESOLVER, GS_ENOTSTEADY, GS_EMODEL) rather than of the run
 * (memory, I/O, MPI, an internal error, the cancel flag).  The rule built
 * on it, what is stored and answered for a failed point, is the point
 * service's (optim/points.h), the one of the optimiser and the studies. */
int par_is_result_failure(gs_status st);

typedef struct par_ctx par_ctx;

/* jobs: OpenMP threads (>= 1).  The MPI mode is chosen when MPI is
 * initialised with more than one rank and this is rank 0.  cancel may be
 * NULL. */
gs_status par_create(const gs_params *base, par_point_fn fn, void *fn_ctx, int jobs,
                     volatile int *cancel, par_ctx **out, gs_error *err);
void par_destroy(par_ctx *c);

/* Number of parallel workers (threads, or MPI worker ranks). */
int par_workers(const par_ctx *c);

/* 1 when the context's cancel flag is set (0 without one). */
int par_cancelled(const par_ctx *c);

/* Evaluate count <= GS_MAX_ENVELOPE items into res[0..count-1].  Returns
 * GS_OK (see res[i].done and .status) or an MPI communication error. */
gs_status par_evaluate(par_ctx *c, int count, const par_item *items, par_result *res,
                       gs_error *err);

/* Called for each item as soon as its evaluation ends (res->done says
 * whether it ran), one call at a time (an OpenMP critical section; on the
 * MPI root as the result arrives), so that it may write the store: a
 * killed run then loses only the items in flight. */
typedef void (*par_done_fn)(void *ctx, int index, const par_result *res);

/* par_evaluate with on_done (may be NULL) called for each item as it
 * finishes. */
gs_status par_evaluate_each(par_ctx *c, int count, const par_item *items, par_result *res,
                            par_done_fn on_done, void *done_ctx, gs_error *err);

/* Parameters of one item (see top). */
void par_item_params(const gs_params *base, const par_item *it, gs_params *out);

/* The real evaluator: sim_run(p, (const sim_options *)ctx, r, err). */
gs_status par_point_sim(void *ctx, const gs_params *p, sim_result *r, gs_error *err);

/* MPI.  par_mpi_init initialises MPI only when the process was started by
 * an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the
 * environment); otherwise *rank = 0, *size = 1 and MPI is not touched. */
gs_status par_mpi_init(int *argc, char ***argv, int *rank, int *size, gs_error *err);
/* Finalise if initialised (no-op otherwise). */
void par_mpi_finalize(void);
/* Worker loop of ranks >= 1: evaluate items from rank 0 until it sends
 * stop, each on the base config rank 0 last sent (base until the first). */
gs_status par_mpi_worker(const gs_params *base, par_point_fn fn, void *fn_ctx,
                         volatile int *cancel, gs_error *err);
/* Rank 0: tell every worker to leave par_mpi_worker (no-op without MPI). */
void par_mpi_stop_workers(void);

#endif
