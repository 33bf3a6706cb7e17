/*
 * test_config.c - the YAML config loader (src/io/config_*.c).
 *
 * Known answers: unit conversions against hand-computed SI values, the
 * default file against the built-in defaults (bit for bit), the JSON dump
 * read back as YAML (bit for bit), hand-computed geometry for the
 * consistency messages, and every error path triggered on purpose with its
 * FILE:LINE:COL and key path checked.  Paths are relative to the repository
 * root (where `make test` runs the suite).
 */
#include "io/config.h"

#include <criterion/criterion.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PI 3.14159265358979323846

static gs_status load(const char *text, gs_params *p, gs_error *e)
{
  return cfg_load_buffer("t.yaml", text, strlen(text), NULL, 0, p, e);
}

static gs_status load_set(const char *text, const char *const *sets, int n, gs_params *p,
                          gs_error *e)
{
  return cfg_load_buffer("t.yaml", text, strlen(text), sets, n, p, e);
}

#define HAS(e, s) cr_assert(strstr((e).msg, (s)) != NULL, "expected \"%s\" in:\n%s", (s), (e).msg)

static void close_rel(double got, double want, double rel)
{
  cr_assert(fabs(got - want) <= rel * fabs(want), "got %.17g, want %.17g", got, want);
}

/* ---------------------------------------------------------------------- */
/* defaults                                                               */
/* ---------------------------------------------------------------------- */

Test(config_defaults, values_in_si)
{
  gs_params p;
  cfg_defaults(&p);
  cr_assert_eq(p.bearing.roller_count, 20);
  close_rel(p.bearing.pitch_diameter, 0.065, 1e-15);
  close_rel(p.bearing.roller_length, 7.6e-3, 1e-15);
  close_rel(p.bearing.clearance, 20e-6, 1e-15);
  close_rel(p.bearing.E, 206e9, 1e-15);
  cr_assert_eq(p.bearing.crown, CROWN_LOG);
  cr_assert_eq(p.ges.arc_count, 24);
  close_rel(p.ges.beam_thickness, 0.4e-3, 1e-15);
  close_rel(p.ges.groove_gap, 1.2e-3, 1e-15);
  close_rel(p.ges.transition_angle, 0.043633231299858237, 1e-15); /* 2.5 deg */
  close_rel(p.ges.allowable_stress, 800e6, 1e-15);
  close_rel(p.operating.speed, 1047.1975511965977, 1e-15);       /* 10000 rpm */
  close_rel(p.operating.radial_load, 1000, 0);
  cr_assert_eq(p.model.support, SUPPORT_GES);
  cr_assert_eq(p.ring.modes, 12);
  cr_assert_geq(2 * p.ring.modes, p.ges.arc_count); /* K >= n/2 */
  close_rel(p.lube.pressure_viscosity, 1.2e-8, 1e-15);
  close_rel(p.cage.inertia, 0.03 * 0.0325 * 0.0325, 1e-12);     /* m (d_m/2)^2 */
  close_rel(p.design.alpha_max, 5 * PI / 180, 1e-15);
  cr_assert_str_eq(p.design.algorithm, "LN_SBPLX");
  cr_assert_str_eq(p.design.local_algorithm, "LN_BOBYQA");
  cr_assert_eq(p.design.seed, 1u);
  cr_assert_eq(p.solver.max_steps, 20000000L);
  /* envelope: 3 loads x 3 speeds, load-major */
  cr_assert_eq(p.envelope.count, 9);
  close_rel(p.envelope.point[0].radial_load, 600, 0);
  close_rel(p.envelope.point[0].speed, 6000 * 2 * PI / 60, 1e-15);
  close_rel(p.envelope.point[5].radial_load, 1000, 0);
  close_rel(p.envelope.point[5].speed, 14000 * 2 * PI / 60, 1e-15);
  close_rel(p.envelope.point[8].radial_load, 1400, 0);
  close_rel(p.envelope.point[8].weight, 1, 0);
}

Test(config_defaults, pass_the_consistency_check)
{
  gs_params p;
  gs_error e;
  cfg_defaults(&p);
  cr_assert_eq(cfg_check(&p, &e), GS_OK, "%s", e.msg);
}

