// Tests of crush/io/mesh_io.hpp: STL ASCII and binary, OBJ, the shipped test meshes, and malformed
// input reported with file:line:column (ASCII) or the byte counts (binary).
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/io/mesh_io.hpp>

#include <catch2/catch.hpp>

#include <numbers>
#include <sstream>

using Catch::Matchers::Contains;

namespace {
const std::string data_dir = CRUSH_TEST_DATA_DIR "/meshes/";
const char* tetra_stl =
    "solid t\n"
    " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n endfacet\n"
    " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
    " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n   vertex 0 1 0\n  endloop\n endfacet\n"
    " facet normal 1 1 1\n  outer loop\n   vertex 1 0 0\n   vertex 0 1 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
    "endsolid t\n";
std::string replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}
}  // namespace

TEST_CASE("mesh io: STL ASCII, binary and OBJ of a tetrahedron agree", "[io][mesh]") {
  const auto a = crush::io::parse_stl<double>(tetra_stl, "t.stl");
  CHECK(a.triangles.size() == 4);
  CHECK(std::abs(a.signed_volume()) == Approx(1.0 / 6.0));
  std::ostringstream bin, obj, asc;
  crush::io::write_stl_binary(bin, a);
  crush::io::write_obj(obj, a);
  crush::io::write_stl_ascii(asc, a);
  const auto b = crush::io::parse_stl<double>(bin.str(), "t.stl");
  const auto c = crush::io::parse_obj<double>(obj.str(), "t.obj");
  const auto d = crush::io::parse_stl<double>(asc.str(), "t.stl");
  CHECK(b.vertices == a.vertices);
  CHECK(c.vertices == a.vertices);
  CHECK(d.vertices == a.vertices);
  CHECK(c.triangles == a.triangles);
  const auto q = crush::io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0\nvn 0 0 1\nf 1/1/1 2//1 3 4  # a quad\nf -1 -2 -3\n", "q.obj");
  CHECK(q.triangles.size() == 3);  // the quad as a fan of 2, then one with relative indices
  CHECK(q.triangles[2] == std::array<std::uint32_t, 3>{3, 2, 1});
}

TEST_CASE("mesh io: the shipped icospheres and grain", "[io][mesh]") {
  const auto a = crush::io::read_mesh<double>(data_dir + "icosphere3_ascii.stl");
  const auto b = crush::io::read_mesh<double>(data_dir + "icosphere3_binary.stl");
  const auto o = crush::io::read_mesh<double>(data_dir + "icosphere2.obj");
  CHECK(a.triangles.size() == 1280);
  CHECK(b.triangles.size() == 1280);
  CHECK(o.triangles.size() == 320);
  const crush::mesh_shape<double> sa(a), sb(b), so(o);
  CHECK(sa.is_closed_manifold());
  CHECK(sb.is_closed_manifold());  // float coordinates still weld into a closed surface
  CHECK(so.is_closed_manifold());
  CHECK(sa.volume() == Approx(4.0 / 3.0 * std::numbers::pi).epsilon(0.02));
  CHECK(sb.volume() == Approx(sa.volume()).epsilon(1e-6));
  const auto g = crush::io::read_mesh<double>(data_dir + "dogs_bay_like_grain.stl");
  CHECK(crush::mesh_shape<double>(g).is_closed_manifold());
  CHECK_THROWS_WITH(crush::io::read_mesh<double>("grain.ply"), Contains("unknown mesh format 'ply'"));
  CHECK_THROWS_AS(crush::io::read_mesh<double>(data_dir + "missing.stl"), crush::input_error);
}

