/*
 * study.h - design studies around the simulator: parameter sweeps (one
 * factor or full grid over any config key), envelope maps (level over load
 * x speed on both supports and the difference L_GES - L_rigid), tolerance
 * Monte Carlo (Latin hypercube over H, H', alpha) and sensitivity ranking of
 * the four design variables (Morris elementary effects or central finite
 * differences).
 *
 * Evaluation path.  Every study turns its points into simulation requests
 * (full parameter set = base config with the point's settings, support
 * kind).  Requests go through the optimiser's point service
 * (optim/points.h): the evaluation store (store.h) first, then the
 * parallel evaluator (par.h, OpenMP threads or MPI ranks) with the point
 * function of the setup (par_point_sim for real runs, an analytic one in
 * the tests), each result stored as it ends, one rule for failed points
 * (points.h).  Requests are grouped by their "study hash" (below); each
 * group shares one par context (base = the group's first parameter set, the
 * items carry the design, load, speed and support) and one store file, and
 * identical requests inside a group are simulated once.  Groups run one
 * after the other, each in parallel.
 *
 * Study hash.  The store key is (design key, load, speed, support, model
 * hash), and cfg_model_hash leaves out all of operating.* (config_schema.c).
 * A sweep over operating.unbalance_g_mm, load_angle, gravity or misalignment
 * would therefore be served wrong results; the study hash is
 * cfg_model_hash(p) when those five operating values are zero and else the
 * FNV-1a 64 mix of cfg_model_hash with their IEEE-754 bit patterns.  Keys
 * that change cfg_model_hash (clearance, oil, solver, ...) give their own
 * group automatically.
 *
 * Store files.  store.h binds one file to one model hash, so a study folder
 * holds DIR/store.sqlite for the study hash of the unvaried base config and
 * DIR/store-<16 hex digits>.sqlite for every other hash met.  Re-running a
 * study into the same folder serves every stored point (nothing is
 * re-simulated).  The store keeps a subset of sim_result: the spectrum
 * peaks of a point served from the store are NaN in the study outputs.
 * On the rigid support the design is irrelevant: its store key is the zero
 * design, so a sweep over n simulates the rigid bearing once per operating
 * point.
 *
 * Grid order.  A sweep with axes a_0..a_{m-1} enumerates the cartesian
 * product row-major (the last --vary changes fastest); each grid point is
 * the base config with cfg_set() of every axis value (in the key's config
 * unit, as on the command line), then cfg_check(); an invalid point is kept
 * in the output with valid = 0 and the check's first message as reason, and
 * is not simulated.  The support set (--support) is applied after the
 * grid; a varied model.support key is overridden by it.
 *
 * Nothing here prints; progress goes through the callback.
 *
 * Prefix study_: one module over the files of studies/ (engine.c, sweep.c,
 * envelope.c, robust.c, sensitivity.c, sampling.c, output.c).
 */
#ifndef GS_STUDY_H
#define GS_STUDY_H

#include "optim/design.h"
#include "base/err.h"
#include "optim/par.h"
#include "optim/verdict.h"
#include "physics/params.h"
#include "solve/sim.h"

#include <jansson.h>
#include <stdint.h>

#define STUDY_MAX_AXES 8          /* --vary options of one sweep           */
#define STUDY_MAX_VALUES 512      /* values of one axis                    */
#define STUDY_MAX_POINTS 20000    /* grid points x supports of one sweep   */
#define STUDY_VALUE_LEN 48        /* one value as text                     */
#define STUDY_KEY_LEN 128         /* one dotted key                        */
#define STUDY_MAX_ENV_AXIS 64     /* loads or speeds of one envelope map   */

/* ---- progress ---------------------------------------------------------- */

typedef struct study_progress {
  const char *phase;      /* "sweep", "envelope", "robust", "sensitivity"  */
  int done;               /* requests answered so far                      */
  int total;              /* requests of this phase                        */
  int served;             /* of the answered, served from the store        */
  int simulated;          /* of the answered, simulated now                */
  int failed;             /* of the answered, not steady or failed         */
  double elapsed_s;       /* wall s since the phase began                  */
} study_progress;

