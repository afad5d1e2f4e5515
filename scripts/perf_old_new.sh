#!/usr/bin/env bash
# Old against new on one machine, interleaved (docs/studies/performance_limits.md): every figure
# of that page comes from this script.
#   bash scripts/perf_old_new.sh OLD_BIN_DIR NEW_BIN_DIR [ROUNDS]
# Each BIN_DIR holds an `ofc` and an `ofc_bench` (e.g. build/ of a checkout of main before the
# change, and build/ of this one). Prints, for old and new:
#   1. callgrind instruction counts of one 3 s spacecraft run (ERK and CVODE) and where they go
#      (inclusive counts of the loop's parts): repeatable whatever the load;
#   2. ofc_bench CPU time of the spacecraft runs, ROUNDS rounds old/new alternated, medians;
#   3. whole `ofc simulate` processes (user+sys CPU s, /usr/bin/time), ROUNDS alternated, medians;
#   4. the gains sweep (configs/sweep_spacecraft_gains.json, -j 1): runs per CPU second;
#   5. `ofc merge` of 4 synthetic shards of 200 000 runs: peak memory (max RSS) and CPU seconds.
set -euo pipefail
OLD=${1:?OLD_BIN_DIR}
NEW=${2:?NEW_BIN_DIR}
ROUNDS=${3:-5}
SRC=$(cd "$(dirname "$0")/.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
cpu() { /usr/bin/time -f "%U %S %M" -o "$TMP/t" "$@" >/dev/null 2>&1; awk '{printf "%.3f\n", $1+$2}' "$TMP/t"; }
maxrss() { awk '{print $3}' "$TMP/t"; }

# The ERK variant of the spacecraft config (simulation.integrator arkode_erk).
python3 - "$SRC/configs/spacecraft_output_feedback.json" "$TMP/sc_erk.json" <<'EOF'
import json, sys, os
d = json.load(open(sys.argv[1]))
d.setdefault("simulation", {})["integrator"] = "arkode_erk"
json.dump(d, open(sys.argv[2], "w"))
EOF
cp "$SRC/configs/spacecraft_output_feedback.json" "$TMP/sc_cvode.json"
# Relative references of the config (robot files etc.) resolve against its folder.
for f in "$SRC"/configs/*; do [ -e "$TMP/$(basename "$f")" ] || ln -s "$f" "$TMP/$(basename "$f")"; done

echo "== 1. callgrind: instructions of one 3 s spacecraft run (ofc_bench, inclusive)"
parts='ofc::simulation::run\(|OdeIntegrator::advance_to|OdeIntegrator::reset|OdeIntegrator::Impl::rhs|control_sample|Runner::log_row|lyapunov_V|Sensor::measure|N_VLinearCombination |arkInitialSetup|arkGetDky|CVodeReInit|cvHin|SUNNonlinSolSolve |N_VLinearSum '
for integ in arkode_erk cvode; do
  for side in OLD NEW; do
    dir=${!side}
    valgrind --tool=callgrind --callgrind-out-file="$TMP/cg" "$dir/ofc_bench" \
      --benchmark_filter="SpacecraftOutputFeedback/$integ\$" --benchmark_min_time=0.001 >"$TMP/bench.out" 2>/dev/null
    iters=$(awk '/SpacecraftOutputFeedback/ {print $6; exit}' "$TMP/bench.out")
    echo "-- $side $integ (benchmark iterations: $iters; counts are per whole profile, divide by them for one run)"
    grep -o 'rhs_per_sample=[0-9.]*\|steps_per_sample=[0-9.]*' "$TMP/bench.out" | tr '\n' ' '; echo
    callgrind_annotate --inclusive=yes "$TMP/cg" 2>/dev/null | grep -E "$parts" | grep -v '^ *0 ' |
      sed -E 's/ \[.*//; s/\(([a-z_:A-Z]+)[^)]*\)/(\1)/' | cut -c1-110
  done
done

echo "== 2. ofc_bench CPU time (ms) of the spacecraft runs, $ROUNDS rounds alternated, medians"
for r in $(seq "$ROUNDS"); do
  for side in OLD NEW; do
    dir=${!side}
    "$dir/ofc_bench" --benchmark_filter='Spacecraft(OutputFeedback|PassivityFilter)/' --benchmark_format=csv 2>/dev/null |
      awk -F, -v s=$side 'NR>1 {gsub(/"/,"",$1); print s, $1, $4}' >>"$TMP/bench.csv"
  done
done
for name in $(awk '{print $2}' "$TMP/bench.csv" | sort -u); do
  o=$(awk -v n="$name" '$1=="OLD" && $2==n {print $3}' "$TMP/bench.csv" | median)
  n=$(awk -v n="$name" '$1=="NEW" && $2==n {print $3}' "$TMP/bench.csv" | median)
  echo "$name old $o ms new $n ms"