TEST_CASE("mesh io: malformed STL and OBJ", "[io][mesh]") {
  const std::string s = tetra_stl;
  CHECK_THROWS_WITH(crush::io::parse_stl<double>(replace(s, "vertex 0 1 0\n   vertex 1 0 0", "vertex 0 1 0\n   vertex 1 x 0"), "t.stl"),
                    "t.stl:6:13: expected a number, got 'x'");
  CHECK_THROWS_WITH(crush::io::parse_stl<double>(replace(s, "outer loop", "outer lop"), "t.stl"), "t.stl:3:9: expected 'loop', got 'lop'");
  CHECK_THROWS_WITH(crush::io::parse_stl<double>(replace(s, "   vertex 1 0 0\n  endloop", "   vertex 1 0\n  endloop"), "t.stl"),
                    Contains("t.stl:6: 'vertex' needs 3 numbers, got 2"));
  CHECK_THROWS_WITH(crush::io::parse_stl<double>(replace(s, "endsolid t\n", ""), "t.stl"), Contains("'endsolid' missing"));
  CHECK_THROWS_WITH(crush::io::parse_stl<double>(replace(s, "  endloop\n endfacet\n facet normal 0 -1 0", "   vertex 2 2 2\n  endloop\n endfacet\n facet normal 0 -1 0"), "t.stl"),
                    Contains("t.stl:7:4: a facet has more than 3 vertices"));
  // Binary: the header's triangle count must match the size.
  std::ostringstream bin;
  crush::io::write_stl_binary(bin, crush::io::parse_stl<double>(s, "t.stl"));
  std::string b = bin.str();
  b.pop_back();
  CHECK_THROWS_WITH(crush::io::parse_stl<double>(b, "b.stl"), Contains("b.stl: binary STL: the header announces 4 triangles (284 bytes) but the file has 283 bytes"));
  CHECK_THROWS_WITH(crush::io::parse_stl<double>(std::string(40, 'x'), "b.stl"), Contains("shorter than the 84-byte header"));

  CHECK_THROWS_WITH(crush::io::parse_obj<double>("v 0 0 0\nv 1 0 zz\n", "m.obj"), "m.obj:2:7: expected a number, got 'zz'");
  CHECK_THROWS_WITH(crush::io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "m.obj"),
                    "m.obj:4:7: vertex index 4 out of range (3 vertices defined so far)");
  CHECK_THROWS_WITH(crush::io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "m.obj"), Contains("m.obj:4: a face needs at least 3 vertices, got 2"));
  CHECK_THROWS_WITH(crush::io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a/1\n", "m.obj"), "m.obj:4:7: expected a vertex index, got 'a/1'");
  CHECK_THROWS_WITH(crush::io::parse_obj<double>("v 0 0\n", "m.obj"), Contains("m.obj:1: 'v' needs 3 coordinates"));
  CHECK_THROWS_WITH(crush::io::parse_obj<double>("v 0 0 0\n", "m.obj"), Contains("no faces"));
  CHECK_THROWS_WITH(crush::io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "m.obj"), Contains("m.obj:4:3: vertex index 0 out of range"));
}

TEST_CASE("STL writers: a float mesh near the top of float's range gets finite normals", "[io][mesh]") {
  // Found by fuzz_stl: vertices at 1e30 made the cross product 1e61 = inf in float, the normal
  // NaN, and parse_stl refused the file write_stl_ascii had just printed.
  crush::triangle_mesh<float> m;
  m.vertices = {{5.8e-10f, 1.2e-19f, 4.9e28f}, {4.5e30f, 7.4e28f, 1.4e-19f}, {1.4e-19f, 7.7e31f, 5.8e-10f},
                {0, 0, 0}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}, {3, 3, 3}};  // the last one degenerate: normal 0
  std::ostringstream os;
  crush::io::write_stl_ascii(os, m);
  CHECK(os.str().find("nan") == std::string::npos);
  CHECK(os.str().find("inf") == std::string::npos);
  const auto back = crush::io::parse_stl<float>(os.str(), "written.stl");
  CHECK(back.triangles.size() == 3);
  CHECK(os.str().find("facet normal 0 0 0") != std::string::npos);
  std::ostringstream bin;
  crush::io::write_stl_binary(bin, m);
  CHECK(crush::io::parse_stl<float>(bin.str(), "written.stl").triangles.size() == 3);
}

TEST_CASE("mesh_shape: a float mesh whose volume overflows float", "[io][mesh]") {
  // Found by fuzz_stl: the volume of a float mesh with vertices near 1e14 m (or of an open mesh,
  // whose "volume" depends on the origin) overflowed to inf and was accepted. The volume is now
  // summed in long double: with_volume_diameter rescales such a mesh correctly, and a volume T
  // cannot hold is refused by name.
  crush::triangle_mesh<float> m;
  const float L = 1e14f;  // the tetrahedron's volume L^3 / 6 = 1.7e41 > FLT_MAX
  m.vertices = {{0, 0, 0}, {L, 0, 0}, {0, L, 0}, {0, 0, L}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  CHECK(std::isinf(m.signed_volume()));
  CHECK(m.signed_volume_wide() == Approx(1e42L / 6).epsilon(1e-6));
  CHECK_THROWS_WITH(crush::mesh_shape<float>(m), Contains("overflows the scalar type"));
  const auto shape = crush::mesh_shape<float>::with_volume_diameter(m, 1e-3f);
  CHECK(shape.volume() == Approx(std::numbers::pi / 6 * 1e-9).epsilon(1e-5));
}
