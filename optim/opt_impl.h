/*
 * opt_impl.h - what the files of the outer loop share (opt.c: the run;
 * eval.c: the evaluation engine; nlopt_strategy.c: opt_solve and the sweep
 * and global strategies, the only NLopt user; opt_io.c: history, best.json
 * and the JSON helpers).  Not for use outside optim/opt*.c, eval.c,
 * nlopt_strategy.c.  The files call downward only: nlopt_strategy.c ->
 * eval.c -> opt.c (opt_log), opt_io.c -> opt.c; eval.c answers a design's
 * points through the point service (points.h), which the studies share.
 */
#ifndef GS_OPT_IMPL_H
#define GS_OPT_IMPL_H

#include "optim/opt.h"
#include "optim/par.h"
#include "optim/points.h"

typedef struct opt_eval_rec {
  store_eval e;             /* what goes into the store                      */
  opt_design d;             /* the key's design                              */
  double lev[GS_MAX_ENVELOPE]; /* GES level per point, dB (NaN: failed)      */
  int ok[GS_MAX_ENVELOPE];     /* 1: that point was steady                   */
} opt_eval_rec;

/* A design's constraints as opt_check found them (the static model run
 * once per design and run: opt_eval_design takes them from here). */
typedef struct opt_check_rec {
  opt_key key;
  gs_status st;             /* con_evaluate's: GS_OK or a result failure    */
  char msg[104];            /* its message (the status words keep 100)      */
  con_values con;
} opt_check_rec;

/* Design keys to indices (open addressing, at most half full). */
typedef struct opt_key_map {
  struct opt_key_slot {
    opt_key key;
    int idx;                /* -1: empty                                     */
  } *slot;
  int cap, n;
} opt_key_map;

enum { STOP_NONE = 0, STOP_BUDGET, STOP_TIME, STOP_CANCEL, STOP_FATAL, STOP_CALLS };

struct opt_run {
  opt_setup s;
  gs_params base;           /* private copy of the base config               */
  opt_space space;
  par_ctx *par;
  int npts;
  envelope_point pts[GS_MAX_ENVELOPE];
  double w[GS_MAX_ENVELOPE];      /* weights used in the objective          */
  double max_load;                /* N                                      */
  double rigid_level[GS_MAX_ENVELOPE];
  int rigid_steady[GS_MAX_ENVELOPE];
  /* evaluations of this run, in order */
  opt_eval_rec *evals;
  int nevals, cap;
  int best;                       /* index into evals, -1 none              */
  opt_key_map eval_map;           /* key -> index into evals                */
  opt_check_rec *checks;          /* designs checked, not yet evaluated     */
  int nchecks, check_cap;
  opt_key_map check_map;          /* key -> index into checks               */
  double best_level[GS_MAX_ENVELOPE];
  int best_steady[GS_MAX_ENVELOPE];
  /* workspaces (allocated once) */
  gs_params *dp;
  par_item items[GS_MAX_ENVELOPE];  /* the points of one call of run_points */
  points_answer *ans;             /* their answers (GS_MAX_ENVELOPE)        */
  double lev[GS_MAX_ENVELOPE];    /* absolute GES levels of the design      */
  int ok[GS_MAX_ENVELOPE];
  double L[GS_MAX_ENVELOPE];      /* levels that enter the objective        */
  /* budgets and counters */
  int max_evals;
  int sim_designs;
  double sim_time;                /* s, sum of point wall times / workers   */
  long calls, max_calls;
  int simulations, served;
  int sub_start, sub_budget, sub_stop;
  int stop;
  gs_status fatal;
  gs_error ferr;
  double t0, sim_wall;
  char phase[64];
  int pg_base, pg_total;   /* progress of a stage: designs from pg_base on
                              of pg_total (0: the run's own budget)        */
};

/* opt.c: a log line through o->s.log (nothing without one). */
void opt_log(opt_run *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* opt.c: why the run stopped, in words (STOP_*). */
const char *opt_stop_text(int stop);

/* eval.c: the evaluation engine. */
int opt_cancelled(const opt_run *o);
/* The first fatal status and its error win; the run stops (STOP_FATAL). */
void opt_set_fatal(opt_run *o, gs_status st, const gs_error *e);
/* A status that is a property of the design or point (recorded as a failed
 * result) rather than of the run. */
int opt_is_result_failure(gs_status st);
/* The rigid support's level at every envelope point (o->rigid_level). */
gs_status opt_rigid_baseline(opt_run *o);
/* Design raw evaluated (quantised, looked up, constraints (those opt_check
 * found, else evaluated now), then the points) and recorded: its record
 * (valid until the next evaluation), or NULL when the run stopped before
 * it was evaluated; *f its objective, dB, penalised where infeasible or
 * failed (OPT_PENALTY_DB when not evaluated). */
const opt_eval_rec *opt_eval_design(opt_run *o, const opt_design *raw, double *f);
/* opt.c: the key maps: the index stored for k, or -1; k -> idx (k not
 * there yet): 0, or 1 out of memory; released with the run. */
int opt_key_map_find(const opt_key_map *m, const opt_key *k);
int opt_key_map_put(opt_key_map *m, const opt_key *k, int idx);
void opt_key_map_free(opt_key_map *m);

#endif
