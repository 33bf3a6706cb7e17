/*
 * csv.c - the report's small CSV reader: the whole file read at once,
 * comma-separated cells, double-quoted cells with "" for a quote, the first
 * row the header.
 */
#include "report/report_impl.h"
#include "base/alloc.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void rp_csv_destroy(csv_table *t)
{
  if (!t) return;
  if (t->cell)
    for (long i = 0; i < (long)(t->nrows + 1) * t->ncols; i++) gs_free(t->cell[i]);
  gs_free(t->cell);
  gs_free(t);
}

/* The whole file, NUL-terminated (the caller gs_frees it), or NULL: *oom
 * is set to 1 when that is for want of memory, else left alone. */
char *rp_read_file(const char *path, size_t *len, int *oom)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 65536, n = 0;
  char *buf = gs_malloc(cap + 1);
  while (buf) {
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (n < cap) break;
    cap *= 2;
    char *nb = gs_realloc(buf, cap + 1);
    if (!nb) {
      gs_free(buf);
      buf = NULL;
    }
    buf = nb;
  }
  fclose(f);
  if (!buf) {
    *oom = 1;
    return NULL;
  }
  buf[n] = '\0';
  if (len) *len = n;
  return buf;
}

/* Split one CSV line (quotes with "" escapes) into fields; count. */
static int csv_split(const char *line, char **out, int max)
{
  int n = 0;
  const char *s = line;
  while (1) {
    char field[1024];
    size_t k = 0;
    if (*s == '"') {
      s++;
      while (*s) {
        if (*s == '"' && s[1] == '"') {
          if (k + 1 < sizeof field) field[k++] = '"';
          s += 2;
        } else if (*s == '"') {
          s++;
          break;
        } else {
          if (k + 1 < sizeof field) field[k++] = *s;
          s++;
        }
      }
      while (*s && *s != ',') s++;
    } else {
      while (*s && *s != ',') {
        if (k + 1 < sizeof field) field[k++] = *s;
        s++;
      }
    }
    field[k] = '\0';
    if (n < max) out[n++] = fileio_strdup(field);
    if (*s != ',') break;
    s++;
  }
  return n;
}

/* The table in PATH, or NULL (missing, empty or unreadable); *oom is set
 * to 1 when it is NULL for want of memory. */
csv_table *rp_csv_load(const char *path, int *oom)
{
  char *buf = rp_read_file(path, NULL, oom);
  if (!buf) return NULL;
  csv_table *t = gs_calloc(1, sizeof *t);
  long cap = 0;
  char *line = buf;
  int ok = t != NULL;
  while (ok && *line) {
    char *nl = strchr(line, '\n');
    if (nl) *nl = '\0';
    size_t L = strlen(line);
    if (L > 0 && line[L - 1] == '\r') line[L - 1] = '\0';
    if (*line) {
      char *f[256];
      int n = csv_split(line, f, 256);
      for (int i = 0; i < n; i++)
        if (!f[i]) ok = 0;
      if (!ok) {
        for (int i = 0; i < n; i++) gs_free(f[i]);
        break;
      }
      if (t->ncols == 0) t->ncols = n;
      long row = t->cell ? t->nrows + 1 : 0;
      if ((row + 1) * t->ncols > cap) {
        cap = 2 * (row + 1) * t->ncols + 64;
        char **nc = gs_realloc(t->cell, (size_t)cap * sizeof *nc);
        if (!nc) {
          for (int i = 0; i < n; i++) gs_free(f[i]);
          ok = 0;
          break;
        }
        t->cell = nc;
      }
      for (int i = 0; i < t->ncols; i++) {
        t->cell[row * t->ncols + i] = i < n ? f[i] : fileio_strdup("");
        if (!t->cell[row * t->ncols + i]) ok = 0;
      }
      for (int i = t->ncols; i < n; i++) gs_free(f[i]);
      if (row > 0) t->nrows++;
    }
    if (!nl) break;
    line = nl + 1;
  }
  gs_free(buf);
  if (!ok) *oom = 1;
  if (!ok || t->ncols == 0) {
    rp_csv_destroy(t);
    return NULL;
  }
  return t;
}

const char *rp_csv_at(const csv_table *t, int row, int col)
{
  if (col < 0 || col >= t->ncols || row < -1 || row >= t->nrows) return "";
  const char *s = t->cell[(long)(row + 1) * t->ncols + col];
  return s ? s : "";
}

int rp_csv_col(const csv_table *t, const char *name)
{
  for (int i = 0; i < t->ncols; i++)
    if (strcmp(rp_csv_at(t, -1, i), name) == 0) return i;
  return -1;
}

double rp_csv_val(const csv_table *t, int row, int col)
{
  const char *s = rp_csv_at(t, row, col);
  if (!*s) return (double)NAN;
  char *end = NULL;
  double v = strtod(s, &end);
  return end != s && *end == '\0' ? v : (double)NAN;
}
