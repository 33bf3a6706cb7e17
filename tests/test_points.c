/*
 * test_points.c - the point-evaluation service (optim/points.h) that the
 * optimiser (optim/eval.c) and every study (studies/engine.c) answer their
 * points through, with an analytic evaluator that counts its runs:
 *   - a failed point (the evaluator's GS_ESOLVER) is stored with its status
 *     and reason and served with them, never run again; a store hit gives
 *     the run's doubles to the bit; equal items run once;
 *   - a run that failed for a reason of the run (GS_ENOMEM) is no result:
 *     not stored, not answered, the call fails naming the point;
 *   - the cancel flag, set before the call or stopping a run half-way,
 *     leaves the points unanswered and unstored;
 *   - one store between the two callers: the optimiser serves a study's
 *     points (its failed one too) and a study the optimiser's, with the
 *     same doubles and statuses and no run.
 */
#include <criterion/criterion.h>

#include "helpers.h"
#include "io/config.h"
#include "optim/opt.h"
#include "optim/points.h"
#include "optim/store.h"
#include "optim/testfn.h"
#include "studies/study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define FAIL_MSG "test: CVode failed at t = 0.0137 s"

/* ---- helpers ---------------------------------------------------------------- */

typedef struct pt_ctx {
  int calls;               /* runs (atomic)                                   */
  gs_status fault;         /* != GS_OK: the run at fault_speed fails with it  */
  double fault_speed;      /* rad/s                                           */
  double intr_speed;       /* > 0: the run at this speed stops as sim_run does
                              when the cancel flag is set (r->status GS_EINTR) */
  double nst_speed;        /* > 0: the run at this speed ends without a steady
                              state, as sim_run records it (GS_OK returned,
                              r->status GS_ENOTSTEADY) */
} pt_ctx;

/* A smooth analytic level; every GES point at 1000 rad/s or faster fails
 * with GS_ESOLVER returned (a result failure, par_is_result_failure). */
static gs_status pt_point(void *ctx, const gs_params *p, sim_result *r, gs_error *err)
{
  pt_ctx *c = ctx;
#pragma omp atomic
  c->calls++;
  memset(r, 0, sizeof *r);
  if (c->fault != GS_OK && p->operating.speed == c->fault_speed)
    return GS_FAIL(err, c->fault, "test: no memory for the run");
  if (p->operating.speed == c->intr_speed) {
    r->status = GS_EINTR;
    snprintf(r->reason, sizeof r->reason, "interrupted");
    return GS_OK;
  }
  if (p->operating.speed == c->nst_speed) {
    r->status = GS_ENOTSTEADY;
    r->level_dB = (double)NAN;
    snprintf(r->reason, sizeof r->reason, "test: no steady state in 40 revolutions");
    return GS_OK;
  }
  if (p->model.support == SUPPORT_GES && p->operating.speed >= 1000.0)
    return GS_FAIL(err, GS_ESOLVER, FAIL_MSG);
  double L = 63.17 + 2.3 * log10(p->operating.radial_load) + 1.13e-3 * p->operating.speed;
  if (p->model.support == SUPPORT_GES)
    L += 0.71 * sin(p->ges.arc_count) + 1.9e3 * p->ges.beam_thickness - 0.37;
  r->steady = 1;
  r->level_dB = L;
  r->housing_level_dB = L - 4.61;
  r->a_rms = 9.81e-3 * pow(10.0, L / 20.0);
  r->f_vc = 1461.37;
  r->cage_slip = 0.0213;
  for (int k = 0; k < SIM_PEAKS; k++) r->peaks[k] = 0.313 / (k + 1.7);
  return GS_OK;
}

/* The design, envelope and constraints of test_reliability's failure
 * tests: feasible under testfn_static, points 1000 N / 800 rad/s (weight
 * 1) and 1500 N / 1200 rad/s (weight 3). */
