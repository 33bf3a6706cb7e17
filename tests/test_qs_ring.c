/* test_qs_ring.c - the quasi-static flexure's solver (src/physics/qs_ring.c)
 * against an independent dense solve: GSL's hybridsj (Powell's hybrid
 * method with the analytic dense Jacobian) on the same equations, for a
 * cold solve, a sequence of nearby states (the tangent predictor and the
 * kept factor), a jump that changes the contact set, the loads it hands
 * to the right-hand side, and its failure on a non-finite law. */
#include "physics/qs_ring.h"

#include <criterion/criterion.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <string.h>

#define NM 5            /* modes k = 2..6 */
#define D (2 * NM)
#define ZR 12           /* rollers */
#define NB 7            /* radial springs on the ring */
#define QTOL 1e-13       /* agreement of q, m (QSR_TOL times the chord's contraction) */
#define CLAW 4e8       /* contact law Q = CLAW <delta>^(10/9), N / m^(10/9) */

typedef struct problem {
  double phi[ZR][D], del0[ZR], ft[D];
  int nk, ki[D * D], kj[D * D];
  double kv[D * D];
  int nan_law;
} problem;

static void fill_phi(double th, double *ph)
{
  for (int k = 0; k < NM; k++) {
    ph[2 * k] = cos((double)(k + 2) * th);
    ph[2 * k + 1] = sin((double)(k + 2) * th);
  }
}

static double law(void *ctx, int j, double delta, double *k)
{
  const problem *P = ctx;
  (void)j;
  *k = 0.0;
  if (P->nan_law) return NAN;
  if (!(delta > 0.0)) return 0.0;
  const double r = pow(delta, 1.0 / 9.0);
  *k = (10.0 / 9.0) * CLAW * r;
  return CLAW * delta * r;
}

/* K_ff = diag(k_m) + sum_p k_r phi(eps_p) phi(eps_p)^T, both triangles;
 * the rollers at th0 + 2 pi j / Z with del0_j = e cos(th_j - 0.3) - c. */
static void problem_init_tol(problem *P, double th0, double e, double drop);

static void problem_init(problem *P, double th0, double e) { problem_init_tol(P, th0, e, 0.0); }

/* drop: entries of K_ff below drop times its largest are left out (the
 * rounding residue of the sums that vanish by the springs' symmetry, as
 * the model's ring matrices drop them). */
static void problem_init_tol(problem *P, double th0, double e, double drop)
{
  memset(P, 0, sizeof *P);
  double K[D][D];
  memset(K, 0, sizeof K);
  for (int m = 0; m < NM; m++) {
    const double kk = (double)(m + 2);
    const double km = 2e6 * pow(kk * kk - 1.0, 2.0) / (kk * kk + 1.0);
    K[2 * m][2 * m] += km;
    K[2 * m + 1][2 * m + 1] += km;
  }
  for (int p = 0; p < NB; p++) {
    double ph[D];
    fill_phi(0.2 + 2.0 * M_PI * p / NB, ph);
    for (int i = 0; i < D; i++)
      for (int c = 0; c < D; c++) K[i][c] += 3e7 * ph[i] * ph[c];
  }
  double kmax = 0.0;
  for (int i = 0; i < D; i++)
    for (int c = 0; c < D; c++) kmax = fmax(kmax, fabs(K[i][c]));
  for (int i = 0; i < D; i++)
    for (int c = 0; c < D; c++)
      if (fabs(K[i][c]) > drop * kmax) {
        P->ki[P->nk] = i;
        P->kj[P->nk] = c;
        P->kv[P->nk++] = K[i][c];
      }
  for (int j = 0; j < ZR; j++) {
    const double th = th0 + 2.0 * M_PI * j / ZR;
    fill_phi(th, P->phi[j]);
    P->del0[j] = e * cos(th - 0.3) - 4e-6;
  }
  for (int i = 0; i < D; i++) P->ft[i] = 5.0 * sin(1.0 + i);
}

/* 1: the tests run J's capacitance (Woodbury) path even where the solver
 * would choose the dense one for these small sizes. */
static int force_woodbury;

static void to_solver(const problem *P, qsr *s)
{
  cr_assert_eq(qsr_set_kff(s, P->nk, P->ki, P->kj, P->kv), 0);
  if (force_woodbury) s->dense = 0;
  s->load = law;
  s->ctx = (void *)P;
  for (int j = 0; j < ZR; j++) {
    memcpy(s->phi + j * D, P->phi[j], sizeof P->phi[j]);
    s->del0[j] = P->del0[j];
  }
}

