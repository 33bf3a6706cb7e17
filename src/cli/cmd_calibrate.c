/* cmd_calibrate.c - `gesopt calibrate FILE --data MEASURED.csv --fit
 * KEY=LO:HI [--fit ...] [--forms config|all] [--samples N] [--seed S]
 * [--out DIR] [--jobs N] [--set key=value ...] [--json] [--quiet]`: the
 * uncertain parameters fitted to measured levels (studies/calib.h, docs/
 * model.md section 18).
 *
 * Every row of the data is a simulation request at each parameter point
 * the fit asks for (the config with the row's key columns, its operating
 * point and support, the point's parameters): requests go through the
 * study engine (studies/study.h): DIR's evaluation stores serve what they
 * hold (a second run re-simulates nothing; an interrupted one resumes), the
 * rest runs on --jobs threads.  Writes DIR/calibration.json (parameters
 * with their 95 % intervals, rows with measured, simulated and residual
 * levels, RSS, AIC, the forms), DIR/calibrated.yaml (the config with the
 * estimates and the chosen form: `gesopt optimise DIR/calibrated.yaml`
 * optimises the calibrated model), DIR/config.json, provenance.json and
 * report.html (its calibration section, report/section_calibration.c),
 * all or nothing (cli.h, staged outputs).  Exit 0 when the fit completed,
 * 1 for a failed or interrupted run, 2 for bad usage or bad data (before
 * anything is created).  Under mpirun the simulations are shared over the
 * ranks as sweep's are: rank 0 fits, writes the store and the outputs, and
 * sends each request's config with its items to the worker ranks (par.h);
 * the results are the single-process run's. */
#include "cli/cli.h"
#include "base/alloc.h"
#include "io/fileio.h"
#include "optim/verdict.h"
#include "studies/calib.h"

#include <gsl/gsl_cdf.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_line[] =
    "gesopt calibrate FILE --data MEASURED.csv --fit KEY=LO:HI [--fit ...] [--forms config|all] "
    "[--samples N] [--seed S] [--out DIR] [--jobs N] [--set key=value ...] [--json] [--quiet]";

#define CAL_MAX_FORMS GES_FORM_COUNT

typedef struct cal_req {
  cli_common c;
  const char *data;                    /* --data                           */
  const char *fit[CALIB_MAX_PARAMS];   /* --fit, as given                  */
  int nfit;
  int all_forms;                       /* --forms all                      */
  long samples;                        /* --samples (0: calib.h's default) */
  long seed;                           /* --seed                           */
  long jobs;
  const char *out_dir;                 /* --out (default "calibration")    */
} cal_req;

/* One form's fit. */
typedef struct cal_form {
  int flexure, coupling;               /* the form                         */
  gs_status st;                        /* GS_OK: r holds the fit           */
  char why[512];                       /* the failure, when st != GS_OK    */
  calib_result *r;
  int simulated, served;               /* requests of this form's fit      */
} cal_form;

typedef struct cal_out {
  calib_param par[CALIB_MAX_PARAMS];
  gs_params *p;                        /* the loaded config                */
  calib_data *d;
  cli_study cs;
  double *measured, *sigma;            /* nrows                            */
  int nforms;
  cal_form form[CAL_MAX_FORMS];
  int chosen;                          /* the form whose fit is reported   */
  int tied[CAL_MAX_FORMS];
  double margin;                       /* AIC to the next form             */
  gs_status st;                        /* GS_OK or GS_EINTR                */
} cal_out;

/* ---- the simulator as calib_eval_fn ------------------------------------- */

typedef struct cal_eval {
  const cal_out *o;
  int np;                              /* fitted parameters                */
  const gs_params *rows;               /* nrows row configs under the form */
  const study_setup *s;
  unsigned long long base_hash;
  cal_form *f;                         /* its counters                     */
} cal_eval;

