"""crush study: usage errors, one fast study on the 60-sphere grain (study.csv, its points against
the equivalent crush campaign), resume and extension of a study."""
import csv
import json
import os
import unittest

from crushcli import DATA_DIR, SANITIZED, CrushTestCase, run

SPHERES = os.path.join(DATA_DIR, "grains", "small60_spheres.csv")
BONDS = os.path.join(DATA_DIR, "grains", "small60_bonds.csv")
GRAIN = ["--spheres", SPHERES, "--bonds", BONDS, "--solver", "event", "--moments", "--threads", "2"]
N = 3 if SANITIZED else 4  # tests per point
RATIOS = ["0.25", "0.5", "1", "1.4", "2"]


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def results(path):
    with open(path) as f:
        return f.read().splitlines()


class TestStudyUsage(CrushTestCase):
    def test_unknown_study_is_named(self):
        line = self.assertUsageError(["study", "no-such-study", "--out", self.tmp], "no-such-study")
        self.assertIn("sd-ratio", line)  # the list of studies

    def test_out_is_required(self):
        self.assertUsageError(["study", "sd-ratio", *GRAIN], "--out")

    def test_velocity_needs_an_explicit_solver(self):
        self.assertUsageError(["study", "velocity", *GRAIN, "--out", os.path.join(self.tmp, "v")], "event",
                              "rate-free")

    def test_count_packs_its_own_particles(self):
        self.assertUsageError(["study", "count", *GRAIN, "--out", os.path.join(self.tmp, "c")], "--spheres")


class TestStudyRun(CrushTestCase):
    def study(self, out, *extra):
        return run("study", "sd-ratio", *GRAIN, "--tests", N, "--seed", 7, "--no-plots", "--out", out, *extra)

    def test_sd_ratio_study_and_resume(self):
        out = os.path.join(self.tmp, "s")
        rc, so, err = self.study(out)
        self.assertEqual(rc, 0, err)
        table = rows(os.path.join(out, "study.csv"))
        self.assertEqual([r["value"] for r in table], RATIOS)
        for r in table:
            self.assertEqual((r["study"], r["parameter"]), ("sd-ratio", "sd_over_mean"))
            self.assertEqual(int(r["n_done"]), N)
            self.assertEqual(int(r["n_fitted"]) + int(r["n_zero"]), N)
            if int(r["n_fitted"]) >= 2:
                self.assertGreater(float(r["m"]), 0)
                self.assertLessEqual(float(r["m_low"]), float(r["m"]))
                self.assertLessEqual(float(r["m"]), float(r["m_high"]))
                self.assertLessEqual(float(r["sigma0_low_Pa"]), float(r["sigma0_Pa"]))
            self.assertGreater(float(r["seconds_per_test"]), 0)
            # Each point is a campaign directory recording its own --sd = ratio x 500 kPa.
            with open(os.path.join(out, r["point"], "campaign.json")) as f:
                p = json.load(f)["parameters"]
            self.assertAlmostEqual(float(p["--sd"]), float(r["value"]) * 500e3, delta=1e-6)
            self.assertEqual(len(results(os.path.join(out, r["point"], "results.csv"))), N + 1)

        # A point is the campaign of the same options: same results, byte for byte.
        camp = os.path.join(self.tmp, "c")
        rc, _, err = run("campaign", *GRAIN, "--tests", N, "--seed", 7, "--sd", 700e3, "--no-plots", "--out", camp)
        self.assertEqual(rc, 0, err)
        self.assertEqual(results(os.path.join(camp, "results.csv")),
                         results(os.path.join(out, "sd-ratio-1.4", "results.csv")))

        # Without --resume an existing study is refused; with it nothing runs again.
        rc, _, err = self.study(out)
        self.assertEqual(rc, 2, err)
        timings = os.path.join(out, "sd-ratio-0.25", "timings.csv")
        before = results(timings)
        rc, _, err = self.study(out, "--resume")
        self.assertEqual(rc, 0, err)
        self.assertEqual(results(timings), before)
        self.assertEqual(rows(os.path.join(out, "study.csv"))[0]["m"], table[0]["m"])

        # Resuming with another parameter is refused, naming it.
        rc, _, err = run("study", "sd-ratio", *GRAIN, "--tests", N, "--seed", 7, "--mean", 400e3, "--no-plots",
                         "--out", out, "--resume")
        self.assertEqual(rc, 2, err)
        self.assertIn("--mean", err)

        # An interrupted study (here: a point removed, another cut short) continues where it stopped
        # and gives the same study.csv fits as the uninterrupted run.
        import shutil
        shutil.rmtree(os.path.join(out, "sd-ratio-2"))
        lines = results(os.path.join(out, "sd-ratio-1", "results.csv"))
        with open(os.path.join(out, "sd-ratio-1", "results.csv"), "w") as f:
            f.write("\n".join(lines[:2]) + "\n")
        rc, _, err = self.study(out, "--resume")
        self.assertEqual(rc, 0, err)
        again = rows(os.path.join(out, "study.csv"))
        for a, b in zip(again, table):
            for k in ("value", "n_done", "m", "sigma0_Pa", "m_low", "sigma0_high_Pa"):
                self.assertEqual(a[k], b[k], k)

    def test_tests_study_gives_the_convergence_table(self):
        out = os.path.join(self.tmp, "t")
        rc, _, err = run("study", "tests", *GRAIN, "--tests", 6, "--every", 2, "--no-plots", "--out", out)
        self.assertEqual(rc, 0, err)
        table = rows(os.path.join(out, "study.csv"))
        self.assertEqual([r["value"] for r in table], ["2", "4", "6"][-len(table):])
        self.assertEqual(table[-1]["n_done"], "6")


if __name__ == "__main__":
    unittest.main()
