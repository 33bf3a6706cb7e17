/*
 * test_cli.c - end-to-end tests of the gesopt binary on bad input.
 *
 * Each case runs the binary (path from $GESOPT, set by `make test`; else
 * ./build/gesopt_test) with posix_spawn, stdout and stderr redirected to files
 * in a private mkdtemp folder, stdin from /dev/null, and checks what a user
 * sees: the exit status (2 = bad usage or input, src/base/err.h), that the
 * message names the place (FILE:LINE:COL, the file, or the option) and the
 * key path, and that nothing at all went to stdout (no partial output).  A
 * crash shows as status 128 + signal and fails every check.
 *
 * Fixtures live in tests/cli/ and are addressed relative to the working
 * folder, the repository root (as `make test` runs).  Line:column values
 * asserted below are those of the offending node in the fixture, counted
 * by hand (see each fixture's comment).
 *
 * The unreadable-file case (chmod 000) runs as nobody when the tests run
 * as root, since root reads such a file anyway (helpers_drop_root).
 */
#include "helpers.h"

#include <criterion/criterion.h>
#include <dirent.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>


#define FIX "tests/cli/"
#define DEFAULT_CFG "configs/default.yaml"

typedef struct cli_run {
  int status;        /* exit status, or 128 + signal number */
  char *out, *err;   /* captured stdout / stderr, NUL-terminated */
  size_t out_len, err_len;
  char dir[64];      /* private folder of the run           */
  int timed_out;     /* killed after the time limit         */
} cli_run;

/* Run gesopt with ARGS (NULL-terminated, without argv[0]); a run still
 * going after LIMIT_S seconds is killed (status 128 + SIGKILL, timed_out),
 * so that a hang fails the test instead of leaving an orphan behind. */
static void cli_exec_limit(cli_run *r, const char *const *args, double limit_s)
{
  memset(r, 0, sizeof *r);
  snprintf(r->dir, sizeof r->dir, "/tmp/gs_cli_XXXXXX");
  cr_assert_not_null(mkdtemp(r->dir));
  pid_t pid = helpers_spawn(r->dir, args);
  r->status = helpers_wait(pid, limit_s, &r->timed_out);
  char outp[96], errp[96];
  snprintf(outp, sizeof outp, "%s/stdout", r->dir);
  snprintf(errp, sizeof errp, "%s/stderr", r->dir);
  r->out = helpers_slurp(outp, &r->out_len);
  cr_assert_not_null(r->out, "cannot read back %s", outp);
  r->err = helpers_slurp(errp, &r->err_len);
  cr_assert_not_null(r->err, "cannot read back %s", errp);
}

static void cli_exec(cli_run *r, const char *const *args)
{
  cli_exec_limit(r, args, 60.0);
}

static void cli_free(cli_run *r)
{
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", r->dir);
  cr_expect_eq(system(cmd), 0);
  free(r->out);
  free(r->err);
}

/* Number of stderr lines that start with PREFIX. */
static int count_lines(const char *text, const char *prefix)
{
  int n = 0;
  size_t pl = strlen(prefix);
  for (const char *s = text; s && *s;) {
    if (strncmp(s, prefix, pl) == 0) n++;
    const char *nl = strchr(s, '\n');
    s = nl ? nl + 1 : NULL;
  }
  return n;
}

/* Exit status 2, nothing on stdout, and every NEEDLE (NULL-terminated) in
 * stderr. */
static void expect_bad(const cli_run *r, const char *const *needles)
{
  cr_expect_eq(r->timed_out, 0, "still running after the time limit (killed)");
  cr_expect_eq(r->status, 2, "exit status %d, expected 2; stderr:\n%s", r->status, r->err);
  cr_expect_eq(r->out_len, 0, "stdout not empty on bad input:\n%.400s", r->out);
  cr_expect_gt(r->err_len, 0, "no message on stderr");
  for (int i = 0; needles[i]; i++)
    cr_expect_not_null(strstr(r->err, needles[i]), "stderr lacks \"%s\":\n%s", needles[i], r->err);
}

