/*
 * test_outputs.c - issue 17: outputs an engineer can act on.
 *
 *   consistency:  one value per quantity: the same design and load give the
 *                  same beam stress and static deflection in stiffness,
 *                  static, the constraint check (best.json, history.csv)
 *                  and the report (docs/model.md section 14);
 *   ranges:       a unit slip (metres into a mm key) exits 2 naming the
 *                  range and the slip;
 *   summary:      the report opens with id="summary" and states the
 *                  verdict in words and dB re 9.81e-3 m/s^2;
 *   help:         --version, `help COMMAND`, every option of every command
 *                  with its default, the man page;
 *   exit_codes:   0 / 2 of every command on --help, bad options, missing
 *                  files and unit slips (README);
 *   progress:     one line format with count, rate and ETA on stderr, line
 *                  by line when not a terminal, --quiet, the --jobs warning;
 *   provenance:   version, commit, date, host, the full command line and
 *                  the config hash in log.txt, provenance.json, the report.
 * No level the model decides is pinned: only names, units, identities and
 * exit codes.
 */
#include "cli/help.h"
#include "io/config.h"
#include "io/config_ranges.h"
#include "optim/constraints.h"
#include "report/report.h"
#include "report/summary.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *gesopt(void)
{
  const char *g = getenv("GESOPT");
  return g && *g ? g : "./build/gesopt";
}

static char *slurp_file(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  cr_assert_not_null(b);
  size_t got = fread(b, 1, (size_t)n, f);
  b[got] = '\0';
  fclose(f);
  return b;
}

typedef struct run_out {
  int status;
  char *out, *err;
} run_out;

/* gesopt ARGS (a shell word list), stdout and stderr captured. */
static void run(run_out *r, const char *args)
{
  char tmpl[] = "/tmp/gesopt_outputs_XXXXXX";
  cr_assert_not_null(mkdtemp(tmpl));
  char cmd[4096], po[128], pe[128];
  snprintf(po, sizeof po, "%s/out", tmpl);
  snprintf(pe, sizeof pe, "%s/err", tmpl);
  snprintf(cmd, sizeof cmd, "%s %s >%s 2>%s", gesopt(), args, po, pe);
  int st = system(cmd);
  cr_assert(WIFEXITED(st), "%s", cmd);
  r->status = WEXITSTATUS(st);
  r->out = slurp_file(po);
  r->err = slurp_file(pe);
  remove(po);
  remove(pe);
  rmdir(tmpl);
}

static void run_free(run_out *r)
{
  free(r->out);
  free(r->err);
}

static double jpath(const json_t *j, const char *a, const char *b)
{
  const json_t *o = b ? json_object_get(json_object_get(j, a), b) : json_object_get(j, a);
  cr_assert(json_is_number(o), "no number at %s%s%s", a, b ? "." : "", b ? b : "");
  return json_number_value(o);
}

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

/* ------------------------------------------------------------------------ */

