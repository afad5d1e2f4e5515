#!/usr/bin/env bash
# The per-run overhead of a sweep: what it costs to make each run's scenario, beside the run.
# A 1960-run grid of the paper's spacecraft (controller.Kp x 49 values, 40 seeds) whose runs last
# one sample (t_final = T = 5 ms), so that preparing each run dominates; then a 392-run grid (8
# seeds) with the 3 s runs of the preset. Each binary is timed REPS times (interleaved, one thread), and the
# median user+sys CPU seconds per run are printed (docs/studies/performance.md, "Sweep overhead").
#   bash scripts/sweep_overhead.sh OLD_OFC NEW_OFC [REPS]
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
reps=${3:-5}
cd "$(dirname "$0")/.."
work=$(mktemp -d "${TMPDIR:-/tmp}/ofc_overhead.XXXXXX")
trap 'rm -rf "$work"' EXIT
python3 - "$work" "$(pwd)/configs/spacecraft_output_feedback.json" <<'EOF'
import json, sys
work, base = sys.argv[1], sys.argv[2]
sc = json.load(open(base))
for name, t in (("short", 0.005), ("long", 3.0)):
    s = dict(sc); s["name"] = "overhead_" + name; s["simulation"] = dict(sc["simulation"], t_final=t)
    json.dump(s, open(f"{work}/{name}.json", "w"))
    kp = [400 * 1.05 ** k for k in range(49)]
    json.dump({"base": f"{name}.json", "grid": {"controller.Kp": kp}, "seeds": list(range(1, 41 if name == "short" else 9))},
              open(f"{work}/sweep_{name}.json", "w"))
EOF
cpu() {  # cpu OFC SWEEP: user+sys seconds of one single-threaded sweep
  /usr/bin/time -f "%U %S" -o "$work/t" "$1" sweep "$2" --csv "$work/out.csv" --jobs 1 -q > /dev/null 2>&1
  awk '{print $1 + $2}' "$work/t"
}
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
for kind in short long; do
  : > "$work/old.$kind"
  : > "$work/new.$kind"
  for _ in $(seq "$reps"); do
    cpu "$old" "$work/sweep_$kind.json" >> "$work/old.$kind"
    cpu "$new" "$work/sweep_$kind.json" >> "$work/new.$kind"
  done
  o=$(median < "$work/old.$kind")
  n=$(median < "$work/new.$kind")
  runs=392
  [ "$kind" = short ] && runs=1960
  awk -v k="$kind" -v o="$o" -v n="$n" -v r="$reps" -v m="$runs" 'BEGIN {
    printf "%s runs (%d, median of %d): old %.3f s = %.1f us/run, new %.3f s = %.1f us/run, ratio %.2f\n",
           k, m, r, o, o / m * 1e6, n, n / m * 1e6, (n > 0 ? o / n : 0) }'
done
