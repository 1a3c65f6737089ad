#!/usr/bin/env bash
# Self-test of scripts/vcan-run.sh (one guest boot): inside, vcan0 exists and is up, the working
# directory and exported environment are the caller's, stdout and stderr reach the caller separately,
# a --results folder is writable, and the command's own exit status (7) comes back.
set -uo pipefail
runner=${1:?usage: runner_selftest.sh PATH/TO/vcan-run.sh}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
mkdir -p results
export ADCS_SELFTEST_TOKEN="token with spaces"
"$runner" --timeout 300 --results "$work/results" -- bash -c '
  set -e
  test -e /sys/class/net/vcan0
  grep -q up /sys/class/net/vcan0/operstate || ip link show vcan0 | grep -q UP
  echo "cwd=$(pwd)"
  echo "token=$ADCS_SELFTEST_TOKEN"
  echo "to-stderr" >&2
  echo written >"'"$work"'/results/marker"
  exit 7' "arg one" >"$work/out" 2>"$work/err"
rc=$?
fail=0
check() { if ! eval "$1"; then echo "runner_selftest: FAILED: $2" >&2; fail=1; fi; }
check '[[ $rc -eq 7 ]]' "exit status $rc, expected 7"
check 'grep -qx "cwd=$work" "$work/out"' "working directory not preserved"
check 'grep -qx "token=token with spaces" "$work/out"' "environment not passed"
check 'grep -qx "to-stderr" "$work/err"' "stderr not streamed"
check '! grep -q "to-stderr" "$work/out"' "stderr mixed into stdout"
check '[[ "$(cat "$work/results/marker" 2>/dev/null)" == written ]]' "--results folder not writable"
if ((fail)); then
  echo "--- stdout"; cat "$work/out"; echo "--- stderr"; cat "$work/err"
  exit 1
fi
echo "runner_selftest: 6 passed, 0 failed"
