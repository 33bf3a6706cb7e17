/*
 * opt.h - the NLopt outer loop (shared/MODEL.md section 13): search n, H, H'
 * and alpha to minimise the aggregated vibration level over the duty
 * envelope, subject to the constraints of constraints.h.
 *
 * One evaluation of a design x (NLopt works in unit coordinates, design.h):
 *   1. round x to its store key and evaluate at the key's design (so every
 *      number is reproducible from the store); a design already evaluated in
 *      this run is answered from memory (no budget used);
 *   2. apply it to a COPY of the base gs_params;
 *   3. constraints, static ones included, BEFORE any simulation.  An
 *      infeasible design is never simulated; its objective is
 *          OPT_PENALTY_DB + OPT_PENALTY_SLOPE_DB * sum max(0, g_i)
 *      (dB; g_i normalised, constraints.h): far above every feasible value
 *      and growing with the violation, so a derivative-free method is pushed
 *      back towards the feasible side.  The penalty is used for every
 *      algorithm (constraints are not handed to NLopt: COBYLA / ISRES /
 *      AUGLAG would still ask for the objective at infeasible points, which
 *      must not be simulated);
 *   4. the envelope points (load, speed, weight; an empty envelope means the
 *      single point p->operating with weight 1): each is looked up in the
 *      store and simulated only when absent (in parallel, par.h); new
 *      results are stored in one transaction after the parallel loop;
 *   5. aggregation (objective.h), per point L_GES or, with
 *      design.relative_to_rigid, L_GES - L_rigid.  A point that failed or
 *      did not become steady gets the largest steady level of the same design
 *      plus design.failure_penalty dB; a design with no steady point gets
 *      OPT_PENALTY_DB + failure_penalty.  NLopt never sees a NaN.
 * The rigid-support levels are design independent: they are simulated (or
 * served from the store) once per point at the start of every run, used for
 * relative_to_rigid and reported in best.json; a point whose rigid run fails
 * is left out of a relative objective.
 *
 * Integer n (design.strategy):
 *   INT_SWEEP (default): f(n) = the optimum of a continuous NLopt problem
 *     in the free ones of (H, H', alpha) at fixed n, warm-started from the
 *     optimum of the nearest n already solved (the start values for the
 *     first).  n is searched by golden section over [n_min, n_max] (f(n)
 *     assumed unimodal: the seed's level falls then rises with n, minimum
 *     near 24), the last bracket (<= 4 values) is solved outright, and then
 *     the neighbours of the best n are solved until the best n beats both
 *     (so a wrong unimodality guess is corrected locally).  Budget-aware:
 *     with N values of n about log_1.618(N) + 3 problems are solved (7 for
 *     n = 16..32, instead of 17 for a full sweep); each may simulate at most
 *     max(4 (m + 1), remaining / problems left) designs (m free continuous
 *     variables, remaining = what is left of max_evaluations).  When only n
 *     is free, every n is evaluated (a scan).
 *   INT_GLOBAL: one global NLopt problem over all free variables with n
 *     decoded from its unit coordinate inside the objective (equal cells).
 *   INT_STAGED (the config default): driven by optim/stage.h through
 *     opt_begin / opt_evaluate below; opt_solve runs it as INT_SWEEP.
 * Algorithms: design.algorithm (default LN_SBPLX for INT_SWEEP, GN_DIRECT_L
 * for INT_GLOBAL), design.local_algorithm for MLSL / AUGLAG (default
 * LN_SBPLX), names as NLopt writes them (nlopt_algorithm_from_string);
 * gradient-based ones (LD_*, GD_*) are refused.  NLopt's random algorithms
 * are seeded with design.seed (nlopt_srand) before every problem.
 * Stopping: design.xtol_rel (in unit coordinates, also used as an absolute
 * tolerance there), design.ftol_abs (dB), design.max_evaluations (designs
 * simulated, counted over the whole run; infeasible and repeated designs are
 * free), design.max_time (s of simulation time: the sum of the points' wall
 * times divided by the number of parallel workers, as recorded in the store,
 * so a resumed run stops where an uninterrupted one would).
 * design.initial_step is relative to the bound widths: keep it well above
 * the objective's noise (the simulated level is noisy at about 0.05-0.1 dB:
 * a step of 0.1-0.25 of the range moves the level by much more than that).
 *
 * Resume: with a store that already holds results, the run replays from the
 * start; the optimiser is deterministic (same config, same seed) and every
 * result found in the store is served from it, so a killed and resumed run
 * ends with the same best design as an uninterrupted one and re-simulates
 * nothing that was stored.
 *
 * Prefix opt_: one module in four files, each named here by what it
 * defines: opt.c (opt_create, opt_destroy, opt_check_params, the
 * accessors), eval.c (opt_begin, opt_evaluate, opt_check, opt_outcome_of,
 * opt_levels_objective, opt_set_*), nlopt_strategy.c (opt_solve,
 * opt_nlopt_check: the only NLopt user of the outer loop) and opt_io.c
 * (opt_write_history, opt_history_*, opt_best_json, opt_write_best,
 * opt_json_*).
 */
