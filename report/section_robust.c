/*
 * section_robust.c - the robustness section: histogram of the tolerance
 * samples' objective, statistics and sampling settings, sensitivity
 * ranking.
 */
#include "report/report_impl.h"
#include "base/alloc.h"
#include "base/units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Robustness                                                               */
/* ------------------------------------------------------------------------ */

/* The histogram of the n valid sample objectives v (dB), with the nominal
 * design's objective marked when finite. */
static void robust_histogram(rp_ctx *c, const double *v, int n, double nominal)
{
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
  FILE *d = rp_fig_open(c, "robust_hist", "dat");
  if (d) {
    fputs("# bin_centre_dB count\n", d);
    for (int b = 0; b < nb; b++) fprintf(d, "%.10g %d\n", lo + (b + 0.5) * w, count[b]);
    rp_fig_close(c, d);
    FILE *g = rp_fig_script(c, "robust_hist", 700, 400);
    if (g) {
      fprintf(g, "set style fill solid 0.7 border -1\nset boxwidth %.10g\nset xlabel 'objective (dB)'\n"
                 "set ylabel 'samples'\nset yrange [0:*]\nset offsets 0, 0, graph 0.15, 0\n", w * 0.95);
      if (isfinite(nominal))
        fprintf(g, "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead front lw 2 lc rgb '#c0392b'\n"
                   "set label 'nominal' at %.10g, graph 0.95 left offset 0.5,0 front tc rgb '#c0392b'\n",
                nominal, nominal, nominal);
      fputs("plot 'robust_hist.dat' using 1:2 with boxes lc rgb '#2a6fb0' title 'samples'\n", g);
      rp_fig_finish(c, g, "robust_hist", "Distribution of the objective over the tolerance samples");
    }
  }
}

/* robust.csv's samples (row 0: the nominal design): their count and the
 * histogram of their objective. */
static void robust_samples(rp_ctx *c, const csv_table *t)
{
  FILE *h = c->h;
  int co = rp_csv_col(t, "objective_dB");
  int n = 0;
  double *v = gs_malloc((size_t)(t->nrows > 0 ? t->nrows : 1) * sizeof *v);
  if (!v) c->oom = 1;
  double nominal = t->nrows > 0 ? rp_csv_val(t, 0, co) : (double)NAN;
  for (int r = 1; v && r < t->nrows; r++) {
    double x = rp_csv_val(t, r, co);
    if (isfinite(x)) v[n++] = x;
  }
  fprintf(h, "<p>%d samples, %d with a valid objective; nominal design objective ", t->nrows - 1, n);
  if (isfinite(nominal)) fprintf(h, "%.3f dB.</p>\n", nominal);
  else fputs("&ndash;.</p>\n", h);
  if (n > 0 && c->gnuplot) robust_histogram(c, v, n, nominal);
  else if (!c->gnuplot) rp_no_figures_note(c, "objective histogram");
  gs_free(v);
}

/* sensitivity.csv: the method's meaning, the bar chart of the effects and
 * the table. */
static void robust_sensitivity(rp_ctx *c, const csv_table *se)
{
  FILE *h = c->h;
  fputs("<h3>Sensitivity ranking</h3>\n", h);
  int cvr = rp_csv_col(se, "variable"), ce = rp_csv_col(se, "effect_dB"), cm = rp_csv_col(se, "method");
  const char *method = se->nrows > 0 ? rp_csv_at(se, 0, cm) : "";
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
      snprintf(lab[r], sizeof lab[r], "%s", rp_csv_at(se, r, cvr));
      e[r] = rp_csv_val(se, r, ce);
    }
    rp_bar_chart(c, "sensitivity", "Sensitivity of the objective to the design variables", se->nrows,
              lab, e, NULL, "effect", NULL, "effect (dB)");
  } else if (!c->gnuplot) {
    rp_no_figures_note(c, "sensitivity");
  }
  rp_csv_html(h, se, "sensitivity.csv");
}

void rp_section_robust(rp_ctx *c)
{
  csv_table *t = rp_load_in(c, c->dir, "robust.csv");
  csv_table *st = rp_load_in(c, c->dir, "robust_stats.csv");
  csv_table *se = rp_load_in(c, c->dir, "sensitivity.csv");
  if (!t && !st && !se) return;
  FILE *h = c->h;
  json_t *rj = rp_json_in(c->dir, "robust.json");
  if (c->have_params) {
    const design_params *d = &c->p.design;
    const json_t *tm = json_object_get(rj, "tolerance_meaning");
    fprintf(h, "<p>Manufacturing tolerances: H %.4g mm, H' %.4g mm, alpha %.4g deg (", d->tol_H * 1e3,
            d->tol_Hp * 1e3, d->tol_alpha * GS_DEG_PER_RAD);
    rp_esc(h, json_is_string(tm) ? json_string_value(tm) : "distribution not recorded");
    fputs(")", h);
    if (rj) fprintf(h, "; Latin hypercube, seed %.0f", rp_jget(rj, "seed"));
    fputs(".</p>\n", h);
  }
  json_decref(rj);
  if (t) robust_samples(c, t);
  if (st) {
    fputs("<h3>Statistics (samples, nominal excluded)</h3>\n", h);
    rp_csv_html(h, st, "robust_stats.csv");
  }
  if (se) robust_sensitivity(c, se);
  if (t) {
    fputs("<h3>Samples</h3>\n", h);
    rp_csv_html(h, t, "robust.csv");
  }
  rp_csv_destroy(t);
  rp_csv_destroy(st);
  rp_csv_destroy(se);
}
