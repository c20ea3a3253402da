// crush/agglomerate/flaws.hpp: flaws by omission, a given fraction of sub-spheres removed at random
// before bonding (Robertson 2000; McDowell & Harireche 2002), the alternative to random bond strengths.
#pragma once

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <numeric>
#include <vector>

namespace crush {

/// How many sub-spheres omit_sub_spheres removes from n for `fraction`: round(fraction n).
inline std::size_t omitted_count(std::size_t n, double fraction) {
  return static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
}

/// A copy of `a` without round(fraction N) of its sub-spheres, chosen uniformly at random
/// (a partial Fisher-Yates shuffle on crush::uniform01, the same on every platform). The order of
/// the kept sub-spheres is preserved; bonds are dropped: detect them afterwards (the flaws are
/// holes in the bond network, as in McDowell & Harireche 2002, whose bonds are all equal).
template <std::floating_point T, class Engine>
agglomerate<T> omit_sub_spheres(const agglomerate<T>& a, double fraction, Engine& engine) {
  require_in_range("omitted fraction", fraction, 0.0, 1.0);
  const std::size_t n = a.size();
  const std::size_t k = omitted_count(n, fraction);
  std::vector<std::uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::uint32_t{0});
  for (std::size_t t = 0; t < k; ++t) {
    const std::size_t left = n - t;
    const auto pick = std::min<std::size_t>(left - 1, static_cast<std::size_t>(uniform01<double>(engine) * static_cast<double>(left)));
    std::swap(idx[t], idx[t + pick]);
  }
  std::vector<bool> drop(n, false);
  for (std::size_t t = 0; t < k; ++t) drop[idx[t]] = true;
  agglomerate<T> out;
  out.diameter = a.diameter;
  out.centres.reserve(n - k);
  out.radii.reserve(n - k);
  for (std::size_t i = 0; i < n; ++i)
    if (!drop[i]) {
      out.centres.push_back(a.centres[i]);
      out.radii.push_back(a.radii[i]);
    }
  return out;
}

}  // namespace crush
