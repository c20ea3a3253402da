// Tests of crush/stats/kolmogorov.hpp and goodness_of_fit.hpp: the KS distribution against closed
// forms, a published value and simulation; A^2 and D against direct formulas; the bootstrap p-values.
#include <crush/stats/bootstrap.hpp>
#include <crush/stats/goodness_of_fit.hpp>
#include <crush/stats/kolmogorov.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cs = crush::stats;

TEST_CASE("KS distribution: closed forms and the published example", "[stats][gof][ks]") {
  // n = 1: D = max(U, 1 - U), so P(D < d) = 2d - 1 on [1/2, 1].
  for (double d : {0.5, 0.6, 0.75, 0.9, 0.99}) CHECK(cs::kolmogorov_smirnov_cdf_exact(1, d) == Approx(2 * d - 1).margin(1e-14));
  // Marsaglia, Tsang & Wang (2003), section 4: K(10, 0.274) = 0.6284796154565043.
  CHECK(cs::kolmogorov_smirnov_cdf_exact(10, 0.274) == Approx(0.6284796154565043).epsilon(1e-12));
  // D_n >= 1/(2n) always; D_n < 1 always.
  CHECK(cs::kolmogorov_smirnov_p_value(20, 0.02) == 1.0);
  CHECK(cs::kolmogorov_smirnov_p_value(20, 1.0) == 0.0);
  // P(D_n >= d) <= 2 exp(-2 n d^2) (Dvoretzky–Kiefer–Wolfowitz with Massart's constant).
  for (std::size_t n : {5u, 30u, 200u, 5000u})
    for (double d : {0.05, 0.1, 0.2, 0.3})
      CHECK(cs::kolmogorov_smirnov_p_value(n, d) <= 2 * std::exp(-2.0 * static_cast<double>(n) * d * d) + 1e-12);
}

TEST_CASE("KS distribution: the corrected limit against the exact values for n >= 100", "[stats][gof][ks]") {
  // Where both can be computed, the approximation used beyond the exact range (Kolmogorov's limit
  // at x + 1/(6 sqrt n) + (x - 1)/(4n), Vrbik 2018) differs from the exact p-value by at most
  // 1.7e-4 for n >= 100 over x in [0.3, 2] (measured; 3e-4 leaves room), while the plain limit
  // K(x) errs by more than 1e-2 there.
  double worst = 0, worst_plain = 0;
  for (std::size_t n : {100u, 150u, 400u, 1000u})
    for (double x = 0.3; x < 2.0; x += 0.1) {
      const double r = std::sqrt(static_cast<double>(n)), d = x / r;
      if (cs::kolmogorov_smirnov_matrix_order(n, d) > 201) continue;
      const double exact = 1 - cs::kolmogorov_smirnov_cdf_exact(n, d);
      const double approx = cs::kolmogorov_limit_survival(x + 1 / (6 * r) + (x - 1) / (4 * static_cast<double>(n)));
      worst = std::max(worst, std::abs(exact - approx));
      worst_plain = std::max(worst_plain, std::abs(exact - cs::kolmogorov_limit_survival(x)));
    }
  CHECK(worst < 3e-4);
  CHECK(worst_plain > 1e-2);
  // Past the exact range the p-value is the corrected limit: n = 10^6, D = 0.001 (order 2001).
  CHECK(cs::kolmogorov_smirnov_p_value(1000000, 0.001) ==
        Approx(cs::kolmogorov_limit_survival(1.0 + 1.0 / 6000)).margin(1e-12));
  // The limit itself: P(K > 1.3581) = 0.05 (the classical 5 % critical value), both branches agree at x = 1.
  CHECK(cs::kolmogorov_limit_survival(1.3580986) == Approx(0.05).margin(1e-6));
  CHECK(cs::kolmogorov_limit_survival(1 - 1e-12) == Approx(cs::kolmogorov_limit_survival(1 + 1e-12)).margin(1e-9));
}

TEST_CASE("KS p-values of a fully specified law are uniform (simulation)", "[stats][gof][ks]") {
  // For data from the stated law, P(p <= a) = a (up to the discreteness of D_n, none here).
  // N samples: the count of p <= a is binomial; 4 sd bounds it.
#ifdef CRUSH_SANITIZED
  const std::size_t samples = 1000;
#else
  const std::size_t samples = 5000;
#endif
  cs::weibull_fit<double> law;
  law.n = 15;
  law.failures = 15;
  law.m = 2;
  law.sigma0 = 1;
  auto g = crush::make_stream(8, 8);
  std::size_t below10 = 0, below50 = 0;
  std::vector<double> x(15);
  for (std::size_t s = 0; s < samples; ++s) {
    for (double& v : x) v = cs::sample_weibull(g, 2.0, 1.0);
    const double p = cs::kolmogorov_smirnov(x, law).p_value;
    below10 += p <= 0.1;
    below50 += p <= 0.5;
  }
  const double nn = static_cast<double>(samples);
  CHECK(std::abs(static_cast<double>(below10) - 0.1 * nn) < 4 * std::sqrt(nn * 0.09));
  CHECK(std::abs(static_cast<double>(below50) - 0.5 * nn) < 4 * std::sqrt(nn * 0.25));
}

