/*
 * test_report.c - the HTML design report (report/report.h) from the small
 * fixture run folders in tests/fixtures/report/ (copied to a temporary
 * folder first): expected sections, figure SVGs inlined, well-formed HTML
 * (doctype, balanced tags for every tag the report emits, no external
 * URLs), the report without gnuplot (tables and the warning), the FNV-1a
 * store hash against the published test vectors, the error paths, and the
 * slice loads along the roller (edge-to-mean ratio by hand, the chart data
 * at x_k = -l/2 + (k + 1/2) l / N_s, symmetry of the planar quasi-static
 * distribution).
 */
#include <criterion/criterion.h>

#include "cli/cli.h"
#include "report/report.h"
#include "optim/store.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int have_gnuplot(void)
{
  return system("command -v gnuplot >/dev/null 2>&1") == 0;
}

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s) s[n] = '\0';
  fclose(f);
  return s;
}

static void copy_file(const char *from, const char *to)
{
  char *s = slurp(from);
  cr_assert_not_null(s, "fixture %s missing", from);
  FILE *f = fopen(to, "wb");
  cr_assert_not_null(f);
  fputs(s, f);
  fclose(f);
  free(s);
}

/* Copy fixture folder NAME's listed files into a fresh temporary folder. */
static void fixture(const char *name, const char *const *files, int n, char *dir, size_t size)
{
  snprintf(dir, size, "/tmp/gesopt_report_XXXXXX");
  cr_assert_not_null(mkdtemp(dir));
  for (int i = 0; i < n; i++) {
    char from[512], to[512];
    snprintf(from, sizeof from, "tests/fixtures/report/%s/%s", name, files[i]);
    snprintf(to, sizeof to, "%s/%s", dir, files[i]);
    copy_file(from, to);
  }
}

static int count(const char *s, const char *needle)
{
  int n = 0;
  size_t L = strlen(needle);
  for (const char *p = strstr(s, needle); p; p = strstr(p + L, needle)) n++;
  return n;
}

/* Opening tags "<tag>" or "<tag " against closing "</tag>". */
static void assert_balanced(const char *html)
{
  const char *tags[] = {"html", "head", "body", "title", "style", "header", "nav", "section", "h1", "h2",
                        "h3", "p", "table", "tr", "th", "td", "div", "pre", "figure", "figcaption",
                        "svg", "code", "b", "span", "a", "sub", "g", "text"};
  for (size_t i = 0; i < sizeof tags / sizeof tags[0]; i++) {
    char o1[32], o2[32], c[32];
    snprintf(o1, sizeof o1, "<%s>", tags[i]);
    snprintf(o2, sizeof o2, "<%s ", tags[i]);
    snprintf(c, sizeof c, "</%s>", tags[i]);
    int open = count(html, o1) + count(html, o2), close = count(html, c);
    cr_assert_eq(open, close, "<%s>: %d opened, %d closed", tags[i], open, close);
  }
  cr_assert(strncmp(html, "<!DOCTYPE html>", 15) == 0, "no doctype");
  cr_assert_eq(count(html, "src=\"http"), 0);
  cr_assert_eq(count(html, "href=\"http"), 0);
  cr_assert_eq(count(html, "src='http"), 0);
  cr_assert_eq(count(html, "href='http"), 0);
  cr_assert_eq(count(html, "<link"), 0, "no external stylesheets");
  cr_assert_eq(count(html, "<script"), 0, "no scripts");
  cr_assert(strstr(html, "@media print") != NULL);
}

static char *report_of(const char *dir)
{
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(report_write(dir, &e), GS_OK, "%s", e.msg);
  char path[512];
  snprintf(path, sizeof path, "%s/report.html", dir);
  char *html = slurp(path);
  cr_assert_not_null(html);
  return html;
}

static int exists(const char *dir, const char *name)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return access(path, F_OK) == 0;
}

