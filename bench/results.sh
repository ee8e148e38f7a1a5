#!/usr/bin/env bash
# The results writer's cost to the solver (docs/performance.md "Results and checkpoints"): the
# shipped penetration (d = 0.5 mm) to END (default 10 us) on THREADS threads (default 1), without
# files, with files but no frames beyond the first and last (frame_interval = END), with frames
# every 1 us and every 0.1 us; each case REPEAT times (default 2), alternating. Prints the solver's
# throughput (automaton-steps per second of its loop), results.h5's size per frame, and the time
# h5py takes to open the file and read one frame's fields. A benchmark, not a test.
# Usage: bench/results.sh [BUILD_DIR] (default build/ci)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build/ci}
mca=$build/app/mca
end=${END:-10e-6}
threads=${THREADS:-1}
repeat=${REPEAT:-2}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scene=$here/resources/scenes/penetration.json
printf "%-22s %6s %8s %14s %10s %10s\n" case frames wall_s Mas_per_s MB_h5 kB_frame
for r in $(seq "$repeat"); do
  for c in none "$end" 1e-6 1e-7; do
    out=$tmp/$c-$r
    args=(run "$scene" --threads "$threads" --set solver.end_time="$end")
    if [ "$c" != none ]; then args+=(--out "$out" --set output.frame_interval="$c"); fi
    line=$("$mca" "${args[@]}" 2>/dev/null | head -1)
    wall=$(echo "$line" | sed -E 's/.* ([0-9.e+]+) s wall.*/\1/')
    rate=$(echo "$line" | sed -E 's/.*wall, ([0-9.e+]+) automaton-steps.*/\1/')
    if [ "$c" = none ]; then
      printf "%-22s %6s %8s %14.3f %10s %10s\n" "no files" - "$wall" "$(awk "BEGIN{print $rate / 1e6}")" - -
    else
      read -r frames bytes < <(/usr/bin/python3 -c "
import h5py, os
f = h5py.File('$out/results.h5', 'r')
print(f['particles/automata/position/time'].shape[0], os.path.getsize('$out/results.h5'))")
      printf "%-22s %6s %8s %14.3f %10.2f %10.1f\n" "frames every $c s" "$frames" "$wall" \
        "$(awk "BEGIN{print $rate / 1e6}")" "$(awk "BEGIN{print $bytes / 1e6}")" \
        "$(awk "BEGIN{print $bytes / $frames / 1e3}")"
    fi
  done
done
# Opening results.h5 and reading one frame (every field), cold and warm page cache aside.
/usr/bin/python3 - "$tmp/1e-7-1/results.h5" <<'PY'
import sys, time, h5py
path = sys.argv[1]
t0 = time.perf_counter()
f = h5py.File(path, "r")
n = f["particles/automata/position/time"].shape[0]
t1 = time.perf_counter()
fields = [k for k in f["particles/automata"].attrs["fields"]]
reads = []
for k in (n // 3, n // 2, n - 1):
    t = time.perf_counter()
    for name in fields:
        f["particles/automata/%s/value" % (name.decode() if isinstance(name, bytes) else name)][k]
    reads.append(time.perf_counter() - t)
print("open results.h5: %.1f ms; read one frame (%d fields, %d automata): %.1f ms (mean of 3)"
      % (1e3 * (t1 - t0), len(fields), f["particles/automata/id"].shape[0], 1e3 * sum(reads) / 3))
PY
