/*
 * optimise_final.h - the tail of `gesopt optimise`, one for the staged and
 * the NLopt strategies: the final runs of a completed search (the design
 * run and the model-form spread at the operating point), the outputs
 * (history.csv, best.json built once and written once, best.yaml,
 * config.json, the final runs put in place, report.html) and the lines of
 * the run's end (where the results are, the resume command).  Prefix
 * optimise_final_ for the final runs, optimise_ for the tail.
 */
#ifndef GS_OPTIMISE_FINAL_H
#define GS_OPTIMISE_FINAL_H

#include "cli/cli.h"
#include "cli/progress.h"
#include "optim/design.h"
#include "optim/verdict.h"
#include "physics/params.h"

#include <jansson.h>
#include <stdio.h>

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
 * optimise_final_json adds the design run's "design_run" (its one
 * operating point and verdict) to best.json's object before it is written;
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
  int verdict_done;     /* optimise_final_json made v                     */
  verdict v;            /* the design run's verdict (best.json's and the
                           line optimise_final_commit prints)            */
} optimise_final;

/* GS_EINTR when the stop flag ended it, GS_ENOMEM / GS_EIO / a solver's
 * error otherwise (err: "design run (ges): ...").  *f is zeroed first. */
gs_status optimise_final_run(const gs_params *p, const opt_design *best, const char *dir, int jobs,
                             volatile int *stop, FILE *logf, cli_progress *pg, optimise_final *f,
                             gs_error *err);

/* best.json's "design_run" added to best (when the design run is there:
 * this design's run simulated or already in place); nothing otherwise.
 * GS_OK, or GS_ENOMEM. */
gs_status optimise_final_json(optimise_final *f, json_t *best, gs_error *err);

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

/* What the tail of one strategy's run writes, and how. */
typedef struct optimise_tail {
  const gs_params *p;       /* loaded config (the design run's settings)     */
  const char *dir;          /* run folder                                    */
  const opt_design *best;   /* the chosen design                             */
  int found;                /* 1: a design was evaluated                     */
  int final_runs;           /* 1: the final runs belong to this run (a
                               completed search runs them)                  */
  int jobs;
  volatile int *stop;
  FILE *log;                /* DIR/log.txt                                   */
  cli_progress *pg;         /* the final runs' progress line                 */
  cli_wrote *wrote;         /* what was written, for the "wrote" line        */
  char *status;             /* the result's status and interrupted flag:     */
  size_t status_len;        /*   a failed design run marks them (best.json   */
  int *interrupted;         /*   is then not a completed, nor an ok, result) */
  /* history.csv to path; best.json's object (a new reference, NULL with
   * err on failure), both of ctx */
  gs_status (*write_history)(const void *ctx, const char *path, gs_error *err);
  json_t *(*best_json)(const void *ctx, gs_error *err);
  const void *ctx;
  const char *skipped;      /* NULL, or why the final runs were skipped:    */
  const char *skipped_log;  /*   the lines (stderr, log.txt) said after the
                                 outputs, before the report                 */
  const char *stores;       /* the stores' file names, for the messages     */
} optimise_tail;

/* After the search ended with *st (*err): the final runs of a completed
 * search (an interruption or failure there makes the run interrupted or
 * failed: *st, *err), then, when *write_out (a completed run, or one that
 * did not complete in a folder without a completed result), history.csv,
 * best.json (t->best_json's object, the design run added, written once and
 * atomically), best.yaml and config.json, the final runs put in place (a
 * completed run only) and the report.  Each file is added to t->wrote once
 * written.  The outputs' status; a failure is in *werr, told here. */
gs_status optimise_tail_write(const optimise_tail *t, gs_status *st, gs_error *err,
                              int *write_out, gs_error *werr);

/* "results in DIR/ ..." on stdout: where the results are, or that they
 * were left as they were (write_out 0). */
void optimise_print_results(const char *dir, gs_status st, int write_out, gs_status wst);

/* The end of a run that stopped with st (err): interrupted, the resume
 * command on stderr (c's FILE and --set, --jobs when > 1; stores: the
 * stores' file names), 1; failed, the error and that DIR's results were not
 * replaced, its exit status; CLI_GO otherwise (the caller decides). */
int optimise_print_end(const cli_common *c, const char *dir, int jobs, const char *stores,
                       gs_status st, const gs_error *err);

#endif
