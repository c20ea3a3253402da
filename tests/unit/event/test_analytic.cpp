// The event-driven solver on networks whose load path and breaks are known in closed form: a
// compressed chain, a bow whose tie (a chain of small spheres) is pulled, two triangles in parallel.
#include "event_fixtures.hpp"

#include <crush/fixture/observers.hpp>
#include <crush/solve/event_driven.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace crush;

namespace {
// Relative accuracy of the solver's numbers: a solve leaves a relative residual below sqrt(u)
// times k_max |x| (the solver's own check), and these networks have stiffnesses within a factor
// 20 of each other, so the forces carry at most ~20 sqrt(u): 3e-7 in double, 5e-3 in float... a
// fresh factorisation does far better (~(c+1) u with c < 40 here); we ask 1e4 u.
template <class T>
T rel_tol() {
  return T(1e4) * std::numeric_limits<T>::epsilon();
}
template <class T>
T rigid() {
  return std::numeric_limits<T>::infinity();
}
}  // namespace

TEMPLATE_TEST_CASE("a compressed chain follows springs in series up to the cap, unbroken", "[event][analytic]",
                   float, double) {
  using T = TestType;
  // n spheres, n - 1 bonds kn = E r, two rigid-platen contacts 2 E r (YADE wall rule):
  // 1/k = (n - 1)/(E r) + 2/(2 E r) = n/(E r).
  const T r = T(3e-5), e = T(100e6);
  for (std::size_t n : {2u, 5u, 9u}) {
    const auto g = event_test::chain<T>(n, r);
    test_options<T> o;
    o.max_strain = T(0.01);
    o.stop_drop = T(0);
    for (bool moments : {false, true}) {
      event_options<T> ev;
      ev.moments = moments;
      event_driven_test<T> t(g, material<T>{}, rigid<T>(), o, tension_or_shear{}, ev);
      const T k = e * r / static_cast<T>(n);
      CHECK(t.initial_stiffness() == Approx(k).epsilon(rel_tol<T>()));
      force_curve<T> curve;
      curve.every = 1;
      const auto res = t.run(event_test::strengths<T>(g.bond_count(), T(1), T(1)), observers(curve));
      CHECK(res.reason == stop_reason::displacement_cap);
      CHECK(res.bonds_broken == 0);
      CHECK(res.final_displacement == Approx(o.max_strain * res.diameter));
      CHECK(res.diameter == Approx(2 * static_cast<T>(n) * r));  // the platen gap
      REQUIRE(curve.points.size() >= 2);
      for (const auto& p : curve.points) {
        CHECK(p.force_top == Approx(k * p.displacement).epsilon(rel_tol<T>()).margin(k * r * rel_tol<T>()));
        CHECK(p.force_bottom == Approx(p.force_top).epsilon(rel_tol<T>()).margin(k * r * rel_tol<T>()));
      }
      CHECK(res.peak_force == Approx(k * res.final_displacement).epsilon(rel_tol<T>()));
      CHECK(res.sigma == Approx(res.peak_force / (res.diameter * res.diameter)));
      CHECK(res.dt == T(0));
    }
  }
}

TEMPLATE_TEST_CASE("a bow: its tie is pulled, the weakest tie bond breaks at the analytic displacement", "[event][analytic]",
                   float, double) {
  using T = TestType;
  const T r = T(3e-5), e = T(100e6), er = e * r;
  const auto g = event_test::bow<T>(r);
  // Statics (every force on a sphere passes through its centre: frictionless platen forces, and
  // the bond forces, since each sphere has at most two bond directions and a platen force through
  // its centre): a truss. Struts at beta from the horizontal, tan(beta) = 2.4/1.8 = 4/3,
  // sin(beta) = 0.8. Top force F on T, F/2 on each foot: tie tension N = F / (2 tan beta) = 3F/8,
  // strut compression F / (2 sin beta) = 5F/8; no shear.
  // Stiffnesses (YADE: kn = 2 E R1 R2/(R1 + R2), rigid platen 2 E R): foot-tie 2 E r 0.2r/1.2r =
  // E r/3 (2 bonds), tie-tie E 0.2 r (3 bonds), strut 2 E r 2r/3r = 4 E r/3 (2), top platen on T
  // 4 E r, bottom ones 2 E r (2, at F/2). Unit-load compliance, sum of (N_i/F)^2 / k_i:
  // (9/64)(6 + 15)/(E r) + (25/64)(2 3/4)/(E r) + 1/(4 E r) + 2 (1/4)/(2 E r) = 258.5/(64 E r).
  const T k = T(64) * er / T(258.5);
  const T a0 = T(1e-4);  // N
  bond_strengths<T> st = event_test::strengths<T>(g.bond_count(), T(1), T(1));  // struts: never
  const T tie[5] = {2, T(1.5), 1, T(1.2), T(1.8)};  // bonds 0, 2, 3, 4, 5; the weakest is 3 (t2-t3)
  const std::size_t tie_bond[5] = {0, 2, 3, 4, 5};
  for (int q = 0; q < 5; ++q) st.normal[tie_bond[q]] = tie[q] * a0;
  test_options<T> o;
  o.stop_drop = T(0);
  event_driven_test<T> t(g, material<T>{}, rigid<T>(), o);
  CHECK(t.initial_stiffness() == Approx(k).epsilon(rel_tol<T>()));
  force_curve<T> curve;
  curve.every = 1;
  break_log<T> log;
  const auto res = t.run(st, observers(curve, log));
  // The tie breaks when 3F/8 = a_min: F* = 8 a0/3, D* = F*/k.
  const T f_star = T(8) * a0 / T(3), d_star = f_star / k;
  REQUIRE(log.events.size() >= 1);
  CHECK(log.events[0].bond == 3u);
  CHECK(log.events[0].mode == failure_mode::tension);
  CHECK(log.events[0].displacement == Approx(d_star).epsilon(rel_tol<T>()));
  CHECK(res.peak_force == Approx(f_star).epsilon(rel_tol<T>()));
  CHECK(res.displacement_at_peak == Approx(d_star).epsilon(rel_tol<T>()));
  for (const auto& p : curve.points)
    if (p.displacement < d_star * (1 - rel_tol<T>()))
      CHECK(p.force_top == Approx(k * p.displacement).epsilon(rel_tol<T>()).margin(f_star * rel_tol<T>()));
  // With the tie cut, the feet slide apart on the frictionless platen and the apex follows the
  // platen down: a mechanism, detected at once.
  CHECK(res.reason == stop_reason::mechanism);
  CHECK(res.bonds_broken == 1);
  CHECK(res.final_displacement == Approx(d_star).epsilon(rel_tol<T>()));
}

