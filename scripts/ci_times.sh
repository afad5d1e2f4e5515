#!/usr/bin/env bash
# Where the time of `.ci/run` (scripts/test.sh) goes: the same steps, one at a time, each under
# /usr/bin/time, with ccache disabled, in a fresh build folder. Prints a Markdown table of user,
# sys, user+sys CPU seconds and wall seconds per step (docs/build_and_ci.md quotes it).
#   bash scripts/ci_times.sh [BUILD_DIR]     (default build-times; deleted first)
# After the steps it rebuilds the tests once more with OFC_UNITY_TESTS=OFF, one file per
# translation unit, for the unity build's paired comparison (that row is not in the total).
# CPU seconds rather than wall time: on a shared machine the wall time depends on the neighbours,
# the CPU time much less. The package installation is not measured (it depends on the mirror).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-times}
rm -rf "$dir"
export CCACHE_DISABLE=1
jobs=$(nproc)
log=$(mktemp)
rows=()
step() {  # name, then the command
  local name=$1
  shift
  local out="$dir.${name%% *}.log"
  /usr/bin/time -f "%U %S %e" -o "$log" "$@" > "$out" 2>&1 || { echo "ci_times: step '$name' failed, see $out" >&2; exit 1; }
  read -r u s e < "$log"
  rows+=("$(printf '| %-22s | %7.1f | %6.1f | %7.1f | %6.1f |' "$name" "$u" "$s" "$(awk "BEGIN {print $u + $s}")" "$e")")
  echo "ci_times: $name: user $u s, sys $s s, wall $e s" >&2
}
step configure cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=ON -DOFC_WERROR=ON
step "library (ofc_core)" cmake --build "$dir" -j"$jobs" --target ofc_core
step "ofc" cmake --build "$dir" -j"$jobs" --target ofc
step "tests (ofc_tests)" cmake --build "$dir" -j"$jobs" --target ofc_tests
step "rest (benchmarks)" cmake --build "$dir" -j"$jobs"
step ctest ctest --test-dir "$dir" --output-on-failure -j"$jobs"
step "sanitized build" cmake --build "$dir" -j"$jobs" --target ofc_json_sanitized_tests
step "sanitized run" env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 "$dir/ofc_json_sanitized_tests"
total_rows=("${rows[@]}")
cmake -S . -B "$dir" -DOFC_UNITY_TESTS=OFF > /dev/null
step "tests, not unity" cmake --build "$dir" -j"$jobs" --target ofc_tests
rm -f "$log"
echo "| step                   |    user |    sys | user+sys |   wall |"
echo "|------------------------|--------:|-------:|--------:|-------:|"
printf '%s\n' "${total_rows[@]}"
awk -F'|' '{u += $3; s += $4; e += $6} END {printf "| %-22s | %7.1f | %6.1f | %7.1f | %6.1f |\n", "total", u, s, u + s, e}' <(printf '%s\n' "${total_rows[@]}")
echo "(comparison, not in the total: the same tests one file per translation unit)"
printf '%s\n' "${rows[-1]}"
