#!/usr/bin/env python3
"""Per-seed comparison of campaigns run on the same seeds with different solvers or settings.

The bond strengths of test k depend on the master seed and k only (docs/campaign.md), so two
campaigns with the same --seed and particle see the same bond samples test by test. For each
candidate against the reference this prints, over the tests both finished: the relative error of
the peak force per test |F - F_ref| / F_ref (median and 90th percentile, type-7 quantiles, as
`crush study tradeoff`), the signed median error, the paired bias (the mean of ln(F / F_ref) with its 90 % t interval:
the per-seed pairing removes the bond samples' scatter, so this resolves a shift of the strength
scale far below the Weibull bounds), the Weibull fits of both on those tests
(`crush fit --json`: MLE, 90 % pivotal bounds), and the mean wall time per test (timings.csv).
With --low F it then lists each candidate's tests below F times its median strength (over the
tests in common) beside the reference's (the early ends of docs/data/count-event/README.md).

Usage:
  python3 benchmarks/compare_solvers.py --crush build/bin/crush --reference DIR CANDIDATE_DIR [...] [--low 0.5]
(each DIR a campaign directory, or a results.csv kept from one, as in docs/data/fire-quiet/)
"""
import argparse
import csv
import json
import math
import os
import subprocess
import statistics
import sys


def read_results(d):
    """A campaign directory's results.csv, or a kept copy of one given as the file itself."""
    with open(d if os.path.isfile(d) else os.path.join(d, "results.csv")) as f:
        return {int(r["index"]): r for r in csv.DictReader(f)}


def mean_time(d, keep):
    if os.path.isfile(d):
        return float("nan")  # a kept results.csv has no timings
    with open(os.path.join(d, "timings.csv")) as f:
        t = [float(r["wall_seconds"]) for r in csv.DictReader(f) if int(r["index"]) in keep]
    return sum(t) / len(t) if t else float("nan")


def fit(crush, sigmas):
    """crush fit --json of the strengths, given on its standard input."""
    out = subprocess.run([crush, "fit", "-", "--json"], input="".join(f"{x!r}\n" for x in sigmas),
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def p90(x):
    """The type-7 90th percentile (statistics' 'inclusive' method interpolates as type 7)."""
    return statistics.quantiles(x, n=10, method="inclusive")[8]


def t95(nu):
    """The 95th percentile of Student's t with nu degrees of freedom (Cornish-Fisher expansion,
    Abramowitz & Stegun 26.7.5; within 0.5 % of the exact value for nu >= 5: 2.006 against 2.015 at nu = 5, 1.714 at 23)."""
    z = statistics.NormalDist().inv_cdf(0.95)
    return z + (z**3 + z) / (4 * nu) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * nu**2)


def paired_bias(fc, fr):
    """Mean of ln(F / F_ref) over the seeds with its 90 % t interval (two-sided); pairs with a
    zero peak (no log) are left out of it."""
    d = [math.log(c / r) for c, r in zip(fc, fr) if c > 0 and r > 0]
    if len(d) < 2:
        return "n/a"
    mean = statistics.fmean(d)
    half = t95(len(d) - 1) * statistics.stdev(d) / math.sqrt(len(d))
    return f"{mean:+.3f} ({mean - half:+.3f} to {mean + half:+.3f})"


def describe(fitted):
    m, mb, s0, sb = fitted["m"], fitted["m_bounds"], fitted["sigma0"], fitted["sigma0_bounds"]
    return f"{m:.2f} ({mb[0]:.2f}-{mb[1]:.2f})", f"{s0 / 1e3:.1f} ({sb[0] / 1e3:.1f}-{sb[1] / 1e3:.1f})"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--crush", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin", "crush"))
    ap.add_argument("--reference", required=True, help="campaign directory of the reference")
    ap.add_argument("candidates", nargs="+", help="campaign directories to compare with it")
    ap.add_argument("--low", type=float, default=0, metavar="FRACTION",
                    help="also list, after the table, each candidate's tests below FRACTION x its median "
                         "strength over the tests in common, with the reference's, and the median F/F_ref "
                         "of those and of the others")
    args = ap.parse_args()
    lows = []
    ref = read_results(args.reference)
    print("| campaign | tests | time per test (s) | peak error, median | peak error, 90th pct | "
          "signed error, median | paired bias, mean ln(F/F_ref) (90 %) | m (90 %) | reference m (90 %) | sigma_0 kPa (90 %) | reference sigma_0 kPa (90 %) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for d in args.candidates:
        cand = read_results(d)
        common = sorted(set(ref) & set(cand))
        if len(common) < 2:
            sys.exit(f"{d}: {len(common)} tests in common with {args.reference} (need 2)")
        for k in common:
            if ref[k]["seed"] != cand[k]["seed"]:
                sys.exit(f"{d}: test {k} has seed {cand[k]['seed']}, the reference {ref[k]['seed']}: not the same samples")
        fr = [float(ref[k]["peak_force_N"]) for k in common]
        fc = [float(cand[k]["peak_force_N"]) for k in common]
        rel = [(c - r) / r for c, r in zip(fc, fr)]
        a = [abs(e) for e in rel]
        mc, sc = describe(fit(args.crush, [float(cand[k]["sigma_Pa"]) for k in common]))
        mr, sr = describe(fit(args.crush, [float(ref[k]["sigma_Pa"]) for k in common]))
        t = mean_time(d, set(common))
        print(f"| {d} | {len(common)} | {'-' if math.isnan(t) else f'{t:.3g}'} | {statistics.median(a):.3f} | "
              f"{p90(a):.3f} | {statistics.median(rel):+.3f} | {paired_bias(fc, fr)} | {mc} | {mr} | {sc} | {sr} |")
        if args.low > 0:
            lows.append((d, common, cand))
    for d, common, cand in lows:
        cut = args.low * statistics.median(float(cand[k]["sigma_Pa"]) for k in common)
        low = [k for k in common if float(cand[k]["sigma_Pa"]) < cut]
        print(f"\n{d}: {len(low)} of {len(common)} tests below {args.low:g} x its median ({cut / 1e3:.1f} kPa)")
        for k in low:
            print(f"  test {k}: {float(cand[k]['sigma_Pa']) / 1e3:.1f} kPa ({cand[k]['stop_reason']}), "
                  f"reference {float(ref[k]['sigma_Pa']) / 1e3:.1f} kPa ({ref[k]['stop_reason']})")
        for name, ks in (("those", low), ("the others", [k for k in common if k not in low])):
            if ks:
                r = [float(cand[k]["peak_force_N"]) / float(ref[k]["peak_force_N"]) for k in ks]
                print(f"  {name}: F/F_ref median {statistics.median(r):.3f} ({min(r):.3f}-{max(r):.3f}); reference "
                      f"{min(float(ref[k]['sigma_Pa']) for k in ks) / 1e3:.1f}-{max(float(ref[k]['sigma_Pa']) for k in ks) / 1e3:.1f} kPa")


if __name__ == "__main__":
    main()
