#!/usr/bin/env bash
# Regenerates the measured figures of docs/performance.md by one command (issue 8, "The performance
# record"): builds the Google Benchmark programs (bench_*), runs each with JSON output, measures the
# closed-loop throughput in process (faults_soak: plant session + flight executive on the simulated
# clock) and over the bus in lock-step (adcs-bench run, UDP fallback or --bus), and rewrites the section
# between the markers "perf-record:begin/end" in docs/performance.md (the hand-written sections of the
# other modules are left as they are). Raw JSON goes to BUILD/perf/.
#
# Also: the scaling tables (bench_perf_scaling: plant cost against the dynamics step and the IGRF degree;
# `adcs-bench campaign` throughput against --jobs 1 and 2), a short real-time run pinned at SCHED_FIFO
# with cyclictest beside it (scripts/stress.sh --only idle), the full 10^4-cycle idle/stressed figures of
# the last scripts/stress.sh run and the last 24 h process soak when their result files exist.
#
# Usage: scripts/perf-record.sh [--build DIR] [--bus URI] [--lockstep-duration S] [--min-time S]
#                               [--rt-cycles N] [--campaign-runs N] [--no-doc]
#   --build DIR            build tree (default build-perf; configured Release with benchmarks on)
#   --bus URI              bus of the lock-step run (default udp)
#   --lockstep-duration S  simulated seconds of the lock-step run (default: the whole jnanam-nominal, 11336 s)
#   --min-time S           --benchmark_min_time per benchmark (default 0.5)
#   --rt-cycles N          cycles of the short real-time run (default 600 = 60 s; 0 = skip)
#   --campaign-runs N      runs per campaign throughput point (default 4, 3000 s of jnanam-detumble each; 0 = skip)
#   --no-doc               measure only, do not edit docs/performance.md
#   --doc-only             only regenerate the section from the results already in BUILD/perf
# Full real-time figures (2 x 1000 s): scripts/stress.sh --bin-dir BUILD/bin --out BUILD/stress
# 24 h process soak (2 x ~5 min): scripts/soak.sh --processes --bin-dir BUILD/bin --out BUILD/soak-processes
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build-perf"
bus="udp"
lsdur=""
mintime=0.5
doc=1
rtcycles=600
campruns=4
campdur=3000
doconly=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --bus) bus="$2"; shift 2 ;;
    --lockstep-duration) lsdur="$2"; shift 2 ;;
    --min-time) mintime="$2"; shift 2 ;;
    --rt-cycles) rtcycles="$2"; shift 2 ;;
    --campaign-runs) campruns="$2"; shift 2 ;;
    --no-doc) doc=0; shift ;;
    --doc-only) doconly=1; shift ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "perf-record.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
perf="$build/perf"
if [[ "$doconly" == 0 ]]; then
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DADCS_BUILD_BENCHMARKS=ON -DADCS_BUILD_TESTS=ON >/dev/null
available=$(cmake --build "$build" --target help | sed -n 's/^\([A-Za-z0-9_-]*\): .*/\1/p')
targets=()
for t in bench_astro bench_protocol bench_protocol_transport bench_plant bench_flight bench_perf_scaling faults_soak adcs-bench adcs-plantd adcs-fsw; do
  grep -qx "$t" <<<"$available" && targets+=("$t")
done
cmake --build "$build" --target "${targets[@]}" -j2
perf="$build/perf"
mkdir -p "$perf"
for t in "${targets[@]}"; do
  [[ "$t" == bench_* ]] || continue
  echo "perf-record: $t"
  "$build/bin/$t" --benchmark_min_time="$mintime" --benchmark_format=json --benchmark_out="$perf/$t.json" \
    --benchmark_out_format=json >/dev/null
done
if [[ -x "$build/bin/faults_soak" ]]; then
  echo "perf-record: in-process closed loop (2 simulated hours)"
  s=$(date +%s.%N); "$build/bin/faults_soak" --hours 2 >"$perf/inprocess.json"; e=$(date +%s.%N)
  awk "BEGIN{printf \"{\\\"sim_s\\\": 7200, \\\"wall_s\\\": %.3f}\n\", $e - $s}" >"$perf/inprocess-wall.json"
