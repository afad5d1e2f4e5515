#!/usr/bin/env bash
# Builds the libFuzzer harnesses (build-fuzz, clang-14, -fsanitize=fuzzer,address,undefined) and
# runs each for SECONDS (default 60), PARALLEL (default 2) harnesses at a time, at nice 19.
#   bash scripts/fuzz.sh [SECONDS] [HARNESS...]      e.g.  bash scripts/fuzz.sh 1800
#   PARALLEL=1 NO_BUILD=1 bash scripts/fuzz.sh 1800 scenario_fuzz   # one harness, no rebuild
# Corpora grow in fuzz/corpus/<harness>/ (git-ignored) from seeds: configs/, configs/robots/
# (the URDFs, alone and with their side files after a NUL byte, for urdf_fuzz), tests/data/urdf/
# and tests/io/bad_inputs/.
# Logs: fuzz/logs/<harness>.log; crash artefacts: fuzz/artifacts/. Leaks inside Debian's urdfdom
# are suppressed (fuzz/lsan.supp); any other leak is a finding. Exit 1 when any harness found one.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scenario_fuzz robot_fuzz sweep_fuzz tune_fuzz urdf_fuzz design_fuzz trace_fuzz)
parallel_runs=${PARALLEL:-2}

if [ -z "${NO_BUILD:-}" ]; then  # NO_BUILD=1: run the harnesses already in build-fuzz
  command -v clang++-14 > /dev/null || bash scripts/install_deps.sh
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 -DOFC_FUZZ=ON \
    -DOFC_BUILD_TESTS=OFF -DOFC_BUILD_BENCHMARKS=OFF > /dev/null
  nice cmake --build build-fuzz -j2 --target "${harnesses[@]}"
fi

seed() {  # seed <harness> <files...>: a fresh seed folder
  local dir=build-fuzz/seeds/$1
  shift
  rm -rf "$dir" && mkdir -p "$dir"
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$dir/$(echo "$f" | tr '/' '_')"; done
  return 0
}
shopt -s nullglob
scenarios=()
for f in configs/*.json; do case $(basename "$f") in sweep_*|tune_*) ;; *) scenarios+=("$f") ;; esac; done
seed scenario_fuzz "${scenarios[@]}" tests/io/bad_inputs/scenario/*
seed robot_fuzz configs/robots/*.json tests/io/bad_inputs/robot/*
seed sweep_fuzz configs/sweep_*.json tests/io/bad_inputs/sweep/*
seed tune_fuzz configs/tune_*.json tests/io/bad_inputs/tune/*
seed urdf_fuzz configs/robots/*.urdf tests/data/urdf/*.urdf fuzz/seeds/urdf_fuzz/*
seed design_fuzz configs/design_*.json
# trace_fuzz's input: one byte that picks the loop (low 4 bits: channels - 1; bits 4-5: the
# period, 0 = 10 ms, 1 = 1 ms, 2 = 0.25 s), then the CSV that `certify --adversarial` writes.
seed trace_fuzz fuzz/seeds/trace_fuzz/*
for u in configs/robots/*.urdf; do  # a URDF, a NUL byte, its side file: urdf_fuzz's two-file input
  side=${u%.urdf}.robot.json
  if [ -f "$side" ]; then { cat "$u"; printf '\0'; cat "$side"; } > "build-fuzz/seeds/urdf_fuzz/$(basename "$u").with_side"; fi
done

mkdir -p fuzz/logs fuzz/artifacts
run_one() {
  local h=$1
  mkdir -p "fuzz/corpus/$h"
  LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}" \
    nice -n 19 "build-fuzz/$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -dict=fuzz/ofc.dict -artifact_prefix="fuzz/artifacts/$h-" -print_final_stats=1 \
    "fuzz/corpus/$h" "build-fuzz/seeds/$h" > "fuzz/logs/$h.log" 2>&1 || true
}
running=0
for h in "${harnesses[@]}"; do
  run_one "$h" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel_runs" ]; then wait -n; running=$((running - 1)); fi
done
wait

status=0
for h in "${harnesses[@]}"; do
  last=$(grep -E '^#[0-9]+' "fuzz/logs/$h.log" | tail -1 || true)
  execs=$(grep -E '^stat::number_of_executed_units' "fuzz/logs/$h.log" | awk '{print $2}' || true)
  corpus=$(find "fuzz/corpus/$h" -type f 2>/dev/null | wc -l)
  echo "$h: ${seconds} s, executions ${execs:-?}, corpus $corpus files, last: $last"
  for a in fuzz/artifacts/"$h"-*; do echo "  FINDING: $a"; status=1; done
  grep -E 'ERROR: (AddressSanitizer|libFuzzer|UndefinedBehaviorSanitizer)|runtime error:|uncaught exception' "fuzz/logs/$h.log" | head -3 | sed 's/^/  /' || true
done
exit $status