Test(consistency, beam_stress_and_deflection_everywhere, .timeout = 60)
{
  run_out s, q;
  run(&s, "stiffness configs/default.yaml --json");
  cr_assert_eq(s.status, 0, "%s", s.err);
  run(&q, "static configs/default.yaml --json");
  cr_assert_eq(q.status, 0, "%s", q.err);
  json_t *js = json_loads(s.out, 0, NULL), *jq = json_loads(q.out, 0, NULL);
  cr_assert_not_null(js);
  cr_assert_not_null(jq);

  /* the flexible-ring stress of stiffness is static's at the same load
   * and speed (10 significant digits printed) */
  cr_expect_lt(rel(jpath(js, "beam_stress_flexible_ring_MPa", NULL),
                   jpath(jq, "beam_stress_flexible_ring_MPa", NULL)), 1e-9);
  /* the checked stress is the larger of the two definitions */
  double rr = jpath(js, "beam_stress_rigid_ring_MPa", NULL), fr = jpath(js, "beam_stress_flexible_ring_MPa", NULL);
  cr_expect_lt(rel(jpath(js, "beam_stress_checked_MPa", NULL), fmax(rr, fr)), 1e-12);

  /* at the largest envelope load: what the constraint check (best.json's
   * constraints.beam_stress_checked_MPa / static_deflection_um, history.csv)
   * computes */
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("configs/default.yaml", NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  double fmax_load = p.operating.radial_load;
  for (int i = 0; i < p.envelope.count; i++)
    if (p.envelope.point[i].radial_load > fmax_load) fmax_load = p.envelope.point[i].radial_load;
  con_values cv;
  cr_assert_eq(con_evaluate(&p, fmax_load, opt_static_ges, NULL, &cv, &e), GS_OK, "%s", e.msg);
  cr_expect_lt(rel(jpath(js, "at_max_envelope_load", "beam_stress_checked_MPa"), cv.st.stress_max * 1e-6), 1e-9);
  cr_expect_lt(rel(jpath(js, "at_max_envelope_load", "static_deflection_um"), cv.st.deflection * 1e6), 1e-9);
  cr_expect_lt(rel(jpath(js, "at_max_envelope_load", "design_stress_MPa"),
                   cv.st.stress_max * p.design.dynamic_factor * 1e-6), 1e-9);
  const json_t *g = json_object_get(json_object_get(json_object_get(js, "at_max_envelope_load"), "constraints"), "stress");
  cr_expect_lt(fabs(json_number_value(json_object_get(g, "g")) - cv.g[CON_STRESS]), 1e-9);

  /* the report's design table prints the same checked values */
  char dir[] = "/tmp/gesopt_consist_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char path[256];
  snprintf(path, sizeof path, "%s/config.json", dir);
  json_t *cfg = cfg_to_json(&p);
  cr_assert_eq(json_dump_file(cfg, path, JSON_INDENT(2) | JSON_REAL_PRECISION(17)), 0);
  json_decref(cfg);
  setenv("GESOPT_GNUPLOT", "none", 1);
  cr_assert_eq(report_write(dir, &e), GS_OK, "%s", e.msg);
  snprintf(path, sizeof path, "%s/report.html", dir);
  char *html = slurp_file(path);
  cr_assert_not_null(html);
  char want[128];
  snprintf(want, sizeof want, "beam stress (checked)</th><td class=\"n\">%.2f</td>", cv.st.stress_max * 1e-6);
  cr_expect(strstr(html, want) != NULL, "report lacks '%s'", want);
  snprintf(want, sizeof want, "static deflection (checked)</th><td class=\"n\">%.3f</td>", cv.st.deflection * 1e6);
  cr_expect(strstr(html, want) != NULL, "report lacks '%s'", want);
  free(html);
  remove(path);
  snprintf(path, sizeof path, "%s/config.json", dir);
  remove(path);
  snprintf(path, sizeof path, "%s/figures", dir);
  rmdir(path);
  rmdir(dir);
  json_decref(js);
  json_decref(jq);
  run_free(&s);
  run_free(&q);
}

/* ------------------------------------------------------------------------ */

Test(ranges, unit_slip_exits_2_with_range_and_slip)
{
  run_out r;
  run(&r, "stiffness configs/default.yaml --set ges.beam_thickness_mm=0.4e-3");
  cr_expect_eq(r.status, 2);
  cr_expect(strstr(r.err, "ges.beam_thickness_mm = 0.0004: expected 0.05–10 mm; a value in metres?") != NULL,
            "%s", r.err);
  run_free(&r);
  /* a slip that also breaks the consistency checks is named first */
  run(&r, "static configs/default.yaml --set bearing.pitch_diameter_mm=0.065");
  cr_expect_eq(r.status, 2);
  /* (the line put on the --set that wrote the value, issue 36 item 13) */
  cr_expect(strstr(r.err, "gesopt static: --set bearing.pitch_diameter_mm=0.065: "
                          "bearing.pitch_diameter_mm = 0.065: expected 10–1000 mm; a value in "
                          "metres?") == r.err, "%s", r.err);
  run_free(&r);
  run(&r, "simulate configs/default.yaml --set ges.transition_angle_deg=0.0436 --json");
  cr_expect_eq(r.status, 2);
  cr_expect(strstr(r.err, "a value in radians?") != NULL, "%s", r.err);
  run_free(&r);
}

Test(ranges, defaults_and_shipped_configs_are_plausible)
{
  const char *files[] = {"configs/default.yaml", "configs/quick.yaml"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    gs_params p;
    gs_error e;
    cr_assert_eq(cfg_load(files[i], NULL, 0, &p, &e), GS_OK, "%s", e.msg);
    cr_expect_eq(cfg_check_plausible(&p, &e), GS_OK, "%s: %s", files[i], e.msg);
  }
  /* every row names a key of the schema, and a range inside it */
  size_t n;
  const cfg_range *t = cfg_ranges(&n);
  gs_params p;
  cfg_defaults(&p);
  for (size_t i = 0; i < n; i++) {
    double v;
    gs_error e;
    cr_expect_eq(cfg_get(&p, t[i].key, &v, &e), GS_OK, "%s: %s", t[i].key, e.msg);
    cr_expect_lt(t[i].lo, t[i].hi, "%s", t[i].key);
  }
}

Test(ranges, every_slip_in_one_message)
{
  gs_params p;
  gs_error e;
  const char *sets[] = {"ges.groove_gap_mm=0.0012", "cage.pocket_clearance_mm=0.0002"};
  cr_assert_eq(cfg_load("configs/default.yaml", sets, 2, &p, &e), GS_OK, "%s", e.msg);
  cr_expect_eq(cfg_check_plausible(&p, &e), GS_EINPUT);
  cr_expect(strstr(e.msg, "ges.groove_gap_mm = 0.0012: expected 0.05–10 mm; a value in metres?") != NULL, "%s", e.msg);
  cr_expect(strstr(e.msg, "cage.pocket_clearance_mm = 0.0002: expected 0.005–3 mm; a value in metres?") != NULL,
            "%s", e.msg);
}

/* ------------------------------------------------------------------------ */

/* copy the fixture folder FIX into a fresh folder; returns its path */
static void copy_fixture(const char *fix, char *dir)
{
  cr_assert_not_null(mkdtemp(dir));
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "cp -r tests/fixtures/report/%s/. %s/", fix, dir);
  cr_assert_eq(system(cmd), 0);
}

