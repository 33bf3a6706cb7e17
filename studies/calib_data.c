/*
 * calib_data.c - the measured data of a calibration (calib.h, "Data"): a
 * CSV file with a header row, comma-separated cells without quotes, lines
 * beginning with '#' and blank lines skipped (so a data file can say where
 * it came from).  Every problem is one line "FILE:LINE:COL: column 'NAME':
 * why", COL the 1-based column of the cell's first character, as the
 * config loader's FILE:LINE:COL.
 */
#include "studies/calib.h"
#include "base/alloc.h"
#include "base/util.h"
#include "io/config.h"
#include "io/config_ranges.h"
#include "io/csv_cells.h"
#include "optim/design.h"

#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DATA_MAX_BYTES (4L << 20) /* a data file above 4 MiB is refused    */
#define DATA_MAX_CELLS (CALIB_MAX_KEYS + 8)
#define DATA_MAX_ERRORS 50
/* a cell echoed in a message: at most 60 characters, then "..." */
#define GS_CLIP_DATA(s) 60, (s), (strlen(s) > 60 ? "..." : "")

enum { COL_SUPPORT, COL_LOAD, COL_SPEED, COL_LEVEL, COL_SD, COL_QUANTITY, COL_NAMED, COL_KEY };

/* The data columns by name; the first four are required. */
static const char *const data_names[COL_NAMED + 1] = {
    "support", "radial_load_N", "speed_rpm", "level_dB", "sd_dB", "quantity", NULL};
#define DATA_REQUIRED 4

/* One line split at its commas: cell k starts at column col[k] (1-based),
 * text trimmed of blanks. */
typedef struct cells {
  int n;
  char *text[DATA_MAX_CELLS];
  unsigned long col[DATA_MAX_CELLS];
} cells;

/* Split line (modified in place: each cell's end NUL-terminated) into c by
 * csv_split; -1 when it has more than DATA_MAX_CELLS cells. */
static int split(char *line, cells *c)
{
  csv_cell cell[DATA_MAX_CELLS];
  int n = csv_split(line, DATA_MAX_CELLS, cell);
  if (n > DATA_MAX_CELLS) return -1;
  for (int k = 0; k < n; k++) {
    line[cell[k].start + cell[k].len] = '\0';
    c->text[k] = line + cell[k].start;
    c->col[k] = (unsigned long)cell[k].start + 1;
  }
  c->n = n;
  return 0;
}

/* The reader's state: the file, the errors so far. */
typedef struct reader {
  const char *path;
  gs_error *err;
  int nerr;
} reader;

static void report(reader *rd, unsigned long line, unsigned long col, const char *name,
                   const char *fmt, ...) __attribute__((format(printf, 5, 6)));

static void report(reader *rd, unsigned long line, unsigned long col, const char *name,
                   const char *fmt, ...)
{
  if (rd->nerr > DATA_MAX_ERRORS) return;
  if (rd->nerr == DATA_MAX_ERRORS) {
    gs_error_add(rd->err, GS_EINPUT, "%s: more than %d errors, the rest not shown", rd->path,
                 DATA_MAX_ERRORS);
    rd->nerr++;
    return;
  }
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (name)
    gs_error_add(rd->err, GS_EINPUT, "%s:%lu:%lu: column '%s': %s", rd->path, line, col, name, msg);
  else gs_error_add(rd->err, GS_EINPUT, "%s:%lu:%lu: %s", rd->path, line, col, msg);
  rd->nerr++;
}

/* The header's column kinds into kind[] (COL_*; -1 for a bad one);
 * config-key columns into d->key in order. */
