/* stiffness_harmonics.h - `gesopt stiffness`'s harmonic coincidences
 * (solve/harmonics.h): the resonances of the design against k f_vc at
 * every envelope point, in JSON and as text.  Kept apart from
 * cmd_stiffness.c so that the command's other parts change on their own. */
#ifndef GS_STIFFNESS_HARMONICS_H
#define GS_STIFFNESS_HARMONICS_H

#include "base/err.h"
#include "physics/params.h"
#include "solve/harmonics.h"

#include <jansson.h>

/* Add "harmonic_coincidences" (harmonics_json) and "harmonic_points" (per
 * envelope point: load, speed, f_vc, the rigid support's resonance) to j.
 * 0, or -1 when out of memory. */
int stiffness_harmonics_json(json_t *j, const harmonics *h);

/* The coincidences as text on stdout. */
void stiffness_harmonics_print(const harmonics *h);

#endif
