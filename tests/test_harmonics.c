/* test_harmonics.c - the resonances named against the roller-pass
 * harmonics (solve/harmonics.h):
 *
 *   - `gesopt stiffness configs/default.yaml --json`: its
 *     harmonic_coincidences of the config's coupling are exactly those a
 *     hand calculation finds from the same output's ring_supported_modes_Hz
 *     and f_vc_Hz (f_vc scaled with the speed of each envelope point, k =
 *     1..6, |100 (f - k f_vc) / (k f_vc)| <= 10, degenerate pairs once),
 *     with the same signed separations (to 1e-6 %: the JSON carries 10 digits);
 *   - the rigid support's inner ring resonance sqrt(F_r / (m_i delta_r)) /
 *     2 pi at 400, 800 and 1000 N (10,000 r/min) against the independent
 *     estimate of docs/validation.md section 2.6 (results/mechanisms/
 *     static_k.py through `gesopt static`: 3213, 4335, 4757 Hz);
 *   - a coincidence of a ring mode is flagged as not shown by the
 *     quasi-static form of its coupling, the config's own form marked.
 */
#include "helpers.h"
#include "io/config.h"
#include "solve/harmonics.h"

#include <criterion/criterion.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

Test(harmonics, stiffness_json_against_hand_calculation, .timeout = 60)
{
  char dir[] = "/tmp/gesopt_harm_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  const char *args[] = {"stiffness", "configs/default.yaml", "--json", "--set", "ges.coupling=seed", NULL};
  int to = 0;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 50.0, &to), 0);
  char path[300];
  snprintf(path, sizeof path, "%s/stdout", dir);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  cr_assert_not_null(j, "%s", je.text);
  const char *coupling = json_string_value(json_object_get(j, "coupling"));
  cr_assert_str_eq(coupling, "seed");
  /* the hand calculation: the modes once, f_vc at each distinct speed */
  const json_t *modes = json_object_get(j, "ring_supported_modes_Hz");
  double m[128];
  int nm = 0;
  for (size_t i = 0; i < json_array_size(modes); i++) {
    const double f = json_real_value(json_array_get(modes, i));
    if (nm == 0 || f - m[nm - 1] > 1e-6 * f) m[nm++] = f;
  }
  const double fvc0 = json_real_value(json_object_get(j, "f_vc_Hz"));
  gs_params p;
  cfg_defaults(&p);
  const double rpm0 = p.operating.speed * 30.0 / M_PI;
  const double speeds[3] = {6000.0, 10000.0, 14000.0}; /* the default envelope's */
  int want = 0, found = 0;
  const json_t *hits = json_object_get(j, "harmonic_coincidences");
  cr_assert(json_is_array(hits));
  for (int s = 0; s < 3; s++)
    for (int k = 1; k <= 6; k++)
      for (int q = 0; q < nm; q++) {
        const double h = k * fvc0 * speeds[s] / rpm0;
        const double sep = 100.0 * (m[q] - h) / h;
        if (fabs(sep) > 10.0) continue;
        want++;
        int match = 0;
        for (size_t i = 0; i < json_array_size(hits); i++) {
          const json_t *o = json_array_get(hits, i);
          const char *w = json_string_value(json_object_get(o, "what"));
          if (!strstr(w, "ges.coupling seed") ||
              json_integer_value(json_object_get(o, "k")) != k ||
              fabs(json_real_value(json_object_get(o, "speed_rpm")) - speeds[s]) > 1e-6 ||
              fabs(json_real_value(json_object_get(o, "mode_Hz")) - m[q]) > 1e-9 * m[q])
            continue;
          match++;
          cr_expect(fabs(json_real_value(json_object_get(o, "separation_percent")) - sep) <= 1e-6,
                    "k %d at %g r/min: %.12g %% against %.12g %%", k, speeds[s],
                    json_real_value(json_object_get(o, "separation_percent")), sep);
          cr_expect_str_eq(json_string_value(json_object_get(o, "not_shown_by")),
                           "quasi_static / seed");
          cr_expect(json_is_true(json_object_get(o, "config_form_cannot_show")));
          cr_expect(json_is_null(json_object_get(o, "load_N")));
        }
        cr_expect_eq(match, 1, "%d f_vc = %.1f Hz at %g r/min against %.1f Hz: listed %d times", k,
                     h, speeds[s], m[q], match);
        found += match == 1;
      }
  cr_expect(want >= 3, "the default design has %d seed-coupling coincidences", want);
  int listed = 0;
  for (size_t i = 0; i < json_array_size(hits); i++)
    listed += strstr(json_string_value(json_object_get(json_array_get(hits, i), "what")),
                     "ges.coupling seed") != NULL;
  cr_expect_eq(listed, want, "%d listed, %d by hand", listed, want);
  json_decref(j);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}

