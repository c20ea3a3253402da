// Tests of crush/stats/bounds.hpp and bootstrap.hpp: the shipped pivotal tables against the
// exact n = 2 distribution, an independent smaller Monte Carlo and the asymptotics; coverage of
// the 90 % bounds on simulated samples; Wald and bootstrap bounds against the pivotal ones.
#include <crush/stats/bootstrap.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/least_squares.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cs = crush::stats;
namespace wt = crush::stats::detail::weibull_tables;

namespace {

#ifdef CRUSH_SANITIZED
constexpr std::size_t mc_samples = 4000;
constexpr std::size_t coverage_samples = 600;
#else
constexpr std::size_t mc_samples = 20000;
constexpr std::size_t coverage_samples = 2000;
#endif

std::vector<double> standard_sample(crush::random_engine& g, std::size_t n) {
  std::vector<double> x(n);
  for (double& v : x) v = cs::sample_standard_weibull<double>(g);
  return x;
}

}  // namespace

TEST_CASE("table at n = 2 matches the exact distribution of m_hat/m", "[stats][bounds][tables]") {
  // For n = 2, m_hat = 2 u*/|D| with u* tanh u* = 1 and D = ln x1 - ln x2 (m = 1) standard
  // logistic, P(|D| < a) = tanh(a/2); so P(m_hat/m <= q) = 1 - tanh(u*/q), q_p = u*/atanh(1 - p).
  // The table claims a relative standard error <= 0.1 %: 0.5 % is five of them.
  const double u = 1.1996786402577338;
  const wt::row& r = wt::rows[0];
  REQUIRE(r.n == 2);
  for (std::size_t k = 0; k < 8; ++k) {
    const double exact = u / std::atanh(1 - wt::probabilities[k]);
    INFO("p = " << wt::probabilities[k] << ": table " << r.q[k] << ", exact " << exact);
    CHECK(std::abs(r.q[k] - exact) / exact < 0.005);
  }
}

TEST_CASE("table against an independent smaller Monte Carlo", "[stats][bounds][tables]") {
  // For n = 10 (a row), 57 (interpolated between 55 and 60) and 150 (the asymptotic formula):
  // mc_samples fresh samples (another seed than the generator's). Distribution-free check: the
  // true p-quantile lies between the order statistics of ranks N p -+ 4 sqrt(N p (1-p)) except
  // with probability 6e-5 (normal approximation of the binomial count below the quantile); the
  // table's own error (<= 0.2 %) moves that count by far less than one binomial sd.
  for (std::size_t n : {std::size_t{10}, std::size_t{57}, std::size_t{150}}) {
    auto g = crush::make_stream(777, n);
    std::vector<double> q(mc_samples), t(mc_samples);
    double sum = 0, sum2 = 0;
    for (std::size_t s = 0; s < mc_samples; ++s) {
      const auto f = cs::fit_weibull_mle(standard_sample(g, n));
      q[s] = f.m;
      t[s] = f.m * std::log(f.sigma0);
      sum += f.m;
      sum2 += f.m * f.m;
    }
    std::sort(q.begin(), q.end());
    std::sort(t.begin(), t.end());
    const double nn = static_cast<double>(mc_samples);
    for (double level : {0.8, 0.9, 0.95, 0.98}) {
      const auto p = cs::pivotal_factors_for<double>(n, level);
      CHECK(p.tabulated == (n <= 120));
      const double a = (1 - level) / 2;
      for (auto [prob, qv, tv] : {std::tuple{a, p.q_low, p.t_low}, std::tuple{1 - a, p.q_high, p.t_high}}) {
        const double sd = std::sqrt(nn * prob * (1 - prob));
        const auto lo = static_cast<std::size_t>(std::max(0.0, std::floor(nn * prob - 4 * sd)));
        const auto hi = static_cast<std::size_t>(std::min(nn - 1, std::ceil(nn * prob + 4 * sd)));
        INFO("n = " << n << ", p = " << prob << ": q " << qv << " in [" << q[lo] << ", " << q[hi] << "], t " << tv
                    << " in [" << t[lo] << ", " << t[hi] << "]");
        CHECK((q[lo] <= qv && qv <= q[hi]));
        CHECK((t[lo] <= tv && tv <= t[hi]));
      }
    }
    // b(n) = 1/E[m_hat]: the sample mean is within 4 standard errors of 1/b.
    const double mean = sum / nn, sd = std::sqrt(sum2 / nn - mean * mean);
    const double b = cs::pivotal_factors_for<double>(n, 0.9).b;
    CHECK(std::abs(mean - 1 / b) < 4 * sd / std::sqrt(nn));
  }
}

