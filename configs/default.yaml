# gesopt default configuration: the NU1010-class CRB of the seed model
# (section 14 of the project's model brief) on the seed's best groove
# elastic support (n = 24, H = 0.4 mm, H' = 1.2 mm, alpha = 2.5 deg), design
# box of its section 13.  The model as implemented: docs/model.md (installed
# in share/doc/gesopt/).  The default model form is quasi_static / fe (the
# support as its finite elements, docs/validation.md section 2.5a): under
# it this design's posts fail the stress constraint (`gesopt stiffness`
# says by how much); `make run` finds a design that meets it.
#
# Every key names its unit (_mm, _um, _deg, _rpm, _N, _GPa, ...); the loader
# converts to SI in one place (src/io/config.c).  This file loads to exactly the
# built-in defaults (tests/test_config.c checks it); a config only needs the
# keys it changes.  Units in [brackets]; [-] is dimensionless.

bearing:
  roller_count: 20                           # number of rollers Z [-]
  roller_diameter_mm: 8                      # roller diameter D [mm]
  roller_effective_length_mm: 7.6            # effective (contact) length l of a roller [mm]
  pitch_diameter_mm: 65                      # pitch diameter d_m [mm]
  diametral_clearance_um: 20                 # diametral clearance P_d (negative: preload) [um]
  crown_profile: logarithmic                 # roller crown: straight | circular | logarithmic (Johns-Gohar)
  crown_drop_um: 5                           # crown drop at the roller end [um]
  crown_flat_length_mm: 4.2                  # flat centre length of the circular crown [mm]
  elastic_modulus_GPa: 206                   # elastic modulus of rings and rollers [GPa]
  poisson_ratio: 0.3                         # Poisson ratio of rings and rollers [-]
  density_kg_m3: 7850                        # density of rings and rollers [kg/m^3]
  bore_mm: 50                                # inner ring bore [mm]
  outside_diameter_mm: 80                    # outer ring outside diameter [mm]
  width_mm: 16                               # ring width [mm]
  inner_ring_mass_kg: 0                      # inner ring mass (0 = from the ring geometry) [kg]
  shaft_mass_kg: 0                           # effective share of the shaft mass carried by the inner ring [kg]
  flange_clearance_um: 20                    # total axial end clearance s_e of a roller between the outer ring ribs (spatial model) [um]
  flange_contact_height_mm: 3.2              # height h_f of the roller end / rib contact above the roller axis [mm]
  flange_end_radius_mm: 20                   # equivalent sphere radius R_f of the roller end face against the rib [mm]
  flange_friction: 0.05                      # friction coefficient mu_f of the roller end / rib contact [-]
  flange_band_halfwidth_mm: 0                # half-width b_f of the roller end / rib contact band along e_t: two points at +-b_f give the ribs' skew couple (0.8 for this roller; 0: one point, docs/model.md sec. 12) [mm]

cage:
  mass_kg: 0.03                              # cage mass [kg]
  inertia_kg_m2: 3.16875e-05                 # polar moment of inertia of the cage about the bearing axis [kg m^2]
  pocket_clearance_mm: 0.2                   # total circumferential pocket clearance C_p [mm]
  guide_clearance_mm: 0.4                    # diametral guide (land) clearance, radial c_g = half [mm]
  land_diameter_mm: 71                       # guiding land diameter on the outer ring [mm]
  land_width_mm: 4                           # total width L_g of the guiding lands (2 x 2 mm) [mm]
  face_outer_diameter_mm: 70.6               # cage outside diameter, for the face windage torque [mm]
  elastic_modulus_GPa: 110                   # cage material elastic modulus (brass) [GPa]
  poisson_ratio: 0.34                        # cage material Poisson ratio [-]
  pocket_friction: 0.1                       # friction coefficient mu_p at the roller-pocket contact [-]
  land_friction: 0.1                         # friction coefficient at a cage-land contact [-]
  land_contact_stiffness_N_per_m: 1e+08      # stiffness of the elastic cage-land contact [N/m]
  hydrodynamic_pocket: false                 # add the Martin hydrodynamic force inside the pocket clearance
  contact_damping_ratio: 0.05                # damping ratio of the pocket and land contacts [-]

