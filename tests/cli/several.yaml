# cli fixture: four independent errors, all must be reported together
bearing:
  roller_cuont: 20
  width_mm: sixteen
lube:
  density_kg_m3: .nan
ges:
  beam_thickness_mm: -0.4
