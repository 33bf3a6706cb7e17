/*
 * params.h - validated model parameters, all in SI units.
 *
 * This is the contract between the config loader (src/io/config_yaml.c, through
 * the key table of config_schema.c), which fills it from YAML and converts
 * engineering units to SI in one place, and every physics module, which reads
 * it and never writes it.  Lengths are metres, angles radians, speeds rad/s,
 * forces newtons, moduli pascals, masses kg.
 *
 * A design change (optimiser, sweep) is applied to a *copy* of a gs_params;
 * nothing holds a pointer into a shared one while it changes.
 *
 * Frames (shared/MODEL.md section 1): X is the bearing axis, the radial
 * plane is Y-Z, azimuth theta from +Y towards +Z, the radial load pushes the
 * inner ring towards +Y (load zone centred at theta = 0 when load_angle = 0).
 */
#ifndef GS_PARAMS_H
#define GS_PARAMS_H

#define GS_MAX_ROLLERS   64
#define GS_MAX_SLICES    64
#define GS_MAX_MODES     48   /* ring flexural modes k = 2..K, K <= 48   */
#define GS_MAX_ARCS      96
#define GS_MAX_ENVELOPE  256  /* operating points of one duty envelope  */

typedef enum crown_profile {
  CROWN_STRAIGHT = 0,   /* no crown                                        */
  CROWN_CIRCULAR,       /* flat centre of crown_flat_length, circular ends */
  CROWN_LOG             /* Johns-Gohar logarithmic profile                 */
} crown_profile;

typedef enum support_kind { SUPPORT_RIGID = 0, SUPPORT_GES } support_kind;
typedef enum dof_kind { DOF_PLANAR = 0, DOF_SPATIAL } dof_kind;

/* Outer ring flexure (docs/model.md, "Model forms").  Each value is a row
 * of ring_flexures[] (src/physics/ring.c: name, help, whether it is a form
 * of the model-form spread); the spread's flexures come first. */
typedef enum ring_flexure {
  RING_MODAL = 0,       /* modes k = 2..K with inertia (MODEL.md section 8)   */
  RING_QUASI_STATIC,    /* the same modes condensed statically on the current
                           outer contact loads at every evaluation (MODEL.md
                           section 17): no flexural states                   */
  RING_RIGID,           /* no flexure: the ring translates on the support    */
  RING_FLEXURE_COUNT
} ring_flexure;

/* The flexures of the model-form spread: the first RING_SPREAD_FLEXURES of
 * ring_flexure (rigid is no GES form). */
#define RING_SPREAD_FLEXURES 2

/* How the GES beams act on the outer ring (docs/model.md, "Model forms").
 * Each value is a row of ges_couplings[] (src/physics/ges.c: name, help,
 * stiffness, end mapping, radial stiffness, energy term): a new coupling is
 * one value here, one row there and its physics functions. */
typedef enum ges_coupling {
  GES_COUPLING_BEAM = 0, /* full 2x2 beam stiffness K_rt at end B (section 9) */
  GES_COUPLING_RADIAL,   /* radial springs K_rr at eps_p on translation and
                            flexure, no tangential coupling (section 17)      */
  GES_COUPLING_SEED,     /* translation by the full beam forces, flexure by
                            the radial springs (the seed's literal text)      */
  GES_COUPLING_FE,       /* the finite elements of the ring, the sleeve and
                            the GES (beams on their posts) reduced onto the
                            ring coordinates (src/fe/fe_support.h)            */
  GES_COUPLING_COUNT
} ges_coupling;

/* The model-form spread: every spread flexure x every coupling, form f =
 * flexure * GES_COUPLING_COUNT + coupling (modal x beam, radial, seed, then
 * quasi_static x the same). */
#define GES_FORM_COUNT (RING_SPREAD_FLEXURES * GES_COUPLING_COUNT)
static inline void ges_form_kind(int f, int *flexure, int *coupling)
{
  *flexure = f / GES_COUPLING_COUNT;
  *coupling = f % GES_COUPLING_COUNT;
}

/* The config names of the two forms ("?" outside the enums), as the
 * config keys ring.flexure and ges.coupling spell them (the tables'
 * name column; ring.c, ges.c). */
const char *ring_flexure_name(int f);
const char *ges_coupling_name(int c);