static gs_status cal_levels(void *ctx, int npts, const double *theta, double *L, gs_error *err)
{
  cal_eval *ev = ctx;
  const cal_out *o = ev->o;
  int n = o->d->nrows, np = ev->np, count = npts * n;
  gs_status st = GS_OK;
  gs_params *P = gs_malloc((size_t)count * sizeof *P);
  study_req *q = gs_calloc((size_t)count, sizeof *q);
  if (!P || !q) {
    st = gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
    goto cleanup;
  }
  for (int k = 0; k < npts && st == GS_OK; k++)
    for (int i = 0; i < n && st == GS_OK; i++) {
      gs_params *pi = &P[k * n + i];
      *pi = ev->rows[i];
      for (int j = 0; j < np && st == GS_OK; j++) {
        char a[STUDY_KEY_LEN + 40];
        snprintf(a, sizeof a, "%s=%.17g", o->par[j].key, theta[k * np + j]);
        st = cfg_set(pi, a, "--fit", err);
      }
      q[k * n + i].p = pi;
      q[k * n + i].support = o->d->row[i].support;
    }
  if (st == GS_OK) st = study_evaluate(ev->s, ev->base_hash, "calibrate", count, q, err);
  for (int k = 0; k < count && st == GS_OK; k++) {
    const study_req *r = &q[k];
    int i = k % n;
    ev->f->served += r->served;
    ev->f->simulated += !r->served;
    const int qn = o->d->row[i].quantity;
    double v = qn == CALIB_TRANSMITTED_FORCE ? r->r.housing_level_dB
               : qn == CALIB_SENSOR          ? r->r.sensor_level_dB
                                             : r->r.level_dB;
    L[k] = r->status == GS_OK && r->r.steady ? v : (double)NAN;
  }
cleanup:
  gs_free(P);
  gs_free(q);
  return st;
}

/* ---- options ---------------------------------------------------------------- */

static int cal_parse(int argc, char **argv, cal_req *q)
{
  static const struct option opts[] = {
    {"data", required_argument, NULL, 'd'},  {"fit", required_argument, NULL, 'f'},
    {"forms", required_argument, NULL, 'F'}, {"samples", required_argument, NULL, 'n'},
    {"seed", required_argument, NULL, 'S'},  {"out", required_argument, NULL, 'o'},
    {"jobs", required_argument, NULL, 'J'},  CLI_COMMON_LONGOPTS,
  };
  memset(q, 0, sizeof *q);
  q->jobs = 1;
  q->seed = 35;
  q->out_dir = "calibration";
  int ch, rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, "d:f:F:n:S:o:J:" CLI_COMMON_SHORTOPTS, opts, NULL)) != -1) {
    switch (ch) {
    case 'd': q->data = optarg; break;
    case 'f':
      if (q->nfit == CALIB_MAX_PARAMS)
        return cli_usage_error("calibrate", usage_line, "--fit: at most %d keys", CALIB_MAX_PARAMS);
      q->fit[q->nfit++] = optarg;
      break;
    case 'F':
      if (strcmp(optarg, "all") == 0) q->all_forms = 1;
      else if (strcmp(optarg, "config") == 0) q->all_forms = 0;
      else
        return cli_usage_error("calibrate", usage_line,
                               "--forms: expected config or all, found '%.*s%s'", GS_CLIP(optarg));
      break;
    case 'n':
      if (cli_parse_count("calibrate", NULL, "--samples", optarg, 2, CALIB_MAX_SAMPLES,
                          &q->samples))
        return 2;
      break;
    case 'S':
      if (cli_parse_count("calibrate", NULL, "--seed", optarg, 0, 2147483647L, &q->seed)) return 2;
      break;
    case 'o': q->out_dir = optarg; break;
    case 'J':
      if (cli_parse_count("calibrate", NULL, "--jobs", optarg, 1, 4096, &q->jobs)) return 2;
      break;
    default:
      rc = cli_common_option("calibrate", usage_line, ch, argv, &q->c);
      if (rc != CLI_GO) return rc;
    }
  }
  if (cli_take_file("calibrate", usage_line, argc, argv, &q->c)) return 2;
  if (!q->data) return cli_usage_error("calibrate", usage_line, "expected --data MEASURED.csv");
  if (q->nfit == 0)
    return cli_usage_error("calibrate", usage_line, "expected at least one --fit KEY=LO:HI");
  return CLI_GO;
}