typedef void (*study_progress_fn)(void *ctx, const study_progress *p);

/* How points are evaluated. */
typedef struct study_setup {
  par_point_fn point_fn;  /* par_point_sim with a sim_options, or a test one */
  void *point_ctx;
  const char *out_dir;    /* folder of the store files; NULL: no store     */
  int jobs;               /* OpenMP threads (>= 1)                         */
  volatile int *cancel;   /* non-zero: stop after the current batch        */
  study_progress_fn progress; /* may be NULL                               */
  void *cb_ctx;
  /* Under MPI (par.h) each group's config is sent to the worker ranks
   * before its items, so requests of any model keys run there. */
  int one_store;          /* 1: every group's points in DIR/store.sqlite, a
                             store of many models (store_open_models),
                             not one file per study hash (calibrate)       */
} study_setup;

/* ---- evaluation engine -------------------------------------------------- */

/* One simulation request.  p is the complete parameter set of the point
 * (design in p->ges, operating point in p->operating); support overrides
 * p->model.support.  The result fields are filled by study_evaluate. */
typedef struct study_req {
  const gs_params *p;     /* not owned                                     */
  int support;            /* support_kind                                  */
  /* results */
  int done;               /* 1 when answered (served or simulated)         */
  int served;             /* 1 when it came from the store                 */
  gs_status status;       /* evaluator status (GS_OK: r holds a result)    */
  sim_result r;
  double wall_s;          /* evaluation wall time, s (stored one if served)*/
  char msg[256];          /* evaluator error message (status != GS_OK)     */
} study_req;

/* The study hash of a parameter set (see top). */
unsigned long long study_hash(const gs_params *p);

/* Answer count requests (see top).  Returns GS_OK when every request was
 * answered (see each .status and .r.steady), GS_EINTR when *cancel stopped
 * it (unanswered ones have done = 0), GS_ESTORE / GS_ENOMEM / MPI errors
 * or the status of a run that failed for a reason of the run (points.h)
 * otherwise.  base_hash: the hash whose store file is DIR/store.sqlite.
 * phase names the progress reports. */
gs_status study_evaluate(const study_setup *s, unsigned long long base_hash, const char *phase,
                         int count, study_req *req, gs_error *err);

/* ---- sweep --------------------------------------------------------------- */

typedef struct study_axis {
  char key[STUDY_KEY_LEN];               /* dotted config key              */
  int count;                             /* number of values               */
  char value[STUDY_MAX_VALUES][STUDY_VALUE_LEN]; /* as given, config unit  */
  double num[STUDY_MAX_VALUES];          /* numeric value (NaN: not a number) */
} study_axis;

/* Parse one --vary argument "KEY=v1,v2,..." or "KEY=FROM:TO:STEP" (both
 * ends included when TO - FROM is a whole number of steps, within 1e-9
 * steps; STEP may be negative when TO < FROM).  GS_EINPUT with a message
 * naming "--vary ARG" for a missing '=', an empty key or value, a bad
 * number, STEP = 0 or of the wrong sign, more than STUDY_MAX_VALUES values,
 * a value longer than STUDY_VALUE_LEN - 1. */
gs_status study_parse_vary(const char *arg, study_axis *ax, gs_error *err);

/* Parse a list "v1,v2,..." or "FROM:TO:STEP" of positive numbers for option
 * (e.g. "--loads") into v[0..*count-1], at most max values. */
gs_status study_parse_numbers(const char *option, const char *arg, double *v, int max,
                              int *count, gs_error *err);

/* Number of grid points (product of the axis counts); GS_EINPUT when it
 * exceeds limit. */
/* The axes of one sweep as a whole: no key varied twice (only the last
 * would be simulated), and every key one a simulation reads: design.*
 * (the optimiser's settings) and envelope.* (the optimiser's duty points)
 * are not.  GS_EINPUT naming the --vary. */
gs_status study_check_axes(const study_axis *ax, int naxes, gs_error *err);

gs_status study_grid_count(const study_axis *ax, int naxes, long limit, long *count,
                           gs_error *err);

/* Axis indices idx[0..naxes-1] of flat grid point k (row-major, the last
 * axis fastest). */
