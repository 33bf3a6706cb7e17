/*
 * summary.c - the report's summary section (summary.h): design, operating
 * point or envelope, the verdict against the rigid support, the
 * constraints' pass / FAIL, what was not explored, and the GES and rigid
 * spectra in one figure.
 *
 * Levels: L = 20 log10(a / a0), a0 = SIG_A0 = 9.81e-3 m/s^2 (seed paper
 * eq. 7); a spectral amplitude A is drawn as 20 log10(A / a0) on the same
 * reference.  Energy mean of weighted levels: 10 log10(sum w 10^(L/10) /
 * sum w) (the energy_mean objective, src/signal/objective.c).
 */
#include "report/summary.h"
#include "report/report_impl.h"

#include "base/alloc.h"
#include "base/util.h"
#include "base/units.h"
#include "base/version.h"
#include "io/config.h"
#include "optim/constraints.h"
#include "optim/verdict.h"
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

static const char *verdict_class(verdict_kind k)
{
  switch (k) {
  case VERDICT_QUIETER: return "pass";
  case VERDICT_LOUDER: return "fail";
  default: return "note";
  }
}

/* scatter of one level (dB): the config's design.level_scatter_dB, else
 * the default */
static double sm_level_scatter(const gs_params *p)
{
  return p ? p->design.level_scatter : VERDICT_LEVEL_SCATTER_DB;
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
    fprintf(h, "<tr><th>envelope</th><td>%d point%s (F_r N @ r/min, weight):", p->envelope.count,
            gs_plural(p->envelope.count));
    for (int i = 0; i < p->envelope.count; i++)
      fprintf(h, "%s %.6g @ %.6g (%.3g)", i ? ";" : "", p->envelope.point[i].radial_load,
              p->envelope.point[i].speed * 30.0 / GS_PI, p->envelope.point[i].weight);
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
}

/* The headline of an optimisation: best.json's envelope verdict, its
 * words as they are.  1 when shown. */
static int sm_headline(FILE *h, const json_t *best)
{
  verdict v;
  if (!verdict_from_json(json_object_get(best, "verdict"), &v)) return 0;
  const json_t *pts = json_object_get(best, "points");
  const char *fid = rp_jstr(best, "fidelity", NULL);
  const double wc = rp_jget(json_object_get(best, "verdict"), "window_revolutions");
  /* a verdict at settings coarser than the converged defaults is not
   * drawn as a confident one: its box is the caution's colour */
  const int cautioned = rp_jstr(json_object_get(best, "verdict"), "caution", NULL) != NULL;
  fprintf(h, "<p class=\"verdict headline %s%s\" id=\"verdict\">", verdict_class(v.kind),
          cautioned ? " cautioned" : "");
  /* a run that did not finish: its best is of the designs evaluated so far
   * (best.json's interrupted), said before the verdict */
  if (json_is_true(json_object_get(best, "interrupted")))
    fputs("<b>Interrupted: the verdict is of the designs evaluated so far</b> (resume the run "
          "to finish it).<br>", h);
  fprintf(h, "<b>Over the envelope (%zu operating point%s", json_array_size(pts),
          gs_plural((long)json_array_size(pts)));
  if (isfinite(wc)) fprintf(h, ", %.4g-revolution window", wc);
  fputs(") the chosen design is ", h);
  rp_esc(h, v.words);
  fputs(".</b><br>", h);
  /* design.scenarios: the headline is how many say quieter; the line
   * above is the first scenario's */
  const char *sw = rp_jstr(best, "scenarios_words", NULL);
  if (sw) {
    const char *s0 = rp_jstr(json_array_get(json_object_get(best, "scenarios"), 0), "name", NULL);
    fputs("<b>Over the scenarios (design.scenarios) the chosen design is ", h);
    rp_esc(h, sw);
    fputs(".</b> (<a href=\"#scenarios\">Scenarios</a>; the line above and the levels below "
          "are under scenario ", h);
    rp_esc(h, s0 ? s0 : "?");
    fputs(".)<br>", h);
  }
  const double lr = rp_jget(json_object_get(best, "verdict"), "rigid_objective_dB");
  fprintf(h, "<span class=\"note\">Objective (%s) of the envelope's levels: GES %.2f, rigid support "
             "%.2f " REPORT_DB_UNIT "; D = L<sub>GES</sub> &minus; L<sub>rigid</sub> = %+.2f dB "
             "against the %.2f dB scatter of a difference",
          rp_jstr(best, "objective", "aggregate"), lr + v.difference_dB,
          lr, v.difference_dB, v.scatter_dB);
  if (fid) {
    fputs("; confirmation fidelity: ", h);
    rp_esc(h, fid);
  }
  fputs(" (best.json).</span>", h);
  const char *caution = rp_jstr(json_object_get(best, "verdict"), "caution", NULL);
  if (caution) {
    fputs("<br><span class=\"caution\"><b>Caution: the confirmation's settings are ", h);
    rp_esc(h, caution);
    fputs(".</b></span>", h);
  }
  fputs("</p>\n", h);
  return 1;
}

/* What the run found at an edge: active constraints and variables at a
 * bound, in words (best.json's constraints and at_bound). */
