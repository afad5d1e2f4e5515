#!/usr/bin/env bash
# The arm's shipped integrator setting against a tight reference (docs/studies/performance_limits.md):
# configs/manipulator_output_feedback.json as shipped, and the same run with ERK order 5
# (ARKODE's default table), rtol 1e-10, atol 1e-12. Prints each metric's relative deviation
# (x - x_ref) / x_ref and the CPU seconds of both whole processes.
#   bash scripts/arm_accuracy.sh [OFC]      (default build/ofc)
set -euo pipefail
cd "$(dirname "$0")/.."
ofc=$(realpath "${1:-build/ofc}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in configs/*; do ln -s "$(realpath "$f")" "$tmp/$(basename "$f")"; done
python3 - configs/manipulator_output_feedback.json "$tmp/reference.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
s = d["simulation"]
s.pop("table", None)
s.update({"integrator": "arkode_erk", "order": 5, "rtol": 1e-10, "atol": 1e-12})
json.dump(d, open(sys.argv[2], "w"))
PY
for run in shipped reference; do
  cfg=$tmp/$run.json
  [ "$run" = shipped ] && cfg=$tmp/manipulator_output_feedback.json
  /usr/bin/time -f "%U %S" -o "$tmp/$run.time" "$ofc" simulate "$cfg" --metrics "$tmp/$run.metrics.json" --csv "$tmp/$run.csv" -q
done
python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
a = json.load(open(f"{d}/shipped.metrics.json")); r = json.load(open(f"{d}/reference.metrics.json"))
def flat(m):
    m = m.get("metrics", m)
    return {k: v for k, v in m.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
a, r = flat(a), flat(r)
for k in ("rms_pos", "rms_att", "chatter", "max_pos", "max_att", "final_pos", "final_att"):
    if k in a and k in r and r[k]:
        print(f"{k}: shipped {a[k]:.6g} reference {r[k]:.6g} deviation {(a[k] - r[k]) / r[k] * 100:+.4f}%")
for run in ("shipped", "reference"):
    u, s = map(float, open(f"{d}/{run}.time").read().split())
    print(f"{run}: {u + s:.2f} CPU s as a whole process")
PY