lube:
  viscosity_Pa_s: 0.005                      # dynamic viscosity eta_0 at the operating temperature [Pa s]
  pressure_viscosity_per_GPa: 12             # pressure-viscosity coefficient alpha [1/GPa]
  density_kg_m3: 950                         # oil density [kg/m^3]
  air_density_kg_m3: 1.2                     # air density [kg/m^3]
  oil_fraction: 0.01                         # oil volume fraction X of the oil-air mixture [-]
  traction_A: -0.04                          # traction curve mu(s) = sign(s)[(A + B|s|) exp(-C|s|) + D]: A (= -D) [-]
  traction_B: 2.5                            # traction curve: B [-]
  traction_C: 25                             # traction curve: C [-]
  traction_D: 0.04                           # traction curve: D (asymptotic traction coefficient) [-]
  min_entrainment_m_s: 0.1                   # u_min in the slide-to-roll ratio s = du / max(|u|, u_min) [m/s]
  drag_coefficient: 1                        # drag coefficient C_D of the roller orbital drag [-]
  film_damping_ratio: 0.08                   # damping ratio zeta_c of the roller-raceway contacts (EHL film) [-]
  roughness_um: 0.1                          # composite rms surface roughness, for the film parameter lambda [um]

ges:
  arc_count: 24                              # number n of arc beams (design variable) [-]
  beam_thickness_mm: 0.4                     # radial beam thickness H (design variable) [mm]
  groove_gap_mm: 1.2                         # radial groove gap H' (design variable) [mm]
  transition_angle_deg: 2.5                  # transition zone angle alpha between beams (design variable) [deg]
  bore_mm: 80                                # GES bore D_i [mm]
  outside_diameter_mm: 100                   # GES outside diameter D_o [mm]
  width_mm: 16                               # GES (beam) width b [mm]
  sleeve_thickness_mm: 0                     # sleeve thickness t_s (0: grooves cut into the outer ring) [mm]
  elastic_modulus_GPa: 206                   # GES elastic modulus [GPa]
  poisson_ratio: 0.3                         # GES Poisson ratio [-]
  density_kg_m3: 7850                        # GES density [kg/m^3]
  first_azimuth_deg: 0                       # azimuth epsilon_1 of end B_1 of the first beam, from +Y [deg]
  shear_coefficient: 1.2                     # shear coefficient mu of the beam section (1.2: rectangle) [-]
  damping_ratio: 0.02                        # structural damping ratio of the beams [-]
  stop_stiffness_N_per_m: 1e+09              # contact stiffness of the travel stop (groove closed) [N/m]
  allowable_stress_MPa: 800                  # allowable beam stress (spring steel) [MPa]
  coupling: fe                               # beams on the ring: beam (full 2x2 stiffness) | radial (radial springs) | seed (translation by the full beams, flexure by radial springs) | fe (finite elements of ring, sleeve, beams and posts, reduced) [-]
  slot_width_mm: 0                           # width of the radial slot across each transition zone (0: equal to the groove gap H') [mm]
  slot_position: 0.5                         # slot position across the transition zone, 0 (body side) to 1 (0.5: centred) [-]
  fe_interior_cutoff: 1.5                    # ges.coupling fe, modal ring: fixed-interface modes below this multiple of the level's band top (steady.band_high_Hz, else half the sample rate) are states (0: none) [-]

ring:
  flexure: quasi_static                      # outer ring flexure: modal (modes with inertia) | quasi_static (condensed on the contact loads) | rigid [-]
  modes: 12                                  # K: flexural modes k = 2..K of the modal and quasi_static rings; the model raises it to ceil(n/2) for n beams (K >= n/2 resolves the beams), under ges.coupling fe to n + ceil(Z/2) [-]
  damping_ratio: 0.02                        # modal damping ratio zeta_k of each flexural mode [-]
  outer_ring_mass_kg: 0                      # outer ring (plus sleeve) mass (0 = from the geometry) [kg]
  sleeve_integrated: true                    # the GES sleeve adds to the ring section (no effect when t_s = 0)

operating:
  radial_load_N: 1000                        # radial load F_r on the inner ring [N]
  speed_rpm: 10000                           # inner ring speed [rpm]
  load_angle_deg: 0                          # direction of F_r from +Y [deg]
  gravity_m_s2: 0                            # gravitational acceleration (0 = off) [m/s^2]
  gravity_angle_deg: 0                       # direction of gravity from +Y [deg]
  unbalance_g_mm: 0                          # rotating unbalance m_u e_u of the inner ring [g mm]
  misalignment_deg: 0                        # inner ring tilt (spatial model only) [deg]

