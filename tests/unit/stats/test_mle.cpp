// Tests of crush/stats/mle.hpp: known answers from an independent 50-digit implementation
// (reference.hpp), equivariance, permutation invariance, extremes of data, modulus and n.
#include "reference.hpp"

#include <crush/stats/mle.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cs = crush::stats;

namespace {

template <class T>
std::vector<T> weibull_data(std::size_t n, T m, T sigma0, std::uint64_t seed) {
  auto g = crush::make_stream(seed, 0);
  std::vector<T> x(n);
  for (T& v : x) v = cs::sample_weibull(g, m, sigma0);
  return x;
}

template <class T>
T rel(T a, T b) {
  return std::abs(a - b) / std::abs(b);
}

// Tolerance on m against the 50-digit reference. In t = m s the profile function G(t) is computed
// with compensated sums, to a few eps; G'(t) >= 1/t^2, so the root moves by <= c eps t^2, a
// relative error c eps t with t ~ ln n + 0.6 < 20 for every sample here. 256 eps covers c t with
// room. sigma0 = x_max exp(c/m) inherits the error of m amplified by |c/m| = |ln(sigma0/x_max)|.
template <class T>
constexpr T tol_m = T(256) * std::numeric_limits<T>::epsilon();

template <class T>
void check_against_reference(const std::vector<T>& x, const std::vector<bool>& c = {}) {
  const cs::weibull_fit<T> f = c.empty() ? cs::fit_weibull_mle(x) : cs::fit_weibull_mle(x, c);
  const reference::fit r = reference::weibull_mle(x, c);
  const T m_ref = static_cast<T>(r.m);
  const T s_ref = static_cast<T>(r.sigma0);
  const T l_ref = static_cast<T>(r.log_likelihood);
  const T x_max = *std::max_element(x.begin(), x.end());
  INFO("n = " << x.size() << ", m = " << f.m << " (reference " << m_ref << "), sigma0 = " << f.sigma0
              << " (reference " << s_ref << ")");
  CHECK(rel(f.m, m_ref) < tol_m<T>);
  CHECK(rel(f.sigma0, s_ref) < tol_m<T> * (T(1) + std::abs(std::log(s_ref / x_max))));
  // l is a sum of n terms of size up to m |ln x| + 1: absolute error of order eps times that sum.
  T scale = T(0);
  for (T v : x) scale += T(1) + f.m * std::abs(std::log(v));
  CHECK(std::abs(f.log_likelihood - l_ref) < tol_m<T> * scale);
  CHECK(f.n == x.size());
  CHECK(f.method == cs::fit_method::maximum_likelihood);
}

}  // namespace

TEMPLATE_TEST_CASE("MLE matches a 50-digit Newton solution on fixed data sets", "[stats][mle]", float, double,
                   long double) {
  using T = TestType;
  // A small strength sample (kPa-like numbers), and the same with two censored values.
  const std::vector<T> a = {T(1.2), T(2.3), T(0.7), T(1.9), T(3.1), T(2.2), T(1.4), T(0.95), T(2.8), T(1.6)};
  check_against_reference(a);
  check_against_reference(a, {false, false, false, false, true, false, false, false, true, false});
  // Ties, and a censored value above every failure.
  check_against_reference(std::vector<T>{T(2), T(2), T(3), T(3), T(5)});
  check_against_reference(std::vector<T>{T(2), T(2), T(3), T(7)}, {false, false, false, true});
  // Equal failures below a censored value: finite m (the failures are not at the largest value).
  check_against_reference(std::vector<T>{T(2), T(2), T(5)}, {false, false, true});
  // Simulated samples over the range of moduli: a huge spread (m = 0.3) and a tiny one (m = 300).
  check_against_reference(weibull_data<T>(40, T(0.3), T(1), 11));
  check_against_reference(weibull_data<T>(40, T(300), T(5e3), 12));
  check_against_reference(weibull_data<T>(200, T(3.5), T(2.9e6), 13));
}

