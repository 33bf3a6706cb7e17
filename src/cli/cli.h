/*
 * cli.h - the command-line front end: shared helpers of the commands.
 *
 * Only this layer prints and chooses exit codes (0 success, 1 failed run,
 * 2 bad usage or input).  Every command is `int cmd_NAME(int argc, char
 * **argv)` with argv[0] the command name; it returns the exit status.
 */
#ifndef GS_CLI_H
#define GS_CLI_H

#include "io/config.h"
#include "optim/constraints.h"
#include "optim/par.h"
#include "base/err.h"
#include "physics/params.h"
#include "solve/sim.h"
#include "studies/study.h"
#ifdef GS_TESTING
#include "optim/testfn.h"
#endif
#include "cli/progress.h"
#include "cli/provenance.h"
#include "io/run_lock.h"

#include <getopt.h>
#include <jansson.h>

#define CLI_MAX_SETS 128

/* An argument echoed in a message: at most 60 characters, then "..." (a
 * 100 KB value is not printed whole): "%.*s%s" with GS_CLIP(s). */
#define GS_CLIP(s) 60, (s), (strlen(s) > 60 ? "..." : "")

/* Options every config-reading command accepts. */
typedef struct cli_common {
  const char *file;                 /* FILE operand                        */
  const char *sets[CLI_MAX_SETS];   /* --set dotted.key=value              */
  int nsets;
  int json;                         /* --json                              */
  int quiet;                        /* --quiet: no progress lines          */
} cli_common;

/* Report an error on stderr as "gesopt CMD: line" for each of its lines.
 * Returns the exit status for its code. */
int cli_report(const char *cmd, const gs_error *e);

