// Where the explicit solver and the event-driven one must agree: the elastic stiffness of a small
// grain before any break, and the first break (which bond, at which displacement).
#include "event_fixtures.hpp"

#include <crush/fixture/diametral_test.hpp>
#include <crush/solve/event_driven.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace crush;

TEST_CASE("explicit and event-driven agree on a small grain up to its first break", "[event][explicit]") {
  using T = double;
  const T r = 3e-5;
  // The face-centred cubic cell: 14 touching spheres, 36 bonds, five spheres on each platen (a
  // stable seat). Touching bonds: u_n = 0 at bonding, so YADE's shear kinematics (alpha = 1,
  // arms R) are exactly the linear model's and the two differ only by what the linear model
  // leaves out. Tension strengths 2e-5 N x (1 + 0.3 u), fixed seed; shear never breaks.
  const auto g = event_test::fcc_cell<T>(r);
  REQUIRE(g.size() == 14);
  REQUIRE(g.bond_count() == 36);
  const auto st = event_test::perturbed<T>(g.bond_count(), 2e-5, 1e-3, 0.3, 12345);

  test_options<T> o;
  o.stop_drop = 0;
  o.max_strain = 0.01;
  event_driven_test<T> ev(g, material<T>{}, 1e12, o);
  break_log<T> elog;
  ev.run(st, elog);
  REQUIRE(!elog.events.empty());
  const std::uint32_t first = elog.events[0].bond;
  const T d_star = elog.events[0].displacement;
  // The margin to the next independent failure (the first break with that bond made strong),
  // so that "the same bond breaks first" means something at the tolerance below.
  auto strong = st;
  strong.normal[first] = 1;
  break_log<T> alt;
  ev.run(strong, alt);
  REQUIRE(!alt.events.empty());
  const T margin = alt.events[0].displacement / d_star - 1;

  // The explicit solver: YADE's law with rotations, no new contacts, leapfrog with strong local
  // damping (0.7), slow: v = 1e-5 m/s (3e-5 under the sanitizers).
#ifdef CRUSH_SANITIZED
  const T v = 3e-5;
#else
  const T v = 1e-5;
#endif
  using S = scene<T, scene_features{true, false, false, false}, yade_cohesive<T>, tension_or_shear>;
  S::parameters p;
  p.platen_young = 1e12;
  test_options<T> xo = o;
  xo.velocity = v;
  xo.max_strain = 1.05 * d_star / ev.diameter();
  diametral_test<S, leapfrog<cundall_damping>> ex(g, p, xo, leapfrog<cundall_damping>{{0.7}});
  force_curve<T> curve;
  curve.every = 500;
  break_log<T> xlog;
  ex.run(st, observers(curve, xlog));

  // Tolerances. (1) Geometric nonlinearity: the explicit law rotates the normals and lever arms
  // with the motion, the linear model does not; relative effect of order D/r (the strain of a
  // bond is D/(2 r x 3 layers) and the rotations of the normals are of that order), at most
  // d_star/r = 1.4e-3 here; the measured secant drifts by 0.15 D/r. (2) Quasi-static lag: the
  // loading time to D* is ~ D*/v = 4e-3 s against the slowest period 2 pi/omega ~ 7e-6 s of the
  // 14-sphere cell (k ~ 5e3 N/m, 4e-9 kg), a lag of order v/(omega D*) ~ 3e-4 (1e-3 at 3e-5 m/s).
  // (3) The explicit break is seen at the step after the crossing: v dt / D* ~ 2e-5. Sum < 3e-3.
  const T dr = d_star / r;
  const T tol = 1.5 * dr + 3 * v / (8e5 * d_star) + 1e-4;
  INFO("d_star " << d_star << " tolerance " << tol << " margin to the next failure " << margin);
  REQUIRE(margin > 2 * tol);

  // Elastic stiffness before the first break: the explicit secant F/D over the first half.
  const T k = ev.initial_stiffness();
  int compared = 0;
  for (const auto& q : curve.points)
    if (q.displacement > 0.05 * d_star && q.displacement < 0.5 * d_star) {
      CHECK(q.force_top / q.displacement == Approx(k).epsilon(tol));
      ++compared;
    }
  CHECK(compared >= 3);
  REQUIRE(!xlog.events.empty());
  CHECK(xlog.events[0].bond == first);
  CHECK(xlog.events[0].mode == elog.events[0].mode);
  CHECK(xlog.events[0].displacement == Approx(d_star).epsilon(tol));
}
