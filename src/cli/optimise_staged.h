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

/* The final runs of a completed search: the chosen design at the config's
 * operating point on both supports (the design run: DIR/ges, DIR/rigid, as
 * `gesopt simulate --support both --out` writes them, with run_key.json:
 * what the run was of) and, with design.form_spread, under the six model
 * forms and on the rigid support (DIR/forms/forms.json with the "design"
 * it belongs to; the simulations through the stores of DIR/forms).
 *
 * All or nothing and resumable: optimise_final_run simulates into
 * DIR/design-run.part (a support whose DIR/SUB or staged folder already
 * holds this design's run is served, not simulated) and holds the spread;
 * optimise_final_commit, called only once the run's other outputs are
 * written, moves the runs into place, writes forms.json, removes a spread
 * or a design run of another design, and prints the design run's line.
 * An interrupted or failed final run replaces nothing. */
typedef struct optimise_final {
  int ran;              /* optimise_final_run was called                  */
  int staged[2];        /* DIR/design-run.part/{ges,rigid}: this design's */
  int current[2];       /* DIR/{ges,rigid} holds this design's run        */
  double level[2];      /* GES, rigid level, dB (NaN: not steady)         */
  json_t *forms;        /* forms.json to write, or NULL (no spread)       */
  char forms_line[2048];/* the spread's lines on stdout                   */
  double load, speed_rpm; /* the design run's operating point           */
  double window;        /* its window, revolutions                        */
  int slices;           /* its slices                                     */
  double level_scatter; /* design.level_scatter, for its verdict          */
} optimise_final;

/* GS_EINTR when the stop flag ended it, GS_ENOMEM / GS_EIO / a solver's
 * error otherwise (err: "design run (ges): ...").  *f is zeroed first. */
gs_status optimise_final_run(const gs_params *p, const opt_design *best, const char *dir, int jobs,
                             volatile int *stop, FILE *logf, cli_progress *pg, optimise_final *f,
                             gs_error *err);

/* See above; *f as optimise_final_run left it (zeroed when it did not
 * run: then only another design's runs and spread are removed).  Each file
 * put in place is added to w. */
gs_status optimise_final_commit(const opt_design *best, const char *dir, optimise_final *f,
                                FILE *logf, cli_wrote *w, gs_error *err);

void optimise_final_free(optimise_final *f);

/* Test build: 1 when GESOPT_TEST_DESIGN_RUN=1, so that a run on the
 * analytic objective still has its (real) design run and spread; 0 in the
 * release build. */
int optimise_test_design_run(void);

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
