// crush/stats/goodness_of_fit.hpp: Anderson–Darling A^2 and Kolmogorov–Smirnov D of a sample
// against a fitted Weibull law. Anderson & Darling (1954); Stephens (1974), JASA 69:730.
#pragma once

#include <crush/core/error.hpp>
#include <crush/stats/concepts.hpp>
#include <crush/stats/detail/numeric.hpp>
#include <crush/stats/kolmogorov.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace crush::stats {

/// The Kolmogorov–Smirnov statistic of a sample against a fitted law and its p-value from the
/// distribution of D_n for a *fully specified* F (kolmogorov_smirnov_p_value). With parameters
/// estimated from the same sample, D is stochastically smaller, so this p-value is conservative
/// (too large; Lilliefors 1967): for a test of the Weibull hypothesis use bootstrap_p_values.
template <std::floating_point T>
struct ks_result {
  T statistic = T(0);  ///< D = max(D+, D-)
  T p_value = T(1);    ///< P(D_n >= D) for a fully specified F
};

namespace detail {

/// ln F and ln(1 - F) of the sorted sample under the fit (no cancellation in either tail):
/// ln(1 - F) = -u with u = (x/sigma0)^m; ln F = ln(-expm1(-u)), and ln u - u/2 for u < 1e-5
/// (the series of ln(1 - e^{-u}) = ln u - u/2 + u^2/24 - ..., so that u -> 0 gives ln u, not -inf).
template <std::floating_point T>
void sorted_log_probabilities(std::span<const T> x, const weibull_fit<T>& f, std::vector<T>& log_f,
                              std::vector<T>& log_s) {
  // log_f holds the sorted values first and is overwritten in place: no allocation once the
  // buffers have grown (the bootstrap calls this once per resample).
  log_f.assign(x.begin(), x.end());
  std::sort(log_f.begin(), log_f.end());
  log_s.resize(log_f.size());
  for (std::size_t i = 0; i < log_f.size(); ++i) {
    const T mz = weibull_exponent(log_f[i], f.m, f.sigma0);
    const T u = std::exp(mz);
    log_s[i] = -u;
    log_f[i] = u < T(1e-5) ? mz - u / T(2) : std::log(-std::expm1(-u));
  }
}

template <std::floating_point T>
void require_complete(std::span<const T> x, const weibull_fit<T>& f, const char* what) {
  if (x.size() != f.n)
    throw invalid_argument(crush::detail::cat(what, ": ", x.size(), " values for a fit of ", f.n));
  if (f.censored() != 0)
    throw invalid_argument(crush::detail::cat(what, " is defined here for complete samples; the fit has ",
                                              f.censored(), " censored values"));
  if (x.size() < 2) throw invalid_argument(crush::detail::cat(what, " needs at least 2 values, got ", x.size()));
}

/// A^2 from the sorted log-probabilities: -n - (1/n) sum (2i - 1)(ln F_(i) + ln(1 - F_(n+1-i))).
template <std::floating_point T>
T anderson_darling_sorted(std::span<const T> log_f, std::span<const T> log_s) {
  const std::size_t n = log_f.size();
  neumaier_sum<T> s;
  for (std::size_t i = 0; i < n; ++i)
    s.add(static_cast<T>(2 * i + 1) * (log_f[i] + log_s[n - 1 - i]));
  return -static_cast<T>(n) - s.value() / static_cast<T>(n);
}

/// D = max_i max(i/n - F_(i), F_(i) - (i-1)/n) from the sorted log-probabilities.
template <std::floating_point T>
T ks_statistic_sorted(std::span<const T> log_f) {
  const std::size_t n = log_f.size();
  const T nn = static_cast<T>(n);
  T d = T(0);
  for (std::size_t i = 0; i < n; ++i) {
    const T f = std::exp(log_f[i]);
    d = std::max({d, static_cast<T>(i + 1) / nn - f, f - static_cast<T>(i) / nn});
  }
  return d;
}

}  // namespace detail

/// Anderson–Darling A^2 of a complete sample against the fitted Weibull law. Its distribution
/// with estimated parameters depends on n only (the fit is equivariant); p-values by
/// bootstrap_p_values. Stephens' (1977) modified statistic is A^2 (1 + 0.2/sqrt(n)).
template <std::floating_point T>
T anderson_darling(std::span<const T> x, const weibull_fit<T>& f) {
  detail::require_complete(x, f, "Anderson–Darling A^2");
  std::vector<T> lf, ls;
  detail::sorted_log_probabilities(x, f, lf, ls);
  return detail::anderson_darling_sorted<T>(lf, ls);
}

