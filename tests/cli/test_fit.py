"""crush fit: Weibull fits of CSV strength samples (JSON keys, readable output, sizes, censoring,
bootstrap determinism), bad data (exit status 3) and bad options (exit status 2)."""
import csv
import json
import math
import os
import unittest

from crushcli import DATA_DIR, CrushTestCase, run, run_json

WEIBULL = os.path.join(DATA_DIR, "weibull")
STRENGTHS = os.path.join(WEIBULL, "strengths.csv")
SIZES = os.path.join(WEIBULL, "sizes.csv")
CENSORED = os.path.join(WEIBULL, "censored.csv")
PLAIN = os.path.join(WEIBULL, "plain.txt")

MLE_KEYS = ("n", "method", "m", "sigma0", "m_unbiased", "m_bounds", "sigma0_bounds", "confidence",
            "log_likelihood", "anderson_darling", "ks_statistic", "ks_p_value")


def strengths(path=STRENGTHS, column="strength"):
    with open(path) as f:
        rows = csv.DictReader(l for l in f if not l.startswith("#"))
        return [float(r[column]) for r in rows]


def profile_mle(x):
    """An independent MLE: bisection on the profile equation in Python floats (shifted logs)."""
    lx = [math.log(v) for v in x]
    top = max(lx)
    y = [v - top for v in lx]
    mean = sum(y) / len(y)

    def g(m):
        w = [math.exp(m * v) for v in y]
        return sum(a * b for a, b in zip(w, y)) / sum(w) - mean - 1 / m

    lo, hi = 1e-3, 1.0
    while g(hi) < 0:
        hi *= 2
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if g(mid) < 0 else (lo, mid)
    m = (lo + hi) / 2
    sigma0 = math.exp(top + math.log(sum(math.exp(m * v) for v in y) / len(y)) / m)
    return m, sigma0


