// Tests of crush/stats/least_squares.hpp, survival.hpp and the plotting positions: exact answers
// on data placed on a Weibull line, a direct regression, Johnson's adjusted ranks by hand.
#include <crush/stats/least_squares.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/survival.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace cs = crush::stats;

namespace {

template <class T>
T position(std::size_t i, std::size_t n, cs::plotting_position p) {  // i 1-based
  const long double ii = static_cast<long double>(i), nn = static_cast<long double>(n);
  switch (p) {
    case cs::plotting_position::hazen: return static_cast<T>((ii - 0.5L) / nn);
    case cs::plotting_position::mean_rank: return static_cast<T>(ii / (nn + 1));
    case cs::plotting_position::median_rank: return static_cast<T>((ii - 0.3L) / (nn + 0.4L));
  }
  return 0;
}

}  // namespace

TEMPLATE_TEST_CASE("data on a Weibull line give its m and sigma0 exactly, R^2 = 1", "[stats][ls]", float, double,
                   long double) {
  using T = TestType;
  const long double m = 3.7L, s0 = 250e6L;
  for (auto pos : {cs::plotting_position::hazen, cs::plotting_position::mean_rank, cs::plotting_position::median_rank})
    for (auto dir : {cs::regression_direction::y_on_x, cs::regression_direction::x_on_y}) {
      // x_i = sigma0 (-ln(1 - F_i))^(1/m): the points lie on the line, in shuffled order.
      const std::size_t n = 12;
      std::vector<T> x;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = (k * 5) % n + 1;
        const long double f = position<long double>(i, n, pos);
        x.push_back(static_cast<T>(s0 * std::pow(-std::log1p(-f), 1 / m)));
      }
      const auto fit = cs::fit_weibull_ls(x, pos, dir);
      // The inputs are rounded to T: ln x moves by eps/2, the slope by a few eps relative.
      const T tol = T(100) * std::numeric_limits<T>::epsilon();
      CHECK(std::abs(fit.m / T(m) - 1) < tol);
      CHECK(std::abs(fit.sigma0 / T(s0) - 1) < tol);
      CHECK(std::abs(fit.r_squared - 1) < tol);
      CHECK(fit.method == cs::fit_method::least_squares);
      CHECK(fit.positions == pos);
      CHECK(fit.direction == dir);
    }
}

TEST_CASE("least squares matches a direct regression; the directions differ by R^2", "[stats][ls]") {
  const std::vector<double> x = {2.1, 0.8, 1.5, 3.3, 1.1, 2.6, 1.9, 0.6, 1.3, 2.2};
  std::vector<double> s = x;
  std::sort(s.begin(), s.end());
  // Direct textbook regression in long double: X = ln x, Y = ln(-ln(1 - (i - 0.3)/(n + 0.4))).
  long double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    const long double X = std::log(static_cast<long double>(s[i]));
    const long double Y = std::log(-std::log(1 - (i + 0.7L) / (n + 0.4L)));
    sx += X, sy += Y, sxx += X * X, sxy += X * Y, syy += Y * Y;
  }
  const long double N = static_cast<long double>(n);
  const long double cxx = sxx - sx * sx / N, cxy = sxy - sx * sy / N, cyy = syy - sy * sy / N;
  const long double slope = cxy / cxx, r2 = cxy * cxy / (cxx * cyy);
  const long double s0 = std::exp(sx / N - (sy / N) / slope);
  const auto yx = cs::fit_weibull_ls(x, cs::plotting_position::median_rank, cs::regression_direction::y_on_x);
  CHECK(yx.m == Approx(static_cast<double>(slope)).epsilon(1e-12));
  CHECK(yx.sigma0 == Approx(static_cast<double>(s0)).epsilon(1e-12));
  CHECK(yx.r_squared == Approx(static_cast<double>(r2)).epsilon(1e-12));
  // x on y: m = S_YY / S_XY = (y-on-x slope) / R^2.
  const auto xy = cs::fit_weibull_ls(x, cs::plotting_position::median_rank, cs::regression_direction::x_on_y);
  CHECK(xy.m == Approx(static_cast<double>(slope / r2)).epsilon(1e-12));
  CHECK(xy.r_squared == Approx(yx.r_squared).epsilon(1e-14));
  CHECK(std::isfinite(yx.log_likelihood));
  // The MLE maximises the likelihood: least squares cannot beat it.
  CHECK(cs::fit_weibull_mle(x).log_likelihood >= yx.log_likelihood);
}

