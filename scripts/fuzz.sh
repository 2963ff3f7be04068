#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, docs/fuzzing.md) in a clang build tree of their own
# and runs each for a bounded time on a scratch copy of its seed corpus (the repository's corpus
# is never written). Exits non-zero on any crash, leak, sanitizer report, timeout or out-of-memory,
# printing the reproducer and the command that reruns it.
#   scripts/fuzz.sh [--seconds N] [--build-dir DIR] [--keep] [TARGET...]
#     --seconds N     fuzzing time per target (default 60)
#     --build-dir DIR the clang build tree (default build-fuzz/)
#     --keep          keep the scratch directory (grown corpora, logs) when all pass
#     TARGET          csv_imu csv_nav csv_state csv_simu_truth yaml_installation yaml_calibration
#                     yaml_scenario qos cdr_imu cdr_nav cdr_state (default: all)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
all=(csv_imu csv_nav csv_state csv_simu_truth yaml_installation yaml_calibration yaml_scenario qos cdr_imu cdr_nav
  cdr_state)
seconds=60
build=$root/build-fuzz
keep=0
targets=()
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case $1 in
    --seconds) seconds=${2:?--seconds needs a number}; shift 2 ;;
    --build-dir) build=${2:?--build-dir needs a directory}; shift 2 ;;
    --keep) keep=1; shift ;;
    -h | --help) usage; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ $seconds =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --seconds must be a positive integer, not '$seconds'" >&2; exit 2; }
[[ ${#targets[@]} -eq 0 ]] && targets=("${all[@]}")
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (targets: ${all[*]})" >&2; exit 2; }
done

"$root/scripts/install-deps.sh"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (scripts/install-deps.sh installs clang)" >&2; exit 1; }

# Only the fuzz targets and the libraries they link are built (no CLI, no tests).
start=$(date +%s)
gen=()
command -v ninja >/dev/null 2>&1 && [[ ! -f "$build/CMakeCache.txt" ]] && gen=(-G Ninja)
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build" "${gen[@]}" "${launcher[@]}" -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DTADDS_BUILD_FUZZERS=ON \
  -DTADDS_BUILD_TESTS=OFF -DTADDS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"
built=$(date +%s)
echo "fuzz.sh: configured and built in $((built - start)) s"

# Readable stacks in the reports.
if ! command -v llvm-symbolizer >/dev/null 2>&1 && [[ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}

scratch=$(mktemp -d "${TMPDIR:-/tmp}/tadds-fuzz.XXXXXX")
# Interrupted: the running target goes with the process group's signal; the scratch copy goes too.
trap 'echo "fuzz.sh: interrupted; scratch directory $scratch removed" >&2; rm -rf "$scratch"; exit 130' INT TERM
failed=()
passed=0
printf '%-18s %6s %10s %8s %7s %7s %10s  %s\n' target s execs exec/s cov ft rss_mb result >"$scratch/summary"
for t in "${targets[@]}"; do
  dir=$scratch/$t
  mkdir -p "$dir/corpus" "$dir/artifacts" "$dir/tmp"
  [[ -d $root/tests/fuzz/corpus/$t ]] && cp -r "$root/tests/fuzz/corpus/$t/." "$dir/corpus/"
  exe=$build/tests/fuzz/fuzz_$t
  echo "fuzz.sh: $t for $seconds s"
  rc=0
  # The target runs in its scratch directory with its temporary files there; the outer timeout
  # only guards against a fuzzer that does not stop by itself.
  (cd "$dir" && TMPDIR=$dir/tmp timeout -k 10 $((seconds + 120)) "$exe" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "$dir/corpus" >"$dir/log" 2>&1) ||
    rc=$?
  field() { grep -m1 "^stat::$1:" "$dir/log" | awk '{print $2}'; }
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$dir/log" | tail -n1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$done_line")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$done_line")
  artifacts=$(find "$dir/artifacts" -type f | sort)
  if [[ $rc -eq 0 && -z $artifacts && -n $done_line ]]; then
    result=ok
    passed=$((passed + 1))
  else
    result="FAILED (exit $rc)"
    failed+=("$t")
    echo "fuzz.sh: $t FAILED (exit $rc); the end of its log ($dir/log):"
    grep -v -E '^#[0-9]+[[:space:]]+(NEW|REDUCE|pulse|INITED|RELOAD)' "$dir/log" | tail -n 60
    if [[ -n $artifacts ]]; then
      while read -r a; do
        echo "fuzz.sh: reproducer: $a"
        echo "fuzz.sh:   rerun:  $exe $a"
        echo "fuzz.sh:   keep:   cp $a $root/tests/fuzz/regressions/$t/"
      done <<<"$artifacts"
    fi
  fi
  printf '%-18s %6s %10s %8s %7s %7s %10s  %s\n' "$t" "$seconds" "$(field number_of_executed_units)" \
    "$(field average_exec_per_sec)" "${cov:--}" "${ft:--}" "$(field peak_rss_mb)" "$result" >>"$scratch/summary"
done

echo
cat "$scratch/summary"
echo "fuzz.sh: ran in $(($(date +%s) - built)) s; total $(($(date +%s) - start)) s"
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz.sh: failed: ${failed[*]} (scratch directory kept: $scratch)"
  echo "fuzz: $passed passed, ${#failed[@]} failed"
  exit 1
fi
if [[ $keep -eq 1 ]]; then
  echo "fuzz.sh: scratch directory kept: $scratch"
else
  rm -rf "$scratch"
fi
echo "fuzz: $passed passed, 0 failed"
