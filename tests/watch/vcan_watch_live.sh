#!/usr/bin/env bash
# `adcs-bench watch` on a live socketcan:vcan0 (run through scripts/vcan-run.sh; label vcan): the watch
# listens while a scaled-time run goes on vcan0, and what it reports must match the run's bus.log: every
# SYNC seen (count and last counter), no decode error, the ADCS's mode of its last 0x290, all six nodes
# seen with heartbeats.
#   usage: vcan_watch_live.sh ADCS_BENCH_EXE SOURCE_DIR
set -euo pipefail
bench=$1
src=$2
work=$(mktemp -d)
trap 'kill "$wpid" 2>/dev/null || true; rm -rf "$work"' EXIT
"$bench" watch --bus socketcan:vcan0 --http 127.0.0.1:0 --ready-file "$work/url" --quiet >"$work/watch.log" 2>&1 &
wpid=$!
for _ in $(seq 300); do [[ -s "$work/url" ]] && break; sleep 0.1; done
url=$(cat "$work/url")
"$bench" run "$src/config/scenarios/jnanam-commissioning.toml" --bus socketcan:vcan0 --clock scaled:5 --duration 20 \
    --out "$work/run" --quiet
sleep 1  # the last frames reach the watch
/usr/bin/python3 - "$url" "$work/run/bus.log" <<'PY'
import json, sys, urllib.request
url, log = sys.argv[1], sys.argv[2]
st = json.load(urllib.request.urlopen(url + "api/state", timeout=10))
syncs, last, mode = 0, None, None
for line in open(log):
    ident, data = line.split()[2].split("#")
    d = bytes.fromhex(data)
    if ident == "080": syncs += 1; last = d[0]
    if ident == "290": mode = d[6] & 7
b = st["bus"]
checks = [
    (b["sync"]["syncs"] == syncs, f"SYNCs seen by watch {b['sync']['syncs']} == in bus.log {syncs}"),
    (b["sync"]["last_counter"] == last, f"last SYNC counter {b['sync']['last_counter']} == {last}"),
    (b["decode_errors"] == 0, f"decode errors {b['decode_errors']}"),
    (st["adcs"].get("mode") == mode, f"ADCS mode {st['adcs'].get('mode')} == last 0x290 of bus.log {mode}"),
    (all(n["heartbeats"] > 0 for n in st["nodes"]), "all six nodes sent heartbeats"),
    (st["source"]["uri"] == "socketcan:vcan0", f"source {st['source']['uri']}"),
]
for ok, what in checks: print(("ok:   " if ok else "FAIL: ") + what)
sys.exit(0 if all(ok for ok, _ in checks) else 1)
PY