/* Run and check in one go. */
static void bad_case(const char *const *args, const char *const *needles)
{
  cli_run r;
  cli_exec(&r, args);
  expect_bad(&r, needles);
  cli_free(&r);
}

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})

/* ---- config file errors ------------------------------------------------ */

Test(cli_config, typo_key_is_located_and_gets_a_suggestion, .timeout = 30)
{
  bad_case(ARGS("config", FIX "typo.yaml"),
           ARGS("gesopt config: " FIX "typo.yaml:4:3: ", "unknown key 'ges.beam_thiknes_mm'",
                "did you mean 'ges.beam_thickness_mm'?"));
}

Test(cli_config, wrong_type_names_key_and_expected_type, .timeout = 30)
{
  bad_case(ARGS("config", FIX "wrong_type.yaml"),
           ARGS(FIX "wrong_type.yaml:3:17: bearing.roller_count: expected an integer",
                "found 'twenty'"));
}

Test(cli_config, out_of_range_value_is_refused, .timeout = 30)
{
  bad_case(ARGS("stiffness", FIX "out_of_range.yaml"),
           ARGS("gesopt stiffness: " FIX "out_of_range.yaml:3:18: bearing.poisson_ratio: expected",
                "found '0.62' (out of range)"));
}

Test(cli_config, nan_is_refused, .timeout = 30)
{
  bad_case(ARGS("config", FIX "nan.yaml"),
           ARGS(FIX "nan.yaml:3:19: lube.viscosity_Pa_s: expected a finite number",
                "not a finite number"));
}

Test(cli_config, infinity_is_refused, .timeout = 30)
{
  bad_case(ARGS("static", FIX "infinite.yaml"),
           ARGS(FIX "infinite.yaml:3:18: operating.radial_load_N: expected a finite number",
                "'.inf' (not a finite number)"));
}

Test(cli_config, negative_length_is_refused, .timeout = 30)
{
  bad_case(ARGS("config", FIX "negative_length.yaml"),
           ARGS(FIX "negative_length.yaml:3:31: bearing.roller_effective_length_mm: expected",
                "found '-7.35' (out of range)"));
}

Test(cli_config, rollers_that_do_not_fit_are_refused, .timeout = 30)
{
  bad_case(ARGS("config", FIX "rollers_do_not_fit.yaml"),
           ARGS(FIX "rollers_do_not_fit.yaml:3:17: ", "bearing.roller_count",
                "bearing.pitch_diameter_mm", "27 rollers of 8 mm do not fit"));
}

Test(cli_config, beams_outside_the_outside_diameter_are_refused, .timeout = 30)
{
  bad_case(ARGS("stiffness", FIX "beams_outside.yaml"),
           ARGS(FIX "beams_outside.yaml:3:24: ", "ges.outside_diameter_mm", "beyond D_o/2 - min_wall"));
}

Test(cli_config, negative_beam_span_is_refused, .timeout = 30)
{
  bad_case(ARGS("stiffness", FIX "negative_span.yaml"),
           ARGS(FIX "negative_span.yaml:3:14: ges.arc_count, ges.transition_angle_deg: beam span",
                "-0.7 deg is not positive"));
}

Test(cli_config, clearance_making_the_raceway_radius_negative_is_refused, .timeout = 30)
{
  bad_case(ARGS("static", FIX "clearance.yaml"),
           ARGS(FIX "clearance.yaml:6:22: ", "bearing.diametral_clearance_um",
                "inner raceway radius", "-0.075 mm is not positive"));
}

Test(cli_config, yaml_syntax_error_is_located, .timeout = 30)
{
  cli_run r;
  cli_exec(&r, ARGS("config", FIX "syntax.yaml"));
  expect_bad(&r, ARGS(FIX "syntax.yaml:", "syntax error"));
  /* the error lies on line 4 or 5 (libyaml reports where it noticed) */
  cr_expect(strstr(r.err, "syntax.yaml:4:") || strstr(r.err, "syntax.yaml:5:"), "%s", r.err);
  cli_free(&r);
}

