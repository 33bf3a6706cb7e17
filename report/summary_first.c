/*
 * summary_first.c - the first screen of an optimisation's summary
 * (summary.c calls these after the headline): which model form the
 * verdict belongs to and why that form is the one to read, the spread of
 * D = L_GES - L_rigid over the forms and what the verdict hinges on (the
 * form, the support damping), the confirmed candidates with the ties
 * within the scatter ("not resolved"), the constraints under every form,
 * and the one form table: every form at every envelope point and its
 * envelope aggregate.  Everything printed is read from best.json as the
 * optimiser wrote it (form_spread, form_spread_damping, candidates,
 * ties_within_scatter, constraints); nothing is computed twice.
 *
 * The stress flags follow the stress constraint's one rule (con_describe,
 * optim/constraints.h): design stress = dynamic factor x checked static
 * beam stress, against allowable / safety factor.
 */
#include "report/report_impl.h"
#include "report/summary.h"

#include "optim/verdict.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void rp_form_name(const json_t *row, char *buf, size_t len)
{
  snprintf(buf, len, "%s / %s", rp_jstr(row, "ring_flexure", ""), rp_jstr(row, "ges_coupling", ""));
}

int rp_constraint_fails(const json_t *cons, char *buf, size_t len)
{
  int n = 0;
  size_t at = 0;
  if (len) buf[0] = '\0';
  const char *key;
  const json_t *c;
  json_object_foreach((json_t *)cons, key, c) {
    if (!json_is_false(json_object_get(c, "pass"))) continue;
    const char *u = rp_jstr(c, "unit", "");
    if (!strcmp(u, "-")) u = "";
    const int upper = strcmp(rp_jstr(c, "limit_kind", ""), "lower") != 0;
    int k = snprintf(buf + at, len > at ? len - at : 0, "%s%s %.4g%s%s %s %.4g%s%s", n ? "; " : "",
                     key, rp_jget(c, "value"), *u ? " " : "", u, upper ? ">" : "<",
                     rp_jget(c, "limit"), *u ? " " : "", u);
    if (k > 0) at = at + (size_t)k < len ? at + (size_t)k : (len ? len - 1 : 0);
    n++;
  }
  return n;
}

/* The row of the project's default form, else the config's, else NULL. */
static const json_t *sf_reference_row(const json_t *fs)
{
  size_t i;
  const json_t *r, *own = NULL;
  json_array_foreach((json_t *)fs, i, r) {
    if (json_is_true(json_object_get(r, "default"))) return r;
    if (json_is_true(json_object_get(r, "config"))) own = r;
  }
  return own;
}

void rp_summary_reading(FILE *h, const json_t *best)
{
  const json_t *fs = json_object_get(best, "form_spread");
  const json_t *mf = json_object_get(best, "model_form");
  char own[96];
  rp_form_name(mf, own, sizeof own);
  fputs("<div class=\"reading\" id=\"reading\">\n<p><b>Whose verdict.</b> ", h);
  const json_t *ref = sf_reference_row(fs);
  const int is_default = ref && json_is_true(json_object_get(ref, "default")) &&
                         json_is_true(json_object_get(ref, "config"));
  if (!json_is_array(fs)) {
    fputs("The verdict is the optimised model form's, ", h);
    rp_esc(h, own);
    fputs("; the other forms were not run for this design (design.form_spread).</p>\n</div>\n", h);
    return;
  }
  char dname[96];
  rp_form_name(ref, dname, sizeof dname);
  if (is_default) {
    fputs("The verdict above is the one under the default model form, <b>", h);
    rp_esc(h, own);
    fputs("</b>, the one to read: it is the seed's own form, chosen by the rule of "
          "docs/validation.md section 2.5 (of the forms that reproduce the seed's headline, the GES "
          "quieter than the rigid support at high load and speed, the one with the most of the "
          "seed's trends); the other forms measure the model-form uncertainty, not a better "
          "answer.", h);
  } else {
    fputs("The verdict above is the one under the config's model form, <b>", h);
    rp_esc(h, own);
    fputs("</b>, the one optimised; the project's default form (docs/validation.md section 2.5) "
          "is ", h);
    rp_esc(h, dname);
    fputs(".", h);
  }
  /* the spread of D over the forms */
  double lo = INFINITY, hi = -INFINITY;
  char lon[96] = "", hin[96] = "";
  int nforms = 0;
  size_t i;
  const json_t *r;
  json_array_foreach((json_t *)fs, i, r) {
    const double d = rp_jget(r, "difference_dB");
    nforms++;
    if (!isfinite(d)) continue;
    if (d < lo) {
      lo = d;
      rp_form_name(r, lon, sizeof lon);
    }
    if (d > hi) {
      hi = d;
      rp_form_name(r, hin, sizeof hin);
    }
  }
  if (isfinite(lo)) {
    fprintf(h, "</p>\n<p><b>Spread.</b> Over the %d model forms D = L<sub>GES</sub> &minus; "
               "L<sub>rigid</sub> of the envelope objective ranges from %+.2f dB (", nforms, lo);
    rp_esc(h, lon);
    fprintf(h, ") to %+.2f dB (", hi);
    rp_esc(h, hin);
    fputs("): ", h);
    rp_esc(h, rp_jstr(best, "form_spread_words", ""));
    fputs(".", h);
  }
  /* what it hinges on: the support damping of the reference form */
  const json_t *dm = json_object_get(best, "form_spread_damping");
  if (json_is_object(dm) && ref && *rp_jstr(ref, "damping_words", "")) {
    fputs("</p>\n<p><b>Hinges.</b> Besides the form, the verdict hinges on the support's "
          "structural damping, which nobody has measured: under ", h);
    rp_esc(h, dname);
    fputs(", ", h);
    rp_esc(h, rp_jstr(ref, "damping_words", ""));
    fputs(" (", h);
    rp_esc(h, rp_jstr(dm, "fidelity", ""));
    fputs("; every form's in the model-form table).", h);
  } else if (!json_is_object(dm)) {
    fputs("</p>\n<p><b>Hinges.</b> The break-even support damping was not searched in this run "
          "(design.damping_break_even): how the verdict depends on the support's damping is not "
          "known here.", h);
  }
  fputs("</p>\n</div>\n", h);
}

