#!/bin/bash
# Submits a restart chain: JOBS jobs of run.sbatch one after another (--dependency=afterok), each
# continuing from the newest snapshot the previous one left. A chain whose run is done ends at once:
# its later jobs restart from the final snapshot and have no steps left.
#
#   scripts/cluster/chain.sh [--jobs K] [--ranks N] [--time HH:MM:SS] [--sbatch-option OPT]... \
#                            CASE.yaml OUTPUT_DIR [freeflight options...]
# e.g. scripts/cluster/chain.sh --jobs 6 --ranks 8 --time 12:00:00 cases/drosophila/tethered.yaml runs/tethered
set -euo pipefail
jobs=2; ranks=1; time_limit=""; extra=()
usage() { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --jobs) jobs=${2:?--jobs needs a count}; shift 2 ;;
    --ranks) ranks=${2:?--ranks needs a count}; shift 2 ;;
    --time) time_limit=${2:?--time needs HH:MM:SS}; shift 2 ;;
    --sbatch-option) extra+=("${2:?--sbatch-option needs a value}"); shift 2 ;;
    -h|--help) usage ;;
    --*) echo "chain.sh: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -ge 2 ] || usage
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "chain.sh: --jobs must be a positive integer, not '$jobs'" >&2; exit 2; }
[[ $ranks =~ ^[1-9][0-9]*$ ]] || { echo "chain.sh: --ranks must be a positive integer, not '$ranks'" >&2; exit 2; }
[ -f "$1" ] || { echo "chain.sh: no case file '$1'" >&2; exit 2; }
here=$(dirname "$(readlink -f "$0")")
root=$(readlink -f "$here/../..")
sbatch=${SBATCH:-sbatch}
opts=(--ntasks="$ranks" --export=ALL,FREEFLIGHT_ROOT="$root" "${extra[@]}")
[ -n "$time_limit" ] && opts+=(--time="$time_limit")
previous=""
for ((n = 1; n <= jobs; n++)); do
  dep=()
  [ -n "$previous" ] && dep=(--dependency=afterok:"$previous")
  id=$("$sbatch" --parsable "${opts[@]}" "${dep[@]}" "$here/run.sbatch" "$@")
  id=${id%%;*}
  echo "chain.sh: job $n of $jobs: $id${previous:+ (after $previous)}"
  previous=$id
done
