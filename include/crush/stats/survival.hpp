// crush/stats/survival.hpp: the survival table of a strength sample for Weibull plots: sorted
// strengths, empirical survival probabilities (plotting positions) and the fitted curve (Eq. 1).
#pragma once

#include <crush/stats/concepts.hpp>
#include <crush/stats/detail/ranks.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace crush::stats {

/// One row of the survival table, in ascending order of strength.
template <std::floating_point T>
struct survival_point {
  T strength = T(0);           ///< unit of the data
  std::size_t index = 0;       ///< position of the value in the input
  bool censored = false;       ///< censored values have no empirical probability (NaN)
  T rank = T(0);               ///< i, or Johnson's adjusted rank with censoring (NaN if censored)
  T empirical_survival = T(0); ///< 1 - F(rank) at the chosen plotting position
  T fitted_survival = T(0);    ///< exp(-(x/sigma0)^m)
  T weibull_x = T(0);          ///< ln(strength): abscissa of the Weibull plot
  T weibull_y = T(0);          ///< ln(-ln(empirical survival)): ordinate of the Weibull plot
};

/// The survival table of x (with optional censoring flags) under `fit`.
template <std::floating_point T>
std::vector<survival_point<T>> survival_table(std::span<const T> x, std::span<const bool> censored,
                                              const weibull_fit<T>& fit,
                                              plotting_position positions = plotting_position::hazen) {
  detail::validate_sample(x, censored, "survival table");
  std::vector<std::size_t> order;
  std::vector<T> rank;
  detail::sorted_ranks(x, censored, order, rank);
  std::vector<survival_point<T>> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    survival_point<T>& p = out[i];
    p.index = order[i];
    p.strength = x[p.index];
    p.censored = !censored.empty() && censored[p.index];
    p.rank = rank[i];
    p.fitted_survival = weibull_survival(fit, p.strength);
    p.weibull_x = std::log(p.strength);
    if (p.censored) {
      p.empirical_survival = p.weibull_y = std::numeric_limits<T>::quiet_NaN();
    } else {
      const T f = detail::plotting_probability(p.rank, x.size(), positions);
      p.empirical_survival = T(1) - f;
      p.weibull_y = std::log(-std::log1p(-f));
    }
  }
  return out;
}

/// The survival table of a complete sample.
template <std::floating_point T>
std::vector<survival_point<T>> survival_table(std::span<const T> x, const weibull_fit<T>& fit,
                                              plotting_position positions = plotting_position::hazen) {
  return survival_table(x, std::span<const bool>{}, fit, positions);
}

/// The survival table of a complete sample held in any RealSample.
template <ConvertibleSample R>
std::vector<survival_point<sample_value_t<R>>> survival_table(const R& x, const weibull_fit<sample_value_t<R>>& fit,
                                                              plotting_position positions = plotting_position::hazen) {
  return survival_table(as_sample(x), std::span<const bool>{}, fit, positions);
}

/// The fitted survival curve at `points` (>= 2) strengths spaced geometrically from lo to hi (both
/// > 0, unit of the data): pairs (strength, survival probability).
template <std::floating_point T>
std::vector<std::pair<T, T>> fitted_survival_curve(const weibull_fit<T>& fit, T lo, T hi, std::size_t points = 100) {
  require_positive("curve lower end", lo);
  require_positive("curve upper end", hi);
  if (points < 2) throw invalid_argument(crush::detail::cat("a curve needs at least 2 points, got ", points));
  std::vector<std::pair<T, T>> out(points);
  const T a = std::log(lo), b = std::log(hi);
  for (std::size_t i = 0; i < points; ++i) {
    const T s = std::exp(a + (b - a) * static_cast<T>(i) / static_cast<T>(points - 1));
    out[i] = {s, weibull_survival(fit, s)};
  }
  return out;
}

}  // namespace crush::stats
