#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build Release, run the
# reference scene with the command-line solver (results in out/main-job/).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release
scene=${1:-resources/scenes/chain-hugoniot.json}
out=out/main-job
echo "running $scene into $out"
./build/release/app/mca run "$scene" --out "$out" --overwrite
echo "results: $out/summary.json $out/history.csv"