Test(report_html, optimise_folder_sections_and_figures)
{
  if (!have_gnuplot()) cr_skip_test("gnuplot is not installed");
  setenv("GESOPT_GNUPLOT", "gnuplot", 1);
  const char *files[] = {"config.json", "best.json", "history.csv"};
  char dir[64];
  fixture("optimise", files, 3, dir, sizeof dir);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "<section id=\"design\">"));
  cr_assert(strstr(html, "<section id=\"optimisation\">"));
  cr_assert(strstr(html, "<section id=\"reproducibility\">"));
  cr_assert(strstr(html, "gesopt " GESOPT_VERSION));
  /* the best design replaces the config's: n = 22 from best.json */
  cr_assert(strstr(html, "Design from best.json"));
  cr_assert(strstr(html, "<th>arc count n</th><td class=\"n\">22</td>"));
  /* the cross-section and its transition-zone detail + the points bar
   * chart + the convergence plot + the slice loads */
  cr_assert_eq(count(html, "<svg"), 5, "%d svgs", count(html, "<svg"));
  cr_assert(strstr(html, "<th>post width w_A (body side)</th>"));
  cr_assert(strstr(html, "<svg class=\"xs\""));
  cr_assert(exists(dir, "figures/points.svg") && exists(dir, "figures/history.svg"));
  cr_assert(exists(dir, "figures/history.gp") && exists(dir, "figures/history.dat"));
  /* the penalised design (objective 231.7 dB) is left out of the plot */
  cr_assert(strstr(html, "1 infeasible or failed design (penalised) is not plotted"));
  cr_assert(strstr(html, "model hash (cfg_model_hash)"));
  free(html);
}

Test(report_html, studies_folder_sweep_envelope_robust)
{
  if (!have_gnuplot()) cr_skip_test("gnuplot is not installed");
  setenv("GESOPT_GNUPLOT", "gnuplot", 1);
  const char *files[] = {"config.json", "sweep.csv", "envelope.csv", "robust.csv", "robust_stats.csv",
                         "sensitivity.csv"};
  char dir[64];
  fixture("studies", files, 6, dir, sizeof dir);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "<section id=\"sweep\">"));
  cr_assert(strstr(html, "<section id=\"envelope\">"));
  cr_assert(strstr(html, "<section id=\"robustness\">"));
  cr_assert_eq(count(html, "class=\"warn\""), 0, "unexpected warning in a complete report");
  /* xs and its transition-zone detail + sweep + 3 heat maps + bars +
   * histogram + sensitivity + slices */
  cr_assert_eq(count(html, "<svg"), 10, "%d svgs", count(html, "<svg"));
  const char *figs[] = {"sweep", "env_rigid", "env_ges", "env_difference", "env_bars", "robust_hist",
                        "sensitivity"};
  for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++) {
    char name[64];
    snprintf(name, sizeof name, "figures/%s.svg", figs[i]);
    cr_assert(exists(dir, name), "%s missing", name);
  }
  /* 5 grid points x 2 supports, one not steady */
  cr_assert(strstr(html, "10 rows (grid points x supports), 10 valid, 9 steady"));
  /* mean difference L_GES - L_rigid over the 5 points steady on both:
   * -(4.2 + 0.1 k), k = 0..4 */
  cr_assert(strstr(html, "over the 5 points where both are steady: -4.40 dB"));
  free(html);
}

Test(report_html, simulate_folder_spectrum)
{
  if (!have_gnuplot()) cr_skip_test("gnuplot is not installed");
  setenv("GESOPT_GNUPLOT", "gnuplot", 1);
  const char *files[] = {"summary.json", "spectrum.csv"};
  char dir[64];
  fixture("simulate", files, 2, dir, sizeof dir);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "<section id=\"simulation\">"));
  cr_assert(strstr(html, "No config.json in this folder"));
  /* the summary's spectra figure (drawn here) and the gnuplot spectrum */
  cr_assert_eq(count(html, "<svg"), 2);
  char *gp = NULL;
  char path[512];
  snprintf(path, sizeof path, "%s/figures/spectrum.gp", dir);
  gp = slurp(path);
  cr_assert_not_null(gp);
  /* harmonics of f_vc = 1461.54 Hz marked: 6 arrows, the third at 4384.62 */
  cr_assert_eq(count(gp, "set arrow from"), 6);
  cr_assert(strstr(gp, "set arrow from 4384.62, graph 0"));
  free(gp);
  free(html);
}

Test(report_html, without_gnuplot_tables_and_warning)
{
  setenv("GESOPT_GNUPLOT", "none", 1);
  const char *files[] = {"config.json", "sweep.csv", "envelope.csv"};
  char dir[64];
  fixture("studies", files, 3, dir, sizeof dir);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "<b>Warning:</b> no gnuplot figures"));
  cr_assert(strstr(html, "GESOPT_GNUPLOT=none"));
  cr_assert_eq(count(html, "<svg"), 2, "only the drawings made without gnuplot");
  cr_assert(count(html, "<table") >= 4);
  cr_assert(strstr(html, "<td>ges.arc_count</td>") || strstr(html, "<th>ges.arc_<wbr>count</th>"));
  cr_assert(!exists(dir, "figures/sweep.svg"));
  free(html);
}

