/*
 * cli.c - shared helpers of the command-line front end (see cli.h).
 *
 * Conventions every command follows (exit status 0 success, 1 failed or
 * interrupted run, 2 bad usage or input):
 *
 *   Options that stand for a config key (--fr, --speed) go through the
 *   config schema (cfg_set with the option as origin, then cfg_check), so
 *   an out-of-range value is refused exactly like the same value in the
 *   file: exit 2, the option and the key path named, nothing on stdout.
 *
 *   --out DIR is made usable (created with its parents, fio_mkdir_p, and
 *   checked writable) right after the config is validated and BEFORE any
 *   simulation; a bad config creates nothing.  An unusable DIR (under a
 *   regular file, not writable, ...) is bad usage: "gesopt CMD: --out DIR:
 *   why", exit 2.
 *
 *   SIGINT / SIGTERM stop the current simulation (sim_options.cancel, the
 *   par/study cancel flag); what was answered is already in DIR's store and
 *   the outputs are written from it; the command prints how to resume
 *   (re-run the same command; stored points are served, not re-simulated)
 *   and exits 1.
 */
#include "cli.h"
#include "fileio.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cli_report(const char *cmd, const gs_error *e)
{
  const char *s = e->msg;
  if (!*s) {
    fprintf(stderr, "gesopt %s: %s\n", cmd, gs_status_name(e->code));
  }
  while (*s) {
    const char *nl = strchr(s, '\n');
    int len = nl ? (int)(nl - s) : (int)strlen(s);
    fprintf(stderr, "gesopt %s: %.*s\n", cmd, len, s);
    s += len;
    if (*s == '\n') s++;
  }
  return gs_status_exit_code(e->code == GS_OK ? GS_EINTERNAL : e->code);
}

int cli_usage_error(const char *cmd, const char *usage, const char *fmt, ...)
{
  va_list ap;
  fprintf(stderr, "gesopt %s: ", cmd);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fprintf(stderr, "\nusage: %s\n", usage);
  return 2;
}

int cli_add_set(const char *cmd, cli_common *c, const char *assignment)
{
  if (c->nsets >= CLI_MAX_SETS) {
    fprintf(stderr, "gesopt %s: --set: more than %d overrides\n", cmd, CLI_MAX_SETS);
    return 2;
  }
  c->sets[c->nsets++] = assignment;
  return 0;
}

int cli_load(const char *cmd, const cli_common *c, gs_params *p)
{
  gs_error err;
  gs_error_clear(&err);
  if (cfg_load(c->file, c->sets, c->nsets, p, &err) != GS_OK) return cli_report(cmd, &err);
  return 0;
}

int cli_print_json(json_t *j)
{
  if (!j) return 1;
  int rc = json_dumpf(j, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(j);
  if (rc != 0 || fputc('\n', stdout) == EOF || fflush(stdout) != 0) return 1;
  return 0;
}

int cli_parse_support(const char *cmd, const char *arg, support_kind *support)
{
  if (strcmp(arg, "rigid") == 0) *support = SUPPORT_RIGID;
  else if (strcmp(arg, "ges") == 0) *support = SUPPORT_GES;
  else {
    fprintf(stderr, "gesopt %s: --support: expected rigid or ges, found '%s'\n", cmd, arg);
    return 2;
  }
  return 0;
}

int cli_parse_positive(const char *cmd, const char *option, const char *arg,
                       double *value)
{
  char *end = NULL;
  errno = 0;
  double v = strtod(arg, &end);
  if (end == arg || *end != '\0' || errno == ERANGE || !isfinite(v) || v <= 0.0) {
    fprintf(stderr, "gesopt %s: %s: expected a positive number, found '%s'\n",
            cmd, option, arg);
    return 2;
  }
  *value = v;
  return 0;
}

int cli_apply_option(const char *cmd, gs_params *p, const char *option, const char *key,
                     const char *value)
{
  char assign[256];
  int n = snprintf(assign, sizeof assign, "%s=%s", key, value);
  gs_error err;
  gs_error_clear(&err);
  if (n < 0 || (size_t)n >= sizeof assign) {
    fprintf(stderr, "gesopt %s: %s: value too long for %s\n", cmd, option, key);
    return 2;
  }
  if (cfg_set(p, assign, option, &err) != GS_OK) return cli_report(cmd, &err);
  return 0;
}

int cli_check(const char *cmd, const gs_params *p)
{
  gs_error err;
  gs_error_clear(&err);
  if (cfg_check(p, &err) != GS_OK) return cli_report(cmd, &err);
  return 0;
}

int cli_prepare_out(const char *cmd, const char *dir)
{
  gs_error err;
  gs_error_clear(&err);
  if (!dir || !*dir) {
    fprintf(stderr, "gesopt %s: --out: expected a folder name, found ''\n", cmd);
    return 2;
  }
  if (fio_mkdir_p(dir, &err) == GS_OK) return 0;
  /* fio's message starts with "DIR: " already */
  size_t dl = strlen(dir);
  const char *why = err.msg;
  if (strncmp(why, dir, dl) == 0 && strncmp(why + dl, ": ", 2) == 0) why += dl + 2;
  fprintf(stderr, "gesopt %s: --out %s: %s\n", cmd, dir, why);
  return 2;
}

int cli_parse_support_choice(const char *cmd, const char *arg, support_kind *support, int *both)
{
  if (both) *both = 0;
  if (strcmp(arg, "rigid") == 0) *support = SUPPORT_RIGID;
  else if (strcmp(arg, "ges") == 0) *support = SUPPORT_GES;
  else if (both && strcmp(arg, "both") == 0) *both = 1;
  else {
    fprintf(stderr, "gesopt %s: --support: expected %s, found '%s'\n", cmd,
            both ? "rigid, ges or both" : "rigid or ges", arg);
    return 2;
  }
  return 0;
}

/* Print one word for a POSIX shell (single quotes when needed). */
static void print_shell_word(FILE *f, const char *w)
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

void cli_print_resume(const char *cmd, const char *dir, int argc, char **argv)
{
  fprintf(stderr,
          "gesopt %s: interrupted; every point answered so far is in the store in %s/\n"
          "gesopt %s: to resume, re-run the same command (stored points are served, not "
          "simulated again):\n  gesopt",
          cmd, dir, cmd);
  for (int i = 0; i < argc; i++) {
    fputc(' ', stderr);
    print_shell_word(stderr, argv[i]);
  }
  fputc('\n', stderr);
}
