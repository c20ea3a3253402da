// crush/stats/bounds.hpp: unbiased Weibull modulus and two-sided confidence bounds for m and sigma0:
// pivotal quantities (ASTM C1239-13 s. 9, ISO 20501:2019, EN 843-5; Thoman, Bain & Antle 1969) and
// Wald intervals from the observed Fisher information (Lawless 2003, s. 5.2.2), on the log scale.
#pragma once

#include <crush/core/error.hpp>
#include <crush/stats/detail/numeric.hpp>
#include <crush/stats/detail/weibull_tables.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <boost/math/distributions/normal.hpp>

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <iterator>
#include <span>
#include <string_view>

namespace crush::stats {

/// How a set of bounds was obtained.
enum class bounds_method { pivotal, wald, bootstrap };

/// Short name for output: "pivotal", "wald" or "bootstrap".
inline constexpr std::string_view name(bounds_method v) noexcept {
  return v == bounds_method::pivotal ? "pivotal" : v == bounds_method::wald ? "wald" : "bootstrap";
}

/// Two-sided confidence bounds at `level` for the modulus and the characteristic strength.
template <std::floating_point T>
struct weibull_bounds {
  T level = T(0.9);  ///< two-sided confidence level, in (0, 1)
  /// \var m_low
  /// Lower bound of the Weibull modulus m.
  T m_low = T(0), m_high = T(0);  ///< upper bound of m
  /// \var sigma0_low
  /// Lower bound of sigma0, unit of the data.
  T sigma0_low = T(0), sigma0_high = T(0);  ///< upper bound of sigma0, unit of the data
  bounds_method method = bounds_method::pivotal;  ///< how the bounds were obtained
};

/// The pivotal-quantity factors for a complete sample of size n at a confidence level:
/// m_hat/m has quantiles q_low = q_{(1-level)/2} and q_high = q_{(1+level)/2}, and
/// m_hat ln(sigma0_hat/sigma0) has quantiles t_low and t_high; b makes b m_hat unbiased.
template <std::floating_point T>
struct pivotal_factors {
  std::size_t n = 0;  ///< sample size
  T level = T(0);     ///< two-sided confidence level (0.80, 0.90, 0.95 or 0.98)
  T b = T(0);  ///< 0 where it is not tabulated (n < 5: E[m_hat] is infinite for n = 2)
  /// \var q_low
  /// The (1-level)/2 quantile of m_hat/m.
  T q_low = T(0), q_high = T(0);  ///< the (1+level)/2 quantile of m_hat/m
  /// \var t_low
  /// The (1-level)/2 quantile of m_hat ln(sigma0_hat/sigma0).
  T t_low = T(0), t_high = T(0);  ///< the (1+level)/2 quantile of m_hat ln(sigma0_hat/sigma0)
  bool tabulated = true;  ///< false: n beyond the table, from the fitted asymptotic formulas
};

/// The confidence levels the tables support.
inline constexpr std::array<double, 4> supported_levels = {0.80, 0.90, 0.95, 0.98};

namespace detail {

/// Index of `level` in supported_levels; throws invalid_argument naming the supported ones.
template <std::floating_point T>
std::size_t level_index(T level) {
  for (std::size_t i = 0; i < supported_levels.size(); ++i)
    if (std::abs(static_cast<double>(level) - supported_levels[i]) < 1e-6) return i;
  throw invalid_argument(crush::detail::cat("confidence level ", level,
                                            " has no pivotal table: use 0.8, 0.9, 0.95 or 0.98 "
                                            "(or wald_bounds / bootstrap_bounds for any level)"));
}

namespace wt = weibull_tables;

// Leading terms of each factor as n -> infinity (Fisher information, Cornish–Fisher form): the
// tables are interpolated and extrapolated on what is left after removing them.
inline double q_lead(std::size_t k, double n) { return 1.0 + wt::z[k] * std::sqrt(wt::var_q / n); }
inline double t_lead(std::size_t k, double n) { return wt::z[k] * std::sqrt(wt::var_t / n); }

/// Factor k (0..7 for q, 8..15 for t, 16 for b) at n: the table row, linear interpolation of the
/// residual in 1/n between rows, or the asymptotic formula beyond the table.
inline double table_value(std::size_t k, std::size_t n_size, bool& tabulated) {
  const double n = static_cast<double>(n_size);
  auto lead = [&](double nn) { return k < 8 ? q_lead(k, nn) : k < 16 ? t_lead(k - 8, nn) : 1.0; };
  auto raw = [&](const wt::row& r) { return k < 8 ? r.q[k] : k < 16 ? r.t[k - 8] : r.b; };
  tabulated = n_size <= static_cast<std::size_t>(wt::n_max);
  if (!tabulated) {
    if (k < 8) return q_lead(k, n) + wt::q_coef[k][0] / n + wt::q_coef[k][1] / std::pow(n, 1.5);
    if (k < 16) return t_lead(k - 8, n) + wt::t_coef[k - 8][0] / n + wt::t_coef[k - 8][1] / std::pow(n, 1.5);
    return 1.0 + wt::b_coef[0] / n + wt::b_coef[1] / (n * n);
  }
  const wt::row* hi = std::begin(wt::rows);
  while (static_cast<std::size_t>(hi->n) < n_size) ++hi;
  if (static_cast<std::size_t>(hi->n) == n_size) return raw(*hi);
  const wt::row* lo = hi - 1;
  const double n0 = lo->n, n1 = hi->n;
  const double w = (1.0 / n - 1.0 / n0) / (1.0 / n1 - 1.0 / n0);
  const double r0 = raw(*lo) - lead(n0), r1 = raw(*hi) - lead(n1);
  return lead(n) + r0 + w * (r1 - r0);
}

}  // namespace detail

/// The pivotal factors for a complete sample of n >= 2 values at `level` (0.80, 0.90, 0.95, 0.98).
template <std::floating_point T>
pivotal_factors<T> pivotal_factors_for(std::size_t n, T level = T(0.9)) {
  if (n < static_cast<std::size_t>(detail::wt::n_min))
    throw invalid_argument(crush::detail::cat("pivotal factors need n >= 2, got ", n));
  const std::size_t li = detail::level_index(level);
  // probabilities = {0.01, 0.025, 0.05, 0.10, 0.90, 0.95, 0.975, 0.99}; levels {0.8, 0.9, 0.95, 0.98}
  const std::size_t k_low = 3 - li, k_high = 4 + li;
  pivotal_factors<T> p;
  p.n = n;
  p.level = level;
  bool tab = true;
  p.q_low = static_cast<T>(detail::table_value(k_low, n, tab));
  p.q_high = static_cast<T>(detail::table_value(k_high, n, tab));
  p.t_low = static_cast<T>(detail::table_value(8 + k_low, n, tab));
  p.t_high = static_cast<T>(detail::table_value(8 + k_high, n, tab));
  p.b = n >= static_cast<std::size_t>(detail::wt::b_n_min) ? static_cast<T>(detail::table_value(16, n, tab)) : T(0);
  p.tabulated = tab;
  return p;
}

namespace detail {

template <std::floating_point T>
void require_complete_mle(const weibull_fit<T>& f, std::string_view what) {
  if (f.method != fit_method::maximum_likelihood)
    throw invalid_argument(crush::detail::cat(what, " needs a maximum-likelihood fit: the tables are those of the "
                                              "MLE (for least squares use bootstrap_bounds with ls_estimator)"));
  if (f.censored() != 0)
    throw invalid_argument(crush::detail::cat(what, ": ", f.censored(),
                                              " censored values: the pivotal tables are for complete samples "
                                              "(use wald_bounds)"));
}

}  // namespace detail

/// The unbiased modulus b(n) m_hat (ASTM C1239 s. 9.3) of a complete maximum-likelihood fit.
/// b(n) is tabulated from n = 5: E[m_hat] is infinite for n = 2 and heavy-tailed up to n = 4.
template <std::floating_point T>
T unbiased_modulus(const weibull_fit<T>& f) {
  detail::require_complete_mle(f, "unbiased_modulus");
  if (f.n < static_cast<std::size_t>(detail::wt::b_n_min))
    throw invalid_argument(crush::detail::cat("unbiased_modulus needs n >= ", detail::wt::b_n_min, ", got ", f.n,
                                              " (E[m_hat] is infinite for n = 2)"));
  return pivotal_factors_for<T>(f.n, T(0.9)).b * f.m;
}

/// Confidence bounds from the pivotal quantities (ASTM C1239 s. 9.4): with q and t quantiles of
/// m_hat/m and m_hat ln(sigma0_hat/sigma0),
///   m_hat / q_high <= m <= m_hat / q_low,  sigma0_hat exp(-t_high/m_hat) <= sigma0 <= sigma0_hat exp(-t_low/m_hat).
/// Exact coverage (to the Monte Carlo accuracy of the tables) for a complete Weibull sample.
template <std::floating_point T>
weibull_bounds<T> confidence_bounds(const weibull_fit<T>& f, T level = T(0.9)) {
  detail::require_complete_mle(f, "confidence_bounds");
  const pivotal_factors<T> p = pivotal_factors_for<T>(f.n, level);
  weibull_bounds<T> b;
  b.level = level;
  b.method = bounds_method::pivotal;
  b.m_low = f.m / p.q_high;
  b.m_high = f.m / p.q_low;
  b.sigma0_low = detail::scale_by_exp(f.sigma0, -p.t_high / f.m);
  b.sigma0_high = detail::scale_by_exp(f.sigma0, -p.t_low / f.m);
  return b;
}

/// The covariance of (m_hat, ln sigma0_hat) from the observed information of a (censored) sample.
template <std::floating_point T>
struct weibull_covariance {
  T var_m = T(0);          ///< Var(m_hat)
  T var_log_sigma0 = T(0); ///< Var(ln sigma0_hat)
  T cov = T(0);            ///< Cov(m_hat, ln sigma0_hat)
};

/// Inverse of the observed information at (m, theta = ln sigma0), for a sample with optional
/// censoring and optional log-weights ln v_i (the size-effect model: v = (d/d0)^3). With
/// z_i = ln(x_i/sigma0) and e_i = v_i exp(m z_i) (Lawless 2003, s. 5.2.2, weighted),
/// -d2l/dm2 = r/m^2 + sum z^2 e, -d2l/dm dtheta = r - sum e - m sum z e, -d2l/dtheta2 = m^2 sum e.
template <std::floating_point T>
weibull_covariance<T> observed_covariance(std::span<const T> x, std::span<const bool> censored,
                                          const weibull_fit<T>& f, std::span<const T> log_weights = {}) {
  detail::neumaier_sum<T> se, sze, szze;
  std::size_t r = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const T mz = detail::weibull_exponent(x[i], f.m, f.sigma0);
    const T z = mz / f.m, e = std::exp(mz + (log_weights.empty() ? T(0) : log_weights[i]));
    se.add(e);
    sze.add(z * e);
    szze.add(z * z * e);
    if (censored.empty() || !censored[i]) ++r;
  }
  const T rr = static_cast<T>(r);
  const T jmm = rr / (f.m * f.m) + szze.value();
  const T jmt = rr - se.value() - f.m * sze.value();
  const T jtt = f.m * f.m * se.value();
  const T det = jmm * jtt - jmt * jmt;
  if (!(det > T(0)))
    throw numerical_error("Weibull observed information is not positive definite (is the fit a maximum?)");
  return {jtt / det, jmm / det, -jmt / det};
}

