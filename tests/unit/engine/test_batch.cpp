// The batched bond set of yade_cohesive (structure of arrays, vectorisable loop) against the
// generic scalar set: the same physics, step for step.
#include "engine_fixtures.hpp"
#include "../../../benchmarks/yade/paper_particle.hpp"

#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/time_step.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

using namespace crush;

namespace {
// The same law under another name: it does not opt into the batched set, so the scene uses the
// generic set and the scalar step() for every bond.
template <class T, bool Moments = false>
struct scalar_yade : yade_cohesive<T, Moments> {};

// Runs both scenes on unbreakable bonds for 1000 steps and compares the force on the top platen.
// (With breakable bonds the flaws break at the onset, step 2, so the elastic stretch before the
// first break is a couple of steps only.)
template <class Batched, class Scalar, class T, class... Criterion>
void check_same_elastic_curve(const agglomerate<T>& g, test_options<T> o, const Criterion&... crit) {
  constexpr std::size_t steps = 1000;
  o.max_steps = steps;
  diametral_test<Batched> tb(g, {}, o, {}, crit...);
  diametral_test<Scalar> ts(g, {}, o, {}, crit...);
  bond_strengths<T> st;
  st.normal.assign(g.bond_count(), T(1e30));
  st.shear.assign(g.bond_count(), T(1e30));
  force_curve<T> cb, cs;
  cb.every = cs.every = 1;
  tb.run(st, observers(cb));
  ts.run(st, observers(cs));
  REQUIRE(cb.points.size() == cs.points.size());
  REQUIRE(cb.points.size() >= steps);
  double scale = 0;
  for (std::size_t k = 0; k < steps; ++k) scale = std::max(scale, std::abs(double(cs.points[k].force_top)));
  REQUIRE(scale > 0);
  // The loops contract different products into fused multiply-adds, a few ulp per step, which
  // the dynamics then carry and amplify (the grain leaves the top platen near step 900 and meets
  // it again, after which any difference grows exponentially: 1e-14 of the peak at step 150, 3e-7
  // at step 3750 in double with moments). So the bound is empirical, not derived: the largest
  // difference over these 1000 steps, relative to the largest force in them, measured in the
  // generic, AVX2 and AVX-512VL builds, is 3.2e4 eps (float with moments) and at most 2.4e4 eps in
  // double; the amplification is the dynamics', not the type's, so the bound is in eps. Allowed:
  // 1e5 eps. A bond's force left out of the scatter once per block moves it by 1e14 eps or more
  // (double); a change of summation order it cannot see, the bitwise test below does.
  const double eps = double(std::numeric_limits<T>::epsilon());
  const double allowed = 1e5 * eps;
  double worst = 0;
  for (std::size_t k = 0; k < steps; ++k)
    worst = std::max(worst, std::abs(double(cb.points[k].force_top) - double(cs.points[k].force_top)) / scale);
  INFO("largest difference " << worst << " of the largest force, allowed " << allowed);
  CHECK(worst < allowed);
}

// One step of two copies of the scene's batched set, one with the AVX-512VL scatter and one forced
// to the scalar scatter: forces, torques, the flagged bonds' responses and every bond's history
// must be the same to the bit. In a build without AVX-512VL both copies take the scalar scatter
// (the check passes trivially); test_engine_avx512 is the build where it bites. Returns the
// number of flagged bonds (those the scalar law step redid).
template <class Scene>
std::size_t check_vector_scatter_is_scalar_scatter(const Scene& sc, typename Scene::value_type dt) {
  using T = typename Scene::value_type;
  const auto& pt = sc.particles();
  sphere_view<T> sv;
  sv.u = pt.u[0].data(), sv.v = pt.v[0].data(), sv.radius = pt.radius.data();
  if constexpr (requires { pt.w[0].data(); }) sv.w = pt.w[0].data();
  if constexpr (requires { pt.q.data(); }) sv.q = pt.q.data();
  auto vec = sc.bonds();
  auto ref = sc.bonds();
  ref.set_vector_scatter(false);
  const std::size_t n3 = 3 * pt.u.size();
  struct output {
    std::vector<T> f, t;
    std::vector<std::size_t> flagged;
  };
  auto step = [&](auto& set, output& o) {
    o.f.assign(n3, T(0));
    o.t.assign(n3, T(0));
    const force_view<T> out{o.f.data(), sv.w ? o.t.data() : nullptr};
    set.step_all(sc.params().bond, sv, dt, tension_or_shear{}, out, [&](std::size_t b, const pair_response<T>& r) {
      o.flagged.push_back(b);
      for (int c = 0; c < 3; ++c) {
        o.f[3 * set.i(b) + c] += r.force1[c], o.f[3 * set.j(b) + c] -= r.force1[c];
        if (out.t) o.t[3 * set.i(b) + c] += r.torque1[c], o.t[3 * set.j(b) + c] += r.torque2[c];
      }
    });
  };
  output a, b;
  step(vec, a);
  step(ref, b);
  CHECK(a.flagged == b.flagged);
  CHECK(std::memcmp(a.f.data(), b.f.data(), n3 * sizeof(T)) == 0);
  CHECK(std::memcmp(a.t.data(), b.t.data(), n3 * sizeof(T)) == 0);
  std::size_t histories_differ = 0;
  for (std::size_t k = 0; k < vec.size(); ++k) {
    const auto sa = vec.state(k), sb = ref.state(k);
    histories_differ += !(sa.normal == sb.normal && sa.shear_force == sb.shear_force && sa.unp == sb.unp &&
                          sa.cohesion_broken == sb.cohesion_broken);
  }
  CHECK(histories_differ == 0);
  return a.flagged.size();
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
  const auto g = test::small_grain<T>(3);
  test_options<T> o;
  o.velocity = T(0.05);
  o.max_strain = T(0.05);
  using batched = scene<T, minimal_features, yade_cohesive<T>, tension_or_shear>;
  using scalar = scene<T, minimal_features, scalar_yade<T>, tension_or_shear>;
  SECTION("unbreakable: the first 1000 steps") { check_same_elastic_curve<batched, scalar>(g, o); }
  SECTION("breakable: the same first break") {
    auto eng = make_stream(12, 0);
    const rectified_normal<T> dist(T(500e3), T(700e3));
    const auto st = sample_bond_strengths(g, dist, dist, eng);
    diametral_test<batched> tb(g, {}, o);
    diametral_test<scalar> ts(g, {}, o);
    break_log<T> lb, ls;
    tb.run(st, observers(lb));
    ts.run(st, observers(ls));
    REQUIRE(!lb.events.empty());
    REQUIRE(!ls.events.empty());
    CHECK(lb.events[0].bond == ls.events[0].bond);
    CHECK(lb.events[0].step == ls.events[0].step);
    CHECK(lb.events[0].mode == ls.events[0].mode);
  }
}

TEMPLATE_TEST_CASE_SIG("the vector scatter is the scalar scatter to the bit", "[engine][batch]",
                       ((scene_features F, bool M), F, M), (yade_features, false), (yade_features, true),
                       (minimal_features, false)) {
  // The paper's particle (1449 bonds, blocks of 64, the last of 41) in a fast breakable test,
  // checked every 100 steps: flagged bonds (breaking, opening, sliding) among unflagged ones.
  auto g = yade_data::paper_particle<double>();
  REQUIRE(g.bond_count() == 1449);
  auto eng = make_stream(13, 0);
  const rectified_normal<double> dist(500e3, 700e3);
  const auto st = sample_bond_strengths(g, dist, dist, eng);
  using S = scene<double, F, yade_cohesive<double, M>, tension_or_shear>;
  typename S::parameters p;
  S sc(g, st, p);
  sc.set_top_velocity(-0.05);
  leapfrog<cundall_damping> lf;
  const double dt = 0.5 * p_wave_time_step(g.radii, p.spheres.young, p.spheres.density);
  std::size_t checks = 0, mixed = 0;
  for (int k = 1; k <= 2000; ++k) {
    lf.step(sc, dt);
    if (k % 100 != 0) continue;
    const std::size_t flagged = check_vector_scatter_is_scalar_scatter(sc, dt);
    ++checks;
    if (flagged > 0 && 4 * flagged < sc.bonds().size()) ++mixed;  // groups of four both ways
  }
  // The check must have met groups with a flagged bond among vector ones (measured: 9, 10 and 20
  // of the 20 checks for the three scenes).
  INFO(mixed << " of " << checks << " checks with flagged bonds among unflagged ones");
  CHECK(mixed >= 1);
}
