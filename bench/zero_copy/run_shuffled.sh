#!/bin/bash
# Inter-process matrix, ROUNDS rounds in shuffled order (runs move +-20%: compare within a run).
# Usage: ./run_shuffled.sh [SAMPLES=20000] [ROUNDS=5] [RATE_HZ=0]  -> appends to results_shuffled.csv
set -u
here=$(cd "$(dirname "$0")" && pwd)
B=${ZC_BENCH:-$here/../../build-zc/zc_bench}   # cmake -S bench/zero_copy -B build-zc
out=${ZC_OUT:-/tmp/tadds-zc}; mkdir -p "$out"; cp "$here"/zc_qos*.xml "$out"/; cd "$out"   # results, logs
N=${1:-20000}; R=${2:-5}; RATE=${3:-0}; OUT=results_shuffled.csv
[ -f $OUT ] || echo "where,qos,loan,rate_hz,n,lost,p50,p90,p99,max,loan_ok,taken_loaned,reader_map" > $OUT
for r in $(seq 1 $R); do
  echo "== round $r $(date +%T)"
  printf '%s\n' "zc+loan tadds.imu.zero_copy 1" "shm+copy tadds.imu.copy 0" "shm+loan tadds.imu.copy 1" "ds+copy tadds.imu.zero_copy 0" | shuf |
  while read -r label qos loan; do
    timeout 200 $B --mode pong --qos $qos --loan $loan --tag sh > pong.log 2>&1 & pp=$!
    sleep 0.3
    timeout 200 $B --mode ping --label inter:$label --qos $qos --loan $loan --rate-hz $RATE --samples $N --csv $OUT --tag sh | grep -E "RESULT|invalid=[1-9]"
    wait $pp; grep -q PONG pong.log || cat pong.log
  done
done
