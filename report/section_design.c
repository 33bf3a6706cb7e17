/*
 * section_design.c - the design section: n, H, H', alpha, beam radius R,
 * span phi, the GES cross-section drawing, support stiffness, static
 * deflection, beam stress and constraint margins.
 *
 * Geometry of the GES drawing (shared/MODEL.md section 9): the band between
 * the sleeve radius r1 = D_i/2 + t_s and the body radius r4 = r1 + 2 H' + H
 * holds the inner groove (r1 .. r1 + H'), the beams (mean radius R = r1 + H'
 * + H/2, thickness H) and the outer groove; beam p spans eps_p .. eps_p +
 * phi, phi = 2 pi / n - alpha, eps_p = eps_1 + 2 pi p / n; its end B (at
 * eps_p) is joined to the sleeve, its end A (at eps_p + phi) to the body,
 * each joint drawn over 0.4 alpha of the transition zone.  Azimuth from +Y
 * (drawn up) towards +Z (drawn right).
 */
#include "report/report_impl.h"
#include "base/units.h"
#include "optim/constraints.h"
#include "physics/geometry.h"
#include "physics/ges.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Design section                                                           */
/* ------------------------------------------------------------------------ */

static void pt(FILE *h, double r, double th)
{
  fprintf(h, "%.3f,%.3f", r * sin(th), -r * cos(th));
}

/* Annular sector r_in..r_out, azimuth t0..t1 (t1 > t0). */
static void sector(FILE *h, double ri, double ro, double t0, double t1, const char *fill)
{
  int large = t1 - t0 > GS_PI;
  fputs("<path d=\"M", h);
  pt(h, ro, t0);
  fprintf(h, " A%.3f,%.3f 0 %d 1 ", ro, ro, large);
  pt(h, ro, t1);
  fputs(" L", h);
  pt(h, ri, t1);
  fprintf(h, " A%.3f,%.3f 0 %d 0 ", ri, ri, large);
  pt(h, ri, t0);
  fprintf(h, " Z\" fill=\"%s\" stroke=\"none\"/>\n", fill);
}

/* A developed view of one transition zone, dimensioned: the end of beam p
 * on post A (standing on the body), the slot, post B (hanging from the
 * sleeve) carrying beam p+1; widths at R, radii to scale within the band. */
