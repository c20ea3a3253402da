// crush/strength/distributions.hpp: the shipped bond-strength distributions, sampled by inverse CDF.
// Normal moments and truncation: Johnson, Kotz & Balakrishnan, "Continuous Univariate Distributions" vol. 1 (1994), ch. 13 and 21.
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/strength/concepts.hpp>

#include <boost/math/special_functions/erf.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>

namespace crush {

namespace detail {

template <std::floating_point T>
T std_normal_pdf(T x) {
  return std::exp(-x * x / T(2)) / std::sqrt(T(2) * std::numbers::pi_v<T>);
}
// Phi(x) = erfc(-x / sqrt 2) / 2: accurate in the lower tail, where the flaws are.
template <std::floating_point T>
T std_normal_cdf(T x) {
  return std::erfc(-x / std::numbers::sqrt2_v<T>) / T(2);
}
// 1 - Phi(x), accurate in the upper tail.
template <std::floating_point T>
T std_normal_sf(T x) {
  return std::erfc(x / std::numbers::sqrt2_v<T>) / T(2);
}
// Phi^-1(p) = -sqrt 2 erfc^-1(2 p) (Boost.Math, to the precision of T).
template <std::floating_point T>
T std_normal_quantile(T p) {
  return -std::numbers::sqrt2_v<T> * boost::math::erfc_inv(T(2) * p);
}
// The x with 1 - Phi(x) = q.
template <std::floating_point T>
T std_normal_isf(T q) {
  return std::numbers::sqrt2_v<T> * boost::math::erfc_inv(T(2) * q);
}

}  // namespace detail

/// The paper's law: N(mu, sigma) with negative draws set to 0, the flaws. An atom of mass
/// Phi(-mu/sigma) sits at 0 (0.2375 for the paper's mu = 500 kPa, sigma = 700 kPa).
template <std::floating_point T>
struct rectified_normal {
  using value_type = T;  ///< the floating-point type of the values
  T mu;     ///< mean of the parent normal (Pa or N), not the mean of this law
  T sigma;  ///< standard deviation of the parent normal, > 0

  /// Throws invalid_argument unless the mean is finite and the standard deviation finite and > 0.
  rectified_normal(T mean_of_parent, T sd_of_parent) : mu(mean_of_parent), sigma(sd_of_parent) {
    require_finite("rectified normal mean", mu);
    require_positive("rectified normal standard deviation", sigma);
  }
  /// One draw by inverse CDF from one crush::uniform01 of `g`.
  template <class Engine>
  T sample(Engine& g) const { return quantile(*this, uniform01<T>(g)); }
};

/// Inverse CDF: max(0, mu + sigma Phi^-1(p)); 0 for every p <= Phi(-mu/sigma).
template <std::floating_point T>
T quantile(const rectified_normal<T>& d, T p) {
  return std::max(T(0), d.mu + d.sigma * detail::std_normal_quantile(p));
}
/// P(X <= x): 0 below 0, the flaw probability at 0, then the parent normal's CDF.
template <std::floating_point T>
T cdf(const rectified_normal<T>& d, T x) {
  return x < T(0) ? T(0) : detail::std_normal_cdf((x - d.mu) / d.sigma);
}
/// Mean: E[max(0, X)] = mu Phi(mu/sigma) + sigma phi(mu/sigma) (JKB 1994, 13.134 with the atom at 0).
template <std::floating_point T>
T mean(const rectified_normal<T>& d) {
  const T a = d.mu / d.sigma;
  return d.mu * detail::std_normal_cdf(a) + d.sigma * detail::std_normal_pdf(a);
}
/// Variance, from E[max(0, X)^2] = (mu^2 + sigma^2) Phi(a) + mu sigma phi(a), a = mu/sigma.
template <std::floating_point T>
T variance(const rectified_normal<T>& d) {
  const T a = d.mu / d.sigma;
  const T m2 = (d.mu * d.mu + d.sigma * d.sigma) * detail::std_normal_cdf(a) + d.mu * d.sigma * detail::std_normal_pdf(a);
  const T m = mean(d);
  return std::max(T(0), m2 - m * m);
}
/// The probability of a flaw (a zero strength): Phi(-mu/sigma).
template <std::floating_point T>
T flaw_probability(const rectified_normal<T>& d) {
  return detail::std_normal_cdf(-d.mu / d.sigma);
}

/// N(mu, sigma) conditioned on x >= lower: negative draws resampled instead of set to 0 (no
/// flaws). Drawn by the inverse CDF of the truncated law, one uniform per draw, not by rejection.
template <std::floating_point T>
struct truncated_normal {
  using value_type = T;  ///< the floating-point type of the values
  T mu;     ///< mean of the parent normal
  T sigma;  ///< standard deviation of the parent normal, > 0
  T lower;  ///< lower bound (0 for strengths)

