#!/usr/bin/env bash
# Builds ofc and runs the whole test suite through ctest (README.md, command 2; .ci/run runs this).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# OFC_WERROR: a warning in ofc's own code fails CI (docs/build_and_ci.md); OFC_PCH is on (no launcher).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=ON -DOFC_WERROR=ON > /dev/null
cmake --build build -j"$(nproc)"
status=0
ctest --test-dir build --output-on-failure -j"$(nproc)" || status=$?
# ctest prints only "Skipped" for a skipped test: show why (GTEST_SKIP's message, the Python
# tests' "SKIP: ..." line), so that a dependency missing on the CI machine is visible.
log=build/Testing/Temporary/LastTest.log
if grep -q -E '^\[  SKIPPED \]|^SKIP' "$log" 2>/dev/null; then
  echo "skipped tests and why:"
  grep -h -B2 -E '^\[  SKIPPED \] [A-Za-z]|^SKIP' "$log" | grep -v -E '^--$|^\[ RUN|^\[  PASSED|^\[  SKIPPED \] [0-9]' || true
fi
[ "$status" -eq 0 ] || exit "$status"
# ASan + UBSan on the JSON layer every input byte passes through (tests/io/json_layer_test.cpp:
# every project input, seeded mutations, deep and huge inputs; two translation units, about a
# minute). The whole suite under the sanitizers is scripts/sanitize.sh (docs/studies/reliability.md).
cmake --build build -j"$(nproc)" --target ofc_json_sanitized_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 build/ofc_json_sanitized_tests
