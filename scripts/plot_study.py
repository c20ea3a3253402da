#!/usr/bin/env python3
"""Plots of a `crush study` directory: DIR/study.csv -> DIR/study.png.

usage: plot_study.py DIR [OUT.png]

tests:     running m and sigma_0 with their 90 % bounds against the number of tests;
tradeoff:  error of the peak force (median, bar to the 90th percentile) and of m against the time
           per test, one point per solver setting;
size:      sigma_0* against d (log-log) with the fitted slope and -3/m (DIR/size_effect.csv);
the rest:  m and sigma_0 with their bounds against the varied parameter.
Exit status 4 when matplotlib is missing (as plot_campaign.py).
"""
import csv
import math
import os
import sys


def num(s):
    try:
        return float(s) if s != "" else math.nan
    except ValueError:
        return math.nan


def main(argv):
    if len(argv) < 2:
        print("usage: plot_study.py DIR [OUT.png]", file=sys.stderr)
        return 2
    d = argv[1]
    out = argv[2] if len(argv) > 2 else os.path.join(d, "study.png")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_study.py: matplotlib is not installed", file=sys.stderr)
        return 4
    with open(os.path.join(d, "study.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("plot_study.py: study.csv has no rows", file=sys.stderr)
        return 1
    study = rows[0]["study"]
    g = {k: [num(r[k]) for r in rows] for k in rows[0] if k not in ("study", "point", "parameter", "value")}
    labels = [r["value"] for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))

    def bounds(a, y, lo, hi, x, **kw):
        yerr = [[max(0.0, y[i] - lo[i]) if not math.isnan(lo[i]) else 0 for i in range(len(y))],
                [max(0.0, hi[i] - y[i]) if not math.isnan(hi[i]) else 0 for i in range(len(y))]]
        a.errorbar(x, y, yerr=yerr, fmt="o-", capsize=3, **kw)

    if study == "tradeoff":
        t = g["seconds_per_test"]
        for i, lab in enumerate(labels):
            if i == 0:
                ax[0].axvline(t[0], color="grey", ls=":", lw=1)
                ax[1].axvline(t[0], color="grey", ls=":", lw=1)
                continue
            med, p90 = g["peak_error_median"][i], g["peak_error_p90"][i]
            ax[0].errorbar([t[i]], [med], yerr=[[0], [max(0.0, p90 - med)]], fmt="o", capsize=3)
            ax[0].annotate(lab, (t[i], med), fontsize=6, xytext=(3, 3), textcoords="offset points")
            em, es = max(abs(g["m_error"][i]), 1e-4), max(abs(g["sigma0_error"][i]), 1e-4)  # log axis floor
            ax[1].plot([t[i]], [em], "o", color="C0")
            ax[1].plot([t[i]], [es], "s", color="C1", mfc="none")
            ax[1].annotate(lab, (t[i], em), fontsize=6, xytext=(3, 3), textcoords="offset points")
        ax[0].set_xscale("log")
        ax[0].set_yscale("log")
        ax[0].set_xlabel("time per test (s)")
        ax[0].set_ylabel("relative error of the peak force\n(median; bar to the 90th percentile)")
        ax[0].set_title("per seed, against the reference (dotted: its time)", fontsize=9)
        ax[1].set_xscale("log")
        ax[1].set_yscale("log")
        ax[1].set_xlabel("time per test (s)")
        ax[1].set_ylabel("|relative error|: m (o), sigma_0 (square)")
        ax[1].set_title("Weibull parameters against the reference", fontsize=9)
    elif study == "tests":
        n = g["x"]
        bounds(ax[0], g["m"], g["m_low"], g["m_high"], n)
        bounds(ax[1], [v / 1e3 for v in g["sigma0_Pa"]], [v / 1e3 for v in g["sigma0_low_Pa"]],
               [v / 1e3 for v in g["sigma0_high_Pa"]], n)
        ax[0].set_xlabel("number of tests")
        ax[1].set_xlabel("number of tests")
        ax[0].set_ylabel("Weibull modulus m (90 % bounds)")
        ax[1].set_ylabel("sigma_0 (kPa, 90 % bounds)")
    else:
        if study == "laws":
            x = list(range(len(rows)))
        else:
            x = g["x"]
        bounds(ax[0], g["m"], g["m_low"], g["m_high"], x)
        s0 = [v / 1e3 for v in g["sigma0_Pa"]]
        bounds(ax[1], s0, [v / 1e3 for v in g["sigma0_low_Pa"]], [v / 1e3 for v in g["sigma0_high_Pa"]], x)
        xlabel = rows[0]["parameter"]
        for a in ax:
            a.set_xlabel(xlabel)
            if study == "laws":
                a.set_xticks(x)
                a.set_xticklabels(labels, rotation=30, ha="right", fontsize=7)
            if study in ("velocity", "mean"):
                a.set_xscale("log")
        ax[0].set_ylabel("Weibull modulus m (90 % bounds)")
        ax[1].set_ylabel("sigma_0 (kPa, 90 % bounds)")
        if study == "size":
            ax[1].set_xscale("log")
            ax[1].set_yscale("log")
            se = os.path.join(d, "size_effect.csv")
            if os.path.exists(se):
                with open(se, newline="") as f:
                    e = next(csv.DictReader(f))
                xm = math.exp(sum(math.log(v) for v in x) / len(x))
                ym = math.exp(sum(math.log(v) for v in s0) / len(s0))
                xs = [min(x), max(x)]
                for key, style, name in (("slope", "-", "fitted slope"), ("expected_slope", "--", "-3/m (joint fit)")):
                    k = num(e[key])
                    ax[1].plot(xs, [ym * (v / xm) ** k for v in xs], style,
                               label=f"{name} {k:.2f} ({num(e[key + '_low']):.2f} .. {num(e[key + '_high']):.2f})")
                ax[1].legend(fontsize=7)
    fig.suptitle(f"crush study {study}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
