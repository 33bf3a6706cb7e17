/*
 * report.c - the offline HTML design report of a run folder (see report.h
 * for the sections, the figure pipeline and the store hash).
 *
 * Geometry of the GES drawing (shared/MODEL.md section 9): the band between
 * the sleeve radius r1 = D_i/2 + t_s and the body radius r4 = r1 + 2 H' + H
 * holds the inner groove (r1 .. r1 + H'), the beams (mean radius R = r1 + H'
 * + H/2, thickness H) and the outer groove; beam p spans eps_p .. eps_p +
 * phi, phi = 2 pi / n - alpha, eps_p = eps_1 + 2 pi p / n; its end B (at
 * eps_p) is joined to the sleeve, its end A (at eps_p + phi) to the body,
 * each joint drawn over 0.4 alpha of the transition zone.  Azimuth from +Y
 * (drawn up) towards +Z (drawn right).
 *
 * Slice loads (MODEL.md section 4): slice k = 0..N_s-1 of the roller's
 * effective length l at x_k = -l/2 + (k + 1/2) l/N_s (x < 0 first); mean
 * q_mean = sum q_k / N_s; edge-to-mean ratio max(q_0, q_{N_s-1}) / q_mean
 * (NaN for an unloaded roller).
 */
#include "report/report.h"
#include "base/alloc.h"
#include "report/summary.h"
#include "base/units.h"
#include "base/util.h"

#include "io/config.h"
#include "optim/constraints.h"
#include "io/fileio.h"
#include "physics/geometry.h"
#include "physics/ges.h"
#include "physics/params.h"
#include "solve/qs.h"

#include <jansson.h>
#include <sqlite3.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

#define RP_MAX_TABLE_ROWS 400   /* rows of a CSV shown in the HTML          */
#define RP_MAX_CURVES 24        /* curves of one sweep figure               */
#define RP_PATH 4096

/* snprintf for paths: truncation is possible only for absurdly long folder
 * names and then gives a path that does not exist (reported as missing). */
static void pj(char *out, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void pj(char *out, size_t size, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(out, size, fmt, ap);
  va_end(ap);
}

/* ------------------------------------------------------------------------ */
/* Small CSV reader                                                          */
/* ------------------------------------------------------------------------ */

typedef struct csv_table {
  int ncols;
  int nrows;          /* data rows (the header is not counted)             */
  char **cell;        /* (nrows + 1) x ncols, row 0 = header               */
} csv_table;

static void csv_free(csv_table *t)
{
  if (!t) return;
  if (t->cell)
    for (long i = 0; i < (long)(t->nrows + 1) * t->ncols; i++) gs_free(t->cell[i]);
  gs_free(t->cell);
  gs_free(t);
}

/* The whole file, NUL-terminated (the caller gs_frees it), or NULL: *oom
 * is set to 1 when that is for want of memory, else left alone. */
static char *read_file(const char *path, size_t *len, int *oom)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 65536, n = 0;
  char *buf = gs_malloc(cap + 1);
  while (buf) {
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (n < cap) break;
    cap *= 2;
    char *nb = gs_realloc(buf, cap + 1);
    if (!nb) {
      gs_free(buf);
      buf = NULL;
    }
    buf = nb;
  }
  fclose(f);
  if (!buf) {
    *oom = 1;
    return NULL;
  }
  buf[n] = '\0';
  if (len) *len = n;
  return buf;
}

/* Split one CSV line (quotes with "" escapes) into fields; count. */
static int csv_split(const char *line, char **out, int max)
{
  int n = 0;
  const char *s = line;
  while (1) {
    char field[1024];
    size_t k = 0;
    if (*s == '"') {
      s++;
      while (*s) {
        if (*s == '"' && s[1] == '"') {
          if (k + 1 < sizeof field) field[k++] = '"';
          s += 2;
        } else if (*s == '"') {
          s++;
          break;
        } else {
          if (k + 1 < sizeof field) field[k++] = *s;
          s++;
        }
      }
      while (*s && *s != ',') s++;
    } else {
      while (*s && *s != ',') {
        if (k + 1 < sizeof field) field[k++] = *s;
        s++;
      }
    }
    field[k] = '\0';
    if (n < max) out[n++] = fileio_strdup(field);
    if (*s != ',') break;
    s++;
  }
  return n;
}

/* The table in PATH, or NULL (missing, empty or unreadable); *oom is set
 * to 1 when it is NULL for want of memory. */
static csv_table *csv_load(const char *path, int *oom)
{
  char *buf = read_file(path, NULL, oom);
  if (!buf) return NULL;
  csv_table *t = gs_calloc(1, sizeof *t);
  long cap = 0;
  char *line = buf;
  int ok = t != NULL;
  while (ok && *line) {
    char *nl = strchr(line, '\n');
    if (nl) *nl = '\0';
    size_t L = strlen(line);
    if (L > 0 && line[L - 1] == '\r') line[L - 1] = '\0';
    if (*line) {
      char *f[256];
      int n = csv_split(line, f, 256);
      for (int i = 0; i < n; i++)
        if (!f[i]) ok = 0;
      if (!ok) {
        for (int i = 0; i < n; i++) gs_free(f[i]);
        break;
      }
      if (t->ncols == 0) t->ncols = n;
      long row = t->cell ? t->nrows + 1 : 0;
      if ((row + 1) * t->ncols > cap) {
        cap = 2 * (row + 1) * t->ncols + 64;
        char **nc = gs_realloc(t->cell, (size_t)cap * sizeof *nc);
        if (!nc) {
          for (int i = 0; i < n; i++) gs_free(f[i]);
          ok = 0;
          break;
        }
        t->cell = nc;
      }
      for (int i = 0; i < t->ncols; i++) {
        t->cell[row * t->ncols + i] = i < n ? f[i] : fileio_strdup("");
        if (!t->cell[row * t->ncols + i]) ok = 0;
      }
      for (int i = t->ncols; i < n; i++) gs_free(f[i]);
      if (row > 0) t->nrows++;
    }
    if (!nl) break;
    line = nl + 1;
  }
  gs_free(buf);
  if (!ok) *oom = 1;
  if (!ok || t->ncols == 0) {
    csv_free(t);
    return NULL;
  }
  return t;
}

static const char *csv_at(const csv_table *t, int row, int col)
{
  if (col < 0 || col >= t->ncols || row < -1 || row >= t->nrows) return "";
  const char *s = t->cell[(long)(row + 1) * t->ncols + col];
  return s ? s : "";
}

static int csv_col(const csv_table *t, const char *name)
{
  for (int i = 0; i < t->ncols; i++)
    if (strcmp(csv_at(t, -1, i), name) == 0) return i;
  return -1;
}

static double csv_val(const csv_table *t, int row, int col)
{
  const char *s = csv_at(t, row, col);
  if (!*s) return (double)NAN;
  char *end = NULL;
  double v = strtod(s, &end);
  return end != s && *end == '\0' ? v : (double)NAN;
}

/* ------------------------------------------------------------------------ */
/* Report context, HTML helpers                                             */
/* ------------------------------------------------------------------------ */

typedef struct rp_ctx {
  const char *dir;
  char figdir[RP_PATH];
  FILE *h;                 /* report.html being written                     */
  int gnuplot;             /* 1: figures are drawn                          */
  char gnuplot_prog[RP_PATH];
  char gnuplot_note[512];  /* why there are no figures                       */
  int nfig;                /* figures drawn                                  */
  int nfig_failed;
  int have_params;
  gs_params p;             /* config.json (+ best.json design)              */
  char config_note[1024];
  char *config_text;       /* the config JSON as read (owned), or NULL      */
  char config_source[64];  /* "config.json" or "store.sqlite (runs table)"  */
  fileio_atomic *fig_a[4];    /* figure files being written (atomic)           */
  int oom;                 /* 1: an allocation failed: the report is refused */
} rp_ctx;

static void esc(FILE *h, const char *s)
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

static void num_cell(FILE *h, double v, const char *fmt)
{
  fputs("<td class=\"n\">", h);
  if (isfinite(v)) fprintf(h, fmt, v);
  else fputs("&ndash;", h);
  fputs("</td>", h);
}

static void kv_row(FILE *h, const char *k, const char *unit, double v, const char *fmt)
{
  fputs("<tr><th>", h);
  esc(h, k);
  fputs("</th>", h);
  num_cell(h, v, fmt);
  fputs("<td>", h);
  esc(h, unit);
  fputs("</td></tr>\n", h);
}

