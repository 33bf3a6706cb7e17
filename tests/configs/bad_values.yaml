# fixture: one wrong value per line, all must be reported together
bearing:
  roller_count: 24.5
  roller_diameter_mm: [8, 9]
  poisson_ratio: 0.5
  density_kg_m3: .nan
  width_mm: "16"
ges:
  arc_count: many
  beam_thickness_mm: -0.4
operating:
  speed_rpm: .inf
