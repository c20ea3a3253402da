"""The command-line rows of docs/reliability.md: every option of crush fit, pack and test, what it
accepts and what it says otherwise (exit status 2 for an option value, 3 for bad input data, one
line on stderr naming the option and the value). Also the regressions of issue 9 (a crash on
--vtk-every 0, silently ignored or wrapped values, runs that could not end)."""
import json
import os
import unittest

from crushcli import DATA_DIR, CrushTestCase, run, run_json

WEIBULL = os.path.join(DATA_DIR, "weibull")
STRENGTHS = os.path.join(WEIBULL, "strengths.csv")
SIZES = os.path.join(WEIBULL, "sizes.csv")
CENSORED = os.path.join(WEIBULL, "censored.csv")
SPHERES = os.path.join(DATA_DIR, "grains", "small60_spheres.csv")
BONDS = os.path.join(DATA_DIR, "grains", "small60_bonds.csv")
BONDS_C = os.path.join(DATA_DIR, "grains", "small60_bonds_cohesion.csv")
MESH = os.path.join(DATA_DIR, "meshes", "icosphere2.obj")
FAST = ["--velocity", "0.05", "--max-strain", "0.02"]  # ~1000 steps on the 60-sphere grain


class FitOptions(CrushTestCase):
    def write(self, text, name="data.csv"):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_file(self):
        # A CSV path or '-' (stdin); unreadable or malformed data is exit 3 with file:line:column.
        self.assertEqual(run_json("fit", "-", "--json", stdin="1\n2\n3\n")["n"], 3)
        self.assertUsageError(["fit", "/nonexistent/x.csv"], "/nonexistent/x.csv", "cannot open", status=3)
        self.assertUsageError(["fit", self.write('strength\n"1\n')], "data.csv:2:1", "unterminated", status=3)
        self.assertUsageError(["fit", self.write("strength\n1\n2,3\n")], "data.csv:3", "expected 1 fields", status=3)
        self.assertUsageError(["fit", self.write("strength\n1\n1e999\n")], "data.csv:3:1", "overflows", status=3)
        self.assertUsageError(["fit"], "file")

    def test_column(self):
        self.assertEqual(run_json("fit", SIZES, "--column", "strength", "--json")["column"], "strength")
        self.assertUsageError(["fit", SIZES, "--column", "nope"], "no column 'nope'", "diameter", status=3)
        self.assertUsageError(["fit", self.write("1\n2\n"), "--column", "x"], "--column 'x'", "no header", status=3)

    def test_method_positions_regression(self):
        for opt, bad in (("--method", "mlx"), ("--positions", "left"), ("--regression", "sideways")):
            self.assertUsageError(["fit", STRENGTHS, opt, bad], opt, bad)
        j = run_json("fit", STRENGTHS, "--method", "ls", "--positions", "median-rank", "--regression", "x-on-y",
                     "--bootstrap", "100", "--json")
        self.assertEqual((j["positions"], j["regression"]), ("median-rank", "x-on-y"))

    def test_confidence(self):
        for bad in ("0", "1", "1.5", "-0.1", "nan", "inf"):
            self.assertUsageError(["fit", STRENGTHS, "--confidence", bad], "--confidence")
        self.assertUsageError(["fit", STRENGTHS, "--confidence", "abc"], "--confidence", "abc")
        self.assertUsageError(["fit", STRENGTHS, "--confidence", "0.85"], "0.85", "--bootstrap")
        self.assertEqual(run_json("fit", STRENGTHS, "--confidence", "0.85", "--bootstrap", "100", "--json")["confidence"],
                         0.85)

    def test_bootstrap_and_seed(self):
        self.assertUsageError(["fit", STRENGTHS, "--bootstrap", "99"], "--bootstrap needs at least 100 resamples, got 99")
        # Regression: '-1' became 2^64 - 1 resamples (exit 1, "cannot create std::vector larger than max_size()").
        self.assertUsageError(["fit", STRENGTHS, "--bootstrap", "-1"], "--bootstrap", "non-negative integer", "-1")
        self.assertUsageError(["fit", STRENGTHS, "--bootstrap", "1.5"], "--bootstrap", "1.5")
        self.assertUsageError(["fit", STRENGTHS, "--seed", "3"], "--seed", "--bootstrap")
        self.assertUsageError(["fit", STRENGTHS, "--bootstrap", "100", "--seed", "x"], "--seed", "x")
        # A negative seed wraps modulo 2^64 (CLI11's unsigned conversion): a valid, different seed.
        a = run_json("fit", STRENGTHS, "--bootstrap", "100", "--seed", "-1", "--json")["bootstrap"]
        b = run_json("fit", STRENGTHS, "--bootstrap", "100", "--seed", "18446744073709551615", "--json")["bootstrap"]
        self.assertEqual(a, b)

    def test_sizes_and_d0(self):
        self.assertUsageError(["fit", STRENGTHS, "--sizes"], "no column 'diameter'", status=3)
        self.assertUsageError(["fit", SIZES, "--sizes", "--method", "ls"], "--sizes", "--method ls")
        self.assertUsageError(["fit", STRENGTHS, "--d0", "0.001"], "--d0 needs --sizes")
        for bad in ("-1", "nan", "inf"):
            self.assertUsageError(["fit", SIZES, "--sizes", "--d0", bad], "--d0 must be > 0")
        self.assertUsageError(["fit", self.write("diameter,strength\n1,2\n-1,3\n"), "--sizes"], "data.csv:3:1",
                              "diameter must be finite and > 0", status=3)
        self.assertUsageError(["fit", self.write("diameter,strength\n1,2\n1,3\n"), "--sizes"],
                              "at least 2 distinct diameters", status=3)
        # d0 far from the data: sigma0 at d0 is not representable, a run-time failure (exit 1).
        self.assertUsageError(["fit", SIZES, "--sizes", "--d0", "1e-300"], "not representable", status=1)

    def test_running(self):
        self.assertUsageError(["fit", STRENGTHS, "--running", "1"], "--running needs a step of at least 2")
        self.assertUsageError(["fit", STRENGTHS, "--running", "-2"], "--running", "non-negative integer", "-2")
        self.assertUsageError(["fit", STRENGTHS, "--running", "10", "--method", "ls"], "--running needs --method mle")
        self.assertUsageError(["fit", CENSORED, "--running", "10"], "--running needs a complete sample")
        j = run_json("fit", STRENGTHS, "--running", "1000", "--json")  # beyond n: only the full sample
        self.assertEqual([p["n"] for p in j["running"]], [60])

    def test_table(self):
        self.assertUsageError(["fit", STRENGTHS, "--table", "/nonexistent/dir/t.csv"], "cannot open file for writing",
                              status=3)

    def test_flags(self):
        # Flags (--json, --sizes; pack's --jam, --random-orientation, --keep-largest; test's
        # --moments, --seat, --unbreakable, --one-draw, --converge-rate) take no value, or a
        # boolean after '=' (CLI11: true/false, yes/no, a number: 0 is false); anything else is a usage error.
        rc, out, _ = run("fit", STRENGTHS, "--json=false")
        self.assertEqual(rc, 0)
        self.assertTrue(out.startswith("crush fit:"))
        self.assertUsageError(["fit", STRENGTHS, "--json=maybe"], "--json", "maybe")
        self.assertUsageError(["pack", "--diameter", "1e-3", "--count", "5", "--jam=x", "--out", self.tmp], "--jam", "x")
        self.assertUsageError(["test", "--spheres", SPHERES, "--bonds", BONDS, "--moments=x"], "--moments", "x")

    def test_data_at_the_limits(self):
        # Subnormal and extreme strengths fit; one ulp of scatter fits, but its Wald bounds are
        # lost in rounding: exit 1 with the library's numerical_error.
        j = run_json("fit", self.write("4.9406564584124654e-324\n1e-323\n2e-323\n"), "--json")
        self.assertGreater(j["m"], 0)
        j = run_json("fit", self.write("1e-300\n1\n1.7976931348623157e308\n"), "--json")
        self.assertLess(j["m"], 0.01)
        self.assertUsageError(["fit", self.write("1\n1.0000000000000002\n1\n")], "not positive definite", status=1)


