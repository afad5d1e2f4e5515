#!/usr/bin/env bash
# What `ofc --version` costs against a trivial C++ program's start-up
# (docs/studies/performance_limits.md, section 8):
#   bash scripts/startup_cost.sh [OFC] [RUNS]      # OFC default build/ofc, RUNS default 100
# Prints, for both: callgrind instructions of the whole process, of the dynamic loader
# (_dl_start) and of main; the relocations and the shared objects (LD_DEBUG=statistics, ldd);
# perf stat's task-clock and page faults over RUNS runs (CPU times depend on the machine's load:
# pair them, as this script does, back to back).
set -euo pipefail
cd "$(dirname "$0")/.."
ofc=$(realpath "${1:-build/ofc}")
runs=${2:-100}
work=$(mktemp -d "${TMPDIR:-/tmp}/ofc_startup.XXXXXX")
trap 'rm -rf "$work"' EXIT
# The trivial program: what any C++ program that prints one line with iostream costs.
printf '#include <iostream>\nint main() { std::cout << "ofc 0.0.0\\n"; }\n' > "$work/trivial.cpp"
c++ -O2 -o "$work/trivial" "$work/trivial.cpp"
for prog in "$work/trivial" "$ofc"; do
  name=$([ "$prog" = "$ofc" ] && echo "ofc --version" || echo "trivial")
  valgrind --tool=callgrind --callgrind-out-file="$work/cg" "$prog" --version > /dev/null 2> "$work/vg"
  total=$(sed -n -E 's/.*Collected : ([0-9]+).*/\1/p' "$work/vg")
  annotated=$(callgrind_annotate --inclusive=yes "$work/cg" 2> /dev/null)
  loader=$(awk '/rtld.c:_dl_start / {print $1; exit}' <<< "$annotated")
  main_ir=$(awk '/\?\?\?:main / {print $1; exit}' <<< "$annotated")
  relocs=$(LD_DEBUG=statistics "$prog" --version 2>&1 > /dev/null | awk '/final number of relocations:/ {print $NF; exit}')
  objects=$(ldd "$prog" | grep -c -v 'linux-vdso')
  perf_line="(no perf: linux-perf is not installed)"
  if command -v perf > /dev/null; then
    perf_line=$(perf stat -r "$runs" -e task-clock,page-faults "$prog" --version 2>&1 > /dev/null |
      awk -v n="$runs" '/task-clock/ {tc = $1} /page-faults/ {pf = $1} END {printf "task-clock %s ms, page faults %s (mean of %s)", tc, pf, n}')
  fi
  echo "$name: instructions $total (loader ${loader:-?}, main ${main_ir:-?}), relocations $relocs, shared objects $objects, $perf_line"
done
