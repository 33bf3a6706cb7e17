#!/usr/bin/env bash
# usage: GESOPT=./build-fault/gesopt scripts/check_fault.sh   (make check-fault)
#
# Fault injection, after Lua's ltests.h.  The binary is the fault build
# (make FAULT=1: -DGS_FAULT and AddressSanitizer): GS_FAULT_AT=k makes the
# k-th of gesopt's own allocations fail (src/base/alloc.h), and
# GS_FAULT_COUNT=1 prints the number of allocations at exit.  For each case
# below, one run without a fault counts its allocations N; then for every
# k in 1..N the run with GS_FAULT_AT=k must
#   - exit with status 1 or 2 (a clean error, not a crash: a signal shows
#     as 128 + n, a sanitizer report as 97 or 98),
#   - say so on stderr in a "gesopt ..." line, and
#   - leak nothing and touch no freed memory (LeakSanitizer, ASan).
# The cases: a config load with --set; a short simulate (2 slices, a
# 5-revolution window, the GES support on the seed's beams, outputs
# written to a folder); the default form's (quasi_static / fe) static
# equilibrium with its FE read from a cache built first; the same short
# simulate on the default form's FE (fesim: every FAULT_FE_STRIDE-th failure
# path, default 20, about 100 of its ~1,950: each costs ~3 s under ASan);
# the HTML report of a two-point sweep folder (made once, copied for each
# run).  FAULT_JOBS runs go side by side (default 2); FAULT_CASES picks
# cases (default "cfg sim fe fesim report").  Exit 0 when every run
# passed; else the failing k with its stderr, exit 1.
set -u
BIN=${GESOPT:-./build-fault/gesopt}
JOBS=${FAULT_JOBS:-2}
[ -x "$BIN" ] || { echo "check_fault: $BIN not found: make FAULT=1 OPT=-O1 build-fault/gesopt"; exit 1; }
T=$(mktemp -d /tmp/gs_fault_XXXXXX)
trap 'rm -rf "$T"' EXIT
export OMP_NUM_THREADS=1
export ASAN_OPTIONS=detect_leaks=1:exitcode=97
export LSAN_OPTIONS=exitcode=98
SHORT="--set model.slices=2 --set steady.windows=2 --set steady.tolerance=0.9
       --set steady.max_revolutions=5 --set steady.measure_revolutions=1"
# the dynamics on the seed's beams (an fe run's ~2,000 failure paths cost
# 2-3 s each under ASan, past CI's budget); the default fe form's own
# paths, the FE copy's read and its static model, in the fe case
SIM="simulate configs/default.yaml --support ges $SHORT --set ges.coupling=seed --json --out"
FESIM="simulate configs/default.yaml --support ges $SHORT --json --out"
FES="static configs/default.yaml --json"
CFG="config configs/default.yaml --set ges.arc_count=20 --set operating.speed_rpm=7250"

# one run: case name, k (0: no fault), arguments; prints nothing on success
run_one() {
  local name=$1 k=$2; shift 2
  local d="$T/$name.$k"
  mkdir -p "$d"
  local args=("$@")
  case $name in sim | fesim) args+=("$d/out") ;; esac
  if [ "$name" = report ]; then cp -r "$T/sweep" "$d/run" && args+=("$d/run"); fi
  if [ "$k" = 0 ]; then
    GS_FAULT_COUNT=1 "$BIN" "${args[@]}" >"$d/stdout" 2>"$d/stderr"
  else
    GS_FAULT_AT=$k "$BIN" "${args[@]}" >"$d/stdout" 2>"$d/stderr"
  fi
  local rc=$?
  local bad=""
  if [ "$k" = 0 ]; then
    [ $rc = 0 ] || bad="the run without a fault exited $rc"
  elif [ $rc != 1 ] && [ $rc != 2 ]; then
    bad="exit $rc (expected 1 or 2)"
  elif ! grep -q "^gesopt " "$d/stderr"; then
    bad="exit $rc without a message"
  fi
  grep -q "Sanitizer" "$d/stderr" && bad="${bad:+$bad; }sanitizer report"
  if [ -n "$bad" ]; then
    echo "check_fault: $name, GS_FAULT_AT=$k: $bad"
    sed 's/^/    /' "$d/stderr" | head -40
    return 1
  fi
  [ "$k" = 0 ] || rm -rf "$d"
  return 0
}
export -f run_one
export BIN T

start=$(date +%s)
fail=0
# The default form's FE-reduced support (ges.coupling fe) is built once
# here and read back from $T/cache by every run below (src/cli/main.c
# GESOPT_CACHE_DIR): each failure path runs the dynamics and the copy's
# read, not a whole FE build (a fault inside the read falls back to the
# build, as a damaged copy does).
export GESOPT_CACHE_DIR="$T/cache"
mkdir -p "$GESOPT_CACHE_DIR"
"$BIN" static configs/default.yaml >/dev/null 2>"$T/warm.err" ||
  { echo "check_fault: the FE build for the cache failed:"; cat "$T/warm.err"; exit 1; }
ls "$GESOPT_CACHE_DIR"/fe-cache/fe-*.bin >/dev/null 2>&1 ||
  { echo "check_fault: the FE build left no copy in $GESOPT_CACHE_DIR/fe-cache"; exit 1; }
"$BIN" sweep configs/default.yaml --vary operating.speed_rpm=6000:7000:1000 $SHORT \
  --set model.support=ges --out "$T/sweep" >/dev/null 2>"$T/sweep.err" ||
  { echo "check_fault: the sweep for the report case failed:"; cat "$T/sweep.err"; exit 1; }
for name in ${FAULT_CASES:-cfg sim fe fesim report}; do
  stride=1
  case $name in
  cfg) args=($CFG) ;;
  sim) args=($SIM) ;;
  fesim) args=($FESIM) stride=${FAULT_FE_STRIDE:-20} ;;
  fe) args=($FES) ;;
  report) args=(report) ;;
  esac
  run_one $name 0 "${args[@]}" || { fail=1; continue; }
  n=$(sed -n 's/^gs_alloc_count //p' "$T/$name.0/stderr" | tail -1)
  [ -n "$n" ] && [ "$n" -gt 0 ] || { echo "check_fault: $name: no allocation count"; fail=1; continue; }
  failed=$(seq 1 "$stride" "$n" | xargs -P "$JOBS" -I{} bash -c 'run_one "$0" {} "${@}" || echo FAILED' \
             "$name" "${args[@]}")
  nf=$(printf '%s\n' "$failed" | grep -c '^FAILED$')
  printf '%s\n' "$failed" | grep -v '^FAILED$' | grep -v '^$'
  nk=$(( (n + stride - 1) / stride ))
  if [ "$stride" = 1 ]; then
    echo "check_fault: $name: $n allocations, $((nk - nf)) of $n failure paths clean"
  else
    echo "check_fault: $name: $n allocations, every ${stride}th: $((nk - nf)) of $nk failure paths clean"
  fi
  [ "$nf" = 0 ] || fail=1
done
echo "check_fault: $(( $(date +%s) - start )) s"
exit $fail
