/*
 * summary.c - the report's summary section (summary.h): design, operating
 * point or envelope, the verdict against the rigid support, the
 * constraints' pass / FAIL, what was not explored, and the GES and rigid
 * spectra in one figure.
 *
 * Levels: L = 20 log10(a / a0), a0 = SIG_A0 = 9.81e-3 m/s^2 (seed paper
 * eq. 7); a spectral amplitude A is drawn as 20 log10(A / a0) on the same
 * reference.  Energy mean of weighted levels: 10 log10(sum w 10^(L/10) /
 * sum w) (the energy_mean objective, optim/objective.c).
 */
#include "report/summary.h"
#include "report/report_impl.h"

#include "base/alloc.h"
#include "base/units.h"
#include "base/version.h"
#include "optim/constraints.h"
#include "physics/ring.h"
#include "signal/sig.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define SM_PATH 4096
#define SM_MAX_BINS 65536        /* spectrum bins drawn per support          */
#define SM_FLOOR_DB 60.0         /* figure floor below the highest bin, dB   */
#define SM_HARMONICS 6           /* k f_vc marked, k = 1..SM_HARMONICS      */

/* ------------------------------------------------------------------------ */
/* Small helpers                                                            */
/* ------------------------------------------------------------------------ */

static double sm_num(const json_t *o, const char *key)
{
  const json_t *v = o ? json_object_get(o, key) : NULL;
  return json_is_number(v) ? json_number_value(v) : (double)NAN;
}

static const char *sm_str(const json_t *o, const char *key)
{
  const json_t *v = o ? json_object_get(o, key) : NULL;
  return json_is_string(v) ? json_string_value(v) : NULL;
}

/* config section.key as text (string or number), or NULL */
static const char *sm_cfg_text(const json_t *cfg, const char *sec, const char *key, char *buf,
                               size_t len)
{
  const json_t *s = cfg ? json_object_get(cfg, sec) : NULL;
  const json_t *v = s ? json_object_get(s, key) : NULL;
  if (json_is_string(v)) return json_string_value(v);
  if (json_is_number(v)) {
    snprintf(buf, len, "%g", json_number_value(v));
    return buf;
  }
  return NULL;
}

static json_t *sm_json_in(const char *dir, const char *sub, const char *name)
{
  char path[SM_PATH];
  snprintf(path, sizeof path, "%s%s%s/%s", dir, *sub ? "/" : "", sub, name);
  return json_load_file(path, 0, NULL);
}

static int sm_exists(const char *dir, const char *name)
{
  char path[SM_PATH];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  fclose(f);
  return 1;
}

report_verdict report_verdict_words(double diff_dB, double scatter_dB, char *buf, size_t len)
{
  if (!isfinite(diff_dB)) {
    snprintf(buf, len, "not available (a run failed or is missing)");
    return REPORT_VERDICT_NA;
  }
  double s = isfinite(scatter_dB) && scatter_dB > 0.0 ? scatter_dB : 0.0;
  if (diff_dB < -s) {
    snprintf(buf, len, "quieter than the rigid support by %.2f dB", -diff_dB);
    return REPORT_VERDICT_QUIETER;
  }
  if (diff_dB > s) {
    snprintf(buf, len, "louder than the rigid support by %.2f dB", diff_dB);
    return REPORT_VERDICT_LOUDER;
  }
  snprintf(buf, len, "no difference beyond the level's scatter (|%.2f| dB <= %.2f dB)", diff_dB, s);
  return REPORT_VERDICT_SAME;
}

const char *report_verdict_name(report_verdict k)
{
  switch (k) {
  case REPORT_VERDICT_QUIETER: return "quieter";
  case REPORT_VERDICT_LOUDER: return "louder";
  case REPORT_VERDICT_SAME: return "no_difference";
  default: return "not_available";
  }
}

static const char *verdict_class(report_verdict k)
{
  switch (k) {
  case REPORT_VERDICT_QUIETER: return "pass";
  case REPORT_VERDICT_LOUDER: return "fail";
  default: return "note";
  }
}

/* scatter of one level (dB): design.level_scatter_dB of the config, else
 * the default */
static double sm_level_scatter(const json_t *cfg)
{
  const json_t *d = cfg ? json_object_get(cfg, "design") : NULL;
  double s = sm_num(d, "level_scatter_dB");
  return isfinite(s) && s >= 0.0 ? s : REPORT_LEVEL_SCATTER_DB;
}

/* ------------------------------------------------------------------------ */
/* Spectra in one figure                                                    */
/* ------------------------------------------------------------------------ */

typedef struct sm_spectrum {
  const char *label; /* legend                  */
  int n;
  double *f;   /* Hz                         */
  double *db;  /* dB re SIG_A0 (NaN for 0)   */
} sm_spectrum;

static void sm_spectrum_destroy(sm_spectrum *s)
{
  gs_free(s->f);
  gs_free(s->db);
  s->f = s->db = NULL;
  s->n = 0;
}

