"""crush campaign: thread-count independence, kill and resume, parameter checks on resume, wrong
options, outputs and plots; crush-mpi against the threaded run (class TestMpi, label 'mpi')."""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest

from crushcli import CRUSH, DATA_DIR, SANITIZED, CrushTestCase, run

SPHERES = os.path.join(DATA_DIR, "grains", "small60_spheres.csv")
BONDS = os.path.join(DATA_DIR, "grains", "small60_bonds.csv")
FAST = ["--velocity", "0.05", "--max-strain", "0.05"]  # a few thousand steps per test on small60
GRAIN = ["--spheres", SPHERES, "--bonds", BONDS, *FAST, "--no-plots"]
N = 4 if SANITIZED else 10  # tests of a short campaign
MPI_BIN = os.environ.get("CRUSH_MPI_BIN")
MPIEXEC = os.environ.get("MPIEXEC") or shutil.which("mpirun") or "mpirun"


def read(path):
    with open(path, "rb") as f:
        return f.read()


def load_json(path):
    with open(path) as f:
        return json.load(f)


def sorted_rows(path):
    """results.csv with its rows sorted by index (the header first)."""
    with open(path) as f:
        lines = f.read().splitlines()
    return "\n".join([lines[0]] + sorted(lines[1:], key=lambda l: int(l.split(",", 1)[0]))) + "\n"


def rows_in(path):
    if not os.path.exists(path):
        return 0
    with open(path, "rb") as f:
        return max(0, f.read().count(b"\n") - 1)