class PackOptions(CrushTestCase):
    def out(self, name="o"):
        return os.path.join(self.tmp, name)

    def base(self, *extra):
        return ["pack", "--diameter", "0.6e-3", "--radius", "0.05e-3", "--count", "40", "--out", self.out(), *extra]

    def test_diameter(self):
        for bad in ("0", "-1", "nan", "inf"):
            self.assertUsageError(["pack", "--diameter", bad, "--radius", "1e-5", "--out", self.out()], "--diameter")
        self.assertUsageError(["pack", "--diameter", "x", "--radius", "1e-5", "--out", self.out()], "--diameter", "x")
        self.assertUsageError(["pack", "--radius", "1e-5", "--out", self.out()], "--diameter")
        # A grain whose volume overflows (was: NaN solid fraction, radii 0, exit 0).
        self.assertUsageError(["pack", "--diameter", "1e300", "--count", "5", "--out", self.out()], "grain volume inf",
                              "not representable")

    def test_radius_and_count(self):
        self.assertUsageError(["pack", "--diameter", "0.6e-3", "--out", self.out()], "--radius", "--count")
        for bad in ("0", "-1e-5", "nan", "inf"):  # an explicit 0 was read as "not given"
            self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", bad, "--count", "40", "--out", self.out()],
                                  "--radius must be > 0 m")
        count = ["pack", "--diameter", "0.6e-3", "--radius", "0.05e-3", "--out", self.out(), "--count"]
        self.assertUsageError(count + ["0"], "--count must be >= 1, got 0")
        self.assertUsageError(count + ["-5"], "--count", "non-negative integer", "-5")
        self.assertUsageError(count + ["50000001"], "sub-sphere count must be <= 50000000")
        self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "0.3e-3", "--out", self.out()],
                              "does not fit in the grain")
        # A radius alone that implies 1.35e16 sub-spheres (was: std::bad_alloc, exit 1).
        self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "1e-9", "--out", self.out()],
                              "too small for this grain", "more than 50000000")

    def test_shape_axes_mesh(self):
        self.assertUsageError(self.base("--shape", "cube"), "--shape", "cube")
        self.assertUsageError(self.base("--shape", "ellipsoid"), "--axes")
        for bad in ("1,2", "1,2,3,4", "1,-2,3", "1,x,3", "1,nan,3", "1,inf,3"):
            self.assertUsageError(self.base("--shape", "ellipsoid", "--axes", bad), "--axes", bad)
        self.assertUsageError(self.base("--axes", "1,1,1"), "--axes needs --shape ellipsoid")
        self.assertUsageError(self.base("--shape", "mesh"), "--shape mesh needs --mesh")
        self.assertUsageError(self.base("--shape", "ellipsoid", "--axes", "1,1,1", "--mesh", MESH), "--mesh FILE needs --shape mesh")
        self.assertUsageError(self.base("--mesh", "/nonexistent.stl"), "/nonexistent.stl", "cannot open", status=3)
        self.assertUsageError(self.base("--mesh", "grain.ply"), "unknown mesh format 'ply'", status=3)
        j = run_json(*self.base("--mesh", MESH, "--json"))
        self.assertEqual(j["shape"], "mesh")

    def test_polydispersity_and_bonding(self):
        for bad in ("-0.1", "0.95", "nan"):
            self.assertUsageError(self.base("--polydispersity", bad), "--polydispersity must be in [0, 0.9]")
        for bad in ("0", "0.99", "2.5", "nan"):  # 0 was silently read as the default 1.1
            self.assertUsageError(self.base("--interaction-factor", bad), "--interaction-factor must be in [1, 2]")
        for bad in ("-1", "-1e-9", "nan", "inf"):  # a negative gap was silently ignored
            self.assertUsageError(self.base("--bond-gap", bad), "--bond-gap must be a finite gap >= 0 m")
        self.assertUsageError(self.base("--interaction-factor", "1.1", "--bond-gap", "1e-6"), "excludes")
        self.assertEqual(run_json(*self.base("--bond-gap", "0", "--json"))["bond_gap_m"], 0)

    def test_seed_omit_keep_out(self):
        self.assertUsageError(self.base("--seed", "x"), "--seed", "x")
        for bad in ("-0.1", "1", "nan"):
            self.assertUsageError(self.base("--omit", bad), "--omit must be in [0, 1)")
        # Omitting every sub-sphere left an empty grain on disk (exit 0).
        self.assertUsageError(self.base("--omit", "0.999"), "--omit 0.999 removes all 40 sub-spheres")
        self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "1e-5"], "--out")
        # --out "" wrote spheres.csv to the root directory.
        self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "0.05e-3", "--count", "40", "--out", ""],
                              "--out must name a directory")
        rc, _, err = run("pack", "--diameter", "0.6e-3", "--radius", "0.05e-3", "--count", "40", "--out", "/dev/null/x")
        self.assertEqual(rc, 1)
        self.assertIn("/dev/null/x", err)
        j = run_json(*self.base("--omit", "0.5", "--keep-largest", "--jam", "--random-orientation", "--json"))
        self.assertGreater(j["n_spheres"], 0)

    def test_tiny_grains(self):
        # A grain of one or two sub-spheres is a valid packing; crush test refuses the one without
        # bonds (a test needs a bonded grain) and runs the pair.
        one = run_json("pack", "--diameter", "0.6e-3", "--count", "1", "--out", self.out("one"), "--json")
        self.assertEqual((one["n_spheres"], one["n_bonds"]), (1, 0))
        self.assertUsageError(["test", "--spheres", self.out("one") + "/spheres.csv", "--bonds",
                               self.out("one") + "/bonds.csv"], "no bonds", status=3)
        two = run_json("pack", "--diameter", "0.6e-3", "--count", "2", "--out", self.out("two"), "--json")
        self.assertEqual((two["n_spheres"], two["n_bonds"]), (2, 1))
        r = run_json("test", "--spheres", self.out("two") + "/spheres.csv", "--bonds", self.out("two") + "/bonds.csv",
                     *FAST, "--json")
        self.assertEqual(r["n_spheres"], 2)


