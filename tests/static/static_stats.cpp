// Static checks of the statistics: concepts, and every function template instantiated for
// float, double and long double (a template that does not compile for one of them fails here).
#include <crush/stats.hpp>

#include <array>
#include <span>
#include <vector>

namespace cs = crush::stats;

static_assert(cs::RealSample<std::vector<double>> && cs::RealSample<std::array<float, 3>> &&
              cs::RealSample<std::span<const long double>>);
static_assert(!cs::RealSample<std::vector<int>>);
static_assert(cs::ConvertibleSample<std::vector<double>> && !cs::ConvertibleSample<std::span<const double>>);
static_assert(cs::CensoringFlags<std::vector<bool>> && cs::CensoringFlags<std::array<bool, 2>>);
static_assert(cs::WeibullEstimator<cs::mle_estimator, double> && cs::WeibullEstimator<cs::ls_estimator, float>);
static_assert(!cs::WeibullEstimator<int, double>);
static_assert(cs::name(cs::plotting_position::median_rank) == "median-rank");
static_assert(cs::detail::weibull_tables::n_min == 2 && cs::detail::weibull_tables::n_max >= 120);

#define CRUSH_STATS_INSTANTIATE(T)                                                                             \
  template cs::weibull_fit<T> cs::fit_weibull_mle<T>(std::span<const T>);                                      \
  template cs::weibull_fit<T> cs::fit_weibull_mle<T>(std::span<const T>, std::span<const bool>);               \
  template cs::weibull_fit<T> cs::fit_weibull_ls<T>(std::span<const T>, std::span<const bool>,                 \
                                                    cs::plotting_position, cs::regression_direction);          \
  template T cs::unbiased_modulus<T>(const cs::weibull_fit<T>&);                                               \
  template cs::weibull_bounds<T> cs::confidence_bounds<T>(const cs::weibull_fit<T>&, T);                       \
  template cs::weibull_bounds<T> cs::wald_bounds<T>(std::span<const T>, std::span<const bool>,                 \
                                                    const cs::weibull_fit<T>&, T);                             \
  template cs::pivotal_factors<T> cs::pivotal_factors_for<T>(std::size_t, T);                                  \
  template std::size_t cs::required_sample_size<T>(T, T, std::size_t);                                        \
  template cs::bootstrap_bounds_result<T> cs::bootstrap_bounds<T, cs::mle_estimator>(                          \
      std::span<const T>, T, std::size_t, std::uint64_t, const cs::mle_estimator&);                            \
  template cs::bootstrap_bounds_result<T> cs::bootstrap_bounds<T, cs::ls_estimator>(                           \
      std::span<const T>, T, std::size_t, std::uint64_t, const cs::ls_estimator&);                             \
  template cs::bootstrap_p_values_result<T> cs::bootstrap_p_values<T, cs::mle_estimator>(                      \
      std::span<const T>, const cs::weibull_fit<T>&, std::size_t, std::uint64_t, const cs::mle_estimator&);    \
  template T cs::anderson_darling<T>(std::span<const T>, const cs::weibull_fit<T>&);                           \
  template cs::ks_result<T> cs::kolmogorov_smirnov<T>(std::span<const T>, const cs::weibull_fit<T>&);          \
  template std::vector<cs::survival_point<T>> cs::survival_table<T>(                                           \
      std::span<const T>, std::span<const bool>, const cs::weibull_fit<T>&, cs::plotting_position);            \
  template std::vector<std::pair<T, T>> cs::fitted_survival_curve<T>(const cs::weibull_fit<T>&, T, T,          \
                                                                     std::size_t);                             \
  template cs::weibull_fit<T> cs::fit_weibull_sizes<T>(std::span<const T>, std::span<const T>,                 \
                                                       std::span<const bool>, T);                              \
  template cs::size_effect_fit<T> cs::fit_size_effect<T>(std::span<const T>, std::span<const T>,               \
                                                         std::span<const bool>, T, T);                         \
  template cs::running_fit_result<T> cs::running_fit<T>(std::span<const T>, std::size_t, T);                   \
  template T cs::weibull_survival<T>(const cs::weibull_fit<T>&, T);                                            \
  template T cs::weibull_cdf<T>(const cs::weibull_fit<T>&, T);                                                 \
  template T cs::weibull_quantile<T>(const cs::weibull_fit<T>&, T);                                            \
  template T cs::sample_weibull<T, crush::random_engine>(crush::random_engine&, T, T);

CRUSH_STATS_INSTANTIATE(float)
CRUSH_STATS_INSTANTIATE(double)
CRUSH_STATS_INSTANTIATE(long double)

int main() { return 0; }