static void pt_params(gs_params *p)
{
  cfg_defaults(p);
  p->envelope.count = 2;
  p->envelope.point[0] = (envelope_point){1000.0, 800.0, 1.0};
  p->envelope.point[1] = (envelope_point){1500.0, 1200.0, 3.0};
  p->ges.arc_count = 21;
  p->ges.beam_thickness = 0.47e-3;
  p->ges.groove_gap = 1.3e-3;
  p->ges.transition_angle = 3.1 * DEG;
  p->ges.allowable_stress = 1e12;
  p->design.failure_penalty = 10.0;
}

static opt_design pt_design(const gs_params *p)
{
  opt_design d = {p->ges.arc_count, p->ges.beam_thickness, p->ges.groove_gap,
                  p->ges.transition_angle};
  opt_key k = design_key(&d);
  return design_from_key(&k);
}

/* Items: GES at both envelope points, the rigid support at the first, and
 * the first again (an equal item). */
enum { PT_NITEMS = 4 };

static void pt_items(const gs_params *p, par_item *it, opt_key *k)
{
  memset(it, 0, PT_NITEMS * sizeof *it);
  memset(k, 0, PT_NITEMS * sizeof *k);
  opt_design d = pt_design(p);
  for (int i = 0; i < PT_NITEMS; i++) {
    const envelope_point *e = &p->envelope.point[i == 1];
    it[i].load = e->radial_load;
    it[i].speed = e->speed;
    it[i].support = i == 2 ? SUPPORT_RIGID : SUPPORT_GES;
    if (it[i].support == SUPPORT_GES) {
      it[i].d = d;
      k[i] = design_key(&d);
    }
  }
}

static int same_bits(double a, double b)
{
  return memcmp(&a, &b, sizeof a) == 0;
}

static opt_store *pt_store(const char *dir, int exists, unsigned long long hash)
{
  char path[700];
  snprintf(path, sizeof path, "%s/store.sqlite", dir);
  opt_store *s = NULL;
  gs_error e;
  cr_assert_eq(store_open(path, exists, hash, NULL, STORE_BUSY_MS, &s, &e), GS_OK, "%s", e.msg);
  return s;
}

/* ---- the service ------------------------------------------------------------ */

/* What each test of the service starts from: the items of pt_items in a
 * fresh store, a par context of pt_point with jobs threads and the cancel
 * flag (may be NULL), room for two calls' answers. */
typedef struct pt_fix {
  gs_params p;
  char *dir;
  opt_store *store;
  pt_ctx c;
  par_ctx *par;
  par_item it[PT_NITEMS];
  opt_key k[PT_NITEMS];
  points_answer *a, *b;  /* two calls' answers (b: a + PT_NITEMS)      */
  points_stats st;
  int nev, npt;          /* store_counts after pt_count                    */
  gs_error e;
} pt_fix;

static pt_fix *pt_fix_create(pt_ctx c, int jobs, volatile int *cancel)
{
  pt_fix *f = calloc(1, sizeof *f);
  cr_assert_not_null(f);
  pt_params(&f->p);
  f->dir = helpers_tmpdir("gs_points");
  f->store = pt_store(f->dir, 0, 0x38c0ffeeULL);
  f->c = c;
  cr_assert_eq(par_create(&f->p, pt_point, &f->c, jobs, cancel, &f->par, &f->e), GS_OK, "%s",
               f->e.msg);
  pt_items(&f->p, f->it, f->k);
  f->a = calloc(2 * PT_NITEMS, sizeof *f->a);
  cr_assert_not_null(f->a);
  f->b = f->a + PT_NITEMS;
  return f;
}

static void pt_fix_destroy(pt_fix *f)
{
  free(f->a); /* and f->b */
  par_destroy(f->par);
  store_destroy(f->store);
  helpers_rmrf(f->dir);
  free(f);
}

/* The first count items through the service into ans. */
static gs_status pt_eval(pt_fix *f, int count, points_answer *ans)
{
  gs_error_clear(&f->e);
  return points_evaluate(f->par, f->store, count, f->it, f->k, ans, &f->st, NULL, NULL, &f->e);
}

