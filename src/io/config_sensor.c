/*
 * config_sensor.c - sensor.frf_csv: a measured accelerance of the housing
 * read into the config (contract: config_impl.h cfg_apply_frf; the model:
 * src/signal/sensor.h, docs/model.md section 18, "The sensor").
 *
 * The file is what an impact test gives: a header row and one row per
 * spectral line,
 *
 *   frequency_Hz,magnitude_m_s2_per_N,phase_deg
 *   10,2.1e-4,179.2
 *   ...
 *
 * comma-separated cells without quoting, blanks around a cell ignored,
 * blank lines and lines starting with '#' skipped.  Frequencies strictly
 * increasing and positive, magnitudes |a/F| positive (the level
 * interpolates ln|a/F| over ln f), phases finite (read and checked; the
 * level does not use them: the rms of a linear filter's output depends on
 * |a/F| alone).  2 to GS_MAX_FRF rows.  A relative name is taken from the
 * config file's folder (from the working directory for --set) and stored
 * resolved, so config.json names the same file from any folder.
 *
 * Every problem is one line FRF:LINE:COL: column 'NAME': why (COL the
 * cell's first character after blanks), all of a file together (at most
 * MAX_ERRORS); the config's table stays as it was after an error.
 */
#include "io/config_impl.h"
#include "base/alloc.h"
#include "io/csv_cells.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define FRF_COLUMNS 3
#define FRF_MAX_LINE 4096 /* longest line read, bytes */

static const char *const frf_header[FRF_COLUMNS + 1] = {"frequency_Hz", "magnitude_m_s2_per_N",
                                                         "phase_deg", NULL};

/* One line of the FRF file into c's errors. */
__attribute__((format(printf, 5, 6)))
static void frf_report(cfg_ctx *c, const char *path, unsigned long line, unsigned long col,
                       const char *fmt, ...)
{
  if (c->nerr >= MAX_ERRORS) {
    cfg_report(c, NULL, "%s", ""); /* cfg_report's own "more than N errors", once */
    return;
  }
  char msg[600];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  gs_error_add(c->err, GS_EINPUT, "%s:%lu:%lu: %s", path, line, col, msg);
  c->nerr++;
}

/* The path the node names, resolved: relative to the config file's folder
 * (c->file) or to the working directory (--set).  0, or -1 after a report. */
static int resolve(cfg_ctx *c, const yaml_node_t *n, const char *name, char *out, size_t size)
{
  char joined[PATH_MAX];
  const char *slash = c->file ? strrchr(c->file, '/') : NULL;
  if (name[0] != '/' && slash) {
    int k = snprintf(joined, sizeof joined, "%.*s/%s", (int)(slash - c->file), c->file, name);
    if (k < 0 || (size_t)k >= sizeof joined) {
      cfg_report(c, &n->start_mark, "%s: the file name is too long", CFG_FRF_KEY);
      return -1;
    }
  } else {
    snprintf(joined, sizeof joined, "%s", name);
  }
  char real[PATH_MAX];
  struct stat sb;
  if (!realpath(joined, real) || stat(real, &sb) != 0) {
    cfg_report(c, &n->start_mark, "%s: cannot read '%s': %s", CFG_FRF_KEY, joined,
               strerror(errno));
    return -1;
  }
  if (!S_ISREG(sb.st_mode)) {
    cfg_report(c, &n->start_mark, "%s: '%s' is not a regular file", CFG_FRF_KEY, joined);
    return -1;
  }
  if (strlen(real) >= size) {
    cfg_report(c, &n->start_mark, "%s: the resolved name of '%s' is longer than %zu bytes",
               CFG_FRF_KEY, joined, size - 1);
    return -1;
  }
  memcpy(out, real, strlen(real) + 1);
  return 0;
}

/* A finite number filling the cell (of line s, column col), or a report:
 * 0 ok, -1 refused. */