static void sm_edges(FILE *h, const json_t *best)
{
  const json_t *cj = json_object_get(best, "constraints"), *ab = json_object_get(best, "at_bound");
  int any = 0;
  const char *key;
  const json_t *val;
  json_object_foreach((json_t *)cj, key, val) {
    if (!json_is_true(json_object_get(val, "active"))) continue;
    fprintf(h, "%s", any++ ? "" : "<ul class=\"edges\">\n");
    fputs("<li>The design sits on the <b>", h);
    rp_esc(h, key);
    fprintf(h, "</b> constraint: %.4g against the limit %.4g ", rp_jget(val, "value"),
            rp_jget(val, "limit"));
    rp_esc(h, rp_jstr(val, "unit", NULL));
    fprintf(h, " (margin %.2f %%, %s); the optimum is held by it, not by the level.</li>\n",
            rp_jget(val, "margin_percent"), json_is_true(json_object_get(val, "pass")) ? "passes" : "FAILS");
  }
  size_t i;
  json_array_foreach((json_t *)ab, i, val) {
    const char *w = rp_jstr(val, "words", NULL);
    if (!w) continue;
    fprintf(h, "%s", any++ ? "" : "<ul class=\"edges\">\n");
    fputs("<li>", h);
    rp_esc(h, w);
    fputs(".</li>\n", h);
  }
  if (any) fputs("</ul>\n", h);
}

/* best.json's verdict at each envelope point: its words as they are (else,
 * for a best.json without a verdict, the verdict module's on its points). */
