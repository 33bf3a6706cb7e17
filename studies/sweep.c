/*
 * sweep.c - the parameter sweep: --vary axes (FROM:TO:STEP ranges or
 * lists, in the key's config unit), their row-major grid (study.h: grid
 * order) on the selected supports, sweep.csv and sweep.json.
 */
#include "studies/study_impl.h"
#include "base/alloc.h"
#include "io/config.h"
#include "io/config_ranges.h"
#include "io/sim_hash.h"
#include "optim/constraints.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Parsing                                                                  */
/* ------------------------------------------------------------------------ */

static int parse_double(const char *s, double *v)
{
  char *end = NULL;
  errno = 0;
  double x = strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x)) return 0;
  *v = x;
  return 1;
}

/* Split "FROM:TO:STEP" into numbers v (at most max); 1 ok, 0 bad (msg set). */
static int expand_range(const char *text, double *v, int max, int *count, char *msg,
                        size_t msgsize)
{
  char buf[256];
  if (strlen(text) >= sizeof buf) {
    snprintf(msg, msgsize, "range too long");
    return 0;
  }
  snprintf(buf, sizeof buf, "%s", text);
  char *c1 = strchr(buf, ':');
  char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c1 || !c2 || strchr(c2 + 1, ':')) {
    snprintf(msg, msgsize, "expected FROM:TO:STEP");
    return 0;
  }
  *c1 = '\0';
  *c2 = '\0';
  double from, to, step;
  if (!parse_double(buf, &from) || !parse_double(c1 + 1, &to) || !parse_double(c2 + 1, &step)) {
    snprintf(msg, msgsize, "FROM, TO and STEP must be numbers");
    return 0;
  }
  if (step == 0.0) {
    snprintf(msg, msgsize, "STEP must not be 0");
    return 0;
  }
  if ((to - from) * step < 0.0) {
    snprintf(msg, msgsize, "STEP %g goes away from TO (FROM %g, TO %g)", step, from, to);
    return 0;
  }
  double nsteps = (to - from) / step;
  if (nsteps + 1.0 > (double)max) {
    snprintf(msg, msgsize, "more than %d values", max);
    return 0;
  }
  int n = (int)floor(nsteps + 1e-9) + 1;
  for (int i = 0; i < n; i++) {
    double x = from + (double)i * step;
    if (fabs(x) < 1e-12 * fabs(step)) x = 0.0;
    v[i] = x;
  }
  *count = n;
  return 1;
}

/* An argument in a message: at most 60 characters, then "..." */
#define VARY_CLIP(s) 60, (s), (strlen(s) > 60 ? "..." : "")

gs_status study_parse_vary(const char *arg, study_axis *ax, gs_error *err)
{
  memset(ax, 0, sizeof *ax);
  const char *eq = strchr(arg, '=');
  if (!eq) return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: expected KEY=LIST or KEY=FROM:TO:STEP", VARY_CLIP(arg));
  size_t klen = (size_t)(eq - arg);
  if (klen == 0) return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: empty key", VARY_CLIP(arg));
  if (klen >= STUDY_KEY_LEN) return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: key too long", VARY_CLIP(arg));
  memcpy(ax->key, arg, klen);
  ax->key[klen] = '\0';
  const char *list = eq + 1;
  if (!*list) return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: no values", VARY_CLIP(arg));
  if (strchr(list, ':')) {
    double v[STUDY_MAX_VALUES];
    char msg[160];
    int n = 0;
    if (!expand_range(list, v, STUDY_MAX_VALUES, &n, msg, sizeof msg))
      return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: %s", VARY_CLIP(arg), msg);
    for (int i = 0; i < n; i++) {
      snprintf(ax->value[i], STUDY_VALUE_LEN, "%.10g", v[i]);
      ax->num[i] = v[i];
    }
    ax->count = n;
    return GS_OK;
  }
  const char *s = list;
  while (1) {
    const char *c = strchr(s, ',');
    size_t len = c ? (size_t)(c - s) : strlen(s);
    if (len == 0) return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: empty value in the list", VARY_CLIP(arg));
    if (len >= STUDY_VALUE_LEN)
      return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: value longer than %d characters", VARY_CLIP(arg),
                          STUDY_VALUE_LEN - 1);
    if (ax->count >= STUDY_MAX_VALUES)
      return gs_error_set(err, GS_EINPUT, "--vary %.*s%s: more than %d values", VARY_CLIP(arg), STUDY_MAX_VALUES);
    memcpy(ax->value[ax->count], s, len);
    ax->value[ax->count][len] = '\0';
    double x;
    ax->num[ax->count] = parse_double(ax->value[ax->count], &x) ? x : (double)NAN;
    ax->count++;
    if (!c) break;
    s = c + 1;
  }
  return GS_OK;
}

