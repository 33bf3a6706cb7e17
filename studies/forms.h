/*
 * forms.h - the model-form spread of one design: its level at one
 * operating point under every model form of the outer ring and the GES
 * coupling (ring.flexure modal | quasi_static, ges.coupling beam | radial
 * | seed | fe: eight forms; docs/model.md section 13) and on the rigid support,
 * so that a designer sees how much the answer depends on the form.
 *
 * The seven simulations go through the study engine (study.h): the store
 * of the study folder serves what it holds, the rest runs in parallel.
 * Nothing here prints.
 */
#ifndef GS_FORMS_H
#define GS_FORMS_H

#include "base/err.h"
#include "optim/breakeven.h"
#include "optim/constraints.h"
#include "optim/verdict.h"
#include "physics/params.h"
#include "studies/study.h"

#include <jansson.h>
#include <stddef.h>

#define FORMS_COUNT GES_FORM_COUNT /* params.h: every spread flexure x coupling */

typedef struct forms_row {
  int flexure;            /* ring_flexure                                  */
  int coupling;           /* ges_coupling                                  */
  int steady;             /* 1: level_dB is valid                          */
  double level_dB;        /* inner ring level, dB re 9.81e-3 m/s^2         */
  double difference_dB;   /* level_dB - rigid level (< 0: quieter)         */
  verdict v;              /* against the rigid support (optim/verdict.h)   */
  int over_allowable;     /* 1: the stress constraint fails under this form
                             (con_describe's rule: dynamic factor x checked
                             static beam stress > allowable / safety factor,
                             at the largest envelope load), the one rule of
                             every stress flag                             */
  int con_done;           /* 1: con holds this form's constraints          */
  con_values con;         /* every constraint under this form (con_evaluate
                             with opt_static_ges at con_max_load)          */
  double cage_slip;       /* fraction                                      */
  double f_vc;            /* Hz                                            */
  double beam_stress_max; /* largest of the dynamic run, Pa (shown, not
                             flagged: the flag is the constraint's)        */
  int travel_stop_contact;/* 1: the design rests on its travel stop under
                             this form (sim_result.travel_stop_contact)    */
  char reason[160];       /* why not steady, "" if steady                  */
  breakeven damping;      /* break-even support damping (forms_spread_damping;
                             state BREAKEVEN_NOT_RUN when not searched)    */
} forms_row;

typedef struct forms_spread {
  forms_row row[FORMS_COUNT]; /* modal beam, radial, seed, quasi_static ... */
  int default_row;        /* the row of the given config's own form, -1 if
                             its form (e.g. a rigid ring) is not one of six */
  int project_row;        /* the row of the project's default form
                             (cfg_defaults: quasi_static / fe)             */
  int rigid_steady;
  double rigid_dB;        /* the rigid support's level, dB                  */
  double load_N, speed_rpm;
  double scatter_dB;      /* of a difference, at the run's window (verdict.h) */
  double allowable_stress; /* ges.allowable_stress, Pa                      */
  double stress_limit;    /* allowable / design.safety_factor, Pa           */
  double max_load;        /* N, the load the constraints are checked at     */
  gs_params base;         /* the config the spread ran (its design, the
                             constraints' limits)                          */
  int over_allowable;     /* forms whose stress constraint fails            */
  int infeasible;         /* forms under which any constraint fails         */
  /* the break-even support damping search (forms_spread_damping) */
  int damping_searched;   /* 1: every row's damping was searched             */
  double damping_low, damping_high, damping_tolerance; /* design.damping_*   */
  double damping_ges, damping_ring; /* the config's ges. / ring.damping_ratio */
  int damping_runs;       /* extra simulations asked for (rows x dampings)   */
  int damping_served;     /* of them, served from the store                  */
  int damping_batches;    /* study_evaluate calls (ends, then each bisection) */
} forms_spread;

/* Simulate p's design at p->operating under the six forms and on the rigid
 * support.  GS_OK when every request was answered (see each row's steady),
 * else as study_evaluate. */
gs_status forms_spread_run(const gs_params *p, const study_setup *s, forms_spread *out,
                           gs_error *err);

/* The break-even support damping of every row of f (forms_spread_run's
 * result for p): under each form, D = L_GES - L_rigid at design.damping_low
 * and design.damping_high and the zero between them (optim/breakeven.h),
 * with ges.damping_ratio = ring.damping_ratio = zeta, at p's operating
 * point and fidelity.  The rigid level is f's: the rigid support has
 * neither beams nor ring modes, so the damping does not change it (checked
 * to the bit at the default point).  The runs go through the study engine
 * into s->out_dir/damping (created; a second run re-simulates nothing).
 * Sets f->damping_* and each row's damping.  GS_OK, or study_evaluate's
 * error (GS_EINTR when interrupted). */
gs_status forms_spread_damping(const gs_params *p, const study_setup *s, forms_spread *f,
                               gs_error *err);

/* In words into buf: what the config's form says against the rigid
 * support (verdict.h, difference scatter scatter_dB) and under how many of
 * the six forms that holds ("quieter than the rigid support under 6 of 6
 * model forms", or which forms disagree, each with its break-even phrase
 * "at the assumed damping 0.02; quieter above a support damping ratio of
 * 0.041" when f->damping_searched).  Returns the number of forms that
 * agree. */
int forms_spread_words(const forms_spread *f, double scatter_dB, char *buf, size_t len);

/* The spread as JSON (new reference). */
json_t *forms_spread_json(const forms_spread *f);

/* Write forms_spread_json(f) to DIR/forms.json atomically (io/fileio.h).
 * GS_ENOMEM, or fileio's errors. */
gs_status forms_spread_write(const forms_spread *f, const char *dir, gs_error *err);

#endif
