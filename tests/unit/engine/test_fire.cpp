// FIRE quasi-static loading: equilibrium against analytic and explicit answers, the avalanche,
// and the onset flaws.
#include "engine_fixtures.hpp"

#include <crush/agglomerate/orientation.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/fire.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

using namespace crush;

TEST_CASE("FIRE reaches the analytic equilibrium of a chain between platens", "[engine][fire]") {
  // Springs in series (see test_scene.cpp): k = E r / n for rigid platens. FIRE's equilibrium
  // has residual forces below tol x F, so the platen force is k u to ~ n x tol relative.
  const double r = 3e-5, e = 100e6;
  const std::size_t n = 5;
  using S = scene<double, minimal_features, yade_cohesive<double>, unbreakable>;
  S::parameters p;
  p.platen_young = std::numeric_limits<double>::infinity();
  const auto g = test::chain<double>(n, r);
  test_options<double> o;
  o.max_strain = 1e-4;
  o.stop_drop = 0;
  fire_relaxation fire;
  fire.options.increment_strain = 2e-5;
  fire.options.force_tolerance = 1e-6;
  diametral_test<S, fire_relaxation> t(g, p, o, fire);
  force_curve<double> curve;
  curve.every = 1;
  const auto res = t.run(test::uniform_strengths(g.bond_count(), 1.0, 1.0), observers(curve));
  const double k = e * r / static_cast<double>(n);
  for (const auto& pt : curve.points) {
    CHECK(pt.force_top == Approx(k * pt.displacement).epsilon(1e-5).margin(1e-12));
    CHECK(pt.force_bottom == Approx(pt.force_top).epsilon(1e-5).margin(1e-12));  // equilibrium
  }
  CHECK(res.steps == 6);  // load steps at 0, 1, ..., 5 increments: the cap is 5 increments
  CHECK(res.dt == 0.0);
}

TEST_CASE("FIRE and a slow, heavily damped explicit run reach the same elastic state", "[engine][fire]") {
  // A random grain with unbreakable bonds, seated stably (else it rolls between the frictionless
  // platens and carries nothing), loaded to a small strain: the force at the cap from FIRE and
  // from the explicit solver at 1 mm/s with strong damping agree to the explicit run's dynamic
  // lag (measured 0.1 % on this grain); 2 % allows for that lag and FIRE's tolerance.
  auto g = test::small_grain<double>(5);
  seat_stably(g);
  using S = scene<double, yade_features, yade_cohesive<double>, unbreakable>;
  test_options<double> o;
  o.max_strain = 2e-3;
  o.stop_drop = 0;
  o.velocity = 1e-3;
  fire_relaxation fire;
  fire.options.increment_strain = 1e-4;
  fire.options.force_tolerance = 1e-6;
  diametral_test<S, fire_relaxation> tf(g, {}, o, fire);
  diametral_test<S, leapfrog<cundall_damping>> te(g, {}, o, leapfrog<cundall_damping>{{0.8}});
  const auto st = test::uniform_strengths(g.bond_count(), 1.0, 1.0);
  const auto rf = tf.run(st);
  const auto re = te.run(st);
  CHECK(rf.final_force_top == Approx(re.final_force_top).epsilon(0.02));
  CHECK(rf.final_force_top > 1e-4);  // carried: about kn x strain x height
}