static void svg_transition_detail(FILE *h, const ges_params *g, double w_A, double w_B)
{
  const double slot = geometry_slot_width(g), Hp = g->groove_gap, H = g->beam_thickness;
  const double zone = g->transition_angle * geometry_beam_radius(g);
  const double span = fmax(zone, 1e-6) * 0.6; /* the beams' ends drawn either side */
  const double W = 2.0 * span + fmax(zone, slot), Ht = 2.0 * Hp + H;
  const double sx = 300.0 / W, sy = 120.0 / Ht; /* px per m */
  const char *metal = "#8c9bab";
  fputs("<figure>\n<svg class=\"xs\" viewBox=\"-10 -30 330 200\" width=\"495\" height=\"300\" "
        "role=\"img\">\n<title>One transition zone, developed</title>\n", h);
  /* y: body at the top (0), sleeve at the bottom (Ht) */
  const double yb = 0.0, yB = Hp * sy, yT = (Hp + H) * sy, ys = Ht * sy;
  fprintf(h, "<rect x=\"0\" y=\"-12\" width=\"300\" height=\"12\" fill=\"%s\"/>\n", metal);
  fprintf(h, "<rect x=\"0\" y=\"%.2f\" width=\"300\" height=\"12\" fill=\"%s\"/>\n", ys, metal);
  const double x0 = span * sx;                 /* end A of beam p */
  const double xA = x0 + (w_A > 0.0 ? w_A : 0.0) * sx, xS = xA + slot * sx;
  const double x1 = x0 + zone * sx;            /* end B of beam p+1 */
  /* beam p up to post A, post A to the body; post B to the sleeve, beam p+1 */
  fprintf(h, "<rect x=\"0\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n", yB,
          xA, yT - yB, metal);
  if (w_A > 0.0)
    fprintf(h, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n", x0,
            yb, xA - x0, yB - yb, metal);
  if (w_B > 0.0) {
    fprintf(h, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n", xS,
            yB, 300.0 - xS, yT - yB, metal);
    fprintf(h, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n", xS,
            yT, x1 - xS, ys - yT, metal);
  }
  /* dimensions */
  fprintf(h, "<g font-size=\"8\" text-anchor=\"middle\">\n");
  fprintf(h, "<text x=\"%.2f\" y=\"-16\">w_A %.3f mm</text>\n", 0.5 * (x0 + xA), w_A * 1e3);
  fprintf(h, "<text x=\"%.2f\" y=\"-22\">slot %.3f mm</text>\n", 0.5 * (xA + xS), slot * 1e3);
  fprintf(h, "<text x=\"%.2f\" y=\"%.2f\">w_B %.3f mm</text>\n", 0.5 * (xS + x1), ys + 22.0, w_B * 1e3);
  fprintf(h, "<text x=\"%.2f\" y=\"%.2f\">alpha R = %.3f mm</text>\n", 0.5 * (x0 + x1), ys + 32.0,
          zone * 1e3);
  fprintf(h, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"start\">H' %.3f mm</text>\n", 302.0 - 52.0,
          0.5 * (yb + yB) + 3.0, Hp * 1e3);
  fprintf(h, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"start\">H %.3f mm</text>\n", 302.0 - 52.0,
          0.5 * (yB + yT) + 3.0, H * 1e3);
  fprintf(h, "<text x=\"%.2f\" y=\"%.2f\">body</text>\n<text x=\"%.2f\" y=\"%.2f\">sleeve</text>\n",
          20.0, -3.0, 20.0, ys + 9.0);
  fprintf(h, "<text x=\"%.2f\" y=\"%.2f\">beam p (end A)</text>\n", 0.5 * x0, yT + 10.0);
  fprintf(h, "<text x=\"%.2f\" y=\"%.2f\">beam p+1 (end B)</text>\n", 0.5 * (x1 + 300.0), yB - 3.0);
  fputs("</g>\n</svg>\n<figcaption>One transition zone, developed (azimuth to the right, radius "
        "upwards, to scale): the slot splits the zone alpha R into the post on the body's side "
        "(w_A) and the post on the sleeve's side (w_B); ges.slot_width_mm, ges.slot_position, "
        "checked by the post constraint (design.min_post_mm).</figcaption>\n</figure>\n", h);
}

static void svg_cross_section(FILE *h, const gs_params *p)
{
  const ges_params *g = &p->ges;
  int n = g->arc_count;
  double phi = 2.0 * GS_PI / n - g->transition_angle;
  /* drawing radii: outer ring 45..60, sleeve 60..R1, groove band R1..R4
   * (exaggerated), body R4..100 */
  const double Rr = 45.0, R0 = 60.0, R1 = g->sleeve_thickness > 0.0 ? 63.0 : 60.0, R4 = 88.0;
  double band = 2.0 * g->groove_gap + g->beam_thickness;
  double s = (R4 - R1) / band;
  double R2 = R1 + s * g->groove_gap, R3 = R2 + s * g->beam_thickness;
  const char *metal = "#8c9bab", *ring = "#c5d3e2";
  fputs("<figure>\n<svg class=\"xs\" viewBox=\"-110 -110 220 220\" width=\"420\" height=\"420\" "
        "role=\"img\">\n<title>GES cross-section</title>\n", h);
  /* painter's order: body disc, groove band (white), sleeve, outer ring,
   * bore; then the beams and their joints on top */
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"100\" fill=\"%s\"/>\n", metal);
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"#ffffff\"/>\n", R4);
  if (R1 > R0) fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"%s\"/>\n", R1, metal);
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"%s\"/>\n", R0, ring);
  fprintf(h, "<circle cx=\"0\" cy=\"0\" r=\"%.3f\" fill=\"#ffffff\"/>\n", Rr);
  double w_A, w_B;
  geometry_post_widths(g, &w_A, &w_B);
  const double Rb = geometry_beam_radius(g);
  const int fits = w_A > 0.0 && w_B > 0.0;
  if (n >= 1 && n <= GS_MAX_ARCS && phi > 0.0) {
    /* the posts beside each slot at their angular widths at R (the FE's
     * geometry, docs/model.md section 16); when the slot does not fit, the
     * transition zone is drawn split in two halves */
    const double aA = fits ? w_A / Rb : 0.5 * g->transition_angle;
    const double aB = fits ? w_B / Rb : 0.5 * g->transition_angle;
    for (int q = 0; q < n; q++) {
      double e = g->first_azimuth + 2.0 * GS_PI * q / n;
      sector(h, R2, R3, e, e + phi, metal);                 /* beam           */
      sector(h, R1, R3, e - aB, e, metal);                  /* post B: sleeve */
      sector(h, R2, R4, e + phi, e + phi + aA, metal);      /* post A: body   */
    }
  }
  fprintf(h, "<text x=\"0\" y=\"-%.1f\" font-size=\"7\" text-anchor=\"middle\">+Y</text>\n", 103.0);
  fputs("<text x=\"0\" y=\"3\" font-size=\"7\" text-anchor=\"middle\">outer ring bore</text>\n", h);
  fputs("</svg>\n<figcaption>GES cross-section (drawn here): outer ring (light), sleeve and body "
        "(dark), ", h);
  fprintf(h, "%d beams, each hanging between a post on the body (end A) and a post on the sleeve "
             "(end B), the two posts of a transition zone split by the radial slot; grooves white. "
             "The groove band is drawn %.0f times its radial scale.</figcaption>\n</figure>\n",
          n, s / (100.0 / (0.5 * g->outside_diameter)));
  svg_transition_detail(h, g, w_A, w_B);
}