TEST_CASE("tables follow the large-n asymptotics", "[stats][bounds][tables]") {
  // n Var(m_hat/m) -> 6/pi^2 = 0.608 (Fisher information): the 90 % spread of m_hat/m times
  // sqrt(n)/(2 z_0.95) tends to sqrt(0.608); b(n) -> 1 like 1 - c/n.
  auto spread = [](std::size_t n) {
    const auto p = cs::pivotal_factors_for<double>(n, 0.9);
    return (p.q_high - p.q_low) * std::sqrt(static_cast<double>(n)) / (2 * 1.6448536269514722);
  };
  const double target = std::sqrt(6.0) / 3.141592653589793;
  CHECK(std::abs(spread(400) / target - 1) < 0.02);
  CHECK(std::abs(spread(120) / target - 1) < 0.04);
  CHECK(std::abs(spread(400) / target - 1) < std::abs(spread(10) / target - 1));
  double previous = 0;
  for (std::size_t n = 5; n <= 1000; n += (n < 50 ? 1 : 25)) {
    const double b = cs::pivotal_factors_for<double>(n, 0.9).b;
    CHECK(b > previous);  // E[m_hat/m] decreases towards 1
    CHECK(b < 1);
    previous = b;
  }
  // n (1 - b(n)) is nearly constant at large n (the O(1/n^2) term is small there).
  const double c60 = 60 * (1 - cs::pivotal_factors_for<double>(60, 0.9).b);
  const double c120 = 120 * (1 - cs::pivotal_factors_for<double>(120, 0.9).b);
  CHECK(std::abs(c60 / c120 - 1) < 0.1);
  // The asymptotic formulas reproduce the rows simulated beyond the table to the table's
  // accuracy (each check row has relative standard errors <= 0.1 %: 0.4 % is four of them).
  for (const wt::row& r : wt::check_rows) {
    bool tab = true;
    for (std::size_t k = 0; k < 8; ++k) {
      CHECK(std::abs(cs::detail::table_value(k, static_cast<std::size_t>(r.n), tab) / r.q[k] - 1) < 0.004);
      CHECK(std::abs(cs::detail::table_value(8 + k, static_cast<std::size_t>(r.n), tab) / r.t[k] - 1) < 0.004);
    }
    CHECK(std::abs(cs::detail::table_value(16, static_cast<std::size_t>(r.n), tab) / r.b - 1) < 0.004);
    CHECK(!tab);
  }
  // Interpolated values lie between their neighbours (every factor is monotone in n).
  for (std::size_t k = 0; k < 17; ++k) {
    bool tab = true;
    const double a = cs::detail::table_value(k, 55, tab), m = cs::detail::table_value(k, 57, tab),
                 b = cs::detail::table_value(k, 60, tab);
    CHECK(std::min(a, b) <= m);
    CHECK(m <= std::max(a, b));
  }
}