  /// Throws invalid_argument unless mean and bound are finite, the standard deviation finite and
  /// > 0, and the parent normal has mass above the bound.
  truncated_normal(T mean_of_parent, T sd_of_parent, T lower_bound = T(0))
      : mu(mean_of_parent), sigma(sd_of_parent), lower(lower_bound) {
    require_finite("truncated normal mean", mu);
    require_positive("truncated normal standard deviation", sigma);
    require_finite("truncated normal lower bound", lower);
    if (!(detail::std_normal_sf((lower - mu) / sigma) > T(0)))
      throw invalid_argument(detail::cat("truncated normal: lower bound ", lower, " leaves no mass above it (mean ",
                                         mu, ", standard deviation ", sigma, ")"));
  }
  /// One draw by inverse CDF from one crush::uniform01 of `g`.
  template <class Engine>
  T sample(Engine& g) const { return quantile(*this, uniform01<T>(g)); }
};

/// Inverse CDF in survival form x = mu + sigma Q^-1((1 - p) Q(a)), Q = 1 - Phi, a = (lower - mu)/sigma:
/// exact in the upper tail, where a high bound puts all the mass.
template <std::floating_point T>
T quantile(const truncated_normal<T>& d, T p) {
  const T a = (d.lower - d.mu) / d.sigma;
  const T q = (T(1) - p) * detail::std_normal_sf(a);
  return std::max(d.lower, d.mu + d.sigma * detail::std_normal_isf(q));
}
/// P(X <= x): 0 at and below the bound, 1 - Q((x - mu)/sigma) / Q(a) above it.
template <std::floating_point T>
T cdf(const truncated_normal<T>& d, T x) {
  if (x <= d.lower) return T(0);
  const T a = (d.lower - d.mu) / d.sigma;
  return T(1) - detail::std_normal_sf((x - d.mu) / d.sigma) / detail::std_normal_sf(a);
}
/// Mean, JKB (1994) 13.134: mu + sigma lambda(a), lambda = phi(a) / Q(a).
template <std::floating_point T>
T mean(const truncated_normal<T>& d) {
  const T a = (d.lower - d.mu) / d.sigma;
  return d.mu + d.sigma * detail::std_normal_pdf(a) / detail::std_normal_sf(a);
}
/// Variance, JKB (1994) 13.135: sigma^2 (1 + a lambda - lambda^2).
template <std::floating_point T>
T variance(const truncated_normal<T>& d) {
  const T a = (d.lower - d.mu) / d.sigma;
  const T l = detail::std_normal_pdf(a) / detail::std_normal_sf(a);
  return d.sigma * d.sigma * std::max(T(0), T(1) + a * l - l * l);
}

/// Two-parameter Weibull: F(x) = 1 - exp(-(x/scale)^shape).
template <std::floating_point T>
struct weibull {
  using value_type = T;  ///< the floating-point type of the values
  T shape;  ///< m > 0
  T scale;  ///< lambda > 0

  /// Throws invalid_argument unless shape and scale are finite and > 0.
  weibull(T shape_m, T scale_lambda) : shape(shape_m), scale(scale_lambda) {
    require_positive("Weibull shape", shape);
    require_positive("Weibull scale", scale);
  }
  /// One draw by inverse CDF from one crush::uniform01 of `g`.
  template <class Engine>
  T sample(Engine& g) const { return quantile(*this, uniform01<T>(g)); }
};

/// Inverse CDF: scale (-ln(1 - p))^(1/shape).
template <std::floating_point T>
T quantile(const weibull<T>& d, T p) {
  return d.scale * std::pow(-std::log1p(-p), T(1) / d.shape);
}
/// P(X <= x) = 1 - exp(-(x/scale)^shape); 0 for x <= 0.
template <std::floating_point T>
T cdf(const weibull<T>& d, T x) {
  return x <= T(0) ? T(0) : -std::expm1(-std::pow(x / d.scale, d.shape));
}
/// Mean: scale Gamma(1 + 1/shape).
template <std::floating_point T>
T mean(const weibull<T>& d) {
  return d.scale * std::tgamma(T(1) + T(1) / d.shape);
}
/// Variance: scale^2 (Gamma(1 + 2/shape) - Gamma(1 + 1/shape)^2).
template <std::floating_point T>
T variance(const weibull<T>& d) {
  const T g1 = std::tgamma(T(1) + T(1) / d.shape), g2 = std::tgamma(T(1) + T(2) / d.shape);
  return d.scale * d.scale * std::max(T(0), g2 - g1 * g1);
}

/// Uniform on [lower, upper].
template <std::floating_point T>
struct uniform {
  using value_type = T;  ///< the floating-point type of the values
  /// \var lower
  /// Lower bound.
  T lower, upper;  ///< upper bound, > lower