namespace detail {

/// Wald bounds from a covariance, on the log scale.
template <std::floating_point T>
weibull_bounds<T> wald_from_covariance(const weibull_fit<T>& f, const weibull_covariance<T>& c, T level) {
  if (!(level > T(0) && level < T(1)))
    throw invalid_argument(crush::detail::cat("confidence level must be in (0, 1), got ", level));
  const T z = boost::math::quantile(boost::math::normal_distribution<T>(), (T(1) + level) / T(2));
  weibull_bounds<T> b;
  b.level = level;
  b.method = bounds_method::wald;
  const T dm = z * std::sqrt(c.var_m) / f.m, ds = z * std::sqrt(c.var_log_sigma0);
  b.m_low = f.m * std::exp(-dm);
  b.m_high = f.m * std::exp(dm);
  b.sigma0_low = detail::scale_by_exp(f.sigma0, -ds);
  b.sigma0_high = detail::scale_by_exp(f.sigma0, ds);
  return b;
}

}  // namespace detail

/// Wald bounds at any level in (0, 1) from the observed information, on the log scale so that
/// both bounds are positive: m_hat exp(-+ z se(m_hat)/m_hat), sigma0_hat exp(-+ z se(ln sigma0_hat)).
/// Asymptotic: coverage below the nominal level for small n (see docs/weibull.md); valid with
/// censoring, where the pivotal tables are not.
template <std::floating_point T>
weibull_bounds<T> wald_bounds(std::span<const T> x, std::span<const bool> censored, const weibull_fit<T>& f,
                              T level = T(0.9)) {
  if (x.size() != f.n) throw invalid_argument(crush::detail::cat("wald_bounds: ", x.size(), " values for a fit of ", f.n));
  return detail::wald_from_covariance(f, observed_covariance(x, censored, f), level);
}

