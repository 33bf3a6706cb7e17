/*
 * cli_results.c - what the front end writes and reads about a run
 * folder's results: best.yaml (the chosen design as a config that
 * reproduces it), whether a folder holds a completed result, and words
 * printed for a POSIX shell.
 *
 * best.yaml is the resolved config (every key, in its config unit) with
 * the chosen design in ges.*: `gesopt simulate DIR/best.yaml` simulates
 * exactly the doubles the optimiser evaluated, since every number is
 * printed with the fewest digits that read back to the same double, and
 * the design values are the grid decimals of optim/design.h.
 */
#include "cli/cli.h"
#include "io/fileio.h"
#include "base/alloc.h"

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The shortest %.Ng (N = 15..17) that strtod reads back as v. */
static void print_real(FILE *f, double v)
{
  char b[64];
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(b, sizeof b, "%.*g", prec, v);
    if (strtod(b, NULL) == v) break;
  }
  /* a plain "1e-05" or "3" is a YAML number either way */
  fputs(b, f);
}

static void print_value(FILE *f, const json_t *v)
{
  switch (json_typeof(v)) {
  case JSON_INTEGER: fprintf(f, "%lld", (long long)json_integer_value(v)); break;
  case JSON_REAL: print_real(f, json_real_value(v)); break;
  case JSON_TRUE: fputs("true", f); break;
  case JSON_FALSE: fputs("false", f); break;
  case JSON_STRING: {
    /* names are [A-Za-z0-9_]; a file name (sensor.frf_csv) may hold a quote
     * or a backslash: YAML's double-quoted escapes */
    fputc('"', f);
    for (const char *c = json_string_value(v); *c; c++) {
      if (*c == '"' || *c == '\\') fputc('\\', f);
      fputc(*c, f);
    }
    fputc('"', f);
    break;
  }
  default: fputs("null", f); break;
  }
}

/* A list of mappings as YAML flow mappings, "    - {k: v, ...}" a line:
 * each value by print_value, or (as_text) as its string unquoted, the
 * plain scalar the loader checked. */
static void print_flow_list(FILE *f, const json_t *list, int as_text)
{
  size_t i;
  json_t *m;
  json_array_foreach(list, i, m) {
    const char *k;
    json_t *v;
    int first = 1;
    fputs("    - {", f);
    json_object_foreach(m, k, v) {
      fprintf(f, "%s%s: ", first ? "" : ", ", k);
      if (as_text) fprintf(f, "%s", json_string_value(v));
      else print_value(f, v);
      first = 0;
    }
    fputs("}\n", f);
  }
}

gs_status cli_write_config_yaml(const gs_params *q, const char *header, const char *path,
                                gs_error *err)
{
  gs_status st = GS_OK;
  fileio_atomic *a = NULL;
  json_t *j = cfg_to_json(q);
  if (!j) return gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
  a = fileio_open(path, err);
  if (!a) {
    st = err ? err->code : GS_EIO;
    goto cleanup;
  }
  FILE *f = fileio_file(a);
  fputs(header, f);
  const char *sec;
  json_t *sv;
  json_object_foreach(j, sec, sv) {
    if (!json_is_object(sv)) continue;
    if (strcmp(sec, "envelope") == 0) {
      json_t *pts = json_object_get(sv, "points");
      if (!json_is_array(pts) || json_array_size(pts) == 0) continue;
      fputs("envelope:\n  points:\n", f);
      print_flow_list(f, pts, 0);
      continue;
    }
    fprintf(f, "%s:\n", sec);
    const char *k;
    json_t *v;
    json_object_foreach(sv, k, v) {
      if (json_is_array(v) && strcmp(sec, "design") == 0 && strcmp(k, "scenarios") == 0) {
        /* each override as its text: the plain scalar the loader checked */
        fputs("  scenarios:\n", f);
        print_flow_list(f, v, 1);
        continue;
      }
      fprintf(f, "  %s: ", k);
      print_value(f, v);
      fputc('\n', f);
    }
  }
  st = fileio_commit(a, err);
  a = NULL;
cleanup:
  if (a) fileio_abort(a);
  json_decref(j);
  return st;
}

gs_status cli_write_design_yaml(const gs_params *base, const opt_design *d, const char *path,
                                gs_error *err)
{
  gs_params *q = gs_malloc(sizeof *q);
  if (!q) return gs_error_set(err, GS_ENOMEM, "%s: out of memory", path);
  design_apply(base, d, q);
  char head[512];
  snprintf(head, sizeof head,
           "# gesopt optimise: the chosen design (n = %d) in the resolved config.\n"
           "# `gesopt simulate best.yaml` simulates the very design the optimiser\n"
           "# evaluated (every number reads back to the same double).\n",
           d->n);
  gs_status st = cli_write_config_yaml(q, head, path, err);
  gs_free(q);
  return st;
}

int cli_has_complete_result(const char *dir)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/best.json", dir);
  json_t *j = json_load_file(path, 0, NULL);
  if (!j) return 0;
  json_t *intr = json_object_get(j, "interrupted");
  json_t *found = json_object_get(j, "found");
  int complete = json_is_false(intr) && json_is_true(found);
  json_decref(j);
  return complete;
}

void cli_print_shell_word(FILE *f, const char *w)
{
  int plain = *w != '\0';
  for (const char *s = w; *s && plain; s++)
    if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,:/@%", *s))
      plain = 0;
  if (plain) {
    fputs(w, f);
    return;
  }
  fputc('\'', f);
  for (const char *s = w; *s; s++) {
    if (*s == '\'') fputs("'\\''", f);
    else fputc(*s, f);
  }
  fputc('\'', f);
}
