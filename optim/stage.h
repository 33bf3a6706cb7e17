/*
 * stage.h - the staged outer loop (design.strategy: staged, the default): a
 * global strategy for an expensive, noisy, jagged, mixed-integer objective.
 *
 *   1. screening   a space-filling sample of design.screen_designs designs
 *                  over every n in [n_min, n_max] and the free ones of
 *                  (H, H', alpha) at the screening fidelity
 *                  design.screen_slices, design.screen_measure_revolutions,
 *                  design.screen_max_revolutions (fidelity.h): with n free
 *                  and a budget of at least one design per n, a sliced
 *                  Latin hypercube (sample.h: every n the same number m of
 *                  designs, the budget rounded up to a multiple of the n
 *                  count; each n a Latin hypercube of its own, the whole
 *                  one over N m levels, bounds included); else a Sobol
 *                  sample with n stratified by rank.  Samples the
 *                  constraints refuse are moved to the constraint boundary
 *                  first (bisection on the static model, opt_check: no
 *                  simulation), where constrained optima lie;
 *                  With design.screen_sample: grid, a full-factorial grid
 *                  instead (design.grid_levels_n values of n, evenly spread
 *                  and rounded, design.grid_levels values of each free
 *                  continuous variable, bounds included): the brute force
 *                  that the staged search is checked against, and the
 *                  dense map of scripts/dense_map.sh;
 *   2. search      design.search_designs designs, one at a time, each the
 *                  maximiser of the expected improvement (gp.h) of a
 *                  Gaussian process fitted to every design simulated so far
 *                  at the screening fidelity, over the
 *                  promising region: the box of the best quarter of the
 *                  designs by posterior mean, widened by STAGE_BOX_MARGIN of
 *                  each range (every third proposal over the whole space:
 *                  a narrow resonance dip need not lie in that box).  EI is maximised with NLopt GN_DIRECT_L and
 *                  polished with LN_BOBYQA; designs already evaluated (same
 *                  n and within STAGE_MIN_DIST in unit coordinates) have
 *                  EI 0.  Constraints: the level surrogate is fitted to
 *                  simulated designs only (imputing a level for infeasible
 *                  ones puts a cliff into it that a stationary GP fits as
 *                  noise); a second GP models the largest normalised
 *                  constraint value g_max (constraints.h, clipped at
 *                  STAGE_G_CLIP) of every evaluated design, and EI is
 *                  weighted by the probability of feasibility
 *                  Phi(-mu_g / s_g) (constrained EI: Schonlau, Welch &
 *                  Jones 1998; Gardner et al. 2014).  The search ends early when the largest EI falls
 *                  below STAGE_EI_STOP_DB;
 *   3. confirmation the design.confirm_count best designs by posterior mean,
 *                  the best of each n first (distinct n: the level is
 *                  jagged in n), feasible, by their screening level when
 *                  there was no search stage (design.search_designs: 0),
 *                  and the best observed design, each passed over when the
 *                  constraints refuse it at the confirmation fidelity (the
 *                  static model's slices), are simulated again at the
 *                  confirmation fidelity design.confirm_slices,
 *                  design.confirm_measure_revolutions (a longer window than
 *                  the config's: less scatter), design.confirm_max_revolutions;
 *                  with design.objective: robust, each also at
 *                  design.robust_samples tolerance samples (H, H', alpha
 *                  normal with 1-sigma design.tol_*: the manufactured part
 *                  scatters around a fixed variable too), and its value is
 *                  the mean of the energy-mean objective over the nominal
 *                  and the feasible samples.  The chosen design is the one
 *                  with the smallest confirmed value; candidates within the
 *                  value's scatter of it are reported as ties.
 * Then the seed's design (n 24, H 0.4 mm, H' 1.2 mm, alpha 2.5 deg) is
 * evaluated at the confirmation fidelity as a reference row, and the verdict
 * (verdict.h) compares the chosen design and the seed's with the rigid
 * support at every envelope point and overall (the same aggregation of the
 * rigid levels).
 *
 * Each fidelity has its own opt_run (opt.h: rigid baseline, constraints,
 * store, parallel points; the fidelity travels with every work item, so MPI
 * ranks use it) and its own store: the store handed in when its model hash
 * (cfg_model_hash of the base config with the fidelity applied, xor
 * hash_salt) is the config's, else store_dir/store-<16 hex>.sqlite (as
 * studies do).  fix_* flags hold a variable at the config's value in every
 * stage (opt_space).
 *
 * Scenarios (design.scenarios, K >= 1 named sets of config-key overrides,
 * io/config.h cfg_scenario_apply; docs/optimiser.md "Robust design over
 * plausible models"): every scenario has its own opt_run per fidelity, on
 * its own model (so its own store, as above, and its own rigid baseline,
 * or that of an earlier scenario whose rigid support is the same model:
 * the rigid support reads no ring or ges key).  A design is checked
 * against the constraints under every scenario first (opt_check): refused
 * by one, it is that scenario's evaluation, infeasible, nothing simulated;
 * else it is evaluated under each and its objective is the aggregate
 * (objective.h obj_scenario_aggregate, design.scenario_aggregate: worst |
 * mean; worst whenever a scenario penalised it).  Every stage works on the
 * aggregate; the levels kept per design (the verdict's points, the seed's,
 * the form spread's own form) are the first scenario's, whose model is
 * also stage_confirm_params'.  After the choice res->scenario holds the
 * chosen design under each at the confirmation fidelity, against its own
 * rigid levels.  Without design.scenarios the config is the one scenario
 * and everything is as before.
 *
 * Resume: every stage is deterministic (Sobol sample; the GP fit and the EI
 * maximisation depend only on the data, in order; NLopt's DIRECT and BOBYQA
 * are deterministic), so a killed run replayed against its stores asks for
 * the same designs in the same order, serves every stored point and
 * continues simulating in the stage where it was killed.
 *
 * Budgets: design.max_evaluations does not apply to the staged strategy
 * (each stage has its own budget); infeasible designs are free (no
 * simulation), as in opt.h.  design.max_time_s (wall s from stage_solve's
 * start, 0 = none) is checked between designs: once reached, screening and
 * search end, confirmation confirms its first candidate only and skips the
 * seed's design, each stage's note says so and res->out_of_time is set (the
 * command line then skips the design run and the model-form spread).  A
 * time-budgeted run is not replayed exactly by --resume (the budget's end
 * depends on the machine).
 */