static int file_exists(const char *dir, const char *name)
{
  char path[RP_PATH];
  pj(path, sizeof path, "%s/%s", dir, name);
  struct stat sb;
  return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

static csv_table *load_in(rp_ctx *c, const char *dir, const char *name)
{
  char path[RP_PATH];
  pj(path, sizeof path, "%s/%s", dir, name);
  return csv_load(path, &c->oom);
}

static json_t *json_in(const char *dir, const char *name)
{
  char path[RP_PATH];
  pj(path, sizeof path, "%s/%s", dir, name);
  return json_load_file(path, 0, NULL);
}

static double jget(const json_t *o, const char *key)
{
  const json_t *v = json_object_get(o, key);
  return json_is_number(v) ? json_number_value(v) : (double)NAN;
}

/* A CSV as an HTML table (at most RP_MAX_TABLE_ROWS rows). */
static void csv_html(FILE *h, const csv_table *t, const char *name)
{
  fputs("<div class=\"scroll\"><table class=\"data\">\n<tr>", h);
  for (int c = 0; c < t->ncols; c++) {
    fputs("<th>", h);
    esc(h, csv_at(t, -1, c));
    fputs("</th>", h);
  }
  fputs("</tr>\n", h);
  int n = t->nrows < RP_MAX_TABLE_ROWS ? t->nrows : RP_MAX_TABLE_ROWS;
  for (int r = 0; r < n; r++) {
    fputs("<tr>", h);
    for (int c = 0; c < t->ncols; c++) {
      double v = csv_val(t, r, c);
      fputs(isfinite(v) ? "<td class=\"n\">" : "<td>", h);
      esc(h, csv_at(t, r, c));
      fputs("</td>", h);
    }
    fputs("</tr>\n", h);
  }
  fputs("</table></div>\n", h);
  if (t->nrows > n) {
    fprintf(h, "<p class=\"note\">%d more rows in ", t->nrows - n);
    esc(h, name);
    fputs(".</p>\n", h);
  }
}

/* ------------------------------------------------------------------------ */
/* gnuplot                                                                  */
/* ------------------------------------------------------------------------ */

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

static void gnuplot_init(rp_ctx *c)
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
static FILE *fig_open(rp_ctx *c, const char *name, const char *ext)
{
  char path[RP_PATH];
  pj(path, sizeof path, "%s/%s.%s", c->figdir, name, ext);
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
static int fig_close(rp_ctx *c, FILE *f)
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
static FILE *fig_script(rp_ctx *c, const char *name, int width, int height)
{
  FILE *g = fig_open(c, name, "gp");
  if (!g) return NULL;
  fprintf(g, "# %s: written by gesopt report; run `gnuplot %s.gp` in this folder\n", name, name);
  fprintf(g, "set terminal svg size %d,%d noenhanced font 'Helvetica,12' background rgb 'white'\n", width, height);
  fprintf(g, "set output '%s.svg'\nset datafile missing NaN\nset grid lc rgb '#dddddd'\n"
             "set key outside right top\n", name);
  return g;
}

static void inline_svg(FILE *h, const char *path, int *oom)
{
  char *s = read_file(path, NULL, oom);
  if (!s) return;
  char *start = strstr(s, "<svg");
  if (start) fputs(start, h);
  gs_free(s);
}

static void fig_finish(rp_ctx *c, FILE *g, const char *name, const char *caption)
{
  fprintf(g, "set output\n"
             "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
             "  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'\n"
             "  set output '%s.png'\n  replot\n  set output\n}\n", name);
  int bad = fig_close(c, g) != 0;
  char svg[RP_PATH], script[RP_PATH], log[RP_PATH];
  pj(svg, sizeof svg, "%s/%s.svg", c->figdir, name);
  snprintf(script, sizeof script, "%s.gp", name);
  pj(log, sizeof log, "%s/%s.log", c->figdir, name);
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
  esc(h, caption);
  fprintf(h, " <span class=\"files\">(figures/%s.svg, .gp, .dat)</span></figcaption>\n</figure>\n", name);
}

static void no_figures_note(rp_ctx *c, const char *what)
{
  fputs("<p class=\"warn\">No figure (", c->h);
  esc(c->h, what);
  fputs("): ", c->h);
  esc(c->h, c->gnuplot_note);
  fputs(".</p>\n", c->h);
}

/* gnuplot string literal (single quotes doubled). */
static void gq(FILE *g, const char *s)
{
  fputc('\'', g);
  for (; *s; s++) {
    if (*s == '\'') fputc('\'', g);
    fputc(*s, g);
  }
  fputc('\'', g);
}

/* ------------------------------------------------------------------------ */
/* Design section                                                           */
/* ------------------------------------------------------------------------ */

static void pt(FILE *h, double r, double th)
{
  fprintf(h, "%.3f,%.3f", r * sin(th), -r * cos(th));
}

/* Annular sector r_in..r_out, azimuth t0..t1 (t1 > t0). */
static void sector(FILE *h, double ri, double ro, double t0, double t1, const char *fill)
{
  int large = t1 - t0 > GS_PI;
  fputs("<path d=\"M", h);
  pt(h, ro, t0);
  fprintf(h, " A%.3f,%.3f 0 %d 1 ", ro, ro, large);
  pt(h, ro, t1);
  fputs(" L", h);
  pt(h, ri, t1);
  fprintf(h, " A%.3f,%.3f 0 %d 0 ", ri, ri, large);
  pt(h, ri, t0);
  fprintf(h, " Z\" fill=\"%s\" stroke=\"none\"/>\n", fill);
}

static void svg_cross_section(FILE *h, const gs_params *p)
{
  const ges_params *g = &p->ges;
  int n = g->arc_count;
  double phi = 2.0 * GS_PI / n - g->transition_angle;
  /* drawing radii: outer ring 45..60, sleeve 60..R1, groove band R1..R4
   * (exaggerated), body R4..100 */
  const double Rr = 45.0, R0 = 60.0, R1 = g->sleeve_thickness > 0.0 ? 63.0 : 60.0, R4 = 88.0;
  double band = 2.0 * g->groove_gap + g->beam_thickness;
  double s = (R4 - R1) / band;
  double R2 = R1 + s * g->groove_gap, R3 = R2 + s * g->beam_thickness;
  const char *metal = "#8c9bab", *ring = "#c5d3e2";
  fputs("<figure>\n<svg class=\"xs\" viewBox=\"-110 -110 220 220\" width=\"420\" height=\"420\" "
        "role=\"img\">\n<title>GES cross-section</title>\n", h);
  /* painter's order: body disc, groove band (white), sleeve, outer ring,
   * bore; then the beams and their joints on top */
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"100\" fill=\"%s\"/>\n", metal);
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"#ffffff\"/>\n", R4);
  if (R1 > R0) fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"%s\"/>\n", R1, metal);
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"%s\"/>\n", R0, ring);
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"#ffffff\"/>\n", Rr);
  if (n >= 1 && n <= GS_MAX_ARCS && phi > 0.0) {
    double jw = 0.4 * g->transition_angle;
    for (int q = 0; q < n; q++) {
      double e = g->first_azimuth + 2.0 * GS_PI * q / n;
      sector(h, R2, R3, e, e + phi, metal);                 /* beam           */
      sector(h, R1, R3, e - jw, e, metal);                  /* B: to sleeve   */
      sector(h, R2, R4, e + phi, e + phi + jw, metal);      /* A: to body     */
    }
  }
  fprintf(h, "<text x=\"0\" y=\"-%.1f\" font-size=\"7\" text-anchor=\"middle\">+Y</text>\n", 103.0);
  fputs("<text x=\"0\" y=\"3\" font-size=\"7\" text-anchor=\"middle\">outer ring bore</text>\n", h);
  fputs("</svg>\n<figcaption>GES cross-section (drawn here): outer ring (light), sleeve and body "
        "(dark), ", h);
  fprintf(h, "%d beams with their joints to the sleeve (end B) and the body (end A); grooves white. "
             "The groove band is drawn %.0f times its radial scale.</figcaption>\n</figure>\n",
          n, s / (100.0 / (0.5 * g->outside_diameter)));
}

static void section_design(rp_ctx *c, json_t *best)
{
  FILE *h = c->h;
  fputs("<section id=\"design\">\n<h2>Design</h2>\n", h);
  if (!c->have_params) {
    fputs("<p class=\"note\">", h);
    esc(h, c->config_note);
    fputs("</p>\n</section>\n", h);
    return;
  }
  gs_params *p = &c->p;
  const ges_params *g = &p->ges;
  if (best) fputs("<p>Design from best.json (the optimiser's best), other settings from config.json.</p>\n", h);
  double R = geometry_beam_radius(g);
  double phi = 2.0 * GS_PI / g->arc_count - g->transition_angle;
  fputs("<div class=\"row\"><div>\n<table class=\"kv\">\n", h);
  kv_row(h, "arc count n", "-", (double)g->arc_count, "%.0f");
  kv_row(h, "beam thickness H", "mm", g->beam_thickness * 1e3, "%.4f");
  kv_row(h, "groove gap H'", "mm", g->groove_gap * 1e3, "%.4f");
  kv_row(h, "transition angle alpha", "deg", g->transition_angle * GS_DEG_PER_RAD, "%.4f");
  kv_row(h, "beam mean radius R", "mm", R * 1e3, "%.4f");
  kv_row(h, "free span phi = 2 pi/n - alpha", "deg", phi * GS_DEG_PER_RAD, "%.4f");
  kv_row(h, "GES bore D_i", "mm", g->bore * 1e3, "%.3f");
  kv_row(h, "GES outside diameter D_o", "mm", g->outside_diameter * 1e3, "%.3f");
  kv_row(h, "width b", "mm", g->width * 1e3, "%.3f");
  kv_row(h, "sleeve thickness t_s", "mm", g->sleeve_thickness * 1e3, "%.3f");
  fputs("</table>\n", h);

  /* static response and constraints at the largest envelope load: the
   * optimiser's own check (con_evaluate, opt_static_ges), so the numbers
   * are those of stiffness and best.json (docs/model.md, "Beam stress and
   * static deflection") */
  double fmax = p->operating.radial_load;
  for (int i = 0; i < p->envelope.count; i++)
    if (p->envelope.point[i].radial_load > fmax) fmax = p->envelope.point[i].radial_load;
  gs_error e;
  gs_error_clear(&e);
  ges_beam beam;
  con_values cv;
  gs_status cst = ges_beam_init(g, &beam, &e);
  if (cst == GS_OK) cst = con_evaluate(p, fmax, opt_static_ges, NULL, &cv, &e);
  if (cst == GS_ENOMEM) c->oom = 1;
  if (cst == GS_OK && cv.static_done) {
    const opt_static *st = &cv.st;
    fprintf(h, "<h3>Support at the largest envelope load (%.0f N)</h3>\n<table class=\"kv\">\n"
               "<tr><th>quantity</th><th>value</th><th>unit</th></tr>\n", fmax);
    kv_row(h, "radial stiffness k", "N/m", st->k_radial, "%.4g");
    kv_row(h, "beam chord stiffness", "N/m", beam.k_chord, "%.4g");
    kv_row(h, "beam bisector stiffness", "N/m", beam.k_bisector, "%.4g");
    kv_row(h, "deflection, rigid ring", "um", st->deflection_rigid_ring * 1e6, "%.3f");
    kv_row(h, "groove closing, flexible ring", "um", st->closing_flexible_ring * 1e6, "%.3f");
    kv_row(h, "static deflection (checked)", "um", st->deflection * 1e6, "%.3f");
    kv_row(h, "beam stress, rigid ring", "MPa", st->stress_rigid_ring * 1e-6, "%.2f");
    kv_row(h, "beam stress, flexible ring", "MPa", st->stress_flexible_ring * 1e-6, "%.2f");
    kv_row(h, "beam stress (checked)", "MPa", st->stress_max * 1e-6, "%.2f");
    kv_row(h, "design stress (x dynamic factor)", "MPa", st->stress_max * p->design.dynamic_factor * 1e-6, "%.2f");
    kv_row(h, "allowable / safety factor", "MPa", g->allowable_stress / p->design.safety_factor * 1e-6, "%.2f");
    fputs("</table>\n", h);
    fputs("<h3>Constraints (g &le; 0; margin = &minus;g)</h3>\n<table class=\"data\">\n"
          "<tr><th>constraint</th><th>g (&ndash;)</th><th>margin (&ndash;)</th><th>holds</th></tr>\n", h);
    for (int i = 0; i < CON_COUNT; i++) {
      if (!cv.set[i]) continue;
      fputs("<tr><td>", h);
      esc(h, con_name(i));
      fputs("</td>", h);
      num_cell(h, cv.g[i], "%.4f");
      num_cell(h, -cv.g[i], "%.4f");
      fprintf(h, "<td>%s</td></tr>\n", cv.g[i] <= 0.0 ? "pass" : "<b>FAIL</b>");
    }
    fprintf(h, "</table>\n<p>Design %s.</p>\n", cv.feasible ? "feasible" : "<b>infeasible</b>");
  } else {
    fputs("<p class=\"warn\">static GES calculation failed: ", h);
    esc(h, e.msg);
    fputs("</p>\n", h);
  }
  fputs("</div><div>\n", h);
  svg_cross_section(h, p);
  fputs("</div></div>\n</section>\n", h);
}

