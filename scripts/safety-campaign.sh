#!/usr/bin/env bash
# The randomised safety campaign (docs/safety-campaign.md): N crowded random starts of mixed teams
# at full speed with radio delay and loss, each run in-process by `dfsim run`, then one table row
# per start and the distribution of the closest pairs. Exit status 1 if any pair came within r.
# Usage: scripts/safety-campaign.sh [N] [SEED]      (defaults: 100 starts, seed 1)
# Environment: BUILD (build folder, default build; built if dfsim or safety_campaign is missing),
#              OUT (default out/safety-campaign-<SEED>), JOBS (runs at once, default 1),
#              MODE=processes: every robot a dfagent over DDS (ideal actuation, so first-order teams
#              only; CYCLONEDDS_URI chooses the DDS configuration, e.g. the lossy one of
#              tests/campaign), DURATION_S: another run length than the files' 30 s.
set -euo pipefail
cd "$(dirname "$0")/.."

count="${1:-100}"
seed="${2:-1}"
build="${BUILD:-build}"
out="${OUT:-out/safety-campaign-${seed}}"
jobs="${JOBS:-1}"
mode="${MODE:-in-process}"
team=""
extra=()
if [ "${mode}" = processes ]; then
  team=first-order
  extra+=(--mode processes --actuation ideal)
fi
[ -z "${DURATION_S:-}" ] || extra+=(--set "time.duration_s=${DURATION_S}")

if [ ! -x "${build}/bin/dfsim" ] || [ ! -x "${build}/bin/safety_campaign" ]; then
  [ -f "${build}/CMakeCache.txt" ] || cmake -S . -B "${build}" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "${build}" --target dfsim safety_campaign
fi

rm -rf "${out}"
mkdir -p "${out}"
"${build}/bin/safety_campaign" generate "${seed}" "${count}" "${out}" ${team}

# Each start's own folder: start_NNN/ (summary.json, metrics.csv with every step, dfsim.log).
run_one() {
  local scenario="$1" dir="${1%.toml}"
  mkdir -p "${dir}"
  # shellcheck disable=SC2086 # EXTRA is a list of words
  "${DFSIM}" run "${scenario}" --out "${dir}" --quiet ${EXTRA} >"${dir}/dfsim.log" 2>&1 ||
    echo "dfsim failed on ${scenario} (see ${dir}/dfsim.log)" >&2
}
export -f run_one
export DFSIM="${build}/bin/dfsim"
export EXTRA="${extra[*]:-}"
start_s=$(date +%s)
find "${out}" -maxdepth 1 -name 'start_*.toml' | sort | xargs -P "${jobs}" -I{} bash -c 'run_one "$@"' _ {}
echo "${count} starts of seed ${seed} in $(( $(date +%s) - start_s )) s; runs in ${out}/" >&2

"${build}/bin/safety_campaign" report "${seed}" "${count}" "${out}" ${team} | tee "${out}/table.txt"
