#!/usr/bin/env bash
# Discovery time with and without DDS-Security (docs/performance.md, "DDS-Security"): a MINS
# publishes (tadds mins, real time), and a late-joining reader (tadds echo of the navigation topic)
# is started REPS times; the time from the echo process's start to its reader's match ("reader
# matched a writer" in its log) is the time a joining process needs to get data, with security
# including the checks of its files, the authentication handshake and the key exchange. Also: from
# the start to its reader's creation ("echo: listening"), the part that is not discovery. Same
# profiles apart from the security plugins: tadds.participant.loopback_udp and .secure_udp.
# Usage: bench/discovery_time.sh [BUILD_DIR] [REPS]      (loopback only; domain 230)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
reps=${2:-10}
tadds=$build/src/cli/tadds
[[ -x "$tadds" ]] || { echo "discovery_time: no $tadds (build the tadds target first)" >&2; exit 2; }
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
dom="--domain 230 --nav-topic bench/disc/nav --imu-topic bench/disc/imu --alignment-topic bench/disc/alignment"
"$root/scripts/security-init.sh" "$work/pki" --nav-topic bench/disc/nav --imu-topic bench/disc/imu \
  --alignment-topic bench/disc/alignment > /dev/null

ms_of() {  # spdlog time stamp "[2026-12-18 01:47:47.402]" of the first line matching $2 in file $1, in ms since the epoch
  local t
  t=$(grep -m1 -- "$2" "$1" | sed -E 's/^\[([0-9-]+ [0-9:.]+)\].*/\1/') || return 1
  [[ -n "$t" ]] || return 1
  date -d "$t" +%s%3N
}

measure() {  # NAME MINS_ARGS ECHO_ARGS
  local name=$1 mins_args=$2 echo_args=$3 i
  # shellcheck disable=SC2086
  "$tadds" mins --speed 1 $mins_args $dom > "$work/$name-mins.log" 2>&1 &
  pids+=($!)
  sleep 3
  local times=() setup=()
  for ((i = 0; i < reps; i++)); do
    local t0 a b
    t0=$(date +%s%3N)
    # shellcheck disable=SC2086
    "$tadds" echo bench/disc/nav --count 1 --timeout 30 $echo_args $dom > /dev/null 2> "$work/$name-echo.log" || true
    a=$(ms_of "$work/$name-echo.log" "echo: listening") && b=$(ms_of "$work/$name-echo.log" "reader matched a writer") ||
      { echo "discovery_time: $name: no match in round $i:"; tail -5 "$work/$name-echo.log"; continue; }
    times+=($((b - t0)))
    setup+=($((a - t0)))
  done
  kill "${pids[-1]}" 2>/dev/null || true
  wait "${pids[-1]}" 2>/dev/null || true
  stats() {
    sort -n | awk '{ v[NR] = $1; if ($1 > 1000) slow++ }
      END { printf "min %d  median %d  p90 %d  max %d ms, %d of %d over 1 s", v[1], v[int((NR + 1) / 2)],
            v[int(NR * 0.9 + 0.999)], v[NR], slow, NR }'
  }
  printf '%-7s start -> reader matched: %s\n        start -> reader created: %s\n' "$name" \
    "$(printf '%s\n' "${times[@]}" | stats)" "$(printf '%s\n' "${setup[@]}" | stats)"
}

measure plain "--qos-participant tadds.participant.loopback_udp" "--qos-participant tadds.participant.loopback_udp"
sec="--qos-participant tadds.participant.secure_udp --security $work/pki"
measure secure "$sec --identity mins" "$sec --identity monitor"
