#!/usr/bin/python3
"""The watch page in a real browser (tests/watch, docs/bench.md "watch").

  browser_check.py live   --bench BIN --source SRC --out DIR [--screenshot-copy PNG]
  browser_check.py replay --bench BIN --source SRC --out DIR

live:   a short scaled-time `adcs-bench run ... --watch` (jnanam-commissioning: Stand-by, the OBC's detumble
        command at 60 s) with headless Chromium on the page while it runs;
replay: a short lock-step run, then `adcs-bench watch --replay` of its bus.log (with two bad lines added)
        spread over ~4 s.
Both wait until the charts have data, then check through the page's DOM that what it shows equals what
bus.log holds, decoded here independently of the C++ codec (byte layouts of protocol/icd/adcs.dbc): the
ADCS mode, the last SYNC counter, an attitude-error telemetry value (replay also: the frame and decode
error counts); that no console error or exception occurred; and save a screenshot in DIR.
Chromium is driven over the DevTools protocol with python3-websocket. Exit 77 (skip) when Chromium or
python3-websocket is missing (scripts/install-deps.sh installs both).
"""
import argparse
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import time
import urllib.request

try:
    import websocket  # python3-websocket
except ImportError:
    print("SKIP: python3-websocket is not installed (scripts/install-deps.sh)")
    sys.exit(77)

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, pred, timeout_s, poll_s=0.1):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        v = pred()
        if v:
            return v
        time.sleep(poll_s)
    raise SystemExit(f"FAIL: timed out after {timeout_s} s waiting for {what}")


def http_json(url):
    try:
        with urllib.request.urlopen(url, timeout=2) as r:
            return json.load(r)
    except OSError:
        return None


