/*
 * qs_ring.h - the quasi-static flexure of the outer ring (MODEL.md
 * section 17, docs/model.md): the amplitudes q of the modes k = 2..K solve
 *
 *   R(q) = K_ff q + f_t - sum_j Q_j(delta0_j - phi_j^T q) phi_j = 0,
 *
 * f_t = K_ft x_t the translation's load on the modes, delta0_j roller j's
 * outer approach without flexure, phi_j = (cos 2 th_j, sin 2 th_j, ..,
 * sin K th_j), Q_j the elastic outer contact load with slope k_j >= 0.  R
 * is the gradient of a convex potential; its Hessian J = K_ff + sum_j k_j
 * phi_j phi_j^T is SPD.  The solver belongs to one model (one thread) and
 * keeps between calls the last solution and its loads: the warm start, the
 * tangent predictor and the loads the right-hand side reuses.
 */
#ifndef GS_PHYSICS_QS_RING_H
#define GS_PHYSICS_QS_RING_H

/* Elastic load Q (N) of roller j at the approach delta (m), its slope
 * dQ/ddelta (N/m) into *k; 0 (and *k = 0) out of contact. */
typedef double (*qsr_load_fn)(void *ctx, int j, double delta, double *k);

typedef struct qsr {
  int d, Z;                    /* unknowns (2 (K-1)), rollers             */
  /* K_ff (qsr_set_kff): its nonzeros by columns for the residual, and its
   * inverse block by block: the connected blocks of its graph
   * (under equally spaced beams the harmonics k that differ by multiples
   * of n couple, nothing else) */
  int *kcp, *kri;              /* column pointers [d + 1], rows [nnz]     */
  double *kv;                  /* values [nnz], N/m                       */
  int nblk;                    /* blocks                                  */
  int *boff, *bidx;            /* block b: the indices bidx[boff[b] ..]   */
  int *bioff;                  /* its inverse at binv[bioff[b]], by rows  */
  double *binv;                /* the blocks' inverses, m/N               */
  int kbad;                    /* 1: K_ff is not positive definite        */
  int dense;                   /* 1: J is factorised dense instead (Z close to d) */
  double *kffd, *J, *dinv, *kphi; /* the dense path: K_ff and J by columns [d][d],
                                  J's reciprocal pivots, k_j phi_j [d]    */
  qsr_load_fn load;            /* the contact law                         */
  void *ctx;
  /* inputs of one solve, set by the caller */
  double *phi;                 /* phi_j [Z][d]                            */
  double *del0;                /* delta0_j [Z], m                         */
  /* the solution and its loads (valid after a solve that returned 0) */
  double *q;                   /* q [d], m                                */
  double *Q, *k, *del;         /* Q_j, k_j, delta0_j - phi_j^T q [Z]       */
  /* the factor of J = K_ff + sum_a k_a phi_a phi_a^T over the m loaded
   * rollers a of its build (Woodbury): their phi_a [m][d], W = K_ff^-1
   * phi_a [m][d], sqrt k_a [m], and the Cholesky factor of the
   * capacitance I + D^1/2 Phi K_ff^-1 Phi^T D^1/2 [m][m] */
  int m;
  double *fphi, *fw, *fsk, *fc, *fcd; /* fcd: C's reciprocal pivots */
  /* workspace and state */
  double *R, *dq, *Qe, *ke, *de, *t, *tz;
  int have;                    /* 1: the last solution and loads are valid */
  int fact;                    /* 1: the factor of J is valid             */
  int age;                     /* solves since that factorisation         */
  int exact;                   /* 1: solve to rounding (qsr_solve)        */
  long solves, iters, evals, factors; /* counters                        */
} qsr;

/* Allocate the workspace for d unknowns and Z rollers (K_ff by qsr_set_kff, load, ctx
 * set by the caller afterwards); 0, or 1 when out of memory. */
int qsr_init(qsr *s, int d, int Z);
void qsr_free(qsr *s);
/* K_ff from nz entries (i[e], j[e], v[e]) (both triangles, at most one per
 * place): kept by columns and inverted by blocks; 1 when out of memory
 * (a K_ff that is not positive definite makes every solve fail). */
int qsr_set_kff(qsr *s, int nz, const int *i, const int *j, const double *v);

/* Set the warm start q (the loads are unknown: no predictor next). */
void qsr_seed(qsr *s, const double *q);

/* Solve R(q) = 0 for the phi and del0 in s and the load f_t [d] (N).
 * Starts from the tangent prediction of the last solution (its loads and
 * slopes carried to the new phi and del0; the last solution itself at the
 * first solve), then chord Newton with a factor of J (Woodbury, qsr) that is
 * kept across solves and renewed when a chord step does not converge at
 * once, after QSR_AGE solves, or after a step that raised |R| (halved:
 * line search).  Stops after an update below QSR_TOL (m); the loads of
 * the solution are then the evaluated ones carried linearly by that
 * update.  Returns 0, or 1 when it does not converge or meets a
 * non-finite value. */
int qsr_solve(qsr *s, const double *ft);

/* With s->exact set, qsr_solve iterates full Newton steps (a fresh factor
 * each) past QSR_TOL until the update stops shrinking (rounding), and the
 * loads are those of a last evaluation of the law at the final q: the
 * solution is then a function of the inputs alone, to rounding, not of the
 * warm start and the stopping rule.  A difference quotient of the
 * right-hand side (CVODE's DQ Jacobian, increments ~1e-8 of the state)
 * needs that: the 1e-11 m tolerance of the ordinary solve is larger than
 * the increments' effect on q. */

#define QSR_TOL 1e-11   /* Newton update of the flexure, m               */
#define QSR_MAX_IT 40   /* iterations of one solve                       */
#define QSR_AGE 8       /* solves on one factorisation at most           */

#endif