class FitJson(CrushTestCase):
    def test_mle_keys_and_known_answer(self):
        j = run_json("fit", STRENGTHS, "--json")
        for k in MLE_KEYS:
            self.assertIn(k, j)
        self.assertEqual(j["n"], 60)
        self.assertEqual(j["method"], "mle")
        self.assertEqual(j["bounds_method"], "pivotal")
        m, s = profile_mle(strengths())
        # Bisection to 2^-200 of the bracket: the two agree to rounding (1e-12 relative).
        self.assertAlmostEqual(j["m"] / m, 1, places=11)
        self.assertAlmostEqual(j["sigma0"] / s, 1, places=11)
        lo, hi = j["m_bounds"]
        self.assertLess(lo, j["m"])
        self.assertLess(j["m"], hi)
        lo, hi = j["sigma0_bounds"]
        self.assertLess(lo, j["sigma0"])
        self.assertLess(j["sigma0"], hi)
        self.assertLess(j["m_unbiased"], j["m"])  # b(n) < 1: m_hat is biased upwards
        self.assertGreater(j["ks_p_value"], 0)
        # Stephens' A* = A^2 (1 + 0.2/sqrt n) against the 5 % point 0.757 (Table 4.17).
        self.assertAlmostEqual(j["anderson_darling_modified"],
                               j["anderson_darling"] * (1 + 0.2 / math.sqrt(60)), places=12)
        self.assertEqual(j["weibull_rejected_5pct"], j["anderson_darling_modified"] > 0.757)
        self.assertLessEqual(j["ks_p_value"], 1)

    def test_least_squares_keys(self):
        j = run_json("fit", STRENGTHS, "--method", "ls", "--positions", "median-rank", "--json")
        for k in MLE_KEYS + ("r_squared", "positions"):
            self.assertIn(k, j)
        self.assertEqual(j["method"], "ls")
        self.assertIsNone(j["weibull_rejected_5pct"])  # Stephens' points are for MLE parameters only
        self.assertEqual(j["positions"], "median-rank")
        self.assertGreater(j["r_squared"], 0.8)
        self.assertLessEqual(j["r_squared"], 1)
        self.assertEqual(j["bounds_method"], "bootstrap")
        x = run_json("fit", STRENGTHS, "--method", "ls", "--regression", "x-on-y", "--json")
        # x on y: m = (y-on-x slope) / R^2.
        y = run_json("fit", STRENGTHS, "--method", "ls", "--json")
        self.assertAlmostEqual(x["m"], y["m"] / y["r_squared"], places=9)

    def test_stdin_plain_numbers_and_scale(self):
        with open(PLAIN) as f:
            text = f.read()
        a = run_json("fit", "-", "--json", stdin=text)
        b = run_json("fit", PLAIN, "--json")
        self.assertEqual(a["m"], b["m"])
        self.assertEqual(a["n"], 20)
        # Scale equivariance through the whole program: strengths in kPa instead of Pa.
        kpa = "\n".join(repr(float(v) / 1000) for v in text.split()) + "\n"
        c = run_json("fit", "-", "--json", stdin=kpa)
        self.assertAlmostEqual(c["m"] / a["m"], 1, places=10)
        self.assertAlmostEqual(c["sigma0"] * 1000 / a["sigma0"], 1, places=10)

    def test_bootstrap_is_seeded(self):
        a = run_json("fit", PLAIN, "--bootstrap", "300", "--seed", "7", "--json")
        b = run_json("fit", PLAIN, "--bootstrap", "300", "--seed", "7", "--json")
        c = run_json("fit", PLAIN, "--bootstrap", "300", "--seed", "8", "--json")
        self.assertEqual(a["bootstrap"], b["bootstrap"])
        self.assertNotEqual(a["bootstrap"]["m_bounds"], c["bootstrap"]["m_bounds"])
        for k in ("m_bounds", "sigma0_bounds", "ks_p_value", "anderson_darling_p_value", "resamples", "seed"):
            self.assertIn(k, a["bootstrap"])
        self.assertEqual(a["bootstrap"]["resamples"], 300)
        # Other levels than the tabulated ones come from the bootstrap.
        d = run_json("fit", PLAIN, "--confidence", "0.85", "--bootstrap", "300", "--json")
        self.assertEqual(d["bounds_method"], "bootstrap")

    def test_sizes(self):
        j = run_json("fit", SIZES, "--sizes", "--json")
        for k in ("m", "sigma0", "d0", "per_size", "slope", "slope_bounds"):
            self.assertIn(k, j)
        self.assertEqual(j["d0"], 0.6e-3)
        self.assertEqual([p["diameter"] for p in j["per_size"]], [0.48e-3, 0.6e-3, 0.72e-3])
        for p in j["per_size"]:
            self.assertEqual(p["n"], 200)
            for k in ("diameter", "n", "m", "sigma0"):
                self.assertIn(k, p)
        lo, hi = j["slope_bounds"]
        self.assertLess(lo, j["slope"])
        self.assertLess(j["slope"], hi)
        # The file was simulated from Eq. 2 with m = 2.1: the slope interval contains -3/2.1.
        self.assertLess(lo, -3 / 2.1)
        self.assertLess(-3 / 2.1, hi)
        self.assertAlmostEqual(j["expected_slope"], -3 / j["m"], places=12)
        # Sizes get smaller with d: sigma0* falls (the sign slip of the paper's Eq. 4 is not repeated).
        s = [p["sigma0"] for p in j["per_size"]]
        self.assertGreater(s[0], s[1])
        self.assertGreater(s[1], s[2])

    def test_censored(self):
        j = run_json("fit", CENSORED, "--json")
        self.assertEqual(j["n"], 40)
        self.assertEqual(j["censored"], 6)
        self.assertEqual(j["failures"], 34)
        self.assertEqual(j["bounds_method"], "wald")
        self.assertIsNone(j["anderson_darling"])
        self.assertIsNone(j["anderson_darling_modified"])  # no A^2, no verdict
        self.assertIsNone(j["weibull_rejected_5pct"])
        # Treating the censored values as failures biases sigma0 down (they are lower bounds).
        with open(CENSORED) as f:
            rows = [l.split(",")[0] for l in f if l[0].isdigit()]
        naive = run_json("fit", "-", "--json", stdin="\n".join(rows) + "\n")
        self.assertGreater(j["sigma0"], naive["sigma0"])

    def test_running_and_table(self):
        j = run_json("fit", STRENGTHS, "--running", "20", "--json")
        self.assertEqual([p["n"] for p in j["running"]], [20, 40, 60])
        self.assertIn(j["stabilised_at"], (20, 40, 60))
        self.assertEqual(j["running"][-1]["m"], j["m"])
        path = os.path.join(self.tmp, "survival.csv")
        rc, out, err = run("fit", STRENGTHS, "--table", path, "--positions", "mean-rank")
        self.assertEqual(rc, 0, err)
        with open(path) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 60)
        s = [float(r["strength"]) for r in rows]
        self.assertEqual(s, sorted(s))
        self.assertAlmostEqual(float(rows[0]["empirical_survival"]), 1 - 1 / 61, places=9)

    def test_readable_output(self):
        rc, out, err = run("fit", STRENGTHS)
        self.assertEqual(rc, 0, err)
        self.assertIn("maximum likelihood", out)
        self.assertIn("90 % bounds (pivotal)", out)
        self.assertIn("Anderson-Darling", out)
        self.assertIn("against the 5 % point 0.757: the Weibull law is not rejected", out)
        rc, out, err = run("fit", SIZES, "--sizes")
        self.assertEqual(rc, 0, err)
        self.assertIn("-3/m", out)