done

echo "== 3. whole ofc simulate processes (user+sys CPU s), $ROUNDS rounds alternated, medians"
for cfg in sc_erk sc_cvode manipulator_output_feedback; do
  f="$TMP/$cfg.json"
  [ -e "$f" ] || f="$SRC/configs/$cfg.json"
  : >"$TMP/o"; : >"$TMP/n"
  for r in $(seq "$ROUNDS"); do
    cpu "$OLD/ofc" simulate "$f" --csv "$TMP/old.csv" >>"$TMP/o"
    cpu "$NEW/ofc" simulate "$f" --csv "$TMP/new.csv" >>"$TMP/n"
  done
  cmp -s "$TMP/old.csv" "$TMP/new.csv" && same=identical || same=DIFFERENT
  echo "$cfg old $(median <"$TMP/o") s new $(median <"$TMP/n") s (CSV $same)"
done

echo "== 4. gains sweep (392 runs, -j 1): runs per CPU second"
for side in OLD NEW; do
  dir=${!side}
  c=$(cpu "$dir/ofc" sweep "$SRC/configs/sweep_spacecraft_gains.json" --csv "$TMP/sweep_$side.csv" -j 1 -q)
  echo "$side $c CPU s, $(awk -v c="$c" 'BEGIN {printf "%.1f", 392 / c}') runs per CPU second"
done
# Line 1 names the build (`git REV`), so the rows are compared from line 2 on.
cmp -s <(tail -n +2 "$TMP/sweep_OLD.csv") <(tail -n +2 "$TMP/sweep_NEW.csv") && echo "sweep CSV identical after line 1" || echo "sweep CSV DIFFERENT"

echo "== 4b. the same sweep with ERK (base: the spacecraft config with simulation.integrator arkode_erk), NEW only"
python3 - "$SRC/configs/sweep_spacecraft_gains.json" "$TMP/sweep_erk.json" <<'EOF2'
import json, sys
d = json.load(open(sys.argv[1])); d["base"] = "sc_erk.json"; d["name"] = "sweep_spacecraft_gains_erk"
json.dump(d, open(sys.argv[2], "w"))
EOF2
c=$(cpu "$NEW/ofc" sweep "$TMP/sweep_erk.json" --csv "$TMP/sweep_erk.csv" -j 1 -q)
echo "NEW ERK $c CPU s, $(awk -v c="$c" 'BEGIN {printf "%.1f", 392 / c}') runs per CPU second"
python3 - "$TMP/sweep_NEW.csv" "$TMP/sweep_erk.csv" <<'EOF2'
import csv, sys
def rows(p):
    r = list(csv.reader(l for l in open(p) if not l.startswith("#")))
    return r[0], r[1:]
h, a = rows(sys.argv[1]); _, b = rows(sys.argv[2])
for col in ("rms_att", "final_att", "max_att", "chatter"):
    j = h.index(col)
    rel = max(abs(float(x[j]) - float(y[j])) / abs(float(x[j])) for x, y in zip(a, b) if x[j] and y[j] and float(x[j]) != 0)
    print(f"ERK vs CVODE, largest relative difference of {col} over the 392 rows: {rel:.3g}")
print("statuses equal:", [x[h.index('status')] for x in a] == [y[h.index('status')] for y in b])
EOF2

echo "== 5. ofc merge of 4 shards x 50 000 runs (synthetic rows of 30 fields)"
python3 - "$TMP" <<'EOF'
import sys
d, runs, n = sys.argv[1], 200000, 4
for k in range(1, n + 1):
    with open(f"{d}/m{k}.csv", "w") as f:
        f.write(f"# ofc 0.0 sweep feedface runs {runs} per_point 1 shard {k}/{n}\n")
        f.write("index," + ",".join(f"c{j}" for j in range(29)) + "\n")
        for i in range(k - 1, runs, n):
            f.write(str(i) + "," + ",".join(f"{(i * 7919 + j) % 100003 / 1.7:.17g}" for j in range(29)) + "\n")
EOF
for side in OLD NEW; do
  dir=${!side}
  c=$(cpu "$dir/ofc" merge "$TMP"/m1.csv "$TMP"/m2.csv "$TMP"/m3.csv "$TMP"/m4.csv --csv "$TMP/merged_$side.csv")
  echo "$side merge: $c CPU s, max RSS $(maxrss) KiB, input $(du -k "$TMP"/m1.csv | cut -f1) KiB x 4"
done
cmp -s "$TMP/merged_OLD.csv" "$TMP/merged_NEW.csv" && echo "merged CSV identical" || echo "merged CSV DIFFERENT"
