/*
 * constraints.h - the design constraints of shared/MODEL.md section 13, each
 * written as a normalised g <= 0 (g = 0.1 means 10% over the limit, its
 * negative is the margin reported in best.json):
 *
 *   CON_STRESS      dynamic_factor sigma_qs(F_max) / (allowable/safety) - 1
 *   CON_DEFLECTION  delta_static(F_max) / (H' (1 - deflection_margin)) - 1
 *   CON_K_MIN       1 - k_radial / k_min             (only when k_min > 0)
 *   CON_K_MAX       k_radial / k_max - 1             (only when k_max > 0)
 *   CON_FIT         (R + H/2 + H' - (D_o/2 - min_wall)) / ((D_o - D_i)/2),
 *                   R = D_i/2 + t_s + H' + H/2 (MODEL.md section 9)
 *   CON_SPAN        alpha n / (2 pi) - 1   (phi = 2 pi/n - alpha > 0; this
 *                   one must be strictly negative)
 *   CON_GAP         1 - H'/min_gap                   (when min_gap > 0)
 *   CON_THICKNESS   1 - H/min_thickness              (when min_thickness > 0)
 *   CON_POST        1 - min(w_A, w_B) / min_post     (when min_post > 0): the
 *                   narrower of the two posts the slot leaves in each
 *                   transition zone, w_A = slot_position (alpha R - slot),
 *                   w_B = (1 - slot_position)(alpha R - slot), slot the
 *                   slot width (H' unless ges.slot_width_mm is set;
 *                   physics/geometry.h); a slot that does not fit gives
 *                   w < 0 and g > 1
 *   CON_CRITICAL    1 - min(s, 10) / s_req           (when the config has a
 *                   rotor and design.critical_speed_margin_pct > 0): s the
 *                   smallest separation margin |N_c - N|/N of a forward
 *                   critical speed of the rotor from an envelope speed,
 *                   each envelope point with its own bearing stiffness in
 *                   series with the static evaluator's k_radial
 *                   (solve/rotor_chain.h); s_req the required margin
 *                   (API 684's separation margin, docs/model.md)
 *
 * F_max is the largest radial load of the envelope.  The geometric ones
 * (fit, span, gap, thickness, post) are checked first; only when they hold is the
 * static evaluator called (quasi-static rigid ring on the n beams,
 * ges_static_load), which gives k_radial, delta_static and sigma_qs.  All of
 * them are checked before any simulation: an infeasible design is never
 * simulated (the optimiser gives it a penalty, see opt.h).
 *
 * The static evaluator is a function pointer so that tests plug analytic
 * ones through the same code path; opt_static_ges() is the real one: the
 * stiffness from the rigid ring on the n beams (ges_static_load), stress and
 * groove closing the larger of that and the bearing's quasi-static solution
 * on the flexible ring (qs_solve), which bends between the beams.
 *
 * Prefix con_ (constraints.c); opt_static_fn, the static evaluator's type,
 * keeps the outer loop's opt_ (opt.h).
 */
#ifndef GS_CONSTRAINTS_H
#define GS_CONSTRAINTS_H

#include "base/err.h"
#include "physics/params.h"

typedef enum con_index {
  CON_STRESS = 0, CON_DEFLECTION, CON_K_MIN, CON_K_MAX, CON_FIT, CON_SPAN,
  CON_GAP, CON_THICKNESS, CON_CRITICAL, CON_POST, CON_COUNT
} con_index;

/* The constraints with a column of their own in the store's evaluations
 * table (optim/store.h, schema 1): all but CON_CRITICAL and CON_POST, whose
 * refusals the store records in the status text ("infeasible: post"). */
#define CON_STORED CON_CRITICAL

/* The names are those of docs/model.md section "Beam stress and static
 * deflection" and of every output (stiffness, best.json, the report):
 * stress_max is beam_stress_checked, deflection static_deflection. */
typedef struct opt_static {
  double k_radial;     /* support radial stiffness, N/m                     */
  double deflection;   /* static deflection (checked): max of the two below, m */
  double stress_max;   /* checked beam stress (no dynamic factor): max of
                          the rigid-ring and flexible-ring stresses, Pa      */
  double deflection_rigid_ring;  /* n beams on a rigid ring, m (0: unknown) */
  double closing_flexible_ring;  /* ring translation + largest flexure on
                                    the flexible ring, m (0: unknown)       */
  double stress_rigid_ring;      /* beam_stress_rigid_ring, Pa (0: unknown) */
  double stress_flexible_ring;   /* beam_stress_flexible_ring, Pa (0: unknown) */
} opt_static;

