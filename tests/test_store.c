/*
 * test_store.c - the SQLite evaluation store: round trip (bit-exact doubles),
 * refusal of another model hash and schema version, a corrupt file left
 * unchanged, a locked store, an existing store without --resume.
 */
#include <criterion/criterion.h>

#include "optim/store.h"

#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char *store_tmp(char *path, size_t len)
{
  char *t = strdup("/tmp/gesopt_store_XXXXXX");
  cr_assert_not_null(mkdtemp(t));
  snprintf(path, len, "%s/store.sqlite", t);
  return t;
}

static store_point sample_point(void)
{
  store_point p;
  memset(&p, 0, sizeof p);
  opt_design d = {23, 0.4312e-3, 0.9187e-3, 2.7183 * M_PI / 180.0};
  p.key = design_key(&d);
  p.load = 1234.5678;
  p.speed = 1047.1975511965977;
  p.support = SUPPORT_GES;
  p.r.steady = 1;
  p.r.level_dB = 71.234567890123456;
  p.r.a_rms = 0.0357;
  p.r.cage_slip = 0.0431;
  p.r.f_vc = 1461.25;
  p.r.steps = 123457;
  p.r.rhs_evals = 999331;
  snprintf(p.r.reason, sizeof p.r.reason, "steady after 4 windows");
  p.wall_s = 12.75;
  return p;
}

Test(store_roundtrip, points_and_evaluations)
{
  char path[512];
  char *dir = store_tmp(path, sizeof path);
  opt_store *s = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, 0, 0xfeedfacecafebeefULL, "{}", 1000, &s, &e), GS_OK, "%s",
               e.msg);
  store_point p = sample_point();
  store_point q = p;
  q.support = SUPPORT_RIGID;
  memset(&q.key, 0, sizeof q.key);
  q.r.level_dB = 80.5;
  store_point two[2] = {p, q};
  cr_assert_eq(store_put_points(s, two, 2, &e), GS_OK, "%s", e.msg);
  store_eval ev;
  memset(&ev, 0, sizeof ev);
  ev.index = 7;
  ev.key = p.key;
  ev.objective = 72.000000000000114;
  ev.con.set[CON_STRESS] = 1;
  ev.con.g[CON_STRESS] = -0.123456789;
  ev.con.static_done = 1;
  ev.con.st.k_radial = 1.2345e7;
  ev.feasible = 1;
  snprintf(ev.status, sizeof ev.status, "ok");
  cr_assert_eq(store_put_eval(s, &ev, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(store_put_eval(s, &ev, &e), GS_OK, "a repeated key is ignored");
  store_destroy(s);

  cr_assert_eq(store_open(path, 1, 0xfeedfacecafebeefULL, "{}", 1000, &s, &e), GS_OK, "%s", e.msg);
  store_point r;
  int found = 0;
  cr_assert_eq(store_find_point(s, &p.key, p.load, p.speed, SUPPORT_GES, &r, &found, &e), GS_OK);
  cr_assert_eq(found, 1);
  cr_assert_eq(r.r.level_dB, p.r.level_dB, "bit-exact level");
  cr_assert_eq(r.r.a_rms, p.r.a_rms);
  cr_assert_eq(r.r.f_vc, p.r.f_vc);
  cr_assert_eq(r.r.steps, p.r.steps);
  cr_assert_eq(r.r.rhs_evals, p.r.rhs_evals);
  cr_assert_eq(r.r.steady, 1);
  cr_assert_eq(r.wall_s, 12.75);
  cr_assert_str_eq(r.r.reason, "steady after 4 windows");
  cr_assert(isnan(r.r.housing_level_dB) || r.r.housing_level_dB == 0.0);
  /* another speed, support or key: absent */
  cr_assert_eq(store_find_point(s, &p.key, p.load, p.speed * 1.0000001, SUPPORT_GES, &r, &found,
                                &e), GS_OK);
  cr_assert_eq(found, 0);
  cr_assert_eq(store_find_point(s, &q.key, q.load, q.speed, SUPPORT_RIGID, &r, &found, &e), GS_OK);
  cr_assert_eq(found, 1);
  cr_assert_eq(r.r.level_dB, 80.5);
  store_eval got;
  cr_assert_eq(store_find_eval(s, &p.key, &got, &found, &e), GS_OK);
  cr_assert_eq(found, 1);
  cr_assert_eq(got.index, 7);
  cr_assert_eq(got.objective, 72.000000000000114);
  cr_assert_eq(got.con.set[CON_STRESS], 1);
  cr_assert_eq(got.con.set[CON_DEFLECTION], 0);
  cr_assert_eq(got.con.g[CON_STRESS], -0.123456789);
  cr_assert_eq(got.con.st.k_radial, 1.2345e7);
  int ne = 0, np = 0;
  cr_assert_eq(store_counts(s, &ne, &np, &e), GS_OK);
  cr_assert_eq(ne, 1);
  cr_assert_eq(np, 2);
  store_destroy(s);
  free(dir);
}

Test(store_refuse, other_model_hash_and_schema)
{
  char path[512];
  char *dir = store_tmp(path, sizeof path);
  opt_store *s = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, 0, 0x1111222233334444ULL, NULL, 1000, &s, &e), GS_OK);
  store_destroy(s);
  cr_assert_eq(store_open(path, 1, 0x1111222233334445ULL, NULL, 1000, &s, &e), GS_EINPUT);
  cr_assert_null(s);
  cr_assert(strstr(e.msg, "another model"), "%s", e.msg);
  cr_assert(strstr(e.msg, "1111222233334444"), "%s", e.msg);
  /* an existing store is not silently reused without --resume */
  cr_assert_eq(store_open(path, 0, 0x1111222233334444ULL, NULL, 1000, &s, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "--resume"), "%s", e.msg);
  /* resume of nothing */
  char none[600];
  snprintf(none, sizeof none, "%s/none.sqlite", dir);
  cr_assert_eq(store_open(none, 1, 1ULL, NULL, 1000, &s, &e), GS_EINPUT);
  /* another schema version */
  sqlite3 *db = NULL;
  cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
  cr_assert_eq(sqlite3_exec(db, "PRAGMA user_version=99", NULL, NULL, NULL), SQLITE_OK);
  sqlite3_close(db);
  cr_assert_eq(store_open(path, 1, 0x1111222233334444ULL, NULL, 1000, &s, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "schema version 99"), "%s", e.msg);
  free(dir);
}