model:
  slices: 16                                 # number N_s of slices per roller contact [-] (GES within ~0.2 dB of 48 slices, rigid ~0.5 dB: docs/validation.md)
  support: ges                               # support: rigid (BRS) | ges (BES)
  dof: planar                                # degrees of freedom: planar | spatial
  contact_smoothing_um: 0.1                  # approach over which contact damping fades in [um]

solver:
  rtol: 1e-05                                # CVODE relative tolerance [-]
  atol_position_m: 1e-10                     # absolute tolerance on positions [m]
  atol_velocity_m_s: 1e-06                   # absolute tolerance on velocities [m/s]
  atol_angle_rad: 1e-08                      # absolute tolerance on angles [rad]
  atol_rate_rad_s: 0.0001                    # absolute tolerance on angular rates [rad/s]
  max_steps: 20000000                        # CVODE step budget of one run [-]
  max_order: 5                               # BDF maximum order [-]
  max_step_us: 0                             # largest step (0 = no limit) [us]
  stability_limit: true                      # BDF stability limit detection (lightly damped oscillations)
  linear_solver: arrow                       # linear solver: dense | klu (SuiteSparse KLU) | arrow (block-arrowhead Schur complement, the fast path)
  jacobian: structured                       # Jacobian: fd (finite differences, all columns) | structured (per-roller finite differences)

steady:
  tolerance: 0.01                            # relative change allowed between the last windows [-]
  windows: 3                                 # number k of windows that must agree [-]
  measure_last_block: false                  # the measurement window opens at the start of the steady test's last block of k windows (true), not after it (false)
  max_revolutions: 40                        # simulated-time cap, in nominal cage revolutions [revolutions]
  measure_revolutions: 8                     # measurement window, in cage revolutions [revolutions]
  sample_rate_Hz: 51200                      # output sample rate f_s [Hz]
  band_low_Hz: 0                             # lower edge of the level's frequency band (0 = none) [Hz]
  band_high_Hz: 0                            # upper edge of the level's frequency band (0 = none) [Hz]

envelope:
  # duty envelope: either `points:` - a list of {radial_load_N, speed_rpm,
  # weight} - or `grid:` - every load with every speed, weights 1
  grid:
    radial_load_N: [600, 1000, 1400]    # radial loads [N]
    speed_rpm: [6000, 10000, 14000]     # inner ring speeds [rpm]