/* spectrum.csv: header "f_Hz,amplitude_m_s2" then rows; 0 on success, 1
 * when there is none, -1 out of memory */
static int sm_spectrum_load(const char *dir, const char *sub, sm_spectrum *s)
{
  char path[SM_PATH];
  snprintf(path, sizeof path, "%s%s%s/spectrum.csv", dir, *sub ? "/" : "", sub);
  memset(s, 0, sizeof *s);
  FILE *f = fopen(path, "r");
  if (!f) return 1;
  s->f = gs_malloc(SM_MAX_BINS * sizeof *s->f);
  s->db = gs_malloc(SM_MAX_BINS * sizeof *s->db);
  if (!s->f || !s->db) {
    fclose(f);
    sm_spectrum_destroy(s);
    return -1;
  }
  char line[256];
  while (s->n < SM_MAX_BINS && fgets(line, sizeof line, f)) {
    char *end;
    double fr = strtod(line, &end);
    if (end == line || *end != ',') continue; /* header */
    double a = strtod(end + 1, NULL);
    s->f[s->n] = fr;
    s->db[s->n] = a > 0.0 ? 20.0 * log10(a / SIG_A0) : (double)NAN;
    s->n++;
  }
  fclose(f);
  if (s->n == 0) {
    sm_spectrum_destroy(s);
    return 1;
  }
  return 0;
}

static void sm_polyline(FILE *h, const sm_spectrum *s, double x0, double w, double ftop, double y0,
                        double hgt, double lo, double hi, const char *colour)
{
  fprintf(h, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.2\" points=\"", colour);
  for (int i = 0; i < s->n; i++) {
    if (s->f[i] > ftop) break;
    double v = isfinite(s->db[i]) ? fmax(s->db[i], lo) : lo;
    double x = x0 + w * s->f[i] / ftop, y = y0 + hgt * (1.0 - (v - lo) / (hi - lo));
    fprintf(h, "%.1f,%.1f ", x, y);
  }
  fputs("\"/>\n", h);
}

