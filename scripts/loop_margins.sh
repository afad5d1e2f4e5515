#!/usr/bin/env bash
# The loop margins of both case studies (docs/studies/loop_margins.md): `ofc loop` on the
# spacecraft and the arm (output feedback, the passivity spacecraft, both difference-velocity
# baselines), and the simulation's
# side: `ofc margins` with the gain and delay stresses on the spacecraft.
# Writes results/loop/<name>_loop.{txt,json,csv} (the report draws them) and results/loop/<name>_margins.{csv,json}.
# Usage: bash scripts/loop_margins.sh [OFC]   (default build/ofc; about 2 CPU minutes, machine-dependent)
set -euo pipefail
ofc="${1:-build/ofc}"
out=results/loop
mkdir -p "$out"
for name in spacecraft_output_feedback spacecraft_passivity_filter spacecraft_actuated manipulator_output_feedback \
  manipulator_passivity_difference panda_joint_passivity_difference; do
  "$ofc" loop "configs/$name.json" --json "$out/${name}_loop.json" --csv "$out/${name}_loop.csv" > "$out/${name}_loop.txt"
  echo "== $name"
  cat "$out/${name}_loop.txt"
done
# Simulation: the gain on every channel up to 8x, and the delay up to 8 T, on the spacecraft.
"$ofc" margins configs/spacecraft_output_feedback.json --stress gain --stress delay --max-factor 8 --resolution 0.01 \
  --csv "$out/spacecraft_output_feedback_margins.csv" --json "$out/spacecraft_output_feedback_margins.json" \
  --jobs "${JOBS:-2}"
