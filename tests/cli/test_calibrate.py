"""crush calibrate: usage errors (bad targets exit 2 naming the value), one fast calibration on the
60-sphere grain (the JSON keys, calibration.csv and calibration.json, one campaign directory per
evaluation), a second identical run that reads every evaluation back, targets from a strength
file, and an unreachable target."""
import csv
import json
import math
import os
import random
import unittest

from crushcli import DATA_DIR, CrushTestCase, run

SPHERES = os.path.join(DATA_DIR, "grains", "small60_spheres.csv")
BONDS = os.path.join(DATA_DIR, "grains", "small60_bonds.csv")
GRAIN = ["--spheres", SPHERES, "--bonds", BONDS, "--solver", "event", "--moments", "--threads", "2"]
# Tests per evaluation: the same in every build, so that the (seeded, deterministic) scan is the same.
# With 6 tests the m estimate scatters by about 1/sqrt(6) ~ 40 % (the sanitized run once gave m in
# [3.20, 5.03] over SD/Av in [0.3, 2], excluding the target); 12 tests give [2.06, 3.75].
N = 12
# Few evaluations: the ends of the range, loose tolerances (the search of the library is tested
# in tests/unit/calibrate with a synthetic law).
FAST = ["--tests", N, "--max-strain", "0.3", "--scan-points", "2", "--ratio-min", "0.3", "--ratio-max", "2",
        "--m-tolerance", "0.05", "--sigma0-tolerance", "0.02", "--max-evaluations", "10"]
KEYS = ["mean", "sd", "sd_over_mean", "achieved_m", "achieved_sigma0", "achieved_m_bounds",
        "achieved_sigma0_bounds", "evaluations", "wall_seconds"]
TARGET_M = "3"  # inside the m range of SD/Av in [0.3, 2] on this grain with N tests (2.06 .. 3.75)
TARGET_S = "2.5e5"  # sigma_0 is about 2e5 Pa at Av = 500 kPa: a modest Av step


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class TestCalibrateUsage(CrushTestCase):
    def bad(self, *args, names=()):
        return self.assertUsageError(["calibrate", *GRAIN, "--out", os.path.join(self.tmp, "c"), *args], *names)

    def test_bad_targets_name_the_value(self):
        self.bad("--target-m", "0", "--target-sigma0", TARGET_S, names=("--target-m", "0"))
        self.bad("--target-m", "-1.5", "--target-sigma0", TARGET_S, names=("--target-m", "-1.5"))
        self.bad("--target-m", "nan", "--target-sigma0", TARGET_S, names=("--target-m", "nan"))
        self.bad("--target-m", TARGET_M, "--target-sigma0", "0", names=("--target-sigma0", "0"))
        self.bad("--target-m", TARGET_M, "--target-sigma0", "-2e6", names=("--target-sigma0", "-2000000"))
        self.bad("--target-m", TARGET_M, "--target-sigma0", "nan", names=("--target-sigma0", "nan"))

    def test_targets_are_required(self):
        self.bad("--target-m", TARGET_M, names=("--target-sigma0",))
        self.bad(names=("--target-m",))

    def test_strengths_exclude_targets(self):
        f = os.path.join(self.tmp, "s.csv")
        with open(f, "w") as o:
            o.write("strength\n1e6\n2e6\n3e6\n")
        self.bad("--strengths", f, "--target-m", TARGET_M, names=("--target-m",))

    def test_out_is_required(self):
        self.assertUsageError(["calibrate", *GRAIN, "--target-m", TARGET_M, "--target-sigma0", TARGET_S], "--out")

    def test_the_strength_law_is_not_an_option(self):
        self.bad("--target-m", TARGET_M, "--target-sigma0", TARGET_S, "--mean", "5e5", names=("--mean",))

    def test_bad_joint_steps(self):
        self.bad("--target-m", TARGET_M, "--target-sigma0", TARGET_S, "--max-joint-steps", "-1",
                 names=("--max-joint-steps",))

    def test_bad_range(self):
        self.bad("--target-m", TARGET_M, "--target-sigma0", TARGET_S, "--ratio-min", "2", "--ratio-max", "1",
                 names=("SD/Av",))


