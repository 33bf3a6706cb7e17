/*
 * config.h - YAML configs with located errors, converted to SI gs_params.
 *
 * A config is a YAML mapping of sections (bearing, cage, lube, ges, ring,
 * operating, model, solver, steady, envelope, design).  Every key names its
 * engineering unit (_mm, _um, _deg, _rpm, _N, _GPa, ...); the schema table in
 * config_schema.c is the single place where units are converted to SI.
 *
 * Errors: every problem found in a file is reported, one line each, as
 *   FILE:LINE:COL: KEY.PATH: expected WHAT, found WHAT
 * Unknown keys get the nearest valid key suggested; duplicate keys, wrong
 * types, out-of-range values, NaN/inf and physically inconsistent geometry
 * are refused.  All such errors have code GS_EINPUT.
 *
 * Prefix cfg_: one module over config_schema.c, config_yaml.c,
 * config_check.c, config_scenario.c, config_ranges.c and sim_hash.c.
 */
#ifndef GS_CONFIG_H
#define GS_CONFIG_H

#include "base/err.h"
#include "physics/params.h"

#include <jansson.h>

/* Fill p with the built-in defaults (the default bearing, shared/MODEL.md
 * section 14).  Never fails. */
void cfg_defaults(gs_params *p);

/* Load a YAML file over the defaults, then apply the `dotted.key=value`
 * overrides in sets[0..nsets-1] (validated the same way; errors name the
 * option), then check physical consistency.  On error err lists every
 * problem found; p holds the built-in defaults when the file cannot be read
 * (one error: the file and why), else whatever was read. */
gs_status cfg_load(const char *path, const char *const *sets, int nsets,
                   gs_params *p, gs_error *err);

/* Load from a memory buffer (name is used in messages).  For tests and the
 * fuzzer. */
gs_status cfg_load_buffer(const char *name, const char *buf, size_t len,
                          const char *const *sets, int nsets, gs_params *p,
                          gs_error *err);

/* Apply one `dotted.key=value` override (value in the key's own unit).
 * `origin` names where it came from in messages (e.g. "--set").  Does not
 * run the consistency check. */
/* Where config file PATH writes KEY ("section.key"): the 1-based line and
 * column of its value into *line / *col, 1; 0 when the file does not write
 * it (the value is the default or came from --set) or cannot be read.
 * For messages that name keys (cfg_check_plausible's, the consistency
 * checks'): the command line puts each at its file:line:col. */
int cfg_key_mark(const char *path, const char *key, unsigned long *line, unsigned long *col);

gs_status cfg_set(gs_params *p, const char *assignment, const char *origin,
                  gs_error *err);

/* Scenario s (0-based) of p->design.scenarios applied over p into out
 * (out may be p): each override through cfg_set, in order (params.h
 * design_scenario; the loader has checked them, and the scenario as a
 * whole, cfg_check and the plausible ranges included).  GS_EINTERNAL for
 * no such scenario, else cfg_set's status. */
gs_status cfg_scenario_apply(const gs_params *p, int s, gs_params *out, gs_error *err);

/* Physical consistency of the whole parameter set (rollers fit on the pitch
 * circle, beams inside D_o, span 2 pi / n - alpha > 0, positive raceway
 * radii, ...).  Reports all problems. */
gs_status cfg_check(const gs_params *p, gs_error *err);

/* Read a scalar key in its config unit (for sweeps and reports). */
gs_status cfg_get(const gs_params *p, const char *key, double *value,
                  gs_error *err);

/* The resolved config in its own units, as a JSON object of sections
 * (new reference). */
json_t *cfg_to_json(const gs_params *p);

/* GS_MODEL_REVISION, the model's revision hashed first into cfg_model_hash,
 * is physics/params.h's (the FE cache below io/ keys on it too). */


/* A stable 64-bit hash of every model and solver setting that changes a
 * simulation result (everything but the design variables, the operating
 * point, the support kind, the envelope and the optimiser settings).  Used by
 * the evaluation store to refuse mixing results from different models. */
unsigned long long cfg_model_hash(const gs_params *p);

/* A config key's one-line meaning and its config unit ("" for none), for
 * axis labels: "radial beam thickness H (design variable)", "mm".  NULL
 * (and *unit "") for a key the schema does not have. */
const char *cfg_key_help(const char *key, const char **unit);

#endif
