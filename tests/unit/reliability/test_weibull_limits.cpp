// Weibull data at the limits of the estimators (docs/reliability.md), beyond what tests/unit/stats
// covers (1e-300 to 1e300, m from 0.05 to 1000, n = 2 and 10^6): subnormal strengths, a sample
// spanning the whole range of double (and of float), scatter of one ulp, and what the bounds and
// fit-quality statistics do there. The reference is the independent 50-digit MLE of
// tests/unit/stats/reference.hpp.
#include "../stats/reference.hpp"

#include <crush/stats.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cs = crush::stats;
using Catch::Matchers::Contains;

namespace {

template <class T>
T rel(T a, T b) {
  return std::abs(a - b) / std::abs(b);
}

// The tolerance of tests/unit/stats/test_mle.cpp: 256 eps on m (its derivation: the profile
// function is computed to a few eps in t = m s, t < 20 here, G' >= 1/t^2).
template <class T>
void check_mle(const std::vector<T>& x, const std::vector<bool>& c = {}) {
  const auto f = c.empty() ? cs::fit_weibull_mle(x) : cs::fit_weibull_mle(x, c);
  const auto r = reference::weibull_mle(x, c);
  const T m_ref = static_cast<T>(r.m);
  INFO("m = " << f.m << " (reference " << m_ref << "), sigma0 = " << f.sigma0);
  CHECK(rel(f.m, m_ref) < T(256) * std::numeric_limits<T>::epsilon());
  // ln sigma0 = ln x_max + c/m inherits the relative error of m times |ln(sigma0/x_max)|; a
  // subnormal sigma0 is moreover rounded to a multiple of the smallest subnormal (half of it).
  const T s_ref = static_cast<T>(r.sigma0);
  const T x_max = *std::max_element(x.begin(), x.end());
  const T amplification = T(1) + std::abs(std::log(s_ref / x_max));
  CHECK(std::abs(f.sigma0 - s_ref) <= std::numeric_limits<T>::denorm_min() +
                                          T(256) * std::numeric_limits<T>::epsilon() * amplification * s_ref);
  CHECK(std::isfinite(f.log_likelihood));
}

template <class T>
void check_everything_finite(const std::vector<T>& x) {
  // Every statistic a complete sample supports returns a finite number or a documented error.
  const auto f = cs::fit_weibull_mle(x);
  const auto b = cs::confidence_bounds(f, T(0.9));
  CHECK(std::isfinite(b.m_low));
  CHECK(std::isfinite(b.m_high));
  CHECK(b.sigma0_low > T(0));
  CHECK(std::isfinite(b.sigma0_high));
  CHECK(std::isfinite(cs::anderson_darling(x, f)));
  const auto ks = cs::kolmogorov_smirnov(x, f);
  CHECK(ks.statistic >= T(0));
  CHECK(ks.statistic <= T(1));
  const auto ls = cs::fit_weibull_ls(x);
  CHECK(std::isfinite(ls.m));
  CHECK(ls.m > T(0));
  CHECK(ls.sigma0 > T(0));
  CHECK(std::isfinite(ls.sigma0));
  for (const auto& p : cs::survival_table(x, f)) {
    CHECK(p.fitted_survival >= T(0));
    CHECK(p.fitted_survival <= T(1));
  }
}

}  // namespace

TEST_CASE("weibull limits: subnormal strengths", "[reliability][weibull]") {
  // Strengths below the smallest normal number are still > 0 and exact: the shifted logarithms
  // ln(x / x_max) of multiples of the smallest subnormal are exact ratios, so the MLE is as
  // accurate as anywhere (the reference reads the same exact values). Float alike (1.4e-45).
  const double d = std::numeric_limits<double>::denorm_min();
  check_mle(std::vector<double>{d, 2 * d, 3 * d, 5 * d, 8 * d, 13 * d, 21 * d, 34 * d});
  check_everything_finite(std::vector<double>{d, 2 * d, 3 * d, 5 * d, 8 * d, 13 * d, 21 * d, 34 * d});
  const float e = std::numeric_limits<float>::denorm_min();
  check_mle(std::vector<float>{e, 2 * e, 3 * e, 5 * e, 8 * e, 13 * e, 21 * e, 34 * e});
  check_everything_finite(std::vector<float>{e, 2 * e, 3 * e, 5 * e, 8 * e, 13 * e, 21 * e, 34 * e});
}