Test(cli_config, duplicate_key_is_refused_with_both_lines, .timeout = 30)
{
  bad_case(ARGS("config", FIX "duplicate.yaml"),
           ARGS(FIX "duplicate.yaml:5:3: operating.speed_rpm: duplicate key", "line 3"));
}

Test(cli_config, empty_file_is_refused, .timeout = 30)
{
  bad_case(ARGS("config", FIX "empty.yaml"), ARGS(FIX "empty.yaml:1:1: ", "empty config"));
}

Test(cli_config, sequence_instead_of_mapping_is_refused, .timeout = 30)
{
  bad_case(ARGS("stiffness", FIX "sequence.yaml"),
           ARGS(FIX "sequence.yaml:", "expected a mapping of sections"));
}

Test(cli_config, binary_garbage_is_a_located_syntax_error, .timeout = 30)
{
  bad_case(ARGS("config", FIX "garbage.bin"), ARGS(FIX "garbage.bin:1:", "syntax error"));
}

Test(cli_config, several_errors_are_reported_together, .timeout = 30)
{
  cli_run r;
  cli_exec(&r, ARGS("config", FIX "several.yaml"));
  expect_bad(&r, ARGS(FIX "several.yaml:3:3: unknown key 'bearing.roller_cuont'",
                      FIX "several.yaml:4:13: bearing.width_mm:",
                      FIX "several.yaml:6:18: lube.density_kg_m3:",
                      FIX "several.yaml:8:22: ges.beam_thickness_mm:"));
  cr_expect_eq(count_lines(r.err, "gesopt config: " FIX "several.yaml:"), 4, "%s", r.err);
  cli_free(&r);
}

Test(cli_config, file_and_set_errors_are_reported_together, .timeout = 30)
{
  cli_run r;
  cli_exec(&r, ARGS("config", FIX "nan.yaml", "--set", "ges.arc_count=2.5", "--set",
                    "cage.mas_kg=0.03"));
  expect_bad(&r, ARGS(FIX "nan.yaml:3:19: lube.viscosity_Pa_s", "--set ges.arc_count=2.5",
                      "--set cage.mas_kg=0.03", "did you mean 'cage.mass_kg'?"));
  cr_expect_eq(count_lines(r.err, "gesopt config: "), 3, "%s", r.err);
  cli_free(&r);
}

/* ---- FILE operand ------------------------------------------------------ */

Test(cli_files, missing_file, .timeout = 30)
{
  bad_case(ARGS("config", FIX "no_such_file.yaml"),
           ARGS(FIX "no_such_file.yaml: cannot read: No such file or directory"));
}

Test(cli_files, directory_as_file, .timeout = 30)
{
  bad_case(ARGS("stiffness", "tests/cli"), ARGS("tests/cli", "Is a directory"));
}

Test(cli_files, unreadable_file, .timeout = 30)
{
  /* root reads a mode-000 file anyway: run the case as nobody, with a copy
   * of the binary that nobody can execute (the checkout may be private) */
  size_t bin_len = 0;
  char *bin = geteuid() == 0 ? helpers_slurp(helpers_gesopt(), &bin_len) : NULL;
  char dir[] = "/tmp/gs_cli_unread_XXXXXX", path[64], binp[64];
  if (helpers_drop_root()) {
    cr_assert_not_null(bin, "cannot read %s", helpers_gesopt());
    cr_assert_not_null(mkdtemp(dir));
    snprintf(binp, sizeof binp, "%s/gesopt", dir);
    int fd = open(binp, O_WRONLY | O_CREAT | O_EXCL, 0755);
    cr_assert_geq(fd, 0);
    cr_assert_eq(write(fd, bin, bin_len), (ssize_t)bin_len);
    close(fd);
    free(bin);
    cr_assert_eq(setenv("GESOPT", binp, 1), 0);
  } else {
    cr_assert_not_null(mkdtemp(dir));
    binp[0] = '\0';
  }
  snprintf(path, sizeof path, "%s/locked.yaml", dir);
  FILE *f = fopen(path, "w");
  cr_assert_not_null(f);
  fputs("bearing:\n  roller_count: 20\n", f);
  fclose(f);
  cr_assert_eq(chmod(path, 0), 0);
  bad_case(ARGS("config", path), ARGS(path, "cannot read: Permission denied"));
  unlink(path);
  if (binp[0]) unlink(binp);
  rmdir(dir);
}

