// crush/stats/weibull_sample.hpp: Weibull variates by inverse CDF on crush::uniform01, so that a
// seed gives the same sample on every platform. Inverse of F(x) = 1 - exp(-(x/sigma0)^m).
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/stats/detail/numeric.hpp>

#include <cmath>
#include <concepts>
#include <span>

namespace crush::stats {

/// One variate of the standard Weibull law (m = 1, sigma0 = 1), the unit exponential: -ln u for
/// u uniform on (0, 1). Every other Weibull variate is sigma0 times its 1/m-th power.
template <std::floating_point T, class Engine>
T sample_standard_weibull(Engine& engine) {
  return -std::log(crush::uniform01<T>(engine));
}

namespace detail {
/// sample_weibull without the checks, for loops whose parameters were checked once.
template <std::floating_point T, class Engine>
T sample_weibull_unchecked(Engine& engine, T m, T sigma0) {
  return scale_by_exp(sigma0, std::log(sample_standard_weibull<T>(engine)) / m);
}
}  // namespace detail

/// One Weibull(m, sigma0) variate: sigma0 (-ln u)^(1/m), formed as sigma0 exp(ln(-ln u) / m) so
/// that a small m (a huge spread) gives the representable result without overflow in between.
/// Throws crush::invalid_argument unless m and sigma0 are finite and > 0.
template <std::floating_point T, class Engine>
T sample_weibull(Engine& engine, T m, T sigma0) {
  require_positive("Weibull modulus m", m);
  require_positive("Weibull sigma0", sigma0);
  return detail::sample_weibull_unchecked(engine, m, sigma0);
}

/// Fills `out` with Weibull(m, sigma0) variates.
template <std::floating_point T, class Engine>
void sample_weibull(Engine& engine, T m, T sigma0, std::span<T> out) {
  require_positive("Weibull modulus m", m);
  require_positive("Weibull sigma0", sigma0);
  for (T& v : out) v = detail::sample_weibull_unchecked(engine, m, sigma0);
}

}  // namespace crush::stats
