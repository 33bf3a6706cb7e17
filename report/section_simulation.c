/*
 * section_simulation.c - the simulation section: summary.json and the
 * spectrum with the k f_vc harmonics marked, for the run folder and its
 * rigid/ and ges/ subfolders.
 */
#include "report/report_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Simulation folders                                                       */
/* ------------------------------------------------------------------------ */

/* The largest spectral amplitude (m/s^2) of DIR/SUB/spectrum.csv, 0 when
 * there is none: the shared top of the supports' spectra. */
static double spectrum_peak(rp_ctx *c, const char *sub)
{
  char dir[RP_PATH];
  rp_pj(dir, sizeof dir, "%s%s%s", c->dir, *sub ? "/" : "", sub);
  csv_table *t = rp_load_in(c, dir, "spectrum.csv");
  double top = 0.0;
  for (int r = 0; t && r < t->nrows; r++) {
    const double a = rp_csv_val(t, r, 1);
    if (isfinite(a) && a > top) top = a;
  }
  rp_csv_destroy(t);
  return top;
}

/* One support's spectrum in dB re a0 = 9.81e-3 m/s^2 (the level's
 * reference), on the y-range [top - 60, top] dB shared by every support of
 * the folder, so that two supports' figures read on one scale. */
static void spectrum_fig(rp_ctx *c, const char *sub, const char *label, double f_vc, double top_dB)
{
  char dir[RP_PATH];
  rp_pj(dir, sizeof dir, "%s%s%s", c->dir, *sub ? "/" : "", sub);
  csv_table *t = rp_load_in(c, dir, "spectrum.csv");
  if (!t) return;
  if (!c->gnuplot) {
    rp_no_figures_note(c, "spectrum");
    rp_csv_destroy(t);
    return;
  }
  char name[64];
  snprintf(name, sizeof name, "spectrum%s%s", *sub ? "_" : "", sub);
  FILE *d = rp_fig_open(c, name, "dat");
  double fmax = 0.0;
  if (d) {
    fputs("# f_Hz amplitude_dB_re_9.81e-3_m_s2\n", d);
    for (int r = 0; r < t->nrows; r++) {
      double f = rp_csv_val(t, r, 0), a = rp_csv_val(t, r, 1);
      fprintf(d, "%.10g %.10g\n", f, a > 0.0 ? 20.0 * log10(a / 9.81e-3) : top_dB - 60.0);
      if (f > fmax) fmax = f;
    }
    rp_fig_close(c, d);
  }
  rp_csv_destroy(t);
  if (!d) return;
  FILE *g = rp_fig_script(c, name, 800, 400);
  if (!g) return;
  double xmax = isfinite(f_vc) && f_vc > 0.0 ? fmin(fmax, 6.5 * f_vc) : fmax;
  fprintf(g, "set xlabel 'frequency (Hz)'\nset ylabel 'amplitude (dB re 9.81e-3 m/s^2)'\n"
             "set xrange [0:%.10g]\nset yrange [%.10g:%.10g]\n", xmax, top_dB - 60.0, top_dB);
  if (isfinite(f_vc) && f_vc > 0.0)
    for (int k = 1; k <= 6; k++)
      fprintf(g, "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead dt 2 lc rgb '#c0392b'\n"
                 "set label '%d f_vc' at %.10g, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'\n",
              k * f_vc, k * f_vc, k, k * f_vc);
  fprintf(g, "plot '%s.dat' using 1:2 with lines lc rgb '#2a6fb0' title ", name);
  rp_gq(g, label);
  fputc('\n', g);
  char cap[256];
  snprintf(cap, sizeof cap, "Acceleration spectrum (%s) in dB re 9.81e-3 m/s^2, on the scale "
           "shared by every support of this folder; roller pass harmonics k f_vc marked", label);
  rp_fig_finish(c, g, name, cap);
}

