#!/usr/bin/env bash
# ParaView's own XDMF reader on a run's results.xdmf (tst_Results::paraviewReadsTheXdmf), after
# the build and the tests (scripts/test.sh). Debian 12's python3-paraview (pvpython) conflicts
# with libvtk9-dev: installing it REMOVES libvtk9-dev, so this runs only on a throwaway machine
# (CI: .ci/run sets MCA_THROWAWAY_MACHINE=1), never on a workstation that builds the GUI.
# Takes about 3 minutes (apt: about 90 packages) plus 10 s of test.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
if [ "${MCA_THROWAWAY_MACHINE:-}" != 1 ]; then
  echo "paraview-check: refusing: it replaces libvtk9-dev by python3-paraview (set" \
       "MCA_THROWAWAY_MACHINE=1 on a machine you can throw away)" >&2
  exit 2
fi
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends python3-paraview
MCA_REQUIRE_PVPYTHON=1 build/ci/tests/tst_Results paraviewReadsTheXdmf
