// fuzz/fuzz_mesh.hpp: the checks shared by the STL and OBJ targets: a mesh a reader returns has
// finite vertices and indices in range, writes and reads back, and either builds a mesh_shape
// (whose queries are finite) or is refused with crush::invalid_argument / numerical_error.
#pragma once

#include "fuzz_common.hpp"

#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/io/mesh_io.hpp>

#include <cmath>
#include <sstream>
#include <string>

namespace crush::fuzz {

template <class T>
void check_mesh(const triangle_mesh<T>& m) {
  require(!m.triangles.empty(), "a mesh without triangles was accepted");
  for (const auto& v : m.vertices) require(v.allFinite(), "a non-finite vertex was accepted");
  for (const auto& t : m.triangles)
    for (auto i : t) require(i < m.vertices.size(), "a vertex index out of range was accepted");

  // The ASCII STL writer prints what the reader takes back, triangle for triangle.
  std::ostringstream os;
  io::write_stl_ascii(os, m);
  try {
    const auto back = io::parse_stl<T>(os.str(), "written.stl");
    require(back.triangles.size() == m.triangles.size(), "STL round trip: triangle count differs");
  } catch (const input_error&) {
    fail("write_stl_ascii printed what parse_stl refuses");
  }

  // A grain from the mesh: small meshes only (the inradius search is ~8000 distance queries).
  if (m.triangles.size() > 200) return;
  try {
    const auto shape = mesh_shape<T>::with_volume_diameter(m, T(1e-3));
    require(std::isfinite(shape.volume()) && shape.volume() > T(0), "mesh_shape: volume not finite and > 0");
    require(std::isfinite(shape.inradius()) && shape.inradius() >= T(0), "mesh_shape: inradius not finite");
    const vec3<T> probes[] = {vec3<T>::Zero(), vec3<T>(T(2e-4), T(-1e-4), T(3e-4)), vec3<T>(T(1), T(1), T(1))};
    for (const auto& p : probes) {
      const auto q = shape.query(p);
      require(std::isfinite(q.depth), "mesh_shape::query: depth not finite");
      (void)shape.contains(p);
    }
  } catch (const invalid_argument&) {
  } catch (const numerical_error&) {
  }
}

}  // namespace crush::fuzz
