#!/usr/bin/env bash
# The cluster scripts (scripts/cluster/) without SLURM: `sbatch` is replaced by a stub that runs each job
# here, at once, in submission order, and records its options. Checks:
#  1. chain.sh: three jobs, each after the previous (--dependency=afterok), the first stopped by SIGUSR1
#     as SLURM's --signal would stop it; the second continues from its snapshot, the third finds the run
#     done; the time series equals one uninterrupted run's, byte for byte.
#  2. sweep.sbatch as a job array of two runs with different --set values, and collect_cycle_means.py
#     over them: the cycle means are the constant forces each run was given.
#  3. Argument handling: a missing case, a bad --jobs, no array index: exit 2 with a message.
# Usage: slurm_stub.sh REPO_ROOT FREEFLIGHT_BINARY SCRATCH
set -u
root=$1; ff=$2; tmp=$3
rm -rf "$tmp"; mkdir -p "$tmp/bin"
fail() { echo "slurm_stub.sh: $*" >&2; exit 1; }

# The stub: sbatch [--parsable] [--array=A-B] [--option=value | --option value]... SCRIPT ARGS...
cat > "$tmp/bin/sbatch" <<'STUB'
#!/usr/bin/env bash
set -u
log=$STUB_LOG; array=""; opts=()
while [ $# -gt 0 ]; do
  case $1 in
    --parsable) shift ;;
    --array=*) array=${1#--array=}; opts+=("$1"); shift ;;
    --*=*) opts+=("$1"); shift ;;
    --*) opts+=("$1 $2"); shift 2 ;;
    *) break ;;
  esac