/* ------------------------------------------------------------------------ */
/* Optimisation                                                             */
/* ------------------------------------------------------------------------ */

static void bar_chart(rp_ctx *c, const char *name, const char *caption, int n, char labels[][48],
                      const double *a, const double *b, const char *ta, const char *tb,
                      const char *ylabel)
{
  if (!c->gnuplot) {
    no_figures_note(c, caption);
    return;
  }
  FILE *d = fig_open(c, name, "dat");
  if (!d) return;
  fprintf(d, "# point %s %s\n", ta, tb ? tb : "");
  for (int i = 0; i < n; i++) fprintf(d, "\"%s\" %.10g %.10g\n", labels[i], a[i], b ? b[i] : 0.0);
  fig_close(c, d);
  FILE *g = fig_script(c, name, 760, 400);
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
  gq(g, ylabel);
  fprintf(g, "\nplot '%s.dat' using 2:xtic(1) title ", name);
  gq(g, ta);
  fputs(" lc rgb '#9aa7b5'", g);
  if (b) {
    fputs(", '' using 3 title ", g);
    gq(g, tb);
    fputs(" lc rgb '#2a6fb0'", g);
  }
  fputc('\n', g);
  fig_finish(c, g, name, caption);
}

static void section_optimise(rp_ctx *c, json_t *best)
{
  FILE *h = c->h;
  csv_table *hist = load_in(c, c->dir, "history.csv");
  if (!best && !hist) return;
  fputs("<section id=\"optimisation\">\n<h2>Optimisation</h2>\n", h);
  if (best) {
    fputs("<table class=\"kv\">\n", h);
    kv_row(h, "objective", "dB", jget(best, "objective_dB"), "%.4f");
    kv_row(h, "designs evaluated", "", jget(best, "evaluations"), "%.0f");
    kv_row(h, "simulations run", "", jget(best, "simulations_run"), "%.0f");
    kv_row(h, "served from the store", "", jget(best, "served_from_store"), "%.0f");
    const char *strs[] = {"objective", "algorithm", "strategy", "status", "stop_reason"};
    for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++) {
      const json_t *v = json_object_get(best, strs[i]);
      if (!json_is_string(v)) continue;
      fputs("<tr><th>", h);
      esc(h, strs[i]);
      fputs("</th><td colspan=\"2\">", h);
      esc(h, json_string_value(v));
      fputs("</td></tr>\n", h);
    }
    /* the staged strategy's verdict (optim/stage.h, optim/verdict.h) */
    const char *vrows[][3] = {{"verdict", "words", "against the rigid support"},
                              {"verdict", "against_seed", "against the seed's design"},
                              {"seed_reference", "words", "seed's design (n 24, H 0.4, H' 1.2, alpha 2.5)"},
                              {"coverage", NULL, "explored"}};
    for (size_t i = 0; i < sizeof vrows / sizeof vrows[0]; i++) {
      const json_t *v = json_object_get(best, vrows[i][0]);
      if (vrows[i][1]) v = json_object_get(v, vrows[i][1]);
      if (!json_is_string(v)) continue;
      fputs("<tr><th>", h);
      esc(h, vrows[i][2]);
      fputs("</th><td colspan=\"2\">", h);
      esc(h, json_string_value(v));
      fputs("</td></tr>\n", h);
    }
    fputs("</table>\n", h);
    const json_t *pts = json_object_get(best, "points");
    size_t np = json_array_size(pts);
    if (np > 0 && np <= GS_MAX_ENVELOPE) {
      char (*lab)[48] = gs_calloc(np, sizeof *lab);
      double *lg = gs_calloc(np, sizeof *lg), *lr = gs_calloc(np, sizeof *lr);
      if (!lab || !lg || !lr) c->oom = 1;
      if (lab && lg && lr) {
        fputs("<h3>Level per envelope point</h3>\n<table class=\"data\"><tr><th>load (N)</th>"
              "<th>speed (rpm)</th><th>weight</th><th>GES (dB)</th><th>rigid (dB)</th>"
              "<th>reduction (dB)</th></tr>\n", h);
        for (size_t i = 0; i < np; i++) {
          const json_t *q = json_array_get(pts, i);
          double L = jget(q, "radial_load_N"), S = jget(q, "speed_rpm");
          lg[i] = jget(q, "level_dB");
          lr[i] = jget(q, "rigid_level_dB");
          snprintf(lab[i], sizeof lab[i], "%.0f N %.0f rpm", L, S);
          fputs("<tr>", h);
          num_cell(h, L, "%.0f");
          num_cell(h, S, "%.0f");
          num_cell(h, jget(q, "weight"), "%.3g");
          num_cell(h, lg[i], "%.3f");
          num_cell(h, lr[i], "%.3f");
          num_cell(h, lr[i] - lg[i], "%.3f");
          fputs("</tr>\n", h);
        }
        fputs("</table>\n", h);
        bar_chart(c, "points", "Level per envelope point: rigid support against the GES", (int)np,
                  lab, lr, lg, "rigid", "GES", "level (dB re 9.81e-3 m/s^2)");
      }
      gs_free(lab);
      gs_free(lg);
      gs_free(lr);
    }
  }
  if (hist) {
    int ci = csv_col(hist, "index"), co = csv_col(hist, "objective_dB"), cf = csv_col(hist, "feasible");
    fprintf(h, "<h3>Convergence</h3>\n<p>%d designs in history.csv.</p>\n", hist->nrows);
    if (ci >= 0 && co >= 0 && c->gnuplot) {
      FILE *d = fig_open(c, "history", "dat");
      int shown = 0, left = 0;
      if (d) {
        double bestv = (double)INFINITY;
        fputs("# index objective_dB best_so_far_dB\n", d);
        for (int r = 0; r < hist->nrows; r++) {
          double v = csv_val(hist, r, co);
          int feas = cf < 0 || csv_val(hist, r, cf) != 0.0;
          if (!isfinite(v) || !feas) {
            left++;
            continue;
          }
          if (v < bestv) bestv = v;
          fprintf(d, "%.10g %.10g %.10g\n", csv_val(hist, r, ci), v, bestv);
          shown++;
        }
        fig_close(c, d);
      }
      if (left) fprintf(h, "<p class=\"note\">%d infeasible or failed designs (penalised) are not plotted.</p>\n", left);
      FILE *g = shown > 0 ? fig_script(c, "history", 760, 400) : NULL;
      if (g) {
        fputs("set xlabel 'evaluation'\nset ylabel 'objective (dB)'\n"
              "plot 'history.dat' using 1:2 with points pt 7 ps 0.6 lc rgb '#9aa7b5' title 'design', "
              "'' using 1:3 with steps lw 2 lc rgb '#2a6fb0' title 'best so far'\n", g);
        fig_finish(c, g, "history", "Objective against evaluation, with the best so far");
      }
    } else if (!c->gnuplot) {
      no_figures_note(c, "convergence history");
    }
    csv_html(h, hist, "history.csv");
    csv_free(hist);
  }
  fputs("</section>\n", h);
}

/* ------------------------------------------------------------------------ */
/* Sweep                                                                    */
/* ------------------------------------------------------------------------ */