TEMPLATE_TEST_CASE("two triangles in parallel: known break order and load factors", "[event][analytic]", float, double) {
  using T = TestType;
  const T r = T(3e-5), e = T(100e6), er = e * r;
  const auto g = event_test::two_triangles<T>(r);
  // One triangle (equal spheres, kn = E r, rigid platens 2 E r), top force F: by symmetry and the
  // forces through the centres, a truss; tie tension N = F/(2 sqrt 3), struts compressed F/sqrt 3.
  // Compliance (N/F)^2/k summed: 1/(12 E r) + 2 (1/3)/(E r) + 1/(2 E r) + 2 (1/4)/(2 E r) = 3/(2 E r),
  // so k1 = 2 E r / 3 per triangle and 2 k1 for both. The tie of triangle i breaks at
  // F_i = 2 sqrt(3) a_i, D_i = F_i / k1.
  const T k1 = T(2) * er / T(3);
  const T a1 = T(1e-4), a2 = T(1.5e-4);
  bond_strengths<T> st = event_test::strengths<T>(g.bond_count(), T(1), T(1));
  st.normal[0] = a1;
  st.normal[3] = a2;
  test_options<T> o;
  o.stop_drop = T(0);
  event_driven_test<T> t(g, material<T>{}, rigid<T>(), o);
  CHECK(t.initial_stiffness() == Approx(2 * k1).epsilon(rel_tol<T>()));
  force_curve<T> curve;
  curve.every = 1;
  break_log<T> log;
  const auto res = t.run(st, observers(curve, log));
  const T s3 = std::sqrt(T(3));
  const T d1 = T(2) * s3 * a1 / k1, d2 = T(2) * s3 * a2 / k1;
  REQUIRE(log.events.size() == 2);
  CHECK(log.events[0].bond == 0u);
  CHECK(log.events[0].displacement == Approx(d1).epsilon(rel_tol<T>()));
  CHECK(log.events[1].bond == 3u);
  CHECK(log.events[1].displacement == Approx(d2).epsilon(rel_tol<T>()));
  // The load path: 2 k1 D up to D1 (4 sqrt(3) a1, the largest force of the test since a2 < 2 a1),
  // k1 D after it up to D2 (2 sqrt(3) a2).
  for (const auto& p : curve.points) {
    const bool first = log.events[0].step > p.step;  // before the first break was reported
    const bool second = !first && log.events[1].step > p.step;
    if (first) CHECK(p.force_top == Approx(2 * k1 * p.displacement).epsilon(rel_tol<T>()).margin(a1 * rel_tol<T>()));
    else if (second) CHECK(p.force_top == Approx(k1 * p.displacement).epsilon(rel_tol<T>()).margin(a1 * rel_tol<T>()));
  }
  CHECK(res.peak_force == Approx(4 * s3 * a1).epsilon(rel_tol<T>()));
  CHECK(res.displacement_at_peak == Approx(d1).epsilon(rel_tol<T>()));
  bool saw_second_tooth = false;  // the state just before the second break: k1 D2 = 2 sqrt(3) a2
  for (const auto& p : curve.points)
    if (std::abs(p.displacement - d2) <= d2 * rel_tol<T>() && p.force_top > a2)
      saw_second_tooth = p.force_top == Approx(2 * s3 * a2).epsilon(rel_tol<T>());
  CHECK(saw_second_tooth);
  CHECK(res.reason == stop_reason::mechanism);
  CHECK(res.bonds_broken_tension == 2);
  CHECK(res.fragments == 2);  // each triangle still held by its two struts
}
