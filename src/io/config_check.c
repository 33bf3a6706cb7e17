/*
 * config_check.c - physical consistency of a parameter set (cfg_check), one
 * check per config section, run by every load after the values themselves
 * passed their ranges (contract: config.h; shared internals: config_impl.h).
 *
 * The checks mirror every parameter refusal of sim_run and model_create
 * (src/solve/sim.c check_params / alloc_buffers, src/physics/model.c): a
 * set that passes cfg_check is never refused later as bad input.  Every
 * problem is reported (one line each, naming all the keys involved), in
 * the order of the sections below.  Lengths are printed in mm (x 1e3).
 */
#include "io/config_impl.h"
#include "base/units.h"
#include "physics/geometry.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define CHK(c, cond, ...)                          \
  do {                                             \
    if (!(cond)) cfg_report(c, NULL, __VA_ARGS__); \
  } while (0)

#define MM_PER_M 1e3 /* lengths in messages */

/* Every value inside its schema range (values set by code, not by YAML). */
static void check_ranges(cfg_ctx *c, const gs_params *p)
{
  for (size_t i = 0; i < cfg_nkeys; i++) {
    const cfg_key *k = &cfg_schema[i];
    if (k->type == KT_STRING) {
      const char *s = (const char *)p + k->offset;
      if (memchr(s, '\0', k->size) == NULL || !cfg_valid_name(s, k->size))
        cfg_report(c, NULL, "%s: expected a name of letters, digits or '_', found an invalid one",
                   k->name);
      continue;
    }
    double v = cfg_key_value(p, k);
    int ok;
    if (k->type == KT_ENUM) {
      const char *nm[CFG_MAX_ENUM + 1];
      const int n = cfg_enum_names(k, nm);
      ok = v >= 0 && v < n;
    } else {
      ok = cfg_in_range(k, v);
    }
    if (!ok) {
      char expect[200];
      cfg_expect_text(k, expect, sizeof expect);
      cfg_report(c, NULL, "%s: expected %s, found %.15g", k->name, expect, v);
    }
  }
}

/* bearing: rollers on the pitch circle, raceways between bore and outside
 * diameter, crown within the roller. */
