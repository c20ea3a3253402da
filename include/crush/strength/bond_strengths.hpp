// crush/strength/bond_strengths.hpp: the per-bond strengths one test uses, as forces, and the
// area rule that turns strengths given as stresses into forces (YADE CohFrictPhys: C min(R1,R2)^2).
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <vector>

namespace crush {

/// The strengths of every bond of an agglomerate for one test, as forces (N), indexed like
/// agglomerate::bonds. A zero is a flaw: that bond breaks at the first tension (or shear).
template <std::floating_point T>
struct bond_strengths {
  std::vector<T> normal;  ///< N: tensile force at which the bond breaks (YADE normalAdhesion)
  std::vector<T> shear;   ///< N: shear force at which the bond breaks (YADE shearAdhesion)

  /// The number of bonds (the size of `normal`).
  std::size_t size() const noexcept { return normal.size(); }

  /// Throws invalid_argument unless there is one finite, non-negative pair per bond.
  void validate(std::size_t bond_count) const {
    if (normal.size() != bond_count || shear.size() != bond_count)
      throw invalid_argument(detail::cat("bond strengths: ", normal.size(), " normal and ",
                                         shear.size(), " shear values for ", bond_count, " bonds"));
    for (std::size_t b = 0; b < bond_count; ++b) {
      if (!(std::isfinite(normal[b]) && normal[b] >= T(0)))
        throw invalid_argument(detail::cat("bond ", b, " normal strength must be finite and >= 0, got ",
                                           normal[b], " N"));
      if (!(std::isfinite(shear[b]) && shear[b] >= T(0)))
        throw invalid_argument(detail::cat("bond ", b, " shear strength must be finite and >= 0, got ",
                                           shear[b], " N"));
    }
  }
};

/// The area that turns a cohesion (Pa) into a bond strength (N): YADE's rule, min(R1, R2)^2
/// (Ip2_CohFrictMat_CohFrictMat_CohFrictPhys: normalAdhesion = normalCohesion * min(R1,R2)^2; no pi).
template <std::floating_point T>
T yade_bond_area(T r1, T r2) noexcept {
  const T r = std::min(r1, r2);
  return r * r;
}

}  // namespace crush
