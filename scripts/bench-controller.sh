#!/usr/bin/env bash
# Builds bench_controller in Release in a private build directory and runs it
# (docs/benchmarks.md, "Controller tick (in-process)").
#
#   scripts/bench-controller.sh                 wall-clock figures: 5 repetitions, aggregates
#   scripts/bench-controller.sh --callgrind     instructions per tick under valgrind (repeatable;
#                                               by default only the benchmarks that support it)
#   scripts/bench-controller.sh [...] -- ARGS   extra arguments for bench_controller, e.g.
#                                               -- --benchmark_filter='BM_AgentTick/'
#
# Environment: DFCOV_BENCH_BUILD_DIR (default /tmp/build-bench), DFCOV_BENCH_OUT_DIR (default
# <build>/results), DFCOV_BENCH_ITERATIONS (callgrind iterations per benchmark, default 64 = one
# pose cycle; keep it a multiple of 64 so the average covers whole cycles).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${DFCOV_BENCH_BUILD_DIR:-/tmp/build-bench}
out=${DFCOV_BENCH_OUT_DIR:-$build/results}
iterations=${DFCOV_BENCH_ITERATIONS:-64}
mode=time
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --callgrind) mode=callgrind ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "unknown option: $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DDFCOV_BUILD_HOST_SIM=OFF -DBUILD_TESTING=OFF -DDFCOV_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" --target bench_controller
bench=$build/bin/bench_controller
mkdir -p "$out"

# shellcheck source=lib/bench-machine.sh
source "$root/scripts/lib/bench-machine.sh"
{
  bench_machine_lines "$root" "$build" common firmware
  echo "load:      $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) before the run"
} | tee "$out/machine.txt"

if [ "$mode" = time ]; then
  # The machine may be shared: read the medians, and the _cv rows to see how noisy a run was.
  "$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/bench_controller.json" --benchmark_out_format=json \
    "${extra[@]}" | tee "$out/bench_controller.txt"
  exit 0
fi

command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 1; }
rm -f "$out"/callgrind.out.*
# Only the benchmarks of bench_controller.cpp bracket their loops for callgrind (and honour
# --dfcov_fixed_iterations); the others would run for seconds under valgrind and dump nothing.
if [ ${#extra[@]} -eq 0 ]; then
  extra=(--benchmark_filter='^BM_(AgentTick|AgentTickSinusoid|FovAgentTick|TeamStep)/')
fi
# Nothing is collected outside the benchmarks' timed loops: the program brackets each loop
# with callgrind client requests and dumps once per benchmark.
valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out/callgrind.out" \
  "$bench" --dfcov_fixed_iterations="$iterations" "${extra[@]}" >"$out/callgrind.log" 2>&1 ||
  { tail -n 20 "$out/callgrind.log" >&2; exit 1; }
printf '%-52s %14s\n' "benchmark" "Ir/iteration" | tee "$out/callgrind.txt"
for dump in "$out"/callgrind.out*; do
  name=$(sed -n 's/^desc: Trigger: Client Request: //p' "$dump")
  [ -n "$name" ] || continue
  total=$(sed -n 's/^\(summary\|totals\): *//p' "$dump" | head -n1)
  n=${name##*/iterations:}
  printf '%-52s %14.0f\n' "${name%/iterations:*}" "$(echo "$total / $n" | bc -l)"
done | sort | tee -a "$out/callgrind.txt"
