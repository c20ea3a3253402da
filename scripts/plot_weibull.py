#!/usr/bin/python3
"""Weibull plot of a `crush fit` result.

    crush fit strengths.csv --json --table survival.csv [--running 20] > fit.json
    /usr/bin/python3 scripts/plot_weibull.py fit.json survival.csv -o weibull.png

Panels: (a) the Weibull plot, ln(-ln P_s) against ln(strength), with the fitted line
ln(-ln P_s) = m ln(sigma) - m ln(sigma0) (the paper's Eq. 1) and the lines of the bound ends;
(b) the survival probability against strength with the fitted curve exp(-(sigma/sigma0)^m);
(c) when fit.json has a "running" list, m and its bounds against the number of tests.
"""
import argparse
import csv
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fit", help="JSON printed by crush fit --json")
    ap.add_argument("table", help="survival table written by crush fit --table")
    ap.add_argument("-o", "--output", default="weibull.png")
    ap.add_argument("--unit", default="Pa", help="unit of the strengths, for the axis labels")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()

    with open(args.fit) as f:
        fit = json.load(f)
    with open(args.table) as f:
        rows = list(csv.DictReader(f))
    failures = [r for r in rows if r["censored"] == "0"]
    censored = [r for r in rows if r["censored"] == "1"]
    m, s0 = fit["m"], fit["sigma0"]
    lo = min(float(r["strength"]) for r in rows)
    hi = max(float(r["strength"]) for r in rows)
    grid = [lo * 0.8 * ((hi * 1.2) / (lo * 0.8)) ** (i / 199) for i in range(200)]

    panels = 3 if fit.get("running") else 2
    fig, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 4.4))

    ax = axes[0]
    ax.plot([float(r["ln_strength"]) for r in failures], [float(r["weibull_y"]) for r in failures], "o",
            ms=4, mfc="none", label=f"tests ({fit.get('positions', 'hazen')} positions)")
    lx = [math.log(g) for g in grid]
    ax.plot(lx, [m * (x - math.log(s0)) for x in lx], "-", lw=1.5,
            label=f"{fit['method'].upper()}: m = {m:.3g}, $\\sigma_0$ = {s0:.4g} {args.unit}")
    if fit.get("m_bounds") and fit["m_bounds"][0] is not None:
        (ml, mh), (sl, sh) = fit["m_bounds"], fit["sigma0_bounds"]
        c = 100 * fit["confidence"]
        ax.plot(lx, [ml * (x - math.log(sh)) for x in lx], "--", lw=0.8, color="gray",
                label=f"{c:g} % bounds ({fit.get('bounds_method')}): m {ml:.3g}-{mh:.3g}")
        ax.plot(lx, [mh * (x - math.log(sl)) for x in lx], "--", lw=0.8, color="gray")
    ax.set_xlabel(f"ln(strength / {args.unit})")
    ax.set_ylabel("ln(-ln $P_s$)")
    ax.set_ylim(min(float(r["weibull_y"]) for r in failures) - 0.7, max(float(r["weibull_y"]) for r in failures) + 0.7)
    ax.set_title("(a) Weibull plot")
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)

    ax = axes[1]
    ax.plot([float(r["strength"]) for r in failures], [float(r["empirical_survival"]) for r in failures], "o",
            ms=4, mfc="none", label="tests")
    if censored:
        ax.plot([float(r["strength"]) for r in censored], [float(r["fitted_survival"]) for r in censored], "x",
                ms=5, label="censored (fitted $P_s$)")
    ax.plot(grid, [math.exp(-((g / s0) ** m)) for g in grid], "-", lw=1.5, label="fitted exp(-($\\sigma/\\sigma_0$)$^m$)")
    ax.axhline(math.exp(-1), color="gray", lw=0.6, ls=":")
    ax.set_xlabel(f"strength ({args.unit})")
    ax.set_ylabel("survival probability $P_s$")
    ax.set_title(f"(b) survival, n = {fit['n']}; A$^2$ = {fit['anderson_darling']:.3g}, "
                 f"KS p = {fit['ks_p_value']:.2g}" if fit.get("anderson_darling") is not None
                 else f"(b) survival, n = {fit['n']}")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)

    if panels == 3:
        ax = axes[2]
        run = fit["running"]
        n = [p["n"] for p in run]
        ax.fill_between(n, [p["m_bounds"][0] for p in run], [p["m_bounds"][1] for p in run], alpha=0.25,
                        label=f"{100 * fit['confidence']:g} % pivotal bounds")
        ax.plot(n, [p["m"] for p in run], "o-", ms=3, label="running $\\hat m$")
        ax.plot(n, [p["m_unbiased"] if p["m_unbiased"] is not None else float("nan") for p in run], "s-", ms=3,
                lw=0.8, label="unbiased $b(n)\\hat m$")
        ax.axvline(fit["stabilised_at"], color="gray", ls=":", label=f"stabilised at n = {fit['stabilised_at']}")
        ax.set_xlabel("number of tests")
        ax.set_ylabel("Weibull modulus m")
        ax.set_title("(c) convergence")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)

    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)


if __name__ == "__main__":
    main()
