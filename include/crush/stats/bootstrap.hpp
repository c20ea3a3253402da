// crush/stats/bootstrap.hpp: seeded parametric bootstrap of a Weibull estimator: confidence bounds
// from bootstrapped pivots, and goodness-of-fit p-values with re-estimated parameters.
// Efron & Tibshirani (1993) ch. 6; pivots of Thoman, Bain & Antle (1969); Stute et al. (1993).
#pragma once

#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/concepts.hpp>
#include <crush/stats/goodness_of_fit.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_fit.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace crush::stats {

/// Bootstrap bounds, with the bootstrap estimate of the unbiasing factor b(n) = 1/E*[m*/m].
template <std::floating_point T>
struct bootstrap_bounds_result : weibull_bounds<T> {
  T bias_factor = T(0);      ///< 1 / mean of m*/m over the resamples: b(n) for this estimator
  std::size_t resamples = 0;  ///< B, the number of simulated samples
  std::uint64_t seed = 0;     ///< the seed of the resample streams (crush::make_stream(seed, k))
};

/// Bootstrap p-values of the fit-quality statistics, parameters re-estimated on every resample.
template <std::floating_point T>
struct bootstrap_p_values_result {
  T anderson_darling = T(0);     ///< A^2 of the data
  T ks_statistic = T(0);         ///< D of the data
  T anderson_darling_p = T(0);   ///< (1 + #{A*^2 >= A^2}) / (B + 1)
  T ks_p = T(0);                 ///< (1 + #{D* >= D}) / (B + 1)
  std::size_t resamples = 0;     ///< B, the number of simulated samples
  std::uint64_t seed = 0;        ///< the seed of the resample streams (crush::make_stream(seed, k))
};

namespace detail {

/// Resample k: n standard Weibull variates (m = sigma0 = 1) by inverse CDF from stream (seed, k).
/// Every estimator here is equivariant under x -> a x^b, so simulating the standard law and
/// reading m* and m* ln sigma0* as the pivots m_hat/m and m_hat ln(sigma0_hat/sigma0) is the
/// same as simulating Weibull(m_hat, sigma0_hat), and it cannot overflow for any m_hat.
template <std::floating_point T>
void standard_resample(std::uint64_t seed, std::size_t k, std::vector<T>& x) {
  auto engine = crush::make_stream(seed, static_cast<std::uint64_t>(k));
  for (T& v : x) v = sample_standard_weibull<T>(engine);
}

template <std::floating_point T, class E>
weibull_fit<T> fit_with(const E& estimator, std::span<const T> x, std::vector<T>& work) {
  if constexpr (std::is_same_v<E, mle_estimator>)
    return fit_weibull_mle_into(x, std::span<const bool>{}, work);  // no allocation per resample
  else
    return estimator(x);
}

/// Type-7 quantile of v (reordered).
template <std::floating_point T>
T sample_quantile(std::vector<T>& v, T p) {
  const T h = static_cast<T>(v.size() - 1) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const T a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const T b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo) + 1, v.end());
  return a + (h - static_cast<T>(lo)) * (b - a);
}

template <std::floating_point T>
void require_resamples(std::size_t resamples, T level) {
  if (!(level > T(0) && level < T(1)))
    throw invalid_argument(crush::detail::cat("confidence level must be in (0, 1), got ", level));
  if (resamples < 100)
    throw invalid_argument(crush::detail::cat("bootstrap needs at least 100 resamples, got ", resamples));
}

}  // namespace detail

/// Parametric-bootstrap bounds for a complete sample: the pivots q* = m*/m and
/// t* = m* ln(sigma0*/sigma0) of `resamples` simulated samples of size n replace the tables,
///   m_hat / q*_{(1+level)/2} <= m <= m_hat / q*_{(1-level)/2}, and likewise for sigma0;
/// so for the MLE this is the ASTM C1239 method with a Monte Carlo table of B samples made for
/// this n (any level, any estimator, no table limits). Deterministic for a seed: resample k uses
/// crush::make_stream(seed, k).
template <std::floating_point T, class E = mle_estimator>
  requires WeibullEstimator<E, T>
