// crush/agglomerate/agglomerate.hpp: the bonded agglomerate, a grain made of sub-spheres and the
// bonds between them. Geometry only; bond strengths are sampled per test (crush/strength/).
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/vec3.hpp>

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>
#include <vector>

namespace crush {

/// One bond: the indices of its two sub-spheres, i < j.
struct bond_pair {
  std::uint32_t i = 0;  ///< index of the first sub-sphere (the smaller one)
  std::uint32_t j = 0;  ///< index of the second sub-sphere, > i
  /// Same two sub-spheres in the same order.
  friend bool operator==(const bond_pair&, const bond_pair&) = default;
};

/// A grain: sub-spheres (structure of arrays) and the bonds between them.
/// Invariants (checked by validate()): radii finite and > 0, centres finite, every bond joins two
/// distinct existing sub-spheres with i < j, no bond twice, one reference length per bond.
template <std::floating_point T>
struct agglomerate {
  using value_type = T;  ///< the floating-point type of the geometry

  std::vector<vec3<T>> centres;   ///< m
  std::vector<T> radii;           ///< m
  std::vector<bond_pair> bonds;   ///< sorted by (i, j)
  std::vector<T> bond_length;     ///< m: centre distance when the bond was made (reference state)
  T diameter = T(0);              ///< m: the grain diameter d of sigma = F / d^2 (0: not set)

  /// The number of sub-spheres.
  std::size_t size() const noexcept { return radii.size(); }
  /// The number of bonds.
  std::size_t bond_count() const noexcept { return bonds.size(); }

  /// Mean number of bonds per sub-sphere, 2 B / N.
  T coordination() const noexcept {
    return radii.empty() ? T(0) : T(2) * static_cast<T>(bonds.size()) / static_cast<T>(radii.size());
  }

  /// Throws crush::invalid_argument naming the first broken invariant.
  void validate() const {
    if (centres.size() != radii.size())
      throw invalid_argument(detail::cat("agglomerate: ", centres.size(), " centres but ",
                                         radii.size(), " radii"));
    if (bond_length.size() != bonds.size())
      throw invalid_argument(detail::cat("agglomerate: ", bonds.size(), " bonds but ",
                                         bond_length.size(), " reference lengths"));
    for (std::size_t k = 0; k < radii.size(); ++k) {
      if (!(std::isfinite(radii[k]) && radii[k] > T(0)))
        throw invalid_argument(detail::cat("agglomerate: sub-sphere ", k,
                                           " radius must be finite and > 0, got ", radii[k], " m"));
      if (!centres[k].allFinite())
        throw invalid_argument(detail::cat("agglomerate: sub-sphere ", k, " centre is not finite"));
    }
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      const bond_pair p = bonds[b];
      if (p.i >= p.j || p.j >= radii.size())
        throw invalid_argument(detail::cat("agglomerate: bond ", b, " (", p.i, ", ", p.j,
                                           ") must join two sub-spheres i < j < ", radii.size()));
      if (b > 0 && !(bonds[b - 1].i < p.i || (bonds[b - 1].i == p.i && bonds[b - 1].j < p.j)))
        throw invalid_argument(detail::cat("agglomerate: bonds must be sorted by (i, j) without ",
                                           "repeats; bond ", b, " (", p.i, ", ", p.j, ") is not"));
      if (!(std::isfinite(bond_length[b]) && bond_length[b] > T(0)))
        throw invalid_argument(detail::cat("agglomerate: bond ", b, " reference length must be ",
                                           "finite and > 0, got ", bond_length[b], " m"));
    }
    if (!(std::isfinite(diameter) && diameter >= T(0)))
      throw invalid_argument(detail::cat("agglomerate: diameter must be finite and >= 0, got ",
                                         diameter, " m"));
  }
};

}  // namespace crush