void rp_summary_ties(FILE *h, const json_t *best)
{
  const json_t *ca = json_object_get(best, "candidates");
  const size_t n = json_array_size(ca);
  if (!n) return;
  const double S = rp_jget(json_object_get(best, "verdict"), "scatter_dB");
  const json_t *chosen = NULL;
  size_t i;
  const json_t *c;
  json_array_foreach((json_t *)ca, i, c) if (json_is_true(json_object_get(c, "chosen"))) chosen = c;
  const double cc = rp_jget(chosen, "confirmed_dB");
  const int ties = (int)json_integer_value(json_object_get(best, "ties_within_scatter"));
  if (ties > 0)
    fprintf(h, "<p class=\"verdict note\" id=\"ties\"><b>Not resolved: %d other candidate%s "
               "within the %.2f dB scatter of a difference of the chosen one</b>; at this "
               "fidelity the runs cannot tell %s apart, so the choice between them is not "
               "resolved (confirm them at a longer window, design.confirm_*).</p>\n",
            ties, ties == 1 ? " lies" : "s lie", S, ties == 1 ? "the two" : "them");
  else if (n == 1)
    fputs("<p class=\"note\" id=\"ties\">One candidate was confirmed (design.confirm_count): "
          "whether another design ties with it within the scatter is not known.</p>\n", h);
  else
    fprintf(h, "<p class=\"note\" id=\"ties\">The chosen design is quieter than every other "
               "confirmed candidate by more than the %.2f dB scatter of a difference: "
               "resolved.</p>\n", S);
  fputs("<table class=\"data compact\">\n<tr><th>candidate</th><th>n</th><th>H (mm)</th>"
        "<th>H&prime; (mm)</th><th>&alpha; (deg)</th><th>screening (dB)</th><th>surrogate (dB)"
        "</th><th>confirmed (dB)</th><th>against the chosen (dB)</th><th>status</th></tr>\n", h);
  json_array_foreach((json_t *)ca, i, c) {
    const json_t *d = json_object_get(c, "design");
    const double cf = rp_jget(c, "confirmed_dB"), dd = cf - cc;
    const int is = json_is_true(json_object_get(c, "chosen"));
    fprintf(h, "<tr><td>%zu%s</td><td>%lld</td><td>%.4g</td><td>%.4g</td><td>%.4g</td>"
               "<td>%.2f</td><td>%.2f</td><td>%.2f</td><td>%+.2f</td><td class=\"%s\">%s</td>"
               "</tr>\n",
            i + 1, is ? " (chosen)" : "", json_integer_value(json_object_get(d, "arc_count")),
            rp_jget(d, "beam_thickness_mm"), rp_jget(d, "groove_gap_mm"),
            rp_jget(d, "transition_angle_deg"), rp_jget(c, "screening_dB"),
            rp_jget(c, "surrogate_dB"), cf, dd,
            is ? "pass" : dd <= S ? "note" : "pass",
            is ? "chosen" : dd <= S ? "within the scatter: not resolved" : "louder: resolved");
  }
  fputs("</table>\n", h);
}