typedef struct bearing_params {
  int roller_count;          /* Z                                          */
  double roller_diameter;    /* D, m                                       */
  double roller_length;      /* l, effective length, m                     */
  double pitch_diameter;     /* d_m, m                                     */
  double clearance;          /* P_d, diametral clearance, m                */
  crown_profile crown;       /* crown profile                              */
  double crown_drop;         /* crown drop at the roller end, m            */
  double crown_flat_length;  /* flat length (CROWN_CIRCULAR), m            */
  double E;                  /* rings and rollers elastic modulus, Pa      */
  double nu;                 /* Poisson ratio                              */
  double density;            /* kg/m^3                                     */
  double bore;               /* inner ring bore, m                         */
  double outside_diameter;   /* outer ring outside diameter, m             */
  double width;              /* ring width, m                              */
  double inner_ring_mass;    /* kg; 0 = from geometry                      */
  double shaft_mass;         /* effective shaft share on the inner ring, kg*/
  /* roller-end / flange (rib) contacts, NU type: ribs on the outer ring
   * (spatial model only; src/physics/flange.h) */
  double flange_clearance;   /* s_e, total axial end clearance of a roller
                                between the two ribs, m                    */
  double flange_height;      /* h_f, height of the end-face contact point
                                above the roller axis (towards the outer
                                race), m                                   */
  double flange_end_radius;  /* R_f, equivalent sphere radius of the roller
                                end face against the plane rib, m          */
  double flange_friction;    /* mu_f, roller end / rib friction coefficient*/
  double flange_band_halfwidth; /* b_f, half-width along e_t of the rib
                                contact band on an end face: two points at
                                y = +-b_f per end (skew couple), m         */
} bearing_params;

typedef struct cage_params {
  double mass;               /* kg                                         */
  double inertia;            /* polar moment about X, kg m^2               */
  double pocket_clearance;   /* C_p, total circumferential, m              */
  double guide_clearance;    /* diametral land clearance (c_g = half), m   */
  double land_diameter;      /* guiding land diameter (outer ring), m      */
  double land_width;         /* L_g, total land width, m                   */
  double face_outer_diameter;/* for windage, m                             */
  double E;                  /* cage material modulus, Pa                  */
  double nu;
  double pocket_friction;    /* mu_p                                       */
  double land_friction;      /* friction at land contact                   */
  double land_contact_stiffness; /* N/m, elastic land contact              */
  int hydrodynamic_pocket;   /* 1: Martin force in the pocket clearance    */
  double contact_damping_ratio;  /* pocket / land contact damping ratio    */
} cage_params;

typedef struct lube_params {
  double viscosity;          /* eta_0, Pa s                                */
  double pressure_viscosity; /* alpha, 1/Pa                                */
  double density;            /* oil, kg/m^3                                */
  double air_density;        /* kg/m^3                                     */
  double oil_fraction;       /* X of the oil-air mixture                   */
  double traction_A;         /* mu(s) = sign(s)[(A+B|s|)exp(-C|s|)+D]       */
  double traction_B;
  double traction_C;
  double traction_D;
  double min_entrainment;    /* u_min in s = du/max(|u|,u_min), m/s        */
  double drag_coefficient;   /* C_D of roller orbital drag                 */
  double film_damping_ratio; /* zeta_c of roller-raceway contacts          */
  double roughness;          /* composite rms roughness for lambda, m      */
} lube_params;

typedef struct ges_params {
  int arc_count;             /* n                                          */
  double beam_thickness;     /* H, m                                       */
  double groove_gap;         /* H', m                                      */
  double transition_angle;   /* alpha, rad                                 */
  double bore;               /* D_i, m                                     */
  double outside_diameter;   /* D_o, m                                     */
  double width;              /* b, m                                       */
  double sleeve_thickness;   /* t_s, m                                     */
  double E;                  /* Pa                                         */
  double nu;
  double density;            /* kg/m^3                                     */
  double first_azimuth;      /* epsilon_1, azimuth of end B_1, rad         */
  double shear_coefficient;  /* mu = 1.2 for a rectangle                   */
  double damping_ratio;      /* structural damping of the beams            */
  double stop_stiffness;     /* travel stop contact stiffness, N/m         */
  double allowable_stress;   /* Pa                                         */
  int coupling;              /* ges_coupling                               */
  double slot_width;         /* radial slot across each transition zone, m
                                (0: equal to the groove gap H')            */
  double slot_position;      /* the slot's place across the transition
                                zone, 0..1 (0.5: centred)                  */
  double fe_interior_cutoff; /* ges.coupling fe under the modal ring: the
                                interior modes below this multiple of the
                                level's band top (0: none)                 */
} ges_params;

