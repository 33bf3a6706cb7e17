/* cli.c - shared helpers of the command-line front end (see cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
