#!/usr/bin/env bash
# Reruns every Monte Carlo study whose figures are in docs/results.md, into DIR (default
# results/): 30 runs each, seeds 1-30; each subdirectory holds summary.md, table5.csv,
# series_<variant>.csv and the plots. About 5 minutes on 2 cores.
#   scripts/results-tables.sh [DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-results}
T=${TADDS:-$root/build/src/cli/tadds}
S=$root/examples/scenarios
mc() {
  local name=$1
  shift
  echo "== $name: tadds montecarlo $*"
  "$T" montecarlo --runs 30 --out "$out/$name" "$@" > "$out/$name.log" 2>&1
}
mkdir -p "$out"
# The paper's variants at the paper's rates (velocity 1 Hz, attitude 20 Hz, every sample).
mc default --scenario "$S/c_manoeuvre.yaml" --variants v,vatt,vatt-rw,vatt18,vatt-wavelet
mc rigid --scenario "$S/c_manoeuvre_rigid.yaml" --variants v,vatt,vatt-rw,vatt18,vatt-wavelet
# The accuracy target: the wing models and the velocity-matching rate.
for r in 1 5 10; do
  mc "accuracy_vel$r" --scenario "$S/accuracy_target.yaml" --variants vatt,vatt30 --vel-rate "$r"
done
mc accuracy_vatt24 --scenario "$S/accuracy_target.yaml" --variants vatt24
mc accuracy_vel5_step20ms --scenario "$S/accuracy_target.yaml" --variants vatt30 --vel-rate 5 --propagation-step 0.02
mc default_vatt30 --scenario "$S/c_manoeuvre.yaml" --variants vatt30 --vel-rate 5 --propagation-step 0.02
# A warm start from an earlier flight of the same aircraft, against the cold start (same seeds).
mc default_vatt30_warm --scenario "$S/c_manoeuvre.yaml" --variants vatt30 --vel-rate 5 --propagation-step 0.02 \
  --warm-start
mc default_vatt_warm --scenario "$S/c_manoeuvre.yaml" --variants vatt --warm-start
echo "results in $out"
