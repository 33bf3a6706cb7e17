/* bench_fe.h - the finite-element reference's cost in `make bench`
 * (bench_fe.c). */
#ifndef GS_BENCH_FE_H
#define GS_BENCH_FE_H

/* Section 5: one design's FE at the product's mesh (level 1: mesh, the
 * static solves, 48 modes, one beam with its posts) and the convergence
 * level 2, for the default design and the make-run design; CPU seconds of
 * this thread, best of `repeats`.  Returns 1 when an analysis fails. */
int bench_fe(int repeats);

#endif
