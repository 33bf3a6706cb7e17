/*
 * store.c - the SQLite evaluation store of an optimisation run (see
 * store.h for the schema and the safety rules).
 */
#include "optim/store.h"
#include "base/alloc.h"
#include "optim/store_diff.h"

#include <errno.h>
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

struct opt_store {
  sqlite3 *db;
  sqlite3_stmt *find_point;
  sqlite3_stmt *put_point;
  sqlite3_stmt *put_eval;
  sqlite3_stmt *find_eval;
  char hash[17];          /* model hash, 16 hex digits                      */
  char path[1024];
  int busy_ms;
  int opened;             /* 1 once store_open succeeded                   */
  int afresh;             /* 1 when a file held no recorded run and was
                             started over (store_started_afresh)           */
  int models;             /* 1: a store of many models (store_open_models):
                             meta model_hash is STORE_MANY_MODELS, each
                             point carries its own model hash            */
};

/* meta model_hash of a store of many models */
#define STORE_MANY_MODELS "many-models"


static gs_status store_fail(const opt_store *s, sqlite3 *db, int rc, gs_error *err,
                            const char *what)
{
  int prim = rc & 0xff;
  const char *msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  if (prim == SQLITE_BUSY || prim == SQLITE_LOCKED)
    return GS_FAIL(err, GS_ESTORE,
                   "store %s: %s: locked by another process (waited %d ms); is another "
                   "`gesopt optimise` using this run folder?",
                   s->path, what, s->busy_ms);
  /* a damaged store is bad input (exit 2); opening writes nothing before
   * the file has passed the checks, so "unchanged" is true there, and only
   * there */
  if ((prim == SQLITE_NOTADB || prim == SQLITE_CORRUPT) && !s->opened)
    return GS_FAIL(err, GS_EINPUT,
                   "store %s: %s: not a valid evaluation store (corrupt or not an SQLite "
                   "file: %s); it was left unchanged - move it away or choose another --out",
                   s->path, what, msg);
  if (prim == SQLITE_NOTADB || prim == SQLITE_CORRUPT)
    return GS_FAIL(err, GS_ESTORE,
                   "store %s: %s: the store is damaged (%s); this run stopped, and its "
                   "results were not written - move the store away and start afresh",
                   s->path, what, msg);
  return GS_FAIL(err, GS_ESTORE, "store %s: %s: %s", s->path, what, msg);
}

static int exec_sql(sqlite3 *db, const char *sql)
{
  return sqlite3_exec(db, sql, NULL, NULL, NULL);
}

/* One integer from a query, rc SQLITE_OK / SQLITE_ROW semantics hidden. */
static int query_int(sqlite3 *db, const char *sql, long long *out)
{
  sqlite3_stmt *st = NULL;
  int rc = sqlite3_prepare_v2(db, sql, -1, &st, NULL);
  if (rc != SQLITE_OK) return rc;
  rc = sqlite3_step(st);
  if (rc == SQLITE_ROW) {
    *out = sqlite3_column_int64(st, 0);
    rc = SQLITE_OK;
  } else if (rc == SQLITE_DONE) {
    *out = 0;
    rc = SQLITE_OK;
  }
  sqlite3_finalize(st);
  return rc;
}

/* The point columns added after schema version 1 was first written (the
 * spectrum peaks at k f_vc, m/s^2; the travel-stop contact and the largest
 * groove closing, m): a store of version 1 without them gets them when it
 * is opened (add_point_columns), its older points reading NULL (NaN, no
 * contact). */
static const char *const point_extra[][2] = {
  {"peak1", "REAL"}, {"peak2", "REAL"}, {"peak3", "REAL"}, {"peak4", "REAL"}, {"peak5", "REAL"},
  {"travel_stop", "INTEGER"}, {"groove_closing_max", "REAL"}, {"sensor_level_dB", "REAL"},
};
#define POINT_EXTRA_DEFS                                                                        \
  " peak1 REAL, peak2 REAL, peak3 REAL, peak4 REAL, peak5 REAL, travel_stop INTEGER,"          \
  " groove_closing_max REAL, sensor_level_dB REAL"
#define POINT_EXTRA_COLS ", peak1, peak2, peak3, peak4, peak5, travel_stop, groove_closing_max," \
  " sensor_level_dB"

