# gesopt robust design over plausible models (docs/optimiser.md "Robust
# design over plausible models"): the default bearing and GES, every design
# judged under two models of the support at once, the worse of the two as
# its objective.  Cut down to run in minutes on two cores (two envelope
# points, small stage budgets, a shorter confirmation): levels from it
# carry the confirmation's CAUTION; raise the budgets and the fidelity for
# a design you mean to make.  The default optimum under the same two
# scenarios (the issue 34 comparison):
#   gesopt optimise configs/scenarios.yaml --set 'design.scenarios=[]'
# then that design with design.fix_* under these scenarios.

envelope:
  grid:
    radial_load_N: [600, 1400]
    speed_rpm: [10000]

design:
  screen_designs: 17          # staged: one design per n (default 48)
  search_designs: 6           # staged: GP expected-improvement designs (default 24)
  confirm_count: 2            # staged: candidates confirmed (default 3)
  confirm_slices: 10          # staged: slices at confirmation (default model.slices, 16)
  confirm_measure_revolutions: 6 # staged: window at confirmation (default 12)
  form_spread: false          # the scenarios below are the model question asked here
  scenario_aggregate: worst   # a design's objective: the larger of the scenarios' objectives
  scenarios:
    # the project's default form (ring.flexure quasi_static, ges.coupling fe)
    - {name: default}
    # the ring's own dynamics with beam coupling, at a damping of 0.05 for both
    - {name: ring-dynamics, ring.flexure: modal, ges.coupling: beam,
       ges.damping_ratio: 0.05, ring.damping_ratio: 0.05}