gs_status study_parse_numbers(const char *option, const char *arg, double *v, int max,
                              int *count, gs_error *err)
{
  *count = 0;
  if (!*arg) return gs_error_set(err, GS_EINPUT, "%s: no values", option);
  if (strchr(arg, ':')) {
    char msg[160];
    if (!expand_range(arg, v, max, count, msg, sizeof msg))
      return gs_error_set(err, GS_EINPUT, "%s %s: %s", option, arg, msg);
  } else {
    const char *s = arg;
    while (1) {
      const char *c = strchr(s, ',');
      size_t len = c ? (size_t)(c - s) : strlen(s);
      char buf[64];
      if (len == 0 || len >= sizeof buf)
        return gs_error_set(err, GS_EINPUT, "%s %s: empty or too long value", option, arg);
      if (*count >= max) return gs_error_set(err, GS_EINPUT, "%s %s: more than %d values", option, arg, max);
      memcpy(buf, s, len);
      buf[len] = '\0';
      if (!parse_double(buf, &v[*count]))
        return gs_error_set(err, GS_EINPUT, "%s %s: '%s' is not a number", option, arg, buf);
      (*count)++;
      if (!c) break;
      s = c + 1;
    }
  }
  for (int i = 0; i < *count; i++)
    if (!(v[i] > 0.0))
      return gs_error_set(err, GS_EINPUT, "%s %s: values must be positive, found %g", option, arg, v[i]);
  return GS_OK;
}

gs_status study_check_axes(const study_axis *ax, int naxes, gs_error *err)
{
  gs_error_clear(err);
  for (int i = 0; i < naxes; i++) {
    for (int j = 0; j < i; j++)
      if (strcmp(ax[i].key, ax[j].key) == 0)
        gs_error_add(err, GS_EINPUT, "--vary %s: the key is varied twice (--vary %d and %d); "
                     "give its values in one --vary", ax[i].key, j + 1, i + 1);
    if (strncmp(ax[i].key, "design.", 7) == 0 || strncmp(ax[i].key, "envelope.", 9) == 0)
      gs_error_add(err, GS_EINPUT, "--vary %s: no simulation reads %s.* (the optimiser's "
                   "settings); vary a key of the model or the operating point (e.g. "
                   "ges.beam_thickness_mm, operating.speed_rpm)", ax[i].key,
                   ax[i].key[0] == 'd' ? "design" : "envelope");
    /* the rotor is no part of a bearing simulation: its critical speeds
     * come from gesopt stiffness, a sweep would repeat one level */
    if (strncmp(ax[i].key, "rotor.", 6) == 0)
      gs_error_add(err, GS_EINPUT, "--vary %s: no simulation reads rotor.* (the rotor's "
                   "critical speeds are gesopt stiffness's, at every envelope point); vary a "
                   "key of the model or the operating point", ax[i].key);
    /* a value given twice would be simulated once and written twice */
    for (int a = 0; a < ax[i].count; a++)
      for (int b = 0; b < a; b++) {
        const int same = isnan(ax[i].num[a]) || isnan(ax[i].num[b])
                             ? strcmp(ax[i].value[a], ax[i].value[b]) == 0
                             : ax[i].num[a] == ax[i].num[b];
        if (same)
          gs_error_add(err, GS_EINPUT, "--vary %s: the value %s is given twice (values %d and "
                       "%d); give each value once", ax[i].key, ax[i].value[a], b + 1, a + 1);
      }
  }
  return err ? err->code : GS_OK;
}

gs_status study_grid_count(const study_axis *ax, int naxes, long limit, long *count,
                           gs_error *err)
{
  long n = 1;
  for (int i = 0; i < naxes; i++) {
    if (ax[i].count < 1) return gs_error_set(err, GS_EINPUT, "--vary %s: no values", ax[i].key);
    if (n > limit / ax[i].count)
      return gs_error_set(err, GS_EINPUT, "sweep: the grid has more than %ld points", limit);
    n *= ax[i].count;
  }
  *count = n;
  return GS_OK;
}

