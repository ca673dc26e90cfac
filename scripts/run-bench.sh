#!/usr/bin/env bash
# make bench: run the benchmark executables on every bundled model (models/models.txt, one row per
# benchmark and model), record the JSON
# and a markdown table per executable under results/, and print the tables.
#   usage: scripts/run-bench.sh [BUILD_DIR]   (env: REPS=10, MIN_TIME=0.2, FILTER=regex)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
reps=${REPS:-10}
min_time=${MIN_TIME:-0.2}
filter=${FILTER:-.}
flags=$(grep -E '^CMAKE_CXX_FLAGS_RELEASE:' "$build/CMakeCache.txt" | cut -d= -f2-)
mkdir -p results
for exe in distance_bench dynamics_bench cycle_bench; do
  bin="$build/bin/$exe"
  [ -x "$bin" ] || continue
  name=${exe%_bench}
  cmd="$bin --benchmark_filter=$filter --benchmark_repetitions=$reps --benchmark_min_time=$min_time --benchmark_report_aggregates_only=true --benchmark_out=results/$name.json --benchmark_out_format=json"
  echo "== $cmd"
  $cmd > /dev/null
  python3 scripts/bench_table.py "results/$name.json" --command "$cmd" --flags "${flags}" > "results/$name.md"
  echo
  cat "results/$name.md"
  echo
done
