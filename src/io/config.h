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

/* The model's revision, hashed into cfg_model_hash: bumped by a change of
 * the code that gives a design other results under the same config keys.
 *   1  up to 2026-12-20
 *   2  the ring keeps at least ceil(n/2) modes (ring_mode_count): designs
 *      with n > 2 ring.modes (n > 24 at the defaults) changed
 *   3  the default model form is the seed's own, ring.flexure quasi_static
 *      and ges.coupling seed (was modal / beam); a store made under the old
 *      default is refused saying so (optim/store_diff.c)
 *   4  the quasi-static ring's condensation (src/physics/qs_ring.c): tangent
 *      predictor, a factor kept across solves, the rhs reusing its loads;
 *      the quasi_static forms' trajectories changed (level within its
 *      scatter, docs/performance.md), modal and rigid ones did not
 *   5  issue 39: the slice law's a^(1/9) by contact_root9 (was
 *      exp(log(a)/9)) and its divided differences by a reciprocal kept per
 *      design, the roller windage's laminar branch in closed form; every
 *      form's trajectory changed (levels within their scatter,
 *      docs/performance.md "Half the cost of a design's envelope"); the
 *      new key steady.measure_last_block (default false) is hashed
 *   6  the default form is quasi_static / fe (was quasi_static / seed: a
 *      store made under the old default is refused saying so); the static
 *      model under fe is built on the FE boundary alone (the fe forms'
 *      starts and their trajectories changed); and issue 36 (item 20):
 *      the spatial model's per-slice sums odd in x (the contact's tilt
 *      moment, the tractions' skew moment) pairwise over mirrored slices
 *      (contact_odd_sum), so that at zero misalignment no roller tilts,
 *      skews or moves axially (the skew grew from their rounding residue
 *      to the pocket limit) and the spatial model equals the planar one;
 *      spatial results changed; the analytic forms' planar ones did not
 *      (bit-identical) */
#define GS_MODEL_REVISION 6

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