#ifndef GS_OPT_H
#define GS_OPT_H

#include "optim/constraints.h"
#include "optim/design.h"
#include "optim/fidelity.h"
#include "base/err.h"
#include "optim/par.h"
#include "physics/params.h"
#include "optim/store.h"

#include <jansson.h>
#include <stdio.h>

#define OPT_PENALTY_DB 200.0        /* objective floor of infeasible designs, dB */
#define OPT_PENALTY_SLOPE_DB 100.0  /* dB per unit of normalised violation       */

typedef struct opt_progress {
  int evaluations;          /* distinct designs evaluated so far              */
  int simulated_designs;    /* of those, feasible ones (the budget's count)   */
  int max_evaluations;      /* budget                                         */
  int simulations;          /* point simulations run by this process          */
  int served;               /* point results served from the store            */
  double best;              /* best objective so far, dB                      */
  int best_feasible;
  opt_design best_design;
  double last;              /* last objective, dB                             */
  opt_design last_design;
  double sec_per_eval;      /* wall s per simulated design (this process)     */
  double elapsed_s;         /* wall s since opt_solve began                   */
  double time_left_s;       /* estimate against the budget (evals or time)    */
  const char *phase;        /* "rigid", "scan", "sweep n=23", "global"        */
} opt_progress;

typedef void (*opt_progress_fn)(void *ctx, const opt_progress *p);
typedef void (*opt_log_fn)(void *ctx, const char *line);

typedef struct opt_setup {
  const gs_params *base;    /* base config (copied; design applied to copies) */
  par_point_fn point_fn;    /* point evaluator (par_point_sim or a test one)  */
  void *point_ctx;
  opt_static_fn static_fn;  /* static evaluator (opt_static_ges or a test one)*/
  void *static_ctx;
  opt_store *store;         /* evaluation store, or NULL (memory only)        */
  int jobs;                 /* OpenMP threads for the points of a design      */
  volatile int *cancel;     /* non-zero: stop after the current point         */
  opt_progress_fn progress; /* may be NULL; called after every evaluation     */
  opt_log_fn log;           /* may be NULL; one line per event                */
  void *cb_ctx;             /* for progress and log                           */
  opt_fidelity fid;         /* simulation fidelity (zeros: the base config's);
                               applied to the private copy of base and sent
                               with every work item                          */
} opt_setup;

typedef struct opt_point_report {
  double load;              /* N                                              */
  double speed;             /* rad/s                                          */
  double weight;
  double level_dB;          /* best design (NaN when it failed)               */
  int steady;
  double rigid_level_dB;    /* rigid support (NaN when it failed)             */
  int rigid_steady;
} opt_point_report;

typedef struct opt_result {
  int found;                /* 1 when at least one design was evaluated       */
  opt_design best;          /* best design (the store key's value)            */
  double objective;         /* its objective, dB                              */
  int feasible;             /* 0 when no feasible design was found            */
  con_values con;           /* its constraints                                */
  char status[128];         /* its evaluation status                          */
  int evaluations;          /* distinct designs                               */
  int simulated_designs;    /* feasible designs (budget count)                */
  int simulations;          /* point simulations run by this process          */
  int served;               /* point results served from the store            */
  int interrupted;          /* 1 when stopped by *cancel (resumable)          */
  char stop_reason[128];
  int point_count;
  opt_point_report point[GS_MAX_ENVELOPE];
  char algorithm[32];       /* the NLopt algorithm opt_solve ran ("": none,
                               as for the staged strategy)                  */
} opt_result;

typedef struct opt_run opt_run;

/* Validate the design space and envelope; allocate.  GS_EINPUT for bad
 * settings.  The NLopt algorithms are opt_solve's (opt_nlopt_check). */
gs_status opt_create(const opt_setup *s, opt_run **out, gs_error *err);