static void section_sweep(rp_ctx *c)
{
  csv_table *t = load_in(c, c->dir, "sweep.csv");
  if (!t) return;
  FILE *h = c->h;
  fputs("<section id=\"sweep\">\n<h2>Parameter sweep</h2>\n", h);
  int cs = csv_col(t, "support"), cl = csv_col(t, "level_dB"), cv = csv_col(t, "valid"),
      cst = csv_col(t, "steady");
  int naxes = cs - 1; /* columns 1..cs-1 are the varied keys */
  int valid = 0, steady = 0;
  for (int r = 0; r < t->nrows; r++) {
    valid += csv_val(t, r, cv) != 0.0;
    steady += csv_val(t, r, cst) != 0.0;
  }
  fprintf(h, "<p>%d rows (grid points x supports), %d valid, %d steady. Varied: ", t->nrows, valid, steady);
  for (int a = 0; a < naxes; a++) {
    fputs(a ? ", <code>" : "<code>", h);
    esc(h, csv_at(t, -1, 1 + a));
    fputs("</code>", h);
  }
  fputs(".</p>\n", h);
  if (naxes >= 1 && cl >= 0 && cs >= 0) {
    if (!c->gnuplot) {
      no_figures_note(c, "sweep");
    } else {
      /* curves: distinct (support, other axes) combinations, in order met */
      int xcol = naxes; /* last axis */
      char keys[RP_MAX_CURVES][256];
      int ncurve = 0, too_many = 0, numeric = 1;
      for (int r = 0; r < t->nrows; r++)
        if (!isfinite(csv_val(t, r, xcol))) numeric = 0;
      int *curve = gs_malloc((size_t)(t->nrows > 0 ? t->nrows : 1) * sizeof *curve);
      if (!curve) c->oom = 1;
      for (int r = 0; curve && r < t->nrows; r++) {
        char k[256];
        int len = snprintf(k, sizeof k, "%s", csv_at(t, r, cs));
        for (int a = 1; a < naxes && len < (int)sizeof k; a++)
          len += snprintf(k + len, sizeof k - (size_t)len, ", %s=%s", csv_at(t, -1, a), csv_at(t, r, a));
        int f = -1;
        for (int i = 0; i < ncurve; i++)
          if (strcmp(keys[i], k) == 0) f = i;
        if (f < 0) {
          if (ncurve == RP_MAX_CURVES) {
            too_many = 1;
            curve[r] = -1;
            continue;
          }
          snprintf(keys[ncurve], sizeof keys[ncurve], "%s", k);
          f = ncurve++;
        }
        curve[r] = f;
      }
      /* rigid curves that repeat the first rigid curve (the other keys are
       * design variables, which the rigid support ignores) are merged */
      int first_rigid = -1;
      for (int i = 0; curve && i < ncurve; i++) {
        if (strncmp(keys[i], "rigid", 5) != 0) continue;
        if (first_rigid < 0) {
          first_rigid = i;
          continue;
        }
        int same = 1, ra = 0, rb = 0;
        while (same) {
          while (ra < t->nrows && curve[ra] != first_rigid) ra++;
          while (rb < t->nrows && curve[rb] != i) rb++;
          if (ra >= t->nrows || rb >= t->nrows) {
            same = ra >= t->nrows && rb >= t->nrows;
            break;
          }
          double ya = csv_val(t, ra, cl), yb = csv_val(t, rb, cl);
          if (!(ya == yb || (!isfinite(ya) && !isfinite(yb)))) same = 0;
          ra++;
          rb++;
        }
        if (same) {
          keys[i][0] = '\0'; /* written to the data file, not plotted */
          snprintf(keys[first_rigid], sizeof keys[first_rigid], "rigid");
        }
      }
      FILE *d = curve ? fig_open(c, "sweep", "dat") : NULL;
      if (d) {
        for (int i = 0; i < ncurve; i++) {
          fprintf(d, "# curve %d: %s\n", i, keys[i]);
          int k = 0;
          for (int r = 0; r < t->nrows; r++) {
            if (curve[r] != i) continue;
            double y = csv_val(t, r, cl);
            fprintf(d, "%.10g %.10g\n", numeric ? csv_val(t, r, xcol) : (double)k, isfinite(y) ? y : (double)NAN);
            k++;
          }
          fputs("\n\n", d);
        }
        fig_close(c, d);
        FILE *g = fig_script(c, "sweep", 800, 440);
        if (g) {
          fputs("set xlabel ", g);
          gq(g, csv_at(t, -1, xcol));
          fputs("\nset ylabel 'inner ring acceleration level (dB)'\nplot ", g);
          int np = 0;
          for (int i = 0; i < ncurve; i++) {
            if (!keys[i][0]) continue;
            fprintf(g, "%s'sweep.dat' index %d using 1:2 with linespoints pt 7 ps 0.7 %s title ",
                    np++ ? ", " : "", i, strncmp(keys[i], "rigid", 5) == 0 ? "dt 2 lw 2 lc rgb 'black'" : "dt 1");
            gq(g, keys[i]);
          }
          fputc('\n', g);
          char cap[512];
          snprintf(cap, sizeof cap, "Level against %s%s%s", csv_at(t, -1, xcol),
                   numeric ? "" : " (point order: non-numeric values)",
                   too_many ? " (only the first 24 curves)" : "");
          fig_finish(c, g, "sweep", cap);
        }
      }
      gs_free(curve);
    }
  }
  csv_html(h, t, "sweep.csv");
  csv_free(t);
  fputs("</section>\n", h);
}

/* ------------------------------------------------------------------------ */
/* Envelope                                                                 */
/* ------------------------------------------------------------------------ */

static int index_of(const double *v, int n, double x)
{
  for (int i = 0; i < n; i++)
    if (v[i] == x) return i;
  return -1;
}

/* cb_lo, cb_hi: the colour scale (NaN: the map's own), so that maps of the
 * same quantity share one */
static void heat_map(rp_ctx *c, const char *name, const char *caption, const csv_table *t, int col,
                     const double *loads, int nl, const double *speeds, int ns, const char *palette,
                     double cb_lo, double cb_hi)
{
  FILE *d = fig_open(c, name, "dat");
  if (!d) return;
  fputs("# speed_index load_index value\n", d);
  int cl = csv_col(t, "radial_load_N"), cs = csv_col(t, "speed_rpm");
  for (int r = 0; r < t->nrows; r++) {
    int il = index_of(loads, nl, csv_val(t, r, cl)), is = index_of(speeds, ns, csv_val(t, r, cs));
    double v = csv_val(t, r, col);
    fprintf(d, "%d %d %.10g\n", is, il, isfinite(v) ? v : (double)NAN);
  }
  fig_close(c, d);
  FILE *g = fig_script(c, name, 640, 440);
  if (!g) return;
  fputs("set xlabel 'inner ring speed (rpm)'\nset ylabel 'radial load (N)'\nset xtics (", g);
  for (int i = 0; i < ns; i++) fprintf(g, "%s'%.0f' %d", i ? ", " : "", speeds[i], i);
  fputs(")\nset ytics (", g);
  for (int i = 0; i < nl; i++) fprintf(g, "%s'%.0f' %d", i ? ", " : "", loads[i], i);
  fputs(")\n", g);
  if (isfinite(cb_lo) && isfinite(cb_hi) && cb_hi > cb_lo) fprintf(g, "set cbrange [%.10g:%.10g]\n", cb_lo, cb_hi);
  /* values on white boxes: readable on the darkest cells */
  fprintf(g, "set xrange [-0.5:%g]\nset yrange [-0.5:%g]\nset grid noxtics noytics\n"
             "set palette %s\nset cblabel 'dB'\nunset key\nset style fill solid 1.0 noborder\n"
             "set style textbox opaque fillcolor rgb 'white' noborder\n"
             "plot '%s.dat' using 1:2:(0.5):(0.5):3 with boxxyerror lc palette, "
             "'' using 1:2:(($3 == $3) ? sprintf('%%.1f', $3) : 'failed') with labels boxed font ',10'\n",
          ns - 0.5, nl - 0.5, palette, name);
  fig_finish(c, g, name, caption);
}

static void section_envelope(rp_ctx *c)
{
  csv_table *t = load_in(c, c->dir, "envelope.csv");
  if (!t) return;
  FILE *h = c->h;
  fputs("<section id=\"envelope\">\n<h2>Envelope map</h2>\n", h);
  int cl = csv_col(t, "radial_load_N"), cs = csv_col(t, "speed_rpm"), cr = csv_col(t, "rigid_level_dB"),
      cg = csv_col(t, "ges_level_dB"), cd = csv_col(t, "reduction_dB");
  double loads[GS_MAX_ENVELOPE], speeds[GS_MAX_ENVELOPE];
  int nl = 0, ns = 0;
  double sum = 0.0;
  int nred = 0;
  for (int r = 0; r < t->nrows && cl >= 0 && cs >= 0; r++) {
    double L = csv_val(t, r, cl), S = csv_val(t, r, cs);
    if (index_of(loads, nl, L) < 0 && nl < GS_MAX_ENVELOPE) loads[nl++] = L;
    if (index_of(speeds, ns, S) < 0 && ns < GS_MAX_ENVELOPE) speeds[ns++] = S;
    double dv = csv_val(t, r, cd);
    if (isfinite(dv)) {
      sum += dv;
      nred++;
    }
  }
  fprintf(h, "<p>%d loads x %d speeds; mean reduction L<sub>rigid</sub> &minus; L<sub>GES</sub> "
             "over the %d points where both are steady: ", nl, ns, nred);
  if (nred) fprintf(h, "%.2f dB.</p>\n", sum / nred);
  else fputs("&ndash;.</p>\n", h);
  if (cl >= 0 && cs >= 0 && cr >= 0 && cg >= 0 && cd >= 0) {
    if (!c->gnuplot) {
      no_figures_note(c, "envelope maps");
    } else {
      fputs("<div class=\"row\">\n", h);
      /* one colour scale for the two level maps */
      double lo = INFINITY, hi = -INFINITY;
      for (int r = 0; r < t->nrows; r++)
        for (int k = 0; k < 2; k++) {
          double v = csv_val(t, r, k ? cg : cr);
          if (isfinite(v)) {
            lo = fmin(lo, v);
            hi = fmax(hi, v);
          }
        }
      heat_map(c, "env_rigid", "Level on the rigid support (dB re 9.81e-3 m/s²; same colour scale as the GES map)",
               t, cr, loads, nl, speeds, ns, "rgbformulae 22,13,-31", lo, hi);
      heat_map(c, "env_ges", "Level on the GES (dB re 9.81e-3 m/s²)", t, cg, loads, nl, speeds, ns,
               "rgbformulae 22,13,-31", lo, hi);
      heat_map(c, "env_reduction", "Reduction L_rigid - L_GES (dB; positive: the GES is quieter)", t, cd,
               loads, nl, speeds, ns, "rgbformulae 7,5,15", (double)NAN, (double)NAN);
      fputs("</div>\n", h);
      if (t->nrows <= 64) {
        char (*lab)[48] = gs_calloc((size_t)t->nrows, sizeof *lab);
        double *a = gs_calloc((size_t)t->nrows, sizeof *a), *b = gs_calloc((size_t)t->nrows, sizeof *b);
        if (!lab || !a || !b) c->oom = 1;
        if (lab && a && b) {
          for (int r = 0; r < t->nrows; r++) {
            snprintf(lab[r], sizeof lab[r], "%.0f N %.0f rpm", csv_val(t, r, cl), csv_val(t, r, cs));
            a[r] = csv_val(t, r, cr);
            b[r] = csv_val(t, r, cg);
          }
          bar_chart(c, "env_bars", "Level per envelope point: rigid support against the GES", t->nrows,
                    lab, a, b, "rigid", "GES", "level (dB re 9.81e-3 m/s^2)");
        }
        gs_free(lab);
        gs_free(a);
        gs_free(b);
      }
    }
  }
  csv_html(h, t, "envelope.csv");
  csv_free(t);
  fputs("</section>\n", h);
}

