#!/usr/bin/env bash
# Builds bench_in_process in Release in a private build directory and runs it, in the same
# invocation, next to the numpy baseline (benchmarks/baseline/effective_numpy.py) on the same
# scenario, period and number of steps; prints µs per team step of each, the ratio, and both ξ/ξ0.
#
#   scripts/bench-baseline.sh                    the thesis effective-coverage run at 10 ms, 10,000 steps
#   scripts/bench-baseline.sh --callgrind        adds instructions per team step of the C++ run
#                                                (valgrind: a run of one step and one of all,
#                                                the difference over the steps; minutes)
#   options: --scenario FILE (default scenarios/effective_coverage.toml), --period-s T (default
#   0.01), --steps N (default 10000), --repetitions N (default 3: C++ and numpy run alternately
#   N times each, medians reported), -h/--help.
#
# Environment: DFCOV_BENCH_BUILD_DIR (default /tmp/build-bench), DFCOV_BENCH_OUT_DIR (default
# <build>/results), DFCOV_BENCH_JOBS (parallel build jobs, default ninja's), DFCOV_PYTHON (the
# interpreter of the baseline; default the first of python3, /usr/bin/python3 that has numpy).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${DFCOV_BENCH_BUILD_DIR:-/tmp/build-bench}
out=${DFCOV_BENCH_OUT_DIR:-$build/results}
scenario=$root/scenarios/effective_coverage.toml
period=0.01
steps=10000
repetitions=3
callgrind=no
while [ $# -gt 0 ]; do
  case "$1" in
    --callgrind) callgrind=yes ;;
    --scenario) scenario=$(realpath "${2:?--scenario needs a file}"); shift ;;
    --period-s) period=${2:?--period-s needs a value}; shift ;;
    --steps) steps=${2:?--steps needs a value}; shift ;;
    --repetitions) repetitions=${2:?--repetitions needs a value}; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "unknown option: $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
case "$repetitions" in ''|*[!0-9]*|0) echo "--repetitions must be a positive integer" >&2; exit 2 ;; esac

python=${DFCOV_PYTHON:-}
if [ -z "$python" ]; then
  for candidate in python3 /usr/bin/python3; do
    if command -v "$candidate" >/dev/null && "$candidate" -c 'import numpy, tomllib' 2>/dev/null; then
      python=$candidate
      break
    fi
  done
fi
[ -n "$python" ] || { echo "no python3 with numpy and tomllib (apt-get install python3-numpy)" >&2; exit 1; }

jobs=()
[ -n "${DFCOV_BENCH_JOBS:-}" ] && jobs=(-j "$DFCOV_BENCH_JOBS")
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DDFCOV_BUILD_HOST_SIM=ON -DBUILD_TESTING=OFF -DDFCOV_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" --target bench_in_process "${jobs[@]}"
bench=$build/bin/bench_in_process
baseline=$root/benchmarks/baseline/effective_numpy.py
mkdir -p "$out"

# shellcheck source=lib/bench-machine.sh
source "$root/scripts/lib/bench-machine.sh"
{
  bench_machine_lines "$root" "$build" common firmware host_sim benchmarks
  echo "python:    $("$python" -c 'import sys, numpy; print("%s %s, numpy %s" % (sys.executable, sys.version.split()[0], numpy.__version__))')"
  echo "run:       $scenario, period $period s, $steps steps, $repetitions repetitions each"
  echo "load:      $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) before the run"
} | tee "$out/machine.txt"

# Alternate the two programs, so a change of the machine's load hits both alike.
rm -f "$out/in_process.jsonl" "$out/numpy.jsonl"
for ((r = 1; r <= repetitions; ++r)); do
  "$bench" "$scenario" --period-s "$period" --steps "$steps" --json >>"$out/in_process.jsonl"
  "$python" "$baseline" --scenario "$scenario" --period-s "$period" --steps "$steps" --json >>"$out/numpy.jsonl"
done
echo "load:      $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) after the run" | tee -a "$out/machine.txt"

ir_per_step=""
if [ "$callgrind" = yes ]; then
  command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 1; }
  # Nothing is instrumented before the run starts (loading the scenario runs natively) and
  # nothing is collected outside it: bench_in_process brackets run_in_process and dumps once.
  # That call includes building the team, so a run of one step is measured too and taken off.
  callgrind_total() {  # callgrind_total STEPS: total Ir of the bracketed run of STEPS steps
    rm -f "$out"/callgrind.out*
    valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no \
      --callgrind-out-file="$out/callgrind.out" \
      "$bench" "$scenario" --period-s "$period" --steps "$1" --callgrind >"$out/callgrind.log" 2>&1 ||
      { tail -n 20 "$out/callgrind.log" >&2; return 1; }
    for dump in "$out"/callgrind.out*; do
      name=$(sed -n 's/^desc: Trigger: Client Request: //p' "$dump")
      [ "$name" = "bench_in_process/steps:$1" ] || continue
      sed -n 's/^\(summary\|totals\): *//p' "$dump" | head -n1
      return 0
    done
    echo "no callgrind dump of the run in $out" >&2
    return 1
  }
  [ "$steps" -ge 2 ] || { echo "--callgrind needs --steps of at least 2" >&2; exit 2; }
  one=$(callgrind_total 1) || exit 1
  all=$(callgrind_total "$steps") || exit 1
  ir_per_step=$(echo "($all - $one) / ($steps - 1)" | bc -l)
fi

"$python" - "$out" "$ir_per_step" <<'EOF' | tee "$out/baseline.txt"
import json, statistics, sys
out, ir = sys.argv[1], sys.argv[2]
def load(name):
    with open("%s/%s.jsonl" % (out, name)) as f:
        return [json.loads(line) for line in f if line.strip()]
cpp, py = load("in_process"), load("numpy")
def med(runs, key):
    return statistics.median(r[key] for r in runs)
def fmt(v, f="%.4f"):
    return "-" if v is None else f % v
c_us, p_us = med(cpp, "us_per_step"), med(py, "us_per_step")
rows = [
    ("us / team step (median)", "%.1f" % c_us, "%.1f" % p_us),
    ("us / team step (all runs)", " ".join("%.0f" % r["us_per_step"] for r in cpp),
     " ".join("%.0f" % r["us_per_step"] for r in py)),
    ("xi/xi0 at 25 s", fmt(cpp[0]["xi_norm_25s"]), fmt(py[0]["xi_norm_25s"])),
    ("xi/xi0 at the end", fmt(cpp[0]["xi_norm_final"]), fmt(py[0]["xi_norm_final"])),
]
if ir:
    rows.append(("Ir / team step (callgrind)", "%.3f M" % (float(ir) / 1e6), "-"))
print("%d steps of %g s (%g s simulated), %d agents" %
      (cpp[0]["steps"], cpp[0]["period_s"], cpp[0]["simulated_s"], cpp[0]["agents"]))
wa = max([len("C++ in-process")] + [len(a) for _, a, _ in rows])
wb = max([len("numpy baseline")] + [len(b) for _, _, b in rows])
print("%-28s  %*s  %*s" % ("", wa, "C++ in-process", wb, "numpy baseline"))
for name, a, b in rows:
    print("%-28s  %*s  %*s" % (name, wa, a, wb, b))
print("ratio C++ / numpy (time per step): %.2f" % (c_us / p_us))
EOF