#ifndef GS_STAGE_H
#define GS_STAGE_H

#include "optim/opt.h"
#include "optim/breakeven.h"
#include "optim/verdict.h"

#define STAGE_COUNT 3
#define STAGE_MAX_CONFIRM 16
#define STAGE_BOX_MARGIN 0.15     /* widening of the promising box (unit coords) */
#define STAGE_MIN_DIST 0.01       /* designs closer than this are the same       */
#define STAGE_EI_STOP_DB 1e-3     /* search ends below this expected improvement */
#define STAGE_G_CLIP 2.0          /* clip of g_max in the constraint surrogate   */
/* the search's proposals on a grid coarser than the store's key (steps of
 * 1e-4 mm and 1e-4 deg): 1 um for H and H', 0.01 deg for alpha */
#define STAGE_PROPOSAL_H_STEPS 10
#define STAGE_PROPOSAL_ALPHA_STEPS 100

typedef struct stage_setup {
  const gs_params *base;    /* config (copied)                                */
  par_point_fn point_fn;
  void *point_ctx;
  opt_static_fn static_fn;
  void *static_ctx;
  opt_store *store;         /* the config's store (its model hash), or NULL   */
  const char *store_dir;    /* folder of the other stores; NULL: memory only  */
  unsigned long long hash_salt; /* xor-ed into every model hash (test objective) */
  const char *config_json;  /* recorded in the stores it opens (may be NULL)  */
  int jobs;
  volatile int *cancel;
  opt_progress_fn progress;
  opt_log_fn log;
  void *cb_ctx;
} stage_setup;

typedef struct stage_report {
  const char *name;         /* "screen", "search", "confirm"                  */
  char fidelity[96];        /* fidelity_describe                              */
  int budget;               /* designs asked for                              */
  int designs;              /* distinct designs evaluated in the stage        */
  int simulated;            /* of those feasible (simulated or served)        */
  int simulations;          /* point simulations run (this process)           */
  int served;               /* point results served from the store            */
  double wall_s;            /* wall time of the stage, s                      */
  char note[200];           /* how it ended                                   */
} stage_report;

typedef struct stage_candidate {
  opt_design d;
  double search_mean;       /* GP posterior mean at the screening fidelity, dB */
  double observed;          /* its screening-fidelity objective, dB           */
  double confirmed;         /* confirmed value (nominal or robust mean), dB   */
  double nominal;           /* nominal objective at confirmation, dB          */
  double sd;                /* robust: std over nominal + samples, dB (0 else)*/
  int samples;              /* robust: feasible tolerance samples used        */
  int infeasible_samples;
  int feasible;
  char status[128];
} stage_candidate;

typedef struct stage_point_verdict {
  double load, speed, weight;   /* N, rad/s                                   */
  double level_dB;              /* chosen design, confirmation fidelity       */
  double rigid_dB;              /* rigid support, confirmation fidelity       */
  double seed_dB;               /* seed's design                              */
  double diff_dB;               /* level - rigid                              */
  verdict_kind kind;
  char words[VERDICT_WORDS];
} stage_point_verdict;

