// Exact load factors: polynomial roots, and the first failure along a linear path against a
// brute-force scan for the shipped criteria, flaws included.
#include <crush/contact/failure.hpp>
#include <crush/solve/event_driven_load_factor.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>

using namespace crush;

TEMPLATE_TEST_CASE("polynomial roots in an interval", "[event][load_factor]", float, double) {
  using T = TestType;
  const T eps = std::numeric_limits<T>::epsilon();
  T out[4];
  // (x - 0.2)(x - 0.5)(x - 0.7)(x - 0.9), expanded.
  const T r[4] = {T(0.2), T(0.5), T(0.7), T(0.9)};
  std::array<T, 5> c{1, 0, 0, 0, 0};
  for (T root : r) {  // multiply by (x - root)
    std::array<T, 5> d{};
    for (int k = 4; k >= 0; --k) d[static_cast<std::size_t>(k)] = (k > 0 ? c[static_cast<std::size_t>(k - 1)] : T(0)) - root * c[static_cast<std::size_t>(k)];
    c = d;
  }
  // The roots are separated by >= 0.2 and the coefficients O(1): conditioning ~ 1/0.2^3, bisection
  // to machine precision leaves ~1e3 eps.
  REQUIRE(detail::polynomial_roots(c, 4, T(0), T(1), out) == 4);
  for (int k = 0; k < 4; ++k) CHECK(out[k] == Approx(r[k]).margin(2e3 * eps));
  REQUIRE(detail::polynomial_roots(c, 4, T(0.3), T(0.8), out) == 2);
  CHECK(out[0] == Approx(0.5).margin(2e3 * eps));
  // A nearly linear quadratic: 1e-9 x^2 + x - 0.25, root 0.25 - 1e-9 x^2 = 0.2499999999375 (the
  // stable formula keeps the small root to a few eps).
  REQUIRE(detail::polynomial_roots(std::array<T, 5>{T(-0.25), T(1), T(1e-9), 0, 0}, 2, T(0), T(1), out) == 1);
  CHECK(out[0] == Approx(0.2499999999375).epsilon(10 * eps));
  CHECK(detail::polynomial_roots(std::array<T, 5>{T(1), T(0), T(1), 0, 0}, 2, T(0), T(1), out) == 0);
}

namespace {
// The first failing point of the path by a fine scan (n + 1 points).
template <class C, class T>
std::pair<T, failure_mode> scan(const C& crit, const detail::demand_path<T>& p, int n) {
  for (int i = 0; i <= n; ++i) {
    const T x = T(i) / T(n);
    const failure_mode m = crit(p.at(x));
    if (m != failure_mode::intact) return {x, m};
  }
  return {std::numeric_limits<T>::infinity(), failure_mode::intact};
}

template <class C>
void compare_with_scan(const C& crit, const char* name) {
  using T = double;
  std::mt19937_64 g(2024);
  std::uniform_real_distribution<T> u(-1, 1);
  int failures = 0, flaws = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // A bond whose separation and tangential displacement vary linearly along the path.
    const T dn0 = 0.2 * u(g), dn1 = u(g);
    const T t0x = 0.2 * u(g), t0y = 0.2 * u(g), t1x = u(g), t1y = u(g);
    detail::demand_path<T> p;
    p.t0 = dn0;
    p.t1 = dn1;
    p.s0 = t0x * t0x + t0y * t0y;
    p.s1 = t0x * t1x + t0y * t1y;
    p.s2 = t1x * t1x + t1y * t1y;
    const bool flaw = trial % 5 == 0;
    p.a_n = flaw && trial % 10 == 0 ? 0 : 0.3 + 0.5 * (u(g) + 1);
    p.a_s = flaw && trial % 10 == 5 ? 0 : 0.3 + 0.5 * (u(g) + 1);
    p.tan_phi = std::tan(0.5);
    if (crit(p.at(0)) != failure_mode::intact) continue;  // the solver starts from intact bonds
    flaws += flaw;
    const int n = 40000;
    const auto [x, m] = detail::first_failure(crit, p);
    const auto [xs, ms] = scan(crit, p, n);
    INFO(name << " trial " << trial);
    if (std::isinf(xs)) {
      CHECK(!(x <= 1.0 - 1.0 / n));  // nothing on the grid: the exact one is off it or beyond 1
      continue;
    }
    ++failures;
    // The scan's point lies in (x, x + 1/n]; the exact one holds the bond at x - 1e-9 and breaks
    // it at x + 1e-9 (the criteria are strict inequalities; root accuracy ~1e-12).
    CHECK(x <= xs + 1e-12);
    CHECK(x > xs - 1.0 / n - 1e-12);
    CHECK(crit(p.at(std::min(1.0, x + 1e-9))) == m);  // the mode at the onset
    if (x > 1e-9) CHECK(crit(p.at(x - 1e-9)) == failure_mode::intact);
    CHECK(crit(p.at(std::min(1.0, x + 1e-9))) != failure_mode::intact);
  }
  CHECK(failures > 40);  // the test saw enough failures and flaws to mean something
  CHECK(flaws > 10);
}
}  // namespace

TEST_CASE("first failure along a linear path is exact for the shipped criteria", "[event][load_factor]") {
  compare_with_scan(tension_or_shear{}, "tension_or_shear");
  compare_with_scan(tension_and_shear{}, "tension_and_shear");
  compare_with_scan(linear_interaction_sum{}, "linear_interaction_sum");
  compare_with_scan(selectable_criterion{failure_rule::linear_interaction_sum}, "selectable");
}

TEST_CASE("the demand along a path uses YADE's shear capacity", "[event][load_factor]") {
  detail::demand_path<double> p;
  p.t0 = -2;  // compression 2 N
  p.t1 = 3;
  p.s2 = 4;
  p.a_n = 1;
  p.a_s = 0.5;
  p.tan_phi = 0.25;
  const auto d = p.at(0.5);  // t = -0.5, s = 1
  CHECK(d.tension == Approx(-0.5));
  CHECK(d.shear == Approx(1.0));
  CHECK(d.shear_capacity == Approx(0.5 + 0.5 * 0.25));  // a_s + Fn tan(phi), Fn = 0.5
  CHECK(p.at(1).shear_capacity == Approx(0.5 - 1 * 0.25));
  p.t1 = 10;
  CHECK(p.at(1).shear_capacity == 0);  // max(0, a_s + Fn tan(phi)) in tension
}
