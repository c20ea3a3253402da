// crush/stats/detail/numeric.hpp: numerical building blocks of the Weibull estimators.
// Neumaier (1974) compensated summation; logarithms of ratios exact by the Sterbenz (1974) lemma.
#pragma once

#include <cmath>
#include <concepts>
#include <limits>

namespace crush::stats::detail {

/// Kahan–Babuska–Neumaier compensated sum (Neumaier 1974, ZAMM 54:39). A float sum of 10^6
/// terms loses up to n eps ~ 6 % with plain accumulation; this keeps the error at O(eps) times
/// the sum of magnitudes, independently of n.
template <std::floating_point T>
struct neumaier_sum {
  T sum = T(0);
  T compensation = T(0);

  void add(T v) noexcept {
    const T t = sum + v;
    // An infinite sum (an infinite term, or an overflow) is the IEEE sum, inf or NaN: the
    // compensation would be inf - inf = NaN even where the plain sum is -inf (found by fuzz_weibull:
    // a log-likelihood with a survival term of -inf came out NaN).
    if (!std::isfinite(t)) {
      sum = t;
      compensation = T(0);
      return;
    }
    if (std::abs(sum) >= std::abs(v))
      compensation += (sum - t) + v;
    else
      compensation += (v - t) + sum;
    sum = t;
  }
  T value() const noexcept { return std::isfinite(sum) ? sum + compensation : sum; }
};

/// ln(x / x_max) for 0 < x <= x_max, to a few ulps over the whole range of T. For x >= x_max/2
/// the difference x - x_max is exact (Sterbenz lemma), so log1p sees an exact argument; below
/// that the ratio is formed once (one rounding, absolute error eps in the log) unless it would
/// underflow, and then |ln x - ln x_max| > 700 makes the rounding of the two logs negligible.
template <std::floating_point T>
T log_ratio(T x, T x_max) noexcept {
  if (x >= x_max / T(2)) return std::log1p((x - x_max) / x_max);
  const T r = x / x_max;
  if (r >= std::numeric_limits<T>::min()) return std::log(r);
  return std::log(x) - std::log(x_max);
}

/// x_max * exp(e) without an intermediate overflow or underflow when the product is
/// representable: exp(ln x_max + e) is the fallback, at a relative cost of |ln x_max| eps.
template <std::floating_point T>
T scale_by_exp(T x_max, T e) noexcept {
  const T f = std::exp(e);
  if (std::isfinite(f) && f >= std::numeric_limits<T>::min()) {
    const T out = x_max * f;
    if (std::isfinite(out) && out >= std::numeric_limits<T>::min()) return out;
  }
  return std::exp(std::log(x_max) + e);
}

}  // namespace crush::stats::detail