/* Static response of the design in p (p->ges) to a radial load (N) along
 * p->operating.load_angle.  Returns GS_OK or an error with a message. */
typedef gs_status (*opt_static_fn)(void *ctx, const gs_params *p, double load,
                                   opt_static *s, gs_error *err);

typedef struct con_values {
  double g[CON_COUNT];  /* normalised constraint values (dimensionless)      */
  int set[CON_COUNT];   /* 1 where g was evaluated (limit set and reached)   */
  int feasible;         /* 1 when every evaluated g holds                    */
  int static_done;      /* 1 when the static evaluator ran                   */
  double violation;     /* sum of max(0, g) over the evaluated ones          */
  opt_static st;        /* static response (valid when static_done)          */
  double critical_margin; /* CON_CRITICAL: the smallest separation margin s,
                             fraction (valid when set[CON_CRITICAL];
                             INFINITY: no forward critical speed)            */
  int critical_worst;   /* its envelope point (0-based)                      */
} con_values;

/* Evaluate the constraints of the design in p (already applied to p->ges)
 * for the largest envelope load max_load (N).  A failing static evaluator
 * returns its status (the design counts as failed, see opt.h). */
gs_status con_evaluate(const gs_params *p, double max_load, opt_static_fn fn, void *ctx,
                       con_values *c, gs_error *err);

/* Short name: "stress", "deflection", "k_min", "k_max", "fit", "span",
 * "gap", "thickness", "critical_speed", "post". */
const char *con_name(int i);

/* A constraint as every output states it (best.json, the report, stiffness,
 * static): the quantity checked, its limit, the unit both are in, the load
 * case it is taken at, pass / fail, and one margin convention:
 *   margin = 100 (limit - value) / limit  %  for an upper limit (value <= limit)
 *   margin = 100 (value - limit) / limit  %  for a lower limit (value >= limit)
 * negative when violated; active when the margin is below CON_ACTIVE_PCT
 * (the design sits on the constraint).  For every constraint but fit the
 * margin is -100 g (the normalisations above divide by the limit); fit
 * compares the outer radius of the groove band R + H/2 + H' with
 * D_o/2 - min_wall. */
#define CON_ACTIVE_PCT 1.0
#define CON_LOAD_CASE 128

typedef struct con_desc {
  const char *name;         /* con_name                                     */
  const char *requirement;  /* plain text, "design beam stress <= allowable
                               / safety factor"                             */
  const char *unit;         /* "MPa", "um", "N/m", "mm", "-"                */
  double value, limit;      /* in unit                                      */
  int upper;                /* 1: value <= limit; 0: value >= limit         */
  int pass;
  double margin_pct;        /* as above                                     */
  int active;               /* margin_pct < CON_ACTIVE_PCT                  */
  char load_case[CON_LOAD_CASE]; /* "static, F_r = 1400 N (largest envelope
                               load), 10000 r/min" or "geometry"            */
} con_desc;

/* Describe constraint i of c (con_evaluate of p at max_load).  0 when
 * constraint i was not evaluated (limit unset, or the static check did not
 * run), else 1 with *d filled. */
int con_describe(const gs_params *p, double max_load, const con_values *c, int i, con_desc *d);

/* The constraints of c that fail, each as "name value unit > limit unit"
 * (con_describe's quantity, e.g. "stress 577.1 MPa > 533.3 MPa",
 * "critical_speed 13.7 % < 15 %"), joined by "; " into buf ("" when all
 * pass).  Returns how many fail. */
int con_fail_words(const gs_params *p, double max_load, const con_values *c, char *buf,
                   size_t len);

/* The load the static constraints are checked at, as the optimiser takes
 * it (opt.c): the largest radial load of p's envelope points with a weight
 * > 0, the operating point's when the envelope is empty. */
double con_max_load(const gs_params *p);

/* The real static evaluator: ges_static_load() on p->ges (ctx unused). */
gs_status opt_static_ges(void *ctx, const gs_params *p, double load, opt_static *s,
                         gs_error *err);

#endif