class TestOptions(CrushTestCase):
    base = ["test", "--spheres", SPHERES, "--bonds", BONDS]

    def bad(self, *extra_and_names, status=2):
        *extra, names = extra_and_names
        return self.assertUsageError(self.base + list(extra), *names, status=status)

    def test_files(self):
        self.assertUsageError(["test", "--bonds", BONDS], "--spheres")
        self.assertUsageError(["test", "--spheres", SPHERES], "--bonds")
        self.assertUsageError(["test", "--spheres", "/nonexistent.csv", "--bonds", BONDS], "/nonexistent.csv", status=3)
        self.assertUsageError(["test", "--spheres", SPHERES, "--bonds", STRENGTHS], "no column 'i'", status=3)

    def test_physics(self):
        for v in ("0", "-1", "nan", "inf"):
            self.bad("--velocity", v, ["platen velocity must be finite and > 0"])
        for v in ("-0.1", "1", "nan"):
            self.bad("--damping", v, ["damping must be in [0, 0.99]"])
        self.bad("--dt-factor", "0", ["time-step factor must be finite and > 0"])
        self.bad("--dt", "-1e-9", ["time step must be finite and >= 0"])
        self.bad("--dt", "1e-6", ["exceeds the stability limit"])
        self.bad("--young", "0", ["Young's modulus must be finite and > 0"])
        self.bad("--poisson", "-0.25", ["stiffness ratio (poisson) must be finite and >= 0"])
        self.bad("--poisson", "1e9", ["exceeds the stability limit"])  # ks = 1e9 kn shrinks the limit
        self.bad("--friction-deg", "91", ["--friction-deg must be in [0, 90]"])
        self.bad("--friction-deg", "nan", ["--friction-deg"])
        self.bad("--density", "-1", ["density must be finite and > 0"])
        for v in ("0", "-1", "nan"):
            self.bad("--platen-young", v, ["platen Young's modulus must be > 0"])
        self.bad("--diameter", "-1", ["diameter must be finite and >= 0"])
        for v in ("-0.1", "1.5"):
            self.bad("--stop-drop", v, ["stop drop fraction must be in [0, 1]"])
        self.bad("--max-strain", "0", ["maximum strain must be finite and > 0"])
        # --platen-young inf: perfectly rigid platens, accepted.
        self.assertGreater(run_json(*self.base, *FAST, "--platen-young", "inf", "--json")["peak_force"], 0)

    def test_runs_that_cannot_end_or_overflow(self):
        # Regressions: these ran for ever (E = 1e100 Pa: dt = 7.7e-54 s; a platen at 1e-30 m/s;
        # a light material) or returned a number from NaN stiffness (E R squared overflows).
        self.bad("--young", "1e100", *FAST, ["loading steps to reach its displacement cap", "or set max_steps"])
        self.bad("--velocity", "1e-30", ["raise the platen velocity"])
        self.bad("--density", "1e-100", *FAST, ["loading steps"])
        self.bad("--density", "1e-200", *FAST, ["linearised stiffness of the scene is not finite"])
        self.bad("--solver", "fire", "--fire-increment", "1e-300", ["the FIRE increment"])
        self.bad("--young", "1e300", *FAST, ["linearised stiffness of the scene is not finite"])
        self.bad("--precision", "float", "--young", "1e38", *FAST, ["linearised stiffness of the scene is not finite"])
        r = run_json(*self.base, "--velocity", "1e-30", "--max-steps", "10", "--json")  # bounded: allowed
        self.assertEqual((r["steps"], r["stop_reason"]), (10, "step_limit"))
        self.bad("--max-steps", "-1", ["--max-steps", "non-negative integer", "-1"])  # was 2^64 - 1: no limit

    def test_solver_choices(self):
        for opt, v in (("--solver", "rk4"), ("--failure", "both"), ("--bond-reference", "none"),
                       ("--precision", "half"), ("--distribution", "normal"), ("--fire-avalanche", "none"),
                       ("--fire-history", "total")):
            self.bad(opt, v, [opt, v])
        self.bad("--solver", "fire", "--fire-increment", "0", ["FIRE increment (strain) must be finite and > 0"])
        self.bad("--solver", "fire", "--fire-tolerance", "-1", ["FIRE force tolerance must be finite and > 0"])
        for v in ("0", "-3", "many"):
            self.bad("--solver", "fire", "--fire-quiet-steps", v, ["--fire-quiet-steps", v])

    def test_strengths(self):
        self.bad("--distribution", "rectified-normal", "--sd", "0", ["rectified normal standard deviation"])
        self.bad("--distribution", "rectified-normal", "--mean", "inf", ["rectified normal mean must be finite"])
        self.bad("--distribution", "truncated-normal", "--mean", "-1e9", "--sd", "1", ["leaves no mass above it"])
        self.bad("--distribution", "weibull", "--sd", "1e-9", ["no Weibull law with shape in [0.05, 500]"])
        self.bad("--distribution", "weibull", "--mean", "0", ["--mean must be finite and > 0"])
        self.bad("--distribution", "uniform", "--mean", "1", "--sd", "1", ["uniform cohesions need mean >= sqrt(3) sd"])
        self.bad("--distribution", "uniform", "--sd", "-1", ["--sd must be finite and >= 0"])
        self.bad("--distribution", "constant", "--mean", "-5", ["--mean must be finite and >= 0, got -5 Pa"])
        self.bad("--distribution", "lognormal", "--mean", "-1", ["lognormal mean must be finite and > 0"])
        self.bad("--seed", "x", ["--seed", "x"])
        # SD/Av = 10 and the constant law (SD/Av = 0) run.
        self.assertGreaterEqual(run_json(*self.base, *FAST, "--sd", "5e6", "--json")["peak_force"], 0)
        a = run_json(*self.base, *FAST, "--distribution", "constant", "--seed", "1", "--json")
        b = run_json(*self.base, *FAST, "--distribution", "constant", "--seed", "2", "--json")
        self.assertEqual(a["peak_force"], b["peak_force"])  # no scatter: the seed does not matter
        self.assertEqual(run_json(*self.base[:4], BONDS_C, *FAST, "--one-draw", "--seed", "1", "--json")["strengths"],
                         "rectified-normal")

    def test_recorders(self):
        self.bad("--vtk-dir", os.path.join(self.tmp, "v"), "--vtk-every", "0", *FAST,
                 ["--vtk-every must be >= 1 step, got 0"])  # was: SIGFPE (integer division by zero)
        self.bad("--vtk-every", "-1", ["--vtk-every", "non-negative integer"])
        self.bad("--curve-every", "-1", ["--curve-every", "non-negative integer"])
        self.bad("--curve", "/nonexistent/dir/c.csv", *FAST, ["/nonexistent/dir/c.csv", "cannot open"], status=3)
        self.bad("--events", "/nonexistent/dir/e.csv", *FAST, ["/nonexistent/dir/e.csv", "cannot open"], status=3)
        curve = os.path.join(self.tmp, "c.csv")
        r = run_json(*self.base, *FAST, "--curve", curve, "--curve-every", "0", "--json")  # 0: about 4000 points
        self.assertGreater(r["steps"], 0)
        self.assertTrue(os.path.getsize(curve) > 0)

    def test_rate_convergence(self):
        self.bad("--converge-rate", "--rate-samples", "0", ["--rate-samples must be >= 1, got 0"])
        self.bad("--converge-rate", "--rate-samples", "-3", ["--rate-samples must be >= 1, got -3"])
        self.bad("--converge-rate", "--rate-start", "-1", ["--rate-start must be > 0 m/s"])  # was: silently --velocity
        self.bad("--converge-rate", "--rate-start", "nan", ["--rate-start must be > 0 m/s"])
        self.bad("--converge-rate", "--rate-tolerance", "0", ["rate-convergence tolerance must be finite and > 0"])
        self.bad("--converge-rate", "--rate-halvings", "0", ["rate-convergence halvings must be in [1, 30], got 0"])
        self.assertUsageError(["test", "--spheres", SPHERES, "--bonds", BONDS_C, "--converge-rate", "--rate-samples", "2"],
                              "--rate-samples > 1 needs sampled strengths")
        self.bad("--solver", "fire", "--converge-rate", ["FIRE is rate-free"])


if __name__ == "__main__":
    unittest.main()