class TestCampaign(CrushTestCase):
    def campaign(self, out, *extra, tests=N, check=True):
        rc, so, se = run("campaign", *GRAIN, "--tests", tests, "--out", out, *extra)
        if check:
            self.assertEqual(rc, 0, se)
        return rc, so, se

    def test_one_and_two_threads_give_identical_results(self):
        a, b = os.path.join(self.tmp, "a"), os.path.join(self.tmp, "b")
        self.campaign(a, "--threads", "1")
        self.campaign(b, "--threads", "2")
        ra, rb = os.path.join(a, "results.csv"), os.path.join(b, "results.csv")
        self.assertEqual(sorted_rows(ra), sorted_rows(rb))
        self.assertEqual(read(ra), read(rb))  # the final file is already sorted by index
        self.assertEqual(rows_in(ra), N)
        sa, sb = (load_json(os.path.join(d, "summary.json")) for d in (a, b))
        self.assertEqual(sa["m"], sb["m"])
        self.assertEqual((sa["threads"], sb["threads"]), (1, 2))

    def test_outputs(self):
        out = os.path.join(self.tmp, "c")
        rc, so, se = self.campaign(out, "--threads", "2", "--json", "--progress-interval", "0")
        s = json.loads(so)
        for key in ("n_tests", "m", "sigma0", "m_bounds", "sigma0_bounds", "convergence", "parameters",
                    "wall_seconds", "threads", "anderson_darling", "ks_statistic", "m_unbiased", "stabilised_at"):
            self.assertIn(key, s)
        self.assertEqual(s["n_tests"], N)
        self.assertTrue(s["complete"])
        self.assertLess(s["m_bounds"][0], s["m"])
        self.assertLess(s["m"], s["m_bounds"][1])
        self.assertEqual(s["parameters"]["--seed"], 1)
        self.assertEqual(s["parameters"]["design.source"], "grain")
        with open(os.path.join(out, "results.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([int(r["index"]) for r in rows], list(range(N)))
        for col in ("index", "seed", "peak_force_N", "sigma_Pa", "displacement_at_peak_m", "bonds_broken",
                    "bonds_broken_tension", "bonds_broken_shear", "fragments", "largest_fragment_fraction", "steps",
                    "stop_reason"):
            self.assertIn(col, rows[0])
        for r in rows:
            self.assertEqual(int(r["bonds_broken"]), int(r["bonds_broken_tension"]) + int(r["bonds_broken_shear"]))
            self.assertAlmostEqual(float(r["sigma_Pa"]), float(r["peak_force_N"]) / float(r["diameter_m"]) ** 2,
                                   delta=1e-9 * float(r["sigma_Pa"]))
        with open(os.path.join(out, "convergence.csv")) as f:
            conv = list(csv.DictReader(f))
        self.assertEqual(int(conv[-1]["n"]), N)
        self.assertAlmostEqual(float(conv[-1]["m"]), s["m"], delta=1e-12 * s["m"])
        with open(os.path.join(out, "survival.csv")) as f:
            surv = list(csv.DictReader(f))
        self.assertEqual(len(surv), N)
        self.assertEqual(sorted(float(r["sigma_Pa"]) for r in surv), [float(r["sigma_Pa"]) for r in surv])
        self.assertIn("campaign %d/%d" % (N, N), se)  # the plain progress line (stderr is no terminal)

    def test_kill_and_resume_equals_uninterrupted(self):
        n = 8 if SANITIZED else 40
        ref, part = os.path.join(self.tmp, "ref"), os.path.join(self.tmp, "part")
        self.campaign(ref, "--threads", "2", tests=n)
        args = [CRUSH, "campaign", *GRAIN, "--tests", str(n), "--threads", "2", "--out", part]
        p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 300
        while rows_in(os.path.join(part, "results.csv")) < 2 and p.poll() is None and time.time() < deadline:
            time.sleep(0.002)
        p.send_signal(signal.SIGKILL)
        p.wait()
        done = rows_in(os.path.join(part, "results.csv"))
        self.assertLess(done, n, "the campaign finished before it could be killed")
        self.assertGreaterEqual(done, 2)
        rc, so, se = self.campaign(part, "--threads", "1", "--resume", tests=n)
        self.assertIn("%d before" % done, so)
        self.assertEqual(read(os.path.join(part, "results.csv")), read(os.path.join(ref, "results.csv")))

    def test_interrupt_by_sigint_then_resume(self):
        n = 8 if SANITIZED else 40
        ref, part = os.path.join(self.tmp, "ref"), os.path.join(self.tmp, "part")
        self.campaign(ref, "--threads", "2", tests=n)
        args = [CRUSH, "campaign", *GRAIN, "--tests", str(n), "--threads", "2", "--out", part]
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        while rows_in(os.path.join(part, "results.csv")) < 2 and p.poll() is None:
            time.sleep(0.002)
        p.send_signal(signal.SIGINT)
        so, se = p.communicate(timeout=300)
        self.assertEqual(p.returncode, 130, se)
        self.assertIn("--resume", se)
        self.campaign(part, "--resume", tests=n)
        self.assertEqual(read(os.path.join(part, "results.csv")), read(os.path.join(ref, "results.csv")))

    def test_half_written_last_line_is_recovered(self):
        ref, part = os.path.join(self.tmp, "ref"), os.path.join(self.tmp, "part")
        self.campaign(ref)
        shutil.copytree(ref, part)
        path = os.path.join(part, "results.csv")
        data = read(path)
        with open(path, "wb") as f:
            f.write(data[:-25])  # the last row cut in the middle, as a kill while writing leaves it
        rc, so, se = self.campaign(part, "--resume")
        self.assertIn("half-written", so)
        self.assertIn("1 in this run", so)
        self.assertEqual(read(path), data)

    def test_resume_with_other_parameters_is_refused(self):
        out = os.path.join(self.tmp, "m")
        self.campaign(out, tests=2)
        before = read(os.path.join(out, "results.csv"))
        line = self.assertUsageError(["campaign", *GRAIN, "--tests", "2", "--out", out, "--resume", "--sd", "600e3"],
                                     "--sd", "700000", "600000", "campaign.json")
        self.assertIn("resume", line)
        self.assertUsageError(["campaign", *GRAIN, "--tests", "2", "--out", out, "--resume", "--seed", "2"],
                              "--seed")
        self.assertUsageError(["campaign", *GRAIN, "--tests", "2", "--out", out, "--resume", "--solver", "verlet"],
                              "--solver", "event", "verlet")
        self.assertUsageError(["campaign", *GRAIN, "--tests", "2", "--out", out], "already holds a campaign",
                              "--resume")
        self.assertEqual(read(os.path.join(out, "results.csv")), before)  # nothing was touched
        # More tests is not another campaign: it extends this one.
        rc, so, se = self.campaign(out, "--resume", tests=3)
        self.assertIn("1 in this run", so)

    def test_wrong_options(self):
        out = os.path.join(self.tmp, "w")
        base = ["campaign", "--out", out]
        self.assertUsageError(base + ["--tests", "0"], "--tests")
        self.assertUsageError(base + ["--spheres", SPHERES], "--spheres", "--bonds")
        self.assertUsageError(base + ["--spheres", SPHERES, "--bonds", BONDS, "--radius", "1e-5"], "--spheres",
                              "--radius")
        self.assertUsageError(base + ["--spheres", SPHERES, "--bonds", BONDS, "--new-packing-per-test"],
                              "--new-packing-per-test")
        self.assertUsageError(base + ["--frobnicate"], "--frobnicate")
        self.assertUsageError(base + ["--solver", "rk4"], "--solver", "rk4")
        self.assertUsageError(base + ["--distribution", "gamma"], "--distribution", "gamma")
        self.assertUsageError(base + ["--threads", "-1"], "--threads")
        self.assertUsageError(base + ["--every", "1"], "--every")
        self.assertUsageError(base + ["--velocity", "-1"], "platen velocity", "-1")
        self.assertUsageError(base + ["--sd", "-5"], "standard deviation", "-5")
        self.assertUsageError(base + ["--interaction-factor", "3"], "interaction factor", "3")
        self.assertUsageError(["campaign", "--tests", "2"], "--out")
        self.assertFalse(os.path.exists(out))  # no directory is made for a command that was not understood

    def test_default_particle_and_new_packings(self):
        out = os.path.join(self.tmp, "d")
        # The paper's particle (500 of 0.03 mm in 0.6 mm, f = 1.1) and law, on fast settings.
        rc, so, se = run("campaign", "--tests", "2", "--velocity", "0.01", "--max-strain", "0.02", "--out", out,
                         "--json", "--no-plots")
        self.assertEqual(rc, 0, se)
        p = json.loads(so)["parameters"]
        self.assertEqual((p["design.count"], p["design.radius"], p["design.diameter"]), (500, 3e-05, 0.0006))
        self.assertEqual((p["strength.law"], p["strength.mu"], p["strength.sigma"]), ("rectified_normal", 5e5, 7e5))
        self.assertEqual(p["design.packing_seed"], 1)
        self.assertEqual(p["design.bond_value"], 1.1)
        with open(os.path.join(out, "results.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertGreaterEqual(int(rows[0]["n_spheres"]), 490)
        self.assertEqual(rows[0]["bonds_initial"], rows[1]["bonds_initial"])  # one particle for both tests
        self.assertEqual(float(rows[0]["diameter_m"]), 0.6e-3)
        # A new packing per test, randomly oriented: small particles so that it is quick.
        out2 = os.path.join(self.tmp, "e")
        rc, so, se = run("campaign", "--diameter", "0.3e-3", "--count", "60", *FAST, "--tests", "3",
                         "--new-packing-per-test", "--random-orientation", "--out", out2, "--no-plots")
        self.assertEqual(rc, 0, se)
        with open(os.path.join(out2, "results.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertGreater(len({r["bonds_initial"] for r in rows}), 1)

    def test_plots(self):
        out = os.path.join(self.tmp, "p")
        env_python = os.environ.get("CRUSH_PYTHON")
        has_mpl = subprocess.run(["/usr/bin/python3", "-c", "import matplotlib"],
                                 capture_output=True).returncode == 0 if os.path.exists("/usr/bin/python3") else False
        rc, so, se = run("campaign", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--tests", N, "--out", out)
        self.assertEqual(rc, 0, se)
        if has_mpl and env_python is None:
            for png in ("weibull.png", "survival.png", "convergence.png"):
                self.assertGreater(os.path.getsize(os.path.join(out, png)), 1000, png)
        # No Python with matplotlib: the campaign still succeeds and says how to plot later.
        out2 = os.path.join(self.tmp, "q")
        env = dict(os.environ, CRUSH_PYTHON=sys.executable if not has_mpl else "/nonexistent/python3")
        p = subprocess.run([CRUSH, "campaign", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--tests", "3",
                            "--out", out2], capture_output=True, text=True, env=env)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("plots skipped", p.stderr)
        self.assertIn("plot_campaign.py", p.stderr)


@unittest.skipUnless(MPI_BIN, "crush-mpi is built with -DCRUSH_BUILD_MPI=ON (ctest -L mpi)")
class TestMpi(CrushTestCase):
    def mpirun(self, *args):
        cmd = [MPIEXEC, "-np", "2", "--oversubscribe"]
        if hasattr(os, "geteuid") and os.geteuid() == 0:
            cmd.append("--allow-run-as-root")  # OpenMPI refuses root without it
        p = subprocess.run(cmd + [MPI_BIN, *map(str, args)], capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout, p.stderr

    def test_two_ranks_equal_the_threaded_run(self):
        n = 6 if SANITIZED else 24
        a, b = os.path.join(self.tmp, "threads"), os.path.join(self.tmp, "mpi")
        rc, so, se = run("campaign", *GRAIN, "--tests", n, "--threads", "2", "--out", a)
        self.assertEqual(rc, 0, se)
        rc, so, se = self.mpirun("--spheres", SPHERES, "--bonds", BONDS, *FAST, "--no-plots", "--tests", n,
                                 "--threads", "1", "--out", b, "--json")
        self.assertEqual(rc, 0, se)
        s = json.loads(so)
        self.assertEqual(s["ranks"], 2)
        ra, rb = os.path.join(a, "results.csv"), os.path.join(b, "results.csv")
        self.assertEqual(sorted_rows(ra), sorted_rows(rb))
        self.assertEqual(read(ra), read(rb))
        with open(os.path.join(b, "timings.csv")) as f:
            ranks = {r["rank"] for r in csv.DictReader(f)}
        self.assertEqual(ranks, {"0", "1"})  # both ranks ran tests
        self.assertEqual(s["m"], load_json(os.path.join(a, "summary.json"))["m"])

    def test_resume_under_mpi_and_parameter_check(self):
        n = 4 if SANITIZED else 12
        a, b = os.path.join(self.tmp, "threads"), os.path.join(self.tmp, "mpi")
        rc, so, se = run("campaign", *GRAIN, "--tests", n, "--out", a)
        self.assertEqual(rc, 0, se)
        rc, so, se = self.mpirun(*GRAIN, "--tests", n // 2, "--threads", "1", "--out", b)
        self.assertEqual(rc, 0, se)
        rc, so, se = self.mpirun(*GRAIN, "--tests", n, "--threads", "1", "--out", b, "--resume")
        self.assertEqual(rc, 0, se)
        self.assertEqual(read(os.path.join(a, "results.csv")), read(os.path.join(b, "results.csv")))
        rc, so, se = self.mpirun(*GRAIN, "--tests", n, "--out", b, "--resume", "--mean", "1e6")
        self.assertEqual(rc, 2, se)
        self.assertIn("--mean", se)


if __name__ == "__main__":
    unittest.main()
