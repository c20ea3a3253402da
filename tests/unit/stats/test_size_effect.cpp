// Tests of crush/stats/size_effect.hpp: the joint fit of the paper's Eq. 2 against the 50-digit
// weighted reference, simulated size series (slope = -3/m), and reductions to the one-size fit.
#include "reference.hpp"

#include <crush/stats/size_effect.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace cs = crush::stats;

namespace {

// Strengths at diameters 0.48, 0.60, 0.72 mm from Eq. 2: sigma0*(d) = sigma0 (d/d0)^(-3/m).
template <class T>
void size_series(std::size_t per_size, T m, T sigma0, T d0, std::uint64_t seed, std::vector<T>& d,
                 std::vector<T>& s) {
  auto g = crush::make_stream(seed, 0);
  for (T di : {T(0.48e-3), T(0.60e-3), T(0.72e-3)})
    for (std::size_t i = 0; i < per_size; ++i) {
      d.push_back(di);
      s.push_back(cs::sample_weibull(g, m, sigma0 * std::pow(di / d0, T(-3) / m)));
    }
}

}  // namespace

TEMPLATE_TEST_CASE("joint Eq. 2 fit matches the weighted 50-digit reference", "[stats][size]", float, double,
                   long double) {
  using T = TestType;
  std::vector<T> d, s;
  size_series<T>(15, T(2.1), T(3e6), T(0.6e-3), 3, d, s);
  const T d0 = T(0.6e-3);
  const auto f = cs::fit_weibull_sizes<T>(d, s, {}, d0);
  std::vector<T> v;
  for (T di : d) v.push_back(std::pow(di / d0, T(3)));
  const auto r = reference::weibull_mle(s, {}, v);
  // As in test_mle.cpp: 256 eps on m; the weights are rounded to T once (a relative eps in v).
  const T tol = T(256) * std::numeric_limits<T>::epsilon();
  CHECK(std::abs(f.m / static_cast<T>(r.m) - 1) < tol);
  CHECK(std::abs(f.sigma0 / static_cast<T>(r.sigma0) - 1) < tol * T(4));
  CHECK(std::abs(f.log_likelihood - static_cast<T>(r.log_likelihood)) < tol * T(45) * T(40));
}

TEST_CASE("one diameter: the joint fit is the plain fit", "[stats][size]") {
  const std::vector<double> s = {2.1, 0.8, 1.5, 3.3, 1.1, 2.6, 1.9, 0.6};
  const std::vector<double> d(s.size(), 0.6e-3);
  const auto j = cs::fit_weibull_sizes<double>(d, s);  // d0 = 0.6e-3, weights 1
  const auto f = cs::fit_weibull_mle(s);
  CHECK(j.m == f.m);
  CHECK(j.sigma0 == f.sigma0);
  CHECK(j.log_likelihood == Approx(f.log_likelihood).epsilon(1e-13));
  // Another d0 rescales sigma0 by (d/d0)^(3/m) and leaves m alone.
  const auto j2 = cs::fit_weibull_sizes<double>(d, s, {}, 1.2e-3);
  CHECK(j2.m == Approx(f.m).epsilon(1e-13));
  CHECK(j2.sigma0 == Approx(f.sigma0 * std::pow(0.5, 3 / f.m)).epsilon(1e-12));
}

TEST_CASE("a simulated size series recovers m and the slope -3/m", "[stats][size]") {
#ifdef CRUSH_SANITIZED
  const std::size_t per_size = 200;
#else
  const std::size_t per_size = 600;  // the paper's campaign
#endif
  std::vector<double> d, s;
  const double m = 2.1, sigma0 = 4e6;
  size_series<double>(per_size, m, sigma0, 0.6e-3, 7, d, s);
  const auto e = cs::fit_size_effect<double>(d, s);
  CHECK(e.d0 == 0.6e-3);  // the middle size is closest to the geometric mean
  REQUIRE(e.per_size.size() == 3);
  CHECK(e.per_size[0].diameter == 0.48e-3);
  CHECK(e.per_size[0].n == per_size);
  // sd(m_hat) = m sqrt(0.608/N): 5 sd bound the joint m; the sd of ln sigma0_hat is
  // sqrt(1.109/N)/m (Fisher information), 5 of them bound sigma0.
  const double n_all = 3.0 * static_cast<double>(per_size);
  CHECK(std::abs(e.joint.m - m) < 5 * m * std::sqrt(0.608 / n_all));
  CHECK(std::abs(std::log(e.joint.sigma0 / sigma0)) < 5 * std::sqrt(1.109 / n_all) / m);
  CHECK((e.joint_bounds.m_low < e.joint.m && e.joint.m < e.joint_bounds.m_high));
  // The slope estimate is within 5 of its standard errors of the true -3/m.
  CHECK(std::abs(e.slope + 3 / m) < 5 * e.slope_se);
  CHECK(e.slope_low < e.slope);
  CHECK(e.slope < e.slope_high);
  CHECK(e.expected_slope == Approx(-3 / e.joint.m));
  CHECK((e.expected_slope_low < e.expected_slope && e.expected_slope < e.expected_slope_high));
  CHECK(e.line_dof == 1);
  CHECK((e.line_p_value > 0 && e.line_p_value <= 1));
  // Per-size moduli agree with the common one.
  for (const auto& g : e.per_size) CHECK(std::abs(g.fit.m - m) < 5 * m * std::sqrt(0.608 / static_cast<double>(g.n)));
}