TEST_CASE("FIRE: the avalanche breaks bonds at fixed displacement; onset flaws", "[engine][fire]") {
  const auto g = test::small_grain<double>(9);
  using S = scene<double, yade_features, yade_cohesive<double>, tension_or_shear>;
  auto eng = make_stream(3, 0);
  const rectified_normal<double> d(500e3, 700e3);
  const auto st = sample_bond_strengths(g, d, d, eng);
  std::size_t flaws = 0;
  for (std::size_t b = 0; b < g.bond_count(); ++b) flaws += (st.normal[b] == 0 || st.shear[b] == 0);
  REQUIRE(flaws > 0);

  test_options<double> o;
  o.max_strain = 0.02;
  o.stop_drop = 0;
  fire_relaxation fire;
  fire.options.increment_strain = 2e-4;
  fire.options.force_tolerance = 1e-4;
  diametral_test<S, fire_relaxation> t(g, {}, o, fire);
  break_log<double> log;
  const auto res = t.run(st, observers(log));
  // By default the flaws break at the onset (load step 0), as every explicit run breaks them.
  std::size_t at_zero = 0;
  for (const auto& b : log.events) at_zero += (b.step == 0);
  CHECK(at_zero >= flaws);
  CHECK(res.bonds_broken == log.events.size());

  o.break_flaws_at_onset = false;  // the quasi-static alternative: only flaws in tension break
  diametral_test<S, fire_relaxation> q(g, {}, o, fire);
  break_log<double> qlog;
  q.run(st, observers(qlog));
  std::size_t q_at_zero = 0;
  for (const auto& b : qlog.events) q_at_zero += (b.step == 0);
  CHECK(q_at_zero < flaws);  // at zero load no bond is in tension: none breaks
}

TEST_CASE("FIRE: with committed history the equilibrium does not depend on the relaxation's path",
          "[engine][fire]") {
  // The shear springs are incremental (YADE): were every FIRE iteration to update their history,
  // the state at an equilibrium would depend on the zig-zag path of the relaxation (on the paper's
  // law and a 60-sphere grain the first break moved by up to 25 % with the FIRE constants;
  // docs/speed-accuracy.md). Each evaluation starts from the last equilibrium's history instead,
  // so the equilibrium is a function of the platen displacement. Two relaxations with different
  // FIRE constants (different paths) to a tight tolerance must then agree: the force at every
  // load step before the first break to 1e-6 relative or 1e-9 N (1e-5 of the force scale kn x
  // increment, about 1e-4 N here; measured: 1e-4 relative at tolerance 1e-6, shrinking with it), and the first break at the same load step give or take one (a bond within the
  // tolerance of its threshold may go either way; measured: 222 and 225 at tolerance 1e-8, 223 and
  // 223 at 1e-10).
  auto g = test::small_grain<double>(5);
  seat_stably(g);
  using S = scene<double, yade_features, yade_cohesive<double, true>, tension_or_shear>;
  test_options<double> o;
  o.max_strain = 0.03;
  o.stop_drop = 0;
  o.break_flaws_at_onset = false;
  const auto st = test::uniform_strengths(g.bond_count(), 9e-4, 9e-4);
  struct outcome {
    std::vector<double> force;
    std::uint64_t first_break;
  };
  auto run = [&](double alpha_start, double f_inc) {
    fire_relaxation fire;
    fire.options.increment_strain = 1e-4;
    fire.options.force_tolerance = 1e-10;
    fire.options.alpha_start = alpha_start;
    fire.options.f_inc = f_inc;
    REQUIRE(fire.options.committed_history);  // the default
    diametral_test<S, fire_relaxation> t(g, {}, o, fire);
    force_curve<double> curve;
    curve.every = 1;
    break_log<double> log;
    t.run(st, observers(curve, log));
    REQUIRE_FALSE(log.events.empty());
    outcome r{{}, log.events.front().step};
    for (const auto& pt : curve.points) r.force.push_back(pt.force_top);
    return r;
  };
  const outcome a = run(0.1, 1.1), b = run(0.3, 1.02);
  INFO("first break at load step " << a.first_break << " and " << b.first_break);
  CHECK((a.first_break + 1 >= b.first_break && b.first_break + 1 >= a.first_break));
  const std::uint64_t before = std::min(a.first_break, b.first_break);
  REQUIRE(before > 3);  // the test must load the grain before its first break
  for (std::uint64_t k = 1; k < before; ++k) {
    INFO("load step " << k);
    CHECK(a.force[k] == Approx(b.force[k]).epsilon(1e-6).margin(1e-9));
  }
}