/* The design section's checks of opt_create without a run: the design
 * box (design_space_init).  GS_EINPUT naming the key; for a command to
 * refuse a config before it creates anything on disk. */
gs_status opt_check_params(const gs_params *p, gs_error *err);
/* nlopt_strategy.c: the NLopt algorithms of an NLopt strategy (sweep,
 * global): design.algorithm and design.local_algorithm known,
 * derivative-free, the local one local.  GS_OK for a staged run, which uses
 * neither (the keys stay accepted); else GS_EINPUT naming the key. */
gs_status opt_nlopt_check(const gs_params *p, gs_error *err);
void opt_destroy(opt_run *o);

/* nlopt_strategy.c: run the optimisation (the NLopt strategy of
 * design.strategy; INT_STAGED runs as INT_SWEEP).  GS_OK at a normal end
 * (budget, tolerance), GS_EINPUT for an algorithm opt_nlopt_check refuses
 * (before anything runs), GS_EINTR when *cancel stopped it (res holds the
 * best so far), another status for a failure that is not a result (store,
 * memory, MPI). */
gs_status opt_solve(opt_run *o, opt_result *res, gs_error *err);

/* ---- one design at a time (the staged strategy, optim/stage.h) ----------
 * opt_begin simulates (or serves) the rigid support at every envelope point;
 * opt_evaluate then evaluates one design exactly as the built-in strategies
 * do (key rounding, constraints, store, parallel points, aggregation) and
 * returns what was found.  The budget design.max_evaluations of the run's
 * config still applies (GS_EINTERNAL when it is used up). */
/* How an evaluation ended; its status words (history.csv, the store) begin
 * with the outcome's word: "ok", "partial: ...", "failed: ...", "static
 * failed: ...", "infeasible: ...". */
typedef enum opt_outcome {
  OPT_OUTCOME_OK = 0,        /* every point steady                           */
  OPT_OUTCOME_PARTIAL,       /* some points not steady (penalised)           */
  OPT_OUTCOME_FAILED,        /* no point steady                              */
  OPT_OUTCOME_STATIC_FAILED, /* the static constraint evaluation failed      */
  OPT_OUTCOME_INFEASIBLE     /* a constraint violated: not simulated         */
} opt_outcome;

/* The outcome of status words (a store written by an earlier run keeps only
 * the words); OPT_OUTCOME_FAILED for words of none of the forms. */
opt_outcome opt_outcome_of(const char *status);
/* The status words after the outcome's word ("stress" of "infeasible:
 * stress"); the whole text for words of none of the forms. */
const char *opt_outcome_detail(const char *status);

typedef struct opt_eval_info {
  int complete;             /* 1 when the design has a result               */
  int is_new;               /* 1 when first evaluated by this call          */
  opt_design d;             /* the key's design                              */
  double objective;         /* dB, penalised where infeasible or failed     */
  int feasible;
  opt_outcome outcome;      /* how it ended (the first word of status)       */
  char status[128];
  con_values con;
  double level_dB[GS_MAX_ENVELOPE]; /* per envelope point, NaN where failed */
  int steady[GS_MAX_ENVELOPE];
} opt_eval_info;

/* The objective, as the optimiser computes it for a design, of the levels
 * level[i] (ok[i] 1: steady) at o's envelope points: relative to o's rigid
 * levels when design.relative_to_rigid, a point that is not steady at the
 * largest steady one plus design.failure_penalty_dB, none steady
 * OPT_PENALTY_DB + the penalty; why[i] (or NULL) the reason a point is not
 * steady, for status ("ok", "partial: ...", "failed: ...").  Used by the
 * evaluation itself and by the model-form spread over the envelope, which
 * must aggregate alike.  GS_OK, or obj_aggregate's error. */
gs_status opt_levels_objective(const opt_run *o, const double *level, const int *ok,
                               const char *const *why, double *f, char *status,
                               size_t status_len, gs_error *err);

/* GS_OK, GS_EINTR (cancelled) or the fatal status. */
gs_status opt_begin(opt_run *o, gs_error *err);
/* opt_begin with the rigid levels of from (begun, same envelope) instead
 * of o's own rigid runs: for a run whose rigid support is the same model
 * as from's (design.scenarios that change only what the rigid support
 * does not read).  GS_OK, or GS_ESOLVER when no point is left. */