class FitErrors(CrushTestCase):
    def write(self, text, name="data.csv"):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_bad_data_exit_3(self):
        cases = [
            ("strength\n1.5\n-2\n3\n", ["line 3", "-2"]),
            ("strength\n1.5\n0\n3\n", ["0", "> 0"]),
            ("strength\n1.5\nnan\n3\n", ["nan"]),
            ("strength\n1.5\nabc\n", ["abc"]),
            ("strength\n2.5\n2.5\n2.5\n", ["all 3 values equal 2.5"]),
            ("strength\n2.5\n", ["at least 2 values"]),
            ("strength,censored\n1,1\n2,1\n", ["censored"]),
            ("strength,censored\n1,0\n2,maybe\n", ["censored must be 0 or 1", "maybe"]),
            ("strength\n", ["no data"]),
        ]
        for text, names in cases:
            path = self.write(text)
            names = [n.replace("line 3", f"{path}:3") for n in names]
            self.assertUsageError(["fit", path], *names, status=3)
        self.assertUsageError(["fit", SIZES, "--column", "nope"], "no column 'nope'", status=3)
        self.assertUsageError(["fit", STRENGTHS, "--sizes"], "no column 'diameter'", status=3)
        self.assertUsageError(["fit", os.path.join(self.tmp, "missing.csv")], "cannot open", status=3)

    def test_bad_options_exit_2(self):
        self.assertUsageError(["fit", STRENGTHS, "--method", "magic"], "--method")
        self.assertUsageError(["fit", STRENGTHS, "--positions", "left"], "--positions")
        self.assertUsageError(["fit", STRENGTHS, "--confidence", "1.5"], "--confidence", "1.5")
        self.assertUsageError(["fit", STRENGTHS, "--confidence", "0.85"], "0.85", "--bootstrap")
        self.assertUsageError(["fit", STRENGTHS, "--bootstrap", "10"], "--bootstrap", "100")
        self.assertUsageError(["fit", STRENGTHS, "--seed", "3"], "--seed")
        self.assertUsageError(["fit"], "file")
        self.assertUsageError(["fit", SIZES, "--sizes", "--method", "ls"], "--sizes")
        self.assertUsageError(["fit", STRENGTHS, "--d0", "0.001"], "--d0", "--sizes")
        path = self.write("a,b\n1,2\n3,4\n")
        self.assertUsageError(["fit", path], "--column", "a, b")


if __name__ == "__main__":
    unittest.main()