/* The chosen design's envelope objective under one model form
 * (ring.flexure x ges.coupling), aggregated like the optimiser's objective
 * (opt_levels_objective) at the confirmation fidelity, against the rigid
 * objective of the verdict (the rigid support has neither ring flexure nor
 * beams: one rigid objective serves every form). */
#define STAGE_FORMS GES_FORM_COUNT /* params.h: every spread flexure x coupling */
typedef struct stage_form {
  int flexure, coupling;        /* ring_flexure, ges_coupling                 */
  int own;                      /* 1: the config's form (the optimised one)   */
  int project_default;          /* 1: the project's default form              */
  int done;                     /* 1 when simulated (or the own form's)       */
  double objective_dB;          /* penalised where a point is not steady, dB  */
  double rigid_objective_dB;    /* the verdict's rigid objective, dB          */
  double diff_dB;               /* objective_dB - rigid_objective_dB          */
  verdict_kind kind;
  char words[300];
  char status[128];             /* "ok", "partial: ...", "failed: ..."        */
  int nsteady;                  /* steady points of npts                      */
  double stress_max;            /* quasi-static beam stress at the largest
                                   envelope load under this form, Pa           */
  int stress_ok;                /* 1 when the stress constraint holds         */
  int con_done;                 /* 1: con holds this form's constraints       */
  con_values con;               /* every constraint under this form, checked
                                   as the optimiser checks them (con_evaluate
                                   at the largest envelope load)             */
  double level_dB[GS_MAX_ENVELOPE]; /* at res->point[i] (NaN: not steady)   */
  breakeven damping;            /* its break-even support damping over the
                                   envelope (stage_result.damping_searched)   */
} stage_form;

/* The chosen design under one scenario of design.scenarios, at the
 * confirmation fidelity (stage_solve; stage.h "Scenarios"). */
typedef struct stage_scenario {
  char name[GS_SCENARIO_NAME];
  double objective_dB;          /* its envelope objective, as the optimiser
                                   computes it (penalised where not steady) */
  double rigid_objective_dB;    /* its rigid levels aggregated alike over the
                                   points steady on both supports, dB         */
  double diff_dB;               /* objective_dB - rigid_objective_dB          */
  verdict_kind kind;
  char words[VERDICT_WORDS];
  char status[128];             /* "ok", "partial: ...", ...                  */
  int rigid_from;               /* the scenario whose rigid runs serve it
                                   (itself: its own)                         */
} stage_scenario;

typedef struct stage_result {
  int found;                    /* 1 when a design was confirmed              */
  int interrupted;
  int out_of_time;              /* 1 when design.max_time_s ended a stage      */
  opt_design best;
  double objective;             /* confirmed value, dB                        */
  double nominal;               /* its nominal objective at confirmation, dB  */
  int feasible;
  con_values con;
  char status[128];
  stage_report stage[STAGE_COUNT];
  int ncand;
  stage_candidate cand[STAGE_MAX_CONFIRM];
  int chosen;                   /* index into cand                            */
  int ties;                     /* other candidates within the scatter        */
  /* the verdict */
  double scatter_dB;            /* difference scatter S (verdict.h), dB       */
  double window;                /* the confirmation's window, cage revolutions */
  double rigid_objective;       /* the rigid levels aggregated alike, dB      */
  double verdict_objective;     /* the chosen design's levels over the points
                                   steady on both supports (the verdict's,
                                   like with like with rigid_objective), dB */
  int left_out;                 /* points not steady on a support: penalised
                                   in the objective, left out of the verdict */
  char left_out_points[256];    /* "1 N / 10000 r/min (GES), ..." or ""      */
  double diff_dB;               /* nominal - rigid_objective                  */
  verdict_kind kind;
  char words[VERDICT_WORDS];
  char caution[400];            /* verdict_caution of the confirmation
                                   fidelity, "" when it is not coarser      */
  opt_design seed;
  int seed_feasible;
  double seed_objective;        /* dB (NaN when infeasible or failed)          */
  double seed_scenarios_objective; /* with design.scenarios: the seed's
                                   objective as the optimiser judged it (the
                                   scenarios' aggregate), dB; NaN without  */
  char seed_status[128];
  verdict_kind seed_kind;
  char seed_words[VERDICT_WORDS];
  char seed_vs_best[VERDICT_WORDS];      /* the chosen design against the seed's      */
  int npts;
  stage_point_verdict point[GS_MAX_ENVELOPE];
  char coverage[600];
  int unexplored;               /* free variables left unexplored             */
  /* the model-form spread over the envelope (stage_form_set; nforms 0 when
   * it was not run) and its sentence (stage_forms_summary) */
  int nforms;
  stage_form form[STAGE_FORMS];
  char forms_words[2000];
  /* the break-even support damping of every form over the envelope
   * (optim/breakeven.h; run by the command line after the spread, at the
   * fidelity named in damping_fidelity, against the rigid objective at
   * that fidelity; damping_searched 0 when it was not run) */
  int damping_searched;
  double damping_low, damping_high, damping_tolerance; /* design.damping_*  */
  double damping_assumed;       /* ges.damping_ratio when it equals
                                   ring.damping_ratio, else NaN             */
  double damping_rigid_objective; /* dB, at the search's fidelity           */
  double damping_scatter_dB;    /* difference scatter at its window         */
  int damping_runs, damping_served; /* simulations asked for, of them stored */
  char damping_fidelity[96];    /* "6 slices, 2 rev window, cap 20 rev"     */
  /* design.scenarios (nscenarios 0 without): the chosen design under each;
   * objective is their aggregate (scenario_aggregate) */
  int nscenarios;
  stage_scenario scenario[GS_MAX_SCENARIOS];
  scenario_aggregate aggregate;
  int quieter_in;               /* scenarios whose verdict is quieter         */
  char scenarios_words[1200];   /* "quieter than the rigid support in 1 of 2
                                   scenarios (ring-dynamics: louder ...)"   */
} stage_result;