static void check_bearing(cfg_ctx *c, const gs_params *p)
{
  const bearing_params *b = &p->bearing;
  const double mm = MM_PER_M;
  int Z = b->roller_count;
  double D = b->roller_diameter, dm = b->pitch_diameter, Pd = b->clearance;

  /* rollers fit on the pitch circle with room for the cage bars: the chord
   * between neighbouring roller centres d_m sin(pi/Z) must exceed D by the
   * pocket clearance plus a bar of at least 0.1 D */
  if (Z >= 3) {
    double gap = dm * sin(GS_PI / Z) - D;
    double need = p->cage.pocket_clearance + 0.1 * D;
    CHK(c, gap >= need,
        "bearing.roller_count, bearing.roller_diameter_mm, bearing.pitch_diameter_mm, "
        "cage.pocket_clearance_mm: %d rollers of %.6g mm do not fit on the %.6g mm pitch circle "
        "(gap between neighbours d_m sin(pi/Z) - D = %.4g mm, the cage bars need "
        "C_p + 0.1 D = %.4g mm)",
        Z, D * mm, dm * mm, gap * mm, need * mm);
  }
  /* model_create (src/physics/model.c) needs d_m > D and P_d > -D */
  CHK(c, dm > D,
      "bearing.pitch_diameter_mm, bearing.roller_diameter_mm: pitch diameter %.6g mm is not "
      "above the roller diameter %.6g mm",
      dm * mm, D * mm);
  CHK(c, Pd > -D,
      "bearing.diametral_clearance_um, bearing.roller_diameter_mm: preload %.6g um is not "
      "below the roller diameter",
      -Pd * 1e6);
  double Rir = geometry_inner_raceway_radius(b), Ror = geometry_outer_raceway_radius(b);
  if (Rir <= 0)
    cfg_report(c, NULL,
               "bearing.pitch_diameter_mm, bearing.roller_diameter_mm, "
               "bearing.diametral_clearance_um: inner raceway radius R_ir = (d_m - D)/2 - P_d/4 = "
               "%.6g mm is not positive",
               Rir * mm);
  else
    CHK(c, Rir > b->bore / 2,
        "bearing.pitch_diameter_mm, bearing.roller_diameter_mm, bearing.bore_mm: inner raceway "
        "radius R_ir = %.6g mm is not outside the bore radius %.6g mm",
        Rir * mm, b->bore / 2 * mm);
  CHK(c, Ror < b->outside_diameter / 2,
      "bearing.pitch_diameter_mm, bearing.roller_diameter_mm, bearing.outside_diameter_mm: outer "
      "raceway radius R_or = (d_m + D)/2 + P_d/4 = %.6g mm is not inside the outside radius %.6g mm",
      Ror * mm, b->outside_diameter / 2 * mm);
  CHK(c, b->bore < b->outside_diameter,
      "bearing.bore_mm, bearing.outside_diameter_mm: bore %.6g mm is not below the outside "
      "diameter %.6g mm",
      b->bore * mm, b->outside_diameter * mm);
  CHK(c, b->roller_length <= b->width,
      "bearing.roller_effective_length_mm, bearing.width_mm: roller length %.6g mm exceeds the "
      "ring width %.6g mm",
      b->roller_length * mm, b->width * mm);
  CHK(c, b->crown_drop <= 0.01 * D,
      "bearing.crown_drop_um, bearing.roller_diameter_mm: crown drop %.6g um exceeds D/100 = "
      "%.6g um",
      b->crown_drop * 1e6, 0.01 * D * 1e6);
  CHK(c, b->crown_flat_length <= b->roller_length,
      "bearing.crown_flat_length_mm, bearing.roller_effective_length_mm: flat length %.6g mm "
      "exceeds the roller length %.6g mm",
      b->crown_flat_length * mm, b->roller_length * mm);
}

/* cage: on the outer-ring lands, between the pitch circle and the outer
 * raceway, clearances smaller than what they separate. */
static void check_cage(cfg_ctx *c, const gs_params *p)
{
  const bearing_params *b = &p->bearing;
  const double mm = MM_PER_M;
  double D = b->roller_diameter, dm = b->pitch_diameter;
  double Ror = geometry_outer_raceway_radius(b);
  CHK(c, p->cage.land_diameter > dm && p->cage.land_diameter < 2 * Ror,
      "cage.land_diameter_mm, bearing.pitch_diameter_mm: land diameter %.6g mm is not between "
      "d_m = %.6g mm and the outer raceway diameter %.6g mm",
      p->cage.land_diameter * mm, dm * mm, 2 * Ror * mm);
  CHK(c, p->cage.pocket_clearance < D,
      "cage.pocket_clearance_mm, bearing.roller_diameter_mm: pocket clearance %.6g mm is not "
      "below D = %.6g mm",
      p->cage.pocket_clearance * mm, D * mm);
  CHK(c, p->cage.land_width <= b->width,
      "cage.land_width_mm, bearing.width_mm: land width %.6g mm exceeds the ring width %.6g mm",
      p->cage.land_width * mm, b->width * mm);
}

/* ges (MODEL.md section 9): beams inside the body, positive span. */
static void check_ges(cfg_ctx *c, const gs_params *p)
{
  const ges_params *g = &p->ges;
  const double mm = MM_PER_M;
  double R = geometry_beam_radius(g);
  double reach = R + g->beam_thickness / 2 + g->groove_gap;
  double limit = g->outside_diameter / 2 - p->design.min_wall;
  CHK(c, reach <= limit,
      "ges.bore_mm, ges.sleeve_thickness_mm, ges.beam_thickness_mm, ges.groove_gap_mm, "
      "ges.outside_diameter_mm, design.min_wall_mm: the outer groove reaches R + H/2 + H' = "
      "%.6g mm, beyond D_o/2 - min_wall = %.6g mm",
      reach * mm, limit * mm);
  if (g->arc_count > 0) {
    double span = 2 * GS_PI / g->arc_count - g->transition_angle;
    CHK(c, span > 0,
        "ges.arc_count, ges.transition_angle_deg: beam span 2 pi/n - alpha = %.6g deg is not "
        "positive",
        span / GS_DEG);
  }
}