void study_grid_index(const study_axis *ax, int naxes, long k, int *idx)
{
  for (int i = naxes - 1; i >= 0; i--) {
    idx[i] = (int)(k % ax[i].count);
    k /= ax[i].count;
  }
}

/* ------------------------------------------------------------------------ */
/* Sweep                                                                    */
/* ------------------------------------------------------------------------ */

void study_sweep_destroy(study_sweep *sw)
{
  if (!sw) return;
  gs_free(sw->axis);
  gs_free(sw->row);
  gs_free(sw);
}

/* Every value of every axis accepted by cfg_set on its own (on a copy of
 * base) and inside the key's plausible range (cfg_check_plausible, with its
 * unit-slip hint, as --set and the config get): a bad key or value is a
 * usage error (GS_EINPUT), not an invalid grid point. */
gs_status study_sweep_check(const gs_params *base, const study_axis *ax, int naxes,
                            gs_error *err)
{
  for (int a = 0; a < naxes; a++)
    for (int v = 0; v < ax[a].count; v++) {
      gs_params q = *base;
      char assign[STUDY_KEY_LEN + STUDY_VALUE_LEN + 2];
      snprintf(assign, sizeof assign, "%s=%s", ax[a].key, ax[a].value[v]);
      gs_error e;
      gs_error_clear(&e);
      if (cfg_set(&q, assign, "--vary", &e) != GS_OK)
        return gs_error_set(err, GS_EINPUT, "%s", e.msg);
      if (cfg_check_plausible(&q, &e) != GS_OK)
        return gs_error_set(err, GS_EINPUT, "--vary %s: %s", assign, e.msg);
    }
  return GS_OK;
}

/* The key of a rigid-support simulation: the rigid support has no beams and
 * no ring modes (physics/model.c: create_support), so the ges.* and
 * design.* keys do not change it; with them set back to base's, two points
 * whose keys match are one simulation (cfg_sim_hash and the store's own
 * coordinates, load and speed). */
typedef struct rigid_key {
  unsigned long long hash;
  double load, speed;
  int req;
} rigid_key;

static rigid_key rigid_key_of(const gs_params *base, const gs_params *p)
{
  gs_params q = *p;
  q.ges = base->ges;
  q.design = base->design;
  return (rigid_key){.hash = cfg_sim_hash(&q), .load = q.operating.radial_load,
                     .speed = q.operating.speed, .req = -1};
}

/* The rows of the npts grid points (nsup supports each, rigid first) into
 * sw->row, each point's config into pp, and one request per valid row into
 * req, with link[row] its request or -1 (an invalid point: the reason is in
 * the row).  A rigid row whose simulation an earlier rigid row already
 * asks for (rigid_key) shares that request: each distinct rigid
 * configuration is simulated once.  The number of requests. */
static int grid_requests(const gs_params *base, const study_axis *ax, int naxes, int supports,
                         int nsup, long npts, study_sweep *sw, gs_params *pp, study_req *req,
                         int *link)
{
  int nreq = 0, nrk = 0;
  rigid_key *rk = gs_malloc((size_t)(npts > 0 ? npts : 1) * sizeof *rk);
  for (long k = 0; k < npts; k++) {
    int idx[STUDY_MAX_AXES];
    study_grid_index(ax, naxes, k, idx);
    pp[k] = *base;
    gs_error e;
    gs_error_clear(&e);
    int valid = 1;
    for (int a = 0; a < naxes && valid; a++) {
      char assign[STUDY_KEY_LEN + STUDY_VALUE_LEN + 2];
      snprintf(assign, sizeof assign, "%s=%s", ax[a].key, ax[a].value[idx[a]]);
      if (cfg_set(&pp[k], assign, "--vary", &e) != GS_OK) valid = 0;
    }
    if (valid && cfg_check(&pp[k], &e) != GS_OK) valid = 0;
    int r0 = (int)(k * nsup);
    for (int j = 0; j < nsup; j++) {
      study_row *row = &sw->row[r0 + j];
      row->point = k;
      memcpy(row->idx, idx, sizeof idx);
      row->support = (nsup == 2 ? (j == 0 ? SUPPORT_RIGID : SUPPORT_GES)
                                : (supports & STUDY_GES ? SUPPORT_GES : SUPPORT_RIGID));
      row->valid = valid;
      link[r0 + j] = -1;
      if (!valid) {
        const char *nl = strchr(e.msg, '\n');
        int len = nl ? (int)(nl - e.msg) : (int)strlen(e.msg);
        snprintf(row->reason, sizeof row->reason, "invalid: %.*s", len > 240 ? 240 : len, e.msg);
        continue;
      }
      if (row->support == SUPPORT_RIGID && rk) {
        rigid_key key = rigid_key_of(base, &pp[k]);
        int same = -1;
        for (int i = 0; i < nrk && same < 0; i++)
          if (rk[i].hash == key.hash && rk[i].load == key.load && rk[i].speed == key.speed)
            same = rk[i].req;
        if (same >= 0) {
          link[r0 + j] = same;
          continue;
        }
        key.req = nreq;
        rk[nrk++] = key;
      }
      req[nreq].p = &pp[k];
      req[nreq].support = row->support;
      link[r0 + j] = nreq++;
    }
  }
  gs_free(rk);
  return nreq;
}

