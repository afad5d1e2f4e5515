#!/bin/bash
# The numbers of docs/studies/certificate.md: `ofc certify` on every preset (l1 and ellipsoid
# bounds, spectral radius, region radius beside Omega_rho, CPU time), and the adversarial trace
# of the spacecraft fed back through `simulate --measurement-error` with an exact sensor.
# The spacecraft's and the arm's certificates beside a simulated run at rest with the real sensor
# (<name>_certify_rest.csv: scripts/plot_certify.py and the report draw the bounds beside it).
# Usage: scripts/certificate_study.sh [OFC_BINARY] (default build/ofc); writes into results/certificate/.
set -euo pipefail
OFC=${1:-build/ofc}
OUT=results/certificate
mkdir -p "$OUT"
printf '%-44s %10s %12s %12s %10s %10s %8s\n' scenario radius worst_l1 worst_ell region omega cpu_s
for c in spacecraft_output_feedback spacecraft_passivity_filter spacecraft_actuated formation_two_spacecraft \
         formation_two_spacecraft_passivity_filter manipulator_output_feedback manipulator_passivity_difference \
         panda_joint_output_feedback panda_joint_passivity_difference; do
  /usr/bin/time -f '%U' -o "$OUT/$c.cpu" "$OFC" certify "configs/$c.json" --json "$OUT/${c}_certify.json" > "$OUT/$c.txt" 2>/dev/null
  cpu=$(tail -1 "$OUT/$c.cpu")
  python3 - "$OUT/${c}_certify.json" "$c" "$cpu" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
l1 = j["ultimate_bound"]["l1"]; el = j["ultimate_bound"]["ellipsoid"]
flat = lambda b: [x for k in ("pos", "est") for x in b.get(k, [])] + [x for body in b.get("att", []) for x in body]
ratio = max(e / l for e, l in zip(flat(el), flat(l1)))
r = j.get("region", {})
print("%-44s %10.7f %12.4g %12.4g %10s %10s %8s  (ellipsoid/l1 <= %.2f)" % (sys.argv[2], j["spectral_radius"], max(flat(l1)), max(flat(el)),
      ("%.4g" % r["radius"]) if "radius" in r else "none", ("%.4g" % r["omega_rho_radius"]) if r.get("omega_rho_radius") else "-", sys.argv[3], ratio))
PY
done
# Runs at rest with the real sensor, the bounds beside them.
for c in spacecraft_output_feedback manipulator_output_feedback; do
  "$OFC" simulate "configs/$c.json" -q --csv "$OUT/${c}_certify_rest.csv"
  python3 scripts/plot_certify.py "$OUT/${c}_certify.json" --out "$OUT"
done
# The adversarial trace through the full loop with an exact sensor.
"$OFC" certify configs/spacecraft_output_feedback.json --linear-only --adversarial "$OUT/adversarial.csv" --json "$OUT/sc_linear.json" > /dev/null
python3 - <<'PY'
import json
s = json.load(open("configs/spacecraft_output_feedback.json"))
del s["sensor"]; s["name"] = "spacecraft_exact_sensor"
json.dump(s, open("results/certificate/exact.json", "w"))
PY
"$OFC" simulate "$OUT/exact.json" -q --csv "$OUT/adversarial_run.csv" --measurement-error "$OUT/adversarial.csv"
python3 - <<'PY'
import csv, json
j = json.load(open("results/certificate/sc_linear.json"))
a = j["adversarial"]; col = {"att": "ed_", "est": "ee_", "pos": "ed_"}[a["block"]] + str(a["component"] + 1 + (3 * a["body"] if a["block"] == "att" else 0))
rows = list(csv.DictReader(open("results/certificate/adversarial_run.csv")))
peak = max(abs(float(r[col])) for r in rows[-300:])
print("adversarial trace on %s: peak %.6g of the bound %.6g (%.2f%%)" % (col, peak, a["bound"], 100 * peak / a["bound"]))
PY