fi
if [[ -x "$build/bin/adcs-bench" ]]; then
  echo "perf-record: lock-step over the bus ($bus, ${lsdur:-all} s of jnanam-nominal)"
  rm -rf "$perf/lockstep"
  durarg=(); [[ -n "$lsdur" ]] && durarg=(--duration "$lsdur")
  cut -d' ' -f1 /proc/loadavg >"$perf/lockstep.load"
  "$build/bin/adcs-bench" run "$here/config/scenarios/jnanam-nominal.toml" --bus "$bus" --clock lockstep \
    "${durarg[@]}" --out "$perf/lockstep" >"$perf/lockstep.log" 2>&1 || echo "perf-record: lock-step run failed (see $perf/lockstep.log)"
  if [[ "$campruns" -gt 0 ]] && "$build/bin/adcs-bench" campaign --help >/dev/null 2>&1; then
    for j in 1 2; do
      echo "perf-record: campaign throughput, --jobs $j ($campruns runs of $campdur s jnanam-detumble)"
      rm -rf "$perf/campaign-j$j"
      cut -d' ' -f1 /proc/loadavg >"$perf/campaign-j$j.load"
      s=$(date +%s.%N)
      "$build/bin/adcs-bench" campaign "$here/config/scenarios/jnanam-detumble.toml" --runs "$campruns" --jobs "$j" \
        --duration "$campdur" --seed 7 --keep none --quiet --out "$perf/campaign-j$j" >"$perf/campaign-j$j.log" 2>&1 || true
      e=$(date +%s.%N)
      awk "BEGIN{printf \"{\\\"jobs\\\": $j, \\\"runs\\\": $campruns, \\\"sim_s_each\\\": $campdur, \\\"wall_s\\\": %.3f}\n\", $e - $s}" >"$perf/campaign-j$j.json"
    done
  fi
fi
if [[ "$rtcycles" -gt 0 && -x "$build/bin/adcs-plantd" ]]; then
  echo "perf-record: short real-time run ($rtcycles cycles, SCHED_FIFO, pinned, cyclictest beside it)"
  bash "$here/scripts/stress.sh" --only idle --cycles "$rtcycles" --bin-dir "$build/bin" --out "$perf/realtime-short" \
    >"$perf/realtime-short.log" 2>&1 || true
fi
fi  # doconly
[[ "$doc" == 1 ]] || exit 0
/usr/bin/python3 - "$perf" "$here/docs/performance.md" "$bus" "${lsdur:-11336}" "$build" <<'PY'
import json, pathlib, sys, datetime, os, platform
perf, docpath, bus, lsdur = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3], sys.argv[4]
build = pathlib.Path(sys.argv[5])
def fmt_ns(ns):
    return f"{ns/1000:.2f} us" if ns >= 1000 else f"{ns:.0f} ns"
lines = []
lines.append(f"Regenerated by `scripts/perf-record.sh` on {datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC; "
             f"{os.cpu_count()} CPUs, {platform.platform()}, load average {open('/proc/loadavg').read().split()[0]} "
             "at the end (a shared machine inflates wall time; CPU time is the cost of the code).")
lines.append("")
lines.append("| program | benchmark | CPU time | wall time |")
lines.append("|---|---|---|---|")
scaling = {}
for f in sorted(perf.glob("bench_*.json")):
    if f.stem == "bench_perf_scaling":
        try:
            scaling = json.load(open(f))
        except Exception:
            pass
        continue
    try:
        data = json.load(open(f))
    except Exception:
        continue
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        unit = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        lines.append(f"| {f.stem} | `{b['name']}` | {fmt_ns(b['cpu_time']*unit)} | {fmt_ns(b['real_time']*unit)} |")
lines.append("")
ip, ipw = perf / "inprocess.json", perf / "inprocess-wall.json"
if ip.exists() and ipw.exists():
    w = json.load(open(ipw)); r = json.load(open(ip))
    lines.append(f"- Closed loop in process (plant session + flight executive, simulated clock, `faults_soak --hours 2`): "
                 f"{r['cycles']} cycles in {w['wall_s']:.2f} s wall = **{w['sim_s']/w['wall_s']:.0f}x real time** "
                 f"({1e6*w['wall_s']/r['cycles']:.1f} us per 100 ms cycle, bus included).")
m = perf / "lockstep" / "metrics.json"
if m.exists():
    mj = json.load(open(m))
    lines.append(f"- Lock-step over the bus (`adcs-bench run jnanam-nominal --bus {bus} --clock lockstep --duration {lsdur}`, "
                 f"two processes): sim {mj.get('sim_duration_s')} s in {mj.get('wall_duration_s')} s wall = "
                 f"**{float(mj.get('realtime_factor') or 0):.0f}x real time**.")
else:
    lines.append(f"- Lock-step over the bus: no metrics.json (see {perf}/lockstep.log).")
def load(name):
    p = perf / name
    return p.read_text().strip() if p.exists() else "?"