/* The answered requests back into their rows (status, served, result,
 * reason); a request not answered reads GS_EINTR. */
static void collect_rows(study_sweep *sw, const study_req *req, const int *link)
{
  for (int i = 0; i < sw->nrows; i++) {
    study_row *row = &sw->row[i];
    row->status = GS_OK;
    if (link[i] < 0) continue;
    const study_req *q = &req[link[i]];
    row->status = q->done ? q->status : GS_EINTR;
    row->served = q->served;
    row->r = q->r;
    study_req_reason(q, row->reason, sizeof row->reason);
  }
}

/* Each GES row against its point's rigid row (verdict_make at the point's
 * window) and its design's constraints (con_describe's smallest margin). */
static void sweep_compare(study_sweep *sw, const gs_params *base, const gs_params *pp)
{
  for (int i = 0; i < sw->nrows; i++) {
    study_row *row = &sw->row[i];
    row->difference_dB = (double)NAN;
    row->v = (verdict){.kind = VERDICT_NA, .difference_dB = (double)NAN, .scatter_dB = (double)NAN};
    row->con_checked = 0;
    if (row->support != SUPPORT_GES || !row->valid) continue;
    const gs_params *p = &pp[row->point];
    const study_row *rig = NULL;
    for (int j = 0; j < sw->nrows && !rig; j++)
      if (sw->row[j].point == row->point && sw->row[j].support == SUPPORT_RIGID) rig = &sw->row[j];
    const int ok = row->status == GS_OK && row->r.steady;
    const int rok = rig && rig->valid && rig->status == GS_OK && rig->r.steady;
    if (rig) {
      row->difference_dB = ok && rok ? row->r.level_dB - rig->r.level_dB : (double)NAN;
      verdict_make(row->difference_dB,
                   verdict_difference_scatter(base->design.level_scatter, p->steady.measure_revolutions),
                   "the rigid support", &row->v);
    }
    con_values cv;
    gs_error e;
    gs_error_clear(&e);
    const double fmax = con_max_load(p);
    if (con_evaluate(p, fmax, opt_static_ges, NULL, &cv, &e) != GS_OK) continue;
    row->con_checked = 1;
    row->feasible = cv.feasible;
    row->min_margin_pct = (double)INFINITY;
    row->min_margin_con = "";
    for (int c = 0; c < CON_COUNT; c++) {
      con_desc d;
      if (con_describe(p, fmax, &cv, c, &d) && d.margin_pct < row->min_margin_pct) {
        row->min_margin_pct = d.margin_pct;
        row->min_margin_con = d.name;
      }
    }
  }
}