/* ---- the fits ------------------------------------------------------------------ */

/* The form's config: o->p with ring.flexure and ges.coupling set. */
static gs_status form_base(const gs_params *p, const cal_form *f, gs_params *out, gs_error *err)
{
  *out = *p;
  char a[96];
  snprintf(a, sizeof a, "ring.flexure=%s", ring_flexure_name(f->flexure));
  gs_status st = cfg_set(out, a, "--forms", err);
  snprintf(a, sizeof a, "ges.coupling=%s", ges_coupling_name(f->coupling));
  if (st == GS_OK) st = cfg_set(out, a, "--forms", err);
  return st;
}

/* One form's fit into f; GS_OK (a form whose fit failed is f->st), or
 * GS_EINTR / a store or memory error that ends the run. */
static gs_status fit_form(const cal_req *q, cal_out *o, cal_form *f, gs_error *err)
{
  int n = o->d->nrows;
  gs_status st = GS_OK;
  gs_params *fb = gs_malloc(sizeof *fb);
  gs_params *rows = gs_malloc((size_t)n * sizeof *rows);
  if (!fb || !rows) {
    st = gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
    goto cleanup;
  }
  if ((st = form_base(o->p, f, fb, err)) != GS_OK) goto cleanup;
  for (int i = 0; i < n && st == GS_OK; i++) st = calib_row_params(fb, o->d, i, &rows[i], err);
  if (st != GS_OK) goto cleanup;
  cal_eval ev = {o, q->nfit, rows, &o->cs.s, study_hash(o->p), f};
  calib_problem pb;
  memset(&pb, 0, sizeof pb);
  pb.nrows = n;
  pb.measured = o->measured;
  pb.sigma = o->sigma;
  pb.np = q->nfit;
  pb.par = o->par;
  pb.samples = (int)q->samples;
  pb.seed = (uint64_t)q->seed;
  pb.eval = cal_levels;
  pb.ctx = &ev;
  gs_error fe;
  gs_error_clear(&fe);
  f->st = calib_fit(&pb, &f->r, &fe);
  if (f->st == GS_EINPUT || f->st == GS_EINTERNAL) {
    /* this form cannot be fitted (rows not steady, ...): a result */
    snprintf(f->why, sizeof f->why, "%.500s", fe.msg);
  } else if (f->st != GS_OK) {
    *err = fe;
    st = f->st;
  }
cleanup:
  gs_free(fb);
  gs_free(rows);
  return st;
}

/* ---- outputs ------------------------------------------------------------------------ */

static const char *quantity_name(int qn)
{
  return qn == CALIB_TRANSMITTED_FORCE ? "transmitted_force"
         : qn == CALIB_SENSOR            ? "sensor"
                                         : "inner_ring";
}

/* The rms residual in dB of the surface at the estimate (n - p dof). */
static double sigma_dB(const cal_out *o, const calib_result *r)
{
  double s = 0.0;
  for (int i = 0; i < r->nrows; i++) {
    double e = r->surface[i] - o->measured[i];
    s += e * e;
  }
  return sqrt(s / (double)r->dof);
}

