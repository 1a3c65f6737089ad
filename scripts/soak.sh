#!/usr/bin/env bash
# The soak of issue 8 ("Soak and load"): a 24-hour simulated lock-step run (864,000 control cycles) of the
# closed loop (plant session + flight executive on the deterministic simulated clock of
# tests/faults/fault_loop.hpp), run twice with the same seed. Fails unless
#   - resident memory grows by at most 1 % between the end of the first simulated hour and the end,
#   - the counters are sane (every cycle answered or counted as a timeout; without faults: no timeout,
#     no decode/SYNC error, no deadline-closed cycle, no overrun),
#   - both runs give identical results (frame digest, counters, final state).
# Usage: scripts/soak.sh [--short] [--hours H] [--bin PATH] [--out DIR] [--fault SPEC]... [--fault-seed N]
#   --short   2 simulated hours (72,000 cycles, ~15 s): the CI form, ctest test_faults_soak_short
# Default binary: build/bin/faults_soak (cmake --build build --target faults_soak). docs/reliability.md.
#
# scripts/soak.sh --processes [--hours H] [--short] [--bin-dir DIR] [--out DIR] [--bus URI]
#   the two real processes instead (adcs-bench run --clock lockstep over UDP, RSS of both children
#   sampled from /proc, rerun compared by bus.log payload digest): scripts/soak_processes.py;
#   --short is its CI form (0.2 h, ctest test_soak_processes_short).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
if [[ "${1:-}" == "--processes" ]]; then
  shift
  exec /usr/bin/python3 "$here/scripts/soak_processes.py" "$@"
fi
hours=24
bin="$here/build/bin/faults_soak"
out="$here/build/soak"
extra=()
faulty=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --short) hours=2; shift ;;
    --hours) hours="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --fault) extra+=(--fault "$2"); faulty=1; shift 2 ;;
    --fault-seed) extra+=(--fault-seed "$2"); shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "soak.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -x "$bin" ]] || { echo "soak.sh: $bin not built (cmake --build build --target faults_soak)" >&2; exit 2; }
mkdir -p "$out"
for run in 1 2; do
  start=$(date +%s.%N)
  "$bin" --hours "$hours" "${extra[@]}" > "$out/soak-$run.json"
  end=$(date +%s.%N)
  echo "soak run $run: $hours simulated hours in $(awk "BEGIN{printf \"%.1f\", $end - $start}") s wall -> $out/soak-$run.json"
done
/usr/bin/python3 - "$out/soak-1.json" "$out/soak-2.json" "$faulty" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2])); faulty = sys.argv[3] == "1"
bad = []
for k in a:
    if not k.startswith("rss") and a[k] != b[k]:
        bad.append(f"rerun differs in {k}: {a[k]} vs {b[k]}")
for r, name in ((a, "run 1"), (b, "run 2")):
    if r["rss_growth_after_hour1"] > 0.01:
        bad.append(f"{name}: RSS grew {100*r['rss_growth_after_hour1']:.2f} % after the first hour (> 1 %)")
    if r["commands_applied"] + r["command_timeouts"] != r["cycles"]:
        bad.append(f"{name}: commands applied + timeouts != cycles")
    if r["cycles"] != round(r["sim_hours"] * 36000):
        bad.append(f"{name}: {r['cycles']} cycles for {r['sim_hours']} h")
    if not faulty:
        for k in ("command_timeouts", "plant_decode_errors", "fsw_decode_errors", "fsw_sync_errors", "fsw_sync_losses",
                  "fsw_deadline_closed", "fsw_overruns", "fsw_stale_pdos", "faults_injected"):
            if r[k] != 0:
                bad.append(f"{name}: counter {k} = {r[k]} in a fault-free run")
        if r["fsw_cycles_stepped"] != r["cycles"]:
            bad.append(f"{name}: fsw stepped {r['fsw_cycles_stepped']} of {r['cycles']} cycles")
print(f"soak: {a['cycles']} cycles, {a['frames']} frames, digest {a['digest']} (rerun {b['digest']}), "
      f"RSS {a['rss_hour1_kib']} KiB after hour 1 -> {a['rss_end_kib']} KiB at the end "
      f"({100*a['rss_growth_after_hour1']:+.2f} %)")
if bad:
    print("soak: FAILED\n  " + "\n  ".join(bad)); sys.exit(1)
print("soak: PASSED")
PY
