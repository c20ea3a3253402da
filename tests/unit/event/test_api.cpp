// The event-driven test as the fixture's users see it: results, observers and recorders, stop
// rules, options, validation, determinism, and the two ways of following the factorisation.
#include "../engine/engine_fixtures.hpp"
#include "event_fixtures.hpp"

#include <crush/fixture/configured_test.hpp>
#include <crush/fixture/observers.hpp>
#include <crush/solve/event_driven.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <catch2/catch.hpp>

#include <limits>

using namespace crush;

namespace {
struct counting_observer {
  int starts = 0, ends = 0;
  std::uint64_t steps = 0, breaks = 0, last_step = 0;
  bool ordered = true;
  template <class S>
  void on_start(const S&) { ++starts; }
  template <class S>
  void on_step(const S& scene, const step_info<double>& s) {
    ordered = ordered && s.step == steps && scene.kinetic_energy() == 0.0 && scene.particles().size() == 7;
    last_step = s.step;
    ++steps;
  }
  void on_break(const break_info<double>& b) {
    ordered = ordered && b.step == steps;  // delivered before the step that reports its state
    ++breaks;
  }
  template <class S, class R>
  void on_end(const S&, const R&) { ++ends; }
};

struct stop_at {
  std::uint64_t n;
  control on_step(const step_info<double>& s) { return s.step + 1 >= n ? control::stop : control::proceed; }
};

bond_strengths<double> paper_like(const agglomerate<double>& g, std::uint64_t seed) {
  auto eng = make_stream(seed, 0);
  const rectified_normal<double> d(5e5, 7e5);  // the paper's 500 +- 700 kPa, as forces by YADE's area rule
  return sample_bond_strengths(g, d, d, eng);
}
}  // namespace

TEST_CASE("results, observers and recorders of the explicit fixture work unchanged", "[event][api]") {
  const double r = 3e-5;
  const auto g = event_test::bow<double>(r);
  auto st = event_test::strengths<double>(g.bond_count(), 1.0, 1.0);
  st.normal[3] = 1e-4;
  test_options<double> o;
  o.stop_drop = 0;
  event_driven_test<double> t(g, material<double>{}, std::numeric_limits<double>::infinity(), o);
  counting_observer c;
  force_curve<double> curve;
  curve.every = 1;
  break_log<double> log;
  energy_recorder<double> energy;
  energy.every = 1;
  const auto res = t.run(st, observers(c, curve, log, energy));
  CHECK(c.starts == 1);
  CHECK(c.ends == 1);
  CHECK(c.ordered);
  CHECK(c.steps == res.steps);  // steps = reported equilibrium states
  CHECK(c.breaks == res.bonds_broken);
  CHECK(log.events.size() == res.bonds_broken);
  CHECK(curve.points.size() == res.steps);
  CHECK(curve.points.back().displacement == res.final_displacement);
  CHECK(curve.points.front().displacement == 0.0);
  CHECK(res.final_time == Approx(res.final_displacement / o.velocity));  // time = D / v
  // The middle tie bond, at x = 0 up to the rigid x-shift the frictionless platens leave free (a
  // null mode, pinned at one sphere: the midpoint moves by up to the tie's stretch, a0/kn ~ 2e-7).
  CHECK(log.events[0].position.x() == Approx(0.0).margin(5e-7));
  CHECK(res.bonds_broken == res.bonds_broken_tension + res.bonds_broken_shear);
  CHECK(res.fragments == 1);  // the two halves of the tie still hang from the apex by the struts
  CHECK(res.largest_fragment_fraction == 1.0);
  // Energy: before the break the platen's work (trapezoids of a linear curve: exact) is stored.
  for (const auto& p : energy.points)
    if (p.displacement < res.displacement_at_peak * 0.999)
      CHECK(p.elastic == Approx(p.platen_work).epsilon(1e-9).margin(1e-30));

  stop_at s{2};
  CHECK(t.run(st, s).reason == stop_reason::observer);
  o.max_steps = 1;
  event_driven_test<double> limited(g, material<double>{}, std::numeric_limits<double>::infinity(), o);
  const auto lr = limited.run(st);
  CHECK(lr.reason == stop_reason::step_limit);
  CHECK(lr.steps == 1);
}

