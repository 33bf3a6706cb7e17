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
 * Tolerances: `count` standard-normal triples from a 3-dimensional Sobol
 * sequence mapped through the inverse normal CDF (gsl_cdf_ugaussian_Pinv),
 * deterministic, so a resumed run asks for the same designs.
 */
#ifndef GS_SAMPLE_H
#define GS_SAMPLE_H

#include "optim/design.h"
#include "base/err.h"

/* u[i * s->nfree + j]: sample i, free variable j (s->free_var order), in
 * [0, 1]; n's coordinate is the centre of its cell. */
gs_status sample_screen(const opt_space *s, int count, double *u, gs_error *err);

/* z[i * 3 + j], j = H, H', alpha: standard normal, i < count. */
gs_status sample_normal3(int count, double *z, gs_error *err);

#endif
