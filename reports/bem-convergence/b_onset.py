#!/usr/bin/env python3
"""B = u_x / c (Barthelemy et al. 2018) of the crests printed by the example
crest_kinematics (lines `t x y u_x`): crests are tracked from one output time to
the next (the nearest crest within 0.1 m downstream), c is the central difference
of the crest's x over +-K output times; printed per crest track with y above Y_TOP:
t sqrt(g/H), x/H, y/H, u_x, c, B (H = 1 m, g = 9.81).

usage: b_onset.py FILE [Y_TOP] [K] [T*_MIN T*_MAX]"""
import math, sys
ts = math.sqrt(1 / 9.81)
rows = [l.split() for l in open(sys.argv[1]) if not l.startswith('#')]
ytop = float(sys.argv[2]) if len(sys.argv) > 2 else 0.12
k = int(sys.argv[3]) if len(sys.argv) > 3 else 2
tlo, thi = (float(sys.argv[4]), float(sys.argv[5])) if len(sys.argv) > 5 else (0, 1e9)
frames = {}
for r in rows:
    t, x, y, u = map(float, r)
    frames.setdefault(t, []).append((x, y, u))
times = sorted(frames)
tracks = []  # list of lists of (t, x, y, u)
open_tracks = []
for t in times:
    new_open = []
    for (x, y, u) in frames[t]:
        best = None
        for tr in open_tracks:
            dx = x - tr[-1][1]
            if -0.02 <= dx <= 0.1 and (best is None or abs(dx) < abs(x - best[-1][1])):
                best = tr
        if best is not None and best[-1][0] < t:
            best.append((t, x, y, u)); new_open.append(best); open_tracks.remove(best)
        else:
            tr = [(t, x, y, u)]; tracks.append(tr); new_open.append(tr)
    open_tracks = new_open
for tr in tracks:
    if max(p[2] for p in tr) < ytop or len(tr) < 2 * k + 1:
        continue
    print(f'# crest track from t* = {tr[0][0]/ts:.2f} (x/H = {tr[0][1]:.2f}) to {tr[-1][0]/ts:.2f} ({tr[-1][1]:.2f})')
    bmax = (0, None)
    for i in range(k, len(tr) - k):
        t, x, y, u = tr[i]
        c = (tr[i + k][1] - tr[i - k][1]) / (tr[i + k][0] - tr[i - k][0])
        if y >= ytop and tlo <= t / ts <= thi:
            b = u / c
            print(f'{t/ts:7.2f} {x:7.3f} {y:7.4f} {u:7.3f} {c:7.3f} {b:6.3f}')
            if b > bmax[0]:
                bmax = (b, t / ts)
    print(f'# max B {bmax[0]:.3f} at t* = {bmax[1]}')
