#!/usr/bin/env bash
# Builds ofc and runs the whole test suite through ctest (README, command 2; .ci/run runs this).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=ON > /dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
# ASan + UBSan on the loaders (scripts/sanitize.sh runs the whole suite so): the sanitized `ofc`
# and tests/io (the bad-input corpus through the binary, the scenario and robot readers).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DOFC_SANITIZE=ON -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-asan -j"$(nproc)" --target ofc ofc_io_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 build-asan/ofc_io_tests