/* The design table: n, H, H', alpha, R, phi, the GES dimensions and the
 * slot with its posts. */
static void design_table(FILE *h, const ges_params *g)
{
  double R = geometry_beam_radius(g);
  double phi = 2.0 * GS_PI / g->arc_count - g->transition_angle;
  fputs("<table class=\"kv\">\n", h);
  rp_kv_row(h, "arc count n", "-", (double)g->arc_count, "%.0f");
  rp_kv_row(h, "beam thickness H", "mm", g->beam_thickness * 1e3, "%.4f");
  rp_kv_row(h, "groove gap H'", "mm", g->groove_gap * 1e3, "%.4f");
  rp_kv_row(h, "transition angle alpha", "deg", g->transition_angle * GS_DEG_PER_RAD, "%.4f");
  rp_kv_row(h, "beam mean radius R", "mm", R * 1e3, "%.4f");
  rp_kv_row(h, "free span phi = 2 pi/n - alpha", "deg", phi * GS_DEG_PER_RAD, "%.4f");
  rp_kv_row(h, "GES bore D_i", "mm", g->bore * 1e3, "%.3f");
  rp_kv_row(h, "GES outside diameter D_o", "mm", g->outside_diameter * 1e3, "%.3f");
  rp_kv_row(h, "width b", "mm", g->width * 1e3, "%.3f");
  rp_kv_row(h, "sleeve thickness t_s", "mm", g->sleeve_thickness * 1e3, "%.3f");
  double w_A, w_B;
  geometry_post_widths(g, &w_A, &w_B);
  rp_kv_row(h, "slot width", "mm", geometry_slot_width(g) * 1e3, "%.4f");
  rp_kv_row(h, "slot position (0 body side, 1 sleeve side)", "-", g->slot_position, "%.3f");
  rp_kv_row(h, "post width w_A (body side)", "mm", w_A * 1e3, "%.4f");
  rp_kv_row(h, "post width w_B (sleeve side)", "mm", w_B * 1e3, "%.4f");
  fputs("</table>\n", h);
}

/* The static response table at load fmax: stiffness, deflections, stresses. */
static void design_static_table(FILE *h, const gs_params *p, double fmax, const ges_beam *beam,
                                const opt_static *st)
{
  const ges_params *g = &p->ges;
  fprintf(h, "<h3>Support at the largest envelope load (static, F_r = %.0f N, %.6g r/min)</h3>\n"
             "<table class=\"kv\">\n"
             "<tr><th>quantity</th><th>value</th><th>unit</th></tr>\n", fmax,
          p->operating.speed * 30.0 / GS_PI);
  rp_kv_row(h, "radial stiffness k", "N/m", st->k_radial, "%.4g");
  rp_kv_row(h, "beam chord stiffness", "N/m", beam->k_chord, "%.4g");
  rp_kv_row(h, "beam bisector stiffness", "N/m", beam->k_bisector, "%.4g");
  rp_kv_row(h, "deflection, rigid ring", "um", st->deflection_rigid_ring * 1e6, "%.3f");
  rp_kv_row(h, "groove closing, flexible ring", "um", st->closing_flexible_ring * 1e6, "%.3f");
  rp_kv_row(h, "static deflection (checked)", "um", st->deflection * 1e6, "%.3f");
  rp_kv_row(h, "beam stress, rigid ring", "MPa", st->stress_rigid_ring * 1e-6, "%.2f");
  rp_kv_row(h, "beam stress, flexible ring", "MPa", st->stress_flexible_ring * 1e-6, "%.2f");
  rp_kv_row(h, "beam stress (checked)", "MPa", st->stress_max * 1e-6, "%.2f");
  rp_kv_row(h, "design stress (x dynamic factor)", "MPa", st->stress_max * p->design.dynamic_factor * 1e-6, "%.2f");
  rp_kv_row(h, "allowable / safety factor", "MPa", g->allowable_stress / p->design.safety_factor * 1e-6, "%.2f");
  fputs("</table>\n", h);
}