static void rm_rf(const char *dir)
{
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  cr_expect_eq(system(cmd), 0);
}

Test(summary, optimise_report_opens_with_the_verdict)
{
  char dir[] = "/tmp/gesopt_summary_XXXXXX";
  copy_fixture("optimise", dir);
  setenv("GESOPT_GNUPLOT", "none", 1);
  gs_error e;
  cr_assert_eq(report_write(dir, &e), GS_OK, "%s", e.msg);
  char path[256];
  snprintf(path, sizeof path, "%s/report.html", dir);
  char *h = slurp_file(path);
  cr_assert_not_null(h);
  const char *first = strstr(h, "<section");
  cr_assert_not_null(first);
  cr_expect(strncmp(first, "<section id=\"summary\">", 22) == 0, "first section: %.60s", first);
  /* the headline is best.json's envelope verdict, as written */
  const char *v = strstr(first, "class=\"verdict");
  cr_assert_not_null(v);
  cr_expect(strncmp(v, "class=\"verdict headline pass\"", 29) == 0, "%.60s", v);
  cr_expect(strstr(v, "Over the envelope (4 operating points, 8-revolution window) the chosen "
                      "design is quieter than the rigid support by 5.10 dB.") != NULL, "%.300s", v);
  cr_expect(strstr(h, "dB re 9.81e-3 m/s&sup2;") != NULL);
  cr_expect(strstr(h, "<h3>Constraints</h3>") != NULL);
  cr_expect(strstr(h, "<h3>Not explored</h3>") != NULL);
  /* the nav links only to sections the folder has */
  cr_expect(strstr(h, "href=\"#sweep\"") == NULL);
  cr_expect(strstr(h, "href=\"#envelope\"") == NULL);
  free(h);
  rm_rf(dir);
}