typedef struct stage_run stage_run;

gs_status stage_create(const stage_setup *s, stage_run **out, gs_error *err);

/* opt_check_params and the staged budget (design.confirm_count at most
 * STAGE_MAX_CONFIRM): what stage_create refuses, without a run. */
gs_status stage_check_params(const gs_params *p, gs_error *err);
void stage_destroy(stage_run *r);

/* Run the stages.  GS_OK at the end, GS_EINTR when cancelled (resumable:
 * res holds what was done), another status for a failure that is not a
 * result (store, memory, MPI). */
gs_status stage_solve(stage_run *r, stage_result *res, gs_error *err);

/* history.csv: every design evaluated by any stage, in order, with the
 * columns of opt_write_history and then stage, fidelity, role. */
gs_status stage_write_history(const stage_run *r, const char *path, gs_error *err);

/* best.json's object (a new reference; NULL with err out of memory):
 * opt_best_json's fields for the chosen design (levels and rigid levels at
 * the confirmation fidelity, no NLopt algorithm) with the staged "verdict",
 * plus "seed_reference", "stages", "candidates", "coverage" and, when run,
 * the model-form spread and the scenarios. */
json_t *stage_best_json(const stage_run *r, const stage_result *res, gs_error *err);
/* stage_best_json written to path (opt_json_write: atomically). */
gs_status stage_write_best(const stage_run *r, const stage_result *res, const char *path,
                           gs_error *err);

/* The config with the confirmation fidelity applied (the levels of
 * best.json are at it). */
const gs_params *stage_confirm_params(const stage_run *r);
/* The config with the screening fidelity applied. */
const gs_params *stage_screen_params(const stage_run *r);

/* Form f of res->form (0..STAGE_FORMS-1: modal x beam, radial, seed, then
 * quasi_static x the same) from the chosen design's levels level[i]
 * (steady[i]; why[i] or NULL) at the confirmation run's envelope points
 * (res->point[i]), with its constraints con (con_evaluate under the form at
 * the largest envelope load; NULL when they could not be checked: the
 * stress then counts as failing).  The objective is aggregated as the optimiser's, the
 * difference to res->rigid_objective classified and put in words by the
 * verdict (verdict.h), with the points that were not steady named.  The
 * config's own form takes the confirmed levels (stage_form_own).  GS_OK or
 * obj_aggregate's error. */
gs_status stage_form_set(const stage_run *r, stage_result *res, int f, const double *level,
                         const int *steady, const char *const *why, const con_values *con,
                         gs_error *err);
/* The slot of the config's own form, -1 when it is none of the six (a
 * rigid ring); fills it from the confirmed levels of the chosen design. */
int stage_form_own(const stage_run *r, stage_result *res, const con_values *con, gs_error *err);
/* res->forms_words: whether the verdict holds under every form ("quieter
 * than the rigid support under 6 of 6 model forms", or which forms
 * disagree and what they say). */
void stage_forms_summary(stage_result *res);

/* The seed's design: the config schema's default design (ges.arc_count,
 * ges.beam_thickness_mm, ges.groove_gap_mm, ges.transition_angle_deg: n 24,
 * H 0.4 mm, H' 1.2 mm, alpha 2.5 deg). */
opt_design stage_seed_design(void);

#endif