lines[-1] = lines[-1].rstrip(".") + f" (load average {load('lockstep.load')} at the start)." if m.exists() else lines[-1]
lines.append("")
lines.append("### Scaling (bench_perf_scaling, `adcs-bench campaign`)")
lines.append("")
if scaling:
    lines.append("Plant cost of one 100 ms control period against the RK4 dynamics step (JNANAM, every model on; "
                 "issue 4 default 10 ms), and one IGRF-14 field evaluation against the truncation degree:")
    lines.append("")
    lines.append("| benchmark | substeps per period | CPU time | wall time |")
    lines.append("|---|---|---|---|")
    for b in scaling.get("benchmarks", []):
        unit = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
        sub = b.get("substeps", "")
        lines.append(f"| `{b['name']}` | {int(sub) if sub != '' else '-'} | {fmt_ns(b['cpu_time']*unit)} | {fmt_ns(b['real_time']*unit)} |")
    lines.append("")
camp = [json.load(open(perf / f"campaign-j{j}.json")) for j in (1, 2) if (perf / f"campaign-j{j}.json").exists()]
if camp:
    lines.append("Campaign throughput against the job count (`adcs-bench campaign jnanam-detumble.toml --runs N --jobs J "
                 "--duration S --seed 7 --keep none`, lock-step; each job is two processes):")
    lines.append("")
    lines.append("| jobs | runs x sim s | wall | runs per minute | simulated s per wall s | load average at start |")
    lines.append("|---|---|---|---|---|---|")
    for c in camp:
        ok = "" if (perf / f"campaign-j{c['jobs']}" / "campaign.json").exists() else " (no campaign.json: see the log)"
        lines.append(f"| {c['jobs']} | {c['runs']} x {c['sim_s_each']} | {c['wall_s']:.1f} s{ok} | {60*c['runs']/c['wall_s']:.1f} | "
                     f"{c['runs']*c['sim_s_each']/c['wall_s']:.0f} | {load('campaign-j%d.load' % c['jobs'])} |")
    lines.append("")
else:
    lines.append("Campaign throughput against job count: pending (`scripts/perf-record.sh --campaign-runs 4` "
                 "once `adcs-bench campaign` is built).")
    lines.append("")
lines.append("### Real-time timing (scripts/stress.sh; labelled: a shared 2-core Firecracker VM, emulated timing)")
lines.append("")
def summary(d, title):
    p = d / "summary.txt"
    if p.exists():
        lines.append(f"{title} (`{p.relative_to(build.parent) if p.is_relative_to(build.parent) else p}`):")
        lines.append("")
        lines.append("```")
        lines.extend(l.rstrip() for l in open(p) if l.strip())
        lines.append("```")
        lines.append("")
summary(perf / "realtime-short", "Short real-time run of this record")
summary(build / "stress", "Last full 10^4-cycle runs, idle and stressed")
summary(build / "stress-spin", "Last full 10^4-cycle idle run with a 1 ms pacer spin (measured, then turned off)")
summary(build / "stress-tmpfs", "Last full 10^4-cycle idle run with the run directory on tmpfs (/dev/shm)")
sp = build / "soak-processes" / "soak-processes.json"
if sp.exists():
    v = json.load(open(sp))
    r1, r2 = v["runs"][0], v["runs"][1]
    lines.append(f"- Process soak (`scripts/soak.sh --processes`): {v['hours']:g} simulated h ({v['cycles']} cycles) twice "
                 f"in {r1['wall_s']} / {r2['wall_s']} s wall; RSS growth after hour 1 plantd "
                 f"{100*r1.get('plantd_rss_growth_after_hour1', float('nan')):+.2f} %, fsw "
                 f"{100*r1.get('fsw_rss_growth_after_hour1', float('nan')):+.2f} %; bus digest {r1.get('bus_digest')} / "
                 f"{r2.get('bus_digest')}; {'PASSED' if not v['failures'] else 'FAILED: ' + '; '.join(v['failures'])}.")
body = "\n".join(lines)
doc = docpath.read_text()
begin, end = "<!-- perf-record:begin -->", "<!-- perf-record:end -->"
if begin in doc and end in doc:
    pre, rest = doc.split(begin, 1)
    _, post = rest.split(end, 1)
    doc = pre + begin + "\n" + body + "\n" + end + post
else:
    doc = doc.rstrip("\n") + "\n\n## Regenerated record (scripts/perf-record.sh)\n\n" + begin + "\n" + body + "\n" + end + "\n"
docpath.write_text(doc)
print(f"perf-record: {docpath} updated")
PY
