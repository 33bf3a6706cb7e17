/*
 * section_calibration.c - the calibration section (calibration.json of
 * `gesopt calibrate`, docs/model.md section 18): measured against simulated
 * levels with the measurement's error bars (+-sd_dB) and the 1:1 line, the
 * residuals by row, the parameter table with the 95 % intervals, and with
 * --forms all the form table.
 */
#include "report/report_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* measured (x, error bar sd) against simulated (y) with the 1:1 line */
static void calib_figure(rp_ctx *c, const json_t *rows)
{
  double lo = INFINITY, hi = -INFINITY;
  FILE *d = rp_fig_open(c, "calibration", "dat");
  if (!d) return;
  fputs("# measured_dB simulated_dB sd_dB support(1 ges, 0 rigid)\n", d);
  size_t i;
  json_t *r;
  json_array_foreach(rows, i, r) {
    double m = rp_jget(r, "measured_dB"), s = rp_jget(r, "simulated_dB"), e = rp_jget(r, "sd_dB");
    const char *sup = json_string_value(json_object_get(r, "support"));
    if (!isfinite(m) || !isfinite(s)) continue;
    fprintf(d, "%.10g %.10g %.10g %d\n", m, s, isfinite(e) ? e : 0.0,
            sup && strcmp(sup, "ges") == 0);
    lo = fmin(lo, fmin(m, s));
    hi = fmax(hi, fmax(m, s));
  }
  if (rp_fig_close(c, d) != 0 || !isfinite(lo)) return;
  FILE *g = rp_fig_script(c, "calibration", 560, 480);
  if (!g) return;
  double pad = 0.05 * (hi - lo) + 0.5;
  fprintf(g, "set xlabel 'measured level (dB)'\nset ylabel 'simulated level at the estimate (dB)'\n"
             "set xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\nset size square\n"
             "set key top left\n",
          lo - pad, hi + pad, lo - pad, hi + pad);
  fputs("plot x with lines dt 2 lc rgb '#777777' title '1:1', \\\n"
        "  'calibration.dat' using ($4==1?$1:1/0):2:3 with xerrorbars pt 7 lc rgb '#2a6fb0' "
        "title 'GES (+-sd)', \\\n"
        "  'calibration.dat' using ($4==0?$1:1/0):2:3 with xerrorbars pt 5 lc rgb '#c0392b' "
        "title 'rigid (+-sd)'\n",
        g);
  rp_fig_finish(c, g, "calibration", "Measured against simulated levels, the 1:1 line dashed");
}

static void calib_params(FILE *h, const json_t *params)
{
  fputs("<table><tr><th>parameter</th><th>estimate</th><th>95 % interval</th><th>sd</th>"
        "<th>identified</th><th>profile interval</th></tr>\n",
        h);
  size_t i;
  json_t *p;
  json_array_foreach(params, i, p) {
    const json_t *ci = json_object_get(p, "ci95"), *pi = json_object_get(p, "profile_interval");
    fputs("<tr><td>", h);
    rp_esc(h, json_string_value(json_object_get(p, "key")));
    fputs("</td>", h);
    rp_num_cell(h, rp_jget(p, "estimate"), "%.5g");
    fprintf(h, "<td class=\"n\">[%.5g, %.5g]</td>", json_number_value(json_array_get(ci, 0)),
            json_number_value(json_array_get(ci, 1)));
    rp_num_cell(h, rp_jget(p, "sd"), "%.3g");
    fprintf(h, "<td>%s</td>",
            json_is_true(json_object_get(p, "identified")) ? "yes"
                                                           : "not identified from these data");
    fprintf(h, "<td class=\"n\">[%.5g, %.5g]</td></tr>\n", json_number_value(json_array_get(pi, 0)),
            json_number_value(json_array_get(pi, 1)));
  }
  fputs("</table>\n", h);
}