void rp_section_simulation(rp_ctx *c)
{
  const char *subs[3] = {"", "rigid", "ges"};
  int any = 0;
  for (int i = 0; i < 3; i++) {
    char dir[RP_PATH];
    rp_pj(dir, sizeof dir, "%s%s%s", c->dir, *subs[i] ? "/" : "", subs[i]);
    if (rp_file_exists(dir, "summary.json") || rp_file_exists(dir, "spectrum.csv")) any = 1;
  }
  if (!any) return;
  FILE *h = c->h;
  double peak = 0.0;
  for (int i = 0; i < 3; i++) peak = fmax(peak, spectrum_peak(c, subs[i]));
  const double top_dB = peak > 0.0 ? 10.0 * ceil(2.0 * log10(peak / 9.81e-3) + 0.05) : 0.0;
  for (int i = 0; i < 3; i++) {
    char dir[RP_PATH];
    rp_pj(dir, sizeof dir, "%s%s%s", c->dir, *subs[i] ? "/" : "", subs[i]);
    json_t *s = rp_json_in(dir, "summary.json");
    if (!s && !rp_file_exists(dir, "spectrum.csv")) continue;
    const char *label = *subs[i] ? subs[i] : "run";
    fputs("<h3>", h);
    rp_esc(h, label);
    fputs("</h3>\n", h);
    double f_vc = (double)NAN;
    if (s) {
      f_vc = rp_jget(s, "f_vc_Hz");
      /* summary.json key, label, unit (docs/model.md for the definitions) */
      static const char *const keys[][3] = {
        {"acceleration_level_dB", "inner ring acceleration level", "dB re 9.81e-3 m/s²"},
        {"a_rms_m_s2", "inner ring a_rms", "m/s²"},
        {"housing_acceleration_level_dB",
         "transmitted force level (force to the housing / outer ring mass; no housing "
         "accelerometer)",
         "dB re 9.81e-3 m/s²"},
        {"cage_speed_rpm", "cage speed", "r/min"},
        {"cage_slip", "cage slip", "%"},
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
      /* the rigid support has no beams: their quantities do not apply */
      const int rigid = !strcmp(subs[i], "rigid") ||
                        (!*subs[i] && c->have_params && c->p.model.support == SUPPORT_RIGID);
      for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        const int beams = !strcmp(keys[k][0], "ges_deflection_um") ||
                          !strcmp(keys[k][0], "beam_stress_max_MPa");
        if (rigid && beams) {
          fputs("<tr><th>", h);
          rp_esc(h, keys[k][1]);
          fputs("</th><td>n/a (rigid support: no beams)</td><td></td></tr>\n", h);
          continue;
        }
        const double scale = !strcmp(keys[k][0], "cage_slip") ? 100.0 : 1.0;
        rp_kv_row(h, keys[k][1], keys[k][2], scale * rp_jget(s, keys[k][0]), "%.6g");
        /* the accelerometer on the housing, beside the proxy it replaces:
         * only in a run with a sensor section (src/signal/sensor.h) */
        if (!strcmp(keys[k][0], "housing_acceleration_level_dB") &&
            json_object_get(s, "sensor_level_dB")) {
          const char *kind = json_string_value(json_object_get(s, "sensor"));
          char lab[160];
          snprintf(lab, sizeof lab, "sensor level (accelerometer on the housing, %s)",
                   kind && !strcmp(kind, "frf") ? "measured accelerance" : "SDOF housing");
          rp_kv_row(h, lab, "dB re 9.81e-3 m/s²", rp_jget(s, "sensor_level_dB"), "%.6g");
        }
      }
      /* the travel stop: a design resting on it is not a spring support */
      const json_t *ts = json_object_get(s, "travel_stop_contact");
      if (json_is_boolean(ts)) {
        double cl = rp_jget(s, "groove_closing_max_um"), gap = rp_jget(s, "groove_gap_um");
        fputs("<tr><th>travel stop</th><td colspan=\"2\">", h);
        if (json_is_true(ts))
          fprintf(h, "<b>contact</b>: the largest groove closing %.1f um exceeds H' = %.1f um; "
                     "the stop, not the beams, carries the load", cl, gap);
        else if (isfinite(cl))
          fprintf(h, "no contact (largest groove closing %.1f um, H' = %.1f um)", cl, gap);
        else
          fputs("no contact", h);
        fputs("</td></tr>\n", h);
      }
      const json_t *re = json_object_get(s, "reason");
      if (json_is_string(re)) {
        fputs("<tr><th>reason</th><td colspan=\"2\">", h);
        rp_esc(h, json_string_value(re));
        fputs("</td></tr>\n", h);
      }
      fputs("</table>\n", h);
      json_decref(s);
    }
    spectrum_fig(c, subs[i], label, f_vc, top_dB);
  }
}
