// crush/stats/weibull_fit.hpp: the result of a two-parameter Weibull fit, the distribution
// functions of the fitted law, and the validation every estimator applies to its sample.
// Weibull (1951): P_s(sigma) = exp(-(sigma/sigma_0)^m) (the paper's Eq. 1).
#pragma once

#include <crush/core/error.hpp>
#include <crush/stats/concepts.hpp>
#include <crush/stats/detail/numeric.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace crush::stats {

/// How a fit was made.
enum class fit_method { maximum_likelihood, least_squares };

/// Empirical failure probability of the i-th smallest of n values (i = 1..n), for the Weibull plot.
enum class plotting_position {
  hazen,        ///< (i - 0.5) / n: ASTM C1239, ISO 20501, EN 843-5
  mean_rank,    ///< i / (n + 1): McDowell & Bolton (1998)
  median_rank,  ///< (i - 0.3) / (n + 0.4): Bernard's approximation of the median rank
};

/// Which variable the least-squares line on the Weibull plot is fitted to.
enum class regression_direction {
  y_on_x,  ///< ln(-ln(1 - F)) on ln(sigma): the usual Weibull-plot regression
  x_on_y,  ///< ln(sigma) on ln(-ln(1 - F)): the ranks are the exact variable, the strengths the noisy one
};

/// Short name for output: "mle" or "ls".
inline constexpr std::string_view name(fit_method v) noexcept {
  return v == fit_method::maximum_likelihood ? "mle" : "ls";
}
/// Short name for output: "hazen", "mean-rank" or "median-rank".
inline constexpr std::string_view name(plotting_position v) noexcept {
  return v == plotting_position::hazen ? "hazen" : v == plotting_position::mean_rank ? "mean-rank" : "median-rank";
}
/// Short name for output: "y-on-x" or "x-on-y".
inline constexpr std::string_view name(regression_direction v) noexcept {
  return v == regression_direction::y_on_x ? "y-on-x" : "x-on-y";
}

/// A two-parameter Weibull fit. The unit of sigma0 is the unit of the data (Pa for strengths).
template <std::floating_point T>
struct weibull_fit {
  using value_type = T;  ///< the floating-point type of the data
  std::size_t n = 0;         ///< number of values, censored ones included
  std::size_t failures = 0;  ///< r: values that are failures (not censored)
  T m = T(0);                ///< Weibull modulus
  T sigma0 = T(0);           ///< characteristic strength: 1/e = 37 % survive it (unit of the data)
  T log_likelihood = T(0);   ///< at (m, sigma0); density in 1/(unit of the data)
  fit_method method = fit_method::maximum_likelihood;  ///< the estimator that made the fit
  // Least squares only (NaN / defaults for maximum likelihood):
  T r_squared = std::numeric_limits<T>::quiet_NaN();  ///< R^2 of the line on the Weibull plot (LS only)
  plotting_position positions = plotting_position::hazen;  ///< plotting positions of the line (LS only)
  regression_direction direction = regression_direction::y_on_x;  ///< regression direction (LS only)

  /// The number of censored values, n - failures.
  std::size_t censored() const noexcept { return n - failures; }
};

namespace detail {

/// m ln(x / sigma0), the argument of every Weibull probability, computed without forming a
/// ratio that could overflow or underflow.
template <std::floating_point T>
T weibull_exponent(T x, T m, T sigma0) noexcept {
  const T r = x / sigma0;
  const T l = (std::isfinite(r) && r >= std::numeric_limits<T>::min()) ? std::log(r)
                                                                       : std::log(x) - std::log(sigma0);
  return m * l;
}

}  // namespace detail

/// P_s(x) = exp(-(x/sigma0)^m): the fitted survival probability (the paper's Eq. 1).
template <std::floating_point T>
T weibull_survival(const weibull_fit<T>& f, T x) noexcept {
  if (!(x > T(0))) return T(1);
  return std::exp(-std::exp(detail::weibull_exponent(x, f.m, f.sigma0)));
}

