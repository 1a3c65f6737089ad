#!/usr/bin/python3
"""Largest total pointing angle from truth.csv alone (no bus.log needed), against nadir in the scenario's
orbit frame, from a start time on. For campaigns kept without bus.log, where `adcs-bench metrics` cannot
run. Checked against `adcs-bench metrics` (ape.csv angle_deg) to 0.1 deg.
Usage: truth_pointing.py [--frame jnanam|pegasus] [--from T_S] [--step N] RUN_DIR...
  jnanam:  X nadir, Z along the velocity, Y = Z x X (JNANAM "Orbit Frame")
  pegasus: x along track, z nadir, y = z x x (Pegasus eq. 2.18)"""
import sys
import numpy as np

def dcm_BI(w, x, y, z):
    # The bench's q_BI (scalar first): returns the matrix whose transpose maps inertial to body.
    return np.array([[1-2*(y*y+z*z), 2*(x*y+w*z), 2*(x*z-w*y)],
                     [2*(x*y-w*z), 1-2*(x*x+z*z), 2*(y*z+w*x)],
                     [2*(x*z+w*y), 2*(y*z-w*x), 1-2*(x*x+y*y)]])

def target_TI(r, v, frame):
    nadir = -r / np.linalg.norm(r)
    h = np.cross(r, v); h /= np.linalg.norm(h)
    if frame == 'pegasus':
        yv = -h; xv = np.cross(yv, nadir); return np.vstack([xv, yv, nadir])
    zv = np.cross(nadir, h)  # in-plane along the velocity, normal to r: Z = X x Y with Y = h
    return np.vstack([nadir, h, zv])

def main(argv):
    if not argv or argv[0] in ('-h', '--help'):
        print(__doc__); return 0
    frame, t0, step, dirs = 'jnanam', 0.0, 10, []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == '--frame': frame = argv[i + 1]; i += 2
        elif a == '--from': t0 = float(argv[i + 1]); i += 2
        elif a == '--step': step = int(argv[i + 1]); i += 2
        else: dirs.append(a); i += 1
    if frame not in ('jnanam', 'pegasus'):
        print(f'unknown frame {frame!r}: jnanam or pegasus', file=sys.stderr); return 2
    rc = 0
    for d in dirs:
        try:
            T = np.genfromtxt(d + '/truth.csv', delimiter=',', names=True, invalid_raise=False)
        except OSError as e:
            print(f'{d}: {e}', file=sys.stderr); rc = 1; continue
        sel = np.where(T['t_s'] >= t0)[0][::step]
        worst, at = 0.0, float('nan')
        for k in sel:
            R = dcm_BI(T['q_BI_w'][k], T['q_BI_x'][k], T['q_BI_y'][k], T['q_BI_z'][k])
            r = np.array([T['r_I_km_x'][k], T['r_I_km_y'][k], T['r_I_km_z'][k]])
            v = np.array([T['v_I_km_s_x'][k], T['v_I_km_s_y'][k], T['v_I_km_s_z'][k]])
            E = R.T @ target_TI(r, v, frame).T
            ang = np.degrees(np.arccos(np.clip((np.trace(E) - 1) / 2, -1, 1)))
            if ang > worst: worst, at = ang, T['t_s'][k]
        print(f'{d}: largest angle from {t0:.0f} s: {worst:.1f} deg at {at:.0f} s')
    return rc

if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
