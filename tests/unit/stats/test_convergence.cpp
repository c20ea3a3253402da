// Tests of crush/stats/convergence.hpp: running fits at the checkpoints and the stabilisation
// rule, recomputed here from its definition.
#include <crush/stats/convergence.hpp>
#include <crush/stats/weibull_sample.hpp>

#include <catch2/catch.hpp>

#include <vector>

namespace cs = crush::stats;

TEMPLATE_TEST_CASE("running fits and the stabilisation point", "[stats][convergence]", float, double, long double) {
  using T = TestType;
  auto g = crush::make_stream(10, 0);
  std::vector<T> x(620);
  for (T& v : x) v = cs::sample_weibull(g, T(2.1), T(1.5));
  const auto r = cs::running_fit(x, 50, T(0.9));
  REQUIRE(r.points.size() == 13);  // 50, 100, ..., 600, and 620
  CHECK(r.points.front().n == 50);
  CHECK(r.points[11].n == 600);
  CHECK(r.points.back().n == 620);
  const auto full = cs::fit_weibull_mle(x);
  CHECK(r.points.back().fit.m == full.m);
  CHECK(r.points.back().m_unbiased == Approx(cs::unbiased_modulus(full)));
  for (const auto& p : r.points) {
    CHECK(p.fit.n == p.n);
    CHECK((p.bounds.m_low < p.fit.m && p.fit.m < p.bounds.m_high));
  }
  // The rule, from its definition: the first checkpoint from which every estimate is inside
  // the final bounds.
  const auto& fin = r.points.back().bounds;
  std::size_t expect = r.points.back().n;
  for (std::size_t i = r.points.size(); i-- > 0;) {
    const auto& f = r.points[i].fit;
    if (!(fin.m_low <= f.m && f.m <= fin.m_high && fin.sigma0_low <= f.sigma0 && f.sigma0 <= fin.sigma0_high)) break;
    expect = r.points[i].n;
  }
  CHECK(r.stabilised_at == expect);
  CHECK(r.stabilised == (expect < 620));
  // A sample whose first half comes from another law cannot stabilise before the switch.
  std::vector<T> y(400);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = cs::sample_weibull(g, T(i < 200 ? 8 : 2), T(i < 200 ? 3 : 1));
  const auto ry = cs::running_fit(y, 40, T(0.9));
  CHECK(ry.stabilised_at > 200);
}