class TestCalibrateRun(CrushTestCase):
    def calibrate(self, out, *extra):
        rc, so, se = run("calibrate", *GRAIN, *FAST, "--out", out, "--json", *extra)
        return rc, so, se

    def test_fast_calibration_and_resume(self):
        out = os.path.join(self.tmp, "cal")
        rc, so, se = self.calibrate(out, "--target-m", TARGET_M, "--target-sigma0", TARGET_S)
        self.assertIn(rc, (0, 1), se)  # 1: not converged within the budget (still a result)
        j = json.loads(so)
        for k in KEYS:
            self.assertIn(k, j)
        self.assertIn(j["status"], ("converged", "not_converged"), j["message"])
        self.assertGreater(j["mean"], 0)
        self.assertAlmostEqual(j["sd_over_mean"], j["sd"] / j["mean"], delta=1e-9 * j["sd_over_mean"])
        self.assertEqual(j["achieved_from"], "verification")
        lo, hi = j["achieved_m_bounds"]
        self.assertLess(lo, j["achieved_m"])
        self.assertLess(j["achieved_m"], hi)
        lo, hi = j["achieved_sigma0_bounds"]
        self.assertLess(lo, j["achieved_sigma0"])
        self.assertLess(j["achieved_sigma0"], hi)
        # Files: a row per evaluation in calibration.csv, calibration.json = stdout, a campaign each.
        table = rows(os.path.join(out, "calibration.csv"))
        self.assertEqual(len(table), j["evaluations"])
        self.assertEqual(table[-1]["phase"], "verify")
        # Joint steps in (SD/Av, Av) after the passes: counted, listed as such, 6 allowed by default.
        self.assertEqual(j["options"]["max_joint_steps"], 6)
        self.assertEqual(sum(r["phase"] == "joint" for r in table), j["joint_steps"])
        self.assertLessEqual(j["joint_steps"], 6)
        with open(os.path.join(out, "calibration.json")) as f:
            self.assertEqual(json.load(f)["mean"], j["mean"])
        dirs = sorted(os.listdir(os.path.join(out, "evaluations")))
        self.assertEqual(len(dirs), j["model_calls"])
        for d in dirs:
            self.assertTrue(os.path.exists(os.path.join(out, "evaluations", d, "results.csv")))
        verification = j["verification"]
        self.assertEqual(verification["seed"], 2)  # --seed 1 + 1
        # The fit's quality is reported with Stephens' modification (A^2 (1 + 0.2/sqrt n)).
        n = verification["n_fitted"]
        self.assertAlmostEqual(verification["anderson_darling_modified"],
                               verification["anderson_darling"] * (1 + 0.2 / n ** 0.5), places=9)
        self.assertEqual(verification["weibull_rejected_5pct"],
                         verification["anderson_darling_modified"] > 0.757)
        self.assertEqual(j["reused_evaluations"], 0)

        # The same command again: every evaluation is read back, nothing is run, same result.
        rc2, so2, se2 = self.calibrate(out, "--target-m", TARGET_M, "--target-sigma0", TARGET_S)
        self.assertEqual(rc2, rc, se2)
        j2 = json.loads(so2)
        self.assertEqual(j2["mean"], j["mean"])
        self.assertEqual(j2["sd"], j["sd"])
        self.assertEqual(j2["achieved_m"], j["achieved_m"])
        self.assertEqual(j2["evaluations"], j["evaluations"])
        self.assertEqual(j2["reused_evaluations"], j2["model_calls"])
        self.assertEqual(sorted(os.listdir(os.path.join(out, "evaluations"))), dirs)
        self.assertLess(j2["wall_seconds"], j["wall_seconds"])

        # Text output: the iteration table and the result.
        rc3, so3, se3 = run("calibrate", *GRAIN, *FAST, "--out", out, "--target-m", TARGET_M,
                            "--target-sigma0", TARGET_S)
        self.assertEqual(rc3, rc, se3)
        self.assertIn("SD/Av", so3)
        self.assertIn("verification", so3)
        self.assertIn("(resumed)", so3)

    def test_joint_steps_after_passes_off_target(self):
        # Tolerances far below the sampling noise of 12 tests (m 1 %, sigma_0 0.5 %): the passes end
        # off target, and the joint steps in (SD/Av, Av) follow on the search seeds.
        out = os.path.join(self.tmp, "joint")
        tight = [a for a in FAST]
        tight[tight.index("--m-tolerance") + 1] = "0.01"
        tight[tight.index("--sigma0-tolerance") + 1] = "0.005"
        rc, so, se = run("calibrate", *GRAIN, *tight, "--out", out, "--json", "--target-m", TARGET_M,
                         "--target-sigma0", TARGET_S)
        self.assertIn(rc, (0, 1), se)
        j = json.loads(so)
        self.assertGreaterEqual(j["joint_steps"], 1, j["message"])
        self.assertLessEqual(j["joint_steps"], 6)
        self.assertIn("joint step", j["message"])
        table = rows(os.path.join(out, "calibration.csv"))
        phases = [r["phase"] for r in table]
        self.assertEqual(phases.count("joint"), j["joint_steps"])
        first = phases.index("joint")  # after the passes, before the verification
        self.assertTrue(all(p == "joint" for p in phases[first:-1]), phases)
        self.assertEqual(phases[-1], "verify")
        for r in table[first:-1]:
            self.assertEqual(r["seed"], "1")  # the search seeds
        # The result is an evaluation on the search seeds: the converged step, or the closest one.
        searched = [e for e in j["evaluation_list"] if e["phase"] != "verify"]
        self.assertTrue(any(e["mean"] == j["mean"] and e["sd"] == j["sd"] for e in searched))
        if j["status"] == "not_converged":
            self.assertIn("closest to both targets", j["message"])

    def test_unreachable_target_from_a_strength_file(self):
        # Strengths of a Weibull law with m = 60: no SD/Av in [0.3, 2] makes the grain that regular.
        rnd = random.Random(5)
        f = os.path.join(self.tmp, "strengths.csv")
        with open(f, "w") as o:
            o.write("strength\n")
            for _ in range(40):
                o.write(f"{2.9e6 * (-math.log(1 - rnd.random())) ** (1 / 60):.6g}\n")
        out = os.path.join(self.tmp, "u")
        rc, so, se = self.calibrate(out, "--strengths", f)
        self.assertEqual(rc, 1, se)
        j = json.loads(so)
        self.assertEqual(j["status"], "unreachable")
        self.assertIn("unreachable", j["message"])
        self.assertGreater(j["target"]["m"], j["achievable_m"][1])
        self.assertEqual(j["target"]["from_strengths"]["n"], 40)
        self.assertIsNone(j["mean"])
        self.assertIsNone(j["verification"])
        self.assertEqual(j["evaluations"], 2)  # the ends of the range, nothing searched


if __name__ == "__main__":
    unittest.main()
