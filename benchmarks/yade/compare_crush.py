#!/usr/bin/env python3
"""Cross-check of crush against YADE 2023.02a on identical configurations (not run by CI).

Runs, on the same sub-spheres, bonds, strengths and parameters:
  1. unbreakable bonds: the elastic force-displacement curves, step by step, same dt;
  2. one breakable sample: the first bonds to break (step, bond, mode) and the platen
     displacement at the first break;
  3. N breakable samples (YADE draws the strengths, crush reads them from YADE's bonds.csv):
     the two peak-force distributions (two-sample Kolmogorov-Smirnov, medians, Weibull moduli).

Usage (from benchmarks/yade, after building crush):
  python3 compare_crush.py --crush ../../build/bin/crush --out out/compare [--samples 30]
Writes OUT/report.json and OUT/report.md; docs/validation.md quotes them.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def sh(cmd, log=None):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if log:
        with open(log, "w") as f:
            f.write(" ".join(cmd) + "\n" + p.stdout + p.stderr)
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
    return p.stdout, time.time() - t0


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def yade(args, out_dir, *extra):
    os.makedirs(out_dir, exist_ok=True)
    cmd = ["yade", "-j1", "-n", "-x", os.path.join(HERE, "diametral.py"), "--spheres", args.spheres,
           "--out-dir", out_dir, "--interaction-factor", str(args.interaction_factor),
           "--platen-young", str(args.platen_young), *map(str, extra)]
    _, secs = sh(cmd, os.path.join(out_dir, "yade.log"))
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f), secs


def crush(args, out_dir, bonds, dt, *extra):
    os.makedirs(out_dir, exist_ok=True)
    cmd = [args.crush, "test", "--spheres", args.spheres, "--bonds", bonds, "--dt", repr(dt),
           "--platen-young", str(args.platen_young), "--json", *map(str, extra)]
    out, secs = sh(cmd, os.path.join(out_dir, "crush.log"))
    return json.loads(out), secs


def previous_sample(ydir, cdir, seed, velocity, cap):
    """The results of a sample an earlier run finished (the resume): YADE's summary.json and crush's
    log, whose first line is the command and the rest its JSON. Reused only if both are complete and
    were run with this velocity and cap; otherwise None (the sample is run again)."""
    try:
        with open(os.path.join(ydir, "summary.json")) as f:
            ysum = json.load(f)
        with open(os.path.join(cdir, "crush.log")) as f:
            cmd, _, out = f.read().partition("\n")
        csum = json.loads(out)
    except (OSError, ValueError):
        return None
    words = cmd.split()
    def arg(name):
        return float(words[words.index(name) + 1]) if name in words else None
    if (ysum.get("stop_reason") is None or ysum.get("args", {}).get("velocity") != velocity
            or ysum["args"].get("seed") != seed or arg("--velocity") != velocity
            or arg("--max-strain") != cap or "peak_force" not in csum):
        return None
    # The times are the programs' own (a fresh run times the whole process, start-up included).
    return (ysum, ysum.get("wall_seconds", float("nan"))), (csum, csum.get("wall_seconds", float("nan")))


def ks_two_sample(a, b):
    """D and the asymptotic p-value (Kolmogorov distribution with Stephens' small-sample factor)."""
    a, b = sorted(a), sorted(b)
    n, m = len(a), len(b)
    i = j = 0
    d = 0.0
    while i < n and j < m:
        x = min(a[i], b[j])
        while i < n and a[i] <= x:
            i += 1
        while j < m and b[j] <= x:
            j += 1
        d = max(d, abs(i / n - j / m))
    ne = n * m / (n + m)
    lam = (math.sqrt(ne) + 0.12 + 0.11 / math.sqrt(ne)) * d
    p = 2 * sum((-1) ** (k - 1) * math.exp(-2 * k * k * lam * lam) for k in range(1, 101))
    return d, min(1.0, max(0.0, p))


def weibull_m(x):
    """Maximum-likelihood Weibull modulus (bisection on the profile equation)."""
    lx = [math.log(v) for v in x]
    mean_l = sum(lx) / len(lx)
    top = max(lx)

    def g(m):
        w = [math.exp(m * (l - top)) for l in lx]
        return sum(wi * l for wi, l in zip(w, lx)) / sum(w) - mean_l - 1 / m

    lo, hi = 0.01, 200.0
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        (lo, hi) = (mid, hi) if g(mid) < 0 else (lo, mid)
    return math.sqrt(lo * hi)


def median(x):
    s = sorted(x)
    n = len(s)
    return 0.5 * (s[(n - 1) // 2] + s[n // 2])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--crush", default=os.path.join(HERE, "..", "..", "build", "bin", "crush"))
    ap.add_argument("--spheres", default=os.path.join(HERE, "data", "paper_particle_spheres.csv"))
    ap.add_argument("--out", default=os.path.join(HERE, "out", "compare"))
    ap.add_argument("--interaction-factor", type=float, default=1.1)
    ap.add_argument("--platen-young", type=float, default=1e12)
    ap.add_argument("--samples", type=int, default=30)
    ap.add_argument("--velocity", type=float, default=1e-3, help="breakable runs (m/s)")
    ap.add_argument("--elastic-velocity", type=float, default=1e-2)
    ap.add_argument("--elastic-steps", type=int, default=20000)
    ap.add_argument("--cap", type=float, default=0.05, help="displacement cap, fraction of the grain height")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    report = {"spheres": args.spheres, "interaction_factor": args.interaction_factor,
              "platen_young": args.platen_young}

    # 1. Elastic curves.
    ydir = os.path.join(args.out, "elastic_yade")
    ys, _ = yade(args, ydir, "--unbreakable", "--velocity", args.elastic_velocity, "--max-steps",
                 args.elastic_steps + 1, "--record-every", 1)
    dt = ys["dt_s"]
    cdir = os.path.join(args.out, "elastic_crush")
    crush(args, cdir, os.path.join(ydir, "bonds.csv"), dt, "--unbreakable", "--velocity", args.elastic_velocity,
          "--max-steps", args.elastic_steps, "--stop-drop", 0, "--curve", os.path.join(cdir, "curve.csv"),
          "--curve-every", 1)
    ycurve = {int(r["step"]) - 1: r for r in read_csv(os.path.join(ydir, "curve.csv"))}  # YADE step 0 bonds
    ccurve = read_csv(os.path.join(cdir, "curve.csv"))
    fmax = max(abs(float(r["force_top_N"])) for r in ycurve.values())
    worst, first_1e6, compared = 0.0, None, 0
    for r in ccurve:
        k = int(r["step"])
        if k not in ycurve:
            continue
        compared += 1
        for col in ("force_top_N", "force_bottom_N"):
            e = abs(abs(float(ycurve[k][col])) - abs(float(r[col]))) / fmax
            worst = max(worst, e)
            if e > 1e-6 and first_1e6 is None:
                first_1e6 = k
    report["elastic"] = {"steps_compared": compared, "dt": dt, "max_force_N": fmax,
                         "max_relative_deviation": worst, "first_step_above_1e-6": first_1e6,
                         "velocity": args.elastic_velocity}
    print("elastic:", report["elastic"], flush=True)

    # 2. First breaks of one sample.
    ydir = os.path.join(args.out, "breaks_yade")
    yade(args, ydir, "--velocity", args.velocity, "--max-steps", 3001, "--record-every", 1, "--event-every", 1,
         "--seed", 1)
    cdir = os.path.join(args.out, "breaks_crush")
    crush(args, cdir, os.path.join(ydir, "bonds.csv"), dt, "--velocity", args.velocity, "--max-steps", 3000,
          "--stop-drop", 0, "--events", os.path.join(cdir, "events.csv"))
    yb = sorted((int(r["step"]) - 1, int(r["i"]), int(r["j"]), r["mode"]) for r in read_csv(os.path.join(ydir, "breaks.csv")))
    cb = sorted((int(r["step"]), int(r["i"]), int(r["j"]), r["mode"]) for r in read_csv(os.path.join(cdir, "events.csv")))
    same = 0
    for a, b in zip(yb, cb):
        if a != b:
            break
        same += 1
    ydisp = {int(r["step"]) - 1: float(r["displacement_m"]) for r in read_csv(os.path.join(ydir, "curve.csv"))}
    report["first_breaks"] = {"yade_breaks_3000_steps": len(yb), "crush_breaks_3000_steps": len(cb),
                              "identical_leading_events": same, "yade_first": yb[0] if yb else None,
                              "crush_first": cb[0] if cb else None,
                              "yade_first_break_displacement_m": ydisp.get(yb[0][0]) if yb else None,
                              "crush_first_break_displacement_m": cb[0][0] * args.velocity * dt if cb else None}
    print("first breaks:", report["first_breaks"], flush=True)

    # 3. Peak-force distributions over N samples.
    peaks_y, peaks_c, ty, tc = [], [], 0.0, 0.0
    rows = []
    for seed in range(1, args.samples + 1):
        ydir = os.path.join(args.out, f"sample{seed:03d}_yade")
        cdir = os.path.join(args.out, f"sample{seed:03d}_crush")
        done = previous_sample(ydir, cdir, seed, args.velocity, args.cap)
        if done:
            (ysum, ysec), (csum, csec) = done
        else:
            # The recorder runs every step, so YADE's peak is the largest force of any step, as crush's
            # is; bonds are scanned rarely (the scan is Python, slow, and not needed here).
            ysum, ysec = yade(args, ydir, "--velocity", args.velocity, "--seed", seed, "--record-every", 1,
                              "--event-every", 1000000, "--max-steps", 100000000)
            csum, csec = crush(args, cdir, os.path.join(ydir, "bonds.csv"), dt, "--velocity", args.velocity,
                               "--stop-drop", 0, "--max-strain", args.cap)
        peaks_y.append(ysum["peak_force_N"])
        peaks_c.append(csum["peak_force"])
        ty += ysec
        tc += csec
        rows.append({"seed": seed, "yade_peak_N": ysum["peak_force_N"], "crush_peak_N": csum["peak_force"],
                     "yade_seconds": ysec, "crush_seconds": csec, "yade_steps": ysum.get("steps"),
                     "crush_steps": csum["steps"]})
        print(f"sample {seed}: yade {ysum['peak_force_N']:.4e} N ({ysec:.0f} s), crush {csum['peak_force']:.4e} N "
              f"({csec:.1f} s)", flush=True)
        with open(os.path.join(args.out, "samples.csv"), "w") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    d, p = ks_two_sample(peaks_y, peaks_c)
    report["distributions"] = {"samples": len(peaks_y), "velocity": args.velocity, "cap_fraction_of_height": args.cap,
                               "ks_D": d, "ks_p": p, "median_yade_N": median(peaks_y),
                               "median_crush_N": median(peaks_c), "weibull_m_yade": weibull_m(peaks_y),
                               "weibull_m_crush": weibull_m(peaks_c), "yade_seconds_total": ty,
                               "crush_seconds_total": tc}
    print("distributions:", report["distributions"], flush=True)
    with open(os.path.join(args.out, "report.json"), "w") as f:
        json.dump(report, f, indent=2)


if __name__ == "__main__":
    main()
