// crush/stats/convergence.hpp: running Weibull estimates as tests accumulate (the paper's Figs. 5
// and 10) with pivotal bounds (ASTM C1239), and a stabilisation rule (docs/weibull.md).
#pragma once

#include <crush/core/error.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/concepts.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace crush::stats {

/// The fit of the first n tests.
template <std::floating_point T>
struct running_point {
  std::size_t n = 0;  ///< number of tests in this fit: the first n values
  weibull_fit<T> fit;  ///< maximum-likelihood fit of the first n values
  weibull_bounds<T> bounds;  ///< pivotal, at the running fit's level
  T m_unbiased = std::numeric_limits<T>::quiet_NaN();  ///< b(n) m_hat; NaN for n < 5 (not tabulated)
};

/// Running fits and the stabilisation point.
template <std::floating_point T>
struct running_fit_result {
  T level = T(0.9);  ///< confidence level of every point's bounds
  std::vector<running_point<T>> points;  ///< n = every, 2 every, ..., and the full sample
  /// The stabilisation rule: the smallest checkpoint n* such that at n* and at every later
  /// checkpoint both running estimates, m_hat(n) and sigma0_hat(n), lie inside the final
  /// (all-tests) confidence bounds. From n* on, no estimate is distinguishable from the final one
  /// at the chosen level. The last checkpoint always satisfies it; `stabilised` says whether an
  /// earlier one did.
  std::size_t stabilised_at = 0;
  bool stabilised = false;  ///< true if a checkpoint before the last satisfies the rule
};

/// Maximum-likelihood fits of the first every, 2 every, ... values of x (in the order the tests
/// were run) and of all of them, each with pivotal bounds at `level`. Cost: one fit per
/// checkpoint, O(n^2 / every) in all.
template <std::floating_point T>
running_fit_result<T> running_fit(std::span<const T> x, std::size_t every = 50, T level = T(0.9)) {
  if (every < 2) throw invalid_argument(crush::detail::cat("running_fit: every must be >= 2, got ", every));
  (void)detail::level_index(level);
  detail::validate_sample(x, std::span<const bool>{}, "running_fit");
  running_fit_result<T> r;
  r.level = level;
  std::vector<T> work;
  for (std::size_t n = every; ; n += every) {
    if (n > x.size()) n = x.size();
    running_point<T> p;
    p.n = n;
    try {
      p.fit = detail::fit_weibull_mle_into(x.first(n), std::span<const bool>{}, work);
    } catch (const invalid_argument& e) {
      throw invalid_argument(crush::detail::cat("running_fit: the first ", n, " values: ", e.what()));
    }
    p.bounds = confidence_bounds(p.fit, level);
    if (n >= static_cast<std::size_t>(detail::wt::b_n_min)) p.m_unbiased = unbiased_modulus(p.fit);
    r.points.push_back(p);
    if (n == x.size()) break;
  }
  const weibull_bounds<T>& fin = r.points.back().bounds;
  std::size_t first = r.points.size() - 1;
  for (std::size_t i = r.points.size(); i-- > 0;) {
    const weibull_fit<T>& f = r.points[i].fit;
    if (f.m < fin.m_low || f.m > fin.m_high || f.sigma0 < fin.sigma0_low || f.sigma0 > fin.sigma0_high) break;
    first = i;
  }
  r.stabilised_at = r.points[first].n;
  r.stabilised = first + 1 < r.points.size();
  return r;
}

/// running_fit of a sample held in any RealSample.
template <ConvertibleSample R>
running_fit_result<sample_value_t<R>> running_fit(const R& x, std::size_t every = 50,
                                                  sample_value_t<R> level = sample_value_t<R>(0.9)) {
  return running_fit(as_sample(x), every, level);
}

}  // namespace crush::stats