static void read_header(reader *rd, const gs_params *base, const cells *h, unsigned long line,
                        int *kind, calib_data *d)
{
  int seen[COL_NAMED] = {0};
  for (int k = 0; k < h->n; k++) {
    const char *name = h->text[k];
    kind[k] = -1;
    if (!name[0]) {
      report(rd, line, h->col[k], NULL, "empty column name");
      continue;
    }
    int named = -1;
    for (int c = 0; c < COL_NAMED; c++)
      if (strcmp(name, data_names[c]) == 0) named = c;
    if (named >= 0) {
      if (seen[named]) report(rd, line, h->col[k], name, "given twice");
      seen[named] = 1;
      kind[k] = named;
      continue;
    }
    const char *unit = NULL;
    if (cfg_key_help(name, &unit)) {
      if (strncmp(name, "operating.", 10) == 0 || strcmp(name, "model.support") == 0) {
        report(rd, line, h->col[k], name,
               "the operating point and support of a row are its support, radial_load_N and "
               "speed_rpm columns");
        continue;
      }
      for (int j = 0; j < d->nkeys; j++)
        if (strcmp(d->key[j], name) == 0) {
          report(rd, line, h->col[k], name, "given twice");
          name = NULL;
          break;
        }
      if (!name) continue;
      if (d->nkeys == CALIB_MAX_KEYS || strlen(name) >= STUDY_KEY_LEN) {
        report(rd, line, h->col[k], name, "at most %d config-key columns of up to %d characters",
                 CALIB_MAX_KEYS, STUDY_KEY_LEN - 1);
        continue;
      }
      snprintf(d->key[d->nkeys], STUDY_KEY_LEN, "%s", name);
      d->key_col[d->nkeys] = h->col[k];
      kind[k] = COL_KEY + d->nkeys++;
      continue;
    }
    /* neither: the nearest data column, else the config's suggestion */
    const char *near = NULL;
    size_t best = (size_t)-1;
    for (int c = 0; c < COL_NAMED; c++) {
      size_t dd = gs_edit_distance(name, data_names[c]);
      if (dd < best) best = dd, near = data_names[c];
    }
    size_t limit = strlen(name) / 3 > 2 ? strlen(name) / 3 : 2;
    gs_error ke;
    gs_error_clear(&ke);
    double v;
    if (best <= limit)
      report(rd, line, h->col[k], name, "unknown column, did you mean '%s'?", near);
    else if (cfg_get(base, name, &v, &ke) != GS_OK && strstr(ke.msg, "did you mean"))
      report(rd, line, h->col[k], name, "neither a data column nor a config key: %s", ke.msg);
    else
      report(rd, line, h->col[k], name,
             "unknown column (data columns: support, radial_load_N, speed_rpm, level_dB, sd_dB, "
             "quantity; or a config key)");
  }
  for (int c = 0; c < DATA_REQUIRED; c++)
    if (!seen[c])
      report(rd, line, 1, data_names[c], "missing (required: support, radial_load_N, speed_rpm, "
                                         "level_dB)");
  d->has_sd = seen[COL_SD];
}

/* A finite number in text, or report and return 0. */
static int cell_number(reader *rd, unsigned long line, unsigned long col, const char *name,
                       const char *text, double *v)
{
  switch (csv_number(text, v)) {
  case CSV_NUMBER_OK: return 1;
  case CSV_NUMBER_EMPTY: report(rd, line, col, name, "empty value"); break;
  case CSV_NUMBER_BAD:
    report(rd, line, col, name, "expected a number, found '%.*s%s'", GS_CLIP_DATA(text));
    break;
  case CSV_NUMBER_INFINITE:
    report(rd, line, col, name, "expected a finite number, found '%.*s%s'", GS_CLIP_DATA(text));
    break;
  }
  return 0;
}

/* cfg_set of KEY=text on p, its refusal reported at the cell (the
 * message without cfg_set's origin). */
static int cell_set(reader *rd, gs_params *p, unsigned long line, unsigned long col,
                    const char *name, const char *key, const char *text)
{
  char a[STUDY_KEY_LEN + STUDY_VALUE_LEN + 8];
  snprintf(a, sizeof a, "%s=%s", key, text);
  gs_error e;
  gs_error_clear(&e);
  if (cfg_set(p, a, "data", &e) == GS_OK) return 1;
  const char *m = strstr(e.msg, ": ");
  m = m ? m + 2 : e.msg;
  char *nl = strchr(e.msg, '\n');
  if (nl) *nl = '\0';
  report(rd, line, col, name, "%s", m);
  return 0;
}

/* Row i's cell (text t at line, col) of config-key column j: its value
 * kept in d and set onto p, refused when empty, too long or out of the
 * key's range. */
static void key_cell(reader *rd, gs_params *p, unsigned long line, unsigned long col,
                     calib_data *d, int i, int j, const char *t)
{
  const char *name = d->key[j];
  if (strlen(t) >= STUDY_VALUE_LEN) {
    report(rd, line, col, name, "value longer than %d characters", STUDY_VALUE_LEN - 1);
    return;
  }
  snprintf(d->value[i * d->nkeys + j], STUDY_VALUE_LEN, "%s", t);
  if (!t[0]) {
    report(rd, line, col, name, "empty value");
    return;
  }
  if (!cell_set(rd, p, line, col, name, name, t)) return;
  const cfg_range *rg = cfg_range_of(name);
  double v;
  if (rg && cfg_get(p, name, &v, NULL) == GS_OK && (v < rg->lo || v > rg->hi))
    report(rd, line, col, name, "%s = %.6g: expected %.6g-%.6g %s", name, v, rg->lo, rg->hi,
           rg->unit);
}

