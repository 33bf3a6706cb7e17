/*
 * calib.h - calibration of the model against measured levels: the
 * uncertain parameters (support damping, film damping, ring damping, any
 * numeric config key) fitted to a rig's levels by weighted least squares,
 * their 95 % confidence intervals, the fit's residuals, and the model form
 * the data prefer (docs/model.md section 18).
 *
 * Data.  A CSV file with a header row: support (ges | rigid),
 * radial_load_N, speed_rpm, level_dB; optionally sd_dB (the measurement's
 * standard deviation, dB; CALIB_DEFAULT_SD_DB when the column is absent)
 * and quantity (inner_ring: the inner ring's acceleration level of seed
 * eq. 7, the default; transmitted_force: the level of the force the support
 * passes to the housing over the outer ring's mass, simulate's
 * housing_level_dB, which is no accelerometer reading; sensor: the
 * accelerometer on the housing, sensor_level_dB, which needs the config's
 * sensor: section, src/signal/sensor.h); any other column
 * whose header is a config key sets that key for its row (rigs test
 * several designs).  Every error names FILE:LINE:COL and the column.
 *
 * The fit.  Residuals r_i(theta) = (L_sim,i(theta) - L_meas,i) / sigma_i,
 * sigma_i^2 = sd_i^2 + s_sim^2 with s_sim the simulated level's own scatter
 * (design.level_scatter_dB scaled to the window, optim/verdict.h).  The
 * simulated level is chaotic, so neither it nor its finite differences are
 * used directly: each row's level is a quadratic response surface in the
 * unit coordinates u of the parameter box (u = (theta - lo)/(hi - lo), or
 * ln(theta/lo)/ln(hi/lo) for a box spanning a decade or more), fitted by
 * linear least squares to the levels simulated at a Latin hypercube of the
 * box (stage 1), then refitted to a second hypercube in a box around the
 * first estimate, half-width max(3 sd, 1/8 of the box) in u, together with
 * the stage-1 points inside it (stage 2); once more around the new
 * estimate (stage 3) when it sits on a face of that box inside the
 * parameter box.  The weighted sum of squares of
 * the surface is minimised in the (stage-2) box by NLopt (SLSQP, bounds,
 * the surface's analytic gradient, started from the best sample and the
 * box centre).  The surface's derivatives are differences over the whole
 * box, i.e. steps that move the level by many times its scatter.
 *
 * Confidence.  J_ij = d r_i / d theta_j of the surface at the estimate
 * (physical units), C = sigma_hat^2 (J^T J)^-1, sigma_hat^2 = RSS / (n - p)
 * (GSL's gsl_multifit_nlinear_covar for the inverse), interval theta_j +-
 * t_{0.975, n-p} sqrt(C_jj) (gsl_cdf_tdist_Pinv; Dakota's convention).  A
 * parameter whose interval reaches a bound of the box, or whose direction
 * is flat (J^T J singular), is "not identified from these data"; it gets a
 * profile of the objective (the RSS minimised over the other parameters at
 * CALIB_PROFILE_POINTS values across the box, on the surface fitted to
 * every simulation) and the profile interval {theta_j : RSS <= RSS_min (1 +
 * t^2 / (n - p))} (Bates & Watts 1988, section 6.1).
 *
 * Model form.  AIC = n ln(RSS / n) + 2 (p + 1) (the Gaussian likelihood
 * with its variance estimated; Burnham & Anderson 2002, eq. 2.13); the
 * form with the least AIC is preferred, and forms within CALIB_AIC_TIE of
 * it are ones the data do not tell apart.
 *
 * Nothing here prints; the evaluator is a callback, so the tests fit
 * analytic models with known answers and the command line fits the
 * simulator through the study engine (store, --jobs).
 */
#ifndef GS_CALIB_H
#define GS_CALIB_H

#include "base/err.h"
#include "physics/params.h"
#include "studies/study.h"

#include <stdint.h>

#define CALIB_MAX_PARAMS 4      /* --fit keys                                */
#define CALIB_MAX_ROWS 1000     /* measured rows                             */
#define CALIB_MAX_KEYS 16       /* config-key columns of one data file       */
#define CALIB_PROFILE_POINTS 21 /* profile values across the box             */
#define CALIB_DEFAULT_SD_DB 0.5 /* sd_dB when the file has no such column    */
#define CALIB_AIC_TIE 2.0       /* AIC units within which forms are tied     */
#define CALIB_MAX_SAMPLES 200   /* hypercube points of one stage             */
#define CALIB_MAX_STAGES 3      /* hypercubes of one fit                     */

/* ---- measured data (calib_data.c) -------------------------------------- */

typedef enum calib_quantity {
  CALIB_INNER_RING = 0,  /* level_dB of seed eq. 7                          */
  CALIB_TRANSMITTED_FORCE, /* housing_level_dB: transmitted force / m_o      */
  CALIB_SENSOR           /* sensor_level_dB: the accelerometer on the housing
                            (the config's sensor: section, sensor.h)        */
} calib_quantity;

typedef struct calib_row {
  int support;            /* support_kind                                   */
  double load_N;          /* radial load, N                                 */
  double speed_rpm;       /* shaft speed, r/min                             */
  double level_dB;        /* measured level, dB re 9.81e-3 m/s^2            */
  double sd_dB;           /* its standard deviation, dB                     */
  int quantity;           /* calib_quantity                                 */
  unsigned long line;     /* 1-based line of the row in the file            */
} calib_row;

