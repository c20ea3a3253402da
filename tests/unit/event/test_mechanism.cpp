// Mechanisms: networks that cannot carry the platen are detected and reported, never solved into
// garbage; floppy modes that carry no load (rigid-body modes, free spins) are pinned silently.
#include "event_fixtures.hpp"

#include <crush/solve/event_driven.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <string>

using namespace crush;

TEMPLATE_TEST_CASE("a chain with one bond missing is a mechanism from the start", "[event][mechanism]", float, double) {
  using T = TestType;
  const T r = T(3e-5);
  // Spheres 0-1 and 2-3 bonded, 1-2 not: the top piece is pushed down by the platen with nothing
  // under it. Its lowest sphere would reach the bottom platen after 4 r of travel, beyond the
  // free travel (r) and beyond the cap (0.1 x 8 r).
  const auto g = event_test::chain<T>(4, r, 1);
  test_options<T> o;
  event_driven_test<T> t(g, material<T>{}, std::numeric_limits<T>::infinity(), o);
  CHECK(t.initial_stiffness() == Approx(0).margin(1e-3 * 2 * 100e6 * r));
  const auto res = t.run_detailed(event_test::strengths<T>(g.bond_count(), T(1), T(1)));
  CHECK(res.test.reason == stop_reason::mechanism);
  CHECK(res.test.peak_force == T(0));
  CHECK(res.test.final_displacement == T(0));
  CHECK(res.test.bonds_broken == 0);
  CHECK_THAT(res.stats.mechanism, Catch::Matchers::Contains("became a mechanism") &&
                                       Catch::Matchers::Contains("drives 2 sub-spheres (2, 3)"));
  // The same, thrown.
  event_options<T> ev;
  ev.throw_on_mechanism = true;
  event_driven_test<T> thrower(g, material<T>{}, std::numeric_limits<T>::infinity(), o, tension_or_shear{}, ev);
  CHECK_THROWS_AS(thrower.run(event_test::strengths<T>(g.bond_count(), T(1), T(1))), mechanism_error);
  CHECK_THROWS_WITH(thrower.run(event_test::strengths<T>(g.bond_count(), T(1), T(1))),
                    Catch::Matchers::Contains("without deforming any spring"));
}

TEMPLATE_TEST_CASE("a bow whose bonds are all flaws carries nothing", "[event][mechanism]", float, double) {
  using T = TestType;
  // Zero strengths: the tie is pulled at the first displacement (a flaw breaks at the least
  // demand), at zero force; the bow is then a mechanism.
  const auto g = event_test::bow<T>(T(3e-5));
  event_driven_test<T> t(g, material<T>{}, std::numeric_limits<T>::infinity(), test_options<T>{});
  break_log<T> log;
  const auto res = t.run_detailed(event_test::strengths<T>(g.bond_count(), T(0), T(0)), log);
  CHECK(res.test.reason == stop_reason::mechanism);
  CHECK(res.test.peak_force == T(0));
  CHECK(res.test.bonds_broken >= 1);
  REQUIRE(!log.events.empty());
  CHECK(log.events[0].displacement == T(0));
  CHECK_THAT(res.stats.mechanism, Catch::Matchers::Contains("last break"));
}

TEST_CASE("floppy modes that carry no load are pinned and change no force", "[event][mechanism]") {
  using T = double;
  const T r = 3e-5;
  // A chain without moments has free spins about its axis and the lateral modes of a chain of
  // ball joints, plus the grain's rigid modes: x, y, rotation about z (frictionless platens) and,
  // both platen contacts lying on the z axis, the two rotations about horizontal axes through
  // it. All are pinned; with moments only those five rigid modes of the whole grain remain.
  const auto g = event_test::chain<T>(5, r);
  test_options<T> o;
  o.stop_drop = 0;
  event_driven_test<T> plain(g, material<T>{}, std::numeric_limits<T>::infinity(), o);
  event_options<T> ev;
  ev.moments = true;
  event_driven_test<T> stiff(g, material<T>{}, std::numeric_limits<T>::infinity(), o, tension_or_shear{}, ev);
  CHECK(plain.pinned_at_start() > stiff.pinned_at_start());
  CHECK(stiff.pinned_at_start() == 5);
  // Axial stiffness is the same either way: E r / n.
  CHECK(plain.initial_stiffness() == Approx(100e6 * r / 5).epsilon(1e-12));
  CHECK(stiff.initial_stiffness() == Approx(100e6 * r / 5).epsilon(1e-12));
}
