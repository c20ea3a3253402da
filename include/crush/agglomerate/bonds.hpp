// crush/agglomerate/bonds.hpp: bond detection between the sub-spheres of a packing (cell list),
// with YADE's interaction factor (bond when |x1 - x2| < f (R1 + R2), aabbEnlargeFactor = f) or an absolute gap.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/cell_list.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace crush {

/// Which pairs of sub-spheres are bonded.
template <std::floating_point T>
struct bond_rule {
  /// How `value` is read: an interaction factor f or a surface gap g.
  enum class kind { interaction_factor, gap };
  kind type = kind::interaction_factor;  ///< the kind of rule
  T value = T(1.1);  ///< f (no unit) or g (m); default: default_interaction_factor

  /// YADE: pairs with centre distance < f (R1 + R2), i.e. gap < (f - 1)(R1 + R2); 1 <= f <= 2.
  static bond_rule interaction_factor(T f) {
    require_in_range("interaction factor", f, T(1), T(2));
    return {kind::interaction_factor, f};
  }
  /// Pairs whose surfaces are closer than g (m), g >= 0.
  static bond_rule gap(T g) {
    require_non_negative("bond gap", g, "m");
    return {kind::gap, g};
  }
  /// Centre distance (m) below which spheres of radii r1, r2 (m) are bonded.
  T cutoff(T r1, T r2) const noexcept {
    return type == kind::interaction_factor ? value * (r1 + r2) : r1 + r2 + value;
  }
};

/// The default interaction factor of crush (docs/agglomerates.md, "Choice of the bonding
/// distance"): on the paper's particle (500 of 0.030 mm) it gives a measured coordination of 5.8,
/// near the isostatic 6 of frictionless spheres, as YADE's own packing does at the same f (5.9).
template <std::floating_point T>
inline constexpr T default_interaction_factor = T(1.1);

/// Replaces the bonds of `a` by the pairs that `rule` bonds, sorted by (i, j), each with its
/// reference length (the centre distance now). Linear time: a cell list of side max cutoff.
template <std::floating_point T>
void detect_bonds(agglomerate<T>& a, const bond_rule<T>& rule) {
  if (rule.type == bond_rule<T>::kind::interaction_factor) require_in_range("interaction factor", rule.value, T(1), T(2));
  else require_non_negative("bond gap", rule.value, "m");
  a.bonds.clear();
  a.bond_length.clear();
  const std::size_t n = a.size();
  if (n < 2) return;
  if (n > UINT32_MAX) throw invalid_argument(detail::cat("agglomerate: too many sub-spheres for 32-bit bond indices: ", n));
  const T rmax = *std::max_element(a.radii.begin(), a.radii.end());
  cell_list<T> cells;
  cells.build(a.centres, rule.cutoff(rmax, rmax));
  std::vector<std::pair<bond_pair, T>> found;
  cells.for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j) {
    const T cut = rule.cutoff(a.radii[i], a.radii[j]);
    const T d2 = (a.centres[i] - a.centres[j]).squaredNorm();
    if (d2 < cut * cut) {
      const T d = std::sqrt(d2);
      if (d > T(0)) found.push_back({i < j ? bond_pair{i, j} : bond_pair{j, i}, d});
    }
  });
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) {
    return x.first.i < y.first.i || (x.first.i == y.first.i && x.first.j < y.first.j);
  });
  a.bonds.reserve(found.size());
  a.bond_length.reserve(found.size());
  for (const auto& [p, d] : found) {
    a.bonds.push_back(p);
    a.bond_length.push_back(d);
  }
}

/// The bond network of a grain at a glance.
template <std::floating_point T>
struct bond_report {
  std::size_t n_spheres = 0;  ///< N, sub-spheres
  std::size_t n_bonds = 0;    ///< B, bonds
  T coordination = T(0);            ///< 2 B / N
  std::size_t n_fragments = 0;      ///< connected components of the bond graph
  std::size_t largest_fragment = 0; ///< sub-spheres in the largest one
  std::size_t unbonded = 0;         ///< sub-spheres without any bond
  bool connected = false;           ///< one fragment holds every sub-sphere
};

/// Counts, coordination and connected fragments of the bond network of `a`.
template <std::floating_point T>
bond_report<T> describe_bonds(const agglomerate<T>& a) {
  bond_report<T> r;
  r.n_spheres = a.size();
  r.n_bonds = a.bond_count();
  r.coordination = a.coordination();
  const components c = connected_components(a.size(), a.bonds);
  r.n_fragments = c.count;
  r.largest_fragment = c.largest();
  r.unbonded = c.singletons();
  r.connected = c.count == 1;
  return r;
}

}  // namespace crush