/* ------------------------------------------------------------------------ */
/* Robustness                                                               */
/* ------------------------------------------------------------------------ */

static void section_robust(rp_ctx *c)
{
  csv_table *t = load_in(c, c->dir, "robust.csv");
  csv_table *st = load_in(c, c->dir, "robust_stats.csv");
  csv_table *se = load_in(c, c->dir, "sensitivity.csv");
  if (!t && !st && !se) return;
  FILE *h = c->h;
  fputs("<section id=\"robustness\">\n<h2>Robustness</h2>\n", h);
  json_t *rj = json_in(c->dir, "robust.json");
  if (c->have_params) {
    const design_params *d = &c->p.design;
    const json_t *tm = json_object_get(rj, "tolerance_meaning");
    fprintf(h, "<p>Manufacturing tolerances: H %.4g mm, H' %.4g mm, alpha %.4g deg (", d->tol_H * 1e3,
            d->tol_Hp * 1e3, d->tol_alpha * GS_DEG_PER_RAD);
    esc(h, json_is_string(tm) ? json_string_value(tm) : "distribution not recorded");
    fputs(")", h);
    if (rj) fprintf(h, "; Latin hypercube, seed %.0f", jget(rj, "seed"));
    fputs(".</p>\n", h);
  }
  json_decref(rj);
  if (t) {
    int co = csv_col(t, "objective_dB");
    int n = 0;
    double *v = gs_malloc((size_t)(t->nrows > 0 ? t->nrows : 1) * sizeof *v);
    if (!v) c->oom = 1;
    double nominal = t->nrows > 0 ? csv_val(t, 0, co) : (double)NAN;
    for (int r = 1; v && r < t->nrows; r++) {
      double x = csv_val(t, r, co);
      if (isfinite(x)) v[n++] = x;
    }
    fprintf(h, "<p>%d samples, %d with a valid objective; nominal design objective ", t->nrows - 1, n);
    if (isfinite(nominal)) fprintf(h, "%.3f dB.</p>\n", nominal);
    else fputs("&ndash;.</p>\n", h);
    if (n > 0 && c->gnuplot) {
      double lo = v[0], hi = v[0];
      for (int i = 1; i < n; i++) {
        lo = fmin(lo, v[i]);
        hi = fmax(hi, v[i]);
      }
      int nb = (int)ceil(log2((double)n)) + 1; /* Sturges */
      if (nb < 1) nb = 1;
      if (nb > 60) nb = 60;
      double w = hi > lo ? (hi - lo) / nb : 1e-3;
      int count[60] = {0};
      for (int i = 0; i < n; i++) {
        int b = (int)((v[i] - lo) / w);
        if (b >= nb) b = nb - 1;
        if (b < 0) b = 0;
        count[b]++;
      }
      FILE *d = fig_open(c, "robust_hist", "dat");
      if (d) {
        fputs("# bin_centre_dB count\n", d);
        for (int b = 0; b < nb; b++) fprintf(d, "%.10g %d\n", lo + (b + 0.5) * w, count[b]);
        fig_close(c, d);
        FILE *g = fig_script(c, "robust_hist", 700, 400);
        if (g) {
          fprintf(g, "set style fill solid 0.7 border -1\nset boxwidth %.10g\nset xlabel 'objective (dB)'\n"
                     "set ylabel 'samples'\nset yrange [0:*]\nset offsets 0, 0, graph 0.15, 0\n", w * 0.95);
          if (isfinite(nominal))
            fprintf(g, "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead front lw 2 lc rgb '#c0392b'\n"
                       "set label 'nominal' at %.10g, graph 0.95 left offset 0.5,0 front tc rgb '#c0392b'\n",
                    nominal, nominal, nominal);
          fputs("plot 'robust_hist.dat' using 1:2 with boxes lc rgb '#2a6fb0' title 'samples'\n", g);
          fig_finish(c, g, "robust_hist", "Distribution of the objective over the tolerance samples");
        }
      }
    } else if (!c->gnuplot) {
      no_figures_note(c, "objective histogram");
    }
    gs_free(v);
  }
  if (st) {
    fputs("<h3>Statistics (samples, nominal excluded)</h3>\n", h);
    csv_html(h, st, "robust_stats.csv");
  }
  if (se) {
    fputs("<h3>Sensitivity ranking</h3>\n", h);
    int cvr = csv_col(se, "variable"), ce = csv_col(se, "effect_dB"), cm = csv_col(se, "method");
    const char *method = se->nrows > 0 ? csv_at(se, 0, cm) : "";
    fprintf(h, "<p>%s</p>\n", strcmp(method, "fd") == 0
                                  ? "Central finite differences at the design: effect = |J(x+h) - J(x-h)|/2 "
                                    "in dB per step h (n 2 arcs, H 0.05 mm, H' 0.2 mm, alpha 0.5 deg)."
                                  : "Morris elementary effects over the design box: effect = mu* "
                                    "(mean |EE|) in dB per full bound width; sigma shows interaction "
                                    "and non-linearity.");
    if (c->gnuplot && se->nrows > 0 && se->nrows <= 8) {
      char lab[8][48];
      double e[8];
      for (int r = 0; r < se->nrows; r++) {
        snprintf(lab[r], sizeof lab[r], "%s", csv_at(se, r, cvr));
        e[r] = csv_val(se, r, ce);
      }
      bar_chart(c, "sensitivity", "Sensitivity of the objective to the design variables", se->nrows,
                lab, e, NULL, "effect", NULL, "effect (dB)");
    } else if (!c->gnuplot) {
      no_figures_note(c, "sensitivity");
    }
    csv_html(h, se, "sensitivity.csv");
  }
  if (t) {
    fputs("<h3>Samples</h3>\n", h);
    csv_html(h, t, "robust.csv");
  }
  csv_free(t);
  csv_free(st);
  csv_free(se);
  fputs("</section>\n", h);
}

/* ------------------------------------------------------------------------ */
/* Simulation folders                                                       */
/* ------------------------------------------------------------------------ */

static void spectrum_fig(rp_ctx *c, const char *sub, const char *label, double f_vc)
{
  char dir[RP_PATH];
  pj(dir, sizeof dir, "%s%s%s", c->dir, *sub ? "/" : "", sub);
  csv_table *t = load_in(c, dir, "spectrum.csv");
  if (!t) return;
  if (!c->gnuplot) {
    no_figures_note(c, "spectrum");
    csv_free(t);
    return;
  }
  char name[64];
  snprintf(name, sizeof name, "spectrum%s%s", *sub ? "_" : "", sub);
  FILE *d = fig_open(c, name, "dat");
  double fmax = 0.0;
  if (d) {
    fputs("# f_Hz amplitude_m_s2\n", d);
    for (int r = 0; r < t->nrows; r++) {
      double f = csv_val(t, r, 0), a = csv_val(t, r, 1);
      fprintf(d, "%.10g %.10g\n", f, a);
      if (f > fmax) fmax = f;
    }
    fig_close(c, d);
  }
  csv_free(t);
  if (!d) return;
  FILE *g = fig_script(c, name, 800, 400);
  if (!g) return;
  double xmax = isfinite(f_vc) && f_vc > 0.0 ? fmin(fmax, 6.5 * f_vc) : fmax;
  fprintf(g, "set xlabel 'frequency (Hz)'\nset ylabel 'amplitude (m/s^2)'\nset xrange [0:%.10g]\n", xmax);
  if (isfinite(f_vc) && f_vc > 0.0)
    for (int k = 1; k <= 6; k++)
      fprintf(g, "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead dt 2 lc rgb '#c0392b'\n"
                 "set label '%d f_vc' at %.10g, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'\n",
              k * f_vc, k * f_vc, k, k * f_vc);
  fprintf(g, "plot '%s.dat' using 1:2 with lines lc rgb '#2a6fb0' title ", name);
  gq(g, label);
  fputc('\n', g);
  char cap[256];
  snprintf(cap, sizeof cap, "Acceleration spectrum (%s), roller pass harmonics k f_vc marked", label);
  fig_finish(c, g, name, cap);
}