Test(cli_files, missing_file_operand_for_every_command, .timeout = 30)
{
  static const char *const cmds[] = {"config", "stiffness", "static", "simulate", "optimise"};
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
    char prefix[64];
    snprintf(prefix, sizeof prefix, "gesopt %s: expected one config FILE", cmds[i]);
    bad_case(ARGS(cmds[i]), ARGS(prefix, "usage: gesopt "));
  }
}

Test(cli_files, two_file_operands_are_refused, .timeout = 30)
{
  bad_case(ARGS("config", DEFAULT_CFG, DEFAULT_CFG), ARGS("expected one config FILE"));
}

/* ---- options and commands ---------------------------------------------- */

Test(cli_options, no_command, .timeout = 30)
{
  bad_case(ARGS(NULL), ARGS("usage: gesopt COMMAND"));
}

Test(cli_options, unknown_command, .timeout = 30)
{
  bad_case(ARGS("simulat", DEFAULT_CFG),
           ARGS("gesopt: unknown command 'simulat'; did you mean 'simulate'?", "usage:"));
  bad_case(ARGS("optimze", DEFAULT_CFG), ARGS("did you mean 'optimise'?"));
  /* a word that is no near miss gets no suggestion */
  cli_run r;
  cli_exec(&r, ARGS("frobnicate", DEFAULT_CFG));
  expect_bad(&r, ARGS("gesopt: unknown command 'frobnicate'\n"));
  cli_free(&r);
}

/* --vary values meet the plausible ranges and their unit-slip hint, as
 * --set and the config do: exit 2 before anything runs */
Test(cli_options, sweep_vary_values_in_metres_get_the_hint, .timeout = 30)
{
  bad_case(ARGS("sweep", DEFAULT_CFG, "--vary", "ges.beam_thickness_mm=0.0003,0.0004", "--out",
                "/tmp/gesopt_never_made_sweep"),
           ARGS("--vary ges.beam_thickness_mm=0.0003", "expected 0.05", "a value in metres?"));
  cr_expect_neq(access("/tmp/gesopt_never_made_sweep", F_OK), 0, "the run folder was made");
}

Test(cli_options, unknown_option_for_every_command, .timeout = 30)
{
  static const char *const cmds[] = {"config", "stiffness", "static", "simulate", "optimise"};
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
    char prefix[96];
    snprintf(prefix, sizeof prefix, "gesopt %s: unknown or incomplete option '--frobnicate'",
             cmds[i]);
    bad_case(ARGS(cmds[i], DEFAULT_CFG, "--frobnicate"), ARGS(prefix));
  }
}

Test(cli_options, option_without_its_value, .timeout = 30)
{
  bad_case(ARGS("static", DEFAULT_CFG, "--fr"), ARGS("'--fr'"));
  bad_case(ARGS("simulate", DEFAULT_CFG, "--out"), ARGS("'--out'"));
  bad_case(ARGS("config", DEFAULT_CFG, "--set"), ARGS("'--set'"));
}

Test(cli_options, set_unknown_key_suggests, .timeout = 30)
{
  bad_case(ARGS("config", DEFAULT_CFG, "--set", "ges.arc_cout=24"),
           ARGS("--set ges.arc_cout=24", "unknown key 'ges.arc_cout'",
                "did you mean 'ges.arc_count'?"));
}