/* Row i's cells checked and set onto p (base copied by the caller). */
static void read_row(reader *rd, const cells *c, unsigned long line, const int *kind, int nh,
                     calib_data *d, int i, gs_params *p)
{
  calib_row *r = &d->row[i];
  r->line = line;
  r->sd_dB = CALIB_DEFAULT_SD_DB;
  r->quantity = CALIB_INNER_RING;
  unsigned long sensor_col = 0; /* the quantity cell of a sensor row */
  if (c->n != nh) {
    report(rd, line, c->col[c->n - 1], NULL, "%d cells, the header has %d", c->n, nh);
    return;
  }
  for (int k = 0; k < nh; k++) {
    const char *t = c->text[k], *name = data_names[kind[k] < COL_NAMED ? kind[k] : COL_NAMED];
    unsigned long col = c->col[k];
    double v;
    switch (kind[k]) {
    case COL_SUPPORT:
      if (strcmp(t, "ges") == 0) r->support = SUPPORT_GES;
      else if (strcmp(t, "rigid") == 0) r->support = SUPPORT_RIGID;
      else if (!t[0]) report(rd, line, col, name, "empty value");
      else report(rd, line, col, name, "expected ges or rigid, found '%.*s%s'", GS_CLIP_DATA(t));
      break;
    case COL_QUANTITY:
      if (strcmp(t, "inner_ring") == 0) r->quantity = CALIB_INNER_RING;
      else if (strcmp(t, "transmitted_force") == 0) r->quantity = CALIB_TRANSMITTED_FORCE;
      else if (strcmp(t, "sensor") == 0) {
        r->quantity = CALIB_SENSOR;
        sensor_col = col; /* checked against the row's config below */
      } else if (!t[0]) report(rd, line, col, name, "empty value");
      else
        report(rd, line, col, name,
               "expected inner_ring, transmitted_force or sensor, found '%.*s%s'",
               GS_CLIP_DATA(t));
      break;
    case COL_LOAD:
      if (cell_number(rd, line, col, name, t, &v) &&
          cell_set(rd, p, line, col, name, "operating.radial_load_N", t))
        r->load_N = v;
      break;
    case COL_SPEED:
      if (cell_number(rd, line, col, name, t, &v) &&
          cell_set(rd, p, line, col, name, "operating.speed_rpm", t))
        r->speed_rpm = v;
      break;
    case COL_LEVEL:
      if (cell_number(rd, line, col, name, t, &v)) r->level_dB = v;
      break;
    case COL_SD:
      if (cell_number(rd, line, col, name, t, &v)) {
        if (v < 0.0) report(rd, line, col, name, "expected a standard deviation >= 0, found %g", v);
        else r->sd_dB = v;
      }
      break;
    default: /* a config key */
      key_cell(rd, p, line, col, d, i, kind[k] - COL_KEY, t);
    }
  }
  /* a sensor's level needs a sensor: the config's, or the row's columns' */
  if (sensor_col > 0 && gs_sensor_kind(&p->sensor) == SENSOR_NONE)
    report(rd, line, sensor_col, data_names[COL_QUANTITY],
           "sensor: the config has no sensor: section (an SDOF housing, sensor.mass_kg, "
           "stiffness_N_per_m and damping_ratio, or a measured accelerance, sensor.frf_csv; "
           "docs/model.md section 18)");
  /* the row's config as a whole (geometry of its design, ...) */
  p->model.support = (support_kind)r->support;
  gs_error e;
  gs_error_clear(&e);
  if (cfg_check(p, &e) != GS_OK) {
    char *nl = strchr(e.msg, '\n');
    if (nl) *nl = '\0';
    report(rd, line, 1, NULL, "this row's config: %s", e.msg);
  }
}

void calib_data_destroy(calib_data *d)
{
  if (!d) return;
  gs_free(d->row);
  gs_free(d->value);
  gs_free(d);
}

