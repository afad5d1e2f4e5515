#!/usr/bin/env bash
# Processor in the loop (docs/reference/export.md): the spacecraft's exported controller, float
# build, cross-compiled for 32-bit ARM (armhf) and run under qemu-arm on the trace of
# `ofc simulate`; its commands must stay within the float bound of docs/reference/export.md.
# Also the double build on ARM at the double tolerance, the code size (arm-linux-gnueabihf-size),
# the stack use (-fstack-usage) and the host time per step of the native builds.
# Usage: scripts/export_pil.sh OFC_BINARY [WORK_DIR]   (exit 77: toolchain absent, skipped)
set -euo pipefail
ofc=$1
src=$(cd "$(dirname "$0")/.." && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work"
for tool in arm-linux-gnueabihf-gcc arm-linux-gnueabihf-size qemu-arm; do
  if ! command -v "$tool" >/dev/null; then
    echo "export_pil: skipped: $tool is not installed (scripts/install_deps.sh installs gcc-arm-linux-gnueabihf and qemu-user)"
    exit 77
  fi
done
sysroot=/usr/arm-linux-gnueabihf
strict="-std=c99 -pedantic -Wall -Wextra -Werror -Wconversion -O2"
sc=$src/configs/spacecraft_output_feedback.json
"$ofc" simulate "$sc" -q --csv "$work/run.csv" --trace "$work/trace.csv"
for precision in float double; do
  out=$work/$precision
  "$ofc" export "$sc" --out "$out" --precision "$precision" -q
  arm-linux-gnueabihf-gcc $strict -fstack-usage -c "$out/ofc_controller.c" -o "$out/ofc_controller.o"
  arm-linux-gnueabihf-gcc $strict -I "$out" "$src/tests/export/replay.c" "$out/ofc_controller.o" -lm -o "$out/replay_arm"
  cc $strict -I "$out" "$src/tests/export/replay.c" "$out/ofc_controller.c" -lm -o "$out/replay_host"
  if [ "$precision" = float ]; then tol="1e-3 0.048"; else tol="1e-12 1e-12"; fi
  echo "== $precision on armhf (qemu-arm), tolerance rel abs = $tol"
  qemu-arm -L "$sysroot" "$out/replay_arm" "$work/trace.csv" $tol
  echo "== $precision on the host, 200 passes"
  "$out/replay_host" "$work/trace.csv" $tol 200
  echo "== $precision code size (armhf object: text data bss)"
  arm-linux-gnueabihf-size "$out/ofc_controller.o"
  echo "== $precision stack use per function (bytes, armhf)"
  sed 's/^.*://' "$out/ofc_controller.su"
done
# An arm: the UR5e (URDF) in operational space, its joint-list model, replayed under qemu-arm too
# (double at the double tolerance; float printed: no bound is derived for the arm), with code size,
# stack and the time per step under qemu (emulation on the host, not an ARM processor's time).
arm_sc=$src/configs/ur5e_operational_output_feedback.json
"$ofc" simulate "$arm_sc" -q --csv "$work/arm_run.csv" --trace "$work/arm_trace.csv"
for precision in double float; do
  out=$work/arm_$precision
  "$ofc" export "$arm_sc" --out "$out" --precision "$precision" -q
  arm-linux-gnueabihf-gcc $strict -fstack-usage -c "$out/ofc_controller.c" -o "$out/ofc_controller.o"
  arm-linux-gnueabihf-gcc $strict -I "$out" "$src/tests/export/replay.c" "$out/ofc_controller.o" -lm -o "$out/replay_arm"
  if [ "$precision" = double ]; then
    echo "== arm (UR5e, operational space) double on armhf (qemu-arm), tolerance rel abs = 1e-12 1e-12, 5 passes"
    qemu-arm -L "$sysroot" "$out/replay_arm" "$work/arm_trace.csv" 1e-12 1e-12 5
  else
    echo "== arm (UR5e, operational space) float on armhf (qemu-arm), differences from the double trace, 5 passes"
    qemu-arm -L "$sysroot" "$out/replay_arm" "$work/arm_trace.csv" 1 1e9 5
  fi
  echo "== arm $precision code size (armhf object: text data bss)"
  arm-linux-gnueabihf-size "$out/ofc_controller.o"
  echo "== arm $precision stack use per function (bytes, armhf)"
  sed 's/^.*://' "$out/ofc_controller.su"
done