static const char schema_sql[] =
  "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
  "CREATE TABLE runs(id INTEGER PRIMARY KEY AUTOINCREMENT, started TEXT, model_hash TEXT,"
  " schema_version INTEGER, config_json TEXT, resumed INTEGER);"
  "CREATE TABLE evaluations(idx INTEGER PRIMARY KEY, n INTEGER, H_q INTEGER, Hp_q INTEGER,"
  " alpha_q INTEGER, objective REAL, g_stress REAL, g_deflection REAL, g_k_min REAL,"
  " g_k_max REAL, g_fit REAL, g_span REAL, g_gap REAL, g_thickness REAL, k_radial REAL,"
  " deflection REAL, stress_max REAL, feasible INTEGER, status TEXT, wall_s REAL,"
  " UNIQUE(n, H_q, Hp_q, alpha_q));"
  "CREATE TABLE points(n INTEGER, H_q INTEGER, Hp_q INTEGER, alpha_q INTEGER, load REAL,"
  " speed REAL, support INTEGER, model_hash TEXT, level_dB REAL, a_rms REAL,"
  " housing_level_dB REAL, cage_speed_rpm REAL, cage_slip REAL, f_vc REAL,"
  " ges_deflection REAL, beam_stress_max REAL, steady INTEGER, status INTEGER, reason TEXT,"
  " simulated_s REAL, wall_s REAL, windows INTEGER, steps INTEGER, rhs_evals INTEGER,"
  " jac_evals INTEGER, nonlin_fails INTEGER, err_test_fails INTEGER," POINT_EXTRA_DEFS ","
  " PRIMARY KEY(n, H_q, Hp_q, alpha_q, load, speed, support, model_hash));";

#define POINT_COLS "level_dB, a_rms, housing_level_dB, cage_speed_rpm, cage_slip, f_vc," \
  " ges_deflection, beam_stress_max, steady, status, reason, simulated_s, wall_s, windows," \
  " steps, rhs_evals, jac_evals, nonlin_fails, err_test_fails" POINT_EXTRA_COLS

static const char find_point_sql[] =
  "SELECT " POINT_COLS " FROM points WHERE n=?1 AND H_q=?2 AND Hp_q=?3 AND alpha_q=?4"
  " AND load=?5 AND speed=?6 AND support=?7 AND model_hash=?8";
static const char put_point_sql[] =
  "INSERT OR REPLACE INTO points(n, H_q, Hp_q, alpha_q, load, speed, support, model_hash, "
  POINT_COLS ") VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17,?18,?19,"
  "?20,?21,?22,?23,?24,?25,?26,?27,?28,?29,?30,?31,?32,?33,?34,?35)";
static const char put_eval_sql[] =
  "INSERT OR IGNORE INTO evaluations(idx, n, H_q, Hp_q, alpha_q, objective, g_stress,"
  " g_deflection, g_k_min, g_k_max, g_fit, g_span, g_gap, g_thickness, k_radial, deflection,"
  " stress_max, feasible, status, wall_s) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,"
  "?14,?15,?16,?17,?18,?19,?20)";
static const char find_eval_sql[] =
  "SELECT idx, objective, g_stress, g_deflection, g_k_min, g_k_max, g_fit, g_span, g_gap,"
  " g_thickness, k_radial, deflection, stress_max, feasible, status, wall_s FROM evaluations"
  " WHERE n=?1 AND H_q=?2 AND Hp_q=?3 AND alpha_q=?4";

static double col_double(sqlite3_stmt *st, int i)
{
  return sqlite3_column_type(st, i) == SQLITE_NULL ? (double)NAN : sqlite3_column_double(st, i);
}

static void bind_key(sqlite3_stmt *st, const opt_key *k)
{
  sqlite3_bind_int(st, 1, k->n);
  sqlite3_bind_int64(st, 2, (sqlite3_int64)k->H);
  sqlite3_bind_int64(st, 3, (sqlite3_int64)k->Hp);
  sqlite3_bind_int64(st, 4, (sqlite3_int64)k->alpha);
}

static void bind_real(sqlite3_stmt *st, int i, double v)
{
  if (isfinite(v)) sqlite3_bind_double(st, i, v);
  else sqlite3_bind_null(st, i);
}

/* SQLite's integrity check, read only: a store with damaged pages is
 * refused before anything is written to it.  Its first message is quoted. */
