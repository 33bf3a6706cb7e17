/*
 * cmd_simulate.c - `gesopt simulate FILE [--fr N] [--speed RPM]
 * [--support rigid|ges|both] [--out DIR] [--set key=value ...] [--json]
 * [--convergence]`: one dynamic run (or one per support) to steady state
 * with the level, spectrum peaks, cage slip and CVODE counters
 * (shared/MODEL.md sections 11, 12; src/solve/sim.h).
 *
 * --support both runs the rigid (BRS) and the GES (BES) support at the same
 * point and reports the GES against the rigid support, in the sign of every
 * output:
 *   difference_dB      = L_GES - L_rigid               (negative: GES quieter)
 *   difference_percent = 100 (a_rms_GES - a_rms_rigid) / a_rms_rigid
 * (the seed's "16.4 %" reduction is a difference_percent of -16.4) and the
 * verdict of optim/verdict.h in words (kind, words, difference_dB,
 * scatter_dB: the scatter of a difference at this run's window).
 *
 * --convergence runs the point at the given settings and once each with
 * rtol / 10, twice the slices, twice the sample rate and twice the
 * measurement window, and reports how far the level, the cage slip and f_vc
 * move (section 16: a level used to rank designs must be converged within
 * about 0.1 dB).
 *
 * --fr / --speed are operating.radial_load_N / operating.speed_rpm applied
 * through the config schema (cli_apply_option + cfg_check): out of range is
 * bad input like in the file.  --out DIR is created (with its parents)
 * before anything is simulated, with DIR/config.json (the resolved config,
 * for `gesopt report DIR`); an unusable DIR is bad usage (cli.c).
 *
 * Exit status: 0 every run steady, 1 a run not steady or failed (reason on
 * stderr), 2 bad usage or input.  Progress lines go to stderr only when it
 * is a terminal.  SIGINT/SIGTERM stop the run cleanly (reported as not
 * steady: interrupted).
 */
#include "cli/cli.h"
#include "base/alloc.h"
#include "base/units.h"
#include "cli/progress.h"
#include "cli/provenance.h"
#include "io/fileio.h"
#include "io/sim_hash.h"
#include "report/report.h"
#include "optim/verdict.h"
#include "solve/sim.h"
#include "studies/study.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char usage_line[] =
    "gesopt simulate FILE [--fr NEWTON] [--speed RPM] [--support rigid|ges|both] [--out DIR] "
    "[--set key=value ...] [--json] [--convergence] [--quiet]";

typedef struct prog_ctx {
  const char *label;
  cli_progress pg;
} prog_ctx;

/* count: measurement windows closed (the total is not known before the
 * level settles) */
static void print_progress(void *ctx, const sim_progress *p)
{
  prog_ctx *c = ctx;
  char tail[256], phase[64];
  snprintf(phase, sizeof phase, "%s window", c->label);
  char change[32];
  if (isfinite(p->change)) snprintf(change, sizeof change, "%.2g %%", 100.0 * p->change + 0.0); /* no -0 */
  else snprintf(change, sizeof change, "n/a (first window)");
  snprintf(tail, sizeof tail, "[t = %.4f s%s, a_rms %.4g m/s^2, change %s, cage %.1f r/min, "
           "%ld steps, %.1f s]", p->t, p->measuring ? " measuring" : "", p->a_rms, change,
           p->cage_speed_rpm, p->steps, p->wall_s);
  cli_progress_update(&c->pg, phase, p->window, 0, p->window > 0 ? p->wall_s / p->window : (double)NAN,
                      (double)NAN, tail);
}

/* Run one point; returns the exit status of sim_run's own error (0 when the
 * run produced a result, steady or not).  stop: cli_catch_stop's flag. */
static int run_one(const gs_params *p, const char *label, const char *out_dir, int progress,
                   volatile int *stop, sim_result *r)
{
  sim_options o;
  memset(&o, 0, sizeof o);
  prog_ctx pc;
  pc.label = label;
  cli_progress_init(&pc.pg, "simulate", !progress);
  o.out_dir = out_dir;
  o.cancel = stop;
  o.max_memory_bytes = cli_memory_limit();
  if (progress) {
    o.on_progress = print_progress;
    o.progress_ctx = &pc;
  }
  gs_error err;
  gs_error_clear(&err);
  gs_status st = sim_run(p, &o, r, &err);
  cli_progress_end(&pc.pg);
  if (st != GS_OK) return cli_report("simulate", &err);
  return 0;
}

