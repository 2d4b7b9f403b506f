#!/usr/bin/env bash
# Builds bench_can_latency and dfdrives in Release (private build directory) and runs them on
# vcan — natively where the kernel has CAN, otherwise inside user-mode Linux
# (docs/benchmarks.md, "Motor path on vcan").   Usage: scripts/bench-can-latency.sh [SAMPLES]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${DFCOV_BENCH_BUILD_DIR:-/tmp/build-bench}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DDFCOV_BUILD_HOST_SIM=ON >/dev/null
cmake --build "$build" --target bench_can_latency dfdrives -j "$(nproc)" >/dev/null
DFCOV_VCAN_COUNT=1 "$root/scripts/run-with-vcan.sh" \
  sh -c "\"$build/bin/bench_can_latency\" \"\${DFCOV_VCAN_PREFIX}0\" \"$build/bin/dfdrives\" ${1:-200}"