done
script=$1; shift
n=$(( $(wc -l < "$log" 2>/dev/null || echo 0) + 1 ))
echo "job $n: ${opts[*]}" >> "$log"
run_one() {
  if [ "$n" = "${STUB_SIGNAL_JOB:-0}" ]; then
    # SLURM's --signal=USR1@...: the job is told to stop before its time limit.
    SLURM_SUBMIT_DIR=$PWD bash "$script" "$@" > "$STUB_DIR/job$n.out" 2>&1 &
    local pid=$!
    # Once its first snapshot is written (the job's output folder is its second argument).
    for ((w = 0; w < 600; w++)); do [ -f "$2/snapshots/index.csv" ] && break; sleep 0.1; done
    kill -USR1 "$pid" 2>/dev/null
    wait "$pid"
  else
    SLURM_SUBMIT_DIR=$PWD bash "$script" "$@" > "$STUB_DIR/job$n${SLURM_ARRAY_TASK_ID:+_$SLURM_ARRAY_TASK_ID}.out" 2>&1
  fi
}
if [ -n "$array" ]; then
  for ((i = ${array%-*}; i <= ${array#*-}; i++)); do SLURM_ARRAY_TASK_ID=$i run_one "$@" || exit 1; done
else
  run_one "$@" || exit 1
fi
echo "$n"
STUB
chmod +x "$tmp/bin/sbatch"
touch "$tmp/sbatch.log"
export STUB_LOG=$tmp/sbatch.log STUB_DIR=$tmp FREEFLIGHT=$ff FREEFLIGHT_LAUNCHER="" SBATCH=$tmp/bin/sbatch
cd "$tmp"

# 1. The restart chain.
tg="$root/cases/validation/taylor_green.yaml"
sets=(--set 'grid.blocks[0].dims=[48,48,3]' --set time.steps=60 --set output.snapshots.every_steps=5 -q)
"$ff" "$tg" --output "$tmp/whole" "${sets[@]}" > whole.out 2>&1 || fail "the uninterrupted run failed: $(cat whole.out)"
STUB_SIGNAL_JOB=1 bash "$root/scripts/cluster/chain.sh" --jobs 3 --ranks 1 --time 00:10:00 \
  "$tg" "$tmp/chain" "${sets[@]}" > chain.out 2>&1 || fail "chain.sh failed: $(cat chain.out; cat job*.out)"
cat chain.out
grep -q "job 2: .*--dependency=afterok:1" sbatch.log || fail "job 2 does not wait for job 1: $(cat sbatch.log)"
grep -q "job 3: .*--dependency=afterok:2" sbatch.log || fail "job 3 does not wait for job 2: $(cat sbatch.log)"
grep -q -- "--ntasks=1" sbatch.log && grep -q -- "--time=00:10:00" sbatch.log || fail "options lost: $(cat sbatch.log)"
grep -q "stopped by SIGUSR1" job1.out || fail "job 1 was not stopped by SIGUSR1 (it ran to the end before the signal?): $(cat job1.out)"
grep -q "continuing .* from .*snapshot_" job2.out || fail "job 2 did not continue from a snapshot: $(cat job2.out)"
grep -q "continuing .* from .*snapshot_00000060.h5" job3.out || fail "job 3 did not find the finished run: $(cat job3.out)"
cmp -s "$tmp/whole/flow_history.csv" "$tmp/chain/flow_history.csv" || fail "the chain's flow_history.csv differs from one run's"
echo "chain: 3 jobs, stopped by SIGUSR1 and continued, flow_history.csv identical to one run"
# A chain started from another run's snapshot (as Case 1 from the tethered one): the first job takes the
# given --restart, the second its own newest snapshot.
from=$(ls -1 "$tmp"/whole/snapshots/snapshot_*.h5 | sort | tail -n 2 | head -n 1)
bash "$root/scripts/cluster/chain.sh" --jobs 2 "$tg" "$tmp/from" "${sets[@]}" --restart "$from" \
  > from.out 2>&1 || fail "chain.sh --restart failed: $(cat from.out job*.out)"
grep -q "starting .*from" job4.out || fail "job 4 did not take --restart: $(cat job4.out)"
grep -q "complete" job5.out || fail "job 5 did not find its run complete: $(cat job5.out)"
[ "$(tail -n 1 "$tmp/from/flow_history.csv")" = "$(tail -n 1 "$tmp/whole/flow_history.csv")" ] || fail "the restarted chain ends elsewhere"

# 2. The sweep and its cycle means.
fly="$root/cases/drosophila/tethered.yaml"
common="dynamics.aerodynamics=constant time.steps=80 time.steps_per_cycle=40"
printf '%s\n' "dynamics.constant_force=[0,0,1e-6] $common" "dynamics.constant_force=[0,0,3e-6] $common" > sweep.txt
FREEFLIGHT_ROOT=$root "$SBATCH" --array=0-1 --ntasks=1 "$root/scripts/cluster/sweep.sbatch" "$fly" sweep.txt "$tmp/sweep" \
  > sweep.out 2>&1 || fail "the sweep failed: $(cat sweep.out job*_*.out 2>/dev/null)"
[ -f "$tmp/sweep/run_1/sweep.txt" ] || fail "the sweep's runs have no sweep.txt"
/usr/bin/python3 "$root/scripts/cluster/collect_cycle_means.py" "$tmp"/sweep/run_* --out means.csv || fail "collect failed"
cat means.csv
[ "$(grep -c '^' means.csv)" -eq 6 ] || fail "expected a header, a column line and 2 cycles x 2 runs"
/usr/bin/python3 - "$tmp/means.csv" <<'PY' || fail "cycle means are not the constant forces"
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
for r in rows:
    want = 1e-6 if r['run'].endswith('run_0') else 3e-6
    assert abs(float(r['Fz_mean']) - want) < 1e-12 * 1e6 * want, r
PY
echo "sweep: 2 array tasks, cycle means collected"

# 3. Bad arguments.
bash "$root/scripts/cluster/chain.sh" --jobs 0 "$tg" x > bad1.out 2>&1; [ $? -eq 2 ] && grep -q "positive integer" bad1.out || fail "--jobs 0: $(cat bad1.out)"
bash "$root/scripts/cluster/chain.sh" nosuch.yaml x > bad2.out 2>&1; [ $? -eq 2 ] && grep -q "no case file" bad2.out || fail "missing case: $(cat bad2.out)"
bash "$root/scripts/cluster/sweep.sbatch" "$tg" sweep.txt x > bad3.out 2>&1; [ $? -ne 0 ] && grep -q "job array" bad3.out || fail "no array index: $(cat bad3.out)"
echo "slurm_stub.sh: all checks passed"
