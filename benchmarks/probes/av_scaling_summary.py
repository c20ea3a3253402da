#!/usr/bin/env python3
"""Summary of av_scaling_probe's CSV (docs/reproducing-the-paper.md, claim 8).

Usage: av_scaling_summary.py CRUSH_BINARY PROBE.csv [PROBE2.csv ...] [--plot OUT.png] [--av0 PA]

For each scale c of the strengths: the Weibull fit (crush fit, MLE, 90 % pivotal bounds) of
sigma = F/d^2 with d = 0.6 mm, the mean platen contacts at the peak, the share of tests with a
sub-sphere with a gap at the start taking platen load after the grain was first loaded and before
the peak, and, against the smallest c, the paired ratio F(c) c_ref / (F(c_ref) c): 1 if the test
scales (homogeneity). Columns:
  ratio_median, ratio_geomean   over all tests;
  clean_exact_1e-9, clean_max_dev   over the tests in which no such sphere took load at either c
                                    ("clean"): how many have the ratio 1 to 1e-9, the largest
                                    |ratio - 1|;
  gap_geomean, gap_below_1      over the other tests: the geometric mean of the ratio, and how
                                many are below 1;
  ended_mechanism               share of the tests that ended as a mechanism (the free travel);
  d_ln_sigma0_d_ln_c            the local exponent of sigma_0, against the previous c.
"""
import argparse
import csv
import json
import math
import statistics
import subprocess
import tempfile

D = 0.6e-3  # m, the particle's diameter (sigma = F/d^2)


def main():
    ap = argparse.ArgumentParser(description="Summary of av_scaling_probe's CSV rows.")
    ap.add_argument("crush", help="the crush binary (its `fit` makes the Weibull fits)")
    ap.add_argument("files", nargs="+", help="the probe's CSV output(s)")
    ap.add_argument("--plot", help="write the figure to this PNG")
    ap.add_argument("--av0", type=float, default=500e3, help="Av (Pa) of c = 1, for the plot's axis")
    args = ap.parse_args()
    crush, files, plot, av0 = args.crush, args.files, args.plot, args.av0
    rows = {}
    for f in files:
        with open(f) as h:
            for r in csv.DictReader(l for l in h if not l.startswith("#")):
                rows[(int(r["k"]), float(r["c"]))] = r
    cs = sorted({c for _, c in rows})
    ks = sorted({k for k, _ in rows})
    ks = [k for k in ks if all((k, c) in rows for c in cs)]  # tests complete at every c
    ref = cs[0]
    print(f"{len(ks)} tests complete at every c; reference c = {ref}")
    print("c,m,m_lo,m_hi,sigma0_Pa,sigma0_lo,sigma0_hi,contacts_at_peak,share_gap_loaded,"
          "ratio_median,ratio_geomean,clean_exact_1e-9,clean_max_dev,gap_geomean,gap_below_1,ended_mechanism,d_ln_sigma0_d_ln_c")
    prev = None
    table = []
    for c in cs:
        sig = [float(rows[(k, c)]["peak_N"]) / D**2 for k in ks]
        with tempfile.NamedTemporaryFile("w", suffix=".csv") as t:
            t.write("strength\n" + "\n".join(repr(s) for s in sig) + "\n")
            t.flush()
            fit = json.loads(subprocess.run([crush, "fit", "--json", t.name], check=True,
                                            capture_output=True, text=True).stdout)
        contacts = statistics.mean(int(rows[(k, c)]["contacts_at_peak"]) for k in ks)
        mech = sum(rows[(k, c)]["reason"] == "mechanism" for k in ks) / len(ks)
        joined = [int(rows[(k, c)]["gap_spheres_loaded_before_peak"]) > 0 for k in ks]
        ratios, exact, clean, dev, gap = [], 0, 0, 0.0, []
        for k in ks:
            a, b = rows[(k, ref)], rows[(k, c)]
            q = float(b["peak_N"]) * ref / (float(a["peak_N"]) * c)
            ratios.append(q)
            if int(a["gap_spheres_loaded_before_peak"]) == 0 and int(b["gap_spheres_loaded_before_peak"]) == 0:
                clean += 1
                exact += abs(q - 1) < 1e-9
                dev = max(dev, abs(q - 1))
            else:
                gap.append(q)
        geo = math.exp(statistics.mean(math.log(q) for q in ratios))
        gap_geo = f"{math.exp(statistics.mean(math.log(q) for q in gap)):.4f}" if gap else ""
        slope = ""
        if prev is not None:
            slope = f"{math.log(fit['sigma0'] / prev[1]) / math.log(c / prev[0]):.3f}"
        print(f"{c:g},{fit['m']:.3f},{fit['m_bounds'][0]:.3f},{fit['m_bounds'][1]:.3f},{fit['sigma0']:.4g},"
              f"{fit['sigma0_bounds'][0]:.4g},{fit['sigma0_bounds'][1]:.4g},{contacts:.2f},"
              f"{sum(joined) / len(ks):.2f},{statistics.median(ratios):.4f},{geo:.4f},"
              f"{exact}/{clean},{dev:.2g},{gap_geo},{sum(q < 1 for q in gap)}/{len(gap)},{mech:.2f},{slope}")
        prev = (c, fit["sigma0"])
        table.append((c, fit, contacts))
    if plot:
        draw(table, av0, len(ks), plot)


def draw(table, av0, n, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    av = [c * av0 / 1e3 for c, _, _ in table]
    c0, f0, _ = table[0]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    rel = [f["sigma0"] / (f0["sigma0"] * c / c0) for c, f, _ in table]
    lo = [f["sigma0_bounds"][0] / (f0["sigma0"] * c / c0) for c, f, _ in table]
    hi = [f["sigma0_bounds"][1] / (f0["sigma0"] * c / c0) for c, f, _ in table]
    ax[0].errorbar(av, rel, yerr=[[r - l for r, l in zip(rel, lo)], [h - r for r, h in zip(rel, hi)]],
                   fmt="o-", capsize=3, label="sigma_0 / (sigma_0 in proportion to Av)")
    ax[0].set_xscale("log")
    ax[0].set_xlabel("Av (kPa), SD/Av fixed")
    ax[0].set_ylabel("sigma_0 relative to proportional scaling")
    a2 = ax[0].twinx()
    a2.plot(av, [k for _, _, k in table], "s--", color="tab:red", label="platen contacts at the peak")
    a2.set_ylabel("mean platen contacts at the peak", color="tab:red")
    ax[0].legend(loc="upper left", fontsize=8)
    ax[0].set_title(f"event solver, same {n} bond samples scaled")
    m = [f["m"] for _, f, _ in table]
    ax[1].errorbar(av, m, yerr=[[f["m"] - f["m_bounds"][0] for _, f, _ in table],
                                [f["m_bounds"][1] - f["m"] for _, f, _ in table]], fmt="o-", capsize=3)
    ax[1].set_xscale("log")
    ax[1].set_xlabel("Av (kPa), SD/Av fixed")
    ax[1].set_ylabel("Weibull m (90 % bounds)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