/// Stephens' modified statistic A* = A^2 (1 + 0.2/sqrt(n)) of a Weibull fit with both parameters
/// estimated by maximum likelihood (Stephens 1977; D'Agostino & Stephens 1986, Table 4.17): its
/// upper-tail points hardly depend on n (simulated level 5.36 % at the 5 % point for n = 50, on
/// 400 000 samples), so weibull_anderson_darling_point applies at every n. Not for least-squares fits
/// (their A^2 has another distribution: bootstrap_p_values with ls_estimator). Throws
/// invalid_argument if n is 0 or A^2 is negative or not finite.
template <std::floating_point T>
T anderson_darling_modified(T a2, std::size_t n) {
  if (n == 0) throw invalid_argument("modified Anderson–Darling statistic: the sample size must be > 0, got 0");
  if (!std::isfinite(a2) || a2 < T(0))
    throw invalid_argument(crush::detail::cat("modified Anderson–Darling statistic: A^2 must be finite and >= 0, got ", a2));
  return a2 * (T(1) + T(0.2) / std::sqrt(static_cast<T>(n)));
}

/// The upper-tail point of A* (anderson_darling_modified) at significance `alpha` for the
/// Weibull law with both parameters estimated: 0.474, 0.637, 0.757, 0.877, 1.038 at alpha =
/// 0.25, 0.10, 0.05, 0.025, 0.01 (D'Agostino & Stephens 1986, Table 4.17, extreme-value case 3).
/// A* above it rejects the Weibull law at that level. Other alpha: invalid_argument naming it
/// (bootstrap_p_values gives a p-value at any level).
inline double weibull_anderson_darling_point(double alpha) {
  constexpr double levels[] = {0.25, 0.10, 0.05, 0.025, 0.01};
  constexpr double points[] = {0.474, 0.637, 0.757, 0.877, 1.038};
  for (std::size_t k = 0; k < 5; ++k)
    if (std::abs(alpha - levels[k]) <= 1e-12) return points[k];
  throw invalid_argument(crush::detail::cat("Weibull Anderson–Darling point: the significance must be one of 0.25, 0.1, ",
                                     "0.05, 0.025, 0.01 (D'Agostino & Stephens 1986, Table 4.17), got ", alpha));
}

/// The Weibull law tested at a fixed level on a maximum-likelihood fit: A* against its point.
struct weibull_anderson_darling_verdict {
  double a_star = std::numeric_limits<double>::quiet_NaN();  ///< A^2 (1 + 0.2/sqrt n); NaN without a verdict
  double point = 0;        ///< weibull_anderson_darling_point(alpha)
  bool valid = false;      ///< A^2 was finite and >= 0 and n > 0 (false: a censored sample, no A^2)
  bool rejected = false;   ///< A* > point
};

/// The verdict for A^2 of n strengths at significance alpha (a tabulated one, else
/// invalid_argument): never throws for a missing A^2 (NaN), which gives valid = false.
template <std::floating_point T>
weibull_anderson_darling_verdict weibull_anderson_darling_test(T a2, std::size_t n, double alpha = 0.05) {
  weibull_anderson_darling_verdict v;
  v.point = weibull_anderson_darling_point(alpha);
  if (!std::isfinite(a2) || a2 < T(0) || n == 0) return v;
  v.a_star = static_cast<double>(anderson_darling_modified(a2, n));
  v.valid = true;
  v.rejected = v.a_star > v.point;
  return v;
}

/// Kolmogorov–Smirnov D of a complete sample against the fitted Weibull law, with the p-value
/// of a fully specified F (conservative here: see ks_result).
template <std::floating_point T>
ks_result<T> kolmogorov_smirnov(std::span<const T> x, const weibull_fit<T>& f) {
  detail::require_complete(x, f, "Kolmogorov–Smirnov D");
  std::vector<T> lf, ls;
  detail::sorted_log_probabilities(x, f, lf, ls);
  ks_result<T> r;
  r.statistic = detail::ks_statistic_sorted<T>(lf);
  r.p_value = static_cast<T>(kolmogorov_smirnov_p_value(x.size(), static_cast<double>(r.statistic)));
  return r;
}

/// anderson_darling of a sample held in any RealSample.
template <ConvertibleSample R>
sample_value_t<R> anderson_darling(const R& x, const weibull_fit<sample_value_t<R>>& f) {
  return anderson_darling(as_sample(x), f);
}

/// kolmogorov_smirnov of a sample held in any RealSample.
template <ConvertibleSample R>
ks_result<sample_value_t<R>> kolmogorov_smirnov(const R& x, const weibull_fit<sample_value_t<R>>& f) {
  return kolmogorov_smirnov(as_sample(x), f);
}

}  // namespace crush::stats
