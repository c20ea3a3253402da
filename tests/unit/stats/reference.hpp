// tests/unit/stats/reference.hpp: an independent Weibull maximum-likelihood implementation for
// known-answer tests: 50-digit arithmetic (boost::multiprecision::cpp_bin_float_50), no shifted
// logarithms (its exponent range makes x^m safe for any double), safeguarded Newton instead of
// TOMS 748. It shares no code with include/crush/stats.
#pragma once

#include <boost/multiprecision/cpp_bin_float.hpp>

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace reference {

using real = boost::multiprecision::cpp_bin_float_50;

struct fit {
  real m, sigma0, log_likelihood;
};

/// Weighted, censored MLE: maximises sum_f [ln v + ln m + (m-1) ln x - m ln s] - sum v (x/s)^m.
template <class T>
fit weibull_mle(const std::vector<T>& xs, const std::vector<bool>& censored = {},
                const std::vector<T>& weights = {}) {
  const std::size_t n = xs.size();
  std::vector<real> lx(n), v(n, real(1));
  std::vector<bool> fail(n, true);
  for (std::size_t i = 0; i < n; ++i) {
    lx[i] = log(real(xs[i]));  // real(xs[i]) is the exact value of the T input
    if (!weights.empty()) v[i] = real(weights[i]);
    if (!censored.empty()) fail[i] = !censored[i];
  }
  real mean_f = 0, r = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (fail[i]) mean_f += lx[i], r += 1;
  mean_f /= r;
  auto g = [&](const real& m, real* dg) {
    real s0 = 0, s1 = 0, s2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const real w = v[i] * exp(m * lx[i]);
      s0 += w, s1 += w * lx[i], s2 += w * lx[i] * lx[i];
    }
    if (dg) *dg = (s2 * s0 - s1 * s1) / (s0 * s0) + 1 / (m * m);
    return s1 / s0 - mean_f - 1 / m;
  };
  real lo = real(1e-6), hi = real(1);
  while (g(hi, nullptr) < 0) lo = hi, hi *= 2;
  while (g(lo, nullptr) > 0) lo /= 2;
  real m = (lo + hi) / 2;
  for (int it = 0; it < 400; ++it) {
    real dg;
    const real gm = g(m, &dg);
    if (gm < 0) lo = m; else hi = m;
    real next = m - gm / dg;
    if (!(next > lo && next < hi)) next = (lo + hi) / 2;  // Newton step left the bracket: bisect
    if (abs(next - m) < real(1e-45) * m) { m = next; break; }
    m = next;
  }
  real s0 = 0;
  for (std::size_t i = 0; i < n; ++i) s0 += v[i] * exp(m * lx[i]);
  const real sigma0 = exp(log(s0 / r) / m);
  real l = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (fail[i]) l += log(v[i]) + log(m) + (m - 1) * lx[i] - m * log(sigma0);
    l -= v[i] * exp(m * (lx[i] - log(sigma0)));
  }
  return {m, sigma0, l};
}

}  // namespace reference