void study_grid_index(const study_axis *ax, int naxes, long k, int *idx);

/* Support set of a sweep. */
enum { STUDY_RIGID = 1, STUDY_GES = 2, STUDY_BOTH = 3 };

typedef struct study_row {
  long point;             /* flat grid index                                */
  int idx[STUDY_MAX_AXES];/* axis indices                                   */
  int support;            /* support_kind                                   */
  int valid;              /* 0: the grid point failed cfg_set / cfg_check    */
  int served;             /* result came from the store                     */
  gs_status status;       /* evaluator status                               */
  sim_result r;           /* result (valid && status == GS_OK)              */
  char reason[256];       /* why invalid / failed / not steady, "" if steady*/
  /* GES rows of a sweep on both supports: against the same point's rigid
   * row, by the verdict module (optim/verdict.h; NaN / VERDICT_NA when a
   * level is missing), and the design's constraints (con_evaluate at the
   * largest envelope load of the point's config) */
  double difference_dB;   /* L_GES - L_rigid, dB                           */
  verdict v;
  int con_checked;        /* 1: the constraints below were evaluated        */
  int feasible;
  double min_margin_pct;  /* smallest margin (con_describe), %              */
  const char *min_margin_con; /* its constraint's name                      */
} study_row;

typedef struct study_sweep {
  int naxes;
  study_axis *axis;       /* naxes axes (owned)                              */
  int supports;           /* STUDY_RIGID | STUDY_GES                        */
  long npoints;           /* grid points                                    */
  int nrows;              /* npoints x number of supports                    */
  study_row *row;         /* owned; order: point-major, rigid before GES    */
} study_sweep;

/* Every value of every axis set on base on its own: a key or value that
 * cfg_set refuses, or outside the key's plausible range (with its
 * unit-slip hint, config_ranges.h), is GS_EINPUT.  study_sweep_run checks
 * this first; the command line calls it before it creates the run folder. */
gs_status study_sweep_check(const gs_params *base, const study_axis *ax, int naxes,
                            gs_error *err);

/* Run a sweep over the axes ax[0..naxes-1] (copied) of base.  *out is
 * allocated (study_sweep_destroy).  Status as study_evaluate; GS_EINPUT for a
 * bad axis key (unknown key: the cfg_set message) or too many points. */
gs_status study_sweep_run(const gs_params *base, const study_axis *ax, int naxes, int supports,
                          const study_setup *s, study_sweep **out, gs_error *err);
void study_sweep_destroy(study_sweep *sw);

/* DIR/sweep.csv and DIR/sweep.json.  CSV columns: point, one column per
 * axis (header = key, value as given), support (rigid|ges), valid, steady,
 * served, level_dB, housing_level_dB, a_rms_m_s2, cage_slip, f_vc_Hz,
 * peak1_m_s2 .. peak5_m_s2, reason (quoted).  Empty cells for values that
 * do not exist (invalid, failed or non-steady points, peaks served from the
 * store). */
gs_status study_sweep_write(const study_sweep *sw, const char *dir, gs_error *err);

/* ---- envelope map ------------------------------------------------------- */

typedef struct study_envelope {
  int nl, ns;             /* loads, speeds                                  */
  double load[STUDY_MAX_ENV_AXIS];   /* N, ascending as given               */
  double speed[STUDY_MAX_ENV_AXIS];  /* rad/s                               */
  /* per support (0 rigid, 1 GES), point il * ns + is: */
  study_req *req[2];      /* owned, nl*ns each                              */
} study_envelope;

/* Loads and speeds of the map: the given lists when nl, ns > 0, else the
 * distinct loads and speeds of base->envelope (ascending; the operating
 * point when the envelope is empty).  The design is base->ges. */
gs_status study_envelope_run(const gs_params *base, const double *loads, int nl,
                             const double *speeds, int ns, const study_setup *s,
                             study_envelope **out, gs_error *err);
void study_envelope_destroy(study_envelope *e);

/* DIR/envelope.csv: radial_load_N, speed_rpm, rigid_level_dB, ges_level_dB,
 * difference_dB (= GES - rigid), rigid_housing_level_dB,
 * ges_housing_level_dB, rigid_steady, ges_steady, reason (quoted). */