/* The points in f's store. */
static int pt_count(pt_fix *f)
{
  cr_assert_eq(store_counts(f->store, &f->nev, &f->npt, &f->e), GS_OK, "%s", f->e.msg);
  return f->npt;
}

/* A run that ends without a steady state (a result, GS_OK returned) is
 * served as it ran: status GS_OK, not steady, its reason, no message (a
 * study then writes "not steady: ..." both times). */
Test(points, not_steady_point_served_as_it_ran, .timeout = 30)
{
  pt_fix *f = pt_fix_create((pt_ctx){.nst_speed = 800.0}, 1, NULL);
  cr_assert_eq(pt_eval(f, 3, f->a), GS_OK, "%s", f->e.msg);
  cr_assert_eq(pt_eval(f, 3, f->b), GS_OK, "%s", f->e.msg);
  cr_expect_eq(f->st.served, 3);
  for (int i = 0; i < 3; i += 2) { /* the two items at 800 rad/s */
    const points_answer *run = &f->a[i], *hit = &f->b[i];
    cr_expect_eq(run->status, GS_OK, "item %d", i);
    cr_expect_eq(run->r.steady, 0, "item %d", i);
    cr_expect_eq(hit->status, run->status, "item %d: served status %d", i, (int)hit->status);
    cr_expect_eq(hit->r.steady, 0, "item %d", i);
    cr_expect_eq(hit->r.status, GS_ENOTSTEADY, "item %d", i);
    cr_expect_str_eq(hit->r.reason, run->r.reason, "item %d", i);
    cr_expect_str_eq(hit->msg, run->msg, "item %d", i);
  }
  pt_fix_destroy(f);
}

Test(points, failed_point_stored_then_served_with_its_status, .timeout = 30)
{
  pt_fix *f = pt_fix_create((pt_ctx){0}, 2, NULL);
  const points_answer *run = f->a, *hit = f->b;
  cr_assert_eq(pt_eval(f, PT_NITEMS, f->a), GS_OK, "%s", f->e.msg);
  cr_expect_eq(f->c.calls, 3, "%d runs: the equal item ran twice?", f->c.calls);
  cr_expect_eq(f->st.runs, 3);
  cr_expect_eq(f->st.answered, PT_NITEMS);
  cr_expect_eq(f->st.simulated, PT_NITEMS);
  cr_expect_eq(f->st.served, 0);
  cr_expect_eq(f->st.failed, 1);
  cr_expect_eq(run[1].status, GS_ESOLVER);
  cr_expect_eq(run[1].r.steady, 0);
  cr_expect_eq(run[1].r.status, GS_ESOLVER);
  cr_expect_str_eq(run[1].msg, FAIL_MSG);
  cr_expect_str_eq(run[1].r.reason, FAIL_MSG);
  cr_expect_eq(run[3].done, 1);
  cr_expect_eq(run[3].served, 0);
  cr_expect(same_bits(run[3].r.level_dB, run[0].r.level_dB), "the equal item's level");
  cr_expect_eq(run[3].wall_s, 0.0);
  cr_expect_eq(pt_count(f), 3, "%d points stored (the failed one and each distinct run)", f->npt);

  /* again: every item from the store, the failed one with its status, no run */
  cr_assert_eq(pt_eval(f, PT_NITEMS, f->b), GS_OK, "%s", f->e.msg);
  cr_expect_eq(f->c.calls, 3, "%d runs: a stored point ran again", f->c.calls);
  cr_expect_eq(f->st.served, PT_NITEMS);
  cr_expect_eq(f->st.runs, 0);
  cr_expect_eq(f->st.failed, 1);
  for (int i = 0; i < PT_NITEMS; i++) {
    cr_expect_eq(hit[i].done, 1);
    cr_expect_eq(hit[i].served, 1, "item %d", i);
    cr_expect_eq(hit[i].status, run[i].status, "item %d", i);
    cr_expect_str_eq(hit[i].msg, run[i].msg, "item %d", i);
    cr_expect_eq(hit[i].r.steady, run[i].r.steady, "item %d", i);
    cr_expect(same_bits(hit[i].r.level_dB, run[i].r.level_dB), "item %d: %.17g, %.17g", i,
              hit[i].r.level_dB, run[i].r.level_dB);
    cr_expect(same_bits(hit[i].r.housing_level_dB, run[i].r.housing_level_dB), "item %d", i);
    cr_expect(same_bits(hit[i].r.a_rms, run[i].r.a_rms), "item %d", i);
    cr_expect(same_bits(hit[i].r.f_vc, run[i].r.f_vc), "item %d", i);
    for (int j = 0; j < SIM_PEAKS; j++)
      cr_expect(same_bits(hit[i].r.peaks[j], run[i].r.peaks[j]), "item %d peak %d", i, j);
  }
  cr_expect(same_bits(hit[0].wall_s, run[0].wall_s), "the stored wall time");
  pt_fix_destroy(f);
}