Test(summary, simulate_report_states_the_level_and_the_reference)
{
  char dir[] = "/tmp/gesopt_summary_XXXXXX";
  copy_fixture("simulate", dir);
  setenv("GESOPT_GNUPLOT", "none", 1);
  gs_error e;
  cr_assert_eq(report_write(dir, &e), GS_OK, "%s", e.msg);
  char path[256];
  snprintf(path, sizeof path, "%s/report.html", dir);
  char *h = slurp_file(path);
  cr_assert_not_null(h);
  const char *first = strstr(h, "<section");
  cr_assert_not_null(first);
  cr_expect(strncmp(first, "<section id=\"summary\">", 22) == 0, "first section: %.60s", first);
  cr_expect(strstr(h, "no verdict against the rigid support") != NULL);
  cr_expect(strstr(h, "dB re 9.81e-3 m/s&sup2;") != NULL);
  cr_expect(strstr(h, "<svg") != NULL, "the spectrum figure is drawn without gnuplot");
  free(h);
  rm_rf(dir);
}

/* ------------------------------------------------------------------------ */

Test(help, version_names_the_commit)
{
  run_out r;
  run(&r, "--version");
  cr_expect_eq(r.status, 0);
  cr_expect(strncmp(r.out, "gesopt ", 7) == 0, "%s", r.out);
  cr_expect(strstr(r.out, "(commit ") != NULL, "%s", r.out);
  run_free(&r);
}

Test(help, every_option_of_every_command_with_its_default, .timeout = 60)
{
  int n;
  const cli_help_command *t = cli_help_commands(&n);
  cr_assert_geq(n, 9);
  for (int i = 0; i < n; i++) {
    char args[128];
    run_out h, via, bad;
    snprintf(args, sizeof args, "%s --help", t[i].name);
    run(&h, args);
    cr_expect_eq(h.status, 0, "%s", args);
    snprintf(args, sizeof args, "help %s", t[i].name);
    run(&via, args);
    cr_expect_eq(via.status, 0, "%s", args);
    cr_expect_str_eq(h.out, via.out, "gesopt help %s differs from --help", t[i].name);
    /* each option of the command's own usage line (printed on bad usage)
     * is in the help, with a default (all but --help) */
    snprintf(args, sizeof args, "%s --no-such-option", t[i].name);
    run(&bad, args);
    cr_expect_eq(bad.status, 2, "%s", args);
    for (const char *s = strstr(bad.err, "usage:"); s && (s = strstr(s, "--")); s += 2) {
      char opt[32];
      size_t k = 0;
      while (k + 1 < sizeof opt && (s[k] == '-' || (s[k] >= 'a' && s[k] <= 'z'))) {
        opt[k] = s[k];
        k++;
      }
      opt[k] = '\0';
      if (k <= 2 || strcmp(opt, "--no-such-option") == 0) continue;
      char line[64];
      snprintf(line, sizeof line, "\n  %s", opt);
      cr_expect(strstr(h.out, line) != NULL, "%s --help lacks %s", t[i].name, opt);
    }
    for (int k = 0; k < CLI_HELP_MAX_OPTIONS && t[i].opt[k].name; k++) {
      if (strcmp(t[i].opt[k].name, "--help") == 0) continue;
      cr_expect(t[i].opt[k].def && *t[i].opt[k].def, "%s %s has no default", t[i].name, t[i].opt[k].name);
    }
    if (t[i].opt[1].name) cr_expect(strstr(h.out, "Default:") != NULL, "%s", t[i].name);
    run_free(&h);
    run_free(&via);
    run_free(&bad);
  }
  run_out r;
  run(&r, "help static");
  cr_expect(strstr(r.out, "--fr NEWTON") != NULL);
  run_free(&r);
  run(&r, "help no-such-command");
  cr_expect_eq(r.status, 2);
  run_free(&r);
}

