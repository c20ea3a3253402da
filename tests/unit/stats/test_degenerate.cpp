// Tests of bad data: every degenerate input is an error naming the value (index and value) and
// why, never a number. Covers the estimators, bounds, fit quality and the size-effect fit.
#include <crush/stats.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <vector>

namespace cs = crush::stats;
using Catch::Matchers::Contains;

TEMPLATE_TEST_CASE("degenerate samples are errors that name the value", "[stats][errors]", float, double,
                   long double) {
  using T = TestType;
  using V = std::vector<T>;
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  for (int method = 0; method < 2; ++method) {
    auto fit = [method](const V& x) { return method == 0 ? cs::fit_weibull_mle(x) : cs::fit_weibull_ls(x); };
    CHECK_THROWS_AS(fit(V{}), crush::invalid_argument);
    CHECK_THROWS_WITH(fit(V{T(1.5)}), Contains("at least 2 values, got 1"));
    CHECK_THROWS_WITH(fit(V{T(1), T(0), T(2)}), Contains("value 1 is 0") && Contains("must be > 0"));
    CHECK_THROWS_WITH(fit(V{T(1), T(2), T(-1.5)}), Contains("value 2 is -1.5") && Contains("must be > 0"));
    CHECK_THROWS_WITH(fit(V{nan, T(2)}), Contains("value 0 is nan") && Contains("finite"));
    CHECK_THROWS_WITH(fit(V{T(1), inf}), Contains("value 1 is inf") && Contains("finite"));
    CHECK_THROWS_WITH(fit(V{T(3.25), T(3.25), T(3.25)}),
                      Contains("all 3 values equal 3.25") && Contains("infinite"));
  }
  const V x = {T(1), T(2), T(3)};
  const std::vector<bool> all = {true, true, true};
  CHECK_THROWS_WITH(cs::fit_weibull_mle(x, all), Contains("every one of the 3 values is censored"));
  // Failures all at the largest value, censored ones below: the likelihood has no maximum.
  CHECK_THROWS_WITH(cs::fit_weibull_mle(x, std::vector<bool>{true, true, false}),
                    Contains("every failure equals the largest value 3"));
  CHECK_THROWS_WITH(cs::fit_weibull_mle(x, std::vector<bool>{true, false}), Contains("3 values but 2 censoring flags"));
  // Least squares needs two distinct failures.
  CHECK_THROWS_WITH(cs::fit_weibull_ls(x, std::vector<bool>{false, true, true}),
                    Contains("at least 2 failures, got 1"));
}

// fuzz_weibull's find: 15 equal failures among censored values. The failures' mean log ratio
// rounds off the points, so S_XX was rounding noise > 0 and the slope came out at any size and
// sign (m <= 0 returned, not thrown); the points themselves have no scatter.
TEST_CASE("least squares: equal failures whose mean rounds off them are no scatter", "[stats][errors]") {
  std::vector<double> x = {3.4403005823267404e+161, 2.5526040828816283e+151, 6.091147821999244e+247,
                           3.7550427921348743e+199};
  std::vector<bool> censored(4, true);
  for (int i = 0; i < 15; ++i) x.push_back(4.034880275012215e+175), censored.push_back(false);
  x.push_back(6.518920448418425e+91), censored.push_back(true);
  for (const auto pos : {cs::plotting_position::hazen, cs::plotting_position::median_rank, cs::plotting_position::mean_rank})
    for (const auto dir : {cs::regression_direction::y_on_x, cs::regression_direction::x_on_y})
      CHECK_THROWS_WITH(cs::fit_weibull_ls(x, censored, pos, dir),
                        Contains("all 15 failures equal") && Contains("no scatter"));
}

TEST_CASE("bounds and fit quality refuse what they cannot do", "[stats][errors]") {
  const std::vector<double> x = {1.1, 2.3, 0.9, 1.7, 2.9, 1.4, 2.0};
  const auto f = cs::fit_weibull_mle(x);
  CHECK_THROWS_WITH(cs::confidence_bounds(f, 0.85), Contains("0.85") && Contains("0.8, 0.9, 0.95 or 0.98"));
  CHECK_THROWS_WITH(cs::wald_bounds(x, f, 1.0), Contains("(0, 1)"));
  CHECK_THROWS_WITH(cs::unbiased_modulus(cs::fit_weibull_mle(std::vector<double>{1, 2, 3})), Contains("n >= 5"));
  const auto ls = cs::fit_weibull_ls(x);
  CHECK_THROWS_WITH(cs::confidence_bounds(ls), Contains("maximum-likelihood"));
  CHECK_THROWS_WITH(cs::unbiased_modulus(ls), Contains("maximum-likelihood"));
  std::vector<bool> c(x.size(), false);
  c[2] = true;
  const auto fc = cs::fit_weibull_mle(x, c);
  CHECK_THROWS_WITH(cs::confidence_bounds(fc), Contains("censored") && Contains("wald_bounds"));
  CHECK_THROWS_WITH(cs::anderson_darling(x, fc), Contains("complete samples"));
  CHECK_THROWS_WITH(cs::kolmogorov_smirnov(std::vector<double>{1, 2}, f), Contains("2 values for a fit of 7"));
  CHECK_THROWS_WITH(cs::bootstrap_bounds(x, 0.9, 10), Contains("at least 100 resamples"));
  CHECK_THROWS_WITH(cs::running_fit(x, 1), Contains("every must be >= 2"));
  CHECK_THROWS_AS(cs::kolmogorov_smirnov_p_value(0, 0.5), crush::invalid_argument);
  CHECK_THROWS_AS(cs::kolmogorov_smirnov_p_value(10, 1.5), crush::invalid_argument);
}

TEST_CASE("size-effect errors name the diameter or the value", "[stats][errors][size]") {
  const std::vector<double> d = {1, 1, 1, 2, 2, 2};
  const std::vector<double> s = {3, 4, 5, 2, 2, 2};
  CHECK_THROWS_WITH(cs::fit_size_effect<double>(d, s), Contains("diameter 2") && Contains("all 3 values equal 2"));
  CHECK_THROWS_WITH(cs::fit_size_effect<double>(std::vector<double>{1, 1, 1}, std::vector<double>{1, 2, 3}),
                    Contains("at least 2 distinct diameters, got 1"));
  CHECK_THROWS_WITH(cs::fit_size_effect<double>(std::vector<double>{1, -2}, std::vector<double>{1, 2}),
                    Contains("diameter 1 is -2"));
  CHECK_THROWS_WITH(cs::fit_weibull_sizes<double>(std::vector<double>{1, 2}, std::vector<double>{1, 2, 3}),
                    Contains("2 diameters but 3 strengths"));
}
