# cli fixture: a misspelt key (line 4, column 3)
ges:
  arc_count: 24
  beam_thiknes_mm: 0.4