static json_t *params_json(const cal_out *o, const calib_result *r)
{
  json_t *a = json_array();
  for (int j = 0; j < r->np; j++) {
    json_t *pj = json_object();
    json_object_set_new(pj, "key", json_string(o->par[j].key));
    json_object_set_new(pj, "estimate", cli_jnum(r->est[j]));
    json_t *ci = json_array();
    json_array_append_new(ci, cli_jnum(r->ci_lo[j]));
    json_array_append_new(ci, cli_jnum(r->ci_hi[j]));
    json_object_set_new(pj, "ci95", ci);
    json_object_set_new(pj, "sd", cli_jnum(r->sd[j]));
    json_object_set_new(pj, "at_bound", json_boolean(r->at_bound[j]));
    json_object_set_new(pj, "identified", json_boolean(r->identified[j]));
    json_t *box = json_array();
    json_array_append_new(box, cli_jnum(o->par[j].lo));
    json_array_append_new(box, cli_jnum(o->par[j].hi));
    json_object_set_new(pj, "box", box);
    json_object_set_new(pj, "log_scale", json_boolean(o->par[j].log_scale));
    json_t *corr = json_array();
    for (int k = 0; k < r->np; k++) json_array_append_new(corr, cli_jnum(r->corr[j * r->np + k]));
    json_object_set_new(pj, "correlation", corr);
    json_t *pi = json_array();
    json_array_append_new(pi, cli_jnum(r->prof_lo[j]));
    json_array_append_new(pi, cli_jnum(r->prof_hi[j]));
    json_object_set_new(pj, "profile_interval", pi);
    json_t *pr = json_array();
    for (int g = 0; g < CALIB_PROFILE_POINTS; g++) {
      json_t *pt = json_object();
      json_object_set_new(pt, "value", cli_jnum(r->prof_x[j][g]));
      json_object_set_new(pt, "rss", cli_jnum(r->prof_rss[j][g]));
      json_array_append_new(pr, pt);
    }
    json_object_set_new(pj, "profile", pr);
    json_array_append_new(a, pj);
  }
  return a;
}

static json_t *form_json(const cal_out *o, const cal_form *f)
{
  json_t *j = json_object();
  json_object_set_new(j, "ring_flexure", json_string(ring_flexure_name(f->flexure)));
  json_object_set_new(j, "ges_coupling", json_string(ges_coupling_name(f->coupling)));
  if (f->st != GS_OK) {
    json_object_set_new(j, "failed", json_string(f->why));
    return j;
  }
  json_object_set_new(j, "parameters", params_json(o, f->r));
  json_object_set_new(j, "rss", cli_jnum(f->r->rss));
  json_object_set_new(j, "sigma_dB", cli_jnum(sigma_dB(o, f->r)));
  json_object_set_new(j, "sigma_hat", cli_jnum(f->r->sigma_hat));
  json_object_set_new(j, "aic", cli_jnum(f->r->aic));
  return j;
}

/* The verdict on the fit: chi^2 = RSS against its dof (the residuals in
 * units of sigma_i), as words, into b. */
static double fit_p_value(const calib_result *r)
{
  return gsl_cdf_chisq_Q(r->rss, (double)r->dof);
}

static void fit_words(const calib_result *r, char *b, size_t size)
{
  double pv = fit_p_value(r);
  if (pv >= 0.05)
    snprintf(b, size,
             "the model explains the data within their scatter (RSS %.3g on %d degrees of "
             "freedom, p = %.2g)",
             r->rss, r->dof, pv);
  else
    snprintf(b, size,
             "the model does not explain the data within their stated scatter (RSS %.3g on %d "
             "degrees of freedom, p = %.2g): a form or a parameter is missing, or sd_dB is "
             "optimistic",
             r->rss, r->dof, pv);
}

