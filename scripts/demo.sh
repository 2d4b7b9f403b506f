#!/usr/bin/env bash
# The product's main job, then the thesis experiments:
#  1. effective coverage with every robot a real firmware process (dfagent) talking DDS to its
#     neighbours and CAN to its emulated motor drives, the simulator playing the world in
#     lockstep (`dfsim --mode processes`; inside user-mode Linux when this kernel has no CAN);
#  2. the thesis experiments in-process (three deployment tasks, effective coverage with
#     unlimited and 30 m range, persistent coverage).
# Writes metrics, logs and pictures under OUT_DIR (default out/).   Usage: scripts/demo.sh [OUT_DIR]
#
# Step 1 runs the thesis effective-coverage scenario (5 agents, 100 m square, 400 s simulated).
# Inside user-mode Linux every system call is ~30× dearer than natively and that run takes
# about 2 minutes on a 2-core machine (docs/benchmarks.md); DFCOV_DEMO_PROCESS_SCENARIO picks
# another scenario, e.g. scenarios/effective_coverage_small.toml (3 agents, 16 s, ~20 s).
set -euo pipefail
cd "$(dirname "$0")/.."
out_root=${1:-out}
process_scenario=${DFCOV_DEMO_PROCESS_SCENARIO:-scenarios/effective_coverage.toml}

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
echo "metrics.csv, agents.csv, summary.json; estimate_error.png for coverage tasks run in-process):"
echo "  ${process_out}/  (process mode; agents/agent_<id>.log and .toml: each robot's log and file)"
for scenario in "${scenarios[@]}"; do
  echo "  ${out_root}/${scenario}/"
done