Test(harmonics, rigid_resonance_against_validation_estimate, .timeout = 30)
{
  gs_params p;
  cfg_defaults(&p);
  const double loads[3] = {400.0, 800.0, 1000.0}, known[3] = {3213.0, 4335.0, 4757.0};
  p.envelope.count = 3;
  for (int i = 0; i < 3; i++) {
    p.envelope.point[i].radial_load = loads[i];
    p.envelope.point[i].speed = 10000.0 * M_PI / 30.0;
    p.envelope.point[i].weight = 1.0;
  }
  harmonics *h = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(harmonics_compute(&p, &h, &e), GS_OK, "%s", e.msg);
  cr_expect(fabs(h->inner_mass_kg - 0.0738) < 5e-5, "m_i %g kg", h->inner_mass_kg);
  for (int i = 0; i < 3; i++)
    cr_expect(fabs(h->rigid_Hz[i] - known[i]) <= 0.5, "%g N: %.2f Hz, validation %.0f Hz",
              loads[i], h->rigid_Hz[i], known[i]);
  /* 800 N: 4335 Hz is 2.97 f_vc (validation), so 3 f_vc is a coincidence */
  int hit3 = 0;
  for (int i = 0; i < h->nhits; i++)
    if (h->hit[i].what == HARMONICS_RIGID && h->hit[i].load_N == 800.0 && h->hit[i].k == 3) {
      hit3++;
      cr_expect_eq(h->hit[i].separation_pct,
                   100.0 * (h->rigid_Hz[1] - 3.0 * h->f_vc_Hz[1]) / (3.0 * h->f_vc_Hz[1]));
      char buf[64];
      cr_expect_eq(harmonics_hidden(h, &h->hit[i], buf, sizeof buf), 0);
      cr_expect_str_eq(buf, "");
    }
  cr_expect_eq(hit3, 1);
  harmonics_destroy(h);
}

/* The report's design section lists the same coincidences: one table row
 * per harmonics_compute hit of the folder's config (here the default's,
 * through a synthetic `gesopt forms` run folder). */
Test(harmonics, report_design_section_lists_them, .timeout = 60)
{
  char dir[] = "/tmp/gesopt_harmrep_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char out[300];
  snprintf(out, sizeof out, "%s/f", dir);
  setenv("GESOPT_TEST_OBJECTIVE", "1", 1);
  const char *a1[] = {"forms", "configs/default.yaml", "--out", out, "--quiet", NULL};
  int to = 0;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, a1), 50.0, &to), 0);
  const char *a2[] = {"report", out, NULL};
  cr_assert_eq(helpers_wait(helpers_spawn(dir, a2), 50.0, &to), 0);
  char path[400];
  snprintf(path, sizeof path, "%s/report.html", out);
  char *html = helpers_slurp(path, NULL);
  cr_assert_not_null(html);
  const char *sec = strstr(html, "Resonances at the roller-pass harmonics");
  cr_assert_not_null(sec, "no resonance table in the report");
  gs_params p;
  cfg_defaults(&p);
  harmonics *h = NULL;
  gs_error e;
  gs_error_clear(&e);
  cr_assert_eq(harmonics_compute(&p, &h, &e), GS_OK, "%s", e.msg);
  const char *end = strstr(sec, "</table>");
  cr_assert_not_null(end);
  int rows = 0;
  for (const char *q = strstr(sec, "<tr><td class=\"n\">"); q && q < end;
       q = strstr(q + 1, "<tr><td class=\"n\">"))
    rows++;
  cr_expect_eq(rows, h->nhits, "%d rows, %d coincidences", rows, h->nhits);
  harmonics_destroy(h);
  free(html);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  cr_expect_eq(system(cmd), 0);
}
