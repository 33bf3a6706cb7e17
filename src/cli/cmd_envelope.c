/* cmd_envelope.c - `gesopt envelope FILE [--loads LIST] [--speeds LIST]
 * [--out DIR] [--jobs N] [--set key=value ...] [--json]`: the level of the
 * config's design over a load x speed grid on both supports and the
 * difference map L_GES - L_rigid (studies/study.h).
 *
 * The grid is --loads (N) x --speeds (rpm), each a comma list or
 * FROM:TO:STEP, or else the distinct loads and speeds of the config's
 * envelope.  Simulations go through DIR/store*.sqlite and run in parallel.
 * Writes DIR/config.json, DIR/envelope.csv and DIR/report.html (heat maps).
 * Exit 0 when the map is complete, 1 failed or interrupted, 2 bad usage.
 * Test build: GESOPT_TEST_OBJECTIVE=1 runs the analytic test evaluator
 * (optim/testfn.h; cli_eval in cli.h). */
#include "cli/cli.h"
#include "base/alloc.h"
#include "base/units.h"
#include "report/report.h"
#include "studies/study.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_line[] =
    "gesopt envelope FILE [--loads N1,N2,..|FROM:TO:STEP] [--speeds RPM1,..|FROM:TO:STEP] "
    "[--out DIR] [--jobs N] [--set key=value ...] [--json] [--quiet]";

/* The options of one envelope map (envelope_parse). */
typedef struct envelope_req {
  cli_common c;                       /* FILE, --set, --json, --quiet     */
  double loads[STUDY_MAX_ENV_AXIS];   /* --loads, N                       */
  double speeds[STUDY_MAX_ENV_AXIS];  /* --speeds, rpm (rad/s after the
                                         checks of envelope_run)          */
  int nl, ns;                         /* how many loads and speeds (0: the
                                         config's envelope)               */
  long jobs;                          /* --jobs                           */
  const char *out_dir;                /* --out (default "envelope")       */
} envelope_req;

/* What envelope_run made and holds; released by cmd_envelope.  cs lives
 * here, in cmd_envelope's frame (cli_study: s points into ev). */
typedef struct envelope_out {
  gs_params *p;      /* the loaded config                         */
  gs_params *chk;    /* scratch: the config at one --loads/--speeds */
  cli_study cs;      /* the study set-up (cli_study_begin)        */
  study_envelope *e; /* the map                                   */
  gs_status st;      /* study_envelope_run: GS_OK or GS_EINTR     */
} envelope_out;

/* Options into *q; CLI_GO to go on, else the exit status (0 after --help,
 * 2 for bad usage). */
static int envelope_parse(int argc, char **argv, envelope_req *q)
{
  static const struct option opts[] = {
    {"loads", required_argument, NULL, 'L'},
    {"speeds", required_argument, NULL, 'N'},
    {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},
    CLI_COMMON_LONGOPTS,
  };
  memset(q, 0, sizeof *q);
  q->jobs = 1;
  q->out_dir = "envelope";
  gs_error err;
  gs_error_clear(&err);
  int ch, opt_rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "L:N:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'L':
      if (study_parse_numbers("--loads", optarg, q->loads, STUDY_MAX_ENV_AXIS, &q->nl, &err) != GS_OK)
        return cli_report("envelope", &err);
      break;
    case 'N':
      if (study_parse_numbers("--speeds", optarg, q->speeds, STUDY_MAX_ENV_AXIS, &q->ns, &err) != GS_OK)
        return cli_report("envelope", &err);
      break;
    case 'o': q->out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("envelope", usage_line, "--jobs", optarg, 1, 4096, &q->jobs)) return 2;
      break;
    default: /* --set, --json, --help, unknown */
      opt_rc = cli_common_option("envelope", usage_line, ch, argv, &q->c);
      if (opt_rc != CLI_GO) return opt_rc;
    }
  }
  if (cli_take_file("envelope", usage_line, argc, argv, &q->c)) return 2;
  /* a value given twice would be one grid row written twice */
  const struct {
    const char *opt;
    const double *v;
    int n;
  } axes[2] = {{"--loads", q->loads, q->nl}, {"--speeds", q->speeds, q->ns}};
  for (int a = 0; a < 2; a++)
    for (int i = 0; i < axes[a].n; i++)
      for (int j = 0; j < i; j++)
        if (axes[a].v[i] == axes[a].v[j]) {
          fprintf(stderr, "gesopt envelope: %s: the value %.6g is given twice (values %d and %d); "
                          "give each value once\n", axes[a].opt, axes[a].v[i], j + 1, i + 1);
          return 2;
        }
  return CLI_GO;
}

