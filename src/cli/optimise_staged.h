/*
 * optimise_staged.h - the staged strategy of `gesopt optimise`
 * (optim/stage.h): run the stages, write history.csv and best.json, the
 * design run and the report, and print the summary with the verdict.
 */
#ifndef GS_OPTIMISE_STAGED_H
#define GS_OPTIMISE_STAGED_H

#include "optim/stage.h"
#include "cli/cli.h"
#include "cli/optimise_final.h"
#include "optim/opt.h"
#include "optim/store.h"
#include "cli/provenance.h"

#include <jansson.h>

#include <stdio.h>

typedef struct optimise_ctx {
  const gs_params *p;       /* loaded config                                 */
  const cli_common *c;      /* FILE and --set, for the resume command        */
  const char *dir;          /* run folder                                    */
  opt_store *store;         /* DIR/store.sqlite (the config's model hash)    */
  const char *config_json;
  FILE *log;                /* DIR/log.txt                                   */
  int jobs;
  volatile int *stop;
  par_point_fn point_fn;
  void *point_ctx;
  opt_static_fn static_fn;
  unsigned long long hash_salt;
  int use_test;             /* analytic objective                            */
  int design_run;           /* 1: the final runs (optimise_final_run)        */
  cli_wrote *wrote;         /* what was written, for the "wrote" line        */
  opt_progress_fn progress;
  opt_log_fn on_log;
  void *cb_ctx;
  int tty;
  cli_progress *pg;         /* the progress line of the runs after the
                               optimisation (spread, damping, design run)   */
} optimise_ctx;

/* Exit status as cmd_optimise's. */
int optimise_staged(const optimise_ctx *x);

/* The chosen design's envelope objective and verdict under each of the six
 * model forms into res->form (optimise_forms.c): the config's own form from
 * the confirmed levels, the others simulated at the confirmation fidelity
 * into DIR/forms.  GS_OK, GS_EINTR, or the study engine's error (res->nforms
 * is then 0). */
gs_status optimise_envelope_spread(const optimise_ctx *x, const stage_run *run, stage_result *res,
                                   gs_error *err);
/* Its table and sentence on stdout (nothing when it was not run), each
 * form's failing constraints stated as con_describe states them (the
 * chosen design applied to run's confirmation config under that form). */
void optimise_print_envelope_spread(const stage_run *run, const stage_result *res);

/* After optimise_envelope_spread (res->nforms > 0): the break-even support
 * damping of every form over the envelope at the screening fidelity
 * (optimise_damping.c), into res->form[].damping and res->damping_*, and
 * the spread's sentence again with it.  GS_OK, GS_EINTR, or the study
 * engine's error (res->damping_searched 0). */
gs_status optimise_envelope_damping(const optimise_ctx *x, const stage_run *run,
                                    stage_result *res, gs_error *err);

#endif
