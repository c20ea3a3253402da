"""crush pack: the paper's particle, files written, shapes, options, and errors (exit 2, one line)."""
import csv
import json
import os
import unittest
import xml.etree.ElementTree as ET

from crushcli import CrushTestCase, DATA_DIR, SANITIZED, run, run_json


class Pack(CrushTestCase):
    def out(self, name="p"):
        return os.path.join(self.tmp, name)

    def test_paper_particle(self):
        d = self.out()
        j = run_json("pack", "--diameter", "0.6e-3", "--radius", "0.03e-3", "--count", "500", "--out", d, "--json")
        self.assertEqual(j["n_spheres"], 500)
        self.assertAlmostEqual(j["solid_fraction"], 0.5, places=4)
        self.assertLess(j["max_overlap"], 1e-6 * 0.03e-3)
        self.assertGreaterEqual(j["min_clearance_m"], 0)
        self.assertEqual(j["interaction_factor"], 1.1)
        self.assertTrue(j["connected"])
        self.assertGreater(j["coordination"], 5.0)
        self.assertLess(j["coordination"], 7.0)
        self.assertEqual(j["n_bonds"] * 2 / 500, j["coordination"])
        with open(os.path.join(d, "spheres.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 500)
        self.assertEqual(set(rows[0]), {"x", "y", "z", "r"})
        with open(os.path.join(d, "bonds.csv")) as f:
            bonds = list(csv.DictReader(f))
        self.assertEqual(len(bonds), j["n_bonds"])
        self.assertTrue(all(int(b["i"]) < int(b["j"]) < 500 for b in bonds))
        piece = ET.parse(os.path.join(d, "agglomerate.vtp")).getroot().find("PolyData/Piece")
        self.assertEqual(int(piece.get("NumberOfPoints")), 500)
        self.assertEqual(int(piece.get("NumberOfLines")), j["n_bonds"])

    def test_deterministic_and_seeded(self):
        a = run_json("pack", "--diameter", "0.6e-3", "--radius", "0.04e-3", "--count", "150", "--seed", "5", "--out", self.out("a"), "--json")
        b = run_json("pack", "--diameter", "0.6e-3", "--radius", "0.04e-3", "--count", "150", "--seed", "5", "--out", self.out("b"), "--json")
        self.assertEqual(a["n_bonds"], b["n_bonds"])
        with open(os.path.join(self.out("a"), "spheres.csv")) as f, open(os.path.join(self.out("b"), "spheres.csv")) as g:
            self.assertEqual(f.read(), g.read())

    def test_shapes(self):
        e = run_json("pack", "--diameter", "0.6e-3", "--radius", "0.04e-3", "--count", "150", "--shape", "ellipsoid",
                     "--axes", "1,0.8,0.6", "--out", self.out("e"), "--json")
        self.assertEqual(e["shape"], "ellipsoid")
        self.assertEqual(e["n_spheres"], 150)
        for mesh in ("icosphere3_binary.stl", "icosphere2.obj", "dogs_bay_like_grain.stl"):
            m = run_json("pack", "--diameter", "0.6e-3", "--radius", "0.04e-3", "--count", "150",
                         "--mesh", os.path.join(DATA_DIR, "meshes", mesh), "--out", self.out(mesh), "--json")
            self.assertEqual(m["shape"], "mesh")
            self.assertEqual(m["n_spheres"], 150)
            self.assertAlmostEqual(m["diameter_m"], 0.6e-3)

    def test_count_alone_and_options(self):
        j = run_json("pack", "--diameter", "0.6e-3", "--count", "100", "--bond-gap", "2e-6", "--polydispersity", "0.1",
                     "--random-orientation", "--out", self.out(), "--json")
        self.assertEqual(j["n_spheres"], 100)
        self.assertGreater(j["solid_fraction"], 0.45)
        self.assertEqual(j["bond_gap_m"], 2e-6)
        k = run_json("pack", "--diameter", "0.6e-3", "--radius", "0.03e-3", "--count", "500", "--omit", "0.1",
                     "--keep-largest", "--out", self.out("k"), "--json")
        self.assertEqual(k["omitted_spheres"], 50)
        self.assertTrue(k["connected"])
        self.assertEqual(k["n_spheres"], 450 - k["dropped_spheres"])

    def test_impossible_requests_say_what_can_be_reached(self):
        line = self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "0.4e-3", "--out", self.out()],
                                     "does not fit", "0.0003 m")
        line = self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "0.05e-3", "--count", "150", "--out", self.out()],
                                     "do not fit", "reached", "or about")

    def test_bad_values(self):
        base = ["pack", "--diameter", "0.6e-3", "--radius", "0.03e-3", "--count", "500", "--out", self.out()]
        self.assertUsageError(["pack", "--diameter", "abc", "--radius", "1e-5", "--out", self.out()], "abc")
        self.assertUsageError(["pack", "--diameter", "-1", "--radius", "1e-5", "--out", self.out()], "-1")
        self.assertUsageError(base + ["--interaction-factor", "0.5"], "interaction-factor", "0.5")
        self.assertUsageError(base + ["--polydispersity", "2"], "polydispersity", "2")
        self.assertUsageError(base + ["--shape", "cube"], "cube")
        self.assertUsageError(base + ["--shape", "ellipsoid", "--axes", "1,x,2"], "1,x,2")
        self.assertUsageError(base + ["--shape", "ellipsoid"], "--axes")
        self.assertUsageError(base + ["--shape", "mesh"], "--mesh")
        self.assertUsageError(base + ["--interaction-factor", "1.1", "--bond-gap", "1e-6"], "excludes")
        self.assertUsageError(["pack", "--diameter", "0.6e-3", "--out", self.out()], "--radius", "--count")
        self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "1e-5"], "--out")

    def test_bad_mesh_is_bad_data(self):
        bad = os.path.join(self.tmp, "bad.obj")
        with open(bad, "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
        line = self.assertUsageError(["pack", "--diameter", "0.6e-3", "--radius", "0.03e-3", "--mesh", bad, "--out", self.out()],
                                     "bad.obj:4:7", "out of range", status=3)

    @unittest.skipIf(SANITIZED, "the 3000-sphere particle is slow under sanitizers")
    def test_paper_3000(self):
        j = run_json("pack", "--diameter", "0.6e-3", "--radius", "0.017e-3", "--count", "3000", "--out", self.out(), "--json")
        self.assertEqual(j["n_spheres"], 3000)
        self.assertAlmostEqual(j["solid_fraction"], 3000 * (0.017 / 0.3) ** 3, places=6)


if __name__ == "__main__":
    unittest.main()
