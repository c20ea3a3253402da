// The input-validation table of docs/reliability.md, readers (crush/io): what each accepts and the
// error it gives otherwise. Every refusal is a crush::input_error whose message starts with
// "source:line[:column]: " (0 when unknown is omitted) and names what was wrong.
#include <crush/agglomerate/agglomerate.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/io/csv.hpp>
#include <crush/io/mesh_io.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

using namespace crush;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

io::csv_table csv(const std::string& text, io::csv_header h = io::csv_header::detect) {
  std::istringstream in(text);
  return io::read_csv(in, "t.csv", h);
}

template <class T = double>
agglomerate<T> spheres(const std::string& text) {
  return io::read_spheres_csv<T>(csv(text));
}

agglomerate<double> three() { return spheres("x,y,z,r\n0,0,0,1e-5\n2e-5,0,0,1e-5\n0,2e-5,0,1e-5\n"); }

io::bond_table<double> bonds(const std::string& text, agglomerate<double>& a) {
  return io::read_bonds_csv<double>(csv(text), a);
}

std::string binary_stl(std::uint32_t announced, std::size_t triangles, float bad = 0.f) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&announced), 4);  // little-endian hosts (x86-64)
  for (std::size_t t = 0; t < triangles; ++t) {
    float v[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, bad};
    s.append(reinterpret_cast<const char*>(v), sizeof v);
    s.append(2, '\0');
  }
  return s;
}

const std::string tetra_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

}  // namespace

TEST_CASE("input: read_csv", "[reliability][inputs][io]") {
  // Accepts: comma-separated fields, optional double quotes ("" inside), '#' comment and blank
  // lines, CRLF, a UTF-8 BOM; every row as wide as the first.
  const auto t = csv("\xEF\xBB\xBFname,\"a, \"\"quoted\"\" b\"\r\n# comment\n\n1,2\n");
  CHECK(t.header == std::vector<std::string>{"name", "a, \"quoted\" b"});
  REQUIRE(t.rows.size() == 1);
  CHECK_THROWS_WITH(csv("a,b\n1,2\n3\n"), StartsWith("t.csv:3: ") && Contains("expected 2 fields (as in the first row), got 1"));
  CHECK_THROWS_WITH(csv("a,\"b\n"), StartsWith("t.csv:1:3: ") && Contains("unterminated quoted field"));
  CHECK_THROWS_WITH(csv("\"a\"x,b\n"), StartsWith("t.csv:1:4: ") && Contains("unexpected character after a quoted field"));
  CHECK_THROWS_AS(io::read_csv_file("/nonexistent/t.csv"), input_error);
  CHECK_THROWS_WITH(io::read_csv_file("/nonexistent/t.csv"), Contains("/nonexistent/t.csv") && Contains("cannot open"));
  // Columns by name; a missing one lists those there are.
  CHECK_THROWS_WITH(t.column_index("x"), StartsWith("t.csv:1: ") && Contains("no column 'x' (columns: name, a, \"quoted\" b)"));
}

TEST_CASE("input: csv_table::number", "[reliability][inputs][io]") {
  // Accepts: decimal, exponent, hex floats, leading '+', surrounding blanks, "nan" and "inf"
  // (returned as written: the callers decide whether a non-finite value is allowed).
  const auto t = csv(" 1.5 ,+2e3,0x1p-2,nan,inf,abc,,1e5000,1e999,1e-999,1e39,1e-50\n", io::csv_header::absent);
  const auto& r = t.rows.front();
  CHECK(t.number<double>(r, 0) == 1.5);
  CHECK(t.number<double>(r, 1) == 2000.0);
  CHECK(t.number<double>(r, 2) == 0.25);
  CHECK(std::isnan(t.number<double>(r, 3)));
  CHECK(std::isinf(t.number<double>(r, 4)));
  CHECK_THROWS_WITH(t.number<double>(r, 5), StartsWith("t.csv:1:") && Contains("expected a number, got 'abc'"));
  CHECK_THROWS_WITH(t.number<double>(r, 6), Contains("expected a number, got an empty field"));
  // Parsed in long double (range 1e+-4932 on x86-64): beyond it "out of range", beyond T "overflows".
  CHECK_THROWS_WITH(t.number<double>(r, 7), Contains("number out of range: '1e5000'"));
  CHECK_THROWS_WITH(t.number<double>(r, 8), Contains("number '1e999' overflows the scalar type"));
  CHECK_THROWS_WITH(t.number<double>(r, 9), Contains("number '1e-999' underflows the scalar type to 0"));
  CHECK_THROWS_WITH(t.number<float>(r, 10), Contains("number '1e39' overflows the scalar type"));
  CHECK_THROWS_WITH(t.number<float>(r, 11), Contains("number '1e-50' underflows the scalar type to 0"));
  CHECK_THROWS_WITH(t.number<double>(r, 12), StartsWith("t.csv:1: ") && Contains("expected at least 13 fields, got 12"));
}

