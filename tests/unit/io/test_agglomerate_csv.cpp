// Tests of crush/io/agglomerate_csv.hpp: round trips of sub-spheres and bonds, and malformed files
// reported with file:line:column.
#include <crush/io/agglomerate_csv.hpp>

#include <catch2/catch.hpp>

#include <sstream>

using Catch::Matchers::Contains;

namespace {
crush::io::csv_table table(const std::string& text, const char* name = "b.csv") {
  std::istringstream in(text);
  return crush::io::read_csv(in, name);
}
crush::agglomerate<double> four_spheres() {
  crush::agglomerate<double> a;
  a.centres = {{0, 0, 0}, {1.0 / 3.0, 0, 0}, {0, 0.7, 1e-300}, {0.1, 0.2, 0.3}};
  a.radii = {0.2, 0.15, 0.1 + 1e-17, 3e-5};
  return a;
}
}  // namespace

TEST_CASE("csv io: sub-spheres and bonds round-trip exactly", "[io][csv]") {
  auto a = four_spheres();
  a.bonds = {{0, 1}, {0, 3}, {2, 3}};
  a.bond_length = {1.0 / 3.0, 0.37416573867739417, 0.6};
  std::ostringstream s;
  crush::io::write_spheres_csv(s, a);
  const auto b = crush::io::read_spheres_csv<double>(table(s.str(), "s.csv"));
  CHECK(b.centres == a.centres);
  CHECK(b.radii == a.radii);

  crush::bond_strengths<double> st{{1e-3, 0.0, 2.5e-4}, {7e-4, 1e-3, 0.0}};
  std::ostringstream bs;
  crush::io::write_bonds_csv(bs, a, &st);
  auto c = b;
  const auto tab = crush::io::read_bonds_csv(table(bs.str()), c);
  CHECK(c.bonds == a.bonds);
  CHECK(c.bond_length == a.bond_length);
  CHECK(tab.kind == crush::io::bond_values::force);
  CHECK(tab.normal == st.normal);
  CHECK(tab.shear == st.shear);
  c.validate();
}

TEST_CASE("csv io: headerless and reordered columns, cohesions, either bond order", "[io][csv]") {
  const auto s = crush::io::read_spheres_csv<float>(table("1,2,3,0.5\n4,5,6,0.25\n"));
  CHECK(s.size() == 2);
  CHECK(s.radii[1] == 0.25f);
  const auto r = crush::io::read_spheres_csv<double>(table("r,id,z,y,x\n0.5,7,3,2,1\n"));
  CHECK(r.centres[0] == crush::vec3<double>(1, 2, 3));
  auto a = four_spheres();
  const auto t = crush::io::read_bonds_csv(table("j,i,normal_cohesion_Pa,shear_cohesion_Pa\n3,2,5e5,0\n1,0,0,7e5\n"), a);
  CHECK(t.kind == crush::io::bond_values::cohesion);
  CHECK(a.bonds == std::vector<crush::bond_pair>{{0, 1}, {2, 3}});  // sorted, i < j
  CHECK(t.normal == std::vector<double>{0, 5e5});                    // values follow their bond
  CHECK(a.bond_length[0] == Approx(1.0 / 3.0));                      // computed from the centres
  const auto u = crush::io::read_bonds_csv(table("0,1\n1,2\n"), a);
  CHECK(u.kind == crush::io::bond_values::none);
  CHECK(a.bonds.size() == 2);
}

TEST_CASE("csv io: malformed files name file, line and column", "[io][csv]") {
  CHECK_THROWS_WITH(crush::io::read_spheres_csv<double>(table("x,y,z,r\n1,2,3,0.5\n1,2,abc,0.5\n", "s.csv")),
                    "s.csv:3:5: expected a number, got 'abc'");
  CHECK_THROWS_WITH(crush::io::read_spheres_csv<double>(table("x,y,r\n1,2,3\n", "s.csv")),
                    Contains("s.csv:1: no column 'z' (columns: x, y, r)"));
  CHECK_THROWS_WITH(crush::io::read_spheres_csv<double>(table("x,y,z,r\n1,2,3,0.5\n1,2,3\n", "s.csv")),
                    "s.csv:3: expected 4 fields (as in the first row), got 3");
  CHECK_THROWS_WITH(crush::io::read_spheres_csv<double>(table("x,y,z,r\n1,2,3,-0.5\n", "s.csv")),
                    "s.csv:2:7: radius must be finite and > 0, got -0.5");
  CHECK_THROWS_WITH(crush::io::read_spheres_csv<double>(table("1,2,3\n", "s.csv")), Contains("s.csv:1: expected 4 columns"));
  CHECK_THROWS_WITH(crush::io::read_spheres_csv<double>(table("x,y,z,r\n1,nan,3,0.5\n", "s.csv")), Contains("s.csv:2:3: coordinate must be finite"));

  auto a = four_spheres();
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j\n0,1\n2,4\n"), a),
                    "b.csv:3:3: sub-sphere index 4 out of range (4 sub-spheres, indices 0 to 3)");
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j\n0,1.5\n"), a),
                    Contains("b.csv:2:3: expected a sub-sphere index (a non-negative integer), got '1.5'"));
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j\n-1,2\n"), a), Contains("b.csv:2:1: expected a sub-sphere index"));
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j\n2,2\n"), a), "b.csv:2:3: a bond joins two different sub-spheres, got 2 twice");
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j\n0,1\n2,3\n1,0\n"), a), "b.csv:4: bond (0, 1) appears twice (lines 2 and 4)");
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j,normal_strength_N,shear_strength_N\n0,1,-1,2\n"), a),
                    "b.csv:2:5: normal strength must be finite and >= 0, got -1");
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j,normal_strength_N\n0,1,1\n"), a), Contains("no column 'shear_strength_N'"));
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,j,normal_strength_N,shear_strength_N,normal_cohesion_Pa,shear_cohesion_Pa\n0,1,1,1,1,1\n"), a),
                    Contains("not both"));
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("0,1,2\n"), a), Contains("b.csv:1: expected 2 columns i,j or 4 columns"));
  CHECK_THROWS_WITH(crush::io::read_bonds_csv(table("i,k\n0,1\n"), a), Contains("no column 'j'"));
  CHECK_THROWS_AS(crush::io::read_spheres_csv<double>("/nonexistent/spheres.csv"), crush::input_error);
}