design:
  n_min: 16                                  # smallest arc count n [-]
  n_max: 32                                  # largest arc count n [-]
  H_min_mm: 0.2                              # lower bound of the beam thickness H [mm]
  H_max_mm: 0.8                              # upper bound of the beam thickness H [mm]
  Hp_min_mm: 0.4                             # lower bound of the groove gap H' [mm]
  Hp_max_mm: 1.6                             # upper bound of the groove gap H' [mm]
  alpha_min_deg: 1                           # lower bound of the transition angle alpha [deg]
  alpha_max_deg: 5                           # upper bound of the transition angle alpha [deg]
  fix_n: false                               # keep n at ges.arc_count
  fix_H: false                               # keep H at ges.beam_thickness_mm
  fix_Hp: false                              # keep H' at ges.groove_gap_mm
  fix_alpha: false                           # keep alpha at ges.transition_angle_deg
  form_spread: true                          # end with the chosen design under the six model forms and on the rigid support (DIR/forms)
  objective: energy_mean                     # objective over the envelope: energy_mean | worst | mean | mean_std | robust (energy mean, averaged over design.tol_* at the staged confirmation)
  kappa: 1                                   # kappa of the mean_std objective (mean + kappa std) [-]
  relative_to_rigid: false                   # objective relative to the same bearing on a rigid support
  safety_factor: 1.5                         # beam stress must stay below ges.allowable_stress / safety_factor [-]
  dynamic_factor: 1.5                        # factor on the quasi-static beam stress [-]
  deflection_margin: 0.3                     # static deflection must stay below H' (1 - margin) [-]
  k_min_N_per_m: 0                           # lowest allowed GES stiffness (0 = none) [N/m]
  k_max_N_per_m: 0                           # highest allowed GES stiffness (0 = none) [N/m]
  min_wall_mm: 1                             # body wall left outside the outer groove [mm]
  min_gap_mm: 0.3                            # smallest manufacturable groove gap H' [mm]
  min_thickness_mm: 0.2                      # smallest manufacturable beam thickness H [mm]
  min_post_mm: 0.25                          # narrowest post beside a slot (a wire-EDM web; 0 = no check) [mm]
  algorithm: LN_SBPLX                        # NLopt algorithm name
  local_algorithm: LN_BOBYQA                 # local NLopt algorithm for MLSL / AUGLAG
  strategy: staged                           # search: staged (screening, GP search, confirmation) | sweep (one continuous problem per n) | global (n rounded)
  max_evaluations: 200                       # objective evaluation budget [-]
  max_time_s: 0                              # wall-time budget (0 = none) [s]
  xtol_rel: 0.001                            # relative tolerance on the design variables [-]
  ftol_abs_dB: 0.3                           # absolute tolerance on the objective [dB] (about the level's scatter, docs/validation.md)
  seed: 1                                    # random seed [-]
  initial_step: 0.25                         # initial step, relative to the bound width [-]
  failure_penalty_dB: 10                     # added to the objective for a failed point [dB]
  tol_H_mm: 0.01                             # manufacturing tolerance of H (1 sigma), robustness studies [mm]
  tol_Hp_mm: 0.02                            # manufacturing tolerance of H' (1 sigma) [mm]
  tol_alpha_deg: 0.1                         # manufacturing tolerance of alpha (1 sigma) [deg]
  robust_samples: 8                          # samples per design in robustness studies and the robust objective [-]
  # staged strategy (docs/optimiser.md): budget and fidelity of each stage;
  # a fidelity of 0 keeps the config's own model.slices / steady.* value
  screen_designs: 48                         # staged: screening sample size (sliced Latin hypercube over every n; Sobol below one per n) [-]
  screen_sample: sobol                       # staged: screening sample: sobol (space-filling, design.screen_designs points) | grid (full factorial)
  grid_levels_n: 0                           # staged grid: values of n, evenly spread over n_min..n_max (0 = every n) [-]
  grid_levels: 5                             # staged grid: values of each free continuous variable, bounds included [-]
  screen_slices: 6                           # staged: slices at screening and search (0 = model.slices) [-]
  screen_measure_revolutions: 2              # staged: measurement window at screening (0 = steady's) [revolutions]
  screen_max_revolutions: 20                 # staged: simulated-time cap at screening (0 = steady's) [revolutions]
  search_designs: 24                         # staged: designs of the GP expected-improvement search [-]
  confirm_count: 3                           # staged: k best candidates re-simulated at full fidelity [-]
  confirm_slices: 0                          # staged: slices at confirmation (0 = model.slices) [-]
  confirm_measure_revolutions: 12            # staged: measurement window at confirmation (0 = steady's) [revolutions]
  confirm_max_revolutions: 0                 # staged: simulated-time cap at confirmation (0 = steady's + the longer window) [revolutions]
  level_scatter_dB: 0.3                      # scatter (1 sigma) of one simulated level over an 8-revolution window, for the verdict (docs/validation.md) [dB]
  damping_break_even: true                   # model-form spreads also search each form's break-even support damping ratio over damping_low..damping_high (ges.damping_ratio and ring.damping_ratio together)
  damping_low: 0.005                         # low end of the plausible support damping ratio (a one-piece steel part) [-]
  damping_high: 0.1                          # high end of the plausible support damping ratio (jointed steel assemblies and above) [-]
  damping_tolerance: 0.1                     # break-even bisection stops when the bracket's ratio hi/lo is at most 1 + this [-]
  # robust design over plausible models (staged only; docs/optimiser.md): a
  # list of named scenarios, each a set of config-key overrides (model keys
  # only: no design.*, envelope.*, operating.*, model.support or design
  # variable), every design judged under each; none (the default): the
  # config alone
  # scenarios:
  #   - {name: default}
  #   - {name: ring-dynamics, ring.flexure: modal, ges.coupling: beam, ges.damping_ratio: 0.05, ring.damping_ratio: 0.05}
  # scenario_aggregate: worst                # a design's objective over the scenarios: worst (the largest) | mean
