#!/usr/bin/python3
"""`adcs-icd decode` never crashes: random garbage, mutated candump lines, binary noise. Every
non-blank input line yields exactly one JSON line (a value or a typed error), exit status 0."""
import json
import random
import subprocess
import sys

tool = sys.argv[1]
rng = random.Random(4242)
good = subprocess.run([tool, "encode", "--random", "500", "--seed", "3"], check=True, capture_output=True,
                      text=True).stdout.splitlines()
lines = []
alphabet = "0123456789ABCDEFabcdef#R_.() -vcan"
for i in range(6000):
    kind = i % 4
    if kind == 0:  # random characters from the syntax alphabet
        lines.append("".join(rng.choice(alphabet) for _ in range(rng.randint(1, 40))))
    elif kind == 1:  # a valid line with one character replaced / deleted / duplicated
        s = list(rng.choice(good))
        p = rng.randrange(len(s))
        op = rng.randrange(3)
        if op == 0:
            s[p] = rng.choice(alphabet)
        elif op == 1:
            del s[p]
        else:
            s.insert(p, s[p])
        lines.append("".join(s))
    elif kind == 2:  # bare ID#HEX with random id/len
        lines.append("%03X#%s" % (rng.randrange(0x800), "".join("%02X" % rng.randrange(256) for _ in range(rng.randint(0, 9)))))
    else:  # printable noise including quotes and backslashes
        lines.append("".join(chr(rng.randrange(32, 127)) for _ in range(rng.randint(1, 80))))
lines = [l for l in lines if l.strip()]
data = "\n".join(lines) + "\n"
res = subprocess.run([tool, "decode"], input=data.encode() + bytes(rng.randrange(1, 256) for _ in range(2000)).replace(b"\n", b"x") + b"\n",
                     capture_output=True)
if res.returncode != 0:
    print("decode exited with", res.returncode, res.stderr[:500])
    sys.exit(1)
out = res.stdout.decode().splitlines()
for o in out:
    json.loads(o)  # raises on malformed output
if len(out) != len(lines) + 1:
    print(f"expected {len(lines) + 1} output lines, got {len(out)}")
    sys.exit(1)
errors = sum(1 for o in out if '"error"' in o)
print(f"decode_robustness: {len(out)} lines, {errors} typed errors, {len(out) - errors} decoded, no crash")
