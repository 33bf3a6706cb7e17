/*
 * sample.h - space-filling samples of the design space for the screening
 * stage (optim/stage.h) and the tolerance samples of the robust objective.
 *
 * Screening: a Sobol low-discrepancy sequence (GSL gsl_qrng_sobol; Bratley &
 * Fox, ACM TOMS 659, 1988) in the unit coordinates of the free variables
 * (design.h).  n is an integer with N = n_max - n_min + 1 values and a Sobol
 * sequence does not put a point into every one of N equal cells (17 cells,
 * 32 points: cells narrower than two of its 1/32 strata can stay empty).  So
 * n is stratified by rank: the samples are sorted by their Sobol n
 * coordinate and the k-th of `count` goes to cell floor(k N / count): every
 * n gets floor or ceil(count / N) samples when count >= N, the order inside
 * and the other coordinates stay Sobol's.  The first point of the sequence
 * (the centre) is skipped, as usual.
 *
 * Sliced Latin hypercube (sample_screen_sliced, the staged screening when n
 * is free and the budget gives every n a sample): the design is cut into N
 * slices, one per admissible n, of m designs each (Qian, "Sliced Latin
 * hypercube designs", JASA 107, 2012).  Every continuous variable takes T =
 * N m levels t_i = i / (T - 1), i = 0..T-1, bounds included, each once over
 * the whole design (the union is a Latin hypercube: T distinct values per
 * variable), and every slice takes one level from each of the m coarse
 * strata {k N .. k N + N - 1}, k = 0..m-1 (each n alone is a Latin
 * hypercube with m strata: no n has all its samples in one half of a
 * range).  The fine levels of a coarse stratum are dealt to the slices by a
 * random permutation, and the levels of a slice are paired across variables
 * by random permutations (GSL mt19937 seeded with `seed`: deterministic, so
 * a resumed run asks for the same designs).  Why not Sobol for this: a
 * Sobol sequence ranked into N cells of n gives each n ~count/N points
 * whose continuous coordinates are whatever the sequence had there (issue 16:
 * both of n = 16's samples in the upper 60% of H, the optimum at its lower
 * edge).
 *
 * Latin hypercube (sample_lhs, the studies' tolerance samples and
 * calibration stages): u_ij = (pi_j(i) + U_ij) / N, pi_j a uniform random
 * permutation of 0..N-1 per dimension (McKay, Beckman & Conover 1979),
 * U_ij uniform on (0, 1).  Every random number of the optimiser and the
 * studies comes from one generator, GSL's mt19937 (sample_rng), seeded by
 * the caller: deterministic, so a resumed run asks for the same designs.
 *
 * Tolerances: `count` standard-normal triples from a 3-dimensional Sobol
 * sequence mapped through the inverse normal CDF (gsl_cdf_ugaussian_Pinv),
 * deterministic, so a resumed run asks for the same designs.
 */
#ifndef GS_SAMPLE_H
#define GS_SAMPLE_H

#include "optim/design.h"
#include "base/err.h"

#include <gsl/gsl_rng.h>

/* u[i * s->nfree + j]: sample i, free variable j (s->free_var order), in
 * [0, 1]; n's coordinate is the centre of its cell. */
gs_status sample_screen(const opt_space *s, int count, double *u, gs_error *err);

/* The sliced Latin hypercube above with m = count_per_n designs for each
 * of the N values of n (N m rows): u[i * s->nfree + j], n's coordinate the
 * centre of its cell; rows of one n are consecutive, n ascending.  n must be
 * free. */
gs_status sample_screen_sliced(const opt_space *s, int count_per_n, unsigned seed, double *u,
                               gs_error *err);

/* The one random generator (GSL mt19937) seeded with seed; NULL out of
 * memory.  gsl_rng_free releases it. */
gsl_rng *sample_rng(unsigned long seed);

/* The Latin hypercube above: u[i * dim + j] in (0, 1), i < n, from g.
 * GS_EINPUT for n < 1 or dim < 1, GS_ENOMEM. */
gs_status sample_lhs(gsl_rng *g, int n, int dim, double *u, gs_error *err);

/* z[i * 3 + j], j = H, H', alpha: standard normal, i < count. */
gs_status sample_normal3(int count, double *z, gs_error *err);

#endif