TEST_CASE("MLE matches the 50-digit reference at the limits of double", "[stats][mle][extremes]") {
  // Data from 1e-300 to 1e300 (m near 0.05 spans them), and data near each limit with m = 1000.
  std::vector<double> wide = {1e-300, 3e-250, 1e-200, 5e-120, 1e-50, 1, 7e40, 1e100, 2e180, 1e300};
  check_against_reference(wide);
  const auto f = cs::fit_weibull_mle(wide);
  CHECK(f.m < 0.1);  // the spread of 600 decades means a modulus of a few hundredths
  check_against_reference(weibull_data<double>(30, 1000.0, 1e300, 21));
  check_against_reference(weibull_data<double>(30, 1000.0, 1e-300, 22));
  check_against_reference(weibull_data<double>(30, 0.05, 1.0, 23));
}

TEST_CASE("MLE at the limits of float", "[stats][mle][extremes]") {
  check_against_reference(std::vector<float>{1e-37f, 1e-20f, 3e-5f, 1.f, 2e10f, 1e37f, 3e38f});
  check_against_reference(weibull_data<float>(30, 1000.f, 1e38f, 31));
  check_against_reference(weibull_data<float>(30, 1000.f, 1e-37f, 32));
}

TEMPLATE_TEST_CASE("n = 2: the MLE is u*/d with u* tanh u* = 1", "[stats][mle][extremes]", float, double,
                   long double) {
  using T = TestType;
  // For two values the profile equation is d tanh(m d) = 1/m with d = |ln x1 - ln x2| / 2, so
  // m = u*/d, u* = 1.19967864025773... the root of u tanh u = 1; and sigma0^m = (x1^m + x2^m)/2
  // gives ln sigma0 = mean ln x + ln(cosh u*)/m.
  const long double u = 1.1996786402577338339L;
  for (auto [x1, x2] : {std::pair<T, T>{T(1), T(2)}, {T(3e-30), T(1e30)}, {T(1), T(1.0001)}}) {
    const std::vector<T> x = {x1, x2};
    const auto f = cs::fit_weibull_mle(x);
    const long double d = std::abs(std::log(static_cast<long double>(x2)) - std::log(static_cast<long double>(x1))) / 2;
    const long double m = u / d;
    const long double ls = (std::log(static_cast<long double>(x1)) + std::log(static_cast<long double>(x2))) / 2 +
                           std::log(std::cosh(u)) / m;
    CHECK(rel<long double>(f.m, m) < tol_m<T>);
    CHECK(std::abs(std::log(static_cast<long double>(f.sigma0)) - ls) < tol_m<T> * 4);
  }
}

TEMPLATE_TEST_CASE("scale and power equivariance, permutation invariance", "[stats][mle][properties]", float,
                   double, long double) {
  using T = TestType;
  const auto x = weibull_data<T>(60, T(2.5), T(7), 41);
  const auto f = cs::fit_weibull_mle(x);
  const T eps = std::numeric_limits<T>::epsilon();

  // x -> 2^k x leaves every ratio x/x_max, hence every y and m, bitwise unchanged.
  std::vector<T> x4 = x;
  for (T& v : x4) v *= T(1024);
  const auto f4 = cs::fit_weibull_mle(x4);
  CHECK(f4.m == f.m);
  CHECK(f4.sigma0 == f.sigma0 * T(1024));
  // A scale that rounds: each value moves by <= eps/2 relative, so ln x by eps/2, and m by
  // the same order (conditioning as in tol_m).
  std::vector<T> x3 = x;
  for (T& v : x3) v *= T(3.7);
  const auto f3 = cs::fit_weibull_mle(x3);
  CHECK(rel(f3.m, f.m) < tol_m<T>);
  CHECK(rel(f3.sigma0, f.sigma0 * T(3.7)) < tol_m<T>);
  // Log-likelihood of density in 1/x: l(c x) = l(x) - n ln c.
  CHECK(std::abs(f3.log_likelihood - (f.log_likelihood - T(60) * std::log(T(3.7)))) < T(1e3) * eps * T(60));
  // x -> x^2: m -> m/2, sigma0 -> sigma0^2.
  std::vector<T> xx = x;
  for (T& v : xx) v *= v;
  const auto f2 = cs::fit_weibull_mle(xx);
  CHECK(rel(f2.m, f.m / T(2)) < tol_m<T>);
  CHECK(rel(f2.sigma0, f.sigma0 * f.sigma0) < T(4) * tol_m<T>);

  // Permutations change only the order of compensated sums: a few eps.
  std::vector<T> p = x;
  std::reverse(p.begin(), p.end());
  std::rotate(p.begin(), p.begin() + 17, p.end());
  const auto fp = cs::fit_weibull_mle(p);
  CHECK(rel(fp.m, f.m) < T(16) * eps * T(20));
  CHECK(rel(fp.sigma0, f.sigma0) < T(16) * eps * T(20));
}

