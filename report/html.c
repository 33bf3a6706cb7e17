/*
 * html.c - HTML helpers of the report: escaping, number cells, key/value
 * rows, a CSV as a table, and the files of the run folder.
 */
#include "report/report_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

void rp_pj(char *out, size_t size, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(out, size, fmt, ap);
  va_end(ap);
}

void rp_esc(FILE *h, const char *s)
{
  for (; *s; s++) {
    switch (*s) {
    case '<': fputs("&lt;", h); break;
    case '>': fputs("&gt;", h); break;
    case '&': fputs("&amp;", h); break;
    case '"': fputs("&quot;", h); break;
    default: fputc(*s, h);
    }
  }
}

void rp_num_cell(FILE *h, double v, const char *fmt)
{
  fputs("<td class=\"n\">", h);
  if (isfinite(v)) fprintf(h, fmt, v);
  else fputs("&ndash;", h);
  fputs("</td>", h);
}

void rp_kv_row(FILE *h, const char *k, const char *unit, double v, const char *fmt)
{
  fputs("<tr><th>", h);
  rp_esc(h, k);
  fputs("</th>", h);
  rp_num_cell(h, v, fmt);
  fputs("<td>", h);
  rp_esc(h, unit);
  fputs("</td></tr>\n", h);
}

int rp_file_exists(const char *dir, const char *name)
{
  char path[RP_PATH];
  rp_pj(path, sizeof path, "%s/%s", dir, name);
  struct stat sb;
  return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

csv_table *rp_load_in(rp_ctx *c, const char *dir, const char *name)
{
  char path[RP_PATH];
  rp_pj(path, sizeof path, "%s/%s", dir, name);
  return rp_csv_load(path, &c->oom);
}

json_t *rp_json_in(const char *dir, const char *name)
{
  char path[RP_PATH];
  rp_pj(path, sizeof path, "%s/%s", dir, name);
  return json_load_file(path, 0, NULL);
}

double rp_jget(const json_t *o, const char *key)
{
  const json_t *v = json_object_get(o, key);
  return json_is_number(v) ? json_number_value(v) : (double)NAN;
}

const char *rp_jstr(const json_t *o, const char *key, const char *none)
{
  const json_t *v = json_object_get(o, key);
  return json_is_string(v) ? json_string_value(v) : none;
}

/* A CSV as an HTML table (at most RP_MAX_TABLE_ROWS rows). */
void rp_csv_html(FILE *h, const csv_table *t, const char *name)
{
  /* a table that wraps rather than scrolls sideways: headers may break
   * after an underscore, numbers show 6 significant digits (the file keeps
   * them all), text wraps at its spaces */
  fputs("<div class=\"scroll\"><table class=\"data compact\">\n<tr>", h);
  for (int c = 0; c < t->ncols; c++) {
    fputs("<th>", h);
    for (const char *q = rp_csv_at(t, -1, c); *q; q++) {
      char one[2] = {*q, 0};
      rp_esc(h, one);
      if (*q == '_') fputs("<wbr>", h);
    }
    fputs("</th>", h);
  }
  fputs("</tr>\n", h);
  int n = t->nrows < RP_MAX_TABLE_ROWS ? t->nrows : RP_MAX_TABLE_ROWS;
  for (int r = 0; r < n; r++) {
    fputs("<tr>", h);
    for (int c = 0; c < t->ncols; c++) {
      double v = rp_csv_val(t, r, c);
      if (isfinite(v)) {
        fprintf(h, "<td class=\"n\">%.6g</td>", v);
        continue;
      }
      fputs("<td>", h);
      rp_esc(h, rp_csv_at(t, r, c));
      fputs("</td>", h);
    }
    fputs("</tr>\n", h);
  }
  fputs("</table></div>\n", h);
  if (t->nrows > n) {
    fprintf(h, "<p class=\"note\">%d more rows in ", t->nrows - n);
    rp_esc(h, name);
    fputs(".</p>\n", h);
  }
}
