// The paper's particle as the tests and benchmarks load it: the 488 sub-spheres YADE packed
// (data/paper_particle_spheres.csv, made by make_packing.py), bonded at an interaction factor
// (1.1 is the paper's, 1449 bonds). Needs CRUSH_SOURCE_DIR, which the tests' and benchmarks'
// CMake define.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/bonds.hpp>
#include <crush/io/agglomerate_csv.hpp>

#include <string>

namespace crush::yade_data {

/// The paper's particle, bonded at interaction factor `factor` (YADE's aabbEnlargeFactor and
/// interactionDetectionFactor, DESIGN.md section 3).
template <class T>
agglomerate<T> paper_particle(T factor = T(1.1)) {
  agglomerate<T> g =
      io::read_spheres_csv<T>(std::string(CRUSH_SOURCE_DIR) + "/benchmarks/yade/data/paper_particle_spheres.csv");
  detect_bonds(g, bond_rule<T>::interaction_factor(factor));
  return g;
}

}  // namespace crush::yade_data
