/*
 * help.c - the help table of help.h and its three printers (terminal help,
 * overview, man page).
 */
#include "cli/help.h"
#include "base/util.h"
#include "base/version.h"
#include "physics/ges.h"
#include "physics/ring.h"

#include <stdio.h>
#include <string.h>


#define OPT_SET {"--set", "KEY=VALUE", "set any config key in its own unit (the unit is in the key's name: " \
                 "ges.beam_thickness_mm=0.45); validated like the file; repeatable", "none"}
#define OPT_JSON {"--json", NULL, "print the command's results as JSON on stdout (messages stay on stderr)", \
                  "human-readable text"}
#define OPT_HELP {"--help", NULL, "print this help and exit 0", ""}
#define OPT_QUIET {"--quiet", NULL, "no progress lines on stderr (warnings and errors still print)", \
                   "progress lines: rewritten in place on a terminal, one every 5 s otherwise"}
#define OPT_FR {"--fr", "NEWTON", "radial load F_r on the inner ring, N (operating.radial_load_N)", \
                "the config's operating.radial_load_N (1000 N in configs/default.yaml)"}
#define OPT_SPEED {"--speed", "RPM", "inner ring speed, r/min (operating.speed_rpm)", \
                   "the config's operating.speed_rpm (10000 r/min in configs/default.yaml)"}
#define OPT_JOBS(def) {"--jobs", "N", "simulations run in parallel (OpenMP threads, one SUNDIALS " \
                       "context each); a warning when N exceeds the cores", def}
#define OPT_OUT(def) {"--out", "DIR", "run folder the results are written to (created with its parents); " \
                      "every path written is printed", def}