/* The file's text (NUL-terminated, gs_free), or NULL with err set. */
static char *read_text(const char *path, gs_error *err)
{
  FILE *f = fopen(path, "rb");
  if (!f) {
    gs_error_set(err, GS_EINPUT, "%s: cannot read the data: %s", path, strerror(errno));
    return NULL;
  }
  char *buf = gs_malloc((size_t)DATA_MAX_BYTES + 1);
  size_t n = buf ? fread(buf, 1, (size_t)DATA_MAX_BYTES + 1, f) : 0;
  int bad = ferror(f);
  fclose(f);
  if (!buf) {
    gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
    return NULL;
  }
  if (bad || n > (size_t)DATA_MAX_BYTES) {
    gs_free(buf);
    gs_error_set(err, GS_EINPUT, "%s: %s", path,
                 bad ? "read error" : "larger than 4 MiB: not a data file of measured levels");
    return NULL;
  }
  buf[n] = '\0';
  return buf;
}

gs_status calib_data_read(const char *path, const gs_params *base, int min_rows,
                          calib_data **out, gs_error *err)
{
  *out = NULL;
  gs_error_clear(err);
  char *text = read_text(path, err);
  if (!text) return err->code;
  gs_status st = GS_OK;
  calib_data *d = gs_calloc(1, sizeof *d);
  gs_params *p = gs_malloc(sizeof *p);
  int kind[DATA_MAX_CELLS];
  if (d) {
    d->row = gs_calloc(CALIB_MAX_ROWS, sizeof *d->row);
    d->value = gs_calloc((size_t)CALIB_MAX_ROWS * CALIB_MAX_KEYS, sizeof *d->value);
  }
  if (!d || !p || !d->row || !d->value) {
    st = gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
    goto cleanup;
  }
  snprintf(d->path, sizeof d->path, "%s", path);
  reader rd = {path, err, 0};
  int nh = 0;
  unsigned long line = 0, last = 0;
  char *s = text;
  while (*s) {
    char *e = strchr(s, '\n');
    if (e) *e = '\0';
    line++;
    char *t = s;
    while (*t == ' ' || *t == '\t' || *t == '\r') t++;
    if (*t && *t != '#') {
      cells c;
      if (split(s, &c) != 0) {
        report(&rd, line, 1, NULL, "more than %d cells", DATA_MAX_CELLS);
      } else if (nh == 0) {
        nh = c.n;
        d->header_line = line;
        read_header(&rd, base, &c, line, kind, d);
        if (rd.nerr) break; /* the rows cannot be read against a bad header */
      } else if (d->nrows == CALIB_MAX_ROWS) {
        report(&rd, line, 1, NULL, "more than %d rows", CALIB_MAX_ROWS);
        break;
      } else {
        *p = *base;
        read_row(&rd, &c, line, kind, nh, d, d->nrows, p);
        d->nrows++;
        last = line;
      }
    }
    if (!e) break;
    s = e + 1;
  }
  if (nh == 0 && rd.nerr == 0) report(&rd, line ? line : 1, 1, NULL, "no header row");
  else if (rd.nerr == 0 && d->nrows < min_rows)
    report(&rd, last ? last : line, 1, NULL,
           "%d rows for %d fitted parameters: need at least %d (parameters + 1)", d->nrows,
           min_rows - 1, min_rows);
  if (rd.nerr) st = GS_EINPUT;
cleanup:
  gs_free(text);
  gs_free(p);
  if (st != GS_OK) calib_data_destroy(d);
  else *out = d;
  return st;
}

gs_status calib_row_params(const gs_params *base, const calib_data *d, int i, gs_params *out,
                           gs_error *err)
{
  *out = *base;
  const calib_row *r = &d->row[i];
  char a[STUDY_KEY_LEN + STUDY_VALUE_LEN + 8];
  for (int j = 0; j < d->nkeys; j++) {
    snprintf(a, sizeof a, "%s=%s", d->key[j], d->value[i * d->nkeys + j]);
    if (cfg_set(out, a, "data", err) != GS_OK) return err->code;
  }
  /* the schema's own conversion of the operating point */
  snprintf(a, sizeof a, "operating.radial_load_N=%.17g", r->load_N);
  if (cfg_set(out, a, "data", err) != GS_OK) return err->code;
  snprintf(a, sizeof a, "operating.speed_rpm=%.17g", r->speed_rpm);
  if (cfg_set(out, a, "data", err) != GS_OK) return err->code;
  out->model.support = (support_kind)r->support;
  /* the design on its decimal grid, as cli_load leaves every config */
  design_quantise_params(out);
  return GS_OK;
}

