/*
 * test_report.c - the HTML design report (optim/report.h) from the small
 * fixture run folders in tests/fixtures/report/ (copied to a temporary
 * folder first): expected sections, figure SVGs inlined, well-formed HTML
 * (doctype, balanced tags for every tag the report emits, no external
 * URLs), the report without gnuplot (tables and the warning), the FNV-1a
 * store hash against the published test vectors, and the error paths.
 */
#include <criterion/criterion.h>

#include "cli.h"
#include "report.h"
#include "store.h"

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
  /* the cross-section + the points bar chart + the convergence plot */
  cr_assert_eq(count(html, "<svg"), 3, "%d svgs", count(html, "<svg"));
  cr_assert(strstr(html, "<svg class=\"xs\""));
  cr_assert(exists(dir, "figures/points.svg") && exists(dir, "figures/history.svg"));
  cr_assert(exists(dir, "figures/history.gp") && exists(dir, "figures/history.dat"));
  /* the penalised design (objective 231.7 dB) is left out of the plot */
  cr_assert(strstr(html, "1 infeasible or failed designs"));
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
  /* xs + sweep + 3 heat maps + bars + histogram + sensitivity */
  cr_assert_eq(count(html, "<svg"), 8, "%d svgs", count(html, "<svg"));
  const char *figs[] = {"sweep", "env_rigid", "env_ges", "env_reduction", "env_bars", "robust_hist",
                        "sensitivity"};
  for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++) {
    char name[64];
    snprintf(name, sizeof name, "figures/%s.svg", figs[i]);
    cr_assert(exists(dir, name), "%s missing", name);
  }
  /* 5 grid points x 2 supports, one not steady */
  cr_assert(strstr(html, "10 rows (grid points x supports), 10 valid, 9 steady"));
  /* mean reduction over the 5 points steady on both: 4.2 + 0.1 k, k = 0..4 */
  cr_assert(strstr(html, "over the 5 points where both are steady: 4.40 dB"));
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
  cr_assert_eq(count(html, "<svg"), 1);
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
  cr_assert_eq(count(html, "<svg"), 1, "only the drawing made without gnuplot");
  cr_assert(count(html, "<table") >= 4);
  cr_assert(strstr(html, "<td>ges.arc_count</td>") || strstr(html, "<th>ges.arc_count</th>"));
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
  cr_assert_eq(report_write("/nonexistent/folder", &e), GS_EIO);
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
  store_close(st);
  char *html = report_of(dir);
  assert_balanced(html);
  cr_assert(strstr(html, "Resolved configuration (store.sqlite (runs table))"));
  cr_assert(strstr(html, "<th>arc count n</th><td class=\"n\">22</td>"), "design section from the stored config");
  cr_assert(strstr(html, "FNV-1a 64 of store.sqlite"));
  free(cfg);
  free(html);
}