Test(config_defaults, default_yaml_loads_to_exactly_the_defaults)
{
  gs_params a, b;
  gs_error e;
  cfg_defaults(&a);
  cr_assert_eq(cfg_load("configs/default.yaml", NULL, 0, &b, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(memcmp(&a, &b, sizeof a), 0, "configs/default.yaml differs from cfg_defaults");
}

/* default.yaml names every key of the schema: each key of the JSON dump
 * appears as "  key:" under its "section:" header. */
Test(config_defaults, default_yaml_lists_every_key)
{
  FILE *f = fopen("configs/default.yaml", "rb");
  cr_assert_not_null(f);
  static char text[1 << 16];
  size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = '\0';
  gs_params p;
  cfg_defaults(&p);
  json_t *j = cfg_to_json(&p);
  const char *sec;
  json_t *keys;
  int count = 0;
  json_object_foreach(j, sec, keys) {
    if (!strcmp(sec, "envelope")) continue;
    char hdr[64];
    snprintf(hdr, sizeof hdr, "\n%s:\n", sec);
    const char *s = strstr(text, hdr);
    cr_assert_not_null(s, "section %s missing", sec);
    const char *key;
    json_t *v;
    json_object_foreach(keys, key, v) {
      char line[96];
      snprintf(line, sizeof line, "\n  %s: ", key);
      const char *at = strstr(s, line);
      cr_assert_not_null(at, "%s.%s missing from configs/default.yaml", sec, key);
      count++;
    }
  }
  cr_assert_geq(count, 129); /* gs_params has 129 scalar fields */
  json_decref(j);
}

/* Every byte of gs_params is written by some key (padding excepted): apply
 * every key of the defaults' dump with cfg_set to a struct filled with 0x00
 * and to one filled with 0xff; bytes that still differ were written by no
 * key.  They may only be alignment padding: runs of fewer than 8 bytes that
 * end on an 8-byte boundary. */
Test(config_defaults, every_field_has_a_key)
{
  static gs_params a, b, d;
  gs_error e;
  cfg_defaults(&d);
  d.rotor.mass = 12.5; /* a rotor, so that the dump has the rotor keys too */
  /* a scenario, so that the dump has design.scenarios and its aggregate */
  cr_assert_eq(cfg_set(&d, "design.scenarios=[{name: x, ring.flexure: modal}]", "--set", &e), GS_OK,
               "%s", e.msg);
  /* a measured accelerance, so that the dump has the sensor's keys: its
   * table (frf_csv) and the SDOF keys beside it */
  char frf[64];
  snprintf(frf, sizeof frf, "/tmp/gesopt-frf-%d.csv", (int)getpid());
  FILE *ff = fopen(frf, "w");
  cr_assert_not_null(ff);
  fputs("frequency_Hz,magnitude_m_s2_per_N,phase_deg\n12.5,0.0013,178\n30000,0.27,3\n", ff);
  fclose(ff);
  char fs[128];
  snprintf(fs, sizeof fs, "sensor.frf_csv=%s", frf);
  cr_assert_eq(cfg_set(&d, fs, "--set", &e), GS_OK, "%s", e.msg);
  memset(&a, 0x00, sizeof a);
  memset(&b, 0xff, sizeof b);
  json_t *j = cfg_to_json(&d);
  const char *sec, *key;
  json_t *keys, *v;
  json_object_foreach(j, sec, keys) {
    json_object_foreach(keys, key, v) {
      char *txt = json_dumps(v, JSON_ENCODE_ANY | JSON_COMPACT);
      char set[20000];
      snprintf(set, sizeof set, "%s.%s=%s", sec, key, txt);
      free(txt);
      cr_assert_eq(cfg_set(&a, set, "--set", &e), GS_OK, "%s", e.msg);
      cr_assert_eq(cfg_set(&b, set, "--set", &e), GS_OK, "%s", e.msg);
    }
  }
  json_decref(j);
  /* the envelope's unused points are not keys: compare the used part */
  memset(&a.envelope.point[a.envelope.count], 0, sizeof(envelope_point) *
         (size_t)(GS_MAX_ENVELOPE - a.envelope.count));
  memset(&b.envelope.point[b.envelope.count], 0, sizeof(envelope_point) *
         (size_t)(GS_MAX_ENVELOPE - b.envelope.count));
  const unsigned char *pa = (const unsigned char *)&a, *pb = (const unsigned char *)&b;
  size_t i = 0;
  while (i < sizeof a) {
    if (pa[i] == pb[i]) {
      i++;
      continue;
    }
    size_t j0 = i;
    while (i < sizeof a && pa[i] != pb[i]) i++;
    cr_assert(i - j0 < 8 && (i % 8 == 0 || i == sizeof a),
              "bytes %zu..%zu of gs_params are written by no config key", j0, i - 1);
  }
  /* and, padding zero on both, the values equal the defaults bit for bit */
  cr_assert_eq(memcmp(&a, &d, sizeof a), 0);
}

/* ---------------------------------------------------------------------- */
/* units                                                                  */
/* ---------------------------------------------------------------------- */

Test(config_units, engineering_units_to_si)
{
  gs_params p;
  gs_error e;
  const char *y = "bearing:\n"
                  "  pitch_diameter_mm: 63.7\n"
                  "  diametral_clearance_um: 17.5\n"
                  "  elastic_modulus_GPa: 207.3\n"
                  "  crown_drop_um: 6.25\n"
                  "ges:\n"
                  "  transition_angle_deg: 3.3\n"
                  "  allowable_stress_MPa: 812.5\n"
                  "lube:\n"
                  "  pressure_viscosity_per_GPa: 11.3\n"
                  "operating:\n"
                  "  speed_rpm: 12345\n"
                  "  unbalance_g_mm: 2.7\n"
                  "solver:\n"
                  "  max_step_us: 0.35\n";
  cr_assert_eq(load(y, &p, &e), GS_OK, "%s", e.msg);
  close_rel(p.bearing.pitch_diameter, 0.0637, 1e-15);
  close_rel(p.bearing.clearance, 1.75e-5, 1e-15);
  close_rel(p.bearing.E, 2.073e11, 1e-15);
  close_rel(p.bearing.crown_drop, 6.25e-6, 1e-15);
  close_rel(p.ges.transition_angle, 3.3 * PI / 180, 1e-15); /* 0.0575958653 rad */
  close_rel(p.ges.transition_angle, 0.057595865315812876, 1e-15);
  close_rel(p.ges.allowable_stress, 8.125e8, 1e-15);
  close_rel(p.lube.pressure_viscosity, 1.13e-8, 1e-15);
  close_rel(p.operating.speed, 1292.7653769521999, 1e-15); /* 12345 x 2 pi / 60 */
  close_rel(p.operating.unbalance, 2.7e-6, 1e-15);          /* kg m */
  close_rel(p.solver.max_step, 3.5e-7, 1e-15);
}

Test(config_units, set_converts_like_the_file)
{
  gs_params p;
  gs_error e;
  const char *sets[] = {"operating.speed_rpm=7321.5", "ges.beam_thickness_mm = 0.437",
                        "model.support=rigid", "design.fix_n=true", "design.algorithm=GN_DIRECT_L"};
  cr_assert_eq(load_set("model:\n  slices: 7\n", sets, 5, &p, &e), GS_OK, "%s", e.msg);
  close_rel(p.operating.speed, 7321.5 * PI / 30, 1e-15);
  close_rel(p.ges.beam_thickness, 4.37e-4, 1e-15);
  cr_assert_eq(p.model.support, SUPPORT_RIGID);
  cr_assert_eq(p.design.fix_n, 1);
  cr_assert_eq(p.model.slices, 7);
  cr_assert_str_eq(p.design.algorithm, "GN_DIRECT_L");
}

Test(config_units, get_reads_config_units)
{
  gs_params p;
  gs_error e;
  double v = 0;
  cfg_defaults(&p);
  cr_assert_eq(cfg_get(&p, "operating.speed_rpm", &v, &e), GS_OK);
  cr_assert_eq(v, 10000.0);
  cr_assert_eq(cfg_get(&p, "bearing.pitch_diameter_mm", &v, &e), GS_OK);
  cr_assert_eq(v, 65.0); /* exactly, not 65.00000000000001 */
  cr_assert_eq(cfg_get(&p, "ges.transition_angle_deg", &v, &e), GS_OK);
  cr_assert_eq(v, 2.5);
  cr_assert_eq(cfg_get(&p, "ges.arc_count", &v, &e), GS_OK);
  cr_assert_eq(v, 24.0);
  p.ges.groove_gap = 1.0375e-3;
  cr_assert_eq(cfg_get(&p, "ges.groove_gap_mm", &v, &e), GS_OK);
  close_rel(v, 1.0375, 1e-15);
  cr_assert_eq(cfg_get(&p, "ges.arc_cont", &v, &e), GS_EINPUT);
  HAS(e, "did you mean 'ges.arc_count'?");
  cr_assert_eq(cfg_get(&p, "design.algorithm", &v, &e), GS_EINPUT);
}

/* ---------------------------------------------------------------------- */
/* envelope                                                               */
/* ---------------------------------------------------------------------- */

Test(config_envelope, points_with_weights)
{
  gs_params p;
  gs_error e;
  const char *y = "envelope:\n"
                  "  points:\n"
                  "    - {radial_load_N: 850, speed_rpm: 7300, weight: 2.5}\n"
                  "    - radial_load_N: 1230\n"
                  "      speed_rpm: 11700\n";
  cr_assert_eq(load(y, &p, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(p.envelope.count, 2);
  close_rel(p.envelope.point[0].radial_load, 850, 0);
  close_rel(p.envelope.point[0].speed, 7300 * PI / 30, 1e-15);
  close_rel(p.envelope.point[0].weight, 2.5, 0);
  close_rel(p.envelope.point[1].speed, 11700 * PI / 30, 1e-15);
  close_rel(p.envelope.point[1].weight, 1, 0); /* default weight */
}

Test(config_envelope, grid_and_set_of_one_axis)
{
  gs_params p;
  gs_error e;
  const char *y = "envelope:\n  grid:\n    radial_load_N: [700, 1300]\n"
                  "    speed_rpm: [5500, 8500, 12500]\n";
  const char *sets[] = {"envelope.grid.radial_load_N=[640,980,1170,1530]"};
  cr_assert_eq(load_set(y, sets, 1, &p, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(p.envelope.count, 12);
  /* load-major: point[i * 3 + j] = (load_i, speed_j) */
  close_rel(p.envelope.point[7].radial_load, 1170, 0);
  close_rel(p.envelope.point[7].speed, 8500 * PI / 30, 1e-15);
  close_rel(p.envelope.point[11].radial_load, 1530, 0);
  close_rel(p.envelope.point[11].speed, 12500 * PI / 30, 1e-15);
  /* a grid with only speeds keeps the default loads */
  cr_assert_eq(load("envelope:\n  grid:\n    speed_rpm: [9100]\n", &p, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(p.envelope.count, 3);
  close_rel(p.envelope.point[2].radial_load, 1400, 0);
  close_rel(p.envelope.point[2].speed, 9100 * PI / 30, 1e-15);
}

Test(config_envelope, errors)
{
  gs_params p;
  gs_error e;
  /* one axis of a grid over a list of points */
  const char *sets[] = {"envelope.grid.speed_rpm=[1000]"};
  cr_assert_eq(load_set("envelope:\n  points:\n    - {radial_load_N: 900, speed_rpm: 6100}\n"
                        "    - {radial_load_N: 1100, speed_rpm: 7200}\n",
                        sets, 1, &p, &e),
               GS_EINPUT);
  HAS(e, "--set envelope.grid.speed_rpm=[1000]: envelope.grid: expected both");
  /* points and grid together, an empty list, a bad point */
  cr_assert_eq(load("envelope:\n  points: []\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:2:11: envelope.points: expected a sequence");
  cr_assert_eq(load("envelope:\n  points:\n    - {radial_load_N: 900}\n  grid: {speed_rpm: [1]}\n",
                    &p, &e),
               GS_EINPUT);
  HAS(e, "t.yaml:4:3: envelope: expected points or grid, found both");
  cr_assert_eq(load("envelope:\n  points:\n    - {radial_load_N: 900, sped_rpm: 6100}\n", &p, &e),
               GS_EINPUT);
  HAS(e, "t.yaml:3:28: unknown key 'envelope.points[0].sped_rpm', did you mean 'speed_rpm'?");
  HAS(e, "envelope.points[0]: expected radial_load_N and speed_rpm, found no speed_rpm");
  /* more than GS_MAX_ENVELOPE points */
  char big[256];
  snprintf(big, sizeof big, "envelope:\n  grid: {radial_load_N: [%s], speed_rpm: [%s]}\n",
           "1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17",
           "1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16");
  cr_assert_eq(load(big, &p, &e), GS_EINPUT);
  HAS(e, "expected at most 256 points, found 17 loads x 16 speeds = 272");
  /* cfg_check on an emptied envelope */
  cfg_defaults(&p);
  p.envelope.count = 0;
  cr_assert_eq(cfg_check(&p, &e), GS_EINPUT);
  HAS(e, "envelope: expected 1 to 256 points, found 0");
}

/* ---------------------------------------------------------------------- */
/* errors                                                                 */
/* ---------------------------------------------------------------------- */

Test(config_errors, typo_gets_a_suggestion)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("tests/configs/typo.yaml", NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_eq(e.code, GS_EINPUT);
  cr_assert_eq(e.nlines, 3, "%s", e.msg);
  HAS(e, "tests/configs/typo.yaml:3:3: unknown key 'bearing.roler_count', did you mean "
         "'bearing.roller_count'?");
  HAS(e, "tests/configs/typo.yaml:4:3: unknown key 'bearing.arc_count', did you mean "
         "'ges.arc_count'?");
  HAS(e, "tests/configs/typo.yaml:5:1: unknown section 'baring', did you mean 'bearing'?");
  /* a unit typo */
  cr_assert_eq(load("bearing:\n  pitch_diameter_m: 65\n", &p, &e), GS_EINPUT);
  HAS(e, "did you mean 'bearing.pitch_diameter_mm'?");
  /* nothing close: no suggestion */
  cr_assert_eq(load("bearing:\n  zzzzzzzzzzzzzzzzzzzzzz: 1\n", &p, &e), GS_EINPUT);
  cr_assert_null(strstr(e.msg, "did you mean"), "%s", e.msg);
}

Test(config_errors, every_bad_value_reported_together)
{
  gs_params p;
  gs_error e;
  const char *f = "tests/configs/bad_values.yaml";
  cr_assert_eq(cfg_load(f, NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_eq(e.nlines, 8, "%s", e.msg);
  HAS(e, "bad_values.yaml:3:17: bearing.roller_count: expected an integer in [3, 64], found "
         "'24.5'");
  HAS(e, "bad_values.yaml:4:23: bearing.roller_diameter_mm: expected a finite number in (0, "
         "500] mm, found a sequence");
  HAS(e, "bad_values.yaml:5:18: bearing.poisson_ratio: expected a finite number in [0, 0.5), "
         "found '0.5' (out of range)");
  HAS(e, "bad_values.yaml:6:18: bearing.density_kg_m3: expected a finite number in (0, 30000] "
         "kg/m^3, found '.nan' (not a finite number)");
  HAS(e, "bad_values.yaml:7:13: bearing.width_mm: expected a finite number in (0, 1000] mm, "
         "found the quoted string \"16\"");
  HAS(e, "bad_values.yaml:9:14: ges.arc_count: expected an integer in [3, 96], found 'many'");
  HAS(e, "bad_values.yaml:10:22: ges.beam_thickness_mm: expected a finite number in (0, 100] "
         "mm, found '-0.4' (out of range)");
  HAS(e, "bad_values.yaml:12:14: operating.speed_rpm: expected a finite number in (0, 1000000] "
         "rpm, found '.inf' (not a finite number)");
  cr_assert_eq(strncmp(e.msg, f, strlen(f)), 0);
}

Test(config_errors, non_finite_spellings)
{
  static const char *const bad[] = {"nan", ".nan", ".NaN", "inf", "-inf", ".inf", "-.Inf",
                                    "infinity", "1e999", "-1e400"};
  gs_params p;
  gs_error e;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char y[128];
    snprintf(y, sizeof y, "lube:\n  traction_B: %s\n", bad[i]);
    cr_assert_eq(load(y, &p, &e), GS_EINPUT, "%s accepted", bad[i]);
    HAS(e, "t.yaml:2:15: lube.traction_B: expected a finite number");
    HAS(e, "not a finite number");
  }
}

Test(config_errors, wrong_types)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(load("cage:\n  hydrodynamic_pocket: 1\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:2:24: cage.hydrodynamic_pocket: expected true or false, found '1'");
  cr_assert_eq(load("bearing:\n  crown_profile: logaritmic\n", &p, &e), GS_EINPUT);
  HAS(e, "bearing.crown_profile: expected one of straight|circular|logarithmic, found "
         "'logaritmic' (did you mean 'logarithmic'?)");
  cr_assert_eq(load("model:\n  slices: {a: 1}\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:2:11: model.slices: expected an integer in [1, 64], found a mapping");
  cr_assert_eq(load("model:\n  slices:\n", &p, &e), GS_EINPUT);
  HAS(e, "model.slices: expected an integer in [1, 64], found nothing");
  cr_assert_eq(load("model:\n  slices: 1e1\n", &p, &e), GS_EINPUT);
  cr_assert_eq(load("model:\n  slices: 0x10\n", &p, &e), GS_EINPUT);
  cr_assert_eq(load("model: [1, 2]\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:1:8: model: expected a mapping of keys, found a sequence");
  cr_assert_eq(load("design:\n  algorithm: LN SBPLX\n", &p, &e), GS_EINPUT);
  HAS(e, "design.algorithm: expected a name of 1 to 31 letters, digits or '_'");
  cr_assert_eq(load("- 1\n- 2\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:1:1: expected a mapping of sections, found a sequence");
  cr_assert_eq(load("bearing.roller_count: 20\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:1:1: unknown section 'bearing.roller_count': write the key inside its section");
  /* range edges: inclusive bounds accepted, exclusive refused */
  cr_assert_eq(load("bearing:\n  poisson_ratio: 0\n", &p, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(load("bearing:\n  roller_count: 3\n  roller_diameter_mm: 8\n", &p, &e), GS_OK,
               "%s", e.msg);
  cr_assert_eq(load("bearing:\n  roller_count: 65\n", &p, &e), GS_EINPUT);
  cr_assert_eq(load("operating:\n  speed_rpm: 0\n", &p, &e), GS_EINPUT);
}

Test(config_errors, syntax_error_with_line_and_column)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("tests/configs/syntax.yaml", NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_eq(e.nlines, 1);
  HAS(e, "tests/configs/syntax.yaml:4:12: syntax error: mapping values are not allowed");
  cr_assert_eq(load("bearing: {roller_count: [1, 2}\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:1:30: syntax error:");
  cr_assert_eq(load("bearing: {}\n---\nges: {}\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:3:1: expected one YAML document, found a second one");
  /* invalid UTF-8: a reader error, located from its byte offset */
  cr_assert_eq(load("bearing:\n  roller_count: \xff\n", &p, &e), GS_EINPUT);
  HAS(e, "t.yaml:2:17: syntax error:");
}

Test(config_errors, empty_file)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("tests/configs/empty.yaml", NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_str_eq(e.msg, "tests/configs/empty.yaml:1:1: empty config, expected a mapping of "
                          "sections");
  cr_assert_eq(load("", &p, &e), GS_EINPUT);
  cr_assert_str_eq(e.msg, "t.yaml:1:1: empty config, expected a mapping of sections");
  /* a section with every key commented out is fine */
  cr_assert_eq(load("bearing:\n  # roller_count: 20\nges:\n", &p, &e), GS_OK, "%s", e.msg);
}

Test(config_errors, duplicate_key)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("tests/configs/duplicate.yaml", NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_eq(e.nlines, 1, "%s", e.msg);
  HAS(e, "tests/configs/duplicate.yaml:5:3: ges.arc_count: duplicate key (first at line 3)");
  cr_assert_eq(load("ges:\n  arc_count: 20\nbearing: {}\nges:\n  width_mm: 12\n", &p, &e),
               GS_EINPUT);
  HAS(e, "t.yaml:4:1: ges: duplicate key (first at line 1)");
}

Test(config_errors, unreadable_files)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("tests/configs/no_such_file.yaml", NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_str_eq(e.msg, "tests/configs/no_such_file.yaml: cannot read: No such file or "
                          "directory");
  cr_assert_eq(cfg_load("tests/configs", NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_str_eq(e.msg, "tests/configs: cannot read: Is a directory");
}

Test(config_errors, inconsistent_geometry)
{
  gs_params p;
  gs_error e;
  cr_assert_eq(cfg_load("tests/configs/inconsistent.yaml", NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_eq(e.nlines, 3, "%s", e.msg);
  /* 65 sin(pi/24) - 8 = 0.48424 mm < C_p + 0.1 D = 1 mm */
  HAS(e, "tests/configs/inconsistent.yaml: bearing.roller_count, bearing.roller_diameter_mm, "
         "bearing.pitch_diameter_mm, cage.pocket_clearance_mm: 24 rollers of 8 mm do not fit");
  HAS(e, "d_m sin(pi/Z) - D = 0.4842 mm");
  /* R + H/2 + H' = 40 + 1.2 + 0.2 + 0.2 + 1.2 = 42.8 mm > 87.1/2 - 1 = 42.55 mm */
  HAS(e, "ges.outside_diameter_mm, design.min_wall_mm: the outer groove reaches R + H/2 + H' = "
         "42.8 mm, beyond D_o/2 - min_wall = 42.55 mm");
  /* 360/48 - 8 = -0.5 deg */
  HAS(e, "ges.arc_count, ges.transition_angle_deg: beam span 2 pi/n - alpha = -0.5 deg is not "
         "positive");

  /* negative inner raceway radius: (6.9 - 7.3)/2 - 0.02/4 mm = -0.205 mm */
  cr_assert_eq(load("bearing:\n  pitch_diameter_mm: 6.9\n  roller_diameter_mm: 7.3\n", &p, &e),
               GS_EINPUT);
  HAS(e, "bearing.diametral_clearance_um: inner raceway radius R_ir = (d_m - D)/2 - P_d/4 = "
         "-0.205 mm is not positive");
  /* positive but inside the bore: (65 - 8)/2 - 0.005 = 28.495 mm < 57.3/2 */
  cr_assert_eq(load("bearing:\n  bore_mm: 57.3\n", &p, &e), GS_EINPUT);
  HAS(e, "R_ir = 28.495 mm is not outside the bore radius 28.65 mm");

  /* cfg_check on values set by code (no file): out-of-schema values too */
  cfg_defaults(&p);
  p.ges.arc_count = GS_MAX_ARCS + 1;
  p.ring.modes = GS_MAX_MODES + 1;
  p.design.H_min = 0.9e-3;
  p.bearing.roller_length = 17e-3;
  cr_assert_eq(cfg_check(&p, &e), GS_EINPUT);
  cr_assert_eq(e.nlines, 4, "%s", e.msg);
  HAS(e, "ges.arc_count: expected an integer in [3, 96], found 97");
  HAS(e, "ring.modes: expected an integer in [2, 48], found 49");
  HAS(e, "design.H_min_mm, design.H_max_mm: H_min 0.9 mm exceeds H_max 0.8 mm");
  HAS(e, "bearing.roller_effective_length_mm, bearing.width_mm: roller length 17 mm exceeds");
}

Test(config_errors, set_errors)
{
  gs_params p;
  gs_error e;
  cfg_defaults(&p);
  cr_assert_eq(cfg_set(&p, "bearing.roler_count=20", "--set", &e), GS_EINPUT);
  cr_assert_str_eq(e.msg, "--set bearing.roler_count=20: unknown key 'bearing.roler_count', did "
                          "you mean 'bearing.roller_count'?");
  cr_assert_eq(cfg_set(&p, "bearing.roller_count=24.5", "--set", &e), GS_EINPUT);
  cr_assert_str_eq(e.msg, "--set bearing.roller_count=24.5: bearing.roller_count: expected an "
                          "integer in [3, 64], found '24.5'");
  cr_assert_eq(cfg_set(&p, "bearing.roller_count", "--set", &e), GS_EINPUT);
  HAS(e, "--set bearing.roller_count: expected KEY=VALUE");
  cr_assert_eq(cfg_set(&p, "operating.speed_rpm=", "--set", &e), GS_EINPUT);
  HAS(e, "operating.speed_rpm: expected a finite number in (0, 1000000] rpm, found nothing");
  cr_assert_eq(cfg_set(&p, "operating.speed_rpm=[1", "--set", &e), GS_EINPUT);
  HAS(e, "--set operating.speed_rpm=[1: value: syntax error:");
  cr_assert_eq(cfg_set(&p, "operating.speed_rpm=nan", "study", &e), GS_EINPUT);
  HAS(e, "study operating.speed_rpm=nan: operating.speed_rpm: expected a finite number");
  /* nothing was changed by the refused sets */
  cr_assert_eq(p.bearing.roller_count, 20);
  close_rel(p.operating.speed, 10000 * PI / 30, 1e-15);

  /* file and --set problems come back together; no consistency check then */
  const char *sets[] = {"ges.arc_cont=20", "ges.groove_gap_mm=-1"};
  cr_assert_eq(load_set("bearing:\n  roller_count: 2\n", sets, 2, &p, &e), GS_EINPUT);
  cr_assert_eq(e.nlines, 3, "%s", e.msg);
  HAS(e, "t.yaml:2:17: bearing.roller_count:");
  HAS(e, "--set ges.arc_cont=20: unknown key 'ges.arc_cont', did you mean 'ges.arc_count'?");
  HAS(e, "--set ges.groove_gap_mm=-1: ges.groove_gap_mm: expected");
  /* sets are checked for consistency with the file */
  const char *set2[] = {"ges.transition_angle_deg=16"};
  cr_assert_eq(load_set("ges:\n  arc_count: 24\n", set2, 1, &p, &e), GS_EINPUT);
  HAS(e, "t.yaml: ges.arc_count, ges.transition_angle_deg: beam span 2 pi/n - alpha = -1 deg");
}

Test(config_errors, error_count_is_capped)
{
  char y[4096] = "bearing:\n";
  for (int i = 0; i < 70; i++) {
    char l[32];
    snprintf(l, sizeof l, "  unknown_%d: 1\n", i);
    strcat(y, l);
  }
  gs_params p;
  gs_error e;
  cr_assert_eq(load(y, &p, &e), GS_EINPUT);
  cr_assert_eq(e.nlines, 51);
  HAS(e, "t.yaml: more than 50 errors, the rest not shown");
  HAS(e, "t.yaml:51:3: unknown key 'bearing.unknown_49'");
}

/* ---------------------------------------------------------------------- */
/* JSON and hash                                                          */
/* ---------------------------------------------------------------------- */

Test(config_json, values_in_config_units)
{
  gs_params p;
  cfg_defaults(&p);
  json_t *j = cfg_to_json(&p);
  cr_assert_not_null(j);
  cr_assert_eq(json_number_value(json_object_get(json_object_get(j, "operating"), "speed_rpm")),
               10000.0);
  cr_assert_eq(json_number_value(json_object_get(json_object_get(j, "bearing"),
                                                 "pitch_diameter_mm")),
               65.0);
  cr_assert_eq(json_integer_value(json_object_get(json_object_get(j, "ges"), "arc_count")), 24);
  cr_assert_str_eq(json_string_value(json_object_get(json_object_get(j, "model"), "support")),
                   "ges");
  cr_assert(json_is_true(json_object_get(json_object_get(j, "ring"), "sleeve_integrated")));
  json_t *pts = json_object_get(json_object_get(j, "envelope"), "points");
  cr_assert_eq(json_array_size(pts), 9);
  cr_assert_eq(json_number_value(json_object_get(json_array_get(pts, 5), "speed_rpm")), 14000.0);
  cr_assert_eq(json_number_value(json_object_get(json_array_get(pts, 5), "radial_load_N")),
               1000.0);
  json_decref(j);
}

/* The JSON dump is valid YAML: read back, it gives the same parameters,
 * bit for bit (the dump rounds SI / scale to 15 digits, recovering the
 * config literal). */
Test(config_json, round_trip_through_yaml)
{
  gs_params a, b;
  gs_error e;
  const char *y = "bearing:\n  pitch_diameter_mm: 63.7\n  crown_profile: circular\n"
                  "ges:\n  groove_gap_mm: 1.0375\n  transition_angle_deg: 2.85\n"
                  "operating:\n  speed_rpm: 12345\n"
                  "envelope:\n  points:\n    - {radial_load_N: 850, speed_rpm: 7300, weight: 2.5}\n";
  cr_assert_eq(load(y, &a, &e), GS_OK, "%s", e.msg);
  json_t *j = cfg_to_json(&a);
  char *text = json_dumps(j, JSON_INDENT(2));
  json_decref(j);
  cr_assert_eq(cfg_load_buffer("dump.json", text, strlen(text), NULL, 0, &b, &e), GS_OK, "%s",
               e.msg);
  free(text);
  cr_assert_eq(memcmp(&a, &b, sizeof a), 0);
}

Test(config_hash, model_settings_only)
{
  gs_params p, q;
  gs_error e;
  cfg_defaults(&p);
  unsigned long long h0 = cfg_model_hash(&p);
  cfg_defaults(&q);
  cr_assert_eq(cfg_model_hash(&q), h0); /* deterministic */

  cr_assert_eq(cfg_set(&q, "bearing.crown_drop_um=5.5", NULL, &e), GS_OK, "%s", e.msg);
  cr_assert_neq(cfg_model_hash(&q), h0);
  cfg_defaults(&q);
  cr_assert_eq(cfg_set(&q, "solver.rtol=3e-6", NULL, &e), GS_OK);
  cr_assert_neq(cfg_model_hash(&q), h0);
  cfg_defaults(&q);
  cr_assert_eq(cfg_set(&q, "ring.modes=13", NULL, &e), GS_OK);
  cr_assert_neq(cfg_model_hash(&q), h0);

  /* design variables, operating point, support, envelope, design: no change */
  static const char *const same[] = {
    "ges.arc_count=20",        "ges.beam_thickness_mm=0.55", "ges.groove_gap_mm=0.9",
    "ges.transition_angle_deg=3.7", "operating.speed_rpm=6000", "operating.radial_load_N=1400",
    "model.support=rigid",     "envelope.grid.speed_rpm=[8000]", "design.n_max=28",
    "design.algorithm=GN_DIRECT"};
  cfg_defaults(&q);
  for (size_t i = 0; i < sizeof same / sizeof same[0]; i++) {
    cr_assert_eq(cfg_set(&q, same[i], NULL, &e), GS_OK, "%s", e.msg);
    cr_assert_eq(cfg_model_hash(&q), h0, "%s changed the model hash", same[i]);
  }
  /* -0 and +0 hash the same */
  cfg_defaults(&q);
  q.bearing.shaft_mass = -0.0;
  cr_assert_eq(cfg_model_hash(&q), h0);
}

Test(config_defaults, quick_yaml)
{
  gs_params p, d;
  gs_error e;
  cr_assert_eq(cfg_load("configs/quick.yaml", NULL, 0, &p, &e), GS_OK, "%s", e.msg);
  cfg_defaults(&d);
  cr_assert_eq(p.envelope.count, 2);
  close_rel(p.envelope.point[0].radial_load, 1000, 0);
  close_rel(p.envelope.point[0].speed, 6000 * PI / 30, 1e-15);
  close_rel(p.envelope.point[1].speed, 10000 * PI / 30, 1e-15);
  cr_assert_eq(p.design.max_evaluations, 12);
  cr_assert_eq(p.model.slices, 6);
  close_rel(p.steady.measure_revolutions, 2, 0);
  close_rel(p.steady.max_revolutions, 20, 0);
  /* same bearing and support as the defaults */
  cr_assert_eq(memcmp(&p.bearing, &d.bearing, sizeof p.bearing), 0);
  cr_assert_eq(memcmp(&p.ges, &d.ges, sizeof p.ges), 0);
  /* coarser slices change the model hash; the envelope and design do not */
  cr_assert_neq(cfg_model_hash(&p), cfg_model_hash(&d));
}

/* The enum keys read from a form table (ges.coupling, ring.flexure,
 * design.objective): every row's name sets the key to that row, an unknown
 * name is refused, and the key's help names every row. */
Test(config, form_table_keys)
{
  static const struct {
    const char *key;
    const char *const names[8];
  } K[] = {{"ges.coupling", {"beam", "radial", "seed"}},
           {"ring.flexure", {"modal", "quasi_static", "rigid"}},
           {"design.objective", {"energy_mean", "worst", "mean", "mean_std", "robust"}}};
  for (size_t k = 0; k < sizeof K / sizeof K[0]; k++) {
    const char *help = cfg_key_help(K[k].key, NULL);
    cr_assert_not_null(help, "%s", K[k].key);
    for (int i = 0; K[k].names[i]; i++) {
      gs_params p;
      cfg_defaults(&p);
      gs_error e;
      char a[96];
      snprintf(a, sizeof a, "%s=%s", K[k].key, K[k].names[i]);
      cr_assert_eq(cfg_set(&p, a, "--set", &e), GS_OK, "%s: %s", a, e.msg);
      double v = -1.0;
      cr_assert_eq(cfg_get(&p, K[k].key, &v, &e), GS_OK, "%s", e.msg);
      cr_assert_eq((int)v, i, "%s: value %g", a, v);
      cr_assert(strstr(help, K[k].names[i]) != NULL, "%s's help '%s' lacks %s", K[k].key, help,
                K[k].names[i]);
    }
    gs_params p;
    cfg_defaults(&p);
    gs_error e;
    char a[96];
    snprintf(a, sizeof a, "%s=no_such_form", K[k].key);
    cr_assert_eq(cfg_set(&p, a, "--set", &e), GS_EINPUT, "%s accepted", a);
  }
}
