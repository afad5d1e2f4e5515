#!/usr/bin/env bash
# README, command 1: installs what ofc needs, builds it, and runs the paper's case studies
# (Sec. IV.A spacecraft, Sec. IV.B manipulator) into results/: time histories (CSV), metrics
# (JSON), the sensor comparison tables and plots.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=OFF -DOFC_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build -j"$(nproc)" --target ofc
mkdir -p results
status=0
for name in spacecraft_output_feedback spacecraft_passivity_filter \
            manipulator_output_feedback manipulator_passivity_difference; do
  ./build/ofc simulate "configs/$name.json" --csv "results/$name.csv" --metrics "results/$name.metrics.json" --stats || status=1
done
# The paper's comparison under three sensor models: quantised + noisy, noise only, exact.
/usr/bin/python3 scripts/compare_sensors.py --ofc build/ofc --out results/comparison || status=1
/usr/bin/python3 scripts/plot_results.py results/spacecraft_output_feedback.csv results/spacecraft_passivity_filter.csv --out results/plots || status=1
/usr/bin/python3 scripts/plot_results.py results/manipulator_output_feedback.csv results/manipulator_passivity_difference.csv --out results/plots || status=1
exit $status
