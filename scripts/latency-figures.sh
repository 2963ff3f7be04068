#!/usr/bin/env bash
# Reruns the "DDS latency" figures of docs/performance.md into DIR (default latency-figures/):
#   A-fixed  the tadds topics with their own profiles, UDPv4 / SHM / intra-process, 200 Hz
#   A-flat   the same matrix flat out
#   B-qos    the QoS matrix on ImuSample (and LatencyPing 88 B) over UDPv4 and SHM, flat out
#   C-imu-fixed, C-imu-flat  ImuSample with tadds.imu and with tadds.imu.low_latency (no deadline)
#   D-target-flat, D-target-fixed  the issue's target: the tadds topics with their default
#            profiles, 20 rounds flat out and 40 rounds at 200 Hz, cases shuffled each round
# Each run measures its own baselines; compare only within a run. A: 3, B: 4, C: 4, D: 21 minutes
# on 2 cores. RUNS selects (default "A B C D"), e.g. RUNS=D scripts/latency-figures.sh DIR.
#   scripts/latency-figures.sh [DIR] [extra `tadds latency run` options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
tadds=${TADDS:-$root/build/src/cli/tadds}
dir=${1:-latency-figures}
shift || true
runs=" ${RUNS:-A B C D} "
mkdir -p "$dir"
if [[ $runs == *" A "* ]]; then
"$tadds" latency run --transports udp,shm,intraprocess --types imu,nav,alignment --qos auto \
  --mode fixed --rate-hz 200 --samples 2000 --rounds 4 --warmup 50 --out-dir "$dir/A-fixed" --quiet "$@" \
  | tee "$dir/A-fixed.txt"
"$tadds" latency run --transports udp,shm,intraprocess --types imu,nav,alignment --qos auto \
  --mode flat --samples 20000 --rounds 4 --warmup 200 --out-dir "$dir/A-flat" --quiet "$@" \
  | tee "$dir/A-flat.txt"
fi
if [[ $runs == *" B "* ]]; then
"$tadds" latency run --transports udp,shm --types imu,ping:88 \
  --qos auto,tadds.latency.best_effort,tadds.latency.best_effort.deadline,tadds.latency.reliable,tadds.latency.reliable.depth_100,tadds.latency.reliable.keep_all,tadds.latency.reliable.transient_local,tadds.latency.reliable.async,tadds.latency.datasharing \
  --mode flat --samples 20000 --rounds 4 --warmup 200 --out-dir "$dir/B-qos" --quiet "$@" \
  | tee "$dir/B-qos.txt"
fi
if [[ $runs == *" C "* ]]; then
"$tadds" latency run --transports udp,shm,intraprocess --types imu --qos tadds.imu,tadds.imu.low_latency \
  --mode fixed --rate-hz 200 --samples 2000 --rounds 4 --warmup 50 --out-dir "$dir/C-imu-fixed" --quiet "$@" \
  | tee "$dir/C-imu-fixed.txt"
"$tadds" latency run --transports udp,shm,intraprocess --types imu --qos tadds.imu,tadds.imu.low_latency \
  --mode flat --samples 40000 --rounds 8 --warmup 200 --out-dir "$dir/C-imu-flat" --quiet "$@" \
  | tee "$dir/C-imu-flat.txt"
fi
if [[ $runs == *" D "* ]]; then
"$tadds" latency run --transports udp,shm,intraprocess --types imu,nav,alignment --qos auto \
  --mode flat --samples 40000 --rounds 20 --out-dir "$dir/D-target-flat" --quiet "$@" \
  | tee "$dir/D-target-flat.txt"
"$tadds" latency run --transports udp,shm --types imu,nav,alignment --qos auto \
  --mode fixed --rate-hz 200 --samples 12000 --rounds 40 --out-dir "$dir/D-target-fixed" --quiet "$@" \
  | tee "$dir/D-target-fixed.txt"
fi
