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
 *   --out DIR is made usable (created with its parents, fileio_mkdir_p, and
 *   checked writable) right after the config is validated and BEFORE any
 *   simulation; a bad config creates nothing.  An unusable DIR (under a
 *   regular file, not writable, ...) is bad usage: "gesopt CMD: --out DIR:
 *   why", exit 2.
 *
 *   optimise and the studies lock their --out folder (io/run_lock.h) right
 *   after making it; a second gesopt there exits 2 with the owner's PID.
 *   Before anything simulates, cli_check_run refuses tolerances too loose
 *   for a meaningful level and runs whose memory estimate exceeds the
 *   limit (solve/sim_limits.h), exit 2.  Messages go out with control
 *   bytes escaped (\xNN): a key may hold terminal escapes.
 *
 *   SIGINT / SIGTERM stop the current simulation (cli_catch_stop: one flag
 *   per process, given as sim_options.cancel and the par/study/opt cancel
 *   flag); what was answered is already in DIR's store and
 *   the outputs are written from it; the command prints how to resume
 *   (re-run the same command; stored points are served, not re-simulated)
 *   and exits 1.
 */
#include "cli/cli.h"
#include "physics/geometry.h"
#include "io/config_ranges.h"
#include "cli/help.h"
#include "cli/provenance.h"
#include "report/report.h"
#include "base/alloc.h"
#include "io/fileio.h"
#include "optim/par.h"
#include "optim/stage.h"
#include "solve/sim_limits.h"
#include "solve/qs.h"
#include "fe/fe_support.h"
#include "physics/support.h"
#include "base/units.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* One message line, with control bytes (terminal escapes from a key or a
 * value the user wrote) shown as \xNN instead of reaching the terminal. */
static void print_safe(FILE *f, const char *s, int len)
{
  for (int i = 0; i < len; i++) {
    unsigned char ch = (unsigned char)s[i];
    if ((ch < 0x20 && ch != '\t') || ch == 0x7f) fprintf(f, "\\x%02x", ch);
    else fputc(ch, f);
  }
}