/* -- the independent solve: GSL hybridsj on R(q) = 0, dense J -------- */

static int gsl_f(const gsl_vector *x, void *ctx, gsl_vector *f)
{
  const problem *P = ctx;
  double R[D];
  for (int i = 0; i < D; i++) R[i] = P->ft[i];
  for (int e = 0; e < P->nk; e++) R[P->ki[e]] += P->kv[e] * gsl_vector_get(x, (size_t)P->kj[e]);
  for (int j = 0; j < ZR; j++) {
    double w = 0.0, k;
    for (int i = 0; i < D; i++) w += P->phi[j][i] * gsl_vector_get(x, (size_t)i);
    const double Q = law(ctx, j, P->del0[j] - w, &k);
    for (int i = 0; i < D; i++) R[i] -= Q * P->phi[j][i];
  }
  for (int i = 0; i < D; i++) gsl_vector_set(f, (size_t)i, R[i]);
  return GSL_SUCCESS;
}

static int gsl_df(const gsl_vector *x, void *ctx, gsl_matrix *J)
{
  const problem *P = ctx;
  gsl_matrix_set_zero(J);
  for (int e = 0; e < P->nk; e++)
    gsl_matrix_set(J, (size_t)P->ki[e], (size_t)P->kj[e], P->kv[e]);
  for (int j = 0; j < ZR; j++) {
    double w = 0.0, k;
    for (int i = 0; i < D; i++) w += P->phi[j][i] * gsl_vector_get(x, (size_t)i);
    (void)law(ctx, j, P->del0[j] - w, &k);
    for (int i = 0; i < D; i++)
      for (int c = 0; c < D; c++)
        gsl_matrix_set(J, (size_t)i, (size_t)c,
                       gsl_matrix_get(J, (size_t)i, (size_t)c) + k * P->phi[j][i] * P->phi[j][c]);
  }
  return GSL_SUCCESS;
}

static int gsl_fdf(const gsl_vector *x, void *ctx, gsl_vector *f, gsl_matrix *J)
{
  gsl_f(x, ctx, f);
  return gsl_df(x, ctx, J);
}

static void dense_solve(problem *P, double *q)
{
  gsl_multiroot_function_fdf F = {gsl_f, gsl_df, gsl_fdf, D, P};
  gsl_multiroot_fdfsolver *S = gsl_multiroot_fdfsolver_alloc(gsl_multiroot_fdfsolver_hybridsj, D);
  gsl_vector *x = gsl_vector_calloc(D);
  gsl_multiroot_fdfsolver_set(S, &F, x);
  int st = GSL_CONTINUE;
  for (int it = 0; it < 500 && st == GSL_CONTINUE; it++) {
    if (gsl_multiroot_fdfsolver_iterate(S)) break;
    st = gsl_multiroot_test_delta(S->dx, S->x, 1e-22, 1e-15);
  }
  cr_assert_eq(st, GSL_SUCCESS, "the dense reference solve did not converge");
  for (int i = 0; i < D; i++) q[i] = gsl_vector_get(S->x, (size_t)i);
  gsl_vector_free(x);
  gsl_multiroot_fdfsolver_free(S);
}

static double max_diff(const double *a, const double *b, int n)
{
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(a[i] - b[i]));
  return m;
}

static double max_abs(const double *a, int n)
{
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(a[i]));
  return m;
}

/* The loads the solver hands over: those of the law at its approaches,
 * the approaches those of its q. */
static void check_loads(const problem *P, const qsr *s)
{
  int loaded = 0;
  for (int j = 0; j < ZR; j++) {
    double w = 0.0, k;
    for (int i = 0; i < D; i++) w += P->phi[j][i] * s->q[i];
    const double del = P->del0[j] - w, Q = law((void *)P, j, del, &k);
    if (!(s->Q[j] > 0.0)) {
      cr_assert(!(Q > 1e-9), "roller %d: load %g N dropped", j, Q);
      continue;
    }
    loaded++;
    cr_assert(fabs(s->del[j] - del) <= 1e-18, "roller %d: approach %g against %g", j, s->del[j], del);
    /* carried linearly over the last update (<= QSR_TOL): the error is
     * k'/2 |dq|^2, largest just after the contact's onset */
    cr_assert(fabs(s->Q[j] - Q) <= 1e-11 * Q + 1e-8, "roller %d: load %.17g against %.17g", j,
              s->Q[j], Q);
    /* the slope is that of the evaluation: first order in |dq|, relative
     * (1/9) |dq| / delta (3e-5 at 7 N just after the onset) */
    cr_assert(fabs(s->k[j] - k) <= 1e-4 * k, "roller %d: slope %g against %g", j, s->k[j], k);
  }
  cr_assert(loaded >= 3 && loaded < ZR, "%d rollers loaded: not a mixed contact set", loaded);
}