Test(report_html, gnuplot_missing_from_path)
{
  setenv("GESOPT_GNUPLOT", "/nonexistent/gnuplot", 1);
  const char *files[] = {"config.json", "sweep.csv"};
  char dir[64];
  fixture("studies", files, 2, dir, sizeof dir);
  char *html = report_of(dir);
  cr_assert(strstr(html, "gnuplot was not found"));
  free(html);
}

Test(report_hash, fnv1a_vectors)
{
  char path[] = "/tmp/gesopt_fnv_XXXXXX";
  int fd = mkstemp(path);
  cr_assert(fd >= 0);
  close(fd);
  unsigned long long h = 0;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(report_file_hash(path, &h, &e), GS_OK);
  cr_assert_eq(h, 0xcbf29ce484222325ULL, "empty file: offset basis");
  FILE *f = fopen(path, "wb");
  fputs("a", f);
  fclose(f);
  cr_assert_eq(report_file_hash(path, &h, &e), GS_OK);
  cr_assert_eq(h, 0xaf63dc4c8601ec8cULL, "FNV-1a 64 of \"a\"");
  f = fopen(path, "wb");
  fputs("foobar", f);
  fclose(f);
  cr_assert_eq(report_file_hash(path, &h, &e), GS_OK);
  cr_assert_eq(h, 0x85944171f73967e8ULL, "FNV-1a 64 of \"foobar\"");
  remove(path);
  cr_assert_eq(report_file_hash("/nonexistent/x", &h, &e), GS_EIO);
}

Test(report_errors, not_a_run_folder)
{
  char dir[] = "/tmp/gesopt_empty_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(report_write(dir, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "no run files"));
  cr_assert_eq(report_write("/nonexistent/folder", &e), GS_EINPUT); /* bad input: exit 2 */
  char *a1[] = {"report", NULL};
  cr_assert_eq(cmd_report(1, a1), 2);
  char *a2[] = {"report", dir, NULL};
  cr_assert_eq(cmd_report(2, a2), 2);
}

Test(report_html, config_from_the_store_when_no_config_json)
{
  setenv("GESOPT_GNUPLOT", "none", 1);
  const char *files[] = {"best.json", "history.csv"};
  char dir[64];
  fixture("optimise", files, 2, dir, sizeof dir);
  char *cfg = slurp("tests/fixtures/report/optimise/config.json");
  cr_assert_not_null(cfg);
  char path[512];
  snprintf(path, sizeof path, "%s/store.sqlite", dir);
  opt_store *st = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(store_open(path, 0, 0x1234abcdULL, cfg, STORE_BUSY_MS, &st, &e), GS_OK, "%s", e.msg);
  store_destroy(st);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "Resolved configuration (store.sqlite (runs table))"));
  cr_assert(strstr(html, "<th>arc count n</th><td class=\"n\">22</td>"), "design section from the stored config");
  cr_assert(strstr(html, "FNV-1a 64 of store.sqlite"));
  free(cfg);
  free(html);
}

/* ---- slice loads along the roller ---------------------------------------- */

/* Non-round slice loads (N) of a simulate --support both --out folder: the
 * GES set is edge loaded (61.3 at x < 0), the rigid one is not. */
static const double sl_ges[7] = {61.3, 44.0, 40.2, 39.5, 40.8, 45.1, 58.7};
static const double sl_rigid[7] = {12.3, 60.1, 74.8, 78.2, 71.5, 55.0, 18.9};

static void write_summary(const char *dir, const char *sub, const double *q, int n, double tilt,
                          double skew)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, sub);
  cr_assert_eq(mkdir(path, 0777), 0);
  snprintf(path, sizeof path, "%s/%s/summary.json", dir, sub);
  FILE *f = fopen(path, "wb");
  cr_assert_not_null(f);
  fprintf(f, "{\"steady\": true, \"status\": \"ok\", \"acceleration_level_dB\": 71.3, "
             "\"max_roller_tilt_deg\": %.6g, \"max_roller_skew_deg\": %.6g, "
             "\"max_roller_axial_um\": %.6g, \"flange_force_max_N\": %.6g, \"slice_loads_N\": [",
          tilt, skew, 371.0 * skew, 1.9e3 * tilt);
  for (int k = 0; k < n; k++) fprintf(f, "%s%.10g", k ? ", " : "", q[k]);
  fputs("]}\n", f);
  fclose(f);
}