/* ---- --fit KEY=LO:HI ------------------------------------------------------ */

gs_status calib_parse_fit(const char *arg, calib_param *q, gs_error *err)
{
  memset(q, 0, sizeof *q);
  const char *eq = strchr(arg, '=');
  if (!eq || eq == arg || (size_t)(eq - arg) >= STUDY_KEY_LEN)
    return gs_error_set(err, GS_EINPUT, "--fit %.*s%s: expected KEY=LO:HI", GS_CLIP_DATA(arg));
  memcpy(q->key, arg, (size_t)(eq - arg));
  q->key[eq - arg] = '\0';
  char *end;
  q->lo = strtod(eq + 1, &end);
  if (end == eq + 1 || *end != ':')
    return gs_error_set(err, GS_EINPUT, "--fit %.*s%s: expected KEY=LO:HI", GS_CLIP_DATA(arg));
  const char *h = end + 1;
  q->hi = strtod(h, &end);
  if (end == h || *end)
    return gs_error_set(err, GS_EINPUT, "--fit %.*s%s: expected KEY=LO:HI", GS_CLIP_DATA(arg));
  if (!isfinite(q->lo) || !isfinite(q->hi) || !(q->lo < q->hi))
    return gs_error_set(err, GS_EINPUT, "--fit %.*s%s: expected finite LO < HI",
                        GS_CLIP_DATA(arg));
  q->log_scale = q->lo > 0.0 && q->hi / q->lo >= 10.0;
  return GS_OK;
}

gs_status calib_check_fit(const gs_params *base, const calib_param *q, int np, gs_error *err)
{
  gs_params *p = gs_malloc(sizeof *p);
  if (!p) return gs_error_set(err, GS_ENOMEM, "calibrate: out of memory");
  gs_status st = GS_OK;
  for (int j = 0; j < np && st == GS_OK; j++) {
    double v;
    gs_error e;
    gs_error_clear(&e);
    for (int k = 0; k < j; k++)
      if (strcmp(q[k].key, q[j].key) == 0)
        st = gs_error_set(err, GS_EINPUT, "--fit %s: the key is fitted twice", q[j].key);
    if (st != GS_OK) break;
    if (cfg_get(base, q[j].key, &v, &e) != GS_OK) {
      st = gs_error_set(err, GS_EINPUT, "--fit %s: %s", q[j].key, e.msg);
      break;
    }
    if (strncmp(q[j].key, "design.", 7) == 0 || strncmp(q[j].key, "envelope.", 9) == 0 ||
        strncmp(q[j].key, "operating.", 10) == 0) {
      st = gs_error_set(err, GS_EINPUT,
                        "--fit %s: not a model parameter (design.*, envelope.* and operating.* "
                        "are the optimiser's settings and the rows' operating points)",
                        q[j].key);
      break;
    }
    static const char *const design_keys[] = {"ges.arc_count", "ges.beam_thickness_mm",
                                              "ges.groove_gap_mm", "ges.transition_angle_deg"};
    for (int k = 0; k < 4; k++)
      if (strcmp(q[j].key, design_keys[k]) == 0)
        st = gs_error_set(err, GS_EINPUT,
                          "--fit %s: a design variable, which the rig's part has: give it as a "
                          "column of the data",
                          q[j].key);
    if (st != GS_OK) break;
    const double ends[2] = {q[j].lo, q[j].hi};
    for (int e2 = 0; e2 < 2 && st == GS_OK; e2++) {
      char a[STUDY_KEY_LEN + 40];
      snprintf(a, sizeof a, "%s=%.17g", q[j].key, ends[e2]);
      *p = *base;
      if (cfg_set(p, a, "--fit", &e) != GS_OK) {
        st = gs_error_set(err, GS_EINPUT, "%s", e.msg);
        break;
      }
      const cfg_range *rg = cfg_range_of(q[j].key);
      if (rg && (ends[e2] < rg->lo || ends[e2] > rg->hi))
        st = gs_error_set(err, GS_EINPUT, "--fit %s: %s = %.6g: expected %.6g-%.6g %s", q[j].key,
                          q[j].key, ends[e2], rg->lo, rg->hi, rg->unit);
    }
  }
  gs_free(p);
  return st;
}
