// Small hand-made grains for the engine tests.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/strength/bond_strengths.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace crush::test {

/// Two spheres of radius r on the z axis, centre distance 2 r + gap, one bond.
template <class T>
agglomerate<T> bonded_pair(T r, T gap = T(0)) {
  agglomerate<T> g;
  g.centres = {vec3<T>(0, 0, 0), vec3<T>(0, 0, 2 * r + gap)};
  g.radii = {r, r};
  g.bonds = {{0, 1}};
  g.bond_length = {2 * r + gap};
  return g;
}

/// A straight chain of n touching spheres along z, bonded neighbour to neighbour.
template <class T>
agglomerate<T> chain(std::size_t n, T r) {
  agglomerate<T> g;
  for (std::size_t k = 0; k < n; ++k) {
    g.centres.push_back(vec3<T>(0, 0, static_cast<T>(2 * k) * r));
    g.radii.push_back(r);
    if (k > 0) {
      g.bonds.push_back({static_cast<std::uint32_t>(k - 1), static_cast<std::uint32_t>(k)});
      g.bond_length.push_back(2 * r);
    }
  }
  return g;
}

/// A small simple-cubic block of nx x ny x nz touching spheres, bonded to face neighbours.
template <class T>
agglomerate<T> cubic_block(int nx, int ny, int nz, T r) {
  agglomerate<T> g;
  auto id = [&](int i, int j, int k) { return static_cast<std::uint32_t>((k * ny + j) * nx + i); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        g.centres.push_back(vec3<T>(T(2 * i) * r, T(2 * j) * r, T(2 * k) * r));
        g.radii.push_back(r);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i + 1 < nx) g.bonds.push_back({id(i, j, k), id(i + 1, j, k)});
        if (j + 1 < ny) g.bonds.push_back({id(i, j, k), id(i, j + 1, k)});
        if (k + 1 < nz) g.bonds.push_back({id(i, j, k), id(i, j, k + 1)});
      }
  std::sort(g.bonds.begin(), g.bonds.end(), [](auto a, auto b) { return a.i < b.i || (a.i == b.i && a.j < b.j); });
  g.bond_length.assign(g.bonds.size(), 2 * r);
  return g;
}

/// A small random grain: 60 sub-spheres packed in a 0.3 mm sphere, bonded at YADE's
/// interaction factor 1.1.
template <class T>
agglomerate<T> small_grain(std::uint64_t seed = 7) {
  packing_options<T> o;
  o.count = 60;
  o.seed = seed;
  auto g = pack(sphere_shape<T>(T(3e-4)), o).grain;
  detect_bonds(g, bond_rule<T>::interaction_factor(T(1.1)));
  return g;
}

template <class T>
bond_strengths<T> uniform_strengths(std::size_t n, T normal, T shear) {
  return {std::vector<T>(n, normal), std::vector<T>(n, shear)};
}

}  // namespace crush::test
