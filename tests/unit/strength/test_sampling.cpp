// Tests of crush/strength/sampling.hpp: strengths per bond from cohesions by YADE's area rule,
// independent or one-draw, deterministic for a stream, allocation-free when warm, and a
// user-defined distribution working like a shipped one.
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

#include <cmath>

namespace user {
// A distribution written outside crush: exponential with rate lambda, by inverse CDF.
struct exponential {
  using value_type = double;
  double rate;
  template <class E>
  double sample(E& g) const { return -std::log1p(-crush::uniform01<double>(g)) / rate; }
};
double cdf(const exponential& d, double x) { return x <= 0 ? 0 : -std::expm1(-d.rate * x); }
double mean(const exponential& d) { return 1 / d.rate; }
}  // namespace user

static_assert(crush::StrengthDistribution<user::exponential>);
static_assert(!crush::QuantileDistribution<user::exponential>);

namespace {
crush::agglomerate<double> three_bonds() {
  crush::agglomerate<double> a;
  a.centres = {{0, 0, 0}, {3e-5, 0, 0}, {0, 5e-5, 0}, {5e-5, 5e-5, 0}};
  a.radii = {1.5e-5, 2e-5, 3e-5, 2.5e-5};
  a.bonds = {{0, 1}, {1, 3}, {2, 3}};
  a.bond_length = {3e-5, 5e-5, 5e-5};
  return a;
}
}  // namespace

TEST_CASE("sampling: YADE area rule C min(R1,R2)^2, independent draws", "[strength][sampling]") {
  const auto a = three_bonds();
  const crush::constant<double> c(1e6);
  crush::random_engine g = crush::make_stream(1, 0);
  const auto s = crush::sample_bond_strengths(a, c, crush::constant<double>(2e6), g);
  REQUIRE(s.size() == 3);
  CHECK(s.normal[0] == Approx(1e6 * 1.5e-5 * 1.5e-5));
  CHECK(s.shear[1] == Approx(2e6 * 2e-5 * 2e-5));
  CHECK(s.normal[2] == Approx(1e6 * 2.5e-5 * 2.5e-5));
  s.validate(a.bonds.size());
  const auto f = crush::sample_bond_strengths(a, c, c, g, crush::strength_draw::independent, crush::force_units{});
  CHECK(f.normal[0] == 1e6);
  const auto d = crush::sample_bond_strengths(a, c, c, g, crush::strength_draw::independent, crush::disc_area{});
  CHECK(d.normal[0] == Approx(1e6 * 3.14159265358979 * 1.5e-5 * 1.5e-5));
}

TEST_CASE("sampling: deterministic for a stream, allocation-free when warm", "[strength][sampling]") {
  const auto a = three_bonds();
  const crush::rectified_normal<double> rn(500e3, 700e3);
  crush::random_engine g1 = crush::make_stream(7, 3), g2 = crush::make_stream(7, 3);
  crush::bond_strengths<double> s1, s2;
  crush::sample_bond_strengths(a, rn, rn, g1, s1);
  crush::sample_bond_strengths(a, rn, rn, g2, s2);
  CHECK(s1.normal == s2.normal);
  CHECK(s1.shear == s2.shear);
  const double* p = s1.normal.data();
  crush::sample_bond_strengths(a, rn, rn, g1, s1);
  CHECK(s1.normal.data() == p);
  CHECK(s1.normal != s2.normal);  // the stream moved on
  // Independent: normal then shear from consecutive uniforms.
  crush::random_engine h = crush::make_stream(7, 3);
  const double u0 = crush::uniform01<double>(h), u1 = crush::uniform01<double>(h);
  CHECK(s2.normal[0] == Approx(1.5e-5 * 1.5e-5 * quantile(rn, u0)));
  CHECK(s2.shear[0] == Approx(1.5e-5 * 1.5e-5 * quantile(rn, u1)));
}

TEST_CASE("sampling: one draw per bond drives both strengths (comonotone)", "[strength][sampling]") {
  const auto a = three_bonds();
  const crush::rectified_normal<double> n(500e3, 700e3);
  const crush::weibull<double> s(2.0, 1e6);
  crush::random_engine g = crush::make_stream(2, 0), h = g;
  const auto st = crush::sample_bond_strengths(a, n, s, g, crush::strength_draw::one_draw);
  for (std::size_t b = 0; b < 3; ++b) {
    const double u = crush::uniform01<double>(h);
    const double area = crush::yade_bond_area(a.radii[a.bonds[b].i], a.radii[a.bonds[b].j]);
    CHECK(st.normal[b] == Approx(area * quantile(n, u)));
    CHECK(st.shear[b] == Approx(area * quantile(s, u)));
  }
  const user::exponential e{1e-6};
  CHECK_THROWS_AS(crush::sample_bond_strengths(a, e, e, g, crush::strength_draw::one_draw), crush::invalid_argument);
}

TEST_CASE("sampling: a user-defined distribution works like a shipped one", "[strength][sampling]") {
  const auto a = three_bonds();
  const user::exponential e{1.0 / 400e3};
  crush::random_engine g = crush::make_stream(5, 0);
  const auto st = crush::sample_bond_strengths(a, e, crush::rectified_normal<double>(5e5, 7e5), g);
  CHECK(st.size() == 3);
  for (double v : st.normal) CHECK(v > 0);
  const auto coh = crush::strengths_from_cohesion(a, {1e6, 2e6, 3e6}, {0.0, 0.0, 1e6});
  CHECK(coh.normal[2] == Approx(3e6 * 2.5e-5 * 2.5e-5));
  CHECK(coh.shear[0] == 0.0);
  CHECK_THROWS_AS(crush::strengths_from_cohesion(a, {1.0}, {1.0}), crush::invalid_argument);
}