static int cell_number(cfg_ctx *c, const char *path, unsigned long ln, const char *s, csv_cell cell,
                       int col, double *v)
{
  const size_t b = cell.start, l = cell.len;
  char t[128];
  snprintf(t, sizeof t, "%.*s", (int)(l < sizeof t - 1 ? l : sizeof t - 1), s + b);
  double d;
  const csv_number_kind k = csv_number(t, &d);
  if (k == CSV_NUMBER_EMPTY) {
    frf_report(c, path, ln, (unsigned long)b + 1, "column '%s': expected a number, found nothing",
               frf_header[col]);
    return -1;
  }
  if (k == CSV_NUMBER_BAD || l >= sizeof t - 1) {
    frf_report(c, path, ln, (unsigned long)b + 1, "column '%s': expected a number, found '%.40s'",
               frf_header[col], t);
    return -1;
  }
  if (k == CSV_NUMBER_INFINITE) {
    frf_report(c, path, ln, (unsigned long)b + 1,
               "column '%s': expected a finite number, found '%.40s'", frf_header[col], t);
    return -1;
  }
  *v = d;
  return 0;
}

/* The header row: the three columns in their order. */
static void check_header(cfg_ctx *c, const char *path, unsigned long ln, const char *s)
{
  csv_cell cell[FRF_COLUMNS + 1];
  int n = csv_split(s, FRF_COLUMNS + 1, cell);
  for (int j = 0; j < FRF_COLUMNS; j++) {
    char t[96];
    if (j >= n) {
      frf_report(c, path, ln, (unsigned long)strlen(s) + 1,
                 "column '%s': missing (the header is frequency_Hz,magnitude_m_s2_per_N,"
                 "phase_deg)", frf_header[j]);
      continue;
    }
    snprintf(t, sizeof t, "%.*s", (int)(cell[j].len < sizeof t - 1 ? cell[j].len : sizeof t - 1),
             s + cell[j].start);
    if (strcmp(t, frf_header[j]) == 0) continue;
    const char *sug = cfg_suggest_in(t, frf_header);
    frf_report(c, path, ln, (unsigned long)cell[j].start + 1,
               "column %d: expected '%s', found '%.40s'%s%s%s", j + 1, frf_header[j], t,
               sug ? " (did you mean '" : "", sug ? sug : "", sug ? "'?)" : "");
  }
  if (n > FRF_COLUMNS)
    frf_report(c, path, ln, (unsigned long)cell[FRF_COLUMNS].start + 1,
               "expected %d columns (frequency_Hz,magnitude_m_s2_per_N,phase_deg), found %d",
               FRF_COLUMNS, n);
}

/* One data row (line ln, text s) checked into v: three numbers, the
 * frequency positive and above the last row's (fr[rows - 1]), the
 * magnitude positive.  1 accepted, 0 refused (reported), -1 the file's
 * reading stops (reported: more than GS_MAX_FRF rows). */
static int frf_row(cfg_ctx *c, const char *path, unsigned long ln, const char *s, const double *fr,
                   int rows, double v[FRF_COLUMNS])
{
  csv_cell cell[FRF_COLUMNS + 1];
  int nc = csv_split(s, FRF_COLUMNS + 1, cell);
  if (nc != FRF_COLUMNS) {
    frf_report(c, path, ln, nc > FRF_COLUMNS ? (unsigned long)cell[FRF_COLUMNS].start + 1 : 1,
               "expected %d cells like the header, found %d", FRF_COLUMNS, nc);
    return 0;
  }
  if (rows >= GS_MAX_FRF) {
    frf_report(c, path, ln, 1, "more than %d rows (resample the accelerance)", GS_MAX_FRF);
    return -1;
  }
  int bad = 0;
  for (int j = 0; j < FRF_COLUMNS; j++)
    bad |= cell_number(c, path, ln, s, cell[j], j, &v[j]) != 0;
  if (bad) return 0;
  if (!(v[0] > 0.0)) {
    frf_report(c, path, ln, (unsigned long)cell[0].start + 1,
               "column 'frequency_Hz': expected a positive frequency, found %.17g", v[0]);
    return 0;
  }
  if (rows > 0 && !(v[0] > fr[rows - 1])) {
    frf_report(c, path, ln, (unsigned long)cell[0].start + 1,
               "column 'frequency_Hz': expected frequencies in increasing order, found %.17g "
               "after %.17g", v[0], fr[rows - 1]);
    return 0;
  }
  if (!(v[1] > 0.0)) {
    frf_report(c, path, ln, (unsigned long)cell[1].start + 1,
               "column 'magnitude_m_s2_per_N': expected a positive magnitude |a/F|, found %.17g",
               v[1]);
    return 0;
  }
  return 1;
}

