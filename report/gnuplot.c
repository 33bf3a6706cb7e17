/*
 * gnuplot.c - the figure pipeline of the report (report.h: Figures):
 * NAME.dat and NAME.gp written atomically in the figures folder, gnuplot
 * run there (posix_spawn, output to NAME.log), NAME.svg inlined.
 */
#include "report/report_impl.h"
#include "base/alloc.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

static int find_on_path(const char *prog, char *out, size_t size)
{
  if (strchr(prog, '/')) {
    snprintf(out, size, "%s", prog);
    return access(prog, X_OK) == 0;
  }
  const char *path = getenv("PATH");
  if (!path) path = "/usr/bin:/bin";
  while (*path) {
    const char *c = strchr(path, ':');
    size_t len = c ? (size_t)(c - path) : strlen(path);
    if (len > 0 && len < size - 2) {
      snprintf(out, size, "%.*s/%s", (int)len, path, prog);
      if (access(out, X_OK) == 0) return 1;
    }
    if (!c) break;
    path = c + 1;
  }
  return 0;
}

void rp_gnuplot_init(rp_ctx *c)
{
  const char *env = getenv("GESOPT_GNUPLOT");
  c->gnuplot = 0;
  if (env && strcmp(env, "none") == 0) {
    snprintf(c->gnuplot_note, sizeof c->gnuplot_note,
             "figures are turned off (GESOPT_GNUPLOT=none)");
    return;
  }
  const char *prog = env && *env ? env : "gnuplot";
  if (!find_on_path(prog, c->gnuplot_prog, sizeof c->gnuplot_prog)) {
    snprintf(c->gnuplot_note, sizeof c->gnuplot_note,
             "gnuplot was not found (%.400s): install gnuplot and run `gesopt report` again", prog);
    return;
  }
  c->gnuplot = 1;
}

/* Figure data and scripts are written atomically (src/io/fileio.h) like every
 * output: fig_open starts one, fig_close commits it (a failed write leaves
 * the earlier file whole and counts as a failed figure). */
FILE *rp_fig_open(rp_ctx *c, const char *name, const char *ext)
{
  char path[RP_PATH];
  rp_pj(path, sizeof path, "%s/%s.%s", c->figdir, name, ext);
  for (size_t i = 0; i < sizeof c->fig_a / sizeof c->fig_a[0]; i++) {
    if (c->fig_a[i]) continue;
    gs_error e;
    gs_error_clear(&e);
    c->fig_a[i] = fileio_open(path, &e);
    if (!c->fig_a[i] && e.code == GS_ENOMEM) c->oom = 1;
    return c->fig_a[i] ? fileio_file(c->fig_a[i]) : NULL;
  }
  return NULL;
}

/* Commit the figure file f; 0 ok, -1 when it could not be written. */
int rp_fig_close(rp_ctx *c, FILE *f)
{
  for (size_t i = 0; i < sizeof c->fig_a / sizeof c->fig_a[0]; i++) {
    if (!c->fig_a[i] || fileio_file(c->fig_a[i]) != f) continue;
    gs_error e;
    gs_error_clear(&e);
    gs_status st = fileio_commit(c->fig_a[i], &e);
    if (st == GS_ENOMEM) c->oom = 1;
    c->fig_a[i] = NULL;
    return st == GS_OK ? 0 : -1;
  }
  return -1;
}

/* Script preamble; the body follows; fig_finish closes the script, runs
 * gnuplot and inlines the SVG. */
FILE *rp_fig_script(rp_ctx *c, const char *name, int width, int height)
{
  FILE *g = rp_fig_open(c, name, "gp");
  if (!g) return NULL;
  fprintf(g, "# %s: written by gesopt report; run `gnuplot %s.gp` in this folder\n", name, name);
  fprintf(g, "set terminal svg size %d,%d noenhanced font 'Helvetica,12' background rgb 'white'\n", width, height);
  fprintf(g, "set output '%s.svg'\nset datafile missing NaN\nset grid lc rgb '#dddddd'\n"
             "set key outside right top\n", name);
  return g;
}

static void inline_svg(FILE *h, const char *path, int *oom)
{
  char *s = rp_read_file(path, NULL, oom);
  if (!s) return;
  char *start = strstr(s, "<svg");
  if (start) fputs(start, h);
  gs_free(s);
}

