#!/bin/sh
# valgrind.sh - memory check of the gesopt binary under valgrind memcheck.
#
# Runs a few short commands under
#   valgrind --error-exitcode=3 --leak-check=full
#            --errors-for-leak-kinds=definite,indirect
# and fails when valgrind reports an invalid access, a use of an
# uninitialised value, or a definite/indirect leak (exit 3 of the run), or
# when the command's own exit status is not the expected one (0 success,
# 1 run not steady, 2 bad input).  "Still reachable" and "possibly lost"
# blocks are not errors: libgomp keeps its thread pool and OpenMPI its
# state until exit.  No suppression is needed so far (valgrind 3.19,
# Debian 12); should a library report more than that, put its frames in
# tests/valgrind.supp, which is passed to valgrind when it exists.
#
# Usage (from anywhere):  tests/valgrind.sh            the quick set (~2-3 min)
#                         VALGRIND_FULL=1 tests/valgrind.sh   adds a GES run (~5 min more)
# The binary is $GESOPT, else ./build/gesopt.  Exit 0 when every case
# passes, 1 otherwise, 77 when valgrind or the binary is missing.
set -u
cd "$(dirname "$0")/.." || exit 1
BIN=${GESOPT:-./build/gesopt}
if ! command -v valgrind >/dev/null 2>&1; then
  echo "valgrind.sh: valgrind not installed (apt-get install valgrind)"; exit 77
fi
if [ ! -x "$BIN" ]; then
  echo "valgrind.sh: $BIN not found: make build/gesopt (or set GESOPT)"; exit 77
fi
SUPP=""
[ -f tests/valgrind.supp ] && SUPP="--suppressions=tests/valgrind.supp"
WORK=$(mktemp -d /tmp/gs_valgrind_XXXXXX) || exit 1
trap 'rm -rf "$WORK"' EXIT INT TERM
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}

# coarse but complete dynamic run: reaches steady state and writes every
# output file (2 slices, 2 windows of 0.5 cage revolutions, 8192 Hz; the
# steady test needs windows + 2 windows inside the cap).  Exit 1 (not
# steady) is accepted: the memory check still holds, the PASS line says it.
COARSE="--set model.slices=2 --set steady.windows=2 --set steady.tolerance=0.5
        --set steady.measure_revolutions=0.5 --set steady.max_revolutions=5.5
        --set steady.sample_rate_Hz=8192 --speed 6000"

fails=0
n=0
# check NAME EXPECTED_STATUSES COMMAND...   (statuses as "0" or "0|1")
check() {
  name=$1 want=$2
  shift 2
  n=$((n + 1))
  log="$WORK/$n.log"
  start=$(date +%s)
  valgrind -q --error-exitcode=3 --leak-check=full \
    --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect $SUPP --log-file="$log" \
    "$BIN" "$@" >"$WORK/$n.out" 2>"$WORK/$n.err"
  rc=$?
  secs=$(( $(date +%s) - start ))
  ok=0
  case "|$want|" in *"|$rc|"*) ok=1 ;; esac
  # gesopt itself exits 0, 1 or 2: 3 is valgrind's (an error or a leak)
  [ "$rc" -eq 3 ] && ok=0
  if [ $ok -eq 1 ]; then
    echo "PASS  $name (exit $rc, ${secs} s)"
  else
    fails=$((fails + 1))
    echo "FAIL  $name (exit $rc, expected $want, ${secs} s): gesopt $*"
    echo "----- valgrind log"; cat "$log"
    echo "----- stderr"; tail -20 "$WORK/$n.err"
  fi
}

check "config, good config"        0 config configs/default.yaml --json
check "config, bad config"         2 config tests/cli/several.yaml
check "config, bad --set"          2 config configs/default.yaml --set ges.arc_cout=3 --set ges.groove_gap_mm=-1
check "config, garbage file"       2 config tests/cli/garbage.bin
check "config, missing file"       2 config tests/cli/no_such_file.yaml
check "stiffness"                  0 stiffness configs/default.yaml
check "stiffness --json"           0 stiffness configs/default.yaml --json
check "stiffness, inconsistent"    2 stiffness tests/cli/negative_span.yaml
check "static, bad --fr"           2 static configs/default.yaml --fr nan
check "optimise, bad config"       2 optimise tests/cli/typo.yaml --out "$WORK/opt"
# shellcheck disable=SC2086
check "simulate rigid, coarse"   "0|1" simulate configs/default.yaml $COARSE --support rigid --out "$WORK/sim_rigid"
if [ "${VALGRIND_FULL:-0}" = 1 ]; then
  # shellcheck disable=SC2086
  check "simulate ges, coarse"   "0|1" simulate configs/default.yaml $COARSE --support ges --out "$WORK/sim_ges" --json
fi

if [ $fails -eq 0 ]; then
  echo "valgrind.sh: all $n cases clean"
  exit 0
fi
echo "valgrind.sh: $fails of $n cases FAILED"
exit 1
