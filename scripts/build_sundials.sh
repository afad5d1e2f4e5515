#!/usr/bin/env bash
# Builds CVODE and ARKODE, the two SUNDIALS modules ofc uses, with optimisation from Debian's own
# source package, into .deps/sundials of this repository, which CMakeLists.txt finds before the
# system package (docs/build_and_ci.md, "SUNDIALS").
#
# Why: Debian 12's libsundials 6.4.1+dfsg1-3 is compiled without optimisation (its debian/rules
# hands CMake -DCMAKE_C_FLAGS=-fcommon and no build type, so every function is -O0 code;
# docs/studies/performance_limits.md). This script builds the same source, with Debian's patches,
# the same version as the installed libsundials-dev, as a CMake Release build (-O3), into static
# archives only: ofc links them into its programs, so that `ofc` loads two shared objects fewer
# at start-up (docs/studies/performance_limits.md, section 8). They are position-independent, as
# the Python module (src/python/) links the same library into a shared object. The binary package
# stays installed and is the fallback when .deps/sundials is absent.
#
#   bash scripts/build_sundials.sh           # idempotent: nothing to do when already built
#   OFC_SUNDIALS_FORCE=1 bash scripts/build_sundials.sh   # rebuild
#
# Needs: root or sudo the first time on a machine without a deb-src entry (it adds one, derived
# from the machine's own deb entry for the archive libsundials-dev comes from, in
# /etc/apt/sources.list.d/ofc-deb-src.sources), dpkg-dev (apt-get source unpacks with it) and
# cmake + a C compiler (scripts/install_deps.sh installs them and then calls this script).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
deps=$root/.deps
prefix=$deps/sundials
stamp=$prefix/ofc-build-stamp

version=$(dpkg-query -W -f='${Version}' libsundials-dev 2>/dev/null || true)
if [ -z "$version" ]; then
  echo "build_sundials: libsundials-dev is not installed (scripts/install_deps.sh installs it)" >&2
  exit 1
fi
# What the stamp records: a different version or different options rebuild, and so does a prefix
# of an older version of this script (shared libraries, no archives: its stamp differs).
modules="cvode arkode"
want="sundials $version Release modules: $modules libraries: static, position-independent flags: -fcommon"
if [ "${OFC_SUNDIALS_FORCE:-0}" != 1 ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] &&
   [ -f "$prefix/lib/libsundials_cvode.a" ] && [ -f "$prefix/lib/libsundials_arkode.a" ]; then
  echo "build_sundials: $prefix already holds $want"
  exit 0
fi

SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"

