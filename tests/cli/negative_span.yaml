# cli fixture: 40 beams with 9.7 deg transitions: span 9 - 9.7 deg < 0
ges:
  arc_count: 40
  transition_angle_deg: 9.7
