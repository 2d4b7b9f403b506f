#!/usr/bin/env bash
# Builds the simulator and runs the thesis experiments in-process (three deployment tasks,
# effective coverage with unlimited and 30 m range, persistent coverage), writing metrics, logs
# and pictures under out/. Usage: scripts/demo.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out_root=${1:-out}

bash scripts/install-deps.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)" --target dfsim

scenarios=(deployment_uniform deployment_static deployment_targets effective_coverage
           effective_coverage_rcom30 persistent_coverage)
for scenario in "${scenarios[@]}"; do
  build/bin/dfsim run "scenarios/${scenario}.toml" --out "${out_root}/${scenario}"
done
echo
echo "Pictures and logs:"
for scenario in "${scenarios[@]}"; do
  echo "  ${out_root}/${scenario}/  (xi.png, pair_distances.png, trajectories.png, task_map_*.png, ctdf_*.png, metrics.csv, agents.csv, summary.json; estimate_error.png for coverage tasks)"
done