/// Wald bounds of a complete (uncensored) sample.
template <std::floating_point T>
weibull_bounds<T> wald_bounds(std::span<const T> x, const weibull_fit<T>& f, T level = T(0.9)) {
  return wald_bounds(x, std::span<const bool>{}, f, level);
}

/// Wald bounds of a complete sample held in any RealSample.
template <ConvertibleSample R>
weibull_bounds<sample_value_t<R>> wald_bounds(const R& x, const weibull_fit<sample_value_t<R>>& f,
                                              sample_value_t<R> level = sample_value_t<R>(0.9)) {
  return wald_bounds(as_sample(x), std::span<const bool>{}, f, level);
}

/// The number of tests for which the pivotal interval of m at `level` is no wider than
/// +-rel_half_width of m_hat in the geometric sense (m_hat/q_low <= (1 + w) m_hat and
/// m_hat/q_high >= m_hat / (1 + w)): a planning rule that needs no data.
template <std::floating_point T>
std::size_t required_sample_size(T rel_half_width, T level = T(0.9), std::size_t n_limit = 100000) {
  require_positive("relative half width", rel_half_width);
  for (std::size_t n = 2; n <= n_limit; n += (n < 200 ? 1 : n / 100)) {
    const pivotal_factors<T> p = pivotal_factors_for<T>(n, level);
    if (T(1) / p.q_low <= T(1) + rel_half_width && p.q_high <= T(1) + rel_half_width) return n;
  }
  throw invalid_argument(crush::detail::cat("required_sample_size: more than ", n_limit, " tests needed"));
}

}  // namespace crush::stats
