#!/usr/bin/env bash
# Runs bench_flow_throughput at 1 and 2 ranks and prints the parallel efficiency.
#   bench/flow_throughput.sh [build_dir=build] [points_per_side=64] [subiterations=10]
set -euo pipefail
build=${1:-build}; n=${2:-64}; s=${3:-10}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "cores: $(nproc)"
lines=()
for r in 1 2; do
  out=$(mpiexec -n "$r" --oversubscribe "$build/bin/bench_flow_throughput" "$n" "$s")
  echo "$out" | grep -v '^flow_throughput'
  lines+=("$(echo "$out" | grep '^flow_throughput')")
done
r1=$(echo "${lines[0]}" | sed 's/.*core=//'); r2=$(echo "${lines[1]}" | sed 's/.*core=//')
echo "parallel efficiency at 2 ranks: $(awk -v a="$r1" -v b="$r2" 'BEGIN { printf "%.1f%%", 100 * b / a }')"
printf '%s\n' "${lines[@]}"
