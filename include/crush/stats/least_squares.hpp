// crush/stats/least_squares.hpp: Weibull fit by linear regression on the Weibull plot,
// ln(-ln(1 - F_i)) = m ln(sigma_i) - m ln(sigma0) (the paper's Eq. 1 linearised; ASTM C1239 App.).
#pragma once

#include <crush/stats/concepts.hpp>
#include <crush/stats/detail/numeric.hpp>
#include <crush/stats/detail/ranks.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace crush::stats {

/// Least-squares Weibull fit on the Weibull plot: X = ln(sigma), Y = ln(-ln(1 - F)) with F the
/// plotting position of each failure's rank (Johnson's adjusted rank when some values are
/// censored; censored values are not points of the plot). y_on_x fits Y = m X + a, x_on_y fits
/// X = Y/m + ln sigma0; R^2 = S_XY^2 / (S_XX S_YY) is the same for both. X is taken relative to
/// the largest value, ln(sigma/sigma_max), so that data near the limits of T keep their precision.
template <std::floating_point T>
weibull_fit<T> fit_weibull_ls(std::span<const T> x, std::span<const bool> censored,
                              plotting_position positions = plotting_position::hazen,
                              regression_direction direction = regression_direction::y_on_x) {
  const detail::sample_summary<T> s = detail::validate_sample(x, censored, "Weibull least squares");
  if (s.failures < 2)
    throw invalid_argument(crush::detail::cat("Weibull least squares needs at least 2 failures, got ", s.failures));
  std::vector<std::size_t> order;
  std::vector<T> rank;
  detail::sorted_ranks(x, censored, order, rank);

  // Two passes (means, then centred sums): the one-pass formula cancels catastrophically.
  const std::size_t n = x.size();
  detail::neumaier_sum<T> sx, sy;
  std::vector<T> px, py;
  px.reserve(s.failures);
  py.reserve(s.failures);
  T first_failure = T(0);  // for the message below
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(rank[i])) continue;
    if (px.empty()) first_failure = x[order[i]];
    const T f = detail::plotting_probability(rank[i], n, positions);
    px.push_back(detail::log_ratio(x[order[i]], s.x_max));
    py.push_back(std::log(-std::log1p(-f)));
    sx.add(px.back());
    sy.add(py.back());
  }
  const T k = static_cast<T>(px.size());
  const T mx = sx.value() / k, my = sy.value() / k;
  detail::neumaier_sum<T> sxx, syy, sxy;
  for (std::size_t i = 0; i < px.size(); ++i) {
    const T dx = px[i] - mx, dy = py[i] - my;
    sxx.add(dx * dx);
    syy.add(dy * dy);
    sxy.add(dx * dy);
  }
  // No scatter is tested on the points themselves: equal points whose mean rounds off them leave
  // a tiny S_XX > 0 of rounding noise, and a slope of any size and sign (found by fuzz_weibull).
  const bool scatter = std::any_of(px.begin(), px.end(), [&](T v) { return v != px.front(); });
  if (!scatter || !(sxx.value() > T(0)))
    throw invalid_argument(crush::detail::cat("Weibull least squares: all ", px.size(), " failures equal ",
                                              first_failure, ": the Weibull modulus is infinite (no scatter)"));
  weibull_fit<T> f;
  f.n = n;
  f.failures = s.failures;
  f.method = fit_method::least_squares;
  f.positions = positions;
  f.direction = direction;
  f.m = direction == regression_direction::y_on_x ? sxy.value() / sxx.value() : syy.value() / sxy.value();
  if (!(std::isfinite(f.m) && f.m > T(0)))
    throw numerical_error(crush::detail::cat("Weibull least squares: the fitted modulus ", f.m,
                                             " is not finite and positive in this floating type"));
  f.r_squared = sxy.value() / sxx.value() * (sxy.value() / syy.value());
  // Both lines pass through the centroid: ln(sigma0 / sigma_max) = mean X - mean Y / m.
  f.sigma0 = detail::scale_by_exp(s.x_max, mx - my / f.m);
  if (!(std::isfinite(f.sigma0) && f.sigma0 > T(0)))
    throw numerical_error("Weibull least squares: sigma0 is not representable in this floating type");
  f.log_likelihood = detail::log_likelihood(x, censored, f.m, f.sigma0);
  return f;
}

/// Least-squares Weibull fit of a complete sample.
template <std::floating_point T>
weibull_fit<T> fit_weibull_ls(std::span<const T> x, plotting_position positions = plotting_position::hazen,
                              regression_direction direction = regression_direction::y_on_x) {
  return fit_weibull_ls(x, std::span<const bool>{}, positions, direction);
}

/// Least-squares Weibull fit of a complete sample held in any RealSample.
template <ConvertibleSample R>
weibull_fit<sample_value_t<R>> fit_weibull_ls(const R& x, plotting_position positions = plotting_position::hazen,
                                              regression_direction direction = regression_direction::y_on_x) {
  return fit_weibull_ls(as_sample(x), std::span<const bool>{}, positions, direction);
}

/// Least-squares Weibull fit of a right-censored sample held in any RealSample, with the flags in any
/// CensoringFlags range (std::vector<bool> too).
template <RealSample R, CensoringFlags B>
  requires(ConvertibleSample<R> || !std::convertible_to<const B&, std::span<const bool>>)
weibull_fit<sample_value_t<R>> fit_weibull_ls(const R& x, const B& censored,
                                              plotting_position positions = plotting_position::hazen,
                                              regression_direction direction = regression_direction::y_on_x) {
  const flags_view flags(censored);
  return fit_weibull_ls(as_sample(x), flags.span(), positions, direction);
}

/// The least-squares estimator as a WeibullEstimator (for bootstrap_bounds and friends).
struct ls_estimator {
  plotting_position positions = plotting_position::hazen;  ///< plotting positions of the fits
  regression_direction direction = regression_direction::y_on_x;  ///< regression direction of the fits
  /// fit_weibull_ls of the complete sample x with these settings.
  template <std::floating_point T>
  weibull_fit<T> operator()(std::span<const T> x) const {
    return fit_weibull_ls(x, std::span<const bool>{}, positions, direction);
  }
};

}  // namespace crush::stats
