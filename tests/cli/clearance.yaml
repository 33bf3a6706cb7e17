# cli fixture: a clearance that makes the inner raceway radius negative:
# R_ir = (d_m - D)/2 - P_d/4 = (8.3 - 8)/2 - 0.9/4 = -0.075 mm (the rollers
# then do not fit either and the cage land is off: those are reported too)
bearing:
  roller_count: 3
  pitch_diameter_mm: 8.3
  roller_diameter_mm: 8
  diametral_clearance_um: 900
