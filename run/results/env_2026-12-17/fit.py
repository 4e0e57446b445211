import subprocess, re, sys, os, json, numpy as np, time
# fit.py EPISODES ITERATIONS [redundant]: the three-joint arm from a first guess, or (redundant) the
# arm with the wrist-pitch link, started from the three-joint fit's best (best1.json)
REDUNDANT = len(sys.argv) > 3 and sys.argv[3] == 'redundant'
FREE = len(sys.argv) > 3 and sys.argv[3] == 'free'  # the calibrated free hand's own parameters
names = ['sy','sz','L1','L2','d','m1','m2','damp','wdamp','hinertia','wf','hmass']
x0 = dict(sy=0.0, sz=0.7, L1=0.49, L2=0.49, d=0.2, m1=4.0, m2=2.5, damp=10, wdamp=10, hinertia=0.005, wf=0.0, hmass=0.132)
logp = {'m1','m2','damp','wdamp','hinertia','hmass'}
scale = dict(sy=0.1, sz=0.1, L1=0.05, L2=0.05, d=0.05, wf=10.0)
if FREE:
    # the hand's mass stays: it sets the weld's force scale, matched to the genuine arm's
    names = ['shy', 'shz', 'stop', 'stop_tc', 'dmp_r', 'dmp', 'hdamp', 'weight', 'rinertia']
    x0 = dict(shy=0.0, shz=0.33, stop=0.83, stop_tc=0.02, dmp_r=0.71, dmp=300.0, hdamp=40.0,
              hmass=0.132, weight=32.6, rinertia=0.005)
    logp = {'stop_tc', 'dmp', 'hdamp', 'hmass', 'rinertia'}
    scale = dict(shy=0.05, shz=0.05, stop=0.02, dmp_r=0.03, weight=5.0)
    if os.environ.get('FIT_X0'): x0 = json.load(open(os.environ['FIT_X0']))  # restart from a point
if REDUNDANT:
    names += ['L3', 'm3', 'wlim']
    x0 = json.load(open('/tmp/probe/best1.json'))
    x0.update(L3=0.12, d=x0['d'] - 0.06, L2=x0['L2'] - 0.06, m3=0.8, wlim=0.8)
    logp |= {'m3', 'wlim'}
    scale['L3'] = 0.05
def decode(v):
    P = {}
    for i, n in enumerate(names):
        P[n] = x0[n] * float(np.exp(v[i])) if n in logp else x0[n] + v[i] * scale[n]
    return P
EP = int(sys.argv[1]) if len(sys.argv) > 1 else 5
log = open('/tmp/probe/fit%s_log.jsonl' % ('2' if REDUNDANT else '3' if FREE else ''), 'a')
GEN = '/tmp/probe/genfree.py' if FREE else '/tmp/probe/genarm.py'
def evaluate(P):
    subprocess.run(['/usr/bin/python3', GEN] + ['%s=%r' % (k, v) for k, v in P.items()], check=True, capture_output=True)
    r = subprocess.run(['/tmp/armexp/build/paco_mt10', 'scripted', '--align', '--episodes', str(EP), '--threads', '2', '--assets', '/work/shared/metaworld_v2_assets'], capture_output=True, text=True)
    mx, mn = [], []
    for line in r.stdout.splitlines():
        m = re.search(r'max hand deviation ([\d.]+) m\s+mean ([\d.]+) m', line)
        if m: mx.append(float(m.group(1))); mn.append(float(m.group(2)))
    if len(mx) != 10: return 1e3, mx, mn
    f = sum(mx) + 2 * sum(mn)
    return f, mx, mn
best = [1e9]
def obj(v):
    P = decode(v)
    if FREE:
        if P['dmp_r'] >= P['stop']: return 1e3
    elif P['L1'] < 0.2 or P['L2'] < 0.2 or P['d'] < (0.03 if REDUNDANT else 0.05): return 1e3
    if REDUNDANT and P['L3'] < 0.02: return 1e3
    f, mx, mn = evaluate(P)
    log.write(json.dumps(dict(P=P, f=f, mx=mx, mn=mn, ep=EP)) + '\n'); log.flush()
    if f < best[0]:
        best[0] = f
        print('%.4f max %.4f %s' % (f, max(mx) if mx else -1, ' '.join('%s=%.4g' % kv for kv in P.items())), flush=True)
    return f
# Nelder-Mead
n = len(names); v0 = np.zeros(n)
simplex = [v0] + [v0 + np.eye(n)[i] * 0.5 for i in range(n)]
fs = [obj(v) for v in simplex]
for it in range(int(sys.argv[2]) if len(sys.argv) > 2 else 150):
    o = np.argsort(fs); simplex = [simplex[i] for i in o]; fs = [fs[i] for i in o]
    c = np.mean(simplex[:-1], axis=0)
    xr = c + (c - simplex[-1]); fr = obj(xr)
    if fr < fs[0]:
        xe = c + 2 * (c - simplex[-1]); fe = obj(xe)
        if fe < fr: simplex[-1], fs[-1] = xe, fe
        else: simplex[-1], fs[-1] = xr, fr
    elif fr < fs[-2]:
        simplex[-1], fs[-1] = xr, fr
    else:
        xc = c + 0.5 * (simplex[-1] - c); fc = obj(xc)
        if fc < fs[-1]: simplex[-1], fs[-1] = xc, fc
        else:
            for i in range(1, n + 1):
                simplex[i] = simplex[0] + 0.5 * (simplex[i] - simplex[0]); fs[i] = obj(simplex[i])
print('done', fs[0])
