#!/usr/bin/env bash
# The paper's flight end to end (Maeda et al.; issue 17): the tethered phase (5 cycles), then Case 1 and
# Case 2 restarted from its t/T = 5 snapshot (to t/T = 12), then Figs. 6-8 (scripts/plot_paper.py).
#
#   scripts/run-paper.sh [--ranks N] [--coarse] [--model cfd|quasi_steady] [--out DIR] [--figures DIR]
#
#   --ranks N     MPI ranks of every run (default 1; the answer is the same bits at any count)
#   --coarse      the demonstration grids and 8 steps per cycle: minutes, a software check, not physics
#   --model M     cfd (default) or quasi_steady (the blade-element model: seconds; no Fig. 8)
#   --out DIR     where the three runs go (default output/paper)
#   --figures DIR where the figures and reduced CSVs go (default DIR/figures)
#
# Run it again to continue: a stage whose last snapshot exists is skipped, one with snapshots continues
# from its newest (a chain that outlives a session or a batch job). Snapshots every cycle, all kept.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ranks=1; coarse=0; model=cfd; out=output/paper; figures=""
while [ $# -gt 0 ]; do
  case "$1" in
    --ranks) ranks=$2; shift 2 ;;
    --coarse) coarse=1; shift ;;
    --model) model=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --figures) figures=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "run-paper.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$model" in cfd|quasi_steady) ;; *) echo "run-paper.sh: --model must be cfd or quasi_steady, not '$model'" >&2; exit 2 ;; esac
[[ "$ranks" =~ ^[1-9][0-9]*$ ]] || { echo "run-paper.sh: --ranks needs a positive integer, not '$ranks'" >&2; exit 2; }
figures=${figures:-$out/figures}
ff=${FREEFLIGHT:-$root/build/bin/freeflight}
[ -x "$ff" ] || { echo "run-paper.sh: no executable $ff (scripts/build.sh builds it)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
launch=("$ff")
[ "$ranks" -gt 1 ] && launch=(mpiexec --oversubscribe -n "$ranks" "$ff")
opts=(--set dynamics.aerodynamics="$model" --set output.snapshots.every_cycles=1 --set output.snapshots.keep=1000)
spc=400
if [ "$coarse" = 1 ]; then
  spc=8
  opts+=(--set time.steps_per_cycle=8 --set flow.max_subiterations=5 --set 'grid.blocks[0].dims=[25,30,21]'
         --set 'grid.blocks[1].dims=[17,17,7]' --set 'grid.blocks[2].dims=[17,19,9]' --set 'grid.blocks[3].dims=[17,19,9]')
fi
snap() { printf '%s/snapshots/snapshot_%08d.h5' "$1" "$2"; }
# A stage's newest snapshot: the last entry of its snapshots/index.csv (the run's own, in step order).
newest() {
  local f
  f=$(awk -F, '$1 ~ /^[0-9]+$/ { f = $3 } END { if (f != "") print f }' "$1/snapshots/index.csv" 2>/dev/null || true)
  [ -n "$f" ] && echo "$1/snapshots/$f" || true
}

# stage NAME CASE LAST_STEP [START_SNAPSHOT]: run or continue one stage into $out/NAME.
stage() {
  local name=$1 case=$2 last=$3 start=${4:-} dir=$out/$1 from
  if [ -f "$(snap "$dir" "$last")" ]; then echo "run-paper.sh: $name done (its step-$last snapshot exists)"; return; fi
  from=$(newest "$dir"); from=${from:-$start}
  echo "run-paper.sh: $name ($case, $model, $ranks rank(s))${from:+ from $from}"
  "${launch[@]}" "$root/cases/drosophila/$case" --output "$dir" "${opts[@]}" ${from:+--restart "$from"} < /dev/null
}
stage tethered tethered.yaml $((5 * spc))
t5=$(snap "$out/tethered" $((5 * spc)))
stage case1 case1.yaml $((12 * spc)) "$t5"
stage case2 case2.yaml $((12 * spc)) "$t5"
/usr/bin/python3 "$root/scripts/plot_paper.py" --case1 "$out/case1" --case2 "$out/case2" --tethered "$out/tethered" --out "$figures/"