/* --loads / --speeds are operating.radial_load_N / speed_rpm values: the
 * same ranges and checks as in the config (bad input, exit 2).  0 or the
 * exit status after printing. */
static int envelope_check_axes(const envelope_req *q, const gs_params *p, gs_params *chk)
{
  int rc = 0;
  for (int i = 0; i < q->nl && rc == 0; i++) {
    char v[64];
    snprintf(v, sizeof v, "%.17g", q->loads[i]);
    *chk = *p;
    rc = cli_apply_option("envelope", chk, "--loads", "operating.radial_load_N", v);
    if (rc == 0) rc = cli_check("envelope", chk);
  }
  for (int i = 0; i < q->ns && rc == 0; i++) {
    char v[64];
    snprintf(v, sizeof v, "%.17g", q->speeds[i]);
    *chk = *p;
    rc = cli_apply_option("envelope", chk, "--speeds", "operating.speed_rpm", v);
    if (rc == 0) rc = cli_check("envelope", chk);
  }
  return rc;
}

/* The distinct values v[0..n-1] of the config's envelope points (load:
 * radial loads, else speeds) into out (at most max); their count. */
static int config_axis(const gs_params *p, int load, double *out, int max)
{
  int n = 0;
  for (int i = 0; i < p->envelope.count; i++) {
    const double v = load ? p->envelope.point[i].radial_load : p->envelope.point[i].speed;
    int seen = 0;
    for (int j = 0; j < n && !seen; j++) seen = out[j] == v;
    if (!seen && n < max) out[n++] = v;
  }
  return n;
}

/* Every grid point's start solves on both supports (the light-load check
 * of cli_check_start, with the lowest load that solves), before the run
 * folder is made: the grid of --loads x --speeds (q->speeds in rad/s),
 * or of the config's envelope.  chk is scratch.  0 or the exit status. */
static int envelope_check_starts(const envelope_req *q, const gs_params *p, gs_params *chk)
{
  double L[STUDY_MAX_ENV_AXIS], S[STUDY_MAX_ENV_AXIS];
  int nl = q->nl, ns = q->ns;
  if (nl > 0) memcpy(L, q->loads, (size_t)nl * sizeof L[0]);
  else nl = config_axis(p, 1, L, STUDY_MAX_ENV_AXIS);
  if (ns > 0) memcpy(S, q->speeds, (size_t)ns * sizeof S[0]);
  else ns = config_axis(p, 0, S, STUDY_MAX_ENV_AXIS);
  *chk = *p;
  int k = 0, rc = 0;
  for (int i = 0; i < nl && rc == 0; i++)
    for (int j = 0; j < ns && rc == 0; j++) {
      chk->envelope.point[k++] = (envelope_point){L[i], S[j], 1.0};
      if (k == GS_MAX_ENVELOPE || (i == nl - 1 && j == ns - 1)) {
        chk->envelope.count = k;
        /* the map's points only: the operating point is none of them */
        rc = cli_check_start("envelope", chk, 2, SUPPORT_GES, 1, 1);
        k = 0;
      }
    }
  return rc;
}

/* The config, the checks of the axes, the study set-up, the map and its
 * outputs (DIR/envelope.csv, report.html) into *o (zeroed by the caller);
 * q->speeds goes to rad/s.  0 or the exit status after printing; on an MPI
 * rank >= 1 it returns 0 with o->cs.worker set and nothing to print. */
