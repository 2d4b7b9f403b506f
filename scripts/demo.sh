#!/usr/bin/env bash
# The product's main job, then the thesis experiments:
#  1. effective coverage with every robot a real firmware process (dfagent) talking DDS to its
#     neighbours and CAN to its emulated motor drives, the simulator playing the world in
#     lockstep (`dfsim --mode processes`; inside user-mode Linux when this kernel has no CAN);
#  2. the thesis experiments in-process (three deployment tasks, effective coverage with
#     unlimited and 30 m range, persistent coverage).
# Writes metrics, logs and pictures under OUT_DIR (default out/).   Usage: scripts/demo.sh [OUT_DIR]
#
# Step 1 runs a reduced effective-coverage scenario (3 agents, 24 m square, 16 s): under
# user-mode Linux every system call is ~100× dearer and the full thesis scenario (5 agents,
# 400 s) takes hours in process mode there; DFCOV_DEMO_PROCESS_SCENARIO picks another one.
set -euo pipefail
cd "$(dirname "$0")/.."
out_root=${1:-out}
process_scenario=${DFCOV_DEMO_PROCESS_SCENARIO:-scenarios/effective_coverage_small.toml}

bash scripts/install-deps.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)" --target dfsim dfagent

process_out="${out_root}/$(basename "${process_scenario}" .toml)_processes"
echo "=== ${process_scenario}: one dfagent process per robot (progress: simulated time, wall time, real-time factor) ==="
build/bin/dfsim run "${process_scenario}" --out "${process_out}" --mode processes

scenarios=(deployment_uniform deployment_static deployment_targets effective_coverage
           effective_coverage_rcom30 persistent_coverage)
for scenario in "${scenarios[@]}"; do
  echo "=== ${scenario} (in-process) ==="
  build/bin/dfsim run "scenarios/${scenario}.toml" --out "${out_root}/${scenario}"
done
echo
echo "Pictures and logs (xi.png, pair_distances.png, trajectories.png, task_map_*.png, ctdf_*.png,"
echo "metrics.csv, agents.csv, summary.json; estimate_error.png for coverage tasks):"
echo "  ${process_out}/  (process mode; agents/agent_<id>.log and .toml: each robot's log and file)"
for scenario in "${scenarios[@]}"; do
  echo "  ${out_root}/${scenario}/"
done
