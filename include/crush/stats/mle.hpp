// crush/stats/mle.hpp: two-parameter Weibull maximum likelihood, with right censoring.
// Profile equation in m (Cohen 1965; Lawless 2003, s. 5.2), then sigma0 = (sum x^m / r)^(1/m).
#pragma once

#include <crush/stats/concepts.hpp>
#include <crush/stats/detail/numeric.hpp>
#include <crush/stats/detail/profile.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace crush::stats {

namespace detail {

/// The fit from shifted logs y = ln(x / x_max) (see solve_profile): sigma0 and the log-likelihood
/// are formed from y too, so that nothing overflows for data near the limits of T.
template <std::floating_point T>
weibull_fit<T> mle_from_shifted_logs(std::span<const T> y, T x_max, std::span<const bool> censored,
                                     std::span<const T> log_weights = {}) {
  const profile_solution<T> p = solve_profile(y, log_weights, censored);
  weibull_fit<T> f;
  f.n = y.size();
  f.failures = p.failures;
  f.m = p.m;
  f.method = fit_method::maximum_likelihood;
  // ln sigma0 = ln x_max + c/m (sigma0^m = sum v x^m / r, Lawless 2003 Eq. 5.2.3 with weights).
  f.sigma0 = scale_by_exp(x_max, p.c / p.m);
  if (!(std::isfinite(f.sigma0) && f.sigma0 > T(0)))
    throw numerical_error(crush::detail::cat("Weibull fit: sigma0 = ", x_max, " * exp(", p.c / p.m,
                                             ") is not representable in this floating type"));
  // At the maximum, sum v (x/sigma0)^m = r, so
  // l = sum_f ln v + r ln m + (m - 1) sum_f y - r c - r ln x_max - r.
  const T r = static_cast<T>(p.failures);
  neumaier_sum<T> l;
  if (!log_weights.empty())
    for (std::size_t i = 0; i < y.size(); ++i)
      if (censored.empty() || !censored[i]) l.add(log_weights[i]);
  l.add(r * std::log(p.m));
  l.add((p.m - T(1)) * p.sum_failure_y);
  l.add(-r * p.c);
  l.add(-r * std::log(x_max));
  l.add(-r);
  f.log_likelihood = l.value();
  return f;
}

/// Shifted logs of a validated sample into `y` (resized; reused by callers that fit many samples).
template <std::floating_point T>
void shifted_logs(std::span<const T> x, T x_max, std::vector<T>& y) {
  y.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = log_ratio(x[i], x_max);
}

/// fit_weibull_mle with a caller-owned buffer: no allocation once `work` has grown to n.
template <std::floating_point T>
weibull_fit<T> fit_weibull_mle_into(std::span<const T> x, std::span<const bool> censored, std::vector<T>& work) {
  const sample_summary<T> s = validate_sample(x, censored, "Weibull maximum likelihood");
  shifted_logs(x, s.x_max, work);
  return mle_from_shifted_logs<T>(work, s.x_max, censored);
}

}  // namespace detail

/// Maximum-likelihood Weibull fit of right-censored data: censored[i] is true when test i reached
/// its cap without breaking, so x[i] is a lower bound of its strength. Throws invalid_argument
/// for bad data (fewer than 2 values, a value <= 0 or not finite, no failure, no scatter).
template <std::floating_point T>
weibull_fit<T> fit_weibull_mle(std::span<const T> x, std::span<const bool> censored) {
  std::vector<T> work;
  return detail::fit_weibull_mle_into(x, censored, work);
}

/// Maximum-likelihood Weibull fit of a complete sample.
template <std::floating_point T>
weibull_fit<T> fit_weibull_mle(std::span<const T> x) {
  return fit_weibull_mle(x, std::span<const bool>{});
}

/// Maximum-likelihood Weibull fit of a complete sample held in any RealSample.
template <ConvertibleSample R>
weibull_fit<sample_value_t<R>> fit_weibull_mle(const R& x) {
  return fit_weibull_mle(as_sample(x));
}

/// Maximum-likelihood Weibull fit of a right-censored sample held in any RealSample, with the flags in
/// any CensoringFlags range (std::vector<bool> too).
template <RealSample R, CensoringFlags B>
  requires(ConvertibleSample<R> || !std::convertible_to<const B&, std::span<const bool>>)
weibull_fit<sample_value_t<R>> fit_weibull_mle(const R& x, const B& censored) {
  const flags_view flags(censored);
  return fit_weibull_mle(as_sample(x), flags.span());
}

/// The maximum-likelihood estimator as a WeibullEstimator (for bootstrap_bounds and friends).
struct mle_estimator {
  /// fit_weibull_mle of the complete sample x.
  template <std::floating_point T>
  weibull_fit<T> operator()(std::span<const T> x) const {
    return fit_weibull_mle(x);
  }
};

}  // namespace crush::stats
