#!/usr/bin/env bash
# A study's throughput against its number of jobs (docs/studies.md "Throughput"): the same study
# (default tests/study/data/study-2x2.json, widened to RUNS runs by seeds, default 8) run from scratch
# with --jobs 1, 2, ... up to JOBS (default: the core count), and with MPI (mpirun -np N --mpi)
# when this mca was built with it. Prints runs per minute and the speed-up over one job. A
# benchmark, not a test: the machine should be otherwise idle.
# Usage: bench/study.sh [BUILD_DIR] (default build/ci)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build/ci}
mca=$build/app/mca
runs=${RUNS:-8}
maxjobs=${JOBS:-$(nproc)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
seeds=$(seq -s, 1 $(( (runs + 1) / 2 )))
python3 - "$here/tests/study/data/study-2x2.json" "$tmp/study.json" "$seeds" "$here" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["scene"] = sys.argv[4] + "/resources/scenes/penetration.json"
s["seeds"] = [int(x) for x in sys.argv[3].split(",")]
json.dump(s, open(sys.argv[2], "w"))
PY
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
printf "%-12s %6s %8s %10s %8s\n" how runs wall_s runs_per_min speedup
base=""
measure() { # label, command...
  local label=$1; shift
  local t0 t1 wall n
  rm -rf "$tmp/out"
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  wall=$(awk "BEGIN{print $t1 - $t0}")
  n=$(($(wc -l < "$tmp/out/study.csv") - 1))
  [ -z "$base" ] && base=$wall
  printf "%-12s %6d %8.1f %10.2f %8.2f\n" "$label" "$n" "$wall" "$(awk "BEGIN{print 60 * $n / $wall}")" \
    "$(awk "BEGIN{print $base / $wall}")"
}
for j in $(seq 1 "$maxjobs"); do
  measure "--jobs $j" "$mca" study "$tmp/study.json" --out "$tmp/out" --jobs "$j"
done
if command -v mpirun >/dev/null &&
  ! "$mca" study "$tmp/none.json" --out "$tmp/probe" --mpi 2>&1 | grep -q "without MPI"; then
  for j in $(seq 2 "$maxjobs"); do
    measure "mpi -np $j" mpirun --oversubscribe -np "$j" "$mca" study "$tmp/study.json" --out "$tmp/out" --mpi
  done
fi