void rp_fig_finish(rp_ctx *c, FILE *g, const char *name, const char *caption)
{
  fprintf(g, "set output\n"
             "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
             "  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'\n"
             "  set output '%s.png'\n  replot\n  set output\n}\n", name);
  int bad = rp_fig_close(c, g) != 0;
  char svg[RP_PATH], script[RP_PATH], log[RP_PATH];
  rp_pj(svg, sizeof svg, "%s/%s.svg", c->figdir, name);
  snprintf(script, sizeof script, "%s.gp", name);
  rp_pj(log, sizeof log, "%s/%s.log", c->figdir, name);
  remove(svg);
  int ok = 0;
  if (!bad) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    /* gnuplot changes into the figure folder itself (-e "cd '...'"), then
     * reads the script there, so every name in the script is local */
    char cd[RP_PATH + 16];
    size_t k = 0;
    k += (size_t)snprintf(cd, sizeof cd, "cd '");
    for (const char *q = c->figdir; *q && k + 4 < sizeof cd; q++) {
      if (*q == '\'') cd[k++] = '\'';
      cd[k++] = *q;
    }
    cd[k++] = '\'';
    cd[k] = '\0';
    char opt_e[] = "-e";
    char *argv[] = {c->gnuplot_prog, opt_e, cd, script, NULL};
    pid_t pid;
    if (posix_spawn(&pid, c->gnuplot_prog, &fa, NULL, argv, environ) == 0) {
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    }
    posix_spawn_file_actions_destroy(&fa);
  }
  FILE *h = c->h;
  fputs("<figure>\n", h);
  if (ok && access(svg, R_OK) == 0) {
    inline_svg(h, svg, &c->oom);
    c->nfig++;
  } else {
    fprintf(h, "<p class=\"warn\">figure %s could not be drawn: see figures/%s.log</p>\n", name, name);
    c->nfig_failed++;
  }
  fputs("<figcaption>", h);
  rp_esc(h, caption);
  fprintf(h, " <span class=\"files\">(figures/%s.svg, .gp, .dat)</span></figcaption>\n</figure>\n", name);
}

void rp_no_figures_note(rp_ctx *c, const char *what)
{
  fputs("<p class=\"warn\">No figure (", c->h);
  rp_esc(c->h, what);
  fputs("): ", c->h);
  rp_esc(c->h, c->gnuplot_note);
  fputs(".</p>\n", c->h);
}

/* gnuplot string literal (single quotes doubled). */
void rp_gq(FILE *g, const char *s)
{
  fputc('\'', g);
  for (; *s; s++) {
    if (*s == '\'') fputc('\'', g);
    fputc(*s, g);
  }
  fputc('\'', g);
}

void rp_bar_chart(rp_ctx *c, const char *name, const char *caption, int n, char labels[][48],
                      const double *a, const double *b, const char *ta, const char *tb,
                      const char *ylabel)
{
  if (!c->gnuplot) {
    rp_no_figures_note(c, caption);
    return;
  }
  FILE *d = rp_fig_open(c, name, "dat");
  if (!d) return;
  fprintf(d, "# point %s %s\n", ta, tb ? tb : "");
  for (int i = 0; i < n; i++) fprintf(d, "\"%s\" %.10g %.10g\n", labels[i], a[i], b ? b[i] : 0.0);
  rp_fig_close(c, d);
  FILE *g = rp_fig_script(c, name, 760, 400);
  if (!g) return;
  /* the axis starts below the lowest bar (not at it, which hides it): at 0
   * for non-negative quantities, 3 dB under the lowest level rounded to 5 dB
   * for levels (which start at no natural zero) */
  double lo = INFINITY;
  for (int i = 0; i < n; i++) {
    if (isfinite(a[i])) lo = fmin(lo, a[i]);
    if (b && isfinite(b[i])) lo = fmin(lo, b[i]);
  }
  int levels = strstr(ylabel, "dB") != NULL && strstr(ylabel, "effect") == NULL;
  if (isfinite(lo)) {
    if (levels) fprintf(g, "set yrange [%.10g:*]\n", 5.0 * floor((lo - 3.0) / 5.0));
    else if (lo >= 0.0) fputs("set yrange [0:*]\n", g);
  }
  fprintf(g, "set style data histograms\nset style histogram clustered gap 1\n"
             "set style fill solid 0.8 border -1\nset boxwidth 0.9\nset xtics rotate by -30\n"
             "set ylabel ");
  rp_gq(g, ylabel);
  fprintf(g, "\nplot '%s.dat' using 2:xtic(1) title ", name);
  rp_gq(g, ta);
  fputs(" lc rgb '#9aa7b5'", g);
  if (b) {
    fputs(", '' using 3 title ", g);
    rp_gq(g, tb);
    fputs(" lc rgb '#2a6fb0'", g);
  }
  fputc('\n', g);
  rp_fig_finish(c, g, name, caption);
}
