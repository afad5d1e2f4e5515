#!/usr/bin/env bash
# The spacecraft's 3 s run against a tight reference (docs/studies/performance_limits.md section 7):
# configs/spacecraft_output_feedback.json with its `simulation` as shipped (or updated by the JSON
# object SIMULATION, e.g. '{"integrator": "arkode_erk"}') and the reference, ERK order 8 at
# rtol 1e-13, atol 1e-15. Prints the largest difference over every ed_*, ee_* entry of the CSVs
# and the relative deviations (x - x_ref) / x_ref of rms_att, final_att and chatter.
#   bash scripts/spacecraft_accuracy.sh [OFC [SIMULATION]]      (default build/ofc)
set -euo pipefail
cd "$(dirname "$0")/.."
ofc=$(realpath "${1:-build/ofc}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$ofc" "$tmp" configs/spacecraft_output_feedback.json "${2:-{\}}" <<'PY'
import csv, json, subprocess, sys
ofc, tmp, config, override = sys.argv[1], sys.argv[2], sys.argv[3], json.loads(sys.argv[4])
base = json.load(open(config))
def run(name, sim):
    c = json.loads(json.dumps(base))
    c["simulation"].update(sim)
    path = f"{tmp}/{name}.json"
    json.dump(c, open(path, "w"))
    subprocess.run([ofc, "simulate", path, "--csv", f"{tmp}/{name}.csv", "--metrics", f"{tmp}/{name}.m.json", "-q"], check=True)
    m = json.load(open(f"{tmp}/{name}.m.json"))
    return list(csv.reader(open(f"{tmp}/{name}.csv"))), m.get("metrics", m)
ref, mref = run("reference", {"integrator": "arkode_erk", "order": 8, "rtol": 1e-13, "atol": 1e-15})
got, mgot = run("run", override)
cols = [i for i, n in enumerate(ref[0]) if n.startswith(("ed_", "ee_"))]
assert got[0] == ref[0] and len(got) == len(ref), "the two CSVs have different columns or rows"
err = max(abs(float(a[i]) - float(b[i])) for a, b in zip(got[1:], ref[1:]) for i in cols)
big = max(abs(float(b[i])) for b in ref[1:] for i in cols)
print(f"largest state error {err:.3g} (largest entry {big:.2g})")
for k in ("rms_att", "final_att", "chatter"):
    print(f"{k}: run {mgot[k]:.10g} reference {mref[k]:.10g} relative {(mgot[k] - mref[k]) / mref[k]:+.3g}")
PY
