#!/usr/bin/env bash
# The GES runs of this folder were made at model revision 3 (commit
# d699282); revision 4 (the quasi-static ring's condensation solver,
# 09f6e82) moves a trajectory.  This re-runs the default form's n sweep at
# the current revision.  Keeps sweep.csv and sweep.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
rm -rf $R/rev4_n
$G sweep $CFG --support ges --vary ges.arc_count=16:32:2 --jobs 2 --quiet --out $R/rev4_n > /dev/null
(cd $R/rev4_n && rm -rf store.sqlite* report.html figures provenance.json config.json gesopt.lock)