Test(cli_options, set_bad_value, .timeout = 30)
{
  bad_case(ARGS("stiffness", DEFAULT_CFG, "--set", "ges.beam_thickness_mm=thin"),
           ARGS("--set ges.beam_thickness_mm=thin", "ges.beam_thickness_mm: expected a finite number",
                "found 'thin'"));
  bad_case(ARGS("config", DEFAULT_CFG, "--set", "ges.groove_gap_mm=-1.2"),
           ARGS("ges.groove_gap_mm: expected", "out of range"));
  bad_case(ARGS("config", DEFAULT_CFG, "--set", "ges.groove_gap_mm=nan"),
           ARGS("ges.groove_gap_mm: expected"));
}

Test(cli_options, set_without_equals, .timeout = 30)
{
  bad_case(ARGS("config", DEFAULT_CFG, "--set", "ges.arc_count"),
           ARGS("--set ges.arc_count", "expected KEY=VALUE"));
  bad_case(ARGS("config", DEFAULT_CFG, "--set", "=24"), ARGS("--set =24", "expected KEY=VALUE"));
}

Test(cli_options, set_making_geometry_inconsistent, .timeout = 30)
{
  bad_case(ARGS("stiffness", DEFAULT_CFG, "--set", "ges.transition_angle_deg=15.5"),
           ARGS("ges.arc_count, ges.transition_angle_deg: beam span", "is not positive"));
}

Test(cli_options, steady_cap_too_short_for_the_window_is_caught_by_the_config, .timeout = 30)
{
  /* sim_run needs max_revolutions >= measure_revolutions + 1 (the cap
   * includes the measurement window and a settling revolution); the
   * config check must refuse what the simulation will refuse, with the
   * key paths, so that `config` and `optimise` see it before any run */
  bad_case(ARGS("config", DEFAULT_CFG, "--set", "steady.measure_revolutions=0.5", "--set",
                "steady.max_revolutions=1.2"),
           ARGS("steady.measure_revolutions", "steady.max_revolutions"));
}

/* --fr and --speed of `static` and `simulate`: negative, zero, NaN,
 * infinite, text and trailing garbage all name the option. */
static void bad_number(const char *cmd, const char *opt, const char *val)
{
  char want[128];
  /* --fr 0 is a load (none), as radial_load_N: 0 in the file; --speed 0 is not */
  snprintf(want, sizeof want, "gesopt %s: %s: expected %s, found '%s'", cmd, opt,
           strcmp(opt, "--fr") == 0 ? "a number >= 0" : "a positive number", val);
  bad_case(ARGS(cmd, DEFAULT_CFG, opt, val), ARGS(want));
}

Test(cli_options, bad_fr_and_speed, .timeout = 60)
{
  static const char *const vals[] = {"-850", "0", "nan", "inf", "-inf", "heavy", "1000N", ""};
  static const char *const cmds[] = {"static", "simulate"};
  static const char *const opts[] = {"--fr", "--speed"};
  for (size_t c = 0; c < 2; c++)
    for (size_t o = 0; o < 2; o++)
      for (size_t v = 0; v < sizeof vals / sizeof vals[0]; v++)
        if (!(o == 0 && strcmp(vals[v], "0") == 0)) bad_number(cmds[c], opts[o], vals[v]);
}

/* --fr / --speed finite and positive, but beyond operating.speed_rpm /
 * radial_load_N's ranges: bad input (2), like the same value in the config,
 * and nothing on stdout. */
Test(cli_options, simulate_speed_or_load_above_the_config_range, .timeout = 30)
{
  bad_case(ARGS("simulate", DEFAULT_CFG, "--speed", "3e6"), ARGS("operating.speed_rpm"));
  bad_case(ARGS("simulate", DEFAULT_CFG, "--fr", "2.5e7"), ARGS("operating.radial_load_N"));
}

Test(cli_options, static_speed_or_load_above_the_config_range, .timeout = 30)
{
  bad_case(ARGS("static", DEFAULT_CFG, "--speed", "3e6"), ARGS("operating.speed_rpm"));
  bad_case(ARGS("static", DEFAULT_CFG, "--fr", "2.5e7"), ARGS("operating.radial_load_N"));
}

