#!/usr/bin/python3
"""docs/icd.md carries the bus-load and object-dictionary tables verbatim as the code prints them; the
object-dictionary table is exactly the output of `adcs-icd od` (generated from the one table, issue 15):
a row edited, added or removed by hand fails."""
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
# The table under "### Object dictionary": its rows are the tool's output, in order, nothing else.
od = subprocess.run([tool, "od"], check=True, capture_output=True, text=True).stdout.splitlines()
try:
    start = text.index("### Object dictionary")
except ValueError:
    print("docs/icd.md has no '### Object dictionary' section")
    sys.exit(1)
rows = []
for line in text[start + 1:]:
    if line.startswith("#"):
        break
    if line.startswith("|"):
        rows.append(line)
    elif rows:
        break
extra = [r for r in rows if r not in od]
for r in extra:
    print("in docs/icd.md but not from adcs-icd od (edited by hand?):", r)
if not extra and rows != od:
    print("docs/icd.md's object-dictionary table is not adcs-icd od's output in order")
    extra = ["order"]
print(f"doc_tables_check: {len(missing)} lines missing, {len(extra)} rows not generated")
sys.exit(1 if missing or extra else 0)
