#!/usr/bin/env bash
# ofc's own code with clang 14 at -Wall -Wextra (-Wpedantic for the library and `ofc`) and
# -Werror: every target the CI builds (library, `ofc`, the tests, the benchmarks, the sanitized
# JSON tests), in a build folder of its own. The CI builds with gcc only (docs/build_and_ci.md);
# this is the clang half of "no warning from either compiler".
#   bash scripts/clang_build.sh [BUILD_DIR]     (default build-clang)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-clang}
command -v clang++-14 > /dev/null || { echo "clang_build: clang++-14 not found (scripts/install_deps.sh installs it)" >&2; exit 1; }
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=ON -DOFC_WERROR=ON > /dev/null
cmake --build "$dir" -j"$(nproc)"
cmake --build "$dir" -j"$(nproc)" --target ofc_json_sanitized_tests
echo "clang_build: every target built with clang 14 and -Werror"