static void print_text(const char *label, const sim_result *r)
{
  printf("%s:\n", label);
  if (!r->steady) {
    printf("  not steady: %s\n", r->reason);
  } else {
    printf("  acceleration level    %.2f dB re 9.81e-3 m/s^2 (a_rms %.4g m/s^2)\n", r->level_dB, r->a_rms);
    /* housing_level_dB is the transmitted force over the outer ring's mass
     * (sim.h), not what an accelerometer on a housing reads: named so */
    printf("  transmitted force     %.2f dB re 9.81e-3 m/s^2 (force to the housing / outer ring "
           "mass; no housing accelerometer)\n",
           r->housing_level_dB);
    if (r->has_sensor)
      printf("  sensor level          %.2f dB re 9.81e-3 m/s^2 (a_rms %.4g m/s^2: accelerometer "
             "on the housing, %s)\n",
             r->sensor_level_dB, r->sensor_a_rms,
             r->has_sensor == SENSOR_SDOF ? "SDOF housing" : "measured accelerance");
    printf("  cage speed            %.1f rpm (slip %.3f %%)\n", r->cage_speed_rpm, 100.0 * r->cage_slip);
    printf("  f_vc                  %.1f Hz\n", r->f_vc);
    printf("  peaks at k f_vc       ");
    for (int k = 0; k < SIM_PEAKS; k++)
      printf("k=%d %.4g%s", k + 1, r->peaks[k], k + 1 < SIM_PEAKS ? ", " : " m/s^2\n");
    printf("  mean q_max            %.1f N (quasi-static %.1f N)\n", r->mean_q_max, r->qs_q_max);
    printf("  loaded rollers        %.2f\n", r->loaded_mean);
  }
  printf("  simulated             %.4f s in %d windows, wall %.2f s\n", r->simulated_s, r->windows,
         r->wall_s);
  printf("  CVODE                 %ld steps, %ld rhs, %ld Jacobians, %ld setups, %ld Newton iters, "
         "%ld conv fails, %ld error-test fails\n",
         r->steps, r->rhs_evals, r->jac_evals, r->lin_setups, r->nonlin_iters, r->nonlin_fails,
         r->err_test_fails);
}

#define CONV_TOLERANCE_DB 0.1 /* level convergence needed to rank designs, dB */

/* --convergence without --json: the runs and the verdict as text. */
static void print_convergence(const char *label, const json_t *j)
{
  printf("%s: convergence of the level (dB re 9.81e-3 m/s^2)\n", label);
  printf("  %-16s %8s %12s %10s %10s\n", "run", "steady", "level dB", "delta dB", "wall s");
  const json_t *runs = json_object_get(j, "runs");
  for (size_t i = 0; i < json_array_size(runs); i++) {
    const json_t *r = json_array_get(runs, i);
    printf("  %-16s %8s %12.4f %10.4f %10.2f\n", json_string_value(json_object_get(r, "run")),
           json_is_true(json_object_get(r, "steady")) ? "yes" : "NO",
           json_number_value(json_object_get(r, "acceleration_level_dB")),
           json_number_value(json_object_get(r, "delta_level_dB")),
           json_number_value(json_object_get(r, "wall_s")));
  }
  printf("  %s\n", json_string_value(json_object_get(j, "verdict")));
}

typedef struct refine {
  const char *name;
  gs_params p;
  sim_result r;
} refine;