TEMPLATE_TEST_CASE("A^2 and D against direct formulas", "[stats][gof]", float, double, long double) {
  using T = TestType;
  const std::vector<T> x = {T(2.1), T(0.8), T(1.5), T(3.3), T(1.1), T(2.6), T(1.9), T(0.6), T(1.3), T(2.2)};
  const auto f = cs::fit_weibull_mle(x);
  std::vector<long double> F;
  for (T v : x) F.push_back(1 - std::exp(-std::pow(static_cast<long double>(v) / f.sigma0, static_cast<long double>(f.m))));
  std::sort(F.begin(), F.end());
  const std::size_t n = F.size();
  long double a2 = 0, d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    a2 += (2.0L * static_cast<long double>(i) + 1) * (std::log(F[i]) + std::log(1 - F[n - 1 - i]));
    d = std::max({d, static_cast<long double>(i + 1) / n - F[i], F[i] - static_cast<long double>(i) / n});
  }
  a2 = -static_cast<long double>(n) - a2 / static_cast<long double>(n);
  // Both are O(1) sums of n well-conditioned terms: 1000 eps of T covers the rounding.
  const long double tol = 1000 * std::numeric_limits<T>::epsilon();
  CHECK(std::abs(cs::anderson_darling(x, f) - a2) < tol);
  const auto ks = cs::kolmogorov_smirnov(x, f);
  CHECK(std::abs(ks.statistic - d) < tol);
  CHECK(ks.p_value == Approx(cs::kolmogorov_smirnov_p_value(n, static_cast<double>(ks.statistic))).epsilon(1e-6));
}

TEST_CASE("A^2 stays finite in the far tails", "[stats][gof][extremes]") {
  // A value far below sigma0 has F ~ (x/sigma0)^m underflowing: ln F is taken from the series.
  std::vector<double> x = {1e-200, 0.5, 0.9, 1.0, 1.1, 1.3, 1.6};
  const auto f = cs::fit_weibull_mle(x);
  const double a2 = cs::anderson_darling(x, f);
  CHECK(std::isfinite(a2));
  CHECK(a2 > 0);
}

TEST_CASE("fitted-parameter KS p-values are conservative; the bootstrap ones are not", "[stats][gof][bootstrap]") {
  // With m and sigma0 estimated, D is smaller than under a fixed law (Lilliefors 1967), so the
  // Kolmogorov p-value is rarely small: over N Weibull samples the share with p <= 0.1 falls far
  // below 0.1 (its binomial 4-sd band), which is why the bootstrap p-value exists.
#ifdef CRUSH_SANITIZED
  const std::size_t samples = 300;
  const std::size_t resamples = 100;
#else
  const std::size_t samples = 1000;
  const std::size_t resamples = 200;
#endif
  auto g = crush::make_stream(31, 31);
  std::size_t small_p = 0;
  std::vector<double> x(20);
  for (std::size_t s = 0; s < samples; ++s) {
    for (double& v : x) v = cs::sample_weibull(g, 3.0, 1.0);
    small_p += cs::kolmogorov_smirnov(x, cs::fit_weibull_mle(x)).p_value <= 0.1;
  }
  const double nn = static_cast<double>(samples);
  CHECK(static_cast<double>(small_p) < 0.1 * nn - 4 * std::sqrt(nn * 0.09));

  // Bootstrap p-values: Weibull data give a large p; a two-population mixture (strengths 1 and
  // 10, a factor the fit cannot bridge) gives p near 1/(B + 1).
  for (double& v : x) v = cs::sample_weibull(g, 3.0, 1.0);
  const auto fw = cs::fit_weibull_mle(x);
  const auto pw = cs::bootstrap_p_values(x, fw, resamples, 5);
  CHECK(pw.anderson_darling == Approx(cs::anderson_darling(x, fw)));
  CHECK(pw.ks_statistic == Approx(cs::kolmogorov_smirnov(x, fw).statistic));
  std::vector<double> mix(40);
  for (std::size_t i = 0; i < mix.size(); ++i) mix[i] = cs::sample_weibull(g, 20.0, i % 2 ? 1.0 : 10.0);
  const auto fm = cs::fit_weibull_mle(mix);
  const auto pm = cs::bootstrap_p_values(mix, fm, resamples, 5);
  CHECK(pm.anderson_darling_p < 0.02);
  CHECK(pm.ks_p < 0.02);
  CHECK(pw.anderson_darling_p > pm.anderson_darling_p);
  const auto again = cs::bootstrap_p_values(mix, fm, resamples, 5);
  CHECK(again.ks_p == pm.ks_p);
}

