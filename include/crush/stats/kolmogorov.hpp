// crush/stats/kolmogorov.hpp: the distribution of the one-sample Kolmogorov–Smirnov statistic D_n.
// Marsaglia, Tsang & Wang (2003), J. Stat. Softw. 8(18), exact for finite n; Kolmogorov (1933) limit
// with Vrbik's (2018) finite-n correction (Pioneer J. Theor. Appl. Stat. 15:15) where the exact matrix is too large.
#pragma once

#include <crush/core/error.hpp>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace crush::stats {

/// P(K > x) for the Kolmogorov distribution, K = lim sqrt(n) D_n (Kolmogorov 1933):
/// 2 sum_{k>=1} (-1)^(k-1) exp(-2 k^2 x^2) for x >= 1, and for x < 1 the Jacobi-theta form
/// 1 - sqrt(2 pi)/x sum_{k>=1} exp(-(2k-1)^2 pi^2 / (8 x^2)), which converges fast there.
inline double kolmogorov_limit_survival(double x) noexcept {
  if (!(x > 0)) return 1.0;
  if (x < 1.0) {
    double s = 0;
    const double c = std::numbers::pi * std::numbers::pi / (8 * x * x);
    for (int k = 1; k <= 20; ++k) s += std::exp(-(2 * k - 1) * (2 * k - 1) * c);
    return 1.0 - std::sqrt(2 * std::numbers::pi) / x * s;
  }
  double s = 0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * x * x);
    s += (k % 2 ? term : -term);
    if (term < 1e-300) break;
  }
  return 2 * s;
}

namespace detail {

// C = A B for m x m row-major matrices.
inline void ks_multiply(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& c,
                        std::size_t m) {
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      double s = 0;
      for (std::size_t k = 0; k < m; ++k) s += a[i * m + k] * b[k * m + j];
      c[i * m + j] = s;
    }
}

// V = A^n with a decimal exponent carried separately (Marsaglia, Tsang & Wang 2003, mPower).
inline void ks_power(const std::vector<double>& a, int ea, std::vector<double>& v, int& ev, std::size_t m,
                     std::size_t n) {
  if (n == 1) {
    v = a;
    ev = ea;
    return;
  }
  ks_power(a, ea, v, ev, m, n / 2);
  std::vector<double> b(m * m);
  ks_multiply(v, v, b, m);
  int eb = 2 * ev;
  if (n % 2 == 0) {
    v = b;
    ev = eb;
  } else {
    ks_multiply(a, b, v, m);
    ev = ea + eb;
  }
  if (v[(m / 2) * m + m / 2] > 1e140) {
    for (double& x : v) x *= 1e-140;
    ev += 140;
  }
}

}  // namespace detail

/// The matrix order 2k - 1, k = floor(n d) + 1, that the exact algorithm needs (cost ~ order^3 log n).
inline std::size_t kolmogorov_smirnov_matrix_order(std::size_t n, double d) noexcept {
  return 2 * (static_cast<std::size_t>(static_cast<double>(n) * d) + 1) - 1;
}

/// P(D_n < d), exact: Marsaglia, Tsang & Wang (2003), their function K(n, d), including their
/// tail formula for n d^2 > 7.24 (or > 3.76 when n > 99), where it is accurate to 13-15 digits.
inline double kolmogorov_smirnov_cdf_exact(std::size_t n, double d) {
  if (n == 0) throw invalid_argument("Kolmogorov–Smirnov distribution needs n >= 1");
  const double nn = static_cast<double>(n);
  if (d <= 0.5 / nn) return 0.0;  // D_n >= 1/(2n) always
  if (d >= 1.0) return 1.0;
  const double s = d * d * nn;
  if (s > 7.24 || (s > 3.76 && n > 99))
    return 1 - 2 * std::exp(-(2.000071 + .331 / std::sqrt(nn) + 1.409 / nn) * s);
  const std::size_t k = static_cast<std::size_t>(nn * d) + 1;
  const std::size_t m = 2 * k - 1;
  const double h = static_cast<double>(k) - nn * d;
  std::vector<double> H(m * m), Q(m * m);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j) H[i * m + j] = (i + 1 >= j) ? 1.0 : 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    H[i * m] -= std::pow(h, static_cast<double>(i + 1));
    H[(m - 1) * m + i] -= std::pow(h, static_cast<double>(m - i));
  }
  H[(m - 1) * m] += (2 * h - 1 > 0 ? std::pow(2 * h - 1, static_cast<double>(m)) : 0.0);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j)
      if (i + 1 > j)
        for (std::size_t g = 1; g <= i + 1 - j; ++g) H[i * m + j] /= static_cast<double>(g);
  int eq = 0;
  detail::ks_power(H, 0, Q, eq, m, n);
  double v = Q[(k - 1) * m + k - 1];
  for (std::size_t i = 1; i <= n; ++i) {
    v = v * static_cast<double>(i) / nn;
    if (v < 1e-140) {
      v *= 1e140;
      eq -= 140;
    }
  }
  return v * std::pow(10.0, eq);
}

/// P(D_n >= d): the p-value of an observed D_n = d against a fully specified continuous F.
/// Exact (Marsaglia–Tsang–Wang) while the matrix order 2 floor(n d) + 1 is at most
/// `max_exact_order` (so always for n <= 100 at the default), and in the far tail; otherwise
/// Kolmogorov's limit at x + 1/(6 sqrt n) + (x - 1)/(4 n), x = sqrt(n) d (Vrbik 2018), whose
/// error for n >= 100 is below 2e-4 (measured against the exact values in
/// tests/unit/stats/test_goodness_of_fit.cpp; Stephens' (1970) (sqrt n + 0.12 + 0.11/sqrt n) d
/// is as good in the upper tail but errs by 1e-2 near p = 0.7).
inline double kolmogorov_smirnov_p_value(std::size_t n, double d, std::size_t max_exact_order = 201) {
  if (n == 0) throw invalid_argument("Kolmogorov–Smirnov p-value needs n >= 1");
  if (!(d >= 0 && d <= 1)) throw invalid_argument(crush::detail::cat("Kolmogorov–Smirnov D must be in [0, 1], got ", d));
  const double nn = static_cast<double>(n);
  if (kolmogorov_smirnov_matrix_order(n, d) <= max_exact_order || d * d * nn > 3.76) {
    const double p = 1.0 - kolmogorov_smirnov_cdf_exact(n, d);
    return p < 0 ? 0.0 : (p > 1 ? 1.0 : p);
  }
  const double r = std::sqrt(nn), x = r * d;
  return kolmogorov_limit_survival(x + 1 / (6 * r) + (x - 1) / (4 * nn));
}

}  // namespace crush::stats