/* --convergence at one support. */
static int convergence(const gs_params *base, const char *label, int progress,
                       volatile int *stop, json_t **out, int *all_steady)
{
  static const char *const names[] = {"base", "rtol/10", "slices x2", "sample_rate x2",
                                      "measure x2"};
  enum { NREF = 5 };
  refine *rf = gs_calloc(NREF, sizeof *rf);
  if (!rf) return 1;
  int rc = 0;
  for (int i = 0; i < NREF; i++) {
    rf[i].name = names[i];
    rf[i].p = *base;
  }
  rf[1].p.solver.rtol /= 10.0;
  rf[2].p.model.slices = base->model.slices * 2 > GS_MAX_SLICES ? GS_MAX_SLICES : base->model.slices * 2;
  rf[3].p.steady.sample_rate *= 2.0;
  rf[4].p.steady.measure_revolutions *= 2.0;
  json_t *arr = json_array();
  for (int i = 0; i < NREF && rc == 0; i++) {
    char lab[96];
    snprintf(lab, sizeof lab, "%s %s", label, rf[i].name);
    rc = run_one(&rf[i].p, lab, NULL, progress, stop, &rf[i].r);
    if (rc) break;
    if (!rf[i].r.steady) {
      *all_steady = 0;
      fprintf(stderr, "gesopt simulate: %s: not steady: %s\n", lab, rf[i].r.reason);
    }
    const sim_result *r0 = &rf[0].r, *r = &rf[i].r;
    json_t *o = json_object();
    json_object_set_new(o, "run", json_string(rf[i].name));
    json_object_set_new(o, "steady", json_boolean(r->steady));
    json_object_set_new(o, "acceleration_level_dB", cli_jnum(r->steady ? r->level_dB : (double)NAN));
    json_object_set_new(o, "cage_slip", cli_jnum(r->steady ? r->cage_slip : (double)NAN));
    json_object_set_new(o, "f_vc_Hz", cli_jnum(r->steady ? r->f_vc : (double)NAN));
    int both = r0->steady && r->steady;
    json_object_set_new(o, "delta_level_dB", cli_jnum(both ? r->level_dB - r0->level_dB : (double)NAN));
    json_object_set_new(o, "delta_cage_slip", cli_jnum(both ? r->cage_slip - r0->cage_slip : (double)NAN));
    json_object_set_new(o, "delta_f_vc_Hz", cli_jnum(both ? r->f_vc - r0->f_vc : (double)NAN));
    json_object_set_new(o, "wall_s", json_real(r->wall_s));
    json_object_set_new(o, "steps", json_integer(r->steps));
    json_array_append_new(arr, o);
  }
  double worst = 0.0;
  int valid = rc == 0;
  for (int i = 1; i < NREF && valid; i++) {
    if (!rf[0].r.steady || !rf[i].r.steady) valid = 0;
    else worst = fmax(worst, fabs(rf[i].r.level_dB - rf[0].r.level_dB));
  }
  json_t *j = json_object();
  json_object_set_new(j, "runs", arr);
  json_object_set_new(j, "max_abs_delta_level_dB", valid ? json_real(worst) : json_null());
  /* a level used to rank designs must be converged within about 0.1 dB
   * (docs/validation.md) */
  char words[160];
  if (!valid) snprintf(words, sizeof words, "not assessed: a run was not steady");
  else if (worst <= CONV_TOLERANCE_DB)
    snprintf(words, sizeof words, "converged: the level moves by at most %.3f dB (<= %.2f dB)", worst,
             CONV_TOLERANCE_DB);
  else
    snprintf(words, sizeof words, "NOT converged: the level moves by %.3f dB (> %.2f dB); refine the "
             "settings whose delta is largest", worst, CONV_TOLERANCE_DB);
  json_object_set_new(j, "converged", valid ? json_boolean(worst <= CONV_TOLERANCE_DB) : json_null());
  json_object_set_new(j, "verdict", json_string(words));
  *out = j;
  gs_free(rf);
  return rc;
}

/* The options of one simulate (simulate_parse). */
typedef struct simulate_req {
  cli_common c;          /* FILE, --set, --json, --quiet                     */
  const char *fr_arg;    /* --fr as given (N), or NULL                       */
  const char *speed_arg; /* --speed as given (rpm), or NULL                  */
  int conv;              /* --convergence                                    */
  int both;              /* --support both                                   */
  int have_support;      /* --support given; else the config's model.support */
  support_kind support;  /* --support rigid or ges (simulate_prepare: the
                            config's when not given)                         */
  const char *out_dir;   /* --out, or NULL                                   */
} simulate_req;