TEST_CASE("the 90 % pivotal bounds cover m and sigma0 90 % of the time", "[stats][bounds][coverage]") {
  // coverage_samples samples per n. If the bounds are exact, each miss count is binomial with
  // p = 0.05 per side: 4 sd = 4 sqrt(N 0.05 0.95) (= 39 of 2000) bounds its deviation from
  // N/20 with probability 1 - 6e-5. Factor errors of 0.2 % shift each side by about
  // f(q) q 0.002 < 0.002 in probability, far below that.
  for (std::size_t n : {std::size_t{5}, std::size_t{12}, std::size_t{40}}) {
    auto g = crush::make_stream(4242, n);
    std::size_t m_below = 0, m_above = 0, s_below = 0, s_above = 0, wald_m = 0;
    const double m_true = 2.7, s_true = 3.1e6;
    for (std::size_t s = 0; s < coverage_samples; ++s) {
      std::vector<double> x(n);
      for (double& v : x) v = cs::sample_weibull(g, m_true, s_true);
      const auto f = cs::fit_weibull_mle(x);
      const auto b = cs::confidence_bounds(f, 0.9);
      const auto w = cs::wald_bounds(x, f, 0.9);
      wald_m += w.m_low <= m_true && m_true <= w.m_high;
      m_below += m_true < b.m_low;
      m_above += m_true > b.m_high;
      s_below += s_true < b.sigma0_low;
      s_above += s_true > b.sigma0_high;
    }
    const double nn = static_cast<double>(coverage_samples), tol = 4 * std::sqrt(nn * 0.05 * 0.95);
    INFO("n = " << n << ": misses m " << m_below << " / " << m_above << ", sigma0 " << s_below << " / " << s_above);
    for (std::size_t c : {m_below, m_above, s_below, s_above}) CHECK(std::abs(static_cast<double>(c) - nn / 20) < tol);
    // The Wald interval is only asymptotic: at n = 5 it covers m far less than 90 % (about 78 %),
    // beyond 4 binomial sd of 0.9; by n = 40 it is close (about 89 %).
    const double wald = static_cast<double>(wald_m) / nn, sd = std::sqrt(0.09 / nn);
    if (n == 5) CHECK(wald < 0.9 - 4 * sd);
    if (n == 40) CHECK(std::abs(wald - 0.9) < 0.03 + 4 * sd);
  }
}

TEST_CASE("unbiased modulus removes the bias of m_hat", "[stats][bounds]") {
  // E[b(n) m_hat] = m: over N samples the mean is within 4 standard errors of m.
  const std::size_t n = 8;
  auto g = crush::make_stream(99, 1);
  double sum = 0, sum2 = 0;
  for (std::size_t s = 0; s < mc_samples; ++s) {
    std::vector<double> x(n);
    for (double& v : x) v = cs::sample_weibull(g, 4.0, 1.0);
    const double mu = cs::unbiased_modulus(cs::fit_weibull_mle(x));
    sum += mu;
    sum2 += mu * mu;
  }
  const double nn = static_cast<double>(mc_samples), mean = sum / nn, sd = std::sqrt(sum2 / nn - mean * mean);
  CHECK(std::abs(mean - 4.0) < 4 * sd / std::sqrt(nn));
}