gs_status study_sweep_run(const gs_params *base, const study_axis *ax, int naxes, int supports,
                          const study_setup *s, study_sweep **out, gs_error *err)
{
  gs_status st = GS_OK;
  gs_params *pp = NULL;
  study_req *req = NULL;
  study_sweep *sw = NULL;
  int *link = NULL; /* row -> its request, -1 for invalid points */
  *out = NULL;
  if (naxes < 1 || naxes > STUDY_MAX_AXES)
    return gs_error_set(err, GS_EINPUT, "sweep: expected 1 to %d --vary options, found %d",
                        STUDY_MAX_AXES, naxes);
  if (!(supports & STUDY_BOTH)) return gs_error_set(err, GS_EINPUT, "sweep: no support selected");
  long npts = 0;
  if ((st = study_grid_count(ax, naxes, STUDY_MAX_POINTS, &npts, err)) != GS_OK) return st;
  int nsup = (supports & STUDY_RIGID ? 1 : 0) + (supports & STUDY_GES ? 1 : 0);
  if ((st = study_sweep_check(base, ax, naxes, err)) != GS_OK) return st;

  sw = gs_calloc(1, sizeof *sw);
  if (sw) sw->axis = gs_malloc((size_t)naxes * sizeof *sw->axis);
  if (sw) sw->row = gs_calloc((size_t)(npts * nsup), sizeof *sw->row);
  pp = gs_malloc((size_t)npts * sizeof *pp);
  req = gs_calloc((size_t)(npts * nsup), sizeof *req);
  link = gs_malloc((size_t)(npts * nsup) * sizeof *link);
  if (!sw || !sw->axis || !sw->row || !pp || !req || !link) {
    st = gs_error_set(err, GS_ENOMEM, "sweep: out of memory (%ld points)", npts);
    goto cleanup;
  }
  memcpy(sw->axis, ax, (size_t)naxes * sizeof *ax);
  sw->naxes = naxes;
  sw->supports = supports;
  sw->npoints = npts;
  sw->nrows = (int)(npts * nsup);

  int nreq = grid_requests(base, ax, naxes, supports, nsup, npts, sw, pp, req, link);
  st = study_evaluate(s, study_hash(base), "sweep", nreq, req, err);
  collect_rows(sw, req, link);
  sweep_compare(sw, base, pp);
  if (st == GS_OK || st == GS_EINTR) {
    *out = sw;
    sw = NULL;
  }

cleanup:
  study_sweep_destroy(sw);
  gs_free(pp);
  gs_free(req);
  gs_free(link);
  return st;
}

/* The header line of sweep.csv: the point, one column per axis, then the
 * response, the verdict and the constraint columns. */
static void sweep_csv_header(FILE *f, const study_sweep *sw)
{
  fputs("point", f);
  for (int a = 0; a < sw->naxes; a++) fprintf(f, ",%s", sw->axis[a].key);
  fputs(",support,valid,steady,served,level_dB,housing_level_dB,a_rms_m_s2,cage_slip,f_vc_Hz", f);
  for (int k = 0; k < SIM_PEAKS; k++) fprintf(f, ",peak%d_m_s2", k + 1);
  fputs(",difference_dB,verdict,feasible,min_margin_percent,min_margin_constraint,reason,"
        "travel_stop_contact\n", f);
}

/* One row of sweep.csv (sweep_csv_header's columns); the response blank
 * unless the run was valid and steady. */
static void sweep_csv_row(FILE *f, const study_sweep *sw, const study_row *row)
{
  int ok = row->valid && row->status == GS_OK && row->r.steady;
  fprintf(f, "%ld", row->point);
  for (int a = 0; a < sw->naxes; a++) fprintf(f, ",%s", sw->axis[a].value[row->idx[a]]);
  fprintf(f, ",%s,%d,%d,%d", study_support_name(row->support), row->valid, ok, row->served);
  const double nan = (double)NAN;
  study_csv_num(f, ok ? row->r.level_dB : nan);
  study_csv_num(f, ok ? row->r.housing_level_dB : nan);
  study_csv_num(f, ok ? row->r.a_rms : nan);
  study_csv_num(f, ok ? row->r.cage_slip : nan);
  study_csv_num(f, ok ? row->r.f_vc : nan);
  for (int k = 0; k < SIM_PEAKS; k++) study_csv_num(f, ok ? row->r.peaks[k] : nan);
  study_csv_num(f, row->difference_dB);
  study_csv_text(f, row->support == SUPPORT_GES ? row->v.words : "");
  if (row->con_checked) {
    fprintf(f, ",%d", row->feasible);
    study_csv_num(f, row->min_margin_pct);
    fprintf(f, ",%s", row->min_margin_con);
  } else {
    fputs(",,,", f);
  }
  study_csv_text(f, row->reason);
  /* the design rests on its travel stop (simulate's warning), 0 or 1 */
  const int stop = row->valid && row->status == GS_OK && row->r.travel_stop_contact;
  fprintf(f, ",%d\n", stop);
}

/* One row of sweep.json's "rows": the CSV row's fields, the axis values as
 * numbers where they parse, the verdict for the GES rows. */