Test(store_corrupt, garbage_file_refused_and_unchanged)
{
  char path[512];
  char *dir = store_tmp(path, sizeof path);
  unsigned char junk[4096];
  unsigned x = 2463534242u;
  for (size_t i = 0; i < sizeof junk; i++) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    junk[i] = (unsigned char)(x & 0xff);
  }
  FILE *f = fopen(path, "wb");
  cr_assert_not_null(f);
  cr_assert_eq(fwrite(junk, 1, sizeof junk, f), sizeof junk);
  fclose(f);
  opt_store *s = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, 1, 42ULL, NULL, 500, &s, &e), GS_EINPUT);
  cr_assert_null(s);
  cr_assert(strstr(e.msg, "not a valid evaluation store"), "%s", e.msg);
  cr_assert(strstr(e.msg, "left unchanged"), "%s", e.msg);
  unsigned char back[sizeof junk + 16];
  f = fopen(path, "rb");
  cr_assert_not_null(f);
  size_t n = fread(back, 1, sizeof back, f);
  fclose(f);
  cr_assert_eq(n, sizeof junk, "size changed: %zu", n);
  cr_assert_eq(memcmp(back, junk, sizeof junk), 0, "file contents changed");
  char wal[600];
  snprintf(wal, sizeof wal, "%s-wal", path);
  cr_assert_neq(access(wal, F_OK), 0, "a WAL file was created next to the corrupt store");
  free(dir);
}

Test(store_locked, busy_then_clear_error)
{
  char path[512];
  char *dir = store_tmp(path, sizeof path);
  opt_store *s = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, 0, 7ULL, NULL, 1000, &s, &e), GS_OK);
  store_destroy(s);
  sqlite3 *db = NULL;
  cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
  cr_assert_eq(sqlite3_exec(db, "BEGIN EXCLUSIVE", NULL, NULL, NULL), SQLITE_OK);
  cr_assert_eq(store_open(path, 1, 7ULL, NULL, 150, &s, &e), GS_ESTORE);
  cr_assert(strstr(e.msg, "locked"), "%s", e.msg);
  sqlite3_exec(db, "ROLLBACK", NULL, NULL, NULL);
  sqlite3_close(db);
  /* nothing lost: the store opens once the lock is gone */
  cr_assert_eq(store_open(path, 1, 7ULL, NULL, 150, &s, &e), GS_OK, "%s", e.msg);
  store_destroy(s);
  free(dir);
}

/* A store made under the project's earlier default form (modal / beam,
 * model revision 2) opened by a config that now resolves to the default
 * quasi_static / seed: refused as another model, and the message says
 * that the default model changed and which keys; a store of a config that
 * chose another form itself gets the plain "changed:" list instead. */
