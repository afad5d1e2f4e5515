#!/usr/bin/env bash
# Fails (exit 1) when a C++ file under src/, tests/, bench/ or fuzz/ is not formatted as
# .clang-format says (clang-format-14 --dry-run -Werror), naming each such file and its first
# differences; exit 0 when all are formatted. The CI's test suite runs it (ctest -R Format).
#   bash scripts/check_format.sh            check
#   bash scripts/check_format.sh --count    print how many lines clang-format would change, per file and in total
# The files are those git tracks (every *.cpp, *.hpp, *.h, *.c), or all of them under the four
# folders outside a git checkout. To format one file: clang-format-14 -i FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
cf=${CLANG_FORMAT:-clang-format-14}
command -v "$cf" > /dev/null || { echo "check_format: $cf not found (scripts/install_deps.sh installs clang-format-14)" >&2; exit 2; }
[ -f .clang-format ] || { echo "check_format: no .clang-format at the top of the tree" >&2; exit 2; }
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- 'src/*.cpp' 'src/*.hpp' 'src/*.h' 'src/*.c' 'tests/*.cpp' 'tests/*.hpp' 'tests/*.h' 'tests/*.c' \
                                      'bench/*.cpp' 'bench/*.hpp' 'fuzz/*.cpp' 'fuzz/*.hpp')
else
  mapfile -t files < <(find src tests bench fuzz -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.c' \) 2>/dev/null | sort)
fi
[ ${#files[@]} -gt 0 ] || { echo "check_format: no source files found" >&2; exit 2; }

if [ "${1:-}" = "--count" ]; then
  total=0
  for f in "${files[@]}"; do
    n=$("$cf" --style=file "$f" | diff "$f" - | grep -c '^<' || true)
    [ "$n" -eq 0 ] || echo "$n $f"
    total=$((total + n))
  done
  echo "check_format: $total lines of ${#files[@]} files would change"
  exit 0
fi

# One clang-format process over every file first (about 4x faster than one per file); only when
# it finds a difference, the per-file pass below names the files.
if "$cf" --style=file --dry-run -Werror "${files[@]}" > /dev/null 2>&1; then
  echo "check_format: all ${#files[@]} files formatted"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! "$cf" --style=file --dry-run -Werror "$f" > /dev/null 2>&1; then
    bad+=("$f")
    "$cf" --style=file "$f" | diff -u "$f" - | sed -n '1,12p' | sed 's/^/  /'
  fi
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} of ${#files[@]} files are not formatted (clang-format-14 -i FILE formats one):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: all ${#files[@]} files formatted"