TEST_CASE("Stephens' points of the modified A^2 hold their level for fitted Weibull samples", "[stats][gof]") {
  // Under the Weibull hypothesis with m and sigma0 fitted, A* = A^2 (1 + 0.2/sqrt n) exceeds the
  // point of level alpha in a fraction alpha of samples (the distribution depends on n only: the
  // fit is equivariant, so m = 3, sigma0 = 1 loses nothing). Over N samples the count of
  // rejections is binomial(N, level): the checks allow 4 of its standard deviations, plus the
  // table's own error at finite n (its points are asymptotic; with Stephens' modification the
  // level at n = 50 is 5.36 % and 1.10 %, measured on 400 000 samples of seed (47, 3), 5.41 % on
  // other seeds): 0.5 and 0.2 percentage points, so a wrong point (0.637 or 0.877 for 0.757:
  // levels 10.6 % and 2.7 % on the same 400 000 samples) still fails. A missing modification
  // factor (1.028 at n = 50: levels 4.74 % and 0.93 % there) would pass here; the exact value of
  // anderson_darling_modified is checked below.
#ifdef CRUSH_SANITIZED
  const std::size_t samples = 2000;
#else
  const std::size_t samples = 20000;
#endif
  auto g = crush::make_stream(47, 3);
  std::vector<double> x(50);
  std::size_t over05 = 0, over01 = 0;
  const double point05 = cs::weibull_anderson_darling_point(0.05), point01 = cs::weibull_anderson_darling_point(0.01);
  for (std::size_t s = 0; s < samples; ++s) {
    for (double& v : x) v = cs::sample_weibull(g, 3.0, 1.0);
    const double a2 = cs::anderson_darling(x, cs::fit_weibull_mle(x));
    const double a = cs::anderson_darling_modified(a2, x.size());
    over05 += a > point05;
    over01 += a > point01;
    const auto verdict = cs::weibull_anderson_darling_test(a2, x.size());  // the same verdict, packaged
    if (verdict.rejected != (a > point05) || verdict.a_star != a) FAIL("verdict differs from A* > point at sample " << s);
  }
  const double nn = static_cast<double>(samples);
  CHECK(std::abs(static_cast<double>(over05) - 0.05 * nn) < 4 * std::sqrt(nn * 0.05 * 0.95) + 0.005 * nn);
  CHECK(std::abs(static_cast<double>(over01) - 0.01 * nn) < 4 * std::sqrt(nn * 0.01 * 0.99) + 0.002 * nn);

  // The points rise with the level's strictness; A* is A^2 scaled; bad input is named.
  CHECK(cs::weibull_anderson_darling_point(0.25) < cs::weibull_anderson_darling_point(0.1));
  CHECK(cs::weibull_anderson_darling_point(0.025) < cs::weibull_anderson_darling_point(0.01));
  CHECK(cs::anderson_darling_modified(1.0, 100) == Approx(1.02));
  CHECK_THROWS_WITH(cs::weibull_anderson_darling_point(0.2), Catch::Contains("got 0.2"));
  CHECK_THROWS_WITH(cs::anderson_darling_modified(1.0, 0), Catch::Contains("got 0"));
  CHECK_THROWS_WITH(cs::anderson_darling_modified(-1.0, 10), Catch::Contains("got -1"));
  CHECK_THROWS_WITH(cs::anderson_darling_modified(std::nan(""), 10), Catch::Contains("got nan"));
  // No A^2 (a censored sample) or no values: no verdict, no throw; an untabulated level is named.
  CHECK_FALSE(cs::weibull_anderson_darling_test(std::nan(""), 10).valid);
  CHECK_FALSE(cs::weibull_anderson_darling_test(1.0, 0).valid);
  CHECK(std::isnan(cs::weibull_anderson_darling_test(std::nan(""), 10).a_star));
  CHECK_FALSE(cs::weibull_anderson_darling_test(1.0, 100, 0.01).rejected);  // A* = 1.02 < 1.038
  CHECK(cs::weibull_anderson_darling_test(1.0, 100, 0.05).rejected);        // A* = 1.02 > 0.757
  CHECK_THROWS_WITH(cs::weibull_anderson_darling_test(1.0, 100, 0.2), Catch::Contains("got 0.2"));
}