static gs_status check_integrity(opt_store *s, gs_error *err)
{
  sqlite3_stmt *st = NULL;
  int rc = sqlite3_prepare_v2(s->db, "PRAGMA integrity_check(8)", -1, &st, NULL);
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "checking its integrity");
  char first[256] = "";
  int rows = 0, ok = 0;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    const unsigned char *t = sqlite3_column_text(st, 0);
    if (rows == 0) {
      snprintf(first, sizeof first, "%s", t ? (const char *)t : "");
      ok = t && strcmp((const char *)t, "ok") == 0;
    }
    rows++;
  }
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) return store_fail(s, s->db, rc, err, "checking its integrity");
  if (ok && rows == 1) return GS_OK;
  return GS_FAIL(err, GS_EINPUT,
                 "store %s: damaged (SQLite's integrity check: %.200s%s); it was left "
                 "unchanged and nothing in its folder was written - move it away or "
                 "choose another --out",
                 s->path, first, rows > 1 ? " ..." : "");
}

/* A new store's schema and meta rows, in one transaction (rolled back on
 * failure). */
static gs_status create_schema(opt_store *s, gs_error *err)
{
  char sql[sizeof schema_sql + 256];
  snprintf(sql, sizeof sql,
           "BEGIN IMMEDIATE;%sPRAGMA user_version=%d;"
           "INSERT INTO meta VALUES('schema_version','%d');"
           "INSERT INTO meta VALUES('model_hash','%s');COMMIT;",
           schema_sql, STORE_SCHEMA_VERSION, STORE_SCHEMA_VERSION,
           s->models ? STORE_MANY_MODELS : s->hash);
  int rc = exec_sql(s->db, sql);
  if (rc != SQLITE_OK) {
    gs_status status = store_fail(s, s->db, rc, err, "creating the schema");
    exec_sql(s->db, "ROLLBACK");
    return status;
  }
  return GS_OK;
}

/* An existing store (schema version already read, read only): refused as
 * bad input unless its schema version and model hash are this gesopt's and
 * this config's; a changed model names the changed config keys (against the
 * config_json of the store's last run). */