TEMPLATE_TEST_CASE("n = 10^6 values: large-sample accuracy, no loss in float", "[stats][mle][extremes]", float,
                   double) {
  using T = TestType;
#ifdef CRUSH_SANITIZED
  const std::size_t n = 100000;
#else
  const std::size_t n = 1000000;
#endif
  const auto x = weibull_data<T>(n, T(3), T(2), 51);
  const auto f = cs::fit_weibull_mle(x);
  // sd(m_hat) = m sqrt(0.608/n) (Fisher information); 6 sd bound the sampling error. In float,
  // plain sums of 10^6 terms would err by ~n eps ~ 6 % and fail this; compensated sums do not.
  const double sd_m = 3.0 * std::sqrt(0.608 / static_cast<double>(n));
  const double sd_s = 2.0 / 3.0 * std::sqrt(1.109 / static_cast<double>(n));
  CHECK(std::abs(static_cast<double>(f.m) - 3.0) < 6 * sd_m);
  CHECK(std::abs(static_cast<double>(f.sigma0) - 2.0) < 6 * sd_s);
  if constexpr (std::is_same_v<T, float>) {
    // The float fit agrees with the double fit of the same (float) values to float accuracy.
    const std::vector<double> xd(x.begin(), x.end());
    const auto fd = cs::fit_weibull_mle(xd);
    CHECK(std::abs(f.m - fd.m) / fd.m < 1e-4);
    CHECK(std::abs(f.sigma0 - fd.sigma0) / fd.sigma0 < 1e-5);
  }
}

TEMPLATE_TEST_CASE("the MLE maximises the likelihood", "[stats][mle][properties]", float, double, long double) {
  using T = TestType;
  const auto x = weibull_data<T>(25, T(4), T(3), 61);
  const std::vector<bool> c = {false, true, false, false, false, false, false, true, false, false, false, false, false,
                               false, false, false, false, false, false, false, false, false, false, false, false};
  const auto f = cs::fit_weibull_mle(x, c);
  CHECK(f.failures == 23);
  CHECK(f.censored() == 2);
  // The closed-form log-likelihood at the optimum equals the general formula there, and moving
  // either parameter by 1 % lowers it.
  bool flags[25];
  for (std::size_t i = 0; i < 25; ++i) flags[i] = c[i];
  const std::span<const bool> fl(flags, 25);
  const T l0 = cs::detail::log_likelihood<T>(x, fl, f.m, f.sigma0);
  CHECK(std::abs(l0 - f.log_likelihood) < T(100) * std::numeric_limits<T>::epsilon() * T(25) * T(10));
  for (T dm : {T(0.99), T(1.01)}) CHECK(cs::detail::log_likelihood<T>(x, fl, f.m * dm, f.sigma0) < l0);
  for (T ds : {T(0.99), T(1.01)}) CHECK(cs::detail::log_likelihood<T>(x, fl, f.m, f.sigma0 * ds) < l0);
}
