#!/usr/bin/env bash
# Runs a command and checks its exit code and that its output matches a pattern; prints both on failure.
# Usage: expect.sh EXPECTED_CODE PATTERN COMMAND [ARGS...]
set -u
want=$1; pattern=$2; shift 2
out=$("$@" 2>&1); got=$?
echo "$out"
if [ "$got" -ne "$want" ]; then
  echo "expect.sh: exit code $got, expected $want" >&2; exit 1
fi
if ! grep -qE -- "$pattern" <<<"$out"; then
  echo "expect.sh: output does not match '$pattern'" >&2; exit 1
fi
# Only rank 0 may speak for the run: its banner and messages appear once.
if [ "$want" -eq 0 ] && [ "$(grep -c -- 'resolved case written' <<<"$out")" -ne 1 ]; then
  echo "expect.sh: the run's messages were printed by more than one rank" >&2; exit 1
fi
if [ "$want" -ne 0 ] && [ "$(grep -c -- "$pattern" <<<"$out")" -ne 1 ]; then
  echo "expect.sh: the error was printed more than once (by every rank?)" >&2; exit 1
fi
exit 0