static void sm_points(FILE *h, const json_t *best, const gs_params *p)
{
  const json_t *vp = json_object_get(json_object_get(best, "verdict"), "points");
  const json_t *pts = json_is_array(vp) ? vp : json_object_get(best, "points");
  size_t n = json_array_size(pts);
  if (!n) return;
  const double S = verdict_difference_scatter(sm_level_scatter(p), p ? p->steady.measure_revolutions
                                                                       : VERDICT_REF_WINDOW);
  fputs("<table class=\"data\">\n<tr><th>F_r (N)</th><th>speed (r/min)</th>"
        "<th>GES level (" REPORT_DB_UNIT ")</th><th>rigid level (" REPORT_DB_UNIT ")</th>"
        "<th>D = GES &minus; rigid (dB)</th><th>verdict at the point</th></tr>\n", h);
  for (size_t i = 0; i < n; i++) {
    const json_t *q = json_array_get(pts, i);
    double lg = rp_jget(q, "level_dB"), lr = rp_jget(q, "rigid_level_dB");
    verdict v;
    if (!verdict_from_json(q, &v)) verdict_make(lg - lr, S, "the rigid support", &v);
    fprintf(h, "<tr><td>%.6g</td><td>%.6g</td><td>%.2f</td><td>%.2f</td><td>%+.2f</td>"
               "<td class=\"%s\">", rp_jget(q, "radial_load_N"), rp_jget(q, "speed_rpm"), lg, lr,
            lg - lr, verdict_class(v.kind));
    rp_esc(h, v.words);
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
  const json_t *seed = json_object_get(best, "seed_reference");
  const char *sw = rp_jstr(seed, "words", NULL);
  if (sw) {
    fputs("<p>The seed's design (n 24, H 0.4 mm, H&prime; 1.2 mm, &alpha; 2.5&deg;, the reference) is ", h);
    rp_esc(h, sw);
    const char *aw = rp_jstr(json_object_get(best, "verdict"), "against_seed", NULL);
    if (aw) {
      fputs("; the chosen design is ", h);
      rp_esc(h, aw);
    }
    fputs(".</p>\n", h);
  }
}

/* One stress cell by the stress constraint's rule (con_describe): the
 * design stress (dynamic factor x checked static beam stress) against
 * allowable / safety factor; from the row's constraints.stress, else (a
 * best.json before issue 37) from its checked static stress and p's
 * factors. */
static void sm_stress_cell(FILE *h, const json_t *con, double checked_MPa, const gs_params *p)
{
  double v = rp_jget(con, "value"), lim = rp_jget(con, "limit");
  if (!con && p) {
    v = checked_MPa * p->design.dynamic_factor;
    lim = p->ges.allowable_stress * 1e-6 / (p->design.safety_factor > 0.0 ? p->design.safety_factor : 1.0);
  }
  if (!isfinite(v) || !isfinite(lim)) {
    fputs("<td class=\"note\">not checked</td>", h);
    return;
  }
  const int pass = con ? json_is_true(json_object_get(con, "pass")) : v <= lim;
  fprintf(h, "<td class=\"%s\">%.1f %s %.1f%s</td>", pass ? "pass" : "fail", v,
          pass ? "&le;" : "&gt;", lim, pass ? "" : " <b>FAILS</b>");
}

/* best.json's model-form spread over the envelope (optimise, issue 24):
 * whether the verdict holds under every form, in best.json's words, and
 * each form's envelope objective against the rigid support. */
static void sm_form_spread(FILE *h, const json_t *best, const gs_params *p)
{
  const json_t *fs = json_object_get(best, "form_spread");
  const char *words = rp_jstr(best, "form_spread_words", NULL);
  if (!json_is_array(fs) || !words) return;
  (void)words; /* said in the first screen's spread (summary_first.c) */
  fputs("<h3 id=\"forms-envelope\">Model forms over the envelope</h3>\n<p class=\"note\">The "
        "chosen design's envelope objective under each model form at the confirmation fidelity "
        "(best.json form_spread), its constraints checked under that form as the optimiser "
        "checks them.</p>\n"
        "<table class=\"data compact\">\n<tr><th>ring flexure</th><th>GES coupling</th><th>objective ("
        REPORT_DB_UNIT ")</th><th>D = GES &minus; rigid (dB)</th><th>verdict</th>"
        "<th>design stress against the limit (MPa; the stress constraint)</th>", h);
  /* the break-even support damping (best.json form_spread_damping) */
  const json_t *dm = json_object_get(best, "form_spread_damping");
  if (json_is_object(dm)) {
    fputs("<th>support damping: D at its ends and the break-even (", h);
    rp_esc(h, rp_jstr(dm, "fidelity", ""));
    fputs(")</th>", h);
  }
  fputs("</tr>\n", h);
  size_t i;
  const json_t *r;
  json_array_foreach(fs, i, r) {
    const int def = json_is_true(json_object_get(r, "default"));
    const int own = json_is_true(json_object_get(r, "config"));
    fputs("<tr><td>", h);
    rp_esc(h, rp_jstr(r, "ring_flexure", NULL));
    fputs("</td><td>", h);
    rp_esc(h, rp_jstr(r, "ges_coupling", NULL));
    fprintf(h, "%s%s</td><td>%.2f</td><td>%+.2f</td><td>", def ? " (default)" : "",
            own && !def ? " (config)" : "", rp_jget(r, "objective_dB"), rp_jget(r, "difference_dB"));
    rp_esc(h, rp_jstr(json_object_get(r, "verdict"), "words", NULL));
    sm_stress_cell(h, json_object_get(json_object_get(r, "constraints"), "stress"),
                   rp_jget(r, "beam_stress_static_MPa"), p);
    if (json_is_object(dm)) {
      fputs("<td>", h);
      rp_esc(h, rp_jstr(r, "damping_words", "-"));
      fputs("</td>", h);
    }
    fputs("</tr>\n", h);
  }
  fputs("</table>\n", h);
}

/* best.json's scenarios (design.scenarios): the chosen design's envelope
 * objective under each scenario at the confirmation fidelity, each against
 * its own rigid support, and how many say quieter. */
static void sm_scenarios(FILE *h, const json_t *best)
{
  const json_t *sc = json_object_get(best, "scenarios");
  const char *words = rp_jstr(best, "scenarios_words", NULL);
  if (!json_is_array(sc) || !words) return;
  const char *agg = rp_jstr(best, "scenario_aggregate", NULL);
  fputs("<h3 id=\"scenarios\">Scenarios: the design over plausible models</h3>\n<p "
        "class=\"verdict\"><b>The chosen design is ", h);
  rp_esc(h, words);
  fprintf(h, ".</b> Its objective, %.2f " REPORT_DB_UNIT ", is the %s of the scenarios' "
          "objectives (design.scenario_aggregate: ", rp_jget(best, "objective_dB"),
          agg && !strcmp(agg, "mean") ? "mean" : "largest");
  rp_esc(h, agg ? agg : "");
  fputs(").</p>\n<p class=\"note\">Each scenario is the config with its overrides "
        "(design.scenarios); the design was optimised with every scenario's envelope objective "
        "and constraints, at each stage's fidelity; the numbers are at the confirmation fidelity "
        "(best.json scenarios).</p>\n<table class=\"data compact\">\n<tr><th>scenario</th>"
        "<th>objective (" REPORT_DB_UNIT ")</th><th>rigid support (" REPORT_DB_UNIT ")</th>"
        "<th>D = GES &minus; rigid (dB)</th><th>verdict</th><th>rigid runs of</th></tr>\n", h);
  size_t i;
  const json_t *r;
  json_array_foreach(sc, i, r) {
    fputs("<tr><td>", h);
    rp_esc(h, rp_jstr(r, "name", NULL));
    fprintf(h, "</td><td>%.2f</td><td>%.2f</td><td>%+.2f</td><td>", rp_jget(r, "objective_dB"),
            rp_jget(r, "rigid_objective_dB"), rp_jget(r, "difference_dB"));
    rp_esc(h, rp_jstr(r, "words", NULL));
    fputs("</td><td>", h);
    rp_esc(h, rp_jstr(r, "rigid_reference", NULL));
    fputs("</td></tr>\n", h);
  }
  fputs("</table>\n", h);
}

/* The model-form sentence: best.json's form_spread (the envelope under
 * each form), else forms.json's (the operating point), counted by
 * verdict_count_words, with the constraints under every form.  A folder
 * of `gesopt forms` alone (no best.json) has it as its headline.  1 when
 * shown. */
static int sm_forms_sentence(FILE *h, const char *dir, const json_t *best)
{
  const json_t *fs = json_object_get(best, "form_spread");
  if (json_is_object(fs)) fs = json_object_get(fs, "forms");
  json_t *fj = NULL;
  const char *where = "over the envelope";
  if (!json_is_array(fs)) {
    fj = rp_json_in(dir, "forms/forms.json");
    if (!fj) fj = rp_json_in(dir, "forms.json");
    fs = json_object_get(fj, "forms");
    where = "at the operating point";
  }
  verdict_kind k[64];
  int n = 0;
  size_t i;
  const json_t *r;
  json_array_foreach((json_t *)fs, i, r) {
    verdict v;
    if (n >= 64 || !verdict_from_json(json_object_get(r, "verdict"), &v)) continue;
    k[n++] = v.kind;
  }
  if (n > 0) {
    char w[VERDICT_WORDS];
    verdict_count_words(k, n, "model forms", w, sizeof w);
    fprintf(h, "<p class=\"verdict note%s\"><b>Model forms %s", best ? "" : " headline", where);
    if (fj && !best)
      fprintf(h, " (%.6g N, %.6g r/min)", rp_jget(fj, "radial_load_N"), rp_jget(fj, "speed_rpm"));
    /* the config's own form first: the verdict the spread is read against */
    const json_t *own = NULL;
    json_array_foreach((json_t *)fs, i, r) if (json_is_true(json_object_get(r, "config"))) own = r;
    verdict ov;
    if (!best && own && verdict_from_json(json_object_get(own, "verdict"), &ov)) {
      char on[96];
      rp_form_name(own, on, sizeof on);
      fputs(": under the config's form, ", h);
      rp_esc(h, on);
      fputs(", the design is ", h);
      rp_esc(h, ov.words);
      fputs("; it is ", h);
    } else {
      fprintf(h, ": %s is ", best ? "the chosen design" : "the design");
    }
    rp_esc(h, w);
    fputs(".</b> (<a href=\"#forms\">model-form spread</a>)</p>\n", h);
    rp_summary_form_constraints(h, fs);
  }
  json_decref(fj);
  return n > 0;
}

/* The verdict at the operating point from ges/ and rigid/ summary.json
 * (simulate --support both, optimise's design run), by the verdict module
 * at the config's window. */
static int sm_verdict_point(FILE *h, const char *dir, const gs_params *p, const json_t *best)
{
  const int is_design_run = best != NULL;
  json_t *sg = rp_json_in(dir, "ges/summary.json");
  json_t *sr = rp_json_in(dir, "rigid/summary.json");
  json_t *s1 = (!sg && !sr) ? rp_json_in(dir, "summary.json") : NULL;
  int shown = 0;
  char op[200] = "one operating point";
  if (p)
    snprintf(op, sizeof op, "one operating point, F_r = %.6g N, %.6g r/min, %.4g-revolution "
             "window, %d slices", p->operating.radial_load, p->operating.speed * 30.0 / GS_PI,
             p->steady.measure_revolutions, p->model.slices);
  if (sg && sr) {
    double lg = rp_jget(sg, "acceleration_level_dB"), lr = rp_jget(sr, "acceleration_level_dB");
    verdict v;
    /* best.json's design_run verdict as written by optimise, else the
     * verdict module on these levels at the config's window */
    if (!verdict_from_json(json_object_get(json_object_get(best, "design_run"), "verdict"), &v))
      verdict_make(lg - lr, verdict_difference_scatter(sm_level_scatter(p), p ? p->steady.measure_revolutions
                                                                             : VERDICT_REF_WINDOW),
                   "the rigid support", &v);
    char caution[400];
    const int cautioned = p && verdict_caution(p, caution, sizeof caution);
    fprintf(h, "<p class=\"verdict %s%s%s\"><b>%s (%s): %s ", verdict_class(v.kind),
            is_design_run ? "" : " headline", cautioned ? " cautioned" : "",
            is_design_run ? "Design run" : "Verdict", op,
            is_design_run ? "the chosen design is" : "the GES is");
    rp_esc(h, v.words);
    fprintf(h, ".</b> (GES %.2f, rigid %.2f " REPORT_DB_UNIT "; D = %+.2f dB; scatter of a "
               "difference %.2f dB", lg, lr, v.difference_dB, v.scatter_dB);
    const double wc = rp_jget(json_object_get(best, "verdict"), "window_revolutions");
    if (is_design_run && p && isfinite(wc) && wc != p->steady.measure_revolutions)
      fprintf(h, "; the envelope rows above are at the confirmation's %.4g-revolution window, so "
                 "the same point's levels differ by their scatter", wc);
    fputs(")", h);
    if (cautioned) {
      fputs("<br><span class=\"caution\"><b>Caution: these settings are ", h);
      rp_esc(h, caution);
      fputs(".</b></span>", h);
    }
    fputs("</p>\n", h);
    /* whose verdict: one run is of one model form */
    if (!is_design_run && p) {
      gs_params d;
      cfg_defaults(&d);
      const int dflt = p->ring.flexure == d.ring.flexure && p->ges.coupling == d.ges.coupling;
      fprintf(h, "<p class=\"note\"><b>Whose verdict.</b> The config's model form, %s / %s",
              ring_flexure_name(p->ring.flexure), ges_coupling_name(p->ges.coupling));
      if (dflt)
        fputs(", the project's default (docs/validation.md section 2.5: the seed's own form, the "
              "one to read)", h);
      else
        fprintf(h, "; the project's default is %s / %s (docs/validation.md section 2.5)",
                ring_flexure_name(d.ring.flexure), ges_coupling_name(d.ges.coupling));
      fputs("; how the verdict depends on the form: <code>gesopt forms FILE</code>.</p>\n", h);
    }
    /* the sensor's column only where the runs have one (a config without a
     * sensor section gives the table it gave before) */
    const int sensor =
        json_object_get(sg, "sensor_level_dB") || json_object_get(sr, "sensor_level_dB");
    fputs("<table class=\"data\">\n<tr><th>support</th><th>steady</th><th>level (" REPORT_DB_UNIT
          ")</th><th>a_rms (m/s&sup2;)</th><th>transmitted force level, F/m<sub>o</sub> ("
          REPORT_DB_UNIT ")</th>", h);
    if (sensor)
      fputs("<th>sensor level, accelerometer on the housing (" REPORT_DB_UNIT ")</th>", h);
    fputs("<th>cage slip (%)</th><th>f_vc (Hz)</th><th>q_max (N)</th></tr>\n", h);
    const json_t *s[2] = {sg, sr};
    const char *name[2] = {"GES", "rigid"};
    for (int i = 0; i < 2; i++) {
      fprintf(h, "<tr><td>%s</td><td>%s</td><td>%.2f</td><td>%.4g</td><td>%.2f</td>",
              name[i], json_is_true(json_object_get(s[i], "steady")) ? "yes" : "<b>no</b>",
              rp_jget(s[i], "acceleration_level_dB"), rp_jget(s[i], "a_rms_m_s2"),
              rp_jget(s[i], "housing_acceleration_level_dB"));
      if (sensor) fprintf(h, "<td>%.2f</td>", rp_jget(s[i], "sensor_level_dB"));
      fprintf(h, "<td>%.3f</td><td>%.2f</td><td>%.2f</td></tr>\n",
              100.0 * rp_jget(s[i], "cage_slip"), rp_jget(s[i], "f_vc_Hz"), rp_jget(s[i], "q_max_N"));
    }
    fputs("</table>\n", h);
    shown = 1;
  } else if (sg || sr || s1) {
    const json_t *s = sg ? sg : sr ? sr : s1;
    const char *sup = sg ? "GES" : sr ? "rigid support" : (p && p->model.support == SUPPORT_RIGID ? "rigid support" : "GES");
    fprintf(h, "<p class=\"verdict note\"><b>At %s on the %s: level %.2f " REPORT_DB_UNIT
               "%s.</b> No run on the other support in this folder, so no verdict against the "
               "rigid support (<code>gesopt simulate FILE --support both --out DIR</code>).</p>\n",
            op, sup, rp_jget(s, "acceleration_level_dB"),
            json_is_true(json_object_get(s, "steady")) ? "" : " (<b>not steady</b>)");
    shown = 1;
  }
  json_decref(sg);
  json_decref(sr);
  json_decref(s1);
  return shown;
}

/* A sweep folder's answer: its swept designs against the rigid support,
 * counted from sweep.csv's verdict words (the verdict module's).  1 when
 * sweep.csv could not be read for want of memory (the report is then
 * incomplete), else 0. */
static int sm_sweep_sentence(FILE *h, const char *dir)
{
  char path[SM_PATH];
  snprintf(path, sizeof path, "%s/sweep.csv", dir);
  int oom = 0;
  csv_table *t = rp_csv_load(path, &oom);
  if (!t) return oom != 0;
  int cs = rp_csv_col(t, "support"), cv = rp_csv_col(t, "verdict");
  verdict_kind k[1024];
  int n = 0;
  for (int r = 0; cs >= 0 && cv >= 0 && r < t->nrows && n < 1024; r++) {
    if (strcmp(rp_csv_at(t, r, cs), "ges") != 0) continue;
    const char *w = rp_csv_at(t, r, cv);
    k[n++] = !strncmp(w, "quieter", 7) ? VERDICT_QUIETER : !strncmp(w, "louder", 6) ? VERDICT_LOUDER
             : !strncmp(w, "indistinguishable", 17) ? VERDICT_SAME : VERDICT_NA;
  }
  char what[400];
  rp_sweep_what(t, n, what, sizeof what);
  rp_csv_destroy(t);
  if (!n) return 0;
  char w[VERDICT_WORDS];
  /* "... under 3 of 3 values of ges.damping_ratio": the count after "of" */
  const char *of = strstr(what, " ");
  verdict_count_words(k, n, of ? of + 1 : what, w, sizeof w);
  fputs("<p class=\"verdict headline note\"><b>Sweep: the GES is ", h);
  rp_esc(h, w);
  fputs(", each at its own point.</b><br><span class=\"note\">Each design's levels, difference "
        "and constraints: <a href=\"#sweep\">the sweep section</a>.</span></p>\n", h);
  return 0;
}

/* One constraint row in the one convention (constraints.h, con_desc). */
static void sm_constraint_row(FILE *h, const char *name, const char *req, double value,
                              double limit, const char *unit, const char *load_case,
                              double margin, int pass, int active)
{
  fputs("<tr><td>", h);
  rp_esc(h, name);
  fputs("</td><td>", h);
  rp_esc(h, req);
  fprintf(h, "</td><td>%.4g</td><td>%.4g</td><td>", value, limit);
  rp_esc(h, unit);
  fputs("</td><td>", h);
  rp_esc(h, load_case);
  fprintf(h, "</td><td>%+.2f%s</td><td class=\"%s\">%s</td></tr>\n", margin,
          active ? " (<b>active</b>)" : "", pass ? "pass" : "fail", pass ? "pass" : "FAIL");
}

/* best.json's constraints as written (con_describe of the run), else
 * con_describe of the design at the largest envelope load.  0, or -1 when
 * the constraint check ran out of memory. */
static int sm_constraints(FILE *h, const char *dir, const gs_params *p, const json_t *best)
{
  const int sweep = rp_file_exists(dir, "sweep.csv");
  const json_t *cj = best ? json_object_get(best, "constraints") : NULL;
  con_values cv;
  int have_cv = 0;
  /* best.json's own statement of each constraint (con_describe); an
   * older best.json without it is checked here */
  int from_best = 0;
  {
    const char *key;
    const json_t *val;
    json_object_foreach((json_t *)cj, key, val) from_best |= json_is_boolean(json_object_get(val, "pass"));
  }
  double fmax = 0.0;
  if (!from_best && p) {
    fmax = con_max_load(p);
    gs_error e;
    gs_error_clear(&e);
    gs_status cst = con_evaluate(p, fmax, opt_static_ges, NULL, &cv, &e);
    if (cst == GS_ENOMEM) return -1;
    have_cv = cst == GS_OK;
  }
  if (!from_best && !have_cv) return 0;
  fputs("<h3>Constraints</h3>\n<table class=\"data\">\n<tr><th>constraint</th><th>requirement</th>"
        "<th>value</th><th>limit</th><th>unit</th><th>load case</th><th>margin (% of limit; "
        "active below 1 %)</th><th>result</th></tr>\n", h);
  int nfail = 0;
  if (from_best) {
    const char *key;
    const json_t *val;
    json_object_foreach((json_t *)cj, key, val) {
      if (!json_is_boolean(json_object_get(val, "pass"))) continue;
      int pass = json_is_true(json_object_get(val, "pass"));
      const char *req = rp_jstr(val, "requirement", NULL), *unit = rp_jstr(val, "unit", NULL),
                 *lc = rp_jstr(val, "load_case", NULL);
      sm_constraint_row(h, key, req ? req : "", rp_jget(val, "value"), rp_jget(val, "limit"),
                        unit ? unit : "", lc ? lc : "", rp_jget(val, "margin_percent"), pass,
                        json_is_true(json_object_get(val, "active")));
      nfail += !pass;
    }
  } else {
    for (int i = 0; i < CON_COUNT; i++) {
      con_desc d;
      if (!con_describe(p, fmax, &cv, i, &d)) continue;
      sm_constraint_row(h, d.name, d.requirement, d.value, d.limit, d.unit, d.load_case,
                        d.margin_pct, d.pass, d.active);
      nfail += !d.pass;
    }
  }
  fputs("</table>\n", h);
  fprintf(h, "<p>%s (optim/constraints.h; beam stress and deflection: the larger of the "
             "rigid-ring and flexible-ring estimates, docs/model.md).</p>\n",
          from_best ? "As the optimiser checked them (best.json)"
          : sweep ? "The config's base design, checked here; each swept design's constraints "
                    "are in the sweep section"
                  : "Checked here");
  /* the sentence agrees with the per-form tables: a form under which a
   * constraint fails is named (best.json form_spread, else forms.json) */
  json_t *fj = NULL;
  const json_t *fs = best ? json_object_get(best, "form_spread") : NULL;
  if (!json_is_array(fs)) {
    fj = rp_json_in(dir, "forms/forms.json");
    if (!fj) fj = rp_json_in(dir, "forms.json");
    fs = json_object_get(fj, "forms");
  }
  int fails_elsewhere = 0;
  size_t i;
  const json_t *r;
  char fw[800];
  json_array_foreach((json_t *)fs, i, r) {
    if (json_is_true(json_object_get(r, "config"))) continue;
    fails_elsewhere += rp_constraint_fails(json_object_get(r, "constraints"), fw, sizeof fw) > 0;
  }
  json_decref(fj);
  fprintf(h, "<p class=\"verdict %s\"><b>%s%s</b></p>\n", nfail ? "fail" : fails_elsewhere ? "note" : "pass",
          nfail ? "The design FAILS at least one constraint under its own model form"
                : "Every constraint passes under the design's own model form",
          fails_elsewhere ? "; under another form one fails (<a href=\"#constraints-forms\">the "
                            "constraints under every form</a>)." : ".");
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
  fprintf(h, "<li>%d design%s in history.csv: n took %d of %d values (%d..%d)", rows, gs_plural(rows), ndistinct,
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
    const char *cov = rp_jstr(best, "coverage", NULL);
    if (cov) {
      fputs("<li>Coverage of the design space: ", h);
      rp_esc(h, cov);
      fputs(".</li>\n", h);
    } else if (p) {
      sm_coverage_history(h, dir, p);
    }
    double ev = rp_jget(best, "evaluations");
    const char *stop = rp_jstr(best, "stop_reason", NULL);
    const json_t *stages = json_object_get(best, "stages");
    fprintf(h, "<li>Budget: %.0f evaluations", ev);
    if (json_is_array(stages) && json_array_size(stages) > 0) {
      fputs(" (", h);
      for (size_t i = 0; i < json_array_size(stages); i++) {
        const json_t *sg = json_array_get(stages, i);
        const char *nm = rp_jstr(sg, "stage", NULL);
        fprintf(h, "%s%s %.0f of %.0f", i ? ", " : "", nm ? nm : "stage", rp_jget(sg, "designs"),
                rp_jget(sg, "budget"));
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
  } else if (!rp_file_exists(dir, "sweep.csv") && !rp_file_exists(dir, "envelope.csv")) {
    fputs("<li>One operating point: no envelope, no design optimisation "
          "(<code>gesopt optimise</code>), no load &times; speed map (<code>gesopt envelope</code>).</li>\n", h);
  }
  if (!rp_file_exists(dir, "robust.csv"))
    fputs("<li>Manufacturing tolerances of H, H&prime;, &alpha; (<code>gesopt robust</code>): not run "
          "in this folder.</li>\n", h);
  char b[64];
  const char *dof = sm_cfg_text(cfg, "model", "dof", b, sizeof b);
  if (!dof || !strcmp(dof, "planar"))
    fputs("<li>Roller tilt, skew and rib contacts (model.dof = spatial), misalignment: not simulated.</li>\n", h);
  if (rp_file_exists(dir, "forms/forms.json") || rp_file_exists(dir, "forms.json") ||
      json_object_get(best, "form_spread"))
    ;  /* the model-form spread is in this folder: no note */
  else if (sm_cfg_text(cfg, "ring", "flexure", b, sizeof b))
    fputs("<li>Other model forms (ring.flexure, ges.coupling): one form only in this folder; "
          "<code>gesopt forms FILE</code> gives the spread.</li>\n", h);
  else
    fputs("<li>Model-form uncertainty (other ring and support models): not assessed.</li>\n", h);
  fputs("<li>Fatigue life, temperature and housing flexibility: outside the model "
        "(docs/model.md).</li>\n</ul>\n", h);
}

/* What produced the folder (DIR/provenance.json, cli/provenance.h) and
 * this report. */
/* 1 when design objects a and b (arc_count and the three values on the
 * design grid of optim/design.h, 1e-4 of the config unit) are the same. */
static int sm_same_design(const json_t *a, const json_t *b)
{
  if (!json_is_object(a) || !json_is_object(b)) return 0;
  static const char *const keys[] = {"beam_thickness_mm", "groove_gap_mm", "transition_angle_deg"};
  if (json_integer_value(json_object_get(a, "arc_count")) !=
      json_integer_value(json_object_get(b, "arc_count")))
    return 0;
  for (int k = 0; k < 3; k++)
    if (llround(json_number_value(json_object_get(a, keys[k])) * 1e4) !=
        llround(json_number_value(json_object_get(b, keys[k])) * 1e4))
      return 0;
  return 1;
}

/* The model-form spread of DIR/forms/forms.json (gesopt forms, or the
 * optimise run's spread of its chosen design): the six forms' levels and
 * the rigid level side by side.  Beside an optimisation's best.json only
 * the spread of its chosen design is shown (forms.json's "design"). */
static void sm_forms(FILE *h, const char *dir, const json_t *best)
{
  json_t *f = rp_json_in(dir, "forms/forms.json");
  if (!f) f = rp_json_in(dir, "forms.json");
  if (!f) return;
  const json_t *bd = best ? json_object_get(best, "design") : NULL;
  if (bd && !sm_same_design(json_object_get(f, "design"), bd)) {
    fputs("<p class=\"note\">The model-form spread in forms/forms.json is not of this run's "
          "chosen design; it is not shown (resume the run to compute the chosen design's).</p>\n",
          h);
    json_decref(f);
    return;
  }
  const json_t *rows = json_object_get(f, "forms");
  fprintf(h, "<h3 id=\"forms\">Model-form spread at the operating point</h3>\n<p>The design "
             "at one operating point, %.6g N, %.6g r/min, under the %zu model forms of the outer "
             "ring and the GES coupling (docs/model.md sections 13, 17) and on the rigid support: how "
             "much the answer depends on the form at this point (forms.json). %s Stress: the "
             "stress constraint's design stress (dynamic factor &times; checked static beam "
             "stress at the largest envelope load) against allowable / safety factor, as the "
             "optimiser checks it; the dynamic run's largest beam stress beside it is shown, not "
             "flagged.</p>\n"
             "<table class=\"data compact\"><tr><th>ring flexure</th><th>GES coupling</th><th>level ("
             REPORT_DB_UNIT ")</th><th>D = GES &minus; rigid (dB)</th><th>verdict</th>"
             "<th>design stress against the limit (MPa)</th><th>dynamic run's beam stress (MPa)"
             "</th><th>constraints</th><th>cage slip (%%)</th>",
          rp_jget(f, "radial_load_N"), rp_jget(f, "speed_rpm"), json_array_size(json_object_get(f, "forms")),
          best ? "Its count is of this one point; the verdict's count over the envelope is "
                 "the one above (best.json form_spread, <a href=\"#form-points\">every form at "
                 "every point</a>)."
               : "");
  const int damp = json_is_object(json_object_get(f, "damping"));
  fputs(damp ? "<th>support damping: D at its ends and the break-even</th></tr>\n" : "</tr>\n", h);
  size_t i;
  const json_t *r;
  json_array_foreach(rows, i, r) {
    const int def = json_is_true(json_object_get(r, "default"));
    const int own = json_is_true(json_object_get(r, "config"));
    fputs(def ? "<tr><td><b>" : "<tr><td>", h);
    rp_esc(h, rp_jstr(r, "ring_flexure", NULL));
    fputs(def ? "</b></td><td><b>" : "</td><td>", h);
    rp_esc(h, rp_jstr(r, "ges_coupling", NULL));
    fprintf(h, "%s%s%s", def ? " (default)" : "", own && !def ? " (config)" : "", def ? "</b>" : "");
    verdict v;
    if (json_is_true(json_object_get(r, "steady"))) {
      const json_t *cons = json_object_get(r, "constraints");
      fprintf(h, "</td><td>%.2f</td><td>%+.2f</td><td>", rp_jget(r, "level_dB"),
              rp_jget(r, "difference_dB"));
      if (verdict_from_json(json_object_get(r, "verdict"), &v)) rp_esc(h, v.words);
      fputs("</td>", h);
      sm_stress_cell(h, json_object_get(cons, "stress"), (double)NAN, NULL);
      fprintf(h, "<td>%.0f</td>", rp_jget(r, "beam_stress_max_MPa"));
      char fw[800];
      if (!json_is_object(cons)) fputs("<td class=\"note\">not checked in this file</td>", h);
      else if (rp_constraint_fails(cons, fw, sizeof fw)) {
        fputs("<td class=\"fail\">FAIL: ", h);
        rp_esc(h, fw);
        fputs("</td>", h);
      } else fputs("<td class=\"pass\">pass</td>", h);
      fprintf(h, "<td>%.3f</td>", 100.0 * rp_jget(r, "cage_slip"));
      if (damp) {
        fputs("<td>", h);
        rp_esc(h, rp_jstr(r, "damping_words", "-"));
        fputs("</td>", h);
      }
      fputs("</tr>\n", h);
    } else {
      fprintf(h, "</td><td colspan=\"%d\">not steady</td></tr>\n", damp ? 8 : 7);
    }
  }
  const double rl = rp_jget(f, "rigid_level_dB");
  if (isfinite(rl))
    fprintf(h, "<tr><td colspan=\"2\">rigid support</td><td>%.2f</td><td colspan=\"%d\">n/a: no "
               "beams</td></tr>\n", rl, damp ? 7 : 6);
  fprintf(h, "</table>\n<p class=\"note\">Spread of the level over the %zu forms: %.2f dB.</p>\n",
          json_array_size(rows), rp_jget(f, "spread_dB"));
  json_decref(f);
}

static void sm_provenance(FILE *h, const char *dir)
{
  json_t *pv = rp_json_in(dir, "provenance.json");
  fputs("<h3>Provenance</h3>\n<table class=\"kv\">\n", h);
  if (pv) {
    const char *keys[][2] = {{"command_line", "command line"}, {"version", "gesopt version"},
                             {"commit", "commit"}, {"date_utc", "date (UTC)"}, {"host", "host"},
                             {"config_hash", "config hash (FNV-1a 64 of the resolved config)"},
                             {"model_hash", "model hash"}};
    /* a folder moved or copied since the run: say where it was made */
    const char *cl = rp_jstr(pv, "command_line", NULL), *o = cl ? strstr(cl, "--out ") : NULL;
    if (o) {
      char made[1024];
      snprintf(made, sizeof made, "%s", o + 6);
      made[strcspn(made, " ")] = '\0';
      const size_t lm = strlen(made), ld = strlen(dir);
      const int same = lm <= ld && !strcmp(dir + ld - lm, made) && (lm == ld || dir[ld - lm - 1] == '/');
      if (!same) {
        fputs("<tr><th>run folder</th><td>the run wrote <code>", h);
        rp_esc(h, made);
        fputs("</code>; this report is of <code>", h);
        rp_esc(h, dir);
        fputs("</code>, where its files were moved or copied since</td></tr>\n", h);
      }
    }
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
      const char *v = rp_jstr(pv, keys[i][0], NULL);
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

void rp_section_summary(rp_ctx *c)
{
  if (report_summary_section(c->h, c->dir, c->have_params ? &c->p : NULL, c->cfg_json, c->best) != 0)
    c->oom = 1;
}

int report_summary_section(FILE *h, const char *dir, const gs_params *p, const json_t *config,
                           const json_t *best)
{
  /* the answer first: the envelope verdict of best.json, then the one
   * operating point of the design run, labelled as one point */
  int said = 0;
  if (best) {
    /* the first screen: the verdict, whose it is and why, the spread and
     * its hinges, the ties, the constraints under every form */
    said = sm_headline(h, best);
    const int spread = json_is_array(json_object_get(best, "form_spread"));
    rp_summary_reading(h, best);
    rp_summary_ties(h, best);
    if (spread) rp_summary_form_constraints(h, json_object_get(best, "form_spread"));
    sm_edges(h, best);
    /* the model forms: best.json's spread over the envelope (its words),
     * else forms.json's at the operating point */
    if (spread) {
      sm_form_spread(h, best, p);
      rp_summary_form_points(h, best);
    } else {
      sm_forms_sentence(h, dir, best);
    }
    sm_scenarios(h, best);
    sm_points(h, best, p);
    said |= sm_verdict_point(h, dir, p, best);
  } else {
    said = sm_verdict_point(h, dir, p, NULL);
    said |= sm_forms_sentence(h, dir, NULL);
  }
  int oom = !best && sm_sweep_sentence(h, dir);
  if (!said && !rp_file_exists(dir, "sweep.csv"))
    fputs("<p class=\"verdict note\"><b>No level against the rigid support in this folder</b> "
          "(a study: see its section below for the levels on each support).</p>\n", h);
  sm_design(h, p, config, best);
  oom |= sm_constraints(h, dir, p, best) != 0;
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
    json_t *s = rp_json_in(dir, hg ? "ges/summary.json" : "rigid/summary.json");
    if (!s) s = rp_json_in(dir, "summary.json");
    sm_spectra_figure(h, &ges, &rig, rp_jget(s, "f_vc_Hz"));
    json_decref(s);
  }
  sm_spectrum_destroy(&ges);
  sm_spectrum_destroy(&rig);
  sm_forms(h, dir, best);
  sm_provenance(h, dir);
  fputs("<p class=\"note\">Levels: L = 20 log10(a_rms / a0), a0 = 9.81e-3 m/s&sup2; (seed paper eq. 7), "
        "written " REPORT_DB_UNIT ".</p>\n", h);
  return oom ? -1 : 0;
}