/* The runs of one simulate and their results (simulate_run). */
typedef struct simulate_out {
  int nrun;                /* 1, or 2 for --support both            */
  support_kind kinds[2];   /* the support of each run               */
  const char *labels[2];   /* "rigid" / "ges": names and subfolders */
  sim_result res[2];       /* each run's result (not --convergence) */
  json_t *js[2];           /* each run's JSON (--json or --convergence) */
  int all_steady;          /* 0: a run was not steady               */
  int write_failed;        /* 1: an output file was not written     */
  run_lock *lock;          /* --out DIR's lock (io/run_lock.h)      */
  cli_stage stage;         /* --out: where this run's files go       */
  cli_provenance pv;       /* --out: this run's provenance           */
  const char *kept_other;  /* --out: DIR's other support, of this point */
} simulate_out;

/* Options into *q; CLI_GO to go on, else the exit status (0 after --help,
 * 2 for bad usage). */
static int simulate_parse(int argc, char **argv, simulate_req *q)
{
  static const struct option opts[] = {
    {"fr", required_argument, NULL, 'f'},
    {"speed", required_argument, NULL, 'n'},
    {"support", required_argument, NULL, 'S'},
    {"out", required_argument, NULL, 'o'},
    {"convergence", no_argument, NULL, 'c'},
    CLI_COMMON_LONGOPTS,
  };
  memset(q, 0, sizeof *q);
  q->support = SUPPORT_RIGID;
  double v; /* --fr / --speed checked here, applied through the schema */
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "f:n:S:o:c" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'f':
      if (cli_parse_nonnegative("simulate", "--fr", optarg, &v)) return 2;
      q->fr_arg = optarg;
      break;
    case 'n':
      if (cli_parse_positive("simulate", "--speed", optarg, &v)) return 2;
      q->speed_arg = optarg;
      break;
    case 'S':
      if (cli_parse_support_choice("simulate", optarg, &q->support, &q->both)) return 2;
      q->have_support = 1;
      break;
    case 'o': q->out_dir = optarg; break;
    case 'c': q->conv = 1; break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("simulate", usage_line, ch, argv, &q->c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("simulate", usage_line, argc, argv, &q->c)) return 2;
  return CLI_GO;
}

/* The config with --fr / --speed into *p, checked; --out DIR made, with
 * DIR/config.json and provenance.json; the runs planned into *o.  0 or the
 * exit status after printing. */
static int simulate_prepare(simulate_req *q, int argc, char **argv, gs_params *p, simulate_out *o)
{
  memset(o, 0, sizeof *o);
  int rc = cli_load("simulate", &q->c, p);
  if (rc) return rc;
  if (q->fr_arg && cli_apply_option("simulate", p, "--fr", "operating.radial_load_N", q->fr_arg))
    return 2;
  if (q->speed_arg && cli_apply_option("simulate", p, "--speed", "operating.speed_rpm", q->speed_arg))
    return 2;
  if (!q->have_support) q->support = p->model.support;
  if ((q->fr_arg || q->speed_arg) && cli_check("simulate", p)) return 2;
  /* the start checked on the support that runs (both with --support both) */
  if ((rc = cli_check_run_on("simulate", p, 0, q->both ? SUPPORT_GES : q->support, q->both)) != 0)
    return rc;
  /* --out: made usable and locked, a folder of another kind refused; the
   * result files go to the stage (cli.h: all or nothing) and reach DIR
   * after the runs (simulate_commit) */
  if (q->out_dir && (rc = cli_claim_folder("simulate", q->out_dir, 1, &o->lock)) != 0) return rc;
  if (q->out_dir) {
    gs_error serr;
    gs_error_clear(&serr);
    if (cli_stage_open(q->out_dir, &o->stage, &serr) != GS_OK) return cli_report("simulate", &serr);
    if (cli_provenance_capture("simulate", &o->pv, argc, argv, p)) return 1;
    /* the folder's run kind (cli_claim_folder), never over a completed
     * run's provenance */
    char path[4200];
    snprintf(path, sizeof path, "%s/provenance.json", q->out_dir);
    o->pv.outcome = CLI_RUN_INCOMPLETE;
    if (access(path, F_OK) != 0 && cli_provenance_write("simulate", &o->pv, q->out_dir)) return 1;
  }

  o->kinds[0] = q->support;
  o->kinds[1] = SUPPORT_GES;
  o->labels[0] = q->support == SUPPORT_RIGID ? "rigid" : "ges";
  o->labels[1] = "ges";
  o->nrun = 1;
  if (q->both) {
    o->kinds[0] = SUPPORT_RIGID;
    o->labels[0] = "rigid";
    o->nrun = 2;
  }
  o->all_steady = 1;
  return 0;
}

