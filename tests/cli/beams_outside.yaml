# cli fixture: the outer groove reaches past D_o/2 - min_wall (each value in range)
ges:
  outside_diameter_mm: 84.3
