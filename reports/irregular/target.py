"""The measured spectra of spectra.csv against the case's JONSWAP target over
[0.7, 2] fp, both smoothed by a running mean over 5 bins (as `nwt analyse` does
when the case is given). Usage: python3 target.py DIR/analysis/spectra.csv"""
import math, sys

HS, TP, GAMMA, N = 0.05, 3.1928, 3.3, 200
FP = 1 / TP
F_MIN, F_MAX = 0.5 * FP, 2.5 * FP


def shape(f):
    # Goda (2000) eq. 2.12 form of JONSWAP, unnormalized (tank/src/sea.rs).
    s = 0.07 if f <= FP else 0.09
    r = math.exp(-((f - FP) ** 2) / (2 * s * s * FP * FP))
    return FP**4 * f**-5 * math.exp(-1.25 * (FP / f) ** 4) * GAMMA**r


df_c = (F_MAX - F_MIN) / N
var = sum(shape(F_MIN + (j + 0.5) * df_c) * df_c for j in range(N))
scale = HS * HS / 16 / var

rows = [l.strip().split(",") for l in open(sys.argv[1]) if not l.startswith("#")]
head, data = rows[0], [[float(v) for v in r] for r in rows[1:]]
f = [r[0] for r in data]


def smooth(v, b=5):
    h = b // 2
    return [sum(v[max(0, k - h): k + h + 1]) / len(v[max(0, k - h): k + h + 1]) for k in range(len(v))]


t = smooth([scale * shape(x) if x > 0 else 0.0 for x in f])
print("probe,largest_abs_ratio_minus_1,at_f_over_fp")
for c, name in enumerate(head[1:], start=1):
    if name == "target":
        continue
    m = smooth([r[c] for r in data])
    worst = max(((abs(m[k] / t[k] - 1), f[k] / FP) for k in range(len(f)) if 0.7 * FP <= f[k] <= 2 * FP))
    print(f"{name},{worst[0]:.4f},{worst[1]:.3f}")