static json_t *sweep_json_row(const study_sweep *sw, const study_row *row)
{
  int ok = row->valid && row->status == GS_OK && row->r.steady;
  json_t *jr = json_object();
  json_t *jv = json_object();
  json_object_set_new(jr, "point", json_integer(row->point));
  for (int a = 0; a < sw->naxes; a++) {
    const study_axis *ax = &sw->axis[a];
    double x = ax->num[row->idx[a]];
    json_object_set_new(jv, ax->key, isfinite(x) ? json_real(x) : json_string(ax->value[row->idx[a]]));
  }
  json_object_set_new(jr, "values", jv);
  const double nan = (double)NAN;
  json_t *jp = json_array();
  for (int k = 0; k < SIM_PEAKS; k++) json_array_append_new(jp, study_json_num(ok ? row->r.peaks[k] : nan));
  const int stop = row->valid && row->status == GS_OK && row->r.travel_stop_contact;
  json_object_set_new(jr, "support", json_string(study_support_name(row->support)));
  json_object_set_new(jr, "valid", json_boolean(row->valid));
  json_object_set_new(jr, "steady", json_boolean(ok));
  json_object_set_new(jr, "served_from_store", json_boolean(row->served));
  json_object_set_new(jr, "level_dB", study_json_num(ok ? row->r.level_dB : nan));
  json_object_set_new(jr, "housing_level_dB", study_json_num(ok ? row->r.housing_level_dB : nan));
  json_object_set_new(jr, "a_rms_m_s2", study_json_num(ok ? row->r.a_rms : nan));
  json_object_set_new(jr, "cage_slip", study_json_num(ok ? row->r.cage_slip : nan));
  json_object_set_new(jr, "f_vc_Hz", study_json_num(ok ? row->r.f_vc : nan));
  json_object_set_new(jr, "peaks_m_s2", jp);
  if (row->support == SUPPORT_GES) {
    json_object_set_new(jr, "difference_dB", study_json_num(row->difference_dB));
    json_object_set_new(jr, "verdict", verdict_json(&row->v));
  }
  if (row->con_checked) {
    json_object_set_new(jr, "feasible", json_boolean(row->feasible));
    json_object_set_new(jr, "min_margin_percent", study_json_num(row->min_margin_pct));
    json_object_set_new(jr, "min_margin_constraint", json_string(row->min_margin_con));
  }
  json_object_set_new(jr, "reason", json_string(row->reason));
  json_object_set_new(jr, "travel_stop_contact", json_boolean(stop));
  return jr;
}

/* sweep.json's "axes": each axis's key and its values as given. */
static json_t *sweep_json_axes(const study_sweep *sw)
{
  json_t *axes = json_array();
  for (int a = 0; a < sw->naxes; a++) {
    json_t *ja = json_object();
    json_t *vals = json_array();
    for (int v = 0; v < sw->axis[a].count; v++) json_array_append_new(vals, json_string(sw->axis[a].value[v]));
    json_object_set_new(ja, "key", json_string(sw->axis[a].key));
    json_object_set_new(ja, "values", vals);
    json_array_append_new(axes, ja);
  }
  return axes;
}

gs_status study_sweep_write(const study_sweep *sw, const char *dir, gs_error *err)
{
  char path[4096];
  fileio_atomic *fa = NULL;
  FILE *f = study_open_out(dir, "sweep.csv", path, sizeof path, &fa, err);
  if (!f) return GS_EIO;
  sweep_csv_header(f, sw);
  json_t *rows = json_array();
  for (int i = 0; i < sw->nrows; i++) {
    sweep_csv_row(f, sw, &sw->row[i]);
    json_array_append_new(rows, sweep_json_row(sw, &sw->row[i]));
  }
  gs_status st = study_close_out(fa, err);
  if (st != GS_OK) {
    json_decref(rows);
    return st;
  }
  json_t *j = json_object();
  json_object_set_new(j, "study", json_string("sweep"));
  json_object_set_new(j, "axes", sweep_json_axes(sw));
  json_object_set_new(j, "supports", json_string(sw->supports == STUDY_BOTH ? "both" : study_support_name(sw->supports == STUDY_GES ? SUPPORT_GES : SUPPORT_RIGID)));
  json_object_set_new(j, "points", json_integer(sw->npoints));
  json_object_set_new(j, "rows", rows);
  return study_write_json(j, dir, "sweep.json", err);
}