/* One SVG with the GES (blue) and rigid (red) spectra on one scale. */
static void sm_spectra_figure(FILE *h, const sm_spectrum *ges, const sm_spectrum *rig, double f_vc)
{
  const sm_spectrum *set[2] = {ges, rig};
  double ftop = 0.0, hi = -1e300;
  for (int k = 0; k < 2; k++)
    for (int i = 0; i < set[k]->n; i++) {
      if (set[k]->f[i] > ftop) ftop = set[k]->f[i];
      if (isfinite(set[k]->db[i]) && set[k]->db[i] > hi) hi = set[k]->db[i];
    }
  if (!(ftop > 0.0) || !(hi > -1e300)) return;
  if (isfinite(f_vc) && f_vc > 0.0) ftop = fmin(ftop, (SM_HARMONICS + 0.5) * f_vc);
  hi = 10.0 * ceil(hi / 10.0 + 0.05);
  double lo = hi - SM_FLOOR_DB;
  const double W = 820, H = 380, x0 = 62, y0 = 18, w = W - x0 - 20, hg = H - y0 - 48;
  fprintf(h, "<figure><svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
             "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"11\">\n",
          W, H, W, H);
  fprintf(h, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#fff\" "
             "stroke=\"#555\"/>\n", x0, y0, w, hg);
  for (double v = lo; v <= hi + 1e-9; v += 10.0) {
    double y = y0 + hg * (1.0 - (v - lo) / (hi - lo));
    fprintf(h, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
               "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.0f</text>\n",
            x0, x0 + w, y, y, x0 - 4, y + 4, v);
  }
  double step = pow(10.0, floor(log10(ftop / 5.0)));
  if (ftop / step > 20) step *= 5;
  else if (ftop / step > 10) step *= 2;
  for (double f = 0.0; f <= ftop + 1e-9; f += step) {
    double x = x0 + w * f / ftop;
    fprintf(h, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.0f</text>\n", x, y0 + hg + 14, f);
  }
  if (isfinite(f_vc) && f_vc > 0.0)
    for (int k = 1; k <= SM_HARMONICS && k * f_vc <= ftop; k++) {
      double x = x0 + w * k * f_vc / ftop;
      fprintf(h, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#888\" "
                 "stroke-dasharray=\"3,3\"/><text x=\"%.1f\" y=\"%.1f\" fill=\"#555\">k=%d</text>\n",
              x, x, y0, y0 + hg, x + 2, y0 + 11, k);
    }
  if (rig->n) sm_polyline(h, rig, x0, w, ftop, y0, hg, lo, hi, "#c0392b");
  if (ges->n) sm_polyline(h, ges, x0, w, ftop, y0, hg, lo, hi, "#2a6fb0");
  fprintf(h, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">frequency (Hz)</text>\n",
          x0 + w / 2, H - 14);
  fprintf(h, "<text transform=\"translate(14 %.1f) rotate(-90)\" text-anchor=\"middle\">"
             "amplitude (" REPORT_DB_UNIT ")</text>\n", y0 + hg / 2);
  double lx = x0 + w - 150;
  if (ges->n)
    fprintf(h, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#2a6fb0\" "
               "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
            lx, lx + 24, y0 + 26, y0 + 26, lx + 30, y0 + 30, ges->label ? ges->label : "GES");
  if (rig->n)
    fprintf(h, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#c0392b\" "
               "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\">rigid support</text>\n",
            lx, lx + 24, y0 + 42, y0 + 42, lx + 30, y0 + 46);
  fputs("</svg>\n<figcaption>Inner-ring acceleration spectrum on the GES and on the rigid "
        "support, one scale (" REPORT_DB_UNIT "); dashed: roller pass harmonics k f_vc."
        "</figcaption></figure>\n", h);
}

/* ------------------------------------------------------------------------ */
/* Blocks of the section                                                    */
/* ------------------------------------------------------------------------ */

static void sm_design(FILE *h, const gs_params *p, const json_t *cfg, const json_t *best)
{
  char b1[64], b2[64], b3[64];
  if (!p) {
    fputs("<p class=\"note\">No config in this folder: the design is not known.</p>\n", h);
    return;
  }
  const ges_params *g = &p->ges;
  fprintf(h, "<table class=\"kv\">\n<tr><th>design%s</th><td>n = %d, H = %.4g mm, H&prime; = %.4g mm, "
             "&alpha; = %.4g deg</td></tr>\n",
          best ? " (chosen, best.json)" : "", g->arc_count, g->beam_thickness * 1e3,
          g->groove_gap * 1e3, g->transition_angle * 180.0 / GS_PI);
  const char *dof = sm_cfg_text(cfg, "model", "dof", b1, sizeof b1);
  const char *flex = sm_cfg_text(cfg, "ring", "flexure", b2, sizeof b2);
  const char *coup = sm_cfg_text(cfg, "ges", "coupling", b3, sizeof b3);
  fprintf(h, "<tr><th>model form</th><td>model.dof = %s", dof ? dof : "planar");
  fprintf(h, ", ring.flexure = %s", flex ? flex : "modal (only form of this version)");
  fprintf(h, ", ges.coupling = %s, ring modes K = %d (ring.modes = %d, at least n/2), "
             "model.slices = %d</td></tr>\n",
          coup ? coup : "beam (only form of this version)", ring_mode_count(p), p->ring.modes,
          p->model.slices);
  fprintf(h, "<tr><th>operating point</th><td>F_r = %.6g N, n_i = %.6g r/min, load angle %.4g deg, "
             "misalignment %.4g deg</td></tr>\n",
          p->operating.radial_load, p->operating.speed * 30.0 / GS_PI,
          p->operating.load_angle * 180.0 / GS_PI, p->operating.misalignment * 180.0 / GS_PI);
  if (p->envelope.count > 0) {
    fprintf(h, "<tr><th>envelope</th><td>%d points (F_r N @ r/min, weight):", p->envelope.count);
    for (int i = 0; i < p->envelope.count; i++)
      fprintf(h, "%s %.6g @ %.6g (%.3g)", i ? ";" : "", p->envelope.point[i].radial_load,
              p->envelope.point[i].speed * 30.0 / GS_PI, p->envelope.point[i].weight);
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
}

/* The envelope verdict of an optimisation from best.json. */
static void sm_verdict_optimise(FILE *h, const json_t *best, double scatter2)
{
  const json_t *v = json_object_get(best, "verdict");
  const json_t *pts = json_object_get(best, "points");
  char words[256];
  const char *given = sm_str(v, "words");
  double diff = sm_num(v, "difference_dB");
  report_verdict kind;
  double sum_w = 0.0, e_ges = 0.0, e_rig = 0.0;
  size_t n = json_is_array(pts) ? json_array_size(pts) : 0;
  int complete = n > 0;
  for (size_t i = 0; i < n; i++) {
    const json_t *q = json_array_get(pts, i);
    double w = sm_num(q, "weight"), lg = sm_num(q, "level_dB"), lr = sm_num(q, "rigid_level_dB");
    if (!isfinite(w)) w = 1.0;
    if (!isfinite(lg) || !isfinite(lr)) complete = 0;
    sum_w += w;
    e_ges += w * pow(10.0, lg / 10.0);
    e_rig += w * pow(10.0, lr / 10.0);
  }
  double l_ges = complete ? 10.0 * log10(e_ges / sum_w) : (double)NAN;
  double l_rig = complete ? 10.0 * log10(e_rig / sum_w) : (double)NAN;
  if (given && isfinite(diff)) {
    snprintf(words, sizeof words, "%s", given);
    kind = diff < 0.0 ? REPORT_VERDICT_QUIETER : REPORT_VERDICT_LOUDER;
    if (strstr(given, "no difference")) kind = REPORT_VERDICT_SAME;
  } else {
    diff = l_ges - l_rig;
    kind = report_verdict_words(diff, scatter2, words, sizeof words);
  }
  fprintf(h, "<p class=\"verdict %s\"><b>Verdict over the envelope: the chosen design is ",
          verdict_class(kind));
  rp_esc(h, words);
  fprintf(h, "</b> (energy mean of the envelope's levels: GES %.2f, rigid %.2f " REPORT_DB_UNIT
             "; D = L_GES &minus; L_rigid = %+.2f dB; scatter of a difference %.2f dB).</p>\n",
          l_ges, l_rig, diff, scatter2);
  if (!n) return;
  fputs("<table class=\"data\">\n<tr><th>F_r (N)</th><th>speed (r/min)</th><th>weight (&ndash;)</th>"
        "<th>GES level (" REPORT_DB_UNIT ")</th><th>rigid level (" REPORT_DB_UNIT ")</th>"
        "<th>D = GES &minus; rigid (dB)</th><th>verdict</th></tr>\n", h);
  for (size_t i = 0; i < n; i++) {
    const json_t *q = json_array_get(pts, i);
    double lg = sm_num(q, "level_dB"), lr = sm_num(q, "rigid_level_dB");
    report_verdict k = report_verdict_words(lg - lr, scatter2, words, sizeof words);
    fprintf(h, "<tr><td>%.6g</td><td>%.6g</td><td>%.3g</td><td>%.2f</td><td>%.2f</td><td>%+.2f</td>"
               "<td class=\"%s\">", sm_num(q, "radial_load_N"), sm_num(q, "speed_rpm"),
            sm_num(q, "weight"), lg, lr, lg - lr, verdict_class(k));
    rp_esc(h, words);
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
  const json_t *seed = json_object_get(best, "seed_reference");
  const char *sw = sm_str(seed, "words");
  if (sw) {
    fputs("<p>The seed's design, as a reference row: ", h);
    rp_esc(h, sw);
    const char *aw = sm_str(json_object_get(best, "verdict"), "against_seed");
    if (aw) {
      fputs("; the chosen design against it: ", h);
      rp_esc(h, aw);
    }
    fputs(".</p>\n", h);
  }
}

/* best.json's model-form spread over the envelope (optimise, issue 24):
 * whether the verdict holds under every form, in best.json's words, and
 * each form's envelope objective against the rigid support. */
static void sm_form_spread(FILE *h, const json_t *best)
{
  const json_t *fs = json_object_get(best, "form_spread");
  const char *words = sm_str(best, "form_spread_words");
  if (!json_is_array(fs) || !words) return;
  fputs("<p class=\"verdict note\"><b>Under the other model forms: the chosen design is ", h);
  rp_esc(h, words);
  fputs("</b> (the envelope objective under each form at the confirmation fidelity; "
        "docs/validation.md section 2.5 says why the default form is the default).</p>\n"
        "<table class=\"data\">\n<tr><th>ring flexure</th><th>GES coupling</th><th>objective ("
        REPORT_DB_UNIT ")</th><th>D = GES &minus; rigid (dB)</th><th>verdict</th>"
        "<th>beam stress (MPa, static, largest load)</th></tr>\n", h);
  size_t i;
  const json_t *r;
  json_array_foreach(fs, i, r) {
    const int def = json_is_true(json_object_get(r, "default"));
    const int own = json_is_true(json_object_get(r, "config"));
    fputs("<tr><td>", h);
    rp_esc(h, sm_str(r, "ring_flexure"));
    fputs("</td><td>", h);
    rp_esc(h, sm_str(r, "ges_coupling"));
    fprintf(h, "%s%s</td><td>%.2f</td><td>%+.2f</td><td>", def ? " (default)" : "",
            own && !def ? " (config)" : "", sm_num(r, "objective_dB"), sm_num(r, "difference_dB"));
    rp_esc(h, sm_str(json_object_get(r, "verdict"), "words"));
    fprintf(h, "</td><td>%.1f%s</td></tr>\n", sm_num(r, "beam_stress_static_MPa"),
            json_is_false(json_object_get(r, "stress_constraint_holds"))
                ? " <b>above the allowable</b>" : "");
  }
  fputs("</table>\n", h);
}

/* The verdict at the operating point from ges/ and rigid/ summary.json
 * (simulate --support both, optimise's design run). */
static int sm_verdict_point(FILE *h, const char *dir, const gs_params *p, double scatter2,
                            int is_design_run)
{
  json_t *sg = sm_json_in(dir, "ges", "summary.json");
  json_t *sr = sm_json_in(dir, "rigid", "summary.json");
  json_t *s1 = (!sg && !sr) ? sm_json_in(dir, "", "summary.json") : NULL;
  int shown = 0;
  char words[256];
  char op[160] = "the operating point";
  if (p)
    snprintf(op, sizeof op, "the operating point (F_r = %.6g N, %.6g r/min)",
             p->operating.radial_load, p->operating.speed * 30.0 / GS_PI);
  if (sg && sr) {
    double lg = sm_num(sg, "acceleration_level_dB"), lr = sm_num(sr, "acceleration_level_dB");
    report_verdict k = report_verdict_words(lg - lr, scatter2, words, sizeof words);
    fprintf(h, "<p class=\"verdict %s\"><b>%s at %s: ", verdict_class(k),
            is_design_run ? "Design run" : "Verdict", op);
    fputs(is_design_run ? "the chosen design is " : "the GES is ", h);
    rp_esc(h, words);
    fprintf(h, "</b> (GES %.2f, rigid %.2f " REPORT_DB_UNIT "; D = %+.2f dB; scatter of a "
               "difference %.2f dB).</p>\n", lg, lr, lg - lr, scatter2);
    fputs("<table class=\"data\">\n<tr><th>support</th><th>steady</th><th>level (" REPORT_DB_UNIT
          ")</th><th>a_rms (m/s&sup2;)</th><th>housing level (" REPORT_DB_UNIT ")</th>"
          "<th>cage slip (&ndash;)</th><th>f_vc (Hz)</th><th>q_max (N)</th></tr>\n", h);
    const json_t *s[2] = {sg, sr};
    const char *name[2] = {"GES", "rigid"};
    for (int i = 0; i < 2; i++)
      fprintf(h, "<tr><td>%s</td><td>%s</td><td>%.2f</td><td>%.4g</td><td>%.2f</td><td>%.4f</td>"
                 "<td>%.2f</td><td>%.2f</td></tr>\n",
              name[i], json_is_true(json_object_get(s[i], "steady")) ? "yes" : "<b>no</b>",
              sm_num(s[i], "acceleration_level_dB"), sm_num(s[i], "a_rms_m_s2"),
              sm_num(s[i], "housing_acceleration_level_dB"), sm_num(s[i], "cage_slip"),
              sm_num(s[i], "f_vc_Hz"), sm_num(s[i], "q_max_N"));
    fputs("</table>\n", h);
    shown = 1;
  } else if (sg || sr || s1) {
    const json_t *s = sg ? sg : sr ? sr : s1;
    const char *sup = sg ? "GES" : sr ? "rigid support" : (p && p->model.support == SUPPORT_RIGID ? "rigid support" : "GES");
    fprintf(h, "<p class=\"verdict note\"><b>At %s on the %s: level %.2f " REPORT_DB_UNIT
               "%s.</b> No run on the other support in this folder, so no verdict against the "
               "rigid support (<code>gesopt simulate FILE --support both --out DIR</code>).</p>\n",
            op, sup, sm_num(s, "acceleration_level_dB"),
            json_is_true(json_object_get(s, "steady")) ? "" : " (<b>not steady</b>)");
    shown = 1;
  }
  json_decref(sg);
  json_decref(sr);
  json_decref(s1);
  return shown;
}

/* One constraint row: value and limit recovered from the normalised g
 * (constraints.h), so the numbers are those the optimiser checked. */
static void sm_constraint_row(FILE *h, const char *name, double g, const gs_params *p)
{
  double value = (double)NAN, limit = (double)NAN;
  const char *unit = "&ndash;", *what = name;
  if (p) {
    const design_params *d = &p->design;
    const ges_params *ge = &p->ges;
    double allow = ge->allowable_stress / (d->safety_factor > 0.0 ? d->safety_factor : 1.0);
    double travel = ge->groove_gap * (1.0 - d->deflection_margin);
    if (!strcmp(name, "stress")) {
      what = "design beam stress = dynamic factor &times; checked beam stress &le; allowable / safety";
      value = (g + 1.0) * allow * 1e-6, limit = allow * 1e-6, unit = "MPa";
    } else if (!strcmp(name, "deflection")) {
      what = "static deflection (checked) &le; H&prime; (1 &minus; margin)";
      value = (g + 1.0) * travel * 1e6, limit = travel * 1e6, unit = "&micro;m";
    } else if (!strcmp(name, "k_min")) {
      what = "k_radial &ge; k_min";
      value = (1.0 - g) * d->k_min, limit = d->k_min, unit = "N/m";
    } else if (!strcmp(name, "k_max")) {
      what = "k_radial &le; k_max";
      value = (g + 1.0) * d->k_max, limit = d->k_max, unit = "N/m";
    } else if (!strcmp(name, "span")) {
      what = "&alpha; n / 2&pi; &lt; 1 (free span &phi; &gt; 0)";
      value = g + 1.0, limit = 1.0;
    } else if (!strcmp(name, "gap")) {
      what = "H&prime; &ge; smallest manufacturable gap";
      value = (1.0 - g) * d->min_gap * 1e3, limit = d->min_gap * 1e3, unit = "mm";
    } else if (!strcmp(name, "thickness")) {
      what = "H &ge; smallest manufacturable thickness";
      value = (1.0 - g) * d->min_thickness * 1e3, limit = d->min_thickness * 1e3, unit = "mm";
    } else if (!strcmp(name, "critical_speed")) {
      what = "separation of every forward critical speed from every envelope speed &ge; "
             "required margin (API 684)";
      value = (1.0 - g) * d->critical_speed_margin * 100.0,
      limit = d->critical_speed_margin * 100.0, unit = "%";
    } else if (!strcmp(name, "fit")) {
      what = "beams and wall inside D_o (overlap / radial room)";
      value = g, limit = 0.0;
    }
  }
  int pass = !strcmp(name, "span") ? g < 0.0 : g <= 0.0;
  fputs("<tr><td>", h);
  rp_esc(h, name);
  fprintf(h, "</td><td>%s</td><td>%.4g</td><td>%.4g</td><td>%s</td><td>%+.1f</td><td class=\"%s\">%s</td></tr>\n",
          what, value, limit, unit, -100.0 * g, pass ? "pass" : "fail", pass ? "pass" : "FAIL");
}

/* 0, or -1 when the constraint check ran out of memory */
static int sm_constraints(FILE *h, const gs_params *p, const json_t *best)
{
  const json_t *cj = best ? json_object_get(best, "constraints") : NULL;
  con_values cv;
  int have_cv = 0;
  double fmax = 0.0;
  if (!json_is_object(cj) && p) {
    fmax = p->operating.radial_load;
    for (int i = 0; i < p->envelope.count; i++)
      if (p->envelope.point[i].radial_load > fmax) fmax = p->envelope.point[i].radial_load;
    gs_error e;
    gs_error_clear(&e);
    gs_status cst = con_evaluate(p, fmax, opt_static_ges, NULL, &cv, &e);
    if (cst == GS_ENOMEM) return -1;
    have_cv = cst == GS_OK;
  }
  if (!json_is_object(cj) && !have_cv) return 0;
  fputs("<h3>Constraints</h3>\n<table class=\"data\">\n<tr><th>constraint</th><th>requirement</th>"
        "<th>value</th><th>limit</th><th>unit</th><th>margin (% of limit)</th><th>result</th></tr>\n", h);
  int nfail = 0;
  if (json_is_object(cj)) {
    const char *key;
    const json_t *val;
    json_object_foreach((json_t *)cj, key, val) {
      double g = sm_num(val, "g");
      if (!json_is_object(val) || !isfinite(g)) continue;
      sm_constraint_row(h, key, g, p);
      nfail += strcmp(key, "span") ? g > 0.0 : g >= 0.0;
    }
  } else {
    for (int i = 0; i < CON_COUNT; i++) {
      if (!cv.set[i]) continue;
      sm_constraint_row(h, con_name(i), cv.g[i], p);
      nfail += i == CON_SPAN ? cv.g[i] >= 0.0 : cv.g[i] > 0.0;
    }
  }
  fputs("</table>\n", h);
  if (have_cv)
    fprintf(h, "<p>Checked at the largest envelope load, %.6g N (optim/constraints.h; beam stress and "
               "deflection: the larger of the rigid-ring and flexible-ring estimates, docs/model.md).</p>\n",
            fmax);
  fprintf(h, "<p class=\"verdict %s\"><b>%s</b></p>\n", nfail ? "fail" : "pass",
          nfail ? "The design FAILS at least one constraint." : "Every constraint passes.");
  return 0;
}

/* Spread of the simulated designs over the bounds (history.csv). */
static void sm_coverage_history(FILE *h, const char *dir, const gs_params *p)
{
  char path[SM_PATH];
  snprintf(path, sizeof path, "%s/history.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return;
  char line[2048];
  double lo[4] = {1e300, 1e300, 1e300, 1e300}, hi[4] = {-1e300, -1e300, -1e300, -1e300};
  int rows = 0, nseen[GS_MAX_ARCS + 1] = {0}, ndistinct = 0;
  if (!fgets(line, sizeof line, f)) line[0] = 0; /* header: index,n,H_mm,Hp_mm,alpha_deg,... */
  while (fgets(line, sizeof line, f)) {
    double v[5];
    char *s = line, *end;
    int k;
    for (k = 0; k < 5; k++) {
      v[k] = strtod(s, &end);
      if (end == s || *end != ',') break;
      s = end + 1;
    }
    if (k < 5) continue;
    rows++;
    for (int j = 0; j < 4; j++) {
      if (v[j + 1] < lo[j]) lo[j] = v[j + 1];
      if (v[j + 1] > hi[j]) hi[j] = v[j + 1];
    }
    int n = (int)lround(v[1]);
    if (n >= 0 && n <= GS_MAX_ARCS && !nseen[n]++) ndistinct++;
  }
  fclose(f);
  if (!rows) return;
  const design_params *d = &p->design;
  double range[3] = {(d->H_max - d->H_min) * 1e3, (d->Hp_max - d->Hp_min) * 1e3,
                     (d->alpha_max - d->alpha_min) * 180.0 / GS_PI};
  const char *nm[3] = {"H", "H&prime;", "&alpha;"};
  fprintf(h, "<li>%d designs in history.csv: n took %d of %d values (%d..%d)", rows, ndistinct,
          d->n_max - d->n_min + 1, d->n_min, d->n_max);
  for (int j = 0; j < 3; j++)
    fprintf(h, "; %s spread over %.0f%% of its range", nm[j],
            range[j] > 0.0 ? 100.0 * (hi[j + 1] - lo[j + 1]) / range[j] : 0.0);
  fputs(".</li>\n", h);
}

static void sm_not_explored(FILE *h, const char *dir, const gs_params *p, const json_t *cfg,
                            const json_t *best)
{
  fputs("<h3>Not explored</h3>\n<ul>\n", h);
  if (p) {
    const design_params *d = &p->design;
    const char *fixed[4] = {d->fix_n ? "n" : NULL, d->fix_H ? "H" : NULL, d->fix_Hp ? "H&prime;" : NULL,
                            d->fix_alpha ? "&alpha;" : NULL};
    for (int i = 0; i < 4; i++)
      if (fixed[i] && best) fprintf(h, "<li>%s held fixed (design.fix_*).</li>\n", fixed[i]);
  }
  if (best) {
    const char *cov = sm_str(best, "coverage");
    if (cov) {
      fputs("<li>Coverage of the design space: ", h);
      rp_esc(h, cov);
      fputs(".</li>\n", h);
    } else if (p) {
      sm_coverage_history(h, dir, p);
    }
    double ev = sm_num(best, "evaluations");
    const char *stop = sm_str(best, "stop_reason");
    const json_t *stages = json_object_get(best, "stages");
    fprintf(h, "<li>Budget: %.0f evaluations", ev);
    if (json_is_array(stages) && json_array_size(stages) > 0) {
      fputs(" (", h);
      for (size_t i = 0; i < json_array_size(stages); i++) {
        const json_t *sg = json_array_get(stages, i);
        const char *nm = sm_str(sg, "stage");
        fprintf(h, "%s%s %.0f of %.0f", i ? ", " : "", nm ? nm : "stage", sm_num(sg, "designs"),
                sm_num(sg, "budget"));
      }
      fputs(")", h);
    } else if (p) {
      fprintf(h, " of design.max_evaluations = %d", p->design.max_evaluations);
    }
    if (stop) {
      fputs("; stopped: ", h);
      rp_esc(h, stop);
    }
    fputs(". A local optimum on this budget; a larger budget may find a quieter design.</li>\n", h);
  } else if (!sm_exists(dir, "sweep.csv") && !sm_exists(dir, "envelope.csv")) {
    fputs("<li>One operating point: no envelope, no design optimisation "
          "(<code>gesopt optimise</code>), no load &times; speed map (<code>gesopt envelope</code>).</li>\n", h);
  }
  if (!sm_exists(dir, "robust.csv"))
    fputs("<li>Manufacturing tolerances of H, H&prime;, &alpha; (<code>gesopt robust</code>): not run "
          "in this folder.</li>\n", h);
  char b[64];
  const char *dof = sm_cfg_text(cfg, "model", "dof", b, sizeof b);
  if (!dof || !strcmp(dof, "planar"))
    fputs("<li>Roller tilt, skew and rib contacts (model.dof = spatial), misalignment: not simulated.</li>\n", h);
  if (sm_cfg_text(cfg, "ring", "flexure", b, sizeof b))
    fputs("<li>Other model forms (ring.flexure, ges.coupling): one form only here; "
          "<code>gesopt forms FILE</code> gives the spread.</li>\n", h);
  else
    fputs("<li>Model-form uncertainty (other ring and support models): not assessed.</li>\n", h);
  fputs("<li>Fatigue life, temperature and housing flexibility: outside the model "
        "(docs/model.md).</li>\n</ul>\n", h);
}

/* What produced the folder (DIR/provenance.json, cli/provenance.h) and
 * this report. */
/* The model-form spread of DIR/forms/forms.json (gesopt forms, or the
 * optimise run's spread of its chosen design): the six forms' levels and
 * the rigid level side by side. */
static void sm_forms(FILE *h, const char *dir)
{
  json_t *f = sm_json_in(dir, "forms", "forms.json");
  if (!f) f = sm_json_in(dir, "", "forms.json");
  if (!f) return;
  const json_t *rows = json_object_get(f, "forms");
  fprintf(h, "<h3 id=\"forms\">Model-form spread</h3>\n<p>The design at %.0f N, %.0f r/min "
             "under the six model forms of the outer ring and the GES coupling (docs/model.md "
             "section 13) and on the rigid support: how much the answer depends on the form.</p>\n"
             "<table><tr><th>ring flexure</th><th>GES coupling</th><th>level (dB re 9.81e-3 "
             "m/s&sup2;)</th><th>rigid &minus; GES (dB)</th><th>cage slip (%%)</th></tr>\n",
          sm_num(f, "radial_load_N"), sm_num(f, "speed_rpm"));
  size_t i;
  const json_t *r;
  json_array_foreach(rows, i, r) {
    const int def = json_is_true(json_object_get(r, "default"));
    fputs(def ? "<tr><td><b>" : "<tr><td>", h);
    rp_esc(h, sm_str(r, "ring_flexure"));
    fputs(def ? " (this run)</b></td><td>" : "</td><td>", h);
    rp_esc(h, sm_str(r, "ges_coupling"));
    if (json_is_true(json_object_get(r, "steady")))
      fprintf(h, "</td><td>%.2f</td><td>%+.2f</td><td>%.3f</td></tr>\n", sm_num(r, "level_dB"),
              sm_num(r, "reduction_dB"), 100.0 * sm_num(r, "cage_slip"));
    else
      fputs("</td><td colspan=\"3\">not steady</td></tr>\n", h);
  }
  const double rl = sm_num(f, "rigid_level_dB");
  if (isfinite(rl)) fprintf(h, "<tr><td colspan=\"2\">rigid support</td><td>%.2f</td><td></td><td></td></tr>\n", rl);
  fprintf(h, "</table>\n<p class=\"note\">Spread over the six forms: %.2f dB.</p>\n",
          sm_num(f, "spread_dB"));
  json_decref(f);
}

static void sm_provenance(FILE *h, const char *dir)
{
  json_t *pv = sm_json_in(dir, "", "provenance.json");
  fputs("<h3>Provenance</h3>\n<table class=\"kv\">\n", h);
  if (pv) {
    const char *keys[][2] = {{"command_line", "command line"}, {"version", "gesopt version"},
                             {"commit", "commit"}, {"date_utc", "date (UTC)"}, {"host", "host"},
                             {"config_hash", "config hash (FNV-1a 64 of the resolved config)"},
                             {"model_hash", "model hash"}};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
      const char *v = sm_str(pv, keys[i][0]);
      if (!v) continue;
      fputs("<tr><th>run: ", h);
      rp_esc(h, keys[i][1]);
      fputs("</th><td><code>", h);
      rp_esc(h, v);
      fputs("</code></td></tr>\n", h);
    }
    json_decref(pv);
  } else {
    fputs("<tr><th>run</th><td>no provenance.json in this folder (written before provenance was "
          "recorded)</td></tr>\n", h);
  }
  char date[32] = "?", host[256] = "?";
  time_t now = time(NULL);
  struct tm tm;
  if (gmtime_r(&now, &tm)) strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
  if (gethostname(host, sizeof host - 1) != 0) snprintf(host, sizeof host, "?");
  host[sizeof host - 1] = '\0';
  fprintf(h, "<tr><th>this report</th><td>gesopt %s (commit %s), ", gs_version(), gs_commit());
  rp_esc(h, date);
  fputs(", host ", h);
  rp_esc(h, host);
  fputs("</td></tr>\n</table>\n", h);
}

/* ------------------------------------------------------------------------ */
/* The section                                                              */
/* ------------------------------------------------------------------------ */

int report_summary_section(FILE *h, const char *dir, const gs_params *p, const json_t *config,
                           const json_t *best)
{
  const double scatter2 = sqrt(2.0) * sm_level_scatter(config);
  fputs("<section id=\"summary\">\n<h2>Summary</h2>\n", h);
  sm_design(h, p, config, best);
  int said = 0;
  if (best) {
    sm_verdict_optimise(h, best, scatter2);
    sm_form_spread(h, best);
    said = 1;
    sm_verdict_point(h, dir, p, scatter2, 1);
  } else {
    said = sm_verdict_point(h, dir, p, scatter2, 0);
  }
  if (!said)
    fputs("<p class=\"verdict note\"><b>No level against the rigid support in this folder</b> "
          "(a study: see its section below for the levels on each support).</p>\n", h);
  int oom = sm_constraints(h, p, best) != 0;
  sm_not_explored(h, dir, p, config, best);

  sm_spectrum ges = {0}, rig = {0};
  int lg = sm_spectrum_load(dir, "ges", &ges), lr = sm_spectrum_load(dir, "rigid", &rig);
  if (lg > 0 && lr > 0) { /* a single run in dir itself (an older simulate --out) */
    if (p && p->model.support == SUPPORT_RIGID) lr = sm_spectrum_load(dir, "", &rig);
    else lg = sm_spectrum_load(dir, "", &ges);
    if (lg == 0 && !p) ges.label = "run";
  }
  oom |= lg < 0 || lr < 0;
  int hg = lg == 0, hr = lr == 0;
  if (hg || hr) {
    json_t *s = sm_json_in(dir, hg ? "ges" : "rigid", "summary.json");
    if (!s) s = sm_json_in(dir, "", "summary.json");
    sm_spectra_figure(h, &ges, &rig, sm_num(s, "f_vc_Hz"));
    json_decref(s);
  }
  sm_spectrum_destroy(&ges);
  sm_spectrum_destroy(&rig);
  sm_forms(h, dir);
  sm_provenance(h, dir);
  fputs("<p class=\"note\">Levels: L = 20 log10(a_rms / a0), a0 = 9.81e-3 m/s&sup2; (seed paper eq. 7), "
        "written " REPORT_DB_UNIT ".</p>\n</section>\n", h);
  return oom ? -1 : 0;
}
