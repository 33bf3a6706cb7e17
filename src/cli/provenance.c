/* provenance.c - cli_provenance (provenance.h). */
#define _GNU_SOURCE /* dladdr */
#include "cli/provenance.h"
#include "base/alloc.h"
#include "base/util.h"
#include "base/version.h"
#include "io/config.h"
#include "io/fileio.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* append s to out (size len) shell-quoted when it needs it */
static void append_arg(char *out, size_t len, const char *s)
{
  size_t n = strlen(out);
  int quote = *s == '\0' || strpbrk(s, " \t\n'\"\\$`*?[]{}()<>|&;#~!") != NULL;
  if (n && n + 1 < len) out[n++] = ' ';
  if (quote && n + 1 < len) out[n++] = '\'';
  for (; *s && n + 5 < len; s++) {
    if (*s == '\'') {
      memcpy(out + n, "'\\''", 4);
      n += 4;
    } else {
      out[n++] = *s;
    }
  }
  if (quote && n + 1 < len) out[n++] = '\'';
  out[n < len ? n : len - 1] = '\0';
}

/* 0, or -1 out of memory */
static int command_line(char *out, size_t len, int argc, char **argv)
{
  out[0] = '\0';
  FILE *f = fopen("/proc/self/cmdline", "rb");
  if (f) {
    static const size_t cap = 65536;
    char *buf = gs_malloc(cap);
    if (!buf) {
      fclose(f);
      return -1;
    }
    size_t n = buf ? fread(buf, 1, cap - 1, f) : 0;
    fclose(f);
    if (buf && n > 0) {
      buf[n] = '\0';
      for (size_t i = 0; i < n; i += strlen(buf + i) + 1) append_arg(out, len, buf + i);
      gs_free(buf);
      return 0;
    }
    gs_free(buf);
  }
  append_arg(out, len, "gesopt");
  for (int i = 0; i < argc; i++) append_arg(out, len, argv[i]);
  return 0;
}

const char *cli_lapack_library(char *buf, size_t len)
{
  void *sym = dlsym(RTLD_DEFAULT, "dpotrf_");
  Dl_info info;
  snprintf(buf, len, "unknown");
  if (sym && dladdr(sym, &info) && info.dli_fname) {
    char *real = realpath(info.dli_fname, NULL);
    snprintf(buf, len, "%s", real ? real : info.dli_fname);
    free(real); /* realpath's */
  }
  return buf;
}

int cli_provenance_capture(const char *cmd, cli_provenance *pv, int argc, char **argv,
                           const gs_params *p)
{
  memset(pv, 0, sizeof *pv);
  snprintf(pv->command, sizeof pv->command, "%s", cmd);
  snprintf(pv->version, sizeof pv->version, "%s", gs_version());
  snprintf(pv->commit, sizeof pv->commit, "%s", gs_commit());
  time_t now = time(NULL);
  struct tm tm;
  if (gmtime_r(&now, &tm)) strftime(pv->date_utc, sizeof pv->date_utc, "%Y-%m-%dT%H:%M:%SZ", &tm);
  if (gethostname(pv->host, sizeof pv->host - 1) != 0) snprintf(pv->host, sizeof pv->host, "unknown");
  cli_lapack_library(pv->lapack, sizeof pv->lapack);
  int bad = command_line(pv->command_line, sizeof pv->command_line, argc, argv) != 0;
  if (p && !bad) {
    json_t *j = cfg_to_json(p);
    char *s = j ? json_dumps(j, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(j);
    if (s) {
      pv->config_hash = gs_fnv1a(GS_FNV_OFFSET, s, strlen(s));
      pv->model_hash = cfg_model_hash(p);
      pv->have_config = 1;
      free(s); /* jansson's */
    } else {
      bad = 1;
    }
  }
  if (bad) fprintf(stderr, "gesopt %s: out of memory (provenance)\n", cmd);
  return bad;
}

json_t *cli_provenance_json(const cli_provenance *pv)
{
  json_t *j = json_object();
  char h[32];
  json_object_set_new(j, "command", json_string(pv->command));
  json_object_set_new(j, "version", json_string(pv->version));
  json_object_set_new(j, "commit", json_string(pv->commit));
  json_object_set_new(j, "date_utc", json_string(pv->date_utc));
  json_object_set_new(j, "host", json_string(pv->host));
  json_object_set_new(j, "command_line", json_string(pv->command_line));
  json_object_set_new(j, "lapack", json_string(pv->lapack));
  if (pv->outcome != CLI_RUN_UNSAID)
    json_object_set_new(j, "completed", json_boolean(pv->outcome == CLI_RUN_COMPLETED));
  if (pv->have_config) {
    snprintf(h, sizeof h, "%016llx", pv->config_hash);
    json_object_set_new(j, "config_hash", json_string(h));
    snprintf(h, sizeof h, "%016llx", pv->model_hash);
    json_object_set_new(j, "model_hash", json_string(h));
  }
  return j;
}

void cli_provenance_log(FILE *f, const cli_provenance *pv)
{
  if (!f) return;
  fprintf(f, "provenance: gesopt %s (commit %s), %s, host %s\n", pv->version, pv->commit, pv->date_utc,
          pv->host);
  fprintf(f, "provenance: command line: %s\n", pv->command_line);
  fprintf(f, "provenance: LAPACK %s\n", pv->lapack);
  if (pv->have_config)
    fprintf(f, "provenance: config hash %016llx, model hash %016llx\n", pv->config_hash, pv->model_hash);
  fflush(f);
}

int cli_provenance_write(const char *cmd, const cli_provenance *pv, const char *dir)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/provenance.json", dir);
  gs_error err;
  gs_error_clear(&err);
  fileio_atomic *a = fileio_open(path, &err);
  if (!a) {
    fprintf(stderr, "gesopt %s: %s\n", cmd, err.msg);
    return 1;
  }
  json_t *j = cli_provenance_json(pv);
  int rc = json_dumpf(j, fileio_file(a), JSON_INDENT(2));
  json_decref(j);
  if (rc != 0 || fputc('\n', fileio_file(a)) == EOF) {
    fileio_abort(a);
    fprintf(stderr, "gesopt %s: %s: cannot write\n", cmd, path);
    return 1;
  }
  if (fileio_commit(a, &err) != GS_OK) {
    fprintf(stderr, "gesopt %s: %s\n", cmd, err.msg);
    return 1;
  }
  return 0;
}

void cli_wrote_add(cli_wrote *w, const char *name)
{
  for (int i = 0; i < w->n; i++)
    if (strcmp(w->name[i], name) == 0) return;
  if (w->n < CLI_WROTE_MAX) w->name[w->n++] = name;
}

void cli_wrote_print(const char *dir, const cli_wrote *w)
{
  for (int i = 0; i < w->n; i++) fprintf(stderr, "%s%s/%s", i ? ", " : "wrote ", dir, w->name[i]);
  if (w->n) fputc('\n', stderr);
}
