#!/usr/bin/env bash
# The tuning numbers of docs/studies/tuning.md: the two presets and the spacecraft's
# error-vs-chatter front, into results/tune/, with their printed reports (*.txt) and plots.
#   bash scripts/tune_study.sh [OFC_BINARY]     (default build/ofc; about 3 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
ofc=${1:-build/ofc}
out=results/tune
mkdir -p "$out"
status=0
run() {  # name, then ofc tune arguments; the report to $out/<name>.txt, the wall time at its end
  local name=$1
  shift
  local t0=$SECONDS
  echo "tune $name" >&2
  "$ofc" tune "$@" -q --progress > "$out/$name.txt" || status=1
  echo "wall time: $((SECONDS - t0)) s" >> "$out/$name.txt"
  cat "$out/$name.txt"
}
run tune_spacecraft configs/tune_spacecraft.json --out "$out/tune_spacecraft_tuned.json" \
  --evaluations "$out/tune_spacecraft.evaluations.csv"
run tune_spacecraft_front configs/tune_spacecraft.json --pareto 7 --out "$out/front/tune_spacecraft_tuned.json" \
  --evaluations "$out/tune_spacecraft_front.evaluations.csv" --front "$out/tune_spacecraft_front.front.csv"
run tune_manipulator configs/tune_manipulator.json --out "$out/tune_manipulator_tuned.json" \
  --evaluations "$out/tune_manipulator.evaluations.csv"
"$ofc" check "$out/tune_spacecraft_tuned.json" > "$out/tune_spacecraft_tuned.check.txt" || status=1
py=/usr/bin/python3
$py scripts/plot_tune.py "$out/tune_spacecraft.evaluations.csv" -o "$out" || status=1
$py scripts/plot_tune.py "$out/tune_spacecraft_front.evaluations.csv" --front "$out/tune_spacecraft_front.front.csv" -o "$out" || status=1
$py scripts/plot_tune.py "$out/tune_manipulator.evaluations.csv" -o "$out" || status=1
exit $status
