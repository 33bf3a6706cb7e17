/*
 * bench.c - the inner loop's cost (docs/performance.md): `make bench` runs
 * it, `build/gesopt_bench --quick` is the short version.
 *
 * Sections (built-in defaults = configs/default.yaml, the NU1010-class
 * bearing on the seed's best GES):
 *   1. the reference point (10000 rpm, 1000 N) on the rigid support, the
 *      GES in the default model form and the GES with the ring-dynamics
 *      extension (modal ring, beam coupling) beside it, from the
 *      quasi-static start through steady state and the measurement window,
 *      for each linear solver / Jacobian path (modal / beam: the fast path
 *      and the baseline), in this process one after the other: wall time
 *      to steady state and of the measurement window, thread CPU time,
 *      simulated seconds per wall second, CVODE counters, and the shares
 *      of f, J, linear solver and sampling (sim_result.time_*); the fast
 *      path (arrow + structured) five times (three with --quick): the
 *      machine's speed drifts, so min / median / max, the steps and the
 *      CPU time per step of the median, and the speed-up of the median
 *      against the baseline (dense LU, CVODE's difference-quotient
 *      Jacobian) with both levels;
 *   1b. the GES reference point in each model form, one run each;
 *   2. scaling of the cost per step and per rhs at a fixed simulated time
 *      (one nominal cage revolution, about 13.7 ms: not steady, on
 *      purpose) in the rollers Z (10, 20, 40, roller diameter 4 mm so that
 *      40 fit on the pitch circle), the slices N_s (5, 10, 20) and the ring
 *      modes K (12, 16, 24: the model keeps K >= n/2 = 12, ring_mode_count),
 *      each against the smallest of its series;
 *   3. the default envelope (9 points, GES, the default design) on 1 and 2
 *      OpenMP threads (par_evaluate) in the default form, 3b the same in
 *      modal / beam: wall times, parallel efficiency T1 / (2 T2), and the
 *      objective of the default optimisation (energy mean over the
 *      envelope) from the 1-thread evaluation.
 *   4. (bench/compare.py, run by `make bench` after this program) the
 *      reference point and the envelope points of the default form, modal
 *      / beam and the rigid support, this build against commit BENCH_BASE
 *      (462b5fa) side by side, each on its own configs/default.yaml: steps,
 *      us per step, CPU s and the ratio.
 *   5. the finite-element reference's cost for one design (bench_fe.c;
 *      --fe runs it alone).
 * Section 1b holds the fe forms (ges.coupling fe) beside the others, the
 * reduced model's build timed apart (once per design and form); --forms
 * runs section 1b alone.
 * --quick: section 1 for the fast path and the rigid baseline only, section
 * 2 with Z and K only, sections 3 and 3b on coarse settings (slices 4, rtol
 * 1e-4, 1 measured revolution).
 *
 * Prints a table to stdout; exit status 0, or 1 when a run failed to run.
 */
#include "bench/bench_fe.h"
#include "base/alloc.h"
#include "base/units.h"
#include "base/util.h"
#include "io/config.h"
#include "physics/support.h"
#include "signal/objective.h"
#include "optim/par.h"
#include "solve/sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_config.h>
#include <time.h>
#include <unistd.h>


