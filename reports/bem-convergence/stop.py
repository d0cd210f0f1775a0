#!/usr/bin/env python3
"""The nodes around the first reversed chord of a run's last surface (the stop):
index, x, y, chord length and chord angle (degrees; waves run towards +x, so a
front face descends, a reversed chord has |angle| > 90).

usage: stop.py RUN_DIR [HALF_WIDTH_NODES] [SNAPSHOT_FILE]"""
import math, os, sys
d = sys.argv[1]
w = int(sys.argv[2]) if len(sys.argv) > 2 else 10
f = sys.argv[3] if len(sys.argv) > 3 else sorted(os.listdir(d + '/surface'), key=lambda s: float(s[:-4]))[-1]
xs, ys = [], []
for l in open(os.path.join(d, 'surface', f)):
    if l[0] in '#x':
        continue
    a, b = l.split(',')
    xs.append(float(a)); ys.append(float(b))
rev = [k for k in range(1, len(xs) - 2) if xs[k + 1] <= xs[k]]
j = rev[0] if rev else max(range(len(ys)), key=lambda k: ys[k])
print(f'{f}: {len(xs)} nodes, first reversed chord {j if rev else None}')
for k in range(max(0, j - w), min(len(xs) - 1, j + w)):
    ang = math.degrees(math.atan2(ys[k + 1] - ys[k], xs[k + 1] - xs[k]))
    print(f'{k:5d} {xs[k]:9.4f} {ys[k]:8.4f}  chord {math.hypot(xs[k+1]-xs[k], ys[k+1]-ys[k]):.4f}  angle {ang:7.1f}')
