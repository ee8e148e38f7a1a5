#!/usr/bin/env bash
# The test job on a fresh Debian 12 machine: install what is missing, build with warnings as
# errors (the "ci" preset), run the whole suite headless with CTest.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake --preset ci
cmake --build --preset ci
ctest --preset ci "$@"
