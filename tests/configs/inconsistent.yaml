# fixture: every value in range, but the geometry does not close:
# 24 rollers of 8 mm do not fit on d_m = 65 mm, the grooves reach past
# D_o/2 - min_wall, and 48 beams with 8 deg transitions have no span.
bearing:
  roller_count: 24
ges:
  outside_diameter_mm: 87.1
  arc_count: 48
  transition_angle_deg: 8
