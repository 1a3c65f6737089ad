#!/usr/bin/python3
"""True gyro bias (gyro PDO 0x291 minus the truth rate, 20 s means) against the ADCS estimate (0x390)
and the IMU temperature (0x391), decoded from RUN_DIR/bus.log and truth.csv (sensor frame taken as body).
Usage: gyro_bias_check.py RUN_DIR t0 t1 dt"""
import sys, numpy as np
if len(sys.argv) < 5 or sys.argv[1] in ("-h", "--help"):
    print(__doc__); sys.exit(0)
d=sys.argv[1]; t0,t1,dt=map(float,sys.argv[2:5])
T=np.genfromtxt(d+'/truth.csv',delimiter=',',skip_header=1)
E0=None; g=[];b=[];tk=[]
def s16(h,i): return int.from_bytes(bytes.fromhex(h[4*i:4*i+4]),'little',signed=True)
with open(d+'/bus.log') as f:
    for line in f:
        ts,_,fr=line.split(); t=float(ts[1:-1])
        if E0 is None: E0=t
        s=t-E0
        if s<t0-30: continue
        if s>t1+30: break
        cid,data=fr.split('#')
        if cid=='291':
            r=(int(data[12:14],16)>>4)&7; sc=np.radians(1/(16.4*2**r))
            g.append((s,s16(data,0)*sc,s16(data,1)*sc,s16(data,2)*sc))
        elif cid=='390': b.append((s,s16(data,0)*2e-6,s16(data,1)*2e-6,s16(data,2)*2e-6))
        elif cid=='391': tk.append((s,s16(data,0)*0.002+296.15))
g=np.array(g);b=np.array(b);tk=np.array(tk)
w=np.column_stack([np.interp(g[:,0],T[:,0],T[:,5+i]) for i in range(3)])
tb=g[:,1:]-w
print(f"{'t':>6} {'T_K':>7} {'sunf':>4}  true bias x,y,z [mrad/s]    est bias          err")
for t in np.arange(t0,t1,dt):
    s=(g[:,0]>=t-10)&(g[:,0]<t+10); sb=(b[:,0]>=t-10)&(b[:,0]<t+10)
    tb_=tb[s].mean(0)*1e3; eb=b[sb,1:].mean(0)*1e3 if sb.any() else np.full(3,np.nan)
    i=np.searchsorted(tk[:,0],t); j=np.searchsorted(T[:,0],t)
    print(f"{t:6.0f} {tk[min(i,len(tk)-1),1]:7.2f} {T[min(j,len(T)-1),14]:4.2f}  {np.round(tb_,3)}  {np.round(eb,3)}  {np.round(eb-tb_,3)}")
