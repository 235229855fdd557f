#!/usr/bin/env bash
# The dry run of a case on 2 ranks says what it says on 1: the same derived quantities (u_ref, Re, k,
# the memory estimate), once, and the same resolved case file (its comment header aside).
# Usage: dry_run_agrees.sh OUT_DIR MPIEXEC... -- FREEFLIGHT CASE
set -u
out=$1; shift
mpi=(); while [ "$1" != "--" ]; do mpi+=("$1"); shift; done; shift
ff=$1; case_file=$2
rm -rf "$out"; mkdir -p "$out"
one=$("$ff" "$case_file" --dry-run --output "$out/1" 2>&1) || { echo "$one"; echo "1 rank: exit $?" >&2; exit 1; }
two=$("${mpi[@]}" -n 2 "$ff" "$case_file" --dry-run --output "$out/2" 2>&1) || { echo "$two"; echo "2 ranks failed" >&2; exit 1; }
echo "$two"
grep -q "on 2 ranks" <<<"$two" || { echo "no 'on 2 ranks' banner" >&2; exit 1; }
# Only rank 0 speaks for the run: its messages appear once.
[ "$(grep -c 'resolved case written' <<<"$two")" -eq 1 ] || { echo "messages printed by more than one rank" >&2; exit 1; }
derived() { grep -E "u_ref = |Re = |k = |memory estimate|dry run: the case is valid" <<<"$1" | sed -E 's/^.*\] //'; }
d1=$(derived "$one"); d2=$(derived "$two")
[ -n "$d1" ] || { echo "the 1-rank dry run printed no derived quantities" >&2; exit 1; }
[ "$(wc -l <<<"$d1")" -ge 5 ] || { echo "too few derived lines: $d1" >&2; exit 1; }
if [ "$d1" != "$d2" ]; then echo "derived quantities differ:"; diff <(echo "$d1") <(echo "$d2"); exit 1; fi
if ! diff <(grep -v '^#' "$out/1/case.resolved.yaml" | grep -v '^  directory:') \
          <(grep -v '^#' "$out/2/case.resolved.yaml" | grep -v '^  directory:'); then
  echo "the resolved cases differ" >&2; exit 1
fi
echo "dry_run_agrees: $(wc -l <<<"$d1") derived lines and the resolved case agree at 1 and 2 ranks"
