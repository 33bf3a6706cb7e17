#!/bin/bash
# scripts/identity.sh SRCDIR OUTROOT: the identity runs of a restructuring
# (issue 38) with SRCDIR's build/gesopt and build/gesopt_test, into OUTROOT
# (removed first): the analytic-objective optimises (staged, its resume,
# sweep, global, with the real design run and spread), a cut-down real
# staged optimise, an NLopt sweep, a resume, simulate, static, stiffness
# (seed and FE), sweep, envelope, robust, config and help.  Run it with the
# binary before the change and after, then compare the two folders with
# scripts/identity_cmp.py BEFORE AFTER.  About 10 minutes on 2 cores.
set -u
S=$(cd "$1" && pwd); O=$(realpath -m "$2"); B=$S/build/gesopt; T=$S/build/gesopt_test
[ -n "$O" ] && [ "$O" != / ] || exit 2
rm -rf "$O"; mkdir -p "$O"; cd "$(dirname "$0")/.."
export GESOPT_CACHE_DIR=$O/cache
Q=configs/quick.yaml
SEED="--set ges.coupling=seed"
small="--set design.screen_designs=6 --set design.search_designs=2 --set design.confirm_count=1 --set design.robust_samples=2"
run() { local name=$1; shift; /usr/bin/time -f "$name %e s" "$@" > $O/$name.out 2> $O/$name.err; echo "rc=$?" >> $O/$name.out; }
# (a) analytic objective: staged, sweep, global, resume of a finished one
GESOPT_TEST_OBJECTIVE=1 run a_staged $T optimise $Q --out $O/a_staged --quiet
GESOPT_TEST_OBJECTIVE=1 run a_staged_resume $T optimise $Q --out $O/a_staged --quiet --resume
GESOPT_TEST_OBJECTIVE=1 run a_sweep $T optimise $Q --out $O/a_sweep --quiet --set design.strategy=sweep
GESOPT_TEST_OBJECTIVE=1 run a_global $T optimise $Q --out $O/a_global --quiet --set design.strategy=global --set design.max_evaluations=30
# analytic objective with the real design run and spread (seed coupling)
GESOPT_TEST_OBJECTIVE=1 GESOPT_TEST_DESIGN_RUN=1 run a_design $T optimise $Q --out $O/a_design --quiet $SEED
# (b) a real staged optimise, cut down
run b_staged $B optimise $Q --out $O/b_staged --quiet $SEED $small --set design.form_spread=false
# (c) NLopt strategy, real
run c_sweep $B optimise $Q --out $O/c_sweep --quiet $SEED --set design.strategy=sweep --set design.max_evaluations=4 --set design.fix_n=true
# (d) resume of the real staged one (all served)
run d_resume $B optimise $Q --out $O/b_staged --quiet $SEED $small --set design.form_spread=false --resume
# (e) the commands
run e_simulate $B simulate $Q $SEED --support both --out $O/e_sim --json
run e_static $B static $Q $SEED --json
run e_stiffness $B stiffness $Q $SEED --json
run e_stiffness_fe $B stiffness $Q --json
run e_sweep $B sweep $Q $SEED --vary ges.beam_thickness_mm=0.5,0.6 --support both --out $O/e_sweep --json
run e_envelope $B envelope $Q $SEED --loads 1000 --speeds 6000,10000 --out $O/e_env --json
run e_robust $B robust $Q $SEED --samples 3 --method none --out $O/e_robust --json
run e_config $B config $Q
run e_help $B help optimise