# --- A deb-src entry for the archive the binary package came from, when there is none. ---
# The archive: the first URI apt-cache policy lists for the installed version, with its suite and
# component ("500 URI SUITE/COMPONENT ARCH Packages"). The entry: the machine's own deb entry for
# that URI and suite, its options (Signed-By, ...) kept, with type deb-src. No host name is
# written here: everything is read from the machine's configuration.
# grep reads all of it (not -q): an early exit would SIGPIPE apt-cache, which pipefail reports as failure.
has_source() { apt-cache showsrc sundials 2>/dev/null | grep -x "Version: $version" > /dev/null; }
if ! has_source; then
  uri="" suite_comp=""
  read -r uri suite_comp < <(apt-cache policy libsundials-dev |
    awk -v v="$version" '($1 == "***" && $2 == v) || ($1 == v && NF == 2) {f = 1; next}
                         f && NF == 2 {f = 0} f && $2 ~ /:\/\// {print $2, $3; exit}') || true  # no line: caught below
  if [ -z "${uri:-}" ]; then
    echo "build_sundials: apt-cache policy names no archive for libsundials-dev $version" >&2
    exit 1
  fi
  suite=${suite_comp%%/*}
  comp=${suite_comp#*/}
  list=/etc/apt/sources.list.d/ofc-deb-src.sources
  entry=""
  # deb822 files (*.sources): the first stanza of type deb with this URI and suite, its Types,
  # Suites and Components narrowed to deb-src, this suite and this component.
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] && [ "$f" != "$list" ] || continue
    entry=$(awk -v uri="$uri" -v suite="$suite" -v comp="$comp" '
      function flush() {
        if (is_deb && has_uri && has_suite && !disabled && out == "") {
          out = "Types: deb-src\nURIs: " uri "\nSuites: " suite "\nComponents: " comp "\n" opts
        }
        is_deb = has_uri = has_suite = disabled = 0; opts = ""
      }
      /^[[:space:]]*$/ { flush(); next }
      /^#/ { next }
      {
        key = $1; sub(/:$/, "", key); val = $0; sub(/^[^:]*:[[:space:]]*/, "", val)
        n = split(val, w, /[[:space:]]+/)
        if (key == "Types") { for (i = 1; i <= n; i++) if (w[i] == "deb") is_deb = 1 }
        else if (key == "URIs") { for (i = 1; i <= n; i++) { u = w[i]; sub(/\/$/, "", u); if (u == uri) has_uri = 1 } }
        else if (key == "Suites") { for (i = 1; i <= n; i++) if (w[i] == suite) has_suite = 1 }
        else if (key == "Enabled") { if (tolower(val) == "no") disabled = 1 }
        else if (key != "Components") { opts = opts $0 "\n" }
      }
      END { flush(); printf "%s", out }' "$f")
    [ -n "$entry" ] && break
  done
  # One-line files (sources.list, *.list): "deb [options] URI suite components".
  if [ -z "$entry" ]; then
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] || continue
      line=$(awk -v uri="$uri" -v suite="$suite" '
        $1 == "deb" { o = ""; i = 2; if ($2 ~ /^\[/) { while (i <= NF) { o = o " " $i; if ($i ~ /\]$/) { i++; break } i++ } }
                      u = $i; sub(/\/$/, "", u); if (u == uri && $(i + 1) == suite) { print o; exit } }' "$f")
      if [ -n "$line" ] || awk -v uri="$uri" '$1 == "deb" && index($0, uri) {f = 1} END {exit !f}' "$f"; then
        # Options of a one-line entry ([signed-by=...]) become deb822 fields.
        entry="Types: deb-src
URIs: $uri
Suites: $suite
Components: $comp
"
        signed=$(printf '%s' "$line" | sed -n -E 's/.*signed-by=([^] ]+).*/\1/p')
        [ -n "$signed" ] && entry="${entry}Signed-By: $signed
"
        break
      fi
    done
  fi
  if [ -z "$entry" ]; then
    echo "build_sundials: no deb entry for $uri $suite in /etc/apt/sources.list{,.d}; add a deb-src line for it" >&2
    exit 1
  fi
  echo "build_sundials: adding $list (deb-src for $uri $suite $comp, derived from this machine's deb entry)"
  printf '# Added by ofc scripts/build_sundials.sh: the source of the installed libsundials-dev.\n%s' "$entry" |
    $SUDO tee "$list" > /dev/null
  $SUDO apt-get update -qq
  if ! has_source; then
    echo "build_sundials: apt knows no source package sundials $version after adding $list" >&2
    exit 1
  fi
fi

# apt-get source unpacks with dpkg-source (dpkg-dev).
if ! dpkg-query -W -f='${Status}' dpkg-dev 2>/dev/null | grep -q "install ok installed"; then
  $SUDO apt-get install -y -qq --no-install-recommends dpkg-dev
fi

# --- Fetch, unpack (Debian's patches applied), build, install. ---
work=$deps/work
rm -rf "$work" "$prefix"
mkdir -p "$work"
(cd "$work" && apt-get source -qq "sundials=$version" > apt-source.log 2>&1) || {
  cat "$work/apt-source.log" >&2; echo "build_sundials: apt-get source sundials=$version failed" >&2; exit 1; }
src=$(find "$work" -mindepth 1 -maxdepth 1 -type d -name 'sundials-*' | head -1)
[ -n "$src" ] || { echo "build_sundials: apt-get source unpacked no sundials-* folder in $work" >&2; exit 1; }
# As Debian configures it (double precision, 64-bit indices, -fcommon), but as a Release build,
# only CVODE and ARKODE, static position-independent archives (no shared libraries: nothing
# links them), no examples, no MPI, no Fortran interface. The archives are the same bytes on
# every build of the same version (ar's deterministic mode, Debian's default; no debug
# information, so no build path in them): docs/build_and_ci.md.
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS=-fcommon \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib \
  -DBUILD_CVODE=ON -DBUILD_ARKODE=ON -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF \
  -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
  -DSUNDIALS_PRECISION=double -DSUNDIALS_INDEX_SIZE=64 \
  -DENABLE_MPI=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF \
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF > "$work/configure.log" 2>&1 || {
  tail -30 "$work/configure.log" >&2; echo "build_sundials: configuring $src failed" >&2; exit 1; }
cmake --build "$work/build" -j"$(nproc)" > "$work/build.log" 2>&1 || {
  tail -30 "$work/build.log" >&2; echo "build_sundials: building $src failed" >&2; exit 1; }
cmake --install "$work/build" > "$work/install.log" 2>&1 || {
  tail -30 "$work/install.log" >&2; echo "build_sundials: installing into $prefix failed" >&2; exit 1; }
echo "$want" > "$stamp"
rm -rf "$work"
echo "build_sundials: installed $want into $prefix"
