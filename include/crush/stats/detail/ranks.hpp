// crush/stats/detail/ranks.hpp: plotting positions of the Weibull plot, with right censoring by
// Johnson's adjusted ranks (Johnson 1964, "The statistical treatment of fatigue experiments").
#pragma once

#include <crush/stats/weibull_fit.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

namespace crush::stats::detail {

/// F for (adjusted) rank j of n: (j - 0.5)/n, j/(n + 1) or (j - 0.3)/(n + 0.4).
template <std::floating_point T>
T plotting_probability(T j, std::size_t n, plotting_position p) noexcept {
  const T nn = static_cast<T>(n);
  switch (p) {
    case plotting_position::hazen: return (j - T(0.5)) / nn;
    case plotting_position::mean_rank: return j / (nn + T(1));
    case plotting_position::median_rank: return (j - T(0.3)) / (nn + T(0.4));
  }
  return std::numeric_limits<T>::quiet_NaN();
}

/// The order of the values (ascending; at equal values failures first, so that a suspension at
/// the same load does not lower the rank of a failure) and the rank of each sorted value: i for
/// a complete sample, Johnson's adjusted rank j_i = (rr_i j_prev + n + 1) / (rr_i + 1) with
/// rr_i = n - i + 1 the reverse rank for failures, NaN for censored values.
template <std::floating_point T>
void sorted_ranks(std::span<const T> x, std::span<const bool> censored, std::vector<std::size_t>& order,
                  std::vector<T>& rank) {
  const std::size_t n = x.size();
  auto is_censored = [&](std::size_t i) { return !censored.empty() && censored[i]; };
  order.resize(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (x[a] != x[b]) return x[a] < x[b];
    return !is_censored(a) && is_censored(b);
  });
  rank.assign(n, std::numeric_limits<T>::quiet_NaN());
  T previous = T(0);
  const T np1 = static_cast<T>(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (is_censored(order[i])) continue;
    const T reverse = static_cast<T>(n - i);  // n - (i+1) + 1 for the 1-based position i+1
    previous = (reverse * previous + np1) / (reverse + T(1));
    rank[i] = previous;
  }
}

}  // namespace crush::stats::detail