typedef struct calib_data {
  char path[1024];
  int nrows;
  calib_row *row;         /* nrows, owned                                   */
  int nkeys;              /* config-key columns                             */
  char key[CALIB_MAX_KEYS][STUDY_KEY_LEN];
  unsigned long key_col[CALIB_MAX_KEYS]; /* each key's column in the header */
  unsigned long header_line;  /* 1-based line of the header              */
  char (*value)[STUDY_VALUE_LEN]; /* nrows x nkeys cells as written, owned  */
  int has_sd;             /* 1: the file has an sd_dB column                */
} calib_data;

/* Read and check the measured data in PATH against the config base: every
 * cell parsed, every row's config (base, its key columns, load, speed and
 * support) set and checked (cfg_set, cfg_check, cfg_check_plausible).
 * min_rows: the least number of rows (fitted parameters + 1).  GS_EINPUT
 * with one line per problem "PATH:LINE:COL: column 'NAME': ..." (a missing
 * or unknown column with the nearest name, an empty or non-finite value, a
 * value outside its key's range, too few rows), GS_EIO when the file
 * cannot be read, GS_ENOMEM.  *out owned by the caller (calib_data_destroy). */
gs_status calib_data_read(const char *path, const gs_params *base, int min_rows,
                          calib_data **out, gs_error *err);
void calib_data_destroy(calib_data *d);

/* Row i's parameter set: base with the row's key columns, load, speed and
 * support.  GS_EINPUT (cfg_set's message) when a cell is refused. */
gs_status calib_row_params(const gs_params *base, const calib_data *d, int i, gs_params *out,
                           gs_error *err);

/* ---- fitted parameters -------------------------------------------------- */

typedef struct calib_param {
  char key[STUDY_KEY_LEN]; /* dotted config key                              */
  double lo, hi;           /* the box, config units, lo < hi                 */
  int log_scale;           /* 1: the surface is quadratic in ln(theta)       */
} calib_param;

/* Parse one --fit "KEY=LO:HI" (log_scale when lo > 0 and hi / lo >= 10).
 * GS_EINPUT naming "--fit ARG". */
gs_status calib_parse_fit(const char *arg, calib_param *q, gs_error *err);

/* The keys against base: a numeric key cfg_set accepts at both ends of its
 * box (its schema range and plausible range), no key twice.  GS_EINPUT. */
gs_status calib_check_fit(const gs_params *base, const calib_param *q, int np, gs_error *err);

/* ---- the fit ------------------------------------------------------------- */

/* The levels of every row at npts parameter points: theta[k * np + j]
 * (config units) -> L[k * nrows + i], dB (NaN: no steady level).  GS_OK,
 * or an error (the fit stops with it). */
typedef gs_status (*calib_eval_fn)(void *ctx, int npts, const double *theta, double *L,
                                   gs_error *err);

typedef struct calib_problem {
  int nrows;
  const double *measured;  /* nrows, dB                                     */
  const double *sigma;     /* nrows, sigma_i (above), dB, > 0               */
  int np;
  const calib_param *par;  /* np                                            */
  int samples;             /* hypercube points per stage (0: 2 q + 1, q the
                              surface's coefficients)                      */
  uint64_t seed;           /* of the hypercubes                             */
  calib_eval_fn eval;
  void *ctx;
} calib_problem;

typedef struct calib_result {
  int np, nrows;
  double est[CALIB_MAX_PARAMS];   /* estimates, config units                 */
  double sd[CALIB_MAX_PARAMS];    /* sqrt(C_jj); inf in a flat direction      */
  double ci_lo[CALIB_MAX_PARAMS], ci_hi[CALIB_MAX_PARAMS]; /* 95 %            */
  double corr[CALIB_MAX_PARAMS * CALIB_MAX_PARAMS]; /* correlation (NaN flat) */
  int at_bound[CALIB_MAX_PARAMS]; /* estimate or interval at a bound of the box */
  int identified[CALIB_MAX_PARAMS];
  /* the profile (every parameter; the words use it where not identified) */
  double prof_x[CALIB_MAX_PARAMS][CALIB_PROFILE_POINTS];
  double prof_rss[CALIB_MAX_PARAMS][CALIB_PROFILE_POINTS];
  double prof_lo[CALIB_MAX_PARAMS], prof_hi[CALIB_MAX_PARAMS]; /* its interval */
  double rss;                     /* weighted, of the surface at the estimate */
  int dof;                        /* n - p                                   */
  double sigma_hat;               /* sqrt(rss / dof) (dimensionless: in sigma_i) */
  double t_quantile;              /* t_{0.975, dof}                          */
  double aic;
  double *surface;                /* nrows: the surface's level at the estimate, dB */
  double *simulated;              /* nrows: the model run at the estimate, dB (NaN:
                                     not steady)                             */
  double surface_rms_dB;          /* rms of the simulations about the surface */
  int points;                     /* parameter points simulated (every stage) */
  int stages;                     /* hypercubes sampled, 2..CALIB_MAX_STAGES */

  double box_lo[CALIB_MAX_PARAMS], box_hi[CALIB_MAX_PARAMS]; /* stage-2 box  */
} calib_result;

/* Fit (see top).  *out owned by the caller (calib_result_destroy).  GS_OK;
 * GS_EINPUT when a row has too few steady simulations for its surface;
 * the evaluator's error; GS_ENOMEM. */
gs_status calib_fit(const calib_problem *pb, calib_result **out, gs_error *err);
void calib_result_destroy(calib_result *r);

/* The preferred of nf fits by AIC (NaN: a form that failed): its index, or
 * -1 when none; tied[f] = 1 for the others within CALIB_AIC_TIE of it;
 * *margin = the next AIC above the least minus the least (inf when there is
 * no other). */
int calib_prefer(const double *aic, int nf, int *tied, double *margin);

#endif
