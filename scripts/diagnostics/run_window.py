#!/usr/bin/python3
"""Time series of a run between t0 and t1 every dt: sun fraction, APE/AKE angle + axes, estimate valid, mode, |w|, bias est."""
import sys, numpy as np
if len(sys.argv) < 2 or sys.argv[1] in ('-h', '--help'):
    print(__doc__); sys.exit(0)
d, t0, t1, dt = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
def load(p):
    with open(p) as f: h = f.readline().strip().split(',')
    a = np.genfromtxt(p, delimiter=',', skip_header=1)
    return {k: a[:, i] for i, k in enumerate(h)}
T = load(d + '/truth.csv'); A = load(d + '/metrics/ape.csv'); K = load(d + '/metrics/ake.csv'); M = load(d + '/metrics/telemetry.csv')
def at(S, t):
    i = np.searchsorted(S['t_s'], t); return min(i, len(S['t_s']) - 1)
print(f"{'t':>7} {'sun':>4} {'APE':>6} {'AKE':>6} {'akex':>6} {'akey':>6} {'akez':>6} {'val':>3} {'ecl':>3} {'|w|':>7} {'bias_x':>9} {'bias_y':>9} {'bias_z':>9} {'m_x':>7} {'m_y':>7} {'m_z':>7}")
for t in np.arange(t0, t1, dt):
    i, j, k, m = at(T, t), at(A, t), at(K, t), at(M, t)
    w = np.linalg.norm([T['omega_BI_B_x'][i], T['omega_BI_B_y'][i], T['omega_BI_B_z'][i]])
    kk = f"{K['angle_deg'][k]:6.2f} {K['x_deg'][k]:6.2f} {K['y_deg'][k]:6.2f} {K['z_deg'][k]:6.2f}" if abs(K['t_s'][k] - t) < 1.5 else f"{'-':>6} {'':>6} {'':>6} {'':>6}"
    print(f"{t:7.0f} {T['sun_fraction'][i]:4.2f} {A['angle_deg'][j]:6.2f} {kk} {int(M['estimate_valid'][m]):3d} {int(M['eclipse'][m]):3d} {w:7.4f} "
          f"{M['gyro_bias_x'][m]:9.2e} {M['gyro_bias_y'][m]:9.2e} {M['gyro_bias_z'][m]:9.2e} {T['dipole_B_x'][i]:7.4f} {T['dipole_B_y'][i]:7.4f} {T['dipole_B_z'][i]:7.4f}")
