/*
 * config_ranges.c - the plausible ranges of config_ranges.h and the unit-slip
 * guess.
 *
 * Ranges, config units.  Bearing: rollers 1..100 mm (miniature to large
 * aero CRB), pitch 10..1000 mm; steels and bronzes 50..450 GPa.  GES
 * (MODEL.md section 9): beam thickness and groove gap 0.05..10 mm (wire-EDM
 * slots of tenths of a mm to thick sleeves), transition angle 0.1..30 deg,
 * allowable stress 50..3000 MPa (mild steel to maraging steel).  Operating
 * point: 10..200000 r/min (the radial load has no plausible range: a
 * failing load is a result, not a slip).
 */
#include "io/config_ranges.h"
#include "io/config.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const cfg_range table[] = {
  {"bearing.roller_diameter_mm", 1, 100, "mm"},
  {"bearing.roller_effective_length_mm", 1, 200, "mm"},
  {"bearing.pitch_diameter_mm", 10, 1000, "mm"},
  {"bearing.bore_mm", 5, 1000, "mm"},
  {"bearing.outside_diameter_mm", 10, 1500, "mm"},
  {"bearing.width_mm", 2, 300, "mm"},
  {"bearing.elastic_modulus_GPa", 50, 450, "GPa"},
  {"bearing.density_kg_m3", 1000, 20000, "kg/m^3"},
  {"cage.pocket_clearance_mm", 0.005, 3, "mm"},
  {"cage.guide_clearance_mm", 0.005, 5, "mm"},
  {"cage.land_diameter_mm", 10, 1500, "mm"},
  {"cage.elastic_modulus_GPa", 1, 450, "GPa"},
  {"lube.viscosity_Pa_s", 1e-4, 1, "Pa s"},
  {"ges.beam_thickness_mm", 0.05, 10, "mm"},
  {"ges.groove_gap_mm", 0.05, 10, "mm"},
  {"ges.transition_angle_deg", 0.1, 30, "deg"},
  {"ges.bore_mm", 10, 1500, "mm"},
  {"ges.outside_diameter_mm", 10, 2000, "mm"},
  {"ges.width_mm", 2, 300, "mm"},
  {"ges.elastic_modulus_GPa", 50, 450, "GPa"},
  {"ges.allowable_stress_MPa", 50, 3000, "MPa"},
  {"operating.speed_rpm", 10, 200000, "rpm"},
  {"design.H_min_mm", 0.05, 10, "mm"},
  {"design.H_max_mm", 0.05, 10, "mm"},
  {"design.Hp_min_mm", 0.05, 10, "mm"},
  {"design.Hp_max_mm", 0.05, 10, "mm"},
  {"design.alpha_min_deg", 0.1, 30, "deg"},
  {"design.alpha_max_deg", 0.1, 30, "deg"},
  /* rotor (only when there is one): a shaft of 0.1 kg to 10 t, supports
   * within 10 m of its centre of mass, 1e5..1e11 N/m */
  {"rotor.mass_kg", 0.1, 1e4, "kg"},
  {"rotor.ges_position_m", -10, 10, "m"},
  {"rotor.other_position_m", -10, 10, "m"},
  {"rotor.other_stiffness_N_per_m", 1e5, 1e11, "N/m"},
};

#define NRANGES (sizeof table / sizeof table[0])

const cfg_range *cfg_ranges(size_t *count)
{
  if (count) *count = NRANGES;
  return table;
}

const cfg_range *cfg_range_of(const char *key)
{
  for (size_t i = 0; key && i < NRANGES; i++)
    if (strcmp(table[i].key, key) == 0) return &table[i];
  return NULL;
}

/* The unit a value was likely typed in: the factor f with v f inside the
 * range, f one of the unit's neighbours. */
static const char *slip_guess(const cfg_range *r, double v)
{
  static const struct { const char *unit; double f; const char *what; } slips[] = {
    {"mm", 1e3, "a value in metres?"},      {"mm", 1e-3, "a value in micrometres?"},
    {"um", 1e6, "a value in metres?"},      {"um", 1e3, "a value in millimetres?"},
    {"deg", 180.0 / 3.14159265358979323846, "a value in radians?"},
    {"GPa", 1e-9, "a value in Pa?"},        {"GPa", 1e-3, "a value in MPa?"},
    {"MPa", 1e-6, "a value in Pa?"},        {"MPa", 1e3, "a value in GPa?"},
    {"rpm", 60.0 / (2.0 * 3.14159265358979323846), "a value in rad/s?"},
    {"rpm", 60.0, "a value in revolutions per second?"},
    {"kg/m^3", 1e3, "a value in g/cm^3?"},
  };
  for (size_t i = 0; i < sizeof slips / sizeof slips[0]; i++) {
    if (strcmp(slips[i].unit, r->unit) != 0) continue;
    double w = v * slips[i].f;
    if (w >= r->lo && w <= r->hi) return slips[i].what;
  }
  return "outside what a bearing support of this class is made of";
}

gs_status cfg_check_plausible(const gs_params *p, gs_error *err)
{
  gs_error_clear(err);
  int bad = 0;
  for (size_t i = 0; i < NRANGES; i++) {
    const cfg_range *r = &table[i];
    double v;
    gs_error e;
    if (strncmp(r->key, "rotor.", 6) == 0 && p->rotor.mass == 0.0) continue; /* no rotor */
    if (cfg_get(p, r->key, &v, &e) != GS_OK || !isfinite(v)) continue;
    if (v >= r->lo && v <= r->hi) continue;
    gs_error_add(err, GS_EINPUT, "%s = %.6g: expected %.6g–%.6g %s; %s", r->key, v, r->lo, r->hi,
                 r->unit, slip_guess(r, v));
    bad++;
  }
  return bad ? GS_EINPUT : GS_OK;
}
