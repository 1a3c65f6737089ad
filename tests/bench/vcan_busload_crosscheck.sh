#!/usr/bin/env bash
# Cross-check of `busload --bus` against can-utils' canbusload on a live vcan0 (run through
# scripts/vcan-run.sh; label vcan). cangen sends a fixed traffic pattern; canbusload (worst-case mode and
# -e exact mode) and `adcs-bench-tools busload --bus socketcan:vcan0` watch it at the same time; the frame
# count and the total stuffed bit counts must agree exactly (same frames, same length rules).
#   usage: vcan_busload_crosscheck.sh ADCS_BENCH_TOOLS_EXE
set -euo pipefail
tool=$1
iface=vcan0
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

stdbuf -oL canbusload "${iface}@1000000" >"$out/worst.txt" &
p_worst=$!
stdbuf -oL canbusload "${iface}@1000000" -e >"$out/exact.txt" &
p_exact=$!
"$tool" busload --bus "socketcan:${iface}" --bitrate 1000000 --duration 20 --json >"$out/ours.json" &
p_ours=$!
sleep 1
# 600 x 8-byte frames of fixed content, 300 SYNC-like 1-byte frames, 100 zero-length frames of ID 0x000.
cangen "$iface" -g 2 -I 191 -L 8 -D 0011223344556677 -n 600
cangen "$iface" -g 2 -I 080 -L 1 -D 01 -n 300
cangen "$iface" -g 2 -I 000 -L 0 -n 100
wait "$p_ours"
sleep 1.5   # canbusload prints once a second: let it print the last interval with traffic
kill -TERM "$p_worst" "$p_exact"
wait "$p_worst" "$p_exact" 2>/dev/null || true

/usr/bin/python3 - "$out" <<'PY'
import json, re, sys
out = sys.argv[1]
def total(path):
    frames = bits = 0
    for line in open(path):
        m = re.match(r"\s*vcan0@\d+\s+(\d+)\s+(\d+)\s+(\d+)", line)
        if m:
            frames += int(m.group(1)); bits += int(m.group(2))
    return frames, bits
ours = json.load(open(f"{out}/ours.json"))
T = ours["duration_s"]
o_frames = ours["frames"]
o_worst = round(sum(i["worst_bps"] for i in ours["ids"]) * T)
o_exact = round(sum(i["exact_bps"] for i in ours["ids"]) * T)
w_frames, w_bits = total(f"{out}/worst.txt")
e_frames, e_bits = total(f"{out}/exact.txt")
print(f"frames: ours {o_frames}, canbusload {w_frames} / -e {e_frames}")
print(f"worst-case bits: ours {o_worst}, canbusload {w_bits}")
print(f"exact bits:      ours {o_exact}, canbusload -e {e_bits}")
ok = o_frames == 1000 and w_frames == 1000 and e_frames == 1000 and o_worst == w_bits and o_exact == e_bits
sys.exit(0 if ok else 1)
PY