bootstrap_bounds_result<T> bootstrap_bounds(std::span<const T> x, T level = T(0.9), std::size_t resamples = 1000,
                                            std::uint64_t seed = 1, const E& estimator = E{}) {
  detail::require_resamples(resamples, level);
  std::vector<T> work;
  const weibull_fit<T> f = detail::fit_with(estimator, x, work);
  std::vector<T> xs(x.size()), q(resamples), t(resamples);
  detail::neumaier_sum<T> mean_q;
  for (std::size_t k = 0; k < resamples; ++k) {
    detail::standard_resample(seed, k, xs);
    const weibull_fit<T> g = detail::fit_with<T>(estimator, xs, work);
    q[k] = g.m;
    t[k] = g.m * std::log(g.sigma0);
    mean_q.add(g.m);
  }
  bootstrap_bounds_result<T> b;
  b.level = level;
  b.method = bounds_method::bootstrap;
  b.resamples = resamples;
  b.seed = seed;
  b.bias_factor = static_cast<T>(resamples) / mean_q.value();
  const T lo = (T(1) - level) / T(2), hi = (T(1) + level) / T(2);
  const T q_lo = detail::sample_quantile(q, lo), q_hi = detail::sample_quantile(q, hi);
  const T t_lo = detail::sample_quantile(t, lo), t_hi = detail::sample_quantile(t, hi);
  b.m_low = f.m / q_hi;
  b.m_high = f.m / q_lo;
  b.sigma0_low = detail::scale_by_exp(f.sigma0, -t_hi / f.m);
  b.sigma0_high = detail::scale_by_exp(f.sigma0, -t_lo / f.m);
  return b;
}

/// bootstrap_bounds of a sample held in any RealSample.
template <ConvertibleSample R, class E = mle_estimator>
  requires WeibullEstimator<E, sample_value_t<R>>
bootstrap_bounds_result<sample_value_t<R>> bootstrap_bounds(const R& x, sample_value_t<R> level = 0.9,
                                                            std::size_t resamples = 1000, std::uint64_t seed = 1,
                                                            const E& estimator = E{}) {
  return bootstrap_bounds(as_sample(x), level, resamples, seed, estimator);
}

/// Parametric-bootstrap p-values of A^2 and D for the composite hypothesis "the sample is
/// Weibull, parameters unknown": each resample is refitted and its statistics computed against
/// its own fit (Stute, Gonzalez Manteiga & Presedo Quindimil 1993). `fit` must be the
/// estimator's fit of x. These p-values are valid for fitted parameters; the Kolmogorov p-value
/// of kolmogorov_smirnov is not (it is conservative).
template <std::floating_point T, class E = mle_estimator>
  requires WeibullEstimator<E, T>
bootstrap_p_values_result<T> bootstrap_p_values(std::span<const T> x, const weibull_fit<T>& fit,
                                                std::size_t resamples = 1000, std::uint64_t seed = 1,
                                                const E& estimator = E{}) {
  detail::require_resamples(resamples, T(0.5));
  detail::require_complete(x, fit, "bootstrap_p_values");
  std::vector<T> lf, ls, work, xs(x.size());
  detail::sorted_log_probabilities(x, fit, lf, ls);
  bootstrap_p_values_result<T> r;
  r.anderson_darling = detail::anderson_darling_sorted<T>(lf, ls);
  r.ks_statistic = detail::ks_statistic_sorted<T>(lf);
  r.resamples = resamples;
  r.seed = seed;
  std::size_t ad_count = 0, ks_count = 0;
  for (std::size_t k = 0; k < resamples; ++k) {
    detail::standard_resample(seed, k, xs);
    const weibull_fit<T> g = detail::fit_with<T>(estimator, xs, work);
    detail::sorted_log_probabilities<T>(xs, g, lf, ls);
    if (detail::anderson_darling_sorted<T>(lf, ls) >= r.anderson_darling) ++ad_count;
    if (detail::ks_statistic_sorted<T>(lf) >= r.ks_statistic) ++ks_count;
  }
  const T b1 = static_cast<T>(resamples + 1);
  r.anderson_darling_p = static_cast<T>(ad_count + 1) / b1;
  r.ks_p = static_cast<T>(ks_count + 1) / b1;
  return r;
}

/// bootstrap_p_values of a sample held in any RealSample.
template <ConvertibleSample R, class E = mle_estimator>
  requires WeibullEstimator<E, sample_value_t<R>>
bootstrap_p_values_result<sample_value_t<R>> bootstrap_p_values(const R& x, const weibull_fit<sample_value_t<R>>& fit,
                                                                std::size_t resamples = 1000, std::uint64_t seed = 1,
                                                                const E& estimator = E{}) {
  return bootstrap_p_values(as_sample(x), fit, resamples, seed, estimator);
}

}  // namespace crush::stats
