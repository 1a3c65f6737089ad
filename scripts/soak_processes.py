#!/usr/bin/python3
"""The process soak of issue 8 ("Soak and load"): the two real processes, adcs-plantd and adcs-fsw,
started by `adcs-bench run SCENARIO --clock lockstep --duration D` over the UDP fallback (or --bus), run
twice with the same scenario (same seed). While each run goes, the resident memory (VmRSS of
/proc/PID/status) of both children is sampled next to the plant's simulated time (RUN/progress). Fails
unless, for each run and each process,
  - RSS grows by at most 1 % after the first simulated hour: (max RSS after sim hour 1 - RSS at sim
    hour 1) / RSS at sim hour 1 <= 0.01 (the max, not the last sample: a leak that is freed at exit
    still fails),
  - the counters are sane: the run completed, cycles = duration * 10, every cycle answered in lock-step
    (commands_applied = cycles, no lock-step timeout, no stale/late command, no decode/send error, no
    EMCY, no heartbeat loss; the flight stepped every cycle with no overrun, SYNC error or bus drop),
and the two runs are identical: the bus.log payload digest (ID#DATA of every frame in order, the
timestamps and interface excluded), the truth.csv digest and the counters.

Usage: scripts/soak.sh --processes [--hours H] [--bin-dir DIR] [--out DIR] [--bus URI] [--scenario F]
       (or this script directly with the same options; --short = 0.5 h, the CI form, ctest test_soak_processes_short)
Writes OUT/run-N/ (run directories), OUT/rss-N.csv (samples), OUT/soak-processes.json (the verdict).
"""
import argparse, hashlib, json, os, pathlib, subprocess, sys, time

here = pathlib.Path(__file__).resolve().parent.parent


def rss_kib(pid):
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def children(pid):
    """The direct children of pid by name (adcs-plantd, adcs-fsw)."""
    out = {}
    try:
        for t in os.listdir(f"/proc/{pid}/task"):
            for c in open(f"/proc/{pid}/task/{t}/children").read().split():
                try:
                    out[open(f"/proc/{c}/comm").read().strip()] = int(c)
                except OSError:
                    pass
    except OSError:
        pass
    return out


