#!/usr/bin/env python3
"""Crest diagnostics of a BEM run's free-surface snapshots (surface/<t>.csv).

For each snapshot: the steepest chord (angle from the horizontal in degrees; 90 is
vertical, above 90 reversed), where it is (x/H), its length over the mean spacing,
the crest height there (largest y within 0.3 H), and the sawtooth index: the
largest |alternating part| of the turning angles between successive chords within
0.5 H of the steepest chord, t_j - (t_{j-1} + t_{j+1})/2, in degrees. A smooth
crest has a sawtooth index small against its largest turning angle; a node-scale
(2 dx) instability has turning angles that alternate in sign.

usage: crest.py RUN_DIR [T_MIN]   (H = 1 m, g = 9.81: t sqrt(g/H) printed)
"""
import math, os, sys

d = sys.argv[1]
tmin = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
ts = math.sqrt(1.0 / 9.81)
files = sorted(os.listdir(os.path.join(d, 'surface')), key=lambda f: float(f[:-4]))
print('t*      x/H     angle  chord/dx0  crest_y  max_turn  sawtooth  alt_signs')
for f in files:
    t = float(f[:-4])
    if t / ts < tmin:
        continue
    xs, ys = [], []
    for line in open(os.path.join(d, 'surface', f)):
        if line.startswith('#') or line.startswith('x'):
            continue
        a, b = line.split(',')
        xs.append(float(a)); ys.append(float(b))
    n = len(xs)
    dx0 = (xs[-1] - xs[0]) / (n - 1)
    ang = [math.degrees(math.atan2(ys[j+1]-ys[j], xs[j+1]-xs[j])) for j in range(n-1)]
    # steepest descending (front face, waves run to +x): most negative angle, or reversed
    steep = [(-a if a <= 0 else (180 - a if a > 90 else -1e9)) for a in ang]
    j = max(range(1, n-2), key=lambda k: steep[k])
    lo = max(1, j - 40); hi = min(n - 2, j + 40)
    turn = {k: ang[k] - ang[k-1] for k in range(lo, hi + 1)}
    near = [k for k in range(lo+1, hi) if abs(xs[k] - xs[j]) < 0.5]
    saw = max(abs(turn[k] - 0.5*(turn[k-1]+turn[k+1])) for k in near)
    mt = max(abs(turn[k]) for k in near)
    # longest run of alternating signs of the turning angle near the steep chord
    best = cur = 1
    for k in near[1:]:
        if turn[k] * turn[k-1] < 0:
            cur += 1; best = max(best, cur)
        else:
            cur = 1
    chord = math.hypot(xs[j+1]-xs[j], ys[j+1]-ys[j])
    cy = max(ys[k] for k in range(n) if abs(xs[k]-xs[j]) < 0.3)
    print(f'{t/ts:6.2f} {xs[j]:7.3f} {steep[j]:7.1f} {chord/dx0:8.3f} {cy:8.4f} {mt:8.2f} {saw:8.2f} {best:6d}')
