// Hand-made networks for the event-driven solver tests: a chain, a bow whose tie is a chain of
// small spheres, two triangles side by side, a cell of face-centred cubic packing.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/bonds.hpp>
#include <crush/strength/bond_strengths.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace crush::event_test {

/// A straight chain of n touching spheres of radius r along z, bonded neighbour to neighbour;
/// `skip` >= 0 leaves out the bond between spheres skip and skip + 1.
template <class T>
agglomerate<T> chain(std::size_t n, T r, int skip = -1) {
  agglomerate<T> g;
  for (std::size_t k = 0; k < n; ++k) {
    g.centres.push_back(vec3<T>(0, 0, static_cast<T>(2 * k) * r));
    g.radii.push_back(r);
    if (k > 0 && static_cast<int>(k) - 1 != skip) {
      g.bonds.push_back({static_cast<std::uint32_t>(k - 1), static_cast<std::uint32_t>(k)});
      g.bond_length.push_back(2 * r);
    }
  }
  return g;
}

/// A bow in the xz plane: feet L (0) and R (5) of radius r at x = -/+1.8 r on the bottom platen,
/// a tie of four touching spheres of radius 0.2 r (1..4) between them along the x axis, and an
/// apex T (6) of radius 2 r at (0, 0, 2.4 r) touching both feet (|T - L| = 3 r: a 3-4-5 triangle).
/// Bonds (sorted): 0 (L,t1), 1 (L,T), 2 (t1,t2), 3 (t2,t3), 4 (t3,t4), 5 (t4,R), 6 (R,T).
/// The top platen presses T only; the tie spheres touch no platen and T neither the tie nor the
/// bottom platen.
template <class T>
agglomerate<T> bow(T r) {
  agglomerate<T> g;
  const T rho = T(0.2) * r;
  g.centres = {vec3<T>(T(-1.8) * r, 0, 0), vec3<T>(T(-0.6) * r, 0, 0), vec3<T>(T(-0.2) * r, 0, 0),
               vec3<T>(T(0.2) * r, 0, 0),  vec3<T>(T(0.6) * r, 0, 0),  vec3<T>(T(1.8) * r, 0, 0),
               vec3<T>(0, 0, T(2.4) * r)};
  g.radii = {r, rho, rho, rho, rho, r, T(2) * r};
  g.bonds = {{0, 1}, {0, 6}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}};
  for (const auto& b : g.bonds) g.bond_length.push_back((g.centres[b.j] - g.centres[b.i]).norm());
  return g;
}

/// Two equilateral triangles of touching spheres of radius r in parallel planes y = 0 and
/// y = 10 r: feet at x = -/+r on the bottom platen, apex at (0, y, sqrt(3) r) under the top one.
/// Spheres 0, 1, 2 (feet, apex) and 3, 4, 5; bonds 0 (0,1) and 3 (3,4) are the ties.
template <class T>
agglomerate<T> two_triangles(T r) {
  agglomerate<T> g;
  const T h = std::sqrt(T(3)) * r;
  for (int t = 0; t < 2; ++t) {
    const T y = T(10 * t) * r;
    g.centres.push_back(vec3<T>(-r, y, 0));
    g.centres.push_back(vec3<T>(r, y, 0));
    g.centres.push_back(vec3<T>(0, y, h));
    for (int k = 0; k < 3; ++k) g.radii.push_back(r);
    const std::uint32_t o = static_cast<std::uint32_t>(3 * t);
    g.bonds.push_back({o, o + 1});
    g.bonds.push_back({o, o + 2});
    g.bonds.push_back({o + 1, o + 2});
  }
  for (const auto& b : g.bonds) g.bond_length.push_back((g.centres[b.j] - g.centres[b.i]).norm());
  return g;
}

/// The face-centred cubic cell: points (i, j, k) sqrt(2) r, 0 <= i, j, k <= 2, i + j + k even
/// (14 touching spheres, 36 bonds), flat faces of five spheres on both platens.
template <class T>
agglomerate<T> fcc_cell(T r) {
  agglomerate<T> g;
  const T a = std::sqrt(T(2)) * r;
  for (int k = 0; k <= 2; ++k)
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 2; ++i)
        if ((i + j + k) % 2 == 0) {
          g.centres.push_back(vec3<T>(T(i) * a, T(j) * a, T(k) * a));
          g.radii.push_back(r);
        }
  detect_bonds(g, bond_rule<T>::interaction_factor(T(1.01)));  // the 2 r neighbours only
  return g;
}

template <class T>
bond_strengths<T> strengths(std::size_t n, T normal, T shear) {
  return {std::vector<T>(n, normal), std::vector<T>(n, shear)};
}

/// Deterministic perturbed strengths: normal * (1 + spread u_b), u_b in [0, 1) from a fixed LCG.
template <class T>
bond_strengths<T> perturbed(std::size_t n, T normal, T shear, T spread, std::uint64_t seed) {
  bond_strengths<T> s;
  std::uint64_t x = seed;
  for (std::size_t b = 0; b < n; ++b) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    const T u = static_cast<T>(static_cast<double>(x >> 11) / 9007199254740992.0);
    s.normal.push_back(normal * (T(1) + spread * u));
    s.shear.push_back(shear);
  }
  return s;
}

}  // namespace crush::event_test
