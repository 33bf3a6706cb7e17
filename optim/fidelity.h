/*
 * fidelity.h - the simulation fidelity of a stage of the outer loop
 * (optim/stage.h): the number of slices per roller contact and the
 * steady-state measurement window and cap.  A field of 0 keeps the base
 * config's value.  The fidelity travels with every work item (par.h), so a
 * point simulated on an MPI rank uses the stage's fidelity, not the rank's
 * base config.
 *
 * Why these three: the cost of one simulation is about proportional to the
 * slices (contact forces per step) times the simulated revolutions (settling
 * plus measurement); the level's scatter from one cage revolution to the
 * next falls with the measured revolutions (docs/validation.md section 1.2),
 * so a short window is a cheap, noisier estimate of the same level.
 */
#ifndef GS_FIDELITY_H
#define GS_FIDELITY_H

#include "physics/params.h"

#include <stddef.h>

typedef struct opt_fidelity {
  int slices;                 /* model.slices, 0 = base's                    */
  double measure_revolutions; /* steady.measure_revolutions, 0 = base's      */
  double max_revolutions;     /* steady.max_revolutions, 0 = base's (raised to
                                 measure_revolutions + 1 when below it)      */
} opt_fidelity;

/* Write the non-zero fields of f into p (in place). */
void fidelity_apply(gs_params *p, const opt_fidelity *f);

/* "6 slices, 2 rev window, cap 20 rev" of p (the effective values). */
void fidelity_describe(const gs_params *p, char *buf, size_t len);

#endif