/* Usage error: prints "gesopt CMD: MESSAGE" and the usage line; returns 2. */
int cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Add a --set value (from getopt's optarg); returns 2 on overflow after
 * printing, else 0. */
int cli_add_set(const char *cmd, cli_common *c, const char *assignment);

/* Load c->file with c->sets into p; prints every error; returns the exit
 * status (0 on success, 2 on bad input). */
int cli_load(const char *cmd, const cli_common *c, gs_params *p);

/* Print j (stolen) as indented JSON on stdout followed by a newline.  0 or 1
 * when writing fails. */
int cli_print_json(json_t *j);

/* GESOPT_CACHE_DIR=DIR: the FE-reduced supports this process builds are
 * kept in DIR/fe-cache and read back (DIR made when missing; one that
 * cannot be made costs only the rebuilds).  Optimise and the studies set
 * their run folder instead.  Called by main and by the tests' setup. */
void cli_cache_dir_from_env(void);

/* A number for JSON output: json_real(v), or null when v is not finite. */
json_t *cli_jnum(double v);

/* Parse "rigid" | "ges" into *support; 0 ok, 2 after printing an error. */
int cli_parse_support(const char *cmd, const char *arg, support_kind *support);

/* Parse a strictly positive finite number from an option; 0 ok, 2 after
 * printing an error naming the option. */
int cli_parse_positive(const char *cmd, const char *option, const char *arg,
                       double *value);

/* Apply an option that stands for a config key (--fr -> operating.
 * radial_load_N, --speed -> operating.speed_rpm): cfg_set(p, "KEY=VALUE")
 * with OPTION as the origin, so the value meets the key's own range and its
 * message names both ("--speed operating.speed_rpm=3e6: operating.speed_rpm:
 * expected ..."); run cli_check afterwards.  0, or 2 after printing. */
/* As cli_parse_positive, 0 allowed (--fr 0: no radial load, as the
 * config's radial_load_N: 0 allows). */
int cli_parse_nonnegative(const char *cmd, const char *option, const char *arg, double *value);

int cli_apply_option(const char *cmd, gs_params *p, const char *option, const char *key,
                     const char *value);

/* cfg_check(p), every problem printed; 0 or 2. */
int cli_check(const char *cmd, const gs_params *p);

/* Make --out DIR usable before any work: fileio_mkdir_p (parents included).
 * An unusable DIR is bad usage: "gesopt CMD: --out DIR: why", returns 2. */
int cli_prepare_out(const char *cmd, const char *dir);

/* optimise's default run folder for config FILE: runs/<file name without
 * its extension>, the name made safe: a leading dot (so "..." or ".." never
 * names runs/ itself or its parent) and every character but letters,
 * digits and "._+-" become '_'; an empty name becomes "run". */
void cli_default_out(const char *file, char *out, size_t len);

/* The kind of run folder DIR holds: the command that wrote it (DIR/
 * provenance.json's "command", or, in a folder written before that field,
 * the first gesopt command named in its command_line) into kind (size len;
 * "" when DIR holds no provenance.json). */
void cli_folder_kind(const char *dir, char *kind, size_t len);

/* Claim run folder DIR for command cmd before it writes there: DIR made
 * usable (cli_prepare_out), its lock taken into *lock (io/run_lock.h: refused,
 * exit 2, while another gesopt holds it), and, when check_kind, refused
 * (exit 2) when DIR holds another command's run ("DIR holds a gesopt
 * optimise run ...: name a fresh folder"), so no command mixes its results
 * with another's.  A folder an optimise run owns inside its own (DIR/ges,
 * DIR/rigid, DIR/forms, DIR/design-run.part and what is in that, where DIR
 * holds an optimise run) is refused (exit 2) to every other command,
 * whether that run is going or not, before anything is created.  Stale
 * temporaries are removed and said.  0, or the exit
 * status after printing (the lock is then released). */
int cli_claim_folder(const char *cmd, const char *dir, int check_kind, run_lock **lock);

/* --support with the choices of one command: "rigid" | "ges", and "both"
 * when both != NULL (*both set to 1 for it, else 0).  The message lists
 * exactly the command's choices.  0 ok, 2 after printing. */
int cli_parse_support_choice(const char *cmd, const char *arg, support_kind *support, int *both);

/* After an interrupted study: "gesopt CMD: interrupted; ... re-run the same
 * command to resume: gesopt ARGV..." (argv[0] = command name; points
 * already answered are served from DIR's store). */
void cli_print_resume(const char *cmd, const char *dir, int argc, char **argv);

/* What getopt_long found that no command knows: "gesopt CMD: unknown or
 * incomplete option 'ARG'" (ARG = argv[optind - 1]) and the usage line; 2. */
int cli_bad_option(const char *cmd, const char *usage, char **argv);

/* A study_progress_fn that prints the progress line of cli/progress.h;
 * ctx is a cli_progress (count, time per item, ETA of each phase). */
void cli_study_progress_line(void *ctx, const study_progress *p);

/* Those options in a command's getopt_long tables: CLI_COMMON_LONGOPTS ends
 * its struct option array (terminator included), CLI_COMMON_SHORTOPTS ends
 * its short-option string. */
#define CLI_COMMON_LONGOPTS                                                    \
  {"set", required_argument, NULL, 's'}, {"json", no_argument, NULL, 'j'},     \
      {"help", no_argument, NULL, 'h'}, {"quiet", no_argument, NULL, 'q'},      \
      { NULL, 0, NULL, 0 }
#define CLI_COMMON_SHORTOPTS "s:jhq"

/* The options every config-reading command shares, for the default branch
 * of its getopt_long switch (short names 's' --set, 'j' --json, 'h'
 * --help, 'q' --quiet): --set is added (cli_add_set), --json sets c->json,
 * --quiet c->quiet, --help prints the command's help (cli/help.h) on
 * stdout, anything else is cli_bad_option.  Returns
 * CLI_GO to go on parsing, else the exit status to return at once (0 after
 * --help, 2 for bad usage). */
#define CLI_GO (-1)
int cli_common_option(const char *cmd, const char *usage, int ch, char **argv, cli_common *c);

/* After getopt_long: exactly one operand, the config FILE, into c->file;
 * 0, or 2 after "gesopt CMD: expected one config FILE" and the usage. */
int cli_take_file(const char *cmd, const char *usage, int argc, char **argv, cli_common *c);

/* The options of a command that only reads a config: FILE [--set key=value
 * ...] [--json] [--help].  Parses argv (getopt_long from argv[1]), loads
 * the config into *p (cli_load) and returns CLI_GO to go on, else the exit
 * status to return at once (0 after --help, 2 for bad usage or input). */
int cli_parse_config_only(const char *cmd, const char *usage, int argc, char **argv,
                          cli_common *c, gs_params *p);

/* Parse a whole number LO..HI (decimal, nothing after it) from an option
 * (--jobs, --samples, ...).  0 ok, else 2 after printing "gesopt CMD:
 * OPTION: expected a whole number LO..HI, found 'ARG'", followed by the
 * usage line when usage != NULL. */
int cli_parse_count(const char *cmd, const char *usage, const char *option, const char *arg,
                    long lo, long hi, long *value);

/* Make SIGINT and SIGTERM set the process's one stop flag (sigaction; the
 * handler does nothing else) and return the flag, for sim_options.cancel,
 * study_setup.cancel, opt_setup.cancel and par_mpi_worker: a run polls it
 * and stops cleanly.  The flag is never cleared. */
volatile int *cli_catch_stop(void);

/* The evaluators a command runs.  The release build always has the
 * simulator: par_point_sim with so as its context, and opt_static_ges.  The
 * test build (compiled with -DGS_TESTING: build/gesopt_test, `make test`)
 * takes the analytic problem of optim/testfn.h instead when the environment
 * has GESOPT_TEST_OBJECTIVE=1 (end-to-end tests of the commands, MPI
 * included, without the dynamic model).  Lives in the caller's frame:
 * point_ctx points into it. */
typedef struct cli_eval {
  sim_options so;           /* the simulator's options: cancel = the stop flag */
#ifdef GS_TESTING
  testfn_ctx tc;            /* the analytic evaluator's context                */
#endif
  par_point_fn point_fn;    /* the point evaluator                             */
  void *point_ctx;          /* its context: &so or &tc                         */
  opt_static_fn static_fn;  /* the static GES model                            */
  int test;                 /* 1: the analytic test problem is chosen          */
} cli_eval;

/* Zero e and choose its evaluators (above); stop becomes so.cancel. */
void cli_eval_choose(cli_eval *e, volatile int *stop);

/* ---- staged outputs: all or nothing (cli_stage.c) ----
 *
 * A command's result files go to stage.dir (DIR/.staged-run) and reach DIR
 * only through cli_stage_commit, when the run completed or DIR holds no
 * completed run (cli_folder_complete); else cli_stage_discard removes them
 * and DIR keeps its files.  A failed or refused run commits nothing. */
#define CLI_STAGE_MAX_DROP 2
typedef struct cli_stage {
  char out[4096];   /* the run folder DIR                                 */
  char dir[4200];   /* DIR/.staged-run, where the result files are written */
  const char *drop[CLI_STAGE_MAX_DROP]; /* DIR entries removed by the commit */
  int ndrop;
  int open;         /* 1 while stage.dir exists                           */
  int committed;    /* 1 once the files are in DIR                        */
} cli_stage;

/* The stage of run folder OUT made (a leftover of a killed run removed
 * first).  GS_OK, or fileio's status in err (the caller reports it). */
gs_status cli_stage_open(const char *out, cli_stage *sg, gs_error *err);

/* Have the commit remove DIR/NAME (a string that outlives sg) after the
 * staged entries are in place: a result that does not belong beside
 * them. */
void cli_stage_drop(cli_stage *sg, const char *name);

/* 1 when DIR holds a completed run: DIR/provenance.json says "completed":
 * true, or has no such field (a folder written before it). */
int cli_folder_complete(const char *dir);

/* Move the staged entries into DIR (folders by fileio_replace_dir),
 * remove the drop list, report.html and provenance.json last, then the
 * stage.  GS_OK or GS_EIO naming the step. */
gs_status cli_stage_commit(cli_stage *sg, gs_error *err);

/* Remove the stage and what is in it; DIR untouched.  A closed or zeroed
 * stage is a no-op. */
void cli_stage_discard(cli_stage *sg);

/* Where this run's result files are now: DIR once committed, else the
 * stage (for --json, read before the discard). */
const char *cli_stage_results(const cli_stage *sg);

/* The set-up every study command (sweep, envelope, robust) shares.  Lives
 * in the caller's frame: s points into ev. */
typedef struct cli_study {
  cli_eval ev;       /* the evaluator (cli_eval_choose)                    */
  study_setup s;     /* what study_*_run gets                              */
  int worker;        /* 1: this was an MPI rank >= 1; its work is done      */
  int mpi_root;      /* 1: rank 0 of several ranks (cli_study_destroy stops) */
  int quiet;         /* set before cli_study_begin: no progress lines       */
  cli_progress pg;   /* the progress line (cli/progress.h)                  */
  run_lock *lock;    /* the out folder's lock (io/run_lock.h), rank 0          */
  cli_stage stage;   /* where the result files are written (rank 0)       */
  cli_provenance pv; /* this run's provenance (cli_study_finish writes it) */
  int kept;          /* 1: not committed, DIR's completed run kept          */
} cli_study;

/* Begin a study of config p into out_dir with jobs threads: catch SIGINT /
 * SIGTERM (cli_catch_stop), choose the evaluator (cli_eval_choose), the
 * progress line of cli/progress.h unless st->quiet (set it before the
 * call), the --jobs warning, MPI (par_mpi_init with argc / argv; a rank >= 1
 * serves rank 0 until told to stop, then st->worker = 1), then, on rank 0,
 * --out made usable and locked (cli_claim_folder), the stage opened
 * (cli_stage_open) and the provenance captured; a folder without
 * provenance.json gets one that marks it as this command's, not completed
 * (the run kind of cli_claim_folder).  No result file of DIR is touched
 * before cli_study_finish.
 * Returns 0 or the exit status after printing; the caller stops (to its
 * cleanup, which calls cli_study_destroy) on non-zero or st->worker.  st must
 * be zeroed before the call (memset) so that cli_study_destroy is safe. */
int cli_study_begin(const char *cmd, cli_study *st, const gs_params *p, const char *out_dir,
                    int jobs, int *argc, char ***argv);

/* After a study ran (status GS_OK, or GS_EINTR for SIGINT / SIGTERM) and
 * its result files were written into st->stage.dir: config.json and
 * provenance.json (completed or not) staged, report.html made there (when
 * with_report), and
 * everything committed into DIR when the run completed or DIR holds no
 * completed run; else discarded and st->kept set (DIR's completed run
 * stays as it was).  0, or the exit status after printing. */
int cli_study_finish(const char *cmd, cli_study *st, const gs_params *p, gs_status status,
                     int with_report);

/* The line after a study: "wrote DIR/a, b, report.html" when committed,
 * else that DIR's completed run was kept. */
void cli_study_wrote(const char *cmd, const cli_study *st, const char *files);

/* End of a study run whose outputs are written: status GS_EINTR (SIGINT /
 * SIGTERM; the answered points are in the store, the outputs hold them)
 * prints the resume hint (cli_print_resume) and returns 1; else returns rc. */
int cli_study_interrupted(const char *cmd, gs_status status, const char *out_dir, int argc,
                          char **argv, int rc);

/* Release what cli_study_begin took: on the MPI root, stop the workers and
 * finalise MPI.  Safe on a zeroed cli_study. */
void cli_study_destroy(cli_study *st);

/* Commands. */
/* The memory limit of one simulation (sim_options.max_memory_bytes): the
 * environment's GESOPT_MAX_MEMORY_GB in bytes, or 0 (the default, half the
 * physical memory, solve/sim_limits.h) when unset or not a positive
 * number. */
double cli_memory_limit(void);

/* Before a command simulates: the tolerance sanity check (refused: exit 2;
 * loose: a warning on stderr) and the memory estimate at the operating
 * point and, when envelope, every envelope point (exit 2 with the
 * estimate).  0 when the run may go ahead. */
int cli_check_run(const char *cmd, const gs_params *p, int envelope);

/* cli_check_run with the start checked on the support that runs (support)
 * and, when also_rigid, on the rigid support too (simulate --support
 * both, the optimiser's envelope); cli_check_run checks p->model.support
 * (and the rigid one with envelope).  A point whose start loads no roller
 * on the inner raceway (no radial load and clearance) is refused like one
 * that does not converge, with the lowest load that solves. */
int cli_check_run_on(const char *cmd, const gs_params *p, int envelope, support_kind support,
                     int also_rigid);

/* The start check of cli_check_run_on alone (static, stiffness: no
 * simulation, so no tolerance or memory check): the quasi-static
 * equilibrium at the operating point (and every envelope point with
 * envelope; envelope == 2: those points only, named "map point N") on
 * support (and the rigid one with also_rigid) converges, and
 * with need_loaded loads a roller on the inner raceway; else refused
 * (exit 2) with the lowest load that solves.  0 or the exit status after
 * printing. */
int cli_check_start(const char *cmd, const gs_params *p, int envelope, support_kind support,
                    int also_rigid, int need_loaded);

/* ---- results of a run folder (cli_results.c) ---- */

/* DIR/best.yaml: the resolved config base with design d in ges.*, every
 * number with the fewest digits that read back to the same double, so
 * `gesopt simulate best.yaml` reproduces the design's level to the bit. */
gs_status cli_write_design_yaml(const gs_params *base, const opt_design *d, const char *path,
                                gs_error *err);

/* PATH: the resolved config q as YAML (every section, numbers as above)
 * after the comment lines of header ("# ...\n" each); atomic. */
gs_status cli_write_config_yaml(const gs_params *q, const char *header, const char *path,
                                gs_error *err);

/* 1 when DIR/best.json is the result of a completed (not interrupted) run. */
int cli_has_complete_result(const char *dir);

/* One word for a POSIX shell (single-quoted when it needs it). */
void cli_print_shell_word(FILE *f, const char *w);

int cmd_config(int argc, char **argv);
int cmd_stiffness(int argc, char **argv);
int cmd_static(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_optimise(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_envelope(int argc, char **argv);
int cmd_robust(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_forms(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);

#endif
