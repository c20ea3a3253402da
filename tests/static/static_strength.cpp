// Static checks of crush/strength: every shipped distribution satisfies StrengthDistribution (and
// QuantileDistribution), for float, double and long double; the samplers are instantiated.
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#define CRUSH_CHECK_DISTRIBUTIONS(T)                                                              \
  static_assert(crush::QuantileDistribution<crush::rectified_normal<T>>);                          \
  static_assert(crush::QuantileDistribution<crush::truncated_normal<T>>);                          \
  static_assert(crush::QuantileDistribution<crush::weibull<T>>);                                   \
  static_assert(crush::QuantileDistribution<crush::uniform<T>>);                                   \
  static_assert(crush::QuantileDistribution<crush::constant<T>>);                                  \
  static_assert(crush::QuantileDistribution<crush::lognormal<T>>);                                 \
  template T crush::rectified_normal<T>::sample(crush::random_engine&) const;                      \
  template T crush::truncated_normal<T>::sample(crush::random_engine&) const;                      \
  template T crush::weibull<T>::sample(crush::random_engine&) const;                               \
  template T crush::uniform<T>::sample(crush::random_engine&) const;                               \
  template T crush::constant<T>::sample(crush::random_engine&) const;                              \
  template T crush::lognormal<T>::sample(crush::random_engine&) const;                             \
  template T crush::variance(const crush::rectified_normal<T>&);                                   \
  template T crush::variance(const crush::truncated_normal<T>&);                                   \
  template T crush::variance(const crush::weibull<T>&);                                            \
  template T crush::variance(const crush::lognormal<T>&);                                          \
  template void crush::sample_bond_strengths(const crush::agglomerate<T>&, const crush::rectified_normal<T>&, \
                                             const crush::rectified_normal<T>&, crush::random_engine&,       \
                                             crush::bond_strengths<T>&, crush::strength_draw, const crush::yade_area&); \
  template crush::bond_strengths<T> crush::strengths_from_cohesion(const crush::agglomerate<T>&, const std::vector<T>&, \
                                                                   const std::vector<T>&, const crush::yade_area&);

CRUSH_CHECK_DISTRIBUTIONS(float)
CRUSH_CHECK_DISTRIBUTIONS(double)
CRUSH_CHECK_DISTRIBUTIONS(long double)

// A type without cdf/mean is not a distribution (the compile-fail test shows the message).
struct not_a_distribution {
  using value_type = double;
  double sample(crush::random_engine&) const { return 1.0; }
};
static_assert(!crush::StrengthDistribution<not_a_distribution>);

int main() { return 0; }
