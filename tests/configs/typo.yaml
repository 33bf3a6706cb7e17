# fixture: a misspelt key, a key in the wrong section, a misspelt section
bearing:
  roler_count: 20
  arc_count: 24
baring:
  width_mm: 16
