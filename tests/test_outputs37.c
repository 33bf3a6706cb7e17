/*
 * test_outputs37.c - issue 37 (outputs 3: what a reviewer needs on one page,
 * one rule per flag, figures that read at a glance).  Each test names the
 * item it covers and checks it against values computed here from the
 * files the run wrote, not against the code's own words:
 *
 *   verdict words       one word per kind ("indistinguishable"); an old
 *                       best.json's "no_difference" still reads
 *   caution             settings coarser than the converged defaults
 *                       (16 slices, an 8-revolution window) are named;
 *                       none at the defaults; simulate --json and
 *                       best.json carry verdict.caution
 *   form points         best.json form_spread[].points: one per envelope
 *                       point, D = level - the point's rigid level, its
 *                       kind by the scatter; form_spread[].constraints
 *   first screen        the report's summary: the verdict, whose it is,
 *                       the spread (min and max of D over the forms), the
 *                       candidates and ties, the constraints under every
 *                       form, in that order and before the tables
 *   progress            each stage against its own budget, the spread's
 *                       runs counted, never "ETA ?" nor "-0 %"
 *   forms report        `forms --out DIR` writes DIR/report.html, whose
 *                       headline is the spread of "the design"
 *   usage lines         every option of the help table is in the usage
 *                       line a bad option prints
 *   figures             the spectra of both supports on one dB scale, the
 *                       rigid support's beam quantities n/a, cage slip in %
 *   ties, constraints   the first screen's blocks on best.json numbers of
 *                       the make-run (a tie within the scatter) and of the
 *                       cut-down rotor (13.7 % < 15 % under radial)
 */
#include "helpers.h"
#include "cli/help.h"
#include "cli/progress.h"
#include "io/config.h"
#include "optim/verdict.h"
#include "report/report_impl.h"

#include <criterion/criterion.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static char *o37_tmpdir(void)
{
  char *d = strdup("/tmp/gesopt_o37_XXXXXX");
  cr_assert_not_null(d);
  cr_assert_not_null(mkdtemp(d));
  return d;
}

