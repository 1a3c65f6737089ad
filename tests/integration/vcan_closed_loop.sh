#!/usr/bin/env bash
# The closed loop over a real vcan0 (issue 6, "Done when"): adcs-bench run, lock-step, socketcan:vcan0,
# through scripts/vcan-run.sh (a QEMU guest when the host kernel has no CAN). Checks the run directory:
# every SYNC answered by the magnetorquer RPDO, truth rows, metrics.json naming the SocketCAN bus.
# Usage: vcan_closed_loop.sh SOURCE_DIR BIN_DIR WORK_DIR
set -euo pipefail
src=$1 bin=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
duration=30
"$src/scripts/vcan-run.sh" --timeout 600 --results "$work" -- \
  "$bin/adcs-bench" run "$src/config/scenarios/jnanam-commissioning.toml" --bus socketcan:vcan0 --clock lockstep \
  --duration "$duration" --out "$work/run" --quiet
run="$work/run"
for f in truth.csv bus.log metrics.json plantd.log fsw.log; do
  [[ -s "$run/$f" ]] || { echo "vcan_closed_loop: $f missing or empty"; exit 1; }
done
syncs=$(grep -c ' vcan0 080#' "$run/bus.log")
cmds=$(grep -c ' vcan0 213#' "$run/bus.log")
rows=$(( $(wc -l < "$run/truth.csv") - 1 ))
echo "vcan_closed_loop: $syncs SYNC, $cmds magnetorquer commands, $rows truth rows"
[[ $syncs -eq $((duration * 10)) ]] || { echo "expected $((duration * 10)) SYNC"; exit 1; }
[[ $cmds -eq $syncs ]] || { echo "not every SYNC was answered"; exit 1; }
[[ $rows -eq $((duration + 1)) ]] || { echo "expected $((duration + 1)) truth rows"; exit 1; }
grep -q '"bus": "socketcan:vcan0"' "$run/metrics.json" || { echo "metrics.json does not name socketcan:vcan0"; exit 1; }
grep -q '"lockstep_timeouts": 0' "$run/metrics.json" || { echo "lock-step timeouts on vcan0"; exit 1; }
echo "vcan_closed_loop: passed"
