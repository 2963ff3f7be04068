#!/bin/bash
# Runs the latency matrix (flat-out ping-pong, then 1 kHz) and appends to results.csv.
# Usage: ./run_all.sh [SAMPLES=20000] [ROUNDS=2]
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${ZC_BENCH:-$here/../../build-zc/zc_bench}   # cmake -S bench/zero_copy -B build-zc
out=${ZC_OUT:-/tmp/tadds-zc}; mkdir -p "$out"; cp "$here"/zc_qos*.xml "$out"/; cd "$out"   # results, logs
N=${1:-20000}; R=${2:-2}
[ -f results.csv ] || echo "where,qos,loan,rate_hz,n,lost,p50,p90,p99,max,loan_ok,taken_loaned,reader_map" > results.csv
inproc() { timeout 200 $B --mode inproc "$@" --csv results.csv | grep RESULT; }
interproc() {  # args: label qos loan rate
  timeout 200 $B --mode pong --qos $2 --loan $3 --tag ip > pong.log 2>&1 & local pp=$!
  sleep 0.3
  timeout 200 $B --mode ping --label $1 --qos $2 --loan $3 --rate-hz $4 --samples $N --csv results.csv --tag ip | grep RESULT
  wait $pp; grep -q "PONG" pong.log || cat pong.log
}
for r in $(seq 1 $R); do
  echo "== round $r flat, $(date +%T)"
  # data sharing + loans; SHM copies; and the two halves (loans without DS, DS without loans)
  for c in "zc+loan tadds.imu.zero_copy 1" "shm+copy tadds.imu.copy 0" "shm+loan tadds.imu.copy 1" "ds+copy tadds.imu.zero_copy 0" "zc+loan.rel tadds.imu.zero_copy.reliable 1"; do
    set -- $c; interproc inter:$1 $2 $3 0
  done
  for c in "zc+loan tadds.imu.zero_copy 1" "shm+copy tadds.imu.copy 0" "shm+loan tadds.imu.copy 1"; do
    set -- $c; inproc --label intra:$1 --qos $2 --loan $3 --samples $N --tag in
  done
  inproc --label intra-off:zc+loan --xml zc_qos_nointra.xml --qos tadds.imu.zero_copy --loan 1 --samples $N --tag in
  inproc --label intra-off:shm+copy --xml zc_qos_nointra.xml --qos tadds.imu.copy --loan 0 --samples $N --tag in
done
echo "== 1 kHz, $(date +%T)"
for c in "zc+loan tadds.imu.zero_copy 1" "shm+copy tadds.imu.copy 0"; do
  set -- $c; interproc inter1k:$1 $2 $3 1000
done
echo "== done $(date +%T)"