int cli_report(const char *cmd, const gs_error *e)
{
  const char *s = e->msg;
  if (!*s) {
    fprintf(stderr, "gesopt %s: %s\n", cmd, gs_status_name(e->code));
  }
  while (*s) {
    const char *nl = strchr(s, '\n');
    int len = nl ? (int)(nl - s) : (int)strlen(s);
    fprintf(stderr, "gesopt %s: ", cmd);
    print_safe(stderr, s, len);
    fputc('\n', stderr);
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

/* The --set of c that writes KEY ("KEY=..."), or NULL. */
static const char *set_of(const cli_common *c, const char *key, size_t kl)
{
  for (int i = c->nsets - 1; i >= 0; i--)
    if (strncmp(c->sets[i], key, kl) == 0 && c->sets[i][kl] == '=') return c->sets[i];
  return NULL;
}

/* The keys a config message starts with ("k1, k2: ..." or "k = v: ..."):
 * their offsets and lengths into off / len (at most max); the count. */
static int message_keys(const char *body, size_t *off, size_t *len, int max)
{
  int n = 0;
  const char *s = body;
  while (n < max) {
    size_t l = strspn(s, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.");
    if (l == 0 || !memchr(s, '.', l)) break;
    off[n] = (size_t)(s - body);
    len[n++] = l;
    s += l;
    if (strncmp(s, ", ", 2) == 0) s += 2;
    else break;
  }
  return n;
}

/* Config errors as every message should read (README, "Commands"): each
 * line put where its value came from.  A line that names keys
 * ("FILE: k1, k2: why" of the consistency checks, "k = v: why" of the
 * range checks) is blamed on the first of them written by --set ("--set
 * KEY=VALUE: why") or else in the file (FILE:LINE:COL of its value).  Of a
 * section that the file does not write and --set adds (--set
 * rotor.mass_kg=3 alone), the keys never written are not errors of
 * theirs: one line says the section needs them.  Other lines as they
 * are.  The exit status of e. */
static int report_config(const char *cmd, const cli_common *c, const gs_error *e)
{
  gs_error out;
  gs_error_clear(&out);
  char missing[4][512]; /* per added section: its keys never written */
  char msec[4][32];
  const char *mset[4];
  int nmiss = 0;
  const size_t fl = c->file ? strlen(c->file) : 0;
  for (const char *s = e->msg; *s;) {
    const char *nl = strchr(s, '\n');
    int n = nl ? (int)(nl - s) : (int)strlen(s);
    char line[1400];
    snprintf(line, sizeof line, "%.*s", n, s);
    s += n + (nl ? 1 : 0);
    const char *body = line;
    int from_file = 0;
    if (fl && strncmp(line, c->file, fl) == 0 && strncmp(line + fl, ": ", 2) == 0) {
      body = line + fl + 2;
      from_file = 1;
    } else if (strncmp(line, "--set ", 6) == 0 || (fl && strncmp(line, c->file, fl) == 0)) {
      gs_error_add(&out, e->code, "%s", line); /* located already */
      continue;
    }
    size_t off[8], len[8];
    int nk = message_keys(body, off, len, 8);
    const char *where = NULL;
    char mark[700] = "";
    int written = 0;
    /* a key of --set first (the value the user just changed), then the
     * first the file writes */
    for (int i = 0; i < nk && !where; i++) where = set_of(c, body + off[i], len[i]);
    for (int i = 0; i < nk && !where && !mark[0]; i++) {
      char key[128];
      snprintf(key, sizeof key, "%.*s", (int)len[i], body + off[i]);
      unsigned long ln, cn;
      if (c->file && cfg_key_mark(c->file, key, &ln, &cn))
        snprintf(mark, sizeof mark, "%s:%lu:%lu", c->file, ln, cn);
    }
    written = where || mark[0];
    if (where) {
      gs_error_add(&out, e->code, "--set %s: %s", where, body);
      continue;
    }
    if (mark[0]) {
      gs_error_add(&out, e->code, "%s: %s", mark, body);
      continue;
    }
    /* no key of the line written: of a section --set adds, say it once */
    const char *add = NULL;
    char sec[32] = "";
    if (nk > 0 && !written) {
      const char *dot = memchr(body + off[0], '.', len[0]);
      snprintf(sec, sizeof sec, "%.*s", (int)(dot - (body + off[0])), body + off[0]);
      int in_file = 0;
      for (int i = 0; i < c->nsets && !add; i++)
        if (strncmp(c->sets[i], sec, strlen(sec)) == 0 && c->sets[i][strlen(sec)] == '.')
          add = c->sets[i];
      /* the file writes the section (any of its keys): not an added one */
      if (add && c->file) {
        FILE *f = fopen(c->file, "rb");
        char buf[512];
        size_t sl = strlen(sec);
        while (f && !in_file && fgets(buf, sizeof buf, f))
          if (strncmp(buf, sec, sl) == 0 && buf[sl] == ':') in_file = 1;
        if (f) fclose(f);
      }
      if (in_file) add = NULL;
    }
    if (add) {
      int m = 0;
      while (m < nmiss && strcmp(msec[m], sec) != 0) m++;
      if (m == nmiss && nmiss < 4) {
        snprintf(msec[m], sizeof msec[m], "%s", sec);
        missing[m][0] = '\0';
        mset[m] = add;
        nmiss++;
      }
      for (int i = 0; m < nmiss && i < nk; i++) {
        char key[128];
        snprintf(key, sizeof key, "%.*s", (int)len[i], body + off[i]);
        if (!strstr(missing[m], key)) {
          size_t ml = strlen(missing[m]);
          snprintf(missing[m] + ml, sizeof missing[m] - ml, "%s%s", ml ? ", " : "", key);
        }
      }
      continue;
    }
    gs_error_add(&out, e->code, "%s", from_file ? line : body);
  }
  for (int m = 0; m < nmiss; m++)
    gs_error_add(&out, e->code,
                 "--set %s: the %s section it adds needs %s as well (not given; set them with "
                 "--set or in the file)",
                 mset[m], msec[m], missing[m]);
  out.code = e->code;
  return cli_report(cmd, &out);
}

int cli_load(const char *cmd, const cli_common *c, gs_params *p)
{
  gs_error err;
  gs_error_clear(&err);
  if (cfg_load(c->file, c->sets, c->nsets, p, &err) != GS_OK) {
    /* a unit slip is usually what broke the consistency checks: say it first */
    gs_error slip;
    gs_error_clear(&slip);
    if (err.code == GS_EINPUT && cfg_check_plausible(p, &slip) != GS_OK) {
      /* one list: the added section's unwritten keys said once */
      size_t a = strlen(slip.msg), b = strlen(err.msg);
      if (a + 1 + b < sizeof slip.msg) {
        slip.msg[a] = '\n';
        memcpy(slip.msg + a + 1, err.msg, b + 1);
        memcpy(err.msg, slip.msg, sizeof err.msg);
      }
    }
    return report_config(cmd, c, &err);
  }
  if (cfg_check_plausible(p, &err) != GS_OK) return report_config(cmd, c, &err);
  /* the design section as the optimiser would refuse it (algorithms,
   * bounds, budgets), before any command creates anything on disk */
  if (stage_check_params(p, &err) != GS_OK || opt_nlopt_check(p, &err) != GS_OK)
    return cli_report(cmd, &err);
  /* the design on its decimal grid (optim/design.h), as every study and
   * the optimiser build it: one design, one set of doubles, one trajectory */
  design_quantise_params(p);
  return 0;
}

double cli_memory_limit(void)
{
  const char *v = getenv("GESOPT_MAX_MEMORY_GB");
  if (!v || !*v) return 0.0;
  char *end = NULL;
  double gb = strtod(v, &end);
  if (end == v || *end || !isfinite(gb) || gb <= 0.0) return 0.0;
  return gb * 1024.0 * 1024.0 * 1024.0;
}

/* The quasi-static start (solve/qs.h) of q at load F and speed w on
 * support s: 1 converged with the inner ring carried by a roller, 0 did
 * not converge (GS_ESOLVER) or converged with no roller loaded on the
 * inner raceway (no radial load and clearance: the inner ring floats in
 * its clearance and no run from there settles to a steady state), -1
 * another error (left to the run to report), -2 out of memory (its
 * message in *oom: nothing is left to a run that could not be checked).
 * q is scratch. */
static int qs_converges(gs_params *q, qs_result *r, double F, double w, support_kind s,
                        int need_loaded, gs_error *oom)
{
  q->operating.radial_load = F;
  q->operating.speed = w;
  q->model.support = s;
  gs_error e;
  gs_error_clear(&e);
  gs_status st = qs_solve(q, r, &e);
  /* out of memory, or input the model refuses (under ges.coupling fe a
   * slot that does not fit: the post constraint): said before the run */
  if (st == GS_ENOMEM || st == GS_EINPUT) {
    *oom = e;
    return -2;
  }
  if (st == GS_OK) return r->loaded > 0 || !need_loaded ? 1 : 0;
  return st == GS_ESOLVER ? 0 : -1;
}

/* Refuse a point whose start cannot be solved for want of load or for
 * too much speed: the model begins every run from the quasi-static
 * equilibrium, and a load too light (the roller loads below the Newton
 * solver's force resolution) or a speed too high for it ends the run as a
 * solver failure.  The lowest load that solves at the point's speed (up to
 * 100 times the load, in steps of 50 %), else the highest speed that solves
 * at its load (down to a tenth), is named.  A point that solves at neither
 * (an overload, say) is left to the run, whose result says why.  0, or
 * GS_EINPUT in err. */
static gs_status check_solvable(const gs_params *p, gs_params *q, qs_result *r, double F,
                                double w, support_kind s, int need_loaded, const char *what,
                                gs_error *err)
{
  *q = *p;
  int c = qs_converges(q, r, F, w, s, need_loaded, err);
  if (c == -2) return err->code;
  if (c != 0) return GS_OK;
  /* converged with nothing loaded, or not converged */
  const int r0_loaded = !(r->converged && r->loaded == 0);
  const double rpm = w * GS_RPM_PER_RAD_S;
  const char *sup = s == SUPPORT_GES ? "GES" : "rigid";
  const double F0 = F > 1.0 ? F : 1.0;
  for (double f = F0 * 1.5; f <= 1e7 && f <= 100.0 * F0; f *= 1.5)
    if ((c = qs_converges(q, r, f, w, s, need_loaded, err)) == -2) return err->code;
    else if (c == 1)
      return gs_error_add(err, GS_EINPUT,
                          "%s: %.6g N at %.6g r/min (%s support): the model's start, the "
                          "quasi-static equilibrium, %s; the lowest load it solves at this "
                          "speed is about %.3g N",
                          what, F, rpm, sup,
                          r0_loaded ? "does not converge: the roller loads are below the "
                                      "solver's force resolution"
                                    : "loads no roller on the inner raceway (the inner ring "
                                      "floats in its clearance: no run settles from there)",
                          f);
  for (double v = w / 1.5; v * GS_RPM_PER_RAD_S >= 10.0 && v >= 0.1 * w; v /= 1.5)
    if ((c = qs_converges(q, r, F, v, s, need_loaded, err)) == -2) return err->code;
    else if (c == 1)
      return gs_error_add(err, GS_EINPUT,
                          "%s: %.6g N at %.6g r/min (%s support): the model's start, the "
                          "quasi-static equilibrium, does not converge at this speed; the "
                          "highest speed it solves at this load is about %.4g r/min",
                          what, F, rpm, sup, v * GS_RPM_PER_RAD_S);
  return GS_OK;
}

int cli_check_run(const char *cmd, const gs_params *p, int envelope)
{
  return cli_check_run_on(cmd, p, envelope, p->model.support, envelope);
}

int cli_check_run_on(const char *cmd, const gs_params *p, int envelope, support_kind support,
                     int also_rigid)
{
  gs_error err;
  gs_error_clear(&err);
  char warn[1024];
  gs_status st = sim_check_tolerances(p, warn, sizeof warn, &err);
  if (st != GS_OK) return cli_report(cmd, &err);
  for (const char *s = warn; *s;) {
    const char *nl = strchr(s, '\n');
    int len = nl ? (int)(nl - s) : (int)strlen(s);
    fprintf(stderr, "gesopt %s: warning: %.*s\n", cmd, len, s);
    s += len + (nl ? 1 : 0);
  }
  /* the memory estimate at the operating point and, for the commands that
   * run it, at every envelope point (the slowest speed reserves most) */
  double limit = cli_memory_limit();
  gs_params *q = gs_malloc(sizeof *q);
  if (!q) {
    fprintf(stderr, "gesopt %s: out of memory\n", cmd);
    return 1;
  }
  *q = *p;
  int n = envelope ? p->envelope.count : 0;
  for (int i = -1; i < n && st == GS_OK; i++) {
    if (i >= 0) {
      q->operating.radial_load = p->envelope.point[i].radial_load;
      q->operating.speed = p->envelope.point[i].speed;
    }
    st = sim_check_memory(q, limit, &err);
  }
  /* a run that will take long says so first: the integration steps with
   * the simulated time, and the steady-state cap is a number of cage
   * revolutions, so the slowest point sets it (against 10000 r/min, the
   * default operating speed) */
  if (st == GS_OK) {
    double w_min = p->operating.speed;
    for (int i = 0; i < n; i++)
      if (p->envelope.point[i].speed < w_min) w_min = p->envelope.point[i].speed;
    *q = *p;
    q->operating.speed = w_min;
    double cap = p->steady.max_revolutions * 2.0 * GS_PI / geometry_cage_speed(&q->bearing, q->operating.speed);
    q->operating.speed = 10000.0 / GS_RPM_PER_RAD_S;
    double cap_ref = p->steady.max_revolutions * 2.0 * GS_PI / geometry_cage_speed(&q->bearing, q->operating.speed);
    if (isfinite(cap) && cap > 10.0 * cap_ref)
      fprintf(stderr,
              "gesopt %s: note: at %.6g r/min a run may simulate up to %.4g s (steady."
              "max_revolutions %g cage revolutions of %.4g s), %.0f times the %.3g s at 10000 "
              "r/min; its wall time grows about in proportion\n",
              cmd, w_min * GS_RPM_PER_RAD_S, cap, p->steady.max_revolutions,
              cap / p->steady.max_revolutions, cap / cap_ref, cap_ref);
  }
  gs_free(q);
  if (st != GS_OK) return cli_report(cmd, &err);
  return cli_check_start(cmd, p, envelope, support, also_rigid, 1);
}

int cli_check_start(const char *cmd, const gs_params *p, int envelope, support_kind support,
                    int also_rigid, int need_loaded)
{
  gs_error err;
  gs_error_clear(&err);
  gs_status st = GS_OK;
  int n = envelope ? p->envelope.count : 0;
  gs_params *q = gs_malloc(sizeof *q);
  if (!q) {
    fprintf(stderr, "gesopt %s: out of memory\n", cmd);
    return 1;
  }
  /* a command that simulates under modal / fe: the dynamics' reduction
   * first, whose boundary the start solves below then read (one build) */
  if (need_loaded && support != SUPPORT_RIGID) {
    gs_params pg = *p;
    pg.model.support = SUPPORT_GES;
    support_prefetch(&pg);
  }
  /* every point's start solves (on both supports where the command runs
   * both: the optimiser's envelope) */
  qs_result *qr = gs_malloc(sizeof *qr);
  if (st == GS_OK && !qr) st = gs_error_set(&err, GS_ENOMEM, "out of memory");
  for (int i = envelope == 2 ? 0 : -1; i < n && st == GS_OK; i++) {
    char what[96];
    double F = p->operating.radial_load, w = p->operating.speed;
    if (i >= 0) {
      F = p->envelope.point[i].radial_load;
      w = p->envelope.point[i].speed;
      if (envelope == 2) snprintf(what, sizeof what, "map point %d (--loads x --speeds)", i + 1);
      else snprintf(what, sizeof what, "envelope point %d", i + 1);
    } else {
      snprintf(what, sizeof what, "operating point (operating.radial_load_N, speed_rpm)");
    }
    gs_error_clear(&err);
    check_solvable(p, q, qr, F, w, support, need_loaded, what, &err);
    if (also_rigid && support != SUPPORT_RIGID && err.code == GS_OK)
      check_solvable(p, q, qr, F, w, SUPPORT_RIGID, need_loaded, what, &err);
    st = err.code;
  }
  gs_free(qr);
  gs_free(q);
  if (st != GS_OK) return cli_report(cmd, &err);
  return 0;
}

void cli_cache_dir_from_env(void)
{
  const char *cache = getenv("GESOPT_CACHE_DIR");
  if (!cache || !cache[0]) return;
  (void)mkdir(cache, 0777);
  fe_support_set_dir(cache);
}

int cli_print_json(json_t *j)
{
  if (!j) return 1;
  int rc = json_dumpf(j, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(j);
  if (rc != 0 || fputc('\n', stdout) == EOF || fflush(stdout) != 0) return 1;
  return 0;
}

json_t *cli_jnum(double v)
{
  return isfinite(v) ? json_real(v) : json_null();
}

int cli_parse_support(const char *cmd, const char *arg, support_kind *support)
{
  if (strcmp(arg, "rigid") == 0) *support = SUPPORT_RIGID;
  else if (strcmp(arg, "ges") == 0) *support = SUPPORT_GES;
  else {
    fprintf(stderr, "gesopt %s: --support: expected rigid or ges, found '%.*s%s'\n", cmd,
            GS_CLIP(arg));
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
    fprintf(stderr, "gesopt %s: %s: expected a positive number, found '%.*s%s'\n",
            cmd, option, GS_CLIP(arg));
    return 2;
  }
  *value = v;
  return 0;
}

int cli_parse_nonnegative(const char *cmd, const char *option, const char *arg, double *value)
{
  char *end = NULL;
  errno = 0;
  double v = strtod(arg, &end);
  if (end == arg || *end != '\0' || errno == ERANGE || !isfinite(v) || v < 0.0) {
    fprintf(stderr, "gesopt %s: %s: expected a number >= 0, found '%.*s%s'\n", cmd, option,
            GS_CLIP(arg));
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
  if (cfg_check_plausible(p, &err) != GS_OK) return cli_report(cmd, &err);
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
  /* SQLite opens at most 512-byte paths (its unix VFS): a longer run
   * folder would be created and then fail inside the store; refuse it
   * first.  The longest name written there: store-<16 hex>.sqlite-journal */
  {
    static const char longest[] = "/store-0123456789abcdef.sqlite-journal";
    size_t total = strlen(dir) + sizeof longest - 1;
    if (dir[0] != '/') {
      char cwd[4096];
      total += getcwd(cwd, sizeof cwd) ? strlen(cwd) + 1 : sizeof cwd;
    }
    if (total > 511) {
      fprintf(stderr,
              "gesopt %s: --out %.80s...: path too long (%zu characters as an absolute path "
              "with the store's file name; at most 511): choose a shorter --out\n",
              cmd, dir, total);
      return 2;
    }
  }
  if (fileio_mkdir_p(dir, &err) == GS_OK) return 0;
  /* fio's message starts with "DIR: " already */
  size_t dl = strlen(dir);
  const char *why = err.msg;
  if (strncmp(why, dir, dl) == 0 && strncmp(why + dl, ": ", 2) == 0) why += dl + 2;
  fprintf(stderr, "gesopt %s: --out %s: %s\n", cmd, dir, why);
  return 2;
}

void cli_default_out(const char *file, char *out, size_t len)
{
  const char *base = strrchr(file, '/');
  base = base ? base + 1 : file;
  char stem[256];
  snprintf(stem, sizeof stem, "%s", base);
  char *dot = strrchr(stem, '.');
  if (dot && dot != stem) *dot = '\0';
  /* one plain name inside runs/: a leading dot ("..", a hidden name)
   * and anything but letters, digits and "._+-" become '_' */
  for (char *c = stem; *c; c++)
    if (!isalnum((unsigned char)*c) && !strchr("._+-", *c)) *c = '_';
  for (char *c = stem; *c == '.'; c++) *c = '_';
  snprintf(out, len, "runs/%s", stem[0] ? stem : "run");
}

void cli_folder_kind(const char *dir, char *kind, size_t len)
{
  static const char *const commands[] = {"simulate", "optimise", "sweep", "envelope",
                                         "robust",   "forms",    NULL};
  kind[0] = '\0';
  char path[4200];
  snprintf(path, sizeof path, "%s/provenance.json", dir);
  json_t *j = json_load_file(path, 0, NULL);
  if (!j) return;
  const char *c = json_string_value(json_object_get(j, "command"));
  if (c) {
    snprintf(kind, len, "%s", c);
  } else if ((c = json_string_value(json_object_get(j, "command_line"))) != NULL) {
    /* the first word that is a command that writes a folder */
    for (const char *w = c; *w && !kind[0];) {
      while (*w == ' ' || *w == '\'') w++;
      size_t n = strcspn(w, " '");
      for (int k = 0; commands[k] && !kind[0]; k++)
        if (n == strlen(commands[k]) && strncmp(w, commands[k], n) == 0)
          snprintf(kind, len, "%s", commands[k]);
      w += n;
    }
  }
  json_decref(j);
}

/* The folders an optimise run owns inside its own (the design run on
 * each support, the model-form spread, their staging folder). */
static const char *const optimise_subs[] = {"ges", "rigid", "forms", "design-run.part"};

/* 1 when PATH names one of the folders an optimise run owns (optimise_subs)
 * inside a folder that holds an optimise run (its provenance.json), or a
 * folder inside design-run.part; *owner gets that run's folder. */
static int inside_optimise_run(const char *path, char *owner, size_t len)
{
  char p[4096];
  /* the folder as it is on disk when it exists (".", "..", links) */
  char *real = realpath(path, NULL);
  snprintf(p, sizeof p, "%s", real ? real : path);
  free(real); /* realpath's */
  for (int up = 0; up < 2; up++) {
    size_t n = strlen(p);
    while (n > 1 && p[n - 1] == '/') p[--n] = '\0';
    char *slash = strrchr(p, '/');
    const char *base = slash ? slash + 1 : p;
    int owned = 0;
    for (size_t i = 0; i < sizeof optimise_subs / sizeof optimise_subs[0]; i++)
      if (strcmp(base, optimise_subs[i]) == 0 && (up == 0 || i == 3)) owned = 1;
    if (!owned) return 0;
    char parent[4096];
    if (!slash) snprintf(parent, sizeof parent, ".");
    else if (slash == p) snprintf(parent, sizeof parent, "/");
    else snprintf(parent, sizeof parent, "%.*s", (int)(slash - p), p);
    char kind[32];
    cli_folder_kind(parent, kind, sizeof kind);
    if (strcmp(kind, "optimise") == 0) {
      snprintf(owner, len, "%s", parent);
      return 1;
    }
    snprintf(p, sizeof p, "%s", parent); /* DIR/design-run.part/SUB */
  }
  return 0;
}

int cli_claim_folder(const char *cmd, const char *dir, int check_kind, run_lock **lock)
{
  *lock = NULL;
  char owner[4096];
  if (strcmp(cmd, "optimise") != 0 && dir && *dir && inside_optimise_run(dir, owner, sizeof owner)) {
    fprintf(stderr,
            "gesopt %s: --out %s is a folder of the optimise run in %s (its design run, "
            "model-form spread or their staging): %s would mix its results with that run's; "
            "name a fresh folder\n",
            cmd, dir, owner, cmd);
    return 2;
  }
  int rc = cli_prepare_out(cmd, dir);
  if (rc) return rc;
  char what[64];
  snprintf(what, sizeof what, "gesopt %s", cmd);
  gs_error err;
  gs_error_clear(&err);
  int stale = 0;
  if (run_lock_acquire(dir, what, lock, &stale, &err) != GS_OK) return cli_report(cmd, &err);
  /* with the lock held no other gesopt writes the provenance */
  char kind[32];
  cli_folder_kind(dir, kind, sizeof kind);
  if (check_kind && kind[0] && strcmp(kind, cmd) != 0) {
    run_lock_release(*lock);
    *lock = NULL;
    fprintf(stderr,
            "gesopt %s: %s holds a gesopt %s run (its provenance.json): %s would mix its "
            "results with that run's; name a fresh folder (--out)\n",
            cmd, dir, kind, cmd);
    return 2;
  }
  if (stale > 0)
    fprintf(stderr, "gesopt %s: removed %d temporary file%s left in %s by a killed run\n", cmd,
            stale, stale == 1 ? "" : "s", dir);
  return 0;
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

void cli_print_resume(const char *cmd, const char *dir, int argc, char **argv)
{
  fprintf(stderr,
          "gesopt %s: interrupted; every point answered so far is in the store in %s/\n"
          "gesopt %s: to resume, re-run the same command (stored points are served, not "
          "simulated again):\n  gesopt",
          cmd, dir, cmd);
  for (int i = 0; i < argc; i++) {
    fputc(' ', stderr);
    cli_print_shell_word(stderr, argv[i]);
  }
  fputc('\n', stderr);
}

int cli_bad_option(const char *cmd, const char *usage, char **argv)
{
  return cli_usage_error(cmd, usage, "unknown or incomplete option '%s'", argv[optind - 1]);
}

int cli_common_option(const char *cmd, const char *usage, int ch, char **argv, cli_common *c)
{
  switch (ch) {
  case 's': return cli_add_set(cmd, c, optarg) ? 2 : CLI_GO;
  case 'j': c->json = 1; return CLI_GO;
  case 'q': c->quiet = 1; return CLI_GO;
  case 'h': return cli_help_command_print(stdout, cmd) ? 2 : 0;
  default: return cli_bad_option(cmd, usage, argv);
  }
}

int cli_take_file(const char *cmd, const char *usage, int argc, char **argv, cli_common *c)
{
  if (optind != argc - 1) return cli_usage_error(cmd, usage, "expected one config FILE");
  c->file = argv[optind];
  return 0;
}

int cli_parse_config_only(const char *cmd, const char *usage, int argc, char **argv,
                          cli_common *c, gs_params *p)
{
  static const struct option opts[] = {
    CLI_COMMON_LONGOPTS,
  };
  int ch, rc;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, CLI_COMMON_SHORTOPTS, opts, NULL)) != -1)
    if ((rc = cli_common_option(cmd, usage, ch, argv, c)) != CLI_GO) return rc;
  if (cli_take_file(cmd, usage, argc, argv, c)) return 2;
  rc = cli_load(cmd, c, p);
  return rc ? rc : CLI_GO;
}

int cli_parse_count(const char *cmd, const char *usage, const char *option, const char *arg,
                    long lo, long hi, long *value)
{
  char *end = NULL;
  errno = 0;
  long v = strtol(arg, &end, 10);
  if (end == arg || *end || errno || v < lo || v > hi) {
    if (usage)
      return cli_usage_error(cmd, usage, "%s: expected a whole number %ld..%ld, found '%.*s%s'",
                             option, lo, hi, GS_CLIP(arg));
    fprintf(stderr, "gesopt %s: %s: expected a whole number %ld..%ld, found '%.*s%s'\n", cmd, option,
            lo, hi, GS_CLIP(arg));
    return 2;
  }
  *value = v;
  return 0;
}

/* The one mutable file-scope object of the front end: what a signal handler
 * can reach.  sig_atomic_t is int here, which cli_catch_stop's return
 * checks. */
static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
  (void)sig;
  stop_requested = 1;
}

volatile int *cli_catch_stop(void)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  return &stop_requested;
}

void cli_study_progress_line(void *ctx, const study_progress *p)
{
  char tail[128];
  snprintf(tail, sizeof tail, "[%d from the store, %d simulated, %d not steady]", p->served,
           p->simulated, p->failed);
  cli_progress_update(ctx, p->phase, p->done, p->total,
                      p->simulated > 0 ? p->elapsed_s / p->simulated : (double)NAN, (double)NAN, tail);
}

void cli_eval_choose(cli_eval *e, volatile int *stop)
{
  memset(e, 0, sizeof *e);
  e->so.cancel = stop;
  e->so.max_memory_bytes = cli_memory_limit();
  e->point_fn = par_point_sim;
  e->point_ctx = &e->so;
  e->static_fn = opt_static_ges;
#ifdef GS_TESTING
  const char *test = getenv("GESOPT_TEST_OBJECTIVE");
  if (test && strcmp(test, "1") == 0) {
    e->point_fn = testfn_point;
    e->point_ctx = &e->tc;
    e->static_fn = testfn_static;
    e->test = 1;
    const char *dd = getenv("GESOPT_TEST_DAMPING_DB");
    if (dd) {
      e->tc.damping_dB = strtod(dd, NULL);
      e->tc.damping_ref = 0.04;
    }
  }
#endif
}

int cli_study_begin(const char *cmd, cli_study *st, const gs_params *p, const char *out_dir,
                    int jobs, int *argc, char ***argv)
{
  volatile int *stop = cli_catch_stop();
  cli_eval_choose(&st->ev, stop);
  study_setup *s = &st->s;
  s->point_fn = st->ev.point_fn;
  s->point_ctx = st->ev.point_ctx;
  s->out_dir = out_dir;
  s->jobs = jobs;
  s->cancel = stop;
  cli_progress_init(&st->pg, cmd, st->quiet);
  s->progress = st->quiet ? NULL : cli_study_progress_line;
  s->cb_ctx = &st->pg;
  cli_warn_jobs(cmd, jobs);

  /* under mpirun: ranks >= 1 evaluate what rank 0 sends and write nothing */
  gs_error err;
  gs_error_clear(&err);
  int rank = 0, size = 1;
  if (par_mpi_init(argc, argv, &rank, &size, &err) != GS_OK) return cli_report(cmd, &err);
  if (rank > 0) {
    gs_status ws = par_mpi_worker(p, s->point_fn, s->point_ctx, stop, &err);
    par_mpi_finalize();
    st->worker = 1;
    return ws == GS_OK ? 0 : cli_report(cmd, &err);
  }
  st->mpi_root = size > 1;
  int rc = cli_check_run(cmd, p, 0);
  if (rc) return rc;
  /* --out made usable and locked before anything is simulated (see the
   * top of this file); a folder of another kind of run is refused */
  rc = cli_claim_folder(cmd, out_dir, 1, &st->lock);
  if (rc) return rc;
  gs_error serr;
  gs_error_clear(&serr);
  if (cli_stage_open(out_dir, &st->stage, &serr) != GS_OK) return cli_report(cmd, &serr);
  if (cli_provenance_capture(cmd, &st->pv, *argc, *argv, p)) return 1;
  /* the folder's run kind, before its store fills; never over the
   * provenance of a completed run (cli_study_finish replaces it) */
  char path[4200];
  snprintf(path, sizeof path, "%s/provenance.json", out_dir);
  if (access(path, F_OK) != 0) {
    st->pv.outcome = CLI_RUN_INCOMPLETE;
    return cli_provenance_write(cmd, &st->pv, out_dir);
  }
  return 0;
}

int cli_study_finish(const char *cmd, cli_study *st, const gs_params *p, gs_status status,
                     int with_report)
{
  gs_error err;
  gs_error_clear(&err);
  const char *stage = st->stage.dir;
  st->pv.outcome = status == GS_OK ? CLI_RUN_COMPLETED : CLI_RUN_INCOMPLETE;
  /* the provenance before the report, which shows it */
  if (study_write_config(p, stage, &err) != GS_OK) return cli_report(cmd, &err);
  if (cli_provenance_write(cmd, &st->pv, stage)) return 1;
  if (with_report && report_write(stage, &err) != GS_OK) return cli_report(cmd, &err);
  if (status != GS_OK && cli_folder_complete(st->stage.out)) {
    st->kept = 1; /* the stage goes in cli_study_destroy, after --json read it */
    return 0;
  }
  if (cli_stage_commit(&st->stage, &err) != GS_OK) return cli_report(cmd, &err);
  return 0;
}

void cli_study_wrote(const char *cmd, const cli_study *st, const char *files)
{
  if (st->stage.committed) {
    fprintf(stdout, "wrote %s/%s\n", st->stage.out, files);
    return;
  }
  fprintf(stderr,
          "gesopt %s: %s holds a completed %s run: its files were left as they were (this "
          "run's points are in its store)\n",
          cmd, st->stage.out, cmd);
}

int cli_study_interrupted(const char *cmd, gs_status status, const char *out_dir, int argc,
                          char **argv, int rc)
{
  if (status != GS_EINTR) return rc;
  /* SIGINT / SIGTERM: the answered points are in the store, the outputs
   * hold them; re-running the same command resumes */
  cli_print_resume(cmd, out_dir, argc, argv);
  return 1;
}

void cli_study_destroy(cli_study *st)
{
  if (!st) return;
  cli_stage_discard(&st->stage);
  run_lock_release(st->lock);
  st->lock = NULL;
  if (!st->mpi_root) return;
  par_mpi_stop_workers();
  par_mpi_finalize();
  st->mpi_root = 0;
}
