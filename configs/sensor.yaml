# The default bearing and support with an accelerometer on the housing
# (docs/model.md section 18, "The sensor"): the tool's transmitted force
# level is the force the support passes to the housing over the outer
# ring's mass (F / m_o), not what an accelerometer reads.  This section
# makes the housing a single-degree-of-freedom system and reports, beside
# the transmitted force level, the level an accelerometer on it reads
# (sensor_level_dB), in the inner-ring level's band and reference.
#
# The housing: a bolted steel pedestal block of a bearing test rig for an
# 80 mm outside-diameter bearing, about 120 x 120 x 40 mm (4.5 kg); its
# first mode on its base bolts taken as a mass of 4 kg on 5e8 N/m to
# ground, f_h = sqrt(k/m) / 2 pi = 1779 Hz, with 3 % damping (bolted steel
# joints: 2-5 %).  A measured accelerance of a real rig goes in its place
# as `frf_csv: FILE` (frequency_Hz,magnitude_m_s2_per_N,phase_deg, as an
# impact test gives).
sensor:
  mass_kg: 4                  # housing mass m_h carrying the accelerometer [kg]
  stiffness_N_per_m: 5e8      # housing stiffness k_h to ground [N/m]
  damping_ratio: 0.03         # housing damping ratio zeta_h [-]
