// crush/stats/size_effect.hpp: the Weibull size effect: per-size fits, the log–log slope of sigma0*
// against d compared with -3/m, and the joint fit of P_s = exp(-(d/d0)^3 (sigma/sigma0)^m) (the
// paper's Eq. 2; Weibull 1951; McDowell & Bolton 1998). From Eq. 2, sigma0*(d) = sigma0 (d/d0)^(-3/m).
#pragma once

#include <crush/core/error.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/detail/numeric.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_fit.hpp>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace crush::stats {

/// The fit of the values of one diameter.
template <std::floating_point T>
struct size_group {
  T diameter = T(0);            ///< unit of the input diameters (m)
  std::size_t n = 0;            ///< number of values (tests) at this diameter, censored ones included
  weibull_fit<T> fit;           ///< m and sigma0* of this size alone
  weibull_bounds<T> bounds;     ///< pivotal for complete samples, Wald with censoring
  T log_sigma0_se = T(0);       ///< standard error of ln sigma0* (observed information)
};

/// The size-effect analysis of strengths measured at several diameters.
template <std::floating_point T>
struct size_effect_fit {
  T level = T(0.9);  ///< confidence level of every bound
  T d0 = T(0);                       ///< reference diameter of the joint fit
  weibull_fit<T> joint;              ///< m and sigma0 at d0 of the paper's Eq. 2 (weights (d/d0)^3)
  weibull_bounds<T> joint_bounds;    ///< Wald, observed information of the weighted likelihood
  std::vector<size_group<T>> per_size;  ///< ascending diameter
  // Weighted least squares of ln sigma0* on ln d, weights 1/se(ln sigma0*)^2:
  /// \var slope
  /// Fitted slope of ln sigma0* against ln d.
  /// \var slope_se
  /// Standard error of `slope`.
  /// \var slope_low
  /// Lower bound of `slope` at `level` (normal quantile).
  T slope = T(0), slope_se = T(0), slope_low = T(0), slope_high = T(0);  ///< upper bound of `slope`
  // Eq. 2 predicts slope = -3/m; from the joint fit and its bounds:
  /// \var expected_slope
  /// -3/m of the joint fit: the slope that the Weibull size effect predicts.
  /// \var expected_slope_low
  /// -3/m_low, with m_low the lower bound of the joint m.
  T expected_slope = T(0), expected_slope_low = T(0), expected_slope_high = T(0);  ///< -3/m_high
  // Scatter of the per-size sigma0* about the line: chi^2 with k - 2 degrees of freedom
  // (NaN for two sizes, where the line passes through both points).
  T line_chi_squared = std::numeric_limits<T>::quiet_NaN();  ///< chi^2 of the per-size sigma0* about the line
  std::size_t line_dof = 0;  ///< its degrees of freedom, k - 2 for k diameters (0 for two)
  T line_p_value = std::numeric_limits<T>::quiet_NaN();  ///< P(chi^2_dof >= line_chi_squared); NaN for two
};

