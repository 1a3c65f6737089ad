#!/usr/bin/env bash
# The README's test command: install what is missing, build, run every test (the vcan suite included,
# through the QEMU runner on kernels without CAN), then the bounded fuzz runs.
# Usage: scripts/test.sh [--no-fuzz] [--jobs N]
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz=1
jobs=$(nproc)
while (($#)); do
  case "$1" in
    --no-fuzz) fuzz=0 ;;
    --jobs) jobs="$2"; shift ;;
    -h|--help) sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

start=$(date +%s)
scripts/install-deps.sh

# Under CI (CI=true) warnings are errors; locally they are warnings.
preset=release
if [[ "${CI:-}" == "true" ]]; then preset=ci; fi

echo "== configure ($preset)"
cmake --preset "$preset" >/dev/null
echo "== build"
cmake --build --preset "$preset" -j "$jobs"

if ((fuzz)) && [[ -x scripts/run-fuzzers.sh ]]; then
  echo "== fuzz (bounded)"
  scripts/run-fuzzers.sh --seconds "${ADCS_FUZZ_SECONDS:-20}"
fi

echo "== test"
# The vcan-labelled tests boot the QEMU guest themselves when the host has no vcan0 (scripts/vcan-run.sh).
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 900
echo "== test.sh: all passed in $(( $(date +%s) - start )) s"