Test(cli_options, bad_support, .timeout = 30)
{
  bad_case(ARGS("static", DEFAULT_CFG, "--support", "elastic"),
           ARGS("gesopt static: --support: expected", "found 'elastic'"));
  bad_case(ARGS("simulate", DEFAULT_CFG, "--support", "RIGID"),
           ARGS("gesopt simulate: --support: expected", "found 'RIGID'"));
  /* `both` belongs to simulate only */
  bad_case(ARGS("static", DEFAULT_CFG, "--support", "both"), ARGS("--support", "found 'both'"));
}

Test(cli_options, bad_jobs, .timeout = 30)
{
  bad_case(ARGS("optimise", DEFAULT_CFG, "--jobs", "0"), ARGS("--jobs", "'0'"));
  bad_case(ARGS("optimise", DEFAULT_CFG, "--jobs", "two"), ARGS("--jobs", "'two'"));
}

Test(cli_options, help_is_success_on_stdout, .timeout = 30)
{
  cli_run r;
  cli_exec(&r, ARGS("--help"));
  cr_expect_eq(r.status, 0);
  cr_expect_not_null(strstr(r.out, "usage: gesopt COMMAND"));
  cr_expect_eq(r.err_len, 0);
  cli_free(&r);
}

/* ---- JSON on success --------------------------------------------------- */

static json_t *parse_stdout(const cli_run *r)
{
  json_error_t je;
  json_t *j = json_loadb(r->out, r->out_len, 0, &je);
  cr_assert_not_null(j, "stdout is not JSON: %s at line %d:\n%.300s", je.text, je.line, r->out);
  return j;
}

static double num_at(json_t *o, const char *sec, const char *key)
{
  json_t *s = sec ? json_object_get(o, sec) : o;
  cr_assert_not_null(s, "no section %s", sec);
  json_t *v = json_object_get(s, key);
  cr_assert(json_is_number(v), "%s.%s is not a number", sec ? sec : "", key);
  return json_number_value(v);
}

Test(cli_json, config_json_is_valid_and_applies_set, .timeout = 30)
{
  cli_run r;
  cli_exec(&r, ARGS("config", DEFAULT_CFG, "--set", "ges.beam_thickness_mm=0.437", "--json"));
  cr_assert_eq(r.status, 0, "stderr:\n%s", r.err);
  cr_expect_eq(r.err_len, 0, "stderr on success:\n%s", r.err);
  json_t *j = parse_stdout(&r);
  cr_expect_eq(num_at(j, "bearing", "roller_count"), 20.0);
  cr_expect_eq(num_at(j, "ges", "arc_count"), 24.0);
  cr_expect_float_eq(num_at(j, "ges", "beam_thickness_mm"), 0.437, 1e-12);
  cr_expect_float_eq(num_at(j, "bearing", "pitch_diameter_mm"), 65.0, 1e-12);
  json_decref(j);
  cli_free(&r);
}

