#!/usr/bin/env bash
# Sets up (the demo's dependencies), builds the tadds executable and runs the main job. The
# README's first command; extra arguments go to `tadds run`. Works before or after
# scripts/run-tests.sh on the same build/ (the same compile flags; tests stay configured if they
# were).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --demo
extra=()
# A build tree of the tests script keeps its tests; a new one needs no test framework.
if [[ ! -f "$root/build/CMakeCache.txt" ]] || ! grep -q '^TADDS_BUILD_TESTS:BOOL=ON' "$root/build/CMakeCache.txt"; then
  extra=(-DTADDS_BUILD_TESTS=OFF)
fi
"$root/scripts/build.sh" --target tadds "$root/build" "${extra[@]}"
# The main job: `tadds run` — MINS, SIMU and alignment as processes on this host (loopback-only
# participant profile), live progress, summary table and plots in ./tadds-run/.
exec "$root/build/src/cli/tadds" run "$@"