static json_t *result_json(const cal_req *q, const cal_out *o)
{
  const cal_form *f = &o->form[o->chosen];
  const calib_result *r = f->r;
  json_t *j = json_object();
  json_object_set_new(j, "data", json_string(q->data));
  json_object_set_new(j, "ring_flexure", json_string(ring_flexure_name(f->flexure)));
  json_object_set_new(j, "ges_coupling", json_string(ges_coupling_name(f->coupling)));
  json_object_set_new(j, "parameters", params_json(o, r));
  json_t *rows = json_array();
  for (int i = 0; i < o->d->nrows; i++) {
    const calib_row *w = &o->d->row[i];
    json_t *rj = json_object();
    json_object_set_new(rj, "line", json_integer((json_int_t)w->line));
    json_object_set_new(rj, "support", json_string(w->support == SUPPORT_GES ? "ges" : "rigid"));
    json_object_set_new(rj, "radial_load_N", cli_jnum(w->load_N));
    json_object_set_new(rj, "speed_rpm", cli_jnum(w->speed_rpm));
    json_object_set_new(rj, "quantity", json_string(quantity_name(w->quantity)));
    for (int k = 0; k < o->d->nkeys; k++)
      json_object_set_new(rj, o->d->key[k], json_string(o->d->value[i * o->d->nkeys + k]));
    json_object_set_new(rj, "sd_dB", cli_jnum(w->sd_dB));
    json_object_set_new(rj, "sigma_dB", cli_jnum(o->sigma[i]));
    json_object_set_new(rj, "measured_dB", cli_jnum(w->level_dB));
    json_object_set_new(rj, "simulated_dB", cli_jnum(r->simulated[i]));
    json_object_set_new(rj, "residual_dB", cli_jnum(r->simulated[i] - w->level_dB));
    json_object_set_new(rj, "surface_dB", cli_jnum(r->surface[i]));
    json_array_append_new(rows, rj);
  }
  json_object_set_new(j, "rows", rows);
  json_object_set_new(j, "rss", cli_jnum(r->rss));
  json_object_set_new(j, "dof", json_integer(r->dof));
  json_object_set_new(j, "sigma_dB", cli_jnum(sigma_dB(o, r)));
  json_object_set_new(j, "sigma_hat", cli_jnum(r->sigma_hat));
  json_object_set_new(j, "t_quantile", cli_jnum(r->t_quantile));
  json_object_set_new(j, "aic", cli_jnum(r->aic));
  json_object_set_new(j, "p_value", cli_jnum(fit_p_value(r)));
  char words[400];
  fit_words(r, words, sizeof words);
  json_object_set_new(j, "verdict", json_string(words));
  json_object_set_new(j, "simulation_scatter_dB",
                      cli_jnum(verdict_level_scatter(o->p->design.level_scatter, VERDICT_REF_WINDOW,
                                                     o->p->steady.measure_revolutions)));
  json_object_set_new(j, "surface_rms_dB", cli_jnum(r->surface_rms_dB));
  json_object_set_new(j, "points_per_form", json_integer(r->points));
  json_object_set_new(j, "stages", json_integer(r->stages));
  json_t *box = json_array();
  for (int k = 0; k < r->np; k++) {
    json_t *b = json_array();
    json_array_append_new(b, cli_jnum(r->box_lo[k]));
    json_array_append_new(b, cli_jnum(r->box_hi[k]));
    json_array_append_new(box, b);
  }
  json_object_set_new(j, "refined_box", box);
  json_object_set_new(j, "samples_seed", json_integer(q->seed));
  if (q->all_forms) {
    json_t *fa = json_array();
    for (int k = 0; k < o->nforms; k++) {
      json_t *fj = form_json(o, &o->form[k]);
      if (o->form[k].st == GS_OK && o->form[k].r)
        json_object_set_new(fj, "delta_aic", cli_jnum(o->form[k].r->aic - r->aic));
      json_object_set_new(fj, "tied_with_preferred", json_boolean(o->tied[k]));
      json_array_append_new(fa, fj);
    }
    json_object_set_new(j, "forms", fa);
    char pf[96];
    snprintf(pf, sizeof pf, "%s / %s", ring_flexure_name(f->flexure),
             ges_coupling_name(f->coupling));
    json_object_set_new(j, "preferred_form", json_string(pf));
    json_object_set_new(j, "preferred_by_aic", cli_jnum(o->margin));
  }
  return j;
}

