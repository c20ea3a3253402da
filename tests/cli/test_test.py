"""crush test: one diametral test from CSV files; outputs, recorders, and errors."""
import csv
import json
import os
import unittest

from crushcli import DATA_DIR, CrushTestCase, run, run_json

SPHERES = os.path.join(DATA_DIR, "grains", "small60_spheres.csv")
BONDS = os.path.join(DATA_DIR, "grains", "small60_bonds.csv")
BONDS_C = os.path.join(DATA_DIR, "grains", "small60_bonds_cohesion.csv")
FAST = ["--velocity", "0.05", "--max-strain", "0.05"]  # a few thousand steps on this grain


class TestCommand(CrushTestCase):
    def test_json_result(self):
        r = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--json")
        for key in ("peak_force", "sigma", "displacement_at_peak", "bonds_initial", "bonds_broken",
                    "bonds_broken_tension", "bonds_broken_shear", "fragments", "largest_fragment_fraction",
                    "steps", "dt", "wall_seconds", "stop_reason"):
            self.assertIn(key, r)
        self.assertEqual(r["bonds_initial"], 179)
        self.assertGreater(r["peak_force"], 0)
        self.assertAlmostEqual(r["sigma"], r["peak_force"] / r["diameter"] ** 2, delta=1e-9 * r["sigma"])
        self.assertEqual(r["bonds_broken"], r["bonds_broken_tension"] + r["bonds_broken_shear"])
        self.assertIn(r["stop_reason"], ("load_path_lost", "displacement_cap"))
        self.assertEqual(r["strengths"], "rectified-normal")  # the file has no strengths

    def test_same_seed_same_result_other_seed_other_result(self):
        a = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--seed", "4", "--json")
        b = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--seed", "4", "--json")
        c = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--seed", "5", "--json")
        self.assertEqual(a["peak_force"], b["peak_force"])
        self.assertNotEqual(a["peak_force"], c["peak_force"])

    def test_strengths_from_file(self):
        r = run_json("test", "--spheres", SPHERES, "--bonds", BONDS_C, *FAST, "--json")
        self.assertEqual(r["strengths"], "file")
        s = run_json("test", "--spheres", SPHERES, "--bonds", BONDS_C, *FAST, "--seed", "1", "--json")
        self.assertEqual(s["strengths"], "rectified-normal")  # --seed asks for a fresh sample

    def test_event_solver(self):
        # The event-driven solver through the CLI: same grain and seed, a rate-free result whose
        # curve has one row per equilibrium state, and a refusal of --converge-rate (rate-free).
        curve = os.path.join(self.tmp, "curve_event.csv")
        r = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, "--solver", "event", "--moments",
                     "--seed", "4", "--curve", curve, "--json")
        self.assertEqual(r["solver"], "event")
        self.assertGreater(r["peak_force"], 0)
        self.assertEqual(r["dt"], 0)
        self.assertEqual(r["bonds_broken"], r["bonds_broken_tension"] + r["bonds_broken_shear"])
        with open(curve) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), r["steps"])
        peak = max(float(x["force_top_N"]) for x in rows)
        self.assertAlmostEqual(peak, r["peak_force"], delta=1e-12 * peak)
        v = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, "--solver", "event", "--moments",
                     "--seed", "4", "--velocity", "1e-2", "--json")
        self.assertEqual(v["peak_force"], r["peak_force"])  # rate-free: the speed only labels time
        code, _, err = run("test", "--spheres", SPHERES, "--bonds", BONDS, "--solver", "event", "--converge-rate")
        self.assertEqual(code, 2)
        self.assertIn("rate-free", err)
        # A test ended as a mechanism says what became floppy (seed 1 on this grain; seed 4 above
        # reaches the cap, and has no detail).
        self.assertNotIn("stop_detail", r)
        m = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, "--solver", "event", "--moments",
                     "--seed", "1", "--json")
        self.assertEqual(m["stop_reason"], "mechanism")
        self.assertIn("became a mechanism at a platen displacement of", m["stop_detail"])
        code, out, _ = run("test", "--spheres", SPHERES, "--bonds", BONDS, "--solver", "event", "--moments",
                           "--seed", "1")
        self.assertEqual(code, 0)
        self.assertIn(m["stop_detail"], out)

    def test_event_contacts_settle_on_the_paper_particle(self):
        # Broken bonds as contacts on the paper's particle, the laws study's test 14 (master seed 1:
        # its bond seed is the campaigns' stream seed of test 14). Two contacts of one sub-sphere
        # at zero overlap used to open and close in turn at D = 11.7 um until the solver gave up
        # ("the contacts do not settle", 6528 Newton steps); past the cycle guard a contact on the
        # boundary keeps its state after a full Newton step and the contacts settle
        # (docs/event-driven.md, "Contacts that do not settle"). At that displacement the settle
        # squeezes a one-sphere piece (47) out beyond the free travel: it is ejected (the test
        # ended there as a mechanism before such pieces were ejected), and the test goes on to end as a
        # mechanism at 28.8 um, past the cycle.
        d = os.path.join(self.tmp, "paper")
        run_json("pack", "--diameter", "0.6e-3", "--radius", "0.03e-3", "--count", "500", "--seed", "1",
                 "--out", d, "--json")
        r = run_json("test", "--spheres", os.path.join(d, "spheres.csv"), "--bonds", os.path.join(d, "bonds.csv"),
                     "--solver", "event", "--moments", "--event-broken", "contact",
                     "--seed", "11772988084533397650", "--json")
        self.assertEqual(r["stop_reason"], "mechanism")
        self.assertIn("became a mechanism at a platen displacement of 2.8785", r["stop_detail"])
        self.assertGreater(r["peak_force"], 0)

    def test_event_contacts_failed_resolve_ends_as_mechanism(self):
        # Broken bonds as contacts on the seated paper's particle, test 129 of master seed 1 (its
        # bond seed is the campaigns' stream seed of test 129): the re-solve after breaking bond
        # 658 at D = 9.22 um does not settle within its bound (6372 Newton steps). That stopped
        # the test, and a campaign, with crush::numerical_error; now the test ends before that
        # break as a mechanism, with the solver's message in stop_detail (docs/event-driven.md,
        # "Squeezed-out pieces").
        d = os.path.join(self.tmp, "paper")
        run_json("pack", "--diameter", "0.6e-3", "--radius", "0.03e-3", "--count", "500", "--seed", "1",
                 "--out", d, "--json")
        r = run_json("test", "--spheres", os.path.join(d, "spheres.csv"), "--bonds", os.path.join(d, "bonds.csv"),
                     "--solver", "event", "--moments", "--seat", "--event-broken", "contact",
                     "--seed", "8873339523347998465", "--json")
        self.assertEqual(r["stop_reason"], "mechanism")
        self.assertIn("a platen displacement of 9.2196", r["stop_detail"])
        self.assertIn("failed (event-driven test: the contacts do not settle", r["stop_detail"])
        self.assertGreater(r["peak_force"], 0)

    def test_event_removed_failed_resolve_ends_as_mechanism(self):
        # Broken bonds removed (the default) on the paper's particle at SD/Av = 2.03, test 167 of
        # master seed 1 (a 300-test calibration's evaluation at Av 500 kPa, SD 1017350.89 Pa): the
        # re-solve after breaking bond 52 at D = 27.2 um finds the network singular in a loaded
        # direction. That stopped the test, and the calibration's campaign, with
        # crush::mechanism_error; now the test ends before that break as a mechanism, its peak so
        # far kept, as with broken bonds as contacts (docs/event-driven.md, "Squeezed-out pieces").
        d = os.path.join(self.tmp, "paper")
        run_json("pack", "--diameter", "0.6e-3", "--radius", "0.03e-3", "--count", "500", "--seed", "1",
                 "--out", d, "--json")
        r = run_json("test", "--spheres", os.path.join(d, "spheres.csv"), "--bonds", os.path.join(d, "bonds.csv"),
                     "--solver", "event", "--moments", "--mean", "5e5", "--sd", "1017350.8889571852",
                     "--max-strain", "0.3", "--seed", "11328397237017711508", "--json")
        self.assertEqual(r["stop_reason"], "mechanism")
        self.assertIn("a platen displacement of 2.7227", r["stop_detail"])
        self.assertIn("failed (event-driven test: the stiffness matrix is singular in a loaded direction",
                      r["stop_detail"])
        self.assertIn("the test ends before that break", r["stop_detail"])
        self.assertGreater(r["peak_force"], 0)
        self.assertLess(r["displacement_at_peak"], 2.7227e-5)

    def test_recorders(self):
        curve = os.path.join(self.tmp, "curve.csv")
        events = os.path.join(self.tmp, "events.csv")
        vtk = os.path.join(self.tmp, "vtk")
        r = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--curve", curve, "--curve-every", "1",
                     "--events", events, "--vtk-dir", vtk, "--vtk-every", "1000", "--json")
        with open(curve) as f:
            rows = list(csv.DictReader(f))
        for col in ("displacement_m", "force_top_N", "force_bottom_N", "bonds_intact"):
            self.assertIn(col, rows[0])
        self.assertEqual(len(rows), r["steps"])  # every step, the last one included
        peak = max(float(x["force_top_N"]) for x in rows)
        self.assertAlmostEqual(peak, r["peak_force"], delta=1e-12 * peak)
        with open(events) as f:
            ev = list(csv.DictReader(f))
        self.assertEqual(len(ev), r["bonds_broken"])
        self.assertTrue(all(e["mode"] in ("tension", "shear") for e in ev))
        frames = sorted(os.listdir(vtk))
        self.assertEqual(len(frames), r["vtk_frames"])
        self.assertGreaterEqual(len(frames), 2)
        with open(os.path.join(vtk, frames[-1])) as f:
            self.assertIn("<VTKFile", f.read(200))

    def test_every_solver_failure_and_precision(self):
        for extra in (["--solver", "verlet"], ["--solver", "euler"], ["--failure", "tension-and-shear"],
                      ["--failure", "linear-sum"], ["--moments"], ["--precision", "float"],
                      ["--bond-reference", "yade"], ["--stop-drop", "0"]):
            r = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, *FAST, *extra, "--json")
            self.assertGreater(r["peak_force"], 0, extra)

    def test_converge_rate(self):
        # An elastic grain (unbreakable bonds) at a fixed displacement: the dynamic part of the
        # platen force vanishes as the speed halves, so the rule must converge.
        elastic = ["test", "--spheres", SPHERES, "--bonds", BONDS, "--seat", "--unbreakable", "--max-strain", "0.02",
                   "--stop-drop", "0", "--converge-rate", "--rate-start", "0.05", "--rate-samples", "1",
                   "--rate-tolerance", "0.01", "--json"]
        r = run_json(*elastic)
        self.assertTrue(r["converged"])
        self.assertLess(r["curve"][-1]["relative_change"], 0.01)
        self.assertEqual(r["converged_velocity"], r["curve"][-1]["velocity"])
        # A breaking grain: the median of 3 chaotic samples on 60 spheres may or may not settle
        # within 5 % (a rounding-level change of the engine moved it across). Either way the curve
        # halves the speed, and the exit status says whether it converged.
        rc, out, err = run("test", "--spheres", SPHERES, "--bonds", BONDS, "--seat", "--max-strain", "0.05",
                           "--stop-drop", "0", "--converge-rate", "--rate-start", "0.05", "--rate-samples", "3",
                           "--rate-tolerance", "0.05", "--rate-halvings", "3", "--json")
        r = json.loads(out)
        self.assertEqual(rc == 0, r["converged"], err)
        self.assertGreaterEqual(len(r["curve"]), 2)
        v = [p["velocity"] for p in r["curve"]]
        self.assertTrue(all(abs(b - a / 2) < 1e-12 for a, b in zip(v, v[1:])))  # halving
        if r["converged"]:
            self.assertLess(r["curve"][-1]["relative_change"], 0.05)
            self.assertEqual(r["converged_velocity"], v[-1])
        self.assertUsageError(["test", "--spheres", SPHERES, "--bonds", BONDS, "--solver", "fire", "--converge-rate"],
                              "FIRE is rate-free")

    def test_fire_quiet_window(self):
        # A dynamic avalanche ends after --fire-quiet-steps explicit steps without a break, so a
        # test with breaks has at least that many dynamic steps, and a one-step window fewer than
        # a 3000-step one (the default is 2000: an option that did not arrive would give equal counts).
        base = ["test", "--spheres", SPHERES, "--bonds", BONDS, "--solver", "fire", "--moments", "--seat",
                "--max-strain", "0.03", "--json"]
        short = run_json(*base, "--fire-quiet-steps", "1")
        long_ = run_json(*base, "--fire-quiet-steps", "3000")
        for r in (short, long_):
            self.assertGreater(r["bonds_broken"], 0)
            self.assertLessEqual(r["solver_dynamic_steps"], r["solver_iterations"])
        self.assertGreaterEqual(long_["solver_dynamic_steps"], 3000)
        self.assertLess(short["solver_dynamic_steps"], long_["solver_dynamic_steps"])

    def test_unbreakable(self):
        r = run_json("test", "--spheres", SPHERES, "--bonds", BONDS, *FAST, "--unbreakable", "--json")
        self.assertEqual(r["bonds_broken"], 0)
        self.assertEqual(r["stop_reason"], "displacement_cap")

    def test_bad_option_values(self):
        base = ["test", "--spheres", SPHERES, "--bonds", BONDS]
        self.assertUsageError(base + ["--velocity", "-1"], "platen velocity", "-1")
        self.assertUsageError(base + ["--solver", "rk4"], "--solver", "rk4")
        self.assertUsageError(base + ["--damping", "nan"], "damping")
        self.assertUsageError(base + ["--dt", "1e-6"], "exceeds the stability limit")
        self.assertUsageError(["test", "--bonds", BONDS], "--spheres")

    def test_bad_files(self):
        self.assertUsageError(["test", "--spheres", "/nonexistent.csv", "--bonds", BONDS], "/nonexistent.csv",
                              status=3)
        bad = os.path.join(self.tmp, "bad_bonds.csv")
        with open(bad, "w") as f:
            f.write("i,j\n0,1\n0,999\n")
        self.assertUsageError(["test", "--spheres", SPHERES, "--bonds", bad], "bad_bonds.csv:3", status=3)
        half = os.path.join(self.tmp, "half_bonds.csv")
        with open(half, "w") as f:  # bonds that leave the grain in two pieces
            f.write("i,j\n0,5\n")
        self.assertUsageError(["test", "--spheres", SPHERES, "--bonds", half], "connected", status=2)


if __name__ == "__main__":
    unittest.main()
