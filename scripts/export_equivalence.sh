#!/usr/bin/env bash
# The equivalence evidence of docs/reference/export.md for the case studies of configs/ (free bodies,
# the Comau proxy arm and the UR5e in operational space, the Panda in joint space):
# (1) software in the loop: the double export replays `ofc simulate --trace` (largest command
#     differences), also the float export (its differences);
# (2) closed loop: `ofc simulate --controller-lib` with the double and the float export compiled
#     into a shared object, each metric's relative difference from ofc's own run.
# Usage: scripts/export_equivalence.sh OFC_BINARY [WORK_DIR]
set -euo pipefail
ofc=$1
src=$(cd "$(dirname "$0")/.." && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work"
cc=${CC:-cc}
strict="-std=c99 -pedantic -Wall -Wextra -Werror -Wconversion -O2"
for name in spacecraft_output_feedback spacecraft_passivity_filter formation_two_spacecraft formation_two_spacecraft_passivity_filter manipulator_output_feedback manipulator_passivity_difference ur5e_operational_output_feedback panda_joint_output_feedback panda_joint_passivity_difference; do
  sc=$src/configs/$name.json
  w=$work/$name
  mkdir -p "$w"
  "$ofc" simulate "$sc" -q --csv "$w/own.csv" --metrics "$w/own.json" --trace "$w/trace.csv"
  for precision in double float; do
    "$ofc" export "$sc" --out "$w/$precision" --precision "$precision" -q
    $cc $strict -I "$w/$precision" "$src/tests/export/replay.c" "$w/$precision/ofc_controller.c" -lm -o "$w/$precision/replay"
    $cc $strict -fPIC -shared "$w/$precision/ofc_controller.c" -lm -o "$w/$precision/libctl.so"
    echo "$name $precision replay: $("$w/$precision/replay" "$w/trace.csv" 1 1)"
    "$ofc" simulate "$sc" -q --csv "$w/$precision.csv" --metrics "$w/$precision.json" --controller-lib "$w/$precision/libctl.so"
  done
  python3 - "$w" "$name" <<'PY'
import json, sys
w, name = sys.argv[1], sys.argv[2]
own = json.load(open(w + "/own.json"))
runs = {p: json.load(open(w + "/" + p + ".json")) for p in ("double", "float")}
for p, r in runs.items():
    diffs = ", ".join("%s %.1e" % (k, abs(r[k] - v) / abs(v)) for k, v in sorted(own.items()) if isinstance(v, float))
    print("%s %s closed loop: status %s; relative metric differences: %s" % (name, p, r["status"], diffs))
PY
done