TEST_CASE("input: read_spheres_csv", "[reliability][inputs][io]") {
  // Accepts: a header naming x, y, z, r in any order (other columns ignored), or exactly four
  // columns without a header; centres finite, radii finite and > 0, at least one row.
  const auto a = spheres("id,r,z,y,x\n7,1e-5,3,2,1\n");
  CHECK(a.radii == std::vector<double>{1e-5});
  CHECK(a.centres[0] == vec3<double>(1, 2, 3));
  CHECK(spheres("0,0,0,1\n1,0,0,2\n").size() == 2);
  CHECK_THROWS_WITH(spheres("x,y,r\n0,0,1\n"), StartsWith("t.csv:1: ") && Contains("no column 'z'"));
  CHECK_THROWS_WITH(spheres("0,0,1\n"), StartsWith("t.csv:1: ") && Contains("expected 4 columns x,y,z,r"));
  CHECK_THROWS_WITH(spheres("x,y,z,r\n0,0,0,-3e-05\n"), StartsWith("t.csv:2:7: ") && Contains("radius must be finite and > 0, got -3e-05"));
  CHECK_THROWS_WITH(spheres("x,y,z,r\n0,0,0,0\n"), Contains("radius must be finite and > 0, got 0"));
  CHECK_THROWS_WITH(spheres("x,y,z,r\n0,0,0,nan\n"), Contains("radius must be finite and > 0, got nan"));
  CHECK_THROWS_WITH(spheres("x,y,z,r\n0,inf,0,1\n"), StartsWith("t.csv:2:3: ") && Contains("coordinate must be finite"));
  CHECK_THROWS_WITH(spheres("x,y,z,r\n"), Contains("no sub-spheres in the file"));
  CHECK_THROWS_WITH(spheres<float>("x,y,z,r\n0,0,0,1e-60\n"), Contains("underflows the scalar type to 0"));
}

TEST_CASE("input: read_bonds_csv", "[reliability][inputs][io]") {
  // Accepts: i, j (0-based indices of two different existing sub-spheres, digits only), optional
  // length_m (finite, > 0; else the centre distance), optional strengths (N) or cohesions (Pa),
  // finite and >= 0; each pair once in either order; stored sorted with i < j.
  auto a = three();
  const auto t = bonds("i,j,normal_strength_N,shear_strength_N\n2,0,1,2\n0,1,3,4\n", a);
  REQUIRE(a.bonds.size() == 2);
  CHECK(a.bonds[0] == bond_pair{0, 1});
  CHECK(t.normal == std::vector<double>{3, 1});  // permuted with the bonds
  CHECK(a.bond_length[1] == Approx(2e-5));
  CHECK(bonds("i,j,normal_cohesion_Pa,shear_cohesion_Pa\n0,1,5e5,5e5\n", a).kind == io::bond_values::cohesion);
  CHECK(bonds("0,1\n1,2\n", a).kind == io::bond_values::none);
  CHECK_THROWS_WITH(bonds("i,j\n0,1\n0,4\n", a), StartsWith("t.csv:3:3: ") && Contains("sub-sphere index 4 out of range (3 sub-spheres, indices 0 to 2)"));
  CHECK_THROWS_WITH(bonds("i,j\n0,-1\n", a), Contains("expected a sub-sphere index (a non-negative integer), got '-1'"));
  CHECK_THROWS_WITH(bonds("i,j\n0,1.5\n", a), Contains("got '1.5'"));
  CHECK_THROWS_WITH(bonds("i,j\n0,99999999999999999999\n", a), Contains("expected a sub-sphere index"));
  CHECK_THROWS_WITH(bonds("i,j\n1,1\n", a), Contains("a bond joins two different sub-spheres, got 1 twice"));
  CHECK_THROWS_WITH(bonds("i,j\n0,1\n2,0\n1,0\n", a), StartsWith("t.csv:4: ") && Contains("bond (0, 1) appears twice (lines 2 and 4)"));
  CHECK_THROWS_WITH(bonds("i,j,length_m\n0,1,0\n", a), Contains("bond length must be finite and > 0, got 0"));
  CHECK_THROWS_WITH(bonds("i,j,normal_strength_N,shear_strength_N\n0,1,-1,1\n", a), Contains("normal strength must be finite and >= 0, got -1"));
  CHECK_THROWS_WITH(bonds("i,j,normal_strength_N,shear_strength_N\n0,1,1,inf\n", a), Contains("shear strength must be finite and >= 0, got inf"));
  CHECK_THROWS_WITH(bonds("i,j,normal_strength_N,shear_cohesion_Pa\n0,1,1,1\n", a), Contains("not both"));
  CHECK_THROWS_WITH(bonds("i,j,normal_strength_N\n0,1,1\n", a), Contains("no column 'shear_strength_N'"));
  CHECK_THROWS_WITH(bonds("0,1,2\n", a), Contains("expected 2 columns i,j or 4 columns"));
  auto twins = spheres("0,0,0,1\n0,0,0,1\n");
  CHECK_THROWS_WITH(io::read_bonds_csv<double>(csv("0,1\n"), twins), Contains("sub-spheres 0 and 1 coincide: no bond length"));
  // Found by fuzz_agglomerate_csv: in float, a centre distance of 6.7e31 m is representable but
  // its square is not; the length is now computed scaled before squaring, and an unrepresentable
  // distance (centres at -3e38 and +3e38) is refused by name instead of stored as inf.
  auto far = spheres<float>("0,0,6.7e31,1\n3,0,0,1\n");
  io::read_bonds_csv<float>(csv("1,0\n"), far);
  REQUIRE(far.bond_length.size() == 1);
  CHECK(far.bond_length[0] == Approx(6.7e31).epsilon(1e-6));
  CHECK_NOTHROW(far.validate());
  auto apart = spheres<float>("0,0,-3e38,1\n0,0,3e38,1\n");
  CHECK_THROWS_WITH(io::read_bonds_csv<float>(csv("0,1\n"), apart),
                    Contains("the distance between sub-spheres 0 and 1 overflows the scalar type"));
}

