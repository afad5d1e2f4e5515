#!/usr/bin/env bash
# Builds ofc and runs the whole test suite through ctest (README, command 2; .ci/run runs this).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=ON > /dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
