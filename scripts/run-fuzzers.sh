#!/usr/bin/env bash
# Build the libFuzzer targets (clang, `fuzz` preset -> build-fuzz) and run each one bounded.
# Exits non-zero on any finding (crash, sanitizer report, violated invariant, leak, timeout).
# Usage: scripts/run-fuzzers.sh [--seconds N] [--runs N] [--jobs N] [--only NAME]
#   --seconds N  wall-clock budget per fuzzer (-max_total_time), default 20
#   --runs N     stop each fuzzer after N executions (-runs), e.g. --runs 100000000 for 10^8
#   --jobs N     build parallelism (default: nproc)
#   --only NAME  run just one fuzzer (fuzz_protocol_decode | fuzz_protocol_sdo | fuzz_protocol_text)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=20
runs=""
jobs=$(nproc)
only=""
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift ;;
    --runs) runs="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --only) only="$2"; shift ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run-fuzzers.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

fuzzers=(fuzz_protocol_decode fuzz_protocol_sdo fuzz_protocol_text)
if [[ -n "$only" ]]; then fuzzers=("$only"); fi

if ! command -v clang++ >/dev/null; then
  echo "run-fuzzers.sh: clang++ not found (scripts/install-deps.sh installs clang)" >&2
  exit 1
fi

echo "== fuzz: configure + build (preset fuzz, build-fuzz)"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs" --target "${fuzzers[@]}"

status=0
for f in "${fuzzers[@]}"; do
  corpus="build-fuzz/fuzz-corpus/$f"
  artifacts="build-fuzz/fuzz-artifacts/$f"
  mkdir -p "$corpus" "$artifacts"
  if [[ -d "tests/fuzz/corpus/$f" ]]; then cp -n "tests/fuzz/corpus/$f"/* "$corpus"/ 2>/dev/null || true; fi
  args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$artifacts/")
  if [[ -n "$runs" ]]; then args+=(-runs="$runs"); fi
  echo "== fuzz: $f (${runs:+$runs runs, }${seconds} s max)"
  log="build-fuzz/fuzz-artifacts/$f.log"
  if ! "build-fuzz/bin/$f" "${args[@]}" "$corpus" >"$log" 2>&1; then
    echo "run-fuzzers.sh: $f FOUND A PROBLEM; input in $artifacts/, log $log" >&2
    tail -40 "$log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$log" | sed "s/^/   $f /"
  fi
done
exit $status
