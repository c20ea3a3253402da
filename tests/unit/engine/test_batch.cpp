// The batched bond set of yade_cohesive (structure of arrays, vectorisable loop) against the
// generic scalar set: the same physics, step for step.
#include "engine_fixtures.hpp"

#include <crush/fixture/diametral_test.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace crush;

namespace {
// The same law under another name: it does not opt into the batched set, so the scene uses the
// generic set and the scalar step() for every bond.
template <class T, bool Moments = false>
struct scalar_yade : yade_cohesive<T, Moments> {};

// Runs both scenes on unbreakable bonds and compares the force on the top platen over the first
// 1000 steps. (With breakable bonds the flaws break at the onset, step 2, so the elastic stretch
// before the first break is a couple of steps only.)
template <class Batched, class Scalar, class T, class... Criterion>
void check_same_elastic_curve(const agglomerate<T>& g, const test_options<T>& o, const Criterion&... crit) {
  diametral_test<Batched> tb(g, {}, o, {}, crit...);
  diametral_test<Scalar> ts(g, {}, o, {}, crit...);
  bond_strengths<T> st;
  st.normal.assign(g.bond_count(), T(1e30));
  st.shear.assign(g.bond_count(), T(1e30));
  force_curve<T> cb, cs;
  cb.every = cs.every = 1;
  const auto rb = tb.run(st, observers(cb));
  ts.run(st, observers(cs));
  REQUIRE(cb.points.size() == cs.points.size());
  REQUIRE(cb.points.size() >= 1000);
  // The loops contract different products into fused multiply-adds: a few ulp per step, which
  // accumulate about linearly with the number of steps n at first. Allowed: 10 n eps of the peak
  // (measured over these 1000 steps: at most 6.2 n eps, float with moments; 2.4 n eps in double).
  // Later the grain leaves the top platen and meets it again, which amplifies any difference
  // exponentially (double with moments: 1e-14 of the peak at step 150, 3e-7 at step 3750), so
  // the window stops before. A bond's force or torque left out of the scatter once per block of
  // 64 moves the curve by 3e10 n eps or more.
  const std::size_t steps = std::min<std::size_t>(cb.points.size(), 1000);
  const double n = double(steps);
  const double allowed = 10 * n * double(std::numeric_limits<T>::epsilon());
  double worst = 0;
  for (std::size_t k = 0; k < steps; ++k)
    worst = std::max(worst, std::abs(double(cb.points[k].force_top) - double(cs.points[k].force_top)) /
                                double(rb.peak_force));
  INFO("largest difference " << worst << " of the peak, allowed " << allowed);
  CHECK(worst < allowed);
}
}  // namespace

static_assert(std::is_same_v<bond_set_for<yade_cohesive<double>>, yade_cohesive_batch_set<double>>);
static_assert(std::is_same_v<bond_set_for<scalar_yade<double>>, generic_bond_set<scalar_yade<double>>>);
static_assert(std::is_same_v<bond_set_for<yade_cohesive<double, true>>, yade_cohesive_batch_set<double, true>>);

TEMPLATE_TEST_CASE_SIG("batched and scalar bond loops give the same test", "[engine][batch]",
                       ((typename T, bool M), T, M), (float, false), (double, false), (float, true), (double, true)) {
  const auto g = test::small_grain<T>(3);
  auto eng = make_stream(11, 0);
  const rectified_normal<T> dist(T(500e3), T(700e3));
  const auto st = sample_bond_strengths(g, dist, dist, eng);
  test_options<T> o;
  o.velocity = T(0.05);
  o.max_strain = T(0.05);
  for (const auto rule : {failure_rule::tension_or_shear, failure_rule::linear_interaction_sum}) {
    using batched = scene<T, yade_features, yade_cohesive<T, M>, selectable_criterion>;
    using scalar = scene<T, yade_features, scalar_yade<T, M>, selectable_criterion>;
    check_same_elastic_curve<batched, scalar>(g, o, selectable_criterion{rule});
    diametral_test<batched> tb(g, {}, o, {}, selectable_criterion{rule});
    diametral_test<scalar> ts(g, {}, o, {}, selectable_criterion{rule});
    break_log<T> lb, ls;
    force_curve<T> cb, cs;
    cb.every = cs.every = 1;
    const auto rb = tb.run(st, observers(lb, cb));
    const auto rs = ts.run(st, observers(ls, cs));
    // The two loops evaluate the same expressions; contraction into fused multiply-adds may
    // differ (a few ulp per step), which a breaking test amplifies only after breaks begin. The
    // sequence of breaks until then, and the elastic curve before it, must agree.
    REQUIRE(!lb.events.empty());
    REQUIRE(!ls.events.empty());
    CHECK(lb.events[0].bond == ls.events[0].bond);
    CHECK(lb.events[0].step == ls.events[0].step);
    CHECK(lb.events[0].mode == ls.events[0].mode);
    const std::uint64_t first = lb.events[0].step;
    for (std::uint64_t k = 0; k < first && k < cb.points.size(); ++k)
      REQUIRE(double(cb.points[k].force_top) ==
              Approx(double(cs.points[k].force_top)).epsilon(1e-9).margin(1e-12 * double(rb.peak_force)));
    // Both runs complete with results of the same order (single runs are chaotic after breaks).
    CHECK(rs.peak_force > 0);
    CHECK(rb.peak_force > 0);
  }
}

TEMPLATE_TEST_CASE("batched and scalar bond loops agree without rotations", "[engine][batch]", float, double) {
  // The scene without spins hands the bond set no torque array (the scatter's force-only path).
  using T = TestType;
  constexpr scene_features translations_only{false, false, false, false};
  const auto g = test::small_grain<T>(3);
  test_options<T> o;
  o.velocity = T(0.05);
  o.max_strain = T(0.05);
  using batched = scene<T, translations_only, yade_cohesive<T>, tension_or_shear>;
  using scalar = scene<T, translations_only, scalar_yade<T>, tension_or_shear>;
  SECTION("unbreakable: the whole curve") { check_same_elastic_curve<batched, scalar>(g, o); }
  SECTION("breakable: the same first breaks") {
    auto eng = make_stream(12, 0);
    const rectified_normal<T> dist(T(500e3), T(700e3));
    const auto st = sample_bond_strengths(g, dist, dist, eng);
    diametral_test<batched> tb(g, {}, o);
    diametral_test<scalar> ts(g, {}, o);
    break_log<T> lb, ls;
    tb.run(st, observers(lb));
    ts.run(st, observers(ls));
    REQUIRE(lb.events.size() > 1);
    REQUIRE(ls.events.size() > 1);
    CHECK(lb.events[0].bond == ls.events[0].bond);
    CHECK(lb.events[0].step == ls.events[0].step);
    CHECK(lb.events[0].mode == ls.events[0].mode);
  }
}