/* Without --json: the operating point and the design, before the runs. */
static void print_operating_point(const gs_params *p)
{
  printf("operating point: F_r = %.6g N at %.6g deg, inner ring %.6g r/min; design n = %d, H = %.4g mm, "
         "H' = %.4g mm, alpha = %.4g deg\n", p->operating.radial_load, p->operating.load_angle * 180.0 / GS_PI,
         p->operating.speed * 30.0 / GS_PI, p->ges.arc_count, p->ges.beam_thickness * 1e3,
         p->ges.groove_gap * 1e3, p->ges.transition_angle * 180.0 / GS_PI);
}

/* The runs (or the convergence study at each support) into *o.  Without
 * --json each run's text is printed as soon as it is done, so that the
 * first support's result shows while the second runs.  0 or the exit status
 * of a failed run (printed). */
static int simulate_run(const simulate_req *q, const gs_params *p, simulate_out *o)
{
  int progress = !q->c.quiet;
  volatile int *stop = cli_catch_stop(); /* SIGINT / SIGTERM stop the run */
  int rc = 0;
  for (int i = 0; i < o->nrun && rc == 0; i++) {
    gs_params run_p = *p;
    run_p.model.support = o->kinds[i];
    if (q->conv) {
      rc = convergence(&run_p, o->labels[i], progress, stop, &o->js[i], &o->all_steady);
      continue;
    }
    char dir[4300];
    const char *od = q->out_dir;
    if (q->out_dir) { /* one layout: DIR/ges, DIR/rigid, whichever ran */
      snprintf(dir, sizeof dir, "%s/%s", o->stage.dir, o->labels[i]);
      od = dir;
    }
    rc = run_one(&run_p, o->labels[i], od, progress, stop, &o->res[i]);
    if (rc) break;
    if (!o->res[i].steady) {
      o->all_steady = 0;
      fprintf(stderr, "gesopt simulate: %s: not steady: %s\n", o->labels[i], o->res[i].reason);
    }
    if (o->res[i].travel_stop_contact)
      fprintf(stderr, "gesopt simulate: %s: warning: the design rests on its travel stop: the "
                      "largest groove closing %.1f um exceeds H' = %.1f um (the stop, not the "
                      "beams, carries the load)\n", o->labels[i],
              o->res[i].groove_closing_max * 1e6, o->res[i].groove_gap * 1e6);
    if (q->c.json) o->js[i] = sim_result_json(&o->res[i]);
    else print_text(o->labels[i], &o->res[i]);
  }
  return rc;
}

/* The key of one support's run: what makes its result (the support, the
 * operating point, every other simulation input through the one simulation
 * hash, io/sim_hash.h, and on the GES the design), compact JSON with
 * sorted keys (jansson's allocation; NULL out of memory).  simulate --out
 * writes it as SUPPORT/run_key.json, so a folder never pairs one support's
 * run with the other support's run of another point or design. */
