#!/usr/bin/python3
"""Cross-check protocol/icd/adcs.dbc against the C++ codec.

Frames come from the C++ encoder (`adcs-icd encode`: the example cycle plus random valid messages of
every type); the C++ decoder's physical values come from `adcs-icd decode` (JSON lines, keyed by DBC
signal names); canmatrix (Debian python3-canmatrix) decodes the same bytes with the DBC. Every
signal must agree within one resolution step (the DBC factor), lie inside the DBC [min|max] range,
and every DBC frame must be exercised.
"""
import argparse
import json
import re
import subprocess
import sys
import warnings

warnings.filterwarnings("ignore")
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402


def load_dbc(path):
    if hasattr(canmatrix.formats, "loadp_flat"):
        return canmatrix.formats.loadp_flat(path)
    return list(canmatrix.formats.loadp(path).values())[0]


def cpp_lines(tool, args):
    enc = subprocess.run([tool, "encode"] + args, check=True, capture_output=True, text=True).stdout
    dec = subprocess.run([tool, "decode", "--strict"], input=enc, check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in dec.splitlines() if line.strip()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--random", type=int, default=5000)
    a = ap.parse_args()

    db = load_dbc(a.dbc)
    lines = cpp_lines(a.tool, []) + cpp_lines(a.tool, ["--random", str(a.random), "--seed", "11"])
    failures = []
    seen = set()
    compared = 0
    for rec in lines:
        if "error" in rec:
            failures.append(f"C++ rejected its own frame: {rec}")
            continue
        if "sdo" in rec:
            continue  # SDO is not a fixed-layout frame; docs/icd.md describes it
        text = rec["frame"]
        cid_text, data_text = text.split("#")
        cid = int(cid_text, 16)
        data = bytes.fromhex(data_text)
        fr = db.frame_by_id(canmatrix.ArbitrationId(cid, extended=False))
        if fr is None:
            failures.append(f"{text}: id 0x{cid:03X} ({rec['name']}) missing from the DBC")
            continue
        if fr.name != rec["name"]:
            failures.append(f"{text}: DBC name {fr.name} != codec name {rec['name']}")
        if fr.size != len(data):
            failures.append(f"{text}: DBC DLC {fr.size} != codec DLC {len(data)}")
            continue
        seen.add(cid)
        decoded = fr.decode(data)
        cpp = dict(rec["signals"])
        dbc_names = set()
        for name, val in decoded.items():
            sig = fr.signal_by_name(name)
            base = re.sub(r"_Rng\d$", "", name)
            dbc_names.add(base)
            if base not in cpp:
                failures.append(f"{text}: DBC signal {name} not produced by the codec")
                continue
            ref = cpp[base]
            phys = float(val.phys_value)
            step = float(sig.factor)
            if ref is None:  # codec says "not available": only the reserved raw code may carry that
                if val.raw_value != (1 << sig.size) - 1:
                    failures.append(f"{text}: {name} unavailable in C++ but raw {val.raw_value}")
                continue
            compared += 1
            if abs(phys - float(ref)) > step * 1.0001:
                failures.append(f"{text}: {name} DBC {phys} vs C++ {ref} (step {step})")
            lo, hi = float(sig.min), float(sig.max)
            if not (lo - step <= phys <= hi + step):
                failures.append(f"{text}: {name} = {phys} outside DBC range [{lo}, {hi}]")
        for k in cpp:
            if k not in dbc_names:
                failures.append(f"{text}: codec signal {k} absent from the DBC frame {fr.name}")
    missing = [f"0x{int(f.arbitration_id.id):03X} {f.name}" for f in db.frames if int(f.arbitration_id.id) not in seen]
    if missing:
        failures.append(f"DBC frames never exercised: {missing}")
    for f in failures[:50]:
        print("FAIL", f)
    print(f"dbc_check: {len(lines)} frames, {len(seen)} of {len(db.frames)} DBC frames exercised, "
          f"{compared} signal values compared, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