/// F(x) = 1 - P_s(x), by expm1 so that small probabilities keep their relative precision.
template <std::floating_point T>
T weibull_cdf(const weibull_fit<T>& f, T x) noexcept {
  if (!(x > T(0))) return T(0);
  return -std::expm1(-std::exp(detail::weibull_exponent(x, f.m, f.sigma0)));
}

/// The strength with failure probability p: sigma0 (-ln(1 - p))^(1/m) (inverse of weibull_cdf).
template <std::floating_point T>
T weibull_quantile(const weibull_fit<T>& f, T p) {
  require_in_range("failure probability", p, T(0), T(1));
  return detail::scale_by_exp(f.sigma0, std::log(-std::log1p(-p)) / f.m);
}

namespace detail {

/// What validation learned about a sample: where its largest value is and how many failed.
template <std::floating_point T>
struct sample_summary {
  T x_max = T(0);
  std::size_t failures = 0;
};

/// Validates a strength sample and its optional right-censoring flags (empty = none censored).
/// Bad data is an error naming the value and why, never a number: fewer than 2 values, a zero,
/// a negative or non-finite value, every value censored, all failures equal to the largest value
/// (m would be infinite: the likelihood grows without bound in m).
template <std::floating_point T>
sample_summary<T> validate_sample(std::span<const T> x, std::span<const bool> censored,
                                  std::string_view what = "a Weibull fit") {
  if (!censored.empty() && censored.size() != x.size())
    throw invalid_argument(crush::detail::cat(what, ": ", x.size(), " values but ", censored.size(),
                                              " censoring flags"));
  if (x.size() < 2)
    throw invalid_argument(crush::detail::cat(what, " needs at least 2 values, got ", x.size()));
  sample_summary<T> s;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const T v = x[i];
    if (!std::isfinite(v))
      throw invalid_argument(crush::detail::cat(what, ": value ", i, " is ", v,
                                                ": a strength must be finite"));
    if (v == T(0))
      throw invalid_argument(crush::detail::cat(what, ": value ", i,
                                                " is 0: a strength must be > 0 (ln 0 = -infinity; "
                                                "a zero-strength test is a flaw, not a Weibull strength)"));
    if (v < T(0))
      throw invalid_argument(crush::detail::cat(what, ": value ", i, " is ", v,
                                                ": a strength must be > 0"));
    if (v > s.x_max) s.x_max = v;
    if (censored.empty() || !censored[i]) ++s.failures;
  }
  if (s.failures == 0)
    throw invalid_argument(crush::detail::cat(what, ": every one of the ", x.size(),
                                              " values is censored: at least one failure is needed"));
  bool spread = false;
  for (std::size_t i = 0; i < x.size() && !spread; ++i)
    spread = (censored.empty() || !censored[i]) && x[i] != s.x_max;
  if (!spread) {
    if (s.failures == x.size())
      throw invalid_argument(crush::detail::cat(what, ": all ", x.size(), " values equal ", s.x_max,
                                                ": the Weibull modulus is infinite (no scatter)"));
    throw invalid_argument(crush::detail::cat(
        what, ": every failure equals the largest value ", s.x_max,
        ": the likelihood grows without bound in m (the Weibull modulus is infinite)"));
  }
  return s;
}

/// Log-likelihood of (m, sigma0) for a right-censored sample: failures contribute the density
/// m/x (x/sigma0)^m exp(-(x/sigma0)^m), censored values the survival exp(-(x/sigma0)^m).
template <std::floating_point T>
T log_likelihood(std::span<const T> x, std::span<const bool> censored, T m, T sigma0) noexcept {
  neumaier_sum<T> l;
  const T log_m = std::log(m);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const T z = weibull_exponent(x[i], m, sigma0);  // m ln(x/sigma0)
    if (censored.empty() || !censored[i]) {
      l.add(log_m + z - std::log(x[i]));
    }
    l.add(-std::exp(z));
  }
  return l.value();
}

}  // namespace detail
}  // namespace crush::stats
