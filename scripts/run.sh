#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build Release, then open the
# desktop application on the default scene when there is a display, or run the reference
# penetration scene with the command-line solver when there is none (results in out/main-job/).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release
scene=${1:-resources/scenes/penetration.json}
if [ -n "${DISPLAY:-}" ] && [ -x build/release/app/mca-studio ]; then
  exec build/release/app/mca-studio "$scene"
fi
out=out/main-job
echo "no display: running $scene with the command-line solver into $out"
./build/release/app/mca run "$scene" --out "$out" --overwrite
echo "results: $out/summary.json $out/history.csv $out/automata.csv"
