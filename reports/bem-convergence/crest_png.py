#!/usr/bin/env python3
"""Draws free-surface snapshots near a crest into a small PNG without any plotting
library: one colour per curve, nodes as dots, grid lines every 0.1 m in x and 0.02 m
in y (axes equal in scale), no text (the legend is in README.md).

usage: crest_png.py OUT.png X0 X1 Y0 Y1 FILE:RRGGBB...   (FILE: a surface/<t>.csv)"""
import struct, sys, zlib

out, x0, x1, y0, y1 = sys.argv[1], *map(float, sys.argv[2:6])
W = 900
H = int(W * (y1 - y0) / (x1 - x0))
img = [[(255, 255, 255)] * W for _ in range(H)]

def px(x, y):
    return (x - x0) / (x1 - x0) * (W - 1), (y1 - y) / (y1 - y0) * (H - 1)

def put(i, j, c):
    if 0 <= i < W and 0 <= j < H:
        img[j][i] = c

def line(a, b, c):
    (xa, ya), (xb, yb) = a, b
    n = int(max(abs(xb - xa), abs(yb - ya))) + 1
    for k in range(n + 1):
        t = k / n
        put(int(round(xa + t * (xb - xa))), int(round(ya + t * (yb - ya))), c)

g = (220, 220, 220)
k = int(x0 * 10)
while k / 10 <= x1:
    line(px(k / 10, y0), px(k / 10, y1), g); k += 1
k = int(y0 * 50)
while k / 50 <= y1:
    line(px(x0, k / 50), px(x1, k / 50), g); k += 1
for spec in sys.argv[6:]:
    f, col = spec.rsplit(':', 1)
    c = tuple(int(col[i:i + 2], 16) for i in (0, 2, 4))
    pts = []
    for l in open(f):
        if l[0] in '#x':
            continue
        a, b = map(float, l.split(','))
        if x0 - 0.05 <= a <= x1 + 0.05:
            pts.append(px(a, b))
    for a, b in zip(pts, pts[1:]):
        line(a, b, c)
    for (a, b) in pts:
        for di in (-2, -1, 0, 1, 2):
            for dj in (-2, -1, 0, 1, 2):
                if abs(di) + abs(dj) <= 2:
                    put(int(round(a)) + di, int(round(b)) + dj, c)
raw = b''.join(b'\x00' + bytes(v for p in row for v in p) for row in img)
def chunk(t, d):
    return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', W, H, 8, 2, 0, 0, 0)) \
    + chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b'')
open(out, 'wb').write(png)
