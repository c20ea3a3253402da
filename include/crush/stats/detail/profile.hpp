// crush/stats/detail/profile.hpp: the Weibull maximum-likelihood profile equation in m, solved in
// shifted logarithms with TOMS 748 (Alefeld, Potra & Shi 1995; Boost.Math toms748_solve).
// Equation: Cohen (1965), Technometrics 7:579; with censoring and weights, Lawless (2003) s. 5.2.
#pragma once

#include <crush/core/error.hpp>
#include <crush/stats/detail/numeric.hpp>

#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>

namespace crush::stats::detail {

/// The root of the profile equation and what the estimators derive from it.
template <std::floating_point T>
struct profile_solution {
  T m = T(0);               // the maximum-likelihood modulus
  T c = T(0);               // ln(sum_i v_i exp(m y_i) / r): ln sigma0 = ln x_max + c / m
  T t = T(0);               // the scaled root m s (s = -mean of y over the failures)
  std::size_t failures = 0; // r
  T sum_failure_y = T(0);   // sum of y over the failures
  int evaluations = 0;      // evaluations of the profile function (for the benchmarks)
};

/// Solves, for m > 0,
///   g(m) = sum_i v_i x_i^m ln x_i / sum_i v_i x_i^m - (1/r) sum_{failures} ln x_i - 1/m = 0,
/// the profile equation of the (weighted, right-censored) Weibull likelihood: sums over all values,
/// the mean over the r failures; weights v_i = (d_i/d0)^3 for the size-effect model (the paper's
/// Eq. 2), v_i = 1 otherwise. The data enter as y_i = ln(x_i / x_max) <= 0, so x^m = exp(m y) <= 1:
/// the ratio of sums is shift invariant and neither overflows nor underflows for any m.
///
/// g is increasing (its derivative is the weighted variance of ln x plus 1/m^2), so the root is
/// unique. In the scaled variable t = m s, s = -mean_f(y) > 0, G(t) = s g(t/s) is bracketed by
///   G(1) <= 0, since the weighted mean of y is <= 0 = max y, and
///   G(1 + V_below / (e V_top)) >= 0, since y e^{m y} >= -1/(e m) for every y < 0
/// (V_top, V_below: total weight of the values with y = 0 and y < 0). A moment estimate and
/// growing steps from it narrow that bracket before TOMS 748 refines it.
/// Preconditions (validate_sample checks them): some failure has y < 0; weights are finite.
template <std::floating_point T>
profile_solution<T> solve_profile(std::span<const T> y, std::span<const T> log_weights,
                                  std::span<const bool> censored) {
  const std::size_t n = y.size();
  const bool weighted = !log_weights.empty();
  const bool any_censored = !censored.empty();
  T lw_max = T(0);
  if (weighted) lw_max = *std::max_element(log_weights.begin(), log_weights.end());
  auto log_weight = [&](std::size_t i) { return weighted ? log_weights[i] - lw_max : T(0); };

  profile_solution<T> sol;
  neumaier_sum<T> sum_fy, v_top, v_below;
  for (std::size_t i = 0; i < n; ++i) {
    if (!any_censored || !censored[i]) {
      ++sol.failures;
      sum_fy.add(y[i]);
    }
    (y[i] == T(0) ? v_top : v_below).add(weighted ? std::exp(log_weight(i)) : T(1));
  }
  sol.sum_failure_y = sum_fy.value();
  const T s = -sol.sum_failure_y / static_cast<T>(sol.failures);
  if (!(s > T(0)) || !(v_top.value() > T(0)))
    throw numerical_error("Weibull profile equation: no scatter among the failures (validate the sample first)");

  // G(t) = (weighted mean of y at m = t/s) / s + 1 - 1/t.
  auto G = [&](T t) {
    ++sol.evaluations;
    const T m = t / s;
    neumaier_sum<T> sw, swy;
    if (weighted) {
      for (std::size_t i = 0; i < n; ++i) {
        const T w = std::exp(m * y[i] + log_weight(i));
        sw.add(w);
        swy.add(w * y[i]);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const T w = std::exp(m * y[i]);
        sw.add(w);
        swy.add(w * y[i]);
      }
    }
    return swy.value() / sw.value() / s + T(1) - T(1) / t;
  };

  const T t_hi = T(1) + v_below.value() / (std::numbers::e_v<T> * v_top.value());
  // Starting point: the moment estimate m ~ pi / (sqrt(6) sd(ln x)) (the log of a Weibull variate
  // is Gumbel with standard deviation pi / (sqrt 6 m)); then steps of growing size away from it
  // until G changes sign, never leaving the proven bracket [1, t_hi].
  neumaier_sum<T> ss;
  const T mean_fy = -s;
  for (std::size_t i = 0; i < n; ++i)
    if (!any_censored || !censored[i]) ss.add((y[i] - mean_fy) * (y[i] - mean_fy));
  const T sd = std::sqrt(ss.value() / static_cast<T>(sol.failures));
  T t0 = sd > T(0) ? std::numbers::pi_v<T> / (std::sqrt(T(6)) * sd) * s : T(2);
  if (!(t0 > T(1))) t0 = T(1);
  if (t0 > t_hi) t0 = t_hi;

  T t = t0;
  const T f0 = G(t0);
  T a = t0, b = t0, fa = f0, fb = f0;
  T factor = T(1.25);
  bool bracketed = false;
  if (f0 < T(0)) {
    while (b < t_hi) {  // root above t0
      a = b;
      fa = fb;
      b = std::min(b * factor, t_hi);
      fb = G(b);
      factor *= factor;
      if (fb >= T(0)) break;
    }
    if (fb > T(0)) bracketed = true;
    else t = b;  // G(t_hi) >= 0 in exact arithmetic: only rounding leaves it at 0 or below
  } else if (f0 > T(0)) {
    while (a > T(1)) {  // root below t0
      b = a;
      fb = fa;
      a = std::max(a / factor, T(1));
      fa = G(a);
      factor *= factor;
      if (fa <= T(0)) break;
    }
    if (fa < T(0)) bracketed = true;
    else t = a;  // G(1) <= 0 in exact arithmetic
  }
  if (bracketed) {
    if (fa == T(0)) {
      t = a;
    } else if (fb == T(0)) {
      t = b;
    } else {
      std::uintmax_t max_iter = 200;
      const auto r = boost::math::tools::toms748_solve(
          G, a, b, fa, fb, boost::math::tools::eps_tolerance<T>(std::numeric_limits<T>::digits - 3), max_iter);
      if (max_iter >= 200)
        throw numerical_error("Weibull profile equation: TOMS 748 did not converge in 200 iterations");
      t = r.first + (r.second - r.first) / T(2);
    }
  }
  sol.t = t;
  sol.m = t / s;

  neumaier_sum<T> sw;
  for (std::size_t i = 0; i < n; ++i) sw.add(std::exp(sol.m * y[i] + log_weight(i)));
  sol.c = std::log(sw.value() / static_cast<T>(sol.failures)) + lw_max;
  return sol;
}

}  // namespace crush::stats::detail