Test(cli_json, stiffness_json_is_valid_and_consistent, .timeout = 30)
{
  cli_run r;
  cli_exec(&r, ARGS("stiffness", DEFAULT_CFG, "--json"));
  cr_assert_eq(r.status, 0, "stderr:\n%s", r.err);
  cr_expect_eq(r.err_len, 0, "stderr on success:\n%s", r.err);
  json_t *j = parse_stdout(&r);
  double k = num_at(j, NULL, "k_radial_N_per_m");
  double ks = num_at(j, NULL, "k_radial_summed_N_per_m");
  cr_expect_gt(k, 0.0);
  /* (n/2)(k_x + k_y) against trace(K)/2 of the summed beam matrices */
  cr_expect_lt(fabs(k - ks), 1e-9 * k, "closed %.10g summed %.10g", k, ks);

  /* thin-ring inextensional modes: f_k = sqrt(EI/(rho A R^4)) k(k^2-1) /
   * sqrt(k^2+1) / (2 pi), I/A = h^2/12, with R_m, h from the same output
   * and E, rho of bearing (MODEL.md section 8) */
  json_t *fr = json_object_get(j, "ring_free_modes_Hz");
  cr_assert(json_is_array(fr));
  json_t *ring = json_object_get(j, "ring");
  cr_assert_not_null(ring);
  int K = (int)num_at(ring, NULL, "modes");
  cr_assert_eq(json_array_size(fr), (size_t)(K - 1));
  double Rm = num_at(ring, NULL, "mean_radius_mm") * 1e-3;
  double h = num_at(ring, NULL, "thickness_mm") * 1e-3;
  const double E = 206e9, rho = 7850.0;
  double base = sqrt(E * h * h / 12.0 / (rho * Rm * Rm * Rm * Rm)) / (2.0 * M_PI);
  for (int kk = 2; kk <= K; kk++) {
    double f = json_number_value(json_array_get(fr, (size_t)(kk - 2)));
    double fk = base * kk * (kk * kk - 1) / sqrt((double)(kk * kk + 1));
    cr_expect_lt(fabs(f - fk), 1e-6 * fk, "k = %d: %.10g Hz, closed form %.10g Hz", kk, f, fk);
  }
  json_decref(j);
  cli_free(&r);
}

/* ---- no output written on bad input ------------------------------------ */

static int entries(const char *dir)
{
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
  closedir(d);
  return n;
}

Test(cli_out, simulate_bad_config_leaves_out_dir_untouched, .timeout = 60)
{
  char base[] = "/tmp/gs_cli_out_XXXXXX", fresh[64], existing[64];
  cr_assert_not_null(mkdtemp(base));
  snprintf(fresh, sizeof fresh, "%s/new", base);
  snprintf(existing, sizeof existing, "%s/old", base);
  cr_assert_eq(mkdir(existing, 0755), 0);

  bad_case(ARGS("simulate", FIX "several.yaml", "--out", fresh), ARGS(FIX "several.yaml:3:3:"));
  cr_expect_eq(access(fresh, F_OK), -1, "--out %s created for a bad config", fresh);
  bad_case(ARGS("simulate", FIX "negative_span.yaml", "--support", "both", "--out", fresh),
           ARGS("beam span"));
  cr_expect_eq(access(fresh, F_OK), -1, "--out %s created for a bad config (both)", fresh);
  bad_case(ARGS("simulate", DEFAULT_CFG, "--set", "ges.arc_count=many", "--out", existing),
           ARGS("ges.arc_count"));
  bad_case(ARGS("simulate", DEFAULT_CFG, "--speed", "3e6", "--support", "both", "--out", existing),
           ARGS("operating.speed_rpm"));
  cr_expect_eq(entries(existing), 0, "files created in --out for a bad config");
  bad_case(ARGS("optimise", FIX "typo.yaml", "--out", fresh), ARGS(FIX "typo.yaml:4:3:"));
  cr_expect_eq(access(fresh, F_OK), -1, "optimise --out %s created for a bad config", fresh);

  rmdir(existing);
  rmdir(base);
}

Test(cli_out, simulate_unwritable_out_fails_before_simulating, .timeout = 30)
{
  /* --out under a regular file cannot work: the command must say so at
   * once, not after a full run */
  char base[] = "/tmp/gs_cli_out_XXXXXX", file[64], out[80];
  cr_assert_not_null(mkdtemp(base));
  snprintf(file, sizeof file, "%s/plain", base);
  FILE *f = fopen(file, "w");
  cr_assert_not_null(f);
  fputs("not a folder\n", f);
  fclose(f);
  snprintf(out, sizeof out, "%s/run", file);
  cli_run r;
  /* a tolerance no run meets and a long cap: simulating first would take
   * many minutes, far beyond the 10 s limit */
  cli_exec_limit(&r,
                 ARGS("simulate", DEFAULT_CFG, "--support", "rigid", "--set",
                      "steady.tolerance=1e-9", "--set", "steady.max_revolutions=5000", "--out",
                      out),
                 10.0);
  cr_expect_eq(r.timed_out, 0, "simulate --out %s ran the simulation instead of failing at once",
               out);
  cr_expect(r.status == 1 || r.status == 2, "exit status %d", r.status);
  cr_expect_eq(r.out_len, 0, "stdout not empty:\n%.300s", r.out);
  cr_expect_not_null(strstr(r.err, file), "message does not name the path:\n%s", r.err);
  cli_free(&r);
  unlink(file);
  rmdir(base);
}