typedef struct ring_params {
  int flexure;               /* ring_flexure                               */
  int modes;                 /* K: flexural modes 2..K of the flexible
                                forms (ring_init uses K = 1 for RING_RIGID) */
  double damping_ratio;      /* zeta_k of each flexural mode               */
  double outer_ring_mass;    /* kg; 0 = from geometry                      */
  int sleeve_integrated;     /* 1: GES sleeve adds to the ring section     */
} ring_params;

typedef struct operating_params {
  double radial_load;        /* F_r, N                                     */
  double speed;              /* omega_i, rad/s                             */
  double load_angle;         /* direction of F_r from +Y, rad              */
  double gravity;            /* m/s^2 (0 = off)                            */
  double gravity_angle;      /* direction of gravity from +Y, rad          */
  double unbalance;          /* m_u e_u, kg m                              */
  double misalignment;       /* inner ring tilt, rad (spatial model)       */
} operating_params;

typedef struct model_params {
  int slices;                /* N_s                                        */
  support_kind support;      /* rigid (BRS) or GES (BES)                   */
  dof_kind dof;              /* planar (default) or spatial                */
  double contact_smoothing;  /* onset width of contact damping, m          */
} model_params;

typedef struct solver_params {
  double rtol;               /* CVODE relative tolerance                   */
  double atol_position;      /* absolute tolerance on positions, m         */
  double atol_velocity;      /* on velocities, m/s                         */
  double atol_angle;         /* on angles, rad                             */
  double atol_rate;          /* on angular rates, rad/s                    */
  long max_steps;            /* CVODE step budget of one run               */
  int max_order;             /* BDF maximum order (1..5)                   */
  double max_step;           /* s, 0 = no limit                            */
  int stability_limit;       /* 1: BDF stability-limit detection           */
  int linear_solver;         /* 0 dense, 1 KLU / structured (see sim.h)    */
  int jacobian;              /* 0 finite difference, 1 analytic/coloured   */
} solver_params;

typedef struct steady_params {
  double tolerance;          /* relative change allowed between windows    */
  int windows;               /* k windows that must agree                  */
  int measure_last_block;    /* 1: the measurement window opens at the
                                start of the steady test's last block of k
                                windows (their states kept and probed), 0:
                                after it                                   */
  double max_revolutions;    /* simulated-time cap, nominal cage revs      */
  double measure_revolutions;/* measurement window, cage revolutions       */
  double sample_rate;        /* f_s, Hz                                    */
  double band_low;           /* Hz, 0 = none                               */
  double band_high;          /* Hz, 0 = none                               */
} steady_params;

typedef struct envelope_point {
  double radial_load;        /* N                                          */
  double speed;              /* rad/s                                      */
  double weight;             /* relative weight                            */
} envelope_point;

typedef struct envelope_params {
  int count;
  envelope_point point[GS_MAX_ENVELOPE];
} envelope_params;

/* Each value is a row of obj_kinds[] (src/signal/objective.c: name, help,
 * aggregation); a new objective is one value here, one row there and its
 * aggregation function. */
typedef enum objective_kind {
  OBJ_ENERGY_MEAN = 0,       /* 10 log10(sum w 10^(L/10) / sum w)          */
  OBJ_WORST,                 /* max L                                      */
  OBJ_MEAN,                  /* sum w L / sum w                            */
  OBJ_MEAN_STD,              /* mean + kappa std                           */
  OBJ_ROBUST,                /* energy mean; at the staged confirmation the
                                mean of it over the tolerances design.tol_*
                                (optim/stage.h)                            */
  OBJ_KIND_COUNT
} objective_kind;

typedef enum integer_strategy {
  INT_SWEEP = 0,             /* one continuous problem per n, warm-started */
  INT_GLOBAL,                /* global algorithm, n rounded in objective   */
  INT_STAGED                 /* screening, GP search, confirmation
                                (optim/stage.h)                            */
} integer_strategy;

