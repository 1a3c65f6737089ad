#!/usr/bin/python3
"""Whole-run overview in 500 s blocks: mean APE angle / largest AKE angle per block (AKE -1: no estimate),
one line per run directory (after `adcs-bench metrics RUN_DIR`). Usage: run_blocks.py RUN_DIR...
A 180 deg excursion anywhere in a run shows here even when the metrics window skips it."""
import sys
if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
    print(__doc__); sys.exit(0)
import numpy as np,sys
import os
for d in sys.argv[1:]:
    if not os.path.exists(f'{d}/metrics/ape.csv'):
        print(f'{d}: no metrics/ape.csv; run `adcs-bench metrics {d}` first', file=sys.stderr); continue
    a=np.genfromtxt(f'{d}/metrics/ape.csv',delimiter=',',names=True)
    k=np.genfromtxt(f'{d}/metrics/ake.csv',delimiter=',',names=True)
    out=[]
    for t0 in range(0,int(a['t_s'][-1]),500):
        s=(a['t_s']>=t0)&(a['t_s']<t0+500); s2=(k['t_s']>=t0)&(k['t_s']<t0+500)
        out.append('%3.0f/%-4.1f'%(a['angle_deg'][s].mean(),k['angle_deg'][s2].max() if s2.any() else -1))
    print(d[-3:],' '.join(out))