TEST_CASE("Johnson's adjusted ranks by hand", "[stats][ls][censoring]") {
  // n = 5, the 2nd smallest censored: ranks 1, -, (3*1 + 6)/4 = 2.25, (2*2.25 + 6)/3 = 3.5,
  // (1*3.5 + 6)/2 = 4.75 (reverse ranks 3, 2, 1; Johnson 1964).
  const std::vector<double> x = {5, 1, 4, 2, 3};
  const std::vector<bool> c = {false, false, false, true, false};
  std::vector<std::size_t> order;
  std::vector<double> rank;
  cs::detail::sorted_ranks<double>(x, cs::flags_view(c).span(), order, rank);
  CHECK(order == std::vector<std::size_t>{1, 3, 4, 2, 0});
  CHECK(rank[0] == 1.0);
  CHECK(std::isnan(rank[1]));
  CHECK(rank[2] == Approx(2.25));
  CHECK(rank[3] == Approx(3.5));
  CHECK(rank[4] == Approx(4.75));
  // A failure and a suspension at the same value: the failure ranks first.
  cs::detail::sorted_ranks<double>(std::vector<double>{2, 2, 1}, cs::flags_view(std::vector<bool>{true, false, false}).span(),
                                   order, rank);
  CHECK(order == std::vector<std::size_t>{2, 1, 0});
  CHECK(rank[1] == 2.0);
  const auto fit = cs::fit_weibull_ls(x, c);
  CHECK(fit.failures == 4);
  CHECK(fit.m > 0);
}

TEMPLATE_TEST_CASE("survival table: sorted, positions, fitted curve", "[stats][survival]", float, double, long double) {
  using T = TestType;
  const std::vector<T> x = {T(3), T(1), T(2), T(5), T(4)};
  const auto fit = cs::fit_weibull_mle(x);
  const auto tab = cs::survival_table(x, fit, cs::plotting_position::mean_rank);
  REQUIRE(tab.size() == 5);
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(tab[i].strength == T(i + 1));
    CHECK(tab[i].index == std::vector<std::size_t>{1, 2, 0, 4, 3}[i]);
    CHECK(tab[i].empirical_survival == Approx(1 - static_cast<double>(i + 1) / 6.0).epsilon(1e-6));
    CHECK(tab[i].fitted_survival == Approx(std::exp(-std::pow(tab[i].strength / fit.sigma0, fit.m))).epsilon(1e-5));
    CHECK(tab[i].weibull_y == Approx(std::log(-std::log(tab[i].empirical_survival))).epsilon(1e-5));
  }
  // Censored rows carry no empirical probability.
  const std::vector<bool> c = {false, false, true, false, false};
  const auto tc = cs::survival_table<T>(x, cs::flags_view(c).span(), cs::fit_weibull_mle(x, c));
  CHECK(tc[1].censored);
  CHECK(std::isnan(tc[1].empirical_survival));
  const auto curve = cs::fitted_survival_curve(fit, T(0.5), T(8), 9);
  CHECK(curve.front().first == Approx(0.5));
  CHECK(curve.back().first == Approx(8));
  for (std::size_t i = 1; i < curve.size(); ++i) CHECK(curve[i].second < curve[i - 1].second);
  CHECK(cs::weibull_survival(fit, fit.sigma0) == Approx(std::exp(-1.0)));
  CHECK(cs::weibull_quantile(fit, cs::weibull_cdf(fit, T(2.5))) == Approx(2.5).epsilon(1e-5));
}

TEST_CASE("least squares: a log-likelihood of -inf is -inf, not NaN", "[stats][ls]") {
  // Found by fuzz_weibull: a float LS fit with sigma0 = 4e-38 and a censored value of 2e-3 has a
  // survival term -(x/sigma0)^m = -inf; the compensated sum turned it into inf - inf = NaN.
  const std::vector<float> x{1.09205057e-05f, 1.09205057e-05f, 1.78839778e-38f, 0.001953125f, 3.46379752e-34f,
                             8.82768707e-39f};
  const bool censored[] = {true, true, false, true, true, false};
  const auto f = cs::fit_weibull_ls<float>(x, std::span<const bool>(censored, 6), cs::plotting_position::median_rank,
                                           cs::regression_direction::x_on_y);
  CHECK(std::isfinite(f.m));
  CHECK(f.log_likelihood == -std::numeric_limits<float>::infinity());
  cs::detail::neumaier_sum<double> s;
  s.add(1.0);
  s.add(-std::numeric_limits<double>::infinity());
  s.add(2.0);
  CHECK(s.value() == -std::numeric_limits<double>::infinity());
}