/* design.scenarios (optim/stage.h "Scenarios"): a named set of config-key
 * overrides, kept as the text the config gave (each one a key and value
 * that cfg_set accepts, checked when the config was loaded), applied over
 * the config by cfg_scenario_apply.  A scenario changes the model, never
 * the search: design.*, envelope.*, operating.* and model.support are
 * refused in one. */
#define GS_MAX_SCENARIOS 8       /* scenarios of one config                */
#define GS_MAX_SCENARIO_KEYS 12  /* overrides of one scenario              */
#define GS_SCENARIO_NAME 32      /* name, letters digits '-' '_'           */
#define GS_SCENARIO_TEXT 64      /* one key or value as text               */
typedef struct scenario_override {
  char key[GS_SCENARIO_TEXT];    /* dotted config key                      */
  char value[GS_SCENARIO_TEXT];  /* its value in the key's config unit     */
} scenario_override;
typedef struct design_scenario {
  char name[GS_SCENARIO_NAME];
  int nkeys;
  scenario_override key[GS_MAX_SCENARIO_KEYS];
  unsigned long line, col;       /* 1-based mark of its mapping in the file
                                    (0: it came from --set)                */
} design_scenario;

/* design.scenario_aggregate: how the scenarios' envelope objectives make a
 * design's objective. */
typedef enum scenario_aggregate {
  SCEN_WORST = 0,                /* the largest                            */
  SCEN_MEAN,                     /* their arithmetic mean                  */
  SCEN_AGGREGATE_COUNT
} scenario_aggregate;

typedef struct design_params {
  /* bounds (SI) and fixed flags of the four design variables */
  int n_min, n_max;
  double H_min, H_max;
  double Hp_min, Hp_max;
  double alpha_min, alpha_max;
  int fix_n, fix_H, fix_Hp, fix_alpha;
  int form_spread;            /* 1: optimise ends with the chosen design
                                 under the eight model forms (DIR/forms)    */
  /* objective */
  objective_kind objective;
  double kappa;
  int relative_to_rigid;
  /* constraints (shared/MODEL.md section 13) */
  double safety_factor;      /* on ges.allowable_stress                    */
  double dynamic_factor;     /* on the quasi-static beam stress            */
  double deflection_margin;  /* static deflection <= H'(1 - margin)        */
  double k_min, k_max;       /* support stiffness window, N/m (0 = none)   */
  double min_wall;           /* m, body wall outside the outer groove      */
  double min_gap;            /* manufacturable minimum H', m               */
  double min_thickness;      /* manufacturable minimum H, m                */
  double min_post;           /* narrowest post beside a slot, m (0 = none) */
  /* optimiser */
  char algorithm[32];        /* NLopt algorithm name, e.g. "LN_SBPLX"      */
  char local_algorithm[32];  /* local solver for MLSL / AUGLAG             */
  integer_strategy strategy;
  int max_evaluations;
  double max_time;           /* s, 0 = none                                */
  double xtol_rel;
  double ftol_abs;           /* dB                                         */
  unsigned seed;
  double initial_step;       /* relative to the bound width                */
  double failure_penalty;    /* dB added for a failed point                */
  /* tolerances for robustness studies (1-sigma or half-range, SI) */
  double tol_H, tol_Hp, tol_alpha;
  int robust_samples;
  /* staged strategy (optim/stage.h): budgets and fidelities of the stages;
   * a fidelity of 0 means the config's own model.slices / steady.* value */
  int screen_designs;        /* screening sample size (Sobol)              */
  int screen_grid;           /* 1: a full-factorial grid instead of Sobol  */
  int grid_levels_n;         /* grid values of n (0 = every n)             */
  int grid_levels;           /* grid values of each continuous variable    */
  int screen_slices;
  double screen_measure_revolutions, screen_max_revolutions;
  int search_designs;        /* GP / expected-improvement designs          */
  int confirm_count;         /* k candidates confirmed                     */
  int confirm_slices;
  double confirm_measure_revolutions, confirm_max_revolutions;
  double level_scatter;      /* dB, 1 sigma of one simulated level         */
  /* break-even support damping of the model-form spreads (forms.h,
   * breakeven.h): the plausible range of ges.damping_ratio =
   * ring.damping_ratio, set together */
  int damping_break_even;    /* 1: search it                               */
  double damping_low, damping_high; /* damping ratios, 0 < low < high      */
  double damping_tolerance;  /* bisection stops at hi/lo <= 1 + this       */
  double critical_speed_margin; /* required separation |N_c - N|/N of every
                                   forward critical speed from every envelope
                                   speed, fraction (0 = off; rotor.h)      */
  /* robust design over plausible models (0 scenarios: the config alone) */
  int nscenarios;
  design_scenario scenario[GS_MAX_SCENARIOS];
  scenario_aggregate scenario_aggregate;
} design_params;

