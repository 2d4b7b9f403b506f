#!/usr/bin/env bash
# A long fuzzing campaign (docs/fuzzing.md): every fuzz target of the `fuzz` preset in turn,
# until it has executed RUNS inputs or spent SECONDS, whichever comes first. New inputs and any
# crash go to out/fuzz/<target>/, the statistics to out/fuzz/<target>.log and a table to stdout.
# Usage: scripts/fuzz-campaign.sh [--runs N] [--seconds S] [--timeout S] [--build DIR] [target ...]
# --timeout: the wall-clock seconds one input may take before libFuzzer calls it a hang (10). Raise
# it when the campaign shares the machine (run under nice, say): a starved process is slow, not hung.
set -euo pipefail
cd "$(dirname "$0")/.."

runs=10000000
seconds=7200
timeout=10
build=build-fuzz
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ "${#targets[@]}" -gt 0 ] || targets=(can_frames dds_samples agent_text scenario_text raster_csv)

if [ "${build}" = build-fuzz ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$(nproc)"
fi

mkdir -p out/fuzz
printf '%-14s %12s %10s %8s %s\n' target executions exec/s seconds result
for t in "${targets[@]}"; do
  work="out/fuzz/${t}"
  mkdir -p "${work}"
  start=$(date +%s)
  result=clean
  "${build}/bin/fuzz/fuzz_${t}" -runs="${runs}" -max_total_time="${seconds}" -timeout="${timeout}" -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="${work}/" "${work}" "tests/fuzz/corpus/${t}" >"out/fuzz/${t}.log" 2>&1 ||
    result="FAILED (see out/fuzz/${t}.log)"
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "out/fuzz/${t}.log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "out/fuzz/${t}.log")
  printf '%-14s %12s %10s %8s %s\n' "${t}" "${executions:-?}" "${rate:-?}" "$(( $(date +%s) - start ))" "${result}"
done
