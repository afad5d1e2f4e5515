#!/usr/bin/env bash
# README.md, command 1: installs what ofc needs, builds it, and runs the paper's case studies
# (Sec. IV.A spacecraft, Sec. IV.B manipulator) and a small campaign into results/: time
# histories (CSV), metrics (JSON), the sensor comparison over seeds 1-8, the stability check,
# a gain sweep with its summary, the tuning presets and front (results/tune/), the region of
# attraction and margins (results/region/), plots, and
# results/report.html holding all of it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=OFF -DOFC_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build -j"$(nproc)" --target ofc
mkdir -p results/comparison results/sweeps results/plots
status=0
for name in spacecraft_output_feedback spacecraft_passivity_filter \
            manipulator_output_feedback manipulator_passivity_difference; do
  ./build/ofc simulate "configs/$name.json" --csv "results/$name.csv" --metrics "results/$name.metrics.json" --stats || status=1
done
for name in spacecraft_output_feedback manipulator_output_feedback; do
  ./build/ofc check "configs/$name.json" --json "results/$name.check.json" > "results/$name.check.txt" || true  # 1 = conditions fail (the arm): an answer, not an error
done
# The paper's comparison under three sensor models (quantised + noisy, noise only, exact), seeds 1-8.
/usr/bin/python3 scripts/readme_numbers.py comparison --out results/comparison | tee results/comparison/tables.md || status=1
# A small campaign: the paper spacecraft's k_p x l_v grid, 8 seeds per point.
./build/ofc sweep configs/sweep_spacecraft_gains.json --csv results/sweeps/sweep_spacecraft_gains.csv || status=1
if [ -f scripts/plot_sweep.py ]; then
  /usr/bin/python3 scripts/plot_sweep.py results/sweeps/sweep_spacecraft_gains.csv --heatmap controller.Kp controller.Lv \
    --metric chatter --out results/plots/sweep_spacecraft_gains_chatter.png || status=1
fi
/usr/bin/python3 scripts/plot_results.py results/spacecraft_output_feedback.csv results/spacecraft_passivity_filter.csv --out results/plots || status=1
/usr/bin/python3 scripts/plot_results.py results/manipulator_output_feedback.csv results/manipulator_passivity_difference.csv --out results/plots || status=1
# The tuning presets and the spacecraft's error-vs-chatter front (about 3 min).
bash scripts/tune_study.sh build/ofc > results/tune_study.txt || status=1
# Theorem 1's region against the empirical one, and the robustness margins (about 4 min).
OFC=build/ofc JOBS="$(nproc)" bash scripts/region_study.sh > results/region_study.txt || status=1
# Everything above in one self-contained HTML file (docs/report.md); prints its path.
/usr/bin/python3 scripts/report.py results --out results/report.html --ofc build/ofc || status=1
exit $status
