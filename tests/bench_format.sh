#!/usr/bin/env bash
# Runs a benchmark program and checks that it exits 0 and prints exactly one line matching PATTERN
# (its result line); the figures themselves are not judged. Usage: bench_format.sh PATTERN COMMAND [ARGS...]
set -u
pattern=$1; shift
out=$("$@" 2>&1); got=$?
echo "$out"
[ "$got" -eq 0 ] || { echo "bench_format.sh: exit code $got" >&2; exit 1; }
n=$(grep -cE -- "$pattern" <<<"$out")
[ "$n" -eq 1 ] || { echo "bench_format.sh: $n lines match '$pattern', expected 1" >&2; exit 1; }