static void section_simulation(rp_ctx *c)
{
  const char *subs[3] = {"", "rigid", "ges"};
  int any = 0;
  for (int i = 0; i < 3; i++) {
    char dir[RP_PATH];
    pj(dir, sizeof dir, "%s%s%s", c->dir, *subs[i] ? "/" : "", subs[i]);
    if (file_exists(dir, "summary.json") || file_exists(dir, "spectrum.csv")) any = 1;
  }
  if (!any) return;
  FILE *h = c->h;
  fputs("<section id=\"simulation\">\n<h2>Simulation</h2>\n", h);
  for (int i = 0; i < 3; i++) {
    char dir[RP_PATH];
    pj(dir, sizeof dir, "%s%s%s", c->dir, *subs[i] ? "/" : "", subs[i]);
    json_t *s = json_in(dir, "summary.json");
    if (!s && !file_exists(dir, "spectrum.csv")) continue;
    const char *label = *subs[i] ? subs[i] : "run";
    fputs("<h3>", h);
    esc(h, label);
    fputs("</h3>\n", h);
    double f_vc = (double)NAN;
    if (s) {
      f_vc = jget(s, "f_vc_Hz");
      /* summary.json key, label, unit (docs/model.md for the definitions) */
      static const char *const keys[][3] = {
        {"acceleration_level_dB", "inner ring acceleration level", "dB re 9.81e-3 m/s²"},
        {"a_rms_m_s2", "inner ring a_rms", "m/s²"},
        {"housing_acceleration_level_dB", "housing acceleration level", "dB re 9.81e-3 m/s²"},
        {"cage_speed_rpm", "cage speed", "r/min"},
        {"cage_slip", "cage slip", "-"},
        {"f_vc_Hz", "roller pass frequency f_vc", "Hz"},
        {"q_max_N", "largest roller load q_max", "N"},
        {"p_max_MPa", "largest Hertz pressure p_max", "MPa"},
        {"film_min_um", "thinnest film", "um"},
        {"ges_deflection_um", "GES deflection (outer ring translation, dynamic)", "um"},
        {"beam_stress_max_MPa", "beam stress, dynamic (max over the window)", "MPa"},
        {"simulated_s", "simulated time", "s"},
        {"wall_s", "wall time", "s"}};
      fputs("<table class=\"kv\">\n", h);
      const json_t *sj = json_object_get(s, "steady");
      fprintf(h, "<tr><th>steady</th><td colspan=\"2\">%s</td></tr>\n", json_is_true(sj) ? "yes" : "no");
      for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
        kv_row(h, keys[k][1], keys[k][2], jget(s, keys[k][0]), "%.6g");
      const json_t *re = json_object_get(s, "reason");
      if (json_is_string(re)) {
        fputs("<tr><th>reason</th><td colspan=\"2\">", h);
        esc(h, json_string_value(re));
        fputs("</td></tr>\n", h);
      }
      fputs("</table>\n", h);
      json_decref(s);
    }
    spectrum_fig(c, subs[i], label, f_vc);
  }
  fputs("</section>\n", h);
}

/* ------------------------------------------------------------------------ */
/* Slice loads along the roller (edge loading)                              */
/* ------------------------------------------------------------------------ */

/* One distribution q_k, k = 0..n-1, of the inner-race slice loads of the
 * most loaded roller; slice k at x_k = -l/2 + (k + 1/2) l / n (MODEL.md
 * section 4). */
typedef struct rp_slice_set {
  char label[16];           /* "run", "rigid", "GES"                        */
  int n;                    /* N_s                                          */
  double q[GS_MAX_SLICES];  /* slice loads, N                               */
  double tilt_deg;          /* largest |roller tilt|, deg (NaN: not known)  */
  double skew_deg;          /* largest |roller skew|, deg (NaN: not known)  */
  double axial_um;          /* largest |axial roller travel|, um (NaN)      */
  double rib_N;             /* largest roller end / rib force, N (NaN)      */
} rp_slice_set;

/* slice_loads_N, max_roller_tilt_deg, max_roller_skew_deg,
 * max_roller_axial_um, flange_force_max_N of a summary.json
 * (sim_result_json); 0 when it has no slice loads. */
static int slices_from_summary(const json_t *s, const char *label, rp_slice_set *out)
{
  const json_t *a = json_object_get(s, "slice_loads_N");
  size_t n = json_array_size(a);
  if (n < 1 || n > GS_MAX_SLICES) return 0;
  memset(out, 0, sizeof *out);
  snprintf(out->label, sizeof out->label, "%s", label);
  out->n = (int)n;
  for (size_t k = 0; k < n; k++) {
    const json_t *v = json_array_get(a, k);
    if (!json_is_number(v)) return 0;
    out->q[k] = json_number_value(v);
  }
  out->tilt_deg = jget(s, "max_roller_tilt_deg");
  out->skew_deg = jget(s, "max_roller_skew_deg");
  out->axial_um = jget(s, "max_roller_axial_um");
  out->rib_N = jget(s, "flange_force_max_N");
  return 1;
}

/* Quasi-static slice loads of the design on a support at the operating
 * point (static.h); 0 when it does not converge or has no slices. */
static int slices_from_static(const gs_params *p, support_kind support, const char *label,
                              rp_slice_set *out, int *oom)
{
  gs_params q = *p;
  q.model.support = support;
  qs_result *r = gs_calloc(1, sizeof *r);
  int ok = 0;
  gs_error e;
  gs_error_clear(&e);
  if (!r) *oom = 1;
  gs_status qst = r ? qs_solve(&q, r, &e) : GS_ENOMEM;
  if (qst == GS_ENOMEM) *oom = 1;
  if (r && qst == GS_OK && r->converged && r->slices >= 1 && r->slices <= GS_MAX_SLICES) {
    memset(out, 0, sizeof *out);
    snprintf(out->label, sizeof out->label, "%s", label);
    out->n = r->slices;
    memcpy(out->q, r->q_slices, (size_t)r->slices * sizeof out->q[0]);
    out->tilt_deg = q.model.dof == DOF_SPATIAL ? r->tilt_max * GS_DEG_PER_RAD : 0.0;
    out->skew_deg = (double)NAN; /* skew is a dynamic quantity */
    out->axial_um = (double)NAN; /* so are axial travel and rib force */
    out->rib_N = (double)NAN;
    ok = 1;
  }
  gs_free(r);
  return ok;
}

static double slice_mean(const rp_slice_set *s)
{
  double sum = 0.0;
  for (int k = 0; k < s->n; k++) sum += s->q[k];
  return sum / s->n;
}

/* Edge-to-mean ratio: the larger end slice load over the mean slice load
 * (NaN for an unloaded roller). */
static double slice_edge_ratio(const rp_slice_set *s)
{
  double m = slice_mean(s);
  return m > 0.0 ? fmax(s->q[0], s->q[s->n - 1]) / m : (double)NAN;
}

static void slice_row(FILE *h, const char *name, const char *unit, const rp_slice_set *set, int ns,
                      int what, const char *fmt)
{
  fputs("<tr><th>", h);
  esc(h, name);
  fputs("</th>", h);
  for (int i = 0; i < ns; i++) {
    const rp_slice_set *s = &set[i];
    double v = (double)NAN, qmax = s->q[0];
    for (int k = 1; k < s->n; k++) qmax = fmax(qmax, s->q[k]);
    switch (what) {
    case 0: v = (double)s->n; break;
    case 1: v = slice_mean(s); break;
    case 2: v = qmax; break;
    case 3: v = s->q[0]; break;
    case 4: v = s->q[s->n - 1]; break;
    case 5: v = slice_edge_ratio(s); break;
    case 6: v = s->tilt_deg; break;
    case 7: v = s->skew_deg; break;
    case 8: v = s->axial_um; break;
    default: v = s->rib_N; break;
    }
    num_cell(h, v, fmt);
  }
  fputs("<td>", h);
  esc(h, unit);
  fputs("</td></tr>\n", h);
}