TEMPLATE_TEST_CASE("Wald and bootstrap bounds agree with the pivotal ones where theory says so", "[stats][bounds]",
                   float, double, long double) {
  using T = TestType;
  auto g = crush::make_stream(5, 5);
  std::vector<T> x(500);
  for (T& v : x) v = cs::sample_weibull(g, T(3), T(2));
  const auto f = cs::fit_weibull_mle(x);
  const auto p = cs::confidence_bounds(f, T(0.9));
  const auto w = cs::wald_bounds(x, f, T(0.9));
  CHECK(w.method == cs::bounds_method::wald);
  // At n = 500 both are within O(1/sqrt n) of normal-theory intervals; their ends differ by
  // the O(1/n) bias correction and skewness terms, well under 2 %.
  CHECK(std::abs(w.m_low / p.m_low - 1) < T(0.02));
  CHECK(std::abs(w.m_high / p.m_high - 1) < T(0.02));
  CHECK(std::abs(w.sigma0_low / p.sigma0_low - 1) < T(0.005));
  CHECK(std::abs(w.sigma0_high / p.sigma0_high - 1) < T(0.005));
  // Observed information for complete data has n Var(m_hat) -> 0.608 m^2: within 15 % at n = 500
  // (the sampling error of the observed information is O(1/sqrt n)).
  const auto c = cs::observed_covariance<T>(x, {}, f);
  CHECK(std::abs(c.var_m * T(500) / (T(0.608) * f.m * f.m) - 1) < T(0.15));

  // The bootstrap of the MLE is the pivotal method with a B-sample table: with B = 2000 at
  // n = 20 a 5 % quantile of m*/m has a relative standard error of about 2.12 sd/(sqrt(B) q)
  // = 1.2 %; 6 % is five of them. The t factor's relative standard error is about
  // 1.29/sqrt(B) = 2.9 %; 15 % is five.
  const std::vector<T> small(x.begin(), x.begin() + 20);
  const auto fs = cs::fit_weibull_mle(small);
  const auto ps = cs::confidence_bounds(fs, T(0.9));
  const auto bs = cs::bootstrap_bounds<T>(small, T(0.9), 2000, 17);
  CHECK(bs.method == cs::bounds_method::bootstrap);
  CHECK(std::abs(bs.m_low / ps.m_low - 1) < T(0.06));
  CHECK(std::abs(bs.m_high / ps.m_high - 1) < T(0.06));
  const T t_hi_p = -fs.m * std::log(ps.sigma0_low / fs.sigma0), t_hi_b = -fs.m * std::log(bs.sigma0_low / fs.sigma0);
  const T t_lo_p = -fs.m * std::log(ps.sigma0_high / fs.sigma0), t_lo_b = -fs.m * std::log(bs.sigma0_high / fs.sigma0);
  CHECK(std::abs(t_hi_b / t_hi_p - 1) < T(0.15));
  CHECK(std::abs(t_lo_b / t_lo_p - 1) < T(0.15));
  // bias_factor estimates b(20) with relative sd ~ 0.2/sqrt(2000) = 0.45 %: 2.5 % is five.
  CHECK(std::abs(bs.bias_factor / cs::pivotal_factors_for<T>(20, T(0.9)).b - 1) < T(0.025));
  // Deterministic for a seed, different for another.
  const auto bs2 = cs::bootstrap_bounds<T>(small, T(0.9), 2000, 17);
  CHECK(bs2.m_low == bs.m_low);
  CHECK(bs2.sigma0_high == bs.sigma0_high);
  CHECK(cs::bootstrap_bounds<T>(small, T(0.9), 2000, 18).m_low != bs.m_low);
  // Any estimator: least squares, whose bounds bracket its own estimate.
  const auto ls = cs::fit_weibull_ls(small);
  const auto bl = cs::bootstrap_bounds<T>(small, T(0.9), 500, 3, cs::ls_estimator{});
  CHECK((bl.m_low < ls.m && ls.m < bl.m_high));
  CHECK((bl.sigma0_low < ls.sigma0 && ls.sigma0 < bl.sigma0_high));
}

TEST_CASE("pivotal bounds for every level are nested and bracket the estimate", "[stats][bounds]") {
  const std::vector<double> x = {310, 420, 505, 290, 610, 380, 450, 520, 345, 475, 398, 560};
  const auto f = cs::fit_weibull_mle(x);
  double prev_lo = f.m, prev_hi = f.m, prev_slo = f.sigma0, prev_shi = f.sigma0;
  for (double level : {0.8, 0.9, 0.95, 0.98}) {
    const auto b = cs::confidence_bounds(f, level);
    CHECK(b.m_low < prev_lo);
    CHECK(b.m_high > prev_hi);
    CHECK(b.sigma0_low < prev_slo);
    CHECK(b.sigma0_high > prev_shi);
    prev_lo = b.m_low, prev_hi = b.m_high, prev_slo = b.sigma0_low, prev_shi = b.sigma0_high;
  }
  // ASTM C1239 Eq. 9.3 by hand: m_low = m_hat / q_0.95 at n = 12.
  const auto p = cs::pivotal_factors_for<double>(12, 0.9);
  CHECK(cs::confidence_bounds(f).m_low == Approx(f.m / p.q_high).epsilon(1e-14));
  CHECK(cs::confidence_bounds(f).sigma0_high == Approx(f.sigma0 * std::exp(-p.t_low / f.m)).epsilon(1e-14));
}

TEST_CASE("required sample size is the first n meeting the precision", "[stats][bounds]") {
  const std::size_t n = cs::required_sample_size(0.10, 0.9);
  auto ok = [](std::size_t k) {
    const auto p = cs::pivotal_factors_for<double>(k, 0.9);
    return 1 / p.q_low <= 1.1 && p.q_high <= 1.1;
  };
  CHECK(ok(n));
  CHECK(!ok(n - 1));
  CHECK(n > 50);  // +-10 % on m at 90 % takes of the order of 0.608 (1.645/0.1)^2 = 165 tests
  CHECK(n < 400);
}