/* steady.sample_rate_Hz against every speed the model is run at. */
static void check_sampling(cfg_ctx *c, const gs_params *p)
{
  const bearing_params *b = &p->bearing;
  const steady_params *s = &p->steady;
  double D = b->roller_diameter, dm = b->pitch_diameter;
  /* sim_run (alloc_buffers) needs >= 8 samples per nominal cage revolution
   * and >= 16 in the measurement window at every speed it is run at: the
   * operating point and each envelope point, at the nominal cage speed
   * (geometry_cage_speed). */
  if (dm > D && D > 0) {
    const envelope_params *ev = &p->envelope;
    int ne = ev->count >= 0 && ev->count <= GS_MAX_ENVELOPE ? ev->count : 0;
    for (int i = -1; i < ne; i++) {
      double w = i < 0 ? p->operating.speed : ev->point[i].speed;
      if (!(w > 0) || !isfinite(w)) continue; /* refused by its range check */
      double Tc = 2 * GS_PI / geometry_cage_speed(b, w);
      double per_rev = ceil(Tc * s->sample_rate);
      double in_window = floor(s->measure_revolutions * Tc * s->sample_rate);
      char where[64];
      if (i < 0) snprintf(where, sizeof where, "operating.speed_rpm");
      else snprintf(where, sizeof where, "envelope.points[%d].speed_rpm", i);
      if (per_rev < 8 || in_window < 16) {
        cfg_report(c, NULL,
                   "steady.sample_rate_Hz, steady.measure_revolutions, %s: %.6g Hz at %.6g rpm "
                   "gives %.0f samples per cage revolution and %.0f in the measurement window "
                   "(the simulation needs >= 8 and >= 16)",
                   where, s->sample_rate, w / GS_RPM, per_rev, in_window);
        break;
      }
    }
  }
}

/* steady: the revolution cap, the sampling and the band. */
static void check_steady(cfg_ctx *c, const gs_params *p)
{
  const steady_params *s = &p->steady;
  /* sim_run (src/solve/sim.c, check_params) needs max_revolutions >=
   * measure_revolutions + 1: the cap covers a settling revolution and the
   * measurement window */
  CHK(c, s->max_revolutions >= s->measure_revolutions + 1.0,
      "steady.measure_revolutions, steady.max_revolutions: the cap (%.6g revolutions) must "
      "hold the measurement window (%.6g) plus one settling revolution "
      "(max_revolutions >= measure_revolutions + 1)",
      s->max_revolutions, s->measure_revolutions);
  check_sampling(c, p);
  if (s->band_low > 0 && s->band_high > 0)
    CHK(c, s->band_low < s->band_high,
        "steady.band_low_Hz, steady.band_high_Hz: band %.6g..%.6g Hz is empty", s->band_low,
        s->band_high);
  CHK(c, s->band_high <= s->sample_rate / 2,
      "steady.band_high_Hz, steady.sample_rate_Hz: band edge %.6g Hz above the Nyquist "
      "frequency %.6g Hz",
      s->band_high, s->sample_rate / 2);
  CHK(c, s->band_low <= s->sample_rate / 2,
      "steady.band_low_Hz, steady.sample_rate_Hz: band edge %.6g Hz above the Nyquist "
      "frequency %.6g Hz",
      s->band_low, s->sample_rate / 2);
}

/* lube: the traction curve continuous at s = 0 (MODEL.md section 5). */
static void check_lube(cfg_ctx *c, const gs_params *p)
{
  CHK(c, fabs(p->lube.traction_A + p->lube.traction_D) <= 1e-9,
      "lube.traction_A, lube.traction_D: A + D = %.6g, expected 0 so that mu(0) = 0",
      p->lube.traction_A + p->lube.traction_D);
}

