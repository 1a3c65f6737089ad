#!/usr/bin/python3
"""Per sunlit/eclipse segment of a run: APE/AKE (angle) mean/max, AKE at the segment's start/end,
estimator drop-outs (estimate_valid 1->0), true rate max. Usage: segments.py RUN_DIR [t0]
(needs RUN_DIR/metrics/*.csv: run `adcs-bench metrics RUN_DIR` first)"""
import sys, numpy as np
if len(sys.argv) < 2 or sys.argv[1] in ('-h', '--help'):
    print(__doc__); sys.exit(0)
d = sys.argv[1]; t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
def load(p):
    with open(p) as f: h = f.readline().strip().split(',')
    a = np.genfromtxt(p, delimiter=',', skip_header=1)
    return {k: a[:, i] for i, k in enumerate(h)}
T = load(d + '/truth.csv'); A = load(d + '/metrics/ape.csv'); K = load(d + '/metrics/ake.csv'); M = load(d + '/metrics/telemetry.csv')
sun = T['sun_fraction'] >= 0.5
w = np.sqrt(T['omega_BI_B_x']**2 + T['omega_BI_B_y']**2 + T['omega_BI_B_z']**2)
ev = M['estimate_valid']; drops = M['t_s'][1:][(ev[:-1] == 1) & (ev[1:] == 0)]
edges = np.flatnonzero(np.diff(sun.astype(int))) + 1
bounds = [0] + list(edges) + [len(sun)]
print(f"estimator drop-outs (estimate_valid 1->0) at: {', '.join(f'{x:.0f}' for x in drops)}")
print(f"{'segment':>8} {'start':>7} {'end':>7} | {'APE mean':>8} {'APE max':>8} | {'AKE mean':>8} {'AKE max':>8} {'AKE@start':>9} {'AKE@end':>8} | {'|w|max':>8} drops")
for i in range(len(bounds) - 1):
    a, b = bounds[i], bounds[i + 1]
    ts, te = T['t_s'][a], T['t_s'][b - 1]
    if te < t0: continue
    ma = (A['t_s'] >= ts) & (A['t_s'] <= te); mk = (K['t_s'] >= ts) & (K['t_s'] <= te)
    ak = K['angle_deg'][mk]
    nd = np.sum((drops >= ts) & (drops <= te))
    print(f"{'sunlit' if sun[a] else 'eclipse':>8} {ts:7.0f} {te:7.0f} | {A['angle_deg'][ma].mean():8.2f} {A['angle_deg'][ma].max():8.2f} | "
          f"{(ak.mean() if len(ak) else np.nan):8.2f} {(ak.max() if len(ak) else np.nan):8.2f} {(ak[:30].mean() if len(ak) else np.nan):9.2f} {(ak[-30:].mean() if len(ak) else np.nan):8.2f} | {w[a:b].max():8.4f} {nd}")