gs_status opt_begin_shared(opt_run *o, const opt_run *from, gs_error *err);
/* GS_OK with *info; GS_EINTR when cancelled; another status when fatal. */
gs_status opt_evaluate(opt_run *o, const opt_design *d, opt_eval_info *info, gs_error *err);
/* Whether the design at d's key satisfies the constraints (constraints.h:
 * geometry and the static model), without simulating or recording it:
 * *feasible 1 or 0 (0 also when the static model fails for it).  GS_OK, or
 * a fatal status of the static evaluator. */
gs_status opt_check(opt_run *o, const opt_design *d, int *feasible, gs_error *err);
/* best.json pieces shared by the optimisers (opt_io.c, stage.c): a real, or
 * null when it is not finite; a design as its grid decimals (design.h:
 * read back by the config loader they give the very doubles the design
 * was evaluated at); j written to path atomically (fileio.h: an earlier
 * file stays whole when the write fails), indented, reals to 17 digits,
 * with a final newline; j is released. */
json_t *opt_json_real(double v);
json_t *opt_json_design(const opt_design *d);
gs_status opt_json_write(json_t *j, const char *path, gs_error *err);
/* Allow `designs` more simulated designs from now (progress lines and the
 * budget stop use it). */
void opt_set_budget(opt_run *o, int designs);
/* The phase named in progress and log lines ("screen", "search", ...). */
void opt_set_phase(opt_run *o, const char *phase);
/* The progress lines count the designs simulated from now on against
 * `designs`, a stage's own budget (its count and ETA), not the run's total
 * or its cap on proposals; designs <= 0: the run's budget again. */
void opt_set_progress(opt_run *o, int designs);
/* Envelope points, rigid levels (after opt_begin) and their count; any
 * output may be NULL. */
int opt_points(const opt_run *o, envelope_point *pts, double *rigid_level, int *rigid_steady);
/* The weights used in the objective (a relative objective drops points
 * whose rigid run failed). */
const double *opt_weights(const opt_run *o);
const opt_space *opt_get_space(const opt_run *o);
/* The run's parameters (base config with its fidelity applied). */
const gs_params *opt_get_params(const opt_run *o);
/* Point simulations run, served from the store, wall s in simulations. */
void opt_counts(const opt_run *o, int *simulations, int *served, double *sim_wall_s);

/* history.csv: every evaluation of this run in order (index, n, H_mm,
 * Hp_mm, alpha_deg, objective_dB, g_<constraint>..., feasible, status). */
gs_status opt_write_history(const opt_run *o, const char *path, gs_error *err);

/* One history.csv header (no newline) and one row (no newline), for the
 * staged strategy's history, which appends its own columns.  critical: 1
 * adds the g_critical_speed column (opt_history_critical: only when the
 * config's rotor constraint is on, so that other histories keep their
 * columns). */
int opt_history_critical(const gs_params *p);
void opt_history_header(FILE *f, int critical);
void opt_history_row(FILE *f, int index, const opt_design *d, double objective,
                     const con_values *con, int critical, int feasible, const char *status);

/* best.json's "constraints" (each one as con_describe states it: value,
 * limit, unit, load case, pass, margin_percent, active, g; and "static":
 * the static response with its load case) of design d on base, and its
 * "at_bound" list (verdict_at_bound: variable, side, value, bound, unit,
 * key, words).  New references. */
json_t *opt_json_constraints(const gs_params *base, const opt_design *d, const con_values *cv);

/* The same object for a design already in p (p->ges), its constraints cv
 * checked at the load fmax (N): what best.json, forms.json and stiffness
 * --json write for each constraint (con_describe), and the static
 * response when cv->static_done. */
json_t *opt_json_con_values(const gs_params *p, double fmax, const con_values *cv);
json_t *opt_json_at_bound(const opt_space *sp, const opt_design *d);

/* best.json's object (a new reference; NULL with err out of memory):
 * design, objective, counts, strategy, the NLopt algorithm when one ran
 * (res->algorithm), per point level and rigid level and difference_dB =
 * L_GES - L_rigid, the verdict (own_verdict, taken, when not NULL: the staged
 * strategy's own; else the objective's aggregation against the rigid
 * support), constraints, at_bound and, with a rotor, its chain.  The one
 * builder of best.json: a strategy adds its own fields to it, the tail of
 * `gesopt optimise` the design run, and it is written once
 * (opt_json_write). */
json_t *opt_best_json(const opt_run *o, const opt_result *res, json_t *own_verdict, gs_error *err);
/* opt_best_json written to path (opt_json_write: atomically). */
gs_status opt_write_best(const opt_run *o, const opt_result *res, const char *path,
                         gs_error *err);

#endif