TEST_CASE("the drop rule ends a test whose load path is gone, as in the explicit fixture", "[event][api]") {
  const auto g = event_test::two_triangles<double>(3e-5);
  auto st = event_test::strengths<double>(g.bond_count(), 1.0, 1.0);
  st.normal[0] = 1e-4;
  st.normal[3] = 1.5e-4;
  test_options<double> o;  // stop_drop 0.2: after both ties the force is 0 and no fragment is squeezed
  event_driven_test<double> t(g, material<double>{}, std::numeric_limits<double>::infinity(), o);
  const auto res = t.run(st);
  CHECK(res.reason == stop_reason::load_path_lost);
  CHECK(res.bonds_broken == 2);
  // d: the agglomerate's diameter when set, test_options::diameter above it.
  auto g2 = g;
  g2.diameter = 5e-4;
  CHECK(event_driven_test<double>(g2, material<double>{}, 1e12, o).diameter() == 5e-4);
  o.diameter = 7e-4;
  CHECK(event_driven_test<double>(g2, material<double>{}, 1e12, o).diameter() == 7e-4);
}

TEST_CASE("deterministic; low-rank updates give the refactorisation's results", "[event][api]") {
  // The 60-sphere random grain at interaction factor 1.1, with moments (without them this sparse
  // grain is a mechanism once its flaws break), the paper's strength distribution.
  const auto g = test::small_grain<double>();
  const auto st = paper_like(g, 3);
  test_options<double> o;
  event_options<double> ev;
  ev.moments = true;
  event_driven_test<double> fast(g, material<double>{}, 1e12, o, tension_or_shear{}, ev);
  ev.update = factor_update::refactorize;
  event_driven_test<double> slow(g, material<double>{}, 1e12, o, tension_or_shear{}, ev);
  break_log<double> la, lb, lc;
  const auto a = fast.run_detailed(st, la);
  const auto b = fast.run_detailed(st, lb);
  const auto c = slow.run_detailed(st, lc);
  CHECK(a.test.peak_force == b.test.peak_force);  // bit for bit: no state is kept between runs
  CHECK(la.events.size() == lb.events.size());
  CHECK(a.stats.factorizations < c.stats.factorizations);
  CHECK(a.stats.rank1 > 0);
  // The two factorisations differ by rounding (a relative residual below sqrt(u) is accepted):
  // the same breaks in the same order at the same displacements to 1e-6.
  REQUIRE(la.events.size() == lc.events.size());
  REQUIRE(!la.events.empty());
  for (std::size_t k = 0; k < la.events.size(); ++k) {
    CHECK(la.events[k].bond == lc.events[k].bond);
    CHECK(la.events[k].displacement == Approx(lc.events[k].displacement).epsilon(1e-6).margin(1e-15));
  }
  CHECK(a.test.peak_force == Approx(c.test.peak_force).epsilon(1e-6));
  CHECK(a.test.reason == c.test.reason);
  CHECK(a.test.peak_force > 0);
}

TEST_CASE("configured_test runs the event solver as the direct class does", "[event][api]") {
  // integrator_kind::event in a runtime setup (the CLI's and campaigns' path) must build the same
  // solver: the same result bit for bit, the setup's `moments` deciding over event.moments, and
  // no time step.
  const auto g = test::small_grain<double>();
  const auto st = paper_like(g, 5);
  test_setup<double> s;
  s.integrator = integrator_kind::event;
  s.moments = true;
  s.event.moments = false;  // ignored: s.moments decides
  s.event.avalanche = avalanche_rule::all_overloaded;
  const configured_test<double> c(g, s);
  event_options<double> ev;
  ev.moments = true;
  ev.avalanche = avalanche_rule::all_overloaded;
  const event_driven_test<double, selectable_criterion> d(g, s.spheres, s.platen_young, s.test,
                                                          selectable_criterion{s.failure}, ev);
  const auto a = c.run(st);
  const auto b = d.run(st);
  CHECK(a.peak_force == b.peak_force);
  CHECK(a.bonds_broken == b.bonds_broken);
  CHECK(a.steps == b.steps);
  CHECK(a.reason == b.reason);
  CHECK(a.peak_force > 0);
  CHECK(c.time_step() == 0.0);
  CHECK(c.stability_limit() == 0.0);
  CHECK(std::string(to_string(integrator_kind::event)) == "event");
}

