#!/usr/bin/env bash
# Runs an `ofc sweep` on a Slurm cluster as a job array and merges the shards:
#
#   scripts/slurm_sweep.sh [--wait] [--cpus C] [--dir DIR] SWEEP.json SHARDS [OUT.csv]
#
# Task K of `sbatch --array=1-SHARDS` runs
#   $OFC sweep SWEEP.json --shard K/SHARDS --csv DIR/shard_K.csv --resume -q --jobs $SLURM_CPUS_PER_TASK
# and a job that depends on the whole array (--dependency=afterok:<array id>) runs
#   $OFC merge DIR/shard_1.csv ... DIR/shard_SHARDS.csv --csv OUT.csv
# which writes exactly the bytes one process would (and OUT's .summary.csv). A task that is
# requeued or resubmitted continues its shard (--resume); a shard already complete is not rerun.
# If a shard fails, the merge job is cancelled (--kill-on-invalid-dep=yes).
#
#   OFC      the ofc binary (default: build/ofc of this repository)
#   --cpus   CPUs per array task, the --jobs of each shard (default 1)
#   --dir    shard folder (default: OUT without .csv, plus .shards/)
#   --wait   return only when the merge job has ended (sbatch --wait), with its exit status
#   OUT.csv  default results/<sweep file stem>.csv
# Partition, account, time limit and the like: the usual SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_TIMELIMIT, ... environment variables of sbatch. Slurm logs: DIR/slurm-*.out.
# Prints the two job ids. Every path is made absolute here, so the jobs may run in any folder.
set -euo pipefail

usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

wait_merge=0 cpus=1 dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --wait) wait_merge=1; shift ;;
    --cpus) cpus="${2:?--cpus needs a number}"; shift 2 ;;
    --dir) dir="${2:?--dir needs a folder}"; shift 2 ;;
    -h|--help) usage ;;
    --) shift; break ;;
    -*) echo "slurm_sweep: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -ge 2 ] && [ $# -le 3 ] || usage
sweep="$1" shards="$2"
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "slurm_sweep: SHARDS must be a positive integer, got '$shards'" >&2; exit 2; }
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || { echo "slurm_sweep: --cpus must be a positive integer, got '$cpus'" >&2; exit 2; }
[ -f "$sweep" ] || { echo "slurm_sweep: $sweep: no such sweep file" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "slurm_sweep: sbatch not found (is this a Slurm login node?)" >&2; exit 2; }

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ofc="${OFC:-$repo/build/ofc}"
[ -x "$ofc" ] || { echo "slurm_sweep: $ofc is not an executable (build ofc, or set OFC)" >&2; exit 2; }
stem="$(basename "$sweep")"; stem="${stem%.json}"
out="${3:-results/$stem.csv}"
[ -n "$dir" ] || dir="${out%.csv}.shards"
mkdir -p "$dir" "$(dirname "$out")"
ofc="$(realpath "$ofc")" sweep="$(realpath "$sweep")" dir="$(realpath "$dir")"
out="$(realpath "$(dirname "$out")")/$(basename "$out")"

q() { printf '%q' "$1"; }

array_id=$(sbatch --parsable --job-name="ofc-sweep-$stem" --array="1-$shards" --cpus-per-task="$cpus" \
  --output="$dir/slurm-%A_%a.out" <<EOF
#!/bin/bash
set -euo pipefail
exec $(q "$ofc") sweep $(q "$sweep") --shard "\${SLURM_ARRAY_TASK_ID}/$shards" \\
  --csv $(q "$dir")/"shard_\${SLURM_ARRAY_TASK_ID}.csv" --resume -q --jobs "\${SLURM_CPUS_PER_TASK:-$cpus}"
EOF
)
array_id="${array_id%%;*}"  # --parsable prints "id" or "id;cluster"
echo "shards: job $array_id (array 1-$shards, $cpus CPU(s) each) -> $dir/shard_K.csv"

merge_script=$(cat <<EOF
#!/bin/bash
set -euo pipefail
files=()
for k in \$(seq 1 $shards); do files+=($(q "$dir")/"shard_\$k.csv"); done
exec $(q "$ofc") merge "\${files[@]}" --csv $(q "$out")
EOF
)
wait_opt=(); [ "$wait_merge" = 1 ] && wait_opt=(--wait)
# The id is printed as soon as sbatch gives it, also while --wait keeps sbatch running.
set +e
sbatch --parsable "${wait_opt[@]}" --job-name="ofc-merge-$stem" --dependency="afterok:$array_id" \
  --kill-on-invalid-dep=yes --output="$dir/slurm-merge-%j.out" <<<"$merge_script" |
  { read -r id && echo "${id%%;*}" >"$dir/merge.jobid" && echo "merge: job ${id%%;*} (after array $array_id) -> $out"; cat; }
rc=${PIPESTATUS[0]}
set -e
merge_id="$(cat "$dir/merge.jobid" 2>/dev/null || true)"
if [ "$wait_merge" = 1 ] && [ "$rc" -eq 0 ]; then
  # sbatch --wait returns 0 for a job cancelled before it ran (a failed shard: the dependency
  # can no longer be met), so ask the controller how the merge job ended.
  state=$(scontrol show job -o "$merge_id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 || true)
  if [ -n "$state" ] && [ "$state" != COMPLETED ]; then
    echo "slurm_sweep: merge job $merge_id ended $state (a shard failed?)" >&2; rc=1
  elif [ ! -f "$out" ]; then
    echo "slurm_sweep: merge job $merge_id ended but $out is not there" >&2; rc=1
  fi
fi
if [ "$wait_merge" = 1 ]; then
  if [ "$rc" -eq 0 ]; then echo "merge: done -> $out"; else echo "slurm_sweep: the merge job ended with status $rc (logs: $dir/slurm-*.out)" >&2; fi
fi
exit "$rc"