/* A simulate --support both folder with the optimise fixture's config
 * (l = 7.6 mm, planar, misalignment 0). */
static void slices_fixture(char *dir, size_t size)
{
  const char *files[] = {"config.json"};
  fixture("optimise", files, 1, dir, size);
  write_summary(dir, "ges", sl_ges, 7, 0.0173, 0.00412);
  write_summary(dir, "rigid", sl_rigid, 7, 0.0, 0.0);
}

/* Data rows (lines not starting with '#') of a figure .dat. */
static int dat_rows(const char *dat, double x[][4], int max)
{
  int n = 0;
  for (const char *line = dat; line && *line;) {
    const char *nl = strchr(line, '\n');
    if (*line != '#' && *line != '\n') {
      if (n < max) cr_assert_eq(sscanf(line, "%lf %lf %lf %lf", &x[n][0], &x[n][1], &x[n][2], &x[n][3]), 4);
      n++;
    }
    line = nl ? nl + 1 : NULL;
  }
  return n;
}

Test(report_slices, dynamic_edge_ratio_and_chart_rows)
{
  if (!have_gnuplot()) cr_skip_test("gnuplot is not installed");
  setenv("GESOPT_GNUPLOT", "gnuplot", 1);
  char dir[64];
  slices_fixture(dir, sizeof dir);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "<section id=\"slices\">"));
  cr_assert(strstr(html, "<h2>Slice loads along the roller</h2>"));
  cr_assert(strstr(html, "of the dynamic run (summary.json"));
  cr_assert(strstr(html, "Model: planar"), "the dof used is named");
  cr_assert(strstr(html, "misalignment 0 deg"));
  /* by hand: GES mean 329.6 / 7 = 47.0857 N, larger end 61.3 -> 1.3019;
   * rigid mean 370.8 / 7 = 52.9714 N, larger end 18.9 -> 0.3568 */
  double m = 0.0;
  for (int k = 0; k < 7; k++) m += sl_ges[k] / 7.0;
  cr_assert_float_eq(fmax(sl_ges[0], sl_ges[6]) / m, 1.301881068, 1e-8);
  cr_assert(strstr(html, "<tr><th>edge-to-mean ratio (larger end / mean)</th><td class=\"n\">1.3019</td>"
                         "<td class=\"n\">0.3568</td><td></td></tr>"),
            "edge-to-mean ratio row");
  cr_assert(strstr(html, "<tr><th>mean slice load</th><td class=\"n\">47.09</td><td class=\"n\">52.97</td>"));
  cr_assert(strstr(html, "<tr><th>max roller tilt</th><td class=\"n\">0.0173</td><td class=\"n\">0</td>"));
  cr_assert(strstr(html, "<tr><th>max roller skew</th><td class=\"n\">0.00412</td><td class=\"n\">0</td>"));
  /* written as 371 x skew um and 1900 x tilt N by write_summary */
  cr_assert(strstr(html, "<tr><th>max axial roller travel</th><td class=\"n\">1.529</td><td class=\"n\">0</td>"));
  cr_assert(strstr(html, "<tr><th>max roller end / rib force</th><td class=\"n\">32.87</td><td class=\"n\">0</td>"));
  cr_assert(exists(dir, "figures/slices.svg") && exists(dir, "figures/slices.gp"));
  char path[512];
  snprintf(path, sizeof path, "%s/figures/slices.dat", dir);
  char *dat = slurp(path);
  cr_assert_not_null(dat);
  double row[16][4];
  cr_assert_eq(dat_rows(dat, row, 16), 7, "one row per slice");
  for (int k = 0; k < 7; k++) {
    double xk = -3.8 + (k + 0.5) * 7.6 / 7.0; /* mm */
    cr_assert_float_eq(row[k][0], xk, 1e-9, "x_%d = %g, expected %g", k, row[k][0], xk);
    cr_assert_float_eq(row[k][1], xk / 7.6, 1e-9);
    cr_assert_float_eq(row[k][2], sl_ges[k], 1e-12);
    cr_assert_float_eq(row[k][3], sl_rigid[k], 1e-12);
  }
  /* the mean lines in the script: 329.6 / 7 and 370.8 / 7 */
  snprintf(path, sizeof path, "%s/figures/slices.gp", dir);
  char *gp = slurp(path);
  cr_assert_not_null(gp);
  cr_assert(strstr(gp, "47.08571429 with lines"), "GES mean line");
  cr_assert(strstr(gp, "52.97142857 with lines"), "rigid mean line");
  free(gp);
  free(dat);
  free(html);
}