Test(points, run_fault_is_no_result_and_names_the_point, .timeout = 30)
{
  pt_fix *f = pt_fix_create((pt_ctx){.fault = GS_ENOMEM, .fault_speed = 1200.0}, 1, NULL);
  cr_assert_eq(pt_eval(f, PT_NITEMS, f->a), GS_ENOMEM);
  cr_expect_not_null(strstr(f->e.msg, "point 2 (load 1500 N, speed 1200 rad/s): "
                                      "test: no memory for the run"), "%s", f->e.msg);
  cr_expect_eq(f->a[1].done, 0, "a fault of the run answered as a result");
  cr_expect_eq(f->a[0].done, 1);
  store_point sp;
  int found = 1;
  cr_assert_eq(store_find_point(f->store, &f->k[1], 1500.0, 1200.0, SUPPORT_GES, &sp, &found,
                                &f->e), GS_OK, "%s", f->e.msg);
  cr_expect_eq(found, 0, "a fault of the run was stored");
  cr_assert_eq(store_find_point(f->store, &f->k[0], 1000.0, 800.0, SUPPORT_GES, &sp, &found,
                                &f->e), GS_OK, "%s", f->e.msg);
  cr_expect_eq(found, 1, "the result beside the fault was not stored");
  pt_fix_destroy(f);
}

Test(points, cancel_leaves_points_unanswered_and_unstored, .timeout = 30)
{
  static volatile int cancel;
  cancel = 0;
  pt_fix *f = pt_fix_create((pt_ctx){0}, 2, &cancel);
  /* the first item stored, then the rest asked for with the flag set */
  cr_assert_eq(pt_eval(f, 1, f->a), GS_OK, "%s", f->e.msg);
  cancel = 1;
  cr_assert_eq(pt_eval(f, PT_NITEMS, f->a), GS_EINTR);
  cr_expect_eq(f->c.calls, 1);
  cr_expect_eq(f->a[0].served, 1);
  cr_expect_eq(f->a[3].served, 1, "an item equal to a stored one is served");
  cr_expect_eq(f->a[1].done + f->a[2].done, 0);
  cr_expect_eq(f->st.served, 2);
  cr_expect_eq(pt_count(f), 1);
  /* a run the flag stopped half-way: no answer, not stored */
  cancel = 0;
  f->c.intr_speed = 1200.0;
  cr_assert_eq(pt_eval(f, PT_NITEMS, f->a), GS_EINTR);
  cr_expect_eq(f->a[1].done, 0, "an interrupted run answered");
  cr_expect_eq(f->a[2].done, 1);
  cr_expect_eq(pt_count(f), 2, "%d points stored: the interrupted run too?", f->npt);
  pt_fix_destroy(f);
}

/* ---- one store, both callers ------------------------------------------------ */

/* The study's requests of the optimiser's points: GES at both envelope
 * points (q[0], q[1]), then the rigid support at both. */
enum { PT_NREQ = 4 };

