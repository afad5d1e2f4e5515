#!/usr/bin/env bash
# Peak memory of `ofc sweep` against the number of runs: a spacecraft Monte Carlo (the paper's
# case, Kp and Lv log-uniform over a quarter to four times the paper's gains, 0.5 s runs) with
# 1 000 and 10 000 runs (or the counts given), on all cores. Rows stream to the file in order
# through a bounded reorder window, so the run loop's peak resident set does not grow with the
# run count (the shard1of1 column); the summary step after it keeps one summary row per
# parameter set in memory until it writes the file (peak_rss_MiB grows, ~1.5 KB per set).
#
#   bash scripts/sweep_memory.sh [RUNS ...]      (default: 1000 10000; OFC: the binary, default build/ofc)
#
# Peak RSS is GNU time's "Maximum resident set size" (/usr/bin/time -v, Debian package `time`),
# of the plain sweep (rows and the per-parameter-set summary file) and of the same sweep as its
# only shard (--shard 1/1: the rows only, no summary), which separates the run loop from the
# summary step.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ofc="${OFC:-$repo/build/ofc}"
[ -x "$ofc" ] || { echo "sweep_memory: $ofc is not an executable (build ofc, or set OFC)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "sweep_memory: /usr/bin/time is missing (apt-get install time)" >&2; exit 2; }
counts=("$@"); [ ${#counts[@]} -gt 0 ] || counts=(1000 10000)

tmp="$(mktemp -d -t ofc_sweep_memory.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
python3 - "$repo/configs/spacecraft_output_feedback.json" "$tmp/base.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
s["simulation"]["t_final"] = 0.5
json.dump(s, open(sys.argv[2], "w"), indent=2)
EOF

echo "ofc: $ofc, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%8s %10s %10s %14s %16s %10s\n' runs wall_s runs_per_s peak_rss_MiB shard1of1_MiB csv_KiB
peak() { sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$1"; }
for n in "${counts[@]}"; do
  cat >"$tmp/mc_$n.json" <<EOF
{ "name": "memory_mc_$n", "base": "base.json",
  "monte_carlo": { "runs": $n, "seed": 11, "parameters": {
      "controller.Kp": {"log_uniform": [400, 6400]}, "controller.Lv": {"log_uniform": [30, 480]} } } }
EOF
  start=$(date +%s.%N)
  /usr/bin/time -v -o "$tmp/time_$n.txt" "$ofc" sweep "$tmp/mc_$n.json" -q --csv "$tmp/mc_$n.csv"
  end=$(date +%s.%N)
  /usr/bin/time -v -o "$tmp/time_shard_$n.txt" "$ofc" sweep "$tmp/mc_$n.json" -q --shard 1/1 --csv "$tmp/mc_${n}_shard.csv"
  rows=$(($(wc -l <"$tmp/mc_$n.csv") - 2))
  [ "$rows" -eq "$n" ] || { echo "sweep_memory: $n runs asked, $rows rows written" >&2; exit 1; }
  awk -v n="$n" -v s="$start" -v e="$end" -v r="$(peak "$tmp/time_$n.txt")" -v q="$(peak "$tmp/time_shard_$n.txt")" \
    -v c="$(stat -c %s "$tmp/mc_$n.csv")" \
    'BEGIN { printf "%8d %10.1f %10.0f %14.1f %16.1f %10.0f\n", n, e - s, n / (e - s), r / 1024, q / 1024, c / 1024 }'
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