static void o37_rmrf(const char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

/* Run `sh -c CMD` in DIR with the binary as $G; its exit status. */
static int o37_sh(const char *dir, const char *cmd)
{
  char *abs = realpath(helpers_gesopt(), NULL);
  cr_assert_not_null(abs, "no binary %s", helpers_gesopt());
  char full[4096];
  snprintf(full, sizeof full, "cd '%s' && G='%s' && %s", dir, abs, cmd);
  free(abs);
  int st = system(full);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

/* DIR/NAME as JSON (asserted). */
static json_t *o37_json(const char *dir, const char *name)
{
  char p[1600];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  json_error_t je;
  json_t *j = json_load_file(p, 0, &je);
  cr_assert_not_null(j, "%s: %s", p, je.text);
  return j;
}

static char *o37_slurp(const char *dir, const char *name)
{
  char p[1600];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return helpers_slurp(p, NULL);
}

/* ---- verdict words and the caution (optim/verdict.h) ------------------- */

Test(issue37, one_word_per_verdict_kind)
{
  cr_expect_str_eq(verdict_name(VERDICT_SAME), "indistinguishable");
  cr_expect_str_eq(verdict_word(VERDICT_SAME), verdict_name(VERDICT_SAME));
  cr_expect_eq(verdict_kind_from_name("indistinguishable"), VERDICT_SAME);
  cr_expect_eq(verdict_kind_from_name("no_difference"), VERDICT_SAME, "a best.json before issue 37");
}

Test(issue37, caution_names_the_coarser_settings)
{
  gs_params p;
  cfg_defaults(&p);
  char w[400];
  cr_expect_eq(verdict_caution(&p, w, sizeof w), 0);
  cr_expect_str_eq(w, "");
  /* configs/default.yaml's converged settings: 16 slices, an 8-revolution
   * window (docs/validation.md section 1.2) */
  p.model.slices = 4;
  p.steady.measure_revolutions = 2.0;
  cr_expect_eq(verdict_caution(&p, w, sizeof w), 2);
  cr_expect(strstr(w, "4 slices against 16") != NULL, "%s", w);
  cr_expect(strstr(w, "a 2-revolution window against 8") != NULL, "%s", w);
  cr_expect(strstr(w, "--convergence") != NULL, "%s", w);
  /* finer than the defaults is no caution */
  cfg_defaults(&p);
  p.model.slices = 32;
  p.steady.measure_revolutions = 12.0;
  cr_expect_eq(verdict_caution(&p, w, sizeof w), 0, "%s", w);
}

/* simulate --support both --json at configs/quick.yaml's 6 slices and
 * 2-revolution window: verdict.caution names both; the report of the same
 * run draws both spectra on one dB scale, states cage slip in % and the
 * rigid support's beam quantities as n/a. */
Test(issue37, simulate_caution_and_one_spectrum_scale, .timeout = 120)
{
  char *dir = o37_tmpdir();
  cr_assert_eq(o37_sh(dir, "cd - >/dev/null && $G simulate configs/quick.yaml --support both --out "
                           "\"$OLDPWD/s\" --json --quiet >\"$OLDPWD/out.json\" 2>\"$OLDPWD/err\""),
               0);
  json_t *j = o37_json(dir, "out.json");
  const json_t *c = json_object_get(json_object_get(j, "verdict"), "caution");
  cr_assert(json_is_string(c), "verdict.caution is not words");
  cr_expect(strstr(json_string_value(c), "6 slices against 16") != NULL, "%s", json_string_value(c));
  cr_expect(strstr(json_string_value(c), "a 2-revolution window against 8") != NULL, "%s",
            json_string_value(c));
  json_decref(j);
  char sdir[700];
  snprintf(sdir, sizeof sdir, "%s/s", dir);
  char *html = o37_slurp(sdir, "report.html");
  cr_assert_not_null(html);
  cr_expect(strstr(html, "Caution: these settings are coarser") != NULL, "no caution in the report");
  /* cage slip in % of the summary's fraction */
  json_t *sg = o37_json(sdir, "ges/summary.json");
  char want[128];
  snprintf(want, sizeof want, "<td>%.3f</td>", 100.0 * json_number_value(json_object_get(sg, "cage_slip")));
  cr_expect(strstr(html, "<th>cage slip (%)</th>") != NULL);
  cr_expect(strstr(html, want) != NULL, "no slip cell %s", want);
  json_decref(sg);
  cr_expect(strstr(html, "<th>GES deflection (outer ring translation, dynamic)</th><td>n/a") != NULL,
            "the rigid support's GES deflection is not n/a");
  free(html);
  /* both spectra on the same y-range, in dB */
  char *gg = o37_slurp(sdir, "figures/spectrum_ges.gp"), *gr = o37_slurp(sdir, "figures/spectrum_rigid.gp");
  if (gg && gr) {
    const char *yg = strstr(gg, "set yrange ["), *yr = strstr(gr, "set yrange [");
    cr_assert(yg && yr, "no y-range");
    cr_expect(strncmp(yg, yr, (size_t)(strchr(yg, '\n') - yg)) == 0, "two scales: %.40s / %.40s", yg, yr);
    cr_expect(strstr(gg, "ylabel 'amplitude (dB re 9.81e-3 m/s^2)'") != NULL);
    /* the top is the larger support's peak, rounded up to 10 dB */
    double top = 0.0;
    const char *sub[2] = {"ges", "rigid"};
    for (int k = 0; k < 2; k++) {
      char sp[1600];
      snprintf(sp, sizeof sp, "%s/%s/spectrum.csv", sdir, sub[k]);
      FILE *f = fopen(sp, "r");
      cr_assert_not_null(f);
      char line[256];
      while (fgets(line, sizeof line, f)) {
        char *e;
        strtod(line, &e);
        if (*e != ',') continue;
        top = fmax(top, strtod(e + 1, NULL));
      }
      fclose(f);
    }
    const double top_dB = 10.0 * ceil(2.0 * log10(top / 9.81e-3) + 0.05);
    double lo = 0.0, hi = 0.0;
    cr_assert_eq(sscanf(yg, "set yrange [%lf:%lf]", &lo, &hi), 2);
    cr_expect_float_eq(hi, top_dB, 1e-9);
    cr_expect_float_eq(lo, top_dB - 60.0, 1e-9);
  }
  free(gg);
  free(gr);
  o37_rmrf(dir);
  free(dir);
}

/* ---- an optimise run: best.json and the first screen ---------------------- */

static double o37_num(const json_t *o, const char *k)
{
  const json_t *v = json_object_get(o, k);
  cr_assert(json_is_number(v), "no number %s", k);
  return json_number_value(v);
}

Test(issue37, optimise_form_points_first_screen_and_progress, .timeout = 240)
{
  char *dir = o37_tmpdir();
  cr_assert_eq(o37_sh(dir, "printf 'model:\\n  slices: 4\\ndesign:\\n  screen_designs: 17\\n"
                           "  search_designs: 5\\n  confirm_count: 2\\n' > t.yaml && "
                           "GESOPT_TEST_OBJECTIVE=1 $G optimise t.yaml --out run >run.out 2>run.err"),
               0);
  char run[700];
  snprintf(run, sizeof run, "%s/run", dir);
  json_t *b = o37_json(run, "best.json");
  const json_t *v = json_object_get(b, "verdict");
  const json_t *vp = json_object_get(v, "points");
  const size_t np = json_array_size(vp);
  cr_assert_gt(np, 1);
  const double S = o37_num(v, "scatter_dB");
  /* the caution: 4 slices against the defaults' 16 */
  const json_t *c = json_object_get(v, "caution");
  cr_assert(json_is_string(c));
  cr_expect(strstr(json_string_value(c), "4 slices against 16") != NULL, "%s", json_string_value(c));
  /* every form at every envelope point */
  const json_t *fs = json_object_get(b, "form_spread");
  cr_assert_eq(json_array_size(fs), (size_t)GES_FORM_COUNT);
  json_t *cfg = o37_json(run, "config.json");
  const double dyn = o37_num(json_object_get(cfg, "design"), "dynamic_factor");
  json_decref(cfg);
  double dmin = INFINITY, dmax = -INFINITY;
  size_t i;
  const json_t *r;
  json_array_foreach(fs, i, r) {
    const json_t *pts = json_object_get(r, "points");
    cr_assert_eq(json_array_size(pts), np, "form %zu: %zu points", i, json_array_size(pts));
    for (size_t k = 0; k < np; k++) {
      const json_t *q = json_array_get(pts, k), *w = json_array_get(vp, k);
      cr_expect_eq(o37_num(q, "radial_load_N"), o37_num(w, "radial_load_N"));
      cr_expect_eq(o37_num(q, "speed_rpm"), o37_num(w, "speed_rpm"));
      const double d = o37_num(q, "level_dB") - o37_num(w, "rigid_level_dB");
      cr_expect_float_eq(o37_num(q, "difference_dB"), d, 1e-12);
      const char *kind = d < -S ? "quieter" : d > S ? "louder" : "indistinguishable";
      cr_expect_str_eq(json_string_value(json_object_get(q, "kind")), kind);
    }
    /* the form's constraints as best.json states them: the stress is the
     * dynamic factor times the form's checked static stress */
    const json_t *st = json_object_get(json_object_get(r, "constraints"), "stress");
    cr_assert_not_null(st, "form %zu has no constraints.stress", i);
    cr_expect_float_eq(o37_num(st, "value"), dyn * o37_num(r, "beam_stress_static_MPa"), 1e-9);
    const double d = o37_num(r, "difference_dB");
    dmin = fmin(dmin, d);
    dmax = fmax(dmax, d);
  }
  /* the first screen, in order: the verdict, whose it is, the spread with
   * its range, the candidates and ties, the constraints under every form;
   * the tables after */
  char *html = o37_slurp(run, "report.html");
  cr_assert_not_null(html);
  const char *at_v = strstr(html, "id=\"verdict\""), *at_c = strstr(html, "Caution: the confirmation"),
             *at_r = strstr(html, "<b>Whose verdict.</b>"), *at_s = strstr(html, "<b>Spread.</b>"),
             *at_t = strstr(html, "id=\"ties\""), *at_k = strstr(html, "id=\"constraints-forms\""),
             *at_f = strstr(html, "id=\"forms-envelope\""), *at_p = strstr(html, "id=\"form-points\"");
  cr_assert(at_v && at_c && at_r && at_s && at_t && at_k && at_f && at_p,
            "missing: verdict %d caution %d reading %d spread %d ties %d constraints %d forms %d "
            "points %d", !!at_v, !!at_c, !!at_r, !!at_s, !!at_t, !!at_k, !!at_f, !!at_p);
  cr_expect(at_v < at_c && at_c < at_r && at_r < at_s && at_s < at_t && at_t < at_k && at_k < at_f &&
            at_f < at_p, "the first screen is out of order");
  char want[200];
  snprintf(want, sizeof want, "ranges from %+.2f dB (", dmin);
  cr_expect(strstr(at_s, want) != NULL, "spread lacks %s", want);
  snprintf(want, sizeof want, ") to %+.2f dB (", dmax);
  cr_expect(strstr(at_s, want) != NULL, "spread lacks %s", want);
  const long ties = (long)json_integer_value(json_object_get(b, "ties_within_scatter"));
  if (ties > 0) {
    snprintf(want, sizeof want, "Not resolved: %ld other candidate", ties);
    cr_expect(strstr(at_t, want) != NULL, "no %s", want);
  }
  /* the candidates table: each confirmed level and its difference to the
   * chosen one */
  const json_t *ca = json_object_get(b, "candidates");
  double cc = NAN;
  json_array_foreach(ca, i, r) if (json_is_true(json_object_get(r, "chosen"))) cc = o37_num(r, "confirmed_dB");
  json_array_foreach(ca, i, r) {
    snprintf(want, sizeof want, "<td>%.2f</td><td>%+.2f</td>", o37_num(r, "confirmed_dB"),
             o37_num(r, "confirmed_dB") - cc);
    cr_expect(strstr(at_t, want) != NULL, "candidate %zu: no %s", i, want);
  }
  free(html);
  /* progress: the search counts against design.search_designs (5), never
   * against the stage's cap on proposals; the spread's runs are counted
   * (the other forms x the envelope's points); no "ETA ?", no "-0 %" */
  char *err = o37_slurp(dir, "run.err");
  cr_assert_not_null(err);
  cr_expect(strstr(err, "gesopt optimise: search 5/5 (100 %)") != NULL, "%s", err);
  for (const char *q = strstr(err, "optimise: search "); q; q = strstr(q + 1, "optimise: search ")) {
    int done = 0, total = 0;
    if (sscanf(q, "optimise: search %d/%d", &done, &total) == 2)
      cr_expect(total == 5 && done <= 5, "search %d/%d", done, total);
  }
  cr_expect(strstr(err, "confirm (2 candidates + the seed's design) 3/3 (100 %)") != NULL, "%s", err);
  const size_t others = (size_t)(GES_FORM_COUNT - 1) * np;
  snprintf(want, sizeof want, "form spread %zu/%zu (100 %%)", others, others);
  cr_expect(strstr(err, want) != NULL, "no %s in %s", want, err);
  cr_expect(strstr(err, "ETA ?") == NULL, "%s", err);
  cr_expect(strstr(err, "-0 %") == NULL, "%s", err);
  cr_expect(strstr(err, " 1 designs") == NULL && strstr(err, "[1 designs") == NULL, "%s", err);
  free(err);
  /* the convergence figure: each kind of design with its own marker, the
   * legend outside the plot */
  char *gp = o37_slurp(run, "figures/history.gp");
  if (gp) {
    cr_expect(strstr(gp, "set key outside") != NULL, "%s", gp);
    const char *kinds[] = {"pt 6", "pt 8", "pt 5", "pt 13"};
    for (int k = 0; k < 4; k++) cr_expect(strstr(gp, kinds[k]) != NULL, "no %s", kinds[k]);
    cr_expect(strstr(gp, "seed's design (reference)") != NULL);
  }
  free(gp);
  json_decref(b);
  o37_rmrf(dir);
  free(dir);
}

/* ---- forms writes its report ----------------------------------------------- */

Test(issue37, forms_writes_its_report, .timeout = 120)
{
  char *dir = o37_tmpdir();
  cr_assert_eq(o37_sh(dir, "cd - >/dev/null && GESOPT_TEST_OBJECTIVE=1 $G forms configs/rotor.yaml "
                           "--out \"$OLDPWD/f\" --set design.damping_break_even=false --quiet "
                           ">\"$OLDPWD/out\" 2>\"$OLDPWD/err\""),
               0);
  char f[700];
  snprintf(f, sizeof f, "%s/f", dir);
  char *html = o37_slurp(f, "report.html");
  cr_assert_not_null(html, "forms wrote no report.html");
  cr_expect(strstr(html, "No level against the rigid support") == NULL);
  cr_expect(strstr(html, "verdict note headline") != NULL, "the spread is not the headline");
  cr_expect(strstr(html, "the design is ") != NULL);
  cr_expect(strstr(html, "the chosen design") == NULL, "a design never optimised is 'chosen'");
  cr_expect(strstr(html, "id=\"constraints-forms\"") != NULL);
  char *out = o37_slurp(dir, "out");
  cr_expect(out && strstr(out, "/report.html") != NULL, "%s", out ? out : "");
  free(out);
  json_t *j = o37_json(f, "forms.json");
  size_t i;
  const json_t *r;
  /* the summary's constraint sentence names every form under which one
   * fails, with the value and the limit forms.json states (under the
   * radial couplings configs/rotor.yaml's design fails its stress and the
   * rotor's 15 % critical-speed margin) */
  const char *cf = strstr(html, "id=\"constraints-forms\"");
  cr_assert_not_null(cf);
  const char *cf_end = strstr(cf, "</p>");
  int failing_forms = 0;
  json_array_foreach(json_object_get(j, "forms"), i, r) {
    const json_t *cons = json_object_get(r, "constraints");
    cr_expect(json_is_object(json_object_get(cons, "stress")), "row %zu has no constraints", i);
    const char *key;
    const json_t *q;
    int fails = 0;
    json_object_foreach((json_t *)cons, key, q) {
      if (!json_is_false(json_object_get(q, "pass"))) continue;
      fails++;
      const char *u = json_string_value(json_object_get(q, "unit"));
      const int nounit = !strcmp(u, "-");
      char want[160];
      snprintf(want, sizeof want, "%s %.4g%s%s %s %.4g%s%s", key,
               json_number_value(json_object_get(q, "value")), nounit ? "" : " ", nounit ? "" : u,
               strcmp(json_string_value(json_object_get(q, "limit_kind")), "lower") ? "&gt;" : "&lt;",
               json_number_value(json_object_get(q, "limit")), nounit ? "" : " ", nounit ? "" : u);
      const char *at = strstr(cf, want);
      cr_expect(at && at < cf_end, "the constraint sentence lacks %s", want);
    }
    if (fails) {
      failing_forms++;
      char name[96];
      snprintf(name, sizeof name, "%s / %s", json_string_value(json_object_get(r, "ring_flexure")),
               json_string_value(json_object_get(r, "ges_coupling")));
      const char *at = strstr(cf, name);
      cr_expect(at && at < cf_end, "the constraint sentence does not name %s", name);
    }
  }
  cr_expect_gt(failing_forms, 0, "configs/rotor.yaml's design fails under no form");
  json_decref(j);
  free(html);
  o37_rmrf(dir);
  free(dir);
}

/* ---- usage lines ------------------------------------------------------------- */

Test(issue37, usage_lines_list_every_option, .timeout = 60)
{
  int n;
  const cli_help_command *t = cli_help_commands(&n);
  char *dir = o37_tmpdir();
  for (int i = 0; i < n; i++) {
    char cmd[256];
    snprintf(cmd, sizeof cmd, "$G %s --no-such-option >/dev/null 2>err", t[i].name);
    cr_expect_eq(o37_sh(dir, cmd), 2);
    char *err = o37_slurp(dir, "err");
    cr_assert_not_null(err);
    const char *u = strstr(err, "usage:");
    cr_assert_not_null(u, "%s", err);
    for (int k = 0; k < CLI_HELP_MAX_OPTIONS && t[i].opt[k].name; k++) {
      const char *o = t[i].opt[k].name;
      if (!strcmp(o, "--help")) continue;
      char want[48];
      snprintf(want, sizeof want, "[%s", o);
      cr_expect(strstr(u, want) != NULL || strstr(u, o) != NULL, "%s: usage lacks %s", t[i].name, o);
      cr_expect(strstr(t[i].synopsis, o) != NULL, "%s: help synopsis lacks %s", t[i].name, o);
    }
    free(err);
  }
  o37_rmrf(dir);
  free(dir);
}

/* ---- progress: an ETA once an item of a phase is done --------------------- */

Test(issue37, progress_eta_once_one_item_is_done)
{
  char path[] = "/tmp/gesopt_o37_pg_XXXXXX";
  int fd = mkstemp(path);
  cr_assert_geq(fd, 0);
  fflush(stderr);
  int saved = dup(2);
  cr_assert_eq(dup2(fd, 2), 2);
  cli_progress pg;
  cli_progress_init(&pg, "t", 0);
  pg.tty = 0;
  /* nothing known yet: no ETA printed, not "?" */
  cli_progress_update(&pg, "phase", 0, 4, (double)NAN, (double)NAN, NULL);
  struct timespec ts = {0, 60 * 1000 * 1000};
  nanosleep(&ts, NULL);
  pg.last_line = -1e300; /* the next line now, not 5 s later */
  /* one item done, its time not given: the phase's own rate */
  cli_progress_update(&pg, "phase", 1, 4, (double)NAN, (double)NAN, NULL);
  fflush(stderr);
  dup2(saved, 2);
  close(saved);
  close(fd);
  char *s = helpers_slurp(path, NULL);
  unlink(path);
  cr_assert_not_null(s);
  cr_expect(strstr(s, "?") == NULL, "%s", s);
  const char *l2 = strstr(s, "phase 1/4");
  cr_assert_not_null(l2, "%s", s);
  double each = 0.0;
  const char *e = strstr(l2, "(25 %)  ");
  cr_assert_not_null(e, "%s", l2);
  cr_assert_eq(sscanf(e + 8, "%lf s each", &each), 1, "%s", l2);
  cr_expect(each >= 0.05 && each < 5.0, "%g s each", each);
  cr_expect(strstr(l2, "ETA 0:0") != NULL, "%s", l2);
  free(s);
}

/* ---- the first screen's blocks on a best.json of known numbers ----------- */

/* What f's writer put out, NUL-terminated (the caller frees). */
static char *o37_written(FILE *f)
{
  fflush(f);
  long n = ftell(f);
  cr_assert_geq(n, 0);
  rewind(f);
  char *s = calloc((size_t)n + 1, 1);
  cr_assert_not_null(s);
  cr_assert_eq(fread(s, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  return s;
}

/* The make-run's tie (best.json ties_within_scatter 1: n 24 at 68.45 dB
 * against the chosen n 22 at 68.43 dB, within the 0.35 dB scatter) is
 * "not resolved"; a third candidate 1.07 dB louder is resolved. */
Test(issue37, ties_within_the_scatter_are_not_resolved)
{
  const char *js =
      "{\"verdict\": {\"scatter_dB\": 0.34641016151377546},"
      " \"ties_within_scatter\": 1,"
      " \"candidates\": ["
      "  {\"design\": {\"arc_count\": 24, \"beam_thickness_mm\": 0.6125, \"groove_gap_mm\": 0.475,"
      "   \"transition_angle_deg\": 3.25}, \"screening_dB\": 67.96, \"surrogate_dB\": 68.12,"
      "   \"confirmed_dB\": 68.45453927280955, \"chosen\": false},"
      "  {\"design\": {\"arc_count\": 22, \"beam_thickness_mm\": 0.65, \"groove_gap_mm\": 1.6,"
      "   \"transition_angle_deg\": 4.25}, \"screening_dB\": 68.04, \"surrogate_dB\": 68.16,"
      "   \"confirmed_dB\": 68.42516970153929, \"chosen\": true},"
      "  {\"design\": {\"arc_count\": 18, \"beam_thickness_mm\": 0.5, \"groove_gap_mm\": 1.0,"
      "   \"transition_angle_deg\": 3.0}, \"screening_dB\": 69.1, \"surrogate_dB\": 69.2,"
      "   \"confirmed_dB\": 69.49516970153929, \"chosen\": false}]}";
  json_error_t je;
  json_t *b = json_loads(js, 0, &je);
  cr_assert_not_null(b, "%s", je.text);
  FILE *f = tmpfile();
  cr_assert_not_null(f);
  rp_summary_ties(f, b);
  char *s = o37_written(f);
  cr_expect(strstr(s, "Not resolved: 1 other candidate lies within the 0.35 dB scatter") != NULL, "%s", s);
  /* 68.4545 - 68.4252 = +0.03 within 0.346: not resolved; 69.4952 -
   * 68.4252 = +1.07 beyond it: resolved */
  cr_expect(strstr(s, "<td>68.45</td><td>+0.03</td><td class=\"note\">within the scatter: not "
                      "resolved</td>") != NULL, "%s", s);
  cr_expect(strstr(s, "<td>69.50</td><td>+1.07</td><td class=\"pass\">louder: resolved</td>") != NULL,
            "%s", s);
  cr_expect(strstr(s, "<td>2 (chosen)</td><td>22</td>") != NULL, "%s", s);
  free(s);
  json_decref(b);
}

/* The cut-down configs/rotor.yaml case: the rotor's critical-speed margin
 * 13.7 % < 15 % under the radial coupling is named in the summary, not
 * "every constraint passes". */
Test(issue37, a_form_under_which_a_constraint_fails_is_named)
{
  const char *js =
      "[{\"ring_flexure\": \"quasi_static\", \"ges_coupling\": \"radial\", \"default\": false,"
      "  \"config\": false, \"constraints\": {"
      "   \"stress\": {\"value\": 410.2, \"limit\": 533.3333, \"unit\": \"MPa\", \"limit_kind\": \"upper\","
      "    \"pass\": true},"
      "   \"critical_speed\": {\"value\": 13.7, \"limit\": 15, \"unit\": \"%\", \"limit_kind\": \"lower\","
      "    \"pass\": false}}},"
      " {\"ring_flexure\": \"quasi_static\", \"ges_coupling\": \"seed\", \"default\": true,"
      "  \"config\": true, \"constraints\": {"
      "   \"stress\": {\"value\": 214.5, \"limit\": 533.3333, \"unit\": \"MPa\", \"limit_kind\": \"upper\","
      "    \"pass\": true},"
      "   \"critical_speed\": {\"value\": 33.46, \"limit\": 15, \"unit\": \"%\", \"limit_kind\": \"lower\","
      "    \"pass\": true}}}]";
  json_error_t je;
  json_t *fs = json_loads(js, 0, &je);
  cr_assert_not_null(fs, "%s", je.text);
  FILE *f = tmpfile();
  cr_assert_not_null(f);
  cr_expect_eq(rp_summary_form_constraints(f, fs), 2, "1 + the forms under which one fails");
  char *s = o37_written(f);
  cr_expect(strstr(s, "every one passes under quasi_static / seed; fails under quasi_static / radial: "
                      "critical_speed 13.7 % &lt; 15 %") != NULL, "%s", s);
  cr_expect(strstr(s, "stress 410.2") == NULL, "a passing constraint named: %s", s);
  cr_expect(strstr(s, "class=\"verdict note\"") != NULL, "%s", s);
  free(s);
  json_decref(fs);
}