static gs_status check_existing(opt_store *s, const char *path, long long version,
                                const char *config_json, gs_error *err)
{
  if (version != STORE_SCHEMA_VERSION)
    return GS_FAIL(err, GS_EINPUT,
                   "store %s: schema version %lld, this gesopt reads version %d; it "
                   "was left unchanged - start a new run with another --out",
                   path, version, STORE_SCHEMA_VERSION);
  sqlite3_stmt *st = NULL;
  int rc = sqlite3_prepare_v2(s->db, "SELECT value FROM meta WHERE key='model_hash'", -1, &st, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_step(st);
  if (rc != SQLITE_ROW) {
    if (rc == SQLITE_DONE) rc = SQLITE_CORRUPT;
    gs_status status = store_fail(s, s->db, rc, err, "reading the model hash");
    sqlite3_finalize(st);
    return status;
  }
  const unsigned char *h = sqlite3_column_text(st, 0);
  const int many = h && strcmp((const char *)h, STORE_MANY_MODELS) == 0;
  int same = h && strcmp((const char *)h, s->models ? STORE_MANY_MODELS : s->hash) == 0;
  char found[64];
  snprintf(found, sizeof found, "%s", h ? (const char *)h : "(none)");
  sqlite3_finalize(st);
  if (same) return GS_OK;
  if (s->models)
    return GS_FAIL(err, GS_EINPUT,
                   "store %s: holds the results of one model (model hash %s: a store of an "
                   "earlier gesopt, which kept one store file per model), not of many; it was "
                   "left unchanged - move it away or choose another --out",
                   path, found);
  if (many)
    return GS_FAIL(err, GS_EINPUT,
                   "store %s: holds the results of many models (a calibration's store), not of "
                   "one; it was left unchanged - choose another --out",
                   path);
  /* say what changed: the config of the store's last run against this one */
  char diff[600] = "", dflt[400] = "";
  sqlite3_stmt *cs = NULL;
  if (config_json &&
      sqlite3_prepare_v2(s->db, "SELECT config_json FROM runs ORDER BY id DESC LIMIT 1", -1,
                         &cs, NULL) == SQLITE_OK &&
      sqlite3_step(cs) == SQLITE_ROW) {
    const unsigned char *old = sqlite3_column_text(cs, 0);
    int n = store_config_diff(old ? (const char *)old : NULL, config_json, 4, diff,
                              sizeof diff);
    if (n > 4) snprintf(diff + strlen(diff), sizeof diff - strlen(diff), "; and %d more", n - 4);
    store_default_change(old ? (const char *)old : NULL, config_json, dflt, sizeof dflt);
  }
  sqlite3_finalize(cs);
  if (dflt[0])
    return GS_FAIL(err, GS_EINPUT,
                   "store %s: was made with another model, the project's earlier "
                   "default: the default model changed: %s; its results do not apply; it "
                   "was left unchanged - start a new run with another --out",
                   path, dflt);
  return GS_FAIL(err, GS_EINPUT,
                 "store %s: was made with another model (model hash %s, this config "
                 "has %s%s%s): its results do not apply; it was left unchanged - "
                 "start a new run with another --out",
                 path, found, s->hash, diff[0] ? "; changed: " : "", diff);
}

/* One row of the runs table for this run (UTC start time, model hash,
 * schema version, config_json or NULL, resumed = must_exist). */
static gs_status record_run(opt_store *s, const char *config_json, int must_exist,
                            gs_error *err)
{
  sqlite3_stmt *st = NULL;
  int rc = sqlite3_prepare_v2(s->db,
                              "INSERT INTO runs(started, model_hash, schema_version, config_json,"
                              " resumed) VALUES(?1, ?2, ?3, ?4, ?5)",
                              -1, &st, NULL);
  if (rc == SQLITE_OK) {
    char when[64];
    time_t now = time(NULL);
    struct tm tmv;
    gmtime_r(&now, &tmv);
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
    sqlite3_bind_text(st, 1, when, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, s->hash, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(st, 3, STORE_SCHEMA_VERSION);
    if (config_json) sqlite3_bind_text(st, 4, config_json, -1, SQLITE_TRANSIENT);
    else sqlite3_bind_null(st, 4);
    sqlite3_bind_int(st, 5, must_exist);
    rc = sqlite3_step(st);
    if (rc == SQLITE_DONE) rc = SQLITE_OK;
  }
  sqlite3_finalize(st);
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "recording the run");
  return GS_OK;
}

/* The four statements of the store's lookups and inserts. */
static gs_status prepare_statements(opt_store *s, gs_error *err)
{
  int rc = sqlite3_prepare_v2(s->db, find_point_sql, -1, &s->find_point, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_prepare_v2(s->db, put_point_sql, -1, &s->put_point, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_prepare_v2(s->db, put_eval_sql, -1, &s->put_eval, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_prepare_v2(s->db, find_eval_sql, -1, &s->find_eval, NULL);
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "preparing statements");
  return GS_OK;
}

/* The columns of point_extra that the points table lacks (a store of
 * schema version 1 written before them), added in one transaction. */
static gs_status add_point_columns(opt_store *s, gs_error *err)
{
  const size_t n = sizeof point_extra / sizeof point_extra[0];
  int have[sizeof point_extra / sizeof point_extra[0]] = {0};
  sqlite3_stmt *st = NULL;
  int rc = sqlite3_prepare_v2(s->db, "PRAGMA table_info(points)", -1, &st, NULL);
  while (rc == SQLITE_OK && (rc = sqlite3_step(st)) == SQLITE_ROW) {
    const char *name = (const char *)sqlite3_column_text(st, 1);
    for (size_t i = 0; name && i < n; i++)
      if (strcmp(name, point_extra[i][0]) == 0) have[i] = 1;
    rc = SQLITE_OK;
  }
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE && rc != SQLITE_OK)
    return store_fail(s, s->db, rc, err, "reading the points' columns");
  int missing = 0;
  for (size_t i = 0; i < n; i++) missing += !have[i];
  if (!missing) return GS_OK;
  rc = exec_sql(s->db, "BEGIN IMMEDIATE");
  for (size_t i = 0; i < n && rc == SQLITE_OK; i++) {
    if (have[i]) continue;
    char sql[128];
    snprintf(sql, sizeof sql, "ALTER TABLE points ADD COLUMN %s %s", point_extra[i][0],
             point_extra[i][1]);
    rc = exec_sql(s->db, sql);
  }
  if (rc == SQLITE_OK) rc = exec_sql(s->db, "COMMIT");
  if (rc != SQLITE_OK) {
    gs_status e = store_fail(s, s->db, rc, err, "adding the points' new columns");
    exec_sql(s->db, "ROLLBACK");
    return e;
  }
  return GS_OK;
}

/* 1 when the open database holds no recorded run: no table, or only this
 * schema's tables (a subset of them: a creation cut short) with no row in
 * runs, evaluations or points - what a kill or a full disk while the store
 * was being created leaves (the schema and the run's row are two
 * transactions).  Such a file stands for no run: a fresh
 * run and a resume both start it over (nothing in it can be lost).  Any
 * other table, or a query that fails (a damaged or foreign file), is 0:
 * the checks that follow refuse it as before. */
static int holds_no_run(sqlite3 *db)
{
  static const char *const ours[] = {"meta", "runs", "evaluations", "points", "sqlite_sequence"};
  sqlite3_stmt *st = NULL;
  if (sqlite3_prepare_v2(db, "SELECT name FROM sqlite_master WHERE type='table'", -1, &st, NULL) !=
      SQLITE_OK)
    return 0;
  int only_ours = 1, has_runs = 0, has_eval = 0, has_points = 0, rc;
  while (only_ours && (rc = sqlite3_step(st)) == SQLITE_ROW) {
    const char *name = (const char *)sqlite3_column_text(st, 0);
    int known = 0;
    for (size_t i = 0; name && i < sizeof ours / sizeof ours[0]; i++)
      if (strcmp(name, ours[i]) == 0) known = 1;
    only_ours = known;
    if (known && strcmp(name, "runs") == 0) has_runs = 1;
    if (known && strcmp(name, "evaluations") == 0) has_eval = 1;
    if (known && strcmp(name, "points") == 0) has_points = 1;
  }
  sqlite3_finalize(st);
  if (!only_ours) return 0;
  long long n = 0;
  if (has_runs && (query_int(db, "SELECT count(*) FROM runs", &n) != SQLITE_OK || n > 0))
    return 0;
  if (has_eval && (query_int(db, "SELECT count(*) FROM evaluations", &n) != SQLITE_OK || n > 0))
    return 0;
  if (has_points && (query_int(db, "SELECT count(*) FROM points", &n) != SQLITE_OK || n > 0))
    return 0;
  return 1;
}

/* Remove the store file at path and its journals (a file that holds no
 * run, holds_no_run); 0 or the errno of the first removal that failed. */
static int remove_store_files(const char *path)
{
  static const char *const suffix[] = {"", "-wal", "-shm", "-journal"};
  char name[1100];
  for (size_t i = 0; i < sizeof suffix / sizeof suffix[0]; i++) {
    snprintf(name, sizeof name, "%s%s", path, suffix[i]);
    if (unlink(name) != 0 && errno != ENOENT) return errno;
  }
  return 0;
}

/* The file at path opened (created when absent; refused when absent and
 * must_exist) and made this run's store: read-only probe and checks first,
 * then the WAL journal, the run's row and the statements.  A file that
 * holds no recorded run (holds_no_run) is started over, whatever
 * must_exist says.  On failure s is as far as it got (the caller destroys
 * it). */
static gs_status open_checked(opt_store *s, const char *path, int must_exist,
                              const char *config_json, int busy_ms, gs_error *err)
{
  gs_status status;
  const int exists = access(path, F_OK) == 0;
  if (must_exist && !exists)
    return GS_FAIL(err, GS_EINPUT, "store %s: not found: nothing to resume", path);
  int rc = sqlite3_open_v2(path, &s->db, SQLITE_OPEN_READWRITE | (exists ? 0 : SQLITE_OPEN_CREATE),
                           NULL);
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "open");
  sqlite3_extended_result_codes(s->db, 1);
  sqlite3_busy_timeout(s->db, busy_ms);
  /* a refused file must stay as it was: no checkpoint of a leftover WAL
   * into it when it is closed (set back once the checks have passed) */
  sqlite3_db_config(s->db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, (int *)NULL);

  if (exists && holds_no_run(s->db)) {
    /* left by a start that was cut short: it stands for no run */
    sqlite3_close(s->db);
    s->db = NULL;
    int e = remove_store_files(path);
    if (e)
      return GS_FAIL(err, GS_EIO, "store %s: holds no recorded run but cannot be removed: %s",
                     path, strerror(e));
    s->afresh = 1;
    rc = sqlite3_open_v2(path, &s->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, NULL);
    if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "open");
    sqlite3_extended_result_codes(s->db, 1);
    sqlite3_busy_timeout(s->db, busy_ms);
    must_exist = 0;
  } else if (exists && !must_exist) {
    return GS_FAIL(err, GS_EINPUT,
                   "store %s: already exists; pass --resume to continue that run or "
                   "choose another --out",
                   path);
  }

  /* read-only probe: nothing is written until the file is known to be ours */
  long long ntables = 0, version = 0;
  rc = query_int(s->db, "SELECT count(*) FROM sqlite_master WHERE type='table'", &ntables);
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "reading the schema");
  rc = query_int(s->db, "PRAGMA user_version", &version);
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "reading the schema version");
  if (ntables == 0) {
    if ((status = create_schema(s, err)) != GS_OK) return status;
  } else {
    if ((status = check_existing(s, path, version, config_json, err)) != GS_OK) return status;
  }
  if (ntables > 0 && (status = check_integrity(s, err)) != GS_OK) return status;
  sqlite3_db_config(s->db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 0, (int *)NULL);
  rc = exec_sql(s->db, "PRAGMA journal_mode=WAL");
  if (rc == SQLITE_OK) rc = exec_sql(s->db, "PRAGMA synchronous=NORMAL");
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "setting the journal");
  if ((status = add_point_columns(s, err)) != GS_OK) return status;
  if ((status = record_run(s, config_json, must_exist, err)) != GS_OK) return status;
  return prepare_statements(s, err);
}