static char *support_key(const gs_params *p, support_kind kind)
{
  json_t *k = json_object();
  char h[32];
  snprintf(h, sizeof h, "%016llx", cfg_sim_hash(p));
  json_object_set_new(k, "support", json_string(kind == SUPPORT_GES ? "ges" : "rigid"));
  json_object_set_new(k, "radial_load_N", json_real(p->operating.radial_load));
  json_object_set_new(k, "speed_rad_s", json_real(p->operating.speed));
  json_object_set_new(k, "sim_hash", json_string(h));
  if (kind == SUPPORT_GES) {
    json_t *d = json_object();
    json_object_set_new(d, "arc_count", json_integer(p->ges.arc_count));
    json_object_set_new(d, "beam_thickness_m", json_real(p->ges.beam_thickness));
    json_object_set_new(d, "groove_gap_m", json_real(p->ges.groove_gap));
    json_object_set_new(d, "transition_angle_rad", json_real(p->ges.transition_angle));
    json_object_set_new(k, "design", d);
  }
  char *text = json_dumps(k, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
  json_decref(k);
  return text;
}

/* 1 when folder SUB holds a run whose run_key.json is KEY. */
static int support_key_matches(const char *sub, const char *key)
{
  char path[4500];
  snprintf(path, sizeof path, "%s/run_key.json", sub);
  size_t n;
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  char buf[2048];
  n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  return strcmp(buf, key) == 0;
}

/* --out DIR (not --convergence), after the runs: each run's run_key.json,
 * config.json (the resolved config: `gesopt report DIR` reads the geometry
 * from it), provenance.json and report.html into the stage, then the stage
 * committed into DIR when every run was steady or DIR holds no completed
 * run (cli.h: all or nothing).  DIR's run of the support not run now is
 * kept and reported beside the new one when it is of this operating point
 * and design (its run_key.json), else removed by the commit.  The list of
 * what was written goes to stderr; a file that was not written is not
 * listed.  A failure is told and fails the run (o->write_failed). */
static void simulate_commit(const simulate_req *q, const gs_params *p, simulate_out *o)
{
  static const char *const other_names[2] = {"rigid", "ges"};
  gs_error err;
  gs_error_clear(&err);
  gs_status st = GS_OK;
  for (int i = 0; i < o->nrun && st == GS_OK; i++) {
    gs_params run_p = *p;
    run_p.model.support = o->kinds[i];
    char *key = support_key(&run_p, o->kinds[i]);
    char path[4400];
    snprintf(path, sizeof path, "%s/%s/run_key.json", o->stage.dir, o->labels[i]);
    st = key ? fileio_write_file(path, key, strlen(key), &err)
             : gs_error_set(&err, GS_ENOMEM, "%s: out of memory", path);
    free(key); /* jansson's */
  }
  /* the support not run now (one run only): this point's is kept */
  char link[4400] = "";
  if (st == GS_OK && o->nrun == 1) {
    support_kind other = o->kinds[0] == SUPPORT_GES ? SUPPORT_RIGID : SUPPORT_GES;
    const char *name = other_names[o->kinds[0] == SUPPORT_GES ? 0 : 1];
    char sub[4400];
    snprintf(sub, sizeof sub, "%s/%s", q->out_dir, name);
    if (access(sub, F_OK) == 0) {
      gs_params other_p = *p;
      other_p.model.support = other;
      char *key = support_key(&other_p, other);
      if (!key) {
        st = gs_error_set(&err, GS_ENOMEM, "simulate: out of memory");
      } else if (support_key_matches(sub, key)) {
        /* seen by the report through a link, not moved */
        snprintf(link, sizeof link, "%s/%s", o->stage.dir, name);
        char target[64];
        snprintf(target, sizeof target, "../%s", name);
        if (symlink(target, link) != 0) link[0] = '\0';
        o->kept_other = name;
      } else {
        cli_stage_drop(&o->stage, name);
      }
      free(key); /* jansson's */
    }
  }
  if (st == GS_OK) st = study_write_config(p, o->stage.dir, &err);
  /* the provenance before the report, which shows it */
  o->pv.outcome = o->all_steady ? CLI_RUN_COMPLETED : CLI_RUN_INCOMPLETE;
  if (st == GS_OK && cli_provenance_write("simulate", &o->pv, o->stage.dir)) {
    if (link[0]) unlink(link);
    o->write_failed = 1;
    return;
  }
  int report_ok = st == GS_OK && report_write(o->stage.dir, &err) == GS_OK;
  if (link[0]) unlink(link);
  if (st == GS_OK && !report_ok) st = err.code ? err.code : GS_EIO;
  if (st == GS_OK && !o->all_steady && cli_folder_complete(q->out_dir)) {
    fprintf(stderr,
            "gesopt simulate: %s holds a completed simulate run: its files were left as they "
            "were (this run was not steady)\n",
            q->out_dir);
    return;
  }
  if (st == GS_OK) st = cli_stage_commit(&o->stage, &err);
  if (st != GS_OK) {
    fprintf(stderr, "gesopt simulate: %s\n", err.msg);
    o->write_failed = 1;
    return;
  }
  fprintf(stderr, "wrote %s/config.json, %s/provenance.json", q->out_dir, q->out_dir);
  for (int i = 0; i < o->nrun; i++)
    fprintf(stderr,
            ", %s/%s/{summary.json,spectrum.csv,timeseries.csv,rollers.csv,cage_orbit.csv,"
            "run_key.json}",
            q->out_dir, o->labels[i]);
  fprintf(stderr, ", %s/report.html", q->out_dir);
  if (o->kept_other) fprintf(stderr, " (with %s/%s, of this point)", q->out_dir, o->kept_other);
  for (int i = 0; i < o->stage.ndrop; i++)
    fprintf(stderr, "; removed %s/%s (another operating point's or design's)", q->out_dir,
            o->stage.drop[i]);
  fputc('\n', stderr);
}

/* After the runs: the convergence tables, the JSON (with the difference
 * and verdict of --support both), or the comparison line of --support both.
 * Takes the JSON in o->js.  0, or 1 when the JSON cannot be printed. */
static int simulate_print(const simulate_req *q, const gs_params *p, simulate_out *o)
{
  const sim_result *res = o->res;
  verdict v;
  verdict_make(res[0].steady && res[1].steady ? res[1].level_dB - res[0].level_dB : (double)NAN,
               verdict_difference_scatter(p->design.level_scatter, p->steady.measure_revolutions),
               "the rigid support", &v);
  if (q->conv && !q->c.json) {
    for (int i = 0; i < o->nrun; i++) {
      print_convergence(o->labels[i], o->js[i]);
      json_decref(o->js[i]);
    }
  } else if (q->conv || q->c.json) {
    json_t *out;
    if (o->nrun == 1) {
      out = o->js[0];
    } else {
      out = json_object();
      json_object_set_new(out, "rigid", o->js[0]);
      json_object_set_new(out, "ges", o->js[1]);
      if (!q->conv) {
        int ok = res[0].steady && res[1].steady;
        json_object_set_new(out, "difference_dB", cli_jnum(v.difference_dB));
        json_object_set_new(out, "difference_percent",
                            cli_jnum(ok ? 100.0 * (res[1].a_rms - res[0].a_rms) / res[0].a_rms : (double)NAN));
        json_object_set_new(out, "window_revolutions", json_real(p->steady.measure_revolutions));
        json_t *vj = verdict_json(&v);
        char caution[400];
        verdict_caution(p, caution, sizeof caution);
        json_object_set_new(vj, "caution", caution[0] ? json_string(caution) : json_null());
        json_object_set_new(out, "verdict", vj);
      }
    }
    if (cli_print_json(out)) return 1;
  } else if (o->nrun == 2 && res[0].steady && res[1].steady) {
    printf("at F_r = %.6g N, %.6g r/min (one point, %.4g-revolution window) the GES is %s "
           "(L_GES - L_rigid = %+.2f dB; a_rms %+.1f %%)\n",
           p->operating.radial_load, p->operating.speed * 30.0 / GS_PI,
           p->steady.measure_revolutions, v.words, v.difference_dB,
           100.0 * (res[1].a_rms - res[0].a_rms) / res[0].a_rms);
    char caution[400];
    if (verdict_caution(p, caution, sizeof caution)) printf("CAUTION: these settings are %s\n", caution);
  }
  return 0;
}

int cmd_simulate(int argc, char **argv)
{
  simulate_req q;
  int rc = simulate_parse(argc, argv, &q);
  if (rc != CLI_GO) return rc;
  gs_params p;
  simulate_out o;
  if ((rc = simulate_prepare(&q, argc, argv, &p, &o)) != 0) {
    cli_stage_discard(&o.stage);
    run_lock_release(o.lock);
    return rc;
  }
  if (!q.c.json) print_operating_point(&p);
  if ((rc = simulate_run(&q, &p, &o)) != 0) {
    json_decref(o.js[0]);
    json_decref(o.js[1]);
    cli_stage_discard(&o.stage);
    run_lock_release(o.lock);
    return rc;
  }
  if (q.out_dir && !q.conv) simulate_commit(&q, &p, &o);
  rc = simulate_print(&q, &p, &o) ? 1 : (o.all_steady && !o.write_failed ? 0 : 1);
  cli_stage_discard(&o.stage);
  run_lock_release(o.lock);
  return rc;
}
