/* stiffness_fe.h - `gesopt stiffness --fe`: the finite-element reference of
 * the outer ring on the GES (src/fe/fe_ges.h) beside the beam, radial and
 * seed couplings' values of the same quantities (docs/model.md
 * "Finite-element reference").  Prefix stiffness_fe_. */
#ifndef GS_STIFFNESS_FE_H
#define GS_STIFFNESS_FE_H

#include "base/err.h"
#include "physics/params.h"

#include <jansson.h>

/* The `fe` object of stiffness --json: the FE at mesh level 1 and, when
 * levels >= 2, the convergence against level 2 (mesh.change_percent), and
 * `couplings`.  GS_EINPUT when the slot does not fit (the post constraint). */
gs_status stiffness_fe_compute(const gs_params *p, int levels, json_t **fe, gs_error *err);

/* The text table of an `fe` object. */
void stiffness_fe_print(const json_t *fe);

#endif
