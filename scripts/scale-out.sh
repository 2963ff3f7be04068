#!/usr/bin/env bash
# Scale-out on the lab (scripts/lab.sh): one aircraft with N SIMU stations (default 64, 100 Hz)
# published by 4 SIMU hosts (N/4 stations each), aligned by 2 aligner hosts (half the stations
# each, `tadds align --sensor-id FIRST-LAST`), the MINS on its own host. Runs the flight twice: with
# the content-filtered IMU topic (each aligner host receives only its stations' data) and without
# (--no-sensor-filter: every host receives every station's data and drops the others). Reports,
# per aligner host and run: bytes and packets received (the namespace interface's counters), the
# aligner's CPU time (user + system, /proc), the sensors aligned (a state file each) and the
# samples taken. Needs root (network namespaces). docs/lab.md quotes its table.
#
#   sudo scripts/scale-out.sh [--stations N] [--speed S] [--seed N] [--out DIR] [--only filter|nofilter]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
TADDS=${TADDS:-$root/build/src/cli/tadds}
LAB=$root/scripts/lab.sh
stations=64
speed=1
seed=5
out=$root/build/scale-out
only=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --stations) stations=$2; shift 2 ;;
    --speed) speed=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    -h | --help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "scale-out: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ $stations =~ ^[0-9]+$ && $stations -ge 8 && $((stations % 4)) -eq 0 ]] ||
  { echo "scale-out: --stations must be a multiple of 4, at least 8" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || { echo "scale-out: needs root (network namespaces)" >&2; exit 1; }
[[ -x $TADDS ]] || { echo "scale-out: no tadds at $TADDS (build first)" >&2; exit 1; }
mkdir -p "$out"
out=$(cd "$out" && pwd)

# The aircraft: N pylon stations along the wing (lever arms from the drawing), 100 Hz tactical
# SIMUs, the V&ATT filter; the scenario draws each station's errors from the tolerances.
python3 - "$stations" "$out" <<'EOF'
import sys
n, out = int(sys.argv[1]), sys.argv[2]
lines = ["# scripts/scale-out.sh: %d pylon stations" % n, "name: scale_out", "mins:", "  source_id: 1",
         "  rate_hz: 100", "  attitude_sigma_arcmin: 0.3", "  attitude_noise_arcmin: 0.05",
         "  velocity_noise_mps: 0.01", "filter:", "  model: vatt", "  vel_rate_hz: 5", "  att_rate_hz: 20",
         "  propagation_step_s: 0.02", "stations:"]
for i in range(n):
    side = -1 if i % 2 == 0 else 1
    y = side * (2.0 + 0.25 * (i // 2))
    lines += ["  - sensor_id: %d" % (i + 1), "    name: pylon_%d" % (i + 1), "    rate_hz: 100",
              "    lever_arm_m: [-2.0, %.2f, 0.8]" % y, "    lever_arm_sigma_m: 0.02",
              "    mounting_rpy_deg: [0, 0, 0]", "    mounting_sigma_deg: 1.0",
              "    grade: {accel_bias_ug: 500, accel_noise_ug_rthz: 80, gyro_bias_dph: 3.0, gyro_noise_dph_rthz: 3.0}",
              "    structure:", "      model: flexible", "      angular_flexure_sigma_arcmin: 2",
              "      angular_flexure_tau_s: 0.5", "      linear_flexure_sigma_m: 0.003", "      linear_flexure_tau_s: 1.0"]
open(out + "/aircraft.yaml", "w").write("\n".join(lines) + "\n")
open(out + "/scenario.yaml", "w").write("name: scale_out\ninstallation: aircraft.yaml\n")
EOF

lab=so$$
lab=${lab:0:8}
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  "$LAB" down "$lab" >/dev/null 2>&1 || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The installation the aligners get (no truth): what `simulate` writes beside the flight.
"$TADDS" simulate --scenario "$out/scenario.yaml" --seed "$seed" --out "$out/sim" >"$out/simulate.log" 2>&1 ||
  { echo "scale-out: simulate failed ($out/simulate.log)" >&2; exit 1; }

cpu_s() {  # user + system CPU seconds of a running process, from /proc
  awk -v hz="$(getconf CLK_TCK)" '{print ($14 + $15) / hz}' "/proc/$1/stat"
}

run_case() {
  local mode=$1 dir=$out/$1
  rm -rf "$dir"
  mkdir -p "$dir"
  pids=()
  "$LAB" up "$lab" mins simu1 simu2 simu3 simu4 align1 align2 >/dev/null
  local common=(--domain 9 --qos-participant tadds.participant.udp --imu-topic so/imu --nav-topic so/nav
    --alignment-topic so/alignment)
  local half=$((stations / 2)) quarter=$((stations / 4))
  local filter=()
  [[ $mode == nofilter ]] && filter=(--no-sensor-filter)
  local a
  for a in 1 2; do
    local first=$(((a - 1) * half + 1)) last=$((a * half))
    "$LAB" exec "$lab" "align$a" "$TADDS" align --installation "$out/sim/installation.yaml" --out-dir "$dir/align$a" \
      --sensor-id "$first-$last" "${filter[@]}" --exit-when-done --no-resume --calibration "" --mins-wait 1 \
      "${common[@]}" >"$dir/align$a.log" 2>&1 &
    pids+=($!)
  done
  local start_at
  start_at=$(awk -v t="$(date +%s.%N)" 'BEGIN{printf "%.6f", t + 20}')
  local pub=(--scenario "$out/scenario.yaml" --seed "$seed" --speed "$speed" --start-at "$start_at" --wait-readers 2
    --wait-timeout 60)
  "$LAB" exec "$lab" mins "$TADDS" mins "${pub[@]}" "${common[@]}" >"$dir/mins.log" 2>&1 &
  pids+=($!)
  local s
  for s in 1 2 3 4; do
    local ids=() i
    for ((i = (s - 1) * quarter + 1; i <= s * quarter; i++)); do ids+=(--sensor-id "$i"); done
    "$LAB" exec "$lab" "simu$s" "$TADDS" simu "${pub[@]}" "${ids[@]}" "${common[@]}" >"$dir/simu$s.log" 2>&1 &
    pids+=($!)
  done
  # The aligner processes: the children of the two `lab.sh exec` (ip netns exec becomes tadds).
  local deadline=$((SECONDS + 400)) rc=0 cpu1=0 cpu2=0 t1="" t2=""
  while :; do
    [[ -n $t1 ]] || t1=$(pgrep -P "${pids[0]}" | head -1 || true)
    [[ -n $t2 ]] || t2=$(pgrep -P "${pids[1]}" | head -1 || true)
    [[ -z $t1 ]] || cpu1=$(cpu_s "$t1" 2>/dev/null || echo "$cpu1")
    [[ -z $t2 ]] || cpu2=$(cpu_s "$t2" 2>/dev/null || echo "$cpu2")
    if ! kill -0 "${pids[0]}" 2>/dev/null && ! kill -0 "${pids[1]}" 2>/dev/null; then break; fi
    if [[ $SECONDS -ge $deadline ]]; then
      echo "scale-out: $mode: the aligners did not finish within 400 s" >&2
      rc=1
      break
    fi
    sleep 0.5
  done
  wait "${pids[0]}" || rc=1
  wait "${pids[1]}" || rc=1
  for h in mins simu1 simu2 simu3 simu4 align1 align2; do "$LAB" counters "$lab" "$h"; done >"$dir/counters.txt"
  "$LAB" down "$lab" >/dev/null
  for a in 1 2; do
    local aligned taken
    aligned=$(find "$dir/align$a" -name 'align_*.csv' 2>/dev/null | wc -l)
    taken=$(grep -o '[0-9]* IMU and [0-9]* MINS samples taken' "$dir/align$a.log" | head -1)
    local bytes pkts cpu
    bytes=$(awk -v h="align$a" '$1 == h {print $3}' "$dir/counters.txt")
    pkts=$(awk -v h="align$a" '$1 == h {print $5}' "$dir/counters.txt")
    cpu=$([[ $a == 1 ]] && echo "$cpu1" || echo "$cpu2")
    # The final mounting error of each sensor against the simulator's truth (tadds evaluate at 95 s).
    local id first=$(((a - 1) * half + 1)) within=0 worst=0 worst_err=0
    for ((id = first; id < first + half; id++)); do
      local line
      line=$("$TADDS" evaluate --states "$dir/align$a/align_$id.csv" --truth "$out/sim/simu_${id}_truth.csv" --at 95 \
        --sensor-id "$id" --format csv 2>/dev/null | awk -F, '$1 == "zeta"') || continue
      read -r q e < <(awk -F, '{q = 0; e = 0; for (i = 0; i < 3; i++) { m = $(5 + i); m = m < 0 ? -m : m;
        r = m / $(11 + i); if (r > q) q = r; if (m > e) e = m } print q, e}' <<<"$line")
      awk -v q="$q" 'BEGIN{exit !(q < 3)}' && within=$((within + 1))
      worst=$(awk -v a="$worst" -v b="$q" 'BEGIN{print (b > a) ? b : a}')
      worst_err=$(awk -v a="$worst_err" -v b="$e" 'BEGIN{print (b > a) ? b : a}')
    done
    printf '%-9s align%s  rx %8.1f MB %9d packets  cpu %6.1f s  sensors aligned %3d of %d, final zeta within 3 sigma %3d (worst %.2f sigma, %.2f arcmin)  (%s)\n' \
      "$mode" "$a" "$(awk -v b="$bytes" 'BEGIN{print b / 1e6}')" "$pkts" "$cpu" "$aligned" "$half" "$within" "$worst" \
      "$worst_err" "$taken" | tee -a "$out/summary.txt"
  done
  return $rc
}

: >"$out/summary.txt"
echo "scale-out: $stations stations at 100 Hz on 4 SIMU hosts, 2 aligner hosts, speed $speed, seed $seed" |
  tee -a "$out/summary.txt"
rc=0
for mode in filter nofilter; do
  [[ -z $only || $only == "$mode" ]] || continue
  run_case "$mode" || rc=1
done
echo "scale-out: outputs in $out (summary.txt)"
exit $rc
