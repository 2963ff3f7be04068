#!/usr/bin/env bash
# Sets up (dependencies), builds and runs every test. The README's test command.
#   scripts/run-tests.sh              the full suite (DDS included) in build/
#   scripts/run-tests.sh --sanitize   the math library's suite under ASan+UBSan, DDS off, in build-asan/
#                                     (optimised with -O1 and without the Monte Carlo studies, label
#                                     "study": those run in the full suite; under ASan they take ~15 min)
# Both build with line tables only (-g1, scripts/build.sh): full -g costs 2x the compile time here.
# Works before or after scripts/run-demo.sh on the same build/: it turns the tests on, and the
# demo's objects are reused (the same flags); a run that finds no test fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=$(nproc)
if [[ "${1:-}" == "--sanitize" ]]; then
  # The math library (DDS off): not the study, latency-tool, CLI-suite or CLI-driven tests (labels
  # *-cli: they need the tadds executable, whose ASan build costs ~270 s of compile for glue code
  # the library tests already cover; they all run in the full suite): keeps CI within its budget.
  dir=$root/build-asan
  gen=()
  command -v ninja >/dev/null 2>&1 && [[ ! -f "$dir/CMakeCache.txt" ]] && gen=(-G Ninja)
  cmake -S "$root" -B "$dir" "${gen[@]}" -DTADDS_WARNINGS_AS_ERRORS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DTADDS_SANITIZE=address,undefined -DTADDS_WITH_DDS=OFF \
    -DTADDS_BUILD_BENCHMARKS=OFF
  labels='^(core|sim|denoise|filter|pipeline|io|config)$'
  targets=($(grep -h 'tadds_add_test(NAME [a-z_0-9]*' "$root"/tests/{core,sim,denoise,filter,pipeline,io,config}/CMakeLists.txt |
    grep -v 'LABELS [a-z]*-cli' | grep -o 'tadds_add_test(NAME [a-z_0-9]*' | awk '{print $2}'))
  cmake --build "$dir" -j "$jobs" --target "${targets[@]}"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  cd "$dir"
  ctest -j "$jobs" --output-on-failure --timeout 900 --no-tests=error -L "$labels" -E '_NOT_BUILT$'
else
  dir=$root/build
  "$root/scripts/build.sh" "$dir" -DTADDS_BUILD_TESTS=ON
  cd "$dir"
  ctest -j "$jobs" --output-on-failure --timeout 900 --no-tests=error
fi
