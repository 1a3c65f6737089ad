#!/usr/bin/env bash
# The README's main-job command: install what is missing, build, and run the jnanam-commissioning
# scenario closed-loop over the bus in lock-step (vcan0 when present, the UDP loopback fallback otherwise),
# then write the report and print where the run directory and its metrics are.
# ADCS_WATCH=127.0.0.1:8080 scripts/main-job.sh serves the live page of the run there (adcs-bench watch,
# docs/bench.md "watch"); open the printed URL in a browser while it runs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
if [[ ! -x build/bin/adcs-bench ]]; then
  echo "main-job: build/bin/adcs-bench was not built (see the build output above)" >&2
  exit 3
fi
out="runs/jnanam-commissioning-$(date -u +%Y%m%dT%H%M%SZ)"
watch_args=()
if [[ -n "${ADCS_WATCH:-}" ]]; then watch_args=(--watch "$ADCS_WATCH"); fi
build/bin/adcs-bench run config/scenarios/jnanam-commissioning.toml --bus auto --clock lockstep --out "$out" "${watch_args[@]}"
build/bin/adcs-bench report "$out"
echo "main-job: run directory $out, metrics $out/metrics.json, report $out/index.html"
echo "main-job: to watch a run live in the browser: ADCS_WATCH=127.0.0.1:8080 scripts/main-job.sh (or add --watch to"
echo "          adcs-bench run); to watch this one again: build/bin/adcs-bench watch --replay $out/bus.log --truth $out/truth.csv --speed 200"