/* DIR/calibrated.yaml: the config with the estimates and the chosen form. */
static gs_status write_calibrated(const cal_out *o, const char *dir, gs_error *err)
{
  const cal_form *f = &o->form[o->chosen];
  gs_params *c = gs_malloc(sizeof *c);
  if (!c) return gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
  gs_status st = form_base(o->p, f, c, err);
  for (int j = 0; j < f->r->np && st == GS_OK; j++) {
    char a[STUDY_KEY_LEN + 40];
    snprintf(a, sizeof a, "%s=%.17g", o->par[j].key, f->r->est[j]);
    st = cfg_set(c, a, "calibrate", err);
  }
  char path[4400], head[1024];
  snprintf(path, sizeof path, "%s/calibrated.yaml", dir);
  int off = snprintf(head, sizeof head,
                     "# gesopt calibrate: the config with the estimates fitted to %s under the "
                     "form %s / %s:\n",
                     o->d->path, ring_flexure_name(f->flexure), ges_coupling_name(f->coupling));
  for (int j = 0; j < f->r->np && off < (int)sizeof head; j++)
    off += snprintf(head + off, sizeof head - (size_t)off, "#   %s = %.6g, 95 %% [%.6g, %.6g]%s\n",
                    o->par[j].key, f->r->est[j], f->r->ci_lo[j], f->r->ci_hi[j],
                    f->r->identified[j] ? "" : " (not identified from these data)");
  if (st == GS_OK) st = cli_write_config_yaml(c, head, path, err);
  gs_free(c);
  return st;
}

/* ---- the run ---------------------------------------------------------------------------- */

static int cal_run(const cal_req *q, int *argc, char ***argv, cal_out *o)
{
  gs_error err;
  gs_error_clear(&err);
  int rc;
  o->p = gs_malloc(sizeof *o->p);
  if (!o->p) {
    fprintf(stderr, "gesopt calibrate: out of memory\n");
    return 1;
  }
  for (int j = 0; j < q->nfit; j++)
    if (calib_parse_fit(q->fit[j], &o->par[j], &err) != GS_OK) return cli_report("calibrate", &err);
  if ((rc = cli_load("calibrate", &q->c, o->p)) != 0) return rc;
  if (calib_check_fit(o->p, o->par, q->nfit, &err) != GS_OK) return cli_report("calibrate", &err);
  if (calib_data_read(q->data, o->p, q->nfit + 1, &o->d, &err) != GS_OK)
    return cli_report("calibrate", &err);
  for (int k = 0; k < o->d->nkeys; k++)
    for (int j = 0; j < q->nfit; j++)
      if (strcmp(o->d->key[k], o->par[j].key) == 0) {
        fprintf(stderr, "gesopt calibrate: %s:%lu:%lu: column '%s': the key is fitted (--fit): a "
                        "column would fix it\n", q->data, o->d->header_line, o->d->key_col[k],
                o->d->key[k]);
        return 2;
      }
  if ((rc = cli_check_run("calibrate", o->p, 0)) != 0) return rc;
  int n = o->d->nrows;
  o->measured = gs_malloc((size_t)n * sizeof *o->measured);
  o->sigma = gs_malloc((size_t)n * sizeof *o->sigma);
  gs_params *rp = gs_malloc(sizeof *rp);
  if (!o->measured || !o->sigma || !rp) {
    gs_free(rp);
    fprintf(stderr, "gesopt calibrate: out of memory\n");
    return 1;
  }
  for (int i = 0; i < n; i++) {
    /* sigma_i^2 = sd_i^2 + the simulated level's scatter at its row's window */
    calib_row_params(o->p, o->d, i, rp, &err);
    double s = verdict_level_scatter(rp->design.level_scatter, VERDICT_REF_WINDOW,
                                     rp->steady.measure_revolutions);
    o->measured[i] = o->d->row[i].level_dB;
    o->sigma[i] = sqrt(o->d->row[i].sd_dB * o->d->row[i].sd_dB + s * s);
    if (!(o->sigma[i] > 0.0)) {
      gs_free(rp);
      fprintf(stderr, "gesopt calibrate: %s:%lu:1: sd_dB 0 with no simulated scatter "
                      "(design.level_scatter_dB 0): the row has no weight\n", q->data,
              o->d->row[i].line);
      return 2;
    }
  }
  gs_free(rp);

  o->cs.quiet = q->c.quiet;
  rc = cli_study_begin("calibrate", &o->cs, o->p, q->out_dir, (int)q->jobs, argc, argv);
  if (rc != 0 || o->cs.worker) return rc;
  /* every parameter point is its own model: all of them in one store */
  o->cs.s.one_store = 1;
  if (q->all_forms) {
    o->nforms = GES_FORM_COUNT;
    for (int k = 0; k < GES_FORM_COUNT; k++)
      ges_form_kind(k, &o->form[k].flexure, &o->form[k].coupling);
  } else {
    o->nforms = 1;
    o->form[0].flexure = (int)o->p->ring.flexure;
    o->form[0].coupling = (int)o->p->ges.coupling;
  }
  gs_status st = GS_OK;
  for (int k = 0; k < o->nforms && st == GS_OK; k++) st = fit_form(q, o, &o->form[k], &err);
  if (st != GS_OK) {
    o->st = st;
    /* interrupted: the answered points are in the store; the resume hint
     * (cmd_calibrate, cli_study_interrupted) says the rest */
    if (st == GS_EINTR) return cli_study_finish("calibrate", &o->cs, o->p, st, 0);
    return cli_report("calibrate", &err);
  }
  double aic[CAL_MAX_FORMS];
  for (int k = 0; k < o->nforms; k++)
    aic[k] = o->form[k].st == GS_OK ? o->form[k].r->aic : (double)NAN;
  o->chosen = calib_prefer(aic, o->nforms, o->tied, &o->margin);
  if (o->chosen < 0) {
    for (int k = 0; k < o->nforms; k++)
      fprintf(stderr, "gesopt calibrate: %s / %s: %s\n", ring_flexure_name(o->form[k].flexure),
              ges_coupling_name(o->form[k].coupling), o->form[k].why);
    return 1;
  }
  st = study_write_json(result_json(q, o), o->cs.stage.dir, "calibration.json", &err);
  if (st == GS_OK) st = write_calibrated(o, o->cs.stage.dir, &err);
  if (st != GS_OK) return cli_report("calibrate", &err);
  return cli_study_finish("calibrate", &o->cs, o->p, GS_OK, 1);
}

