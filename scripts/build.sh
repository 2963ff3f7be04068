#!/usr/bin/env bash
# Configure and build tadds. Usage: scripts/build.sh [--target T]... [build-dir] [extra cmake args...]
# Both README commands build build/ through here with the same compile flags (RelWithDebInfo at
# -O2 with line tables only, -g1: enough for backtraces; full -g doubles the compile time of the
# Eigen-heavy filter code), so neither rebuilds what the other built. --target builds only those
# targets (the demo builds `tadds`). Warnings are errors.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
targets=()
while [[ "${1:-}" == "--target" ]]; do
  targets+=(--target "$2")
  shift 2
done
dir=${1:-$root/build}
shift || true
gen=()
command -v ninja >/dev/null 2>&1 && [[ ! -f "$dir/CMakeCache.txt" ]] && gen=(-G Ninja)
cmake -S "$root" -B "$dir" "${gen[@]}" -DTADDS_WARNINGS_AS_ERRORS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "$@"
cmake --build "$dir" -j "$(nproc)" "${targets[@]}"
