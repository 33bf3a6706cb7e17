# fixture: a YAML syntax error on line 4
bearing:
  roller_count: 20
   width_mm: 16
