/*
 * model_jac.h - the Jacobian d(ydot)/dy of model_rhs (src/physics/model.h)
 * for CVODE's Newton iteration: its sparsity pattern and a structured
 * finite-difference approximation.  Numerics of the solver, not physics:
 * it only evaluates the model (through the roller seam of
 * src/physics/model_impl.h) and never changes it.
 */
#ifndef GS_MODEL_JAC_H
#define GS_MODEL_JAC_H

#include "physics/model.h"

/* Sparsity pattern of the Jacobian d(ydot)/dy (a superset of the
 * structural non-zeros): roller rows couple to the roller itself, the
 * cage, the inner ring and the outer ring with its modes; cage rows to all
 * rollers, the cage and the outer ring translation (land); inner ring rows
 * to all rollers and itself; outer ring and mode rows to all rollers, the
 * cage and the ring; position rows only to their own rate.  Entries are in
 * column-major order (columns ascending, rows ascending within a column:
 * ready for compressed-sparse-column).  Returns the number of non-zeros;
 * rows[] and cols[] are written only when both are non-NULL and max_nnz is
 * at least that number. */
int model_jacobian_pattern(const model *m, int *rows, int *cols, int max_nnz);

/* Finite-difference Jacobian d(ydot)/dy at (t, y), structured: a roller's
 * state changes only that roller's derivatives and its own loads on the
 * cage and the rings, so each roller column costs one evaluation of one
 * roller (stride Z roller evaluations, about stride right-hand sides, for all roller
 * columns); the cage and ring columns (6 + 4 + 4 + 4 (K - 1)) take one full
 * evaluation each.  Increments 1e-8 (|y_i| + typical size of that kind of
 * state).  f0 = model_rhs(t, y) if the caller has it, or NULL.  J is dense,
 * column-major, n x n (leading dimension n, as SUNDenseMatrix); entries
 * outside model_jacobian_pattern are zero.  Allocates nothing.  Returns as
 * model_rhs. */
int model_jacobian(model *m, double t, const double *y, const double *f0, double *J);

#endif