def read_progress(path):
    try:
        return float(open(path).read().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def digest_bus_log(path):
    """sha256 over 'ID#DATA' of every frame in order (candump -L: '(ts) iface ID#DATA')."""
    h = hashlib.sha256()
    n = 0
    with open(path, "rb") as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 3:
                h.update(parts[2]); h.update(b"\n"); n += 1
    return h.hexdigest()[:16], n


def digest_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()[:16]


def one_run(args, n, hours):
    run_dir = pathlib.Path(args.out) / f"run-{n}"
    cmd = [str(pathlib.Path(args.bin_dir) / "adcs-bench"), "run", args.scenario, "--bus", args.bus,
           "--clock", "lockstep", "--duration", f"{hours * 3600:g}", "--out", str(run_dir), "--quiet"]
    samples = []  # (wall_s, sim_s, plantd_kib, fsw_kib)
    t0 = time.monotonic()
    with open(pathlib.Path(args.out) / f"run-{n}.log", "w") as log:
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
        while p.poll() is None:
            kids = children(p.pid)
            sim = read_progress(run_dir / "progress")
            a = rss_kib(kids["adcs-plantd"]) if "adcs-plantd" in kids else None
            b = rss_kib(kids["adcs-fsw"]) if "adcs-fsw" in kids else None
            if sim is not None and a and b:
                samples.append((time.monotonic() - t0, sim, a, b))
            time.sleep(args.sample_s)
        rc = p.returncode
    wall = time.monotonic() - t0
    with open(pathlib.Path(args.out) / f"rss-{n}.csv", "w") as f:
        f.write("wall_s,sim_s,plantd_rss_kib,fsw_rss_kib\n")
        for s in samples:
            f.write(f"{s[0]:.2f},{s[1]:.1f},{s[2]},{s[3]}\n")
    r = {"exit_code": rc, "wall_s": round(wall, 1), "samples": len(samples)}
    hour1 = 3600.0 * args.first_hour_fraction
    for i, name in ((2, "plantd"), (3, "fsw")):
        after = [s for s in samples if s[1] >= hour1]
        if after:
            base = after[0][i]
            peak = max(s[i] for s in after)
            r[f"{name}_rss_hour1_kib"] = base
            r[f"{name}_rss_max_after_hour1_kib"] = peak
            r[f"{name}_rss_end_kib"] = after[-1][i]
            r[f"{name}_rss_growth_after_hour1"] = (peak - base) / base
    try:
        r["plantd"] = json.load(open(run_dir / "plantd.json"))
        r["fsw"] = json.load(open(run_dir / "fsw.json"))
    except (OSError, ValueError) as e:
        r["error"] = f"no plantd.json/fsw.json: {e}"
    if (run_dir / "bus.log").exists():
        r["bus_digest"], r["bus_frames"] = digest_bus_log(run_dir / "bus.log")
    if (run_dir / "truth.csv").exists():
        r["truth_digest"] = digest_file(run_dir / "truth.csv")
    return r


# Counters compared between the runs (the wall-clock members are not).
PLANTD_SAME = ["cycles", "sim_time_s", "frames_sent", "frames_received", "commands_applied", "adcs_emcy",
               "plant_duty_clipped", "plant_coil_saturated"]
FSW_SAME = ["cycles_stepped", "cycles_complete", "frames_received", "bus_sent", "mode_changes", "estimator_resets",
            "mag_gated", "sun_gated", "dipole_saturated_cycles", "emcy_sent"]


def check(r, name, cycles):
    bad = []
    if r["exit_code"] != 0:
        bad.append(f"{name}: adcs-bench exit code {r['exit_code']}")
    if "error" in r:
        return bad + [f"{name}: {r['error']}"]
    p, f = r["plantd"], r["fsw"]
    if not p.get("completed"):
        bad.append(f"{name}: the plant did not complete ({p.get('failure')})")
    if p.get("cycles") != cycles:
        bad.append(f"{name}: {p.get('cycles')} plant cycles, expected {cycles}")
    if p.get("commands_applied") != p.get("cycles"):
        bad.append(f"{name}: commands applied {p.get('commands_applied')} != cycles {p.get('cycles')}")
    for k in ("command_timeouts", "lockstep_timeouts", "commands_stale", "late_commands", "decode_errors",
              "send_errors", "adcs_heartbeat_losses", "adcs_restarts", "adcs_emcy"):
        if p.get(k, 0) != 0:
            bad.append(f"{name}: plantd {k} = {p.get(k)}")
    if f.get("cycles_stepped") != cycles:
        bad.append(f"{name}: fsw stepped {f.get('cycles_stepped')} of {cycles} cycles")
    for k in ("overruns", "decode_errors", "sync_errors", "sync_losses", "sensor_heartbeat_losses", "bus_dropped",
              "bus_errors", "emcy_sent"):
        if f.get(k, 0) != 0:
            bad.append(f"{name}: fsw {k} = {f.get(k)}")
    for proc in ("plantd", "fsw"):
        g = r.get(f"{proc}_rss_growth_after_hour1")
        if g is None:
            bad.append(f"{name}: no {proc} RSS sample after the first hour")
        elif g > 0.01:
            bad.append(f"{name}: {proc} RSS grew {100 * g:.2f} % after the first hour (> 1 %)")
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hours", type=float, default=24.0)
    ap.add_argument("--short", action="store_true", help="CI form: 0.5 simulated hours, RSS reference at 0.25 h")
    ap.add_argument("--bin-dir", default=str(here / "build" / "bin"))
    ap.add_argument("--out", default=str(here / "build" / "soak-processes"))
    ap.add_argument("--bus", default="udp")
    ap.add_argument("--scenario", default=str(here / "config" / "scenarios" / "jnanam-nominal.toml"))
    ap.add_argument("--sample-s", type=float, default=1.0, help="RSS sampling interval [s of wall time]")
    args = ap.parse_args()
    # 0.5 h, not less: at ~1200x the run lasts ~1.5 s of wall time, and the plant's progress file (the
    # sim time of each RSS sample) is rewritten every 250 ms; at 0.2 h a run once had no sample after
    # its warm-up half (CI of 7203311).
    hours = 0.5 if args.short else args.hours
    # The "first hour" of issue 8 is the warm-up; the short form scales it with the run (half the run).
    args.first_hour_fraction = min(1.0, hours / 2.0)
    if args.short:
        args.sample_s = min(args.sample_s, 0.05)
    for b in ("adcs-bench", "adcs-plantd", "adcs-fsw"):
        if not os.access(pathlib.Path(args.bin_dir) / b, os.X_OK):
            print(f"soak-processes: {args.bin_dir}/{b} not built", file=sys.stderr)
            return 2
    pathlib.Path(args.out).mkdir(parents=True, exist_ok=True)
    cycles = round(hours * 36000)
    runs = []
    for n in (1, 2):
        r = one_run(args, n, hours)
        print(f"soak-processes run {n}: {hours:g} simulated h ({cycles} cycles) in {r['wall_s']} s wall, "
              f"{r['samples']} RSS samples, bus digest {r.get('bus_digest')} ({r.get('bus_frames')} frames), "
              f"truth digest {r.get('truth_digest')}")
        for proc in ("plantd", "fsw"):
            if f"{proc}_rss_hour1_kib" in r:
                print(f"  {proc}: RSS {r[f'{proc}_rss_hour1_kib']} KiB at sim {args.first_hour_fraction:g} h -> max "
                      f"{r[f'{proc}_rss_max_after_hour1_kib']} KiB, end {r[f'{proc}_rss_end_kib']} KiB "
                      f"({100 * r[f'{proc}_rss_growth_after_hour1']:+.2f} %)")
        runs.append(r)
    bad = check(runs[0], "run 1", cycles) + check(runs[1], "run 2", cycles)
    a, b = runs
    for k in ("bus_digest", "bus_frames", "truth_digest"):
        if a.get(k) != b.get(k):
            bad.append(f"rerun differs in {k}: {a.get(k)} vs {b.get(k)}")
    if "plantd" in a and "plantd" in b:
        for k in PLANTD_SAME:
            if a["plantd"].get(k) != b["plantd"].get(k):
                bad.append(f"rerun differs in plantd {k}: {a['plantd'].get(k)} vs {b['plantd'].get(k)}")
        for k in FSW_SAME:
            if a["fsw"].get(k) != b["fsw"].get(k):
                bad.append(f"rerun differs in fsw {k}: {a['fsw'].get(k)} vs {b['fsw'].get(k)}")
    verdict = {"hours": hours, "cycles": cycles, "bus": args.bus, "scenario": args.scenario,
               "load_average_end": open("/proc/loadavg").read().split()[:3], "runs": runs, "failures": bad}
    json.dump(verdict, open(pathlib.Path(args.out) / "soak-processes.json", "w"), indent=1)
    if bad:
        print("soak-processes: FAILED\n  " + "\n  ".join(bad))
        return 1
    print("soak-processes: PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
