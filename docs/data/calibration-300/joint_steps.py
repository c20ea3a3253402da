#!/usr/bin/env python3
"""Recomputes the joint steps of a crush calibration from its calibration.csv, independently of
the C++ (include/crush/calibrate/calibrate.hpp, step 3b): for each `joint` row, the closest
evaluation so far, the local least-squares J of (ln m, ln sigma_0) on (ln SD/Av, ln Av), the
Newton step, the trust region, and the (SD/Av, Av) it asks for, printed beside the row's own.

    python3 joint_steps.py CSV [--target-m 3.5] [--target-sigma0 40e3] [--tests 300]

Default tolerances only (a quarter of the standard error, docs/calibration.md)."""
import argparse
import csv
import math

ap = argparse.ArgumentParser()
ap.add_argument("csv")
ap.add_argument("--target-m", type=float, default=3.5)
ap.add_argument("--target-sigma0", type=float, default=40e3)
ap.add_argument("--tests", type=int, default=300)
a = ap.parse_args()
ms, ss = a.target_m, a.target_sigma0
tm = 0.25 * math.sqrt(6) / math.pi / math.sqrt(a.tests)
ts = 0.25 * math.sqrt(1.109) / (ms * math.sqrt(a.tests))


def miss(e):
    return max(abs(math.log(e["m"] / ms)) / tm, abs(e["s"] / ss - 1) / ts)


ev = [dict(x=math.log(float(r["sd_over_mean"])), y=math.log(float(r["mean_Pa"])), m=float(r["m"]),
           s=float(r["sigma0_Pa"]), ph=r["phase"], n=int(r["evaluation"])) for r in csv.DictReader(open(a.csv))]
grow, limit = 1.0, float("inf")
for k, e in enumerate(ev):
    if e["ph"] != "joint":
        continue
    have = []  # the evaluations on the search seeds so far, each point once (a repeat is cached)
    for q in ev[:k]:
        if q["ph"] != "verify" and not any(abs(q["x"] - h["x"]) <= 1e-9 and abs(q["y"] - h["y"]) <= 1e-9 for h in have):
            have.append(q)
    b = min(have, key=miss)
    near = sorted(have, key=lambda q: math.hypot(q["x"] - b["x"], q["y"] - b["y"]))
    for cnt in range(min(6, len(near)), len(near) + 1):  # 6 nearest, more while they span < 0.01
        pts = near[:cnt]
        n = len(pts)
        mx, my = sum(q["x"] for q in pts) / n, sum(q["y"] for q in pts) / n
        sxx = sum((q["x"] - mx) ** 2 for q in pts)
        syy = sum((q["y"] - my) ** 2 for q in pts)
        sxy = sum((q["x"] - mx) * (q["y"] - my) for q in pts)
        lmax = (sxx + syy) / (2 * n) + math.hypot((sxx - syy) / (2 * n), sxy / n)
        if math.sqrt(max((sxx * syy - sxy * sxy) / (n * n) / lmax, 0)) >= 0.01:
            break
    J = []
    for key in ("m", "s"):
        mu = sum(math.log(q[key]) for q in pts) / n
        sxu = sum((q["x"] - mx) * (math.log(q[key]) - mu) for q in pts)
        syu = sum((q["y"] - my) * (math.log(q[key]) - mu) for q in pts)
        d = sxx * syy - sxy * sxy
        J.append(((syy * sxu - sxy * syu) / d, (sxx * syu - sxy * sxu) / d))
    fm, fs = math.log(ms / b["m"]), math.log(ss / b["s"])
    det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
    nx, ny = (J[1][1] * fm - J[0][1] * fs) / det, (J[0][0] * fs - J[1][0] * fm) / det
    box = [[min(q[c] for q in pts + [b]), max(q[c] for q in pts + [b])] for c in ("x", "y")]

    def room(f, d, lim, margin):
        return 1.0 if d == 0 else min(1.0, ((lim[1] + margin if d > 0 else lim[0] - margin) - f) / d)

    full = max(abs(nx) / 0.25, abs(ny) / 0.2)
    sh = min(room(b["x"], nx, box[0], grow * 0.25), room(b["y"], ny, box[1], grow * 0.2), limit / full)
    print(f"#{e['n']}: from #{b['n']} (miss {miss(b):.2f}), {n} points, "
          f"J = [[{J[0][0]:.2f}, {J[0][1]:.2f}], [{J[1][0]:.2f}, {J[1][1]:.2f}]], step x {sh:.3f}: "
          f"asks SD/Av {math.exp(b['x'] + sh * nx):.5g} Av {math.exp(b['y'] + sh * ny):.6g}; "
          f"row SD/Av {math.exp(e['x']):.5g} Av {math.exp(e['y']):.6g}, m {e['m']:.4f}, "
          f"sigma_0 {e['s']:.1f}, miss {miss(e):.2f}")
    if miss(e) < miss(b):
        if sh < 1:
            grow, limit = grow * 2, limit * 2
    else:
        grow, limit = grow / 2, 0.5 * sh * full