/* design: bounds of the design box in order. */
static void check_design(cfg_ctx *c, const gs_params *p)
{
  const design_params *d = &p->design;
  const double mm = MM_PER_M;
  CHK(c, d->n_min <= d->n_max, "design.n_min, design.n_max: n_min %d exceeds n_max %d", d->n_min,
      d->n_max);
  CHK(c, d->H_min <= d->H_max, "design.H_min_mm, design.H_max_mm: H_min %.6g mm exceeds H_max %.6g mm",
      d->H_min * mm, d->H_max * mm);
  CHK(c, d->Hp_min <= d->Hp_max,
      "design.Hp_min_mm, design.Hp_max_mm: Hp_min %.6g mm exceeds Hp_max %.6g mm", d->Hp_min * mm,
      d->Hp_max * mm);
  CHK(c, d->alpha_min <= d->alpha_max,
      "design.alpha_min_deg, design.alpha_max_deg: alpha_min %.6g deg exceeds alpha_max %.6g deg",
      d->alpha_min / GS_DEG, d->alpha_max / GS_DEG);
  CHK(c, d->damping_low < d->damping_high,
      "design.damping_low, design.damping_high: damping_low %.6g is not below damping_high %.6g",
      d->damping_low, d->damping_high);
  if (d->k_max > 0)
    CHK(c, d->k_min <= d->k_max,
        "design.k_min_N_per_m, design.k_max_N_per_m: k_min %.6g N/m exceeds k_max %.6g N/m",
        d->k_min, d->k_max);
}

/* envelope: 1 to GS_MAX_ENVELOPE points inside their ranges, positive
 * total weight. */
static void check_envelope(cfg_ctx *c, const gs_params *p)
{
  const envelope_params *e = &p->envelope;
  if (e->count < 1 || e->count > GS_MAX_ENVELOPE) {
    cfg_report(c, NULL, "envelope: expected 1 to %d points, found %d", GS_MAX_ENVELOPE, e->count);
  } else {
    double wsum = 0;
    for (int i = 0; i < e->count; i++) {
      const envelope_point *pt = &e->point[i];
      double rpm = cfg_to_config_units(pt->speed, cfg_env_speed_key.scale);
      if (!cfg_in_range(&cfg_env_load_key, pt->radial_load) ||
          !cfg_in_range(&cfg_env_speed_key, rpm) || !cfg_in_range(&cfg_env_weight_key, pt->weight))
        cfg_report(c, NULL,
                   "envelope.points[%d]: expected load in [0, 1e7] N, speed in (0, 1e6] rpm, "
                   "weight in [0, 1e6], found %.6g N, %.6g rpm, %.6g",
                   i, pt->radial_load, rpm, pt->weight);
      else
        wsum += pt->weight;
    }
    CHK(c, wsum > 0, "envelope: expected a positive total weight, found %.6g", wsum);
  }
}

/* Relative distance below which two rotor supports are one (check_rotor). */
#define ROTOR_POSITION_TOL 1e-6

/* rotor (optional, rotor.mass_kg = 0: absent): a positive mass and
 * transverse inertia, two supports at distinct positions, a stiff other
 * support; and design.critical_speed_margin_pct only with a rotor. */