static void cold_solve_matches_dense_hybrid_body(void)
{
  problem P;
  problem_init(&P, 0.05, 1.5e-5);
  qsr s;
  cr_assert_eq(qsr_init(&s, D, ZR), 0);
  to_solver(&P, &s);
  cr_assert_eq(qsr_solve(&s, P.ft), 0);
  double qr[D];
  dense_solve(&P, qr);
  cr_assert(max_abs(qr, D) > 1e-7, "flexure %g m: the test does not load the ring", max_abs(qr, D));
  cr_assert(max_diff(s.q, qr, D) <= QTOL,
            "q differs from the dense solve by %g m (|q| %g m)", max_diff(s.q, qr, D), max_abs(qr, D));
  check_loads(&P, &s);
  qsr_free(&s);
}

Test(qs_ring, cold_solve_matches_dense_hybrid) { cold_solve_matches_dense_hybrid_body(); }

Test(qs_ring, cold_solve_matches_dense_hybrid_woodbury)
{
  force_woodbury = 1;
  cold_solve_matches_dense_hybrid_body();
}

/* Rollers advancing by small steps (and the ring load changing): every
 * solve agrees with a cold dense solve, and the predictor holds the cost
 * at about one evaluation of the law per solve. */
static void warm_sequence_matches_dense_hybrid_at_one_evaluation_body(void)
{
  problem P;
  problem_init(&P, 0.05, 1.5e-5);
  qsr s;
  cr_assert_eq(qsr_init(&s, D, ZR), 0);
  to_solver(&P, &s);
  cr_assert_eq(qsr_solve(&s, P.ft), 0);
  const long e0 = s.evals;
  const int n = 60;
  double worst = 0.0;
  for (int t = 1; t <= n; t++) {
    problem_init(&P, 0.05 + 2e-5 * t, 1.5e-5 * (1.0 + 1e-4 * t));
    to_solver(&P, &s);
    cr_assert_eq(qsr_solve(&s, P.ft), 0, "solve %d failed", t);
    check_loads(&P, &s);
    if (t % 10 == 0) {
      double qr[D];
      dense_solve(&P, qr);
      worst = fmax(worst, max_diff(s.q, qr, D));
    }
  }
  cr_assert(worst <= QTOL, "q differs from the dense solve by up to %g m", worst);
  const double per = (double)(s.evals - e0) / n;
  cr_assert(per <= 1.1, "%.2f evaluations of the law per solve", per);
  qsr_free(&s);
}

Test(qs_ring, warm_sequence_matches_dense_hybrid_at_one_evaluation) { warm_sequence_matches_dense_hybrid_at_one_evaluation_body(); }

Test(qs_ring, warm_sequence_matches_dense_hybrid_at_one_evaluation_woodbury)
{
  force_woodbury = 1;
  warm_sequence_matches_dense_hybrid_at_one_evaluation_body();
}

/* A jump that adds and removes contacts: the predictor is wrong there,
 * the Newton still converges to the dense solution. */
static void contact_set_change_converges_body(void)
{
  problem P;
  problem_init(&P, 0.05, 1.5e-5);
  qsr s;
  cr_assert_eq(qsr_init(&s, D, ZR), 0);
  to_solver(&P, &s);
  cr_assert_eq(qsr_solve(&s, P.ft), 0);
  problem_init(&P, 0.05 + M_PI / ZR, 2.2e-5);
  to_solver(&P, &s);
  cr_assert_eq(qsr_solve(&s, P.ft), 0);
  double qr[D];
  dense_solve(&P, qr);
  cr_assert(max_diff(s.q, qr, D) <= QTOL, "q differs by %g m", max_diff(s.q, qr, D));
  check_loads(&P, &s);
  qsr_free(&s);
}

Test(qs_ring, contact_set_change_converges) { contact_set_change_converges_body(); }

Test(qs_ring, contact_set_change_converges_woodbury)
{
  force_woodbury = 1;
  contact_set_change_converges_body();
}

