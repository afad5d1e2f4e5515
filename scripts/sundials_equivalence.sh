#!/usr/bin/env bash
# Proves that the optimised SUNDIALS (scripts/build_sundials.sh, .deps/sundials) and Debian's
# system package give every output of ofc identically: builds `ofc` against each in its own build
# folder, checks on each link line that each binary links the library it was built for, then runs
# scripts/compare_outputs.sh on the two (every config's simulate/check outputs, sweeps, shards and
# merge, tunings, region, margins; byte for byte).
#   bash scripts/sundials_equivalence.sh [quick|full] [SYSTEM_BUILD_DIR OPTIMISED_BUILD_DIR]
# Without the two folders it configures build-sundials-eq-system (-DOFC_SUNDIALS_PREFIX=, the
# system package) and build-sundials-eq-optimised (the default, .deps/sundials); with them it
# builds `ofc` in two folders already configured that way. Exit 0 when every output is identical.
set -euo pipefail
mode=${1:-quick}
cd "$(dirname "$0")/.."
root=$(pwd)
bash scripts/build_sundials.sh
if [ $# -ge 3 ]; then
  sys_dir=$2
  opt_dir=$3
else
  sys_dir=build-sundials-eq-system
  opt_dir=build-sundials-eq-optimised
  launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$sys_dir" -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=OFF -DOFC_BUILD_BENCHMARKS=OFF \
    "${launcher[@]}" -DOFC_SUNDIALS_PREFIX= 2>&1 | grep '^ofc: SUNDIALS' || true
  cmake -S . -B "$opt_dir" -DCMAKE_BUILD_TYPE=Release -DOFC_BUILD_TESTS=OFF -DOFC_BUILD_BENCHMARKS=OFF \
    "${launcher[@]}" 2>&1 | grep '^ofc: SUNDIALS' || true
fi
cmake --build "$sys_dir" -j"$(nproc)" --target ofc > /dev/null
cmake --build "$opt_dir" -j"$(nproc)" --target ofc > /dev/null
# Each binary must link the library it claims: SUNDIALS is linked statically (CMakeLists.txt), so
# the archive on `ofc`'s link line says which, the system one from the system's folder, the
# optimised one from .deps/sundials; and neither may load a SUNDIALS shared object.
# (Makefiles keep the link line in link.txt, Ninja in build.ninja.)
archive() { cat "$1/CMakeFiles/ofc.dir/link.txt" "$1/build.ninja" 2> /dev/null | grep -o '[^ ]*libsundials_cvode\.a' | head -1 || true; }
sys_lib=$(archive "$sys_dir")
opt_lib=$(archive "$opt_dir")
echo "system build links    $sys_lib"
echo "optimised build links $opt_lib"
case "$opt_lib" in "$root/.deps/sundials/"*) ;; *) echo "sundials_equivalence: the optimised build does not link .deps/sundials" >&2; exit 1 ;; esac
case "$sys_lib" in "$root/.deps/"*|"") echo "sundials_equivalence: the system build does not link the system library" >&2; exit 1 ;; esac
for dir in "$sys_dir" "$opt_dir"; do
  if ldd "$dir/ofc" | grep -q libsundials; then
    echo "sundials_equivalence: $dir/ofc loads a SUNDIALS shared object" >&2; exit 1
  fi
done
bash scripts/compare_outputs.sh "$sys_dir/ofc" "$opt_dir/ofc" "$mode"
