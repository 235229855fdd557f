#!/bin/bash
# A job array that sweeps --set values: line I of SWEEP_FILE (array index I, from 0) holds the --set
# overrides of run I, e.g. "kinematics.schedule[0].stroke_amplitude_deg=150 time.steps=400"; each run
# writes OUTPUT_BASE/run_I (with sweep.txt, its line) and restarts from its own newest snapshot if resubmitted.
#
#   sbatch --array=0-$(($(wc -l < sweep.txt) - 1)) --ntasks=2 scripts/cluster/sweep.sbatch CASE.yaml sweep.txt OUTPUT_BASE
#   (from the repository root, or with FREEFLIGHT_ROOT set)
#
# Collect the cycle means afterwards: scripts/cluster/collect_cycle_means.py OUTPUT_BASE/run_* --out sweep.csv
#SBATCH --job-name=freeflight-sweep
#SBATCH --signal=USR1@300
#SBATCH --output=freeflight-sweep-%A_%a.out
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-N [sbatch options] $0 CASE.yaml SWEEP_FILE OUTPUT_BASE" >&2
  exit 2
fi
case_file=$1; sweep=$2; base=$3
index=${SLURM_ARRAY_TASK_ID:?sweep.sbatch runs as a job array (sbatch --array=...)}
line=$(sed -n "$((index + 1))p" "$sweep")
if [ -z "$line" ]; then
  echo "sweep.sbatch: $sweep has no line $((index + 1)) for array index $index" >&2
  exit 2
fi
out="$base/run_$index"
mkdir -p "$out"
printf '%s\n' "$line" > "$out/sweep.txt"
sets=()
for kv in $line; do sets+=(--set "$kv"); done
root=${FREEFLIGHT_ROOT:-${SLURM_SUBMIT_DIR:-.}}
exec bash "$root/scripts/cluster/run.sbatch" "$case_file" "$out" "${sets[@]}"