static void pt_study_reqs(const gs_params *p, gs_params *pp, study_req *q)
{
  memset(q, 0, PT_NREQ * sizeof *q);
  for (int i = 0; i < PT_NREQ; i++) {
    pp[i] = *p;
    const envelope_point *e = &p->envelope.point[i % 2];
    pp[i].operating.radial_load = e->radial_load;
    pp[i].operating.speed = e->speed;
    q[i].p = &pp[i];
    q[i].support = i < 2 ? SUPPORT_GES : SUPPORT_RIGID;
  }
}

static void pt_study(const gs_params *p, const char *dir, pt_ctx *c, study_req *q, gs_params *pp)
{
  const study_setup s = {.point_fn = pt_point, .point_ctx = c, .out_dir = dir, .jobs = 2};
  pt_study_reqs(p, pp, q);
  gs_error e;
  cr_assert_eq(study_evaluate(&s, study_hash(p), "test", PT_NREQ, q, &e), GS_OK, "%s", e.msg);
}

/* The optimiser's evaluation of p's design through store (may be NULL). */
static void pt_optimise(const gs_params *p, opt_store *store, pt_ctx *c, opt_eval_info *info)
{
  const opt_setup s = {
    .base = p, .point_fn = pt_point, .point_ctx = c, .static_fn = testfn_static,
    .store = store, .jobs = 2,
  };
  opt_run *o = NULL;
  gs_error e;
  cr_assert_eq(opt_create(&s, &o, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(opt_begin(o, &e), GS_OK, "%s", e.msg);
  opt_design d = pt_design(p);
  cr_assert_eq(opt_evaluate(o, &d, info, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(info->feasible, 1, "%s", info->status);
  opt_destroy(o);
}

Test(points, study_and_optimiser_serve_each_others_points, .timeout = 60)
{
  gs_params p;
  pt_params(&p);
  gs_params pp[PT_NREQ];
  study_req q[PT_NREQ];
  opt_eval_info fresh, info;

  /* the optimiser without a store: what the runs give */
  pt_ctx c0 = {0};
  pt_optimise(&p, NULL, &c0, &fresh);
  cr_expect_eq(c0.calls, 4);
  cr_expect_eq(fresh.outcome, OPT_OUTCOME_PARTIAL, "%s", fresh.status);

  /* a study's store serves the optimiser: no run, the same doubles */
  char *da = helpers_tmpdir("gs_points");
  pt_ctx ca = {0};
  pt_study(&p, da, &ca, q, pp);
  cr_expect_eq(ca.calls, 4);
  opt_store *sa = pt_store(da, 1, study_hash(&p));
  pt_optimise(&p, sa, &ca, &info);
  store_destroy(sa);
  cr_expect_eq(ca.calls, 4, "%d runs: the optimiser ran a point the study stored", ca.calls);
  cr_expect(same_bits(info.objective, fresh.objective), "objective %.17g, %.17g", info.objective,
            fresh.objective);
  cr_expect_str_eq(info.status, fresh.status);
  cr_expect(same_bits(info.level_dB[0], q[0].r.level_dB));
  cr_expect_eq(info.steady[1], 0, "the study's failed point served steady");

  /* the optimiser's store serves a study: no run, the failed point with
   * its status and reason */
  char *db = helpers_tmpdir("gs_points");
  pt_ctx cb = {0};
  opt_store *sb = pt_store(db, 0, study_hash(&p));
  pt_optimise(&p, sb, &cb, &info);
  store_destroy(sb);
  cr_expect_eq(cb.calls, 4);
  pt_study(&p, db, &cb, q, pp);
  cr_expect_eq(cb.calls, 4, "%d runs: the study ran a point the optimiser stored", cb.calls);
  for (int i = 0; i < PT_NREQ; i++) cr_expect_eq(q[i].served, 1, "request %d", i);
  cr_expect_eq(q[1].status, GS_ESOLVER);
  cr_expect_str_eq(q[1].msg, FAIL_MSG);
  cr_expect_eq(q[0].status, GS_OK);
  cr_expect(same_bits(q[0].r.level_dB, fresh.level_dB[0]), "%.17g, %.17g", q[0].r.level_dB,
            fresh.level_dB[0]);
  helpers_rmrf(da);
  helpers_rmrf(db);
}
