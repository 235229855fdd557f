#!/usr/bin/env bash
# Runs bench_flow_throughput at 1 and 2 ranks and prints the parallel efficiency (of the medians).
#   bench/flow_throughput.sh [build_dir=build] [points_per_side=64] [subiterations=100] [runs=3]
set -euo pipefail
build=${1:-build}; n=${2:-64}; s=${3:-100}; runs=${4:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "cores: $(nproc)"
lines=()
for r in 1 2; do
  out=$(mpiexec -n "$r" --oversubscribe "$build/bin/bench_flow_throughput" "$n" "$s" "$runs")
  echo "$out" | grep -v '^flow_throughput'
  lines+=("$(echo "$out" | grep '^flow_throughput')")
done
rate() { echo "$1" | sed 's/.*core=\([^ ]*\).*/\1/'; }
r1=$(rate "${lines[0]}"); r2=$(rate "${lines[1]}")
echo "parallel efficiency at 2 ranks: $(awk -v a="$r1" -v b="$r2" 'BEGIN { printf "%.1f%%", 100 * b / a }')"
printf '%s\n' "${lines[@]}"
