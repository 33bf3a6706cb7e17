# cli fixture: an infinite radial load (line 3, column 18)
operating:
  radial_load_N: .inf