gs_status study_envelope_write(const study_envelope *e, const char *dir, gs_error *err);

/* ---- random numbers and Latin hypercube --------------------------------- */


/* ---- tolerance study ---------------------------------------------------- */

typedef enum study_dist {
  STUDY_NORMAL = 0,       /* tol = 1 sigma of a normal distribution         */
  STUDY_UNIFORM           /* tol = half-range of a uniform distribution     */
} study_dist;

/* Designs of a tolerance study: design[0] = nominal; design[1..n] =
 * nominal + deviation of a Latin hypercube sample over (H, H', alpha) with
 * tolerances tol_H, tol_Hp, tol_alpha (SI; design.tol_* of the config),
 * mapped through the distribution's inverse CDF; every design quantised to
 * its store key (design_from_key).  n is unchanged.  u (may be NULL)
 * receives the n x 3 unit samples. */
gs_status study_robust_designs(const opt_design *nominal, double tol_H, double tol_Hp,
                               double tol_alpha, study_dist dist, int n, uint64_t seed,
                               opt_design *design, double *u, gs_error *err);

typedef struct study_stats {
  int count;              /* finite values used                             */
  double mean, std;       /* std: sample standard deviation (n - 1)         */
  double min, max;
  double p05, p50, p95;   /* percentiles, linear interpolation between order
                             statistics (Hyndman-Fan type 7)               */
} study_stats;

/* Statistics of the finite values of v[0..n-1] (NaN skipped; count = 0 and
 * NaN fields when none). */
void study_stats_of(const double *v, int n, study_stats *st);

/* Aggregate the levels of one design over its envelope (objective of
 * base->design, objective.h), relative to the rigid levels when
 * base->design.relative_to_rigid.  NaN when any point (or its rigid one for
 * a relative objective) is not steady. */
double study_objective(const gs_params *base, int npts, const double *level_ges,
                       const double *level_rigid, const double *weight);

typedef struct study_robust {
  int nsamples;           /* LHS samples (designs 1..nsamples)               */
  int npts;               /* envelope points                                 */
  study_dist dist;
  uint64_t seed;
  opt_design *design;     /* nsamples + 1 (0 = nominal)                      */
  double *u;              /* nsamples x 3 unit samples                       */
  double *level;          /* (nsamples + 1) x npts GES levels, dB (NaN failed) */
  double *objective;      /* nsamples + 1, dB (NaN when a point failed)      */
  double load[GS_MAX_ENVELOPE], speed[GS_MAX_ENVELOPE], weight[GS_MAX_ENVELOPE];
  double rigid[GS_MAX_ENVELOPE];  /* rigid level per point, dB              */
  study_stats obj_stats;  /* over the samples 1..n                           */
  study_stats *pt_stats;  /* npts                                             */
  int failed;             /* samples with a NaN objective                    */
} study_robust;

/* Tolerance study of base's design over base's envelope (the operating
 * point with weight 1 when it is empty).  Status as study_evaluate. */
gs_status study_robust_run(const gs_params *base, int nsamples, uint64_t seed, study_dist dist,
                           const study_setup *s, study_robust **out, gs_error *err);
void study_robust_destroy(study_robust *r);

/* DIR/robust.csv: sample, n, H_mm, Hp_mm, alpha_deg, objective_dB,
 * L<i>_dB per envelope point (i = 0..npts-1); sample 0 is the nominal
 * design.  DIR/robust_stats.csv: quantity (objective, L<i> with its load and
 * speed), count, mean, std, min, max, p05, p50, p95.  DIR/robust.json: the
 * settings (samples, seed, distribution and what the tolerance means) and
 * the objective's summary. */
gs_status study_robust_write(const study_robust *r, const char *dir, gs_error *err);

/* ---- sensitivity ---------------------------------------------------------- */

/* Objective of count designs: J[i] (dB), ok[i] = 0 where it could not be
 * evaluated (invalid geometry, failed simulation).  The study calls it once
 * per batch of designs. */
