/*
 * store.h - the evaluation store: one SQLite file per optimisation run
 * (store.sqlite in the run folder), WAL journal, writes in transactions.
 *
 * Tables (schema STORE_SCHEMA_VERSION, also kept in PRAGMA user_version):
 *   meta(key, value)        schema_version, model_hash (16 hex digits,
 *                           cfg_model_hash of the config that created it;
 *                           "many-models" for a store of many models,
 *                           store_open_models)
 *   runs(id, started, model_hash, schema_version, config_json, resumed)
 *                           one row per start or resume of the run
 *   evaluations(idx, n, H_q, Hp_q, alpha_q, objective, g_<constraint>...,
 *               feasible, status, wall_s)
 *                           one row per distinct design, idx = order of first
 *                           evaluation; the design key is unique
 *   points(n, H_q, Hp_q, alpha_q, load, speed, support, model_hash,
 *          level_dB, a_rms, housing_level_dB, cage_speed_rpm, cage_slip,
 *          f_vc, ges_deflection, beam_stress_max, steady, status, reason,
 *          simulated_s, wall_s, windows, steps, rhs_evals, jac_evals,
 *          nonlin_fails, err_test_fails, peak1..peak5, travel_stop,
 *          groove_closing_max, sensor_level_dB)
 *                           one row per simulation; the key is the design
 *                           key (0,0,0,0 for the rigid support), the
 *                           operating point (N, rad/s, stored exactly as
 *                           REAL), the support kind and the model hash.
 *                           Every column a study writes is stored, so a
 *                           served point reads as the simulated one (the
 *                           peaks, the travel-stop columns and the
 *                           sensor's level were added to version 1 later:
 *                           an older store gets them when opened, its
 *                           older points NULL; sensor_level_dB is NULL
 *                           for a config without a sensor section).
 *
 * Safety: opening never writes before the file is known to be an SQLite
 * database of this schema and model that passes SQLite's integrity check,
 * so a damaged or foreign file is left untouched (no checkpoint on close,
 * no WAL or SHM file left behind) and refused with a message that says
 * what to do and, for another model, which config keys changed.  These
 * refusals (exists without resume, nothing to resume, another schema or
 * model, damaged) are bad input: GS_EINPUT, exit 2.  The model hash is
 * cfg_sim_hash (io/sim_hash.h), the one hash of every input that changes a
 * simulation.  A store locked by another process is waited for busy_ms,
 * then refused with GS_ESTORE; damage found after opening is GS_ESTORE.
 */
#ifndef GS_STORE_H
#define GS_STORE_H

#include "optim/constraints.h"
#include "optim/design.h"
#include "base/err.h"
#include "solve/sim.h"

#define STORE_SCHEMA_VERSION 1
#define STORE_BUSY_MS 5000

typedef struct opt_store opt_store;

typedef struct store_point {
  opt_key key;          /* design key (zeros for the rigid support)         */
  double load;          /* radial load, N                                   */
  double speed;         /* inner ring speed, rad/s                          */
  int support;          /* support_kind                                     */
  sim_result r;         /* result (the stored subset of its fields)          */
  double wall_s;        /* wall time of the evaluation, s                   */
} store_point;

typedef struct store_eval {
  int index;            /* order of first evaluation, 0-based               */
  opt_key key;
  double objective;     /* dB (penalised where infeasible or failed)        */
  con_values con;       /* g and set flags are stored                       */
  int feasible;
  char status[128];     /* "ok", "infeasible: stress", "failed: ..."         */
  double wall_s;        /* s                                                */
} store_eval;

/* Open (must_exist = 1) or create the store at path for a model hash.
 * config_json (may be NULL) is recorded in runs.  GS_ESTORE when the file is
 * not an SQLite database, has another schema version or model hash, is
 * locked longer than busy_ms, or cannot be written. */
gs_status store_open(const char *path, int must_exist, unsigned long long model_hash,
                     const char *config_json, int busy_ms, opt_store **out, gs_error *err);

/* store_open for a store of many models (a calibration's parameter
 * points, each its own model hash, in one file): meta model_hash is
 * "many-models", and the points found and put are model_hash's (the
 * points table's key has always held the model hash); runs gets a row
 * for each open, with its model's hash and config_json.  A store of one
 * model is refused here, and a store of many by store_open (GS_EINPUT,
 * the file left unchanged). */
gs_status store_open_models(const char *path, int must_exist, unsigned long long model_hash,
                            const char *config_json, int busy_ms, opt_store **out,
                            gs_error *err);

/* A file at path that holds no recorded run (empty, or this schema's
 * tables with no row in runs, evaluations or points: a creation cut short
 * by a kill or a full disk) counts as absent: it is removed and created anew, by a
 * fresh open and by a resume alike, and store_started_afresh says so. */
int store_started_afresh(const opt_store *s);

/* The config_json of the last run recorded in the store file at path
 * (read only, nothing written; for a resume to say what changed before it
 * opens the store), in gs_malloc memory the caller gs_frees; NULL when
 * the file, the table or the field is not there or cannot be read. */
char *store_last_config(const char *path);

/* NULL is a no-op. */
void store_destroy(opt_store *s);

/* Look a point up; *found = 0 when absent.  Fields not stored are zero. */
gs_status store_find_point(opt_store *s, const opt_key *key, double load, double speed,
                           int support, store_point *out, int *found, gs_error *err);

/* Insert (or replace) count points in one transaction. */
gs_status store_put_points(opt_store *s, const store_point *pts, int count, gs_error *err);

/* Insert an evaluation (ignored when its key is already there). */
gs_status store_put_eval(opt_store *s, const store_eval *e, gs_error *err);

/* Look an evaluation up by key. */
gs_status store_find_eval(opt_store *s, const opt_key *key, store_eval *out, int *found,
                          gs_error *err);

/* Number of evaluations and of points stored. */
gs_status store_counts(opt_store *s, int *evaluations, int *points, gs_error *err);

#endif