/* optimise ends with a dynamic run of the chosen design at the operating
 * point on both supports (ges/, rigid/ beside best.json, for the design
 * report).  The simulation is deterministic, so it must reproduce the
 * levels (to the 10 digits summary.json prints) the optimisation stored for that design at the same envelope
 * point (1000 N, 10000 rpm is both the operating point and envelope point
 * 2 of quick.yaml); coarse settings and one design keep it short. */
Test(cli_optimise, design_run_reproduces_the_stored_levels, .timeout = 450)
{
  char base[] = "/tmp/gs_cli_opt_XXXXXX", out[80], path[128];
  cr_assert_not_null(mkdtemp(base));
  snprintf(out, sizeof out, "%s/run", base);
  cli_run r;
  cli_exec_limit(&r,
                 ARGS("optimise", "configs/quick.yaml", "--out", out, "--jobs", "2", "--set",
                      "design.max_evaluations=1", "--set", "model.slices=4", "--set",
                      /* staged: two screening designs, one confirmed, every stage at the
                       * config's fidelity */
                      "design.screen_designs=2", "--set", "design.search_designs=0", "--set",
                      "design.confirm_count=1", "--set", "design.screen_slices=0", "--set",
                      "design.screen_measure_revolutions=0", "--set",
                      "design.screen_max_revolutions=0", "--set",
                      "design.confirm_measure_revolutions=0", "--set",
                      "solver.rtol=1e-4", "--set", "steady.measure_revolutions=1", "--set",
                      "steady.max_revolutions=12", "--set", "steady.sample_rate_Hz=25600",
                      /* the model-form spreads are tested elsewhere
                       * (optim_cli/form_spread_over_the_envelope, rel26): here they
                       * would only triple the run (the sanitizer build's limit) */
                      "--set", "design.form_spread=false"),
                 400.0); /* the default fe form: two FE builds, ~20 s each under ASan */
  cr_assert_eq(r.status, 0, "exit %d:\n%s", r.status, r.err);
  cr_expect_not_null(strstr(r.out, "design run at one operating point (F_r = "), "%s", r.out);
  json_error_t je;
  snprintf(path, sizeof path, "%s/best.json", out);
  json_t *best = json_load_file(path, 0, &je);
  cr_assert_not_null(best, "%s", je.text);
  const json_t *pt = json_array_get(json_object_get(best, "points"), 1);
  cr_assert_float_eq(json_number_value(json_object_get(pt, "speed_rpm")), 10000.0, 1e-9);
  const char *sub[2] = {"ges", "rigid"}, *key[2] = {"level_dB", "rigid_level_dB"};
  for (int i = 0; i < 2; i++) {
    snprintf(path, sizeof path, "%s/%s/summary.json", out, sub[i]);
    json_t *s = json_load_file(path, 0, &je);
    cr_assert_not_null(s, "%s: %s", path, je.text);
    const double stored = json_number_value(json_object_get(pt, key[i]));
    const double again = json_number_value(json_object_get(s, "acceleration_level_dB"));
    cr_expect(json_is_true(json_object_get(s, "steady")), "%s not steady", sub[i]);
    /* summary.json prints 10 significant digits, best.json 17 */
    cr_expect_lt(fabs(again - stored), 1e-8 * fabs(stored), "%s: design run %.12g dB, stored %.12g dB",
                 sub[i], again, stored);
    cr_expect_gt(json_array_size(json_object_get(s, "slice_loads_N")), 0);
    json_decref(s);
  }
  json_decref(best);
  cli_free(&r);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", base);
  cr_expect_eq(system(cmd), 0);
}
