# gesopt rotor example: the default bearing and GES (configs/default.yaml
# lists every other key) carrying one end of an aero-engine main shaft, and
# the rotor whose critical speeds the support places (docs/model.md "Rotor
# critical speeds").  `gesopt stiffness configs/rotor.yaml` prints the
# stiffness chain (bearing contact stiffness in series with the GES) and the
# forward / backward critical speeds at every envelope point;
# `--ross ges.toml` writes the GES bearing for ROSS.
#
# The rotor: the low-pressure spool of a small turboshaft, a rigid body of
# 30 kg between two supports 0.55 m apart: the NU1010-class roller bearing
# (50 mm bore) on the GES at the turbine end, 0.30 m aft of the centre of
# mass, and a ball bearing on a squirrel-cage spring with a squeeze-film
# damper 0.25 m forward.  Inertias: a shaft of about 0.7 m with a compressor
# and a turbine disc, I_d = 0.045 m^2 x m (radius of gyration 0.21 m about
# the centre of mass), I_p = 0.006 m^2 x m (discs of ~0.11 m radius of
# gyration).  Squirrel cage 5e7 N/m and squeeze film 3000 N s/m: the order
# of the elastic supports of engines of this size.  Figures of a typical
# engine class, not of a particular engine.

rotor:
  mass_kg: 30                       # rotor mass m [kg]
  transverse_inertia_kg_m2: 1.35    # I_d about the centre of mass [kg m^2]
  polar_inertia_kg_m2: 0.18         # I_p about the spin axis [kg m^2]
  ges_position_m: 0.30              # GES bearing, signed axial distance from the centre of mass [m]
  other_position_m: -0.25           # the other support [m]
  other_stiffness_N_per_m: 5.0e7    # the other support's radial stiffness [N/m]
  other_damping_N_s_per_m: 3000     # its viscous damping [N s/m]
  ges_node: 2                       # shaft node of the GES bearing in the ROSS rotor model (stiffness --ross: n)

design:
  # every forward critical speed at least 15 % away from every envelope
  # speed (API 684's separation margin; 0 = off)
  critical_speed_margin_pct: 15