namespace detail {

template <std::floating_point T>
void validate_diameters(std::span<const T> diameter, std::span<const T> strength) {
  if (diameter.size() != strength.size())
    throw invalid_argument(crush::detail::cat("size effect: ", diameter.size(), " diameters but ", strength.size(),
                                              " strengths"));
  for (std::size_t i = 0; i < diameter.size(); ++i)
    if (!(std::isfinite(diameter[i]) && diameter[i] > T(0)))
      throw invalid_argument(crush::detail::cat("size effect: diameter ", i, " is ", diameter[i],
                                                ": a diameter must be finite and > 0"));
}

/// The distinct diameters, ascending.
template <std::floating_point T>
std::vector<T> distinct_diameters(std::span<const T> diameter) {
  std::vector<T> d(diameter.begin(), diameter.end());
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

}  // namespace detail

/// The default reference diameter: the tested diameter closest (in ln d) to the geometric mean
/// of the distinct diameters, so that d0 is a size that was tested and lies mid-range.
template <std::floating_point T>
T default_reference_diameter(std::span<const T> diameter) {
  const std::vector<T> d = detail::distinct_diameters(diameter);
  if (d.empty()) throw invalid_argument("size effect: no diameters");
  T mean_log = T(0);
  for (T v : d) mean_log += std::log(v);
  mean_log /= static_cast<T>(d.size());
  T best = d.front();
  for (T v : d)
    if (std::abs(std::log(v) - mean_log) < std::abs(std::log(best) - mean_log)) best = v;
  return best;
}

/// Joint maximum-likelihood fit of the paper's Eq. 2 over several sizes: each value's
/// contribution is weighted by v = (d/d0)^3, so the profile equation of mle.hpp holds with
/// weights, and sigma0^m = sum v x^m / r. d0 <= 0 picks default_reference_diameter.
template <std::floating_point T>
weibull_fit<T> fit_weibull_sizes(std::span<const T> diameter, std::span<const T> strength,
                                 std::span<const bool> censored = {}, T d0 = T(0)) {
  detail::validate_diameters(diameter, strength);
  const detail::sample_summary<T> s = detail::validate_sample(strength, censored, "Weibull size-effect fit");
  if (!(d0 > T(0))) d0 = default_reference_diameter(diameter);
  require_finite("reference diameter d0", d0);
  std::vector<T> y, lw(strength.size());
  detail::shifted_logs(strength, s.x_max, y);
  for (std::size_t i = 0; i < lw.size(); ++i) lw[i] = T(3) * std::log(diameter[i] / d0);
  return detail::mle_from_shifted_logs<T>(y, s.x_max, censored, lw);
}

/// The size-effect analysis: per-size fits and bounds, the slope of ln sigma0* against ln d with
/// bounds at `level` (weighted least squares; the per-size variances are treated as known, so
/// the bounds use the normal quantile), the joint fit of Eq. 2 with Wald bounds, and -3/m with
/// the bounds that the joint m bounds give it. Needs at least two distinct diameters.
template <std::floating_point T>
size_effect_fit<T> fit_size_effect(std::span<const T> diameter, std::span<const T> strength,
                                   std::span<const bool> censored = {}, T d0 = T(0), T level = T(0.9)) {
  detail::validate_diameters(diameter, strength);
  if (!censored.empty() && censored.size() != strength.size())
    throw invalid_argument(crush::detail::cat("size effect: ", strength.size(), " strengths but ", censored.size(),
                                              " censoring flags"));
  if (!(level > T(0) && level < T(1)))
    throw invalid_argument(crush::detail::cat("confidence level must be in (0, 1), got ", level));
  const std::vector<T> sizes = detail::distinct_diameters(diameter);
  if (sizes.size() < 2)
    throw invalid_argument(crush::detail::cat("size effect needs at least 2 distinct diameters, got ", sizes.size()));

  size_effect_fit<T> out;
  out.level = level;
  out.d0 = d0 > T(0) ? d0 : default_reference_diameter(diameter);
  const bool tabulated = std::any_of(supported_levels.begin(), supported_levels.end(),
                                     [&](double l) { return std::abs(l - static_cast<double>(level)) < 1e-6; });
  std::vector<T> xs;
  std::vector<char> cs;
  for (T d : sizes) {
    xs.clear();
    cs.clear();
    for (std::size_t i = 0; i < diameter.size(); ++i)
      if (diameter[i] == d) {
        xs.push_back(strength[i]);
        cs.push_back(!censored.empty() && censored[i]);
      }
    std::unique_ptr<bool[]> cflags = std::make_unique<bool[]>(cs.size());
    for (std::size_t i = 0; i < cs.size(); ++i) cflags[i] = cs[i] != 0;
    const std::span<const bool> cspan = censored.empty() ? std::span<const bool>{}
                                                         : std::span<const bool>(cflags.get(), cs.size());
    size_group<T> g;
    g.diameter = d;
    g.n = xs.size();
    try {
      g.fit = fit_weibull_mle<T>(xs, cspan);
    } catch (const invalid_argument& e) {
      throw invalid_argument(crush::detail::cat("diameter ", d, ": ", e.what()));
    }
    const weibull_covariance<T> c = observed_covariance<T>(xs, cspan, g.fit);
    g.log_sigma0_se = std::sqrt(c.var_log_sigma0);
    g.bounds = (g.fit.censored() == 0 && tabulated) ? confidence_bounds(g.fit, level)
                                                     : detail::wald_from_covariance(g.fit, c, level);
    out.per_size.push_back(g);
  }

  // Weighted least squares of Y = ln sigma0* on X = ln d.
  T sw = 0, swx = 0, swy = 0;
  for (const auto& g : out.per_size) {
    const T w = T(1) / (g.log_sigma0_se * g.log_sigma0_se);
    sw += w;
    swx += w * std::log(g.diameter);
    swy += w * std::log(g.fit.sigma0);
  }
  const T mx = swx / sw, my = swy / sw;
  T sxx = 0, sxy = 0;
  for (const auto& g : out.per_size) {
    const T w = T(1) / (g.log_sigma0_se * g.log_sigma0_se);
    const T dx = std::log(g.diameter) - mx;
    sxx += w * dx * dx;
    sxy += w * dx * (std::log(g.fit.sigma0) - my);
  }
  out.slope = sxy / sxx;
  out.slope_se = T(1) / std::sqrt(sxx);
  const T z = boost::math::quantile(boost::math::normal_distribution<T>(), (T(1) + level) / T(2));
  out.slope_low = out.slope - z * out.slope_se;
  out.slope_high = out.slope + z * out.slope_se;
  if (out.per_size.size() > 2) {
    T chi2 = 0;
    for (const auto& g : out.per_size) {
      const T w = T(1) / (g.log_sigma0_se * g.log_sigma0_se);
      const T r = std::log(g.fit.sigma0) - (my + out.slope * (std::log(g.diameter) - mx));
      chi2 += w * r * r;
    }
    out.line_chi_squared = chi2;
    out.line_dof = out.per_size.size() - 2;
    out.line_p_value =
        boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<T>(static_cast<T>(out.line_dof)), chi2));
  }

  out.joint = fit_weibull_sizes(diameter, strength, censored, out.d0);
  std::vector<T> lw(strength.size());
  for (std::size_t i = 0; i < lw.size(); ++i) lw[i] = T(3) * std::log(diameter[i] / out.d0);
  out.joint_bounds = detail::wald_from_covariance(out.joint, observed_covariance(strength, censored, out.joint,
                                                                                  std::span<const T>(lw)), level);
  out.expected_slope = T(-3) / out.joint.m;
  out.expected_slope_low = T(-3) / out.joint_bounds.m_low;
  out.expected_slope_high = T(-3) / out.joint_bounds.m_high;
  return out;
}

}  // namespace crush::stats
