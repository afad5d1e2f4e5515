#!/usr/bin/env bash
# ASan + UBSan build of everything (build-asan, gcc, -DOFC_SANITIZE=ON: -O1 -g
# -fsanitize=address,undefined -fno-sanitize-recover=undefined) and the whole ctest suite under it;
# the CLI tests run the sanitized `ofc`, so a leak or undefined behaviour in a command fails them.
#   bash scripts/sanitize.sh            # everything
#   bash scripts/sanitize.sh -R BadInputs   # extra arguments go to ctest
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DOFC_SANITIZE=ON -DOFC_BUILD_TESTS=ON -DOFC_BUILD_BENCHMARKS=OFF > /dev/null
nice cmake --build build-asan -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j2 "$@"