static void section_slices(rp_ctx *c)
{
  rp_slice_set *set = gs_calloc(3, sizeof *set);
  if (!set) {
    c->oom = 1;
    return;
  }
  int ns = 0, dynamic = 1;
  const char *subs[3] = {"ges", "rigid", ""};
  const char *labels[3] = {"GES", "rigid", "run"};
  for (int i = 0; i < 3; i++) {
    char dir[RP_PATH];
    pj(dir, sizeof dir, "%s%s%s", c->dir, *subs[i] ? "/" : "", subs[i]);
    json_t *s = json_in(dir, "summary.json");
    if (s && slices_from_summary(s, labels[i], &set[ns])) ns++;
    json_decref(s);
  }
  if (ns == 0 && c->have_params) {
    /* no simulation results with slice loads here (the evaluation store and
     * best.json keep none): the quasi-static equilibrium of the chosen
     * design at the operating point */
    dynamic = 0;
    if (slices_from_static(&c->p, SUPPORT_GES, "GES", &set[ns], &c->oom)) ns++;
    if (slices_from_static(&c->p, SUPPORT_RIGID, "rigid", &set[ns], &c->oom)) ns++;
  }
  if (ns == 0) {
    gs_free(set);
    return;
  }
  FILE *h = c->h;
  double l = c->have_params ? c->p.bearing.roller_length : 0.0;
  int have_l = isfinite(l) && l > 0.0;
  fputs("<section id=\"slices\">\n<h2>Slice loads along the roller</h2>\n<p>", h);
  if (dynamic)
    fputs("Inner-race slice loads q<sub>k</sub> of the most loaded roller at the largest roller load "
          "of the measurement window of the dynamic run (summary.json", h);
  else
    fprintf(h, "Inner-race slice loads q<sub>k</sub> of the most loaded roller in the quasi-static "
               "equilibrium of the design above at the operating point (%.6g N, %.6g rpm; no dynamic "
               "slice loads are stored in this folder",
            c->p.operating.radial_load, c->p.operating.speed * 30.0 / GS_PI);
  fputs("); slice k of N<sub>s</sub> at x<sub>k</sub> = &minus;l/2 + (k + 1/2) l/N<sub>s</sub>", h);
  if (have_l) fprintf(h, ", l = %.4g mm.", l * 1e3);
  else fputs(" (roller length l unknown without a config: x in units of l).", h);
  fputs(" Edge loading: an edge-to-mean ratio (end slice load / mean slice load) above 1 means the "
        "roller end carries more than the average slice, because the crown is too small or the rings "
        "are misaligned.</p>\n<p>", h);
  if (c->have_params) {
    double mis = c->p.operating.misalignment * GS_DEG_PER_RAD;
    if (c->p.model.dof == DOF_SPATIAL)
      fprintf(h, "Model: spatial (roller tilt and skew), inner ring misalignment %.4g deg (%s).", mis,
              c->config_source);
    else
      fprintf(h, "Model: planar (no roller tilt or skew, misalignment %.4g deg%s, %s): the "
                 "distribution is symmetric about the roller centre and set by the crown alone.",
              mis, mis != 0.0 ? " not used by the planar model" : "", c->config_source);
  } else {
    fputs("Model degrees of freedom and misalignment: not recorded in this folder (no config).", h);
  }
  fputs("</p>\n<table class=\"data\">\n<tr><th>quantity</th>", h);
  for (int i = 0; i < ns; i++) {
    fputs("<th>", h);
    esc(h, set[i].label);
    fputs("</th>", h);
  }
  fputs("<th>unit</th></tr>\n", h);
  slice_row(h, "slices N_s", "", set, ns, 0, "%.0f");
  slice_row(h, "mean slice load", "N", set, ns, 1, "%.4g");
  slice_row(h, "largest slice load", "N", set, ns, 2, "%.4g");
  slice_row(h, "end slice load, x < 0", "N", set, ns, 3, "%.4g");
  slice_row(h, "end slice load, x > 0", "N", set, ns, 4, "%.4g");
  slice_row(h, "edge-to-mean ratio (larger end / mean)", "", set, ns, 5, "%.4f");
  slice_row(h, "max roller tilt", "deg", set, ns, 6, "%.4g");
  slice_row(h, "max roller skew", "deg", set, ns, 7, "%.4g");
  slice_row(h, "max axial roller travel", "um", set, ns, 8, "%.4g");
  slice_row(h, "max roller end / rib force", "N", set, ns, 9, "%.4g");
  fputs("</table>\n", h);
  if (!dynamic) fputs("<p class=\"note\">Skew is a dynamic quantity: none in the quasi-static equilibrium.</p>\n", h);

  /* the chart: the sets with the first one's slice count */
  int nn = set[0].n, nsame = 0;
  for (int i = 0; i < ns; i++) nsame += set[i].n == nn;
  if (!c->gnuplot) {
    no_figures_note(c, "slice loads");
  } else {
    FILE *d = fig_open(c, "slices", "dat");
    if (d) {
      fputs("# x_mm x_over_l", d);
      for (int i = 0; i < ns; i++)
        if (set[i].n == nn) fprintf(d, " q_%s_N", set[i].label);
      fputc('\n', d);
      for (int k = 0; k < nn; k++) {
        double xl = -0.5 + (k + 0.5) / nn;
        fprintf(d, "%.10g %.10g", have_l ? xl * l * 1e3 : (double)NAN, xl);
        for (int i = 0; i < ns; i++)
          if (set[i].n == nn) fprintf(d, " %.10g", set[i].q[k]);
        fputc('\n', d);
      }
      FILE *g = fig_close(c, d) == 0 ? fig_script(c, "slices", 760, 400) : NULL;
      if (g) {
        static const char *const colour[3] = {"#2a6fb0", "#555555", "#c0392b"};
        double half = have_l ? 0.5 * l * 1e3 : 0.5;
        fprintf(g, "set xlabel '%s'\nset ylabel 'slice load q_k (N)'\nset xrange [%.10g:%.10g]\n"
                   "set yrange [0:*]\nplot ",
                have_l ? "axial position x (mm)" : "axial position x / l", -half, half);
        int col = 3, np = 0;
        for (int i = 0; i < ns; i++) {
          if (set[i].n != nn) continue;
          fprintf(g, "%s'slices.dat' using %d:%d with linespoints pt 7 ps 0.7 lw 2 lc rgb '%s' title '%s', "
                     "%.10g with lines dt 2 lc rgb '%s' title '%s mean'",
                  np++ ? ", " : "", have_l ? 1 : 2, col, colour[i % 3], set[i].label, slice_mean(&set[i]),
                  colour[i % 3], set[i].label);
          col++;
        }
        fputc('\n', g);
        fig_finish(c, g, "slices", "Slice loads q_k along the roller (the most loaded roller), with the mean slice load (dashed)");
      }
    }
  }
  if (nsame < ns) fputs("<p class=\"note\">Sets with another slice count are not plotted.</p>\n", h);
  /* every slice */
  fputs("<div class=\"scroll\"><table class=\"data\">\n<tr><th>k</th><th>x_k / l</th>", h);
  if (have_l) fputs("<th>x_k (mm)</th>", h);
  for (int i = 0; i < ns; i++) {
    if (set[i].n != nn) continue;
    fputs("<th>q_k ", h);
    esc(h, set[i].label);
    fputs(" (N)</th>", h);
  }
  fputs("</tr>\n", h);
  for (int k = 0; k < nn; k++) {
    double xl = -0.5 + (k + 0.5) / nn;
    fprintf(h, "<tr><td class=\"n\">%d</td>", k);
    num_cell(h, xl, "%.4f");
    if (have_l) num_cell(h, xl * l * 1e3, "%.4f");
    for (int i = 0; i < ns; i++)
      if (set[i].n == nn) num_cell(h, set[i].q[k], "%.5g");
    fputs("</tr>\n", h);
  }
  fputs("</table></div>\n", h);
  fputs("</section>\n", h);
  gs_free(set);
}

/* ------------------------------------------------------------------------ */
/* Reproducibility                                                          */
/* ------------------------------------------------------------------------ */

gs_status report_file_hash(const char *path, unsigned long long *hash, gs_error *err)
{
  FILE *f = fopen(path, "rb");
  if (!f) return gs_error_set(err, GS_EIO, "%s: cannot read: %s", path, strerror(errno));
  unsigned long long h = GS_FNV_OFFSET;
  unsigned char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) h = gs_fnv1a(h, buf, n);
  int bad = ferror(f);
  fclose(f);
  if (bad) return gs_error_set(err, GS_EIO, "%s: read error", path);
  *hash = h;
  return GS_OK;
}

static void json_section_table(FILE *h, const json_t *cfg, const char *section)
{
  const json_t *o = json_object_get(cfg, section);
  if (!json_is_object(o)) return;
  fputs("<tr><th colspan=\"2\" class=\"sec\">", h);
  esc(h, section);
  fputs("</th></tr>\n", h);
  const char *k;
  const json_t *v;
  json_object_foreach((json_t *)o, k, v)
  {
    char *s = json_dumps(v, JSON_ENCODE_ANY | JSON_REAL_PRECISION(10));
    fputs("<tr><td>", h);
    esc(h, k);
    fputs("</td><td>", h);
    esc(h, s ? s : "?");
    fputs("</td></tr>\n", h);
    free(s); /* jansson: malloc */
  }
}