typedef gs_status (*study_design_fn)(void *ctx, int count, const opt_design *d, double *J,
                                     int *ok, gs_error *err);

typedef enum study_sens_method { STUDY_MORRIS = 0, STUDY_FD } study_sens_method;

typedef struct study_sens {
  study_sens_method method;
  double effect[OPT_NVAR];  /* ranking measure: Morris mu* (dB over the full
                               bound width), FD |J(x+h) - J(x-h)| / 2 (dB per
                               documented step)                           */
  double mu[OPT_NVAR];      /* Morris mean EE (signed); FD (J+ - J-)/2       */
  double sigma[OPT_NVAR];   /* Morris std of the EE; FD: NaN                 */
  double step[OPT_NVAR];    /* FD step h (n: arcs, m, m, rad); Morris: Delta
                               in units of the bound width                 */
  int used[OPT_NVAR];       /* elementary effects / differences used         */
  int rank[OPT_NVAR];       /* variables by decreasing effect                */
  int evaluations;          /* designs evaluated                             */
} study_sens;

/* Morris elementary effects (Morris 1991; Campolongo et al. 2007 mu*) over
 * the design box lo..hi (n, H, H', alpha in opt_var order, SI; n rounded):
 * r trajectories of OPT_NVAR + 1 points on a p-level grid in unit
 * coordinates, Delta = p / (2 (p - 1)); each trajectory starts on a random
 * grid point with every coordinate <= 1 - Delta or >= Delta, moves each
 * variable once in a random order by +Delta (or -Delta where +Delta would
 * leave the box).  The elementary effect of variable i is
 * (J(x') - J(x)) / (u_i' - u_i) with the actual unit coordinates after
 * rounding n, so mu* is in dB per full bound width.  EE with a failed end
 * are skipped.  Seeded, reproducible. */
gs_status study_morris(const double lo[OPT_NVAR], const double hi[OPT_NVAR], int r, int p,
                       uint64_t seed, study_design_fn fn, void *ctx, study_sens *out,
                       gs_error *err);

/* Central differences around center with steps h (n in arcs, rounded):
 * effect_i = |J(x + h e_i) - J(x - h e_i)| / 2.  Where one side fails the
 * one-sided difference |J(side) - J(x)| is used. */
gs_status study_fd(const opt_design *center, const double h[OPT_NVAR], study_design_fn fn,
                   void *ctx, study_sens *out, gs_error *err);

/* The documented FD steps: n 2 arcs, H 0.05 mm, H' 0.2 mm, alpha 0.5 deg (SI). */
void study_fd_default_steps(double h[OPT_NVAR]);

/* Objective of designs through the engine: each design over base's envelope
 * on the GES (rigid levels in rigid[] for relative objectives; may be NULL
 * otherwise); a design whose config fails cfg_check gets ok = 0.  ctx is a
 * study_design_ctx. */
typedef struct study_design_ctx {
  const gs_params *base;
  const study_setup *setup;
  const double *rigid;    /* rigid level per envelope point, dB            */
  int evaluations;        /* designs evaluated through this context        */
} study_design_ctx;

gs_status study_design_objective(void *ctx, int count, const opt_design *d, double *J, int *ok,
                                 gs_error *err);

/* DIR/sensitivity.csv: variable, step, effect_dB, mu_dB, sigma_dB, used,
 * rank (1 = most influential), method. */
gs_status study_sens_write(const study_sens *s, const char *dir, gs_error *err);

/* Envelope points of base (load, speed, weight): the envelope, or the
 * operating point with weight 1 when it is empty.  Returns the count. */
int study_envelope_points(const gs_params *base, double *load, double *speed, double *weight);

/* Write j (stolen; NULL = out of memory) to DIR/NAME atomically, numbers
 * with 10 significant digits (a non-finite one as null). */
gs_status study_write_json(json_t *j, const char *dir, const char *name, gs_error *err);

/* Write base's resolved config (cfg_to_json) to DIR/config.json. */
gs_status study_write_config(const gs_params *base, const char *dir, gs_error *err);

/* mkdir -p of one level (EEXIST is fine). */
gs_status study_mkdir(const char *dir, gs_error *err);

#endif