static double now_s(clockid_t c)
{
  struct timespec ts;
  clock_gettime(c, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct path {
  const char *name;
  int linsol;
  int jac;
} path;

static const path PATHS[] = {
    {"arrow+struct", SIM_LINSOL_ARROW, 1},
    {"klu+struct", SIM_LINSOL_KLU, 1},
    {"dense+struct", SIM_LINSOL_DENSE, 1},
    {"baseline", SIM_LINSOL_DENSE, 0},
};

/* wall time at which the steady state was declared (progress callback) */
typedef struct watch {
  double t0;
  double steady_wall;
} watch;

static void on_progress(void *ctx, const sim_progress *pg)
{
  watch *w = ctx;
  if (pg->measuring && w->steady_wall < 0.0) w->steady_wall = pg->wall_s;
}

typedef struct bench_run {
  sim_result r;
  double wall, cpu, steady_wall;
  int ok;
} bench_run;

static bench_run run_one(const gs_params *p)
{
  bench_run b;
  memset(&b, 0, sizeof b);
  watch w = {0.0, -1.0};
  sim_options o;
  memset(&o, 0, sizeof o);
  o.on_progress = on_progress;
  o.progress_ctx = &w;
  gs_error e;
  gs_error_clear(&e);
  const double c0 = now_s(CLOCK_THREAD_CPUTIME_ID), w0 = now_s(CLOCK_MONOTONIC);
  gs_status st = sim_run(p, &o, &b.r, &e);
  b.wall = now_s(CLOCK_MONOTONIC) - w0;
  b.cpu = now_s(CLOCK_THREAD_CPUTIME_ID) - c0;
  b.steady_wall = w.steady_wall;
  b.ok = st == GS_OK;
  if (!b.ok) fprintf(stderr, "bench: sim_run: %s\n", e.msg);
  return b;
}

static void machine(void)
{
  char model[256] = "unknown";
  FILE *f = fopen("/proc/cpuinfo", "r");
  if (f) {
    char line[512];
    while (fgets(line, sizeof line, f))
      if (strncmp(line, "model name", 10) == 0) {
        const char *c = strchr(line, ':');
        if (c) {
          snprintf(model, sizeof model, "%s", c + 2);
          model[strcspn(model, "\n")] = '\0';
        }
        break;
      }
    fclose(f);
  }
  char date[64];
  time_t t = time(NULL);
  strftime(date, sizeof date, "%Y-%m-%d %H:%M", localtime(&t));
  printf("machine: %s, %ld CPUs online (nproc); SUNDIALS %s; %s\n", model,
         sysconf(_SC_NPROCESSORS_ONLN), SUNDIALS_VERSION, date);
}

static void ref_header(void)
{
  printf("%-6s %-13s %7s %7s %6s %6s %6s %6s %7s %7s %7s %6s %6s %6s %5s %5s | %4s %4s %4s %4s %4s\n",
         "supp", "path", "L_dB", "slip%", "steady", "meas", "wall", "cpu", "sim/s", "steps",
         "rhs", "J", "setup", "solve", "nlf", "etf", "f%", "J%", "ls%", "smp%", "oth%");
}

static void ref_row(const char *sup, const char *name, const bench_run *b)
{
  const sim_result *r = &b->r;
  const double w = b->wall > 0.0 ? b->wall : 1.0;
  const double f = 100.0 * r->time_rhs_s / w, J = 100.0 * r->time_jac_s / w;
  const double ls = 100.0 * r->time_linsol_s / w, sm = 100.0 * r->time_sample_s / w;
  printf("%-6s %-13s %7.2f %7.4f %6.2f %6.2f %6.2f %6.2f %7.4f %7ld %7ld %6ld %6ld %6ld %5ld %5ld | %4.0f "
         "%4.0f %4.0f %4.0f %4.0f\n",
         sup, name, r->level_dB, 100.0 * r->cage_slip, b->steady_wall,
         b->steady_wall >= 0.0 ? b->wall - b->steady_wall : (double)NAN, b->wall, b->cpu,
         r->simulated_s / w, r->steps, r->rhs_evals, r->jac_evals, r->lin_setups, r->lin_solves,
         r->nonlin_fails, r->err_test_fails, f, J, ls, sm, 100.0 - f - J - ls - sm);
  if (!r->steady) printf("       (%s: %s)\n", gs_status_name(r->status), r->reason);
}

enum { REPEATS = 5 };

static int cmp_double(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The reference point's cases: the rigid support, the GES in the default
 * model form, and the GES with the ring-dynamics extension (modal ring,
 * beam coupling) beside it. */
typedef struct ref_case {
  const char *sup;
  int ges, modal_beam;
} ref_case;

static int reference(int quick)
{
  int bad = 0;
  gs_params d;
  cfg_defaults(&d);
  printf("\n1. reference point %.0f rpm / %.0f N, %d slices, quasi-static start -> steady -> %g "
         "measured revolutions (times in s); GES = the default form (%s / %s), GESm/b = modal / "
         "beam\n",
         d.operating.speed / GS_RPM, d.operating.radial_load, d.model.slices,
         d.steady.measure_revolutions, ring_flexure_name(d.ring.flexure),
         ges_coupling_name(d.ges.coupling));
  ref_header();
  static const ref_case cases[] = {{"rigid", 0, 0}, {"GES", 1, 0}, {"GESm/b", 1, 1}};
  for (size_t s = 0; s < sizeof cases / sizeof cases[0]; s++) {
    gs_params p;
    cfg_defaults(&p);
    p.model.support = cases[s].ges ? SUPPORT_GES : SUPPORT_RIGID;
    if (cases[s].modal_beam) {
      p.ring.flexure = RING_MODAL;
      p.ges.coupling = GES_COUPLING_BEAM;
    }
    const char *sup = cases[s].sup;
    double fast = (double)NAN, fast_cpu = (double)NAN, fast_level = (double)NAN;
    for (size_t k = 0; k < sizeof PATHS / sizeof PATHS[0]; k++) {
      if (quick && k != 0 && !(k == 3 && s == 0)) continue;
      /* the modal / beam form: the fast path and the baseline only */
      if (cases[s].modal_beam && k != 0 && k != 3) continue;
      p.solver.linear_solver = PATHS[k].linsol;
      p.solver.jacobian = PATHS[k].jac;
      bench_run b = run_one(&p);
      bad |= !b.ok;
      ref_row(sup, PATHS[k].name, &b);
      if (k == 0) {
        /* the fast path again: this machine's speed drifts by up to 30 %
         * from minute to minute (a shared VM), so one run is one sample */
        const int nrep = quick ? 3 : REPEATS;
        double wr[REPEATS], cr[REPEATS];
        wr[0] = b.wall;
        cr[0] = b.cpu;
        for (int i = 1; i < nrep; i++) {
          bench_run bi = run_one(&p);
          bad |= !bi.ok;
          if (bi.r.steps != b.r.steps || bi.r.level_dB != b.r.level_dB) {
            printf("       (repeat %d differs: %ld steps, %.6f dB)\n", i, bi.r.steps, bi.r.level_dB);
            bad = 1;
          }
          wr[i] = bi.wall;
          cr[i] = bi.cpu;
        }
        qsort(wr, (size_t)nrep, sizeof wr[0], cmp_double);
        qsort(cr, (size_t)nrep, sizeof cr[0], cmp_double);
        fast = wr[nrep / 2];
        fast_cpu = cr[nrep / 2];
        fast_level = b.r.level_dB;
        printf("%-6s arrow+struct %d runs, identical results: wall min %.2f median %.2f max %.2f s; "
               "%ld steps, %.2f us per step (median CPU)\n",
               sup, nrep, wr[0], fast, wr[nrep - 1], b.r.steps,
               1e6 * fast_cpu / (double)(b.r.steps > 0 ? b.r.steps : 1));
      }
      if (k == 3)
        printf("%-6s speed-up of arrow+struct (median) over the baseline: %.1fx wall, %.1fx cpu "
               "(levels %.2f / %.2f dB)\n",
               sup, b.wall / fast, b.cpu / fast_cpu, fast_level, b.r.level_dB);
    }
  }
  return bad;
}

/* 1b. The GES reference point in each model form (docs/model.md, "Model
 * forms") on the fast path, one run each (* marks the default form). */
static int forms(void)
{
  static const struct {
    int flexure, coupling;
  } F[] = {{RING_MODAL, GES_COUPLING_BEAM},
           {RING_MODAL, GES_COUPLING_SEED},
           {RING_QUASI_STATIC, GES_COUPLING_BEAM},
           {RING_QUASI_STATIC, GES_COUPLING_RADIAL},
           {RING_QUASI_STATIC, GES_COUPLING_SEED},
           {RING_MODAL, GES_COUPLING_FE},
           {RING_QUASI_STATIC, GES_COUPLING_FE}};
  int bad = 0;
  gs_params d;
  cfg_defaults(&d);
  printf("\n1b. GES reference point per model form (ring.flexure / ges.coupling), arrow+struct, "
         "one run each; * = the default form\n");
  ref_header();
  for (size_t k = 0; k < sizeof F / sizeof F[0]; k++) {
    gs_params p = d;
    p.model.support = SUPPORT_GES;
    p.ring.flexure = F[k].flexure;
    p.ges.coupling = F[k].coupling;
    char name[32];
    const int dflt = F[k].flexure == d.ring.flexure && F[k].coupling == d.ges.coupling;
    snprintf(name, sizeof name, "%s/%s%s", F[k].flexure == RING_MODAL ? "modal" : "qs",
             ges_coupling_name(F[k].coupling), dflt ? "*" : "");
    double build = 0.0;
    int size = 0, interior = 0;
    if (ges_couplings[F[k].coupling].reduced) {
      /* the FE-reduced support is built once per design (and form): timed
       * here, so that the row is the cost of a point with it in the cache;
       * the cache emptied first, since a build with an interior leaves the
       * boundary-only build in it (fe_support.c), which would not be timed */
      fe_support S;
      gs_error e;
      fe_support_clear();
      const double t0 = gs_monotonic_s();
      if (support_fe(&p, &S, &e) != GS_OK) {
        printf("GES    %-13s FAILED to build: %s\n", name, e.msg);
        bad = 1;
        continue;
      }
      build = S.cached ? (double)NAN : gs_monotonic_s() - t0;
      size = S.d;
      interior = S.ni;
      fe_support_free(&S);
    }
    bench_run b = run_one(&p);
    bad |= !b.ok;
    ref_row("GES", name, &b);
    if (size > 0)
      printf("       %-13s reduced model %d boundary coordinates + %d interior modes; its build "
             "%.2f s wall, once per design and form (not in the row)\n",
             name, size, interior, build);
  }
  return bad;
}

typedef struct scale_pt {
  const char *what;
  int value;
} scale_pt;

static int scaling(int quick)
{
  int bad = 0;
  printf("\n2. scaling at a fixed simulated time (one nominal cage revolution), arrow+struct; "
         "cost per step and per rhs (us), CPU\n");
  printf("%-16s %5s %9s %7s %7s %8s %8s %8s %9s\n", "case", "n", "sim_ms", "steps", "rhs", "cpu_s",
         "us/step", "us/rhs", "ratio/step");
  static const scale_pt pts[] = {{"Z (D = 4 mm)", 10}, {"Z (D = 4 mm)", 20}, {"Z (D = 4 mm)", 40},
                                 {"N_s slices", 5},    {"N_s slices", 10},   {"N_s slices", 20},
                                 {"K ring modes", 12}, {"K ring modes", 16}, {"K ring modes", 24}};
  double ref = (double)NAN;
  for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
    if (quick && pts[i].what[0] == 'N') continue;
    gs_params p;
    cfg_defaults(&p);
    p.model.support = SUPPORT_GES;
    p.solver.linear_solver = SIM_LINSOL_KLU; /* cfg_check knows dense|klu only */
    p.solver.jacobian = 1;
    p.steady.measure_revolutions = 1.0;
    p.steady.max_revolutions = 2.0;
    if (pts[i].what[0] == 'Z') {
      p.bearing.roller_count = pts[i].value;
      /* smaller rollers: the cage land stays between the pitch circle and
       * the outer raceway, d_m + 3 D / 4 as in the default (71 mm at 8) */
      p.bearing.roller_diameter = 4e-3;
      p.cage.land_diameter = p.bearing.pitch_diameter + 0.75 * 4e-3;
      p.cage.face_outer_diameter = p.cage.land_diameter - p.cage.guide_clearance;
    } else if (pts[i].what[0] == 'N') {
      p.model.slices = pts[i].value;
    } else {
      p.ring.modes = pts[i].value;
    }
    gs_error e;
    gs_error_clear(&e);
    if (cfg_check(&p, &e) != GS_OK) {
      printf("%-16s %5d  invalid: %s\n", pts[i].what, pts[i].value, e.msg);
      continue;
    }
    p.solver.linear_solver = SIM_LINSOL_ARROW;
    bench_run b = run_one(&p);
    bad |= !b.ok;
    const double ps = 1e6 * b.cpu / (double)(b.r.steps > 0 ? b.r.steps : 1);
    const double pr = 1e6 * b.cpu / (double)(b.r.rhs_evals > 0 ? b.r.rhs_evals : 1);
    if (i % 3 == 0) ref = ps;
    printf("%-16s %5d %9.3f %7ld %7ld %8.3f %8.2f %8.2f %9.2f\n", pts[i].what, pts[i].value,
           1e3 * b.r.simulated_s, b.r.steps, b.r.rhs_evals, b.cpu, ps, pr, ps / ref);
  }
  printf("(ratio/step: cost per step against the smallest case of the series; linear growth in Z\n"
         " means 2x and 4x, in N_s about 2x and 4x for the roller part)\n");
  return bad;
}

static int envelope(int quick, int modal_beam)
{
  gs_params base;
  cfg_defaults(&base);
  if (modal_beam) {
    base.ring.flexure = RING_MODAL;
    base.ges.coupling = GES_COUPLING_BEAM;
  }
  printf("\n3%s. default envelope (9 points, GES, default design), %s / %s%s, arrow+struct%s\n",
         modal_beam ? "b" : "", ring_flexure_name(base.ring.flexure),
         ges_coupling_name(base.ges.coupling), modal_beam ? "" : " (the default form)",
         quick ? ", coarse settings" : "");
  base.model.support = SUPPORT_GES;
  base.solver.linear_solver = SIM_LINSOL_ARROW;
  base.solver.jacobian = 1;
  if (quick) {
    base.model.slices = 4;
    base.solver.rtol = 1e-4;
    base.steady.sample_rate = 25600.0;
    base.steady.measure_revolutions = 1.0;
    base.steady.max_revolutions = 20.0;
    base.steady.windows = 2;
    base.steady.tolerance = 0.15;
  }
  const int count = base.envelope.count;
  par_item items[GS_MAX_ENVELOPE];
  memset(items, 0, sizeof items); /* fid all zero: the base config's fidelity */
  opt_design d = {base.ges.arc_count, base.ges.beam_thickness, base.ges.groove_gap,
                  base.ges.transition_angle};
  for (int i = 0; i < count; i++) {
    items[i].d = d;
    items[i].load = base.envelope.point[i].radial_load;
    items[i].speed = base.envelope.point[i].speed;
    items[i].support = SUPPORT_GES;
  }
  par_result *res = gs_calloc((size_t)count, sizeof *res);
  sim_options so;
  memset(&so, 0, sizeof so);
  double T[3] = {0.0, 0.0, 0.0}, C[3] = {0.0, 0.0, 0.0}, obj = (double)NAN;
  int bad = !res;
  for (int jobs = 1; jobs <= 2 && !bad; jobs++) {
    par_ctx *c = NULL;
    gs_error e;
    gs_error_clear(&e);
    if (par_create(&base, par_point_sim, &so, jobs, NULL, &c, &e) != GS_OK) {
      fprintf(stderr, "bench: par_create: %s\n", e.msg);
      bad = 1;
      break;
    }
    const double w0 = now_s(CLOCK_MONOTONIC), c0 = now_s(CLOCK_PROCESS_CPUTIME_ID);
    gs_status st = par_evaluate(c, count, items, res, &e);
    T[jobs] = now_s(CLOCK_MONOTONIC) - w0;
    C[jobs] = now_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    par_destroy(c);
    if (st != GS_OK) {
      fprintf(stderr, "bench: par_evaluate: %s\n", e.msg);
      bad = 1;
      break;
    }
    double sum = 0.0, L[GS_MAX_ENVELOPE], w[GS_MAX_ENVELOPE];
    int nok = 0;
    printf("%d thread%s:", jobs, jobs > 1 ? "s" : "");
    for (int i = 0; i < count; i++) {
      sum += res[i].wall_s;
      L[i] = res[i].r.level_dB;
      w[i] = base.envelope.point[i].weight;
      nok += res[i].done && res[i].r.steady;
      printf(" %.1f", res[i].wall_s);
    }
    printf(" s per point; sum %.2f s, wall %.2f s, process CPU %.2f s, %d/%d steady\n", sum,
           T[jobs], C[jobs], nok, count);
    if (jobs == 1) {
      printf("   levels:");
      for (int i = 0; i < count; i++)
        printf(" %.0f/%.0f:%.2f", base.envelope.point[i].radial_load,
               base.envelope.point[i].speed / GS_RPM, L[i]);
      printf(" (N/rpm:dB)\n");
      gs_error e2;
      gs_error_clear(&e2);
      if (nok == count && obj_aggregate(base.design.objective, base.design.kappa, count, L, w,
                                        &obj, &e2) == GS_OK)
        printf("   objective (%s) of the default design: %.3f dB, one evaluation %.2f s wall\n",
               obj_kind_name(base.design.objective), obj, T[1]);
    }
  }
  if (!bad) {
    printf("parallel efficiency on 2 threads: T1 / (2 T2) = %.2f / (2 x %.2f) = %.0f %%\n", T[1], T[2],
           100.0 * T[1] / (2.0 * T[2]));
    /* CPU time per wall second on 2 threads < 2: the threads waited for a
     * CPU (other processes); CPU time up from 1 thread: contention */
    printf("   CPU use on 2 threads %.2f of 2 CPUs; work (CPU s) 2 threads / 1 thread = %.2f\n",
           C[2] / T[2], C[2] / C[1]);
  }
  gs_free(res);
  return bad;
}

int main(int argc, char **argv)
{
  int quick = 0, fe_only = 0, forms_only = 0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--quick") == 0) quick = 1;
    else if (strcmp(argv[i], "--fe") == 0) fe_only = 1;       /* section 5 alone */
    else if (strcmp(argv[i], "--forms") == 0) forms_only = 1; /* section 1b alone */
    else {
      fprintf(stderr, "usage: %s [--quick] [--fe] [--forms]\n", argv[0]);
      return 2;
    }
  }
  if (fe_only) return bench_fe(quick ? 1 : 3);
  if (forms_only) {
    setvbuf(stdout, NULL, _IOLBF, 0);
    machine();
    return forms() ? 1 : 0;
  }
  setvbuf(stdout, NULL, _IOLBF, 0); /* line by line, also into a file */
  printf("gesopt_bench%s\n", quick ? " --quick" : "");
  machine();
  printf("columns: steady/meas = wall s to the steady state / of the measurement window; sim/s =\n"
         "simulated s per wall s; J = Jacobian evaluations; nlf/etf = nonlinear / error-test\n"
         "failures; f/J/ls/smp/oth = share of wall time in the rhs, the Jacobian, the linear\n"
         "solver, the sampling (dense output and probes) and the rest (CVODE itself)\n");
  int bad = reference(quick);
  if (!quick) bad |= forms();
  bad |= scaling(quick);
  bad |= envelope(quick, 0);
  bad |= envelope(quick, 1);
  bad |= bench_fe(quick ? 1 : 3);
  return bad ? 1 : 0;
}