static const cli_help_command commands[] = {
  {"config", "FILE [--set KEY=VALUE ...] [--json] [--quiet]",
   "print the resolved config (defaults filled) as JSON",
   "Loads FILE over the built-in defaults, applies every --set and checks the result (ranges, "
   "plausible ranges, physical consistency). Prints the resolved config in the config's own units "
   "as JSON (always JSON; --json is accepted for uniformity).",
   {OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"stiffness", "FILE [--set KEY=VALUE ...] [--json] [--quiet] [--ross FILE.toml] [--fe] "
                "[--fe-levels 1|2]",
   "GES beam and support stiffness, beam stress, constraints, ring modes, rotor critical speeds",
   "One GES beam (radius, span, elastic centre, flexibilities, chord and bisector stiffness), the "
   "support of n beams (closed form and summed matrices), deflection and beam stress (rigid-ring, "
   "flexible-ring, checked and design stress, docs/model.md section 14) at the operating load and "
   "at the largest envelope load, each design constraint with pass or FAIL, and the outer ring's "
   "free and beam-supported flexural frequencies against f_vc, and every resonance within "
   "+-10 percent of k f_vc (k = 1..6) at every envelope point: the ring's modes on the beams under each "
   "GES coupling (flagged where the quasi-static form cannot show them) and the rigid support's "
   "inner ring on its rollers (JSON: harmonic_coincidences). With a rotor section: the "
   "stiffness chain (bearing contact stiffness in series with the GES) and the rotor's forward and "
   "backward critical speeds with their separation margins at the operating point and at every "
   "envelope point (docs/model.md section 15). With --fe: the finite-element reference of the "
   "outer ring and the GES with its slots and posts (plane stress; docs/model.md section 16) "
   "beside the beam, radial and seed couplings: radial stiffness, one beam with its posts, the "
   "lowest mode of each wave number, the raceway under the rollers and its change as the rollers "
   "pass the beams, the stresses in beams and posts, the mesh and its convergence, and the FE "
   "condensed onto the raceway harmonics against itself. Exit 0 also for an infeasible design "
   "(FAIL is a result); a load at which the static equilibrium does not converge (operating or "
   "envelope) is bad input, exit 2, with the lowest load that solves; --fe on a design whose "
   "slot leaves no post exits 2.",
   {{"--ross", "FILE.toml", "write the GES bearing (bearing in series with the GES) as one ROSS "
     "BearingElement over 0 to 1.25 x the highest forward critical speed (rad/s, the envelope "
     "speeds among them), its n the shaft node rotor.ges_node (refused, exit 2, until it is set); "
     "load it with ross.BearingElement.load(FILE.toml). "
     "Written atomically, a new or an existing plain file only: the config being read, a folder, a "
     "device or a FIFO, a missing or read-only folder are refused (exit 2) before anything is "
     "computed",
     "none written"},
    {"--fe", NULL, "add the finite-element reference (JSON: the object fe)", "off"},
    {"--fe-levels", "1|2", "mesh levels of --fe: 1 the product's mesh (about 2 s), 2 also the "
     "convergence check on the mesh with every division doubled (about 10 s more)", "2"},
    OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"static", "FILE [--fr NEWTON] [--speed RPM] [--support rigid|ges] [--set KEY=VALUE ...] [--json] "
             "[--quiet]",
   "quasi-static equilibrium of the bearing at one operating point",
   "Ring displacements, roller loads by azimuth, q_max, loaded rollers, p_max, film thickness, ring "
   "flexure, GES deflection and beam stress (beam_stress_flexible_ring), kinematic cage speed and "
   "f_vc. Exit 1 when the equilibrium does not converge.",
   {OPT_FR, OPT_SPEED,
    {"--support", "rigid|ges", "the outer ring on a rigid housing or on the groove elastic support",
     "the config's model.support (ges)"},
    OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"simulate", "FILE [--fr NEWTON] [--speed RPM] [--support rigid|ges|both] [--out DIR] "
               "[--convergence] [--set KEY=VALUE ...] [--json] [--quiet]",
   "dynamic simulation to steady state: level, spectrum, cage slip",
   "One CVODE run from the quasi-static equilibrium to steady state: inner ring acceleration level "
   "(dB re 9.81e-3 m/s^2), a_rms, the transmitted force level (the force the support passes to "
   "the housing over the outer ring's mass, F/m_o: no accelerometer reading; JSON "
   "housing_acceleration_level_dB), cage speed and slip, f_vc, spectrum peaks at k f_vc, "
   "loads, solver counters. With a sensor: section (an SDOF housing: sensor.mass_kg, "
   "sensor.stiffness_N_per_m, sensor.damping_ratio; or a measured accelerance: sensor.frf_csv, "
   "a CSV frequency_Hz,magnitude_m_s2_per_N,phase_deg) also the sensor level, what an "
   "accelerometer on the housing reads (the transmitted force through the housing's "
   "accelerance, the level's band and reference; JSON sensor_level_dB; docs/model.md section "
   "18). `both` runs both supports and states the GES against the rigid support "
   "in the words of every output (quieter / louder than the rigid support by X dB, or "
   "indistinguishable within the scatter of a difference at the run's window; difference_dB = "
   "L_GES - L_rigid), with a caution (JSON verdict.caution, null at the defaults) when the "
   "settings are coarser than the converged defaults (16 slices, an 8-revolution window). With "
   "--out: DIR/ges and/or "
   "DIR/rigid (timeseries.csv, spectrum.csv, rollers.csv, cage_orbit.csv, summary.json), "
   "DIR/config.json and DIR/report.html. Exit 1 when a run fails or is not steady.",
   {OPT_FR, OPT_SPEED,
    {"--support", "rigid|ges|both", "which support(s) to simulate", "the config's model.support (ges)"},
    OPT_OUT("no files written"),
    {"--convergence", NULL, "run the point again with tighter solver, window and slice settings and "
                            "report how far the level moves (dB)", "off"},
    OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"optimise", "FILE [--out DIR] [--resume] [--jobs N] [--set KEY=VALUE ...] [--quiet]",
   "optimise n, H, H', alpha over the duty envelope",
   "The NLopt outer loop over the design variables within the design.* bounds, minimising "
   "design.objective of the level over the envelope under the stress, deflection, stiffness and fit "
   "constraints; every simulation goes through DIR/store.sqlite. Ends with a design run of the "
   "chosen design at the operating point on both supports (DIR/ges, DIR/rigid). Writes best.json, "
   "best.yaml, history.csv, log.txt, config.json and report.html in DIR (best.json: the verdict "
   "with its caution, the model-form spread over the envelope with each form at each envelope "
   "point and its constraints, the candidates and their ties). With design.scenarios (named "
   "sets of config-key overrides) every design is judged under each scenario and "
   "design.scenario_aggregate (worst | mean) makes its objective, at K times the simulations; "
   "best.json scenarios says the verdict under each (\"quieter in k of K scenarios\"). Under "
   "mpirun the ranks share the simulations (not with design.scenarios).",
   {OPT_OUT("runs/<config file name without .yaml>"),
    {"--resume", NULL, "continue an interrupted run in DIR (SIGKILL included) without re-simulating "
                       "anything stored", "a new run: a DIR that already holds a store is refused (nothing is "
                       "overwritten); resume it or name another --out"},
    OPT_JOBS("1"), OPT_SET, OPT_QUIET, OPT_HELP}},
  {"sweep", "FILE --vary KEY=V1,V2,..|FROM:TO:STEP [--vary ...] [--support rigid|ges|both] "
            "[--out DIR] [--jobs N] [--set KEY=VALUE ...] [--json] [--quiet]",
   "one-factor and grid studies of any config key",
   "Every grid point (the cartesian product of the --vary lists, the last fastest) simulated on the "
   "chosen supports through DIR's store (each distinct rigid-support configuration once); every "
   "value must lie in its key's plausible range. Prints the table of levels, D = L_GES - L_rigid, "
   "the verdict and each design's constraints. Writes DIR/config.json, sweep.csv, sweep.json, "
   "report.html.",
   {{"--vary", "KEY=LIST", "a key and its values, in the key's unit: a comma list or FROM:TO:STEP; "
                           "repeat for a grid (at most 4 keys); a key no simulation reads "
                           "(design.*, envelope.*, rotor.*) and a value given twice are refused",
     "required"},
    {"--support", "rigid|ges|both", "which support(s) to simulate at each point", "both"},
    OPT_OUT("sweep"), OPT_JOBS("1"), OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"envelope", "FILE [--loads LIST] [--speeds LIST] [--out DIR] [--jobs N] [--set KEY=VALUE ...] "
               "[--json] [--quiet]",
   "level over a load x speed grid on both supports",
   "The config's design over --loads x --speeds on the rigid support and on the GES, and the "
   "difference L_GES - L_rigid (dB; negative: the GES is quieter). Writes DIR/config.json, envelope.csv, report.html (heat maps).",
   {{"--loads", "LIST", "radial loads, N: a comma list or FROM:TO:STEP (each value once)",
     "the distinct loads of the config's envelope"},
    {"--speeds", "LIST", "inner ring speeds, r/min: a comma list or FROM:TO:STEP",
     "the distinct speeds of the config's envelope"},
    OPT_OUT("envelope"), OPT_JOBS("1"), OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"robust", "FILE [--samples N] [--seed S] [--dist normal|uniform] [--method morris|fd|none] "
             "[--trajectories R] [--out DIR] [--jobs N] [--set KEY=VALUE ...] [--json] [--quiet]",
   "tolerance Monte Carlo and sensitivity ranking",
   "Manufacturing tolerances design.tol_H_mm, tol_Hp_mm, tol_alpha_deg on the config's design "
   "(Latin hypercube), each sample over the envelope, and the sensitivity ranking of n, H, H', "
   "alpha. Writes DIR/config.json, robust.csv, robust_stats.csv, sensitivity.csv, report.html.",
   {{"--samples", "N", "tolerance samples, 1..4096", "design.robust_samples (8)"},
    {"--seed", "S", "seed of the Latin hypercube and the Morris trajectories", "design.seed (1)"},
    {"--dist", "normal|uniform", "tolerance = 1 sigma of a normal, or the half-range of a uniform "
                                 "distribution", "normal"},
    {"--method", "morris|fd|none", "sensitivity: Morris elementary effects over the design box, "
                                   "central differences at the design, or none", "morris"},
    {"--trajectories", "R", "Morris trajectories (R x 5 designs)", "4"},
    OPT_OUT("robust"), OPT_JOBS("1"), OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"forms", "FILE [--fr NEWTON] [--speed RPM] [--out DIR] [--jobs N] [--set KEY=VALUE ...] [--json] "
            "[--quiet]",
   "the design's level under the {nforms} model forms and on the rigid support",
   "The model-form spread of the config's design at the operating point: its level (dB re 9.81e-3 "
   "m/s^2) under {forms} and on the "
   "rigid support, each form's verdict against the rigid support, their count in one sentence and "
   "any form under which a constraint fails (the stress constraint's rule: dynamic factor x "
   "checked static beam stress against ges.allowable_stress / design.safety_factor); with "
   "design.damping_break_even "
   "(default) each form's difference at design.damping_low and design.damping_high "
   "(ges.damping_ratio = ring.damping_ratio) and the break-even damping ratio where it crosses "
   "zero (DIR/damping). Writes DIR/forms.json (each form's constraints as best.json states "
   "them) and DIR/report.html, "
   "and keeps the simulations in DIR's store (a second run re-simulates nothing).",
   {OPT_FR, OPT_SPEED, OPT_OUT("forms"), OPT_JOBS("1"), OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"calibrate", "FILE --data MEASURED.csv --fit KEY=LO:HI [--fit ...] [--forms config|all] "
                "[--samples N] [--seed S] [--out DIR] [--jobs N] [--set KEY=VALUE ...] [--json] [--quiet]",
   "fit uncertain parameters to measured levels: estimates, 95 % intervals, residuals, model form",
   "Weighted least squares of the simulated against the measured levels, r_i = (L_sim,i - "
   "L_meas,i) / sigma_i with sigma_i^2 = sd_i^2 + the simulated level's scatter "
   "(design.level_scatter_dB at the window). The chaotic level is fitted through a quadratic "
   "response surface per row over a Latin hypercube of the --fit box, refined around the first "
   "estimate, minimised by NLopt; 95 % intervals from the linearised covariance sigma_hat^2 "
   "(J^T J)^-1 with the t quantile, the correlation, and for a parameter whose interval reaches "
   "a bound or whose direction is flat the words 'not identified from these data' with the "
   "profile of the objective (docs/model.md section 18). MEASURED.csv: a header row; columns "
   "support (ges|rigid), radial_load_N, speed_rpm, level_dB; optional sd_dB (default 0.5 dB) "
   "and quantity (inner_ring, the default; transmitted_force: the force passed to the housing "
   "over the outer ring's mass, which is not an accelerometer reading; or sensor: the "
   "accelerometer on the housing, sensor_level_dB, which needs the config's sensor: section); "
   "any other column whose "
   "header is a config key sets that key for its row; lines starting with # are comments. A bad "
   "file is refused with FILE:LINE:COL and the column (exit 2, nothing created). Every "
   "simulation goes through DIR's evaluation stores (a second run re-simulates nothing; an "
   "interrupted one resumes); under mpirun the ranks share the simulations (the same "
   "calibration.json as one process). Writes DIR/calibration.json (parameters, rows "
   "with measured, simulated and residual levels, RSS, dof, sigma, AIC; with --forms all every "
   "form and the preferred one) and DIR/calibrated.yaml (the config with the estimates and the "
   "chosen form, for gesopt optimise) and report.html (measured against simulated, residuals, "
   "parameters, forms).",
   {{"--data", "MEASURED.csv", "the measured levels (above)", "required"},
    {"--fit", "KEY=LO:HI", "a numeric model key to fit within LO..HI, its config unit "
     "(ges.damping_ratio=0.005:0.3); a box spanning a decade or more is sampled in ln(value); "
     "repeatable, up to 4", "required"},
    {"--forms", "config|all", "fit the config's own model form, or each of the eight forms: "
     "RSS, sigma, AIC per form and the form the data prefer (within 2 AIC units: not told apart)",
     "config"},
    {"--samples", "N", "Latin hypercube points per stage (two stages, a third when the minimum sits on a face of "
     "the refined box)", "2 q + 1, q = 1 + p + "
     "p (p + 1) / 2 the surface's coefficients for p parameters (7 for one)"},
    {"--seed", "S", "seed of the hypercubes", "35"},
    OPT_OUT("calibration"), OPT_JOBS("1"), OPT_SET, OPT_JSON, OPT_QUIET, OPT_HELP}},
  {"report", "DIR",
   "self-contained HTML design report of a run folder",
   "Writes DIR/report.html (and DIR/figures/) from the files in DIR: it opens with the summary "
   "(design, operating point or envelope, the verdict against the rigid support, the constraints, "
   "what was not explored), then design, optimisation, studies, simulation, slice loads and "
   "reproducibility. Exit 2 when DIR does not exist or holds no run files.",
   {OPT_HELP}},
};

#define NCOMMANDS ((int)(sizeof commands / sizeof commands[0]))

const cli_help_command *cli_help_commands(int *count)
{
  if (count) *count = NCOMMANDS;
  return commands;
}

const cli_help_command *cli_help_find(const char *name)
{
  for (int i = 0; name && i < NCOMMANDS; i++)
    if (strcmp(commands[i].name, name) == 0) return &commands[i];
  return NULL;
}


void cli_help_version(FILE *f)
{
  fprintf(f, "gesopt %s (commit %s)\n", gs_version(), gs_commit());
}

/* The model forms in help texts, from the form tables (ring.c, ges.c):
 * "{forms}" becomes "ring.flexure modal | quasi_static x ges.coupling beam |
 * radial | seed", "{nforms}" their count in words.  Returns s expanded into
 * b (size n). */
static const char *forms_text(const char *s, char *b, size_t n)
{
  size_t j = 0;
  b[0] = '\0';
  while (*s && j + 1 < n) {
    if (!strncmp(s, "{nforms}", 8)) {
      char w[16];
      j += (size_t)snprintf(b + j, n - j, "%s", gs_count_words(GES_FORM_COUNT, w, sizeof w));
      s += 8;
    } else if (!strncmp(s, "{forms}", 7)) {
      j += (size_t)snprintf(b + j, n - j, "ring.flexure");
      for (int i = 0; i < RING_SPREAD_FLEXURES && j < n; i++)
        j += (size_t)snprintf(b + j, n - j, "%s%s", i ? " | " : " ", ring_flexures[i].name);
      j += j < n ? (size_t)snprintf(b + j, n - j, " x ges.coupling") : 0;
      for (int i = 0; i < GES_COUPLING_COUNT && j < n; i++)
        j += (size_t)snprintf(b + j, n - j, "%s%s", i ? " | " : " ", ges_couplings[i].name);
      s += 7;
    } else {
      b[j++] = *s++;
      b[j] = '\0';
    }
  }
  return b;
}

static const char exit_text[] =
    "exit status: 0 success, 1 a run that failed (not steady, solver failure, interrupted), "
    "2 bad usage or bad input";

void cli_help_overview(FILE *f)
{
  fprintf(f, "usage: gesopt COMMAND FILE [options]\n       gesopt help [COMMAND]\n"
             "       gesopt --version\n\ncommands:\n");
  char b[256];
  for (int i = 0; i < NCOMMANDS; i++)
    fprintf(f, "  %-10s %s\n", commands[i].name, forms_text(commands[i].summary, b, sizeof b));
  fprintf(f, "\n`gesopt help COMMAND` (or `gesopt COMMAND --help`) for the options of one command;\n"
             "`man gesopt` once installed.\n%s\n", exit_text);
}

/* Print text wrapped at width, each line after the first indented. */
static void wrap(FILE *f, const char *text, int indent, int width)
{
  int col = indent;
  const char *s = text;
  while (*s) {
    const char *e = s;
    while (*e && *e != ' ') e++;
    int len = (int)(e - s);
    if (col > indent && col + 1 + len > width) {
      fprintf(f, "\n%*s", indent, "");
      col = indent;
    } else if (col > indent) {
      fputc(' ', f);
      col++;
    }
    fwrite(s, 1, (size_t)len, f);
    col += len;
    s = *e ? e + 1 : e;
  }
  fputc('\n', f);
}

int cli_help_command_print(FILE *f, const char *name)
{
  const cli_help_command *c = cli_help_find(name);
  if (!c) {
    fprintf(stderr, "gesopt help: unknown command '%s' (gesopt help lists them)\n", name ? name : "");
    return 2;
  }
  fprintf(f, "usage: gesopt %s %s\n\n", c->name, c->synopsis);
  fprintf(f, "  ");
  char b[4096];
  wrap(f, forms_text(c->details, b, sizeof b), 2, 78);
  fprintf(f, "\noptions:\n");
  for (int i = 0; i < CLI_HELP_MAX_OPTIONS && c->opt[i].name; i++) {
    const cli_help_option *o = &c->opt[i];
    char head[64];
    snprintf(head, sizeof head, "%s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
    fprintf(f, "  %s\n      ", head);
    char line[512];
    if (o->def && *o->def) snprintf(line, sizeof line, "%s. Default: %s.", o->meaning, o->def);
    else snprintf(line, sizeof line, "%s.", o->meaning);
    wrap(f, line, 6, 78);
  }
  fprintf(f, "\n%s\n", exit_text);
  return 0;
}

/* roff: escape backslashes and leading dots / quotes */
static void roff(FILE *f, const char *s)
{
  if (*s == '.' || *s == '\'') fputs("\\&", f);
  for (; *s; s++) {
    if (*s == '\\') fputs("\\e", f);
    else if (*s == '-') fputs("\\-", f);
    else fputc(*s, f);
  }
}

void cli_help_man(FILE *f)
{
  fprintf(f, ".TH GESOPT 1 \"\" \"gesopt %s\" \"User Commands\"\n", gs_version());
  fputs(".SH NAME\ngesopt \\- design the groove elastic support of a high-speed cylindrical roller "
        "bearing\n.SH SYNOPSIS\n", f);
  for (int i = 0; i < NCOMMANDS; i++) {
    fprintf(f, ".B gesopt %s\n", commands[i].name);
    roff(f, commands[i].synopsis);
    fputs("\n.br\n", f);
  }
  fputs(".B gesopt help\n[COMMAND]\n.br\n.B gesopt \\-\\-version\n", f);
  fputs(".SH DESCRIPTION\ngesopt simulates a cylindrical roller bearing on a groove elastic support (GES) "
        "with SUNDIALS CVODE and optimises the support's arc number n, beam thickness H, groove gap H' "
        "and transition angle alpha with NLopt over a duty envelope. Every command reads a YAML config "
        "over the built-in defaults; every key names its unit. Levels are in dB re 9.81e-3 m/s^2.\n", f);
  fputs(".SH COMMANDS\n", f);
  for (int i = 0; i < NCOMMANDS; i++) {
    const cli_help_command *c = &commands[i];
    fprintf(f, ".SS %s\n", c->name);
    char b[4096];
    roff(f, forms_text(c->details, b, sizeof b));
    fputc('\n', f);
    for (int k = 0; k < CLI_HELP_MAX_OPTIONS && c->opt[k].name; k++) {
      const cli_help_option *o = &c->opt[k];
      fputs(".TP\n.B ", f);
      roff(f, o->name);
      if (o->arg) {
        fputs(" \\fI", f);
        roff(f, o->arg);
        fputs("\\fR", f);
      }
      fputc('\n', f);
      roff(f, o->meaning);
      if (o->def && *o->def) {
        fputs(". Default: ", f);
        roff(f, o->def);
      }
      fputs(".\n", f);
    }
  }
  fputs(".SH EXIT STATUS\n0 success; 1 a run that failed (not steady, solver failure, interrupted); "
        "2 bad usage or bad input (every error names file:line:col and the key, or the option).\n", f);
  fputs(".SH FILES\nshare/gesopt/configs/default.yaml, quick.yaml: example configs; share/doc/gesopt: "
        "model.md, validation.md, performance.md.\n", f);
}
