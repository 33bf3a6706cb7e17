#!/usr/bin/env bash
# usage: scripts/run.sh BIN SCREEN SEARCH CONFIRM JOBS   (what `make run`
# runs, from the checkout root)
#
# The main job: the stiffness of the default design, then the default staged
# optimisation on a budget a new user waits for (SCREEN screening designs,
# SEARCH search designs, CONFIRM confirmed candidates, JOBS threads;
# docs/optimiser.md) into runs/default.  An earlier runs/default is resumed; one made
# with another model (its store refuses this config) is moved aside to
# runs/default.old, not lost.  Exit status: that of the failing command.
set -u
BIN=${1:?usage: scripts/run.sh BIN SCREEN SEARCH CONFIRM JOBS}
SCREEN=${2:-17}
SEARCH=${3:-11}
CONFIRM=${4:-2}
JOBS=${5:-2}
opt=("$BIN" optimise configs/default.yaml --out runs/default --jobs "$JOBS"
     --set "design.screen_designs=$SCREEN" --set "design.search_designs=$SEARCH"
     --set "design.confirm_count=$CONFIRM")

echo "$BIN" stiffness configs/default.yaml
"$BIN" stiffness configs/default.yaml || exit
if [ -f runs/default/store.sqlite ] && ! "${opt[@]}" --resume 2>runs/.resume.err; then
  cat runs/.resume.err >&2
  if grep -q "was made with another model" runs/.resume.err; then
    rm -rf runs/default.old && mv runs/default runs/default.old &&
      echo "make run: runs/default was made with another model: moved to runs/default.old" >&2
  else
    rm -f runs/.resume.err
    exit 1
  fi
fi
rm -f runs/.resume.err
if [ ! -f runs/default/best.json ]; then
  echo "${opt[*]}"
  "${opt[@]}" || exit
fi
