#!/usr/bin/env bash
# Persistent-coverage sweep over the coverage gain β and the decay rate δ (thesis Figs 2.18–2.20):
# runs scenarios/persistent_coverage.toml with each pair and prints a Markdown table of the
# time-average of ξ and ξ/ξ0 over the second half of the run. Usage: scripts/sweep_persistent.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out_root=${1:-out/sweep_persistent}
[ -x build/bin/dfsim ] || { cmake --preset host >/dev/null && cmake --build --preset host --target dfsim; }
mkdir -p "${out_root}"

gains=(0.5 1.0 2.0)
decays=(-0.01 -0.02 -0.05)
header="| β \\ δ [1/s] |"
for decay in "${decays[@]}"; do header="${header} ${decay} |"; done
echo "${header}"
echo "|---|$(printf -- '---|%.0s' "${decays[@]}")"
for gain in "${gains[@]}"; do
  row="| ${gain} |"
  for decay in "${decays[@]}"; do
    name="beta${gain}_delta${decay}"
    scenario="${out_root}/${name}.toml"
    sed -e "s/^decay_rate_per_s = .*/decay_rate_per_s = ${decay}/" \
        -e "s/^gains = { coverage = 1.0,/gains = { coverage = ${gain},/" \
        -e "s/^task_map_times_s = .*/task_map_times_s = []/" \
        scenarios/persistent_coverage.toml > "${scenario}"
    build/bin/dfsim run "${scenario}" --out "${out_root}/${name}" --quiet >/dev/null
    half=$(awk -F, 'NR==1{next} {t[NR]=$1; x[NR]=$2; xn[NR]=$3; last=NR}
                    END {h=t[last]/2; for (i=2;i<=last;i++) if (t[i]>=h) {s+=x[i]; sn+=xn[i]; n++}
                         printf "%.0f (%.3f)", s/n, sn/n}' "${out_root}/${name}/metrics.csv")
    row="${row} ${half} |"
  done
  echo "${row}"
done
