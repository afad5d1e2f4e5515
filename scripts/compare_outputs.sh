#!/usr/bin/env bash
# Runs every config and preset with two ofc binaries and compares every output file byte for
# byte, after replacing the version text (`0.1.0 (git REV)`, `git REV`) that names the build.
# For a refactoring that must not change a number (docs/studies/performance.md, "Refactors").
#   bash scripts/compare_outputs.sh OLD_OFC NEW_OFC [quick|full]
# quick (default): simulate + check of every scenario config, both sweeps on 2 seeds, the two
# tune presets with 6 evaluations, region with 4 directions and margins with 1 seed (minutes);
# full: the sweeps, tunings, region and margins as command 1 runs them (much longer).
# Exit 0 when every output is identical, 1 otherwise (the differing files are listed).
# With OFC_COMPARE_TOLERANT=1 the differing files are then compared number by number by
# scripts/compare_numbers.py (every logged value within 1e-12 relative, metrics within 1e-9): for
# a change that moves the last bits by evaluating the same exact quantities in another order; exit
# 0 when all are within. OFC_COMPARE_KEEP=DIR keeps both output trees in DIR.
set -uo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
mode=${3:-quick}
cd "$(dirname "$0")/.."
root=$(pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/ofc_compare.XXXXXX")
if [ -n "${OFC_COMPARE_KEEP:-}" ]; then
  mkdir -p "$OFC_COMPARE_KEEP" && rm -rf "$work" && work=$(realpath "$OFC_COMPARE_KEEP") && rm -rf "$work/old" "$work/new" "$work/bin_old" "$work/bin_new"
else
  trap 'rm -rf "$work"' EXIT
fi
# Copies under one name: a rebuild during the run cannot change them, and messages that name
# the program read alike.
mkdir -p "$work/bin_old" "$work/bin_new"
cp "$old" "$work/bin_old/ofc" && old=$work/bin_old/ofc
cp "$new" "$work/bin_new/ofc" && new=$work/bin_new/ofc
jobs=$(nproc)

# Small variants of the campaign files for the quick mode, written beside the configs they
# name (their base paths are relative to the file's folder).
variants() {
  local dir=$1
  mkdir -p "$dir"
  cp -r configs/. "$dir/"
  if [ "$mode" = quick ]; then
    python3 - "$dir" <<'EOF'
import json, sys, os
d = sys.argv[1]
for name in ("sweep_spacecraft_gains", "sweep_spacecraft_period"):
    p = os.path.join(d, name + ".json"); j = json.load(open(p)); j["seeds"] = j["seeds"][:2]
    json.dump(j, open(p, "w"), indent=1)
for name in ("tune_spacecraft", "tune_manipulator"):
    p = os.path.join(d, name + ".json"); j = json.load(open(p)); j["max_evals"] = 6
    j["seeds"] = j["seeds"][:2]; j["holdout_seeds"] = [40, 41]
    json.dump(j, open(p, "w"), indent=1)
EOF
  fi
  # Every arm route: the DH arm's config with the same arm as a URDF, and the DH arm in joint space.
  python3 - "$dir" <<'EOF'
import json, sys, os
d = sys.argv[1]
j = json.load(open(os.path.join(d, "manipulator_output_feedback.json")))
j["name"] = "manipulator_urdf"
j["system"]["model"] = "robots/comau_smart3s_proxy.urdf"
json.dump(j, open(os.path.join(d, "manipulator_urdf.json"), "w"), indent=1)
p = json.load(open(os.path.join(d, "panda_joint_output_feedback.json")))
p["name"] = "manipulator_dh_joint"
p["system"]["model"] = "robots/comau_smart3s_proxy.json"
rest = json.load(open(os.path.join(d, "robots/comau_smart3s_proxy.json")))["rest_configuration"]["q_dh_rad"]
p["trajectory"]["joints"] = {"start": rest, "goal": [q + 0.2 for q in rest]}
for k in ("Kp", "Kv", "Lp", "Lv"):
    p["controller"][k]["position"] = [p["controller"][k]["position"][i] * 20 for i in range(6)]
json.dump(p, open(os.path.join(d, "manipulator_dh_joint.json"), "w"), indent=1)
EOF
}

run_all() {  # run_all OFC OUT
  local ofc=$1 out=$2 cfg=$2/configs
  variants "$cfg"
  for sc in spacecraft_output_feedback spacecraft_passivity_filter manipulator_output_feedback \
            manipulator_passivity_difference formation_two_spacecraft formation_two_spacecraft_passivity_filter \
            panda_joint_output_feedback panda_joint_passivity_difference manipulator_urdf manipulator_dh_joint; do
    "$ofc" simulate "$cfg/$sc.json" --csv "$out/$sc.csv" --metrics "$out/$sc.metrics.json" -q > /dev/null 2>&1
    echo "simulate $sc: $?" >> "$out/status.txt"
    "$ofc" check "$cfg/$sc.json" --json "$out/$sc.check.json" > "$out/$sc.check.txt" 2>&1
    echo "check $sc: $?" >> "$out/status.txt"
  done
  "$ofc" check "$cfg/spacecraft_output_feedback.json" --synthesize --rho 0.5 --out "$out/synth.json" > "$out/synth.txt" 2>&1
  for sw in sweep_spacecraft_gains sweep_spacecraft_period; do
    "$ofc" sweep "$cfg/$sw.json" --csv "$out/$sw.csv" --jobs "$jobs" -q > /dev/null 2>&1
    echo "sweep $sw: $?" >> "$out/status.txt"
  done
  "$ofc" sweep "$cfg/sweep_spacecraft_gains.json" --csv "$out/shard1.csv" --shard 1/2 -q > /dev/null 2>&1
  "$ofc" sweep "$cfg/sweep_spacecraft_gains.json" --csv "$out/shard2.csv" --shard 2/2 -q > /dev/null 2>&1
  "$ofc" merge "$out/shard1.csv" "$out/shard2.csv" --csv "$out/merged.csv" > /dev/null 2>&1
  for tn in tune_spacecraft tune_manipulator; do
    "$ofc" tune "$cfg/$tn.json" --out "$out/$tn.tuned.json" --evaluations "$out/$tn.evaluations.csv" --jobs "$jobs" -q \
      > "$out/$tn.txt" 2>&1
    echo "tune $tn: $?" >> "$out/status.txt"
  done
  local evals=""
  [ "$mode" = quick ] && evals="--pareto 2"
  [ "$mode" = full ] && evals="--pareto 7"
  "$ofc" tune "$cfg/tune_spacecraft.json" $evals --out "$out/front.tuned.json" --evaluations "$out/front.evaluations.csv" \
    --front "$out/front.csv" --jobs "$jobs" -q > "$out/front.txt" 2>&1
  local dirs=16 seeds=3 short=()
  [ "$mode" = quick ] && dirs=4 && seeds=1 && short=(--t-final 2)
  for sc in spacecraft_output_feedback manipulator_output_feedback; do
    "$ofc" region "$cfg/$sc.json" "${short[@]}" --directions "$dirs" --slice-directions "$dirs" --csv "$out/$sc.region.csv" \
      --json "$out/$sc.region.json" --slice-csv "$out/$sc.slice.csv" --jobs "$jobs" -q \
      > "$out/$sc.region.txt" 2>&1
    echo "region $sc: $?" >> "$out/status.txt"
    "$ofc" margins "$cfg/$sc.json" "${short[@]}" --seeds "$seeds" --csv "$out/$sc.margins.csv" --json "$out/$sc.margins.json" --jobs "$jobs" \
      > "$out/$sc.margins.txt" 2>&1
    echo "margins $sc: $?" >> "$out/status.txt"
  done
  rm -rf "$cfg"
  # The build's own name and the wall time are not outputs of the computation.
  find "$out" -type f -exec sed -i -E 's/[0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]+(-dirty)?\)/VERSION/g; s/git [0-9a-f]{7,}(-dirty)?/git REV/g' {} +
  find "$out" -name '*.txt' -exec sed -i -E 's/ in [0-9.e+-]+ s / in T s /g; s/ in [0-9.e+-]+ s$/ in T s/g' {} +
  # Paths of the two work folders differ: name them alike.
  find "$out" -type f -exec sed -i "s#$out#OUT#g" {} +
}

mkdir -p "$work/old" "$work/new"
start=$(date +%s)
run_all "$old" "$work/old"
t_old=$(( $(date +%s) - start ))
start=$(date +%s)
run_all "$new" "$work/new"
t_new=$(( $(date +%s) - start ))
echo "compare_outputs ($mode): old $t_old s, new $t_new s of wall time"
differ=0
files=0
while IFS= read -r f; do
  files=$((files + 1))
  if ! cmp -s "$work/old/$f" "$work/new/$f"; then
    echo "DIFFERS: $f"
    diff <(head -c 2000 "$work/old/$f") <(head -c 2000 "$work/new/$f") | head -8
    differ=$((differ + 1))
  fi
done < <(cd "$work/old" && find . -type f | sort)
extra=$(comm -13 <(cd "$work/old" && find . -type f | sort) <(cd "$work/new" && find . -type f | sort) | wc -l)
echo "compare_outputs: $files files compared, $differ differ, $extra only in the new run"
if [ "${OFC_COMPARE_TOLERANT:-0}" = 1 ] && [ "$differ" -gt 0 ] && [ "$extra" -eq 0 ]; then
  mapfile -t moved < <(cd "$work/old" && find . -type f | sort | while IFS= read -r f; do cmp -s "$f" "$work/new/$f" || echo "$f"; done)
  python3 "$root/scripts/compare_numbers.py" "$work/old" "$work/new" "${moved[@]}"
  exit $?
fi
[ "$differ" -eq 0 ] && [ "$extra" -eq 0 ]