Test(report_slices, without_gnuplot_table_and_slices)
{
  setenv("GESOPT_GNUPLOT", "none", 1);
  char dir[64];
  slices_fixture(dir, sizeof dir);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "<b>Warning:</b> no gnuplot figures"));
  cr_assert(strstr(html, "<p class=\"warn\">No figure (slice loads)"));
  cr_assert(strstr(html, "<td class=\"n\">1.3019</td>"));
  /* per-slice table: slice 0 at -3.2571 mm (= -3.8 + 0.5 x 7.6/7), slice 6 at +3.2571 */
  cr_assert(strstr(html, "<tr><td class=\"n\">0</td><td class=\"n\">-0.4286</td><td class=\"n\">-3.2571</td>"
                         "<td class=\"n\">61.3</td><td class=\"n\">12.3</td></tr>"));
  cr_assert(strstr(html, "<tr><td class=\"n\">6</td><td class=\"n\">0.4286</td><td class=\"n\">3.2571</td>"
                         "<td class=\"n\">58.7</td><td class=\"n\">18.9</td></tr>"));
  cr_assert(!exists(dir, "figures/slices.dat"));
  free(html);
}

/* No simulation in the folder: the quasi-static distribution of the
 * design at the operating point, symmetric in the planar model. */
Test(report_slices, quasi_static_planar_symmetric)
{
  if (!have_gnuplot()) cr_skip_test("gnuplot is not installed");
  setenv("GESOPT_GNUPLOT", "gnuplot", 1);
  const char *files[] = {"config.json", "best.json"};
  char dir[64];
  fixture("optimise", files, 2, dir, sizeof dir);
  char *html = report_of(dir);
  cr_assert(strstr(html, "quasi-static equilibrium of the design above at the operating point (1000 N, 10000 r/min"));
  cr_assert(strstr(html, "the distribution is symmetric about the roller centre"));
  char path[512];
  snprintf(path, sizeof path, "%s/figures/slices.dat", dir);
  char *dat = slurp(path);
  cr_assert_not_null(dat);
  double row[64][4];
  int n = dat_rows(dat, row, 64);
  cr_assert_eq(n, 10, "model.slices of the fixture: %d rows", n);
  double sum_g = 0.0;
  for (int k = 0; k < n; k++) {
    cr_assert_float_eq(row[k][0], -3.8 + (k + 0.5) * 0.76, 1e-9);
    for (int c = 2; c < 4; c++)
      cr_assert_float_eq(row[k][c], row[n - 1 - k][c], 1e-9 * (1.0 + row[k][c]), "q_%d vs q_%d", k, n - 1 - k);
    sum_g += row[k][2];
  }
  cr_assert(sum_g > 0.0, "the most loaded roller carries load");
  /* the crowned roller carries least at its ends: ratio < 1 on both */
  cr_assert(row[0][2] < sum_g / n && row[0][3] < row[4][3]);
  free(dat);
  free(html);
}

/* ---- the constraint tables ---------------------------------------------- */

static double cfg_num(const json_t *cfg, const char *sec, const char *key)
{
  const json_t *v = json_object_get(json_object_get(cfg, sec), key);
  cr_assert(json_is_number(v), "config.json %s.%s", sec, key);
  return json_number_value(v);
}

/* Rewrite DIR/best.json with its design's H' and its stress constraint
 * stated at value (MPa) against its own limit: margin, pass and g as
 * con_describe writes them. */
static void edit_best(const char *dir, double Hp_mm, double value)
{
  char path[512];
  snprintf(path, sizeof path, "%s/best.json", dir);
  json_error_t je;
  json_t *b = json_load_file(path, 0, &je);
  cr_assert_not_null(b, "%s", je.text);
  json_object_set_new(json_object_get(b, "design"), "groove_gap_mm", json_real(Hp_mm));
  json_t *s = json_object_get(json_object_get(b, "constraints"), "stress");
  const double limit = json_number_value(json_object_get(s, "limit"));
  json_object_set_new(s, "value", json_real(value));
  json_object_set_new(s, "margin_percent", json_real(100.0 * (limit - value) / limit));
  json_object_set_new(s, "pass", json_boolean(value <= limit));
  json_object_set_new(s, "g", json_real(value / limit - 1.0));
  cr_assert_eq(json_dump_file(b, path, JSON_INDENT(2)), 0);
  json_decref(b);
}

