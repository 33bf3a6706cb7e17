# gesopt optimise: the chosen design (n = 29) in the resolved config.
# `gesopt simulate best.yaml` simulates the very design the optimiser
# evaluated (every number reads back to the same double).
bearing:
  roller_count: 20
  roller_diameter_mm: 8
  roller_effective_length_mm: 7.6
  pitch_diameter_mm: 65
  diametral_clearance_um: 20
  crown_profile: "logarithmic"
  crown_drop_um: 5
  crown_flat_length_mm: 4.2
  elastic_modulus_GPa: 206
  poisson_ratio: 0.3
  density_kg_m3: 7850
  bore_mm: 50
  outside_diameter_mm: 80
  width_mm: 16
  inner_ring_mass_kg: 0
  shaft_mass_kg: 0
  flange_clearance_um: 20
  flange_contact_height_mm: 3.2
  flange_end_radius_mm: 20
  flange_friction: 0.05
  flange_band_halfwidth_mm: 0
cage:
  mass_kg: 0.03
  inertia_kg_m2: 3.16875e-05
  pocket_clearance_mm: 0.2
  guide_clearance_mm: 0.4
  land_diameter_mm: 71
  land_width_mm: 4
  face_outer_diameter_mm: 70.6
  elastic_modulus_GPa: 110
  poisson_ratio: 0.34
  pocket_friction: 0.1
  land_friction: 0.1
  land_contact_stiffness_N_per_m: 100000000
  hydrodynamic_pocket: false
  contact_damping_ratio: 0.05
lube:
  viscosity_Pa_s: 0.005
  pressure_viscosity_per_GPa: 12
  density_kg_m3: 950
  air_density_kg_m3: 1.2
  oil_fraction: 0.01
  traction_A: -0.04
  traction_B: 2.5
  traction_C: 25
  traction_D: 0.04
  min_entrainment_m_s: 0.1
  drag_coefficient: 1
  film_damping_ratio: 0.08
  roughness_um: 0.1
ges:
  arc_count: 29
  beam_thickness_mm: 0.436
  groove_gap_mm: 0.934
  transition_angle_deg: 2.48
  bore_mm: 80
  outside_diameter_mm: 100
  width_mm: 16
  sleeve_thickness_mm: 0
  elastic_modulus_GPa: 206
  poisson_ratio: 0.3
  density_kg_m3: 7850
  first_azimuth_deg: 0
  shear_coefficient: 1.2
  damping_ratio: 0.02
  stop_stiffness_N_per_m: 1000000000
  allowable_stress_MPa: 800
  coupling: "fe"
  slot_width_mm: 0
  slot_position: 0.5
  fe_interior_cutoff: 1.5
ring:
  flexure: "quasi_static"
  modes: 12
  damping_ratio: 0.02
  outer_ring_mass_kg: 0
  sleeve_integrated: true
operating:
  radial_load_N: 1000
  speed_rpm: 10000
  load_angle_deg: 0
  gravity_m_s2: 0
  gravity_angle_deg: 0
  unbalance_g_mm: 0
  misalignment_deg: 0
model:
  slices: 16
  support: "ges"
  dof: "planar"
  contact_smoothing_um: 0.1
solver:
  rtol: 1e-05
  atol_position_m: 1e-10
  atol_velocity_m_s: 1e-06
  atol_angle_rad: 1e-08
  atol_rate_rad_s: 0.0001
  max_steps: 20000000
  max_order: 5
  max_step_us: 0
  stability_limit: true
  linear_solver: "arrow"
  jacobian: "structured"
steady:
  tolerance: 0.01
  windows: 3
  measure_last_block: false
  max_revolutions: 40
  measure_revolutions: 8
  sample_rate_Hz: 51200
  band_low_Hz: 0
  band_high_Hz: 0
design:
  n_min: 16
  n_max: 32
  H_min_mm: 0.2
  H_max_mm: 0.8
  Hp_min_mm: 0.4
  Hp_max_mm: 1.6
  alpha_min_deg: 1
  alpha_max_deg: 5
  fix_n: false
  fix_H: false
  fix_Hp: false
  fix_alpha: false
  form_spread: true
  objective: "energy_mean"
  kappa: 1
  relative_to_rigid: false
  safety_factor: 1.5
  dynamic_factor: 1.5
  deflection_margin: 0.3
  k_min_N_per_m: 0
  k_max_N_per_m: 0
  min_wall_mm: 1
  min_gap_mm: 0.3
  min_thickness_mm: 0.2
  min_post_mm: 0.25
  algorithm: "LN_SBPLX"
  local_algorithm: "LN_BOBYQA"
  strategy: "staged"
  max_evaluations: 200
  max_time_s: 0
  xtol_rel: 0.001
  ftol_abs_dB: 0.3
  seed: 1
  initial_step: 0.25
  failure_penalty_dB: 10
  tol_H_mm: 0.01
  tol_Hp_mm: 0.02
  tol_alpha_deg: 0.1
  robust_samples: 8
  screen_designs: 17
  screen_sample: "sobol"
  grid_levels_n: 0
  grid_levels: 5
  screen_slices: 6
  screen_measure_revolutions: 2
  screen_max_revolutions: 20
  search_designs: 11
  confirm_count: 2
  confirm_slices: 0
  confirm_measure_revolutions: 12
  confirm_max_revolutions: 0
  level_scatter_dB: 0.3
  damping_break_even: true
  damping_low: 0.005
  damping_high: 0.1
  damping_tolerance: 0.1
envelope:
  points:
    - {radial_load_N: 600, speed_rpm: 6000, weight: 1}
    - {radial_load_N: 600, speed_rpm: 10000, weight: 1}
    - {radial_load_N: 600, speed_rpm: 14000, weight: 1}
    - {radial_load_N: 1000, speed_rpm: 6000, weight: 1}
    - {radial_load_N: 1000, speed_rpm: 10000, weight: 1}
    - {radial_load_N: 1000, speed_rpm: 14000, weight: 1}
    - {radial_load_N: 1400, speed_rpm: 6000, weight: 1}
    - {radial_load_N: 1400, speed_rpm: 10000, weight: 1}
    - {radial_load_N: 1400, speed_rpm: 14000, weight: 1}