static void check_rotor(cfg_ctx *c, const gs_params *p)
{
  const rotor_params *r = &p->rotor;
  if (r->mass == 0.0) {
    /* a section given without a rotor (empty, or mass_kg: 0) is a slip,
     * not "no rotor": refused alike */
    CHK(c, !c->rotor_given && r->transverse_inertia == 0.0 && r->polar_inertia == 0.0 &&
               r->ges_position == 0.0 && r->other_position == 0.0 && r->other_stiffness == 0.0 &&
               r->other_damping == 0.0,
        "rotor.mass_kg: expected a positive mass when the rotor section is given, found 0 "
        "(remove the section for no rotor)");
    CHK(c, p->design.critical_speed_margin == 0.0,
        "design.critical_speed_margin_pct: needs a rotor (rotor.mass_kg > 0), found %.6g %% "
        "without one", p->design.critical_speed_margin * 100.0);
    return;
  }
  CHK(c, r->transverse_inertia > 0.0,
      "rotor.transverse_inertia_kg_m2: expected a positive I_d, found %.6g", r->transverse_inertia);
  /* two supports closer than 1e-6 of the rotor's length scale (the
   * larger of the positions' distance from the centre of mass and the
   * radius of gyration sqrt(I_d / m)) are one support to the 4-DOF model:
   * its tilt mode then has no stiffness to speak of and the critical
   * speeds it gives are rounding */
  const double gyr = r->mass > 0.0 && r->transverse_inertia > 0.0
                         ? sqrt(r->transverse_inertia / r->mass)
                         : 0.0;
  const double scale = fmax(fmax(fabs(r->ges_position), fabs(r->other_position)), gyr);
  CHK(c, fabs(r->ges_position - r->other_position) > ROTOR_POSITION_TOL * scale,
      "rotor.ges_position_m, rotor.other_position_m: expected two distinct support positions "
      "(at least %.0e of the rotor's length scale %.6g m apart), found %.17g and %.17g m",
      ROTOR_POSITION_TOL, scale, r->ges_position, r->other_position);
  CHK(c, r->other_stiffness > 0.0,
      "rotor.other_stiffness_N_per_m: expected a positive stiffness, found %.6g",
      r->other_stiffness);
}

/* sensor (optional): either an SDOF housing with a positive mass and
 * stiffness, or a measured accelerance that covers the level's band up to
 * its top (steady.band_high_Hz, else half the sample rate: below its first
 * row the accelerance is extrapolated along the stiffness line, above its
 * last it is not known). */
static void check_sensor(cfg_ctx *c, const gs_params *p)
{
  const sensor_params *s = &p->sensor;
  const int sdof_keys = s->mass != 0.0 || s->stiffness != 0.0 || s->damping_ratio != 0.0;
  if (s->frf_points > 0) {
    CHK(c, !sdof_keys,
        "sensor: expected either an SDOF housing (mass_kg, stiffness_N_per_m, damping_ratio) or "
        "a measured accelerance (frf_csv), found both");
    const double top =
        p->steady.band_high > 0.0 ? p->steady.band_high : 0.5 * p->steady.sample_rate;
    const double last = s->frf_f[s->frf_points - 1];
    CHK(c, last >= top,
        "sensor.frf_csv: %s reaches %.6g Hz, the level's band %.6g Hz (steady.band_high_Hz, "
        "else half steady.sample_rate_Hz): set steady.band_high_Hz to at most %.6g or give the "
        "accelerance up to the band's top", s->frf_path, last, top, last);
    return;
  }
  if (!sdof_keys) {
    CHK(c, !c->sensor_given,
        "sensor: expected an SDOF housing (mass_kg, stiffness_N_per_m, damping_ratio) or a "
        "measured accelerance (frf_csv), found neither (remove the section for no sensor)");
    return;
  }
  CHK(c, s->mass > 0.0, "sensor.mass_kg: expected a positive housing mass, found %.6g", s->mass);
  CHK(c, s->stiffness > 0.0,
      "sensor.stiffness_N_per_m: expected a positive housing stiffness, found %.6g", s->stiffness);
}

void cfg_check_all(cfg_ctx *c, const gs_params *p)
{
  check_ranges(c, p);
  check_bearing(c, p);
  check_cage(c, p);
  check_ges(c, p);
  check_steady(c, p);
  check_lube(c, p);
  check_design(c, p);
  check_envelope(c, p);
  check_rotor(c, p);
  check_sensor(c, p);
}

gs_status cfg_check(const gs_params *p, gs_error *err)
{
  gs_error_clear(err);
  cfg_ctx c = {.err = err};
  cfg_check_all(&c, p);
  return c.nerr ? GS_EINPUT : GS_OK;
}