Test(store_refuse, earlier_default_model_is_named)
{
  char path[512];
  char *dir = store_tmp(path, sizeof path);
  static const char old_cfg[] =
      "{\"ring\": {\"flexure\": \"modal\"}, \"ges\": {\"coupling\": \"beam\"}}";
  static const char new_cfg[] =
      "{\"ring\": {\"flexure\": \"quasi_static\"}, \"ges\": {\"coupling\": \"seed\"}}";
  static const char other_cfg[] =
      "{\"ring\": {\"flexure\": \"modal\"}, \"ges\": {\"coupling\": \"radial\"}}";
  opt_store *s = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, 0, 0x2222ULL, old_cfg, 1000, &s, &e), GS_OK, "%s", e.msg);
  store_destroy(s);
  cr_assert_eq(store_open(path, 1, 0x3333ULL, new_cfg, 1000, &s, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "another model"), "%s", e.msg);
  cr_assert(strstr(e.msg, "default model changed"), "%s", e.msg);
  cr_assert(strstr(e.msg, "ring.flexure modal -> quasi_static"), "%s", e.msg);
  cr_assert(strstr(e.msg, "ges.coupling beam -> seed"), "%s", e.msg);
  cr_assert_eq(store_open(path, 1, 0x4444ULL, other_cfg, 1000, &s, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "another model") && !strstr(e.msg, "default model changed"), "%s",
            e.msg);
  free(dir);
}

/* A store of many models (store_open_models, a calibration's): one file,
 * each model's points found under its own hash only; the sensor's level
 * round-trips (NULL, i.e. no sensor, for a point without one); a store of
 * one model and a store of many refuse each other's opener, unchanged. */
Test(store_models, many_models_in_one_file)
{
  char path[512];
  char *dir = store_tmp(path, sizeof path);
  opt_store *s = NULL;
  gs_error e;
  const unsigned long long h1 = 0x0123456789abcdefULL, h2 = 0x0123456789abcdeeULL;
  store_point p = sample_point();
  cr_assert_eq(store_open_models(path, 0, h1, "{\"a\":1}", 1000, &s, &e), GS_OK, "%s", e.msg);
  p.r.has_sensor = 1;
  p.r.sensor_level_dB = 47.318215;
  cr_assert_eq(store_put_points(s, &p, 1, &e), GS_OK, "%s", e.msg);
  store_destroy(s);
  cr_assert_eq(store_open_models(path, 1, h2, "{\"a\":2}", 1000, &s, &e), GS_OK, "%s", e.msg);
  store_point r;
  int found = 1;
  cr_assert_eq(store_find_point(s, &p.key, p.load, p.speed, SUPPORT_GES, &r, &found, &e), GS_OK);
  cr_assert_eq(found, 0, "h1's point served to h2");
  store_point q = p;
  q.r.level_dB = 69.5;
  q.r.has_sensor = 0;
  cr_assert_eq(store_put_points(s, &q, 1, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(store_find_point(s, &p.key, p.load, p.speed, SUPPORT_GES, &r, &found, &e), GS_OK);
  cr_assert_eq(found, 1);
  cr_assert_eq(r.r.level_dB, 69.5);
  cr_assert_eq(r.r.has_sensor, 0);
  cr_assert(isnan(r.r.sensor_level_dB));
  int ne = 0, np = 0;
  cr_assert_eq(store_counts(s, &ne, &np, &e), GS_OK);
  cr_assert_eq(np, 2, "both models' points in the one file");
  store_destroy(s);
  cr_assert_eq(store_open_models(path, 1, h1, NULL, 1000, &s, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(store_find_point(s, &p.key, p.load, p.speed, SUPPORT_GES, &r, &found, &e), GS_OK);
  cr_assert_eq(found, 1);
  cr_assert_eq(r.r.level_dB, p.r.level_dB);
  cr_assert_eq(r.r.has_sensor, 1);
  cr_assert_eq(r.r.sensor_level_dB, 47.318215);
  store_destroy(s);
  /* the one-model opener refuses it, and the many-model opener a one-model store */
  cr_assert_eq(store_open(path, 1, h1, NULL, 1000, &s, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "many models"), "%s", e.msg);
  char one[600];
  snprintf(one, sizeof one, "%s/one.sqlite", dir);
  cr_assert_eq(store_open(one, 0, h1, NULL, 1000, &s, &e), GS_OK, "%s", e.msg);
  store_destroy(s);
  cr_assert_eq(store_open_models(one, 1, h1, NULL, 1000, &s, &e), GS_EINPUT);
  cr_assert(strstr(e.msg, "one model") && strstr(e.msg, "0123456789abcdef"), "%s", e.msg);
  free(dir);
}
