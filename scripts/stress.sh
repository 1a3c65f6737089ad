#!/usr/bin/env bash
# The real-time runs of issues 6 and 8: 10^4 control cycles (1000 s of wall time at 10 Hz) with the bench
# pinned to CPU 0 at SCHED_FIFO, once as idle as this machine gets and once with a documented stress
# load on the other core (CPU 1). Reports, per run, next to the load average at its start and end:
# deadline misses and lateness (plantd.json: the plant's own absolute-deadline pacer), the SYNC lateness
# and fsw response-latency percentiles of the run's bus.log (adcs-bench timing), the plant's late-cycle
# log lines, and cyclictest on CPU 0 at the same priority under the same load.
#
# The stress load (on CPU 1, via taskset): 2 CPU spinners (`while :; do :; done`), one memory-bandwidth
# streamer (`dd if=/dev/zero of=/dev/null bs=64M`), one syscall/IPC churner (`yes | head -c 1G >/dev/null`
# in a loop). No extra package is needed (stress-ng is not in the dependency list).
#
# Usage: scripts/stress.sh [--cycles N] [--scenario FILE] [--bin-dir DIR] [--out DIR] [--prio P]
#                          [--only idle|stressed] [--stress-only SECONDS]
#   --cycles N        control cycles per run (default 10000 = 1000 s of real time per run, two runs)
#   --prio P          SCHED_FIFO priority of the bench and both children (chrt -f; default 50, 0 = normal
#                     scheduler); adcs-bench run also asks adcs-plantd for SCHED_FIFO + mlockall itself
#   --only RUN        run only the idle or only the stressed run
#   --stress-only S   only apply the documented load for S seconds (to run anything else under it)
# The real-time runs use the scenario's [bus] miss_threshold_s (10 ms) for deadline misses.
# Results: OUT/summary.txt (the report printed at the end), OUT/RUN/ (run directory), OUT/RUN.timing.json,
# OUT/RUN.hist/ (1 us lateness histograms). On a VM or a shared machine the figures are emulated /
# contended: label them so in docs/performance.md.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cycles=10000
scenario="$here/config/scenarios/jnanam-detumble.toml"
bindir="$here/build/bin"
out="$here/build/stress"
stressOnly=""
prio=50
only=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cycles) cycles="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --bin-dir) bindir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --prio) prio="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --stress-only) stressOnly="$2"; shift 2 ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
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
  # Each loader is a bash loop started here (its own PID): end those PIDs and their children only.
  for p in "${pids[@]}"; do pkill -P "$p" 2>/dev/null || true; kill -- "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
}
trap stop_load EXIT INT TERM
if [[ -n "$stressOnly" ]]; then
  echo "stress.sh: documented load on CPU $loadcpu for $stressOnly s"
  start_load; sleep "$stressOnly"; stop_load; exit 0
fi
for b in adcs-bench adcs-plantd adcs-fsw; do
  [[ -x "$bindir/$b" ]] || { echo "stress.sh: $bindir/$b not built" >&2; exit 2; }
done
# SCHED_FIFO through chrt (inherited by adcs-plantd and adcs-fsw); without the privilege: say so, go on.
rt=()
if [[ "$prio" -gt 0 ]]; then
  if chrt -f "$prio" true 2>/dev/null; then rt=(chrt -f "$prio"); else echo "stress.sh: SCHED_FIFO not permitted; normal scheduler" >&2; prio=0; fi
fi
duration=$(awk "BEGIN{print $cycles * 0.1}")
mkdir -p "$out"
summary="$out/summary.txt"
: >"$summary"
say() { echo "$*" | tee -a "$summary"; }
run() {  # $1 = label
  local dir="$out/$1"
  rm -rf "$dir" "$out/$1.hist"
  local ct=""
  if command -v cyclictest >/dev/null; then  # the machine's own wake-up latency on CPU 0, same priority, same load
    local ctargs=(); [[ "$prio" -gt 0 ]] && ctargs=(-p "$prio")
    ct=$(taskset -c 0 cyclictest -q -m -t1 -a 0 -i 1000 -D 20s "${ctargs[@]}" 2>/dev/null | tail -1 || true)
  fi
  local la0; la0=$(cut -d' ' -f1-3 /proc/loadavg)
  local t0; t0=$(date -u +%H:%M:%S)
  "${rt[@]}" taskset -c 0 "$bindir/adcs-bench" run "$scenario" --bus udp --clock realtime --duration "$duration" \
    --out "$dir" --quiet >"$out/$1.log" 2>&1 || true
  local la1; la1=$(cut -d' ' -f1-3 /proc/loadavg)
  local timing="$bindir/adcs-bench"
  "$timing" timing --log "$dir/bus.log" --json --histograms "$out/$1.hist" >"$out/$1.timing.json" 2>/dev/null || true
  "$timing" timing --log "$dir/bus.log" >"$out/$1.timing.txt" 2>&1 || true
  say "== $1: $cycles cycles, real time, $(date -u +%F) $t0 UTC, SCHED_FIFO ${prio} (0 = off), bench pinned to CPU 0;" \
      "load average at start $la0, at end $la1"
  /usr/bin/python3 - "$dir" "$out/$1.timing.json" <<'PY' | tee -a "$summary" || true
import json, sys, pathlib, re
d = pathlib.Path(sys.argv[1])
try:
    p = json.load(open(d / "plantd.json"))
except Exception as e:
    print(f"   no plantd.json ({e})"); sys.exit(0)
print(f"   plantd: cycles={p.get('cycles')} deadline_misses={p.get('deadline_misses')} "
      f"lateness mean {p.get('lateness_mean_ms')} ms max {p.get('lateness_max_ms')} ms, "
      f"sched_fifo={p.get('sched_fifo')} mlockall={p.get('mlockall')}, command_timeouts={p.get('command_timeouts')} "
      f"late_commands={p.get('late_commands')}")
try:
    t = json.load(open(sys.argv[2]))
    def series(name):
        for k in (name,):
            s = t.get(k)
            if isinstance(s, dict) and "p50_us" in s:
                return (f"p50 {s['p50_us']:.0f} / p99 {s['p99_us']:.0f} / p99.9 {s.get('p999_us', 0):.0f} / "
                        f"max {s['max_us']:.0f} us (n {s['n']})")
        return "n/a"
    keys = {k: k for k in t}
    sl = next((k for k in t if "lateness" in k.lower() and "sync" in k.lower()), None)
    rl = next((k for k in t if "response" in k.lower() and isinstance(t[k], dict)), None)
    if sl: print(f"   SYNC lateness (bus.log): {series(sl)}")
    if rl: print(f"   fsw response latency SYNC -> 0x213 (bus.log): {series(rl)}")
except Exception as e:
    print(f"   timing: {e}")
late = [l for l in open(d / "plantd.log", errors="replace") if "started" in l and "late" in l] if (d / "plantd.log").exists() else []
print(f"   plant late-cycle log lines: {len(late)}" + ("" if not late else "; first: " + late[0].strip()[-90:]))
PY
  [[ -n "$ct" ]] && say "   cyclictest (CPU 0, 20 s before the run, 1 ms, -m, FIFO $prio): $ct"
  return 0
}
[[ "$only" == "" || "$only" == idle ]] && run idle
if [[ "$only" == "" || "$only" == stressed ]]; then
  start_load
  sleep 2
  run stressed
  stop_load
fi
echo "stress.sh: run directories and timing reports in $out; summary $summary"