int rp_summary_form_constraints(FILE *h, const json_t *fs)
{
  const json_t *ref = sf_reference_row(fs);
  if (!ref || !json_is_object(json_object_get(ref, "constraints"))) return 0;
  char w[800], name[96], dname[96];
  rp_form_name(ref, dname, sizeof dname);
  const int ref_fails = rp_constraint_fails(json_object_get(ref, "constraints"), w, sizeof w);
  int others = 0;
  size_t i;
  const json_t *r;
  json_array_foreach((json_t *)fs, i, r) {
    if (r == ref) continue;
    char wf[800];
    if (rp_constraint_fails(json_object_get(r, "constraints"), wf, sizeof wf) == 0) continue;
    others++;
  }
  fprintf(h, "<p class=\"verdict %s\" id=\"constraints-forms\"><b>Constraints: ",
          ref_fails ? "fail" : others ? "note" : "pass");
  if (ref_fails) {
    fputs("FAIL under ", h);
    rp_esc(h, dname);
    fputs(": ", h);
    rp_esc(h, w);
  } else {
    fputs("every one passes under ", h);
    rp_esc(h, dname);
  }
  if (others) {
    fputs("; fails under ", h);
    int k = 0;
    json_array_foreach((json_t *)fs, i, r) {
      if (r == ref || rp_constraint_fails(json_object_get(r, "constraints"), w, sizeof w) == 0)
        continue;
      rp_form_name(r, name, sizeof name);
      fputs(k++ ? "; " : "", h);
      rp_esc(h, name);
      fputs(": ", h);
      rp_esc(h, w);
    }
  } else {
    fputs(" and under every other form", h);
  }
  fputs("</b> (each checked as the optimiser checks them, at the largest envelope load; the "
        "stress: dynamic factor &times; checked static beam stress against allowable / safety "
        "factor).</p>\n", h);
  return 1 + others;
}

void rp_summary_form_points(FILE *h, const json_t *best)
{
  const json_t *fs = json_object_get(best, "form_spread");
  const json_t *pts = json_object_get(json_object_get(best, "verdict"), "points");
  const size_t nf = json_array_size(fs), np = json_array_size(pts);
  if (!nf || !np || !json_is_array(json_object_get(json_array_get(fs, 0), "points"))) return;
  fputs("<h3 id=\"form-points\">Every model form at every envelope point</h3>\n"
        "<p>D = L<sub>GES</sub> &minus; L<sub>rigid</sub> (dB) of the chosen design under each "
        "model form at each envelope point (best.json form_spread[].points), at the confirmation "
        "fidelity; the last row is each form's envelope objective against the rigid support's "
        "(the form count of the verdict). A form can be quieter on the aggregate and louder at "
        "single points.</p>\n<div class=\"wide\"><table class=\"data compact\">\n"
        "<tr><th>F_r (N)</th><th>speed (r/min)</th><th>rigid level (" REPORT_DB_UNIT ")</th>", h);
  size_t i, k;
  const json_t *r;
  json_array_foreach((json_t *)fs, k, r) {
    char name[96];
    rp_form_name(r, name, sizeof name);
    fputs("<th>", h);
    rp_esc(h, name);
    if (json_is_true(json_object_get(r, "default"))) fputs(" (default)", h);
    fputs("</th>", h);
  }
  fputs("</tr>\n", h);
  for (i = 0; i < np; i++) {
    const json_t *q = json_array_get(pts, i);
    fprintf(h, "<tr><td>%.6g</td><td>%.6g</td><td>%.2f</td>", rp_jget(q, "radial_load_N"),
            rp_jget(q, "speed_rpm"), rp_jget(q, "rigid_level_dB"));
    json_array_foreach((json_t *)fs, k, r) {
      const json_t *fp = json_array_get(json_object_get(r, "points"), i);
      const verdict_kind vk = verdict_kind_from_name(rp_jstr(fp, "kind", ""));
      const double d = rp_jget(fp, "difference_dB");
      if (isfinite(d))
        fprintf(h, "<td class=\"%s\">%+.2f %s</td>",
                vk == VERDICT_QUIETER ? "pass" : vk == VERDICT_LOUDER ? "fail" : "note", d,
                verdict_word(vk));
      else
        fputs("<td class=\"note\">not steady</td>", h);
    }
    fputs("</tr>\n", h);
  }
  fputs("<tr><th colspan=\"3\">envelope objective</th>", h);
  json_array_foreach((json_t *)fs, k, r) {
    const json_t *v = json_object_get(r, "verdict");
    const verdict_kind vk = verdict_kind_from_name(rp_jstr(v, "kind", ""));
    fprintf(h, "<th class=\"%s\">%+.2f %s</th>",
            vk == VERDICT_QUIETER ? "pass" : vk == VERDICT_LOUDER ? "fail" : "note",
            rp_jget(r, "difference_dB"), verdict_word(vk));
  }
  fputs("</tr>\n</table></div>\n", h);
}