Test(help, man_page_from_the_same_text)
{
  run_out r;
  run(&r, "help --man");
  cr_expect_eq(r.status, 0);
  cr_expect(strncmp(r.out, ".TH GESOPT 1", 12) == 0, "%.40s", r.out);
  int n;
  const cli_help_command *t = cli_help_commands(&n);
  for (int i = 0; i < n; i++) {
    char ss[64];
    snprintf(ss, sizeof ss, ".SS %s\n", t[i].name);
    cr_expect(strstr(r.out, ss) != NULL, "man page lacks %s", t[i].name);
  }
  cr_expect(strstr(r.out, "\\-\\-fr") != NULL);
  run_free(&r);
}

/* ------------------------------------------------------------------------ */

Test(exit_codes, every_command, .timeout = 60)
{
  int n;
  const cli_help_command *t = cli_help_commands(&n);
  for (int i = 0; i < n; i++) {
    const char *c = t[i].name;
    struct { const char *fmt; int want; } cases[] = {
      {"%s --help", 0},
      {"%s --no-such-option", 2},
      {"%s", 2},                                  /* no operand */
      {"%s tests/no/such/file.yaml", 2},          /* missing file / folder */
      {"%s configs/default.yaml --set ges.beam_thickness_mm=0.4e-3", 2}, /* unit slip */
      {"%s configs/default.yaml --set ges.no_such_key=1", 2},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
      if (strcmp(c, "report") == 0 && k >= 4) continue; /* report takes a folder, no config */
      if (strcmp(c, "sweep") == 0 && k >= 4) continue;  /* needs --vary first: below */
      char args[256];
      snprintf(args, sizeof args, cases[k].fmt, c);
      run_out r;
      run(&r, args);
      cr_expect_eq(r.status, cases[k].want, "gesopt %s: exit %d, expected %d\n%s", args, r.status,
                   cases[k].want, r.err);
      run_free(&r);
    }
  }
  run_out r;
  run(&r, "sweep configs/default.yaml --vary ges.beam_thickness_mm=0.4e-3,0.5e-3 --set ges.beam_thickness_mm=0.4e-3");
  cr_expect_eq(r.status, 2, "%s", r.err);
  run_free(&r);
  run(&r, "no-such-command");
  cr_expect_eq(r.status, 2);
  run_free(&r);
  run(&r, "");
  cr_expect_eq(r.status, 2);
  run_free(&r);
}

/* ------------------------------------------------------------------------ */

Test(progress, lines_when_not_a_terminal_quiet_and_jobs_warning, .timeout = 60)
{
  char dir[] = "/tmp/gesopt_progress_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char args[512];
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  snprintf(args, sizeof args, "sweep configs/quick.yaml --vary ges.arc_count=20,24 --out %s/a --jobs 99", dir);
  run_out r;
  run(&r, args);
  cr_expect_eq(r.status, 0, "%s", r.err);
  /* two GES points and one rigid run: the rigid support is the same at
   * both arc counts, so it is asked for once */
  cr_expect(strstr(r.err, "gesopt sweep: sweep 3/3 (100 %)") != NULL, "%s", r.err);
  cr_expect(strstr(r.err, " s each  ETA ") != NULL, "%s", r.err);
  cr_expect(strstr(r.err, "\r") == NULL, "a pipe gets whole lines");
  cr_expect(strstr(r.err, "--jobs 99 exceeds the") != NULL, "%s", r.err);
  run_free(&r);
  snprintf(args, sizeof args, "sweep configs/quick.yaml --vary ges.arc_count=20,24 --out %s/b --quiet", dir);
  run(&r, args);
  cr_expect_eq(r.status, 0, "%s", r.err);
  cr_expect(strstr(r.err, "ETA") == NULL, "%s", r.err);
  run_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  rm_rf(dir);
}