/* The rigid rotor carried by the GES bearing and one other support
 * (src/physics/rotor.h, docs/model.md "Rotor critical speeds").  Optional:
 * mass = 0 means the config has no rotor section and nothing uses it. */
typedef struct rotor_params {
  double mass;               /* kg (0: no rotor)                           */
  double transverse_inertia; /* I_d about the centre of mass, kg m^2       */
  double polar_inertia;      /* I_p about the spin axis, kg m^2            */
  double ges_position;       /* signed axial distance of the GES bearing
                                from the centre of mass, m                 */
  double other_position;     /* the other support's, m                     */
  double other_stiffness;    /* the other support's radial stiffness, N/m  */
  double other_damping;      /* its viscous damping, N s/m                 */
  int ges_node;              /* the shaft node of the GES bearing in a ROSS
                                rotor model (stiffness --ross: the
                                BearingElement's n); -1: not given       */
} rotor_params;

/* The accelerometer on the housing (src/signal/sensor.h, docs/model.md
 * section 18, "The sensor"): the transmitted force's spectrum through the
 * housing's accelerance a/F.  Optional: with no sensor section (mass = 0
 * and no FRF) nothing reads it, prints it or hashes it.  Either an SDOF
 * housing (mass, stiffness, damping ratio) or a measured accelerance
 * (frf_csv: the table below, read by the config loader). */
#define GS_MAX_FRF 1024        /* rows of a measured accelerance          */
#define GS_FRF_PATH 512        /* its resolved path, bytes with the NUL    */

typedef enum sensor_kind {
  SENSOR_NONE = 0,             /* no sensor section                        */
  SENSOR_SDOF,                 /* single-degree-of-freedom housing         */
  SENSOR_FRF                   /* measured accelerance (frf_csv)           */
} sensor_kind;

typedef struct sensor_params {
  double mass;                 /* SDOF housing mass m_h, kg (0: none)      */
  double stiffness;            /* its stiffness k_h to ground, N/m         */
  double damping_ratio;        /* zeta_h = c_h / (2 sqrt(k_h m_h)) [-]     */
  int frf_points;              /* rows of the measured accelerance (0: none) */
  char frf_path[GS_FRF_PATH];  /* the file, resolved (absolute)            */
  double frf_f[GS_MAX_FRF];    /* frequencies, Hz, strictly increasing, > 0 */
  double frf_mag[GS_MAX_FRF];  /* |a/F|, m/s^2 per N, > 0                  */
} sensor_params;

/* The section's kind: a measured accelerance when one was read, an SDOF
 * housing when its mass is set, else none (config_check.c refuses the
 * mixtures). */
static inline sensor_kind gs_sensor_kind(const sensor_params *s)
{
  if (s->frf_points > 0) return SENSOR_FRF;
  return s->mass > 0.0 ? SENSOR_SDOF : SENSOR_NONE;
}

typedef struct gs_params {
  bearing_params bearing;
  cage_params cage;
  lube_params lube;
  ges_params ges;
  ring_params ring;
  operating_params operating;
  model_params model;
  solver_params solver;
  steady_params steady;
  envelope_params envelope;
  design_params design;
  rotor_params rotor;
  sensor_params sensor;
} gs_params;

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
 *      (bit-identical)
 *   7  the quasi-static ring's Newton systems are solved through K_ff's
 *      block inverse and the loaded rollers' capacitance (Woodbury,
 *      qs_ring.c) instead of a dense Cholesky factor of J: the same
 *      equations and tolerance, other rounding, so the quasi-static forms'
 *      trajectories moved within their scatter; the modal and rigid forms
 *      are bit-identical */
#define GS_MODEL_REVISION 7

#endif