/* Seven equally spaced springs couple harmonics k and k' only where k + k'
 * or k - k' is a multiple of 7, and cos with sin only through those: with
 * the residue dropped K_ff splits into {cos 2, sin 2, cos 5, sin 5},
 * {cos 3, sin 3, cos 4, sin 4}, {cos 6} and {sin 6}.  The solver finds
 * those four blocks and still solves as the dense reference does, cold and
 * along a warm sequence. */
static void block_inverse_of_equally_spaced_springs_body(void)
{
  problem P;
  problem_init_tol(&P, 0.05, 1.5e-5, 1e-12);
  qsr s;
  cr_assert_eq(qsr_init(&s, D, ZR), 0);
  to_solver(&P, &s);
  cr_assert_eq(s.nblk, 4, "%d blocks of K_ff, 4 expected", s.nblk);
  const int want[4][4] = {{0, 1, 6, 7}, {2, 3, 4, 5}, {8, -1, -1, -1}, {9, -1, -1, -1}};
  for (int b = 0; b < 4; b++)
    for (int p = 0; p < 4 && want[b][p] >= 0; p++)
      cr_assert_eq(s.bidx[s.boff[b] + p], want[b][p], "block %d place %d: index %d", b, p,
                   s.bidx[s.boff[b] + p]);
  cr_assert_eq(qsr_solve(&s, P.ft), 0);
  double qr[D];
  dense_solve(&P, qr);
  cr_assert(max_diff(s.q, qr, D) <= QTOL, "q differs from the dense solve by %g m", max_diff(s.q, qr, D));
  check_loads(&P, &s);
  for (int t = 1; t <= 20; t++) {
    problem_init_tol(&P, 0.05 + 2e-5 * t, 1.5e-5 * (1.0 + 1e-4 * t), 1e-12);
    to_solver(&P, &s);
    cr_assert_eq(qsr_solve(&s, P.ft), 0, "solve %d failed", t);
  }
  dense_solve(&P, qr);
  cr_assert(max_diff(s.q, qr, D) <= QTOL, "q differs after the sequence by %g m", max_diff(s.q, qr, D));
  qsr_free(&s);
}

Test(qs_ring, block_inverse_of_equally_spaced_springs) { block_inverse_of_equally_spaced_springs_body(); }

Test(qs_ring, block_inverse_of_equally_spaced_springs_woodbury)
{
  force_woodbury = 1;
  block_inverse_of_equally_spaced_springs_body();
}

/* A K_ff that is not positive definite: every solve fails (recoverable),
 * none divides by a bad pivot. */
Test(qs_ring, indefinite_kff_fails)
{
  problem P;
  problem_init(&P, 0.05, 1.5e-5);
  for (int e = 0; e < P.nk; e++)
    if (P.ki[e] == 3 && P.kj[e] == 3) P.kv[e] = -P.kv[e];
  qsr s;
  cr_assert_eq(qsr_init(&s, D, ZR), 0);
  to_solver(&P, &s);
  cr_assert_eq(s.kbad, 1);
  cr_assert_eq(qsr_solve(&s, P.ft), 1);
  qsr_free(&s);
}

/* The choice of the factorisation: the dense J where the rollers are
 * about as many as the unknowns (d = 22, Z = 20: K = 12 of the analytic
 * couplings), the capacitance where they are few (d = 66, Z = 20 on a
 * block-diagonal K_ff: the FE support). */
Test(qs_ring, factorisation_chosen_by_size)
{
  const int dims[2] = {22, 66};
  for (int c = 0; c < 2; c++) {
    const int d = dims[c];
    int ki[66], kj[66];
    double kv[66];
    for (int e = 0; e < d; e++) {
      ki[e] = kj[e] = e;
      kv[e] = 1e8;
    }
    qsr s;
    cr_assert_eq(qsr_init(&s, d, 20), 0);
    cr_assert_eq(qsr_set_kff(&s, d, ki, kj, kv), 0);
    cr_expect_eq(s.dense, c == 0, "d = %d: dense %d", d, s.dense);
    cr_expect_eq(s.nblk, d);
    qsr_free(&s);
  }
}

Test(qs_ring, non_finite_law_fails)
{
  problem P;
  problem_init(&P, 0.05, 1.5e-5);
  P.nan_law = 1;
  qsr s;
  cr_assert_eq(qsr_init(&s, D, ZR), 0);
  to_solver(&P, &s);
  cr_assert_eq(qsr_solve(&s, P.ft), 1);
  qsr_free(&s);
}
