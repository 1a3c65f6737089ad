#!/usr/bin/python3
"""Per run of an adcs-bench campaign (DIR/campaign.json, runs kept with --keep all): sunlit APE and its axes,
eclipse APE, AKE mean and max, estimator resets, saturated-cycle share, LQR rate-limit cycles, and the
run's dispersions (inertia in % of 2.17e-3, residual dipole minus m_hat, initial rate). Usage: campaign_runs.py DIR"""
import json, sys, numpy as np
if len(sys.argv) < 2 or sys.argv[1] in ('-h', '--help'):
    print(__doc__); sys.exit(0)
c = json.load(open(sys.argv[1] + '/campaign.json'))
print(f"{'run':>3} {'APEsun':>6} {'x':>5} {'y':>5} {'z':>5} {'APEecl':>6} {'AKEsun':>6} {'AKEmax':>6} {'resets':>6} {'sat%':>5} {'rlim':>6} {'J/J0-1 (%)':>18} {'dm_res (mA m2)':>18} {'w0':>20}")
for r in c['results']:
    d = r['dispersions']
    if not r['ok']:
        print(f"{r['index']:3d} failed: {r['reason'][:100]}"); continue
    m = json.load(open(r['run_dir'] + '/metrics.json'))
    p = m['pointing']['sunlit']; f = m['fsw']
    J = np.array(d.get('mass.inertia_kg_m2', [np.nan]*3)).ravel()[:3]
    J0 = 2.17e-3
    dm = np.array(d.get('disturbances.residual_dipole_const_Am2', [np.nan]*3)) - np.array([0.048, 0.051, 0.047])
    w = np.array(d.get('initial.omega_BI_B_rad_s', [np.nan]*3))
    cyc = f.get('cycles_stepped', f.get('cycles', 1))
    print(f"{r['index']:3d} {p['ape_mean_deg']:6.2f} {p['ape_axis_mean_deg']['x']:5.2f} {p['ape_axis_mean_deg']['y']:5.2f} {p['ape_axis_mean_deg']['z']:5.2f} "
          f"{m['pointing']['eclipse']['ape_mean_deg']:6.2f} {p['ake_mean_deg']:6.2f} {max(p['ake_angle_max_deg'], m['pointing']['eclipse']['ake_angle_max_deg']):6.2f} {f.get('estimator_resets')!s:>6} "
          f"{100.0 * f.get('dipole_saturated_cycles', 0) / max(1, cyc):5.1f} {f.get('lqr_rate_limit_cycles', '-')!s:>6} {np.array2string((J/J0-1)*100, precision=1):>18} {np.array2string(dm*1e3, precision=1):>18} {np.array2string(w, precision=4):>20}")