char *store_last_config(const char *path)
{
  sqlite3 *db = NULL;
  char *out = NULL;
  /* reading a WAL database makes its -shm (and an empty -wal): removed
   * again when they were not there, so the file is left as found */
  char wal[1100], shm[1100];
  snprintf(wal, sizeof wal, "%s-wal", path);
  snprintf(shm, sizeof shm, "%s-shm", path);
  const int had_wal = access(wal, F_OK) == 0, had_shm = access(shm, F_OK) == 0;
  if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK) {
    sqlite3_busy_timeout(db, STORE_BUSY_MS);
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(db,
                           "SELECT config_json FROM runs WHERE config_json IS NOT NULL "
                           "ORDER BY id DESC LIMIT 1",
                           -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      const char *t = (const char *)sqlite3_column_text(st, 0);
      if (t) {
        size_t n = strlen(t);
        out = gs_malloc(n + 1);
        if (out) memcpy(out, t, n + 1);
      }
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  if (!had_wal) {
    struct stat sb;
    if (stat(wal, &sb) == 0 && sb.st_size == 0) unlink(wal);
  }
  if (!had_shm) unlink(shm);
  return out;
}

int store_started_afresh(const opt_store *s)
{
  return s ? s->afresh : 0;
}

static gs_status open_store(const char *path, int must_exist, unsigned long long model_hash,
                            int models, const char *config_json, int busy_ms, opt_store **out,
                            gs_error *err)
{
  *out = NULL;
  opt_store *s = gs_calloc(1, sizeof *s);
  if (!s) return GS_FAIL(err, GS_ENOMEM, "store: out of memory");
  s->models = models;
  snprintf(s->path, sizeof s->path, "%s", path);
  snprintf(s->hash, sizeof s->hash, "%016llx", model_hash);
  s->busy_ms = busy_ms;
  /* a refused store is left as found: the WAL index and log that reading
   * a WAL database creates are removed again when they were not there */
  char wal[1100], shm[1100];
  snprintf(wal, sizeof wal, "%s-wal", path);
  snprintf(shm, sizeof shm, "%s-shm", path);
  const int had_wal = access(wal, F_OK) == 0, had_shm = access(shm, F_OK) == 0;

  gs_status status = open_checked(s, path, must_exist, config_json, busy_ms, err);
  if (status != GS_OK) {
    store_destroy(s);
    if (!had_wal) {
      struct stat sb;
      if (stat(wal, &sb) == 0 && sb.st_size == 0) unlink(wal);
    }
    if (!had_shm) unlink(shm);
    return status;
  }
  s->opened = 1;
  *out = s;
  return GS_OK;
}

gs_status store_open(const char *path, int must_exist, unsigned long long model_hash,
                     const char *config_json, int busy_ms, opt_store **out, gs_error *err)
{
  return open_store(path, must_exist, model_hash, 0, config_json, busy_ms, out, err);
}

gs_status store_open_models(const char *path, int must_exist, unsigned long long model_hash,
                            const char *config_json, int busy_ms, opt_store **out,
                            gs_error *err)
{
  return open_store(path, must_exist, model_hash, 1, config_json, busy_ms, out, err);
}

void store_destroy(opt_store *s)
{
  if (!s) return;
  sqlite3_finalize(s->find_point);
  sqlite3_finalize(s->put_point);
  sqlite3_finalize(s->put_eval);
  sqlite3_finalize(s->find_eval);
  sqlite3_close(s->db);
  gs_free(s);
}

gs_status store_find_point(opt_store *s, const opt_key *key, double load, double speed,
                           int support, store_point *out, int *found, gs_error *err)
{
  sqlite3_stmt *st = s->find_point;
  *found = 0;
  sqlite3_reset(st);
  sqlite3_clear_bindings(st);
  bind_key(st, key);
  sqlite3_bind_double(st, 5, load);
  sqlite3_bind_double(st, 6, speed);
  sqlite3_bind_int(st, 7, support);
  sqlite3_bind_text(st, 8, s->hash, -1, SQLITE_STATIC);
  int rc = sqlite3_step(st);
  if (rc == SQLITE_DONE) {
    sqlite3_reset(st);
    return GS_OK;
  }
  if (rc != SQLITE_ROW) {
    gs_status e = store_fail(s, s->db, rc, err, "reading a point");
    sqlite3_reset(st);
    return e;
  }
  memset(out, 0, sizeof *out);
  out->key = *key;
  out->load = load;
  out->speed = speed;
  out->support = support;
  sim_result *r = &out->r;
  r->level_dB = col_double(st, 0);
  r->a_rms = col_double(st, 1);
  r->housing_level_dB = col_double(st, 2);
  r->cage_speed_rpm = col_double(st, 3);
  r->cage_slip = col_double(st, 4);
  r->f_vc = col_double(st, 5);
  r->ges_deflection = col_double(st, 6);
  r->beam_stress_max = col_double(st, 7);
  r->steady = sqlite3_column_int(st, 8);
  r->status = (gs_status)sqlite3_column_int(st, 9);
  const unsigned char *reason = sqlite3_column_text(st, 10);
  snprintf(r->reason, sizeof r->reason, "%s", reason ? (const char *)reason : "");
  r->simulated_s = col_double(st, 11);
  out->wall_s = col_double(st, 12);
  r->wall_s = out->wall_s;
  r->windows = sqlite3_column_int(st, 13);
  r->steps = (long)sqlite3_column_int64(st, 14);
  r->rhs_evals = (long)sqlite3_column_int64(st, 15);
  r->jac_evals = (long)sqlite3_column_int64(st, 16);
  r->nonlin_fails = (long)sqlite3_column_int64(st, 17);
  r->err_test_fails = (long)sqlite3_column_int64(st, 18);
  for (int k = 0; k < SIM_PEAKS; k++) r->peaks[k] = col_double(st, 19 + k);
  r->travel_stop_contact = sqlite3_column_int(st, 24);
  r->groove_closing_max = col_double(st, 25);
  /* the sensor's level: NULL for a config without a sensor section (its
   * hash is another store's) and for the points of an older store */
  r->sensor_level_dB = col_double(st, 26);
  r->has_sensor = sqlite3_column_type(st, 26) != SQLITE_NULL;
  r->sensor_a_rms = (double)NAN; /* not stored: the level is */
  sqlite3_reset(st);
  *found = 1;
  return GS_OK;
}

gs_status store_put_points(opt_store *s, const store_point *pts, int count, gs_error *err)
{
  if (count <= 0) return GS_OK;
  int rc = exec_sql(s->db, "BEGIN IMMEDIATE");
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "starting a transaction");
  sqlite3_stmt *st = s->put_point;
  for (int i = 0; i < count && rc == SQLITE_OK; i++) {
    const store_point *p = &pts[i];
    const sim_result *r = &p->r;
    sqlite3_reset(st);
    sqlite3_clear_bindings(st);
    bind_key(st, &p->key);
    sqlite3_bind_double(st, 5, p->load);
    sqlite3_bind_double(st, 6, p->speed);
    sqlite3_bind_int(st, 7, p->support);
    sqlite3_bind_text(st, 8, s->hash, -1, SQLITE_STATIC);
    bind_real(st, 9, r->level_dB);
    bind_real(st, 10, r->a_rms);
    bind_real(st, 11, r->housing_level_dB);
    bind_real(st, 12, r->cage_speed_rpm);
    bind_real(st, 13, r->cage_slip);
    bind_real(st, 14, r->f_vc);
    bind_real(st, 15, r->ges_deflection);
    bind_real(st, 16, r->beam_stress_max);
    sqlite3_bind_int(st, 17, r->steady);
    sqlite3_bind_int(st, 18, (int)r->status);
    sqlite3_bind_text(st, 19, r->reason, -1, SQLITE_TRANSIENT);
    bind_real(st, 20, r->simulated_s);
    bind_real(st, 21, p->wall_s);
    sqlite3_bind_int(st, 22, r->windows);
    sqlite3_bind_int64(st, 23, r->steps);
    sqlite3_bind_int64(st, 24, r->rhs_evals);
    sqlite3_bind_int64(st, 25, r->jac_evals);
    sqlite3_bind_int64(st, 26, r->nonlin_fails);
    sqlite3_bind_int64(st, 27, r->err_test_fails);
    for (int k = 0; k < SIM_PEAKS; k++) bind_real(st, 28 + k, r->peaks[k]);
    sqlite3_bind_int(st, 33, r->travel_stop_contact);
    bind_real(st, 34, r->groove_closing_max);
    bind_real(st, 35, r->has_sensor ? r->sensor_level_dB : (double)NAN);
    rc = sqlite3_step(st);
    if (rc == SQLITE_DONE) rc = SQLITE_OK;
  }
  sqlite3_reset(st);
  if (rc == SQLITE_OK) rc = exec_sql(s->db, "COMMIT");
  if (rc != SQLITE_OK) {
    gs_status e = store_fail(s, s->db, rc, err, "writing points");
    exec_sql(s->db, "ROLLBACK");
    return e;
  }
  return GS_OK;
}

