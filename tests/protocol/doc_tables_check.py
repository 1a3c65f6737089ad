#!/usr/bin/python3
"""docs/icd.md carries the bus-load and object-dictionary tables verbatim as the code prints them."""
import subprocess
import sys

tool, doc = sys.argv[1], sys.argv[2]
text = open(doc, encoding="utf-8").read().splitlines()
missing = []
for args in (["busload", "--frames"], ["od"]):
    out = subprocess.run([tool] + args, check=True, capture_output=True, text=True).stdout.splitlines()
    missing += [f"{' '.join(args)}: {line}" for line in out if line.strip() and line not in text]
for m in missing:
    print("not in docs/icd.md:", m)
print(f"doc_tables_check: {len(missing)} lines missing")
sys.exit(1 if missing else 0)
