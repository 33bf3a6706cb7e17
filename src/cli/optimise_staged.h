/*
 * optimise_staged.h - the staged strategy of `gesopt optimise`
 * (optim/stage.h): run the stages, write history.csv and best.json, the
 * design run and the report, and print the summary with the verdict.
 */
#ifndef GS_OPTIMISE_STAGED_H
#define GS_OPTIMISE_STAGED_H

#include "optim/stage.h"
#include "cli/cli.h"
#include "optim/opt.h"
#include "optim/store.h"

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
  int use_test;             /* analytic objective: no design run             */
  opt_progress_fn progress;
  opt_log_fn on_log;
  void *cb_ctx;
  int tty;
} optimise_ctx;

/* Exit status as cmd_optimise's. */
int optimise_staged(const optimise_ctx *x);

/* The chosen design at p's operating point on the GES and the rigid support
 * (DIR/ges, DIR/rigid); defined in cmd_optimise.c. */
void optimise_design_run(const gs_params *p, const opt_design *best, const char *dir,
                         volatile int *stop, FILE *logf);

/* The chosen design under the six model forms and on the rigid support at
 * p's operating point (studies/forms.h), into DIR/forms (forms.json and
 * its stores), on jobs threads; defined in cmd_optimise.c.  A failure is
 * told, not fatal. */
void optimise_forms_spread(const gs_params *p, const opt_design *best, const char *dir, int jobs,
                           volatile int *stop, FILE *logf);

/* The chosen design's envelope objective and verdict under each of the six
 * model forms into res->form (optimise_forms.c): the config's own form from
 * the confirmed levels, the others simulated at the confirmation fidelity
 * into DIR/forms.  GS_OK, GS_EINTR, or the study engine's error (res->nforms
 * is then 0). */
gs_status optimise_envelope_spread(const optimise_ctx *x, const stage_run *run, stage_result *res,
                                   gs_error *err);
/* Its table and sentence on stdout (nothing when it was not run). */
void optimise_print_envelope_spread(const stage_result *res);

#endif