/* The constraints table at load fmax (one row per constraint that applies)
 * and the feasibility line. */
static void design_constraints_table(FILE *h, const gs_params *p, double fmax, const con_values *cv,
                                     int from_best)
{
  /* the geometric constraints are checked first; the static model runs
   * only when they hold (constraints.h), so a design that fails one has
   * its table without the static rows */
  if (!cv->static_done)
    fputs("<p>Static model not evaluated: a geometric constraint fails.</p>\n", h);
  fprintf(h, "<h3>Constraints</h3>\n<p class=\"note\">At the config's own settings "
             "(model.slices = %d)%s; margin = 100 (limit &minus; value) / limit for an upper "
             "limit, 100 (value &minus; limit) / limit for a lower one, %%, negative when "
             "violated.</p>\n<table class=\"data\">\n<tr><th>constraint</th><th>value</th>"
             "<th>limit</th><th>unit</th><th>load case</th><th>margin (%%)</th><th>holds</th></tr>\n",
          p->model.slices, from_best ? "; the summary's table is the optimiser's own check (best.json)" : "");
  for (int i = 0; i < CON_COUNT; i++) {
    con_desc d;
    if (!con_describe(p, fmax, cv, i, &d)) continue;
    fputs("<tr><td>", h);
    rp_esc(h, d.name);
    fputs("</td>", h);
    rp_num_cell(h, d.value, "%.4g");
    rp_num_cell(h, d.limit, "%.4g");
    fputs("<td>", h);
    rp_esc(h, d.unit);
    fputs("</td><td>", h);
    rp_esc(h, d.load_case);
    fputs("</td>", h);
    rp_num_cell(h, d.margin_pct, "%+.2f");
    fprintf(h, "<td>%s%s</td></tr>\n", d.pass ? "pass" : "<b>FAIL</b>", d.active ? " (active)" : "");
  }
  fprintf(h, "</table>\n<p>Design %s.</p>\n", cv->feasible ? "feasible" : "<b>infeasible</b>");
}

void rp_section_design(rp_ctx *c)
{
  const json_t *best = c->best;
  FILE *h = c->h;
  if (!c->have_params) {
    fputs("<p class=\"note\">", h);
    rp_esc(h, c->config_note);
    fputs("</p>\n", h);
    return;
  }
  gs_params *p = &c->p;
  const ges_params *g = &p->ges;
  if (best) fputs("<p>Design from best.json (the optimiser's best), other settings from config.json.</p>\n", h);
  fputs("<div class=\"row\"><div>\n", h);
  design_table(h, g);

  /* static response and constraints at the largest envelope load: the
   * optimiser's own check (con_evaluate, opt_static_ges), so the numbers
   * are those of stiffness and best.json (docs/model.md, "Beam stress and
   * static deflection") */
  const double fmax = con_max_load(p);
  gs_error e;
  gs_error_clear(&e);
  ges_beam beam;
  con_values cv;
  gs_status cst = ges_beam_init(g, &beam, &e);
  if (cst == GS_OK) cst = con_evaluate(p, fmax, opt_static_ges, NULL, &cv, &e);
  if (cst == GS_ENOMEM) c->oom = 1;
  if (cst == GS_OK && cv.static_done) design_static_table(h, p, fmax, &beam, &cv.st);
  if (cst == GS_OK) {
    design_constraints_table(h, p, fmax, &cv, best != NULL);
  } else {
    fputs("<p class=\"warn\">static GES calculation failed: ", h);
    rp_esc(h, e.msg);
    fputs("</p>\n", h);
  }
  fputs("</div><div>\n", h);
  svg_cross_section(h, p);
  fputs("</div></div>\n", h);
  rp_design_harmonics(c);
}
