#!/usr/bin/env bash
# The real-time run under load of issue 8 ("Soak and load"): the bench pinned to CPU 0, a documented
# stress load on the other core (CPU 1), and the same run idle for comparison. Reports deadline misses
# (plantd.json) and the SYNC lateness / fsw response latency percentiles (adcs-bench-tools timing on the
# run's bus.log) side by side, plus cyclictest on CPU 0 when available.
#
# The stress load (on CPU 1, via taskset): 2 CPU spinners (`while :; do :; done`), one memory-bandwidth
# streamer (`dd if=/dev/zero of=/dev/null bs=64M`), one syscall/IPC churner (`yes | head -c 1G >/dev/null`
# in a loop). No extra package is needed (stress-ng is not in the dependency list).
#
# Usage: scripts/stress.sh [--cycles N] [--scenario FILE] [--bin-dir DIR] [--out DIR] [--stress-only SECONDS]
#   --cycles N        control cycles per run (default 10000 = 1000 s of real time per run, two runs)
#   --stress-only S   only apply the documented load for S seconds (to run anything else under it)
# The real-time runs use the scenario's [bus] miss_threshold_s (10 ms) for deadline misses.
# On a VM or a shared machine the figures are emulated/contended: label them so in docs/performance.md.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cycles=10000
scenario="$here/config/scenarios/jnanam-detumble.toml"
bindir="$here/build/bin"
out="$here/build/stress"
stressOnly=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cycles) cycles="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --bin-dir) bindir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --stress-only) stressOnly="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "stress.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
ncpu=$(nproc)
loadcpu=$(( ncpu > 1 ? 1 : 0 ))
pids=()
start_load() {
  for _ in 1 2; do taskset -c "$loadcpu" bash -c 'while :; do :; done' & pids+=($!); done
  taskset -c "$loadcpu" bash -c 'while :; do dd if=/dev/zero of=/dev/null bs=64M count=64 2>/dev/null; done' & pids+=($!)
  taskset -c "$loadcpu" bash -c 'while :; do yes | head -c 1000000000 >/dev/null; done' & pids+=($!)
}
stop_load() {
  for p in "${pids[@]}"; do kill -- "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
}
trap stop_load EXIT INT TERM
if [[ -n "$stressOnly" ]]; then
  echo "stress.sh: documented load on CPU $loadcpu for $stressOnly s"
  start_load; sleep "$stressOnly"; stop_load; exit 0
fi
for b in adcs-bench adcs-bench-tools adcs-plantd adcs-fsw; do
  [[ -x "$bindir/$b" ]] || { echo "stress.sh: $bindir/$b not built" >&2; exit 2; }
done
duration=$(awk "BEGIN{print $cycles * 0.1}")
mkdir -p "$out"
run() {  # $1 = label
  local dir="$out/$1"
  rm -rf "$dir"
  taskset -c 0 "$bindir/adcs-bench" run "$scenario" --bus udp --clock realtime --duration "$duration" --out "$dir" >"$out/$1.log" 2>&1 || true
  "$bindir/adcs-bench-tools" timing --log "$dir/bus.log" > "$out/$1.timing.txt" 2>&1 || true
  local ct=""
  if command -v cyclictest >/dev/null; then
    ct=$(taskset -c 0 cyclictest -q -t1 -a 0 -i 1000 -D 10s 2>/dev/null | tail -1 || true)
  fi
  echo "== $1: $cycles cycles, real time, load average $(cut -d' ' -f1-3 /proc/loadavg)"
  /usr/bin/python3 - "$dir" <<'PY' || true
import json, sys, pathlib
d = pathlib.Path(sys.argv[1])
try:
    p = json.load(open(d / "plantd.json"))
except Exception as e:
    print(f"   no plantd.json ({e})"); sys.exit(0)
keys = [k for k in p if "miss" in k or "lateness" in k]
print("   plantd: " + ", ".join(f"{k}={p[k]}" for k in keys))
PY
  grep -E "SYNC lateness|fsw latency|^timing:" "$out/$1.timing.txt" | sed 's/^/   /' || true
  [[ -n "$ct" ]] && echo "   cyclictest (CPU 0, 10 s, 1 ms): $ct"
}
run idle
start_load
run stressed
stop_load
echo "stress.sh: run directories and timing reports in $out"
