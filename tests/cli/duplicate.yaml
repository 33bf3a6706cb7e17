# cli fixture: operating.speed_rpm given twice (lines 3 and 5)
operating:
  speed_rpm: 9000
  radial_load_N: 800
  speed_rpm: 12000
