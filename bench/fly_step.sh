#!/usr/bin/env bash
# Runs bench_fly_step at 1 and 2 ranks, RUNS times each alternating (the machine's speed drifts), and
# prints every line, the median seconds per step of each rank count, the parallel efficiency and the
# minutes a wingbeat (400 steps) takes.
#   bench/fly_step.sh [build_dir=build] [runs=3] [bench_fly_step options, e.g. --from SNAPSHOT --steps 4]
set -euo pipefail
build=${1:-build}; runs=${2:-3}; shift $(( $# >= 2 ? 2 : $# ))
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
declare -A seconds
for ((k = 1; k <= runs; k++)); do
  for r in 1 2; do
    line=$(mpiexec -n "$r" --oversubscribe "$build/bin/bench_fly_step" "$@" | grep '^fly_step')
    echo "$line"
    seconds[$r]+="$(echo "$line" | sed 's/.*seconds_per_step=\([^ ]*\).*/\1/') "
  done
done
median() { tr ' ' '\n' <<<"$1" | grep . | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
m1=$(median "${seconds[1]}"); m2=$(median "${seconds[2]}")
awk -v a="$m1" -v b="$m2" 'BEGIN {
  printf "median seconds per step: 1 rank %.3f, 2 ranks %.3f; parallel efficiency at 2 ranks %.1f%%\n", a, b, 100 * a / (2 * b)
  printf "one wingbeat (400 steps): %.1f min on 1 core, %.1f min on 2\n", 400 * a / 60, 400 * b / 60 }'
