#!/usr/bin/python3
"""Measured sun vector (eq. 81 opposite faces, primary diodes) vs truth sun in body, and the IMU temperature.
Usage: sun.py RUN_DIR t0 t1 dt"""
import sys, math, numpy as np
if len(sys.argv) < 2 or sys.argv[1] in ('-h', '--help'):
    print(__doc__); sys.exit(0)
d, t0, t1, dt = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
E0 = None
def sun_I(jd):  # Astronomical Almanac low-precision sun, mean equator ~ TEME within 0.01 deg order
    n = jd - 2451545.0; L = math.radians((280.460 + 0.9856474 * n) % 360); g = math.radians((357.528 + 0.9856003 * n) % 360)
    lam = L + math.radians(1.915) * math.sin(g) + math.radians(0.020) * math.sin(2 * g); eps = math.radians(23.439 - 4e-7 * n)
    return np.array([math.cos(lam), math.cos(eps) * math.sin(lam), math.sin(eps) * math.sin(lam)])
def rot(q, v):  # v_B = q v_I q*
    w, x, y, z = q; u = np.array([x, y, z]); return v + 2 * w * np.cross(u, v) + 2 * np.cross(u, np.cross(u, v))
cur = {}; temp = None; rows = []
want = set(np.arange(t0, t1, dt).round(1))
with open(d + '/bus.log') as f:
    for line in f:
        ts, _, fr = line.split()
        t = float(ts[1:-1]); 
        if E0 is None: E0 = t
        s = round(t - E0, 1)
        if s < t0 - 1: continue
        if s > t1: break
        cid, data = fr.split('#')
        if cid in ('192', '292', '392'):
            g = {'192': 0, '292': 1, '392': 2}[cid]; b = int.from_bytes(bytes.fromhex(data[:12]), 'little')
            for i in range(4): cur[4 * g + i] = ((b >> (12 * i)) & 0xFFF) * 0.125e-6
        elif cid == '391':
            temp = int.from_bytes(bytes.fromhex(data[:4]), 'little', signed=True) * 0.002 + 296.15
        elif cid == '392' or cid == '080':
            pass
        if cid == '392' and s in want: rows.append((s, dict(cur), temp))
T = np.genfromtxt(d + '/truth.csv', delimiter=',', skip_header=1)
jd0 = 2440587.5 + E0 / 86400.0
print(f"{'t':>7} {'sunf':>5} {'T_K':>7} {'err_deg':>7}  meas_B  truth_B  currents(+x -x +y -y +z -z, uA)")
for s, c, tk in rows:
    i = np.searchsorted(T[:, 0], s); q = T[i, 1:5]; r = T[i, 8:11]
    sb = rot(q, sun_I(jd0 + s / 86400.0))
    I = [c.get(2 * p, 0) for p in range(6)]
    m = np.array([I[0] - I[1], I[2] - I[3], I[4] - I[5]]); nm = np.linalg.norm(m)
    err = math.degrees(math.acos(np.clip(np.dot(m / nm, sb), -1, 1))) if nm > 0 else float('nan')
    print(f"{s:7.1f} {T[i,14]:5.2f} {tk:7.2f} {err:7.2f}  {np.round(m/nm if nm else m,3)} {np.round(sb,3)} {[round(x*1e6,1) for x in I]}")