static void calib_rows(FILE *h, const json_t *rows)
{
  fputs("<h3>Residuals by row</h3>\n<table><tr><th>line</th><th>support</th><th>load (N)</th>"
        "<th>speed (r/min)</th><th>quantity</th><th>measured (dB)</th><th>sd (dB)</th>"
        "<th>simulated (dB)</th><th>residual (dB)</th></tr>\n",
        h);
  size_t i;
  json_t *r;
  json_array_foreach(rows, i, r) {
    fprintf(h, "<tr><td>%.0f</td><td>", rp_jget(r, "line"));
    rp_esc(h, json_string_value(json_object_get(r, "support")));
    fputs("</td>", h);
    rp_num_cell(h, rp_jget(r, "radial_load_N"), "%.0f");
    rp_num_cell(h, rp_jget(r, "speed_rpm"), "%.0f");
    fputs("<td>", h);
    rp_esc(h, json_string_value(json_object_get(r, "quantity")));
    fputs("</td>", h);
    rp_num_cell(h, rp_jget(r, "measured_dB"), "%.2f");
    rp_num_cell(h, rp_jget(r, "sd_dB"), "%.2f");
    rp_num_cell(h, rp_jget(r, "simulated_dB"), "%.2f");
    rp_num_cell(h, rp_jget(r, "residual_dB"), "%+.2f");
    fputs("</tr>\n", h);
  }
  fputs("</table>\n", h);
}

static void calib_forms(FILE *h, const json_t *j)
{
  const json_t *forms = json_object_get(j, "forms");
  if (!json_is_array(forms)) return;
  fputs("<h3>Model forms</h3>\n<p>The data prefer ", h);
  rp_esc(h, json_string_value(json_object_get(j, "preferred_form")));
  fprintf(h, " (AIC %.2f below the next form; forms within 2 AIC units are not told apart by "
             "these data).</p>\n",
          rp_jget(j, "preferred_by_aic"));
  fputs("<table><tr><th>form</th><th>RSS</th><th>sigma (dB)</th><th>AIC</th><th>&Delta;AIC</th>"
        "<th>told apart from the preferred</th></tr>\n",
        h);
  size_t i;
  json_t *f;
  json_array_foreach(forms, i, f) {
    fputs("<tr><td>", h);
    rp_esc(h, json_string_value(json_object_get(f, "ring_flexure")));
    fputs(" / ", h);
    rp_esc(h, json_string_value(json_object_get(f, "ges_coupling")));
    fputs("</td>", h);
    if (json_object_get(f, "failed")) {
      fputs("<td colspan=\"5\">", h);
      rp_esc(h, json_string_value(json_object_get(f, "failed")));
      fputs("</td></tr>\n", h);
      continue;
    }
    rp_num_cell(h, rp_jget(f, "rss"), "%.4g");
    rp_num_cell(h, rp_jget(f, "sigma_dB"), "%.3f");
    rp_num_cell(h, rp_jget(f, "aic"), "%.3f");
    rp_num_cell(h, rp_jget(f, "delta_aic"), "%+.3f");
    fprintf(h, "<td>%s</td></tr>\n",
            json_is_true(json_object_get(f, "tied_with_preferred")) ? "no (within 2)" : "yes");
  }
  fputs("</table>\n", h);
}

void rp_section_calibration(rp_ctx *c)
{
  json_t *j = rp_json_in(c->dir, "calibration.json");
  if (!j) return;
  FILE *h = c->h;
  fputs("<p>", h);
  rp_esc(h, json_string_value(json_object_get(j, "data")));
  fputs(" fitted under ", h);
  rp_esc(h, json_string_value(json_object_get(j, "ring_flexure")));
  fputs(" / ", h);
  rp_esc(h, json_string_value(json_object_get(j, "ges_coupling")));
  fprintf(h, ": RSS %.4g on %.0f degrees of freedom, rms residual %.3f dB; ", rp_jget(j, "rss"),
          rp_jget(j, "dof"), rp_jget(j, "sigma_dB"));
  rp_esc(h, json_string_value(json_object_get(j, "verdict")));
  fputs(".</p>\n", h);
  calib_params(h, json_object_get(j, "parameters"));
  const json_t *rows = json_object_get(j, "rows");
  if (c->gnuplot) calib_figure(c, rows);
  else rp_no_figures_note(c, "measured against simulated");
  calib_rows(h, rows);
  calib_forms(h, j);
  json_decref(j);
}
