#!/usr/bin/env bash
# Live `timing --bus socketcan:vcan0` (run through scripts/vcan-run.sh; label vcan): a python-can peer
# plays the plant (SYNC every 100 ms on an absolute schedule, a magnetometer frame) and the flight
# software (0x213 echoing the counter ~2 ms later); timing must see every cycle answered, with plausible
# latencies, and run cyclictest side by side.
#   usage: vcan_timing_live.sh ADCS_BENCH_TOOLS_EXE
set -euo pipefail
tool=$1
out=$(mktemp)
trap 'rm -f "$out" "$out.ready"' EXIT
ready="$out.ready"
# The peer first (python-can's import is slow in a TCG guest), then the tool once the peer is ready.
/usr/bin/python3 - "$ready" <<'PY' &
import sys, time, can
bus = can.interface.Bus(channel="vcan0", interface="socketcan")
open(sys.argv[1], "w").close()
time.sleep(2.0)
t0 = time.monotonic()
for k in range(53):
    time.sleep(max(0.0, t0 + 0.1 * k - time.monotonic()))
    c = k % 240 + 1
    bus.send(can.Message(arbitration_id=0x080, data=[c], is_extended_id=False))
    bus.send(can.Message(arbitration_id=0x191, data=[0, 0, 0, 0, 0, 0, 1, c], is_extended_id=False))
    time.sleep(0.002)
    bus.send(can.Message(arbitration_id=0x213, data=[0, 0, 0, 0, 0, 0, 0, c], is_extended_id=False))
bus.shutdown()
PY
p_peer=$!
for _ in $(seq 600); do [[ -e "$ready" ]] && break; sleep 0.1; done
"$tool" timing --bus socketcan:vcan0 --cycles 50 --cyclictest >"$out" &
p_tool=$!
wait "$p_peer"
rc=0
wait "$p_tool" || rc=$?
cat "$out"
# Every cycle answered; "late" is not asserted: in the TCG guest with cyclictest alongside, the python
# peer itself can be scheduled past the next SYNC (emulated timing, docs/vcan-runner.md).
grep -q "responses (0 missing," "$out"
grep -Eq "fsw latency SYNC->0x213 +n +5[01] " "$out"
grep -q "^cyclictest" "$out"
exit "$rc"