static int envelope_run(envelope_req *q, int *argc, char ***argv, envelope_out *o)
{
  gs_error err;
  gs_error_clear(&err);
  o->p = gs_malloc(sizeof *o->p);
  o->chk = gs_malloc(sizeof *o->chk);
  int rc = 0;
  if (!o->p || !o->chk) {
    fprintf(stderr, "gesopt envelope: out of memory\n");
    return 1;
  }
  if ((rc = cli_load("envelope", &q->c, o->p)) != 0) return rc;
  if ((rc = envelope_check_axes(q, o->p, o->chk)) != 0) return rc;
  for (int i = 0; i < q->ns; i++) q->speeds[i] *= GS_PI / 30.0; /* rpm -> rad/s */
  if ((rc = envelope_check_starts(q, o->p, o->chk)) != 0) return rc;
  o->cs.quiet = q->c.quiet;
  if ((rc = cli_study_begin("envelope", &o->cs, o->p, q->out_dir, (int)q->jobs, argc, argv)) != 0 ||
      o->cs.worker)
    return rc;

  o->st = study_envelope_run(o->p, q->loads, q->nl, q->speeds, q->ns, &o->cs.s, &o->e, &err);
  if (o->st != GS_OK && o->st != GS_EINTR) return cli_report("envelope", &err);
  /* all or nothing (cli.h, staged outputs) */
  gs_error e2;
  gs_error_clear(&e2);
  if (study_envelope_write(o->e, o->cs.stage.dir, &e2) != GS_OK) return cli_report("envelope", &e2);
  return cli_study_finish("envelope", &o->cs, o->p, o->st, 1);
}

/* The mean difference L_GES - L_rigid over the points steady on both supports (and with
 * --json every point) on stdout; 0 or 1 when the JSON cannot be printed. */
static int envelope_print(const envelope_req *q, const envelope_out *o)
{
  const study_envelope *e = o->e;
  int n = e->nl * e->ns, both = 0;
  double sum = 0.0;
  json_t *pts = q->c.json ? json_array() : NULL;
  for (int k = 0; k < n; k++) {
    const study_req *r = &e->req[0][k], *g = &e->req[1][k];
    int ok_r = r->done && r->status == GS_OK && r->r.steady;
    int ok_g = g->done && g->status == GS_OK && g->r.steady;
    if (ok_r && ok_g) {
      both++;
      sum += g->r.level_dB - r->r.level_dB;
    }
    if (pts) {
      json_t *pt = json_object();
      json_object_set_new(pt, "radial_load_N", json_real(e->load[k / e->ns]));
      json_object_set_new(pt, "speed_rpm", json_real(e->speed[k % e->ns] * 30.0 / GS_PI));
      json_object_set_new(pt, "rigid_level_dB", ok_r ? json_real(r->r.level_dB) : json_null());
      json_object_set_new(pt, "ges_level_dB", ok_g ? json_real(g->r.level_dB) : json_null());
      json_object_set_new(pt, "difference_dB", ok_r && ok_g ? json_real(g->r.level_dB - r->r.level_dB) : json_null());
      json_array_append_new(pts, pt);
    }
  }
  if (!q->c.json) {
    printf("envelope: %d loads x %d speeds, %d points steady on both supports", e->nl, e->ns, both);
    if (both) printf(", mean difference L_GES - L_rigid %+.2f dB (negative: the GES is quieter)", sum / both);
    printf("\n");
    cli_study_wrote("envelope", &o->cs, "envelope.csv, report.html");
    return 0;
  }
  json_t *j = json_object();
  json_object_set_new(j, "out", json_string(q->out_dir));
  json_object_set_new(j, "loads", json_integer(e->nl));
  json_object_set_new(j, "speeds", json_integer(e->ns));
  json_object_set_new(j, "mean_difference_dB", both ? json_real(sum / both) : json_null());
  json_object_set_new(j, "interrupted", json_boolean(o->st == GS_EINTR));
  json_object_set_new(j, "points", pts);
  return cli_print_json(j);
}

int cmd_envelope(int argc, char **argv)
{
  envelope_req q;
  int rc = envelope_parse(argc, argv, &q);
  if (rc != CLI_GO) return rc;
  envelope_out o;
  memset(&o, 0, sizeof o);
  rc = envelope_run(&q, &argc, &argv, &o);
  if (rc == 0 && !o.cs.worker) {
    rc = envelope_print(&q, &o);
    rc = cli_study_interrupted("envelope", o.st, q.out_dir, argc, argv, rc);
  }
  cli_study_destroy(&o.cs);
  study_envelope_destroy(o.e);
  gs_free(o.p);
  gs_free(o.chk);
  return rc;
}