/* The accelerance read (rows lines of fr, mag from path) into the config's
 * sensor table, every byte of it defined. */
static void store_frf(cfg_ctx *c, const char *path, const double *fr, const double *mag, int rows)
{
  sensor_params *sp = &c->p->sensor;
  memset(sp->frf_f, 0, sizeof sp->frf_f); /* every byte defined (MPI, hash) */
  memset(sp->frf_mag, 0, sizeof sp->frf_mag);
  memset(sp->frf_path, 0, sizeof sp->frf_path);
  memcpy(sp->frf_f, fr, (size_t)rows * sizeof *fr);
  memcpy(sp->frf_mag, mag, (size_t)rows * sizeof *mag);
  memcpy(sp->frf_path, path, strlen(path) + 1);
  sp->frf_points = rows;
}

void cfg_apply_frf(cfg_ctx *c, const yaml_node_t *n)
{
  if (!n || n->type != YAML_SCALAR_NODE || n->data.scalar.length == 0 ||
      strlen((const char *)n->data.scalar.value) != n->data.scalar.length) {
    yaml_mark_t m0 = {0, 0, 0};
    cfg_report(c, n ? &n->start_mark : &m0,
               "%s: expected the name of a CSV file (frequency_Hz,magnitude_m_s2_per_N,"
               "phase_deg), found %s", CFG_FRF_KEY,
               n && n->type == YAML_MAPPING_NODE    ? "a mapping"
               : n && n->type == YAML_SEQUENCE_NODE ? "a sequence"
                                                    : "nothing");
    return;
  }
  char path[GS_FRF_PATH];
  if (resolve(c, n, (const char *)n->data.scalar.value, path, sizeof path) != 0) return;
  FILE *f = fopen(path, "rb");
  if (!f) {
    cfg_report(c, &n->start_mark, "%s: cannot read '%s': %s", CFG_FRF_KEY, path, strerror(errno));
    return;
  }
  double *fr = gs_malloc(GS_MAX_FRF * sizeof *fr), *mag = gs_malloc(GS_MAX_FRF * sizeof *mag);
  char *s = gs_malloc(FRF_MAX_LINE + 2);
  const int nerr0 = c->nerr;
  int rows = 0, header = 0;
  unsigned long ln = 0;
  if (!fr || !mag || !s) {
    cfg_report(c, &n->start_mark, "%s: out of memory", CFG_FRF_KEY);
    goto cleanup;
  }
  while (fgets(s, FRF_MAX_LINE + 2, f)) {
    ln++;
    size_t L = strlen(s);
    if (L > FRF_MAX_LINE) {
      frf_report(c, path, ln, 1, "line longer than %d bytes", FRF_MAX_LINE);
      break;
    }
    while (L > 0 && (s[L - 1] == '\n' || s[L - 1] == '\r')) s[--L] = '\0';
    size_t b = strspn(s, " \t");
    if (!s[b] || s[b] == '#') continue;
    if (!header) {
      check_header(c, path, ln, s);
      header = 1;
      continue;
    }
    double v[FRF_COLUMNS];
    const int got = frf_row(c, path, ln, s, fr, rows, v);
    if (got < 0) break;
    if (got == 0) continue;
    fr[rows] = v[0];
    mag[rows] = v[1];
    rows++;
  }
  if (ferror(f)) cfg_report(c, &n->start_mark, "%s: cannot read '%s'", CFG_FRF_KEY, path);
  else if (!header)
    frf_report(c, path, ln + 1, 1,
               "expected the header frequency_Hz,magnitude_m_s2_per_N,phase_deg, found no rows");
  else if (c->nerr == nerr0 && rows < 2)
    frf_report(c, path, ln + 1, 1, "expected at least 2 rows of the accelerance, found %d", rows);
  if (c->nerr == nerr0) store_frf(c, path, fr, mag, rows);
cleanup:
  fclose(f);
  gs_free(fr);
  gs_free(mag);
  gs_free(s);
}
