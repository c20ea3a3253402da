// Tests of crush/strength/distributions.hpp: each law against its CDF (one-sample Kolmogorov-
// Smirnov at a fixed seed), its mean and variance (tolerances from the central limit theorem),
// and the paper's flaw fraction Phi(-500/700) = 0.2375.
#include <crush/strength/distributions.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace {

constexpr std::size_t n_draws = 20000;
// Kolmogorov's limit distribution: P(sqrt(n) D > 1.949) = 0.001. For a law with an atom (the
// rectified normal at 0) the statistic is computed against the right-continuous CDF and is then
// stochastically smaller, so the same critical value is conservative.
const double ks_critical = 1.949 / std::sqrt(double(n_draws));

template <class D>
std::vector<double> draws(const D& d, std::uint64_t seed) {
  crush::random_engine g = crush::make_stream(seed, 0);
  std::vector<double> x(n_draws);
  for (auto& v : x) v = static_cast<double>(d.sample(g));
  return x;
}

template <class D>
double ks_statistic(const D& d, std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  double ks = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    // Ties (an atom) are one step of the empirical CDF: compare at the last of equal values.
    if (k + 1 < x.size() && x[k + 1] == x[k]) continue;
    using V = typename D::value_type;
    const V xv = static_cast<V>(x[k]);
    const double F = static_cast<double>(cdf(d, xv));
    // Just below x the empirical CDF is first/n and the true one its left limit F(x-).
    const double F_left = static_cast<double>(cdf(d, std::nextafter(xv, -std::numeric_limits<V>::infinity())));
    std::size_t first = k;
    while (first > 0 && x[first - 1] == x[k]) --first;
    ks = std::max({ks, double(k + 1) / n - F, F_left - double(first) / n});
  }
  return ks;
}

// Sample mean within 5 standard errors of mean(d), sample variance within 5 of its own standard
// error, sqrt((m4 - s^4) / n) (the CLT for the sample variance, m4 the fourth central moment,
// estimated from the sample). Five standard errors: a false alarm once in ~1.7 million.
template <class D>
void check_moments(const D& d, const std::vector<double>& x) {
  const double n = double(x.size());
  double m = 0;
  for (double v : x) m += v / n;
  double s2 = 0, m4 = 0;
  for (double v : x) {
    s2 += (v - m) * (v - m) / (n - 1);
    m4 += std::pow(v - m, 4) / n;
  }
  const double mu = static_cast<double>(mean(d)), var = static_cast<double>(variance(d));
  CHECK(std::abs(m - mu) <= 5 * std::sqrt(var / n) + 1e-12 * std::abs(mu));
  CHECK(std::abs(s2 - var) <= 5 * std::sqrt(std::max(0.0, m4 - s2 * s2) / n) + 1e-12 * var);
}

}  // namespace

TEMPLATE_TEST_CASE("distributions: KS against the CDF, mean and variance", "[strength]", float, double, long double) {
  using T = TestType;
  const crush::rectified_normal<T> rn(T(500e3), T(700e3));
  const crush::truncated_normal<T> tn(T(500e3), T(700e3), T(0));
  const crush::truncated_normal<T> tail(T(0), T(1), T(4));  // far in the upper tail
  const crush::weibull<T> wb(T(3.2), T(2e6));
  const crush::uniform<T> un(T(1), T(3));
  const crush::lognormal<T> ln = crush::lognormal<T>::from_mean_sd(T(500e3), T(300e3));
  SECTION("rectified normal") {
    const auto x = draws(rn, 1);
    CHECK(ks_statistic(rn, x) < ks_critical);
    check_moments(rn, x);
  }
  SECTION("truncated normal") {
    const auto x = draws(tn, 2);
    CHECK(ks_statistic(tn, x) < ks_critical);
    check_moments(tn, x);
    CHECK(*std::min_element(x.begin(), x.end()) >= 0.0);
    const auto y = draws(tail, 3);
    CHECK(ks_statistic(tail, y) < ks_critical);
    check_moments(tail, y);
  }
  SECTION("weibull") {
    const auto x = draws(wb, 4);
    CHECK(ks_statistic(wb, x) < ks_critical);
    check_moments(wb, x);
  }
  SECTION("uniform") {
    const auto x = draws(un, 5);
    CHECK(ks_statistic(un, x) < ks_critical);
    check_moments(un, x);
  }
  SECTION("lognormal") {
    const auto x = draws(ln, 6);
    CHECK(ks_statistic(ln, x) < ks_critical);
    check_moments(ln, x);
    CHECK(static_cast<double>(mean(ln)) == Approx(500e3).epsilon(1e-5));
    CHECK(static_cast<double>(variance(ln)) == Approx(300e3 * 300e3).epsilon(1e-4));
  }
  SECTION("constant") {
    const crush::constant<T> c(T(7));
    crush::random_engine g = crush::make_stream(7, 0), h = g;
    CHECK(c.sample(g) == T(7));
    (void)h();
    CHECK(g() == h());  // one uniform per draw, like every shipped law
    CHECK(cdf(c, T(6.9)) == T(0));
    CHECK(cdf(c, T(7)) == T(1));
    CHECK(variance(c) == T(0));
  }
}

