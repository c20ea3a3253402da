// tests/data/meshes/make_meshes.cpp: regenerates the test meshes of this folder with crush's own
// generators and writers. Build and run from this folder:
//   g++ -std=c++20 -O2 -I../../../include -isystem /usr/include/eigen3 make_meshes.cpp -o /tmp/make_meshes && /tmp/make_meshes
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/io/mesh_io.hpp>

#include <fstream>
#include <sstream>

int main() {
  // Unit-radius icospheres (vertices on the sphere, so the mesh lies inside it).
  const auto ico3 = crush::make_icosphere<double>(3);
  const auto ico2 = crush::make_icosphere<double>(2);
  std::ofstream("icosphere3_ascii.stl") << [&] { std::ostringstream s; crush::io::write_stl_ascii(s, ico3, "icosphere3"); return s.str(); }();
  {
    std::ofstream out("icosphere3_binary.stl", std::ios::binary);
    crush::io::write_stl_binary(out, ico3);
  }
  {
    std::ofstream out("icosphere2.obj");
    crush::io::write_obj(out, ico2);
  }
  // A Dogs Bay-like grain: elongated and flattened (axis ratios 1 : 0.75 : 0.55), smooth broad
  // bumps of 10 % amplitude; seed 7. Plausible, not measured (see docs/agglomerates.md).
  const auto grain = crush::make_grain_mesh<double>(1.0, 0.75, 0.55, 0.10, 7, 4);
  {
    std::ofstream out("dogs_bay_like_grain.stl", std::ios::binary);
    crush::io::write_stl_binary(out, grain);
  }
  return 0;
}
