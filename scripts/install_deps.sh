#!/usr/bin/env bash
# Installs the Debian 12 packages ofc builds, tests and plots with, then builds SUNDIALS' CVODE and
# ARKODE with optimisation from Debian's own source package into .deps/sundials
# (scripts/build_sundials.sh). Idempotent: packages already present are not fetched again and the
# SUNDIALS build is skipped when done for this version, so the test command calls it on every run.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev          # Eigen 3.4
  libsundials-dev        # SUNDIALS 6.4: CVODE, ARKODE (the fallback; the build uses the optimised one built below)
  dpkg-dev               # apt-get source unpacks Debian's SUNDIALS source with it (scripts/build_sundials.sh)
  libnlopt-cxx-dev       # NLopt (gain search)
  libcli11-dev           # CLI11 (command line)
  nlohmann-json3-dev     # JSON scenarios
  liborocos-kdl-dev      # Orocos KDL: independent robot cross-check, tests only
  liburdfdom-dev         # urdfdom: parses URDF robot files (io/urdf_file.cpp); brings tinyxml2
  libkdl-parser-dev      # kdl_parser: the same URDFs into KDL, the tests' oracle only
  libgtest-dev           # GoogleTest
  libbenchmark-dev       # Google Benchmark
  python3-matplotlib     # plots (scripts/plot_results.py, scripts/plot_sweep.py)
  python3-jinja2         # the HTML report's page (scripts/report.py)
  chromium chromium-driver python3-selenium  # the report's headless-browser test (tests/report/)
  git                    # the revision `ofc --version` prints (cmake/version_stamp.cmake)
  parallel               # GNU parallel: the shard test runs sweep shards as separate processes
  time                   # /usr/bin/time -v: peak memory of a sweep (scripts/sweep_memory.sh)
  clang-14               # libFuzzer harnesses (scripts/fuzz.sh)
  libclang-rt-14-dev     # libFuzzer, ASan and UBSan runtimes for clang-14 (clang-14 also compiles the exported C in tests/export)
  gcc-arm-linux-gnueabihf  # 32-bit ARM cross compiler: the exported controller's processor-in-the-loop test (scripts/export_pil.sh)
  libc6-dev-armhf-cross  # its C library headers (bits/libc-header-start.h): only a recommendation of the compiler, which --no-install-recommends skips
  qemu-user              # qemu-arm runs that ARM build on the host (scripts/export_pil.sh)
  valgrind               # callgrind instruction counts (scripts/perf_old_new.sh, docs/studies/performance_limits.md)
  linux-perf             # perf stat: the start-up's task-clock and page faults (scripts/startup_cost.sh)
  clang-format-14        # scripts/check_format.sh against .clang-format (docs/build_and_ci.md)
  gdb                    # the disassembly that shows Debian's SUNDIALS is unoptimised (docs/studies/performance_limits.md §6)
  python3-dev            # Python headers and libpython: the `ofc` Python module (src/python/, docs/python.md)
  pybind11-dev           # pybind11: the bindings of the `ofc` Python module (src/python/)
  python3-numpy          # numpy: the module's time histories and sweep columns (src/python/, tests/python/)
  python3-pytest         # pytest: the Python module's tests (tests/python/, registered with ctest)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Debian's SUNDIALS is compiled at -O0: the same version from its source package, optimised (about
# 25 CPU s on 2 cores; docs/build_and_ci.md). CMakeLists.txt uses it when present.
# Without it (no network for the source, no deb-src entry to derive) the build falls back to the
# system package, and CMake's "ofc: SUNDIALS ..." line says so.
if ! bash "$(dirname "$0")/build_sundials.sh"; then
  echo "install_deps: WARNING: the optimised SUNDIALS was not built (see above); the build will use the unoptimised system package" >&2
fi