TEST_CASE("rectified normal: the paper's flaw fraction Phi(-500/700) = 0.2375", "[strength]") {
  const crush::rectified_normal<double> d(500e3, 700e3);
  CHECK(crush::flaw_probability(d) == Approx(0.237525).epsilon(1e-5));
  CHECK(cdf(d, 0.0) == Approx(0.237525).epsilon(1e-5));
  CHECK(cdf(d, -1.0) == 0.0);
  const auto x = draws(d, 10);
  const double zeros = double(std::count(x.begin(), x.end(), 0.0)) / double(x.size());
  // Binomial proportion: standard error sqrt(p (1 - p) / n) = 0.0030; 5 of them.
  CHECK(std::abs(zeros - 0.237525) < 5 * std::sqrt(0.237525 * 0.762475 / double(n_draws)));
  // Two independent draws per bond (tension or shear, DESIGN.md 3.1): 1 - (1 - p)^2 = 0.418 flaws.
  CHECK(1 - std::pow(1 - crush::flaw_probability(d), 2) == Approx(0.4186).epsilon(1e-3));
  // Mean of max(0, X): mu Phi(mu/sigma) + sigma phi(mu/sigma) = 597.6 kPa (closed form).
  CHECK(mean(d) == Approx(500e3 * 0.7624747 + 700e3 * 0.3091154).epsilon(1e-6));
}

TEST_CASE("distributions: one uniform per draw, monotone quantiles, and parameter errors", "[strength]") {
  const crush::truncated_normal<double> tn(500e3, 700e3, 0.0);
  crush::random_engine g = crush::make_stream(3, 0), h = g;
  for (int k = 0; k < 100; ++k) (void)tn.sample(g);
  for (int k = 0; k < 100; ++k) (void)h();
  CHECK(g() == h());  // the truncated law costs one uniform, not a rejection loop
  double last = -1;
  for (double p : {1e-12, 1e-6, 0.1, 0.5, 0.9, 1 - 1e-9}) {
    const double q = quantile(tn, p);
    CHECK(q >= last);
    CHECK(cdf(tn, q) == Approx(p).margin(1e-9));
    last = q;
  }
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(crush::rectified_normal<double>(1.0, -2.0), Contains("standard deviation") && Contains("-2"));
  CHECK_THROWS_WITH(crush::weibull<double>(0.0, 1.0), Contains("Weibull shape") && Contains("0"));
  CHECK_THROWS_WITH(crush::uniform<double>(2.0, 1.0), Contains("upper bound") && Contains("1"));
  CHECK_THROWS_WITH(crush::truncated_normal<double>(0.0, 1.0, 50.0), Contains("no mass"));
  CHECK_THROWS_WITH(crush::lognormal<double>::from_mean_sd(-1.0, 1.0), Contains("lognormal mean"));
}