TEST_CASE("input: parse_stl and read_stl", "[reliability][inputs][io]") {
  // Accepts: ASCII STL (solid / facet normal / outer loop / 3 vertices / endloop / endfacet /
  // endsolid, keywords in any case) or binary STL of exactly 84 + 50 n bytes, finite coordinates.
  const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  CHECK(io::parse_stl<double>("SOLID x\n" + facet + "ENDSOLID x\n", "a.stl").triangles.size() == 1);
  CHECK_THROWS_WITH(io::parse_stl<double>("solid x\n" + facet, "a.stl"), Contains("unexpected end of file: 'endsolid' missing"));
  CHECK_THROWS_WITH(io::parse_stl<double>("solid x\nendsolid\n", "a.stl"), Contains("the STL file has no facets"));
  CHECK_THROWS_WITH(io::parse_stl<double>("solid x\nfacet normal 0 0 1\nouter lop\n", "a.stl"),
                    StartsWith("a.stl:3:7: ") && Contains("expected 'loop', got 'lop'"));
  CHECK_THROWS_WITH(io::parse_stl<double>("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n", "a.stl"),
                    StartsWith("a.stl:4:") && Contains("not finite"));
  CHECK_THROWS_WITH(io::parse_stl<double>("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n", "a.stl"),
                    Contains("'vertex' needs 3 numbers, got 2"));
  CHECK_THROWS_WITH(io::parse_stl<double>("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\n", "a.stl"),
                    Contains("a facet needs 3 vertices, got 1"));
  CHECK(io::parse_stl<double>(binary_stl(2, 2), "b.stl").triangles.size() == 2);
  CHECK_THROWS_WITH(io::parse_stl<double>(binary_stl(4, 3), "b.stl"),
                    Contains("binary STL: the header announces 4 triangles (284 bytes) but the file has 234 bytes"));
  CHECK_THROWS_WITH(io::parse_stl<double>(binary_stl(0, 0), "b.stl"), Contains("binary STL: no triangles"));
  CHECK_THROWS_WITH(io::parse_stl<double>(binary_stl(1, 1, std::numeric_limits<float>::infinity()), "b.stl"),
                    Contains("triangle 0 (byte 84) has a non-finite coordinate"));
  CHECK_THROWS_WITH(io::parse_stl<double>("junk", "b.stl"), Contains("shorter than the 84-byte header"));
  CHECK_THROWS_WITH(io::read_stl<double>("/nonexistent.stl"), Contains("/nonexistent.stl") && Contains("cannot open"));
}

TEST_CASE("input: parse_obj, read_obj and read_mesh", "[reliability][inputs][io]") {
  // Accepts: 'v x y z [w]' and 'f a b c ...' (1-based or negative indices, a/t/n forms, polygons
  // as fans); other statements and '#' comments are ignored.
  CHECK(io::parse_obj<double>(tetra_obj, "g.obj").triangles.size() == 4);
  CHECK(io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4/1/1 -3/2/1 -2/3/1 -1/4/1\n", "q.obj").triangles.size() == 2);
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "g.obj"),
                    StartsWith("g.obj:4:7: ") && Contains("vertex index 4 out of range (3 vertices defined so far)"));
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0 0\nf 0 1 1\n", "g.obj"), Contains("vertex index 0 out of range"));
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0 0\nf -2 1 1\n", "g.obj"), Contains("vertex index -2 out of range"));
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0\n", "g.obj"), Contains("'v' needs 3 coordinates"));
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0 x\n", "g.obj"), StartsWith("g.obj:1:7: ") && Contains("expected a number, got 'x'"));
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0 0\nf 1 1\n", "g.obj"), Contains("a face needs at least 3 vertices, got 2"));
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0 0\nf a 1 1\n", "g.obj"), Contains("expected a vertex index, got 'a'"));
  CHECK_THROWS_WITH(io::parse_obj<double>("v 0 0 0\n", "g.obj"), Contains("the OBJ file has no faces"));
  CHECK_THROWS_WITH(io::parse_obj<float>("v 0 0 1e39\n", "g.obj"), Contains("overflows the scalar type"));
  CHECK_THROWS_WITH(io::read_mesh<double>("grain.ply"), Contains("unknown mesh format 'ply' (expected .stl or .obj)"));
}