static int cmp_str(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static void section_repro(rp_ctx *c)
{
  FILE *h = c->h;
  fputs("<section id=\"reproducibility\">\n<h2>Reproducibility</h2>\n<table class=\"kv\">\n", h);
  fputs("<tr><th>program</th><td>gesopt " GESOPT_VERSION "</td></tr>\n", h);
  if (c->have_params)
    fprintf(h, "<tr><th>model hash (cfg_model_hash)</th><td><code>%016llx</code></td></tr>\n",
            cfg_model_hash(&c->p));
  /* store files */
  DIR *d = opendir(c->dir);
  char *names[64];
  int nn = 0;
  if (d) {
    struct dirent *de;
    while ((de = readdir(d)) != NULL && nn < 64) {
      size_t L = strlen(de->d_name);
      if (strncmp(de->d_name, "store", 5) == 0 && L > 7 && strcmp(de->d_name + L - 7, ".sqlite") == 0)
        if (!(names[nn++] = fileio_strdup(de->d_name))) c->oom = 1;
    }
    closedir(d);
  }
  qsort(names, (size_t)nn, sizeof *names, cmp_str);
  for (int i = 0; i < nn; i++) {
    if (!names[i]) continue;
    char path[RP_PATH];
    pj(path, sizeof path, "%s/%s", c->dir, names[i]);
    unsigned long long hv = 0;
    gs_error e;
    gs_error_clear(&e);
    fputs("<tr><th>FNV-1a 64 of ", h);
    esc(h, names[i]);
    if (report_file_hash(path, &hv, &e) == GS_OK) fprintf(h, "</th><td><code>%016llx</code></td></tr>\n", hv);
    else fputs("</th><td>unreadable</td></tr>\n", h);
    gs_free(names[i]);
  }
  if (nn == 0) fputs("<tr><th>evaluation store</th><td>none in this folder</td></tr>\n", h);
  time_t now = time(NULL);
  struct tm tmv;
  char when[64];
  gmtime_r(&now, &tmv);
  strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  fprintf(h, "<tr><th>report written</th><td>%s</td></tr>\n</table>\n", when);
  json_t *cfg = c->config_text ? json_loads(c->config_text, 0, NULL) : NULL;
  if (cfg) {
    fputs("<h3>Solver and steady-state settings</h3>\n<table class=\"kv\">\n", h);
    json_section_table(h, cfg, "model");
    json_section_table(h, cfg, "solver");
    json_section_table(h, cfg, "steady");
    fputs("</table>\n<h3>Resolved configuration (", h);
    esc(h, c->config_source);
    fputs(")</h3>\n", h);
    if (file_exists(c->dir, "best.json"))
      fputs("<p class=\"note\">The configuration the run started from: its ges.arc_count, "
            "beam_thickness_mm, groove_gap_mm and transition_angle_deg are the start design. The chosen "
            "design is in best.json, and best.yaml (where written) re-runs it as it is.</p>\n", h);
    fputs("<pre class=\"cfg\">", h);
    char *s = json_dumps(cfg, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    if (s) esc(h, s);
    free(s); /* jansson: malloc */
    fputs("</pre>\n", h);
    json_decref(cfg);
  } else {
    fputs("<p class=\"note\">No config.json in this folder (and no config recorded in a store).</p>\n", h);
  }
  fputs("</section>\n", h);
}

/* ------------------------------------------------------------------------ */
/* The report                                                               */
/* ------------------------------------------------------------------------ */

/* The newest config JSON recorded in DIR/store.sqlite (read-only), or NULL
 * (*oom set to 1 when that is for want of memory). */
static char *store_config(const char *dir, char *source, size_t size, int *oom)
{
  char path[RP_PATH];
  pj(path, sizeof path, "%s/store.sqlite", dir);
  if (access(path, R_OK) != 0) return NULL;
  sqlite3 *db = NULL;
  char *out = NULL;
  if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK) {
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(db, "SELECT config_json FROM runs WHERE config_json IS NOT NULL "
                               "ORDER BY id DESC LIMIT 1", -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      const unsigned char *t = sqlite3_column_text(st, 0);
      if (t && !(out = fileio_strdup((const char *)t))) *oom = 1;
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  if (out) snprintf(source, size, "store.sqlite (runs table)");
  return out;
}

static const char css[] =
    "body{font-family:Helvetica,Arial,sans-serif;margin:2em auto;max-width:1100px;color:#222;"
    "line-height:1.4;padding:0 1em}\n"
    "h1{font-size:1.6em;border-bottom:2px solid #2a6fb0;padding-bottom:.2em}\n"
    "h2{font-size:1.3em;color:#2a6fb0;margin-top:1.6em;border-bottom:1px solid #ccc}\n"
    "h3{font-size:1.05em;margin-bottom:.3em}\n"
    "table{border-collapse:collapse;margin:.5em 0;font-size:.85em}\n"
    "th,td{border:1px solid #ccc;padding:.15em .5em;text-align:left;vertical-align:top}\n"
    "th{background:#f2f5f8}td.n{text-align:right;font-variant-numeric:tabular-nums}\n"
    "th.sec{background:#dde6ef}\n"
    ".scroll{max-height:32em;overflow:auto}\n"
    ".row{display:flex;flex-wrap:wrap;gap:1.5em;align-items:flex-start}\n"
    "figure{margin:1em 0}figcaption{font-size:.85em;color:#555;max-width:760px}\n"
    "figure svg{max-width:100%;height:auto}\n"
    ".files{color:#999}.note{color:#555;font-size:.9em}\n"
    ".warn{background:#fff3cd;border:1px solid #e0c36a;padding:.4em .7em}\n"
    "pre.cfg{font-size:.75em;background:#f7f7f7;border:1px solid #ddd;padding:.5em;"
    "max-height:30em;overflow:auto}\n"
    "nav a{margin-right:1em}\n"
    ".verdict{border-left:5px solid #888;padding:.4em .8em;background:#f7f7f7}"
    ".verdict.pass{border-color:#2e8b57}.verdict.fail{border-color:#c0392b}"
    "td.pass{color:#2e8b57}td.fail{color:#c0392b;font-weight:bold}\n"
    "@media print{body{max-width:none;margin:0;font-size:10pt}nav{display:none}"
    ".scroll,pre.cfg{max-height:none;overflow:visible}"
    "section{page-break-inside:auto}h2{page-break-after:avoid}"
    "figure,table.kv,tr{page-break-inside:avoid}.warn{border:1px solid #999}"
    "table{font-size:6.5pt;max-width:100%}th,td{padding:0 .15em}"
    "a{color:inherit;text-decoration:none}}\n";

gs_status report_write(const char *dir, gs_error *err)
{
  gs_status st = GS_OK;
  rp_ctx *c = gs_calloc(1, sizeof *c);
  json_t *best = NULL;
  char path[RP_PATH];
  fileio_atomic *ha = NULL;
  if (!c) return gs_error_set(err, GS_ENOMEM, "report: out of memory");
  c->dir = dir;
  struct stat sb;
  if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
    st = gs_error_set(err, GS_EINPUT, "report: %s is not a readable folder", dir);
    goto cleanup;
  }
  const char *known[] = {"config.json", "best.json",    "history.csv",  "sweep.csv",
                         "envelope.csv", "robust.csv", "sensitivity.csv", "summary.json",
                         "spectrum.csv", "rigid/summary.json", "ges/summary.json"};
  int any = 0;
  for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) any |= file_exists(dir, known[i]);
  if (!any) {
    st = gs_error_set(err, GS_EINPUT,
                      "report: %s holds no run files (config.json, best.json, history.csv, "
                      "sweep.csv, envelope.csv, robust.csv, summary.json, spectrum.csv)", dir);
    goto cleanup;
  }
  pj(c->figdir, sizeof c->figdir, "%s/figures", dir);
  gnuplot_init(c);
  if (c->gnuplot && mkdir(c->figdir, 0777) != 0 && errno != EEXIST) {
    c->gnuplot = 0;
    snprintf(c->gnuplot_note, sizeof c->gnuplot_note, "cannot create %.400s", c->figdir);
  }

  /* the config (+ best design): config.json, else the newest config the
   * evaluation store recorded (runs.config_json) */
  pj(path, sizeof path, "%s/config.json", dir);
  c->config_text = read_file(path, NULL, &c->oom);
  if (c->config_text) snprintf(c->config_source, sizeof c->config_source, "config.json");
  else c->config_text = store_config(dir, c->config_source, sizeof c->config_source, &c->oom);
  if (c->config_text) {
    gs_error e;
    gs_error_clear(&e);
    if (cfg_load_buffer(c->config_source, c->config_text, strlen(c->config_text), NULL, 0, &c->p, &e) == GS_OK)
      c->have_params = 1;
    else
      snprintf(c->config_note, sizeof c->config_note, "%s could not be loaded: %.900s", c->config_source, e.msg);
  } else {
    snprintf(c->config_note, sizeof c->config_note,
             "No config.json in this folder (a simulate --out folder has none): no design data.");
  }
  best = json_in(dir, "best.json");
  if (best && c->have_params) {
    const json_t *d = json_object_get(best, "design");
    double n = jget(d, "arc_count"), H = jget(d, "beam_thickness_mm"), Hp = jget(d, "groove_gap_mm"),
           a = jget(d, "transition_angle_deg");
    if (isfinite(n) && isfinite(H) && isfinite(Hp) && isfinite(a)) {
      c->p.ges.arc_count = (int)lround(n);
      c->p.ges.beam_thickness = H * 1e-3;
      c->p.ges.groove_gap = Hp * 1e-3;
      c->p.ges.transition_angle = a / GS_DEG_PER_RAD;
    }
  }

  pj(path, sizeof path, "%s/report.html", dir);
  /* atomic (src/io/fileio.h): an earlier report.html stays whole until the
   * new one is complete and synced */
  ha = fileio_open(path, err);
  if (!ha) {
    st = err ? err->code : GS_EIO;
    goto cleanup;
  }
  c->h = fileio_file(ha);
  FILE *h = c->h;
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>gesopt report: ", h);
  esc(h, dir);
  fprintf(h, "</title>\n<style>\n%s</style>\n</head>\n<body>\n<header>\n<h1>gesopt design report</h1>\n"
             "<p>Run folder <code>", css);
  esc(h, dir);
  fputs("</code>; contents:", h);
  const char *kinds[][2] = {{"best.json", "optimisation"}, {"sweep.csv", "sweep"},
                            {"envelope.csv", "envelope map"}, {"robust.csv", "robustness"},
                            {"summary.json", "simulation"}, {"rigid/summary.json", "simulation (rigid)"},
                            {"ges/summary.json", "simulation (GES)"}};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
    if (file_exists(dir, kinds[i][0])) fprintf(h, " %s;", kinds[i][1]);
  fputs(" gesopt " GESOPT_VERSION ".</p>\n", h);
  /* links only to the sections this folder has */
  int has_sim = file_exists(dir, "summary.json") || file_exists(dir, "spectrum.csv") ||
                file_exists(dir, "ges/summary.json") || file_exists(dir, "rigid/summary.json");
  const struct { const char *id, *label; int on; } links[] = {
    {"summary", "summary", 1},
    {"design", "design", 1},
    {"optimisation", "optimisation", file_exists(dir, "best.json") || file_exists(dir, "history.csv")},
    {"sweep", "sweep", file_exists(dir, "sweep.csv")},
    {"envelope", "envelope", file_exists(dir, "envelope.csv")},
    {"robustness", "robustness", file_exists(dir, "robust.csv") || file_exists(dir, "sensitivity.csv")},
    {"simulation", "simulation", has_sim},
    {"slices", "slice loads", has_sim || c->have_params},
    {"reproducibility", "reproducibility", 1}};
  fputs("<nav>", h);
  for (size_t i = 0; i < sizeof links / sizeof links[0]; i++)
    if (links[i].on) fprintf(h, "<a href=\"#%s\">%s</a>", links[i].id, links[i].label);
  fputs("</nav>\n", h);
  if (!c->gnuplot) {
    fputs("<p class=\"warn\"><b>Warning:</b> no gnuplot figures in this report: ", h);
    esc(h, c->gnuplot_note);
    fputs(". Tables and the design drawing are complete.</p>\n", h);
  }
  fputs("</header>\n", h);
  json_t *cfg_json = c->config_text ? json_loads(c->config_text, 0, NULL) : NULL;
  if (report_summary_section(h, dir, c->have_params ? &c->p : NULL, cfg_json, best) != 0) c->oom = 1;
  json_decref(cfg_json);
  section_design(c, best);
  section_optimise(c, best);
  section_sweep(c);
  section_envelope(c);
  section_robust(c);
  section_simulation(c);
  section_slices(c);
  section_repro(c);
  if (c->oom) {
    /* a section left out for want of memory: no incomplete report */
    st = gs_error_set(err, GS_ENOMEM, "report: out of memory");
    goto cleanup;
  }
  if (c->nfig_failed)
    fprintf(h, "<p class=\"warn\">%d figure(s) could not be drawn by gnuplot (see figures/*.log).</p>\n",
            c->nfig_failed);
  fputs("</body>\n</html>\n", h);
  c->h = NULL;
  st = fileio_commit(ha, err);
  ha = NULL;
cleanup:
  fileio_abort(ha);
  if (c)
    for (size_t i = 0; i < sizeof c->fig_a / sizeof c->fig_a[0]; i++) fileio_abort(c->fig_a[i]);
  json_decref(best);
  if (c) gs_free(c->config_text);
  gs_free(c);
  return st;
}