Test(provenance, log_json_and_report, .timeout = 120)
{
  char dir[] = "/tmp/gesopt_prov_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char args[512], path[600];
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  setenv("GESOPT_GNUPLOT", "none", 1);
  snprintf(args, sizeof args, "optimise configs/quick.yaml --out %s/o --set design.max_evaluations=4 --quiet", dir);
  run_out r;
  run(&r, args);
  cr_expect_eq(r.status, 0, "%s", r.err);
  cr_expect(strstr(r.err, "wrote ") != NULL, "optimise says what it wrote: %s", r.err);
  snprintf(path, sizeof path, "%s/o/log.txt", dir);
  char *log = slurp_file(path);
  cr_assert_not_null(log);
  cr_expect(strstr(log, "provenance: gesopt ") != NULL, "%s", log);
  cr_expect(strstr(log, "(commit ") != NULL, "%s", log);
  cr_expect(strstr(log, "--set design.max_evaluations=4") != NULL, "%s", log);
  char out[256];
  snprintf(out, sizeof out, "--out %s/o", dir);
  cr_expect(strstr(log, out) != NULL, "%s", log);
  cr_expect(strstr(log, "config hash ") != NULL, "%s", log);
  free(log);
  snprintf(path, sizeof path, "%s/o/provenance.json", dir);
  json_t *pv = json_load_file(path, 0, NULL);
  cr_assert_not_null(pv);
  const char *keys[] = {"version", "commit", "date_utc", "host", "command_line", "config_hash"};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
    cr_expect(json_is_string(json_object_get(pv, keys[i])), "provenance.json lacks %s", keys[i]);
  json_decref(pv);
  snprintf(path, sizeof path, "%s/o/report.html", dir);
  char *h = slurp_file(path);
  cr_assert_not_null(h);
  cr_expect(strstr(h, "<h3>Provenance</h3>") != NULL);
  cr_expect(strstr(h, "--set design.max_evaluations=4") != NULL);
  free(h);
  run_free(&r);
  unsetenv("GESOPT_TEST_OBJECTIVE");
  rm_rf(dir);
}

/* the two level maps of an envelope share one colour scale, and the level
 * bar charts start below the lowest bar */
Test(summary, envelope_maps_share_a_colour_scale)
{
  if (system("command -v gnuplot >/dev/null 2>&1") != 0) cr_skip_test("gnuplot is not installed");
  char dir[] = "/tmp/gesopt_summary_XXXXXX";
  copy_fixture("studies", dir);
  setenv("GESOPT_GNUPLOT", "gnuplot", 1);
  gs_error e;
  cr_assert_eq(report_write(dir, &e), GS_OK, "%s", e.msg);
  char path[256];
  snprintf(path, sizeof path, "%s/figures/env_rigid.gp", dir);
  char *a = slurp_file(path);
  snprintf(path, sizeof path, "%s/figures/env_ges.gp", dir);
  char *b = slurp_file(path);
  cr_assert_not_null(a);
  cr_assert_not_null(b);
  const char *ra = strstr(a, "set cbrange ["), *rb = strstr(b, "set cbrange [");
  cr_assert_not_null(ra);
  cr_assert_not_null(rb);
  cr_expect(strncmp(ra, rb, (size_t)(strchr(ra, '\n') - ra)) == 0, "different scales");
  cr_expect(strstr(a, "with labels boxed") != NULL);
  snprintf(path, sizeof path, "%s/figures/env_bars.gp", dir);
  char *bars = slurp_file(path);
  cr_assert_not_null(bars);
  cr_expect(strstr(bars, "set yrange [") != NULL, "%s", bars);
  free(a);
  free(b);
  free(bars);
  unsetenv("GESOPT_GNUPLOT");
  rm_rf(dir);
}