  /// Throws invalid_argument unless both bounds are finite and hi > lo.
  uniform(T lo, T hi) : lower(lo), upper(hi) {
    require_finite("uniform lower bound", lower);
    require_finite("uniform upper bound", upper);
    if (!(upper > lower))
      throw invalid_argument(detail::cat("uniform: upper bound must be > lower bound ", lower, ", got ", upper));
  }
  /// One draw by inverse CDF from one crush::uniform01 of `g`.
  template <class Engine>
  T sample(Engine& g) const { return quantile(*this, uniform01<T>(g)); }
};

/// Inverse CDF: lower + (upper - lower) p.
template <std::floating_point T>
T quantile(const uniform<T>& d, T p) { return d.lower + (d.upper - d.lower) * p; }
/// P(X <= x), clamped to [0, 1].
template <std::floating_point T>
T cdf(const uniform<T>& d, T x) { return std::clamp((x - d.lower) / (d.upper - d.lower), T(0), T(1)); }
/// Mean: (lower + upper) / 2.
template <std::floating_point T>
T mean(const uniform<T>& d) { return (d.lower + d.upper) / T(2); }
/// Variance: (upper - lower)^2 / 12.
template <std::floating_point T>
T variance(const uniform<T>& d) { return (d.upper - d.lower) * (d.upper - d.lower) / T(12); }

/// Every bond equally strong (Wang & Arson 2016; flaws by omission, McDowell & Harireche 2002).
/// A draw still consumes one uniform, so that every shipped law advances a stream alike.
template <std::floating_point T>
struct constant {
  using value_type = T;  ///< the floating-point type of the values
  T value;  ///< the strength of every bond (Pa or N)

  /// Throws invalid_argument unless `v` is finite.
  explicit constant(T v) : value(v) { require_finite("constant strength", value); }
  /// Returns `value`, after consuming one crush::uniform01 of `g`.
  template <class Engine>
  T sample(Engine& g) const {
    (void)uniform01<T>(g);
    return value;
  }
};

/// Inverse CDF: `value` for every p.
template <std::floating_point T>
T quantile(const constant<T>& d, T) { return d.value; }
/// P(X <= x): 0 below `value`, 1 from it on.
template <std::floating_point T>
T cdf(const constant<T>& d, T x) { return x < d.value ? T(0) : T(1); }
/// Mean: `value`.
template <std::floating_point T>
T mean(const constant<T>& d) { return d.value; }
/// Variance: 0.
template <std::floating_point T>
T variance(const constant<T>&) { return T(0); }

/// Lognormal: ln X ~ N(mu, sigma).
template <std::floating_point T>
struct lognormal {
  using value_type = T;  ///< the floating-point type of the values
  T mu;     ///< mean of ln X
  T sigma;  ///< standard deviation of ln X, > 0

  /// From the mean and standard deviation of ln X; throws invalid_argument unless mean_log is
  /// finite and sd_log finite and > 0.
  lognormal(T mean_log, T sd_log) : mu(mean_log), sigma(sd_log) {
    require_finite("lognormal log-mean", mu);
    require_positive("lognormal log-standard deviation", sigma);
  }
  /// The lognormal with mean m and standard deviation s: sigma^2 = ln(1 + s^2/m^2), mu = ln m - sigma^2/2.
  static lognormal from_mean_sd(T m, T s) {
    require_positive("lognormal mean", m);
    require_positive("lognormal standard deviation", s);
    const T v = std::log1p((s / m) * (s / m));
    return lognormal(std::log(m) - v / T(2), std::sqrt(v));
  }
  /// One draw by inverse CDF from one crush::uniform01 of `g`.
  template <class Engine>
  T sample(Engine& g) const { return quantile(*this, uniform01<T>(g)); }
};

/// Inverse CDF: exp(mu + sigma Phi^-1(p)).
template <std::floating_point T>
T quantile(const lognormal<T>& d, T p) { return std::exp(d.mu + d.sigma * detail::std_normal_quantile(p)); }
/// P(X <= x) = Phi((ln x - mu) / sigma); 0 for x <= 0.
template <std::floating_point T>
T cdf(const lognormal<T>& d, T x) {
  return x <= T(0) ? T(0) : detail::std_normal_cdf((std::log(x) - d.mu) / d.sigma);
}
/// Mean: exp(mu + sigma^2 / 2).
template <std::floating_point T>
T mean(const lognormal<T>& d) { return std::exp(d.mu + d.sigma * d.sigma / T(2)); }
/// Variance: (exp(sigma^2) - 1) exp(2 mu + sigma^2).
template <std::floating_point T>
T variance(const lognormal<T>& d) {
  return std::expm1(d.sigma * d.sigma) * std::exp(T(2) * d.mu + d.sigma * d.sigma);
}

}  // namespace crush