TEST_CASE("avalanche rules and failure criteria", "[event][api]") {
  const double r = 3e-5;
  const auto g = event_test::bow<double>(r);
  auto st = event_test::strengths<double>(g.bond_count(), 1.0, 1.0);
  st.normal[3] = 1e-4;
  test_options<double> o;
  o.stop_drop = 0;
  const double rigid = std::numeric_limits<double>::infinity();
  const auto ref = event_driven_test<double>(g, material<double>{}, rigid, o).run(st);
  // The tie carries no shear: the linear sum t/tc + s/sc >= 1 breaks it where tension alone does;
  // tension-and-shear never does (its shear demand is 0), and the bow is loaded to the cap.
  const auto lin = event_driven_test<double, linear_interaction_sum>(g, material<double>{}, rigid, o).run(st);
  CHECK(lin.displacement_at_peak == Approx(ref.displacement_at_peak).epsilon(1e-12));
  const auto both = event_driven_test<double, tension_and_shear>(g, material<double>{}, rigid, o).run(st);
  CHECK(both.reason == stop_reason::displacement_cap);
  CHECK(both.bonds_broken == 0);
  const auto sel = event_driven_test<double, selectable_criterion>(g, material<double>{}, rigid, o,
                                                                  selectable_criterion{failure_rule::tension_or_shear})
                       .run(st);
  CHECK(sel.displacement_at_peak == ref.displacement_at_peak);
  // All-overloaded avalanches: the same first break here (no ties).
  event_options<double> ev;
  ev.avalanche = avalanche_rule::all_overloaded;
  const auto all = event_driven_test<double>(g, material<double>{}, rigid, o, tension_or_shear{}, ev).run(st);
  CHECK(all.peak_force == Approx(ref.peak_force).epsilon(1e-12));
  // Broken bonds kept as unilateral contacts: the bow's cut tie opens, so nothing changes.
  ev = {};
  ev.broken = broken_bond_rule::contact;
  const auto con = event_driven_test<double>(g, material<double>{}, rigid, o, tension_or_shear{}, ev).run(st);
  CHECK(con.peak_force == Approx(ref.peak_force).epsilon(1e-12));
}

TEST_CASE("invalid settings are refused with the value named", "[event][api]") {
  const auto g = event_test::bow<double>(3e-5);
  const material<double> m;
  CHECK_THROWS_WITH(event_driven_test<double>(g, m, -1.0), Catch::Matchers::Contains("platen Young's modulus must be > 0, got -1"));
  CHECK_THROWS_AS(event_driven_test<double>(agglomerate<double>{}, m, 1e12), invalid_argument);
  event_options<double> ev;
  ev.pivot_tolerance = 2;
  CHECK_THROWS_WITH(event_driven_test<double>(g, m, 1e12, {}, tension_or_shear{}, ev),
                    Catch::Matchers::Contains("pivot tolerance must be < 1, got 2"));
  ev = {};
  ev.max_free_travel = -1;
  CHECK_THROWS_WITH(event_driven_test<double>(g, m, 1e12, {}, tension_or_shear{}, ev),
                    Catch::Matchers::Contains("maximum free travel must be finite and >= 0, got -1 m"));
  test_options<double> o;
  o.max_strain = 0;
  CHECK_THROWS_WITH(event_driven_test<double>(g, m, 1e12, o), Catch::Matchers::Contains("maximum strain"));
  // FIRE's flaws at the onset are not this solver's rule: asking for them is an error, not ignored.
  o = {};
  o.break_flaws_at_onset = true;
  CHECK_THROWS_WITH(event_driven_test<double>(g, m, 1e12, o),
                    Catch::Matchers::Contains("break_flaws_at_onset = true is not supported"));
  o.break_flaws_at_onset = false;
  CHECK_NOTHROW(event_driven_test<double>(g, m, 1e12, o));
  event_driven_test<double> t(g, m, 1e12);
  CHECK_THROWS_WITH(t.run(event_test::strengths<double>(3, 1.0, 1.0)), Catch::Matchers::Contains("for 7 bonds"));
  auto bad = event_test::strengths<double>(7, 1.0, 1.0);
  bad.normal[2] = -1;
  CHECK_THROWS_WITH(t.run(bad), Catch::Matchers::Contains("bond 2 normal strength"));
}
