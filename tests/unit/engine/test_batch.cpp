// The batched bond set of yade_cohesive (structure of arrays, vectorisable loop) against the
// generic scalar set: the same physics, step for step.
#include "engine_fixtures.hpp"

#include <crush/fixture/diametral_test.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

using namespace crush;

namespace {
// The same law under another name: it does not opt into the batched set, so the scene uses the
// generic set and the scalar step() for every bond.
template <class T, bool Moments = false>
struct scalar_yade : yade_cohesive<T, Moments> {};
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