/* The design section's table: the geometric constraints of the fixture's
 * best design (n 22, H 0.4512 mm, H' 1.0875 mm, alpha 2.6125 deg) against
 * their closed forms (constraints.h) from config.json's values, worked out
 * here: span alpha n / 2 pi against 1, fit R + H/2 + H' against D_o/2 -
 * min_wall with R = D_i/2 + t_s + H' + H/2, gap H' against min_gap,
 * thickness H against min_thickness; margins 100 (limit - value) / limit
 * for an upper limit, 100 (value - limit) / limit for a lower one.  The
 * summary's table states best.json's own check: its stress limit is the
 * config's allowable / safety factor, its margin 100 (limit - value) /
 * limit of the stated value.  Then an H' below min_gap and a stated stress
 * of 1.25 x the limit: the gap row, the design and the summary FAIL. */
Test(report_constraints, tables_against_hand_values)
{
  const char *files[] = {"config.json", "best.json", "history.csv"};
  char dir[64];
  fixture("optimise", files, 3, dir, sizeof dir);
  setenv("GESOPT_GNUPLOT", "/nonexistent/gnuplot", 1);
  char cpath[128];
  snprintf(cpath, sizeof cpath, "%s/config.json", dir);
  json_error_t je;
  json_t *cfg = json_load_file(cpath, 0, &je);
  cr_assert_not_null(cfg, "%s", je.text);
  const double n = 22, H = 0.4512, a = 2.6125 * M_PI / 180.0;
  const double Di = cfg_num(cfg, "ges", "bore_mm"), Do = cfg_num(cfg, "ges", "outside_diameter_mm");
  const double ts = cfg_num(cfg, "ges", "sleeve_thickness_mm");
  const double wall = cfg_num(cfg, "design", "min_wall_mm"), gap = cfg_num(cfg, "design", "min_gap_mm");
  const double thick = cfg_num(cfg, "design", "min_thickness_mm");
  const double allow = cfg_num(cfg, "ges", "allowable_stress_MPa") / cfg_num(cfg, "design", "safety_factor");
  json_decref(cfg);

  for (int pass = 0; pass < 2; pass++) {
    const double Hp = pass == 0 ? 1.0875 : 0.25, sv = pass == 0 ? 314.6667 : 1.25 * allow;
    if (pass == 1) edit_best(dir, Hp, sv);
    char *html = report_of(dir);
    const double R = Di / 2 + ts + Hp + H / 2;
    const double value[4] = {a * n / (2 * M_PI), R + H / 2 + Hp, Hp, H};
    const double limit[4] = {1.0, Do / 2 - wall, gap, thick};
    const int upper[4] = {1, 1, 0, 0};
    const char *name[4] = {"span", "fit", "gap", "thickness"}, *unit[4] = {"-", "mm", "mm", "mm"};
    for (int i = 0; i < 4; i++) {
      const double m = 100.0 * (upper[i] ? limit[i] - value[i] : value[i] - limit[i]) / limit[i];
      char row[512];
      snprintf(row, sizeof row,
               "<tr><td>%s</td><td class=\"n\">%.4g</td><td class=\"n\">%.4g</td><td>%s</td>"
               "<td>geometry (no load)</td><td class=\"n\">%+.2f</td><td>%s",
               name[i], value[i], limit[i], unit[i], m, m >= 0.0 ? "pass" : "<b>FAIL</b>");
      cr_expect_not_null(strstr(html, row), "design section lacks %s", row);
    }
    cr_expect_not_null(strstr(html, pass == 0 ? "<p>Design feasible.</p>" : "<p>Design <b>infeasible</b>.</p>"));
    char row[512];
    snprintf(row, sizeof row, "<td>%.4g</td><td>%.4g</td><td>MPa</td><td>static, ", sv, allow);
    const char *at = strstr(html, row);
    cr_expect_not_null(at, "summary lacks the stress row %s", row);
    const double ms = 100.0 * (allow - sv) / allow;
    snprintf(row, sizeof row, "</td><td>%+.2f</td><td class=\"%s\">%s</td></tr>", ms,
             ms >= 0 ? "pass" : "fail", ms >= 0 ? "pass" : "FAIL");
    cr_expect(at && strstr(at, row) && strstr(at, row) < strstr(at, "</table>"),
              "summary's stress row lacks %s", row);
    cr_expect_not_null(strstr(html, pass == 0 ? "Every constraint passes under the design's own model form."
                                              : "The design FAILS at least one constraint under its own "
                                                "model form."));
    free(html);
  }
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}
