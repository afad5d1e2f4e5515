#!/usr/bin/env bash
# docs/studies/region_margins.md: `ofc region` and `ofc margins` on the paper's
# spacecraft and arm into results/region/, their figures, and the numbers that page quotes
# (scripts/region_numbers.py). Direction counts and resolutions are chosen so that the arm's
# ~2 s runs finish in minutes; they are written here and in the JSON files.
#   OFC=build/ofc JOBS=2 bash scripts/region_study.sh
set -euo pipefail
cd "$(dirname "$0")/.."
OFC=${OFC:-build/ofc}
JOBS=${JOBS:-2}
OUT=results/region
mkdir -p "$OUT"
sc=configs/spacecraft_output_feedback.json
arm=configs/manipulator_output_feedback.json
# Spacecraft (ms per run): 64 directions, 32 in the slice, 5% resolution, scales up to 1000 (the
# velocity-only slice directions go far beyond 10), 3 s runs as configured.
echo "region $sc" >&2
"$OFC" region "$sc" --directions 64 --slice-directions 32 --resolution 0.05 --max-scale 1000 --jobs "$JOBS" -q --progress \
  --csv "$OUT/spacecraft_output_feedback_region.csv" --json "$OUT/spacecraft_output_feedback_region.json" \
  --slice-csv "$OUT/spacecraft_output_feedback_region_slice.csv"
echo "margins $sc" >&2
"$OFC" margins "$sc" --seeds 3 --resolution 0.05 --jobs "$JOBS" --progress \
  --csv "$OUT/spacecraft_output_feedback_margins.csv" --json "$OUT/spacecraft_output_feedback_margins.json"
# Arm (~2 s per 22 s run): 8 directions, 8 in the slice, 10% resolution; margins over 2 seeds.
echo "region $arm" >&2
"$OFC" region "$arm" --directions 8 --slice-directions 8 --resolution 0.1 --jobs "$JOBS" -q --progress \
  --csv "$OUT/manipulator_output_feedback_region.csv" --json "$OUT/manipulator_output_feedback_region.json" \
  --slice-csv "$OUT/manipulator_output_feedback_region_slice.csv"
echo "margins $arm" >&2
"$OFC" margins "$arm" --seeds 2 --resolution 0.1 --jobs "$JOBS" --progress \
  --csv "$OUT/manipulator_output_feedback_margins.csv" --json "$OUT/manipulator_output_feedback_margins.json"
/usr/bin/python3 scripts/plot_region.py "$OUT"
/usr/bin/python3 scripts/plot_margins.py "$OUT"
/usr/bin/python3 scripts/region_numbers.py "$OUT"
