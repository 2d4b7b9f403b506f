#!/usr/bin/env bash
# Builds the simulator and runs the thesis' three deployment experiments in-process,
# writing metrics, logs and pictures under out/. Usage: scripts/demo.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out_root=${1:-out}

bash scripts/install-deps.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)" --target dfsim

for scenario in deployment_uniform deployment_static deployment_targets; do
  build/bin/dfsim run "scenarios/${scenario}.toml" --out "${out_root}/${scenario}"
done
echo
echo "Pictures and logs:"
for scenario in deployment_uniform deployment_static deployment_targets; do
  echo "  ${out_root}/${scenario}/  (xi.png, pair_distances.png, trajectories.png, task_map_*.png, ctdf_*.png, metrics.csv, agents.csv, summary.json)"
done
