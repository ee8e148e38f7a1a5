#!/usr/bin/env bash
# The test job on a fresh Debian 12 machine: install what is missing, build with warnings as
# errors (the "ci" preset), run the whole suite headless with CTest; then (docs/robustness.md) the
# core and CLI tests under ASan + UBSan (the "asan" preset), the fuzz smoke and the Debian package
# (built from the ci tree, installed, run, linted and purged; as root only).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake --preset ci
cmake --build --preset ci
ctest --preset ci "$@"
t0=$SECONDS
cmake --preset asan
cmake --build --preset asan
# Left out (docs/robustness.md "Sanitizers"): tst_Golden and tst_Solver ran past 300 s under ASan
# here and were not seen to finish; tst_Study's MPI case exits 1 under LeakSanitizer (OpenMPI's
# leaks at exit, not suppressed yet). The other 12 core and CLI tests pass.
ctest --preset asan -E '^(tst_Golden|tst_Solver|tst_Study)$'
t1=$SECONDS
bash scripts/fuzz.sh build/asan 20
t2=$SECONDS
bash scripts/package-check.sh build/ci
echo "test.sh: asan build + tests $((t1 - t0)) s, fuzz smoke $((t2 - t1)) s, package $((SECONDS - t2)) s"
