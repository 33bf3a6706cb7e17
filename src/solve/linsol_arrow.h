/*
 * linsol_arrow.h - a direct SUNLinearSolver for block-arrowhead matrices:
 * the Newton matrix M = I - gamma J of the bearing model (docs/performance.md,
 * "The arrowhead solver").
 *
 * Structure.  The unknowns split into nblk blocks of bs consecutive states
 * (the rollers: roller j at b0 + bs j, bs = 5) and the shared states (every
 * other index: cage, inner ring, outer ring, flexural modes).  A block
 * couples to itself and to the shared states, never to another block:
 *
 *        | D_1          B_1 |  x_1     b_1
 *        |     ...      ... |  ...  =  ...
 *        |         D_Z  B_Z |  x_Z     b_Z
 *        | C_1 ... C_Z  S   |  x_s     b_s
 *
 * Among the shared states, a "kinematic" row i (a position whose only
 * entries are its diagonal d_i and one rate k_i: d_i x_i + a_i x_k = b_i,
 * i.e. the row of x' = v in I - gamma J) is eliminated first, exactly:
 * x_i = (b_i - a_i x_k) / d_i.  What remains is the Schur complement on the
 * other shared states V,
 *
 *        S_V = S'_VV - sum_j C_j D_j^-1 B'_j        (B', S': P eliminated)
 *
 * formed with one 5 x 5 LU per block and factorised by a dense LU with
 * partial pivoting (|V| = 29 on the GES support of the default bearing, 5
 * on the rigid one).  Only the rows R of a block that touch the shared
 * states and the shared rows T that touch the blocks enter the update (the
 * zero rows are known from the pattern).  Setup costs
 * O(nblk |T| |R| |V| + |V|^3), a solve O(nblk (bs^2 + |R| |V|) + |V|^2):
 * linear in the number of blocks.
 *
 * The pattern (compressed sparse column, the diagonal included) is fixed at
 * creation; the matrix handed to setup is either a SUNSparseMatrix (CSC)
 * with exactly that pattern or a SUNDenseMatrix (its entries outside the
 * pattern must be zero and are not read).  Setup fails unrecoverably
 * (SUNLS_PACKAGE_FAIL_UNREC) when the pattern couples two blocks or a
 * sparse matrix has another pattern; a zero pivot is recoverable
 * (SUNLS_LUFACT_FAIL, the integrator cuts its step), as in SUNLinSol_Dense.
 *
 * Allocation: everything at creation; setup and solve allocate nothing.
 * Thread safety: a solver is used by one thread (one CVODE instance).
 */
#ifndef GS_LINSOL_ARROW_H
#define GS_LINSOL_ARROW_H

#include "base/err.h"

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>

/* Create the solver for an n x n matrix with nblk blocks of bs states from
 * index b0 (b0 + nblk bs <= n) and the CSC pattern colptr[0..n],
 * rowind[0..colptr[n]-1] (rows ascending in each column; the arrays are
 * copied).  y: a template vector (serial, length n).  Freed by
 * SUNLinSolFree().  GS_EINPUT when the pattern couples two blocks or the
 * sizes are inconsistent, GS_ENOMEM. */
gs_status linsol_arrow_create(N_Vector y, int n, int nblk, int bs, int b0, const int *colptr,
                              const int *rowind, SUNContext sun, SUNLinearSolver *out,
                              gs_error *err);

/* Sizes after the analysis of the pattern: eliminated kinematic rows,
 * shared states left in the Schur complement, block rows coupled to the
 * shared states, shared rows coupled to the blocks.  Any pointer may be
 * NULL. */
void linsol_arrow_sizes(SUNLinearSolver S, int *n_kinematic, int *n_schur, int *n_block_rows,
                        int *n_shared_rows);

#endif