class Cdp:
    """A minimal DevTools session on one page target: commands, and the events kept for later checks."""

    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=30, suppress_origin=True)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        mid = self.next_id
        self.ws.send(json.dumps({"id": mid, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == mid:
                if "error" in msg:
                    raise SystemExit(f"FAIL: CDP {method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def evaluate(self, expr):
        r = self.call("Runtime.evaluate", expression=expr, returnByValue=True)
        if "exceptionDetails" in r:
            raise SystemExit(f"FAIL: page script {expr!r}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def console_errors(self):
        self.call("Runtime.evaluate", expression="1")  # flush pending events
        errs = []
        for e in self.events:
            m, p = e["method"], e.get("params", {})
            if m == "Runtime.exceptionThrown":
                errs.append(f"exception: {p['exceptionDetails'].get('text')} {p['exceptionDetails'].get('exception', {}).get('description', '')}")
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                errs.append("console.error: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
                errs.append(f"log: {p['entry'].get('text')} ({p['entry'].get('url', '')})")
        return errs


def start_chromium(out_dir):
    port = free_port()
    profile = os.path.join(out_dir, "chromium-profile")
    shutil.rmtree(profile, ignore_errors=True)
    proc = subprocess.Popen([CHROMIUM, "--headless=new", "--disable-gpu", "--no-sandbox", "--no-first-run",
                             "--disable-extensions", "--disable-background-networking", f"--user-data-dir={profile}",
                             f"--remote-debugging-port={port}", "--window-size=1600,2400", "about:blank"],
                            stdout=open(os.path.join(out_dir, "chromium.log"), "w"), stderr=subprocess.STDOUT)
    targets = wait_for("Chromium's DevTools endpoint", lambda: http_json(f"http://127.0.0.1:{port}/json/list"), 60)
    page = next(t for t in targets if t["type"] == "page")
    cdp = Cdp(page["webSocketDebuggerUrl"])
    cdp.call("Runtime.enable")
    cdp.call("Log.enable")
    cdp.call("Page.enable")
    cdp.call("Emulation.setDeviceMetricsOverride", width=1600, height=2400, deviceScaleFactor=1, mobile=False)
    return proc, cdp


# ---- bus.log decoded independently (byte layouts of protocol/icd/adcs.dbc)
def dbc_ids(source):
    ids = {}
    with open(os.path.join(source, "protocol/icd/adcs.dbc")) as f:
        for line in f:
            if line.startswith("BO_ "):
                parts = line.split()
                ids[int(parts[1])] = int(parts[3])  # id -> DLC
    # The ADCS SDO pair carries no signals, so the DBC leaves it out (docs/icd.md "COB-ID map": 0x610/0x590, DLC 8).
    ids.update({0x610: 8, 0x590: 8})
    return ids


def read_bus_log(path):
    frames = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) < 3 or "#" not in parts[2]:
                frames.append(None)
                continue
            ident, data = parts[2].split("#", 1)
            try:
                frames.append((int(ident, 16), bytes.fromhex(data), len(ident) > 3))
            except ValueError:
                frames.append(None)
    return frames


def expected_from_log(frames, ids):
    exp = {"frames": 0, "decode_errors_max": 0}
    for fr in frames:
        if fr is None:
            exp["decode_errors_max"] += 1
            continue
        ident, data, ext = fr
        exp["frames"] += 1
        if ext or ident not in ids or ids[ident] != len(data):
            exp["decode_errors_max"] += 1
        if ident == 0x080 and len(data) == 1:
            exp["sync"] = data[0]
        elif ident == 0x290 and len(data) == 8:
            exp["mode"] = data[6] & 0x07          # AdcsRateEstimate byte 6 bits 0..2
        elif ident == 0x191 and len(data) == 8:
            exp["mag_x_T"] = struct.unpack_from("<h", data, 0)[0] * 0.3e-6  # int16, 0.3 uT/LSB
        elif ident == 0x490 and len(data) == 8:
            exp["att_err_x_rad"] = struct.unpack_from("<h", data, 0)[0] * 1e-4  # int16, 1e-4 rad/LSB
            exp.setdefault("att_err_by_counter", {})[data[7]] = exp["att_err_x_rad"]  # byte 7: SYNC counter
    return exp


def page_value(cdp, key, default):
    v = page_values(cdp)
    return default if v is None else v[key]


def check_against_cycle(page, frames):
    """The values the page showed at one instant against bus.log's frames of the same cycle: the page's bus
    time is k SYNC periods since the first SYNC, so it shows SYNC k (counter) and the ADCS telemetry it
    had received by then; bus.log (written by the plant) has the same frames of cycle k and before."""
    syncs, cycle = [], -1
    by_cycle = []  # per SYNC: the frames logged after it, before the next
    for fr in frames:
        if fr is None:
            continue
        ident, data, _ = fr
        if ident == 0x080 and len(data) == 1:
            syncs.append(data[0])
            by_cycle.append([])
        elif by_cycle:
            by_cycle[-1].append((ident, data))
    k = round(float(page["bus_time"]) / 0.1)
    good = check(k < len(syncs) and str(syncs[k]) == page["sync"],
                 f"mid-run: SYNC counter on the page {page['sync']} at bus time {page['bus_time']} s == SYNC #{k} "
                 f"in bus.log {syncs[k] if k < len(syncs) else None}")
    counter = int(page["att_err_counter"])
    att, mode = None, None
    for j in range(k, max(-1, k - 240), -1):  # the latest 0x490 / 0x290 of that SYNC counter, back from cycle k
        for ident, data in reversed(by_cycle[j] if j < len(by_cycle) else []):
            if len(data) == 8 and data[7] == counter:
                if ident == 0x490 and att is None:
                    att = struct.unpack_from("<h", data, 0)[0] * 1e-4  # int16, 1e-4 rad/LSB
                if ident == 0x290 and mode is None:
                    mode = data[6] & 0x07  # AdcsRateEstimate byte 6 bits 0..2
        if att is not None and mode is not None:
            break
    good &= check(att is not None and abs(float(page["att_err_x"]) - att) < 1e-9,
                  f"mid-run: attitude error x on the page {page['att_err_x']} rad == 0x490 of SYNC {counter} in bus.log {att}")
    good &= check(mode is not None and page["mode"] == str(mode),
                  f"mid-run: ADCS mode on the page {page['mode']} == 0x290 of SYNC {counter} in bus.log {mode}")
    return good


def page_values(cdp):
    return cdp.evaluate("""(() => {
      if (!window.watch || !document.getElementById('adcs-mode')) return null;  // still loading
      const v = (id) => document.getElementById(id).dataset.value;
      return {bus_time: v('bus-time'), att_err_counter: document.getElementById('att-err-x').dataset.counter, mag_x: v('mag-x'), mode: v('adcs-mode'), sync: v('sync-counter'), att_err_x: v('att-err-x'), frames: v('frames'),
              decode_errors: v('decode-errors'), conn: document.getElementById('conn').textContent,
              points: document.getElementById('chart-atterr').dataset.points || '0',
              charts: Object.keys(window.watch.charts).length, updates: window.watch.updates};
    })()""")


def screenshot(cdp, path):
    import base64
    data = cdp.call("Page.captureScreenshot", format="png", captureBeyondViewport=False)["data"]
    with open(path, "wb") as f:
        f.write(base64.b64decode(data))
    print(f"screenshot: {path}")


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    return bool(cond)


def compare(page, exp, exact_counts):
    good = True
    good &= check(page["mode"] == str(exp["mode"]), f"ADCS mode on the page {page['mode']} == last 0x290 in bus.log {exp['mode']}")
    good &= check(page["sync"] == str(exp["sync"]), f"SYNC counter on the page {page['sync']} == last 0x080 in bus.log {exp['sync']}")
    # The 0x490 of the same cycle (its SYNC counter): the flight software may still be sending its last
    # cycle's telemetry when the plant, which writes bus.log, has already stopped.
    counter = int(page["att_err_counter"])
    logged = exp.get("att_err_by_counter", {}).get(counter)
    good &= check(logged is not None and abs(float(page["att_err_x"]) - logged) < 1e-9,
                  f"attitude error x on the page {page['att_err_x']} rad == the 0x490 of SYNC {counter} in bus.log {logged} rad")
    good &= check(abs(float(page["mag_x"]) - exp["mag_x_T"]) < 1e-12,
                  f"magnetometer x on the page {page['mag_x']} T == last 0x191 in bus.log {exp['mag_x_T']:.4g} T")
    if exact_counts:
        good &= check(int(page["frames"]) == exp["frames"], f"frames on the page {page['frames']} == frames in the log {exp['frames']}")
        good &= check(int(page["decode_errors"]) == exp["decode_errors_max"],
                      f"decode errors on the page {page['decode_errors']} == bad lines/frames in the log {exp['decode_errors_max']}")
    return good


def run_live(a, cdp, out):
    http_port = free_port()
    run_dir = os.path.join(out, "run")
    shutil.rmtree(run_dir, ignore_errors=True)
    log = open(os.path.join(out, "bench.log"), "w")
    bench = subprocess.Popen([a.bench, "run", os.path.join(a.source, "config/scenarios/jnanam-commissioning.toml"),
                              "--bus", "udp", "--clock", "scaled:4", "--duration", "80", "--out", run_dir,
                              "--watch", f"127.0.0.1:{http_port}"], stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{http_port}/"
    wait_for("the watch page", lambda: http_json(url + "api/state") is not None or bench.poll() is not None, 60)
    if bench.poll() is not None:
        raise SystemExit(f"FAIL: adcs-bench run ended early ({bench.returncode}); see {out}/bench.log")
    cdp.call("Page.navigate", url=url)
    # Charts with data while the run goes on (the detumble command comes at 60 s of bus time).
    wait_for("charts with data", lambda: int(page_value(cdp, "points", "0")) > 20, 60, 0.25)
    st = http_json(url + "api/state")
    mid = page_values(cdp)
    print(f"mid-run: bus time {st['bus_time_s']:.1f} s, mode {st['adcs'].get('mode_name')}, {mid['charts']} charts, "
          f"{mid['points']} points, {mid['updates']} updates")
    wait_for("bus time past the detumble command", lambda: float(page_value(cdp, "bus_time", "0") or 0) > 65, 60, 0.2)
    snap = page_values(cdp)  # one instant of the page, checked against bus.log after the run
    screenshot(cdp, os.path.join(out, "watch-live.png"))
    rc = bench.wait(timeout=120)
    wait_for("the page to show the end of the run", lambda: page_value(cdp, "conn", "") == "watch stopped", 20, 0.2)
    page = page_values(cdp)
    frames = read_bus_log(os.path.join(run_dir, "bus.log"))
    exp = expected_from_log(frames, dbc_ids(a.source))
    good = check(rc == 0, f"adcs-bench run exit status {rc}")
    good &= check_against_cycle(snap, frames)
    # At the end: what only the plant sends (SYNC, magnetometer) equals the end of its bus.log. (The
    # ADCS's last frames may miss from bus.log: the plant stops logging before the flight software stops.)
    good &= check(page["sync"] == str(exp["sync"]), f"end: SYNC counter on the page {page['sync']} == last 0x080 in bus.log {exp['sync']}")
    good &= check(abs(float(page["mag_x"]) - exp["mag_x_T"]) < 1e-12,
                  f"end: magnetometer x on the page {page['mag_x']} T == last 0x191 in bus.log {exp['mag_x_T']:.4g} T")
    good &= check(int(page["decode_errors"]) == 0, "no decode errors on a healthy run")
    return good


def run_replay(a, cdp, out):
    run_dir = os.path.join(out, "run")
    shutil.rmtree(run_dir, ignore_errors=True)
    with open(os.path.join(out, "bench.log"), "w") as log:
        rc = subprocess.call([a.bench, "run", os.path.join(a.source, "config/scenarios/jnanam-commissioning.toml"),
                              "--bus", "udp", "--clock", "lockstep", "--duration", "120", "--out", run_dir, "--quiet"],
                             stdout=log, stderr=subprocess.STDOUT)
    if rc != 0:
        raise SystemExit(f"FAIL: the lock-step run failed ({rc}); see {out}/bench.log")
    src = os.path.join(run_dir, "bus.log")
    log_path = os.path.join(out, "bus-with-bad-lines.log")
    with open(src) as f:
        lines = f.readlines()
    first_ts = float(lines[0].split()[0].strip("()"))
    last_ts = float(lines[-1].split()[0].strip("()"))
    # Two bad lines in the middle: one that is no candump line, one frame with an id outside the ICD.
    mid = len(lines) // 2
    ts = lines[mid].split()[0]
    lines[mid:mid] = ["this is not a candump line\n", f"{ts} vcan0 123#00\n"]
    with open(log_path, "w") as f:
        f.writelines(lines)
    speed = max((last_ts - first_ts) / 4.0, 1e-3)  # the whole recording in ~4 s
    http_port = free_port()
    url = f"http://127.0.0.1:{http_port}/"
    watch = subprocess.Popen([a.bench, "watch", "--replay", log_path, "--speed", f"{speed:.6g}",
                              "--http", f"127.0.0.1:{http_port}", "--truth", os.path.join(run_dir, "truth.csv")],
                             stdout=open(os.path.join(out, "watch.log"), "w"), stderr=subprocess.STDOUT)
    try:
        wait_for("the watch page", lambda: http_json(url + "api/state") is not None, 30)
        cdp.call("Page.navigate", url=url)
        wait_for("the end of the replay on the page", lambda: page_value(cdp, "conn", "") == "replay ended", 60, 0.2)
        wait_for("charts with data", lambda: int(page_value(cdp, "points", "0")) > 20, 10, 0.2)
        time.sleep(0.5)  # one more draw of the charts for the screenshot
        screenshot(cdp, os.path.join(out, "watch-replay.png"))
        page = page_values(cdp)
        st = http_json(url + "api/state")
    finally:
        watch.terminate()
        watch.wait(timeout=10)
    exp = expected_from_log(read_bus_log(log_path), dbc_ids(a.source))
    good = compare(page, exp, exact_counts=True)
    good &= check(st["bus"]["decode_errors_by_kind"] == {"unknown_id": 1, "unreadable": 1},
                  f"decode errors by kind {st['bus']['decode_errors_by_kind']}")
    good &= check(st["truth"] is not None and st["truth"]["rows"] > 100 and st["truth"].get("ape_angle_deg") is not None,
                  f"truth followed: {st['truth'] and st['truth']['rows']} rows")
    return good


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["live", "replay"])
    ap.add_argument("--bench", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--screenshot-copy", help="also copy the screenshot here (docs/img/watch.png)")
    a = ap.parse_args()
    if CHROMIUM is None:
        print("SKIP: chromium is not installed (scripts/install-deps.sh)")
        return 77
    os.makedirs(a.out, exist_ok=True)
    proc, cdp = start_chromium(a.out)
    try:
        good = run_live(a, cdp, a.out) if a.mode == "live" else run_replay(a, cdp, a.out)
        errs = cdp.console_errors()
        good &= check(not errs, "no console error or exception in the page" + ("".join("\n      " + e for e in errs)))
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
    if a.screenshot_copy:
        shutil.copy(os.path.join(a.out, f"watch-{a.mode}.png"), a.screenshot_copy)
    print("PASS" if good else "FAILED")
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())
