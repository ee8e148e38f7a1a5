#!/usr/bin/env bash
# Runs the libFuzzer targets of a build with MCA_FUZZ=ON (the asan preset: build/asan).
#   scripts/fuzz.sh [BUILD_DIR] [SECONDS]     each target for SECONDS (default 20): CI's smoke
#   MCA_FUZZ_RUNS=N scripts/fuzz.sh BUILD 0  each target for N inputs instead (the long run)
#   MCA_FUZZ_RESULTS_MUTATE=1                mutate results files too (see below)
# First every regression input of tests/data/fuzz/<target>/ is run once; then the fuzzer starts
# from a seed corpus: the shipped and test scenes (resources/scenes, tests/data) and
# fuzz/seeds/scene for fuzz_scene; a small results.h5 and checkpoint written by the build's mca for
# fuzz_results. A crash, a sanitizer report, a leak or an uncaught exception fails the script
# and leaves the input in $MCA_FUZZ_ARTIFACTS (default build/fuzz-artifacts): copy it to
# tests/data/fuzz/<target>/ once fixed. docs/robustness.md has the long run's figures.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build/asan}
seconds=${2:-20}
runs=${MCA_FUZZ_RUNS:-}
artifacts=${MCA_FUZZ_ARTIFACTS:-$build/fuzz-artifacts}
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export TMPDIR=$work
# libFuzzer reports leaks itself; UBSan must stop at the first report.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/tests/lsan.supp:print_suppressions=0}

limits=(-timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/")
if [ -n "$runs" ]; then limits+=(-runs="$runs"); else limits+=(-max_total_time="$seconds"); fi

run_target() { # name, dict or "", seed dirs...
  local name=$1 dict=$2
  shift 2
  local bin=$build/fuzz/$name
  [ -x "$bin" ] || { echo "fuzz: $bin not built (configure with MCA_FUZZ=ON)" >&2; exit 2; }
  local regress=$here/tests/data/fuzz/${name#fuzz_}
  if compgen -G "$regress/*" >/dev/null; then
    echo "fuzz: $name: the regression inputs of $regress"
    "$bin" "${limits[@]:0:3}" "$regress"/* 2>"$work/$name-regress.log" ||
      { tail -50 "$work/$name-regress.log" >&2; echo "fuzz: $name: a regression input fails" >&2; exit 1; }
  fi
  local corpus=$work/corpus-$name
  mkdir -p "$corpus"
  local extra=()
  [ -n "$dict" ] && extra+=(-dict="$dict")
  echo "fuzz: $name: ${runs:+$runs inputs}${runs:-$seconds s} from $*"
  local start=$SECONDS
  if ! "$bin" "${limits[@]}" "${extra[@]}" "$corpus" "$@" >"$work/$name.log" 2>&1; then
    tail -60 "$work/$name.log" >&2
    echo "fuzz: $name: FAILED; the input is in $artifacts" >&2
    exit 1
  fi
  grep -E '^stat::(number_of_executed_units|peak_rss_mb|new_units_added)|cov: ' "$work/$name.log" |
    tail -4 | sed "s/^/fuzz: $name: /"
  echo "fuzz: $name: ok, $((SECONDS - start)) s, corpus $(ls "$corpus" | wc -l) new inputs"
}

scenes=$work/seed-scenes
mkdir -p "$scenes"
cp "$here"/resources/scenes/*.json "$here"/tests/data/bad-scenes/*.json "$here"/tests/data/stability/*.json \
   "$here"/fuzz/seeds/scene/* "$scenes"/
run_target fuzz_scene "$here/fuzz/scene.dict" "$scenes"

# A small results.h5 and checkpoint (a 20-automaton chain, 5 frames) as the results reader's seeds.
results=$work/seed-results
mkdir -p "$results"
"$build/app/mca" run "$here/resources/scenes/chain-linear.json" --out "$work/run" \
  --set chain.automata=20 --set solver.end_time=2e-6 --set output.frame_interval=0.5e-6 \
  --threads 1 >/dev/null 2>&1
cp "$work/run/results.h5" "$results/results.h5"
cp "$work/run/checkpoint-a.h5" "$results/checkpoint.h5" 2>/dev/null || true
rm -rf "$work/run"
# HDF5 itself parses the container, and mutating it finds memory errors inside Debian's libhdf5
# 1.10.8 within seconds (docs/robustness.md): by default the results reader runs its regression
# inputs and seeds only; MCA_FUZZ_RESULTS_MUTATE=1 fuzzes it like the scene reader.
if [ "${MCA_FUZZ_RESULTS_MUTATE:-0}" = 1 ]; then
  run_target fuzz_results "" "$results"
else
  limits=("${limits[@]:0:4}" -runs=0)
  run_target fuzz_results "" "$results"
fi
