// Tests of crush/io/vtk.hpp: the .vtp file has the counts, arrays and cell order ParaView expects.
#include <crush/io/vtk.hpp>

#include <catch2/catch.hpp>

#include <sstream>

using Catch::Matchers::Contains;

TEST_CASE("vtp: spheres as vertices with radius and fragment id, bonds as lines with state", "[io][vtk]") {
  crush::agglomerate<double> a;
  a.centres = {{0, 0, 0}, {2, 0, 0}, {4, 0, 0}};
  a.radii = {1, 1, 0.5};
  a.bonds = {{0, 1}, {1, 2}};
  a.bond_length = {2, 2};
  std::ostringstream s;
  crush::io::vtp_state st;
  st.bond_intact = {1, 0};
  crush::io::write_vtp(s, a, st);
  const std::string v = s.str();
  CHECK_THAT(v, Contains("NumberOfPoints=\"3\" NumberOfVerts=\"3\" NumberOfLines=\"2\""));
  CHECK_THAT(v, Contains("Name=\"radius\""));
  // Fragments from the intact bonds: {0, 1} and {2}.
  CHECK_THAT(v, Contains("Name=\"fragment_id\" format=\"ascii\">\n0\n0\n1\n"));
  // Cell data: 3 vertex cells then 2 lines; the broken bond is 0.
  CHECK_THAT(v, Contains("Name=\"intact\" format=\"ascii\">\n1\n1\n1\n1\n0\n"));
  CHECK_THAT(v, Contains("Name=\"connectivity\" format=\"ascii\">\n0 1\n1 2\n"));
  CHECK_THAT(v, Contains("Name=\"offsets\" format=\"ascii\">\n2\n4\n"));
  st.bond_intact = {1};
  CHECK_THROWS_WITH(crush::io::write_vtp(s, a, st), Contains("1 bond states for 2 bonds"));
  CHECK_THROWS_AS(crush::io::write_vtp("/nonexistent/dir/a.vtp", a), crush::error);
}