TEST_CASE("weibull limits: one sample spanning the whole range of the type", "[reliability][weibull]") {
  // From the smallest subnormal to the largest finite value: 1400 decades (double), 83 (float).
  // m is then about pi/(sqrt 6 sd(ln x)), a few thousandths; the fit, the bounds and the
  // fit-quality statistics stay finite (no x^m is ever formed).
  const double big = std::numeric_limits<double>::max();
  const std::vector<double> x = {std::numeric_limits<double>::denorm_min(), 1e-300, 1e-100, 1e-10, 1.0, 1e10, 1e100, 1e300, big};
  check_mle(x);
  check_everything_finite(x);
  CHECK(cs::fit_weibull_mle(x).m < 0.01);
  const std::vector<float> y = {std::numeric_limits<float>::denorm_min(), 1e-30f, 1e-10f, 1.0f, 1e10f, 1e30f, std::numeric_limits<float>::max()};
  check_mle(y);
  check_everything_finite(y);
  // Censored values at both ends (one failure in the middle is enough for a finite MLE).
  check_mle(x, {true, false, false, true, false, false, true, false, true});
}

TEST_CASE("weibull limits: scatter of one ulp", "[reliability][weibull]") {
  // Values 1 and 1 + 2^-52: ln(x / x_max) is computed as log1p of the exact difference
  // (Sterbenz), so the profile equation sees the exact spread and m ~ 1e16 is accurate; the
  // pivotal bounds (m_hat / q) follow. The Wald bounds need ln(x / sigma0) for each value, and
  // sigma0 itself is rounded by half an ulp, as large as the spread: the observed information
  // is lost in rounding, and wald_bounds says so (numerical_error) instead of returning a number.
  const double u = std::ldexp(1.0, -52);
  const std::vector<double> x = {1, 1 + u, 1, 1 + u, 1, 1, 1 + u, 1};
  check_mle(x);
  const auto f = cs::fit_weibull_mle(x);
  CHECK(f.m > 1e15);
  const auto b = cs::confidence_bounds(f, 0.9);
  CHECK(std::isfinite(b.m_high));
  CHECK(b.sigma0_low <= f.sigma0);
  CHECK(b.sigma0_high >= f.sigma0);
  CHECK_THROWS_AS(cs::wald_bounds(x, f, 0.9), crush::numerical_error);
  // Two values one ulp apart: the n = 2 closed form m = u*/d, d = ln(1 + 2^-52)/2.
  const auto two = cs::fit_weibull_mle(std::vector<double>{1, 1 + u});
  CHECK(rel(two.m, 1.1996786402577338 / (std::log1p(u) / 2)) < 256 * std::numeric_limits<double>::epsilon());
}

TEST_CASE("weibull limits: the size effect and the bootstrap at extreme scales", "[reliability][weibull]") {
  // The size-effect fit and the bootstrap are equivariant in the scale of the strengths: the
  // same sample times 2^-1000 (1e-301) or 2^1000 (1e301) gives m bit for bit and sigma0 times
  // the factor exactly (a power of two). The bootstrap simulates standard samples, so it cannot
  // overflow at any scale.
  const std::vector<double> d = {1, 1, 1, 1, 1, 2, 2, 2, 2, 2};
  const std::vector<double> s = {3.1, 2.2, 4.0, 2.9, 3.5, 2.4, 1.9, 2.8, 2.1, 2.6};
  const auto ref = cs::fit_size_effect<double>(d, s);
  const auto boot = cs::bootstrap_bounds(s, 0.9, 200, 3);
  for (int k : {-1000, 1000}) {
    std::vector<double> t = s;
    for (double& v : t) v = std::ldexp(v, k);
    const auto e = cs::fit_size_effect<double>(d, t);
    CHECK(e.joint.m == ref.joint.m);
    CHECK(e.joint.sigma0 == std::ldexp(ref.joint.sigma0, k));
    CHECK(e.slope == Approx(ref.slope).epsilon(1e-12));
    const auto b = cs::bootstrap_bounds(t, 0.9, 200, 3);
    CHECK(b.m_low == boot.m_low);
    CHECK(b.m_high == boot.m_high);
    CHECK(b.sigma0_low == std::ldexp(boot.sigma0_low, k));
  }
}
