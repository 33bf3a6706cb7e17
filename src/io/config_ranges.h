/*
 * config_ranges.h - plausible physical ranges of the config keys a unit slip
 * is likely to hit.
 *
 * The schema's range (config_schema.c) is what the model can compute; this table
 * is what a bearing and a groove elastic support of this class are made of
 * (a miniature bearing to a large aero main-shaft bearing).  A value inside
 * the schema's range but outside the plausible one is almost always a unit
 * slip: 0.4e-3 typed into ges.beam_thickness_mm (metres into a mm key)
 * gives k = 4.4 N/m and a deflection of metres, and the model happily
 * computes it.  Such a value is refused as bad input, with the range and
 * the likely slip named:
 *   "ges.beam_thickness_mm = 0.0004: expected 0.05–10 mm; a value in metres?"
 * The slip is the unit factor that would bring the value into range (m, um
 * for a mm key; m, mm for an um key; rad for a deg key; Pa for MPa / GPa;
 * rad/s for r/min).
 */
#ifndef GS_CONFIG_RANGES_H
#define GS_CONFIG_RANGES_H

#include "base/err.h"
#include "physics/params.h"

#include <stddef.h>

/* One plausible range, in the key's config unit. */
typedef struct cfg_range {
  const char *key;   /* dotted key, as in the schema                   */
  double lo, hi;     /* plausible range, config unit, inclusive        */
  const char *unit;  /* config unit as printed ("mm", "deg", ...)      */
} cfg_range;

/* The table and its length (for help texts and tests). */
const cfg_range *cfg_ranges(size_t *count);

/* The plausible range of key, or NULL when it has none. */
const cfg_range *cfg_range_of(const char *key);

/* Check every key of p that has a plausible range; every value outside is
 * one line of err (GS_EINPUT), as above.  GS_OK when all are plausible. */
gs_status cfg_check_plausible(const gs_params *p, gs_error *err);

#endif
