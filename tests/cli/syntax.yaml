# cli fixture: an unclosed flow sequence (YAML syntax error)
envelope:
  grid:
    radial_load_N: [600, 1000
    speed_rpm: [6000]
