/*
 * points.h - the one point-evaluation service of the optimiser
 * (optim/eval.c: a design's envelope points, the rigid baseline) and of
 * every study (studies/engine.c: a group of requests of one study hash).
 * Prefix points_.
 *
 * One call answers count points (par.h's work items, each with its store
 * key) of one model: every item of a call belongs to the store handed in
 * (one model hash), so two items with the same store key (design key,
 * load, speed, support) are the same run.  In this order:
 *
 *   1. each item looked up in the store (store_find_point); a point found
 *      is answered from it (served);
 *   2. of the rest, items equal by store key share one run (the first of
 *      them, in item order, runs; the others are answered as copies of it,
 *      not served, wall time 0);
 *   3. the runs go through par_evaluate_each (serial, OpenMP threads or
 *      MPI ranks, par.h) in batches of at most GS_MAX_ENVELOPE, in item
 *      order, the cancel flag of the par context checked before each
 *      batch;
 *   4. each run that is a result is stored the moment it ends
 *      (store_put_points, one point a transaction), so a killed run loses
 *      only the points in flight.
 *
 * The failed-point rule, one for the optimiser and every study: a run
 * that ended (GS_OK, steady or not, or a result failure: the model refused
 * the point's input, the solver failed, no steady state, a model error;
 * par_is_result_failure) is a result of that design and point, stored
 * with its status and reason (steady 0) and answered with them; a stored
 * failed point is answered as it was when it ran (its status, its reason
 * as message) and never runs again, so a resumed or repeated run gives the
 * same objective.  A run stopped by the cancel flag is no result: not
 * stored, not answered (done 0).  A run that failed for a reason of the
 * run (memory, I/O, an internal error) is no result either: the call fails
 * with its status, naming the point.  Why this one: a failure is
 * deterministic in the point's inputs (the store's key holds every one of
 * them), so simulating it again costs a run and changes nothing.
 *
 * What an answer holds is the same whether it ran or was served, apart
 * from the fields of sim_result the store does not keep (store.h's points
 * columns): a store hit gives the run's doubles to the bit.
 *
 * Nothing here prints; progress goes through the callback.
 */
#ifndef GS_POINTS_H
#define GS_POINTS_H

#include "optim/design.h"
#include "optim/par.h"
#include "optim/store.h"
#include "base/err.h"
#include "solve/sim.h"

/* The answer to one item. */
typedef struct points_answer {
  int done;             /* 1 when answered (served, run or copied)          */
  int served;           /* 1 when it came from the store                    */
  gs_status status;     /* GS_OK, or the result failure of the point        */
  sim_result r;         /* the result as stored (a failure's status and
                           message folded in: not steady, status, reason;
                           served: the store's subset of the fields)        */
  double wall_s;        /* wall time of its run, s (served: the stored one;
                           a copy: 0)                                       */
  char msg[256];        /* why it failed (status != GS_OK), else ""         */
} points_answer;

/* What one call did so far (every count over the call's items). */
typedef struct points_stats {
  int answered;         /* items answered                                   */
  int served;           /* of them, from the store                          */
  int simulated;        /* of them, run or copied from a run                */
  int failed;           /* of them, failed or not steady                    */
  int runs;             /* evaluator runs that ended                        */
  double run_wall_s;    /* the sum of those runs' wall times, s             */
  double par_wall_s;    /* wall time spent in par_evaluate_each, s          */
} points_stats;

/* Called after the store lookup and after each batch (with the counts so
 * far), from the calling thread.  May be NULL. */
typedef void (*points_progress_fn)(void *ctx, const points_stats *st);

/* Answer items[0..count-1] (keys[i]: item i's design key, zeros on the
 * rigid support) into ans[0..count-1], through store (NULL: no store,
 * every item runs) and par.  *stats (may be NULL) holds the counts on
 * every return.  Returns GS_OK when every item is answered; GS_EINTR
 * ("points: interrupted") when the cancel flag left some unanswered
 * (done 0); the status of a run that failed for a reason of the run (the
 * message names the point: "point I (load L N, speed W rad/s): ...");
 * GS_ESTORE from the store; GS_ENOMEM; par_evaluate_each's MPI errors.
 * What was answered before a failure stays answered. */
gs_status points_evaluate(par_ctx *par, opt_store *store, int count, const par_item *items,
                          const opt_key *keys, points_answer *ans, points_stats *stats,
                          points_progress_fn progress, void *progress_ctx, gs_error *err);

#endif
