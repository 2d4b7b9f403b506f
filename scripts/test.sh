#!/usr/bin/env bash
# Installs what is missing, then configures, builds and runs every test: natively (warnings as
# errors), under AddressSanitizer + UBSan, cross-built for aarch64 under qemu-aarch64-static,
# the threaded code under ThreadSanitizer, and the fuzz targets under libFuzzer for a fixed
# time each. Usage: scripts/test.sh [preset ...]  (default: host sanitize aarch64 tsan fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

presets=("$@")
[ "${#presets[@]}" -gt 0 ] || presets=(host sanitize aarch64 tsan fuzz)
jobs=$(nproc)

for preset in "${presets[@]}"; do
  echo "=== ${preset}: configure, build, test ==="
  cmake --preset "${preset}" >/dev/null
  cmake --build --preset "${preset}" -j "${jobs}"
  if [ "${preset}" = sanitize ]; then
    # AddressSanitizer cannot run inside user-mode Linux (its shadow memory needs the full
    # 47-bit address space a UML guest lacks), so the SocketCAN tests run in the host preset.
    echo "sanitize: tests labelled vcan/processes run in the host preset, not under ASan"
  fi
  ctest --preset "${preset}" -j "${jobs}"
done
echo "=== all presets passed: ${presets[*]} ==="
