/*
 * helpers.c - the test files' shared helpers (contract: helpers.h).
 */
#include "helpers.h"
#include "cli/cli.h"

#include <criterion/criterion.h>
#include <errno.h>
#include <fcntl.h>
#include <grp.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

double helpers_relerr(double a, double b) { return fabs(a - b) / fabs(b); }

const char *helpers_gesopt(void)
{
  const char *g = getenv("GESOPT");
  return g && *g ? g : "./build/gesopt_test";
}

char *helpers_slurp(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  if (!f) {
    if (len) *len = 0;
    return NULL;
  }
  size_t cap = 1 << 16, n = 0, got;
  char *b = malloc(cap + 1);
  cr_assert_not_null(b);
  while ((got = fread(b + n, 1, cap - n, f)) > 0) {
    n += got;
    if (n == cap) {
      cap *= 2;
      b = realloc(b, cap + 1);
      cr_assert_not_null(b);
    }
  }
  fclose(f);
  b[n] = '\0';
  if (len) *len = n;
  return b;
}

pid_t helpers_spawn(const char *dir, const char *const *args)
{
  const char *bin = helpers_gesopt();
  cr_assert_eq(access(bin, X_OK), 0,
               "gesopt binary '%s' not found or not executable: build it (make build/gesopt_test) "
               "or set GESOPT",
               bin);
  const char *argv[64];
  int n = 0;
  argv[n++] = bin;
  for (int i = 0; args[i]; i++) {
    cr_assert_lt(n, 63);
    argv[n++] = args[i];
  }
  argv[n] = NULL;
  char o[512], e[512];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  posix_spawn_file_actions_t fa;
  cr_assert_eq(posix_spawn_file_actions_init(&fa), 0);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, o, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 2, e, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid;
  int rc = posix_spawn(&pid, bin, &fa, NULL, (char *const *)argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  cr_assert_eq(rc, 0, "posix_spawn %s: %s", bin, strerror(rc));
  return pid;
}

int helpers_wait(pid_t pid, double limit_s, int *timed_out)
{
  int ws = 0;
  double waited = 0.0;
  const struct timespec tick = {0, 10 * 1000 * 1000};
  pid_t w;
  *timed_out = 0;
  while ((w = waitpid(pid, &ws, WNOHANG)) == 0) {
    if (waited > limit_s) {
      kill(pid, SIGKILL);
      *timed_out = 1;
      w = waitpid(pid, &ws, 0);
      break;
    }
    nanosleep(&tick, NULL);
    waited += 0.01;
  }
  cr_assert_eq(w, pid);
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
}

char *helpers_tmpdir(const char *name)
{
  char t[256];
  snprintf(t, sizeof t, "/tmp/%s_XXXXXX", name);
  cr_assert_not_null(mkdtemp(t), "mkdtemp %s: %s", t, strerror(errno));
  char *dir = strdup(t);
  cr_assert_not_null(dir);
  return dir;
}

void helpers_rmrf(char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0, "%s", cmd);
  free(dir);
}

int helpers_drop_root(void)
{
  if (geteuid() != 0) return 0;
  const gid_t nogroup = 65534;
  const uid_t nobody = 65534;
  cr_assert_eq(setgroups(1, &nogroup), 0, "setgroups: %s", strerror(errno));
  cr_assert_eq(setgid(nogroup), 0, "setgid: %s", strerror(errno));
  cr_assert_eq(setuid(nobody), 0, "setuid: %s", strerror(errno));
  cr_assert_eq(geteuid(), nobody);
  cr_assert_neq(setuid(0), 0, "root could be regained after dropping it");
  return 1;
}

void helpers_series_read(helpers_series *s, const char *dir)
{
  char path[512];
  snprintf(path, sizeof path, "%s/timeseries.csv", dir);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f, "cannot open %s", path);
  char line[1024];
  cr_assert_not_null(fgets(line, sizeof line, f));
  cr_assert(strncmp(line, "t_s,inner_acc_y_m_s2,inner_acc_z_m_s2,", 38) == 0, "header %s", line);
  size_t cap = 4096;
  memset(s, 0, sizeof *s);
  for (int j = 0; j < HS_COLS; j++) cr_assert_not_null(s->c[j] = malloc(cap * sizeof(double)));
  while (fgets(line, sizeof line, f)) {
    if (s->n == cap) {
      cap *= 2;
      for (int j = 0; j < HS_COLS; j++)
        cr_assert_not_null(s->c[j] = realloc(s->c[j], cap * sizeof(double)));
    }
    char *p = line;
    for (int j = 0; j < HS_COLS; j++) {
      char *e;
      s->c[j][s->n] = strtod(p, &e);
      cr_assert(e != p, "bad field %d in %s", j, line);
      p = *e == ',' ? e + 1 : e;
    }
    s->n++;
  }
  fclose(f);
  cr_assert_gt(s->n, 16, "%s: %zu rows", path, s->n);
}

void helpers_series_free(helpers_series *s)
{
  for (int j = 0; j < HS_COLS; j++) free(s->c[j]);
}

double helpers_series_level_dB(const helpers_series *s)
{
  double my = 0.0, mz = 0.0, ms = 0.0;
  for (size_t i = 0; i < s->n; i++) my += s->c[HS_AY][i], mz += s->c[HS_AZ][i];
  my /= (double)s->n;
  mz /= (double)s->n;
  for (size_t i = 0; i < s->n; i++) {
    const double dy = s->c[HS_AY][i] - my, dz = s->c[HS_AZ][i] - mz;
    ms += dy * dy + dz * dz;
  }
  return 20.0 * log10(sqrt(ms / (double)s->n) / 9.81e-3);
}

/* As the binary's main does (src/cli/main.c): under GESOPT_CACHE_DIR (set
 * by make test) the in-process tests keep the FE-reduced supports they
 * build in DIR/fe-cache too, so a design is built once per suite run.
 * A constructor, since Criterion runs each test in a process of its own. */
__attribute__((constructor)) static void helpers_cache_dir(void) { cli_cache_dir_from_env(); }
