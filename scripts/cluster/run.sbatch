#!/bin/bash
# One freeflight run as a SLURM job; continues from the newest snapshot of its output folder when there
# is one, so the same script serves the first job and every job of a restart chain (chain.sh).
#
#   sbatch --ntasks=4 --time=04:00:00 scripts/cluster/run.sbatch CASE.yaml OUTPUT_DIR [freeflight options...]
#
# (from the repository root; FREEFLIGHT=path overrides the executable, FREEFLIGHT_LAUNCHER the launcher,
# srun by default)
#
# SLURM sends SIGUSR1 to the job's steps five minutes before the time limit (--signal below): freeflight
# finishes its step, writes a snapshot and exits 0, and the next job of the chain continues from it.
#SBATCH --job-name=freeflight
#SBATCH --signal=USR1@300
#SBATCH --output=freeflight-%j.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch [sbatch options] $0 CASE.yaml OUTPUT_DIR [freeflight options...]" >&2
  exit 2
fi
case_file=$1; out=$2; shift 2
# SLURM runs a copy of this script: the repository is FREEFLIGHT_ROOT (chain.sh sets it) or the folder
# the job was submitted from.
root=${FREEFLIGHT_ROOT:-${SLURM_SUBMIT_DIR:-.}}
freeflight=${FREEFLIGHT:-$root/build/bin/freeflight}
[ -x "$freeflight" ] || { echo "run.sbatch: no freeflight executable at $freeflight (set FREEFLIGHT or FREEFLIGHT_ROOT)" >&2; exit 2; }
launcher=${FREEFLIGHT_LAUNCHER-srun}  # set but empty: run freeflight directly
restart=()
# The newest snapshot is the index's last entry (snapshots/index.csv lists this run's own, in step order; a file
# an older run left beside them is not in it).
newest=$(awk -F, '$1 ~ /^[0-9]+$/ { f = $3 } END { if (f != "") print f }' "$out/snapshots/index.csv" 2>/dev/null || true)
[ -n "$newest" ] && newest=$out/snapshots/$newest
args=()
if [ -n "$newest" ]; then
  # The run's own newest snapshot replaces a --restart given for its first job (a tethered snapshot).
  restart=(--restart "$newest")
  while [ $# -gt 0 ]; do
    case $1 in
      --restart) shift 2 ;;
      --restart=*) shift ;;
      *) args+=("$1"); shift ;;
    esac
  done
  echo "run.sbatch: continuing $out from $newest"
else
  args=("$@")
  echo "run.sbatch: starting $out"
fi
set -- "${args[@]+"${args[@]}"}"
# The launcher runs as a child: a signal to this script (sbatch --signal=B:USR1@..., scancel --signal)
# is passed on to it, and a chain job that finds the run complete ends with 0.
errors=$(mktemp)
trap 'rm -f "$errors"' EXIT
$launcher "$freeflight" "$case_file" --output "$out" "${restart[@]}" "$@" 2> "$errors" &
child=$!
trap 'kill -USR1 "$child" 2>/dev/null' USR1
trap 'kill -TERM "$child" 2>/dev/null' TERM
code=0
while true; do
  wait "$child" && code=0 || code=$?
  kill -0 "$child" 2>/dev/null || break
done
cat "$errors" >&2
if [ "$code" -eq 2 ] && grep -q "nothing to continue" "$errors"; then
  echo "run.sbatch: $out is complete (its newest snapshot is the run's end); nothing to do"
  exit 0
fi
exit "$code"
