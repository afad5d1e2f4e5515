#!/usr/bin/env bash
# Builds ofc and runs the whole test suite through ctest (README, command 2; .ci/run runs this).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# OFC_WERROR: a warning in ofc's own code fails CI (docs/build_and_ci.md); OFC_PCH is on (no launcher).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=ON -DOFC_WERROR=ON > /dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
# ASan + UBSan on the JSON layer every input byte passes through (tests/io/json_layer_test.cpp:
# every project input, seeded mutations, deep and huge inputs; two translation units, about a
# minute). The whole suite under the sanitizers is scripts/sanitize.sh (README, Reliability).
cmake --build build -j"$(nproc)" --target ofc_json_sanitized_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 build/ofc_json_sanitized_tests
