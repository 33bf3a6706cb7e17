/*
 * test_rel36.c - the failure paths of issue 36: no command destroys what it
 * did not make, every run folder can be continued, and no result is paired
 * with another run's.  Each test names the item it covers: --ross PATH (1),
 * ...
 *
 * The binary comes from $GESOPT (set by `make test`; else
 * ./build/gesopt_test) and runs from the repository root.  Every test
 * works in its own mkdtemp folder and never names a path outside it as an
 * output (a reverted fix must not be able to replace a device node or a
 * config of the repository).
 */
#include "helpers.h"

#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

typedef struct r36_run {
  int status;      /* exit status, or 128 + signal */
  char *out, *err; /* captured, NUL-terminated      */
} r36_run;

/* Run gesopt with ARGS; stdout / stderr into DIR (the test's scratch). */
static void r36_exec(r36_run *r, const char *dir, const char *const *args, double limit_s)
{
  int to;
  r->status = helpers_wait(helpers_spawn(dir, args), limit_s, &to);
  cr_assert_eq(to, 0, "%s timed out", args[0]);
  char o[512], e[512];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  r->out = helpers_slurp(o, NULL);
  r->err = helpers_slurp(e, NULL);
  if (!r->out) r->out = strdup("");
  if (!r->err) r->err = strdup("");
}

static void r36_free(r36_run *r)
{
  free(r->out);
  free(r->err);
  r->out = r->err = NULL;
}

static char *r36_tmpdir(void)
{
  char *t = strdup("/tmp/gs_r36_XXXXXX");
  cr_assert_not_null(mkdtemp(t));
  return t;
}

static void r36_rmrf(char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "chmod -R u+w %s 2>/dev/null; rm -rf %s", dir, dir);
  cr_expect_eq(system(cmd), 0);
  free(dir);
}

/* Copy file SRC to DST (the test's own config, so a reverted fix can only
 * damage the copy). */
static void r36_copy(const char *src, const char *dst)
{
  size_t n;
  char *s = helpers_slurp(src, &n);
  cr_assert_not_null(s, "%s", src);
  FILE *f = fopen(dst, "w");
  cr_assert_not_null(f, "%s", dst);
  cr_assert_eq(fwrite(s, 1, n, f), n);
  cr_assert_eq(fclose(f), 0);
  free(s);
}

/* Item 1: --ross PATH writes a new or an existing plain file only; the
 * config being read, a FIFO, a folder, a missing folder and '' are bad
 * usage naming --ross, and leave what is there as it was. */
Test(rel36, ross_refuses_what_it_must_not_replace)
{
  char *dir = r36_tmpdir();
  char cfg[512], alias[512], fifo[512], sub[512], missing[512], plain[512];
  snprintf(cfg, sizeof cfg, "%s/rotor.yaml", dir);
  snprintf(alias, sizeof alias, "%s/./rotor.yaml", dir);
  snprintf(fifo, sizeof fifo, "%s/fifo.toml", dir);
  snprintf(sub, sizeof sub, "%s/sub", dir);
  snprintf(missing, sizeof missing, "%s/no/such/x.toml", dir);
  snprintf(plain, sizeof plain, "%s/ges.toml", dir);
  r36_copy("configs/rotor.yaml", cfg);
  size_t before_len;
  char *before = helpers_slurp(cfg, &before_len);
  cr_assert_eq(mkfifo(fifo, 0644), 0);
  cr_assert_eq(mkdir(sub, 0755), 0);
  const char *bad[] = {cfg, alias, fifo, sub, missing, ""};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    r36_run r;
    r36_exec(&r, dir, ARGS("stiffness", cfg, "--ross", bad[i]), 30.0);
    cr_expect_eq(r.status, 2, "--ross '%s': exit %d: %s", bad[i], r.status, r.err);
    cr_expect_not_null(strstr(r.err, "--ross"), "--ross '%s': %s", bad[i], r.err);
    cr_expect_eq(r.out[0], '\0', "--ross '%s' printed: %s", bad[i], r.out);
    r36_free(&r);
  }
  size_t after_len;
  char *after = helpers_slurp(cfg, &after_len);
  cr_expect(after_len == before_len && memcmp(before, after, before_len) == 0,
            "the config was changed");
  struct stat st;
  cr_expect(stat(fifo, &st) == 0 && S_ISFIFO(st.st_mode), "the FIFO was replaced");
  cr_expect(stat(sub, &st) == 0 && S_ISDIR(st.st_mode), "the folder was replaced");
  free(before);
  free(after);
  /* a plain file, new and then existing, is written */
  for (int k = 0; k < 2; k++) {
    r36_run r;
    r36_exec(&r, dir, ARGS("stiffness", cfg, "--ross", plain), 30.0);
    cr_expect_eq(r.status, 0, "%s", r.err);
    cr_expect_not_null(strstr(r.out, "ROSS bearing element written"), "%s", r.out);
    r36_free(&r);
    char *t = helpers_slurp(plain, NULL);
    cr_expect(t && strstr(t, "[BearingElement_GES]"), "%s", t ? t : "(none)");
    free(t);
  }
  r36_rmrf(dir);
}

/* Item 1: a read-only folder is refused before any work (exit 2, --ross),
 * also for root (the test drops to an unprivileged user). */
Test(rel36, ross_read_only_folder)
{
  helpers_drop_root();
  char *dir = r36_tmpdir();
  char cfg[512], ro[512], target[512];
  snprintf(cfg, sizeof cfg, "%s/rotor.yaml", dir);
  snprintf(ro, sizeof ro, "%s/ro", dir);
  snprintf(target, sizeof target, "%s/ro/ges.toml", dir);
  r36_copy("configs/rotor.yaml", cfg);
  cr_assert_eq(mkdir(ro, 0555), 0);
  r36_run r;
  r36_exec(&r, dir, ARGS("stiffness", cfg, "--ross", target), 30.0);
  cr_expect_eq(r.status, 2, "exit %d: %s", r.status, r.err);
  cr_expect_not_null(strstr(r.err, "--ross"), "%s", r.err);
  cr_expect_eq(r.out[0], '\0', "%s", r.out);
  r36_free(&r);
  r36_rmrf(dir);
}
