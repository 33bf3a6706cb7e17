# fixture: a key given twice
ges:
  arc_count: 24
  beam_thickness_mm: 0.4
  arc_count: 20
