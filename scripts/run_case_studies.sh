#!/usr/bin/env bash
# README, command 1: installs what ofc needs, builds it, and runs the paper's case studies
# (Sec. IV.A spacecraft, Sec. IV.B manipulator) and a small campaign into results/: time
# histories (CSV), metrics (JSON), the sensor comparison over seeds 1-8, the stability check,
# a gain sweep with its summary, the tuning presets and front (results/tune/), the region of
# attraction and margins (results/region/), the loop margins (results/loop/), the certificate
# of the sampled loop beside runs at rest (results/certificate/), plots, and
# results/report.html holding all of it.
#
# Each stage is announced with what it writes and ends with its time; the long ones (tuning,
# region and margins) print their progress on the terminal. What a stage prints goes to
# results/logs/<stage>.log (its errors to the terminal as well). A failed stage does not stop the
# others: they are named at the end with their logs, and the exit status is 1.
set -euo pipefail
cd "$(dirname "$0")/.."
t_start=$SECONDS
echo "== packages (scripts/install_deps.sh)"
bash scripts/install_deps.sh
echo "== build ofc (build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=OFF -DOFC_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build -j"$(nproc)" --target ofc
mkdir -p results/comparison results/sweeps results/plots results/logs
ofc=./build/ofc
py=/usr/bin/python3
say() { echo "  $*" >&2; }  # a step inside a stage, on the terminal and in the log

case_studies() {
  local s=0 name
  for name in spacecraft_output_feedback spacecraft_passivity_filter \
              manipulator_output_feedback manipulator_passivity_difference spacecraft_actuated; do
    say "simulate configs/$name.json"
    $ofc simulate "configs/$name.json" --csv "results/$name.csv" --metrics "results/$name.metrics.json" --stats || s=1
  done
  for name in spacecraft_output_feedback manipulator_output_feedback; do
    say "check configs/$name.json"
    # 1 = the conditions fail (the arm): an answer, not an error
    $ofc check "configs/$name.json" --json "results/$name.check.json" > "results/$name.check.txt" || [ $? -eq 1 ] || s=1
  done
  say "plots"
  $py scripts/plot_results.py results/spacecraft_output_feedback.csv results/spacecraft_passivity_filter.csv --out results/plots || s=1
  $py scripts/plot_results.py results/manipulator_output_feedback.csv results/manipulator_passivity_difference.csv --out results/plots || s=1
  return $s
}

# The paper's comparison under three sensor models (quantised + noisy, noise only, exact), seeds 1-8.
comparison() {
  $py scripts/readme_numbers.py comparison --progress --out results/comparison | tee results/comparison/tables.md
}

# A small campaign: the paper spacecraft's k_p x l_v grid, 8 seeds per point.
sweep() {
  $ofc sweep configs/sweep_spacecraft_gains.json --csv results/sweeps/sweep_spacecraft_gains.csv || return 1
  $py scripts/plot_sweep.py results/sweeps/sweep_spacecraft_gains.csv --heatmap controller.Kp controller.Lv \
    --metric chatter --out results/plots/sweep_spacecraft_gains_chatter.png
}

tuning() { bash scripts/tune_study.sh build/ofc; }                    # the presets and the front (about 3 min)
region() { OFC=build/ofc JOBS="$(nproc)" bash scripts/region_study.sh; }  # region and margins (about 4 min)
loop_margins() { bash scripts/loop_margins.sh build/ofc; }          # ofc loop of both case studies, the gain stress
certificate() { bash scripts/certificate_study.sh build/ofc; }       # ofc certify of the presets, runs at rest beside the bounds
report() { $py scripts/report.py results --out results/report.html --ofc build/ofc; }  # prints its path

stages=(
  "case studies|case_studies|results/<name>.csv, .metrics.json, .check.txt, .check.json, results/plots/"
  "sensor comparison|comparison|results/comparison/ (tables.md and the runs)"
  "sweep|sweep|results/sweeps/sweep_spacecraft_gains.csv, .summary.csv, results/plots/"
  "tuning|tuning|results/tune/ (tuned scenarios, evaluations, front, plots)"
  "region and margins|region|results/region/ (region, margins, figures)"
  "loop margins|loop_margins|results/loop/ (ofc loop: margins JSON, Bode/Nyquist CSV; the gain stress)"
  "certificate|certificate|results/certificate/ (ofc certify of the presets, runs at rest, the adversarial trace)"
  "report|report|results/report.html"
)
failed=()
k=0
for entry in "${stages[@]}"; do
  IFS='|' read -r title fn writes <<< "$entry"
  k=$((k + 1))
  log="results/logs/$fn.log"
  echo "== [$k/${#stages[@]}] $title -> $writes (log $log)"
  t0=$SECONDS
  : > "$log"
  # stdout to the log only; stderr (progress, errors) to the terminal and the log.
  if "$fn" >> "$log" 2> >(tee -a "$log" >&2); then
    result=done
  else
    result=FAILED
    failed+=("$title (see $log)")
  fi
  wait $! 2> /dev/null || true  # the tee of the stage's stderr
  echo "   $title: $result in $((SECONDS - t0)) s"
done
echo "== $((SECONDS - t_start)) s in all"
if [ ${#failed[@]} -gt 0 ]; then
  printf 'failed stage: %s\n' "${failed[@]}" >&2
  exit 1
fi
echo "everything in results/, the report: results/report.html"