/* ---- the terminal ------------------------------------------------------------------------ */

static void print_params(const cal_out *o, const calib_result *r)
{
  printf("%-28s %12s %27s %11s  %s\n", "parameter", "estimate", "95 % interval", "sd",
         "identified");
  for (int j = 0; j < r->np; j++) {
    printf("%-28s %12.5g [%12.5g, %12.5g] %11.3g  %s\n", o->par[j].key, r->est[j], r->ci_lo[j],
           r->ci_hi[j], r->sd[j], r->identified[j] ? "yes" : "NO");
    if (!r->identified[j])
      printf("  %s: not identified from these data (%s); the profile of the objective keeps "
             "%.5g..%.5g (RSS within t^2/dof of its least)\n",
             o->par[j].key, isfinite(r->sd[j]) ? "the interval reaches a bound of the box"
                                               : "a flat direction",
             r->prof_lo[j], r->prof_hi[j]);
  }
  if (r->np > 1) {
    printf("correlation:");
    for (int j = 0; j < r->np; j++)
      for (int k = j + 1; k < r->np; k++)
        printf(" %s~%s %+.3f", o->par[j].key, o->par[k].key, r->corr[j * r->np + k]);
    printf("\n");
  }
}

static int cal_print(const cal_req *q, const cal_out *o)
{
  const cal_form *f = &o->form[o->chosen];
  const calib_result *r = f->r;
  if (q->c.json) {
    char path[4400];
    snprintf(path, sizeof path, "%s/calibration.json", cli_stage_results(&o->cs.stage));
    json_t *j = json_load_file(path, 0, NULL);
    if (!j) j = json_object();
    json_object_set_new(j, "out", json_string(q->out_dir));
    return cli_print_json(j);
  }
  printf("\ncalibration: %d rows of %s, %d parameter%s, form %s / %s\n", o->d->nrows, q->data,
         r->np, r->np > 1 ? "s" : "", ring_flexure_name(f->flexure),
         ges_coupling_name(f->coupling));
  print_params(o, r);
  printf("\n%5s %-6s %8s %8s %10s %10s %9s\n", "line", "support", "load N", "rpm", "measured",
         "simulated", "residual");
  for (int i = 0; i < o->d->nrows; i++) {
    const calib_row *w = &o->d->row[i];
    printf("%5lu %-6s %8.1f %8.0f %10.2f %10.2f %+9.2f\n", w->line,
           w->support == SUPPORT_GES ? "ges" : "rigid", w->load_N, w->speed_rpm, w->level_dB,
           r->simulated[i], r->simulated[i] - w->level_dB);
  }
  char words[400];
  fit_words(r, words, sizeof words);
  printf("(levels dB re 9.81e-3 m/s^2; simulated: the model at the estimate; rms residual of the "
         "surface %.3f dB, sigma_hat %.3f)\nfit: %s\n",
         sigma_dB(o, r), r->sigma_hat, words);
  if (q->all_forms) {
    printf("\n%-24s %10s %10s %10s %9s  %s\n", "form", "RSS", "sigma dB", "AIC", "dAIC",
           "estimates");
    for (int k = 0; k < o->nforms; k++) {
      const cal_form *g = &o->form[k];
      char name[64];
      snprintf(name, sizeof name, "%s / %s", ring_flexure_name(g->flexure),
               ges_coupling_name(g->coupling));
      if (g->st != GS_OK) {
        printf("%-24s failed: %s\n", name, g->why);
        continue;
      }
      printf("%-24s %10.4g %10.3f %10.3f %+9.3f ", name, g->r->rss, sigma_dB(o, g->r), g->r->aic,
             g->r->aic - r->aic);
      for (int j = 0; j < g->r->np; j++)
        printf(" %.4g%s", g->r->est[j], g->r->identified[j] ? "" : " (not identified)");
      printf("\n");
    }
    int nt = 0;
    for (int k = 0; k < o->nforms; k++) nt += o->tied[k];
    if (nt == 0)
      printf("the data prefer %s / %s by %.2f AIC units over the next form\n",
             ring_flexure_name(f->flexure), ges_coupling_name(f->coupling), o->margin);
    else {
      printf("the data prefer %s / %s, but do not tell it apart (within %.0f AIC units) from:",
             ring_flexure_name(f->flexure), ges_coupling_name(f->coupling), CALIB_AIC_TIE);
      for (int k = 0; k < o->nforms; k++)
        if (o->tied[k])
          printf(" %s / %s (%+.2f)", ring_flexure_name(o->form[k].flexure),
                 ges_coupling_name(o->form[k].coupling), o->form[k].r->aic - r->aic);
      printf("\n");
    }
  }
  int sim = 0, served = 0;
  for (int k = 0; k < o->nforms; k++) sim += o->form[k].simulated, served += o->form[k].served;
  printf("calibrate: %d requests, %d simulated (identical requests once), %d from the store\n",
         sim + served, sim, served);
  cli_study_wrote("calibrate", &o->cs, "calibration.json, calibrated.yaml, report.html");
  return 0;
}

int cmd_calibrate(int argc, char **argv)
{
  cal_req q;
  int rc = cal_parse(argc, argv, &q);
  if (rc != CLI_GO) return rc;
  cal_out o;
  memset(&o, 0, sizeof o);
  rc = cal_run(&q, &argc, &argv, &o);
  if (rc == 0 && !o.cs.worker && o.st == GS_OK) rc = cal_print(&q, &o);
  if (o.st == GS_EINTR) rc = cli_study_interrupted("calibrate", o.st, q.out_dir, argc, argv, rc);
  cli_study_destroy(&o.cs);
  for (int k = 0; k < o.nforms; k++) calib_result_destroy(o.form[k].r);
  calib_data_destroy(o.d);
  gs_free(o.measured);
  gs_free(o.sigma);
  gs_free(o.p);
  return rc;
}
