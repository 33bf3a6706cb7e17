/*
 * output.c - what every study writes with (study_impl.h): CSV cells,
 * atomic output files, JSON, the resolved config, and the result of an
 * answered request (level, reason).
 */
#include "studies/study_impl.h"
#include "io/config.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Output helpers                                                           */
/* ------------------------------------------------------------------------ */

void study_csv_num(FILE *f, double v)
{
  if (isfinite(v)) fprintf(f, ",%.10g", v);
  else fputs(",", f);
}

void study_csv_text(FILE *f, const char *s)
{
  fputs(",\"", f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s == '\n' || *s == '\r' ? ' ' : *s, f);
  }
  fputc('"', f);
}

/* Output files are written atomically (src/io/fileio.h): a reader, or a
 * failed write (full disk, unwritable folder), never leaves a truncated
 * file behind; an earlier complete file stays until the new one is whole. */
gs_status study_close_out(fileio_atomic *a, gs_error *err)
{
  return fileio_commit(a, err);
}

FILE *study_open_out(const char *dir, const char *name, char *path, size_t size,
                      fileio_atomic **a, gs_error *err)
{
  snprintf(path, size, "%s/%s", dir, name);
  *a = fileio_open(path, err);
  return *a ? fileio_file(*a) : NULL;
}

json_t *study_json_num(double v)
{
  return isfinite(v) ? json_real(v) : json_null();
}

gs_status study_write_json(json_t *j, const char *dir, const char *name, gs_error *err)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  if (!j) return gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
  fileio_atomic *a = fileio_open(path, err);
  if (!a) {
    json_decref(j);
    return err ? err->code : GS_EIO;
  }
  int rc = json_dumpf(j, fileio_file(a), JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(j);
  if (rc != 0) {
    fileio_abort(a);
    return gs_error_set(err, GS_EIO, "%s: cannot write: %s", path, strerror(errno));
  }
  return fileio_commit(a, err);
}

gs_status study_write_config(const gs_params *base, const char *dir, gs_error *err)
{
  /* every double to 17 significant digits: `gesopt simulate DIR/config.json`
   * reads back the very config (a value like 65.00000000000001 mm stays
   * itself, not 65) */
  char path[4096];
  snprintf(path, sizeof path, "%s/config.json", dir);
  json_t *j = cfg_to_json(base);
  char *text = j ? json_dumps(j, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) : NULL;
  json_decref(j);
  gs_status st = text ? fileio_write_file(path, text, strlen(text), err)
                      : gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
  free(text); /* jansson's */
  return st;
}

const char *study_support_name(int s)
{
  return s == SUPPORT_GES ? "ges" : "rigid";
}

/* The reason text of an answered request ("" when steady). */
/* PREFIX and TEXT into out (size bytes): whole when they fit, else cut
 * after the last whole word that fits, with " ..." (never mid-word). */
static void words_into(char *out, size_t size, const char *prefix, const char *text)
{
  if (size == 0) return;
  int n = snprintf(out, size, "%s%s", prefix, text);
  if (n < 0 || (size_t)n < size) return;
  const size_t keep = strlen(prefix);
  if (size < keep + 8) return; /* no room for a word: as snprintf left it */
  size_t cut = size - 5;       /* room for " ..." and the NUL */
  while (cut > keep && out[cut] != ' ') cut--;
  if (cut == keep) cut = size - 5; /* one word longer than the room */
  while (cut > keep && out[cut - 1] == ' ') cut--;
  memcpy(out + cut, " ...", 5);
}

void study_req_reason(const study_req *q, char *out, size_t size)
{
  if (!q->done) snprintf(out, size, "not evaluated (interrupted)");
  else if (q->status != GS_OK)
    words_into(out, size, "failed: ", q->msg[0] ? q->msg : gs_status_name(q->status));
  else if (!q->r.steady) words_into(out, size, "not steady: ", q->r.reason);
  else out[0] = '\0';
}

double study_req_level(const study_req *q)
{
  return q->done && q->status == GS_OK && q->r.steady ? q->r.level_dB : (double)NAN;
}

double study_req_housing(const study_req *q)
{
  return q->done && q->status == GS_OK && q->r.steady ? q->r.housing_level_dB : (double)NAN;
}
