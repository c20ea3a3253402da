// 03_bond_strengths: the random bond strengths of a test, the flaws, and a bond-strength law of
// your own.
//
// Usage: example_03_bond_strengths
// Writes bond_strengths.csv (bond, normal_N, shear_N of one test of the paper's particle).
//
// The paper draws a cohesion C ~ N(Av, SD) per bond and sets negative draws to 0 (a flaw); the
// bond breaks at the force C min(R1, R2)^2 (YADE's area rule, no pi). crush calls this law
// crush::rectified_normal. Any type that satisfies crush::StrengthDistribution can replace it:
//   value_type, d.sample(engine), and free functions cdf(d, x) and mean(d) found by ADL
//   (plus quantile(d, p) for QuantileDistribution, which the one-draw mode needs).
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>
#include <crush/io/agglomerate_csv.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

namespace my {

/// A law of our own: a flaw with probability q, otherwise a Weibull strength of modulus k and
/// scale lambda (Pa). F(x) = q + (1 - q)(1 - exp(-(x/lambda)^k)) for x >= 0.
template <std::floating_point T>
struct flawed_weibull {
  using value_type = T;
  T q, k, lambda;
  // Inverse CDF of one crush::uniform01 draw: the same numbers on every platform.
  template <class Engine>
  T sample(Engine& g) const { return quantile(*this, crush::uniform01<T>(g)); }
};
template <std::floating_point T>
T quantile(const flawed_weibull<T>& d, T p) {
  if (p <= d.q) return T(0);
  return d.lambda * std::pow(-std::log1p(-(p - d.q) / (T(1) - d.q)), T(1) / d.k);
}
template <std::floating_point T>
T cdf(const flawed_weibull<T>& d, T x) {
  return x < T(0) ? T(0) : d.q + (T(1) - d.q) * -std::expm1(-std::pow(x / d.lambda, d.k));
}
template <std::floating_point T>
T mean(const flawed_weibull<T>& d) {  // (1 - q) lambda Gamma(1 + 1/k)
  return (T(1) - d.q) * d.lambda * std::tgamma(T(1) + T(1) / d.k);
}

}  // namespace my

// The concepts are checked at compile time: a missing function is a readable error here.
static_assert(crush::StrengthDistribution<my::flawed_weibull<double>>);
static_assert(crush::QuantileDistribution<my::flawed_weibull<double>>);

int main() try {
  using T = double;
  // The paper's particle (example 02 explains these lines).
  crush::packing_options<T> opt;
  opt.count = 500;
  opt.radius = T(0.03e-3);
  crush::agglomerate<T> grain = crush::pack(crush::sphere_shape<T>(T(0.6e-3)), opt).grain;
  crush::detect_bonds(grain, crush::bond_rule<T>::interaction_factor(T(1.1)));
  const std::size_t nb = grain.bond_count();

  // 1. The paper's law: Av = 500 kPa, SD = 700 kPa. A flaw has probability Phi(-Av/SD).
  const crush::rectified_normal<T> paper(T(500e3), T(700e3));
  const T q = crush::flaw_probability(paper);
  std::printf("rectified N(500 kPa, 700 kPa): flaw probability %.4f, mean cohesion %.4g Pa\n", q, crush::mean(paper));

  // 2. One test's strengths: each test has its own seed stream (campaigns use make_stream(seed, k)).
  crush::random_engine engine = crush::make_stream(/*master seed=*/1, /*test=*/0);
  const crush::bond_strengths<T> s = crush::sample_bond_strengths(grain, paper, paper, engine);
  std::size_t flaws_n = 0, flaws_either = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    flaws_n += s.normal[b] == T(0);
    flaws_either += s.normal[b] == T(0) || s.shear[b] == T(0);
  }
  // Under YADE's tension-or-shear rule a bond is a flaw when either strength is 0.
  std::printf("one test: %zu bonds, %zu with a zero tensile strength (%.3f), %zu with a zero in either "
              "(%.3f; expected 1-(1-q)^2 = %.3f)\n",
              nb, flaws_n, double(flaws_n) / double(nb), flaws_either, double(flaws_either) / double(nb),
              1 - (1 - q) * (1 - q));
  crush::io::write_bonds_csv("bond_strengths.csv", grain, &s);

  // Check against the law: the count of flaws is Binomial(nb, q); 4 standard deviations
  // sqrt(nb q (1-q)) (= 4 x 16.2 for nb = 1446) is exceeded with probability 6e-5.
  const T sd = std::sqrt(T(nb) * q * (1 - q));
  bool ok = std::abs(T(flaws_n) - T(nb) * q) <= 4 * sd;

  // 3. The one-draw mode: one uniform per bond for both strengths (a weak bond is weak in both).
  crush::random_engine e2 = crush::make_stream(1, 0);
  const auto s1 = crush::sample_bond_strengths(grain, paper, paper, e2, crush::strength_draw::one_draw);
  std::printf("one-draw mode: normal == shear for every bond: %s\n",
              std::equal(s1.normal.begin(), s1.normal.end(), s1.shear.begin()) ? "yes" : "no");

  // 4. Our own law, with the same flaw probability as the paper's and about the same mean.
  const my::flawed_weibull<T> mine{q, T(1.5), T(800e3)};
  // The draws are cohesions (Pa) times YADE's area min(R1, R2)^2; pass crush::force_units{} as
  // the last argument for a law whose values are already forces (N), crush::disc_area{} for pi r^2.
  crush::random_engine e3 = crush::make_stream(1, 0);
  const auto s3 = crush::sample_bond_strengths(grain, mine, mine, e3);
  T sum = 0;
  for (std::size_t b = 0; b < nb; ++b) sum += s3.normal[b] / crush::yade_bond_area(grain.radii[grain.bonds[b].i], grain.radii[grain.bonds[b].j]);
  const T sample_mean = sum / T(nb);
  std::printf("flawed Weibull (q = %.4f, k = 1.5, lambda = 800 kPa): mean %.4g Pa, sample mean over %zu bonds %.4g Pa\n",
              q, mean(mine), nb, sample_mean);
  // The sample mean of nb draws has standard deviation sqrt(Var/nb); Var = (1-q) lambda^2
  // Gamma(1+2/k) - mean^2. Again 4 standard deviations.
  const T m1 = mean(mine);
  const T var = (1 - q) * mine.lambda * mine.lambda * std::tgamma(1 + 2 / mine.k) - m1 * m1;
  ok = ok && std::abs(sample_mean - m1) <= 4 * std::sqrt(var / T(nb));
  // Any StrengthDistribution plugs into crush::run_campaign the same way (example 08).
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "03_bond_strengths: %s\n", e.what());
  return 1;
}
