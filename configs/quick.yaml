# gesopt quick end-to-end config: the default bearing and GES
# (configs/default.yaml lists every key with its meaning and unit), a
# two-point envelope and coarse settings, so that a whole optimisation runs
# in minutes.  Levels from it are for smoke tests, not for ranking designs
# (docs/validation.md: converge slices and windows first).

envelope:
  points:
    - {radial_load_N: 1000, speed_rpm: 6000, weight: 1}
    - {radial_load_N: 1000, speed_rpm: 10000, weight: 1}

model:
  slices: 6                 # slices per roller contact (default 16)

steady:
  max_revolutions: 20       # simulated-time cap [cage revolutions] (default 40)
  measure_revolutions: 2    # measurement window [cage revolutions] (default 8)

design:
  max_evaluations: 12       # objective evaluation budget of the sweep / global strategies (default 200)
  screen_designs: 20        # staged: screening designs (default 48)
  search_designs: 8         # staged: GP expected-improvement designs (default 24)
  confirm_count: 2          # staged: candidates confirmed (default 3)