gs_status store_put_eval(opt_store *s, const store_eval *e, gs_error *err)
{
  sqlite3_stmt *st = s->put_eval;
  sqlite3_reset(st);
  sqlite3_clear_bindings(st);
  sqlite3_bind_int(st, 1, e->index);
  sqlite3_bind_int(st, 2, e->key.n);
  sqlite3_bind_int64(st, 3, (sqlite3_int64)e->key.H);
  sqlite3_bind_int64(st, 4, (sqlite3_int64)e->key.Hp);
  sqlite3_bind_int64(st, 5, (sqlite3_int64)e->key.alpha);
  bind_real(st, 6, e->objective);
  for (int i = 0; i < CON_STORED; i++) {
    if (e->con.set[i]) bind_real(st, 7 + i, e->con.g[i]);
    else sqlite3_bind_null(st, 7 + i);
  }
  if (e->con.static_done) {
    bind_real(st, 15, e->con.st.k_radial);
    bind_real(st, 16, e->con.st.deflection);
    bind_real(st, 17, e->con.st.stress_max);
  }
  sqlite3_bind_int(st, 18, e->feasible);
  sqlite3_bind_text(st, 19, e->status, -1, SQLITE_TRANSIENT);
  bind_real(st, 20, e->wall_s);
  int rc = sqlite3_step(st);
  sqlite3_reset(st);
  if (rc != SQLITE_DONE) return store_fail(s, s->db, rc, err, "writing an evaluation");
  return GS_OK;
}

