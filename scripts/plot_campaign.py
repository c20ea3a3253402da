#!/usr/bin/python3
"""Plots of a `crush campaign` directory, from its CSV files and summary.json.

    /usr/bin/python3 scripts/plot_campaign.py DIR [--out-dir DIR] [--title TEXT]

Writes into DIR (or --out-dir):
  weibull.png      the Weibull plot, ln(-ln P_s) against ln(sigma), with the fitted line
                   ln(-ln P_s) = m (ln sigma - ln sigma_0) (the paper's Eq. 1) and the lines of the
                   90 % bound ends;
  survival.png     the survival probability against sigma, tests (Hazen positions) and the fitted
                   curve exp(-(sigma/sigma_0)^m);
  convergence.png  the running m and sigma_0 with their bounds against the number of tests (the
                   paper's Figs. 5 and 10).
Reads DIR/summary.json, DIR/survival.csv and DIR/convergence.csv. Exits with status 4 when
matplotlib is missing (Debian: apt-get install python3-matplotlib), so that callers can say so.
"""
import argparse
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # pragma: no cover - depends on the machine
    sys.stderr.write("plot_campaign.py: matplotlib is not installed for %s\n" % sys.executable)
    sys.exit(4)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    return float("nan") if x in (None, "", "nan") else float(x)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="the campaign directory (crush campaign --out DIR)")
    ap.add_argument("--out-dir", default=None, help="where to write the PNG files (default: DIR)")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    out = args.out_dir or args.dir

    with open(os.path.join(args.dir, "summary.json")) as f:
        s = json.load(f)
    surv = read_csv(os.path.join(args.dir, "survival.csv"))
    conv = read_csv(os.path.join(args.dir, "convergence.csv"))
    if s.get("m") is None or not surv:
        sys.stderr.write("plot_campaign.py: no Weibull fit in %s (%s): nothing to plot\n"
                         % (args.dir, s.get("fit_error", "too few tests")))
        return 1
    m, s0 = s["m"], s["sigma0"]
    (ml, mh), (sl, sh) = s["m_bounds"], s["sigma0_bounds"]
    conf = 100 * s["confidence"]
    title = args.title or "%d tests, seed %s" % (s["n_done"], s["parameters"].get("seed"))
    sig = [num(r["sigma_Pa"]) for r in surv]
    lo, hi = min(sig), max(sig)
    grid = [lo * 0.7 * ((hi * 1.3) / (lo * 0.7)) ** (i / 199) for i in range(200)]

    # Weibull plot.
    fig, ax = plt.subplots(figsize=(5.6, 4.4))
    ax.plot([num(r["ln_sigma"]) for r in surv], [num(r["weibull_y"]) for r in surv], "o", ms=4, mfc="none",
            label="tests (Hazen positions)")
    lx = [math.log(g) for g in grid]
    ax.plot(lx, [m * (x - math.log(s0)) for x in lx], "-", lw=1.5,
            label="MLE: m = %.3g, $\\sigma_0$ = %.4g Pa" % (m, s0))
    if ml is not None and sh is not None:
        ax.plot(lx, [ml * (x - math.log(sh)) for x in lx], "--", lw=0.8, color="gray",
                label="%g %% bounds: m %.3g-%.3g" % (conf, ml, mh))
        ax.plot(lx, [mh * (x - math.log(sl)) for x in lx], "--", lw=0.8, color="gray")
    ys = [num(r["weibull_y"]) for r in surv]
    ax.set_ylim(min(ys) - 0.7, max(ys) + 0.7)
    ax.set_xlabel("ln($\\sigma$ / Pa)")
    ax.set_ylabel("ln(-ln $P_s$)")
    ax.set_title("Weibull plot: " + title)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "weibull.png"), dpi=110)
    plt.close(fig)

    # Survival curve.
    fig, ax = plt.subplots(figsize=(5.6, 4.4))
    ax.plot(sig, [num(r["empirical_survival"]) for r in surv], "o", ms=4, mfc="none", label="tests")
    ax.plot(grid, [math.exp(-((g / s0) ** m)) for g in grid], "-", lw=1.5,
            label="exp(-($\\sigma/\\sigma_0$)$^m$)")
    ax.axhline(math.exp(-1), color="gray", lw=0.6, ls=":")
    ax.set_xlabel("$\\sigma$ = F/d$^2$ (Pa)")
    ax.set_ylabel("survival probability $P_s$")
    ad = s.get("anderson_darling")
    ax.set_title("survival, n = %d%s" % (len(surv), "; A$^2$ = %.3g" % ad if ad is not None else ""))
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "survival.png"), dpi=110)
    plt.close(fig)

    # Convergence.
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    n = [int(r["n"]) for r in conv]
    for ax, key, lo_key, hi_key, label in ((axes[0], "m", "m_low", "m_high", "Weibull modulus m"),
                                           (axes[1], "sigma0_Pa", "sigma0_low_Pa", "sigma0_high_Pa",
                                            "$\\sigma_0$ (Pa)")):
        ax.fill_between(n, [num(r[lo_key]) for r in conv], [num(r[hi_key]) for r in conv], alpha=0.25,
                        label="%g %% pivotal bounds" % conf)
        ax.plot(n, [num(r[key]) for r in conv], "o-", ms=3, label="running estimate")
        if key == "m":
            ax.plot(n, [num(r["m_unbiased"]) for r in conv], "s-", ms=3, lw=0.8, label="unbiased b(n) m")
        ax.axvline(s.get("stabilised_at", 0), color="gray", ls=":",
                   label="stabilised at n = %s" % s.get("stabilised_at"))
        ax.set_xlabel("number of tests")
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.suptitle("convergence: " + title)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "convergence.png"), dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
