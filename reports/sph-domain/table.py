#!/usr/bin/env python3
"""The table of reports/sph-domain from the runs of run.sh: eps_R (eq. B.3, the
`eps_r` example of the bem crate) of the trimmed SPH run against the whole-tank one,
and of the whole-tank SPH run against the BEM, at each probe over [0, t_end] and on
the free surface at t_end over [0, x0] (x0: the start of the trimmed run's damping
zone; the surfaces are cut at x0 before the comparison).

Usage: table.py EPS_R_BINARY RUNS_DIR > domain.csv
"""
import json, os, shutil, subprocess, sys, tempfile

eps_r, runs = sys.argv[1], sys.argv[2]


def cut(src, dst, x0):
    """A copy of run `src` in `dst` with its surface snapshots cut at x <= x0."""
    os.makedirs(os.path.join(dst, "surface"))
    shutil.copy(os.path.join(src, "probes.csv"), dst)
    for f in os.listdir(os.path.join(src, "surface")):
        lines = open(os.path.join(src, "surface", f)).read().splitlines()
        keep = [lines[0]] + [l for l in lines[1:] if float(l.split(",")[0]) <= x0]
        open(os.path.join(dst, "surface", f), "w").write("\n".join(keep) + "\n")


def compare(ref, run, t):
    out = subprocess.run([eps_r, ref, run, "--surface", "%.4f" % t],
                         capture_output=True, text=True, check=True).stdout
    return dict((l.split()[0], float(l.split()[1])) for l in out.splitlines())


print("case,resolution,where,domain_end_m,zone_start_m,eps_r_trimmed_vs_whole,eps_r_sph_vs_bem,ratio,particles_trimmed,particles_whole,wall_s_trimmed,wall_s_whole")
for case in ["dw_01", "dw_07"]:
    bem = os.path.join(runs, case + "_bem")
    for r in [20, 30, 40]:
        trim = os.path.join(runs, "%s_sph_%d_trim" % (case, r))
        whole = os.path.join(runs, "%s_sph_%d_whole" % (case, r))
        if not all(os.path.isfile(os.path.join(d, "summary.json")) for d in [trim, whole, bem]):
            continue
        st = json.load(open(os.path.join(trim, "summary.json")))
        sw = json.load(open(os.path.join(whole, "summary.json")))
        end = st["sph_domain_end_m"]
        x0 = end - st["damping_length_m"]
        t = st["t_end"]
        with tempfile.TemporaryDirectory() as tmp:
            d = {k: os.path.join(tmp, k) for k in ["trim", "whole", "bem"]}
            cut(trim, d["trim"], x0)
            cut(whole, d["whole"], x0)
            cut(bem, d["bem"], x0)
            a = compare(d["whole"], d["trim"], t)
            b = compare(d["bem"], d["whole"], t)
        for k in a:
            print("%s,%d,%s,%.6g,%.6g,%.3e,%.3e,%.3f,%d,%d,%.0f,%.0f" % (
                case, r, k, end, x0, a[k], b[k], a[k] / b[k],
                st["particles"], sw["particles"], st["wall_time"], sw["wall_time"]))