gs_status store_find_eval(opt_store *s, const opt_key *key, store_eval *out, int *found,
                          gs_error *err)
{
  sqlite3_stmt *st = s->find_eval;
  *found = 0;
  sqlite3_reset(st);
  sqlite3_clear_bindings(st);
  bind_key(st, key);
  int rc = sqlite3_step(st);
  if (rc == SQLITE_DONE) {
    sqlite3_reset(st);
    return GS_OK;
  }
  if (rc != SQLITE_ROW) {
    gs_status e = store_fail(s, s->db, rc, err, "reading an evaluation");
    sqlite3_reset(st);
    return e;
  }
  memset(out, 0, sizeof *out);
  out->key = *key;
  out->index = sqlite3_column_int(st, 0);
  out->objective = col_double(st, 1);
  out->con.feasible = 1;
  for (int i = 0; i < CON_STORED; i++) {
    out->con.set[i] = sqlite3_column_type(st, 2 + i) != SQLITE_NULL;
    out->con.g[i] = out->con.set[i] ? sqlite3_column_double(st, 2 + i) : 0.0;
  }
  out->con.static_done = sqlite3_column_type(st, 10) != SQLITE_NULL;
  out->con.st.k_radial = col_double(st, 10);
  out->con.st.deflection = col_double(st, 11);
  out->con.st.stress_max = col_double(st, 12);
  out->feasible = sqlite3_column_int(st, 13);
  out->con.feasible = out->feasible;
  const unsigned char *txt = sqlite3_column_text(st, 14);
  snprintf(out->status, sizeof out->status, "%s", txt ? (const char *)txt : "");
  out->wall_s = col_double(st, 15);
  sqlite3_reset(st);
  *found = 1;
  return GS_OK;
}

gs_status store_counts(opt_store *s, int *evaluations, int *points, gs_error *err)
{
  long long ne = 0, np = 0;
  int rc = query_int(s->db, "SELECT count(*) FROM evaluations", &ne);
  if (rc == SQLITE_OK) rc = query_int(s->db, "SELECT count(*) FROM points", &np);
  if (rc != SQLITE_OK) return store_fail(s, s->db, rc, err, "counting");
  *evaluations = (int)ne;
  *points = (int)np;
  return GS_OK;
}
